#include "video/pipeline_descriptions.hpp"

#include "video/gst_handles.hpp"

namespace lapsurgie::devices::video {

namespace {

using lapsurgie::video::SourceKind;
using lapsurgie::video::VideoSourceConfig;

// sync=false: show a frame as soon as it is decoded, never wait for a clock.
// max-buffers=1 drop=true: a late frame is replaced, never queued.
std::string appsink(const char* name) {
  return std::string("appsink name=") + name + " sync=false max-buffers=1 drop=true enable-last-sample=false";
}

// The tail that turns I420 into the requested output; the converter runs in
// the pipeline's streaming thread (never the GUI's).
// after_i420_caps: the stream is already fixed to I420 by a caps filter
// (gst-launch takes no two filters in a row).
std::string output_tail(const SourceOptions& options, const char* convert_name, const char* sink_name,
                        bool after_i420_caps = false) {
  if (options.output == PixelFormat::bgrx) {
    return std::string("videoconvert name=") + convert_name + " n-threads=2 ! video/x-raw,format=BGRx ! " +
           appsink(sink_name);
  }
  return (after_i420_caps ? std::string() : std::string("video/x-raw,format=I420 ! ")) + appsink(sink_name);
}

std::string raw_caps(int width, int height, double fps) {
  return "video/x-raw,width=" + std::to_string(width) + ",height=" + std::to_string(height) +
         ",framerate=" + detail::framerate_fraction(fps);
}

std::string test_pattern_eye(const VideoSourceConfig& config, const SourceOptions& options, bool left) {
  const char* convert = left ? detail::kLeftConvert : "right_convert";
  const char* sink = left ? detail::kLeftSink : detail::kRightSink;
  return std::string("videotestsrc name=") + (left ? detail::kLeftTestSource : "right_src") +
         " is-live=true pattern=" + (left ? "smpte" : "ball") + " ! " +
         raw_caps(config.eye_width, config.eye_height, config.fps) + ",format=I420 ! " +
         output_tail(options, convert, sink, true);
}

std::string v4l2_eye(const std::string& device, const VideoSourceConfig& config, const SourceOptions& options,
                     bool left) {
  const char* convert = left ? detail::kLeftConvert : "right_convert";
  const char* sink = left ? detail::kLeftSink : detail::kRightSink;
  // The camera picks its own pixel format; videoconvert passes I420 through untouched.
  std::string tail = options.output == PixelFormat::bgrx
                         ? output_tail(options, convert, sink)
                         : "videoconvert n-threads=2 ! " + output_tail(options, convert, sink);
  return std::string("v4l2src name=") + (left ? "left_src" : "right_src") + " device=" + device + " ! " +
         raw_caps(config.eye_width, config.eye_height, config.fps) + " ! " + tail;
}

std::string rtp_h264(const VideoSourceConfig& config, const SourceOptions& options) {
  // No jitterbuffer: on a direct link it only adds latency. A 4 MiB socket
  // buffer holds an IDR burst. avdec_h264 uses slice threads only (the
  // sender's slices): frame threads would add a frame of latency each.
  // SRTP: srtpdec asks the source for each SSRC's key (request-key); the key
  // is never in this description, which is logged and shown.
  // The tee is where a recording branch joins (always there, so that
  // recording never rebuilds the pipeline); h264parse repeats SPS/PPS before
  // each IDR so a file started at any key frame decodes on its own.
  return std::string("udpsrc name=") + detail::kUdpSource + " address=" + config.address +
         " port=" + std::to_string(config.port) + " buffer-size=4194304 caps=\"application/" +
         (config.srtp ? "x-srtp" : "x-rtp") + ",media=video,clock-rate=90000,encoding-name=H264,payload=96\" ! " +
         (config.srtp ? std::string("srtpdec name=") + detail::kSrtpDecoder + " ! " : std::string()) +
         "rtph264depay ! h264parse config-interval=-1 ! tee name=" + detail::kH264Tee +
         " allow-not-linked=true ! avdec_h264 max-threads=2 thread-type=slice ! " +
         output_tail(options, detail::kConvert, detail::kSideBySideSink);
}

}  // namespace

namespace detail {

std::string default_pipeline(const VideoSourceConfig& config, const SourceOptions& options) {
  switch (config.kind) {
    case SourceKind::test_pattern:
      return test_pattern_eye(config, options, true) + "  " + test_pattern_eye(config, options, false);
    case SourceKind::v4l2_pair:
      return v4l2_eye(config.left_device, config, options, true) + "  " +
             v4l2_eye(config.right_device, config, options, false);
    case SourceKind::v4l2_side_by_side: {
      std::string tail = options.output == PixelFormat::bgrx
                             ? output_tail(options, kConvert, kSideBySideSink)
                             : "videoconvert n-threads=2 ! " + output_tail(options, kConvert, kSideBySideSink);
      return "v4l2src name=src device=" + config.device + " ! " +
             raw_caps(2 * config.eye_width, config.eye_height, config.fps) + " ! " + tail;
    }
    case SourceKind::rtp_h264:
    case SourceKind::simulator:
      return rtp_h264(config, options);
  }
  return {};
}

}  // namespace detail

std::string pipeline_description(const lapsurgie::video::VideoSourceConfig& config, const SourceOptions& options) {
  return config.pipeline.empty() ? detail::default_pipeline(config, options) : config.pipeline;
}

}  // namespace lapsurgie::devices::video
