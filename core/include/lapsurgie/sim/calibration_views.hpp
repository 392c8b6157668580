#pragma once
// The scenes of the calibration images the simulator writes (lapsurgie-sim
// --write-calibration-views) and its tests render: the right arm is moved
// through tip poses with the simulator's own instrument model — the inverse
// map gives the commanded wrist pose, the forward map at the right port the
// tip pose a robot would report (the registration's "gripper") — while the
// left arm is parked close under its port, out of the endoscope's view.

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/sim/scene_snapshot.hpp"
#include "lapsurgie/sim/trainer_box.hpp"

namespace lapsurgie::sim {

struct PosedScene {
  SceneSnapshot scene;
  Eigen::Isometry3d base_T_gripper = Eigen::Isometry3d::Identity();  ///< right tip (forward map)
  Eigen::Isometry3d base_T_ee = Eigen::Isometry3d::Identity();       ///< commanded right wrist
};

class CalibrationScenes {
 public:
  /// Refused when a neutral tip (or the left arm's parked tip) has no wrist
  /// pose with status ok.
  static Expected<CalibrationScenes> create(std::shared_ptr<const TrainerBox> box,
                                            const kinematics::InstrumentProfile& profile);

  /// Both arms at their neutral tips (the calibration camera's RCM view).
  [[nodiscard]] const SceneSnapshot& neutral() const { return neutral_; }
  /// The right arm at `base_T_tt_target` (left parked), or why not.
  [[nodiscard]] Expected<PosedScene> right_arm_at(const Eigen::Isometry3d& base_T_tt_target) const;
  /// The scenes of the targets that are reachable with status ok, in order.
  [[nodiscard]] std::vector<PosedScene> right_arm_at(
      const std::vector<Eigen::Isometry3d>& targets) const;

 private:
  CalibrationScenes(std::shared_ptr<const TrainerBox> box, kinematics::InstrumentProfile profile)
      : box_(std::move(box)), profile_(std::move(profile)) {}

  std::shared_ptr<const TrainerBox> box_;
  kinematics::InstrumentProfile profile_;
  SceneSnapshot neutral_;
  ArmScene left_parked_;
};

/// Registration: the neutral right tip turned about the tip target's centre
/// by up to ±20° about three axes (≥ 36° between the extremes), with small
/// shifts, all moved so that the target is on the endoscope's optical axis
/// 15 mm nearer the lens than at the neutral tip; 14 poses.
std::vector<Eigen::Isometry3d> registration_tip_targets(const TrainerBox& box);

/// Intrinsics: the tip target moved across the endoscope image (3 × 3
/// positions about the optical axis, in the camera's directions) at three
/// depths, tilted by up to 28° about the image's axes and 18° about their
/// diagonal; 27 poses.
std::vector<Eigen::Isometry3d> intrinsics_tip_targets(const TrainerBox& box);

}  // namespace lapsurgie::sim
