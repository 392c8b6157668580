#pragma once
// Small RAII and text helpers around the GStreamer C API (private to devices).

#include <gst/gst.h>

#include <cstdint>
#include <ctime>
#include <memory>
#include <string>

namespace lapsurgie::devices::video::detail {

struct ObjectUnref {
  void operator()(gpointer object) const { gst_object_unref(object); }
};
using ElementPtr = std::unique_ptr<GstElement, ObjectUnref>;
using PadPtr = std::unique_ptr<GstPad, ObjectUnref>;
using BusPtr = std::unique_ptr<GstBus, ObjectUnref>;

struct MessageUnref {
  void operator()(GstMessage* message) const { gst_message_unref(message); }
};
using MessagePtr = std::unique_ptr<GstMessage, MessageUnref>;

struct SampleUnref {
  void operator()(GstSample* sample) const { gst_sample_unref(sample); }
};
using SamplePtr = std::unique_ptr<GstSample, SampleUnref>;

/// CLOCK_MONOTONIC in ns: the clock GstSystemClock and std::chrono::steady_clock use on Linux.
inline std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

inline std::int64_t realtime_ns() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

/// "60/1" for 60.0, "30000/1001" for 29.97: the framerate as caps take it.
std::string framerate_fraction(double fps);

/// "element 'udp': Could not bind ... (debug: ...)" for an ERROR or WARNING
/// message, "end of stream from 'x'" for EOS.
std::string describe_bus_message(GstMessage* message);

/// The first element of `bin` (recursively) made by `factory`, or null.
ElementPtr find_by_factory(GstBin* bin, const char* factory);

/// gst_parse_launch with its error text; a description that parses only
/// partially (a missing element) is refused too.
ElementPtr parse_pipeline(const std::string& description, std::string& error);

/// Nice value of every streaming thread of a video pipeline (and of the
/// encoder's and decoder's worker threads, which inherit it).
inline constexpr int kVideoThreadNice = 10;

/// Video yields to control: each streaming thread of `pipeline` lowers its own
/// priority to kVideoThreadNice when it starts (a bus sync handler on its
/// stream-status message). On a loaded 2-core machine an encoder or decoder
/// at the same priority as Fast DDS's threads delayed the robot's measured
/// state past the link deadline (a fault); a frame a few ms late is only
/// seen in the video figures. Call before the pipeline leaves NULL.
void lower_streaming_thread_priority(GstElement* pipeline);

}  // namespace lapsurgie::devices::video::detail
