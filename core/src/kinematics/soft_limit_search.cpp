#include "soft_limit_search.hpp"

#include <algorithm>
#include <cmath>

namespace lapsurgie::kinematics::detail {
namespace {

// How far past θmax (rad) the cold starts are clipped: there the limit
// residual already has a gradient, where exactly at θmax its hinge stalls
// Levenberg-Marquardt (measured: half the iterations).
constexpr double kStartMargin = 0.005;

// A warm answer lies in the basin of the branch whose clipped start it is
// nearest by |Δψ| + |Δθ1| + |Δθ2| (ψ the shaft roll), if that is below this.
// Measured over 2·10⁵ cold answers of random limited targets: an answer is at
// most about twice its exact solution's excess from its own start (20° at a
// 10° excess, 41° at 20°, 64° at 30°) and never less than 135° from the other
// branch's. Further than this from both, e.g. past the wrap of θ2 at ±90°
// (θ2 ∓ 180° is exact too, k = 2) or at a very large excess, the answer is
// not trusted to say which basins remain and both are searched.
constexpr double kSameBasin = M_PI / 3.0;

bool valid_chain(const InstrumentProfile& profile, const ShaftState& state) {
  return state.depth > 0.0 && state.depth < profile.l1 &&
         (profile.l1 - state.depth) * std::cos(state.theta1) > profile.l12;
}

double excess_squared(const InstrumentProfile& profile, const ExactAngles& angles) {
  const double e1 = std::max(0.0, std::abs(angles.theta1) - profile.theta_max);
  const double e2 = std::max(0.0, std::abs(angles.theta2) - profile.theta_max);
  return e1 * e1 + e2 * e2;
}

class Search {
 public:
  explicit Search(const SoftLimitProblem& problem) : problem_(problem) {
    best_.state.base_R_shaft.setIdentity();
  }

  /// Minimises from `start`; the answer if it is a valid chain (and then a candidate).
  std::optional<SoftLimitSolution> minimise_from(const ShaftState& start) {
    const InstrumentProfile& profile = problem_.profile;
    if (!valid_chain(profile, start)) return std::nullopt;
    const SoftLimitResidual residual(start.base_R_shaft, problem_.base_p_rcm,
                                     problem_.base_T_tt_target, profile.k, profile.theta_max,
                                     profile.w_t, profile.w_a);
    const SoftLimitSolution solution = minimise_soft_limit(residual, start);
    iterations_ += solution.iterations;
    if (!valid_chain(profile, solution.state)) return std::nullopt;
    if (!found_ || solution.final_cost < best_.final_cost) best_ = solution;
    found_ = true;
    return solution;
  }

  /// The lowest answer, settled to 1e-10 of its own cost: the solver's stop
  /// is a cost change below 1e-10 of the start cost, loose for an answer far
  /// below its start (measured: 5e-8 of the cost above the minimum a colder
  /// start reached), so such an answer is minimised once more from itself.
  std::optional<SoftLimitSolution> result() {
    if (!found_) return std::nullopt;
    if (best_.final_cost < 0.5 * best_.initial_cost) {
      const double start_cost = best_.initial_cost;
      const ShaftState answer = best_.state;
      minimise_from(answer);  // replaces best_ only if lower
      best_.initial_cost = start_cost;
    }
    SoftLimitSolution out = best_;
    out.iterations = iterations_;
    return out;
  }

 private:
  const SoftLimitProblem& problem_;
  // A plain value and a flag, not std::optional: GCC 12 at -O3 warns that an
  // optional's payload "may be used uninitialized" here (warnings are errors).
  SoftLimitSolution best_;
  bool found_ = false;
  int iterations_ = 0;
};

ShaftState clipped_start(const SoftLimitProblem& problem, std::size_t branch) {
  const double edge = problem.profile.theta_max + kStartMargin;
  ExactAngles clipped = problem.branches[branch];
  clipped.theta1 = std::clamp(clipped.theta1, -edge, edge);
  clipped.theta2 = std::clamp(clipped.theta2, -edge, edge);
  return shaft_state(problem.profile, problem.shaft, clipped);
}

// The warm start with an angle that is within kStartMargin of θmax moved to
// θmax + kStartMargin, for the reason the cold starts are clipped there: last
// cycle's answer is often at the hinge (entering the limits, or a limited
// answer with a small excess), where Levenberg-Marquardt crawls (measured: 13
// iterations stopping 7e-8 above the minimum, where 3 reach it).
ShaftState off_the_hinge(const SoftLimitProblem& problem, ShaftState start) {
  const double theta_max = problem.profile.theta_max;
  for (double* theta : {&start.theta1, &start.theta2}) {
    if (std::abs(std::abs(*theta) - theta_max) < kStartMargin) {
      *theta = std::copysign(theta_max + kStartMargin, *theta);
    }
  }
  return start;
}

// 0 or 1: the branch whose basin `state` lies in (see kSameBasin); nothing if unclear.
std::optional<std::size_t> branch_of(const std::array<ShaftState, 2>& starts,
                                     const ShaftState& state) {
  const auto distance = [&](const ShaftState& start) {
    const Eigen::Matrix3d start_R_state = start.base_R_shaft.transpose() * state.base_R_shaft;
    const double roll = std::atan2(start_R_state(2, 1), start_R_state(1, 1));
    return std::abs(roll) + std::abs(state.theta1 - start.theta1) +
           std::abs(state.theta2 - start.theta2);
  };
  const double to_principal = distance(starts[0]);
  const double to_other = distance(starts[1]);
  if (to_principal < kSameBasin && to_principal < to_other) return 0;
  if (to_other < kSameBasin && to_other < to_principal) return 1;
  return std::nullopt;
}

// Whether the minimum of the branch's basin (from its clipped start) may be
// below `warm_cost`, judged from floors: costs no higher than that minimum.
// The first is the linearised minimum at the branch's exact solution, times a
// factor. Over 10⁶ random limited targets (|θ1| ≤ 80°, any θ2, any valid
// insertion; both basins of each) the minimum was at least 0.99 of that
// estimate for an excess e ≤ 5° of the exact solution, 0.96 at 10°, 0.85 at
// 20°, 0.68 at 30°, 0.41 at 45°, close to 1 − 1.2 e² (e in rad); the factor
// 0.85 (1 − 1.2 e²) stays at least 14 % below the measured minimum everywhere.
// That floor is loose at large excesses, where the warm answer is often above
// it and yet far below the other basin (the bench's motion: other basin 2.8–3.4×
// the warm answer, floor 0.26–0.34 of the other basin; the search there costs
// 40–80 iterations), so a second floor re-linearises once more, at the first
// model's minimiser: over the same 10⁶ targets the minimum was at least 0.99
// of that estimate for e ≤ 20°, 0.95 at 30°, 0.84 at 40°, 0.73 at 45°, close
// to 1 − 0.7 e⁴; the factor 0.85 (1 − 0.8 e⁴) stayed at least 15 % below the
// measured minimum in every case (another 10⁶ targets). Either floor above
// the warm answer proves the warm answer the lower one. Neither bounds one
// rare case (6 of 2·10⁶ basins, re-measured for both floors): the exact
// principal θ1 within 0.4° of 0 and θ2 beyond 55°, where minimising from the
// clipped start finds an exact answer inside the limits (cost 0); there a
// warm answer may stay in its own basin, verified and within the limits but
// not the lowest.
bool may_be_lower(const SoftLimitProblem& problem, std::size_t branch, double warm_cost) {
  const InstrumentProfile& profile = problem.profile;
  const ExactAngles& exact = problem.branches[branch];
  const auto model_minimum = [&](const ShaftState& at) {
    const SoftLimitResidual residual(at.base_R_shaft, problem.base_p_rcm, problem.base_T_tt_target,
                                     profile.k, profile.theta_max, profile.w_t, profile.w_a);
    return linearised_minimum(residual, at);
  };
  const double e2 = excess_squared(profile, exact);
  const LinearisedMinimum first = model_minimum(shaft_state(profile, problem.shaft, exact));
  if (warm_cost <= 0.85 * std::max(0.0, 1.0 - 1.2 * e2) * first.cost) return false;
  const LinearisedMinimum second = model_minimum(first.state);
  // Written so that a NaN floor searches.
  return !(warm_cost <= 0.85 * std::max(0.0, 1.0 - 0.8 * e2 * e2) * second.cost);
}

}  // namespace

std::optional<SoftLimitSolution> search_soft_limit(const SoftLimitProblem& problem,
                                                   const std::optional<ShaftState>& warm) {
  Search search(problem);
  const std::array<ShaftState, 2> starts{clipped_start(problem, 0), clipped_start(problem, 1)};
  // Warm: last cycle's answer is next to this cycle's minimum of its basin. The
  // other basin is searched only if it may be lower: if the warm answer's cost
  // is above that basin's floors, or its branch is ambiguous, or it did not converge.
  if (warm) {
    const std::optional<SoftLimitSolution> answer = search.minimise_from(off_the_hinge(problem, *warm));
    const std::optional<std::size_t> branch =
        answer && answer->converged ? branch_of(starts, answer->state) : std::nullopt;
    if (branch) {
      const std::size_t other = 1 - *branch;
      // From the clipped start, as when cold, so that it finds the same minimum.
      if (valid_chain(problem.profile, starts[other]) &&
          may_be_lower(problem, other, answer->final_cost)) {
        search.minimise_from(starts[other]);
      }
      return search.result();
    }
  }
  // Cold (or an unusable warm answer, which stays a candidate): every basin.
  for (const ShaftState& start : starts) search.minimise_from(start);
  return search.result();
}

}  // namespace lapsurgie::kinematics::detail
