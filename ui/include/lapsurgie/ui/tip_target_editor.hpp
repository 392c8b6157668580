#pragma once
// The fields a technician types a tool-tip target and a port (RCM) into.
// Values are in mm and degrees; the controller converts them.

#include <QGroupBox>
#include <array>

#include "lapsurgie/ui/instrument_panel_controller.hpp"

class QDoubleSpinBox;
class QPushButton;

namespace lapsurgie::ui {

class TipTargetEditor : public QGroupBox {
  Q_OBJECT

 public:
  explicit TipTargetEditor(QWidget* parent = nullptr);

  /// Shows `target` without announcing it as an entry.
  void set_target(const TipTargetInput& target);
  [[nodiscard]] TipTargetInput target() const;

 signals:
  /// The user confirmed a target: Enter or focus change in a field, or Solve.
  void target_entered(const lapsurgie::ui::TipTargetInput& target);

 private:
  void announce();

  std::array<QDoubleSpinBox*, 3> tip_position_;
  std::array<QDoubleSpinBox*, 3> roll_pitch_yaw_;
  std::array<QDoubleSpinBox*, 3> rcm_;
  QPushButton* solve_;
};

}  // namespace lapsurgie::ui
