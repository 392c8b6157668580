#pragma once
// The operator's panels of a running session, wired to it: one SessionPump
// (≤ 30 Hz) feeds every panel; the keyboard pedals and every panel's
// buttons forward to the ConsoleControl. The main window only docks them.
// Every call into the session goes through guarded_call (the exception
// boundary: internalError says what failed), and the keyboard pedals'
// state is re-sent every 50 ms as the loop's heartbeat of this thread.

#include <QObject>
#include <QString>
#include <QTimer>
#include <memory>

#include "lapsurgie/devices/console_control.hpp"
#include "lapsurgie/devices/interactive_master.hpp"
#include "lapsurgie/ui/preferences.hpp"

class QWidget;

namespace lapsurgie::ui {

class ArmsPanel;
class ControlsPanel;
class EventsPanel;
class KeyboardPedals;
class LinkPanel;
class MasterPad;
class PlotsPanel;
class RobotPanel;
class SessionPump;
namespace detail {
class GuardedControl;
}

class ConsolePanels : public QObject {
  Q_OBJECT

 public:
  /// Panels are created as children of `window` (docking reparents them).
  /// `hands`: the interactive master's, or null (no master pad).
  ConsolePanels(devices::ConsoleControl& control, const Preferences& preferences,
                std::shared_ptr<devices::InteractiveHands> hands, QWidget* window);
  ~ConsolePanels() override;

  /// Figures change 20 times a second: faster than people read digits, and
  /// the repainting stays a small share of the GUI thread (measured in bench/).
  static constexpr double kDisplayRateHz = 20.0;
  /// The keyboard pedals' heartbeat: the loop lets them go 200 ms after the
  /// last one, so a stalled GUI thread never keeps a pedal pressed.
  static constexpr int kKeyboardHeartbeatMs = 50;
  void start();
  void apply_preferences(const Preferences& preferences);

  [[nodiscard]] ArmsPanel* arms() const { return arms_; }
  [[nodiscard]] LinkPanel* link() const { return link_; }
  [[nodiscard]] EventsPanel* events() const { return events_; }
  [[nodiscard]] ControlsPanel* controls() const { return controls_; }
  [[nodiscard]] PlotsPanel* plots() const { return plots_; }
  /// The G1 bridge's state and requests; says "NO ROBOT BRIDGE" without one.
  [[nodiscard]] RobotPanel* robot() const { return robot_; }
  [[nodiscard]] MasterPad* master_pad() const { return master_pad_; }  ///< null without hands
  [[nodiscard]] SessionPump& pump() const { return *pump_; }
  [[nodiscard]] KeyboardPedals& keyboard_pedals() const { return *keyboard_pedals_; }
  /// The session, guarded: calls made through it never throw into Qt.
  [[nodiscard]] devices::ConsoleControl& control() const;

 signals:
  /// An exception was caught at the boundary (already told to the loop,
  /// which latched internal_error): "<what>: <message>".
  void internalError(const QString& text);

 private:
  void post_keyboard_pedals();

  std::unique_ptr<detail::GuardedControl> guarded_;
  devices::ConsoleControl& control_;  ///< *guarded_
  QTimer keyboard_heartbeat_;
  SessionPump* pump_;
  KeyboardPedals* keyboard_pedals_;
  ArmsPanel* arms_;
  LinkPanel* link_;
  EventsPanel* events_;
  ControlsPanel* controls_;
  PlotsPanel* plots_;
  RobotPanel* robot_;
  MasterPad* master_pad_ = nullptr;
};

}  // namespace lapsurgie::ui
