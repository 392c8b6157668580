#include "calibration_cameras.hpp"

#include <cmath>

#include "demo_calibration.hpp"
#include "lapsurgie/kinematics/forward_map.hpp"

namespace lapsurgie::app {

TipTracker::TipTracker(const devices::TeleopSession& session, const teleop::ArmConfig& arm)
    : session_(session), arm_(arm) {}

ui::calibration::TipSample TipTracker::sample(const std::optional<Eigen::Vector3d>& base_p_rcm) {
  ui::calibration::TipSample out;
  const std::optional<devices::MeasuredWrist> wrist = session_.measured_wrist(teleop::Arm::right);
  if (!wrist || !base_p_rcm) return out;
  if (history_.empty() || wrist->t > history_.back().t) history_.push_back(*wrist);
  while (history_.size() > 2 && history_.back().t - history_[1].t >= kStillFor) history_.pop_front();
  const kinematics::ForwardResult tip = kinematics::forward_map(
      arm_.profile, kinematics::handle_from_ee(arm_.profile, wrist->base_T_ee), *base_p_rcm);
  if (!tip.ok()) return out;
  out.base_T_tip = tip.base_T_tt;
  bool still = history_.back().t - history_.front().t >= kStillFor;
  for (const devices::MeasuredWrist& earlier : history_) {
    const Eigen::Isometry3d moved = earlier.base_T_ee.inverse() * wrist->base_T_ee;
    still = still && moved.translation().norm() <= kStillTranslation &&
            Eigen::AngleAxisd(moved.linear()).angle() <= kStillRotation;
  }
  out.still = still;
  return out;
}

CalibrationCameras::CalibrationCameras(const teleop::TeleopConfig& config, int calibration_camera_port,
                                       ui::video::VideoFeed* endoscope_feed, QObject* parent)
    : QObject(parent), config_(config), calibration_camera_port_(calibration_camera_port) {
  if (endoscope_feed) {
    endoscope_ = new ui::calibration::VideoFeedFrameSource(*endoscope_feed,
                                                           ui::calibration::VideoFeedFrameSource::kDefaultMaxRateHz, this);
    endoscope_->setLabel(QStringLiteral("endoscope — left eye"));
  }
}

void CalibrationCameras::set_tip_provider(ui::calibration::VideoFeedFrameSource::TipProvider provider) {
  if (endoscope_) endoscope_->setTipProvider(std::move(provider));
}

ui::calibration::CalibrationFrameSource* CalibrationCameras::camera_source(const std::string& camera,
                                                                           std::string& problem) {
  if (camera == "endoscope") {
    if (!endoscope_) problem = "the console shows no endoscope video (--video none?)";
    return endoscope_;
  }
  if (camera != "calibration_camera") {
    problem = "no camera named '" + camera + "'";
    return nullptr;
  }
  if (!calibration_camera_) {
    calibration_feed_ = new ui::video::VideoFeed(this);
    auto source = devices::video::make_stereo_source(
        calibration_camera_source(config_.calibration, calibration_camera_port_));
    if (!source) {
      problem = "calibration camera: " + source.error().message;
      return nullptr;
    }
    const QString label = QStringLiteral("calibration camera, UDP %1 — left eye").arg(calibration_camera_port_);
    if (auto started = calibration_feed_->start(std::move(source).value(), label); !started) {
      problem = "calibration camera: " + started.error().message;
      return nullptr;
    }
    calibration_camera_ = new ui::calibration::VideoFeedFrameSource(
        *calibration_feed_, ui::calibration::VideoFeedFrameSource::kDefaultMaxRateHz, this);
    calibration_camera_->setLabel(label);
  }
  return calibration_camera_;
}

std::optional<std::string> CalibrationCameras::route(const std::string& camera,
                                                     ui::calibration::CalibrationFrameSource& relay) {
  QObject::disconnect(route_);
  std::string problem;
  ui::calibration::CalibrationFrameSource* source = camera_source(camera, problem);
  if (!source) return problem;
  relay.setLabel(source->label());
  route_ = QObject::connect(source, &ui::calibration::CalibrationFrameSource::frameArrived, &relay,
                            &ui::calibration::CalibrationFrameSource::push);
  return std::nullopt;
}

}  // namespace lapsurgie::app
