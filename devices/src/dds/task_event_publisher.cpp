#include "lapsurgie/devices/dds/task_event_publisher.hpp"

#include <atomic>

#include "endpoints.hpp"
#include "lapsurgie/devices/dds/messages.hpp"
#include "lapsurgie/devices/dds/task_event_topic.hpp"
#include "lapsurgie_msgs/msg/TaskEventPubSubTypes.h"
#include "qos.hpp"
#include "task_event_conversions.hpp"

namespace lapsurgie::devices::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

class TaskEventPublisherImpl final : public TaskEventPublisher {
 public:
  explicit TaskEventPublisherImpl(std::shared_ptr<SharedParticipant> participant)
      : endpoints_(std::move(participant)) {}
  ~TaskEventPublisherImpl() override { endpoints_.close(); }
  TaskEventPublisherImpl(const TaskEventPublisherImpl&) = delete;
  TaskEventPublisherImpl& operator=(const TaskEventPublisherImpl&) = delete;

  Expected<bool> open(const DdsSettings& settings) {
    // Reliable and deep: an event is never superseded by the next one
    // (state_writer's base, only deeper).
    fdds::DataWriterQos qos = qos::state_writer();
    qos.history().depth = kTaskEventDepth;
    auto writer = endpoints_.add_writer<lapsurgie_msgs::msg::TaskEventPubSubType>(task_event_topic(settings), qos,
                                                                                  &matched_);
    if (!writer) return writer.error();
    writer_ = *writer;
    return true;
  }

  bool publish(const sim::TaskEvent& event) override {
    lapsurgie_msgs::msg::TaskEvent msg = to_task_event_message(event, wall_clock_now());
    if (!writer_->write(&msg)) {
      failed_.fetch_add(1);
      return false;
    }
    published_.fetch_add(1);
    return true;
  }

  [[nodiscard]] TaskEventPublisherStatistics statistics() const override {
    TaskEventPublisherStatistics s;
    s.published = published_.load();
    s.failed = failed_.load();
    s.matched_readers = matched_.matched();
    return s;
  }

 private:
  MatchCounter matched_;
  Endpoints endpoints_;  // after the listener: closed before it goes
  fdds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> failed_{0};
};

}  // namespace

Expected<std::unique_ptr<TaskEventPublisher>> TaskEventPublisher::create(const DdsSettings& settings) {
  auto valid = validate(settings);
  if (!valid) return valid.error();
  auto participant = SharedParticipant::acquire(*valid);
  if (!participant) return participant.error();
  auto publisher = std::make_unique<TaskEventPublisherImpl>(*participant);
  if (auto opened = publisher->open(*valid); !opened) return opened.error();
  return std::unique_ptr<TaskEventPublisher>(std::move(publisher));
}

}  // namespace lapsurgie::devices::dds
