#pragma once
// The live θ plots: per arm, θ1 and θ2 (degrees) over the last 10 s of loop
// time against the instrument's limit and the warning band, with insertion
// depth (mm) on a second axis. It only presents the telemetry it is given
// (connect SessionPump::telemetryArrived to appendTelemetry); the limit and
// the band come from the configuration and the preferences. Each chart writes
// the limit's and the band's values on their lines and shows the values under
// the mouse; the PNG export has them too (it grabs the charts as drawn).
//
// Cost on the GUI thread: the records are decimated into 10 ms buckets as
// they come, and the charts are redrawn once per batch (≤ 30 Hz) with one
// QXYSeries::replace per line, and not at all while the panel is hidden. Raster drawing (no OpenGL: the offscreen and
// remote-display cases have none, and ~1000 points per line do not need it).

#include <QElapsedTimer>
#include <QString>
#include <QTimer>
#include <QWidget>
#include <array>
#include <memory>

#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/ui/session_pump.hpp"

class QPushButton;

namespace lapsurgie::ui {

namespace detail {
class ArmChart;
class PlotWindow;
}  // namespace detail

class PlotsPanel : public QWidget {
  Q_OBJECT

 public:
  PlotsPanel(const teleop::TeleopConfig& config, double warning_band_deg, QWidget* parent = nullptr);
  ~PlotsPanel() override;

  [[nodiscard]] bool paused() const { return paused_; }
  /// Points of θ1 currently in the arm's chart (all its runs). A hidden panel
  /// draws nothing (it catches up when shown), so this counts what was last drawn.
  [[nodiscard]] int pointCount(teleop::Arm arm) const;
  [[nodiscard]] double warningBand() const { return warning_band_deg_; }

  /// The two charts as shown, as a PNG image of the charts' size.
  bool exportPng(const QString& path, QString* error) const;
  /// The buffered window (also while paused) as CSV: one row per 10 ms bucket,
  /// "t_s,left_theta1_deg,left_theta2_deg,left_insertion_mm,right_theta1_deg,
  /// right_theta2_deg,right_insertion_mm", t in s of loop time; an arm's three
  /// cells are empty in a bucket where it published no command.
  bool exportCsv(const QString& path, QString* error) const;

 public Q_SLOTS:
  void appendTelemetry(const lapsurgie::ui::TelemetryBatch& batch);
  void setWarningBand(double deg);
  /// Paused: the data keeps being buffered, the charts are not redrawn.
  void setPaused(bool paused);

 Q_SIGNALS:
  void pausedChanged(bool paused);

 private:
  void showEvent(QShowEvent* event) override;
  /// Const: it only brings the charts up to the buffered data.
  void redraw() const;
  void redraw_pending();
  void choose_png_file();
  void choose_csv_file();
  void show_export_error(const QString& message);

  std::unique_ptr<detail::PlotWindow> window_;
  std::array<detail::ArmChart*, 2> charts_{};
  QWidget* charts_area_;
  QPushButton* pause_button_;
  double warning_band_deg_;
  bool paused_ = false;
  mutable bool charts_stale_ = false;  ///< the window has data the charts do not show yet
  static constexpr double kMaxRedrawHz = 10.0;  ///< a 10 s trend: 1 % of its width per redraw
  static constexpr qint64 kMinRedrawIntervalMs = static_cast<qint64>(1000.0 / kMaxRedrawHz);
  mutable QElapsedTimer last_redraw_;
  QTimer pending_redraw_;  ///< draws batches that arrived within the interval
};

}  // namespace lapsurgie::ui
