#pragma once
// Helpers of the DDS tests: settings on a private loopback domain, a polling
// wait (never a fixed sleep), a mutex-guarded recorder for callbacks on DDS
// threads, and RawPeer, an independent plain Fast DDS participant that
// plays dVRK's ROS 2 nodes or `ros2 topic echo`.

#include <gtest/gtest.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "lapsurgie/devices/dds/dds_settings.hpp"

namespace lapsurgie::devices::dds::testing {

namespace fdds = eprosima::fastdds::dds;

/// Each test its own domain (150 + n), so CTest may run them in parallel.
inline DdsSettings settings_for(int n) {
  DdsSettings settings;
  settings.domain_id = 150 + n;
  settings.loopback_only = true;
  return settings;
}

/// Polls `condition` every 2 ms until it holds or `timeout` passes
/// (generous: discovery on a loaded machine). Returns whether it held.
inline bool wait_until(const std::function<bool()>& condition,
                       std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return condition();
}

/// A value written by DDS threads and read by the test thread.
template <typename T>
class Locked {
 public:
  template <typename F>
  auto with(F&& f) {
    std::lock_guard lock(mutex_);
    return f(value_);
  }
  T get() {
    std::lock_guard lock(mutex_);
    return value_;
  }

 private:
  std::mutex mutex_;
  T value_{};
};

/// What an independent participant saw of the others (remote endpoints).
struct SeenEndpoint {
  std::string topic;
  std::string type;
  std::string participant;  ///< GUID prefix
};

/// A second, plain participant on the domain with the transports of the
/// links' loopback mode (UDP on 127.0.0.1 and shared memory, which carries
/// discovery: see devices/src/dds/qos.cpp); writers and readers with ROS 2's default QoS (reliable,
/// volatile, keep last 10).
class RawPeer final : public fdds::DomainParticipantListener {
 public:
  explicit RawPeer(int domain_id, const eprosima::fastrtps::rtps::PropertyPolicy& security = {}) {
    fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
    qos.properties() = security;  // empty: plain DDS
    qos.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    qos.transport().user_transports.push_back(udp);
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(domain_id), qos, this, fdds::StatusMask::none());
    if (participant_ == nullptr) throw std::runtime_error("cannot create the raw participant");
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~RawPeer() override {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  RawPeer(const RawPeer&) = delete;
  RawPeer& operator=(const RawPeer&) = delete;

  /// ROS 2's default writer QoS: reliable, volatile, keep last 10.
  static fdds::DataWriterQos ros_default_writer_qos() {
    fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 10;
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    return qos;
  }
  /// `deadline` > 0 offers a Deadline (s): needed to match a reader that requests one.
  template <typename PubSubType>
  fdds::DataWriter* writer(const std::string& ros_name, double deadline = 0.0) {
    fdds::DataWriterQos qos = ros_default_writer_qos();
    if (deadline > 0.0) qos.deadline().period = eprosima::fastrtps::Duration_t(deadline);
    return publisher_->create_datawriter(topic<PubSubType>(ros_name), qos);
  }
  template <typename PubSubType>
  fdds::DataWriter* writer_with(const std::string& ros_name, const fdds::DataWriterQos& qos) {
    return publisher_->create_datawriter(topic<PubSubType>(ros_name), qos);
  }
  /// Deletes one writer of this peer (its readers see it unmatched).
  bool delete_writer(fdds::DataWriter* writer) {
    return publisher_->delete_datawriter(writer) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  template <typename PubSubType>
  fdds::DataReader* reader(const std::string& ros_name) {
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 10;
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    return subscriber_->create_datareader(topic<PubSubType>(ros_name), qos);
  }

  /// This participant's own GUID prefix (its own endpoints are "seen" too).
  std::string own_prefix() const { return prefix_of(participant_->guid()); }
  std::vector<SeenEndpoint> writers_seen() { return writers_.get(); }
  std::vector<SeenEndpoint> readers_seen() { return readers_.get(); }
  /// GUID prefixes of the remote participants alive now.
  std::vector<std::string> participants_alive() {
    return participants_.with([](std::map<std::string, bool>& all) {
      std::vector<std::string> alive;
      for (const auto& [guid, up] : all) {
        if (up) alive.push_back(guid);
      }
      return alive;
    });
  }
  /// Whether a remote writer on `dds_topic` of `type` was seen.
  bool saw_writer(const std::string& dds_topic, const std::string& type) {
    return contains(writers_seen(), dds_topic, type);
  }
  bool saw_reader(const std::string& dds_topic, const std::string& type) {
    return contains(readers_seen(), dds_topic, type);
  }

  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const bool up = info.status == Status::DISCOVERED_PARTICIPANT;
    const std::string guid = prefix_of(info.info.m_guid);
    participants_.with([&](std::map<std::string, bool>& all) {
      if (up || all.count(guid) != 0) all[guid] = up;
    });
  }
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    SeenEndpoint seen{info.info.topicName().to_string(), info.info.typeName().to_string(),
                      prefix_of(info.info.guid())};
    writers_.with([&](std::vector<SeenEndpoint>& all) { all.push_back(seen); });
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    SeenEndpoint seen{info.info.topicName().to_string(), info.info.typeName().to_string(),
                      prefix_of(info.info.guid())};
    readers_.with([&](std::vector<SeenEndpoint>& all) { all.push_back(seen); });
  }

 private:
  static std::string prefix_of(const eprosima::fastrtps::rtps::GUID_t& guid) {
    std::ostringstream out;
    out << guid.guidPrefix;
    return out.str();
  }
  static bool contains(const std::vector<SeenEndpoint>& all, const std::string& topic,
                       const std::string& type) {
    for (const SeenEndpoint& e : all) {
      if (e.topic == topic && e.type == type) return true;
    }
    return false;
  }
  template <typename PubSubType>
  fdds::Topic* topic(const std::string& ros_name) {
    const std::string name = dds_topic_name(ros_name);
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    fdds::TypeSupport type(new PubSubType());
    if (participant_->find_type(type.get_type_name()).empty()) participant_->register_type(type);
    fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    topics_[name] = t;
    return t;
  }

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  Locked<std::vector<SeenEndpoint>> writers_;
  Locked<std::vector<SeenEndpoint>> readers_;
  Locked<std::map<std::string, bool>> participants_;
};

/// Takes the newest sample of a raw reader, if any.
template <typename Msg>
bool take_latest(fdds::DataReader* reader, Msg& out) {
  Msg msg;
  fdds::SampleInfo info;
  bool any = false;
  while (reader->take_next_sample(&msg, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) {
      out = msg;
      any = true;
    }
  }
  return any;
}

}  // namespace lapsurgie::devices::dds::testing
