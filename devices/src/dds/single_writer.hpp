#pragma once
// One commanding writer per topic (docs/robot-link.md "One commanding
// console"): SingleWriterGate decides, per sample, whether its writer is the
// topic's owner; SingleWriterListener is ReaderListener (endpoints.hpp) with
// that decision between a taken sample and the user's callback.
//
// The first writer matched (or, with none matched yet, the first one heard)
// owns the topic; samples of every other writer are dropped and counted, and
// each foreign writer is reported once. When the owner unmatches (its
// console went away) the topic is free again: the next writer heard takes
// it. A crashed console unmatches only when its participant's lease runs out
// (Fast DDS: 20 s), so with a `silence` the owner also releases the topic
// once nothing of its console was admitted for that long (a running console
// publishes its console/state continuously). A gate may follow leaders (the
// servo_cp gates of the same link): while a leader has an owner, only
// writers of that owner's participant (the same console) are admitted, and
// each such sample keeps the leader's owner alive, so that a console's
// jaw/servo_jp and console/state go with its servo_cp.
//
// Plain Fast DDS types only inside devices/src; no public header sees them.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <functional>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "endpoints.hpp"
#include "lapsurgie/devices/internal_error.hpp"

namespace lapsurgie::devices::dds {

/// A writer's handle (its GUID) as text: "01.0f.…|0.0.1.3".
inline std::string describe_writer(const eprosima::fastdds::dds::InstanceHandle_t& writer) {
  std::ostringstream out;
  out << eprosima::fastrtps::rtps::iHandle2GUID(writer);
  return out.str();
}

/// Whether two writers belong to one participant (the GUID prefix, its first 12 bytes).
inline bool same_participant(const eprosima::fastdds::dds::InstanceHandle_t& a,
                             const eprosima::fastdds::dds::InstanceHandle_t& b) {
  return std::memcmp(a.value, b.value, 12) == 0;
}

/// Thread-safe: called from Fast DDS threads (samples, matching) and read by any.
class SingleWriterGate {
 public:
  using Handle = eprosima::fastdds::dds::InstanceHandle_t;
  enum class Verdict {
    admitted,       ///< the owner's sample (or it just took ownership)
    refused_first,  ///< a foreign writer's first refused sample: report it
    refused,        ///< a foreign writer already reported
  };
  /// Foreign writers remembered (reported once each); the oldest is forgotten beyond this.
  static constexpr std::size_t kRemembered = 64;

  using Clock = std::chrono::steady_clock;

  /// `silence` zero: the owner keeps the topic until it unmatches.
  explicit SingleWriterGate(Clock::duration silence = Clock::duration::zero()) : silence_(silence) {}
  /// Follows `leaders` (which must outlive this gate and never follow it).
  SingleWriterGate(Clock::duration silence, std::vector<SingleWriterGate*> leaders)
      : silence_(silence), leaders_(std::move(leaders)) {}
  SingleWriterGate(const SingleWriterGate&) = delete;
  SingleWriterGate& operator=(const SingleWriterGate&) = delete;

  /// The decision for one sample of `writer`, received `now`.
  Verdict check(const Handle& writer, Clock::time_point now = Clock::now()) {
    const std::vector<Handle> leading = leader_owners(now);
    bool admitted = false;
    if (!leading.empty()) {
      admitted = std::any_of(leading.begin(), leading.end(),
                             [&](const Handle& owner) { return same_participant(owner, writer); });
      if (admitted) {
        for (SingleWriterGate* leader : leaders_) leader->heard_from(writer, now);
      }
    }
    const std::lock_guard lock(mutex_);
    if (leading.empty()) {
      if (owner_ && expired(now)) owner_.reset();  // its console fell silent: crashed
      if (!owner_) owner_ = writer;
      admitted = *owner_ == writer;
      if (admitted) last_heard_ = now;
    }
    if (admitted) return Verdict::admitted;
    refused_.fetch_add(1);
    if (std::find(reported_.begin(), reported_.end(), writer) != reported_.end()) return Verdict::refused;
    if (reported_.size() >= kRemembered) reported_.erase(reported_.begin());
    reported_.push_back(writer);
    writers_refused_.fetch_add(1);
    return Verdict::refused_first;
  }
  /// True for the owner's samples; takes ownership when there is none.
  bool admit(const Handle& writer) { return check(writer) == Verdict::admitted; }

  /// A writer matched: it owns the topic if no one does (or the owner fell silent).
  void on_matched(const Handle& writer, Clock::time_point now = Clock::now()) {
    if (!leader_owners(now).empty()) return;
    const std::lock_guard lock(mutex_);
    if (owner_ && expired(now)) owner_.reset();
    if (owner_) return;
    owner_ = writer;
    last_heard_ = now;
  }
  /// A sample of `writer` admitted elsewhere (a follower): if it is of the
  /// owner's console, the owner is alive.
  void heard_from(const Handle& writer, Clock::time_point now = Clock::now()) {
    const std::lock_guard lock(mutex_);
    if (owner_ && same_participant(*owner_, writer)) last_heard_ = now;
  }
  /// A writer unmatched: the owner releases the topic; a foreign writer is forgotten.
  void on_unmatched(const Handle& writer) {
    const std::lock_guard lock(mutex_);
    if (owner_ && *owner_ == writer) owner_.reset();
    reported_.erase(std::remove(reported_.begin(), reported_.end(), writer), reported_.end());
  }

  /// The owner, unless it fell silent (then the next writer heard takes over).
  [[nodiscard]] std::optional<Handle> owner(Clock::time_point now = Clock::now()) const {
    const std::lock_guard lock(mutex_);
    if (owner_ && expired(now)) return std::nullopt;
    return owner_;
  }
  /// The writer whose console commands now: a leader's owner, else this gate's.
  [[nodiscard]] std::optional<Handle> effective_owner(Clock::time_point now = Clock::now()) const {
    const std::vector<Handle> leading = leader_owners(now);
    if (!leading.empty()) return leading.front();
    return owner(now);
  }
  /// Samples refused (of foreign writers).
  [[nodiscard]] std::uint64_t refused() const { return refused_.load(); }
  /// Foreign writers refused (each counted, and reported, once).
  [[nodiscard]] std::uint64_t writers_refused() const { return writers_refused_.load(); }

 private:
  [[nodiscard]] std::vector<Handle> leader_owners(Clock::time_point now) const {
    std::vector<Handle> owners;
    for (const SingleWriterGate* leader : leaders_) {
      if (auto owner = leader->owner(now)) owners.push_back(*owner);
    }
    return owners;
  }
  /// Under mutex_.
  [[nodiscard]] bool expired(Clock::time_point now) const {
    return silence_ > Clock::duration::zero() && now - last_heard_ > silence_;
  }

  const Clock::duration silence_;
  const std::vector<SingleWriterGate*> leaders_;
  mutable std::mutex mutex_;
  std::optional<Handle> owner_;
  Clock::time_point last_heard_{};
  std::vector<Handle> reported_;
  std::atomic<std::uint64_t> refused_{0};
  std::atomic<std::uint64_t> writers_refused_{0};
};

/// ReaderListener<Msg> (endpoints.hpp) with a SingleWriterGate: the same
/// take loop, departed-writer drop, gate and exception boundaries; a sample
/// whose writer the gate refuses is dropped, and `on_second_writer` runs
/// once per refused writer (with its handle and the current owner's, if any).
template <typename Msg>
class SingleWriterListener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Handle = eprosima::fastdds::dds::InstanceHandle_t;
  using SecondWriterFn = std::function<void(const Handle& writer, const std::optional<Handle>& owner)>;

  SingleWriterListener(CallbackGate& gate, SingleWriterGate& writers, std::function<void(const Msg&)> on_sample,
                       SecondWriterFn on_second_writer, std::function<void()> on_deadline_missed = {},
                       std::function<void()> on_writer_lost = {})
      : gate_(gate),
        writers_(writers),
        on_sample_(std::move(on_sample)),
        on_second_writer_(std::move(on_second_writer)),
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
        // As ReaderListener: one sample at a time against its writer's
        // departure. A departed owner's late sample must not take the topic back.
        const std::lock_guard order(order_mutex_);
        if (departed_.contains(info.publication_handle)) {
          dropped_.fetch_add(1);
          continue;
        }
        switch (writers_.check(info.publication_handle)) {
          case SingleWriterGate::Verdict::admitted:
            if (on_sample_) guarded(reader, "DDS listener (sample)", [&] { on_sample_(msg); });
            break;
          case SingleWriterGate::Verdict::refused_first:
            if (on_second_writer_) {
              const auto owner = writers_.effective_owner();
              guarded(reader, "DDS listener (second writer)",
                      [&] { on_second_writer_(info.publication_handle, owner); });
            }
            break;
          case SingleWriterGate::Verdict::refused:
            break;
        }
      }
    } catch (...) {
      report_current_exception("DDS reader", topic_of(reader));
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    const auto open = gate_.enter();
    const std::lock_guard order(order_mutex_);
    if (status.current_count_change > 0) writers_.on_matched(status.last_publication_handle);
    if (status.current_count_change < 0) {
      departed_.add(status.last_publication_handle);
      writers_.on_unmatched(status.last_publication_handle);
    }
    matched_.store(status.current_count);
    if (status.current_count_change < 0 && open.owns_lock() && on_writer_lost_) {
      guarded(reader, "DDS listener (writer lost)", on_writer_lost_);
    }
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override {
    if (status.not_alive_count_change <= 0) return;
    const auto open = gate_.enter();
    if (open.owns_lock() && on_writer_lost_) guarded(reader, "DDS listener (writer lost)", on_writer_lost_);
  }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    const auto open = gate_.enter();
    if (open.owns_lock() && on_deadline_missed_) guarded(reader, "DDS listener (deadline)", on_deadline_missed_);
  }
  [[nodiscard]] int matched() const { return matched_.load(); }
  /// Samples dropped because their writer had already left.
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(); }
  [[nodiscard]] const SingleWriterGate& writers() const { return writers_; }

 private:
  static const char* topic_of(eprosima::fastdds::dds::DataReader* reader) noexcept {
    const auto* topic = reader != nullptr ? reader->get_topicdescription() : nullptr;
    return topic != nullptr ? topic->get_name().c_str() : "(unknown topic)";
  }
  template <typename F>
  static void guarded(eprosima::fastdds::dds::DataReader* reader, const char* where, F&& f) noexcept {
    try {
      std::forward<F>(f)();
    } catch (...) {
      report_current_exception(where, topic_of(reader));
    }
  }

  CallbackGate& gate_;
  SingleWriterGate& writers_;
  std::function<void(const Msg&)> on_sample_;
  SecondWriterFn on_second_writer_;
  std::function<void()> on_deadline_missed_;
  std::function<void()> on_writer_lost_;
  DepartedWriters departed_;
  std::mutex order_mutex_;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

/// The report of a refused writer, for a link's on_rejected: topic, then this.
inline std::string second_writer_problem(const eprosima::fastdds::dds::InstanceHandle_t& writer,
                                         const std::optional<eprosima::fastdds::dds::InstanceHandle_t>& owner) {
  return "a second writer was refused (writer " + describe_writer(writer) + "; the topic's commanding writer is " +
         (owner ? describe_writer(*owner) : std::string("another console's")) +
         "): its samples are dropped until that one leaves";
}

}  // namespace lapsurgie::devices::dds
