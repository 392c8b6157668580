#pragma once
// What a renderer needs to draw the simulated scene (the stereo endoscope
// view comes in a later issue): the trainer box and, per arm, where the
// shaft and the tip are and how open the jaw is. SceneMailbox hands the
// newest snapshot from the simulation loop to another thread without ever
// blocking the loop.

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <mutex>
#include <optional>

#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/teleop/supervisor.hpp"

namespace lapsurgie::sim {

struct ArmScene {
  Eigen::Isometry3d base_T_ee = Eigen::Isometry3d::Identity();     ///< robot wrist
  /// Shaft frame at handle 2, x axis along the shaft (InstrumentPose::base_T_shaft).
  Eigen::Isometry3d base_T_shaft = Eigen::Isometry3d::Identity();
  double shaft_length = 0.0;                                       ///< l1: handle 2 → tip, m
  Eigen::Isometry3d base_T_tt = Eigen::Isometry3d::Identity();     ///< tool tip
  Eigen::Vector3d base_p_rcm = Eigen::Vector3d::Zero();            ///< its port
  double jaw = 0.0;                                                ///< rad
};

struct SceneSnapshot {
  double t = 0.0;  ///< s, simulator clock
  /// Shared, never copied per snapshot: taking a snapshot allocates nothing.
  std::shared_ptr<const TrainerBox> box;
  std::array<ArmScene, 2> arms;  ///< by teleop::index_of(arm)
  teleop::RobotOperatingState operating_state = teleop::RobotOperatingState::disabled;

  [[nodiscard]] const ArmScene& arm(teleop::Arm a) const { return arms[teleop::index_of(a)]; }
};

/// The newest snapshot, between one writer (the loop) and readers.
class SceneMailbox {
 public:
  /// Never blocks: when a reader holds the lock, this snapshot is skipped
  /// (the next one replaces it anyway). Returns whether it was stored.
  bool offer(const SceneSnapshot& snapshot);
  /// The newest snapshot stored, if any.
  [[nodiscard]] std::optional<SceneSnapshot> latest() const;

 private:
  mutable std::mutex mutex_;
  std::optional<SceneSnapshot> latest_;
};

}  // namespace lapsurgie::sim
