// TeleopCycle::step allocates nothing (docs/teleop.md "The loop thread"): this
// binary replaces the global operator new with a counting one, and a seeded
// run of both arms through every fault the cycle reports counts the
// allocations made inside step(). Anything that words an event into a
// std::string, grows a vector or builds an error message the old way shows
// up here as a count above zero.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <new>
#include <random>
#include <string>

#include "chain_fixtures.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace {

// Counted only on the thread that asked, only while it asks.
thread_local bool counting = false;
thread_local long allocations = 0;

void* counted_allocation(std::size_t size) {
  if (counting) ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* counted_aligned_allocation(std::size_t size, std::align_val_t alignment) {
  if (counting) ++allocations;
  const auto align = static_cast<std::size_t>(alignment);
  const std::size_t rounded = (size + align - 1) / align * align;
  if (void* p = std::aligned_alloc(align, rounded == 0 ? align : rounded)) return p;
  throw std::bad_alloc();
}

/// Counts the allocations of this thread while alive.
class CountAllocations {
 public:
  CountAllocations() { counting = true; }
  ~CountAllocations() { counting = false; }
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
};

}  // namespace

// The replacements: every form a program may replace ([new.delete]).
void* operator new(std::size_t size) { return counted_allocation(size); }
void* operator new[](std::size_t size) { return counted_allocation(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_allocation(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_allocation(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return counted_aligned_allocation(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return counted_aligned_allocation(size, alignment);
}
// Every replaced operator new above allocates with malloc; GCC 12 at -O1 (the
// sanitizer presets) inlines these into gtest's `new TestClass` and calls the pair mismatched.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace lapsurgie::teleop {
namespace {

TEST(TeleopCycleAllocation, TheCounterSeesAnAllocation) {
  // The test below can fail: a std::string too long for its inline buffer is seen.
  long seen = 0;
  {
    const CountAllocations count;
    const std::string text(64, 'x');
    seen = allocations;
    allocations = 0;
  }
  EXPECT_GE(seen, 1);
}

TEST(TeleopCycleAllocation, StepAllocatesNothingOverTwelveThousandCyclesWithEveryFault) {
  const TeleopConfig& config = default_config();
  TeleopCycle cycle(config);
  constexpr double kVideoHold = 0.25;
  cycle.set_video_supervision(kVideoHold);
  cycle.set_robot_operating_state(RobotOperatingState::enabled);
  auto engine = test::seeded_engine("TeleopCycleAllocation", 777);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto chance = [&](double p) { return unit(engine) < p; };
  const double period = 1.0 / config.loop_rate;
  constexpr std::int64_t kEpochNs = 1'765'000'000'000'000'000;
  const auto wall_ns = [&](double t) { return kEpochNs + static_cast<std::int64_t>(std::llround(t * 1e9)); };

  CycleResult result = TeleopCycle::prepared_result();
  std::array<Eigen::Isometry3d, 2> master{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  std::array<std::optional<Eigen::Isometry3d>, 2> robot;  // where each robot wrist is
  std::array<int, 2> master_dropout{0, 0};
  std::array<std::int64_t, 2> last_stamp{0, 0};
  int link_dropout = 0;
  int video_dropout = 0;
  int off_track = 0;
  Pedals pedals{false, true, false};
  std::map<std::string, long> seen;
  long allocations_in_step = 0;
  long published = 0;
  long limited = 0;
  constexpr int kCycles = 12000;

  for (int k = 0; k < kCycles; ++k) {
    const double t = k * period;
    // Faults of the whole console: the robot, the picture, the pedals, failures elsewhere.
    if (chance(0.0005)) cycle.set_robot_operating_state(RobotOperatingState::fault);
    if (chance(0.0005)) cycle.set_robot_readiness(chance(0.5), chance(0.5));
    if (chance(0.01)) {
      cycle.set_robot_operating_state(RobotOperatingState::enabled);
      cycle.set_robot_readiness(true, false);
    }
    if (video_dropout > 0) {
      --video_dropout;
    } else if (chance(0.0005)) {
      video_dropout = 300;
    } else {
      cycle.note_frame_presented(t);
    }
    if (link_dropout > 0) {
      --link_dropout;
    } else if (chance(0.0005)) {
      link_dropout = 150;
    }
    if (off_track > 0) {
      --off_track;
    } else if (chance(0.0004)) {
      off_track = 400;
    }
    if (chance(0.0002)) cycle.report_internal_error("injected failure outside the cycle", t);
    // On fixed cycles, not from the engine: the seeded fault sequence stays as it was.
    if (k % 3000 == 1500) cycle.report_master_second_writer(std::nullopt, "injected second writer of a pedal", t);
    if (chance(0.005)) pedals.clutch = !pedals.clutch;
    if (chance(pedals.operator_present ? 0.0005 : 0.01)) pedals.operator_present = !pedals.operator_present;
    cycle.set_pedals(pedals);
    if (chance(0.01)) cycle.acknowledge();

    for (Arm arm : kArms) {
      const std::size_t i = index_of(arm);
      if (link_dropout == 0) {
        std::optional<Eigen::Isometry3d> measured = robot[i];
        if (measured && off_track > 0) measured->translation().y() += 0.03;
        cycle.on_measured_state(arm, t, measured);
      }
      if (chance(0.01)) cycle.request_engage(arm, chance(0.9));
      if (master_dropout[i] > 0) {
        --master_dropout[i];
        continue;
      }
      if (chance(0.001)) {
        master_dropout[i] = 40;  // the master goes stale
        continue;
      }
      // Slow wandering, and a wrist that turns at 1 rad/s one way for 1.5 s,
      // then back: from any anchor far enough to bind the θ limits.
      master[i].translation() += 2e-5 * Eigen::Vector3d(normal(engine), normal(engine), normal(engine));
      master[i].translation() = master[i].translation().cwiseMax(-0.15).cwiseMin(0.15);
      const double turn = ((k / 1500) % 2 == 0 ? 1.0 : -1.0) * period + 1e-4 * normal(engine);
      master[i].linear() = master[i].linear() * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitY()).toRotationMatrix();
      MasterSample sample{t, master[i], 0.3 + 0.1 * unit(engine)};
      sample.receive_wall_ns = wall_ns(t);
      sample.stamp_ns = wall_ns(t) - 200'000;
      const double roll = unit(engine);
      if (roll < 0.001) {
        sample.master_T_m.translation().x() = std::nan("");
      } else if (roll < 0.002) {
        sample.master_T_m.linear() *= 1.5;
      } else if (roll < 0.003) {
        sample.master_T_m.translation().y() += 0.05;  // a jump
      } else if (roll < 0.004) {
        sample.gripper = 2.5;  // out of range
      } else if (roll < 0.005) {
        sample.stamp_ns = wall_ns(t) + 500'000'000;  // from the future
      } else if (roll < 0.006) {
        sample.stamp_ns = last_stamp[i] - 1'000'000;  // backwards
      } else if (roll < 0.007) {
        sample.stamp_ns = last_stamp[i];  // repeated
      } else if (roll < 0.009) {
        sample.gripper_valid = false;
      } else if (roll < 0.011) {
        sample.gripper_t = t - 0.1;  // a stale gripper
      }
      if (sample.stamp_ns > last_stamp[i]) last_stamp[i] = sample.stamp_ns;
      cycle.on_master_sample(arm, sample);
    }

    {
      const CountAllocations count;
      cycle.step(t, result);
      allocations_in_step += allocations;
      allocations = 0;
    }
    for (const Event& event : result.events) ++seen[event.name.str()];
    for (Arm arm : kArms) {
      const ArmCycle& out = result.arm(arm);
      if (out.published) {
        ++published;
        robot[index_of(arm)] = out.base_T_ee;  // the robot follows exactly
      }
      if (out.inverse_status == kinematics::Status::limited) ++limited;
    }
  }

  std::cout << "[ info     ] " << kCycles << " cycles: " << published << " arm commands published, " << limited
            << " limited solves, " << allocations_in_step << " allocations in step()\n";
  EXPECT_EQ(allocations_in_step, 0) << "operator new calls inside TeleopCycle::step over " << kCycles << " cycles";
  // The run must have gone through the faults it claims to cover.
  std::string names;
  for (const auto& [name, count] : seen) names += name + "=" + std::to_string(count) + " ";
  SCOPED_TRACE("events seen: " + names);
  for (const char* name : {"engaged", "master_invalid_sample", "master_jump", "master_gripper_out_of_range",
                           "master_stale", "master_gripper_stale", "video_lost", "robot_link_lost",
                           "robot_fault", "tracking_error", "internal_error", "master_second_writer", "clutch_pressed",
                           "fault_acknowledged", "engage_waiting"}) {
    EXPECT_GT(seen[name], 0) << name;
  }
  EXPECT_GT(published, 1000);
  EXPECT_GT(limited, 0) << "the θ limits must bind at some point";
}

}  // namespace
}  // namespace lapsurgie::teleop
