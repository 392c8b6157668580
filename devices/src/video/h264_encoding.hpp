#pragma once
// The low-latency H.264 encoder settings the sender uses, as a gst-launch
// fragment, shared by the live (RTP) and the file output.

#include <string>

#include "lapsurgie/devices/video/h264_sender.hpp"

namespace lapsurgie::devices::video::detail {

/// x264enc … ! video/x-h264,profile=constrained-baseline<more_caps>
std::string h264_encoder(const H264SenderOptions& options, const std::string& more_caps);
/// rtph264pay … ! udpsink …: SPS/PPS with every IDR, so a receiver that
/// starts late (or restarts) decodes from the next key frame.
/// srtp: an srtpenc named kSrtpEncoder before the sink (configure_srtp_encoder keys it).
std::string rtp_h264_sender(const std::string& host, int port, bool sync_to_clock, bool srtp = false);
inline constexpr const char* kSrtpEncoder = "srtp";

}  // namespace lapsurgie::devices::video::detail
