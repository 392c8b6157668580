#include "lapsurgie/robot/g1_arm_ik.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace lapsurgie::robot {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Mask = Eigen::Array<bool, 7, 1>;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// rad: a joint this close to a bound sits at it (the answers are clamped exactly).
constexpr double kAtBound = 1e-9;
/// |RᵀR − I| accepted as a rotation (composed doubles stay ~1e-15 off).
constexpr double kOrthonormalTolerance = 1e-6;
/// rad: largest joint move of one solver step (a trust region: the
/// linearisation holds, a far target is approached over several steps).
constexpr double kMaxStep = 0.4;
/// rad: largest posture move of one solve, and its share of a cycle's speed
/// budget (so that the posture never slows the wrist down).
constexpr double kMaxPostureStep = 0.1;
constexpr double kPostureSpeedShare = 0.25;
/// Weighted squared error the posture step may add (≈ 1.4 mm or 0.6°), which
/// the following steps of the same solve remove again.
constexpr double kPostureSlack = 1e-4;
/// Damping λ² = mu + E + a singularity term. mu: Levenberg-Marquardt's,
/// raised on a rejected step (the error grew), lowered on an accepted one as
/// far as the linear model predicted the gain (Nielsen), within
/// [kMuMin, kMuMax]; E, the weighted squared error: Sugihara's error-adaptive
/// term, which keeps steps to far or unreachable targets short; the
/// singularity term grows as the smallest singular value of the weighted
/// Jacobian falls below kSingular.
constexpr double kMuStart = 1e-6;
constexpr double kMuMin = 1e-12;
constexpr double kMuMax = 1e2;
constexpr double kSingular = 0.05;
constexpr double kSingularDamping = 1e-5;
/// The null-space projector's own regularisation: I − Jᵀ(JJᵀ + εI)⁻¹J stays
/// a projector (eigenvalues in [0, 1]) at a singularity, and, unlike the
/// damped step's, keeps the posture pull out of nearly singular directions.
constexpr double kProjectorEpsilon = 1e-10;
/// rad: within this distance of a bound the posture pull also pushes the
/// joint inwards (so the self-motion does not park a joint at its limit).
constexpr double kLimitZone = 0.25;
/// Accepted steps that lower the error by less than this fraction end the solve.
constexpr double kStall = 1e-6;

struct Evaluation {
  ArmJacobian jacobian;
  Vector6 error;            ///< (w·(p* − p), log(R* Rᵀ)), pelvis frame
  double cost = kInfinity;  ///< |error|²
  double position_error = kInfinity;
  double rotation_error = kInfinity;
};

bool finite_rigid(const Eigen::Isometry3d& a_T_b) {
  if (!a_T_b.matrix().allFinite()) return false;
  const Eigen::Matrix3d a_R_b = a_T_b.linear();
  return (a_R_b.transpose() * a_R_b - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <=
             kOrthonormalTolerance &&
         a_R_b.determinant() > 0.0;
}

std::string describe(const char* name, const char* rule, double value) {
  std::ostringstream text;
  text << name << ": " << rule << " (got " << value << ")";
  return text.str();
}

bool positive_finite(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::ok: return "ok";
    case IkStatus::limited: return "limited";
    case IkStatus::unreachable: return "unreachable";
  }
  return "unreachable";
}

std::optional<std::string> find_ik_option_violation(const IkOptions& options) {
  if (!std::isfinite(options.limit_margin) || options.limit_margin < 0.0) {
    return describe("limit_margin", "must be finite and >= 0", options.limit_margin);
  }
  if (!positive_finite(options.velocity_fraction) || options.velocity_fraction > 1.0) {
    return describe("velocity_fraction", "must be in (0, 1]", options.velocity_fraction);
  }
  if (!positive_finite(options.max_joint_speed)) {
    return describe("max_joint_speed", "must be finite and > 0", options.max_joint_speed);
  }
  if (!positive_finite(options.position_tolerance)) {
    return describe("position_tolerance", "must be finite and > 0", options.position_tolerance);
  }
  if (!positive_finite(options.rotation_tolerance)) {
    return describe("rotation_tolerance", "must be finite and > 0", options.rotation_tolerance);
  }
  if (!positive_finite(options.position_weight)) {
    return describe("position_weight", "must be finite and > 0", options.position_weight);
  }
  if (options.max_iterations < 1 || options.max_iterations > 1000) {
    return describe("max_iterations", "must be in [1, 1000]", options.max_iterations);
  }
  if (!std::isfinite(options.posture_gain) || options.posture_gain < 0.0 || options.posture_gain > 1.0) {
    return describe("posture_gain", "must be in [0, 1]", options.posture_gain);
  }
  if (!options.posture.allFinite()) return std::string("posture: must be finite");
  for (int i = 0; i < 7; ++i) {
    if (std::isnan(options.soft_lower(i)) || std::isnan(options.soft_upper(i)) ||
        !(options.soft_lower(i) < options.soft_upper(i))) {
      return describe("soft limits", "each lower must be below its upper", static_cast<double>(i));
    }
  }
  return std::nullopt;
}

G1ArmIk::G1ArmIk(G1ArmChain chain, IkOptions options)
    : chain_(std::move(chain)), options_(std::move(options)) {
  if (auto violation = find_ik_option_violation(options_))
    throw std::invalid_argument("G1ArmIk: " + *violation);
  try {
    (void)chain_.pelvis_T_wrist(WaistVector::Zero(), ArmVector::Zero());
  } catch (const std::exception& error) {
    throw std::invalid_argument(std::string("G1ArmIk: ") + error.what());
  }
  for (int i = 0; i < 7; ++i) {
    const JointLimit& limit = chain_.limits()[static_cast<std::size_t>(i)];
    lower_(i) = std::max(limit.lower + options_.limit_margin, options_.soft_lower(i));
    upper_(i) = std::min(limit.upper - options_.limit_margin, options_.soft_upper(i));
    if (!(lower_(i) < upper_(i))) {
      throw std::invalid_argument("G1ArmIk: limit_margin " + std::to_string(options_.limit_margin) +
                                  " rad leaves no range for " +
                                  chain_.joint_names()[static_cast<std::size_t>(i)]);
    }
    speed_(i) = std::min(limit.velocity * options_.velocity_fraction, options_.max_joint_speed);
  }
}

namespace {

// The solver of one call: the target, the bounds, the evaluations.
class Solve {
 public:
  /// `lower`, `upper`: this solve's bounds (the margin bounds, widened to
  /// include a start that lies inside the margin, so that it never jumps in).
  Solve(const G1ArmIk& ik, const Eigen::Isometry3d& target, const WaistVector& waist, const ArmVector& lower,
        const ArmVector& upper)
      : ik_(ik), target_(target), waist_(waist), weight_(ik.options().position_weight), lower_(lower), upper_(upper) {}

  [[nodiscard]] ArmVector clamp(const ArmVector& q) const { return q.cwiseMax(lower_).cwiseMin(upper_); }

  void evaluate(const ArmVector& q, Evaluation& out) const {
    const Eigen::Isometry3d pelvis_T_wrist = ik_.chain().pelvis_T_wrist(waist_, q, out.jacobian);
    const Eigen::Vector3d dp = target_.translation() - pelvis_T_wrist.translation();
    const Eigen::AngleAxisd rotation(target_.linear() * pelvis_T_wrist.linear().transpose());
    out.error.head<3>() = weight_ * dp;
    out.error.tail<3>() = rotation.angle() * rotation.axis();
    out.cost = out.error.squaredNorm();
    out.position_error = dp.norm();
    out.rotation_error = std::abs(rotation.angle());
    if (!std::isfinite(out.cost)) out.cost = kInfinity;
  }

  [[nodiscard]] bool reached(const Evaluation& at) const {
    return at.position_error <= ik_.options().position_tolerance &&
           at.rotation_error <= ik_.options().rotation_tolerance;
  }

  // One damped least-squares step from q: the task step and, with `posture`,
  // the null-space pull. Joints at a bound whose step points outwards are
  // frozen (their column removed) and the step recomputed.
  void step(const ArmVector& q, const Evaluation& at, double mu, bool posture, const ArmVector& posture_cap,
            ArmVector& task, ArmVector& null) const {
    Eigen::Matrix<double, 6, 7> weighted = at.jacobian;
    weighted.topRows<3>() *= weight_;
    const ArmVector pull = posture ? posture_pull(q) : ArmVector::Zero();
    Mask frozen = Mask::Constant(false);
    for (int pass = 0; pass < 3; ++pass) {
      Eigen::Matrix<double, 6, 7> free = weighted;
      for (int i = 0; i < 7; ++i) {
        if (frozen(i)) free.col(i).setZero();
      }
      const Matrix6 gram = free * free.transpose();
      const double sigma_min_sq = std::max(
          0.0, Eigen::SelfAdjointEigenSolver<Matrix6>(gram, Eigen::EigenvaluesOnly).eigenvalues()(0));
      double damping = mu + at.cost;
      if (sigma_min_sq < kSingular * kSingular) {
        damping += kSingularDamping * (1.0 - sigma_min_sq / (kSingular * kSingular));
      }
      const Eigen::LLT<Matrix6> factor(gram + damping * Matrix6::Identity());
      task = free.transpose() * factor.solve(at.error);
      null.setZero();
      if (posture) {
        ArmVector free_pull = pull;
        for (int i = 0; i < 7; ++i) {
          if (frozen(i)) free_pull(i) = 0.0;
        }
        const Eigen::LLT<Matrix6> projector(gram + kProjectorEpsilon * Matrix6::Identity());
        null = free_pull - free.transpose() * projector.solve(free * free_pull);
        double scale = 1.0;
        for (int i = 0; i < 7; ++i) {
          if (std::abs(null(i)) > posture_cap(i)) scale = std::min(scale, posture_cap(i) / std::abs(null(i)));
        }
        null *= scale;
      }
      bool newly_frozen = false;
      const ArmVector total = task + null;
      for (int i = 0; i < 7; ++i) {
        const bool outwards = (q(i) <= lower_(i) + kAtBound && total(i) < 0.0) ||
                              (q(i) >= upper_(i) - kAtBound && total(i) > 0.0);
        if (outwards && !frozen(i)) {
          frozen(i) = true;
          newly_frozen = true;
        }
      }
      if (!newly_frozen) break;
    }
    for (int i = 0; i < 7; ++i) {
      if (frozen(i)) task(i) = null(i) = 0.0;
    }
    const double largest = task.cwiseAbs().maxCoeff();
    if (largest > kMaxStep) task *= kMaxStep / largest;
  }

  // The gradient the null space follows: towards the posture and, within
  // kLimitZone of a bound, away from it (at the bound as strongly as a
  // posture gap of 2·kLimitZone).
  [[nodiscard]] ArmVector posture_pull(const ArmVector& q) const {
    const ArmVector below = ((lower_.array() + kLimitZone) - q.array()).cwiseMax(0.0);
    const ArmVector above = (q.array() - (upper_.array() - kLimitZone)).cwiseMax(0.0);
    return ik_.options().posture_gain * (ik_.options().posture - q + 2.0 * (below - above));
  }

  // |e − J_w·dq|²: the weighted error the linear model expects after dq.
  [[nodiscard]] double linearised_cost(const Evaluation& at, const ArmVector& dq) const {
    Vector6 moved = at.jacobian * dq;
    moved.head<3>() *= weight_;
    return (at.error - moved).squaredNorm();
  }

  [[nodiscard]] bool at_bound(const ArmVector& q) const {
    return ((q - lower_).array() <= kAtBound).any() || ((upper_ - q).array() <= kAtBound).any();
  }

 private:
  const G1ArmIk& ik_;
  const Eigen::Isometry3d& target_;
  const WaistVector& waist_;
  double weight_;
  ArmVector lower_, upper_;
};

}  // namespace

IkResult G1ArmIk::solve(const Eigen::Isometry3d& pelvis_T_wrist_target, const WaistVector& waist,
                        const ArmVector& q_last, double dt) const {
  IkResult result;
  ArmVector start = q_last;
  const ArmVector fallback = options_.posture.cwiseMax(lower_).cwiseMin(upper_);
  for (int i = 0; i < 7; ++i) {
    if (!std::isfinite(start(i))) start(i) = fallback(i);
  }
  // Never beyond the URDF's limits; a start inside the margin (the robot was
  // taken over there) stays where it is: the bounds of this solve widen to it,
  // so the joint may move inwards but never jumps to the margin.
  ArmVector hard_lower, hard_upper;
  for (int i = 0; i < 7; ++i) {
    hard_lower(i) = chain_.limits()[static_cast<std::size_t>(i)].lower;
    hard_upper(i) = chain_.limits()[static_cast<std::size_t>(i)].upper;
  }
  start = start.cwiseMax(hard_lower).cwiseMin(hard_upper);
  const ArmVector solve_lower = lower_.cwiseMin(start);
  const ArmVector solve_upper = upper_.cwiseMax(start);
  result.q = start;
  result.status = IkStatus::unreachable;
  result.position_error = result.rotation_error = kInfinity;
  if (!finite_rigid(pelvis_T_wrist_target) || !waist.allFinite() || !(dt > 0.0)) return result;

  try {
    // Within the tolerance above, a rotation is re-orthonormalised.
    Eigen::Isometry3d target = pelvis_T_wrist_target;
    target.linear() = Eigen::Quaterniond(pelvis_T_wrist_target.linear()).normalized().toRotationMatrix();
    const Solve solver(*this, target, waist, solve_lower, solve_upper);

    ArmVector q = start;
    Evaluation current;
    Evaluation candidate;
    solver.evaluate(q, current);
    ArmVector task;
    ArmVector null;
    bool posture_pending = options_.posture_gain > 0.0;
    const ArmVector posture_cap = (kPostureSpeedShare * dt * speed_).cwiseMin(kMaxPostureStep);
    double mu = kMuStart;
    double nu = 2.0;
    int iterations = 0;
    while (iterations < options_.max_iterations && std::isfinite(current.cost)) {
      const bool reached = solver.reached(current);
      if (reached && !posture_pending) break;
      solver.step(q, current, mu, posture_pending, posture_cap, task, null);
      const bool with_posture = posture_pending;
      posture_pending = false;
      if (reached && null.cwiseAbs().maxCoeff() < 1e-7) break;  // nothing left to do
      const ArmVector next = solver.clamp(q + task + null);
      ++iterations;
      if (!next.allFinite()) break;
      solver.evaluate(next, candidate);
      const double allowed = with_posture ? current.cost + kPostureSlack : current.cost;
      if (candidate.cost <= allowed) {
        const bool stalled = !with_posture && current.cost - candidate.cost <= kStall * current.cost;
        // Nielsen's update: mu falls as far as the linear model predicted the
        // gain (not after the posture step, which may add error on purpose).
        if (!with_posture) {
          const double predicted = current.cost - solver.linearised_cost(current, next - q);
          const double rho = predicted > 0.0 ? (current.cost - candidate.cost) / predicted : 0.0;
          mu = std::max(mu * std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)), kMuMin);
          nu = 2.0;
        }
        q = next;
        std::swap(current, candidate);
        if (stalled && !solver.reached(current)) break;
      } else if (!with_posture) {  // a rejected posture step is simply dropped
        mu *= nu;
        nu *= 2.0;
        if (mu > kMuMax) break;
      }
    }

    result.iterations = iterations;
    if (solver.reached(current)) {
      result.status = IkStatus::ok;
    } else {
      result.status = solver.at_bound(q) ? IkStatus::limited : IkStatus::unreachable;
    }
    // The whole step scaled so that no joint outruns its speed limit.
    const ArmVector move = q - start;
    double scale = 1.0;
    for (int i = 0; i < 7; ++i) {
      const double allowed = speed_(i) * dt;
      if (std::abs(move(i)) > allowed) scale = std::min(scale, allowed / std::abs(move(i)));
    }
    result.q = q;
    result.position_error = result.solution_position_error = current.position_error;
    result.rotation_error = result.solution_rotation_error = current.rotation_error;
    if (scale < 1.0) {
      result.speed_limited = true;
      ArmVector scaled = move * scale;
      for (int i = 0; i < 7; ++i) scaled(i) = std::clamp(scaled(i), -speed_(i) * dt, speed_(i) * dt);
      result.q = solver.clamp(start + scaled);
      solver.evaluate(result.q, current);
      result.position_error = current.position_error;
      result.rotation_error = current.rotation_error;
    }
    if (!result.q.allFinite()) throw std::runtime_error("non-finite answer");
  } catch (const std::exception&) {
    result = IkResult{};
    result.q = start;
    result.status = IkStatus::unreachable;
    result.position_error = result.rotation_error = kInfinity;
  }
  return result;
}

}  // namespace lapsurgie::robot
