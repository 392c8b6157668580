#pragma once
// The Controls panel: the operator's requests (engage / disengage per arm
// and both, motion scale, orientation mode) forwarded to ConsoleControl,
// with window-wide shortcuts (Ctrl+L / Ctrl+R / Ctrl+B engage, Esc
// disengages both), and the pedals as the loop saw them, each labelled with
// its keyboard key. The supervisor decides; this panel only asks and shows.

#include <QString>
#include <QWidget>
#include <array>
#include <optional>

#include "lapsurgie/devices/console_control.hpp"
#include "lapsurgie/ui/keyboard_pedals.hpp"
#include "lapsurgie/ui/preferences.hpp"

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QRadioButton;
class QShortcut;

namespace lapsurgie::ui {

struct TelemetryBatch;

class ControlsPanel : public QWidget {
  Q_OBJECT

 public:
  /// Batches during which a requested scale is shown before the loop's own
  /// (the loop applies it on its next cycle; ~1 s at 30 Hz).
  static constexpr int kScaleConfirmBatches = 30;

  ControlsPanel(devices::ConsoleControl& control, const Preferences& preferences, QWidget* parent = nullptr);

  [[nodiscard]] QPushButton* engageButton(teleop::Arm arm) const { return engage_[teleop::index_of(arm)]; }
  [[nodiscard]] QPushButton* disengageButton(teleop::Arm arm) const {
    return disengage_[teleop::index_of(arm)];
  }
  [[nodiscard]] QPushButton* engageBothButton() const { return engage_both_; }
  [[nodiscard]] QPushButton* disengageBothButton() const { return disengage_both_; }
  [[nodiscard]] QDoubleSpinBox* scaleSpinBox() const { return scale_; }
  [[nodiscard]] QLabel* scaleErrorLabel() const { return scale_error_; }
  [[nodiscard]] QRadioButton* relativeButton() const { return relative_; }
  [[nodiscard]] QRadioButton* absoluteButton() const { return absolute_; }
  /// Text "Clutch [F6]" + state word; property "pressed" (bool).
  [[nodiscard]] QLabel* pedalIndicator(Pedal pedal) const {
    return pedal_indicators_[static_cast<std::size_t>(pedal)];
  }

 public slots:
  void showTelemetry(const lapsurgie::ui::TelemetryBatch& batch);
  void setPreferences(const lapsurgie::ui::Preferences& preferences);

 private:
  QPushButton* add_button(const QString& text, const QString& object_name);
  void engage(std::optional<teleop::Arm> arm, bool engage);
  void request_scale(double scale);
  void show_scale(double scale);
  void show_pedals(const teleop::Pedals& pedals);

  devices::ConsoleControl& control_;
  Preferences preferences_;
  std::array<QPushButton*, 2> engage_{};
  std::array<QPushButton*, 2> disengage_{};
  QPushButton* engage_both_ = nullptr;
  QPushButton* disengage_both_ = nullptr;
  QDoubleSpinBox* scale_ = nullptr;
  QLabel* scale_error_ = nullptr;
  QRadioButton* relative_ = nullptr;
  QRadioButton* absolute_ = nullptr;
  std::array<QLabel*, 3> pedal_indicators_{};
  std::optional<teleop::Pedals> shown_pedals_;
  std::optional<double> requested_scale_;
  int batches_since_request_ = 0;
};

}  // namespace lapsurgie::ui
