#pragma once
// A stereo video source (GStreamer inside, hidden): test pattern, two V4L2
// cameras, one side-by-side V4L2 capture, RTP/H.264 over UDP, or the
// simulator's stream. It delivers frames on its own streaming thread, watches
// itself (loss, stall, format change) and restarts a lost source until it
// returns. Callbacks run on GStreamer's threads: keep them short, and never
// call stop() from one (it joins those threads).
//
// Stamps: frames carry the stamp found in the left eye's timestamp strip
// (the simulator's and any striped sender's). The test pattern writes one
// itself: a pad probe on its left videotestsrc stamps each frame as it is
// made (capture time = CLOCK_REALTIME then, frame_index counting from 0 at
// each pipeline start), so the whole display path can be measured without a
// sender. RTP sources also give first_packet_steady_ns: a probe on udpsrc
// notes each packet's arrival (CLOCK_MONOTONIC) with the first arrival of its
// RTP timestamp, keyed by the packet's PTS, which the depayloader, parser and
// decoder carry to the decoded frame.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/video/stereo_frame.hpp"
#include "lapsurgie/video/video_config.hpp"

namespace lapsurgie::devices::video {

enum class SourceEventKind {
  started,         ///< pipeline playing, waiting for the first frame
  streaming,       ///< first frame, or frames again after a stall or a loss (recovered)
  stalled,         ///< no frame for stall_timeout while the pipeline still runs (3 s for the first frame after a start)
  lost,            ///< the pipeline failed or ended (device gone, error); restarts follow
  format_changed,  ///< eye size or pixel format changed; frames go on at the new format
};
[[nodiscard]] const char* to_string(SourceEventKind kind);

struct SourceEvent {
  SourceEventKind kind = SourceEventKind::started;
  std::int64_t steady_ns = 0;
  std::string message;  ///< for people: what happened, with the element's error where there is one
};

struct SourceCounters {
  std::uint64_t frames = 0;
  std::uint64_t stalls = 0;
  std::uint64_t losses = 0;
  std::uint64_t restarts = 0;
  std::uint64_t format_changes = 0;
  /// Frames whose timestamp strip says they were captured longer than the
  /// stall timeout ago: dropped, never shown as live.
  std::uint64_t stale_frames = 0;
  std::uint64_t rtp_packets = 0;  ///< RTP sources only
  /// Two-stream sources: an eye's frame replaced by a newer one before the
  /// other eye's came (the pair is always the newest of each eye).
  std::uint64_t frames_replaced = 0;
  bool srtp = false;  ///< the stream is received as SRTP (config.srtp)
  /// SRTP: packets srtpdec dropped (failed authentication, replayed, not
  /// RTP): packets received on the socket minus packets it passed.
  std::uint64_t srtp_rejected_packets = 0;
};

struct SourceCallbacks {
  std::function<void(const StereoFrame&)> on_frame;
  std::function<void(const SourceEvent&)> on_event;
};

/// Health, as events: `started` (pipeline playing) → `streaming` (first
/// frame) ⇄ `stalled` (no frame for stall_timeout, checked at that deadline
/// by the source's supervisor thread, which otherwise sleeps on the bus);
/// an element's error or end of stream → `lost` (once per loss, with the
/// element's message), then the pipeline is rebuilt every restart_interval
/// (counters().restarts) until it plays and delivers: `streaming` again,
/// "recovered". A new eye size or pixel format → `format_changed`.
struct SourceOptions {
  PixelFormat output = PixelFormat::i420;  ///< bgrx adds a (multi-threaded) conversion in the pipeline
};

class StereoSource {
 public:
  virtual ~StereoSource() = default;
  StereoSource(const StereoSource&) = delete;
  StereoSource& operator=(const StereoSource&) = delete;

  /// Starts streaming; an error when the pipeline cannot even be built (a
  /// missing element, a bad description). A device that is absent is not an
  /// error here: it is reported `lost` and retried.
  virtual Expected<bool> start(SourceCallbacks callbacks) = 0;
  /// Stops and joins; no callback runs after it returns. Idempotent.
  virtual void stop() = 0;
  [[nodiscard]] virtual std::string description() const = 0;  ///< the pipeline(s), for the GUI and logs
  [[nodiscard]] virtual SourceCounters counters() const = 0;

  /// Saves the received H.264 stream, as it arrives and without re-encoding,
  /// into a Matroska file (docs/recording.md "Video"), from the next key
  /// frame on; frames delivered meanwhile carry the file's times (pts_ns).
  /// Refused for a source that receives no H.264 (the test pattern, V4L2),
  /// or while already recording. Any thread but the source's callbacks.
  virtual Expected<void> start_recording(const std::string& file) = 0;
  /// Ends the file (finalised, playable); a no-op when not recording.
  virtual void stop_recording() = 0;
  /// Whether a file is being written, and which.
  [[nodiscard]] virtual std::string recording_file() const = 0;

 protected:
  StereoSource() = default;
};

/// The gst-launch description the source of `config` runs (the default for
/// its kind, or config.pipeline), for display and for construction checks.
[[nodiscard]] std::string pipeline_description(const lapsurgie::video::VideoSourceConfig& config,
                                               const SourceOptions& options = {});

/// Builds (but does not start) the source; an error names the missing
/// element or the description's fault. config.srtp (RTP kinds): the key is
/// read from config.srtp_key_file now (refused with the file and the rule),
/// and the pipeline must hold one udpsrc and one srtpdec.
Expected<std::unique_ptr<StereoSource>> make_stereo_source(const lapsurgie::video::VideoSourceConfig& config,
                                                           const SourceOptions& options = {});

/// Initialises GStreamer once per process (safe to call repeatedly).
void ensure_gstreamer();

}  // namespace lapsurgie::devices::video
