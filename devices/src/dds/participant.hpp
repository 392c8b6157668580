#pragma once
// One DomainParticipant per domain and security identity per process, shared by every RobotLink,
// PatientSideLink and DvrkMaster of that domain (refcounted: the last user
// deletes it). It also owns the topics, each created once and refcounted,
// and registers each type once: a participant refuses a second topic of the
// same name, and console and simulator may share one process.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/dds/dds_settings.hpp"

namespace lapsurgie::devices::dds {

class SharedParticipant {
 public:
  /// The participant of settings.domain_id (and of its security enclave:
  /// docs/security.md), created on first use. Refused if it exists already
  /// with another transport setting (loopback_only).
  static Expected<std::shared_ptr<SharedParticipant>> acquire(const DdsSettings& settings);
  ~SharedParticipant();
  SharedParticipant(const SharedParticipant&) = delete;
  SharedParticipant& operator=(const SharedParticipant&) = delete;

  [[nodiscard]] eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  [[nodiscard]] int domain_id() const { return domain_id_; }

  /// The topic `dds_name` of type `PubSubType` (e.g. geometry_msgs::msg::
  /// PoseStampedPubSubType); each call must be paired with release_topic.
  template <typename PubSubType>
  Expected<eprosima::fastdds::dds::Topic*> acquire_topic(const std::string& dds_name) {
    return acquire_topic(dds_name, [] { return eprosima::fastdds::dds::TypeSupport(new PubSubType()); });
  }
  void release_topic(eprosima::fastdds::dds::Topic* topic);

 private:
  SharedParticipant(eprosima::fastdds::dds::DomainParticipant* participant, int domain_id,
                    bool loopback_only, std::string registry_key);
  Expected<eprosima::fastdds::dds::Topic*> acquire_topic(
      const std::string& dds_name, const std::function<eprosima::fastdds::dds::TypeSupport()>& make_type);

  struct TopicUse {
    eprosima::fastdds::dds::Topic* topic = nullptr;
    int users = 0;
  };

  eprosima::fastdds::dds::DomainParticipant* participant_;
  int domain_id_;
  bool loopback_only_;
  std::string registry_key_;  ///< domain and security identity
  std::mutex mutex_;                        ///< guards topics_
  std::map<std::string, TopicUse> topics_;  ///< by DDS topic name
};

}  // namespace lapsurgie::devices::dds
