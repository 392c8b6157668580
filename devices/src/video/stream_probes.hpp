#pragma once
// Pad probes that note what a frame cannot carry through the pipeline by
// itself, keyed by buffer PTS (which every element on the way keeps):
// - RtpArrivalProbe on udpsrc's src pad: when the first packet of each RTP
//   timestamp arrived (CLOCK_MONOTONIC), so the console can measure the
//   latency it adds from a frame's first packet to its presentation. The
//   depayloader stamps an access unit with the PTS of one of its packets, so
//   every packet's PTS is noted with its frame's first arrival.
// - StampReaderProbe before the BGRx conversion: reads the stamp while the
//   image is still I420.
// - TestPatternStamper on the test pattern's left source: writes the stamp
//   (capture time = now, CLOCK_REALTIME) into each frame as it is made.

#include <gst/gst.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>

#include "lapsurgie/video/timestamp_strip.hpp"

namespace lapsurgie::devices::video::detail {

class RtpArrivalProbe {
 public:
  /// Installs itself on `udp_source`'s src pad; lives as long as the
  /// pipeline. Counts the packets into `packets` (the source's, across restarts).
  void attach(GstElement* udp_source, std::atomic<std::uint64_t>* packets);
  /// The first-packet arrival of the frame whose PTS is `pts`; 0 when unknown.
  [[nodiscard]] std::int64_t first_arrival_for(GstClockTime pts) const;

 private:
  static GstPadProbeReturn on_buffer(GstPad* pad, GstPadProbeInfo* info, gpointer self);
  void note(GstBuffer* packet);

  struct Entry {
    GstClockTime pts = GST_CLOCK_TIME_NONE;
    std::int64_t first_arrival_ns = 0;
  };
  static constexpr std::size_t kEntries = 4096;  ///< packets: several IDR frames' worth
  mutable std::mutex mutex_;
  std::array<Entry, kEntries> ring_{};
  std::size_t next_ = 0;
  std::optional<std::uint32_t> current_rtp_time_;
  std::int64_t current_first_arrival_ns_ = 0;
  std::atomic<std::uint64_t>* packets_ = nullptr;
};

class StampReaderProbe {
 public:
  void attach(GstElement* converter, int left_width_divisor);
  [[nodiscard]] std::optional<lapsurgie::video::FrameStamp> stamp_for(GstClockTime pts) const;

 private:
  static GstPadProbeReturn on_buffer(GstPad* pad, GstPadProbeInfo* info, gpointer self);
  static void read(GstPad* pad, GstPadProbeInfo* info, gpointer self);
  struct Entry {
    GstClockTime pts = GST_CLOCK_TIME_NONE;
    std::optional<lapsurgie::video::FrameStamp> stamp;
  };
  static constexpr std::size_t kEntries = 8;
  mutable std::mutex mutex_;
  std::array<Entry, kEntries> ring_{};
  std::size_t next_ = 0;
  int left_width_divisor_ = 1;  ///< 2: the image carries both eyes, the stamp is in the left half
};

class TestPatternStamper {
 public:
  void attach(GstElement* test_source);

 private:
  static GstPadProbeReturn on_buffer(GstPad* pad, GstPadProbeInfo* info, gpointer self);
  static void write_stamp(GstPad* pad, GstPadProbeInfo* info, gpointer self);
  std::uint32_t next_index_ = 0;  ///< only the source's streaming thread touches it
};

}  // namespace lapsurgie::devices::video::detail
