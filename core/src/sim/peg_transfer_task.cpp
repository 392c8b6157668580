#include "lapsurgie/sim/peg_transfer_task.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "lapsurgie/sim/peg_transfer_geometry.hpp"

namespace lapsurgie::sim {
namespace {

using namespace peg_transfer;

teleop::Arm arm_of(std::size_t index) { return teleop::kArms[index]; }
std::string name(std::size_t arm) { return std::string(teleop::to_string(arm_of(arm))); }

std::string mm(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", metres * 1000.0);
  return text;
}

Eigen::Isometry3d flat_at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = p;
  return pose;
}

// The ring's start pose: centre, and z along its axis.
Eigen::Isometry3d start_pose(const Ring& ring) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ring.base_axis)
                      .toRotationMatrix();
  pose.translation() = ring.base_p_center;
  return pose;
}

}  // namespace

PegTransferTask::PegTransferTask(const TrainerBox& box)
    : box_(box), rings_(box.rings.size()), straws_(box.straws.size()) {
  for (ToolState& tool : tools_) tool.contact.assign(box_.pegs.size() + 1, false);
  place_at_start();
}

void PegTransferTask::place_at_start() {
  for (std::size_t i = 0; i < rings_.size(); ++i) {
    rings_[i] = RingState{};
    rings_[i].base_T_ring = start_pose(box_.rings[i]);
    for (std::size_t p = 0; p < box_.pegs.size(); ++p) {
      const Peg& peg = box_.pegs[p];
      const Eigen::Vector3d& c = box_.rings[i].base_p_center;
      if (peg_axis_offset(peg, c) < 0.5 * box_.rings[i].inner_diameter && c.z() < peg_top(peg)) {
        rings_[i].resting_peg = static_cast<int>(p);
        rings_[i].around_peg = static_cast<int>(p);
      }
    }
  }
  for (std::size_t s = 0; s < straws_.size(); ++s) straws_[s] = StrawState{box_.straws[s].base_p_center, false};
}

void PegTransferTask::reset(double t) {
  (void)t;  // nothing is timed across a reset
  place_at_start();
  for (ToolState& tool : tools_) std::fill(tool.contact.begin(), tool.contact.end(), false);
  tools_in_contact_ = false;
}

void PegTransferTask::step(double t, const std::array<TaskTool, 2>& tools) {
  for (std::size_t a = 0; a < 2; ++a) {
    tools_[a].base_T_tt = tools[a].base_T_tt;
    tools_[a].base_p_tip = tools[a].base_T_tt.translation();
    tools_[a].jaw = tools[a].jaw;
  }
  touches(t);
  for (std::size_t a = 0; a < 2; ++a) jaws(t, a);
  follow();
  stretch_on_pegs(t);
  stretch_during_handoff(t);
  collisions(t);
  straws(t);
}

void PegTransferTask::touches(double t) {
  for (std::size_t i = 0; i < rings_.size(); ++i) {
    if (rings_[i].touched) continue;
    for (std::size_t a = 0; a < 2; ++a) {
      const double d = rim_distance(rings_[i].base_T_ring, box_.rings[i], tools_[a].base_p_tip);
      if (d <= kCaptureTolerance) {
        rings_[i].touched = true;
        emit(t, TaskEventKind::touch, static_cast<int>(a), static_cast<int>(i), rings_[i].resting_peg,
             name(a) + " tool touched ring " + std::to_string(i) + " (" + mm(d) + " from its rim)");
        break;
      }
    }
  }
}

void PegTransferTask::jaws(double t, std::size_t arm) {
  ToolState& tool = tools_[arm];
  if (tool.jaw > kJawRelease) {
    for (std::size_t i = 0; i < rings_.size(); ++i) {
      if (rings_[i].held[arm]) release(t, arm, static_cast<int>(i));
    }
  }
  if (tool.jaw >= kJawOpen) {
    tool.opened = true;
  } else if (tool.opened && tool.jaw < kJawClosed) {
    tool.opened = false;
    close_jaws(t, arm);
  }
}

void PegTransferTask::close_jaws(double t, std::size_t arm) {
  const Eigen::Vector3d& tip = tools_[arm].base_p_tip;
  int best = -1;
  double best_d = 0.0;
  for (std::size_t i = 0; i < rings_.size(); ++i) {
    if (rings_[i].held[arm]) continue;
    const double d = rim_distance(rings_[i].base_T_ring, box_.rings[i], tip);
    if (best < 0 || d < best_d) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  if (best < 0 || best_d > kNearMiss) return;  // closing in free space
  if (best_d > kCaptureTolerance) {
    error(t, study::ErrorType::failed_pickup, static_cast<int>(arm), best, rings_[best].resting_peg,
          name(arm) + " tool closed " + mm(best_d) + " from ring " + std::to_string(best) +
              "'s rim, outside the " + mm(kCaptureTolerance) + " capture tolerance");
    return;
  }
  RingState& ring = rings_[static_cast<std::size_t>(best)];
  ring.held[arm] = true;
  ring.tt_T_ring[arm] = tools_[arm].base_T_tt.inverse() * ring.base_T_ring;
  const std::size_t other = 1 - arm;
  if (ring.held[other]) {  // the second grasp: a hand-off starts
    ring.handoff_distance = (tools_[0].base_p_tip - tools_[1].base_p_tip).norm();
    ring.stretch_handoff_told = false;
  } else {
    ring.leader = static_cast<int>(arm);
  }
  const int from_peg = ring.resting_peg;
  ring.resting_peg = -1;
  emit(t, TaskEventKind::grasp, static_cast<int>(arm), best, from_peg,
       name(arm) + " tool grasped ring " + std::to_string(best) + " (" + mm(best_d) + " from its rim)");
}

void PegTransferTask::release(double t, std::size_t arm, int index) {
  RingState& ring = rings_[static_cast<std::size_t>(index)];
  ring.held[arm] = false;
  emit(t, TaskEventKind::release, static_cast<int>(arm), index, -1,
       name(arm) + " tool released ring " + std::to_string(index));
  const std::size_t other = 1 - arm;
  if (ring.held[other]) {
    // The other tool keeps it where it is now.
    ring.leader = static_cast<int>(other);
    ring.tt_T_ring[other] = tools_[other].base_T_tt.inverse() * ring.base_T_ring;
    ring.stretch_handoff_told = false;
    emit(t, TaskEventKind::handoff, static_cast<int>(other), index, -1,
         "ring " + std::to_string(index) + " handed from the " + name(arm) + " tool to the " +
             name(other) + " tool");
    return;
  }
  ring.leader = -1;
  come_to_rest(t, arm, index);
}

void PegTransferTask::come_to_rest(double t, std::size_t arm, int index) {
  RingState& ring = rings_[static_cast<std::size_t>(index)];
  const Ring& size = box_.rings[static_cast<std::size_t>(index)];
  const Eigen::Vector3d c = ring.base_T_ring.translation();
  int peg = -1;
  double nearest = 0.0;
  for (std::size_t p = 0; p < box_.pegs.size(); ++p) {
    const Peg& candidate = box_.pegs[p];
    const double offset = peg_axis_offset(candidate, c);
    const double clearance = 0.5 * (size.inner_diameter - candidate.diameter);
    if (offset <= clearance && (peg < 0 || offset < nearest)) {
      peg = static_cast<int>(p);
      nearest = offset;
    }
  }
  // It falls straight down and lies flat on what is under it.
  Eigen::Vector3d rest = c;
  rest.z() = support_z(c, index, peg) + 0.5 * size.thickness;
  ring.base_T_ring = flat_at(rest);
  ring.resting_peg = peg;
  ring.around_peg = peg;
  ring.stretching_on_peg = false;
  if (peg >= 0) {
    emit(t, TaskEventKind::placed, static_cast<int>(arm), index, peg,
         "ring " + std::to_string(index) + " placed on peg " + std::to_string(peg) + " (" + mm(nearest) +
             " off its axis)");
    return;
  }
  emit(t, TaskEventKind::dropped, static_cast<int>(arm), index, -1,
       "ring " + std::to_string(index) + " fell to the floor");
  error(t, study::ErrorType::drop, static_cast<int>(arm), index, -1,
        "ring " + std::to_string(index) + " dropped by the " + name(arm) + " tool outside the pegs");
}

double PegTransferTask::support_z(const Eigen::Vector3d& c, int index, int peg) const {
  const Ring& size = box_.rings[static_cast<std::size_t>(index)];
  double z = box_.floor_z();
  for (std::size_t s = 0; s < straws_.size(); ++s) {
    const Straw& straw = box_.straws[s];
    const double d = straw_horizontal_distance(straws_[s].base_p_center, straw.base_axis, straw.length, c);
    if (d < 0.5 * (size.outer_diameter + straw.diameter)) {
      z = std::max(z, straws_[s].base_p_center.z() + 0.5 * straw.diameter);
    }
  }
  if (peg >= 0) {  // rings already on that peg: it stacks on them
    for (std::size_t j = 0; j < rings_.size(); ++j) {
      if (static_cast<int>(j) == index || rings_[j].resting_peg != peg) continue;
      z = std::max(z, rings_[j].base_T_ring.translation().z() + 0.5 * box_.rings[j].thickness);
    }
  }
  return z;
}

void PegTransferTask::follow() {
  for (RingState& ring : rings_) {
    if (ring.leader < 0) continue;
    const auto a = static_cast<std::size_t>(ring.leader);
    ring.base_T_ring = tools_[a].base_T_tt * ring.tt_T_ring[a];
  }
}

std::vector<TaskEvent> PegTransferTask::take_events() {
  std::vector<TaskEvent> taken;
  taken.swap(events_);
  return taken;
}

void PegTransferTask::emit(double t, TaskEventKind kind, int arm, int ring, int peg, std::string detail) {
  TaskEvent event;
  event.t = t;
  event.kind = kind;
  if (arm >= 0) event.arm = arm_of(static_cast<std::size_t>(arm));
  event.ring = ring;
  event.peg = peg;
  event.detail = std::move(detail);
  events_.push_back(std::move(event));
}

void PegTransferTask::error(double t, study::ErrorType type, int arm, int ring, int peg, std::string detail) {
  emit(t, TaskEventKind::error, arm, ring, peg, std::move(detail));
  events_.back().error = type;
}

void PegTransferTask::fill(SceneSnapshot& snapshot) const {
  snapshot.has_task = true;
  snapshot.ring_count = std::min(rings_.size(), kMaxRings);
  for (std::size_t i = 0; i < snapshot.ring_count; ++i) {
    RingScene& out = snapshot.rings[i];
    out.base_T_ring = rings_[i].base_T_ring;
    out.held_by = rings_[i].held;
    out.peg = peg_of(static_cast<int>(i));
  }
  snapshot.straw_count = std::min(straws_.size(), kMaxStraws);
  for (std::size_t s = 0; s < snapshot.straw_count; ++s) {
    snapshot.straws[s].base_p_center = straws_[s].base_p_center;
    snapshot.straws[s].base_axis = box_.straws[s].base_axis;
  }
}

const Eigen::Isometry3d& PegTransferTask::base_T_ring(int ring) const {
  return rings_.at(static_cast<std::size_t>(ring)).base_T_ring;
}

std::optional<teleop::Arm> PegTransferTask::holder(int ring) const {
  const int leader = rings_.at(static_cast<std::size_t>(ring)).leader;
  if (leader < 0) return std::nullopt;
  return arm_of(static_cast<std::size_t>(leader));
}

bool PegTransferTask::held_by(int ring, teleop::Arm arm) const {
  return rings_.at(static_cast<std::size_t>(ring)).held[teleop::index_of(arm)];
}

int PegTransferTask::peg_of(int ring) const {
  const RingState& state = rings_.at(static_cast<std::size_t>(ring));
  if (state.leader < 0) return state.resting_peg;
  return state.around_peg;
}

const Eigen::Vector3d& PegTransferTask::straw_center(int straw) const {
  return straws_.at(static_cast<std::size_t>(straw)).base_p_center;
}

}  // namespace lapsurgie::sim
