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

namespace lapsurgie::ui {

ConsolePanels::ConsolePanels(devices::ConsoleControl& control, const Preferences& preferences,
                             std::shared_ptr<devices::InteractiveHands> hands, QWidget* window)
    : QObject(window),
      control_(control),
      pump_(new SessionPump(control, this)),
      keyboard_pedals_(new KeyboardPedals(preferences, this)),
      arms_(new ArmsPanel(control.config(), preferences.warning_band_deg, window)),
      link_(new LinkPanel(control, window)),
      events_(new EventsPanel(control, window)),
      controls_(new ControlsPanel(control, preferences, window)),
      plots_(new PlotsPanel(control.config(), preferences.warning_band_deg, window)),
      robot_(new RobotPanel(control, window)) {
  if (hands) master_pad_ = new MasterPad(std::move(hands), control.config(), window);
  // Same thread: direct connections, the batch is passed by reference.
  connect(pump_, &SessionPump::telemetryArrived, arms_, &ArmsPanel::showTelemetry);
  connect(pump_, &SessionPump::telemetryArrived, link_, &LinkPanel::showTelemetry);
  connect(pump_, &SessionPump::telemetryArrived, events_, &EventsPanel::showTelemetry);
  connect(pump_, &SessionPump::telemetryArrived, controls_, &ControlsPanel::showTelemetry);
  connect(pump_, &SessionPump::telemetryArrived, plots_, &PlotsPanel::appendTelemetry);
  connect(pump_, &SessionPump::telemetryArrived, robot_, &RobotPanel::showTelemetry);
  connect(pump_, &SessionPump::eventArrived, events_, &EventsPanel::addEvent);
  connect(keyboard_pedals_, &KeyboardPedals::pedalsChanged, this,
          [this](const teleop::Pedals& pedals) { control_.set_keyboard_pedals(pedals); });
}

ConsolePanels::~ConsolePanels() {
  // The keyboard stand-ins let go: no pedal stays pressed after the window.
  control_.set_keyboard_pedals(teleop::Pedals{});
}

void ConsolePanels::start() { pump_->start(kDisplayRateHz); }

void ConsolePanels::apply_preferences(const Preferences& preferences) {
  keyboard_pedals_->setPreferences(preferences);
  controls_->setPreferences(preferences);
  arms_->setWarningBand(preferences.warning_band_deg);
  plots_->setWarningBand(preferences.warning_band_deg);
}

}  // namespace lapsurgie::ui
