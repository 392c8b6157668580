#pragma once
// The live chart of one arm: θ1 and θ2 in degrees over the last seconds
// (x: seconds relative to now, −span…0), the instrument's limit at ±θmax
// (red, dashed) and the warning band (amber, dotted), each labelled with its
// value, insertion depth in mm on a second y axis at the right. It only draws
// what a PlotWindow holds; hovering shows the values at the cursor.
//
// Readable at any size down to its minimum: tick steps, the θ range's headroom
// (room for the level labels) and the insertion step follow the plot area's
// size and the font, so QtCharts never elides a tick label or an axis title;
// the arm's name and the legend share one row above the plot area
// (plot_labels.hpp). Fonts are the widget's (they scale with the DPI).
//
// Gaps (cycles where the arm published nothing): QLineSeries cannot break a
// line at NaN, so each run of consecutive points is its own QLineSeries, from
// a pool that grows on demand. Past kMaxRuns runs in the window, the oldest
// are joined into one line: they are about to leave the window, and the
// chart's cost stays bounded.

#include <QChartView>
#include <QList>
#include <QPen>
#include <QPointF>
#include <QString>
#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "lapsurgie/teleop/types.hpp"
#include "plot_hover.hpp"
#include "plot_labels.hpp"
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
  /// The line that always exists (mapping positions to values).
  [[nodiscard]] QLineSeries& first_line() const { return *lines_.front(); }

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

  [[nodiscard]] QSize sizeHint() const override;
  [[nodiscard]] QSize minimumSizeHint() const override;

 protected:
  void mouseMoveEvent(QMouseEvent* event) override;
  bool viewportEvent(QEvent* event) override;
  void changeEvent(QEvent* event) override;

 private:
  QLineSeries* add_level_line(const QString& object_name, const QString& name, const QPen& pen);
  void set_level(QLineSeries& line, double deg);
  void apply_font();
  /// Tick steps and ranges for the current plot area, then the labels.
  void fit_to_plot_area();
  void fit_once();
  void fit_theta_axis(const QRectF& plot);
  struct InsertionTicks {
    double low;
    double high;
    double step;
  };
  /// The finest step whose labels fit, and the data's range rounded to it.
  [[nodiscard]] InsertionTicks insertion_ticks(const QRectF& plot) const;
  [[nodiscard]] bool shows(const InsertionTicks& ticks) const;
  void fit_insertion_axis(const QRectF& plot);
  void place_level_labels();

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
  std::optional<std::pair<double, double>> insertion_extent_mm_;  ///< of the drawn data
  bool fitting_ = false;  ///< inside fit_to_plot_area (its setRange lays out the chart)
  bool refit_ = false;    ///< the plot area changed meanwhile
  ChartLabels labels_;
  ChartHover hover_;
  std::array<int, 4> level_labels_{};  ///< limit upper/lower, warning upper/lower
};

}  // namespace lapsurgie::ui::detail
