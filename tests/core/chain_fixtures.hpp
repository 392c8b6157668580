#pragma once
// Test-side construction of instrument configurations straight from the
// definitions of kinematics.md, independent of the code under test, and a
// seeded random source whose seed is printed (override: LAPSURGIE_TEST_SEED).

#include <Eigen/Geometry>
#include <random>

#include "lapsurgie/kinematics/instrument_profile.hpp"

namespace lapsurgie::test {

/// A seeded engine; prints "seed = N" for the named test.
std::mt19937_64 seeded_engine(const char* test_name, std::uint64_t default_seed);

/// A uniformly random rotation.
Eigen::Matrix3d random_rotation(std::mt19937_64& engine);

/// A configuration described by its chain angles (built from the forward
/// definitions: v, n1 and s in the handle-1 frame, then placed in base).
struct Configuration {
  Eigen::Isometry3d base_T_h1;
  Eigen::Vector3d base_p_rcm;
  double theta1;
  double theta2;
  double l0;
};

/// Handle 1 at rotation `base_R_h1` with the port at `base_p_rcm`, such that the
/// chain has angles θ1, θ2 and |x_rcm − x_h2| = l0.
Configuration configuration_from_angles(const kinematics::InstrumentProfile& profile,
                                        const Eigen::Matrix3d& base_R_h1,
                                        const Eigen::Vector3d& base_p_rcm, double theta1,
                                        double theta2, double l0);

/// A random valid configuration with |θ1|, |θ2| ≤ `max_angle` and a random
/// insertion that keeps l0 cos θ1 > l12 and l0 < l1 with margin.
Configuration random_configuration(const kinematics::InstrumentProfile& profile,
                                   std::mt19937_64& engine, double max_angle);

/// The tip of a configuration per kinematics.md (R_tt = R_h1 Rz(θ2) Ry(θ1) Ry(−kθ1) Rz(−kθ2)).
Eigen::Isometry3d tip_of(const kinematics::InstrumentProfile& profile, const Configuration& c);

/// ½|r|² of the paper's residual for a handle pose (independent implementation).
double paper_cost(const kinematics::InstrumentProfile& profile, const Eigen::Isometry3d& base_T_h1,
                  const Eigen::Vector3d& base_p_rcm, const Eigen::Isometry3d& base_T_tt_target);

/// A configuration with the same shaft and handle 2 but θ1, θ2 clipped to ±θmax:
/// the closed-form answer clipped to the limits.
Configuration clipped(const kinematics::InstrumentProfile& profile, const Configuration& c);

}  // namespace lapsurgie::test
