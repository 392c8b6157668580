#include "lapsurgie/ui/console_panels.hpp"

#include <QWidget>

#include "lapsurgie/ui/arms_panel.hpp"
#include "lapsurgie/ui/controls_panel.hpp"
#include "lapsurgie/ui/events_panel.hpp"
#include "lapsurgie/ui/keyboard_pedals.hpp"
#include "lapsurgie/ui/link_panel.hpp"
#include "lapsurgie/ui/master_pad.hpp"
#include "lapsurgie/ui/plots_panel.hpp"
#include "lapsurgie/ui/robot_panel.hpp"
#include "lapsurgie/ui/session_pump.hpp"
#include "guarded_control.hpp"

namespace lapsurgie::ui {

ConsolePanels::ConsolePanels(devices::ConsoleControl& control, const Preferences& preferences,
                             std::shared_ptr<devices::InteractiveHands> hands, QWidget* window)
    : QObject(window),
      guarded_(std::make_unique<detail::GuardedControl>(control,
                                                        [this](const QString& text) { emit internalError(text); })),
      control_(*guarded_),
      pump_(new SessionPump(control_, this)),
      keyboard_pedals_(new KeyboardPedals(preferences, this)),
      arms_(new ArmsPanel(control_.config(), preferences.warning_band_deg, window)),
      link_(new LinkPanel(control_, window)),
      events_(new EventsPanel(control_, window)),
      controls_(new ControlsPanel(control_, preferences, window)),
      plots_(new PlotsPanel(control_.config(), preferences.warning_band_deg, window)),
      robot_(new RobotPanel(control_, window)) {
  if (hands) master_pad_ = new MasterPad(std::move(hands), control_.config(), window);
  // Same thread: direct connections, the batch is passed by reference.
  connect(pump_, &SessionPump::telemetryArrived, arms_, &ArmsPanel::showTelemetry);
  connect(pump_, &SessionPump::telemetryArrived, link_, &LinkPanel::showTelemetry);
  connect(pump_, &SessionPump::telemetryArrived, events_, &EventsPanel::showTelemetry);
  connect(pump_, &SessionPump::telemetryArrived, controls_, &ControlsPanel::showTelemetry);
  connect(pump_, &SessionPump::telemetryArrived, plots_, &PlotsPanel::appendTelemetry);
  connect(pump_, &SessionPump::telemetryArrived, robot_, &RobotPanel::showTelemetry);
  connect(pump_, &SessionPump::eventArrived, events_, &EventsPanel::addEvent);
  connect(pump_, &SessionPump::failed, this, &ConsolePanels::internalError);
  connect(keyboard_pedals_, &KeyboardPedals::pedalsChanged, this,
          [this](const teleop::Pedals& pedals) { control_.set_keyboard_pedals(pedals); });
  connect(&keyboard_heartbeat_, &QTimer::timeout, this, &ConsolePanels::post_keyboard_pedals);
}

ConsolePanels::~ConsolePanels() {
  keyboard_heartbeat_.stop();
  // The keyboard stand-ins let go: no pedal stays pressed after the window.
  control_.set_keyboard_pedals(teleop::Pedals{});
}

devices::ConsoleControl& ConsolePanels::control() const { return control_; }

void ConsolePanels::post_keyboard_pedals() { control_.set_keyboard_pedals(keyboard_pedals_->pedals()); }

void ConsolePanels::start() {
  pump_->start(kDisplayRateHz);
  keyboard_heartbeat_.start(kKeyboardHeartbeatMs);
}

void ConsolePanels::apply_preferences(const Preferences& preferences) {
  keyboard_pedals_->setPreferences(preferences);
  controls_->setPreferences(preferences);
  arms_->setWarningBand(preferences.warning_band_deg);
  plots_->setWarningBand(preferences.warning_band_deg);
}

}  // namespace lapsurgie::ui
