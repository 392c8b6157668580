#include "lapsurgie/devices/dds/g1_link.hpp"

#include <atomic>
#include <string>

#include "endpoints.hpp"
#include "g1_conversions.hpp"
#include "lapsurgie/devices/dds/messages.hpp"
#include "qos.hpp"
#include "unitree_hg/msg/LowCmd_PubSubTypes.h"
#include "unitree_hg/msg/LowState_PubSubTypes.h"

namespace lapsurgie::devices::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using unitree_hg::msg::dds_::LowCmd_;
using unitree_hg::msg::dds_::LowCmd_PubSubType;
using unitree_hg::msg::dds_::LowState_;
using unitree_hg::msg::dds_::LowState_PubSubType;

/// Endpoints take ROS names and prepend "rt" (dds_topic_name): "/lowstate".
std::string ros_name_of(const char* dds_topic) { return std::string(dds_topic).substr(2); }

/// Only the domain and the transport matter here; the rest stays default
/// so validate() checks just the domain id.
Expected<std::shared_ptr<SharedParticipant>> participant_for(const DdsSettings& settings) {
  DdsSettings used;
  used.domain_id = settings.domain_id;
  used.loopback_only = settings.loopback_only;
  auto valid = validate(used);
  if (!valid) return valid.error();
  return SharedParticipant::acquire(*valid);
}

/// One reader of ReadMsg and one writer of WriteMsg: the common half of both ends.
template <typename ReadMsg, typename ReadPubSub, typename WritePubSub>
class G1Endpoints {
 public:
  explicit G1Endpoints(std::shared_ptr<SharedParticipant> participant) : endpoints_(std::move(participant)) {}
  ~G1Endpoints() { endpoints_.close(); }
  G1Endpoints(const G1Endpoints&) = delete;
  G1Endpoints& operator=(const G1Endpoints&) = delete;

  template <typename OnSample>
  Expected<bool> open(const char* read_topic, const char* write_topic, OnSample on_sample) {
    auto on_msg = [this, on_sample](const ReadMsg& msg) {
      const double received = wall_clock_now();
      received_.fetch_add(1);
      on_sample(msg, received);
    };
    listener_ = std::make_unique<ReaderListener<ReadMsg>>(endpoints_.gate(), on_msg);
    // Best effort, keep last 1, no Deadline: matches Unitree's publishers
    // and reliable or best-effort writers alike (docs/g1.md).
    auto reader = endpoints_.add_reader<ReadPubSub>(ros_name_of(read_topic), qos::reader(), listener_.get());
    if (!reader) return reader.error();
    // Reliable, keep last 1, volatile, XCDR1: matches reliable and
    // best-effort readers; write() never waits on a slow one.
    auto writer =
        endpoints_.add_writer<WritePubSub>(ros_name_of(write_topic), qos::stream_writer(), &matched_);
    if (!writer) return writer.error();
    writer_ = *writer;
    return true;
  }

  template <typename WriteMsg>
  void write(WriteMsg& msg) {
    if (writer_->write(&msg)) published_.fetch_add(1);
  }

  [[nodiscard]] G1LinkStatistics statistics() const {
    G1LinkStatistics s;
    s.received = received_.load();
    s.published = published_.load();
    s.matched_writers = listener_ ? listener_->matched() : 0;
    s.matched_readers = matched_.matched();
    return s;
  }

 private:
  MatchCounter matched_;
  std::unique_ptr<ReaderListener<ReadMsg>> listener_;
  Endpoints endpoints_;  // after the listeners: destroyed (closed) before them
  fdds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> published_{0};
};

class G1CommandLinkImpl final : public G1CommandLink {
 public:
  G1CommandLinkImpl(G1CommandCallbacks callbacks, std::shared_ptr<SharedParticipant> participant)
      : callbacks_(std::move(callbacks)), ends_(std::move(participant)) {}

  Expected<bool> open() {
    return ends_.open(kG1LowStateTopic, kG1ArmSdkTopic, [this](const LowState_& msg, double received) {
      if (callbacks_.on_lowstate) callbacks_.on_lowstate(from_dds(msg), received);
    });
  }
  void publish_arm_sdk(const robot::g1::LowCmd& command) override {
    LowCmd_ msg = to_dds(command);
    ends_.write(msg);
  }
  [[nodiscard]] G1LinkStatistics statistics() const override { return ends_.statistics(); }

 private:
  G1CommandCallbacks callbacks_;
  G1Endpoints<LowState_, LowState_PubSubType, LowCmd_PubSubType> ends_;  // after callbacks_: closed first
};

class G1RobotLinkImpl final : public G1RobotLink {
 public:
  G1RobotLinkImpl(G1RobotCallbacks callbacks, std::shared_ptr<SharedParticipant> participant)
      : callbacks_(std::move(callbacks)), ends_(std::move(participant)) {}

  Expected<bool> open() {
    return ends_.open(kG1ArmSdkTopic, kG1LowStateTopic, [this](const LowCmd_& msg, double received) {
      if (callbacks_.on_arm_sdk) callbacks_.on_arm_sdk(from_dds(msg), received);
    });
  }
  void publish_lowstate(const robot::g1::LowState& state) override {
    LowState_ msg = to_dds(state);
    ends_.write(msg);
  }
  [[nodiscard]] G1LinkStatistics statistics() const override { return ends_.statistics(); }

 private:
  G1RobotCallbacks callbacks_;
  G1Endpoints<LowCmd_, LowCmd_PubSubType, LowState_PubSubType> ends_;
};

}  // namespace

Expected<std::unique_ptr<G1CommandLink>> G1CommandLink::create(const DdsSettings& settings,
                                                               G1CommandCallbacks callbacks) {
  auto participant = participant_for(settings);
  if (!participant) return participant.error();
  auto link = std::make_unique<G1CommandLinkImpl>(std::move(callbacks), *participant);
  if (auto opened = link->open(); !opened) return opened.error();
  return std::unique_ptr<G1CommandLink>(std::move(link));
}

Expected<std::unique_ptr<G1RobotLink>> G1RobotLink::create(const DdsSettings& settings,
                                                           G1RobotCallbacks callbacks) {
  auto participant = participant_for(settings);
  if (!participant) return participant.error();
  auto link = std::make_unique<G1RobotLinkImpl>(std::move(callbacks), *participant);
  if (auto opened = link->open(); !opened) return opened.error();
  return std::unique_ptr<G1RobotLink>(std::move(link));
}

}  // namespace lapsurgie::devices::dds
