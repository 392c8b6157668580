#pragma once
// One trial as the observer runs it (docs/study.md, "Study mode in the
// console"): idle → running → finished. The simulator's task events start it
// (first touch, or a grasp: a ring touched in an earlier trial is not told
// again) and stop it (every ring placed on its target); on the real
// system the observer's start/stop key does. The observer tallies the six
// error types and confirms or dismisses the errors the simulator suggests.
// Pure logic: the study view drives it and shows what it holds.

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/sim/task_events.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/study/study_types.hpp"

namespace lapsurgie::study {

struct TrialRecorderSettings {
  /// The trial ends when this many distinct rings rest on their targets (≥ 1).
  int rings_to_place = 6;
  /// By peg index, the peg across from it in the same row: a ring lifted
  /// from peg p in this trial (the peg of its first touch or grasp event)
  /// counts once it rests on opposite_peg[p]; without an entry (or -1) on
  /// any other peg, and a ring whose start is unknown on any peg.
  std::vector<int> opposite_peg;
};

enum class TrialState { idle, running, finished };

/// An error the simulator reported, waiting for the observer's verdict.
struct SuggestedError {
  int id = 0;      ///< unique within the trial
  ErrorType type = ErrorType::failed_pickup;
  double t_s = 0;  ///< s since the trial started
  std::string detail;
};

class TrialRecorder {
 public:
  /// Monotonic seconds: the timer between task events and, when the
  /// observer starts the trial by key, the trial's only clock.
  using Clock = std::function<double()>;

  TrialRecorder(TrialRecorderSettings settings, Clock clock);

  /// Feeds one task event: touch or grasp starts an idle trial, placed on the target
  /// may finish it, error adds a suggestion; grasping a placed ring takes it
  /// off the count again. Events while idle (but touch) or finished are ignored.
  void on_task_event(const sim::TaskEvent& event);
  /// The observer's start key or pedal: false unless idle.
  bool start();
  /// The observer's stop key: false unless running.
  bool stop();
  /// Back to idle with nothing counted (a new trial).
  void reset();

  [[nodiscard]] TrialState state() const { return state_; }
  /// True when the simulator's clock times this trial (started by touch).
  [[nodiscard]] bool simulator_timed() const { return simulator_timed_; }
  /// s: 0 when idle, growing while running, the trial's time once finished.
  [[nodiscard]] double elapsed_s() const;
  [[nodiscard]] int rings_placed() const { return static_cast<int>(placed_.size()); }
  [[nodiscard]] const TrialRecorderSettings& settings() const { return settings_; }

  /// The observer's key 1–6: one more of `type`; false when idle.
  bool tally(ErrorType type);
  /// Takes back the last tally (a confirmed suggestion becomes pending
  /// again); false when there is none.
  bool undo();
  [[nodiscard]] const ErrorCounts& counts() const { return counts_; }
  [[nodiscard]] int weighted() const { return weighted_error(counts_); }

  [[nodiscard]] const std::vector<SuggestedError>& pending() const { return pending_; }
  /// Adds the suggestion to the tally; false for an unknown id.
  bool confirm(int id);
  /// Forgets the suggestion; false for an unknown id.
  bool dismiss(int id);

  /// The finished trial; refused while not finished or with suggestions
  /// neither confirmed nor dismissed.
  [[nodiscard]] Expected<Trial> trial(const std::string& participant, Platform platform, int number,
                                      bool official) const;

 private:
  struct Tally {
    ErrorType type;
    std::optional<SuggestedError> from;  ///< the suggestion it confirmed
  };
  void begin(std::optional<double> event_t);
  void finish(std::optional<double> event_t);
  [[nodiscard]] bool on_target(int ring, int peg) const;
  void note_origin(const sim::TaskEvent& event);

  TrialRecorderSettings settings_;
  Clock clock_;
  TrialState state_ = TrialState::idle;
  bool simulator_timed_ = false;
  double start_event_t_ = 0;   ///< simulator clock at start
  double last_event_t_ = 0;    ///< simulator clock of the latest event
  double clock_at_start_ = 0;  ///< clock_() at start
  double clock_at_last_ = 0;   ///< clock_() when the latest event arrived
  double final_s_ = 0;
  std::set<int> placed_;
  std::map<int, int> origin_peg_;  ///< ring → the peg it was lifted from in this trial
  ErrorCounts counts_{};
  std::vector<Tally> tallies_;
  std::vector<SuggestedError> pending_;
  int next_id_ = 1;
};

/// The trial's end as the trainer box defines it: every ring on the peg
/// across from the one it was lifted from, in the same row (the other peg
/// at the nearest depth x, then the nearest sideways).
[[nodiscard]] TrialRecorderSettings trial_settings_for(const sim::TrainerBox& box);

/// A trial typed in by hand (dVRK, manual): refused unless the time is a
/// finite number of seconds > 0 and each count is ≥ 0, naming the field.
[[nodiscard]] Expected<Trial> manual_trial(const std::string& participant, Platform platform, int number,
                                           bool official, double time_s, const ErrorCounts& counts);

}  // namespace lapsurgie::study
