#pragma once
// The peg-transfer task in the simulator (docs/study.md, "The simulated
// task"): the trainer box's rings can be grasped by a tool tip and follow
// it, are let go when the jaws open (handed to the other tool, dropped onto
// a peg or onto the floor), straws under them can be pushed along, and the
// paper's six error rules watch all of it. Fed each step with the two tool
// tips (base_T_tt's origin) and jaw openings; what happened comes out as
// TaskEvents, in order. No clocks, threads or DDS.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "lapsurgie/sim/scene_snapshot.hpp"
#include "lapsurgie/sim/task_events.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::sim {

/// The rules' thresholds (docs/study.md, "The simulated task"); SI units.
namespace peg_transfer {
inline constexpr double kDeg = 3.14159265358979323846 / 180.0;
inline constexpr double kCaptureTolerance = 0.004;  ///< tip to rim centreline for touch / grasp, m
inline constexpr double kNearMiss = 0.010;          ///< closing this near a rim, no grasp: failed pick-up
inline constexpr double kJawOpen = 20.0 * kDeg;     ///< a closing starts at or above this
inline constexpr double kJawClosed = 10.0 * kDeg;   ///< … and grasps when it falls below this
inline constexpr double kJawRelease = 15.0 * kDeg;  ///< opening past this lets the ring go
inline constexpr double kStretchTolerance = 0.001;  ///< beyond the peg clearance, m
inline constexpr double kHandoffStretch = 0.005;    ///< tip distance growth while both hold, m
inline constexpr double kFloorContact = 0.001;      ///< tip below floor + this: collision
inline constexpr double kRingFloorContact = 0.0005; ///< held ring below the floor by this: collision
inline constexpr double kToolContact = 0.003;       ///< tips closer than this: collision
inline constexpr double kStrawMoved = 0.005;        ///< straw displaced beyond this: error
}  // namespace peg_transfer

/// One arm's tool as the task sees it.
struct TaskTool {
  Eigen::Isometry3d base_T_tt = Eigen::Isometry3d::Identity();  ///< origin: the tool-tip point
  double jaw = 0.0;                                             ///< rad
};

class PegTransferTask {
 public:
  /// Rings and straws at the box's start poses (its sizes must be within
  /// kMaxRings / kMaxStraws, as parse_trainer_box ensures).
  explicit PegTransferTask(const TrainerBox& box);

  /// Advances the task to `t` with the tools where they are now; events go
  /// to take_events().
  void step(double t, const std::array<TaskTool, 2>& tools);
  /// Rings and straws back to the start, nothing held, every episode and
  /// touch forgotten (the next touch is told again). Jaw history is kept.
  void reset(double t);

  /// Events since the last call, in order.
  std::vector<TaskEvent> take_events();

  /// Writes the rings and straws into `snapshot` (has_task, counts, poses).
  void fill(SceneSnapshot& snapshot) const;

  [[nodiscard]] const Eigen::Isometry3d& base_T_ring(int ring) const;
  [[nodiscard]] std::optional<teleop::Arm> holder(int ring) const;  ///< the arm it follows
  [[nodiscard]] bool held_by(int ring, teleop::Arm arm) const;
  /// The peg it rests on, or while held the peg it is still around; -1: none.
  [[nodiscard]] int peg_of(int ring) const;
  [[nodiscard]] const Eigen::Vector3d& straw_center(int straw) const;
  [[nodiscard]] std::size_t ring_count() const { return rings_.size(); }
  [[nodiscard]] std::size_t straw_count() const { return straws_.size(); }

 private:
  struct RingState {
    Eigen::Isometry3d base_T_ring = Eigen::Isometry3d::Identity();
    std::array<bool, 2> held{};
    std::array<Eigen::Isometry3d, 2> tt_T_ring{Eigen::Isometry3d::Identity(),
                                               Eigen::Isometry3d::Identity()};
    int leader = -1;         ///< arm index it follows, -1: at rest
    int resting_peg = -1;    ///< where it came to rest, -1: floor / held
    int around_peg = -1;     ///< its peg while around it (stretch rule)
    bool touched = false;
    bool stretching_on_peg = false;
    double handoff_distance = 0.0;  ///< tip distance at the second grasp
    bool stretch_handoff_told = false;
  };
  struct StrawState {
    Eigen::Vector3d base_p_center = Eigen::Vector3d::Zero();
    bool told = false;
  };
  struct ToolState {
    Eigen::Vector3d base_p_tip = Eigen::Vector3d::Zero();
    Eigen::Isometry3d base_T_tt = Eigen::Isometry3d::Identity();
    double jaw = 0.0;
    bool opened = false;           ///< jaw was at or above kJawOpen since the last closing
    std::vector<bool> contact;     ///< collision episodes: pegs, then floor
  };

  // peg_transfer_task.cpp: touch, grasp, release, rest.
  void touches(double t);
  void jaws(double t, std::size_t arm);
  void close_jaws(double t, std::size_t arm);
  void release(double t, std::size_t arm, int ring);
  void come_to_rest(double t, std::size_t arm, int ring);
  void follow();
  [[nodiscard]] double support_z(const Eigen::Vector3d& base_p_center, int ring, int peg) const;
  void place_at_start();
  // peg_transfer_rules.cpp: the error rules that watch motion.
  void stretch_on_pegs(double t);
  void stretch_during_handoff(double t);
  void collisions(double t);
  void straws(double t);
  void emit(double t, TaskEventKind kind, int arm, int ring, int peg, std::string detail);
  void error(double t, study::ErrorType type, int arm, int ring, int peg, std::string detail);

  TrainerBox box_;
  std::vector<RingState> rings_;
  std::vector<StrawState> straws_;
  std::array<ToolState, 2> tools_;
  bool tools_in_contact_ = false;
  std::vector<TaskEvent> events_;
};

}  // namespace lapsurgie::sim
