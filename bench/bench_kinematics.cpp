// Google Benchmark of the instrument model: forward map, closed-form inverse
// inside the limits, soft-limit inverse where they bind. Targets are seeded
// random configurations, the same set for every run.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace {

using lapsurgie::kinematics::ForwardResult;
using lapsurgie::kinematics::InverseMap;
using lapsurgie::kinematics::InverseResult;
using lapsurgie::kinematics::InstrumentProfile;
using lapsurgie::kinematics::shipped_profile;
using lapsurgie::math::deg_to_rad;

struct Sample {
  Eigen::Isometry3d base_T_h1;
  Eigen::Isometry3d base_T_tt;
  Eigen::Vector3d base_p_rcm;
};

// Handle poses around a port, the chain built in the handle-1 frame from the
// definitions (v at θ2 about n1, s at θ1 about n1 × v), then mapped forward.
std::vector<Sample> make_samples(double min_angle, double max_angle, bool one_beyond) {
  const InstrumentProfile& profile = shipped_profile();
  std::mt19937_64 engine(20261214);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Sample> samples;
  while (samples.size() < 256) {
    const double sign1 = unit(engine) < 0.5 ? -1.0 : 1.0;
    double theta1 = sign1 * (min_angle + unit(engine) * (max_angle - min_angle));
    double theta2 = (unit(engine) * 2.0 - 1.0) * (one_beyond ? profile.theta_max : max_angle);
    if (one_beyond && unit(engine) < 0.5) std::swap(theta1, theta2);
    const double l0 = 0.12 + unit(engine) * 0.2;
    const Eigen::Vector3d v(std::cos(theta2), std::sin(theta2), 0.0);
    const Eigen::Vector3d s = std::cos(theta1) * v - std::sin(theta1) * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d h1_p_rcm = -profile.l12 * v + l0 * s;
    Eigen::Isometry3d base_T_h1 = Eigen::Isometry3d::Identity();
    base_T_h1.linear() =
        Eigen::Quaterniond(normal(engine), normal(engine), normal(engine), normal(engine))
            .normalized()
            .toRotationMatrix();
    base_T_h1.translation() = -(base_T_h1.linear() * h1_p_rcm);
    const ForwardResult forward =
        lapsurgie::kinematics::forward_map(profile, base_T_h1, Eigen::Vector3d::Zero());
    if (forward.ok()) samples.push_back({base_T_h1, forward.base_T_tt, Eigen::Vector3d::Zero()});
  }
  return samples;
}

void BM_ForwardMap(benchmark::State& state) {
  const auto samples = make_samples(0.0, deg_to_rad(44), false);
  const InstrumentProfile& profile = shipped_profile();
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& sample = samples[i++ % samples.size()];
    benchmark::DoNotOptimize(
        lapsurgie::kinematics::forward_map(profile, sample.base_T_h1, sample.base_p_rcm));
  }
}
BENCHMARK(BM_ForwardMap);

void BM_InverseInLimits(benchmark::State& state) {
  const auto samples = make_samples(0.0, deg_to_rad(44), false);
  const InverseMap map(shipped_profile());
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& sample = samples[i++ % samples.size()];
    const InverseResult result = map.solve(sample.base_T_tt, sample.base_p_rcm);
    benchmark::DoNotOptimize(result);
  }
}
BENCHMARK(BM_InverseInLimits);

void BM_InverseLimited(benchmark::State& state) {
  const auto samples = make_samples(deg_to_rad(46), deg_to_rad(60), true);
  const InverseMap map(shipped_profile());
  std::size_t i = 0;
  double iterations = 0;
  for (auto _ : state) {
    const Sample& sample = samples[i++ % samples.size()];
    const InverseResult result = map.solve(sample.base_T_tt, sample.base_p_rcm);
    iterations += result.iterations;
    benchmark::DoNotOptimize(result);
  }
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_InverseLimited);

}  // namespace

BENCHMARK_MAIN();
