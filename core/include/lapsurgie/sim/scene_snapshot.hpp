#pragma once
// What a renderer needs to draw the simulated scene: the trainer box and,
// per arm, where the shaft and the tip are and how open the jaw is; where
// each ring and straw of the peg-transfer task is now and which arm holds
// each ring (docs/study.md, "The simulated task"). Fixed-size arrays and
// the shared box: taking a snapshot allocates nothing. SceneMailbox hands the
// newest snapshot from the simulation loop to another thread without ever
// blocking the loop.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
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

/// A ring of the task now; its sizes are the box's TrainerBox::rings[i].
struct RingScene {
  /// Origin: the ring's centre; z: its axis (normal of its plane).
  Eigen::Isometry3d base_T_ring = Eigen::Isometry3d::Identity();
  std::array<bool, 2> held_by{};  ///< by teleop::index_of(arm)
  int peg = -1;  ///< the peg it rests on, or while held is still around; -1: none

  [[nodiscard]] bool held() const { return held_by[0] || held_by[1]; }
};

/// A straw now; its sizes are the box's TrainerBox::straws[i].
struct StrawScene {
  Eigen::Vector3d base_p_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_axis = Eigen::Vector3d::UnitY();
};

struct SceneSnapshot {
  double t = 0.0;  ///< s, simulator clock
  /// Shared, never copied per snapshot: taking a snapshot allocates nothing.
  std::shared_ptr<const TrainerBox> box;
  std::array<ArmScene, 2> arms;  ///< by teleop::index_of(arm)
  teleop::RobotOperatingState operating_state = teleop::RobotOperatingState::disabled;
  /// False: no task state here (a snapshot made by hand), the rings and
  /// straws are where the box starts them. True: the first ring_count /
  /// straw_count entries are the task's, by box index.
  bool has_task = false;
  std::size_t ring_count = 0;
  std::array<RingScene, kMaxRings> rings{};
  std::size_t straw_count = 0;
  std::array<StrawScene, kMaxStraws> straws{};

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
