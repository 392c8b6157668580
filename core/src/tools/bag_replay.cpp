// The replay of a recording's cycles (docs/recording.md "Replay"): each
// record's CycleInputs applied in the order of TeleopLoopThread::take_inputs,
// then the pedals (apply_pedals), the presented frame, and step(t).
#include "lapsurgie/tools/bag_replay.hpp"

#include <algorithm>
#include <sstream>

#include "bag_replay_compare.hpp"
#include "lapsurgie/teleop/sample_queue.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace lapsurgie::tools {
namespace {

using teleop::Arm;
using teleop::index_of;
using teleop::kArms;

/// s: as TeleopLoopThread: a recurring internal error is worded at most this often.
constexpr double kInternalErrorReportInterval = 1.0;
/// Warnings of one kind beyond this many are counted, not listed.
constexpr std::size_t kMaxWarningsPerKind = 5;

bool same_pedals(const teleop::Pedals& a, const teleop::Pedals& b) {
  return a.clutch == b.clutch && a.operator_present == b.operator_present && a.camera == b.camera &&
         a.clutch_taps == b.clutch_taps;
}

std::string at(const teleop::TelemetryRecord& record) {
  std::ostringstream text;
  text << "cycle " << record.cycle << " (t " << record.t << " s)";
  return text.str();
}

/// Warnings grouped by kind: the first few worded, the rest counted.
class Warnings {
 public:
  void add(const std::string& kind, const std::string& text) {
    Kind& entry = kinds_[find(kind)];
    if (entry.texts.size() < kMaxWarningsPerKind) entry.texts.push_back(text);
    ++entry.count;
  }
  void append_to(std::vector<std::string>& out) const {
    for (const Kind& entry : kinds_) {
      out.insert(out.end(), entry.texts.begin(), entry.texts.end());
      if (entry.count > entry.texts.size()) {
        out.push_back("… and " + std::to_string(entry.count - entry.texts.size()) + " more " + entry.name);
      }
    }
  }

 private:
  struct Kind {
    std::string name;
    std::vector<std::string> texts;
    std::size_t count = 0;
  };
  std::size_t find(const std::string& kind) {
    for (std::size_t i = 0; i < kinds_.size(); ++i) {
      if (kinds_[i].name == kind) return i;
    }
    kinds_.push_back(Kind{kind, {}, 0});
    return kinds_.size() - 1;
  }
  std::vector<Kind> kinds_;
};

class Replayer {
 public:
  explicit Replayer(const BagReplayInput& input) : input_(input), cycle_(input.config) {
    if (input.video_hold_after) cycle_.set_video_supervision(input.video_hold_after);
  }

  BagReplayReport run(const BagReplayTolerances& tolerances) {
    BagReplayReport report;
    report.cycles = input_.cycles.size();
    report.warnings = input_.warnings;
    if (!input_.cycles.empty()) prepare(input_.cycles.front());
    Comparison comparison(tolerances);
    ServoCheck servo(tolerances);
    teleop::CycleResult result = teleop::TeleopCycle::prepared_result();
    const teleop::TelemetryRecord* previous = nullptr;
    for (const teleop::TelemetryRecord& record : input_.cycles) {
      if (previous && record.cycle != previous->cycle + 1) {
        warnings_.add("cycle gaps", "cycles " + std::to_string(previous->cycle + 1) + "–" +
                                        std::to_string(record.cycle - 1) +
                                        " are not in the recording (telemetry lost, or the cycle threw): "
                                        "their master samples are replayed at " + at(record) +
                                        ", their other inputs are lost");
      }
      if (record.inputs.taken) take(record);
      apply_pedals(record);
      if (record.inputs.frame_presented) cycle_.note_frame_presented(record.inputs.frame_presented_t);
      cycle_.step(record.t, result);
      const teleop::TelemetryRecord replayed = teleop::make_telemetry(result);
      comparison.compare(record, replayed, report);
      if (!input_.servo.empty()) servo.add(replayed);
      previous = &record;
    }
    finish();
    warnings_.append_to(report.warnings);
    servo.check(input_.servo, report, report.warnings);
    return report;
  }

 private:
  /// Before the first cycle: the calibration in effect before it, unless the
  /// recording holds the loop's cycle 0 and that took it (then it is applied
  /// there, in the loop's order).
  void prepare(const teleop::TelemetryRecord& first) {
    for (Arm arm : kArms) {
      const std::size_t i = index_of(arm);
      // Cycle 0 took what was posted before start; a later first cycle's flag is a new one.
      before_start_pending_[i] = input_.rcm_before_start[i].has_value() && first.cycle == 0 &&
                                 first.inputs.taken && first.inputs.arms[i].rcm_calibration;
      if (input_.rcm_before_start[i] && !before_start_pending_[i]) {
        cycle_.set_rcm_calibration(arm, *input_.rcm_before_start[i]);
      }
      // The first take counts from 0 only when the recording holds the loop's first cycle.
      if (first.cycle == 0) continue;
      const MasterStream& stream = input_.master[i];
      const auto& samples = stream.samples;
      const auto recorded = std::find_if(samples.begin(), samples.end(), [](const auto& s) { return s.has_value(); });
      const std::uint64_t first_index =
          recorded == samples.end() ? first.inputs.arms[i].master_posted + 1
                                    : stream.first + static_cast<std::uint64_t>(recorded - samples.begin());
      posted_[i] = std::min(first_index - 1, first.inputs.arms[i].master_posted);
    }
    if (input_.base_T_cam_before_start && !(first.cycle == 0 && first.inputs.taken && first.inputs.base_T_cam)) {
      cycle_.set_base_T_cam(*input_.base_T_cam_before_start);
    }
    if (first.cycle != 0) {
      warnings_.add("start", "the recording starts at loop cycle " + std::to_string(first.cycle) +
                                 ": the loop's state before it is not recorded, the replay starts from a "
                                 "fresh cycle (differences until the arms are next engaged are expected)");
    }
  }

  /// TeleopLoopThread::take_inputs, from the record.
  void take(const teleop::TelemetryRecord& record) {
    const teleop::CycleInputs& in = record.inputs;
    if (in.robot_state >= 0) cycle_.set_robot_operating_state(static_cast<teleop::RobotOperatingState>(in.robot_state));
    if (in.readiness >= 0) cycle_.set_robot_readiness((in.readiness & 1) != 0, (in.readiness & 2) != 0);
    if (in.internal_error) latch_internal_error(record);
    for (Arm arm : kArms) {
      const teleop::ArmCycleInputs& arm_in = in.arms[index_of(arm)];
      if (arm_in.second_writer) {
        cycle_.report_master_second_writer(arm, "a second writer on a master topic (replayed)", arm_in.second_writer_t);
      }
    }
    for (Arm arm : kArms) {
      if (in.arms[index_of(arm)].rcm_calibration) apply_rcm_calibration(arm, record);
    }
    if (in.base_T_cam) cycle_.set_base_T_cam(teleop::load_pose(in.base_T_cam_position, in.base_T_cam_quaternion_xyzw));
    if (in.scale_requested) cycle_.set_scale(in.scale);
    if (in.absolute_orientation >= 0) cycle_.set_absolute_orientation(in.absolute_orientation == 1);
    for (Arm arm : kArms) {
      const std::size_t i = index_of(arm);
      const teleop::ArmCycleInputs& arm_in = in.arms[i];
      if (arm_in.measured) {
        std::optional<Eigen::Isometry3d> base_T_ee;
        if (arm_in.measured_has_pose) base_T_ee = teleop::load_pose(arm_in.measured_position, arm_in.measured_quaternion_xyzw);
        cycle_.on_measured_state(arm, arm_in.measured_t, base_T_ee);
      }
      if (arm_in.link_lost) cycle_.on_robot_link_lost(arm, arm_in.link_lost_t);
      take_master_samples(arm, record);
      if (arm_in.engage >= 0) cycle_.request_engage(arm, arm_in.engage == 1);
    }
    if (in.acknowledge) cycle_.acknowledge();
  }

  /// Samples (previous take's count, this count], through a SampleQueue as
  /// the loop's pending inputs: more than its capacity keeps the newest.
  void take_master_samples(Arm arm, const teleop::TelemetryRecord& record) {
    const std::size_t i = index_of(arm);
    const std::uint64_t posted = record.inputs.arms[i].master_posted;
    if (posted < posted_[i]) {
      warnings_.add("master count", std::string(to_string(arm)) + " master count went back at " + at(record));
      posted_[i] = posted;
      return;
    }
    const std::uint64_t begin = std::max(posted_[i], posted > teleop::SampleQueue::kCapacity
                                                         ? posted - teleop::SampleQueue::kCapacity : 0);
    teleop::SampleQueue queue;
    std::uint64_t missing = 0;
    for (std::uint64_t index = begin + 1; index <= posted; ++index) {
      if (const teleop::MasterSample* sample = input_.master[i].find(index)) {
        queue.push(*sample);
      } else {
        ++missing;
      }
    }
    if (missing > 0) {
      warnings_.add("missing master samples",
                    std::to_string(missing) + " " + std::string(to_string(arm)) + " master sample(s) of " +
                        std::to_string(posted_[i] + 1) + "–" + std::to_string(posted) +
                        " are not in the recording (" + at(record) + "): replayed without them");
    }
    posted_[i] = posted;
    for (std::size_t k = 0; k < queue.size(); ++k) cycle_.on_master_sample(arm, queue[k]);
  }

  void apply_rcm_calibration(Arm arm, const teleop::TelemetryRecord& record) {
    const std::size_t i = index_of(arm);
    if (before_start_pending_[i]) {
      before_start_pending_[i] = false;
      cycle_.set_rcm_calibration(arm, *input_.rcm_before_start[i]);
      return;
    }
    while (next_change_[i] < input_.rcm_changes.size() && input_.rcm_changes[next_change_[i]].arm != arm) ++next_change_[i];
    if (next_change_[i] >= input_.rcm_changes.size()) {
      warnings_.add("rcm without content", std::string(to_string(arm)) + " RCM calibration applied at " + at(record) +
                                               " has no journal rcm_calibration entry: the replay keeps the previous one");
      return;
    }
    cycle_.set_rcm_calibration(arm, input_.rcm_changes[next_change_[i]].calibration);
    ++next_change_[i];
  }

  void latch_internal_error(const teleop::TelemetryRecord& record) {
    const double t = record.inputs.internal_error_t;
    warnings_.add("internal errors", "internal_error latched at " + at(record) +
                                         ": its cause is outside the core and not replayed, only the latch");
    if (last_internal_error_ && t - *last_internal_error_ < kInternalErrorReportInterval) {
      cycle_.report_internal_error({}, t);
      return;
    }
    last_internal_error_ = t;
    cycle_.report_internal_error("internal error (replayed from the recording)", t);
  }

  /// TeleopLoopThread::apply_pedals: set when changed, and at the first cycle.
  void apply_pedals(const teleop::TelemetryRecord& record) {
    if (applied_pedals_ && same_pedals(*applied_pedals_, record.pedals)) return;
    applied_pedals_ = record.pedals;
    cycle_.set_pedals(record.pedals);
  }

  void finish() {
    for (Arm arm : kArms) {
      std::size_t unused = 0;
      for (std::size_t k = next_change_[index_of(arm)]; k < input_.rcm_changes.size(); ++k) {
        unused += input_.rcm_changes[k].arm == arm ? 1 : 0;
      }
      if (unused > 0) {
        warnings_.add("unused rcm", std::to_string(unused) + " " + std::string(to_string(arm)) +
                                        " rcm_calibration journal entr" + (unused == 1 ? "y" : "ies") +
                                        " never applied by a recorded cycle");
      }
    }
  }

  const BagReplayInput& input_;
  teleop::TeleopCycle cycle_;
  std::array<std::uint64_t, 2> posted_{0, 0};
  std::array<bool, 2> before_start_pending_{false, false};
  std::array<std::size_t, 2> next_change_{0, 0};
  std::optional<teleop::Pedals> applied_pedals_;
  std::optional<double> last_internal_error_;
  Warnings warnings_;
};

}  // namespace

bool MasterStream::put(std::uint64_t index, const teleop::MasterSample& sample) {
  if (samples.empty()) first = index;
  if (index < first) {
    // Grown by value-initialisation and moved up, not insert(pos, n, nullopt):
    // GCC 12 at -O1 (the sanitizer presets) warns that inserted copy's payload is uninitialised.
    const auto more = static_cast<std::ptrdiff_t>(first - index);
    samples.resize(samples.size() + static_cast<std::size_t>(more));
    std::move_backward(samples.begin(), samples.end() - more, samples.end());
    std::fill(samples.begin(), samples.begin() + more, std::nullopt);
    first = index;
  }
  if (index - first >= samples.size()) samples.resize(static_cast<std::size_t>(index - first + 1));
  auto& slot = samples[static_cast<std::size_t>(index - first)];
  const bool fresh = !slot.has_value();
  slot = sample;
  return fresh;
}

BagReplayReport replay_bag(const BagReplayInput& input, const BagReplayTolerances& tolerances) {
  return Replayer(input).run(tolerances);
}

}  // namespace lapsurgie::tools
