#include "plot_arm_chart.hpp"

#include <QChart>
#include <QEvent>
#include <QFontMetricsF>
#include <QGraphicsLayout>
#include <QLegend>
#include <QLineSeries>
#include <QLocale>
#include <QMouseEvent>
#include <QValueAxis>
#include <QtMath>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "plot_style.hpp"

namespace lapsurgie::ui::detail {
namespace {

using namespace plot_style;  // NOLINT(google-build-using-namespace): the charts' shared look

constexpr double kThetaHeadroom = 1.15;     ///< y range at least this far beyond the outer level
constexpr double kMaxThetaHeadroom = 1.5;   ///< and at most this far (a squeezed chart hides the labels)
constexpr int kMaxRefits = 3;               ///< layouts that fitting may cause before it settles
constexpr double kFineThetaStep = 15.0;  ///< °, θ ticks where they fit
constexpr double kDefaultInsertionMaxMm = 200.0;
constexpr std::array<double, 3> kTimeSteps{2.0, 5.0, 10.0};              ///< s, finest first
constexpr std::array<double, 4> kInsertionSteps{20.0, 50.0, 100.0, 200.0};  ///< mm, finest first
constexpr qreal kMarginEm = 0.3;       ///< chart edge → axes, in font heights
constexpr qreal kLevelLabelGap = 2.0;  ///< px between a level label and the plot area's edge
// QtCharts elides an axis label longer than its axis's length over the tick
// count, less 4 px of padding on each side; the axis is at least as long as
// the plot area is high (wide) plus what lies above (left of) it. Readable
// also means neighbouring labels 2 × 4 px apart; 2 px more for QtCharts' text margins.
constexpr qreal kAxisLabelPadding = 4.0;
constexpr qreal kAxisLabelSlack = 2.0;

/// Whether labels `extent` px long along the axis fit `count` ticks `spacing` px
/// apart on an axis at least `axis_length` px long.
bool labels_fit(qreal spacing, double count, qreal axis_length, qreal extent) {
  return spacing - 2.0 * kAxisLabelPadding >= extent &&
         axis_length / count - 2.0 * kAxisLabelPadding - kAxisLabelSlack >= extent;
}

void set_interval(QValueAxis& axis, double interval) {
  if (axis.tickInterval() != interval) axis.setTickInterval(interval);
}

QString arm_title(teleop::Arm arm) {
  return arm == teleop::Arm::left ? QStringLiteral("Left arm") : QStringLiteral("Right arm");
}

}  // namespace

// ---- RunSeries -------------------------------------------------------------------

RunSeries::RunSeries(QChart& chart, QValueAxis& x_axis, QValueAxis& y_axis, QString name, QPen pen,
                     QString object_name)
    : chart_(chart), x_axis_(x_axis), y_axis_(y_axis), name_(std::move(name)), pen_(std::move(pen)),
      object_name_(std::move(object_name)) {
  add_line();  // the one that is always there, even before data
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
      // Short titles: a vertical title longer than the plot area is elided.
      x_axis_(add_axis(*chart_, Qt::AlignBottom, tr("t (s)"))),
      theta_axis_(add_axis(*chart_, Qt::AlignLeft, tr("θ (°)"))),
      insertion_axis_(add_axis(*chart_, Qt::AlignRight, tr("ins. (mm)"))),
      theta1_(*chart_, *x_axis_, *theta_axis_, tr("θ1"), line_pen(kTheta1Colour, 1),
              QStringLiteral("%1.theta1").arg(arm_key(arm))),
      theta2_(*chart_, *x_axis_, *theta_axis_, tr("θ2"), line_pen(kTheta2Colour, 1),
              QStringLiteral("%1.theta2").arg(arm_key(arm))),
      insertion_(*chart_, *x_axis_, *insertion_axis_, tr("insertion"),
                 line_pen(kInsertionColour, 1), QStringLiteral("%1.insertion").arg(arm_key(arm))),
      limit_upper_(add_level_line(QStringLiteral("%1.limit.upper").arg(arm_key(arm)),
                                  tr("limit ±%1°").arg(theta_max_deg_, 0, 'f', 0),
                                  line_pen(kLimitColour, 1, Qt::DashLine))),
      limit_lower_(add_level_line(QStringLiteral("%1.limit.lower").arg(arm_key(arm)), QString(),
                                  line_pen(kLimitColour, 1, Qt::DashLine))),
      warning_upper_(add_level_line(QStringLiteral("%1.warning.upper").arg(arm_key(arm)), QString(),
                                    line_pen(kWarningColour, 1, Qt::DotLine))),
      warning_lower_(add_level_line(QStringLiteral("%1.warning.lower").arg(arm_key(arm)), QString(),
                                    line_pen(kWarningColour, 1, Qt::DotLine))),
      labels_(*chart_, arm_key(arm), arm_title(arm),
              {{tr("θ1"), line_pen(kTheta1Colour, 1)},
               {tr("θ2"), line_pen(kTheta2Colour, 1)},
               {tr("insertion"), line_pen(kInsertionColour, 1)}}),
      hover_(*chart_, theta1_.first_line(), arm_key(arm)) {
  setObjectName(QStringLiteral("plots.%1").arg(arm_key(arm)));
  chart_->setAnimationOptions(QChart::NoAnimation);
  // Its own title and legend would take two rows of height: drawn by labels_.
  chart_->legend()->hide();
  chart_->setBackgroundRoundness(0);
  chart_->layout()->setContentsMargins(0, 0, 0, 0);
  level_labels_ = {labels_.add_level(*limit_upper_, QStringLiteral("limit.upper"), kLimitTextColour),
                   labels_.add_level(*limit_lower_, QStringLiteral("limit.lower"), kLimitTextColour),
                   labels_.add_level(*warning_upper_, QStringLiteral("warning.upper"), kWarningTextColour),
                   labels_.add_level(*warning_lower_, QStringLiteral("warning.lower"), kWarningTextColour)};
  x_axis_->setRange(-span_, 0.0);
  for (QValueAxis* axis : {x_axis_, theta_axis_, insertion_axis_}) {
    axis->setLabelFormat(QStringLiteral("%.0f"));
    axis->setTickType(QValueAxis::TicksDynamic);
    axis->setTickAnchor(0.0);
  }
  set_interval(*x_axis_, kTimeSteps.front());
  set_interval(*theta_axis_, kFineThetaStep);
  set_interval(*insertion_axis_, kInsertionSteps.front());
  insertion_axis_->setGridLineVisible(false);  // the θ grid is the one to read
  insertion_axis_->setRange(0.0, kDefaultInsertionMaxMm);
  set_level(*limit_upper_, theta_max_deg_);
  set_level(*limit_lower_, -theta_max_deg_);
  hover_.set_locale(locale());
  setChart(chart_);
  // Hover without a button pressed.
  viewport()->setMouseTracking(true);
  connect(chart_, &QChart::plotAreaChanged, this, [this] { fit_to_plot_area(); });
  set_warning_band(warning_band_deg);
  apply_font();
}

QSize ArmChart::sizeHint() const {
  // In font heights, so that it grows with the DPI like the text in it.
  const int em = fontMetrics().height();
  return {30 * em, 20 * em};
}

QSize ArmChart::minimumSizeHint() const {
  const int em = fontMetrics().height();
  return {19 * em, 13 * em};
}

QLineSeries* ArmChart::add_level_line(const QString& object_name, const QString& name, const QPen& pen) {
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
  fit_to_plot_area();
}

void ArmChart::apply_font() {
  const QFont font = this->font();
  for (QValueAxis* axis : {x_axis_, theta_axis_, insertion_axis_}) {
    axis->setLabelsFont(font);
    axis->setTitleFont(font);
  }
  labels_.set_font(font);
  hover_.set_font(font);
  const int pad = static_cast<int>(std::ceil(fontMetrics().height() * kMarginEm));
  chart_->setMargins(QMargins(pad, static_cast<int>(std::ceil(labels_.top_row_height())), pad, pad));
  updateGeometry();
  fit_to_plot_area();
}

void ArmChart::changeEvent(QEvent* event) {
  QChartView::changeEvent(event);
  if (event->type() == QEvent::FontChange) apply_font();
  if (event->type() == QEvent::LocaleChange) {
    hover_.set_locale(locale());
    place_level_labels();
  }
}

void ArmChart::mouseMoveEvent(QMouseEvent* event) {
  hover_.move_to(chart_->mapFromScene(mapToScene(event->position().toPoint())));
  QChartView::mouseMoveEvent(event);
}

bool ArmChart::viewportEvent(QEvent* event) {
  if (event->type() == QEvent::Leave) hover_.leave();
  return QChartView::viewportEvent(event);
}

void ArmChart::fit_to_plot_area() {
  // A new range lays the chart out at once and emits plotAreaChanged inside
  // setRange: fit again after, not inside (a few times at most: the choices
  // depend on the plot area's size only, which they barely change).
  if (fitting_) {
    refit_ = true;
    return;
  }
  fitting_ = true;
  int fits = 0;
  do {
    refit_ = false;
    fit_once();
  } while (refit_ && ++fits < kMaxRefits);
  fitting_ = false;
}

void ArmChart::fit_once() {
  const QRectF plot = chart_->plotArea();
  if (plot.width() > 0.0 && plot.height() > 0.0) {
    // x: the widest label is the oldest time, "-10".
    const qreal widest = QFontMetricsF(x_axis_->labelsFont()).horizontalAdvance(QString::number(-span_, 'f', 0));
    double step = kTimeSteps.back();
    for (double candidate : kTimeSteps) {
      const double count = std::floor(span_ / candidate + 1e-9) + 1.0;
      if (labels_fit(plot.width() * candidate / span_, count, plot.width(), widest)) {
        step = candidate;
        break;
      }
    }
    set_interval(*x_axis_, step);
    fit_theta_axis(plot);
    fit_insertion_axis(plot);
  }
  place_level_labels();
  hover_.refresh();
}

void ArmChart::fit_theta_axis(const QRectF& plot) {
  const qreal plot_height = plot.height();
  // Beyond the outer level line, room for its label: (R − outer)·h / 2R ≥ room.
  const double outer = std::max(theta_max_deg_, warning_band_deg_);
  const qreal room = labels_.level_label_height() + kLevelLabelGap;
  const double wanted = plot_height > 2.0 * room ? outer * plot_height / (plot_height - 2.0 * room)
                                                : outer * kMaxThetaHeadroom;
  const double extent = std::clamp(wanted, outer * kThetaHeadroom, outer * kMaxThetaHeadroom);
  const double rounded = std::ceil(extent / 5.0) * 5.0;  // whole ticks at 5° steps
  if (rounded != theta_axis_->max() || -rounded != theta_axis_->min()) theta_axis_->setRange(-rounded, rounded);
  // Ticks every 15° where they fit, else only 0 and ±the limit.
  const qreal label_height = QFontMetricsF(theta_axis_->labelsFont()).height();
  const double fine_count = 2.0 * std::floor(rounded / kFineThetaStep) + 1.0;
  set_interval(*theta_axis_, labels_fit(plot_height * kFineThetaStep / (2.0 * rounded), fine_count, plot.bottom(),
                                        label_height)
                                 ? kFineThetaStep
                                 : std::max(kFineThetaStep, std::round(theta_max_deg_)));
}

ArmChart::InsertionTicks ArmChart::insertion_ticks(const QRectF& plot) const {
  const qreal label_height = QFontMetricsF(insertion_axis_->labelsFont()).height();
  InsertionTicks ticks{0.0, kDefaultInsertionMaxMm, kInsertionSteps.back()};
  for (double candidate : kInsertionSteps) {
    ticks.step = candidate;
    if (insertion_extent_mm_) {
      // A margin so that a steady depth is not drawn on the chart's edge.
      const double margin = candidate / 4.0;
      ticks.low = std::floor((insertion_extent_mm_->first - margin) / candidate) * candidate;
      ticks.high = std::ceil((insertion_extent_mm_->second + margin) / candidate) * candidate;
    }
    const double range = ticks.high - ticks.low;
    if (labels_fit(plot.height() * candidate / range, std::floor(range / candidate + 1e-9) + 1.0, plot.bottom(),
                   label_height)) {
      break;
    }
  }
  return ticks;
}

bool ArmChart::shows(const InsertionTicks& ticks) const {
  return ticks.low == insertion_axis_->min() && ticks.high == insertion_axis_->max() &&
         ticks.step == insertion_axis_->tickInterval();
}

void ArmChart::fit_insertion_axis(const QRectF& plot) {
  const InsertionTicks ticks = insertion_ticks(plot);
  set_interval(*insertion_axis_, ticks.step);
  // Only on change: a new range lays the chart out again.
  if (ticks.low != insertion_axis_->min() || ticks.high != insertion_axis_->max()) {
    insertion_axis_->setRange(ticks.low, ticks.high);
  }
}

void ArmChart::place_level_labels() {
  // The outer line's label beyond it, the inner one's towards 0: they never overlap.
  using Side = ChartLabels::Side;
  const bool limit_outer = theta_max_deg_ >= warning_band_deg_;
  const Side outer_up = limit_outer ? Side::above : Side::below;
  const Side inner_up = limit_outer ? Side::below : Side::above;
  const auto flip = [](Side side) { return side == Side::above ? Side::below : Side::above; };
  const QLocale locale = this->locale();
  const auto text = [&](double deg, const QString& what) {
    return QStringLiteral("%1° %2").arg(locale.toString(deg, 'g', 3), what);
  };
  labels_.set_level(level_labels_[0], text(theta_max_deg_, tr("limit")), theta_max_deg_, outer_up);
  labels_.set_level(level_labels_[1], text(-theta_max_deg_, tr("limit")), -theta_max_deg_, flip(outer_up));
  labels_.set_level(level_labels_[2], text(warning_band_deg_, tr("warn")), warning_band_deg_, inner_up);
  labels_.set_level(level_labels_[3], text(-warning_band_deg_, tr("warn")), -warning_band_deg_, flip(inner_up));
  labels_.place();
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
  if (min_mm <= max_mm) {
    insertion_extent_mm_ = std::pair{min_mm, max_mm};
    // Through fit_to_plot_area, as a new range lays the chart out; rarely needed.
    if (!shows(insertion_ticks(chart_->plotArea()))) fit_to_plot_area();
  }
  // The values under the mouse: nearer than two buckets, the arm published there (a gap is wider).
  hover_.set_data(std::move(segments), now, 2.0 * window.bucket_width());
}

}  // namespace lapsurgie::ui::detail
