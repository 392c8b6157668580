#pragma once
// What the calibration wizards watch in the window console: the endoscope
// (the console's own video feed, with the right instrument's tip pose for
// the registration) and the calibration camera (its own stream, opened
// when a wizard needs it). One relay source per wizard forwards the camera
// it is calibrating.

#include <QObject>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "lapsurgie/calibration/calibration_config.hpp"
#include "lapsurgie/devices/teleop_session.hpp"
#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/ui/calibration/calibration_frame.hpp"
#include "lapsurgie/ui/calibration/video_feed_frame_source.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"

namespace lapsurgie::app {

/// The right instrument's tip from the measured wrist and the RCM in use,
/// and whether the wrist has been still (≤ 0.3 mm, ≤ 0.2°) for 0.5 s.
class TipTracker {
 public:
  TipTracker(const devices::TeleopSession& session, const teleop::ArmConfig& arm);
  ui::calibration::TipSample sample(const std::optional<Eigen::Vector3d>& base_p_rcm);

  static constexpr double kStillFor = 0.5;                 ///< s
  static constexpr double kStillTranslation = 0.0003;      ///< m
  static constexpr double kStillRotation = 0.2 * 3.14159265358979323846 / 180.0;  ///< rad

 private:
  const devices::TeleopSession& session_;
  const teleop::ArmConfig& arm_;
  std::deque<devices::MeasuredWrist> history_;
};

class CalibrationCameras : public QObject {
 public:
  CalibrationCameras(const teleop::TeleopConfig& config, int calibration_camera_port,
                     ui::video::VideoFeed* endoscope_feed, QObject* parent = nullptr);

  /// Frames of `camera` ("endoscope" or "calibration_camera") into `relay`
  /// from now on (the previous camera's stop); the problem when it has none.
  std::optional<std::string> route(const std::string& camera, ui::calibration::CalibrationFrameSource& relay);
  /// The endoscope frames carry this tip (the registration wizard's).
  void set_tip_provider(ui::calibration::VideoFeedFrameSource::TipProvider provider);

 private:
  ui::calibration::CalibrationFrameSource* camera_source(const std::string& camera, std::string& problem);

  teleop::TeleopConfig config_;
  int calibration_camera_port_;
  ui::calibration::VideoFeedFrameSource* endoscope_ = nullptr;          ///< child
  ui::video::VideoFeed* calibration_feed_ = nullptr;                    ///< child, opened on demand
  ui::calibration::VideoFeedFrameSource* calibration_camera_ = nullptr; ///< child
  QMetaObject::Connection route_;
};

}  // namespace lapsurgie::app
