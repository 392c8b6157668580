#pragma once
// The master pad: a mouse-and-keyboard stand-in for the two MTMs, for people
// who run the demo without a dVRK. It moves the simulated hands
// (devices::InteractiveHands, streamed by the interactive master) in the VIEW
// frame — what the endoscope image shows: drag right and the tip goes right
// in the image — and converts to the master frame with the configuration's
// view_R_master. Moves are bounded and come in small steps, so that the
// supervisor sees a hand, not a jump; it still validates every sample.

#include <Eigen/Core>
#include <QPointF>
#include <QWidget>
#include <array>
#include <memory>

#include "lapsurgie/devices/interactive_master.hpp"
#include "lapsurgie/teleop/config.hpp"

class QAbstractButton;
class QLabel;
class QSlider;

namespace lapsurgie::ui {

namespace detail {
class MasterPadCanvas;
}

class MasterPad : public QWidget {
  Q_OBJECT

 public:
  static constexpr double kGainMPerPixel = 0.5e-3;  ///< hand motion per pixel of drag
  static constexpr double kWheelStepM = 2e-3;       ///< hand motion per wheel notch
  /// Largest hand step per input event: far below the supervisor's 20 mm jump fault.
  static constexpr double kMaxStepM = 4e-3;
  static constexpr double kRangeM = 0.150;  ///< per axis, from the start pose
  static constexpr double kGripperMaxDeg = 60.0;

  /// `hands` must not be null (without hands the pad shows so and stays inactive).
  /// The hands' poses at construction are the start poses of the range.
  MasterPad(std::shared_ptr<devices::InteractiveHands> hands, const teleop::TeleopConfig& config,
            QWidget* parent = nullptr);

  [[nodiscard]] teleop::Arm selectedArm() const { return selected_; }
  /// The hand's displacement from its start pose in the view frame (m).
  [[nodiscard]] Eigen::Vector3d viewOffset(teleop::Arm arm) const { return view_offsets_m_[teleop::index_of(arm)]; }
  /// The selected hand is at the edge of its range (the pad says so).
  [[nodiscard]] bool atEdge() const;

  void selectArm(teleop::Arm arm);
  /// Moves the selected hand by `view_step_m` (view frame): a step longer
  /// than kMaxStepM is shortened to it, the result is kept within ±kRangeM.
  void moveSelectedHand(const Eigen::Vector3d& view_step_m);
  /// Sets the selected hand's gripper (rad, 0–60°).
  void setGripper(double gripper_rad);

 signals:
  /// A hand moved, its gripper changed or another arm was selected.
  void handsChanged();

 protected:
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void on_drag(QPointF pixels, Qt::MouseButton button);
  void show_state();

  std::shared_ptr<devices::InteractiveHands> hands_;
  Eigen::Matrix3d view_R_master_;
  std::array<Eigen::Isometry3d, 2> start_master_T_m_;
  std::array<Eigen::Vector3d, 2> view_offsets_m_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  teleop::Arm selected_ = teleop::Arm::left;
  std::array<QAbstractButton*, 2> arm_buttons_{};
  detail::MasterPadCanvas* canvas_;
  QSlider* gripper_slider_;
  QLabel* gripper_label_;
  QLabel* edge_message_;
};

}  // namespace lapsurgie::ui
