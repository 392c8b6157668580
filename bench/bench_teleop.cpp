// Teleoperation benchmarks (issue: teleoperation core):
//   bench_teleop cycle [--cycles N]           compute time of one bimanual cycle
//   bench_teleop loop [--seconds S] [--rate HZ] [--spin-us US]  the real loop thread on the
//                                             monotonic clock, master fed at the loop rate
// Prints medians, p99 and maxima; nothing here is asserted.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"
#include "lapsurgie/teleop/teleop_loop_thread.hpp"

namespace {

using namespace lapsurgie::teleop;

// Both masters trace slow circles (2 cm radius, 0.5 Hz) and tilt the wrist
// by `tilt` rad about the master x axis: with tilt/k beyond θmax (k = 2) the
// tips run into the limits for part of each period.
Eigen::Isometry3d master_pose(Arm arm, double t, double tilt) {
  const double phase = 2.0 * M_PI * 0.5 * t + (arm == Arm::left ? 0.0 : 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = 0.02 * Eigen::Vector3d(std::cos(phase), std::sin(phase), 0.3 * std::sin(2 * phase));
  pose.linear() = Eigen::AngleAxisd(tilt * std::sin(phase), Eigen::Vector3d::UnitX()).toRotationMatrix();
  return pose;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size()))) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank), values.end());
  return values[rank];
}

void bench_cycle(std::size_t cycles, double tilt, const char* label) {
  const TeleopConfig& config = default_config();
  TeleopCycle cycle(config);
  cycle.set_robot_operating_state(RobotOperatingState::enabled);
  cycle.set_pedals(Pedals{false, true, false});
  const double period = 1.0 / config.loop_rate;
  std::vector<double> times;
  times.reserve(cycles);
  std::size_t limited = 0, engaged = 0, held = 0;
  for (std::size_t k = 0; k < cycles + 100; ++k) {
    const double t = static_cast<double>(k) * period;
    for (Arm arm : kArms) {
      cycle.on_master_sample(arm, MasterSample{t, master_pose(arm, t, tilt), 0.3});
      cycle.on_measured_state(arm, t);
      if (k == 10) cycle.request_engage(arm, true);
    }
    cycle.note_frame_presented(t);  // the surgeon sees the picture (video_lost stays quiet)
    const auto start = std::chrono::steady_clock::now();
    const CycleResult result = cycle.step(t);
    const auto stop = std::chrono::steady_clock::now();
    if (k < 100) continue;  // warm-up: engage and the first anchor
    times.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    for (Arm arm : kArms) {
      const ArmCycle& out = result.arm(arm);
      engaged += out.state == ArmState::engaged ? 1 : 0;
      limited += out.inverse_status == lapsurgie::kinematics::Status::limited ? 1 : 0;
      held += out.inverse_status && !out.fresh ? 1 : 0;
    }
  }
  std::printf("bimanual cycle (%s): %zu cycles, arms engaged %.1f%%, limited solves %.1f%%, held %.1f%%\n",
              label, cycles, 50.0 * static_cast<double>(engaged) / static_cast<double>(cycles),
              50.0 * static_cast<double>(limited) / static_cast<double>(cycles),
              50.0 * static_cast<double>(held) / static_cast<double>(cycles));
  std::printf("  compute  median %.2f us  p99 %.2f us  max %.2f us\n", percentile(times, 0.5),
              percentile(times, 0.99), *std::max_element(times.begin(), times.end()));
}

void bench_loop(double seconds, double rate, double spin_margin) {
  TeleopConfig config = default_config();
  config.loop_rate = rate;
  MonotonicClock clock(spin_margin);
  TeleopLoopThread loop(config, clock, nullptr);
  loop.post_robot_operating_state(RobotOperatingState::enabled);
  loop.post_pedals(Pedals{false, true, false});
  loop.start();
  // The master and the robot side, posting at the loop rate from their own thread.
  std::atomic<bool> stop{false};
  std::thread feeder([&] {
    const double start = clock.now();
    for (std::uint64_t k = 0; !stop; ++k) {
      const double t = clock.now();
      for (Arm arm : kArms) {
        loop.post_master_sample(arm, MasterSample{t, master_pose(arm, t - start, 0.5), 0.3});
        loop.post_measured_state(arm, t);
        if (k == 20) loop.post_engage(arm, true);
      }
      clock.sleep_until(start + static_cast<double>(k + 1) / rate);
    }
  });
  clock.sleep_until(clock.now() + seconds);
  stop = true;
  feeder.join();
  loop.stop();
  const LoopStatistics& stats = loop.statistics();
  std::printf("real loop at %.0f Hz for %.0f s (%s, spin margin %.0f us): %llu cycles, %llu missed deadlines\n",
              rate, seconds, loop.realtime() ? "SCHED_FIFO 80" : "ordinary scheduling", 1e6 * spin_margin,
              static_cast<unsigned long long>(stats.cycles),
              static_cast<unsigned long long>(stats.missed_deadlines));
  std::printf("  lateness median %.1f us  p99 %.1f us  p99.9 %.1f us  max %.1f us\n",
              1e6 * stats.lateness.quantile(0.5), 1e6 * stats.lateness.quantile(0.99),
              1e6 * stats.lateness.quantile(0.999), 1e6 * stats.lateness.max());
  std::printf("  compute  median %.1f us  p99 %.1f us  max %.1f us\n", 1e6 * stats.compute.quantile(0.5),
              1e6 * stats.compute.quantile(0.99), 1e6 * stats.compute.max());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string_view mode = argc > 1 ? argv[1] : "cycle";
  std::size_t cycles = 100000;
  double seconds = 60.0;
  double rate = 1000.0;
  double spin_margin = 0.0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string_view flag = argv[i];
    if (flag == "--cycles") cycles = std::stoul(argv[i + 1]);
    if (flag == "--seconds") seconds = std::stod(argv[i + 1]);
    if (flag == "--rate") rate = std::stod(argv[i + 1]);
    if (flag == "--spin-us") spin_margin = 1e-6 * std::stod(argv[i + 1]);
  }
  if (mode == "cycle") {
    bench_cycle(cycles, 0.5, "in-limit motion");
    bench_cycle(cycles, 2.2, "motion into the limits");
  } else if (mode == "loop") {
    bench_loop(seconds, rate, spin_margin);
  } else {
    std::fprintf(stderr, "usage: bench_teleop cycle [--cycles N] | loop [--seconds S] [--rate HZ]\n");
    return 2;
  }
  return 0;
}
