#pragma once
// The GUI's only window onto a running session: a timer on the GUI thread
// (≤ 30 Hz, architecture.md) that takes the events the loop handed over and
// the telemetry records written since the last tick, and passes them on as
// signals. It never blocks the loop (the ring is lock-free; events are
// handed over with try_lock on the loop's side).

#include <QObject>
#include <QString>
#include <QTimer>
#include <cstdint>
#include <optional>
#include <vector>

#include "lapsurgie/devices/console_control.hpp"

namespace lapsurgie::ui {

/// What one tick brought: every record since the last tick, oldest first.
struct TelemetryBatch {
  std::vector<teleop::TelemetryRecord> records;
  std::uint64_t lost = 0;  ///< records overwritten before this tick could read them
  /// The newest record seen so far (also when this tick brought none).
  std::optional<teleop::TelemetryRecord> latest;
};

class SessionPump : public QObject {
  Q_OBJECT

 public:
  static constexpr double kMaxRateHz = 30.0;

  explicit SessionPump(devices::ConsoleControl& control, QObject* parent = nullptr);

  /// Starts ticking at `rate_hz` (clamped to 1–30 Hz).
  void start(double rate_hz = kMaxRateHz);
  void stop();
  [[nodiscard]] bool running() const { return timer_.isActive(); }
  [[nodiscard]] devices::ConsoleControl& control() const { return control_; }

 public slots:
  /// One tick now (the timer calls it; tests may too).
  void pumpOnce();

 signals:
  /// In arrival order, each event once.
  void eventArrived(const lapsurgie::teleop::Event& event);
  /// After the tick's events. Connect directly (same thread): no copy is queued.
  void telemetryArrived(const lapsurgie::ui::TelemetryBatch& batch);
  /// A tick's display threw (caught: the loop latched internal_error).
  void failed(const QString& text);

 private:
  devices::ConsoleControl& control_;
  QTimer timer_;
  std::uint64_t cursor_ = 0;
  TelemetryBatch batch_;
};

}  // namespace lapsurgie::ui
