// The loop thread's own safety duties (docs/teleop.md "Loop thread"): keyboard
// pedals that count only while the GUI keeps posting them, the exception
// boundary around a cycle, and an event queue with a bound. Real thread, real
// clock; waits poll with generous time-outs and nothing asserts on timing.

#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <stdexcept>
#include <vector>

#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/teleop_loop_thread.hpp"

namespace lapsurgie::teleop {
namespace {

constexpr double kGiveUp = 20.0;  // s: only a broken loop takes this long

/// Polls `done` every 2 ms until it holds or kGiveUp passes.
bool eventually(MonotonicClock& clock, const std::function<bool()>& done) {
  const double give_up = clock.now() + kGiveUp;
  while (clock.now() < give_up) {
    if (done()) return true;
    clock.sleep_until(clock.now() + 0.002);
  }
  return done();
}

std::optional<TelemetryRecord> newest(const TeleopLoopThread& loop) { return loop.telemetry().latest(); }

TEST(TeleopLoopSafety, KeyboardPedalsCountOnlyWhileTheGuiKeepsPostingThem) {
  MonotonicClock clock;
  TeleopLoopThread loop(default_config(), clock, [](const CycleResult&) {});
  loop.set_keyboard_pedals_count(true);
  loop.start();
  const Pedals present{false, true, false};
  // The GUI's heartbeat: the held key re-posted.
  EXPECT_TRUE(eventually(clock, [&] {
    loop.post_keyboard_pedals(present);
    const auto record = newest(loop);
    return record && record->pedals.operator_present;
  }));
  // The GUI thread stalls with the key held: no more posts. The key is released.
  EXPECT_TRUE(eventually(clock, [&] {
    const auto record = newest(loop);
    return record && !record->pedals.operator_present;
  }));
  loop.stop();
}

TEST(TeleopLoopSafety, KeyboardPedalsDoNotCountUnlessAllowed) {
  MonotonicClock clock;
  TeleopLoopThread loop(default_config(), clock, [](const CycleResult&) {});
  loop.start();  // set_keyboard_pedals_count not called: a dVRK master's default
  std::uint64_t cursor = 0;
  std::vector<TelemetryRecord> records;
  EXPECT_TRUE(eventually(clock, [&] {
    loop.post_keyboard_pedals(Pedals{true, true, false});
    loop.telemetry().read_since(cursor, records);
    return records.size() > 200;
  }));
  loop.stop();
  for (const TelemetryRecord& record : records) {
    ASSERT_FALSE(record.pedals.operator_present) << "cycle " << record.cycle;
    ASSERT_FALSE(record.pedals.clutch) << "cycle " << record.cycle;
  }
}

TEST(TeleopLoopSafety, AnExceptionInACycleLatchesInternalErrorAndTheLoopGoesOn) {
  MonotonicClock clock;
  std::atomic<int> cycles{0};
  TeleopLoopThread loop(default_config(), clock, [&](const CycleResult&) {
    if (++cycles == 5) throw std::runtime_error("publisher failed");
  });
  loop.start();
  std::vector<Event> events;
  EXPECT_TRUE(eventually(clock, [&] {
    for (Event& e : loop.take_events()) events.push_back(std::move(e));
    return cycles > 50;
  }));
  for (Event& e : loop.take_events()) events.push_back(std::move(e));
  loop.stop();
  EXPECT_EQ(loop.internal_errors(), 1u);
  bool reported = false;
  for (const Event& e : events) {
    reported = reported || (e.name == "internal_error" && e.message.find("publisher failed") != std::string::npos);
  }
  EXPECT_TRUE(reported);
  EXPECT_EQ(newest(loop)->arms[0].state, ArmState::fault);
}

TEST(TeleopLoopSafety, EventsNobodyTakesAreBoundedAndTheDropIsCounted) {
  TeleopConfig config = default_config();
  config.loop_rate = 2000.0;
  MonotonicClock clock;
  TeleopLoopThread loop(config, clock, [](const CycleResult&) {});
  loop.start();
  bool arm_toggle = false;
  // Each engage request of an arm that cannot engage is an event; nobody takes them.
  EXPECT_TRUE(eventually(clock, [&] {
    loop.post_engage(arm_toggle ? Arm::left : Arm::right, true);
    arm_toggle = !arm_toggle;
    return loop.dropped_events() > 0;
  }));
  loop.stop();
  EXPECT_LE(loop.take_events().size(), TeleopLoopThread::kMaxQueuedEvents);
}

}  // namespace
}  // namespace lapsurgie::teleop
