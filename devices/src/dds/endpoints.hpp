#pragma once
// The DDS entities of one link object (RobotLink, PatientSideLink, a started
// DvrkMaster) on the shared participant: its own Publisher and Subscriber,
// the writers and readers, and a gate that guarantees no user callback runs
// after close() returns. Listeners belong to the link and must outlive close().

#include <atomic>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <functional>
#include <memory>
#include <shared_mutex>
#include <string>
#include <utility>
#include <vector>

#include "participant.hpp"

namespace lapsurgie::devices::dds {

/// Open until close(); callbacks enter it shared, close() waits for them.
/// A callback must not destroy its own link (close() would wait for itself).
class CallbackGate {
 public:
  /// Holds the gate while the callback runs; test with owns_lock().
  [[nodiscard]] std::shared_lock<std::shared_mutex> enter() {
    std::shared_lock lock(mutex_);
    if (closed_) lock.unlock();
    return lock;
  }
  void close() {
    std::unique_lock lock(mutex_);
    closed_ = true;
  }

 private:
  std::shared_mutex mutex_;
  bool closed_ = false;
};

/// Counts matched readers of one writer (on_publication_matched).
class MatchCounter final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    matched_.store(status.current_count);
  }
  [[nodiscard]] int matched() const { return matched_.load(); }

 private:
  std::atomic<int> matched_{0};
};

/// A reader's listener for message type Msg: takes every available sample
/// (KEEP_LAST 1 keeps at most one, but a burst may leave several between
/// two notifications) and hands valid ones on; counts matched writers and
/// reports missed deadlines. Runs on Fast DDS threads, through the gate.
template <typename Msg>
class ReaderListener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  ReaderListener(CallbackGate& gate, std::function<void(const Msg&)> on_sample,
                 std::function<void()> on_deadline_missed = {})
      : gate_(gate), on_sample_(std::move(on_sample)), on_deadline_missed_(std::move(on_deadline_missed)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    const auto open = gate_.enter();
    if (!open.owns_lock()) return;
    Msg msg;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && on_sample_) on_sample_(msg);
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matched_.store(status.current_count);
  }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    const auto open = gate_.enter();
    if (open.owns_lock() && on_deadline_missed_) on_deadline_missed_();
  }
  [[nodiscard]] int matched() const { return matched_.load(); }

 private:
  CallbackGate& gate_;
  std::function<void(const Msg&)> on_sample_;
  std::function<void()> on_deadline_missed_;
  std::atomic<int> matched_{0};
};

class Endpoints {
 public:
  explicit Endpoints(std::shared_ptr<SharedParticipant> participant);
  ~Endpoints() { close(); }
  Endpoints(const Endpoints&) = delete;
  Endpoints& operator=(const Endpoints&) = delete;

  /// A writer on the ROS topic `ros_name` ("rt" prefix added) of PubSubType.
  template <typename PubSubType>
  Expected<eprosima::fastdds::dds::DataWriter*> add_writer(
      const std::string& ros_name, const eprosima::fastdds::dds::DataWriterQos& qos,
      eprosima::fastdds::dds::DataWriterListener* listener) {
    auto topic = participant_->acquire_topic<PubSubType>(dds_topic_name(ros_name));
    if (!topic) return topic.error();
    return add_writer(*topic, qos, listener);
  }
  template <typename PubSubType>
  Expected<eprosima::fastdds::dds::DataReader*> add_reader(
      const std::string& ros_name, const eprosima::fastdds::dds::DataReaderQos& qos,
      eprosima::fastdds::dds::DataReaderListener* listener) {
    auto topic = participant_->acquire_topic<PubSubType>(dds_topic_name(ros_name));
    if (!topic) return topic.error();
    return add_reader(*topic, qos, listener);
  }

  [[nodiscard]] CallbackGate& gate() { return gate_; }
  [[nodiscard]] const SharedParticipant& participant() const { return *participant_; }

  /// Idempotent: closes the gate, detaches the listeners, deletes readers,
  /// writers, subscriber, publisher and releases the topics (the participant
  /// goes with the last Endpoints that holds it).
  void close();

 private:
  Expected<eprosima::fastdds::dds::DataWriter*> add_writer(
      eprosima::fastdds::dds::Topic* topic, const eprosima::fastdds::dds::DataWriterQos& qos,
      eprosima::fastdds::dds::DataWriterListener* listener);
  Expected<eprosima::fastdds::dds::DataReader*> add_reader(
      eprosima::fastdds::dds::Topic* topic, const eprosima::fastdds::dds::DataReaderQos& qos,
      eprosima::fastdds::dds::DataReaderListener* listener);

  std::shared_ptr<SharedParticipant> participant_;
  CallbackGate gate_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::vector<eprosima::fastdds::dds::DataWriter*> writers_;
  std::vector<eprosima::fastdds::dds::DataReader*> readers_;
  std::vector<eprosima::fastdds::dds::Topic*> topics_;  ///< one entry per acquire
};

}  // namespace lapsurgie::devices::dds
