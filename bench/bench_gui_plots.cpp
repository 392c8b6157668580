// The GUI thread's cost of the live θ plots: a shown PlotsPanel fed by a
// SessionPump at 30 Hz from a ring that a producer thread fills at 1 kHz with
// moving θ values (both arms, a 200 ms publishing gap every 3 s), as the
// console runs it. Prints the GUI thread's CPU time over wall time (% of one
// core, painting included) and the time of appendTelemetry per batch.
//
//   bench_gui_plots [seconds = 20]      (offscreen unless QT_QPA_PLATFORM is set)
#include <QApplication>
#include <QTimer>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "lapsurgie/devices/console_control.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/plots_panel.hpp"
#include "lapsurgie/ui/session_pump.hpp"

namespace {

using namespace lapsurgie;

// Only the telemetry side of a session; the actions go nowhere.
class BenchControl final : public devices::ConsoleControl {
 public:
  BenchControl() : ring_(std::make_unique<teleop::TeleopLoopThread::Telemetry>()) {}
  void push(const teleop::TelemetryRecord& record) { ring_->push(record); }

  void request_engage(teleop::Arm, bool) override {}
  void acknowledge() override {}
  Expected<bool> set_scale(double) override { return true; }
  void set_absolute_orientation(bool) override {}
  void set_keyboard_pedals(const teleop::Pedals&) override {}
  void frame_presented() override {}
  void report_internal_error(const std::string&) override {}
  [[nodiscard]] bool keyboard_pedals_count() const override { return true; }
  void set_rcm_calibration(teleop::Arm, const teleop::RcmCalibration&) override {}
  void set_base_T_cam(const Eigen::Isometry3d&) override {}
  void poll(const std::function<void(const teleop::Event&)>&) override {}
  [[nodiscard]] const teleop::TeleopLoopThread::Telemetry& telemetry() const override { return *ring_; }
  [[nodiscard]] devices::LinkStatus link_status() const override { return {}; }
  [[nodiscard]] const teleop::TeleopConfig& config() const override { return teleop::default_config(); }
  [[nodiscard]] std::optional<devices::TimedBridgeState> bridge_state() const override { return std::nullopt; }
  void request_bridge(const std::string&) override {}

 private:
  std::unique_ptr<teleop::TeleopLoopThread::Telemetry> ring_;
};

teleop::TelemetryRecord moving_record(std::uint64_t cycle, double t) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  teleop::TelemetryRecord record;
  record.t = t;
  record.cycle = cycle;
  const bool in_gap = std::fmod(t, 3.0) > 2.8;
  for (teleop::Arm arm : teleop::kArms) {
    const double phase = arm == teleop::Arm::left ? 0.0 : 1.0;
    teleop::ArmTelemetry& out = record.arms[teleop::index_of(arm)];
    out.published = !in_gap;
    out.theta1 = 0.75 * std::sin(kTwoPi * 0.4 * t + phase);  // rad, up to 43°
    out.theta2 = 0.6 * std::sin(kTwoPi * 1.3 * t + phase) + 0.05 * std::sin(kTwoPi * 37.0 * t);
    out.insertion = 0.12 + 0.03 * std::sin(kTwoPi * 0.2 * t);
  }
  return record;
}

double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + static_cast<double>(now.tv_nsec) * 1e-9;
}

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::lround(fraction * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank), values.end());
  return values[rank];
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::stod(argv[1]) : 20.0;
  if (!(seconds > 0.0)) {
    std::fprintf(stderr, "usage: %s [seconds > 0]\n", argv[0]);
    return 2;
  }
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);

  BenchControl control;
  ui::PlotsPanel panel(control.config(), 40.0);
  panel.resize(1000, 800);
  panel.show();
  ui::SessionPump pump(control);

  std::vector<double> append_seconds;
  std::size_t records = 0;
  QObject::connect(&pump, &ui::SessionPump::telemetryArrived, &panel, [&](const ui::TelemetryBatch& batch) {
    const auto start = std::chrono::steady_clock::now();
    panel.appendTelemetry(batch);
    append_seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    records += batch.records.size();
  });

  std::atomic<bool> stop{false};
  std::thread producer([&] {
    const auto start = std::chrono::steady_clock::now();
    for (std::uint64_t cycle = 0; !stop.load(std::memory_order_relaxed); ++cycle) {
      std::this_thread::sleep_until(start + std::chrono::microseconds(1000 * cycle));
      control.push(moving_record(cycle, static_cast<double>(cycle) * 1e-3));
    }
  });

  const double cpu_start = thread_cpu_seconds();
  const auto wall_start = std::chrono::steady_clock::now();
  pump.start(ui::SessionPump::kMaxRateHz);
  QTimer::singleShot(static_cast<int>(std::lround(seconds * 1000.0)), &app, &QCoreApplication::quit);
  app.exec();
  const double cpu = thread_cpu_seconds() - cpu_start;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  pump.stop();
  stop = true;
  producer.join();

  std::printf("bench_gui_plots: %.1f s wall, %zu batches, %zu records (%.1f per batch), %d θ1 points per arm\n",
              wall, append_seconds.size(), records,
              append_seconds.empty() ? 0.0 : static_cast<double>(records) / static_cast<double>(append_seconds.size()),
              panel.pointCount(teleop::Arm::left));
  std::printf("GUI thread CPU: %.1f %% of one core (%.2f s CPU / %.2f s wall, painting included)\n",
              100.0 * cpu / wall, cpu, wall);
  std::printf("appendTelemetry per batch: median %.3f ms, p99 %.3f ms, max %.3f ms\n",
              1e3 * percentile(append_seconds, 0.5), 1e3 * percentile(append_seconds, 0.99),
              1e3 * percentile(append_seconds, 1.0));
  return 0;
}
