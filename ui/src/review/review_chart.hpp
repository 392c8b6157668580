#pragma once
// One arm's chart over a whole recording (docs/recording.md "Review"): θ1
// and θ2 (°, left axis) against the instrument's limit (red, dashed) and the
// warning band (amber, dotted), insertion (mm, right axis), x in s from the
// recording's start over the range shown, and a cursor line at the current
// time. The live plots' look and parts (plot_arm_chart.hpp, plot_labels.hpp):
// the same colours, one line per run of published cycles, level labels.
// The data is decimated as the live plots do (PlotWindow: the largest
// magnitude per bucket), to ≤ ~3000 buckets over the recording.

#include <QChartView>
#include <memory>
#include <optional>
#include <utility>

#include "../plot_arm_chart.hpp"
#include "../plot_labels.hpp"
#include "lapsurgie/devices/recording/recording_types.hpp"
#include "lapsurgie/teleop/types.hpp"

class QChart;
class QLineSeries;
class QValueAxis;

namespace lapsurgie::ui::review {

class ReviewChart : public QChartView {
  Q_OBJECT

 public:
  /// `theta_max_rad` the arm's instrument limit, `warning_deg` the band.
  ReviewChart(teleop::Arm arm, double theta_max_rad, double warning_deg, QWidget* parent = nullptr);

  /// The cycles of `recording` (x: s since its start).
  void set_data(const devices::recording::Recording& recording);
  /// The x range shown, s since the start.
  void set_range(double from_s, double to_s);
  void set_cursor(double t_s);

  [[nodiscard]] double cursor_time() const;
  [[nodiscard]] std::pair<double, double> range() const;
  [[nodiscard]] int theta1_point_count() const { return theta1_.point_count(); }

  [[nodiscard]] QSize sizeHint() const override;
  [[nodiscard]] QSize minimumSizeHint() const override;

 signals:
  /// A click (or drag) in the plot area at this time, s since the start.
  void timeClicked(double t_s);

 protected:
  void changeEvent(QEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;

 private:
  QLineSeries* add_level_line(const QString& object_name, const QPen& pen);
  void set_levels();
  void apply_font();
  void place_labels();
  void click_at(QPoint position);

  teleop::Arm arm_;
  double theta_max_deg_;
  double warning_deg_;
  double duration_s_ = 1.0;
  QChart* chart_;
  QValueAxis* x_axis_;
  QValueAxis* theta_axis_;
  QValueAxis* insertion_axis_;
  ui::detail::RunSeries theta1_;
  ui::detail::RunSeries theta2_;
  ui::detail::RunSeries insertion_;
  QLineSeries* limit_upper_;
  QLineSeries* limit_lower_;
  QLineSeries* warning_upper_;
  QLineSeries* warning_lower_;
  QLineSeries* cursor_;
  ui::detail::ChartLabels labels_;
  std::array<int, 4> level_labels_{};
};

}  // namespace lapsurgie::ui::review
