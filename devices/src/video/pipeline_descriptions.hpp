#pragma once
// The default gst-launch descriptions of every source kind, and the element
// names the source code looks for in them (and in custom descriptions).

#include <string>

#include "lapsurgie/devices/video/stereo_source.hpp"

namespace lapsurgie::devices::video::detail {

inline constexpr const char* kSideBySideSink = "sink";  ///< one appsink: both eyes side by side
inline constexpr const char* kLeftSink = "left";        ///< two appsinks: one per eye
inline constexpr const char* kRightSink = "right";
inline constexpr const char* kLeftTestSource = "left_src";  ///< test pattern: the stamp is written here
inline constexpr const char* kUdpSource = "udp";            ///< RTP: first-packet arrival is noted here
inline constexpr const char* kSrtpDecoder = "srtp";         ///< SRTP: srtpdec, keyed by the source
/// bgrx output: the I420 → BGRx converter; its sink pad still sees I420, so
/// the stamp is read there. Side by side: "convert"; two eyes: "left_convert".
inline constexpr const char* kConvert = "convert";
inline constexpr const char* kLeftConvert = "left_convert";
/// RTP/H.264: the tee after h264parse where a recording branch joins
/// (docs/recording.md "Video"); a pipeline without it cannot record.
inline constexpr const char* kH264Tee = "h264_tee";

std::string default_pipeline(const lapsurgie::video::VideoSourceConfig& config, const SourceOptions& options);

}  // namespace lapsurgie::devices::video::detail
