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

  /// What lapsurgie-sim needs to stream to this plan (empty: no stream).
  [[nodiscard]] std::vector<std::string> simulator_arguments() const;
  [[nodiscard]] std::string describe() const;
};

Expected<VideoPlan> plan_video(const video::VideoConfig& configured, const std::optional<std::string>& spec,
                               bool demo);

/// A UDP port on 127.0.0.1 nobody uses at the moment of asking.
Expected<int> free_udp_port();

}  // namespace lapsurgie::app
