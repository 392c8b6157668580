// The G1 arm IK's cost per solve (goal p99 <= 100 us per arm,
// warm-started), a plain timing loop:
//   bench_g1_ik [--solves N] [--seed S] [--urdf FILE]
// Per arm, N solves (default 20 000) along seeded smooth trajectories at
// 500 Hz: each 2 s long, every joint a sinusoid (0.2-0.7 Hz, up to 15 % of
// its range) inside the limits with margin, the elbow bent (-0.1-0.9 rad,
// short of its stretch at ~1.45); the target of a
// cycle is the forward kinematics of the trajectory, each solve warm-started
// from the previous answer with dt = 2 ms (speed limits on). Prints p50 /
// p99 / max solve time, iterations, statuses and residuals; asserts nothing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "lapsurgie/robot/g1_arm_ik.hpp"

namespace {

using namespace lapsurgie::robot;
using lapsurgie::teleop::Arm;

constexpr double kCycle = 0.002;
constexpr int kTrajectoryCycles = 1000;

struct Trajectory {
  ArmVector centre, amplitude, phase;
  double omega = 1.0;
  [[nodiscard]] ArmVector at(double t) const {
    return centre + amplitude.cwiseProduct((omega * t + phase.array()).sin().matrix());
  }
};

Trajectory random_trajectory(const G1ArmIk& ik, std::mt19937_64& engine) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Trajectory trajectory;
  const ArmVector span = ik.upper() - ik.lower();
  for (int i = 0; i < 7; ++i) {
    trajectory.amplitude(i) = 0.15 * span(i) * unit(engine);
    trajectory.centre(i) = ik.lower()(i) + trajectory.amplitude(i) +
                           (span(i) - 2 * trajectory.amplitude(i)) * (0.25 + 0.5 * unit(engine));
    trajectory.phase(i) = 2 * M_PI * unit(engine);
  }
  trajectory.centre(3) = 0.4;  // elbow bent, -0.1-0.9 rad
  trajectory.amplitude(3) = 0.5;
  trajectory.omega = 2 * M_PI * (0.2 + 0.5 * unit(engine));
  return trajectory;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size()))) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank), values.end());
  return values[rank];
}

void bench_arm(const G1ArmChain& chain, int solves, std::uint64_t seed) {
  const G1ArmIk ik(chain, IkOptions{});
  std::mt19937_64 engine(seed + static_cast<std::uint64_t>(chain.side()));
  std::vector<double> times, iterations, position, rotation, wrist_speed;
  times.reserve(static_cast<std::size_t>(solves));
  int ok = 0, limited = 0, unreachable = 0, speed_limited = 0;
  int done = 0;
  while (done < solves) {
    const Trajectory trajectory = random_trajectory(ik, engine);
    ArmVector q = trajectory.at(0.0);
    Eigen::Vector3d previous = chain.pelvis_T_wrist(WaistVector::Zero(), q).translation();
    // The first 50 cycles of each trajectory warm up (thread-local KDL
    // workspaces on the first, the posture pull settling) and are not counted.
    for (int k = 1; k <= kTrajectoryCycles + 50 && done < solves; ++k) {
      const Eigen::Isometry3d target = chain.pelvis_T_wrist(WaistVector::Zero(), trajectory.at(k * kCycle));
      const auto start = std::chrono::steady_clock::now();
      const IkResult result = ik.solve(target, WaistVector::Zero(), q, kCycle);
      const auto stop = std::chrono::steady_clock::now();
      q = result.q;
      if (k <= 50) {
        previous = target.translation();
        continue;
      }
      ++done;
      times.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
      iterations.push_back(result.iterations);
      position.push_back(result.position_error);
      rotation.push_back(result.rotation_error);
      wrist_speed.push_back((target.translation() - previous).norm() / kCycle);
      previous = target.translation();
      ok += result.status == IkStatus::ok ? 1 : 0;
      limited += result.status == IkStatus::limited ? 1 : 0;
      unreachable += result.status == IkStatus::unreachable ? 1 : 0;
      speed_limited += result.speed_limited ? 1 : 0;
    }
  }
  const char* name = chain.side() == Arm::left ? "left" : "right";
  std::printf("%s arm: %d warm-started solves at 500 Hz (wrist speed median %.2f m/s, max %.2f m/s)\n", name,
              solves, percentile(wrist_speed, 0.5),
              *std::max_element(wrist_speed.begin(), wrist_speed.end()));
  std::printf("  solve time   p50 %.2f us  p99 %.2f us  max %.2f us  (goal p99 <= 100 us)\n",
              percentile(times, 0.5), percentile(times, 0.99), *std::max_element(times.begin(), times.end()));
  std::printf("  iterations   mean %.2f  p99 %.0f  max %.0f\n",
              std::accumulate(iterations.begin(), iterations.end(), 0.0) / static_cast<double>(solves),
              percentile(iterations, 0.99), *std::max_element(iterations.begin(), iterations.end()));
  std::printf("  status       ok %d  limited %d  unreachable %d  speed-limited %d\n", ok, limited,
              unreachable, speed_limited);
  std::printf("  position err median %.3g m  p99 %.3g m  max %.3g m\n", percentile(position, 0.5),
              percentile(position, 0.99), *std::max_element(position.begin(), position.end()));
  std::printf("  rotation err median %.3g rad  p99 %.3g rad  max %.3g rad\n", percentile(rotation, 0.5),
              percentile(rotation, 0.99), *std::max_element(rotation.begin(), rotation.end()));
}

}  // namespace

int main(int argc, char** argv) {
  int solves = 20000;
  std::uint64_t seed = 1;
  std::string urdf;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--solves" && i + 1 < argc) {
      solves = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (arg == "--urdf" && i + 1 < argc) {
      urdf = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_g1_ik [--solves N] [--seed S] [--urdf FILE]\n");
      return 2;
    }
  }
  const auto model = urdf.empty() ? lapsurgie::Expected<G1Model>(G1Model::shipped()) : G1Model::load(urdf);
  if (!model) {
    std::fprintf(stderr, "bench_g1_ik: %s\n", model.error().message.c_str());
    return 1;
  }
  std::printf("G1 arm IK (%s), seed %llu\n", model->source().c_str(), static_cast<unsigned long long>(seed));
  for (const Arm side : lapsurgie::teleop::kArms) bench_arm(model->arm(side), solves, seed);
  return 0;
}
