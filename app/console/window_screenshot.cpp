#include "window_screenshot.hpp"

#include <QApplication>
#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QSaveFile>
#include <QScreen>
#include <QWidget>
#include <iostream>

#include "lapsurgie/ui/console_panels.hpp"
#include "lapsurgie/ui/layout_audit.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/session_pump.hpp"

namespace lapsurgie::app {
namespace {

QJsonObject rect_json(const QRect& rect) {
  return QJsonObject{{QStringLiteral("x"), rect.x()},
                     {QStringLiteral("y"), rect.y()},
                     {QStringLiteral("width"), rect.width()},
                     {QStringLiteral("height"), rect.height()}};
}

// Where a named widget is in the window (absent when it is not shown).
void add_part(QJsonObject& parts, const QWidget& window, const QString& object_name) {
  const auto* widget = window.findChild<QWidget*>(object_name);
  if (!widget || !widget->isVisible()) return;
  QJsonObject part = rect_json(QRect(widget->mapTo(&window, QPoint(0, 0)), widget->size()));
  if (const auto* label = qobject_cast<const QLabel*>(widget)) {
    part[QStringLiteral("text")] = label->text();
    part[QStringLiteral("point_size")] = label->font().pointSizeF();
    part[QStringLiteral("pixel_height")] = label->fontMetrics().height();
  }
  parts[object_name] = part;
}

bool save_json(const QString& file, const QJsonObject& document) {
  QSaveFile out(file);
  if (!out.open(QIODevice::WriteOnly)) return false;
  out.write(QJsonDocument(document).toJson());
  return out.commit();
}

}  // namespace

WindowScreenshot::WindowScreenshot(QString directory, ui::MainWindow& window, ui::ConsolePanels* panels)
    : QObject(&window), directory_(std::move(directory)), window_(window) {
  if (panels) connect(&panels->pump(), &ui::SessionPump::telemetryArrived, this, &WindowScreenshot::follow);
}

void WindowScreenshot::follow(const ui::TelemetryBatch& batch) {
  if (taken_ || !batch.latest) return;
  const teleop::TelemetryRecord& record = *batch.latest;
  bool both_engaged = true;
  for (const auto& arm : record.arms) both_engaged = both_engaged && arm.state == teleop::ArmState::engaged;
  if (!both_engaged) {
    engaged_since_.reset();
    return;
  }
  if (!engaged_since_) engaged_since_ = record.t;
  if (record.t - *engaged_since_ >= kEngagedFor) take(QStringLiteral("both arms engaged"));
}

void WindowScreenshot::take(const QString& why) {
  if (taken_) return;
  taken_ = true;
  QDir().mkpath(directory_);
  const QDir dir(directory_);
  QJsonObject document{{QStringLiteral("why"), why}};
  const QScreen* screen = window_.screen();
  if (screen) {
    document[QStringLiteral("screen")] =
        QJsonObject{{QStringLiteral("name"), screen->name()},
                    {QStringLiteral("geometry"), rect_json(screen->geometry())},
                    {QStringLiteral("available"), rect_json(screen->availableGeometry())},
                    {QStringLiteral("logical_dpi"), screen->logicalDotsPerInch()}};
  }
  document[QStringLiteral("window")] = QJsonObject{{QStringLiteral("geometry"), rect_json(window_.frameGeometry())},
                                                   {QStringLiteral("maximized"), window_.isMaximized()}};
  QJsonArray findings;
  for (const ui::LayoutFinding& finding : ui::audit_layout(window_)) {
    findings.append(QJsonObject{{QStringLiteral("widget"), finding.widget},
                                {QStringLiteral("rule"), finding.rule},
                                {QStringLiteral("detail"), finding.detail}});
  }
  document[QStringLiteral("findings")] = findings;
  QJsonObject parts;
  for (const QString& name : {QStringLiteral("centre"), QStringLiteral("centreSplitter"), QStringLiteral("videoPreview"),
                              QStringLiteral("videoView"), QStringLiteral("armsPanel"), QStringLiteral("plotsPanel"),
                              QStringLiteral("plots.charts")}) {
    add_part(parts, window_, name);
  }
  for (const QString& side : {QStringLiteral("left"), QStringLiteral("right")}) {
    if (const auto* column = window_.findChild<QWidget*>(side + QStringLiteral("ArmColumn"))) {
      if (const auto* state = column->findChild<QLabel*>(QStringLiteral("stateLabel"))) {
        parts[side + QStringLiteral("ArmState")] = QJsonObject{
            {QStringLiteral("text"), state->text()},
            {QStringLiteral("point_size"), state->font().pointSizeF()},
            {QStringLiteral("pixel_height"), state->fontMetrics().height()},
            {QStringLiteral("visible"), state->isVisible()}};
      }
    }
  }
  document[QStringLiteral("parts")] = parts;
  QJsonArray images;
  const auto grab = [&](QWidget& widget, const QString& name) {
    const QString file = dir.filePath(name);
    if (widget.grab().save(file)) images.append(name);
    else std::cerr << "lapsurgie-console: --screenshot: could not write " << file.toStdString() << "\n";
  };
  grab(window_, QStringLiteral("window.png"));
  for (QWidget* top : QApplication::topLevelWidgets()) {
    if (top != &window_ && top->isVisible() && top->inherits("lapsurgie::ui::video::HmdWindow")) {
      grab(*top, QStringLiteral("hmd.png"));
      document[QStringLiteral("hmd")] = QJsonObject{{QStringLiteral("geometry"), rect_json(top->geometry())}};
    }
  }
  document[QStringLiteral("images")] = images;
  if (!save_json(dir.filePath(QStringLiteral("window.json")), document)) {
    std::cerr << "lapsurgie-console: --screenshot: could not write " << dir.filePath(QStringLiteral("window.json")).toStdString() << "\n";
  }
  std::cerr << "lapsurgie-console: screenshot (" << why.toStdString() << ") in " << directory_.toStdString() << "\n";
}

}  // namespace lapsurgie::app
