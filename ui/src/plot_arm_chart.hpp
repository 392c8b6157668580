#pragma once
// The live chart of one arm: θ1 and θ2 in degrees over the last seconds
// (x: seconds relative to now, −span…0), the instrument's limit at ±θmax
// (red, dashed) and the warning band (amber, dotted), insertion depth in mm on
// a second y axis at the right. It only draws what a PlotWindow holds.
//
// Gaps (cycles where the arm published nothing): QLineSeries cannot break a
// line at NaN, so each run of consecutive points is its own QLineSeries, from
// a pool that grows on demand (one legend entry per quantity). Past
// kMaxRuns runs in the window, the oldest are joined into one line: they are
// about to leave the window, and the chart's cost stays bounded.

#include <QChartView>
#include <QList>
#include <QPen>
#include <QPointF>
#include <QString>
#include <vector>

#include "lapsurgie/teleop/types.hpp"
#include "plot_window.hpp"

class QChart;
class QLineSeries;
class QValueAxis;

namespace lapsurgie::ui::detail {

/// One quantity drawn as several lines (one per run) that look like one.
class RunSeries {
 public:
  RunSeries(QChart& chart, QValueAxis& x_axis, QValueAxis& y_axis, QString name, QPen pen,
            QString object_name);
  /// One QXYSeries::replace per line; lines past the runs are emptied.
  void show(const std::vector<QList<QPointF>>& runs);
  [[nodiscard]] int point_count() const;

 private:
  QLineSeries* add_line();

  QChart& chart_;
  QValueAxis& x_axis_;
  QValueAxis& y_axis_;
  QString name_;
  QPen pen_;
  QString object_name_;
  std::vector<QLineSeries*> lines_;  ///< owned by the chart
};

class ArmChart : public QChartView {
  Q_OBJECT

 public:
  static constexpr std::size_t kMaxRuns = 32;

  /// `theta_max` in rad (the arm's instrument profile), `warning_band_deg` in degrees.
  ArmChart(teleop::Arm arm, double theta_max, double warning_band_deg, double span,
           QWidget* parent = nullptr);

  void set_warning_band(double deg);
  /// Redraws from the window (x relative to its newest time).
  void show_window(const PlotWindow& window);
  [[nodiscard]] int theta1_point_count() const { return theta1_.point_count(); }

 private:
  QLineSeries* add_level_line(const QString& name, const QPen& pen, const QString& object_name);
  void set_level(QLineSeries& line, double deg);
  void update_theta_range();
  void update_insertion_range(double min_mm, double max_mm);

  teleop::Arm arm_;
  double theta_max_deg_;
  double warning_band_deg_;
  double span_;
  QChart* chart_;
  QValueAxis* x_axis_;
  QValueAxis* theta_axis_;
  QValueAxis* insertion_axis_;
  RunSeries theta1_;
  RunSeries theta2_;
  RunSeries insertion_;
  QLineSeries* limit_upper_;
  QLineSeries* limit_lower_;
  QLineSeries* warning_upper_;
  QLineSeries* warning_lower_;
};

}  // namespace lapsurgie::ui::detail
