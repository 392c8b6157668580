#include "lapsurgie/ui/plots_panel.hpp"

#include <QDir>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QImageWriter>
#include <QMessageBox>
#include <QPixmap>
#include <QPushButton>
#include <QSaveFile>
#include <QVBoxLayout>

#include "plot_arm_chart.hpp"
#include "plot_window.hpp"

namespace lapsurgie::ui {

PlotsPanel::PlotsPanel(const teleop::TeleopConfig& config, double warning_band_deg, QWidget* parent)
    : QWidget(parent),
      window_(std::make_unique<detail::PlotWindow>()),
      charts_area_(new QWidget(this)),
      pause_button_(new QPushButton(tr("Pause"), this)),
      warning_band_deg_(warning_band_deg) {
  setObjectName(QStringLiteral("plotsPanel"));
  charts_area_->setObjectName(QStringLiteral("plots.charts"));
  // Side by side, like the arm columns above them: each chart keeps its height.
  auto* charts_layout = new QHBoxLayout(charts_area_);
  charts_layout->setContentsMargins(0, 0, 0, 0);
  for (teleop::Arm arm : teleop::kArms) {
    auto* chart = new detail::ArmChart(arm, config.arm(arm).profile.theta_max, warning_band_deg,
                                       window_->span(), charts_area_);
    charts_layout->addWidget(chart);
    charts_[teleop::index_of(arm)] = chart;
  }

  pause_button_->setObjectName(QStringLiteral("plots.pause"));
  pause_button_->setCheckable(true);
  pause_button_->setToolTip(tr("Freeze the plots; the data keeps being recorded"));
  auto* png_button = new QPushButton(tr("Export PNG…"), this);
  png_button->setObjectName(QStringLiteral("plots.export_png"));
  auto* csv_button = new QPushButton(tr("Export CSV…"), this);
  csv_button->setObjectName(QStringLiteral("plots.export_csv"));
  csv_button->setToolTip(tr("The last %1 s, one row per %2 ms")
                             .arg(window_->span())
                             .arg(window_->bucket_width() * 1000.0));

  auto* buttons = new QHBoxLayout;
  buttons->addWidget(pause_button_);
  buttons->addStretch();
  buttons->addWidget(png_button);
  buttons->addWidget(csv_button);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(buttons);
  layout->addWidget(charts_area_, 1);

  connect(pause_button_, &QPushButton::toggled, this, &PlotsPanel::setPaused);
  pending_redraw_.setSingleShot(true);
  connect(&pending_redraw_, &QTimer::timeout, this, &PlotsPanel::redraw_pending);
  connect(png_button, &QPushButton::clicked, this, &PlotsPanel::choose_png_file);
  connect(csv_button, &QPushButton::clicked, this, &PlotsPanel::choose_csv_file);
}

PlotsPanel::~PlotsPanel() = default;

void PlotsPanel::redraw_pending() {
  if (charts_stale_ && !paused_ && isVisible()) redraw();
}

int PlotsPanel::pointCount(teleop::Arm arm) const {
  // What the charts show once brought up to date (a pending redraw is drawn now).
  if (charts_stale_ && !paused_ && isVisible()) redraw();
  return charts_[teleop::index_of(arm)]->theta1_point_count();
}

void PlotsPanel::appendTelemetry(const TelemetryBatch& batch) {
  if (batch.records.empty()) return;
  window_->append(batch.records);
  charts_stale_ = true;
  // Hidden (a closed or tabbed-away dock): no drawing at all until shown.
  if (paused_ || !isVisible()) return;
  // Repainting two charts costs far more than buffering: at most kMaxRedrawHz,
  // the rest of the batches are drawn by the pending redraw.
  const qint64 since = last_redraw_.isValid() ? last_redraw_.elapsed() : kMinRedrawIntervalMs;
  if (since >= kMinRedrawIntervalMs) {
    redraw();
  } else if (!pending_redraw_.isActive()) {
    pending_redraw_.start(static_cast<int>(kMinRedrawIntervalMs - since));
  }
}

void PlotsPanel::redraw() const {
  for (detail::ArmChart* chart : charts_) chart->show_window(*window_);
  charts_stale_ = false;
  last_redraw_.start();
}

void PlotsPanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  if (charts_stale_ && !paused_) redraw();
}

void PlotsPanel::setWarningBand(double deg) {
  warning_band_deg_ = deg;
  for (detail::ArmChart* chart : charts_) chart->set_warning_band(deg);
}

void PlotsPanel::setPaused(bool paused) {
  if (paused == paused_) return;
  paused_ = paused;
  {
    const QSignalBlocker no_echo(pause_button_);
    pause_button_->setChecked(paused);
  }
  pause_button_->setText(paused ? tr("Resume") : tr("Pause"));
  if (!paused && isVisible()) redraw();  // the newest data at once, not at the next batch
  Q_EMIT pausedChanged(paused);
}

bool PlotsPanel::exportPng(const QString& path, QString* error) const {
  // What the charts show (frozen while paused); never-shown charts are drawn first.
  if (charts_stale_ && !paused_) redraw();
  const QImage image = charts_area_->grab().toImage();
  QImageWriter writer(path, "png");
  if (writer.write(image)) return true;
  if (error) *error = tr("Cannot write %1: %2").arg(QDir::toNativeSeparators(path), writer.errorString());
  return false;
}

bool PlotsPanel::exportCsv(const QString& path, QString* error) const {
  QSaveFile file(path);
  const std::string text = window_->csv();
  const bool written = file.open(QIODevice::WriteOnly) &&
                       file.write(text.data(), static_cast<qint64>(text.size())) ==
                           static_cast<qint64>(text.size()) &&
                       file.commit();
  if (written) return true;
  if (error) *error = tr("Cannot write %1: %2").arg(QDir::toNativeSeparators(path), file.errorString());
  return false;
}

void PlotsPanel::choose_png_file() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Export plots as PNG"),
                                                    QStringLiteral("theta-plots.png"),
                                                    tr("PNG images (*.png)"));
  if (path.isEmpty()) return;
  QString error;
  if (!exportPng(path, &error)) show_export_error(error);
}

void PlotsPanel::choose_csv_file() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Export plot data as CSV"),
                                                    QStringLiteral("theta-plots.csv"),
                                                    tr("CSV files (*.csv)"));
  if (path.isEmpty()) return;
  QString error;
  if (!exportCsv(path, &error)) show_export_error(error);
}

void PlotsPanel::show_export_error(const QString& message) {
  // Not modal-blocking (open, not exec): the live data keeps coming meanwhile.
  auto* box = new QMessageBox(QMessageBox::Warning, tr("Export failed"), message, QMessageBox::Ok, this);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

}  // namespace lapsurgie::ui
