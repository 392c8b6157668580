#include "lapsurgie/teleop/teleop_cycle.hpp"

#include <cmath>

#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/math/validation.hpp"

namespace lapsurgie::teleop {
namespace {


/// m: a tip less than this inside the port is not engaged from (docs/teleop.md).
constexpr double kMinimumEngageInsertion = 0.005;

bool engaged_or_clutched(ArmState state) {
  return state == ArmState::engaged || state == ArmState::clutched;
}

const kinematics::InverseResult& not_solved() {
  static const kinematics::InverseResult result = [] {
    kinematics::InverseResult r;
    r.status = kinematics::Status::invalid;
    r.error = "not engaged: no inverse mapping this cycle";
    return r;
  }();
  return result;
}

}  // namespace

TeleopCycle::ArmPipeline::ArmPipeline(const TeleopConfig& config, const ArmConfig& arm)
    : arm_config(&arm),
      inverse_map(arm.profile),
      mapping(config),
      speed_limiter(config.limits),
      grasper(config.grasper, arm.profile.jaw_max),
      base_T_tt(arm.base_T_tt_neutral) {}

TeleopCycle::TeleopCycle(const TeleopConfig& config)
    : config_(config),
      supervisor_(config_.limits),
      arms_{ArmPipeline(config_, config_.arm(Arm::left)), ArmPipeline(config_, config_.arm(Arm::right))} {
  for (Arm arm : kArms) supervisor_.set_calibration_valid(arm, true);
}

void TeleopCycle::set_video_supervision(std::optional<double> hold_after) {
  supervisor_.set_video_supervision(hold_after);
}

void TeleopCycle::on_master_sample(Arm arm, const MasterSample& sample) {
  arms_[index_of(arm)].pending_samples.push(sample);
}

void TeleopCycle::set_pedals(const Pedals& pedals) {
  pedals_ = pedals;
  // As on the dVRK, the camera pedal suspends the instruments like the clutch:
  // they hold while the masters move the view, and re-anchor on release.
  Pedals effective = pedals;
  effective.clutch = pedals.clutch || pedals.camera;
  supervisor_.set_pedals(effective);
}

void TeleopCycle::request_engage(Arm arm, bool engage) { supervisor_.request_engage(arm, engage); }

void TeleopCycle::acknowledge() { supervisor_.acknowledge(); }

void TeleopCycle::on_measured_state(Arm arm, double t,
                                    const std::optional<Eigen::Isometry3d>& base_T_ee) {
  supervisor_.note_measured_state(arm, t, base_T_ee);
  if (base_T_ee) {
    ArmPipeline& pipeline = arms_[index_of(arm)];
    pipeline.measured_base_T_ee = *base_T_ee;
    pipeline.measured_pose_judged = false;
  }
}

void TeleopCycle::on_robot_link_lost(Arm arm, double t) { supervisor_.note_link_lost(arm, t); }

void TeleopCycle::set_robot_operating_state(RobotOperatingState state) {
  supervisor_.set_robot_operating_state(state);
}

void TeleopCycle::set_robot_readiness(bool is_homed, bool is_busy) {
  supervisor_.set_robot_readiness(is_homed, is_busy);
}

void TeleopCycle::note_frame_presented(double t) { supervisor_.note_frame_presented(t); }

void TeleopCycle::report_master_second_writer(std::optional<Arm> arm, std::string_view what, double t) {
  supervisor_.report_master_second_writer(arm, what, t);
}

void TeleopCycle::report_internal_error(std::string_view what, double t) {
  supervisor_.report_internal_error(what, t);
}

bool TeleopCycle::set_scale(double scale) {
  if (!(std::isfinite(scale) && scale >= kMinScale && scale <= kMaxScale)) return false;
  config_.scale = scale;
  for (ArmPipeline& arm : arms_) {
    if (arm.master && arm.mapping.anchored()) {
      arm.mapping.set_scale(scale, arm.master->master_T_m, arm.base_T_tt);
    } else {
      arm.mapping = MasterMapping(config_);  // not anchored yet: the next anchor uses it
    }
  }
  return true;
}

void TeleopCycle::set_rcm_calibration(Arm arm, const RcmCalibration& calibration) {
  ArmConfig& arm_config = config_.arms[index_of(arm)];
  if (!calibration.valid || !calibration.base_p_rcm.allFinite()) {
    // Expired only: the port in use stays (an engaged arm keeps its RCM).
    supervisor_.set_calibration(arm, false,
                                calibration.reason.empty() ? std::string_view("no valid RCM calibration")
                                                           : std::string_view(calibration.reason),
                                calibration.expired);
    return;
  }
  if (calibration.base_p_rcm != arm_config.base_p_rcm) {
    if (engaged_or_clutched(supervisor_.state(arm))) supervisor_.request_engage(arm, false);
    arm_config.base_p_rcm = calibration.base_p_rcm;
    arms_[index_of(arm)].base_T_h1.reset();  // a seed from the old RCM would mislead the solver
  }
  supervisor_.set_calibration(arm, true, {});
}

bool TeleopCycle::set_base_T_cam(const Eigen::Isometry3d& base_T_cam) {
  if (!math::is_valid_transform(base_T_cam, 1e-6)) return false;
  config_.base_T_cam = base_T_cam;
  for (Arm arm : kArms) {
    ArmPipeline& pipeline = arms_[index_of(arm)];
    if (engaged_or_clutched(supervisor_.state(arm))) supervisor_.request_engage(arm, false);
    pipeline.mapping = MasterMapping(config_);
  }
  return true;
}

void TeleopCycle::set_absolute_orientation(bool requested) {
  config_.absolute_orientation = requested;
  for (ArmPipeline& arm : arms_) arm.mapping.set_absolute_orientation(requested);
}

void TeleopCycle::reanchor(ArmPipeline& arm, double t) {
  // At the last published target: the first target after the edge equals it.
  arm.mapping.anchor(arm.master->master_T_m, arm.base_T_tt);
  arm.speed_limiter.reset(arm.base_T_tt, t);
  arm.grasper.reset(arm.jaw, t);
  arm.grasper.restart_slow(t);
}

void TeleopCycle::anchor_at_measured_tip(ArmPipeline& arm) {
  if (!arm.measured_base_T_ee) return;
  const kinematics::InstrumentProfile& profile = arm.arm_config->profile;
  const Eigen::Isometry3d base_T_h1 = kinematics::handle_from_ee(profile, *arm.measured_base_T_ee);
  const kinematics::ForwardResult measured =
      kinematics::forward_map(profile, base_T_h1, arm.arm_config->base_p_rcm);
  // A measured pose the instrument cannot take says nothing about the tip:
  // keep the last target (the inverse mapping then validates as usual).
  if (!measured.ok()) return;
  arm.base_T_tt = measured.base_T_tt;
  arm.base_T_h1 = base_T_h1;
}

void TeleopCycle::judge_measured_pose(Arm arm) {
  ArmPipeline& pipeline = arms_[index_of(arm)];
  if (pipeline.measured_pose_judged || !pipeline.measured_base_T_ee) return;
  pipeline.measured_pose_judged = true;
  const kinematics::InstrumentProfile& profile = pipeline.arm_config->profile;
  const Eigen::Isometry3d base_T_h1 = kinematics::handle_from_ee(profile, *pipeline.measured_base_T_ee);
  const kinematics::ForwardResult measured =
      kinematics::forward_map(profile, base_T_h1, pipeline.arm_config->base_p_rcm);
  // The instrument's shaft passes the port by construction of the forward
  // map; what it checks is that the wrist can hold it there (the passive
  // angles within their limit, the tip inside the body).
  EventText problem;
  if (!measured.ok()) {
    problem.append("measured wrist does not hold the instrument through the port: ").append(measured.error);
  } else if (!measured.within_limits) {
    problem = "measured wrist bends the instrument beyond its 45 deg limit";
  } else if (measured.insertion < kMinimumEngageInsertion) {
    problem = "measured wrist puts the tip outside the port";
  }
  if (!(problem == pipeline.engage_geometry_problem)) {
    pipeline.engage_geometry_problem = problem;
    supervisor_.set_engage_geometry_problem(arm, problem);
  }
}

void TeleopCycle::track(const ArmPipeline& arm, ArmCycle& out) {
  if (!(arm.base_T_ee && arm.measured_base_T_ee)) return;
  out.tracking_position_error =
      (arm.measured_base_T_ee->translation() - arm.base_T_ee->translation()).norm();
  out.tracking_orientation_error =
      math::rotation_distance(arm.measured_base_T_ee->linear(), arm.base_T_ee->linear());
}

CycleResult TeleopCycle::step(double t) {
  CycleResult result;
  step(t, result);
  return result;
}

CycleResult TeleopCycle::prepared_result() {
  CycleResult result;
  result.events.reserve(Supervisor::kMaxEventsPerCycle);
  return result;
}

void TeleopCycle::step(double t, CycleResult& result) {
  result.t = t;
  for (Arm arm : kArms) {
    ArmPipeline& pipeline = arms_[index_of(arm)];
    for (std::size_t i = 0; i < pipeline.pending_samples.size(); ++i) {
      const MasterSample& sample = pipeline.pending_samples[i];
      if (supervisor_.check_master_sample(arm, sample, t).accepted) pipeline.master = sample;
    }
    pipeline.pending_samples.clear();
  }
  for (Arm arm : kArms) {
    if (!engaged_or_clutched(supervisor_.state(arm))) judge_measured_pose(arm);
  }
  const CycleEdges edges = supervisor_.update(t);
  for (Arm arm : kArms) result.arms[index_of(arm)] = run_arm(arm, edges.arm(arm), t);
  supervisor_.drain_events_into(result.events);
  result.console = supervisor_.console_state();
}

ArmCycle TeleopCycle::run_arm(Arm arm, const ArmEdges& edges, double t) {
  ArmPipeline& pipeline = arms_[index_of(arm)];
  if (edges.entered_engaged) anchor_at_measured_tip(pipeline);
  if (edges.needs_reanchor() && pipeline.master) reanchor(pipeline, t);

  ArmCycle out;
  PublishDecision decision;
  const bool can_map = supervisor_.state(arm) == ArmState::engaged && pipeline.master &&
                       pipeline.mapping.anchored();
  Eigen::Isometry3d base_T_tt_limited = pipeline.base_T_tt;
  if (can_map) {
    const auto requested = pipeline.mapping.target(pipeline.master->master_T_m);
    base_T_tt_limited = pipeline.speed_limiter.limit(requested.value_or(pipeline.base_T_tt), t);
    out.speed_clamped = pipeline.speed_limiter.clamped();
    const kinematics::InverseResult inverse = pipeline.inverse_map.solve(
        base_T_tt_limited, pipeline.arm_config->base_p_rcm, pipeline.base_T_h1);
    out.inverse_status = inverse.status;
    out.insertion = inverse.insertion;
    out.position_residual = inverse.position_residual;
    out.orientation_residual = inverse.orientation_residual;
    decision = supervisor_.decide(arm, inverse, out.speed_clamped, t);
  } else {
    decision = supervisor_.decide(arm, not_solved(), false, t);
  }

  if (decision.publish && decision.fresh) {
    pipeline.base_T_tt = base_T_tt_limited;
    pipeline.base_T_h1 = decision.base_T_h1;
    pipeline.base_T_ee = decision.base_T_ee;
    if (decision.hold_jaw) {
      pipeline.grasper.reset(pipeline.jaw, t);  // resumes from the held jaw, no jump
    } else {
      pipeline.jaw = pipeline.grasper.update(pipeline.master->gripper, t);
    }
    pipeline.master_stamp_ns = pipeline.master->stamp_ns;
  } else if (can_map) {
    // Held: the next step starts again from what the robot was last sent,
    // the jaw included (no catch-up jump when solutions resume).
    pipeline.speed_limiter.reset(pipeline.base_T_tt, t);
    pipeline.grasper.reset(pipeline.jaw, t);
  }

  out.state = supervisor_.state(arm);
  out.orientation_mode = pipeline.mapping.orientation_state().mode;
  out.master_fresh = supervisor_.master_fresh(arm, t);
  out.robot_link_up = supervisor_.robot_link_up(arm, t);
  out.master_age = supervisor_.master_sample_age(arm, t);
  out.measured_age = supervisor_.measured_state_age(arm, t);
  out.published = decision.publish;
  out.step_clamped = decision.step_clamped;
  out.jaw_held = decision.publish && decision.hold_jaw;
  out.fresh = decision.publish && decision.fresh;
  if (decision.publish) {
    out.base_T_ee = decision.base_T_ee;
    out.base_T_tt = pipeline.base_T_tt;
    out.jaw = pipeline.jaw;
    out.theta1 = decision.theta1;
    out.theta2 = decision.theta2;
    out.master_stamp_ns = pipeline.master_stamp_ns;
  }
  track(pipeline, out);
  return out;
}

}  // namespace lapsurgie::teleop
