// The error rules of the peg-transfer task that watch motion (docs/study.md,
// "The simulated task"): stretch on pegs, stretch during hand-off,
// collisions, straw displacement. Grasp, release and drop are in
// peg_transfer_task.cpp.
#include <cmath>
#include <cstdio>
#include <string>

#include "lapsurgie/sim/peg_transfer_geometry.hpp"
#include "lapsurgie/sim/peg_transfer_task.hpp"

namespace lapsurgie::sim {
namespace {

using namespace peg_transfer;

std::string name(std::size_t arm) { return std::string(teleop::to_string(teleop::kArms[arm])); }

std::string mm(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", metres * 1000.0);
  return text;
}

}  // namespace

void PegTransferTask::stretch_on_pegs(double t) {
  for (std::size_t i = 0; i < rings_.size(); ++i) {
    RingState& ring = rings_[i];
    const Ring& size = box_.rings[i];
    const Eigen::Vector3d c = ring.base_T_ring.translation();
    // "Around" a peg: entered within the inner radius of its axis below its
    // top, and not risen above the top since (a jump through the peg is
    // still around it).
    if (ring.around_peg >= 0 && c.z() >= peg_top(box_.pegs[static_cast<std::size_t>(ring.around_peg)])) {
      ring.around_peg = -1;
      ring.stretching_on_peg = false;
    }
    if (ring.around_peg < 0) {
      for (std::size_t p = 0; p < box_.pegs.size(); ++p) {
        const Peg& peg = box_.pegs[p];
        if (peg_axis_offset(peg, c) < 0.5 * size.inner_diameter && c.z() < peg_top(peg)) {
          ring.around_peg = static_cast<int>(p);
        }
      }
    }
    if (ring.around_peg < 0 || ring.leader < 0) continue;
    const Peg& peg = box_.pegs[static_cast<std::size_t>(ring.around_peg)];
    const double offset = peg_axis_offset(peg, c);
    const double limit = 0.5 * (size.inner_diameter - peg.diameter) + kStretchTolerance;
    if (offset <= limit) {
      ring.stretching_on_peg = false;
    } else if (!ring.stretching_on_peg) {
      ring.stretching_on_peg = true;
      const auto arm = static_cast<std::size_t>(ring.leader);
      error(t, study::ErrorType::stretch_pegs, ring.leader, static_cast<int>(i), ring.around_peg,
            "ring " + std::to_string(i) + " pulled " + mm(offset) + " off peg " +
                std::to_string(ring.around_peg) + "'s axis by the " + name(arm) + " tool (limit " +
                mm(limit) + ")");
    }
  }
}

void PegTransferTask::stretch_during_handoff(double t) {
  const double distance = (tools_[0].base_p_tip - tools_[1].base_p_tip).norm();
  for (std::size_t i = 0; i < rings_.size(); ++i) {
    RingState& ring = rings_[i];
    if (!(ring.held[0] && ring.held[1]) || ring.stretch_handoff_told) continue;
    const double growth = distance - ring.handoff_distance;
    if (growth > kHandoffStretch) {
      ring.stretch_handoff_told = true;
      error(t, study::ErrorType::stretch_handoff, -1, static_cast<int>(i), -1,
            "ring " + std::to_string(i) + " held by both tools, tips moved " + mm(growth) +
                " further apart (limit " + mm(kHandoffStretch) + ")");
    }
  }
}

void PegTransferTask::collisions(double t) {
  const std::size_t pegs = box_.pegs.size();
  for (std::size_t a = 0; a < 2; ++a) {
    ToolState& tool = tools_[a];
    for (std::size_t p = 0; p <= pegs; ++p) {
      bool touching = false;
      int ring_involved = -1;
      if (p < pegs) {
        touching = inside_peg(box_.pegs[p], tool.base_p_tip);
        for (std::size_t i = 0; i < rings_.size() && !touching; ++i) {
          const RingState& ring = rings_[i];
          // A ring around this peg is the stretch rule's, not a collision.
          if (ring.leader != static_cast<int>(a) || ring.around_peg == static_cast<int>(p)) continue;
          if (ring_meets_peg(ring.base_T_ring, box_.rings[i], box_.pegs[p])) {
            touching = true;
            ring_involved = static_cast<int>(i);
          }
        }
      } else {
        touching = tool.base_p_tip.z() < box_.floor_z() + kFloorContact;
        for (std::size_t i = 0; i < rings_.size() && !touching; ++i) {
          if (rings_[i].leader != static_cast<int>(a)) continue;
          if (ring_lowest_z(rings_[i].base_T_ring, box_.rings[i]) < box_.floor_z() - kRingFloorContact) {
            touching = true;
            ring_involved = static_cast<int>(i);
          }
        }
      }
      if (touching && !tool.contact[p]) {
        const std::string what = p < pegs ? "peg " + std::to_string(p) : std::string("the floor");
        const std::string by = ring_involved >= 0 ? "ring " + std::to_string(ring_involved) + " held by the " +
                                                        name(a) + " tool"
                                                  : "the " + name(a) + " tool tip";
        error(t, study::ErrorType::collision, static_cast<int>(a), ring_involved,
              p < pegs ? static_cast<int>(p) : -1, "collision: " + by + " hit " + what);
      }
      tool.contact[p] = touching;
    }
  }
  const double apart = (tools_[0].base_p_tip - tools_[1].base_p_tip).norm();
  const bool touching = apart < kToolContact;
  if (touching && !tools_in_contact_) {
    error(t, study::ErrorType::collision, -1, -1, -1,
          "collision: the left and right tool tips " + mm(apart) + " apart (limit " + mm(kToolContact) + ")");
  }
  tools_in_contact_ = touching;
}

void PegTransferTask::straws(double t) {
  for (std::size_t s = 0; s < straws_.size(); ++s) {
    StrawState& straw = straws_[s];
    const Straw& size = box_.straws[s];
    for (std::size_t a = 0; a < 2; ++a) {
      straw.base_p_center += straw_push(straw.base_p_center, size.base_axis, size, tools_[a].base_p_tip);
      const double moved = (straw.base_p_center - size.base_p_center).norm();
      if (moved > kStrawMoved && !straw.told) {
        straw.told = true;
        int peg = -1;  // the peg it lies at, for the event
        double nearest = 0.0;
        for (std::size_t p = 0; p < box_.pegs.size(); ++p) {
          const double d = peg_axis_offset(box_.pegs[p], size.base_p_center);
          if (peg < 0 || d < nearest) {
            peg = static_cast<int>(p);
            nearest = d;
          }
        }
        error(t, study::ErrorType::straw, static_cast<int>(a), -1, peg,
              "straw " + std::to_string(s) + " pushed " + mm(moved) + " by the " + name(a) +
                  " tool (limit " + mm(kStrawMoved) + ")");
      }
    }
  }
}

}  // namespace lapsurgie::sim
