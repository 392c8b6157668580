#pragma once
// The console's stereo video source, the "video" section of the console
// configuration (human-edited: times in ms). Every key is optional; the
// defaults receive the simulator's stream on UDP port 5600.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace lapsurgie::video {

enum class SourceKind {
  test_pattern,       ///< GStreamer videotestsrc, one per eye
  v4l2_pair,          ///< two V4L2 cameras, left_device and right_device
  v4l2_side_by_side,  ///< one V4L2 device carrying both eyes side by side
  rtp_h264,           ///< RTP/H.264 over UDP, both eyes side by side in one stream
  simulator,          ///< lapsurgie-sim's stream: rtp_h264 on `port`
};

[[nodiscard]] std::string_view to_string(SourceKind kind);
[[nodiscard]] std::optional<SourceKind> source_kind_from_string(std::string_view text);

struct VideoSourceConfig {
  SourceKind kind = SourceKind::simulator;
  int eye_width = 1280;   ///< px per eye
  int eye_height = 720;   ///< px
  double fps = 60.0;
  std::string left_device = "/dev/video0";
  std::string right_device = "/dev/video2";
  std::string device = "/dev/video0";   ///< v4l2_side_by_side
  /// rtp_h264 / simulator: the local address to receive on (a cart sets its
  /// video interface's address), or a multicast group. Default: this machine only.
  std::string address = "127.0.0.1";
  int port = 5600;                       ///< rtp_h264 / simulator
  /// rtp_h264 / simulator: SRTP (AES-128-ICM + HMAC-SHA1-80): packets that
  /// fail authentication are dropped and counted (docs/security.md "Video
  /// (SRTP)"). The console turns it on with --security KEYSTORE.
  bool srtp = false;
  /// The key: one line of 60 hex digits, mode 0600 or stricter. Required
  /// when srtp is on (with --security: KEYSTORE/video/srtp.key).
  std::string srtp_key_file;
  /// A gst-launch description replacing the kind's default; it must end in
  /// "appsink name=sink" (one side-by-side stream) or contain appsinks
  /// "left" and "right" (two streams). Empty: the default for the kind.
  std::string pipeline;
  double stall_timeout = 0.25;    ///< s without a frame → stalled
  double restart_interval = 1.0;  ///< s between attempts to restart a lost source
};

struct VideoConfig {
  bool enabled = true;  ///< false: the console shows no video and opens no source
  VideoSourceConfig source;
  /// While an arm is engaged, no new frame presented for this long holds
  /// both instruments and latches video_lost ("hold_after_ms"), s.
  double hold_after = 0.250;
  /// false ("hold_when_lost": false): video_lost is off although video is
  /// shown; the console says so in its window and report.
  bool hold_when_lost = true;
};

/// Reads the "video" object (already parsed JSON) at `path`. Throws
/// io::rules refusals ("video.port: must be an integer in [1, 65535]") like
/// the rest of the configuration loader.
VideoConfig read_video_config(const nlohmann::json& object, const std::string& path);

/// Why `source`'s SRTP settings cannot work ("srtp_key_file: required when
/// srtp is true …"), or "" when they can: read_video_config refuses with it,
/// and the console checks again after --security set them.
[[nodiscard]] std::string find_srtp_violation(const VideoSourceConfig& source);

}  // namespace lapsurgie::video
