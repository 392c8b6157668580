#include "lapsurgie/ui/about_dialog.hpp"

#include <QDialogButtonBox>
#include <QLabel>
#include <QVBoxLayout>
#include <QtGlobal>

#include "lapsurgie/build_info.hpp"
#include "lapsurgie/devices/runtime_info.hpp"

namespace lapsurgie::ui {

AboutDialog::AboutDialog(QWidget* parent) : QDialog(parent) {
  setObjectName(QStringLiteral("aboutDialog"));
  setWindowTitle(tr("About LapSurgie Console"));

  auto* title = new QLabel(tr("<h3>LapSurgie Console</h3>"
                              "<p>Surgeon console for humanoid laparoscopy with wristed "
                              "instruments.</p>"),
                           this);
  auto* versions = new QLabel(version_report(), this);
  versions->setObjectName(QStringLiteral("aboutVersions"));
  versions->setTextInteractionFlags(Qt::TextSelectableByMouse);
  versions->setTextFormat(Qt::PlainText);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(title);
  layout->addWidget(versions);
  layout->addWidget(buttons);
}

QString AboutDialog::version_report() {
  const devices::DeviceStackInfo devices = devices::device_stack_info();
  const QString core = QString::fromStdString(describe(core_build_info()));
  const QString fastdds =
      tr("Fast DDS %1 (%2)")
          .arg(QString::fromStdString(devices.fastdds_version),
               devices.fastdds_available ? tr("participant factory available")
                                         : tr("participant factory NOT available"));
  // gst_version_string() already reads "GStreamer 1.x.y".
  const QString gstreamer = QString::fromStdString(devices.gstreamer_version);
  const QString qt = tr("Qt %1 (built with %2)").arg(QLatin1String(qVersion()),
                                                     QLatin1String(QT_VERSION_STR));
  return core + QLatin1Char('\n') + fastdds + QLatin1Char('\n') + gstreamer + QLatin1Char('\n') + qt;
}

}  // namespace lapsurgie::ui
