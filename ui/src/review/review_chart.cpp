#include "review_chart.hpp"

#include <QChart>
#include <QEvent>
#include <QFontMetrics>
#include <QGraphicsLayout>
#include <QLegend>
#include <QLineSeries>
#include <QMouseEvent>
#include <QValueAxis>
#include <QtMath>
#include <algorithm>
#include <cmath>
#include <limits>

#include "../plot_style.hpp"
#include "../plot_window.hpp"

namespace lapsurgie::ui::review {

namespace {

// The live plots' colours, pens and axes (plot_style.hpp): one look for both.
using namespace plot_style;  // NOLINT(google-build-using-namespace)
const QColor kCursorColour{0x20, 0x20, 0x20};
constexpr double kThetaHeadroom = 1.25;
constexpr double kMaxBuckets = 3000.0;
constexpr std::size_t kChunk = 2048;  // records copied per PlotWindow::append

QString arm_title(teleop::Arm arm) {
  return arm == teleop::Arm::left ? QObject::tr("Left arm") : QObject::tr("Right arm");
}

/// A tick step giving ≤ ~8 ticks over `span`.
double nice_step(double span) {
  for (double step :
       {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0, 1200.0, 1800.0, 3600.0}) {
    if (span / step <= 8.0) return step;
  }
  return 7200.0;
}

}  // namespace

ReviewChart::ReviewChart(teleop::Arm arm, double theta_max_rad, double warning_deg, QWidget* parent)
    : QChartView(parent),
      arm_(arm),
      theta_max_deg_(qRadiansToDegrees(theta_max_rad)),
      warning_deg_(warning_deg),
      chart_(new QChart),
      x_axis_(add_axis(*chart_, Qt::AlignBottom, tr("t (s)"))),
      theta_axis_(add_axis(*chart_, Qt::AlignLeft, tr("θ (°)"))),
      insertion_axis_(add_axis(*chart_, Qt::AlignRight, tr("ins. (mm)"))),
      theta1_(*chart_, *x_axis_, *theta_axis_, tr("θ1"), line_pen(kTheta1Colour, 1),
              QStringLiteral("review.%1.theta1").arg(arm_key(arm))),
      theta2_(*chart_, *x_axis_, *theta_axis_, tr("θ2"), line_pen(kTheta2Colour, 1),
              QStringLiteral("review.%1.theta2").arg(arm_key(arm))),
      insertion_(*chart_, *x_axis_, *insertion_axis_, tr("insertion"), line_pen(kInsertionColour, 1),
                 QStringLiteral("review.%1.insertion").arg(arm_key(arm))),
      limit_upper_(add_level_line(QStringLiteral("review.%1.limit.upper").arg(arm_key(arm)),
                                  line_pen(kLimitColour, 1, Qt::DashLine))),
      limit_lower_(add_level_line(QStringLiteral("review.%1.limit.lower").arg(arm_key(arm)),
                                  line_pen(kLimitColour, 1, Qt::DashLine))),
      warning_upper_(add_level_line(QStringLiteral("review.%1.warning.upper").arg(arm_key(arm)),
                                    line_pen(kWarningColour, 1, Qt::DotLine))),
      warning_lower_(add_level_line(QStringLiteral("review.%1.warning.lower").arg(arm_key(arm)),
                                    line_pen(kWarningColour, 1, Qt::DotLine))),
      cursor_(add_level_line(QStringLiteral("review.%1.cursor").arg(arm_key(arm)), line_pen(kCursorColour, 2))),
      labels_(*chart_, QStringLiteral("review.%1").arg(arm_key(arm)), arm_title(arm),
              {{tr("θ1"), line_pen(kTheta1Colour, 1)},
               {tr("θ2"), line_pen(kTheta2Colour, 1)},
               {tr("insertion"), line_pen(kInsertionColour, 1)}}) {
  setObjectName(QStringLiteral("review.%1").arg(arm_key(arm)));
  chart_->setAnimationOptions(QChart::NoAnimation);
  chart_->legend()->hide();  // labels_ draws title and legend in one row
  chart_->setBackgroundRoundness(0);
  chart_->layout()->setContentsMargins(0, 0, 0, 0);
  level_labels_ = {labels_.add_level(*limit_upper_, QStringLiteral("limit.upper"), kLimitTextColour),
                   labels_.add_level(*limit_lower_, QStringLiteral("limit.lower"), kLimitTextColour),
                   labels_.add_level(*warning_upper_, QStringLiteral("warning.upper"), kWarningTextColour),
                   labels_.add_level(*warning_lower_, QStringLiteral("warning.lower"), kWarningTextColour)};
  for (QValueAxis* axis : {x_axis_, theta_axis_, insertion_axis_}) {
    axis->setTickType(QValueAxis::TicksDynamic);
    axis->setTickAnchor(0.0);
    axis->setLabelFormat(QStringLiteral("%.0f"));
  }
  const double outer = std::max(theta_max_deg_, warning_deg_);
  const double extent = std::ceil(outer * kThetaHeadroom / 5.0) * 5.0;
  theta_axis_->setRange(-extent, extent);
  theta_axis_->setTickInterval(15.0);
  insertion_axis_->setGridLineVisible(false);
  insertion_axis_->setRange(0.0, 200.0);
  insertion_axis_->setTickInterval(50.0);
  setChart(chart_);
  setRenderHint(QPainter::Antialiasing, false);
  connect(chart_, &QChart::plotAreaChanged, this, [this] { place_labels(); });
  set_range(0.0, duration_s_);
  set_levels();
  apply_font();
}

QSize ReviewChart::sizeHint() const {
  const int em = fontMetrics().height();
  return {36 * em, 16 * em};
}

QSize ReviewChart::minimumSizeHint() const {
  const int em = fontMetrics().height();
  return {20 * em, 11 * em};
}

QLineSeries* ReviewChart::add_level_line(const QString& object_name, const QPen& pen) {
  auto* line = new QLineSeries;
  line->setPen(pen);
  line->setObjectName(object_name);
  chart_->addSeries(line);
  line->attachAxis(x_axis_);
  line->attachAxis(theta_axis_);
  return line;
}

void ReviewChart::set_levels() {
  const auto level = [this](QLineSeries& line, double deg) {
    line.replace(QList<QPointF>{{0.0, deg}, {duration_s_, deg}});
  };
  level(*limit_upper_, theta_max_deg_);
  level(*limit_lower_, -theta_max_deg_);
  level(*warning_upper_, warning_deg_);
  level(*warning_lower_, -warning_deg_);
  place_labels();
}

void ReviewChart::apply_font() {
  const QFont font = this->font();
  for (QValueAxis* axis : {x_axis_, theta_axis_, insertion_axis_}) {
    axis->setLabelsFont(font);
    axis->setTitleFont(font);
  }
  labels_.set_font(font);
  const int pad = static_cast<int>(std::ceil(fontMetrics().height() * 0.3));
  chart_->setMargins(QMargins(pad, static_cast<int>(std::ceil(labels_.top_row_height())), pad, pad));
  place_labels();
}

void ReviewChart::changeEvent(QEvent* event) {
  QChartView::changeEvent(event);
  if (event->type() == QEvent::FontChange) apply_font();
}

void ReviewChart::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) click_at(event->position().toPoint());
  QChartView::mousePressEvent(event);
}

void ReviewChart::mouseMoveEvent(QMouseEvent* event) {
  if (event->buttons() & Qt::LeftButton) click_at(event->position().toPoint());
  QChartView::mouseMoveEvent(event);
}

void ReviewChart::click_at(QPoint position) {
  const QPointF in_chart = chart_->mapFromScene(mapToScene(position));
  if (!chart_->plotArea().contains(in_chart)) return;
  emit timeClicked(chart_->mapToValue(in_chart, cursor_).x());
}

void ReviewChart::place_labels() {
  using Side = ui::detail::ChartLabels::Side;
  const bool limit_outer = theta_max_deg_ >= warning_deg_;
  const Side outer = limit_outer ? Side::above : Side::below;
  const Side inner = limit_outer ? Side::below : Side::above;
  const auto flip = [](Side side) { return side == Side::above ? Side::below : Side::above; };
  const QLocale locale = this->locale();
  const auto text = [&](double deg, const QString& what) {
    return QStringLiteral("%1° %2").arg(locale.toString(deg, 'g', 3), what);
  };
  labels_.set_level(level_labels_[0], text(theta_max_deg_, tr("limit")), theta_max_deg_, outer);
  labels_.set_level(level_labels_[1], text(-theta_max_deg_, tr("limit")), -theta_max_deg_, flip(outer));
  labels_.set_level(level_labels_[2], text(warning_deg_, tr("warn")), warning_deg_, inner);
  labels_.set_level(level_labels_[3], text(-warning_deg_, tr("warn")), -warning_deg_, flip(inner));
  labels_.place();
}

void ReviewChart::set_data(const devices::recording::Recording& recording) {
  const std::int64_t start = recording.start_wall_ns();
  duration_s_ = std::max(1e-3, static_cast<double>(recording.end_wall_ns() - start) * 1e-9);
  const double bucket = std::max(ui::detail::PlotWindow::kDefaultBucket, duration_s_ / kMaxBuckets);
  ui::detail::PlotWindow window(duration_s_ + 2.0 * bucket, bucket);
  // PlotWindow buckets by the record's t: here the time since the start.
  // Only t and the arms are copied: PlotWindow reads nothing else (the cycle inputs are large).
  std::vector<teleop::TelemetryRecord> chunk(kChunk);
  for (std::size_t first = 0; first < recording.cycles.size(); first += kChunk) {
    const std::size_t count = std::min(kChunk, recording.cycles.size() - first);
    chunk.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const auto& cycle = recording.cycles[first + i];
      chunk[i].t = static_cast<double>(cycle.wall_ns - start) * 1e-9;
      chunk[i].arms = cycle.record.arms;
    }
    window.append(chunk);
  }
  const auto segments = window.segments(arm_);
  std::vector<QList<QPointF>> theta1(segments.size()), theta2(segments.size()), insertion(segments.size());
  double min_mm = std::numeric_limits<double>::infinity();
  double max_mm = -min_mm;
  for (std::size_t run = 0; run < segments.size(); ++run) {
    for (const auto& point : segments[run]) {
      const double mm = point.value.insertion * 1000.0;
      theta1[run].append({point.t, qRadiansToDegrees(point.value.theta1)});
      theta2[run].append({point.t, qRadiansToDegrees(point.value.theta2)});
      insertion[run].append({point.t, mm});
      min_mm = std::min(min_mm, mm);
      max_mm = std::max(max_mm, mm);
    }
  }
  theta1_.show(theta1);
  theta2_.show(theta2);
  insertion_.show(insertion);
  if (min_mm <= max_mm) {
    const double step = nice_step(std::max(10.0, max_mm - min_mm) * 2.0);
    insertion_axis_->setTickInterval(step);
    insertion_axis_->setRange(std::floor((min_mm - step / 4.0) / step) * step,
                              std::ceil((max_mm + step / 4.0) / step) * step);
  }
  set_levels();
  set_range(0.0, duration_s_);
}

void ReviewChart::set_range(double from_s, double to_s) {
  if (!(to_s > from_s)) to_s = from_s + 1e-3;
  x_axis_->setTickInterval(nice_step(to_s - from_s));
  x_axis_->setLabelFormat(to_s - from_s < 2.0 ? QStringLiteral("%.1f") : QStringLiteral("%.0f"));
  x_axis_->setRange(from_s, to_s);
  place_labels();
}

void ReviewChart::set_cursor(double t_s) {
  cursor_->replace(QList<QPointF>{{t_s, theta_axis_->min()}, {t_s, theta_axis_->max()}});
}

double ReviewChart::cursor_time() const {
  return cursor_->count() > 0 ? cursor_->at(0).x() : std::numeric_limits<double>::quiet_NaN();
}

std::pair<double, double> ReviewChart::range() const { return {x_axis_->min(), x_axis_->max()}; }

}  // namespace lapsurgie::ui::review
