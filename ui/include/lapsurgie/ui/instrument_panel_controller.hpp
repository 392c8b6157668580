#pragma once
// The instrument panel's logic, without widgets: it holds the instrument
// profile and the technician's tip target, runs the inverse map and hands
// back plain values in display units. Millimetres and degrees exist only
// between this class and the widgets; everything it passes to core is SI.

#include <QObject>
#include <QString>
#include <array>
#include <limits>
#include <optional>

#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/kinematics/status.hpp"

namespace lapsurgie::ui {

/// What the technician types: tip and port in mm, tip orientation in degrees
/// as base_R_tt = Rz(yaw) · Ry(pitch) · Rx(roll).
struct TipTargetInput {
  std::array<double, 3> tip_position_mm{};
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  double yaw_deg = 0.0;
  std::array<double, 3> rcm_mm{};

  friend bool operator==(const TipTargetInput&, const TipTargetInput&) = default;
};

/// A pose as shown: position in mm, canonical (w ≥ 0) quaternion x, y, z, w.
struct PoseDisplay {
  std::array<double, 3> position_mm{};
  std::array<double, 4> quaternion_xyzw{};
};

/// One inverse-map answer in display units. Angles and lengths are NaN when
/// the solver had none (unreachable, invalid); the poses are present only for
/// ok and limited.
struct InverseDisplay {
  kinematics::Status status = kinematics::Status::invalid;
  double theta1_deg = std::numeric_limits<double>::quiet_NaN();
  double theta2_deg = std::numeric_limits<double>::quiet_NaN();
  double insertion_mm = std::numeric_limits<double>::quiet_NaN();
  double position_residual_mm = std::numeric_limits<double>::quiet_NaN();
  double orientation_residual_deg = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  QString message;  ///< the error, or which limit binds; empty when ok
  std::optional<PoseDisplay> handle;
  std::optional<PoseDisplay> wrist;
};

/// The profile in display units.
struct ProfileDisplay {
  QString name;
  QString note;
  double l12_mm = 0.0;
  double l1_mm = 0.0;
  double k = 0.0;
  double theta_max_deg = 0.0;
  std::array<double, 3> t_offset_mm{};
  double w_t_per_m = 0.0;
  double w_a_per_rad = 0.0;
  double jaw_max_deg = 0.0;
};

class InstrumentPanelController : public QObject {
  Q_OBJECT

 public:
  /// Starts with `profile` and default_target(), already solved.
  explicit InstrumentPanelController(kinematics::InstrumentProfile profile,
                                     QObject* parent = nullptr);

  /// A target the shipped profile reaches exactly (status ok) with small
  /// passive angles, so a fresh console shows a meaningful answer at once.
  static TipTargetInput default_target();

  [[nodiscard]] const kinematics::InstrumentProfile& profile() const;
  [[nodiscard]] ProfileDisplay profile_display() const;
  [[nodiscard]] const TipTargetInput& target() const { return target_; }
  [[nodiscard]] const InverseDisplay& result() const { return result_; }

  /// Replaces the profile with the file's and re-solves. On failure the old
  /// profile stays and the returned text says why (file, key and rule).
  std::optional<QString> load_profile_file(const QString& path);

 public slots:
  /// Stores the target and solves it.
  void set_target(const lapsurgie::ui::TipTargetInput& target);
  /// Solves the current target again.
  void solve();

 signals:
  void profile_changed();
  /// The target changed, whoever set it; the fields follow it.
  void target_changed(const lapsurgie::ui::TipTargetInput& target);
  void result_changed(const lapsurgie::ui::InverseDisplay& result);

 private:
  kinematics::InverseMap inverse_map_;
  TipTargetInput target_;
  InverseDisplay result_;
};

}  // namespace lapsurgie::ui
