#pragma once
// The patient side's writer of the simulated task's events
// (task_event_topic.hpp). write() on a RELIABLE writer takes locks Fast
// DDS's threads hold: call publish() from an ordinary thread (lapsurgie-sim's
// main thread), never from the real-time loop. One thread at a time.

#include <cstdint>
#include <memory>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/sim/task_events.hpp"

namespace lapsurgie::devices::dds {

struct TaskEventPublisherStatistics {
  std::uint64_t published = 0;  ///< samples written
  std::uint64_t failed = 0;     ///< write() refused (history full of unacknowledged samples)
  int matched_readers = 0;
};

class TaskEventPublisher {
 public:
  /// On the participant of the settings' domain and enclave (shared with
  /// the process's PatientSideLink).
  static Expected<std::unique_ptr<TaskEventPublisher>> create(const DdsSettings& settings);
  virtual ~TaskEventPublisher() = default;

  /// Writes the event as it is (the detail cut to 256 bytes and made safe;
  /// the console refuses what is malformed). False if the write failed.
  virtual bool publish(const sim::TaskEvent& event) = 0;
  [[nodiscard]] virtual TaskEventPublisherStatistics statistics() const = 0;
};

}  // namespace lapsurgie::devices::dds
