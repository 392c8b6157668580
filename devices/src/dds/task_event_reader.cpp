#include "lapsurgie/devices/dds/task_event_reader.hpp"

#include <atomic>
#include <deque>
#include <mutex>

#include "endpoints.hpp"
#include "lapsurgie/devices/dds/task_event_topic.hpp"
#include "lapsurgie_msgs/msg/TaskEventPubSubTypes.h"
#include "qos.hpp"
#include "single_writer.hpp"
#include "task_event_conversions.hpp"

namespace lapsurgie::devices::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using lapsurgie_msgs::msg::TaskEvent;

class TaskEventReaderImpl final : public TaskEventReader {
 public:
  TaskEventReaderImpl(const DdsSettings& settings, std::size_t capacity,
                      std::shared_ptr<SharedParticipant> participant)
      : topic_(task_event_topic(settings)), capacity_(capacity), endpoints_(std::move(participant)) {}
  ~TaskEventReaderImpl() override { endpoints_.close(); }
  TaskEventReaderImpl(const TaskEventReaderImpl&) = delete;
  TaskEventReaderImpl& operator=(const TaskEventReaderImpl&) = delete;

  Expected<bool> open() {
    listener_ = std::make_unique<SingleWriterListener<TaskEvent>>(
        endpoints_.gate(), writers_, [this](const TaskEvent& msg) { on_sample(msg); },
        [this](const SingleWriterGate::Handle& writer, const std::optional<SingleWriterGate::Handle>& owner) {
          keep_problem(topic_ + ": " + second_writer_problem(writer, owner));
        });
    // Reliable and deep, as the writer: no event may be lost or overwritten.
    fdds::DataReaderQos qos = qos::reader();
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.history().depth = kTaskEventDepth;
    auto reader = endpoints_.add_reader<lapsurgie_msgs::msg::TaskEventPubSubType>(topic_, qos, listener_.get());
    if (!reader) return reader.error();
    return true;
  }

  std::vector<sim::TaskEvent> take_task_events() override {
    const std::lock_guard lock(mutex_);
    std::vector<sim::TaskEvent> taken(std::make_move_iterator(events_.begin()),
                                      std::make_move_iterator(events_.end()));
    events_.clear();
    return taken;
  }

  std::vector<std::string> take_problems() override {
    const std::lock_guard lock(mutex_);
    std::vector<std::string> taken(problems_.begin(), problems_.end());
    problems_.clear();
    return taken;
  }

  [[nodiscard]] TaskEventReaderStatistics statistics() const override {
    TaskEventReaderStatistics s;
    s.received = received_.load();
    s.rejected = rejected_.load();
    s.dropped = dropped_.load();
    s.second_writers_refused = writers_.writers_refused();
    s.second_writer_samples_dropped = writers_.refused();
    s.matched_writers = listener_ ? listener_->matched() : 0;
    return s;
  }

 private:
  void on_sample(const TaskEvent& msg) {  // DDS thread
    auto event = to_task_event(msg);
    if (!event) {
      rejected_.fetch_add(1);
      keep_problem(topic_ + ": " + event.error().message);
      return;
    }
    const std::lock_guard lock(mutex_);
    if (events_.size() >= capacity_) {
      dropped_.fetch_add(1);
      return;
    }
    events_.push_back(std::move(event).value());
    received_.fetch_add(1);
  }

  void keep_problem(std::string problem) {
    const std::lock_guard lock(mutex_);
    if (problems_.size() < kProblemsKept) problems_.push_back(std::move(problem));
  }

  const std::string topic_;
  const std::size_t capacity_;
  // One simulator: the first writer owns the topic until it unmatches (no
  // silence rule: events are rare, a quiet simulator is not a crashed one).
  SingleWriterGate writers_;
  std::unique_ptr<SingleWriterListener<TaskEvent>> listener_;
  Endpoints endpoints_;  // after the gate and listener: closed before they go

  mutable std::mutex mutex_;  ///< guards events_, problems_
  std::deque<sim::TaskEvent> events_;
  std::deque<std::string> problems_;
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace

Expected<std::unique_ptr<TaskEventReader>> TaskEventReader::create(const DdsSettings& settings,
                                                                   std::size_t capacity) {
  if (capacity == 0) return Error{"task event reader: capacity must be at least 1"};
  auto valid = validate(settings);
  if (!valid) return valid.error();
  auto participant = SharedParticipant::acquire(*valid);
  if (!participant) return participant.error();
  auto reader = std::make_unique<TaskEventReaderImpl>(*valid, capacity, *participant);
  if (auto opened = reader->open(); !opened) return opened.error();
  return std::unique_ptr<TaskEventReader>(std::move(reader));
}

Expected<std::unique_ptr<TaskEventSource>> make_task_event_source(const DdsSettings& settings) {
  auto reader = TaskEventReader::create(settings);
  if (!reader) return reader.error();
  return std::unique_ptr<TaskEventSource>(std::move(reader).value());
}

}  // namespace lapsurgie::devices::dds
