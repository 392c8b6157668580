// Master mapping, clutch re-anchoring and absolute orientation (teleop.md).
// Expected values are built from the formulas of teleop.md directly, with
// random frames from a printed seed. Grasper and speed limiter:
// teleop_grasper_speed_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "chain_fixtures.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/teleop/master_mapping.hpp"
#include "teleop_pose_fixtures.hpp"

namespace lapsurgie::teleop {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using math::deg_to_rad;
using test::random_pose;
using test::random_unit;
using test::random_vector;
using test::rotation;
using test::same_pose;

struct Frames {
  Isometry3d base_T_cam;
  Matrix3d view_R_master;
  double scale;
};

Frames random_frames(std::mt19937_64& engine) {
  std::uniform_real_distribution<double> scale(0.05, 1.0);
  return {random_pose(engine, 1.0), test::random_rotation(engine), scale(engine)};
}

// ---------------------------------------------------------------- mapping

TEST(TeleopMapping, TipDisplacementIsScaledMasterDisplacementThroughTheViewFrame) {
  auto engine = test::seeded_engine("TeleopMapping.TipDisplacement", 20260301);
  for (int i = 0; i < 500; ++i) {
    const Frames f = random_frames(engine);
    MasterMapping mapping(f.base_T_cam, f.view_R_master, f.scale);
    const Isometry3d master_T_m0 = random_pose(engine, 0.3);
    const Isometry3d base_T_tt0 = random_pose(engine, 0.5);
    mapping.anchor(master_T_m0, base_T_tt0);
    EXPECT_TRUE(same_pose(*mapping.target(master_T_m0), base_T_tt0, 1e-12));

    // Any new master pose: the position follows the displacement alone.
    const Isometry3d master_T_m = random_pose(engine, 0.3);
    const Vector3d master_d = master_T_m.translation() - master_T_m0.translation();
    const Vector3d expected =
        base_T_tt0.translation() + f.scale * f.base_T_cam.linear() * f.view_R_master * master_d;
    EXPECT_LT((mapping.target(master_T_m)->translation() - expected).norm(), 1e-12);
  }
}

TEST(TeleopMapping, IncrementalRotationAboutAViewAxisTurnsTheTipAboutTheSameAxisInBase) {
  auto engine = test::seeded_engine("TeleopMapping.IncrementalRotation", 417);
  std::uniform_real_distribution<double> angle_dist(-3.0, 3.0);
  for (int i = 0; i < 500; ++i) {
    const Frames f = random_frames(engine);
    MasterMapping mapping(f.base_T_cam, f.view_R_master, f.scale);
    const Isometry3d master_T_m0 = random_pose(engine, 0.3);
    const Isometry3d base_T_tt0 = random_pose(engine, 0.5);
    mapping.anchor(master_T_m0, base_T_tt0);

    // Master rotated about view axis a by angle (in place): view_R_m = R(a, angle) · view_R_m0.
    const Vector3d view_a = random_unit(engine);
    const double angle = angle_dist(engine);
    Isometry3d master_T_m = master_T_m0;
    master_T_m.linear() = f.view_R_master.transpose() * rotation(view_a, angle) * f.view_R_master *
                          master_T_m0.linear();
    const Isometry3d target = *mapping.target(master_T_m);

    const Matrix3d expected = rotation(f.base_T_cam.linear() * view_a, angle) * base_T_tt0.linear();
    EXPECT_LT(math::rotation_distance(target.linear(), expected), 1e-11);
    EXPECT_NEAR(math::rotation_distance(base_T_tt0.linear(), target.linear()), std::abs(angle),
                1e-9);
    EXPECT_LT((target.translation() - base_T_tt0.translation()).norm(),
              1e-12);  // rotation in place
  }
}

TEST(TeleopMapping, ScaleChangeCausesNoJumpAndLaterMotionUsesTheNewScale) {
  auto engine = test::seeded_engine("TeleopMapping.ScaleChange", 99);
  std::uniform_real_distribution<double> scale(0.05, 1.0);
  for (int i = 0; i < 300; ++i) {
    const Frames f = random_frames(engine);
    MasterMapping mapping(f.base_T_cam, f.view_R_master, f.scale);
    mapping.anchor(random_pose(engine, 0.3), random_pose(engine, 0.5));
    const Isometry3d master_T_m1 = random_pose(engine, 0.3);
    const Isometry3d published = *mapping.target(master_T_m1);

    const double new_scale = scale(engine);
    ASSERT_TRUE(mapping.set_scale(new_scale, master_T_m1, published));
    EXPECT_EQ(mapping.scale(), new_scale);
    EXPECT_TRUE(same_pose(*mapping.target(master_T_m1), published, 1e-12));  // no jump

    Isometry3d master_T_m2 = master_T_m1;
    const Vector3d d = random_vector(engine, 0.05);
    master_T_m2.translation() += d;
    const Vector3d expected =
        published.translation() + new_scale * f.base_T_cam.linear() * f.view_R_master * d;
    EXPECT_LT((mapping.target(master_T_m2)->translation() - expected).norm(), 1e-12);
  }
}

TEST(TeleopMapping, RejectsBadScaleAndHasNoTargetBeforeAnchoring) {
  EXPECT_THROW(MasterMapping(Isometry3d::Identity(), Matrix3d::Identity(), 0.0),
               std::invalid_argument);
  EXPECT_THROW(MasterMapping(Isometry3d::Identity(), Matrix3d::Identity(), std::nan("")),
               std::invalid_argument);
  MasterMapping mapping(TeleopConfig{});
  EXPECT_FALSE(mapping.anchored());
  EXPECT_FALSE(mapping.target(Isometry3d::Identity()).has_value());
  mapping.anchor(Isometry3d::Identity(), Isometry3d::Identity());
  EXPECT_FALSE(mapping.set_scale(-1.0, Isometry3d::Identity(), Isometry3d::Identity()));
  EXPECT_FALSE(mapping.set_scale(INFINITY, Isometry3d::Identity(), Isometry3d::Identity()));
  EXPECT_EQ(mapping.scale(), TeleopConfig{}.scale);
}

TEST(TeleopMapping, ClutchEdgesNeverMoveTheTargetAndItHoldsWhileClutched) {
  auto engine = test::seeded_engine("TeleopMapping.ClutchEdges", 5150);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> small_angle(-0.01, 0.01);
  for (int run = 0; run < 20; ++run) {
    const Frames f = random_frames(engine);
    MasterMapping mapping(f.base_T_cam, f.view_R_master, f.scale);
    ClutchTracker clutch;
    Isometry3d master_T_m = random_pose(engine, 0.2);
    Isometry3d published = random_pose(engine, 0.5);
    const Vector3d start = published.translation();
    mapping.anchor(master_T_m, published);  // engage
    Vector3d engaged_master_travel = Vector3d::Zero();
    bool pedal = false;
    int edges = 0;
    for (int cycle = 0; cycle < 3000; ++cycle) {
      // Random master motion (translation and rotation) and random clutch presses.
      const Vector3d step = random_vector(engine, 0.002);
      master_T_m.translation() += step;
      master_T_m.linear() =
          master_T_m.linear() * rotation(random_unit(engine), small_angle(engine));
      if (unit(engine) < 0.02) pedal = !pedal;

      // The caller's logic (supervisor/cycle).
      const Isometry3d before = published;
      const ClutchEdge edge = clutch.update(pedal);
      if (edge == ClutchEdge::released) mapping.anchor(master_T_m, published);
      if (!clutch.pressed()) {
        published = *mapping.target(master_T_m);
        if (edge == ClutchEdge::none) engaged_master_travel += step;
      }

      if (edge != ClutchEdge::none) {
        ++edges;
        EXPECT_TRUE(same_pose(published, before, 1e-12)) << "edge at cycle " << cycle;
      }
      if (clutch.pressed()) {
        EXPECT_TRUE(same_pose(published, before, 0.0)) << "moved while clutched";
      }
    }
    EXPECT_GT(edges, 10);
    // Clutching lets the master reposition: the tip moved by the engaged travel only.
    const Vector3d expected =
        start + f.scale * f.base_T_cam.linear() * f.view_R_master * engaged_master_travel;
    EXPECT_LT((published.translation() - expected).norm(), 1e-10);
  }
}

TEST(TeleopMapping, ClutchTrackerReportsEdgesOnce) {
  ClutchTracker clutch;
  EXPECT_EQ(clutch.update(false), ClutchEdge::none);
  EXPECT_EQ(clutch.update(true), ClutchEdge::pressed);
  EXPECT_EQ(clutch.update(true), ClutchEdge::none);
  EXPECT_TRUE(clutch.pressed());
  EXPECT_EQ(clutch.update(false), ClutchEdge::released);
  EXPECT_EQ(clutch.update(false), ClutchEdge::none);
  clutch.reset(true);
  EXPECT_EQ(clutch.update(true), ClutchEdge::none);
}

// A master pose whose orientation, seen in base through the view, is
// base_R_tt turned by `angle` about a random axis.
Isometry3d master_misaligned_by(const Frames& f, const Matrix3d& base_R_tt, double angle,
                                std::mt19937_64& engine) {
  Isometry3d master_T_m = random_pose(engine, 0.2);
  const Matrix3d base_R_m = base_R_tt * rotation(random_unit(engine), angle);
  master_T_m.linear() = f.view_R_master.transpose() * f.base_T_cam.linear().transpose() * base_R_m;
  return master_T_m;
}

TEST(TeleopMapping, AbsoluteOrientationEngagesOnlyWithinTheGateThenFollowsTheMaster) {
  auto engine = test::seeded_engine("TeleopMapping.AbsoluteOrientation", 8080);
  const double gate = LimitsConfig{}.absolute_orientation_gate;
  ASSERT_NEAR(gate, deg_to_rad(5.0), 1e-15);
  std::uniform_real_distribution<double> outside(deg_to_rad(5.1), deg_to_rad(170.0));
  std::uniform_real_distribution<double> inside(0.0, deg_to_rad(4.9));
  for (int i = 0; i < 200; ++i) {
    const Frames f = random_frames(engine);
    MasterMapping mapping(f.base_T_cam, f.view_R_master, f.scale, true, gate);
    const Isometry3d base_T_tt0 = random_pose(engine, 0.5);

    // Misaligned at engage: relative mapping, waiting, with the angle reported.
    const double far_angle = outside(engine);
    Isometry3d master_T_m = master_misaligned_by(f, base_T_tt0.linear(), far_angle, engine);
    mapping.anchor(master_T_m, base_T_tt0);
    EXPECT_EQ(mapping.orientation_state().mode, OrientationMode::waiting_for_alignment);
    EXPECT_FALSE(mapping.absolute_active());
    EXPECT_NEAR(mapping.orientation_state().misalignment, far_angle, 1e-9);
    MasterMapping relative(f.base_T_cam, f.view_R_master, f.scale);
    relative.anchor(master_T_m, base_T_tt0);
    for (int k = 0; k < 5;
         ++k) {  // rotating while engaged keeps it relative (misalignment constant)
      Isometry3d moved = master_T_m;
      moved.linear() = moved.linear() * rotation(random_unit(engine), 0.3);
      EXPECT_TRUE(same_pose(*mapping.target(moved), *relative.target(moved), 1e-12));
      EXPECT_FALSE(mapping.absolute_active());
      EXPECT_NEAR(mapping.orientation_state().misalignment, far_angle, 1e-9);
    }

    // While clutched the operator turns the master into the gate; release re-anchors and engages.
    const Isometry3d held = *mapping.target(master_T_m);
    const double near_angle = inside(engine);
    master_T_m = master_misaligned_by(f, held.linear(), near_angle, engine);
    EXPECT_NEAR(mapping.misalignment(master_T_m, held.linear()), near_angle, 1e-9);
    mapping.anchor(master_T_m, held);
    EXPECT_TRUE(mapping.absolute_active());
    // The engagement step is at most the gate (the speed limiter ramps it).
    EXPECT_LE(math::rotation_distance(mapping.target(master_T_m)->linear(), held.linear()),
              gate + 1e-12);

    // Then the tip orientation is the master's in the view frame, exactly; position still relative.
    for (int k = 0; k < 5; ++k) {
      Isometry3d moved = random_pose(engine, 0.2);
      const Isometry3d target = *mapping.target(moved);
      const Matrix3d expected = f.base_T_cam.linear() * f.view_R_master * moved.linear();
      EXPECT_LT(math::rotation_distance(target.linear(), expected), 1e-12);
      const Vector3d expected_p =
          held.translation() + f.scale * f.base_T_cam.linear() * f.view_R_master *
                                   (moved.translation() - master_T_m.translation());
      EXPECT_LT((target.translation() - expected_p).norm(), 1e-12);
      EXPECT_TRUE(mapping.absolute_active());
    }
    // A scale change keeps absolute mode engaged and does not jump.
    const Isometry3d last = *mapping.target(master_T_m);
    ASSERT_TRUE(mapping.set_scale(0.5, master_T_m, last));
    EXPECT_TRUE(mapping.absolute_active());
    EXPECT_TRUE(same_pose(*mapping.target(master_T_m), last, 1e-12));
  }
}

TEST(TeleopMapping, AbsoluteOrientationOffIsPlainRelative) {
  MasterMapping mapping(TeleopConfig{});
  mapping.anchor(Isometry3d::Identity(), Isometry3d::Identity());
  EXPECT_EQ(mapping.orientation_state().mode, OrientationMode::relative);
  EXPECT_FALSE(mapping.absolute_requested());
  mapping.set_absolute_orientation(true);
  EXPECT_EQ(mapping.orientation_state().mode, OrientationMode::waiting_for_alignment);
  (void)mapping.target(Isometry3d::Identity());  // aligned (both identity): engages
  EXPECT_TRUE(mapping.absolute_active());
  mapping.set_absolute_orientation(false);
  EXPECT_FALSE(mapping.absolute_active());
}

}  // namespace
}  // namespace lapsurgie::teleop
