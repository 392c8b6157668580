#pragma once
// What the loop is told about an arm's RCM calibration: the calibrated port
// when there is a valid one, or why there is none (the supervisor keeps the
// arm disabled and says so). The console judges its calibration files
// (calibration/calibration_files.hpp) and posts the outcome.

#include <Eigen/Core>
#include <string>

namespace lapsurgie::teleop {

struct RcmCalibration {
  bool valid = false;
  Eigen::Vector3d base_p_rcm = Eigen::Vector3d::Zero();  ///< m, when valid
  std::string reason;  ///< when not valid: "no valid RCM calibration: …"
  /// Not valid only because it is older than allowed (base_p_rcm still the
  /// calibrated port): an engaged arm is not disengaged mid-procedure, the
  /// console warns and refuses the next engage.
  bool expired = false;
};

}  // namespace lapsurgie::teleop
