// The shipped endoscope's picture (issue 18): with the simulator's own
// instrument model at the neutral tips and through the demo's motion, both
// instruments are in each eye — tips inside the image and below the video
// timestamp strip, each instrument a few thousand pixels of neutral grey
// coming in from its own side, an open jaw readable as two jaws — and the
// shading is Lambert's (a face towards the lens brighter than a grazing one)
// with drop shadows on the floor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/sim/calibration_views.hpp"
#include "lapsurgie/sim/endoscope_renderer.hpp"
#include "rendered_pixel.hpp"
#include "lapsurgie/sim/simulated_instrument.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/demo_script.hpp"
#include "lapsurgie/teleop/master_script.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"
#include "lapsurgie/video/timestamp_strip.hpp"

namespace lapsurgie::sim {
namespace {

using teleop::Arm;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr std::array<Eye, 2> kEyes{Eye::left, Eye::right};

const char* name(Eye eye) { return eye == Eye::left ? "left eye" : "right eye"; }

std::shared_ptr<const TrainerBox> box() {
  static const auto shared = std::make_shared<const TrainerBox>(shipped_trainer_box());
  return shared;
}

// Both arms at their neutral tips through the simulator's instrument model.
SceneSnapshot neutral_scene(double jaw) {
  auto scenes = CalibrationScenes::create(box(), kinematics::shipped_profile());
  EXPECT_TRUE(scenes) << scenes.error().message;
  SceneSnapshot scene = scenes.value().neutral();
  for (ArmScene& arm : scene.arms) arm.jaw = jaw;
  return scene;
}

// The scene without `arm`: a zero-length instrument draws nothing.
SceneSnapshot only(SceneSnapshot scene, Arm keep) {
  for (Arm a : teleop::kArms) {
    if (a != keep) scene.arms[teleop::index_of(a)] = ArmScene{};
  }
  return scene;
}

// Neutral grey (no chroma) above black: only the instrument is drawn so.
bool is_instrument(const Pixel& p) {
  return std::abs(p.u - 128) <= 4 && std::abs(p.v - 128) <= 4 && p.y > 24;
}

class Frame {
 public:
  Frame() : renderer_(kDefaultStereoCamera), image_(renderer_.image_width(), renderer_.image_height()) {}

  void render(const SceneSnapshot& scene) { ASSERT_TRUE(renderer_.render(scene, image_.view())); }

  [[nodiscard]] Pixel at(Eye eye, int column, int row) const {
    return pixel_at(image_, camera().eye_width, eye, column, row);
  }
  [[nodiscard]] Pixel at(Eye eye, const Eigen::Vector2d& px) const {
    return at(eye, static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y())));
  }
  [[nodiscard]] const StereoCamera& camera() const { return renderer_.camera(); }
  [[nodiscard]] int width() const { return camera().eye_width; }
  [[nodiscard]] int height() const { return camera().eye_height; }
  /// Rows the video timestamp strip covers (written across the whole frame).
  [[nodiscard]] int strip() const { return video::timestamp_strip_height(renderer_.image_width()); }

  /// Where a base-frame point is in an eye's image.
  [[nodiscard]] Eigen::Vector2d project(Eye eye, const Eigen::Vector3d& base_p) const {
    return camera().project(eye, box()->base_T_cam.inverse() * base_p);
  }
  [[nodiscard]] bool inside_below_strip(const Eigen::Vector2d& px, double margin) const {
    return px.x() >= margin && px.x() <= width() - 1 - margin && px.y() >= strip() + margin &&
           px.y() <= height() - 1 - margin;
  }

 private:
  EndoscopeRenderer renderer_;
  I420Image image_;
};

// An instrument's pixels in one eye, with where they touch the image's border.
struct Coverage {
  int pixels = 0;
  int below_strip = 0;
  int border = 0;              // pixels on the image's outermost two rows or columns
  double border_column = 0.0;  // their mean column
};

Coverage coverage(const Frame& frame, Eye eye) {
  Coverage c;
  for (int row = 0; row < frame.height(); ++row) {
    for (int col = 0; col < frame.width(); ++col) {
      if (!is_instrument(frame.at(eye, col, row))) continue;
      ++c.pixels;
      if (row >= frame.strip()) ++c.below_strip;
      if (row < 2 || col < 2 || col >= frame.width() - 2 || row >= frame.height() - 2) {
        ++c.border;
        c.border_column += col;
      }
    }
  }
  if (c.border > 0) c.border_column /= c.border;
  return c;
}

// A point inside jaw k (0: the tip's +z side) at a fraction of its length,
// as the renderer draws the jaws (endoscope_renderer.hpp).
Eigen::Vector3d in_jaw(const ArmScene& arm, int k, double fraction) {
  const InstrumentLook look;
  const Eigen::Matrix3d& tt = arm.base_T_tt.linear();
  const double side = k == 0 ? 1.0 : -1.0;
  const Eigen::Vector3d along =
      std::cos(0.5 * arm.jaw) * tt.col(0) + side * std::sin(0.5 * arm.jaw) * tt.col(2);
  const Eigen::Vector3d across = side * along.cross(tt.col(1));
  const Eigen::Vector3d pivot = arm.base_T_tt.translation() + look.wrist_length * tt.col(0);
  return pivot + fraction * look.jaw_length * along + 0.5 * look.jaw_thickness * across;
}

// Minimum instrument area per eye: the shaft (8 mm across, ~0.1 m from the
// lens: ~70 px wide) over a few centimetres, the wrist and the jaws; at the
// neutral pose each instrument covers several times this much.
constexpr int kMinInstrumentPixels = 20000;
// Of that, at least this much below the timestamp strip: the working end.
constexpr int kMinBelowStrip = 15000;

TEST(EndoscopeView, BothInstrumentsAreInEachEyeAtTheirNeutralTips) {
  const SceneSnapshot scene = neutral_scene(40.0 * kDeg);
  Frame both;
  both.render(scene);
  for (Arm a : teleop::kArms) {
    Frame alone;
    alone.render(only(scene, a));
    const ArmScene& arm = scene.arm(a);
    for (Eye eye : kEyes) {
      SCOPED_TRACE(std::string(teleop::to_string(a)) + " instrument, " + name(eye));
      // The tip and both jaws inside the picture, below the strip.
      const Eigen::Vector2d tip = both.project(eye, arm.base_T_tt.translation());
      EXPECT_TRUE(both.inside_below_strip(tip, 40.0)) << "tip at " << tip.transpose();
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector2d end = both.project(eye, in_jaw(arm, k, 1.0));
        EXPECT_TRUE(both.inside_below_strip(end, 40.0)) << "jaw " << k << " ends at " << end.transpose();
      }
      EXPECT_TRUE(is_instrument(both.at(eye, tip))) << "the tip is not hidden";
      // Its own side of the picture: the tip, and where the shaft comes in.
      const bool left = a == Arm::left;
      EXPECT_EQ(tip.x() < 0.5 * both.width(), left) << tip.transpose();
      const Coverage c = coverage(alone, eye);
      EXPECT_GE(c.pixels, kMinInstrumentPixels);
      EXPECT_GE(c.below_strip, kMinBelowStrip);
      EXPECT_GT(c.border, 50) << "the shaft comes into the picture from outside it";
      EXPECT_EQ(c.border_column < 0.5 * both.width(), left) << "comes in at column " << c.border_column;
      std::printf("%s instrument, %s: %d px (%d below the strip), enters at column %.0f, tip (%.0f, %.0f)\n",
                  std::string(teleop::to_string(a)).c_str(), name(eye), c.pixels, c.below_strip,
                  c.border_column, tip.x(), tip.y());
    }
  }
}

TEST(EndoscopeView, AnOpenJawShowsTwoJawsAndAClosedOneNone) {
  for (const double jaw : {40.0 * kDeg, 0.0}) {
    const SceneSnapshot scene = neutral_scene(jaw);
    Frame frame;
    frame.render(scene);
    for (Arm a : teleop::kArms) {
      const ArmScene& arm = scene.arm(a);
      for (Eye eye : kEyes) {
        SCOPED_TRACE(std::string(teleop::to_string(a)) + ", " + name(eye) + ", jaw " +
                     std::to_string(jaw / kDeg) + "°");
        const Eigen::Vector2d p0 = frame.project(eye, in_jaw(arm, 0, 0.7));
        const Eigen::Vector2d p1 = frame.project(eye, in_jaw(arm, 1, 0.7));
        EXPECT_TRUE(is_instrument(frame.at(eye, p0))) << "jaw 0 at " << p0.transpose();
        EXPECT_TRUE(is_instrument(frame.at(eye, p1))) << "jaw 1 at " << p1.transpose();
        // Between the jaws: background (open) or the jaws themselves (closed).
        int gap = 0;
        constexpr int kSamples = 21;
        for (int i = 0; i < kSamples; ++i) {
          const double s = 0.3 + 0.4 * i / (kSamples - 1.0);
          gap += is_instrument(frame.at(eye, p0 + s * (p1 - p0))) ? 0 : 1;
        }
        if (jaw > 0.0) {
          EXPECT_GT((p1 - p0).norm(), 30.0) << "jaws 0.7 of their length out, apart in the image";
          EXPECT_GE(gap, 5) << "of " << kSamples << " samples between the jaws";
        } else {
          EXPECT_EQ(gap, 0) << "closed jaws touch";
        }
      }
    }
  }
}

// The demo's master (teleop/demo_script.cpp) through the console's own cycle,
// the robot following each command: the tips follow the camera frame, so
// they must stay in the picture, below the strip, for the whole pass.
TEST(EndoscopeView, TheDemoKeepsBothInstrumentsInThePicture) {
  const teleop::TeleopConfig& config = teleop::default_config();
  const teleop::DemoScript demo = teleop::make_demo_script(config);
  std::vector<teleop::MasterScriptLine> lines;
  for (const std::string& text : demo.lines) {
    auto line = teleop::parse_master_script_line(text);
    ASSERT_TRUE(line) << text;
    lines.push_back(*line);
  }
  teleop::TeleopCycle cycle(config);
  cycle.set_robot_operating_state(teleop::RobotOperatingState::enabled);
  std::array<std::optional<Eigen::Isometry3d>, 2> measured;
  std::array<teleop::MasterSample, 2> hands{};
  std::array<ArmScene, 2> drawn{};
  teleop::Pedals pedals;
  const std::array<SimulatedInstrument, 2> instruments{
      SimulatedInstrument(config.arm(Arm::left).profile, box()->port(Arm::left)),
      SimulatedInstrument(config.arm(Arm::right).profile, box()->port(Arm::right))};
  Frame frame;
  const double period = 1.0 / config.loop_rate;
  std::size_t next = 0;
  int checked = 0;
  double highest = 1e9;  // the smallest and largest rows of a tip or jaw end seen
  double lowest = -1e9;
  int engaged_cycles = 0;
  for (int step = 0; step * period < demo.period; ++step) {
    const double t = step * period;
    while (next < lines.size() && lines[next].t <= t) {
      const teleop::MasterScriptLine& line = lines[next++];
      if (line.operator_present) pedals.operator_present = *line.operator_present;
      if (line.clutch) pedals.clutch = *line.clutch;
      cycle.set_pedals(pedals);
      if (line.arm && line.pose) hands[teleop::index_of(*line.arm)].master_T_m = *line.pose;
      if (line.arm && line.gripper) hands[teleop::index_of(*line.arm)].gripper = *line.gripper;
      if (line.arm && line.engage) cycle.request_engage(*line.arm, *line.engage);
    }
    for (Arm a : teleop::kArms) {
      teleop::MasterSample sample = hands[teleop::index_of(a)];
      sample.t = t;
      cycle.on_master_sample(a, sample);
      cycle.on_measured_state(a, t, measured[teleop::index_of(a)]);
    }
    const teleop::CycleResult result = cycle.step(t);
    for (Arm a : teleop::kArms) {
      const teleop::ArmCycle& out = result.arm(a);
      if (!out.published) continue;
      measured[teleop::index_of(a)] = out.base_T_ee;
      if (out.state == teleop::ArmState::engaged) ++engaged_cycles;
      const auto pose = instruments[teleop::index_of(a)].at(out.base_T_ee);
      ASSERT_TRUE(pose) << pose.error().message;
      ArmScene& arm = drawn[teleop::index_of(a)];
      arm.base_T_ee = pose->base_T_ee;
      arm.base_T_shaft = pose->base_T_shaft;
      arm.shaft_length = config.arm(a).profile.l1;
      arm.base_T_tt = pose->base_T_tt;
      arm.base_p_rcm = box()->port(a);
      arm.jaw = out.jaw;
    }
    if (step % 50 != 0) continue;  // every 0.1 s at 500 Hz
    for (Arm a : teleop::kArms) {
      const ArmScene& arm = drawn[teleop::index_of(a)];
      if (!(arm.shaft_length > 0.0)) continue;
      for (Eye eye : kEyes) {
        const Eigen::Vector2d tip = frame.project(eye, arm.base_T_tt.translation());
        const Eigen::Vector2d jaw0 = frame.project(eye, in_jaw(arm, 0, 1.0));
        const Eigen::Vector2d jaw1 = frame.project(eye, in_jaw(arm, 1, 1.0));
        for (const Eigen::Vector2d& px : {tip, jaw0, jaw1}) {
          highest = std::min(highest, px.y());
          lowest = std::max(lowest, px.y());
          EXPECT_TRUE(frame.inside_below_strip(px, 10.0))
              << teleop::to_string(a) << ", " << name(eye) << ", t = " << t << " s: " << px.transpose();
        }
        EXPECT_EQ(tip.x() < 0.5 * frame.width(), a == Arm::left) << "t = " << t << " s";
        ++checked;
      }
    }
    if (step % 500 == 0) {  // every second, the picture itself
      SceneSnapshot scene;
      scene.box = box();
      scene.arms = drawn;
      frame.render(scene);
      for (Arm a : teleop::kArms) {
        const ArmScene& arm = drawn[teleop::index_of(a)];
        if (!(arm.shaft_length > 0.0)) continue;
        const Eigen::Vector2d tip = frame.project(Eye::left, arm.base_T_tt.translation());
        EXPECT_TRUE(is_instrument(frame.at(Eye::left, tip))) << teleop::to_string(a) << " tip at t = " << t;
      }
    }
  }
  EXPECT_GT(engaged_cycles, 1000) << "the demo moved the arms";
  EXPECT_GT(checked, 800);
  std::printf("demo: tips and jaws between rows %.0f and %.0f (the strip ends at %d)\n", highest, lowest,
              frame.strip());
}

// Lambert under the endoscope's headlight: across the left shaft, the face
// towards the lens is brighter than the faces turned away at its silhouette.
TEST(EndoscopeView, ShadingMakesAFaceTowardsTheLensBrighterThanAGrazingOne) {
  const SceneSnapshot scene = neutral_scene(0.0);
  Frame frame;
  frame.render(scene);
  const ArmScene& arm = scene.arm(Arm::left);
  const Eigen::Vector3d axis = arm.base_T_tt.linear().col(0);  // port → tip
  const Eigen::Vector3d base_p = arm.base_T_tt.translation() - 0.03 * axis;
  const Eigen::Vector3d cam_p = box()->base_T_cam.inverse() * base_p;
  for (Eye eye : kEyes) {
    SCOPED_TRACE(name(eye));
    const Eigen::Vector2d centre = frame.project(eye, base_p);
    const Eigen::Vector2d along = (frame.project(eye, base_p + 0.01 * axis) - centre).normalized();
    const Eigen::Vector2d across(-along.y(), along.x());
    const double radius = frame.camera().fx * 0.5 * InstrumentLook{}.shaft_diameter / cam_p.z();  // px
    ASSERT_GT(radius, 20.0);
    double lit = 0.0;
    for (double s = -0.25; s <= 0.25; s += 0.05) {
      const Pixel p = frame.at(eye, centre + s * radius * across);
      ASSERT_TRUE(is_instrument(p)) << "on the shaft at " << s << " of its radius";
      lit = std::max(lit, p.y - 16.0);
    }
    for (const double side : {-1.0, 1.0}) {
      double grazing = 0.0;
      for (double s = 0.84; s <= 0.9; s += 0.02) {
        const Pixel p = frame.at(eye, centre + side * s * radius * across);
        ASSERT_TRUE(is_instrument(p)) << "on the shaft at " << side * s << " of its radius";
        grazing = std::max(grazing, p.y - 16.0);
      }
      EXPECT_LT(grazing, 0.8 * lit) << "side " << side << ": grazing " << grazing << ", lit " << lit;
    }
  }
}

// The drop shadow: where a point of the shaft throws its shadow on the floor
// (along base_shadow_direction), the floor is darker with the instrument
// there than without, and still floor (green, not instrument grey).
TEST(EndoscopeView, InstrumentsThrowDropShadowsOnTheFloor) {
  const SceneSnapshot scene = neutral_scene(0.0);
  SceneSnapshot empty = scene;
  empty.arms = {};
  Frame with;
  Frame without;
  with.render(scene);
  without.render(empty);
  const Eigen::Vector3d light = EndoscopeRenderer::base_shadow_direction();
  ASSERT_LT(light.z(), -0.9) << "from above";
  for (Arm a : teleop::kArms) {
    const ArmScene& arm = scene.arm(a);
    for (Eye eye : kEyes) {
      SCOPED_TRACE(std::string(teleop::to_string(a)) + ", " + name(eye));
      // A point 4-9 cm up the shaft whose shadow falls on open floor (not on
      // a peg, a ring or a straw) in sight (not behind the instrument).
      std::optional<Eigen::Vector2d> floor_px;
      for (double up = 0.04; up <= 0.09 && !floor_px; up += 0.01) {
        const Eigen::Vector3d base_p = arm.base_T_tt.translation() - up * arm.base_T_tt.linear().col(0);
        const Eigen::Vector3d on_floor = base_p + light * ((box()->floor_z() - base_p.z()) / light.z());
        const Eigen::Vector2d px = with.project(eye, on_floor);
        if (with.inside_below_strip(px, 10.0) && without.at(eye, px).v < 124 &&
            !is_instrument(with.at(eye, px)))
          floor_px = px;
      }
      ASSERT_TRUE(floor_px) << "no shadow of the shaft falls on open floor";
      const Eigen::Vector2d px = *floor_px;
      const Pixel shadowed = with.at(eye, px);
      const Pixel lit = without.at(eye, px);
      EXPECT_FALSE(is_instrument(shadowed));
      EXPECT_LT(shadowed.v, 124) << "green: V below neutral";
      EXPECT_LT(shadowed.y, lit.y - 15) << "shadowed Y " << shadowed.y << ", lit " << lit.y;
    }
  }
}

}  // namespace
}  // namespace lapsurgie::sim
