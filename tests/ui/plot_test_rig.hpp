#pragma once
// The plots tests' rig: a session's RecordingControl, its SessionPump and a
// PlotsPanel wired as the console wires them, fed 1 kHz records in 30 Hz
// batches; and lookups of the charts' series by object name.
#include <QChart>
#include <QChartView>
#include <QLineSeries>
#include <QtMath>
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/plots_panel.hpp"
#include "lapsurgie/ui/session_pump.hpp"
#include "recording_control.hpp"

namespace lapsurgie::gui_test::plots {

using lapsurgie::teleop::Arm;
using lapsurgie::teleop::TelemetryRecord;

constexpr double kLoopPeriod = 0.001;  // 1 kHz
constexpr int kRecordsPerTick = 33;    // 30 Hz ticks
constexpr double kWarningBandDeg = 40.0;
constexpr int kMaxPointsIn10s = 1001;  // 10 s at one point per 10 ms, both ends

struct ArmSample {
  bool published = true;
  double theta1_deg = 0.0;
  double theta2_deg = 0.0;
  double insertion_mm = 100.0;
};
using Generator = std::function<std::array<ArmSample, 2>(double t)>;

inline TelemetryRecord make_record(double t, const std::array<ArmSample, 2>& arms) {
  TelemetryRecord record;
  record.t = t;
  for (Arm arm : lapsurgie::teleop::kArms) {
    const ArmSample& in = arms[lapsurgie::teleop::index_of(arm)];
    auto& out = record.arms[lapsurgie::teleop::index_of(arm)];
    out.published = in.published;
    out.theta1 = qDegreesToRadians(in.theta1_deg);
    out.theta2 = qDegreesToRadians(in.theta2_deg);
    out.insertion = in.insertion_mm / 1000.0;
  }
  return record;
}

inline std::array<ArmSample, 2> steady(double theta1_deg) {
  return {ArmSample{true, theta1_deg, -theta1_deg, 100.0}, ArmSample{true, theta1_deg, 0.0, 80.0}};
}

// The console's wiring: a session's control, its pump and the panel.
struct Rig {
  lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
  lapsurgie::ui::SessionPump pump{control};
  lapsurgie::ui::PlotsPanel panel{control.config(), kWarningBandDeg};
  std::int64_t cycle = 0;

  Rig() {
    QObject::connect(&pump, &lapsurgie::ui::SessionPump::telemetryArrived, &panel,
                     &lapsurgie::ui::PlotsPanel::appendTelemetry);
    panel.show();  // a hidden panel does not draw
  }
  [[nodiscard]] double now() const { return static_cast<double>(cycle) * kLoopPeriod; }

  /// `seconds` of 1 kHz cycles, a pump tick every 33 records.
  void run(double seconds, const Generator& generator) {
    const auto cycles = static_cast<std::int64_t>(std::llround(seconds / kLoopPeriod));
    for (std::int64_t i = 0; i < cycles; ++i, ++cycle) {
      control.push(make_record(now(), generator(now())));
      if ((i + 1) % kRecordsPerTick == 0) pump.pumpOnce();
    }
    pump.pumpOnce();
  }

  [[nodiscard]] QLineSeries* series(const QString& name) const {
    (void)panel.pointCount(lapsurgie::teleop::Arm::left);  // draws what the redraw rate limit held back
    for (QChartView* view : panel.findChildren<QChartView*>()) {
      for (QAbstractSeries* series : view->chart()->series()) {
        if (series->objectName() == name) return qobject_cast<QLineSeries*>(series);
      }
    }
    return nullptr;
  }
  /// Every line of one quantity ("left.theta1", "left.theta1.run1", …).
  [[nodiscard]] std::vector<QLineSeries*> runs(const QString& name) const {
    (void)panel.pointCount(lapsurgie::teleop::Arm::left);  // draws what the redraw rate limit held back
    std::vector<QLineSeries*> found;
    for (QChartView* view : panel.findChildren<QChartView*>()) {
      for (QAbstractSeries* series : view->chart()->series()) {
        if (series->objectName() == name || series->objectName().startsWith(name + QStringLiteral(".run"))) {
          found.push_back(qobject_cast<QLineSeries*>(series));
        }
      }
    }
    return found;
  }
};

inline QList<QPointF> all_points(const std::vector<QLineSeries*>& lines) {
  QList<QPointF> points;
  for (QLineSeries* line : lines) points += line->points();
  return points;
}

/// The panel's two charts, left then right.
inline std::vector<QChartView*> chart_views(const lapsurgie::ui::PlotsPanel& panel) {
  std::vector<QChartView*> views;
  for (const char* name : {"plots.left", "plots.right"}) {
    views.push_back(panel.findChild<QChartView*>(QString::fromLatin1(name)));
  }
  return views;
}

}  // namespace lapsurgie::gui_test::plots
