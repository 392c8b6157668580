#include "participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "qos.hpp"
#include "security_qos.hpp"

namespace lapsurgie::devices::dds {
namespace fdds = eprosima::fastdds::dds;

namespace {

struct Registry {
  std::mutex mutex;
  /// By domain and identity: a plain participant and one per enclave (the
  /// console and the simulator share a process in tests, each with its own).
  std::map<std::string, std::weak_ptr<SharedParticipant>> by_key;
};

std::string registry_key(const DdsSettings& settings) {
  return std::to_string(settings.domain_id) + "|" + settings.security_keystore + "|" +
         (settings.secured() ? settings.security_enclave : std::string());
}

Registry& registry() {
  // Never destroyed: a link destroyed during static destruction still finds it.
  static auto* instance = new Registry;
  return *instance;
}

void configure_library_once() {
  // Intraprocess delivery off (process-wide, before the first participant):
  // with it on, Fast DDS runs a local reader's listener inside the local
  // writer's write() call, so the console loop's publish_commands would run
  // the in-process simulator's callbacks (and they ours, re-entrantly).
  // Off, every callback runs on Fast DDS's receive and event threads, as
  // with a remote peer. Costs one loopback/SHM hop in a shared process.
  static std::once_flag once;
  std::call_once(once, [] {
    // Load the XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE) first so that
    // their lazy loading at the first create_participant cannot undo this.
    fdds::DomainParticipantFactory::get_instance()->load_profiles();
    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  });
}

}  // namespace

Expected<std::shared_ptr<SharedParticipant>> SharedParticipant::acquire(const DdsSettings& settings) {
  Registry& reg = registry();
  std::lock_guard lock(reg.mutex);
  const std::string key = registry_key(settings);
  auto& slot = reg.by_key[key];
  if (auto existing = slot.lock()) {
    if (existing->loopback_only_ != settings.loopback_only) {
      return Error{"DDS domain " + std::to_string(settings.domain_id) +
                   " is already open in this process with loopback_only = " +
                   (existing->loopback_only_ ? "true" : "false")};
    }
    return existing;
  }
  configure_library_once();
  fdds::DomainParticipantQos participant_qos = qos::participant(settings);
  if (settings.secured()) {
    auto properties = security_properties(settings.security_keystore, settings.security_enclave);
    if (!properties) return properties.error();
    participant_qos.properties() = std::move(properties).value();
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(
      static_cast<fdds::DomainId_t>(settings.domain_id), participant_qos, nullptr, fdds::StatusMask::none());
  if (participant == nullptr) {
    return Error{"cannot create a DDS participant on domain " + std::to_string(settings.domain_id) +
                 (settings.secured() ? " with DDS-Security enclave '" + settings.security_enclave + "' of " +
                                           settings.security_keystore +
                                           " (Fast DDS refused its certificate, key, governance or permissions; "
                                           "check them with lapsurgie-pki list)"
                                     : std::string())};
  }
  std::shared_ptr<SharedParticipant> shared(
      new SharedParticipant(participant, settings.domain_id, settings.loopback_only, key));
  slot = shared;
  return shared;
}

SharedParticipant::SharedParticipant(fdds::DomainParticipant* participant, int domain_id,
                                     bool loopback_only, std::string registry_key)
    : participant_(participant),
      domain_id_(domain_id),
      loopback_only_(loopback_only),
      registry_key_(std::move(registry_key)) {}

SharedParticipant::~SharedParticipant() {
  // Under the registry lock so that no second participant of the domain is
  // created while this one is still being torn down.
  Registry& reg = registry();
  std::lock_guard lock(reg.mutex);
  // Users release their topics first; anything left is a bug, but still freed.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  if (auto it = reg.by_key.find(registry_key_); it != reg.by_key.end() && it->second.expired()) {
    reg.by_key.erase(it);
  }
}

Expected<fdds::Topic*> SharedParticipant::acquire_topic(
    const std::string& dds_name, const std::function<fdds::TypeSupport()>& make_type) {
  std::lock_guard lock(mutex_);
  fdds::TypeSupport type = make_type();
  const std::string type_name = type.get_type_name();
  if (auto it = topics_.find(dds_name); it != topics_.end()) {
    if (it->second.topic->get_type_name() != type_name) {
      return Error{"DDS topic " + dds_name + " already exists with type " +
                   it->second.topic->get_type_name() + ", not " + type_name};
    }
    ++it->second.users;
    return it->second.topic;
  }
  // Register each type once per participant.
  if (participant_->find_type(type_name).empty() &&
      participant_->register_type(type) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    return Error{"cannot register DDS type " + type_name};
  }
  fdds::Topic* topic = participant_->create_topic(dds_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) return Error{"cannot create DDS topic " + dds_name};
  topics_[dds_name] = TopicUse{topic, 1};
  return topic;
}

void SharedParticipant::release_topic(fdds::Topic* topic) {
  if (topic == nullptr) return;
  std::lock_guard lock(mutex_);
  for (auto it = topics_.begin(); it != topics_.end(); ++it) {
    if (it->second.topic != topic) continue;
    if (--it->second.users == 0) {
      participant_->delete_topic(topic);
      topics_.erase(it);
    }
    return;
  }
}

}  // namespace lapsurgie::devices::dds
