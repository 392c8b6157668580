#include "plot_arm_chart.hpp"

#include <QChart>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QValueAxis>
#include <QtMath>
#include <algorithm>
#include <cmath>
#include <limits>

namespace lapsurgie::ui::detail {
namespace {

// Colour-blind-safe enough: blue and orange for the angles, and the dash
// patterns tell limit from warning even without colour.
const QColor kTheta1Colour{0x1f, 0x77, 0xb4};
const QColor kTheta2Colour{0xff, 0x7f, 0x0e};
const QColor kInsertionColour{0x7f, 0x7f, 0x7f};
const QColor kLimitColour{0xd6, 0x27, 0x28};
const QColor kWarningColour{0xe6, 0x9f, 0x00};
constexpr double kThetaHeadroom = 1.15;  ///< y range a bit beyond the limit
constexpr double kInsertionStepMm = 20.0;

QPen line_pen(const QColor& colour, qreal width, Qt::PenStyle style = Qt::SolidLine) {
  QPen pen(colour, width, style);
  pen.setCosmetic(true);
  return pen;
}

QValueAxis* add_axis(QChart& chart, Qt::Alignment alignment, const QString& title) {
  auto* axis = new QValueAxis(&chart);
  axis->setTitleText(title);
  chart.addAxis(axis, alignment);
  return axis;
}

QString arm_title(teleop::Arm arm) {
  return arm == teleop::Arm::left ? QStringLiteral("Left arm") : QStringLiteral("Right arm");
}

QString arm_key(teleop::Arm arm) { return QString::fromLatin1(teleop::to_string(arm).data()); }

}  // namespace

// ---- RunSeries -------------------------------------------------------------------

RunSeries::RunSeries(QChart& chart, QValueAxis& x_axis, QValueAxis& y_axis, QString name, QPen pen,
                     QString object_name)
    : chart_(chart), x_axis_(x_axis), y_axis_(y_axis), name_(std::move(name)), pen_(std::move(pen)),
      object_name_(std::move(object_name)) {
  add_line();  // the one with the legend entry, present even before data
}

QLineSeries* RunSeries::add_line() {
  auto* line = new QLineSeries;
  line->setName(name_);
  line->setPen(pen_);
  line->setObjectName(lines_.empty() ? object_name_
                                     : object_name_ + QStringLiteral(".run%1").arg(lines_.size()));
  chart_.addSeries(line);
  line->attachAxis(&x_axis_);
  line->attachAxis(&y_axis_);
  if (!lines_.empty()) {
    for (QLegendMarker* marker : chart_.legend()->markers(line)) marker->setVisible(false);
  }
  lines_.push_back(line);
  return line;
}

void RunSeries::show(const std::vector<QList<QPointF>>& runs) {
  while (lines_.size() < runs.size()) add_line();
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    if (i < runs.size()) {
      lines_[i]->replace(runs[i]);
    } else if (lines_[i]->count() > 0) {
      lines_[i]->clear();
    }
  }
}

int RunSeries::point_count() const {
  int count = 0;
  for (const QLineSeries* line : lines_) count += static_cast<int>(line->count());
  return count;
}

// ---- ArmChart ----------------------------------------------------------------------

ArmChart::ArmChart(teleop::Arm arm, double theta_max, double warning_band_deg, double span,
                   QWidget* parent)
    : QChartView(parent),
      arm_(arm),
      theta_max_deg_(qRadiansToDegrees(theta_max)),
      warning_band_deg_(warning_band_deg),
      span_(span),
      chart_(new QChart),
      x_axis_(add_axis(*chart_, Qt::AlignBottom, tr("s (0 = now)"))),
      theta_axis_(add_axis(*chart_, Qt::AlignLeft, tr("θ (°)"))),
      insertion_axis_(add_axis(*chart_, Qt::AlignRight, tr("insertion (mm)"))),
      theta1_(*chart_, *x_axis_, *theta_axis_, tr("θ1"), line_pen(kTheta1Colour, 1),
              QStringLiteral("%1.theta1").arg(arm_key(arm))),
      theta2_(*chart_, *x_axis_, *theta_axis_, tr("θ2"), line_pen(kTheta2Colour, 1),
              QStringLiteral("%1.theta2").arg(arm_key(arm))),
      insertion_(*chart_, *x_axis_, *insertion_axis_, tr("insertion"),
                 line_pen(kInsertionColour, 1), QStringLiteral("%1.insertion").arg(arm_key(arm))),
      limit_upper_(add_level_line(tr("limit ±%1°").arg(theta_max_deg_, 0, 'f', 0),
                                  line_pen(kLimitColour, 1, Qt::DashLine),
                                  QStringLiteral("%1.limit.upper").arg(arm_key(arm)))),
      limit_lower_(add_level_line(QString(), line_pen(kLimitColour, 1, Qt::DashLine),
                                  QStringLiteral("%1.limit.lower").arg(arm_key(arm)))),
      warning_upper_(add_level_line(QString(), line_pen(kWarningColour, 1, Qt::DotLine),
                                    QStringLiteral("%1.warning.upper").arg(arm_key(arm)))),
      warning_lower_(add_level_line(QString(), line_pen(kWarningColour, 1, Qt::DotLine),
                                    QStringLiteral("%1.warning.lower").arg(arm_key(arm)))) {
  setObjectName(QStringLiteral("plots.%1").arg(arm_key(arm)));
  chart_->setTitle(arm_title(arm));
  chart_->setAnimationOptions(QChart::NoAnimation);
  chart_->legend()->setAlignment(Qt::AlignBottom);
  for (QLineSeries* hidden : {limit_lower_, warning_lower_}) {
    for (QLegendMarker* marker : chart_->legend()->markers(hidden)) marker->setVisible(false);
  }
  x_axis_->setRange(-span_, 0.0);
  x_axis_->setTickCount(static_cast<int>(std::lround(span_ / 2.0)) + 1);
  x_axis_->setLabelFormat(QStringLiteral("%.0f"));
  theta_axis_->setLabelFormat(QStringLiteral("%.0f"));
  theta_axis_->setTickType(QValueAxis::TicksDynamic);  // at 0, ±15°, ±30°, ±45°
  theta_axis_->setTickAnchor(0.0);
  theta_axis_->setTickInterval(15.0);
  insertion_axis_->setLabelFormat(QStringLiteral("%.0f"));
  insertion_axis_->setTickType(QValueAxis::TicksDynamic);
  insertion_axis_->setTickAnchor(0.0);
  insertion_axis_->setTickInterval(kInsertionStepMm);
  insertion_axis_->setGridLineVisible(false);  // the θ grid is the one to read
  insertion_axis_->setRange(0.0, 200.0);
  set_level(*limit_upper_, theta_max_deg_);
  set_level(*limit_lower_, -theta_max_deg_);
  set_warning_band(warning_band_deg);
  setChart(chart_);
  setMinimumSize(320, 220);
}

QLineSeries* ArmChart::add_level_line(const QString& name, const QPen& pen,
                                      const QString& object_name) {
  auto* line = new QLineSeries;
  line->setName(name);
  line->setPen(pen);
  line->setObjectName(object_name);
  chart_->addSeries(line);
  line->attachAxis(x_axis_);
  line->attachAxis(theta_axis_);
  return line;
}

void ArmChart::set_level(QLineSeries& line, double deg) {
  line.replace(QList<QPointF>{{-span_, deg}, {0.0, deg}});
}

void ArmChart::set_warning_band(double deg) {
  warning_band_deg_ = deg;
  warning_upper_->setName(tr("warning ±%1°").arg(deg, 0, 'g', 3));
  set_level(*warning_upper_, deg);
  set_level(*warning_lower_, -deg);
  update_theta_range();
}

void ArmChart::update_theta_range() {
  const double extent = std::max(theta_max_deg_, warning_band_deg_) * kThetaHeadroom;
  const double rounded = std::ceil(extent / 5.0) * 5.0;  // whole ticks at 5° steps
  theta_axis_->setRange(-rounded, rounded);
}

void ArmChart::update_insertion_range(double min_mm, double max_mm) {
  // A margin so that a steady depth is not drawn on the chart's edge.
  const double margin = kInsertionStepMm / 4.0;
  const double low = std::floor((min_mm - margin) / kInsertionStepMm) * kInsertionStepMm;
  const double high = std::ceil((max_mm + margin) / kInsertionStepMm) * kInsertionStepMm;
  // Only on change: a new range lays the chart out again.
  if (low != insertion_axis_->min() || high != insertion_axis_->max()) {
    insertion_axis_->setRange(low, high);
  }
}

void ArmChart::show_window(const PlotWindow& window) {
  const double now = window.newest_time().value_or(0.0);
  std::vector<PlotWindow::Segment> segments = window.segments(arm_);
  if (segments.size() > kMaxRuns) {
    // Join the oldest runs (soon out of the window) so the line count stays bounded.
    const auto joined_end = segments.end() - static_cast<std::ptrdiff_t>(kMaxRuns - 1);
    for (auto it = segments.begin() + 1; it != joined_end; ++it) {
      segments.front().insert(segments.front().end(), it->begin(), it->end());
    }
    segments.erase(segments.begin() + 1, joined_end);
  }
  std::vector<QList<QPointF>> theta1(segments.size());
  std::vector<QList<QPointF>> theta2(segments.size());
  std::vector<QList<QPointF>> insertion(segments.size());
  double min_mm = std::numeric_limits<double>::infinity();
  double max_mm = -std::numeric_limits<double>::infinity();
  for (std::size_t run = 0; run < segments.size(); ++run) {
    const auto size = static_cast<qsizetype>(segments[run].size());
    theta1[run].reserve(size);
    theta2[run].reserve(size);
    insertion[run].reserve(size);
    for (const PlotWindow::TimedPoint& point : segments[run]) {
      const double x = point.t - now;
      const double mm = point.value.insertion * 1000.0;
      theta1[run].append({x, qRadiansToDegrees(point.value.theta1)});
      theta2[run].append({x, qRadiansToDegrees(point.value.theta2)});
      insertion[run].append({x, mm});
      min_mm = std::min(min_mm, mm);
      max_mm = std::max(max_mm, mm);
    }
  }
  theta1_.show(theta1);
  theta2_.show(theta2);
  insertion_.show(insertion);
  if (min_mm <= max_mm) update_insertion_range(min_mm, max_mm);
}

}  // namespace lapsurgie::ui::detail
