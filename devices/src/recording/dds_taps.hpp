#pragma once
// The session recorder's own DDS readers (docs/recording.md "Topics and the
// recorder"): one per topic the console publishes or receives, on the
// session's participant. Each sample is taken typed and serialised back
// with the same PubSubType, so the bytes are the CDR on the wire, and
// handed to a sink with its receive time. Callbacks run on Fast DDS threads.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/recording/bag_writer.hpp"

namespace lapsurgie::devices::recording {

/// A topic the recorder reads: its bag registration and its index in the sink.
struct TappedTopic {
  lapsurgie::recording::BagTopic topic;
  std::size_t index = 0;
};

/// (topic index, receive time ns since the epoch, CDR bytes); must not block.
using TapSink = std::function<void(std::size_t index, std::int64_t wall_ns, std::vector<std::uint8_t>&& cdr)>;

class DdsTaps {
 public:
  /// Readers on every topic of `settings` (the master's only when
  /// `master_on_dds`), numbered from `first_index`. A topic whose reader
  /// cannot be created (DDS-Security permissions …) is in not_recorded();
  /// a participant that cannot be had leaves every topic there.
  static std::unique_ptr<DdsTaps> open(const dds::DdsSettings& settings, bool master_on_dds,
                                       std::size_t first_index, TapSink sink);
  ~DdsTaps();
  DdsTaps(const DdsTaps&) = delete;
  DdsTaps& operator=(const DdsTaps&) = delete;

  [[nodiscard]] const std::vector<TappedTopic>& topics() const;
  [[nodiscard]] const std::vector<std::string>& not_recorded() const;
  /// Samples that did not take or serialise.
  [[nodiscard]] std::uint64_t failed() const;
  /// No sink call after this returns. Idempotent.
  void close();

 private:
  struct Impl;
  explicit DdsTaps(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lapsurgie::devices::recording
