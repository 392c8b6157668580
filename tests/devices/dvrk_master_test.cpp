// DvrkMaster against a stand-in for dVRK's ROS 2 dvrk_system (a plain Fast
// DDS participant with ROS 2 default QoS and no deadline offered).
#include <gtest/gtest.h>

#include <atomic>

#include "fake_dvrk.hpp"
#include "lapsurgie/devices/dds/dvrk_master.hpp"
#include "lapsurgie/math/validation.hpp"

namespace lapsurgie::devices::dds {
namespace {

using testing::FakeDvrk;
using testing::Recorder;
using testing::settings_for;
using testing::wait_until;
using teleop::Arm;

TEST(DvrkMaster, DeliversPoseWithGripperAndCombinedPedals) {
  const DdsSettings settings = settings_for(10);
  Recorder rec;
  auto master = make_dvrk_master(settings, rec.on_rejected());
  ASSERT_TRUE(master) << master.error().message;
  EXPECT_EQ((*master)->describe(), "dVRK over DDS domain 160 (MTML, MTMR)");
  ASSERT_TRUE((*master)->start(rec.sink()));
  FakeDvrk dvrk(settings);

  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  auto pose = FakeDvrk::pose_msg(0.1, q.coeffs(), 1'700'000'123, 500'000'000);
  sensor_msgs::msg::JointState gripper;
  gripper.position({0.3});
  ASSERT_TRUE(wait_until([&] {
    dvrk.gripper[0]->write(&gripper);
    dvrk.pose[0]->write(&pose);
    const auto last = rec.last_of(Arm::left);
    return last && last->sample.gripper == 0.3;
  }));
  const teleop::MasterSample left = rec.last_of(Arm::left)->sample;
  EXPECT_EQ(left.t, 0.0);  // the sink stamps it with the loop clock
  EXPECT_EQ(left.stamp_ns, 1'700'000'123'500'000'000);
  EXPECT_TRUE(left.master_T_m.translation().isApprox(Eigen::Vector3d(0.1, -0.02, 0.05), 1e-12));
  EXPECT_TRUE(left.master_T_m.linear().isApprox(q.toRotationMatrix(), 1e-12));

  // MTMR is the right arm; no gripper sample yet: no valid gripper.
  auto right_pose = FakeDvrk::pose_msg(-0.1, q.coeffs(), 5, 0);
  ASSERT_TRUE(wait_until([&] {
    dvrk.pose[1]->write(&right_pose);
    return rec.last_of(Arm::right).has_value();
  }));
  EXPECT_EQ(rec.last_of(Arm::right)->sample.gripper, 0.0);
  EXPECT_FALSE(rec.last_of(Arm::right)->sample.gripper_valid);
  EXPECT_DOUBLE_EQ(rec.last_of(Arm::right)->sample.master_T_m.translation().x(), -0.1);

  // Pedals: each change emits the whole state; repeats of a level emit nothing.
  const auto last_pedals = [&] {
    return rec.pedals.with([](auto& all) { return all.empty() ? std::optional<teleop::Pedals>{} : all.back(); });
  };
  auto press = FakeDvrk::joy({1});
  auto release = FakeDvrk::joy({0});
  ASSERT_TRUE(wait_until([&] {
    dvrk.clutch->write(&press);
    return last_pedals() && last_pedals()->clutch;
  }));
  ASSERT_TRUE(wait_until([&] {
    dvrk.operator_present->write(&press);
    return last_pedals()->operator_present;
  }));
  ASSERT_TRUE(wait_until([&] {
    dvrk.camera->write(&press);
    return last_pedals()->camera;
  }));
  ASSERT_TRUE(wait_until([&] {
    dvrk.clutch->write(&release);
    return !last_pedals()->clutch;
  }));
  const std::vector<teleop::Pedals> seen = rec.pedals.get();
  ASSERT_EQ(seen.size(), 4u);
  const auto is = [](const teleop::Pedals& p, bool clutch, bool present, bool camera) {
    return p.clutch == clutch && p.operator_present == present && p.camera == camera;
  };
  EXPECT_TRUE(is(seen[0], true, false, false));
  EXPECT_TRUE(is(seen[1], true, true, false));
  EXPECT_TRUE(is(seen[2], true, true, true));
  EXPECT_TRUE(is(seen[3], false, true, true));
  EXPECT_TRUE(rec.rejected.get().empty());
  (*master)->stop();
}

TEST(DvrkMaster, NonUnitQuaternionPassesThroughAsNonOrthonormalPose) {
  const DdsSettings settings = settings_for(11);
  Recorder rec;
  auto master = make_dvrk_master(settings);
  ASSERT_TRUE(master) << master.error().message;
  ASSERT_TRUE((*master)->start(rec.sink()));
  FakeDvrk dvrk(settings);
  auto pose = FakeDvrk::pose_msg(0.1, Eigen::Vector4d(0.5, 0.0, 0.0, 1.0), 7, 0);  // |q| = 1.118
  ASSERT_TRUE(wait_until([&] {
    dvrk.pose[0]->write(&pose);
    return rec.last_of(Arm::left).has_value();
  }));
  const teleop::MasterSample sample = rec.last_of(Arm::left)->sample;
  // Not validated here: the supervisor refuses it (and faults).
  EXPECT_FALSE(math::is_valid_transform(sample.master_T_m));
  EXPECT_TRUE(sample.master_T_m.matrix().allFinite());
  EXPECT_EQ(sample.stamp_ns, 7'000'000'000);

  // (0, 0, 0, 2) is no rotation at all, though Eigen's toRotationMatrix()
  // would make it the identity: the supervisor must see it as invalid.
  auto doubled = FakeDvrk::pose_msg(0.1, Eigen::Vector4d(0.0, 0.0, 0.0, 2.0), 8, 0);
  ASSERT_TRUE(wait_until([&] {
    dvrk.pose[0]->write(&doubled);
    return rec.last_of(Arm::left) && rec.last_of(Arm::left)->sample.stamp_ns == 8'000'000'000;
  }));
  EXPECT_FALSE(math::is_valid_transform(rec.last_of(Arm::left)->sample.master_T_m, 1e-6));
  // Unit within the project's 1e-6 rule: an exact rotation.
  auto nearly = FakeDvrk::pose_msg(0.1, Eigen::Vector4d(0.0, 0.0, 0.0, 1.0 + 5e-7), 9, 0);
  ASSERT_TRUE(wait_until([&] {
    dvrk.pose[0]->write(&nearly);
    return rec.last_of(Arm::left) && rec.last_of(Arm::left)->sample.stamp_ns == 9'000'000'000;
  }));
  EXPECT_TRUE(math::is_valid_transform(rec.last_of(Arm::left)->sample.master_T_m, 1e-12));
}

TEST(DvrkMaster, EmptyGripperAndButtonsAreRejected) {
  const DdsSettings settings = settings_for(12);
  Recorder rec;
  auto master = make_dvrk_master(settings, rec.on_rejected());
  ASSERT_TRUE(master) << master.error().message;
  ASSERT_TRUE((*master)->start(rec.sink()));
  FakeDvrk dvrk(settings);
  const auto rejected_on = [&](const std::string& topic) {
    for (const auto& [t, problem] : rec.rejected.get()) {
      if (t == topic) return true;
    }
    return false;
  };
  sensor_msgs::msg::JointState empty_gripper;
  ASSERT_TRUE(wait_until([&] {
    dvrk.gripper[0]->write(&empty_gripper);
    return rejected_on("/MTML/gripper/measured_js");
  }));
  auto no_buttons = FakeDvrk::joy({});
  ASSERT_TRUE(wait_until([&] {
    dvrk.clutch->write(&no_buttons);
    return rejected_on("/console/clutch");
  }));
  EXPECT_TRUE(rec.pedals.get().empty());
  // The gripper keeps its last good value (none yet: 0).
  auto pose = FakeDvrk::pose_msg(0.1, Eigen::Vector4d(0.0, 0.0, 0.0, 1.0), 1, 0);
  ASSERT_TRUE(wait_until([&] {
    dvrk.pose[0]->write(&pose);
    return rec.last_of(Arm::left).has_value();
  }));
  EXPECT_EQ(rec.last_of(Arm::left)->sample.gripper, 0.0);
}

TEST(DvrkMaster, StopEndsDeliveryAndStartAgainResumes) {
  const DdsSettings settings = settings_for(13);
  Recorder rec;
  Recorder again;  // both outlive the master, which may call them until stop()
  auto master = make_dvrk_master(settings);
  ASSERT_TRUE(master) << master.error().message;
  ASSERT_TRUE((*master)->start(rec.sink()));
  EXPECT_FALSE((*master)->start(rec.sink()));  // already started
  FakeDvrk dvrk(settings);
  auto pose = FakeDvrk::pose_msg(0.1, Eigen::Vector4d(0.0, 0.0, 0.0, 1.0), 1, 0);
  ASSERT_TRUE(wait_until([&] {
    dvrk.pose[0]->write(&pose);
    return rec.last_of(Arm::left).has_value();
  }));
  (*master)->stop();
  const std::size_t before = rec.samples.get().size();
  for (int i = 0; i < 100; ++i) dvrk.pose[0]->write(&pose);
  EXPECT_EQ(rec.samples.get().size(), before);  // no sink call after stop() returned

  ASSERT_TRUE((*master)->start(again.sink()));
  ASSERT_TRUE(wait_until([&] {
    dvrk.pose[0]->write(&pose);
    return again.last_of(Arm::left).has_value();
  }));
  EXPECT_FALSE((*master)->finished());
}

}  // namespace
}  // namespace lapsurgie::devices::dds
