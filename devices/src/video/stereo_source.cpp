// make_stereo_source and the small public functions of stereo_source.hpp.
#include "lapsurgie/devices/video/stereo_source.hpp"

#include <gst/app/gstappsink.h>
#include <gst/gst.h>

#include <mutex>

#include "lapsurgie/devices/video/srtp_key.hpp"
#include "video/gst_handles.hpp"
#include "video/gst_stereo_source.hpp"
#include "video/pipeline_descriptions.hpp"

namespace lapsurgie::devices::video {

const char* to_string(SourceEventKind kind) {
  switch (kind) {
    case SourceEventKind::started: return "started";
    case SourceEventKind::streaming: return "streaming";
    case SourceEventKind::stalled: return "stalled";
    case SourceEventKind::lost: return "lost";
    case SourceEventKind::format_changed: return "format_changed";
  }
  return "unknown";
}

void ensure_gstreamer() {
  static std::once_flag once;
  std::call_once(once, [] { gst_init(nullptr, nullptr); });
}

namespace {

bool has_appsink(GstElement* pipeline, const char* name) {
  const detail::ElementPtr sink(gst_bin_get_by_name(GST_BIN(pipeline), name));
  return sink && GST_IS_APP_SINK(sink.get());
}

}  // namespace

Expected<std::unique_ptr<StereoSource>> make_stereo_source(const lapsurgie::video::VideoSourceConfig& config,
                                                           const SourceOptions& options) {
  ensure_gstreamer();
  if (config.stall_timeout <= 0.0 || config.restart_interval <= 0.0) {
    return Error{"video source: stall_timeout and restart_interval must be positive"};
  }
  const std::string description = pipeline_description(config, options);
  std::string error;
  const detail::ElementPtr pipeline = detail::parse_pipeline(description, error);
  if (!pipeline) return Error{error};
  const bool side_by_side = has_appsink(pipeline.get(), detail::kSideBySideSink);
  const bool pair = has_appsink(pipeline.get(), detail::kLeftSink) && has_appsink(pipeline.get(), detail::kRightSink);
  if (side_by_side == pair) {
    return Error{"pipeline \"" + description +
                 "\": needs either one appsink named \"sink\" (both eyes side by side) or two named \"left\" "
                 "and \"right\""};
  }
  const bool has_decoder = static_cast<bool>(detail::find_by_factory(GST_BIN(pipeline.get()), "srtpdec"));
  const bool has_udp = static_cast<bool>(detail::find_by_factory(GST_BIN(pipeline.get()), "udpsrc"));
  const bool rtp_kind = config.kind == lapsurgie::video::SourceKind::rtp_h264 ||
                        config.kind == lapsurgie::video::SourceKind::simulator;
  std::optional<SrtpKey> key;
  if (config.srtp && rtp_kind) {
    if (const std::string why = lapsurgie::video::find_srtp_violation(config); !why.empty()) {
      return Error{"video source: " + why};
    }
    if (!has_decoder || !has_udp) {
      return Error{"pipeline \"" + description + "\": srtp is on, so it needs a udpsrc and an srtpdec"};
    }
    auto loaded = load_srtp_key(config.srtp_key_file);
    if (!loaded) return Error{"video source: " + loaded.error().message};
    key = std::move(loaded).value();
  } else if (has_decoder) {
    return Error{"pipeline \"" + description + "\": has an srtpdec but srtp is off (no key for it)"};
  }
  return std::unique_ptr<StereoSource>(
      std::make_unique<detail::GstStereoSource>(config, options, description, side_by_side, std::move(key)));
}

}  // namespace lapsurgie::devices::video
