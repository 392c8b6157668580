#pragma once
// dVRK's side for the DvrkMaster tests: a stand-in for dVRK's ROS 2
// dvrk_system (a plain Fast DDS participant, ROS 2 default QoS, no deadline
// offered) with the topics of docs/dvrk.md, and a recorder of what the
// master delivers to its sink (DDS threads).

#include <array>
#include <atomic>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dds_test_support.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/devices/master_input.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "sensor_msgs/msg/JoyPubSubTypes.h"

namespace lapsurgie::devices::dds::testing {

struct Delivered {
  teleop::Arm arm;
  teleop::MasterSample sample;
};

/// Records what the master delivers (DDS threads).
struct Recorder {
  Locked<std::vector<bool>> teleop_enable;
  std::atomic<double> loop_now{0.0};  ///< what the sink's clock reads (sink.now)
  Locked<std::vector<Delivered>> samples;
  Locked<std::vector<teleop::Pedals>> pedals;
  Locked<std::vector<std::pair<std::string, std::string>>> rejected;
  /// second_writer reports: arm (nullopt: both) and text.
  Locked<std::vector<std::pair<std::optional<teleop::Arm>, std::string>>> second_writers;
  MasterSink sink() {
    MasterSink s;
    s.sample = [this](teleop::Arm arm, const teleop::MasterSample& m) {
      samples.with([&](auto& all) { all.push_back({arm, m}); });
    };
    s.pedals = [this](const teleop::Pedals& p) { pedals.with([&](auto& all) { all.push_back(p); }); };
    s.teleop_enable = [this](bool on) { teleop_enable.with([&](auto& all) { all.push_back(on); }); };
    s.now = [this] { return loop_now.load(); };
    s.second_writer = [this](std::optional<teleop::Arm> arm, const std::string& what) {
      second_writers.with([&](auto& all) { all.emplace_back(arm, what); });
    };
    return s;
  }
  auto on_rejected() {
    return [this](const std::string& topic, const std::string& problem) {
      rejected.with([&](auto& all) { all.emplace_back(topic, problem); });
    };
  }
  std::optional<Delivered> last_of(teleop::Arm arm) {
    return samples.with([&](auto& all) -> std::optional<Delivered> {
      for (auto it = all.rbegin(); it != all.rend(); ++it) {
        if (it->arm == arm) return *it;
      }
      return std::nullopt;
    });
  }
};

/// The QoS of dVRK's console events (docs/dvrk.md): cisst-ros publishes
/// them latched, i.e. reliable, transient local, keep last 100.
inline fdds::DataWriterQos dvrk_event_qos() {
  fdds::DataWriterQos qos = RawPeer::ros_default_writer_qos();
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().depth = 100;
  return qos;
}

/// dVRK's side: the master topics and the console's pedals (docs/dvrk.md).
struct FakeDvrk {
  explicit FakeDvrk(const DdsSettings& settings)
      : peer(settings.domain_id), names(topic_names(settings)) {
    for (std::size_t i = 0; i < 2; ++i) {
      pose[i] = peer.writer<geometry_msgs::msg::PoseStampedPubSubType>(names.master_measured_cp[i]);
      gripper[i] = peer.writer<sensor_msgs::msg::JointStatePubSubType>(names.master_gripper[i]);
    }
    clutch = peer.writer_with<sensor_msgs::msg::JoyPubSubType>(names.clutch, dvrk_event_qos());
    operator_present = peer.writer_with<sensor_msgs::msg::JoyPubSubType>(names.operator_present, dvrk_event_qos());
    camera = peer.writer_with<sensor_msgs::msg::JoyPubSubType>(names.camera, dvrk_event_qos());
  }
  static geometry_msgs::msg::PoseStamped pose_msg(double x, const Eigen::Vector4d& q_xyzw, int sec,
                                                  unsigned nanosec) {
    geometry_msgs::msg::PoseStamped msg;
    msg.header().stamp().sec(sec);
    msg.header().stamp().nanosec(nanosec);
    msg.header().frame_id("MTML_base");
    msg.pose().position().x(x);
    msg.pose().position().y(-0.02);
    msg.pose().position().z(0.05);
    msg.pose().orientation().x(q_xyzw[0]);
    msg.pose().orientation().y(q_xyzw[1]);
    msg.pose().orientation().z(q_xyzw[2]);
    msg.pose().orientation().w(q_xyzw[3]);
    return msg;
  }
  static sensor_msgs::msg::Joy joy(std::vector<int32_t> buttons) {
    sensor_msgs::msg::Joy msg;
    msg.buttons(std::move(buttons));
    return msg;
  }
  RawPeer peer;
  TopicNames names;
  std::array<eprosima::fastdds::dds::DataWriter*, 2> pose{};
  std::array<eprosima::fastdds::dds::DataWriter*, 2> gripper{};
  eprosima::fastdds::dds::DataWriter* clutch = nullptr;
  eprosima::fastdds::dds::DataWriter* operator_present = nullptr;
  eprosima::fastdds::dds::DataWriter* camera = nullptr;
};

}  // namespace lapsurgie::devices::dds::testing
