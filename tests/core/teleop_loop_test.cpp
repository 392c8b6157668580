#include <gtest/gtest.h>

#include <atomic>
#include <optional>
#include <cmath>
#include <thread>
#include <vector>

#include "lapsurgie/teleop/fixed_rate_loop.hpp"
#include "lapsurgie/teleop/phase_aligner.hpp"
#include "lapsurgie/teleop/telemetry_ring.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/realtime.hpp"
#include "lapsurgie/teleop/teleop_loop_thread.hpp"

namespace lapsurgie::teleop {
namespace {

TEST(TeleopLoop, CyclesRunAtAbsoluteDeadlinesOnTheManualClock) {
  ManualClock clock(100.0);
  FixedRateLoop loop(clock, 500.0);
  std::vector<double> due;
  std::atomic<bool> stop{false};
  loop.run([&](const CycleTiming& timing) {
    due.push_back(timing.due);
    EXPECT_DOUBLE_EQ(timing.lateness, 0.0);
    clock.advance(0.0005);  // 0.5 ms of compute, inside the 2 ms period
  }, stop, 1000);
  ASSERT_EQ(due.size(), 1000u);
  for (std::size_t k = 0; k < due.size(); ++k) {
    EXPECT_NEAR(due[k], 100.0 + 0.002 * static_cast<double>(k), 1e-9);
  }
  EXPECT_EQ(loop.statistics().cycles, 1000u);
  EXPECT_EQ(loop.statistics().missed_deadlines, 0u);
  EXPECT_NEAR(loop.statistics().compute.quantile(0.5), 0.0005, 1.1e-6);
}

TEST(TeleopLoop, OverrunsCountMissedDeadlinesAndSkipAhead) {
  ManualClock clock;
  FixedRateLoop loop(clock, 1000.0);
  std::vector<double> due;
  std::atomic<bool> stop{false};
  loop.run([&](const CycleTiming& timing) {
    due.push_back(timing.due);
    clock.advance(timing.index == 3 ? 0.0035 : 0.0001);  // cycle 3 takes 3.5 periods
  }, stop, 6);
  EXPECT_EQ(loop.statistics().missed_deadlines, 3u);
  // After the overrun the loop resumes at the first deadline still ahead, no burst.
  EXPECT_NEAR(due[4], 0.007, 1e-12);
  EXPECT_NEAR(due[5], 0.008, 1e-12);
}

TEST(TeleopLoop, LatenessIsMeasuredAgainstTheDeadline) {
  ManualClock clock;
  FixedRateLoop loop(clock, 100.0);
  std::atomic<bool> stop{false};
  double worst = 0.0;
  loop.run([&](const CycleTiming& timing) {
    worst = std::max(worst, timing.lateness);
    clock.advance(0.001);
  }, stop, 10);
  EXPECT_DOUBLE_EQ(worst, 0.0);
  EXPECT_EQ(loop.statistics().lateness.count(), 10u);
}

TEST(TeleopLoop, StopEndsTheLoop) {
  ManualClock clock;
  FixedRateLoop loop(clock, 1000.0);
  std::atomic<bool> stop{false};
  loop.run([&](const CycleTiming& timing) {
    if (timing.index == 41) stop = true;
  }, stop);
  EXPECT_EQ(loop.statistics().cycles, 42u);
}

TEST(TeleopLoop, RejectsNonPositiveRates) {
  ManualClock clock;
  EXPECT_THROW(FixedRateLoop(clock, 0.0), std::invalid_argument);
  EXPECT_THROW(FixedRateLoop(clock, -5.0), std::invalid_argument);
}

TEST(TeleopLoop, ShiftPhaseMovesEveryLaterDeadline) {
  ManualClock clock(0.0);
  FixedRateLoop loop(clock, 1000.0);
  std::vector<double> dues;
  std::atomic<bool> stop{false};
  loop.run([&](const CycleTiming& timing) {
    dues.push_back(timing.due);
    if (timing.index == 2) loop.shift_phase(-0.0002);
  }, stop, 5);
  ASSERT_EQ(dues.size(), 5u);
  EXPECT_NEAR(dues[2], 0.002, 1e-12);
  EXPECT_NEAR(dues[3], 0.0028, 1e-12);
  EXPECT_NEAR(dues[4], 0.0038, 1e-12);
  EXPECT_EQ(loop.statistics().missed_deadlines, 0u);
}

TEST(PhaseAligner, NudgesTowardsTheTargetLagWithinItsBound) {
  const PhaseAligner aligner(0.001, PhaseAlignerOptions{150e-6, 0.1, 0.05});
  EXPECT_NEAR(aligner.correction(1.0, 1.0 - 0.000650), -0.1 * 0.0005, 1e-12) << "late: earlier";
  EXPECT_NEAR(aligner.correction(1.0, 1.0 - 0.000100), 0.1 * 0.00005, 1e-12) << "too close: later";
  EXPECT_NEAR(aligner.correction(1.0, 1.0 - 0.000999), -0.05 * 0.001, 1e-12) << "bounded";
  EXPECT_EQ(aligner.correction(1.0, 1.0 - 0.0015), 0.0) << "no sample in the last period";
  EXPECT_EQ(aligner.correction(1.0, 1.0 + 0.0001), 0.0) << "from the future: ignored";
}

// A 1 kHz master whose samples arrive 0.7 ms after the loop's deadlines: a
// free-running loop leaves every sample waiting 0.3 ms… or, at another
// phase, 0.9 ms, for ever. With the aligner the wait settles at the target.
TEST(PhaseAligner, LocksAFixedRateLoopBehindTheMasterStream) {
  for (const double arrival_phase : {0.0001, 0.0004, 0.0007, 0.00095}) {
    ManualClock clock(0.0);
    FixedRateLoop loop(clock, 1000.0);
    const PhaseAligner aligner(loop.period());
    std::vector<double> lags;
    std::atomic<bool> stop{false};
    loop.run([&](const CycleTiming& timing) {
      // The newest sample at this cycle's start: arrivals at k·1 ms + phase.
      const double newest = std::floor((timing.started - arrival_phase) / 0.001) * 0.001 + arrival_phase;
      lags.push_back(timing.started - newest);
      loop.shift_phase(aligner.correction(timing.started, newest));
    }, stop, 400);
    ASSERT_EQ(lags.size(), 400u);
    for (std::size_t k = 300; k < lags.size(); ++k) {
      ASSERT_NEAR(lags[k], PhaseAlignerOptions{}.target_lag, 5e-6) << "phase " << arrival_phase << " cycle " << k;
    }
    EXPECT_EQ(loop.statistics().missed_deadlines, 0u) << "phase " << arrival_phase;
  }
}

TEST(LatencyHistogram, QuantilesToTheBinWidth) {
  LatencyHistogram histogram;
  for (int i = 1; i <= 1000; ++i) histogram.add(i * 1e-6);
  EXPECT_NEAR(histogram.quantile(0.5), 500e-6, 1.1e-6);
  EXPECT_NEAR(histogram.quantile(0.99), 990e-6, 1.1e-6);
  EXPECT_NEAR(histogram.quantile(1.0), 1000e-6, 1e-12);
  histogram.add(1.0);  // overflow bin
  EXPECT_DOUBLE_EQ(histogram.quantile(1.0), 1.0);
}

struct Record {
  std::uint64_t index;
  double values[6];
  std::uint64_t check;  // index repeated: a torn copy would disagree
};

TEST(TelemetryRing, ReadersGetEveryRecordInOrderUntilOverwritten) {
  TelemetryRing<Record, 8> ring;
  std::uint64_t cursor = 0;
  std::vector<Record> out;
  for (std::uint64_t i = 0; i < 5; ++i) ring.push(Record{i, {}, i});
  EXPECT_EQ(ring.read_since(cursor, out), 0u);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out.back().index, 4u);
  for (std::uint64_t i = 5; i < 25; ++i) ring.push(Record{i, {}, i});
  out.clear();
  EXPECT_EQ(ring.read_since(cursor, out), 12u);  // 20 new, 8 kept
  ASSERT_EQ(out.size(), 8u);
  EXPECT_EQ(out.front().index, 17u);
  EXPECT_EQ(out.back().index, 24u);
}

TEST(TelemetryRing, ConcurrentReaderNeverSeesATornRecord) {
  static TelemetryRing<Record, 64> ring;
  constexpr std::uint64_t kRecords = 200000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t i = 0; i < kRecords; ++i) {
      Record r{i, {}, i};
      for (double& v : r.values) v = static_cast<double>(i);
      ring.push(r);
    }
    done = true;
  });
  std::uint64_t cursor = 0;
  std::uint64_t last = 0;
  std::uint64_t received = 0;
  std::vector<Record> out;
  while (!done || cursor < ring.written()) {
    out.clear();
    ring.read_since(cursor, out);
    for (const Record& r : out) {
      ASSERT_EQ(r.check, r.index);
      for (double v : r.values) ASSERT_EQ(v, static_cast<double>(r.index));
      if (received > 0) {
        ASSERT_GT(r.index, last);
      }
      last = r.index;
      ++received;
    }
  }
  writer.join();
  EXPECT_GT(received, 0u);
  EXPECT_EQ(last, kRecords - 1);
}

}  // namespace
}  // namespace lapsurgie::teleop

namespace lapsurgie::teleop {
namespace {

// The real thread on the real clock: inputs posted from another thread reach
// the cycle, telemetry and events come back, and stop() ends it. Waits poll
// with a generous timeout; nothing asserts on timing.
TEST(TeleopLoopThread, RunsTheCycleInItsOwnThreadOnTheMonotonicClock) {
  MonotonicClock clock;
  std::atomic<std::uint64_t> sunk{0};
  TeleopLoopThread loop(default_config(), clock, [&](const CycleResult&) { ++sunk; });
  loop.post_robot_operating_state(RobotOperatingState::enabled);
  loop.post_pedals(Pedals{false, true, false});
  loop.start();
  std::vector<Event> events;
  std::uint64_t cursor = 0;
  std::vector<TelemetryRecord> records;
  const double give_up = clock.now() + 10.0;
  bool ready = false;
  while (!ready && clock.now() < give_up) {
    for (Arm arm : kArms) loop.post_measured_state(arm, loop.now());
    for (Event& e : loop.take_events()) {
      ready = ready || e.name == "arm_ready";
      events.push_back(std::move(e));
    }
    loop.telemetry().read_since(cursor, records);
    clock.sleep_until(clock.now() + 0.002);
  }
  loop.stop();
  EXPECT_TRUE(ready) << "the posted robot state and link must make the arms ready";
  ASSERT_FALSE(records.empty());
  EXPECT_EQ(sunk.load(), loop.statistics().cycles);
  for (std::size_t i = 1; i < records.size(); ++i) EXPECT_GT(records[i].cycle, records[i - 1].cycle);
  EXPECT_EQ(records.back().arms[0].state, ArmState::ready);
}

// A quick tap of the clutch changes no pedal level, only the tap count: the
// loop must hand it on all the same (each new tap re-anchors).
TEST(TeleopLoopThread, AClutchTapWithNoLevelChangeReachesTheCycle) {
  MonotonicClock clock;
  TeleopLoopThread loop(default_config(), clock, [](const CycleResult&) {});
  loop.post_pedals(Pedals{false, true, false});
  loop.start();
  std::uint64_t cursor = 0;
  std::vector<TelemetryRecord> records;
  std::optional<Pedals> applied;
  const double give_up = clock.now() + 10.0;  // a hang, not a timing limit
  const auto wait_for = [&](auto&& done) {
    while (!(applied && done(*applied)) && clock.now() < give_up) {
      records.clear();
      loop.telemetry().read_since(cursor, records);
      if (!records.empty()) applied = records.back().pedals;
      clock.sleep_until(clock.now() + 0.002);
    }
  };
  // First the levels alone are in use, then the same levels with a tap.
  wait_for([](const Pedals& p) { return p.operator_present; });
  ASSERT_TRUE(applied && applied->operator_present && applied->clutch_taps == 0);
  Pedals tapped{false, true, false};
  tapped.clutch_taps = 1;
  loop.post_pedals(tapped);
  wait_for([](const Pedals& p) { return p.clutch_taps == 1; });
  loop.stop();
  ASSERT_TRUE(applied.has_value());
  EXPECT_EQ(applied->clutch_taps, 1u);
  EXPECT_FALSE(applied->clutch);
  EXPECT_TRUE(applied->operator_present);
}

// What the loop thread got is known when start() returns: the console warns
// at start from it. The expectation is what this process may have (SCHED_FIFO
// as root or with an rtprio limit), asked for by a plain thread first.
TEST(TeleopLoopThread, RealtimeIsSettledWhenStartReturns) {
  bool may_have_fifo = false;
  std::thread probe([&] { may_have_fifo = make_current_thread_realtime(); });
  probe.join();
  MonotonicClock clock;
  TeleopLoopThread loop(default_config(), clock, [](const CycleResult&) {});
  loop.start();
  const bool realtime = loop.realtime();
  loop.stop();
  EXPECT_EQ(realtime, may_have_fifo) << "SCHED_FIFO " << (may_have_fifo ? "is" : "is not") << " granted here";
}

}  // namespace
}  // namespace lapsurgie::teleop
