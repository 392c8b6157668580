// The warm-started soft-limit solve (the last cycle's answer as the seed, the
// other Euler basin searched only when needed) against the cold solve that
// minimises both basins every time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>
#include <random>

#include "chain_fixtures.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::kinematics {
namespace {

using math::deg_to_rad;

// Equal within what the solvers' stopping rules leave: bench/compare_scipy.py's
// --check-optimum tolerance (absolute 1e-12, relative 1e-9).
bool same_cost(double a, double b) { return std::abs(a - b) <= 1e-12 + 1e-9 * std::max(a, b); }

// A smooth random walk of chain configurations with |θ1| in [25°, 60°] and |θ2|
// in [25°, 95°], steps of ~0.5° and ~0.3 mm (a fast cycle of a surgeon's hand).
// It passes in and out of the limits (θ1 and θ2 both beyond 45° is exact in the
// other Euler branch, k = 2), across θ1 = 45° and θ2 = 90°, where the branch the
// closed form calls principal changes, and near θ2 = 90°, where the lower of
// the two basins changes.
class LimitedWalk {
 public:
  /// |θ1|, |θ2| (rad) and l0 (m) stay in [lo, hi]; the default bands are the ones above.
  LimitedWalk(const InstrumentProfile& profile, std::mt19937_64& engine,
              const Eigen::Vector3d& lo = {deg_to_rad(25), deg_to_rad(25), 0.22},
              const Eigen::Vector3d& hi = {deg_to_rad(60), deg_to_rad(95), 0.33})
      : profile_(profile), engine_(engine), lo_(lo), hi_(hi) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::bernoulli_distribution coin(0.5);
    sign1_ = coin(engine_) ? 1.0 : -1.0;
    sign2_ = coin(engine_) ? 1.0 : -1.0;
    state_ << lo_[0] + unit(engine_) * (hi_[0] - lo_[0]), lo_[1] + unit(engine_) * (hi_[1] - lo_[1]),
        lo_[2] + unit(engine_) * (hi_[2] - lo_[2]);
    base_R_h1_ = test::random_rotation(engine_);
    axis_ = Eigen::Vector3d(normal_(engine_), normal_(engine_), normal_(engine_)).normalized();
    velocity_ = Eigen::Vector4d(normal_(engine_), normal_(engine_), normal_(engine_), normal_(engine_))
                    .normalized();
  }

  /// The chain angles of the last configuration returned.
  double theta1() const { return last_theta1_; }
  double theta2() const { return last_theta2_; }

  test::Configuration next() {
    last_theta1_ = state_[0];
    last_theta2_ = state_[1];
    const test::Configuration c = test::configuration_from_angles(
        profile_, base_R_h1_, Eigen::Vector3d(0.02, -0.01, 0.05), sign1_ * state_[0],
        sign2_ * state_[1], state_[2]);
    velocity_ += 0.2 * Eigen::Vector4d(normal_(engine_), normal_(engine_), normal_(engine_),
                                       normal_(engine_));
    velocity_.normalize();
    const Eigen::Vector3d step(deg_to_rad(0.5), deg_to_rad(0.5), 0.3e-3);
    for (int i = 0; i < 3; ++i) {
      state_[i] += step[i] * velocity_[i];
      if (state_[i] < lo_[i] || state_[i] > hi_[i]) {  // reflect at the band edges
        state_[i] = 2.0 * (state_[i] < lo_[i] ? lo_[i] : hi_[i]) - state_[i];
        velocity_[i] = -velocity_[i];
      }
    }
    base_R_h1_ = base_R_h1_ * Eigen::AngleAxisd(deg_to_rad(0.3) * velocity_[3], axis_).toRotationMatrix();
    return c;
  }

 private:
  const InstrumentProfile& profile_;
  std::mt19937_64& engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  // |θ1|, |θ2| (rad) and l0 (m): l0 cos θ1 > l12 with margin, tip well past the port.
  const Eigen::Vector3d lo_;
  const Eigen::Vector3d hi_;
  Eigen::Vector3d state_;
  Eigen::Matrix3d base_R_h1_;
  Eigen::Vector3d axis_;
  Eigen::Vector4d velocity_;
  double sign1_ = 1.0;
  double sign2_ = 1.0;
  double last_theta1_ = 0.0;
  double last_theta2_ = 0.0;
};

struct Agreement {
  int limited = 0;
  int basin_switches = 0;
  long warm_iterations = 0;
  long cold_iterations = 0;
  int max_warm_iterations = 0;
};

// One step of a caller's loop: the warm solve (seeded with the caller's memory,
// as TeleopCycle keeps it per arm) must give the cold two-basin solve's answer.
void expect_warm_equals_cold(const InverseMap& map, const Eigen::Isometry3d& tip,
                             const Eigen::Vector3d& base_p_rcm,
                             std::optional<Eigen::Isometry3d>& seed,
                             std::optional<Eigen::Isometry3d>& last_cold, Agreement& agreement) {
  const InstrumentProfile& profile = map.profile();
  const InverseResult cold = map.solve(tip, base_p_rcm);
  const InverseResult warm = map.solve(tip, base_p_rcm, seed);
  ASSERT_EQ(warm.status, cold.status) << warm.error << " / " << cold.error;
  ASSERT_TRUE(cold.has_pose()) << cold.error;
  const double cold_cost = test::paper_cost(profile, *cold.base_T_h1, base_p_rcm, tip);
  const double warm_cost = test::paper_cost(profile, *warm.base_T_h1, base_p_rcm, tip);
  ASSERT_TRUE(same_cost(warm_cost, cold_cost)) << "warm " << warm_cost << ", cold " << cold_cost;
  // The same minimum, not just the same cost (another basin is tens of degrees
  // away). Not closer: with θ1 clipped, kθ1 is near 90°, where ψ and θ2 turn the
  // tip alike and the minimum is flat along them (measured: 6e-5 rad, 5 µm apart
  // at equal costs).
  EXPECT_NEAR(warm.theta1, cold.theta1, 1e-3);
  EXPECT_NEAR(warm.theta2, cold.theta2, 1e-3);
  EXPECT_LT((warm.base_T_h1->translation() - cold.base_T_h1->translation()).norm(), 1e-4);
  // The lower basin changed: the handle turns by tens of degrees while the
  // target moved by a fraction of one.
  if (cold.status == Status::limited && last_cold &&
      math::rotation_distance(last_cold->linear(), cold.base_T_h1->linear()) > deg_to_rad(20)) {
    ++agreement.basin_switches;
  }
  agreement.limited += cold.status == Status::limited ? 1 : 0;
  last_cold = cold.base_T_h1;
  seed = warm.base_T_h1;
  agreement.warm_iterations += warm.iterations;
  agreement.cold_iterations += cold.iterations;
  agreement.max_warm_iterations = std::max(agreement.max_warm_iterations, warm.iterations);
}

TEST(InverseMapWarmStart, WarmStartedLimitedSolveEqualsTheColdTwoBasinSolve) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  auto engine = test::seeded_engine("WarmStartedLimitedSolve", 1616);
  Agreement agreement;
  int label_changes = 0;  // the walk crossed θ1 = 45° or θ2 = 90° inside the limited set
  for (int trajectory = 0; trajectory < 60; ++trajectory) {
    LimitedWalk walk(profile, engine);
    std::optional<Eigen::Isometry3d> seed;
    std::optional<Eigen::Isometry3d> last_cold;
    double last_theta1 = 0.0, last_theta2 = 0.0;
    for (int step = 0; step < 150; ++step) {
      SCOPED_TRACE(testing::Message() << "trajectory " << trajectory << ", step " << step);
      const test::Configuration c = walk.next();
      const int before = agreement.limited;
      ASSERT_NO_FATAL_FAILURE(expect_warm_equals_cold(map, test::tip_of(profile, c), c.base_p_rcm,
                                                      seed, last_cold, agreement));
      const auto crossed = [](double a, double b, double edge) { return (a - edge) * (b - edge) < 0; };
      if (step > 0 && agreement.limited > before &&
          (crossed(last_theta1, walk.theta1(), profile.theta_max) ||
           crossed(last_theta2, walk.theta2(), M_PI / 2))) {
        ++label_changes;
      }
      last_theta1 = walk.theta1();
      last_theta2 = walk.theta2();
    }
  }
  std::cout << "[ info     ] " << agreement.limited << " limited solves, " << agreement.basin_switches
            << " basin switches, " << label_changes << " principal-branch changes, iterations warm "
            << agreement.warm_iterations << " / cold " << agreement.cold_iterations << "\n";
  EXPECT_GE(agreement.limited, 3000);
  EXPECT_GE(agreement.basin_switches, 5);
  EXPECT_GE(label_changes, 5);
  // Warm, the second basin is searched only where needed: fewer iterations
  // (this walk dwells where both basins are close, so not many fewer).
  EXPECT_LT(agreement.warm_iterations, agreement.cold_iterations);
}

TEST(InverseMapWarmStart, SkipsTheOtherBasinWhereItsExcessIsLarge) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  auto engine = test::seeded_engine("SkipsTheOtherBasin", 1617);
  // θ1 small and θ2 just past the limit, the bench's motion into the limits:
  // the other branch (θ1' = 90° − θ1) is 25°–45° past the limit, its basin
  // three times the warm answer's cost, but its first floor, loose at such
  // excesses, is often below the warm answer. Minimising it from its clipped
  // start takes 40–80 iterations; the warm basin alone about a dozen.
  Agreement agreement;
  for (int trajectory = 0; trajectory < 20; ++trajectory) {
    LimitedWalk walk(profile, engine, {0.0, deg_to_rad(46), 0.22},
                     {deg_to_rad(20), deg_to_rad(65), 0.33});
    std::optional<Eigen::Isometry3d> seed;
    std::optional<Eigen::Isometry3d> last_cold;
    for (int step = 0; step < 150; ++step) {
      SCOPED_TRACE(testing::Message() << "trajectory " << trajectory << ", step " << step);
      const test::Configuration c = walk.next();
      ASSERT_NO_FATAL_FAILURE(expect_warm_equals_cold(map, test::tip_of(profile, c), c.base_p_rcm,
                                                      seed, last_cold, agreement));
      if (step == 0) agreement.max_warm_iterations = 0;  // cold: no seed yet
    }
  }
  std::cout << "[ info     ] " << agreement.limited << " limited solves, iterations warm "
            << agreement.warm_iterations << " (at most " << agreement.max_warm_iterations
            << " in one solve) / cold " << agreement.cold_iterations << "\n";
  EXPECT_EQ(agreement.limited, 20 * 150);
  EXPECT_EQ(agreement.basin_switches, 0);
  // No warm solve minimised the other basin: that alone takes 40 iterations or more.
  EXPECT_LT(agreement.max_warm_iterations, 30);
}

TEST(InverseMapWarmStart, FindsTheOtherBasinWhenTheWarmAnswerIsInTheWrongOne) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  // θ1 = 40° and θ2 swept 80° → 95° → 80° in 0.25° steps: the principal basin
  // (θ2 clipped) is the lower one at first, the other (ψ+π, θ1 clipped) near
  // θ2 = 90°; past 90° the principal branch is θ2 − 180°. Each time the lower
  // basin changes, the warm answer is in the wrong one.
  Agreement agreement;
  std::optional<Eigen::Isometry3d> seed;
  std::optional<Eigen::Isometry3d> last_cold;
  for (int step = 0; step <= 120; ++step) {
    const double theta2 = 80.0 + 0.25 * (step <= 60 ? step : 120 - step);
    SCOPED_TRACE(testing::Message() << "theta2 " << theta2 << " deg");
    const test::Configuration c = test::configuration_from_angles(
        profile, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), deg_to_rad(40),
        deg_to_rad(theta2), 0.25);
    ASSERT_NO_FATAL_FAILURE(expect_warm_equals_cold(map, test::tip_of(profile, c), c.base_p_rcm,
                                                    seed, last_cold, agreement));
  }
  EXPECT_EQ(agreement.limited, 121);
  EXPECT_GE(agreement.basin_switches, 2);  // up and back down
  // Seeded with its own answer, a solve stays there in fewer iterations than cold.
  const test::Configuration c = test::configuration_from_angles(
      profile, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), deg_to_rad(40), deg_to_rad(60), 0.25);
  const Eigen::Isometry3d tip = test::tip_of(profile, c);
  const InverseResult cold = map.solve(tip, c.base_p_rcm);
  ASSERT_EQ(cold.status, Status::limited);
  const InverseResult again = map.solve(tip, c.base_p_rcm, cold.base_T_h1);
  ASSERT_EQ(again.status, Status::limited);
  EXPECT_NEAR(again.theta1, cold.theta1, 1e-6);
  EXPECT_LT(again.iterations, cold.iterations);
}

}  // namespace
}  // namespace lapsurgie::kinematics
