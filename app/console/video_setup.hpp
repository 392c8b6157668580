#pragma once
// Which stereo source the console opens: the configuration's "video"
// section, or --video SPEC, and for the demo the simulator's stream on a
// free UDP port of this machine (two demos never share a port).
//
// SPEC: none | config | test | simulator | rtp:PORT | v4l2:LEFT,RIGHT | v4l2-sbs:DEVICE

#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/video/video_config.hpp"

namespace lapsurgie::app {

struct VideoPlan {
  bool enabled = false;
  video::VideoSourceConfig source;
  /// The demo's simulator streams to this port (lapsurgie-sim --video-port).
  std::optional<int> simulator_port;

  /// What lapsurgie-sim needs to stream to this plan (empty: no stream);
  /// with SRTP on, "--srtp-key FILE" too.
  [[nodiscard]] std::vector<std::string> simulator_arguments() const;
  [[nodiscard]] std::string describe() const;
};

Expected<VideoPlan> plan_video(const video::VideoConfig& configured, const std::optional<std::string>& spec,
                               bool demo);

/// --security KEYSTORE: the video stream becomes SRTP keyed by
/// KEYSTORE/video/srtp.key (created with a random key when absent, mode
/// 0600): sets plan.source.srtp and srtp_key_file, so that the source and
/// the demo's simulator (simulator_arguments) use it. An error names the
/// keystore or key file and the rule. A plan without video is left alone.
Expected<bool> secure_video_plan(VideoPlan& plan, const std::string& keystore_dir);

/// A UDP port on 127.0.0.1 nobody uses at the moment of asking.
Expected<int> free_udp_port();

}  // namespace lapsurgie::app
