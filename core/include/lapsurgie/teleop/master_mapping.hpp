#pragma once
// Master → tool-tip target mapping (teleop.md, "Master → tool-tip target"):
// the relative mapping in the view frame, its re-anchoring on scale changes,
// the optional dVRK-style absolute-orientation mode, and a clutch edge
// detector for the caller. Pure and deterministic: no clock, no I/O.

#include <Eigen/Geometry>
#include <optional>

#include "lapsurgie/teleop/config.hpp"

namespace lapsurgie::teleop {

/// How the tip orientation is being mapped this cycle.
enum class OrientationMode {
  relative,               ///< relative mapping (absolute mode off)
  waiting_for_alignment,  ///< absolute mode requested, master and tip differ by more than the gate
  absolute,               ///< absolute mode engaged: base_R_tt* = base_R_cam · view_R_m
};

struct OrientationState {
  OrientationMode mode = OrientationMode::relative;
  /// rad, angle between the tip target orientation and base_R_cam · view_R_m
  /// (what absolute mode would command); meaningful whenever absolute mode is requested.
  double misalignment = 0.0;
};

/// The relative mapping of one arm:
///   anchor:  m0 = view_T_master · master_T_m,  tt0 = current tip target
///   target:  base_p_tt* = base_p_tt0 + scale · base_R_cam · (view_p_m − view_p_m0)
///            base_R_tt* = base_R_cam · (view_R_m · view_R_m0ᵀ) · cam_R_base · base_R_tt0
/// with view_T_master = (view_R_master, 0). Pass the last *published* target
/// (after speed limiting) as base_T_tt_current so that re-anchoring never
/// moves the published pose: target(master at anchor) == base_T_tt_current.
///
/// Absolute orientation (dVRK): base_R_tt* = base_R_cam · view_R_m. It engages
/// only when the tip target and that orientation agree within the gate; until
/// then the relative orientation mapping is used and the state is
/// waiting_for_alignment. Under the relative mapping the misalignment is
/// constant while engaged (both sides rotate together), so in practice the
/// operator aligns while clutched (tip held, master free; use misalignment())
/// and absolute mode engages on the release anchor. That engagement steps the
/// orientation by up to the gate (≤ 5°); the SpeedLimiter turns it into a ramp.
/// Every anchor re-evaluates the gate (after a clutch the master may have
/// turned freely), except set_scale, which keeps an engaged absolute mode.
/// The position is always relative.
class MasterMapping {
 public:
  /// Throws std::invalid_argument for a non-finite or non-positive scale or gate.
  MasterMapping(const Eigen::Isometry3d& base_T_cam, const Eigen::Matrix3d& view_R_master,
                double scale, bool absolute_orientation = false,
                double absolute_orientation_gate = LimitsConfig{}.absolute_orientation_gate);
  /// base_T_cam, view_R_master, scale, absolute_orientation and limits.absolute_orientation_gate.
  explicit MasterMapping(const TeleopConfig& config);

  /// Stores the anchor (engage, clutch release). master_T_m must be validated upstream.
  void anchor(const Eigen::Isometry3d& master_T_m, const Eigen::Isometry3d& base_T_tt_current);

  /// The tip target for this master pose; nullopt before the first anchor.
  /// Not const: it may engage absolute orientation.
  [[nodiscard]] std::optional<Eigen::Isometry3d> target(const Eigen::Isometry3d& master_T_m);

  /// Changes the scale and re-anchors at (master_T_m, base_T_tt_current) so the
  /// change causes no jump. Returns false (nothing changed) for a non-finite or
  /// non-positive scale; the configured range (0.05–1) is checked by the config.
  bool set_scale(double scale, const Eigen::Isometry3d& master_T_m,
                 const Eigen::Isometry3d& base_T_tt_current);

  /// Requests (or drops) absolute orientation; when requested it waits for alignment.
  void set_absolute_orientation(bool requested);

  /// Angle between base_R_tt and the orientation absolute mode would command for
  /// master_T_m: for the "align the master" display while clutched or ready.
  [[nodiscard]] double misalignment(const Eigen::Isometry3d& master_T_m,
                                    const Eigen::Matrix3d& base_R_tt) const;

  [[nodiscard]] bool anchored() const { return anchored_; }
  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] bool absolute_requested() const { return absolute_requested_; }
  [[nodiscard]] bool absolute_active() const { return state_.mode == OrientationMode::absolute; }
  /// As of the last anchor() or target().
  [[nodiscard]] const OrientationState& orientation_state() const { return state_; }

 private:
  [[nodiscard]] Eigen::Matrix3d absolute_orientation(const Eigen::Isometry3d& master_T_m) const;
  void update_orientation_state(const Eigen::Isometry3d& master_T_m,
                                const Eigen::Matrix3d& base_R_tt);

  Eigen::Matrix3d base_R_cam_;
  Eigen::Matrix3d view_R_master_;
  double scale_;
  bool absolute_requested_;
  double gate_;

  bool anchored_ = false;
  Eigen::Vector3d view_p_m0_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d view_R_m0_ = Eigen::Matrix3d::Identity();
  Eigen::Isometry3d base_T_tt0_ = Eigen::Isometry3d::Identity();
  OrientationState state_;
};

enum class ClutchEdge { none, pressed, released };

/// Edge detector for the clutch pedal, fed once per cycle. The caller's logic:
///   pressed edge / while pressed: publish the held target (the master moves freely);
///   released edge: mapping.anchor(master_T_m, held target), then resume target().
/// Neither edge moves the target: the pose published immediately after an edge
/// equals the one before it (held on press; on release the anchor is the held
/// target, so target() returns exactly it).
class ClutchTracker {
 public:
  explicit ClutchTracker(bool pressed = false) : pressed_(pressed) {}
  /// Feeds this cycle's pedal state; returns the edge, if any.
  ClutchEdge update(bool pressed);
  /// Forgets history (e.g. on engage): no edge is reported for the current state.
  void reset(bool pressed) { pressed_ = pressed; }
  [[nodiscard]] bool pressed() const { return pressed_; }

 private:
  bool pressed_;
};

}  // namespace lapsurgie::teleop
