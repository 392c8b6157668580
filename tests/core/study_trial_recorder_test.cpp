// The trial recorder: started by touch or key, stopped by the last ring on
// its target or by key, tallies with undo, suggested errors confirmed or
// dismissed, the time from the simulator's clock or the injected one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lapsurgie/sim/shipped_trainer_box.hpp"
#include "lapsurgie/study/trial_recorder.hpp"

namespace {

using lapsurgie::sim::TaskEvent;
using lapsurgie::sim::TaskEventKind;
using lapsurgie::study::ErrorType;
using lapsurgie::study::Platform;
using lapsurgie::study::TrialRecorder;
using lapsurgie::study::TrialRecorderSettings;
using lapsurgie::study::TrialState;

struct FakeClock {
  double now = 100.0;
  TrialRecorder::Clock clock() {
    return [this] { return now; };
  }
};


TaskEvent error_event(double t, ErrorType type) {
  TaskEvent e = make_task_event(t, TaskEventKind::error, 0);
  e.error = type;
  e.detail = "ring 0 test";
  return e;
}

/// Two rings, four pegs in two rows: 0 across from 1, 2 across from 3.
TrialRecorderSettings two_rings() { return TrialRecorderSettings{2, {1, 0, 3, 2}}; }

}  // namespace

TEST(StudyTrialRecorder, TouchStartsAndLastRingOnTargetStopsWithSimulatorTime) {
  FakeClock clock;
  TrialRecorder recorder(two_rings(), clock.clock());
  recorder.on_task_event(make_task_event(4.0, TaskEventKind::release, 0));  // not a touch: still idle
  EXPECT_EQ(recorder.state(), TrialState::idle);
  recorder.on_task_event(make_task_event(5.0, TaskEventKind::touch, 0, 2));  // ring 0 on peg 2
  EXPECT_EQ(recorder.state(), TrialState::running);
  recorder.on_task_event(make_task_event(6.0, TaskEventKind::grasp, 1, 3));  // ring 1 lifted from peg 3
  EXPECT_EQ(recorder.state(), TrialState::running);
  EXPECT_TRUE(recorder.simulator_timed());
  recorder.on_task_event(make_task_event(9.0, TaskEventKind::placed, 0, 3));
  EXPECT_EQ(recorder.state(), TrialState::running);
  EXPECT_EQ(recorder.rings_placed(), 1);
  clock.now += 50.0;  // the GUI lagging must not enter the recorded time
  recorder.on_task_event(make_task_event(17.5, TaskEventKind::placed, 1, 2));
  ASSERT_EQ(recorder.state(), TrialState::finished);
  EXPECT_DOUBLE_EQ(recorder.elapsed_s(), 12.5);
  auto trial = recorder.trial("N01", Platform::humanoid, 3, true);
  ASSERT_TRUE(trial) << trial.error().message;
  EXPECT_EQ(trial->participant, "N01");
  EXPECT_EQ(trial->number, 3);
  EXPECT_TRUE(trial->official);
  EXPECT_DOUBLE_EQ(trial->time_s, 12.5);
}

TEST(StudyTrialRecorder, RingOnWrongPegOrLiftedAgainDoesNotCount) {
  FakeClock clock;
  TrialRecorder recorder(two_rings(), clock.clock());
  recorder.on_task_event(make_task_event(0.0, TaskEventKind::touch, 0, 2));
  recorder.on_task_event(make_task_event(1.0, TaskEventKind::placed, 0, 2));  // its start peg
  EXPECT_EQ(recorder.rings_placed(), 0);
  recorder.on_task_event(make_task_event(1.5, TaskEventKind::placed, 0, 1));  // another row
  EXPECT_EQ(recorder.rings_placed(), 0);
  recorder.on_task_event(make_task_event(2.0, TaskEventKind::placed, 0, 3));
  recorder.on_task_event(make_task_event(3.0, TaskEventKind::grasp, 0));  // lifted off again
  EXPECT_EQ(recorder.rings_placed(), 0);
  recorder.on_task_event(make_task_event(4.0, TaskEventKind::placed, 1, 2));
  EXPECT_EQ(recorder.state(), TrialState::running);
  recorder.on_task_event(make_task_event(5.0, TaskEventKind::placed, 0, 3));
  EXPECT_EQ(recorder.state(), TrialState::finished);
}

// The demo moves the rings back: the next trial starts on a grasp (a ring
// is touched only once) and its targets are across from where they are now.
TEST(StudyTrialRecorder, TheReturnTripIsATrialToo) {
  FakeClock clock;
  TrialRecorder recorder(two_rings(), clock.clock());
  recorder.on_task_event(make_task_event(1.0, TaskEventKind::grasp, 0, 3));  // lifted from peg 3
  ASSERT_EQ(recorder.state(), TrialState::running);
  recorder.on_task_event(make_task_event(2.0, TaskEventKind::grasp, 1, 1));  // from peg 1
  recorder.on_task_event(make_task_event(3.0, TaskEventKind::placed, 0, 3));  // back where it was
  EXPECT_EQ(recorder.rings_placed(), 0);
  recorder.on_task_event(make_task_event(4.0, TaskEventKind::placed, 0, 2));
  recorder.on_task_event(make_task_event(6.0, TaskEventKind::placed, 1, 0));
  ASSERT_EQ(recorder.state(), TrialState::finished);
  EXPECT_DOUBLE_EQ(recorder.elapsed_s(), 5.0);
}

TEST(StudyTrialRecorder, RunningTimeExtrapolatesFromTheLastEvent) {
  FakeClock clock;
  TrialRecorder recorder(two_rings(), clock.clock());
  EXPECT_DOUBLE_EQ(recorder.elapsed_s(), 0.0);
  recorder.on_task_event(make_task_event(10.0, TaskEventKind::touch, 0));
  clock.now += 1.5;
  EXPECT_DOUBLE_EQ(recorder.elapsed_s(), 1.5);
  recorder.on_task_event(make_task_event(13.0, TaskEventKind::grasp, 0));  // the simulator's clock wins
  EXPECT_DOUBLE_EQ(recorder.elapsed_s(), 3.0);
  clock.now += 0.25;
  EXPECT_DOUBLE_EQ(recorder.elapsed_s(), 3.25);
}

TEST(StudyTrialRecorder, ObserverKeysStartAndStopWithTheInjectedClock) {
  FakeClock clock;
  TrialRecorder recorder(TrialRecorderSettings{6, {}}, clock.clock());
  EXPECT_FALSE(recorder.stop());
  ASSERT_TRUE(recorder.start());
  EXPECT_FALSE(recorder.start());
  EXPECT_FALSE(recorder.simulator_timed());
  recorder.on_task_event(make_task_event(0.0, TaskEventKind::touch, 0));  // already running: no restart
  clock.now += 42.0;
  ASSERT_TRUE(recorder.stop());
  clock.now += 10.0;
  EXPECT_DOUBLE_EQ(recorder.elapsed_s(), 42.0);
  EXPECT_FALSE(recorder.stop());
}

TEST(StudyTrialRecorder, TalliesUndoAndWeightedError) {
  FakeClock clock;
  TrialRecorder recorder(two_rings(), clock.clock());
  EXPECT_FALSE(recorder.tally(ErrorType::drop));  // idle: nothing to tally on
  ASSERT_TRUE(recorder.start());
  EXPECT_TRUE(recorder.tally(ErrorType::drop));             // 5
  EXPECT_TRUE(recorder.tally(ErrorType::stretch_handoff));  // 4
  EXPECT_TRUE(recorder.tally(ErrorType::straw));            // 3
  EXPECT_EQ(recorder.weighted(), 12);
  EXPECT_TRUE(recorder.undo());
  EXPECT_EQ(recorder.counts()[lapsurgie::study::index_of(ErrorType::straw)], 0);
  EXPECT_EQ(recorder.weighted(), 9);
  EXPECT_TRUE(recorder.undo());
  EXPECT_TRUE(recorder.undo());
  EXPECT_FALSE(recorder.undo());
  EXPECT_EQ(recorder.weighted(), 0);
}

TEST(StudyTrialRecorder, SuggestionsConfirmedCountDismissedDoNotAndUndoReturnsThem) {
  FakeClock clock;
  TrialRecorder recorder(two_rings(), clock.clock());
  recorder.on_task_event(error_event(0.5, ErrorType::collision));  // idle: ignored
  recorder.on_task_event(make_task_event(1.0, TaskEventKind::touch, 0));
  recorder.on_task_event(error_event(2.0, ErrorType::collision));
  recorder.on_task_event(error_event(3.0, ErrorType::failed_pickup));
  ASSERT_EQ(recorder.pending().size(), 2u);
  const int collision = recorder.pending()[0].id;
  const int pickup = recorder.pending()[1].id;
  EXPECT_DOUBLE_EQ(recorder.pending()[0].t_s, 1.0);
  EXPECT_TRUE(recorder.confirm(collision));
  EXPECT_FALSE(recorder.confirm(collision));
  EXPECT_TRUE(recorder.dismiss(pickup));
  EXPECT_TRUE(recorder.pending().empty());
  EXPECT_EQ(recorder.weighted(), 3);
  EXPECT_TRUE(recorder.undo());
  ASSERT_EQ(recorder.pending().size(), 1u);
  EXPECT_EQ(recorder.pending()[0].id, collision);
  EXPECT_EQ(recorder.weighted(), 0);
}

TEST(StudyTrialRecorder, TrialRefusedUntilFinishedAndDecided) {
  FakeClock clock;
  TrialRecorder recorder(two_rings(), clock.clock());
  EXPECT_FALSE(recorder.trial("N01", Platform::humanoid, 1, true));
  recorder.on_task_event(make_task_event(1.0, TaskEventKind::touch, 0));
  recorder.on_task_event(error_event(2.0, ErrorType::drop));
  EXPECT_TRUE(recorder.stop());
  const auto refused = recorder.trial("N01", Platform::humanoid, 1, true);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("neither confirmed nor dismissed"), std::string::npos);
  EXPECT_TRUE(recorder.confirm(recorder.pending()[0].id));
  const auto trial = recorder.trial("N01", Platform::humanoid, 1, true);
  ASSERT_TRUE(trial) << trial.error().message;
  EXPECT_EQ(trial->errors[lapsurgie::study::index_of(ErrorType::drop)], 1);
  recorder.reset();
  EXPECT_EQ(recorder.state(), TrialState::idle);
  EXPECT_EQ(recorder.weighted(), 0);
}

TEST(StudyTrialRecorder, ManualTrialValidatesEachField) {
  using lapsurgie::study::manual_trial;
  EXPECT_TRUE(manual_trial("S01", Platform::dvrk, 1, true, 61.5, {0, 1, 0, 0, 2, 0}));
  EXPECT_FALSE(manual_trial("", Platform::dvrk, 1, true, 61.5, {}));
  EXPECT_FALSE(manual_trial("S01", Platform::dvrk, 0, true, 61.5, {}));
  EXPECT_FALSE(manual_trial("S01", Platform::dvrk, 1, true, 0.0, {}));
  EXPECT_FALSE(manual_trial("S01", Platform::dvrk, 1, true, std::numeric_limits<double>::quiet_NaN(), {}));
  const auto negative = manual_trial("S01", Platform::manual, 1, false, 10.0, {0, 0, -1, 0, 0, 0});
  ASSERT_FALSE(negative);
  EXPECT_NE(negative.error().message.find("stretch_handoff"), std::string::npos);
}

TEST(StudyTrialRecorder, TheShippedBoxsPegsFaceEachOtherAcrossTheirRows) {
  const auto settings = lapsurgie::study::trial_settings_for(lapsurgie::sim::shipped_trainer_box());
  EXPECT_EQ(settings.rings_to_place, 2);
  // Pegs: 0 front-left, 1 front-right, 2 back-left, 3 back-right.
  EXPECT_EQ(settings.opposite_peg, (std::vector<int>{1, 0, 3, 2}));
}
