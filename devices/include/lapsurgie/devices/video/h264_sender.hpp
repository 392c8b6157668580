#pragma once
// The patient side's stream: side-by-side I420 frames (both eyes in one
// image) encoded to H.264 with low-latency settings (x264 ultrafast /
// zerolatency, no B-frames, one slice per encoder thread, an IDR every second) and
// sent as RTP (or SRTP, with a key file) over UDP. Also writes the same encoding to an H.264 file (for
// the replay benchmark) and replays such a file over RTP at real time.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/video/image_planes.hpp"

namespace lapsurgie::devices::video {

struct H264SenderOptions {
  std::string host = "127.0.0.1";
  int port = 5600;
  int width = 2560;   ///< px of the side-by-side image (2 × eye width)
  int height = 720;
  double fps = 60.0;
  int bitrate_kbps = 8000;
  /// Instead of UDP: write an Annex-B H.264 file (host/port unused).
  std::filesystem::path file;
  /// Non-empty: send SRTP (AES-128-ICM + HMAC-SHA1-80) keyed by this file
  /// (60 hex digits, mode 0600; docs/security.md "Video (SRTP)"). UDP only.
  std::string srtp_key_file;
};

struct SenderCounters {
  std::uint64_t frames_pushed = 0;
  std::uint64_t frames_dropped = 0;  ///< pushed while the encoder was still busy (never queued up)
};

class H264Sender {
 public:
  /// Builds and starts the pipeline (appsrc → x264enc → rtph264pay → udpsink).
  static Expected<std::unique_ptr<H264Sender>> create(const H264SenderOptions& options);
  ~H264Sender();
  H264Sender(const H264Sender&) = delete;
  H264Sender& operator=(const H264Sender&) = delete;

  /// Copies the image into the pipeline and returns at once. When the
  /// encoder has not finished the previous frame, this frame is dropped (a
  /// live stream never queues latency). File output never drops: push waits.
  /// capture_ns is not used: the capture time travels in the image's stamp
  /// strip, and the PTS is the time of the push.
  bool push(const lapsurgie::video::ConstI420View& image, std::int64_t capture_ns);
  /// Sends end-of-stream and waits (file output: the file is complete after this).
  void finish();
  [[nodiscard]] SenderCounters counters() const;
  /// The pipeline's error (an element's message), empty while it works;
  /// push() returns false once there is one.
  [[nodiscard]] std::string error() const;

 private:
  struct Impl;
  explicit H264Sender(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct ReplayOptions {
  std::filesystem::path file;  ///< Annex-B H.264 written by H264Sender
  std::string host = "127.0.0.1";
  int port = 5600;
  double fps = 60.0;
  double seconds = 60.0;  ///< loops the file until this much has been sent
};

/// Sends the file's frames over RTP at `fps`, in real time, blocking until
/// done. Returns the number of frames sent.
Expected<std::uint64_t> replay_h264_over_rtp(const ReplayOptions& options);

}  // namespace lapsurgie::devices::video
