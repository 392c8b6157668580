// DvrkMaster's safety edge over real Fast DDS on loopback: a
// pedal whose writer goes (destroyed with its console) reads released; dVRK's quick tap (buttons[0] = 2) changes no level and of the released clutch is counted as a momentary press; the gripper
// is invalid until its first reading and carries its own receive time; every
// pose carries its wall-clock receive time; /console/teleop/enable requests
// reach the sink and a byte that is not a boolean is refused; an exception
// from the sink is caught at the listener and reported, and delivery goes on.
#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <memory>
#include <stdexcept>

#include "dds/raw_bool_type.hpp"
#include "fake_dvrk.hpp"
#include "lapsurgie/devices/dds/dvrk_master.hpp"
#include "lapsurgie/devices/dds/messages.hpp"
#include "lapsurgie/devices/internal_error.hpp"
#include "std_msgs/msg/BoolPubSubTypes.h"

namespace lapsurgie::devices::dds {
namespace {

using testing::FakeDvrk;
using testing::RawPeer;
using testing::Recorder;
using testing::settings_for;
using testing::wait_until;
using teleop::Arm;

std::optional<teleop::Pedals> last_pedals(Recorder& rec) {
  return rec.pedals.with([](auto& all) { return all.empty() ? std::optional<teleop::Pedals>{} : all.back(); });
}

bool rejected_on(Recorder& rec, const std::string& topic) {
  for (const auto& [t, problem] : rec.rejected.get()) {
    if (t == topic) return true;
  }
  return false;
}

std::unique_ptr<MasterInput> started_master(const DdsSettings& settings, Recorder& rec) {
  auto master = make_dvrk_master(settings, rec.on_rejected());
  EXPECT_TRUE(master) << master.error().message;
  if (!master) return nullptr;
  EXPECT_TRUE((*master)->start(rec.sink()));
  return std::move(master).value();
}

TEST(DvrkMasterSafety, PedalsReadReleasedWhenTheConsoleThatPressedThemGoes) {
  const DdsSettings settings = settings_for(14);
  Recorder rec;
  auto master = started_master(settings, rec);
  ASSERT_TRUE(master);
  auto dvrk = std::make_unique<FakeDvrk>(settings);
  auto press = FakeDvrk::joy({1});
  ASSERT_TRUE(wait_until([&] {
    dvrk->operator_present->write(&press);
    dvrk->clutch->write(&press);
    const auto p = last_pedals(rec);
    return p && p->operator_present && p->clutch;
  }));
  // The dVRK console dies with both pedals pressed: it never sends a release.
  dvrk.reset();
  ASSERT_TRUE(wait_until([&] {
    const auto p = last_pedals(rec);
    return p && !p->operator_present && !p->clutch && !p->camera;
  })) << "a pedal stayed pressed after its writer was gone";
  EXPECT_TRUE(rec.rejected.get().empty());

  // A console that comes back must say so again: a new press counts.
  FakeDvrk again(settings);
  ASSERT_TRUE(wait_until([&] {
    again.operator_present->write(&press);
    const auto p = last_pedals(rec);
    return p && p->operator_present;
  }));
  master->stop();
}

// cisst-ros publishes the console's events "latched" (RELIABLE,
// TRANSIENT_LOCAL, KEEP_LAST 100): a console that starts after the surgeon
// sat down learns the pedal levels from the events dVRK kept.
TEST(DvrkMasterSafety, PedalLevelsFromBeforeTheStartAreKnown) {
  const DdsSettings settings = settings_for(16);
  FakeDvrk dvrk(settings);
  auto press = FakeDvrk::joy({1});
  auto release = FakeDvrk::joy({0});
  dvrk.operator_present->write(&press);
  dvrk.clutch->write(&press);
  dvrk.clutch->write(&release);  // the newest clutch event: released
  dvrk.camera->write(&press);
  Recorder rec;
  auto master = started_master(settings, rec);
  ASSERT_TRUE(master);
  ASSERT_TRUE(wait_until([&] {
    const auto p = last_pedals(rec);
    return p && p->operator_present && p->camera && !p->clutch;
  })) << "the pedal states dVRK kept from before the start never arrived";
  // In the order dVRK sent them: the clutch was pressed, then released.
  bool clutch_seen_pressed = false;
  for (const teleop::Pedals& p : rec.pedals.get()) clutch_seen_pressed = clutch_seen_pressed || p.clutch;
  EXPECT_TRUE(clutch_seen_pressed);
  master->stop();
}

TEST(DvrkMasterSafety, LosingTheClutchWriterAlsoDropsOperatorPresent) {
  const DdsSettings settings = settings_for(15);
  Recorder rec;
  auto master = started_master(settings, rec);
  ASSERT_TRUE(master);
  FakeDvrk dvrk(settings);
  auto press = FakeDvrk::joy({1});
  // Written once, as dVRK does (on change): the pedal readers are RELIABLE +
  // TRANSIENT_LOCAL, so a press written before the match still arrives.
  // Writing in a loop would leave presses in flight that may legitimately
  // arrive after the clutch's loss and raise operator_present again.
  dvrk.operator_present->write(&press);
  dvrk.clutch->write(&press);
  ASSERT_TRUE(wait_until([&] {
    const auto p = last_pedals(rec);
    return p && p->operator_present && p->clutch;
  }));
  // Only the clutch's writer goes: a clutch nobody can release is unknown,
  // and with it whether the operator is still in control.
  ASSERT_TRUE(dvrk.peer.delete_writer(dvrk.clutch));
  dvrk.clutch = nullptr;
  ASSERT_TRUE(wait_until([&] {
    const auto p = last_pedals(rec);
    return p && !p->clutch && !p->operator_present;
  }));
  master->stop();
}

TEST(DvrkMasterSafety, QuickTapIsAMomentaryClutchPressAndUnknownValuesAreRefused) {
  const DdsSettings settings = settings_for(17);
  Recorder rec;
  auto master = started_master(settings, rec);
  ASSERT_TRUE(master);
  FakeDvrk dvrk(settings);
  auto press = FakeDvrk::joy({1});
  auto release = FakeDvrk::joy({0});
  auto tap = FakeDvrk::joy({2});
  auto bogus = FakeDvrk::joy({7});
  // A quick tap while released: dVRK sends it instead of a press and a
  // release, so the clutch stays released and the tap is counted (each new
  // one re-anchors the engaged arms). One writer's samples arrive in order:
  // once the unknown value written after it is refused, the taps before it
  // have been handled.
  std::uint32_t taps_written = 0;
  ASSERT_TRUE(wait_until([&] {
    dvrk.clutch->write(&tap);
    ++taps_written;
    dvrk.clutch->write(&bogus);
    return rejected_on(rec, "/console/clutch");
  }));
  const std::vector<teleop::Pedals> after_taps = rec.pedals.get();
  ASSERT_FALSE(after_taps.empty()) << "a quick tap of the released clutch must reach the loop";
  for (const teleop::Pedals& p : after_taps) {
    EXPECT_FALSE(p.clutch) << "a tap never latches the clutch";
    EXPECT_FALSE(p.operator_present);
    EXPECT_FALSE(p.camera);
  }
  EXPECT_GE(after_taps.back().clutch_taps, 1u);
  EXPECT_LE(after_taps.back().clutch_taps, taps_written);
  // Taps of the other pedals change nothing.
  auto tap_again = FakeDvrk::joy({2});
  for (int i = 0; i < 5; ++i) {
    dvrk.operator_present->write(&tap_again);
    dvrk.camera->write(&tap_again);
  }
  ASSERT_TRUE(wait_until([&] {
    dvrk.clutch->write(&press);
    const auto p = last_pedals(rec);
    return p && p->clutch;
  }));
  // While pressed, a tap leaves it pressed and is not counted; a release releases.
  const std::size_t seen = rec.pedals.get().size();
  const std::uint32_t taps_before = last_pedals(rec)->clutch_taps;
  for (int i = 0; i < 20; ++i) dvrk.clutch->write(&tap);
  ASSERT_TRUE(wait_until([&] {
    dvrk.clutch->write(&release);
    const auto p = last_pedals(rec);
    return p && !p->clutch;
  }));
  const auto all = rec.pedals.get();
  ASSERT_EQ(all.size(), seen + 1) << "taps must not toggle the pedal";
  EXPECT_EQ(all.back().clutch_taps, taps_before);
  for (const teleop::Pedals& p : all) {
    EXPECT_FALSE(p.operator_present) << "an operator-presence tap changed its level";
    EXPECT_FALSE(p.camera) << "a camera tap changed its level";
  }
  EXPECT_GE(master->rejected(), 1u);
  master->stop();
}

TEST(DvrkMasterSafety, GripperIsInvalidUntilReadAndCarriesItsOwnReceiveTime) {
  const DdsSettings settings = settings_for(18);
  Recorder rec;
  auto master = started_master(settings, rec);
  ASSERT_TRUE(master);
  FakeDvrk dvrk(settings);
  auto pose = FakeDvrk::pose_msg(0.1, Eigen::Vector4d(0.0, 0.0, 0.0, 1.0), 3, 0);
  const std::int64_t before_ns = wall_clock_now_ns();
  ASSERT_TRUE(wait_until([&] {
    dvrk.pose[0]->write(&pose);
    return rec.last_of(Arm::left).has_value();
  }));
  const std::int64_t after_ns = wall_clock_now_ns();
  const teleop::MasterSample first = rec.last_of(Arm::left)->sample;
  EXPECT_FALSE(first.gripper_valid) << "no gripper reading yet: not a made-up closed gripper";
  EXPECT_FALSE(first.gripper_t.has_value());
  EXPECT_GE(first.receive_wall_ns, before_ns);
  EXPECT_LE(first.receive_wall_ns, after_ns);
  EXPECT_EQ(first.t, 0.0);  // the sink's to set

  // The gripper is stamped with the sink's clock when it arrives, and keeps
  // that time while poses go on.
  rec.loop_now = 42.0;
  sensor_msgs::msg::JointState gripper;
  gripper.position({0.4});
  ASSERT_TRUE(wait_until([&] {
    dvrk.gripper[0]->write(&gripper);
    dvrk.pose[0]->write(&pose);
    const auto last = rec.last_of(Arm::left);
    return last && last->sample.gripper_valid;
  }));
  // No more gripper readings; the clock ticks with every pose. Grippers
  // still in flight may take a later tick, but soon the samples' gripper_t
  // falls behind their own time: it is the gripper's receipt, not the pose's.
  double clock = 100.0;
  ASSERT_TRUE(wait_until([&] {
    rec.loop_now = clock;
    clock += 1.0;
    dvrk.pose[0]->write(&pose);
    const auto last = rec.last_of(Arm::left);
    return last && last->sample.gripper_t && *last->sample.gripper_t < clock - 3.0;
  }));
  const teleop::MasterSample later = rec.last_of(Arm::left)->sample;
  EXPECT_TRUE(later.gripper_valid);
  EXPECT_DOUBLE_EQ(later.gripper, 0.4);
  ASSERT_TRUE(later.gripper_t.has_value());
  EXPECT_GE(*later.gripper_t, 42.0);

  // A non-finite angle is refused and the last good reading stays.
  gripper.position({std::numeric_limits<double>::quiet_NaN()});
  ASSERT_TRUE(wait_until([&] {
    dvrk.gripper[0]->write(&gripper);
    return rejected_on(rec, "/MTML/gripper/measured_js");
  }));
  // Its writer goes: the reading is no longer backed by anyone.
  ASSERT_TRUE(dvrk.peer.delete_writer(dvrk.gripper[0]));
  dvrk.gripper[0] = nullptr;
  ASSERT_TRUE(wait_until([&] {
    dvrk.pose[0]->write(&pose);
    const auto last = rec.last_of(Arm::left);
    return last && !last->sample.gripper_valid;
  }));
  EXPECT_FALSE(rec.last_of(Arm::left)->sample.gripper_t.has_value());
  master->stop();
}

TEST(DvrkMasterSafety, TeleopEnableRequestsReachTheSinkAndNonBooleansAreRefused) {
  DdsSettings settings = settings_for(19);
  settings.console_namespace = "/console1";  // configurable, as dVRK's console name is
  Recorder rec;
  auto master = started_master(settings, rec);
  ASSERT_TRUE(master);
  const std::string topic = topic_names(settings).teleop_enable;
  EXPECT_EQ(topic, "/console1/teleop/enable");
  RawPeer ros(settings.domain_id);  // `ros2 topic pub /console1/teleop/enable std_msgs/msg/Bool`
  auto* writer = ros.writer<std_msgs::msg::BoolPubSubType>(topic);
  ASSERT_NE(writer, nullptr);
  std_msgs::msg::Bool on;
  on.data(true);
  std_msgs::msg::Bool off;
  off.data(false);
  ASSERT_TRUE(wait_until([&] {
    writer->write(&on);
    return !rec.teleop_enable.get().empty();
  }));
  ASSERT_TRUE(wait_until([&] {
    writer->write(&off);
    const auto all = rec.teleop_enable.get();
    return !all.empty() && !all.back();
  }));
  EXPECT_TRUE(rec.teleop_enable.get().front());

  // A peer that sends a byte that is no boolean (2): refused and counted,
  // never an engage request.
  RawPeer odd(settings.domain_id);
  auto* raw = odd.writer<RawBoolPubSubType>(topic);
  ASSERT_NE(raw, nullptr);
  RawBool two;
  two.data = 2;
  const std::size_t requests = rec.teleop_enable.get().size();
  ASSERT_TRUE(wait_until([&] {
    raw->write(&two);
    return rejected_on(rec, topic);
  }));
  const auto after = rec.teleop_enable.get();
  for (std::size_t i = requests; i < after.size(); ++i) EXPECT_FALSE(after[i]) << "only our own 'false' writes";
  EXPECT_GE(master->rejected(), 1u);
  master->stop();
}

TEST(DvrkMasterSafety, ExceptionInTheSinkIsReportedAndDeliveryGoesOn) {
  const DdsSettings settings = settings_for(30);
  testing::Locked<std::vector<std::string>> reported;
  set_internal_error_handler([&](const std::string& what) {
    reported.with([&](auto& all) { all.push_back(what); });
  });
  const std::uint64_t count_before = internal_error_count();
  Recorder rec;
  MasterSink sink = rec.sink();
  std::atomic<int> calls{0};
  auto record = sink.sample;
  sink.sample = [&, record](Arm arm, const teleop::MasterSample& m) {
    if (calls.fetch_add(1) == 0) throw std::runtime_error("sink exploded");
    record(arm, m);
  };
  auto master = make_dvrk_master(settings);
  ASSERT_TRUE(master) << master.error().message;
  ASSERT_TRUE((*master)->start(sink));
  FakeDvrk dvrk(settings);
  auto pose = FakeDvrk::pose_msg(0.1, Eigen::Vector4d(0.0, 0.0, 0.0, 1.0), 1, 0);
  // The process is still here, and the next samples are delivered.
  ASSERT_TRUE(wait_until([&] {
    dvrk.pose[0]->write(&pose);
    return rec.last_of(Arm::left).has_value();
  }));
  (*master)->stop();
  set_internal_error_handler({});
  const auto messages = reported.get();
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("sink exploded"), std::string::npos) << messages[0];
  EXPECT_NE(messages[0].find("rt/MTML/measured_cp"), std::string::npos) << messages[0];
  EXPECT_EQ(internal_error_count(), count_before + 1);
}

TEST(DvrkMasterSafety, ASecondDvrkIsRefusedReportedOnceAndItsSamplesDropped) {
  const DdsSettings settings = settings_for(44);
  Recorder rec;
  auto master = started_master(settings, rec);
  ASSERT_TRUE(master);
  FakeDvrk first(settings);
  auto pose = FakeDvrk::pose_msg(0.01, {0.0, 0.0, 0.0, 1.0}, 1'700'000'000, 0);
  ASSERT_TRUE(wait_until([&] {
    first.pose[0]->write(&pose);
    return rec.last_of(Arm::left).has_value();
  }));
  // Another "dVRK" on the network: every topic of it is refused.
  FakeDvrk second(settings);
  auto forged = FakeDvrk::pose_msg(0.09, {0.0, 0.0, 0.0, 1.0}, 1'700'000'000, 0);
  auto press = FakeDvrk::joy({1});
  second.clutch->write(&press);
  ASSERT_TRUE(wait_until([&] {
    first.pose[0]->write(&pose);
    second.pose[0]->write(&forged);
    const auto reports = rec.second_writers.get();
    bool left = false, pedal = false;
    for (const auto& [arm, what] : reports) {
      left = left || (arm == Arm::left && what.find("rt/MTML/measured_cp") != std::string::npos);
      pedal = pedal || (!arm && what.find("rt/console/clutch") != std::string::npos);
    }
    return left && pedal;
  }));
  // A few more of each: still only the first dVRK's pose is delivered, and
  // each refused writer was reported once.
  for (int i = 0; i < 20; ++i) {
    first.pose[0]->write(&pose);
    second.pose[0]->write(&forged);
  }
  ASSERT_TRUE(wait_until([&] { return rec.samples.with([](auto& all) { return all.size() > 20; }); }));
  rec.samples.with([](auto& all) {
    for (const auto& d : all) EXPECT_DOUBLE_EQ(d.sample.master_T_m.translation().x(), 0.01);
  });
  int left_reports = 0;
  for (const auto& [arm, what] : rec.second_writers.get()) left_reports += arm == Arm::left ? 1 : 0;
  EXPECT_EQ(left_reports, 1);
  const auto p = last_pedals(rec);
  EXPECT_FALSE(p && p->clutch) << "the second dVRK's clutch press was applied";
  master->stop();
}

}  // namespace
}  // namespace lapsurgie::devices::dds
