// The simulated endoscope image: the instrument is drawn where the camera
// model projects it, in both eyes with the stereo disparity of its depth;
// the jaw opening (and its drop shadow) and the tip motion show in the image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "lapsurgie/sim/endoscope_renderer.hpp"
#include "rendered_pixel.hpp"
#include "lapsurgie/sim/trainer_box.hpp"

namespace lapsurgie::sim {
namespace {

using teleop::Arm;

constexpr double kShaftLength = 0.40;  // the shipped profile's l1

// An arm whose shaft runs from its port to `base_p_tip`, tip frame parallel to the shaft.
ArmScene through_port(const Eigen::Vector3d& base_p_rcm, const Eigen::Vector3d& base_p_tip,
                      double jaw) {
  const Eigen::Vector3d s = (base_p_tip - base_p_rcm).normalized();
  Eigen::Matrix3d r;
  r.col(0) = s;
  r.col(1) = s.cross(Eigen::Vector3d::UnitX()).normalized();
  r.col(2) = s.cross(r.col(1));
  ArmScene arm;
  arm.base_p_rcm = base_p_rcm;
  arm.shaft_length = kShaftLength;
  arm.base_T_shaft.linear() = r;
  arm.base_T_shaft.translation() = base_p_tip - kShaftLength * s;
  arm.base_T_tt.linear() = r;
  arm.base_T_tt.translation() = base_p_tip;
  arm.jaw = jaw;
  return arm;
}

SceneSnapshot neutral_scene() {
  SceneSnapshot scene;
  scene.box = std::make_shared<const TrainerBox>(shipped_trainer_box());
  for (Arm a : teleop::kArms) {
    scene.arms[teleop::index_of(a)] =
        through_port(scene.box->port(a), scene.box->neutral_tip(a).translation(), 0.0);
  }
  return scene;
}

class Rendered {
 public:
  explicit Rendered(const StereoCamera& camera = kDefaultStereoCamera)
      : renderer_(camera), image_(2 * camera.eye_width, camera.eye_height) {}

  void render(const SceneSnapshot& scene) { ASSERT_TRUE(renderer_.render(scene, image_.view())); }

  [[nodiscard]] Pixel at(Eye eye, int column, int row) const {
    return pixel_at(image_, camera().eye_width, eye, column, row);
  }
  [[nodiscard]] Pixel at(Eye eye, const Eigen::Vector2d& px) const {
    return at(eye, static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y())));
  }
  [[nodiscard]] double luma(Eye eye, int column, int row) const { return at(eye, column, row).y; }
  [[nodiscard]] const StereoCamera& camera() const { return renderer_.camera(); }
  [[nodiscard]] const I420Image& image() const { return image_; }
  EndoscopeRenderer& renderer() { return renderer_; }

 private:
  EndoscopeRenderer renderer_;
  I420Image image_;
};

// The instrument is metal grey: no chroma, unlike floor, pegs and rings.
bool is_instrument(const Pixel& p) {
  return std::abs(p.u - 128) <= 4 && std::abs(p.v - 128) <= 4 && p.y > 40;
}

Eigen::Vector3d cam_point(const SceneSnapshot& scene, const Eigen::Vector3d& base_p) {
  return scene.box->base_T_cam.inverse() * base_p;
}

TEST(EndoscopeRenderer, DrawsTheInstrumentWhereTheCameraProjectsItsTipInBothEyes) {
  Rendered r;
  const SceneSnapshot scene = neutral_scene();
  r.render(scene);
  for (Arm a : teleop::kArms) {
    const Eigen::Vector3d cam_p = cam_point(scene, scene.arm(a).base_T_tt.translation());
    for (Eye eye : {Eye::left, Eye::right}) {
      const Eigen::Vector2d px = r.camera().project(eye, cam_p);
      ASSERT_TRUE(px.x() > 0 && px.x() < r.camera().eye_width && px.y() > 0 &&
                  px.y() < r.camera().eye_height)
          << px.transpose();
      const Pixel p = r.at(eye, px);
      EXPECT_TRUE(is_instrument(p)) << teleop::to_string(a) << " arm, eye "
                                    << (eye == Eye::left ? "left" : "right") << " at "
                                    << px.transpose() << ": Y " << p.y << " U " << p.u << " V "
                                    << p.v;
    }
  }
  // The box floor in a corner far from the instruments is not instrument-coloured.
  EXPECT_FALSE(is_instrument(r.at(Eye::left, 60, 680)));
  EXPECT_GT(r.renderer().last_polygon_count(), 100u);
}

// The tip's closed jaws face the camera squarely (cam-frame construction),
// so their left edge is one 3D line for both eyes: its disparity in the
// image must be fx·baseline/depth.
TEST(EndoscopeRenderer, DisparityOfTheJawEdgeIsFocalTimesBaselineOverDepth) {
  Rendered r;
  SceneSnapshot scene = neutral_scene();
  const InstrumentLook look;
  const Eigen::Isometry3d& base_T_cam = scene.box->base_T_cam;
  for (const double depth : {0.06, 0.09, 0.13}) {
    SCOPED_TRACE(depth);
    // Tip frame in cam: x (along the instrument) down the image, the jaws'
    // opening plane (x-z) the image plane.
    Eigen::Isometry3d cam_T_tt = Eigen::Isometry3d::Identity();
    cam_T_tt.linear().col(0) = Eigen::Vector3d::UnitY();
    cam_T_tt.linear().col(1) = Eigen::Vector3d::UnitZ();
    cam_T_tt.linear().col(2) = Eigen::Vector3d::UnitX();
    cam_T_tt.translation() = Eigen::Vector3d(-0.01, -0.01, depth);
    ArmScene& arm = scene.arms[teleop::index_of(Arm::left)];
    arm.base_T_tt = base_T_cam * cam_T_tt;
    arm.base_T_shaft = arm.base_T_tt;
    arm.base_T_shaft.translation() -= kShaftLength * arm.base_T_tt.linear().col(0);
    arm.jaw = 0.0;
    r.render(scene);

    // A row through the middle of the jaws; their left edge is at cam x =
    // tip x − jaw thickness, on their front face (half a jaw width nearer).
    const double front = depth - 0.5 * look.jaw_width;
    const Eigen::Vector3d edge(-0.01 - look.jaw_thickness,
                               -0.01 + look.wrist_length + 0.5 * look.jaw_length, front);
    const double expected = r.camera().fx * r.camera().baseline / front;
    double measured[2] = {0.0, 0.0};
    for (Eye eye : {Eye::left, Eye::right}) {
      const Eigen::Vector2d px = r.camera().project(eye, edge);
      const int row = static_cast<int>(std::lround(px.y()));
      const int c0 = static_cast<int>(std::lround(px.x()));
      // Sub-pixel edge: where luma crosses halfway from outside to inside.
      const double outside = r.luma(eye, c0 - 8, row);
      const double inside = r.luma(eye, c0 + 8, row);
      ASSERT_GT(inside - outside, 40.0) << "no jaw edge near column " << c0;
      const double half = 0.5 * (inside + outside);
      double crossing = -1.0;
      for (int c = c0 - 8; c < c0 + 8; ++c) {
        const double a = r.luma(eye, c, row);
        const double b = r.luma(eye, c + 1, row);
        if (a < half && b >= half) crossing = c + (half - a) / (b - a);
      }
      ASSERT_GE(crossing, 0.0);
      EXPECT_NEAR(crossing, px.x(), 0.5) << (eye == Eye::left ? "left" : "right");
      measured[eye == Eye::left ? 0 : 1] = crossing;
    }
    EXPECT_NEAR(measured[0] - measured[1], expected, 1.0);
  }
}

TEST(EndoscopeRenderer, OpeningTheJawChangesPixelsNearTheTipOnly) {
  Rendered closed;
  Rendered open;
  SceneSnapshot scene = neutral_scene();
  closed.render(scene);
  scene.arms[teleop::index_of(Arm::right)].jaw = 60.0 * 3.14159265358979323846 / 180.0;
  open.render(scene);

  const Eigen::Vector3d base_tip = scene.arm(Arm::right).base_T_tt.translation();
  const Eigen::Vector3d cam_tip = cam_point(scene, base_tip);
  // The jaws' drop shadow changes too, on the floor where the tip's shadow falls.
  const Eigen::Vector3d light = EndoscopeRenderer::base_shadow_direction();
  const Eigen::Vector3d base_shadow =
      base_tip + light * ((scene.box->floor_z() - base_tip.z()) / light.z());
  const Eigen::Vector3d cam_shadow = cam_point(scene, base_shadow);
  for (Eye eye : {Eye::left, Eye::right}) {
    const Eigen::Vector2d tip = closed.camera().project(eye, cam_tip);
    const Eigen::Vector2d shadow = closed.camera().project(eye, cam_shadow);
    int near_changed = 0;
    int shadow_changed = 0;
    int far_changed = 0;
    for (int row = 0; row < closed.camera().eye_height; row += 2) {
      for (int col = 0; col < closed.camera().eye_width; col += 2) {
        const bool changed =
            std::abs(closed.at(eye, col, row).y - open.at(eye, col, row).y) > 20;
        if (!changed) continue;
        if ((Eigen::Vector2d(col, row) - tip).norm() < 350.0) {
          ++near_changed;
        } else if ((Eigen::Vector2d(col, row) - shadow).norm() < 200.0) {
          ++shadow_changed;
        } else {
          ++far_changed;
        }
      }
    }
    EXPECT_GT(near_changed, 100) << "the opened jaws must show";
    EXPECT_GT(shadow_changed, 10) << "and their shadow";
    EXPECT_EQ(far_changed, 0) << "nothing else may change";
  }
}

TEST(EndoscopeRenderer, TheInstrumentFollowsItsTip) {
  Rendered before;
  Rendered after;
  SceneSnapshot scene = neutral_scene();
  before.render(scene);
  const Eigen::Vector3d old_tip = scene.arm(Arm::left).base_T_tt.translation();
  // 2 cm to the left and 3 cm down in the picture: away from the left shaft,
  // which comes in from the upper left.
  const Eigen::Vector3d new_tip =
      old_tip + scene.box->base_T_cam.linear() * Eigen::Vector3d(-0.02, 0.03, 0.0);
  scene.arms[teleop::index_of(Arm::left)] =
      through_port(scene.box->port(Arm::left), new_tip, 0.0);
  after.render(scene);
  for (Eye eye : {Eye::left, Eye::right}) {
    const Eigen::Vector2d old_px = before.camera().project(eye, cam_point(scene, old_tip));
    const Eigen::Vector2d new_px = before.camera().project(eye, cam_point(scene, new_tip));
    ASSERT_GT((old_px - new_px).norm(), 100.0);
    EXPECT_TRUE(is_instrument(before.at(eye, old_px)));
    EXPECT_FALSE(is_instrument(after.at(eye, old_px))) << "the tip left";
    EXPECT_TRUE(is_instrument(after.at(eye, new_px))) << "the tip arrived";
    EXPECT_FALSE(is_instrument(before.at(eye, new_px)));
  }
}

TEST(EndoscopeRenderer, RefusesAnImageOfTheWrongSizeOrASceneWithoutBox) {
  EndoscopeRenderer renderer(kDefaultStereoCamera);
  I420Image wrong(1280, 720);
  EXPECT_FALSE(renderer.render(neutral_scene(), wrong.view()));
  I420Image right(2560, 720);
  EXPECT_FALSE(renderer.render(SceneSnapshot{}, right.view()));
  EXPECT_TRUE(renderer.render(neutral_scene(), right.view()));
}

TEST(EndoscopeRenderer, RendersOtherCameraSizesAndTheShaftThroughTheNearPlane) {
  StereoCamera small;
  small.eye_width = 320;
  small.eye_height = 240;
  small.fx = small.fy = 228.5;
  small.cx = 159.5;
  small.cy = 119.5;
  ASSERT_EQ(find_stereo_camera_violation(small), "");
  Rendered r(small);
  SceneSnapshot scene = neutral_scene();
  // A tip right in front of the lens: the shaft crosses the near plane.
  const Eigen::Vector3d base_p_tip = scene.box->base_T_cam * Eigen::Vector3d(0.0, 0.0, 0.02);
  scene.arms[teleop::index_of(Arm::left)] =
      through_port(scene.box->port(Arm::left), base_p_tip, 0.0);
  r.render(scene);
  const Eigen::Vector3d cam_tip(0.0, 0.0, 0.02);
  EXPECT_TRUE(is_instrument(r.at(Eye::left, small.project(Eye::left, cam_tip))));
}

}  // namespace
}  // namespace lapsurgie::sim
