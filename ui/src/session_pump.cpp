#include "lapsurgie/ui/session_pump.hpp"

#include <algorithm>
#include <cmath>

#include "lapsurgie/ui/guarded_call.hpp"

namespace lapsurgie::ui {

SessionPump::SessionPump(devices::ConsoleControl& control, QObject* parent)
    : QObject(parent), control_(control) {
  timer_.setTimerType(Qt::PreciseTimer);
  connect(&timer_, &QTimer::timeout, this, &SessionPump::pumpOnce);
}

void SessionPump::start(double rate_hz) {
  const double rate = std::clamp(rate_hz, 1.0, kMaxRateHz);
  timer_.start(static_cast<int>(std::lround(1000.0 / rate)));
}

void SessionPump::stop() { timer_.stop(); }

void SessionPump::pumpOnce() {
  // A timer's slot: nothing may be thrown back into Qt's event loop.
  const auto failure = guarded_call(control_, "session display", [this] {
    control_.poll([this](const teleop::Event& event) { emit eventArrived(event); });
    batch_.records.clear();
    batch_.lost = control_.telemetry().read_since(cursor_, batch_.records);
    if (!batch_.records.empty()) batch_.latest = batch_.records.back();
    emit telemetryArrived(batch_);
  });
  if (failure) emit failed(*failure);
}

}  // namespace lapsurgie::ui
