// The simulated peg-transfer task inside PatientSimulator and on screen
// (docs/study.md, "The simulated task"): a ring grasped by an arm driven
// through servo_cp follows its tip in the scene snapshot, reset_task puts
// it back, and the endoscope renderer draws rings and straws where the
// snapshot has them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/sim/endoscope_renderer.hpp"
#include "lapsurgie/sim/patient_simulator.hpp"
#include "rendered_pixel.hpp"
#include "sim_task_fixtures.hpp"

namespace lapsurgie::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using kinematics::shipped_profile;
using teleop::Arm;

const TrainerBox& box() { return shipped_trainer_box(); }

class Driven {
 public:
  Driven() : sim_(PatientSimulator::create(box(), shipped_profile(), {}, 0.0).value()) {}

  /// Commands `arm`'s tip to `p` (neutral orientation) and jaw to `jaw_deg`
  /// for `seconds`, stepping every 2 ms; the follower gets there well within.
  void drive(Arm arm, const Vector3d& p, double jaw_deg, double seconds = 0.6) {
    Isometry3d tip = box().neutral_tip(arm);
    tip.translation() = p;
    const auto solved = kinematics::InverseMap(shipped_profile()).solve(tip, box().port(arm));
    ASSERT_EQ(solved.status, kinematics::Status::ok) << solved.error << " at " << p.transpose();
    const int steps = static_cast<int>(std::lround(seconds / test::kStep));
    for (int k = 0; k < steps; ++k) {
      t_ += test::kStep;
      ServoCpCommand servo;
      servo.t = t_;
      servo.frame_id = "base";
      servo.base_p_ee = solved.base_T_ee->translation();
      servo.q_xyzw = Eigen::Quaterniond(solved.base_T_ee->linear()).coeffs();
      ASSERT_FALSE(sim_.submit_servo_cp(arm, servo));
      JawCommand jaw;
      jaw.t = t_;
      jaw.jaw = jaw_deg * test::kDegree;
      ASSERT_FALSE(sim_.submit_jaw(arm, jaw));
      sim_.step(t_);
      for (TaskEvent& event : sim_.take_task_events()) events_.push_back(std::move(event));
    }
  }
  std::vector<std::string> take() {
    std::vector<std::string> lines = test::describe(events_);
    events_.clear();
    return lines;
  }
  PatientSimulator& sim() { return sim_; }
  [[nodiscard]] double t() const { return t_; }

 private:
  PatientSimulator sim_;
  std::vector<TaskEvent> events_;
  double t_ = 0.0;
};

TEST(SimTask, TheSceneSnapshotCarriesTheRingsAndStrawsInFixedArrays) {
  const PatientSimulator sim = PatientSimulator::create(box(), shipped_profile(), {}, 0.0).value();
  const SceneSnapshot scene = sim.scene();
  EXPECT_TRUE(scene.has_task);
  ASSERT_EQ(scene.ring_count, box().rings.size());
  ASSERT_EQ(scene.straw_count, box().straws.size());
  for (std::size_t i = 0; i < scene.ring_count; ++i) {
    EXPECT_EQ(scene.rings[i].base_T_ring.translation(), box().rings[i].base_p_center);
    EXPECT_FALSE(scene.rings[i].held());
  }
  EXPECT_EQ(scene.rings[0].peg, 0);
  EXPECT_EQ(scene.rings[1].peg, 2);
  for (std::size_t s = 0; s < scene.straw_count; ++s) {
    EXPECT_EQ(scene.straws[s].base_p_center, box().straws[s].base_p_center);
  }
  // Allocation-free by construction: the task's state lives in arrays of
  // the box's capacity, the box itself is shared, never copied.
  static_assert(std::tuple_size_v<decltype(scene.rings)> == kMaxRings);
  static_assert(std::tuple_size_v<decltype(scene.straws)> == kMaxStraws);
  const SceneSnapshot copy = scene;
  EXPECT_EQ(copy.box.get(), scene.box.get());
}

TEST(SimTask, AnArmDrivenThroughServoCpGraspsCarriesAndTheResetPutsTheRingBack) {
  Driven driven;
  const Vector3d rim = box().rings[0].base_p_center - Vector3d(0.008, 0.0, 0.0);
  driven.drive(Arm::left, box().neutral_tip(Arm::left).translation(), 40.0, 0.3);
  driven.drive(Arm::left, Vector3d(rim.x(), rim.y(), -0.27), 40.0);
  driven.drive(Arm::left, rim, 40.0);
  driven.drive(Arm::left, rim, 0.0, 0.3);
  EXPECT_EQ(driven.take(), (std::vector<std::string>{"touch(left, ring 0, peg 0)", "grasp(left, ring 0, peg 0)"}));
  driven.drive(Arm::left, Vector3d(rim.x(), rim.y(), -0.24), 0.0);  // straight up off the peg
  driven.drive(Arm::left, Vector3d(rim.x(), 0.01, -0.24), 0.0);
  const SceneSnapshot carried = driven.sim().scene();
  EXPECT_TRUE(carried.rings[0].held_by[teleop::index_of(Arm::left)]);
  EXPECT_FALSE(carried.rings[0].held_by[teleop::index_of(Arm::right)]);
  const Vector3d tip = carried.arm(Arm::left).base_T_tt.translation();
  EXPECT_LT((tip - Vector3d(rim.x(), 0.01, -0.24)).norm(), 1e-6);
  EXPECT_LT((carried.rings[0].base_T_ring.translation() - (tip + Vector3d(0.008, 0, 0))).norm(), 0.0015)
      << "the ring came along with the tip: " << carried.rings[0].base_T_ring.translation().transpose();
  EXPECT_EQ(driven.take(), std::vector<std::string>{}) << "a clean lift";
  driven.sim().reset_task(driven.t());
  const SceneSnapshot reset = driven.sim().scene();
  EXPECT_EQ(reset.rings[0].base_T_ring.translation(), box().rings[0].base_p_center);
  EXPECT_FALSE(reset.rings[0].held());
  driven.drive(Arm::left, Vector3d(rim.x(), 0.01, -0.23), 40.0);
  EXPECT_EQ(driven.take(), std::vector<std::string>{}) << "the reset ring is no longer in the jaws: no release";
}

// Orange (ring 0): red well above, blue well below neutral.
bool is_orange(const Pixel& p) { return p.v - 128 > 12 && 128 - p.u > 12 && p.v - 128 > 0.7 * (128 - p.u); }
// Pink (straws): red and blue both above neutral.
bool is_pink(const Pixel& p) { return p.v - 128 > 20 && p.u - 128 > 6; }

class Picture {
 public:
  Picture() : renderer_(kDefaultStereoCamera), image_(renderer_.image_width(), renderer_.image_height()) {}
  void render(const SceneSnapshot& scene) { ASSERT_TRUE(renderer_.render(scene, image_.view())); }
  [[nodiscard]] Pixel at(const Vector3d& base_p) const {
    const Eigen::Vector2d px = renderer_.camera().project(Eye::left, box().base_T_cam.inverse() * base_p);
    return pixel_at(image_, renderer_.camera().eye_width, Eye::left, static_cast<int>(std::lround(px.x())),
                    static_cast<int>(std::lround(px.y())));
  }

 private:
  EndoscopeRenderer renderer_;
  I420Image image_;
};

std::string show(const Pixel& p) {
  return "(" + std::to_string(p.y) + ", " + std::to_string(p.u) + ", " + std::to_string(p.v) + ")";
}

TEST(SimTask, TheRendererDrawsRingsAndStrawsWhereTheTaskHasThem) {
  const PatientSimulator sim = PatientSimulator::create(box(), shipped_profile(), {}, 0.0).value();
  // The near half of ring 0's top face, and straw 1's top (no ring on it).
  const Ring& ring = box().rings[0];
  const Vector3d top(0.0, 0.0, 0.5 * ring.thickness);
  const Vector3d start_rim = ring.base_p_center + top - Vector3d(0.008, 0, 0);
  const Vector3d straw_top = box().straws[1].base_p_center + Vector3d(0, 0, 0.5 * box().straws[1].diameter);
  Picture picture;
  picture.render(sim.scene());
  EXPECT_TRUE(is_orange(picture.at(start_rim))) << show(picture.at(start_rim));
  EXPECT_TRUE(is_pink(picture.at(straw_top))) << show(picture.at(straw_top));

  // The task moves ring 0 to the floor between the pegs and pushes straw 1 away.
  test::TaskScript script(box());
  script.jaw(Arm::left, 40.0);
  script.move(Arm::left, Vector3d(0.322, 0.02, -0.27));
  script.move(Arm::left, Vector3d(0.322, 0.02, -0.293));
  script.jaw(Arm::left, 0.0);
  script.move(Arm::left, Vector3d(0.322, 0.02, -0.24));
  script.move(Arm::left, Vector3d(0.347, 0.0, -0.24));
  script.jaw(Arm::left, 40.0);
  script.move(Arm::left, Vector3d(0.35, 0.045, -0.22));
  script.move(Arm::right, Vector3d(0.333, -0.03, -0.27));
  script.move(Arm::right, Vector3d(0.333, -0.03, -0.2975));
  script.move(Arm::right, Vector3d(0.352, -0.03, -0.2975));
  script.move(Arm::right, Vector3d(0.35, -0.045, -0.22));
  SceneSnapshot moved = sim.scene();
  script.task().fill(moved);
  const Vector3d moved_rim = script.ring_center(0) + top - Vector3d(0.008, 0, 0);
  ASSERT_LT((moved_rim - Vector3d(0.347, 0.0, -0.296)).norm(), 1e-9) << moved_rim.transpose();
  picture.render(moved);
  EXPECT_TRUE(is_orange(picture.at(moved_rim))) << "ring 0 where it fell: " << show(picture.at(moved_rim));
  EXPECT_FALSE(is_orange(picture.at(start_rim))) << "not where it was: " << show(picture.at(start_rim));
  EXPECT_FALSE(is_pink(picture.at(straw_top))) << "straw 1 was pushed away: " << show(picture.at(straw_top));
  const Vector3d pushed_top = script.task().straw_center(1) + Vector3d(0, 0, 0.5 * box().straws[1].diameter);
  EXPECT_TRUE(is_pink(picture.at(pushed_top))) << show(picture.at(pushed_top));
}

}  // namespace
}  // namespace lapsurgie::sim
