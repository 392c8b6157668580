#include "dds_taps.hpp"

#include <atomic>
#include <chrono>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "crtk_msgs/msg/OperatingStatePubSubTypes.h"
#include "dds/endpoints.hpp"
#include "dds/qos.hpp"
#include "dds/raw_bool_type.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/devices/dds/task_event_topic.hpp"
#include "lapsurgie_msgs/msg/BridgeRequestPubSubTypes.h"
#include "lapsurgie_msgs/msg/BridgeStatePubSubTypes.h"
#include "lapsurgie_msgs/msg/ConsoleStatePubSubTypes.h"
#include "lapsurgie_msgs/msg/TaskEventPubSubTypes.h"
#include "message_codec.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "sensor_msgs/msg/JoyPubSubTypes.h"

namespace lapsurgie::devices::recording {
namespace {

namespace fdds = eprosima::fastdds::dds;
using lapsurgie::recording::offered_qos_yaml;

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Fast DDS's reception time (system clock) when it is plausible, else now.
std::int64_t receive_ns(const fdds::SampleInfo& info) {
  const std::int64_t now = wall_now_ns();
  const std::int64_t received = info.reception_timestamp.to_ns();
  constexpr std::int64_t kPlausible = 10'000'000'000;  // 10 s
  return (received > 0 && received <= now && now - received < kPlausible) ? received : now;
}

/// Takes every sample typed and hands its CDR on (through the gate).
template <typename PubSubType>
class TapListener final : public fdds::DataReaderListener {
 public:
  TapListener(dds::CallbackGate& gate, std::size_t index, const TapSink& sink, std::atomic<std::uint64_t>& failed)
      : gate_(gate), index_(index), sink_(sink), failed_(failed) {}

  void on_data_available(fdds::DataReader* reader) override {
    const auto open = gate_.enter();
    if (!open.owns_lock()) return;
    try {
      typename PubSubType::type msg;
      fdds::SampleInfo info;
      while (reader->take_next_sample(&msg, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        Bytes cdr = to_cdr<PubSubType>(msg);
        if (cdr.empty()) {
          failed_.fetch_add(1);
          continue;
        }
        sink_(index_, receive_ns(info), std::move(cdr));
      }
    } catch (...) {
      // An undecodable sample (fastcdr throws inside take): counted; the
      // recording goes on and the console's own reader reports it.
      failed_.fetch_add(1);
    }
  }

 private:
  dds::CallbackGate& gate_;
  const std::size_t index_;
  const TapSink& sink_;
  std::atomic<std::uint64_t>& failed_;
};

/// Best effort (matches reliable and best-effort writers), volatile (any
/// durability), no deadline (matches writers offering none), and deep
/// enough that a burst between two notifications is not overwritten.
fdds::DataReaderQos tap_qos() {
  fdds::DataReaderQos qos = dds::qos::reader();
  qos.history().depth = 64;
  return qos;
}

}  // namespace

struct DdsTaps::Impl {
  TapSink sink;
  std::atomic<std::uint64_t> failed{0};
  std::vector<TappedTopic> topics;
  std::vector<std::string> not_recorded;
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners;  // outlive the endpoints
  std::unique_ptr<dds::Endpoints> endpoints;
  std::size_t next_index = 0;

  template <typename PubSubType>
  void add(const std::string& ros_name, const std::string& ros_type, bool reliable, int depth) {
    const std::string qos_yaml = offered_qos_yaml(reliable, depth);
    if (!endpoints) {
      not_recorded.push_back(ros_name + ": no DDS participant");
      return;
    }
    const std::size_t index = next_index;
    auto listener = std::make_unique<TapListener<PubSubType>>(endpoints->gate(), index, sink, failed);
    auto reader = endpoints->add_reader<PubSubType>(ros_name, tap_qos(), listener.get());
    listeners.push_back(std::move(listener));
    if (!reader) {
      not_recorded.push_back(ros_name + ": " + reader.error().message);
      return;
    }
    ++next_index;
    topics.push_back(TappedTopic{{ros_name, ros_type, "cdr", qos_yaml}, index});
  }
};

DdsTaps::DdsTaps(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsTaps::~DdsTaps() { close(); }

std::unique_ptr<DdsTaps> DdsTaps::open(const dds::DdsSettings& settings, bool master_on_dds,
                                       std::size_t first_index, TapSink sink) {
  auto impl = std::make_unique<Impl>();
  impl->sink = std::move(sink);
  impl->next_index = first_index;
  std::string participant_problem;
  auto valid = dds::validate(settings);
  if (valid) {
    auto participant = dds::SharedParticipant::acquire(*valid);
    if (participant) {
      impl->endpoints = std::make_unique<dds::Endpoints>(*participant);
    } else {
      participant_problem = participant.error().message;
    }
  } else {
    participant_problem = valid.error().message;
  }
  using geometry_msgs::msg::PoseStampedPubSubType;
  using sensor_msgs::msg::JointStatePubSubType;
  const std::string pose = "geometry_msgs/msg/PoseStamped";
  const std::string joints = "sensor_msgs/msg/JointState";
  const dds::TopicNames names = dds::topic_names(settings);
  Impl& t = *impl;
  if (master_on_dds) {
    for (std::size_t i = 0; i < 2; ++i) {
      t.add<PoseStampedPubSubType>(names.master_measured_cp[i], pose, true, 1);
      t.add<JointStatePubSubType>(names.master_gripper[i], joints, true, 1);
    }
    for (const std::string* joy : {&names.clutch, &names.operator_present, &names.camera}) {
      t.add<sensor_msgs::msg::JoyPubSubType>(*joy, "sensor_msgs/msg/Joy", true, dds::qos::kDvrkEventDepth);
    }
    t.add<dds::RawBoolPubSubType>(names.teleop_enable, "std_msgs/msg/Bool", true, 1);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    t.add<PoseStampedPubSubType>(names.servo_cp[i], pose, true, 1);
    t.add<JointStatePubSubType>(names.jaw_servo_jp[i], joints, true, 1);
    t.add<PoseStampedPubSubType>(names.tool_setpoint_cp[i], pose, true, 1);
    t.add<PoseStampedPubSubType>(names.measured_cp[i], pose, true, 1);
    t.add<JointStatePubSubType>(names.measured_js[i], joints, true, 1);
    t.add<JointStatePubSubType>(names.jaw_measured_js[i], joints, true, 1);
    t.add<PoseStampedPubSubType>(names.tool_measured_cp[i], pose, true, 1);
  }
  t.add<lapsurgie_msgs::msg::ConsoleStatePubSubType>(names.console_state, "lapsurgie_msgs/msg/ConsoleState", true,
                                                     dds::qos::kStateDepth);
  t.add<crtk_msgs::msg::OperatingStatePubSubType>(names.operating_state, "crtk_msgs/msg/OperatingState", true,
                                                  dds::qos::kStateDepth);
  t.add<lapsurgie_msgs::msg::BridgeStatePubSubType>(names.bridge_state, "lapsurgie_msgs/msg/BridgeState", true,
                                                    dds::qos::kStateDepth);
  t.add<lapsurgie_msgs::msg::BridgeRequestPubSubType>(names.bridge_request, "lapsurgie_msgs/msg/BridgeRequest",
                                                      true, dds::qos::kStateDepth);
  t.add<lapsurgie_msgs::msg::TaskEventPubSubType>(dds::task_event_topic(settings), "lapsurgie_msgs/msg/TaskEvent",
                                                  true, dds::kTaskEventDepth);
  if (!participant_problem.empty()) {
    for (std::string& why : t.not_recorded) why += " (" + participant_problem + ")";
  }
  return std::unique_ptr<DdsTaps>(new DdsTaps(std::move(impl)));
}

const std::vector<TappedTopic>& DdsTaps::topics() const { return impl_->topics; }
const std::vector<std::string>& DdsTaps::not_recorded() const { return impl_->not_recorded; }
std::uint64_t DdsTaps::failed() const { return impl_->failed.load(); }

void DdsTaps::close() {
  if (impl_ && impl_->endpoints) impl_->endpoints->close();
}

}  // namespace lapsurgie::devices::recording
