#pragma once
// The console's TaskEventSource over DDS (task_event_topic.hpp): reads the
// patient side's task events on the participant of the settings' domain and
// enclave, the one the console's RobotLink uses. Each sample is validated
// at this edge: an unknown kind, error type or arm, an error type on a kind
// other than error (or none on an error), a ring or peg below -1 and a
// non-finite t are refused and counted, never queued; text is sanitised.
// One writer: the first matched owns the topic until it unmatches (one
// simulator); samples of any other writer are dropped and counted.
// Accepted events wait in a bounded queue; when it is full the newest are
// dropped and counted (the first events of a trial matter most: its timer).
// Thread-safe: samples arrive on Fast DDS threads, any thread takes them.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/task_event_source.hpp"

namespace lapsurgie::devices::dds {

struct TaskEventReaderStatistics {
  std::uint64_t received = 0;        ///< valid events queued
  std::uint64_t rejected = 0;        ///< malformed samples refused
  std::uint64_t dropped = 0;         ///< valid events dropped: the queue was full
  std::uint64_t second_writers_refused = 0;         ///< writers other than the owner (each once)
  std::uint64_t second_writer_samples_dropped = 0;  ///< their samples
  int matched_writers = 0;
};

class TaskEventReader : public TaskEventSource {
 public:
  static constexpr std::size_t kDefaultCapacity = 1024;  ///< events waiting to be taken
  static constexpr std::size_t kProblemsKept = 32;       ///< problems waiting to be taken

  /// `capacity` ≥ 1. Validates the settings as RobotLink::create does.
  static Expected<std::unique_ptr<TaskEventReader>> create(const DdsSettings& settings,
                                                           std::size_t capacity = kDefaultCapacity);
  ~TaskEventReader() override = default;

  [[nodiscard]] virtual TaskEventReaderStatistics statistics() const = 0;
  /// Why samples were refused since the last call, oldest first
  /// ("/lapsurgie/task/event: kind 'poke' is not one of touch | grasp | …");
  /// beyond kProblemsKept waiting, further problems are only counted.
  [[nodiscard]] virtual std::vector<std::string> take_problems() = 0;
};

/// The factory the console uses: a TaskEventReader as its plain interface.
Expected<std::unique_ptr<TaskEventSource>> make_task_event_source(const DdsSettings& settings);

}  // namespace lapsurgie::devices::dds
