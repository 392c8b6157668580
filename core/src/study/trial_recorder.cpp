#include "lapsurgie/study/trial_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace lapsurgie::study {

TrialRecorder::TrialRecorder(TrialRecorderSettings settings, Clock clock)
    : settings_(std::move(settings)), clock_(std::move(clock)) {
  settings_.rings_to_place = std::max(1, settings_.rings_to_place);
}

void TrialRecorder::begin(std::optional<double> event_t) {
  state_ = TrialState::running;
  simulator_timed_ = event_t.has_value();
  clock_at_start_ = clock_();
  clock_at_last_ = clock_at_start_;
  start_event_t_ = event_t.value_or(0.0);
  last_event_t_ = start_event_t_;
}

void TrialRecorder::finish(std::optional<double> event_t) {
  // A simulator-timed trial ending on an event keeps the simulator's own
  // difference: no GUI latency in the recorded time.
  final_s_ = simulator_timed_ && event_t ? std::max(0.0, *event_t - start_event_t_) : elapsed_s();
  state_ = TrialState::finished;
}

bool TrialRecorder::on_target(int ring, int peg) const {
  if (ring < 0 || peg < 0) return false;
  const auto origin = origin_peg_.find(ring);
  if (origin == origin_peg_.end()) return true;  // its start unknown: any peg
  const auto from = static_cast<std::size_t>(origin->second);
  if (from < settings_.opposite_peg.size() && settings_.opposite_peg[from] >= 0) {
    return peg == settings_.opposite_peg[from];
  }
  return peg != origin->second;
}

void TrialRecorder::note_origin(const sim::TaskEvent& event) {
  const bool lifts = event.kind == sim::TaskEventKind::touch || event.kind == sim::TaskEventKind::grasp;
  if (lifts && event.ring >= 0 && event.peg >= 0) origin_peg_.try_emplace(event.ring, event.peg);
}

void TrialRecorder::on_task_event(const sim::TaskEvent& event) {
  using sim::TaskEventKind;
  if (state_ == TrialState::idle) {
    if (event.kind == TaskEventKind::touch || event.kind == TaskEventKind::grasp) {
      begin(event.t);
      note_origin(event);
    }
    return;
  }
  if (state_ != TrialState::running) return;
  note_origin(event);
  if (simulator_timed_ && event.t >= last_event_t_) {
    last_event_t_ = event.t;
    clock_at_last_ = clock_();
  }
  switch (event.kind) {
    case TaskEventKind::placed:
      if (on_target(event.ring, event.peg)) {
        placed_.insert(event.ring);
      } else {
        placed_.erase(event.ring);  // set down elsewhere: not done
      }
      if (static_cast<int>(placed_.size()) >= settings_.rings_to_place) finish(event.t);
      break;
    case TaskEventKind::grasp:
    case TaskEventKind::dropped:
      placed_.erase(event.ring);  // lifted off (or knocked off) its target again
      break;
    case TaskEventKind::error:
      if (event.error) {
        const double since = simulator_timed_ ? std::max(0.0, event.t - start_event_t_) : elapsed_s();
        pending_.push_back(SuggestedError{next_id_++, *event.error, since, event.detail});
      }
      break;
    default:
      break;
  }
}

bool TrialRecorder::start() {
  if (state_ != TrialState::idle) return false;
  begin(std::nullopt);
  return true;
}

bool TrialRecorder::stop() {
  if (state_ != TrialState::running) return false;
  finish(std::nullopt);
  return true;
}

void TrialRecorder::reset() {
  state_ = TrialState::idle;
  simulator_timed_ = false;
  final_s_ = 0;
  placed_.clear();
  origin_peg_.clear();
  counts_ = {};
  tallies_.clear();
  pending_.clear();
}

double TrialRecorder::elapsed_s() const {
  switch (state_) {
    case TrialState::idle:
      return 0.0;
    case TrialState::finished:
      return final_s_;
    case TrialState::running:
      break;
  }
  const double now = clock_();
  if (!simulator_timed_) return std::max(0.0, now - clock_at_start_);
  // Between events the simulator's clock is extrapolated with ours.
  return std::max(0.0, (last_event_t_ - start_event_t_) + (now - clock_at_last_));
}

bool TrialRecorder::tally(ErrorType type) {
  if (state_ == TrialState::idle) return false;
  ++counts_[index_of(type)];
  tallies_.push_back(Tally{type, std::nullopt});
  return true;
}

bool TrialRecorder::undo() {
  if (tallies_.empty()) return false;
  Tally last = std::move(tallies_.back());
  tallies_.pop_back();
  --counts_[index_of(last.type)];
  if (last.from) {
    const auto at = std::lower_bound(pending_.begin(), pending_.end(), last.from->id,
                                     [](const SuggestedError& s, int id) { return s.id < id; });
    pending_.insert(at, std::move(*last.from));
  }
  return true;
}

bool TrialRecorder::confirm(int id) {
  const auto found = std::find_if(pending_.begin(), pending_.end(), [id](const auto& s) { return s.id == id; });
  if (found == pending_.end()) return false;
  ++counts_[index_of(found->type)];
  tallies_.push_back(Tally{found->type, *found});
  pending_.erase(found);
  return true;
}

bool TrialRecorder::dismiss(int id) {
  const auto found = std::find_if(pending_.begin(), pending_.end(), [id](const auto& s) { return s.id == id; });
  if (found == pending_.end()) return false;
  pending_.erase(found);
  return true;
}

Expected<Trial> TrialRecorder::trial(const std::string& participant, Platform platform, int number,
                                     bool official) const {
  if (state_ != TrialState::finished) {
    return Error{"trial not saved: it has not finished (rule: stop it first, by the last ring placed or the stop key)"};
  }
  if (!pending_.empty()) {
    return Error{"trial not saved: " + std::to_string(pending_.size()) +
                 " suggested error(s) neither confirmed nor dismissed (rule: decide each one first)"};
  }
  return manual_trial(participant, platform, number, official, final_s_, counts_);
}

Expected<Trial> manual_trial(const std::string& participant, Platform platform, int number, bool official,
                             double time_s, const ErrorCounts& counts) {
  if (participant.empty()) return Error{"trial refused: participant is empty (rule: choose a participant)"};
  if (number < 1) return Error{"trial refused: trial number " + std::to_string(number) + " (rule: ≥ 1)"};
  if (!std::isfinite(time_s) || time_s <= 0.0) {
    return Error{"trial refused: time_s " + std::to_string(time_s) + " (rule: a finite number of seconds > 0)"};
  }
  for (ErrorType type : kErrorTypes) {
    if (counts[index_of(type)] < 0) {
      return Error{"trial refused: " + std::string(key(type)) + " count " +
                   std::to_string(counts[index_of(type)]) + " (rule: ≥ 0)"};
    }
  }
  return Trial{participant, platform, number, official, time_s, counts};
}

TrialRecorderSettings trial_settings_for(const sim::TrainerBox& box) {
  TrialRecorderSettings settings;
  settings.rings_to_place = std::max<int>(1, static_cast<int>(box.rings.size()));
  // Across from a peg: the nearest other peg in its row (the same depth x).
  for (std::size_t from = 0; from < box.pegs.size(); ++from) {
    int across = -1;
    double best_dx = std::numeric_limits<double>::infinity();
    double best_dy = std::numeric_limits<double>::infinity();
    const Eigen::Vector3d& foot = box.pegs[from].base_p_foot;
    for (std::size_t i = 0; i < box.pegs.size(); ++i) {
      if (i == from) continue;
      const double dx = std::abs(box.pegs[i].base_p_foot.x() - foot.x());
      const double dy = std::abs(box.pegs[i].base_p_foot.y() - foot.y());
      if (dx < best_dx - 1e-9 || (std::abs(dx - best_dx) <= 1e-9 && dy < best_dy)) {
        best_dx = dx;
        best_dy = dy;
        across = static_cast<int>(i);
      }
    }
    settings.opposite_peg.push_back(across);
  }
  return settings;
}

}  // namespace lapsurgie::study
