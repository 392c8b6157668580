#pragma once
// The DDS entities of one link object (RobotLink, PatientSideLink, a started
// DvrkMaster) on the shared participant: its own Publisher and Subscriber,
// the writers and readers, and a gate that guarantees no user callback runs
// after close() returns. Listeners belong to the link and must outlive close().

#include <array>
#include <atomic>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <functional>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <utility>
#include <vector>

#include "lapsurgie/devices/internal_error.hpp"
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

/// Writers of one reader that have left (unmatched): their samples still in
/// flight are dropped, so that a sample cannot outlive its writer's
/// departure (a pedal pressed by a console that then went away). GUIDs are
/// never reused; the oldest entries go first beyond kCapacity.
class DepartedWriters {
 public:
  static constexpr std::size_t kCapacity = 64;
  void add(const eprosima::fastdds::dds::InstanceHandle_t& writer) {
    const std::lock_guard lock(mutex_);
    ring_[next_ % kCapacity] = writer;
    ++next_;
  }
  [[nodiscard]] bool contains(const eprosima::fastdds::dds::InstanceHandle_t& writer) const {
    const std::lock_guard lock(mutex_);
    const std::size_t n = next_ < kCapacity ? next_ : kCapacity;
    for (std::size_t i = 0; i < n; ++i) {
      if (ring_[i] == writer) return true;
    }
    return false;
  }

 private:
  mutable std::mutex mutex_;
  std::array<eprosima::fastdds::dds::InstanceHandle_t, kCapacity> ring_{};
  std::size_t next_ = 0;
};

/// A reader's listener for message type Msg: takes every available sample
/// (KEEP_LAST 1 keeps at most one, but a burst may leave several between
/// two notifications) and hands valid ones on; counts matched writers,
/// reports missed deadlines and writers lost (unmatched, or their
/// liveliness lost when the reader's QoS requests a lease). Runs on Fast DDS
/// threads, through the gate. Every user callback is an exception boundary
/// (lapsurgie/devices/internal_error.hpp): an exception is reported with the
/// topic's name and the listener goes on.
template <typename Msg>
class ReaderListener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  ReaderListener(CallbackGate& gate, std::function<void(const Msg&)> on_sample,
                 std::function<void()> on_deadline_missed = {}, std::function<void()> on_writer_lost = {})
      : gate_(gate),
        on_sample_(std::move(on_sample)),
        on_deadline_missed_(std::move(on_deadline_missed)),
        on_writer_lost_(std::move(on_writer_lost)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    const auto open = gate_.enter();
    if (!open.owns_lock()) return;
    try {
      Msg msg;
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&msg, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        // One sample at a time against its writer's departure: a sample
        // taken just before the unmatch is handed on before the loss is, one
        // taken after it is dropped, never applied after the loss.
        const std::lock_guard order(order_mutex_);
        if (departed_.contains(info.publication_handle)) {
          dropped_.fetch_add(1);
          continue;
        }
        if (on_sample_) guarded(reader, "DDS listener (sample)", [&] { on_sample_(msg); });
      }
    } catch (...) {
      // take_next_sample itself (e.g. an undecodable sample: fastcdr throws).
      report_current_exception("DDS reader", topic_of(reader));
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    // The gate before order_mutex_, as in on_data_available.
    const auto open = gate_.enter();
    const std::lock_guard order(order_mutex_);
    if (status.current_count_change < 0) departed_.add(status.last_publication_handle);
    matched_.store(status.current_count);
    if (status.current_count_change < 0 && open.owns_lock() && on_writer_lost_) {
      guarded(reader, "DDS listener (writer lost)", on_writer_lost_);
    }
  }
  // Fast DDS 2.9 watches a writer's liveliness only against a finite lease
  // requested by the reader; qos::reader() requests the default (infinite)
  // so as to match dVRK's writers (which offer infinite), so for those only
  // unmatching (their participant's lease) tells a writer gone.
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override {
    if (status.not_alive_count_change > 0) writer_lost(reader);
  }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    const auto open = gate_.enter();
    if (open.owns_lock() && on_deadline_missed_) guarded(reader, "DDS listener (deadline)", on_deadline_missed_);
  }
  [[nodiscard]] int matched() const { return matched_.load(); }
  /// Samples dropped because their writer had already left.
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(); }

 private:
  static const char* topic_of(eprosima::fastdds::dds::DataReader* reader) noexcept {
    const auto* topic = reader != nullptr ? reader->get_topicdescription() : nullptr;
    return topic != nullptr ? topic->get_name().c_str() : "(unknown topic)";
  }
  /// Reports as "<where> rt/MTML/measured_cp: <what>".
  template <typename F>
  static void guarded(eprosima::fastdds::dds::DataReader* reader, const char* where, F&& f) noexcept {
    try {
      std::forward<F>(f)();
    } catch (...) {
      report_current_exception(where, topic_of(reader));
    }
  }
  void writer_lost(eprosima::fastdds::dds::DataReader* reader) {
    const auto open = gate_.enter();
    if (open.owns_lock() && on_writer_lost_) guarded(reader, "DDS listener (writer lost)", on_writer_lost_);
  }

  CallbackGate& gate_;
  std::function<void(const Msg&)> on_sample_;
  std::function<void()> on_deadline_missed_;
  std::function<void()> on_writer_lost_;
  DepartedWriters departed_;
  std::mutex order_mutex_;  ///< orders samples against their writer's departure
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> dropped_{0};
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
