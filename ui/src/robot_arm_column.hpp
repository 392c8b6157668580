#pragma once
// One G1 arm on the Robot panel, read from a metre away: FOLLOWING or
// HOLDING as a word on a coloured band with the cause and the bridge's own
// message, the IK's status and residual, then one bar per joint against
// its URDF limits (name and measured value over it).

#include <QFrame>
#include <QString>
#include <array>

#include "lapsurgie/teleop/types.hpp"
#include "lapsurgie/ui/robot_display.hpp"

class QLabel;

namespace lapsurgie::ui::detail {

class JointBar;

class RobotArmColumn : public QFrame {
  Q_OBJECT
  Q_PROPERTY(QString modeText READ modeText)
  /// tone_name() of the mode band: "ok", "caution", "fault", "neutral".
  Q_PROPERTY(QString modeTone READ modeTone)

 public:
  static constexpr std::size_t kJoints = kG1ArmJointShortNames.size();

  explicit RobotArmColumn(teleop::Arm arm, QWidget* parent = nullptr);

  void show_arm(const BridgeArmDisplay& display);

  [[nodiscard]] QString modeText() const { return display_.mode_text; }
  [[nodiscard]] QString modeTone() const { return tone_name(display_.mode_tone); }
  [[nodiscard]] JointBar* bar(std::size_t joint) const { return joints_.at(joint).bar; }

 private:
  struct JointRow {
    QLabel* name = nullptr;
    QLabel* value = nullptr;
    JointBar* bar = nullptr;
  };
  void show_joint(JointRow& row, const JointDisplay* joint, bool stale);

  BridgeArmDisplay display_;
  bool shown_once_ = false;
  QLabel* mode_;
  QLabel* cause_;
  QLabel* message_;
  QLabel* ik_;
  std::array<JointRow, kJoints> joints_{};
};

}  // namespace lapsurgie::ui::detail
