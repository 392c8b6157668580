// The session recorder's cost (docs/recording.md "Topics and the recorder"):
// a telemetry ring fed at 1 kHz by a thread standing in for the loop, master
// inputs at 1 kHz per arm and journal lines at 10 Hz, recorded to a
// temporary directory. The writer thread's CPU time (CLOCK_THREAD_CPUTIME_ID,
// read inside it) is sampled every second; prints JSON with the median and
// p99 of the per-second fraction of a core and the total. Goal: ≤ 5 %.
//
//   bench_recorder [--seconds S] [--rate HZ] [--domain N] [--keep DIR]
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "lapsurgie/devices/recording/session_recorder.hpp"

namespace {

using namespace lapsurgie;
using Clock = std::chrono::steady_clock;

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& tv) { return static_cast<double>(tv.tv_sec) + static_cast<double>(tv.tv_usec) * 1e-6; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(position);
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] * (1.0 - fraction) + values[above] * fraction;
}

/// A record that looks like a running loop's (every field changing).
teleop::TelemetryRecord record_at(std::uint64_t k, double t) {
  teleop::TelemetryRecord r;
  r.t = t;
  r.cycle = k;
  r.lateness = 1e-5 * static_cast<double>(k % 17);
  r.compute = 2e-4;
  r.scale = 0.4;
  r.inputs.taken = true;
  for (std::size_t i = 0; i < 2; ++i) {
    auto& a = r.arms[i];
    a.state = teleop::ArmState::engaged;
    a.published = a.fresh = a.inverse_ran = true;
    a.theta1 = 0.1 * std::sin(t + static_cast<double>(i));
    a.theta2 = 0.2 * std::cos(t);
    a.insertion = 0.12 + 0.01 * std::sin(2.0 * t);
    a.jaw = 0.3;
    a.master_stamp_ns = wall_ns();
    a.command_ee_position = {0.3, 0.1 * static_cast<double>(i), 0.9 + 0.01 * std::sin(t)};
    a.command_tt_position = {0.35, 0.1, 0.8};
    r.inputs.arms[i].master_posted = k + 1;
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 20.0;
  double rate = 1000.0;
  int domain = 231;
  std::string keep;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--seconds") seconds = std::atof(argv[i + 1]);
    else if (flag == "--rate") rate = std::atof(argv[i + 1]);
    else if (flag == "--domain") domain = std::atoi(argv[i + 1]);
    else if (flag == "--keep") keep = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: bench_recorder [--seconds S] [--rate HZ] [--domain N] [--keep DIR]\n");
      return 2;
    }
  }
  std::string pattern = (std::filesystem::temp_directory_path() / "lapsurgie-recorder-bench-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    std::perror("mkdtemp");
    return 1;
  }
  const std::filesystem::path dir = keep.empty() ? std::filesystem::path(pattern) / "bag" : std::filesystem::path(keep);

  auto ring = std::make_unique<teleop::TeleopLoopThread::Telemetry>();
  const auto loop_zero = Clock::now();
  const std::int64_t loop_zero_wall = wall_ns();
  devices::recording::RecorderOptions options;
  options.directory = dir;
  options.dds.domain_id = domain;
  options.dds.loopback_only = true;
  options.loop_to_wall = [loop_zero_wall](double t) { return loop_zero_wall + static_cast<std::int64_t>(t * 1e9); };
  auto started = devices::recording::SessionRecorder::start(options, *ring);
  if (!started) {
    std::fprintf(stderr, "bench_recorder: %s\n", started.error().message.c_str());
    return 1;
  }
  auto recorder = std::move(started).value();

  std::atomic<bool> running{true};
  std::atomic<double> feeder_cpu{0.0};
  std::thread feeder([&] {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
    auto next = Clock::now();
    std::uint64_t k = 0;
    while (running.load()) {
      const double t = std::chrono::duration<double>(Clock::now() - loop_zero).count();
      ring->push(record_at(k, t));
      for (teleop::Arm arm : teleop::kArms) {
        teleop::MasterSample s;
        s.t = t;
        s.master_T_m.translation() = Eigen::Vector3d(0.01 * std::sin(t), 0.02, 0.03);
        s.gripper = 0.5;
        s.stamp_ns = wall_ns();
        s.receive_wall_ns = s.stamp_ns;
        recorder->on_master_input(arm, k + 1, s);
      }
      if (k % static_cast<std::uint64_t>(std::max(1.0, rate / 10.0)) == 0) {
        lapsurgie::recording::JournalEntry e;
        e.wall_ns = wall_ns();
        e.loop_t = t;
        e.kind = lapsurgie::recording::JournalKind::event;
        e.arm = "left";
        e.name = "bench_event";
        e.message = "a journal line of the benchmark, about as long as a supervisor event's";
        recorder->on_journal(e);
      }
      ++k;
      feeder_cpu.store(thread_cpu_seconds());
      next += period;
      std::this_thread::sleep_until(next);
    }
  });

  std::vector<double> per_second;
  const auto start = Clock::now();
  const double process_start = process_cpu_seconds();
  double last_cpu = recorder->status().writer_cpu_seconds;
  auto last = start;
  for (int s = 1; s <= static_cast<int>(seconds); ++s) {
    std::this_thread::sleep_until(start + std::chrono::seconds(s));
    const auto now = Clock::now();
    const double cpu = recorder->status().writer_cpu_seconds;
    per_second.push_back((cpu - last_cpu) / std::chrono::duration<double>(now - last).count());
    last_cpu = cpu;
    last = now;
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const double process_cpu = process_cpu_seconds() - process_start;
  running.store(false);
  feeder.join();
  recorder->stop();
  const auto status = recorder->status();

  std::uintmax_t bag_bytes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file()) bag_bytes += entry.file_size();
  }
  double mean = 0.0;
  for (double f : per_second) mean += f / static_cast<double>(per_second.size());
  const double median = quantile(per_second, 0.5);
  const double p99 = quantile(per_second, 0.99);
  const nlohmann::json report{
      {"benchmark", "recorder"},
      {"seconds", elapsed},
      {"rate_hz", rate},
      {"writer_cpu_fraction", {{"median", median}, {"p99", p99}, {"mean", mean},
                               {"max", per_second.empty() ? 0.0 : *std::max_element(per_second.begin(), per_second.end())}}},
      {"writer_cpu_seconds", status.writer_cpu_seconds},
      {"process_cpu_fraction", process_cpu / elapsed},
      {"feeder_cpu_fraction", feeder_cpu.load() / elapsed},
      {"messages", status.messages},
      {"dropped", status.dropped},
      {"payload_bytes", status.bytes},
      {"directory_bytes", bag_bytes},
      {"stopped_reason", status.stopped_reason},
      {"goal_fraction", 0.05},
      {"within_goal", p99 <= 0.05 && status.dropped == 0},
  };
  std::printf("%s\n", report.dump(2).c_str());
  if (keep.empty()) std::filesystem::remove_all(pattern);
  return 0;
}
