// RecordedVideo: a recording's Matroska file decoded on demand (pull-based:
// the pipeline decodes only as far as frame_at asks, two frames ahead at most).
#include "lapsurgie/devices/video/recorded_video.hpp"

#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <algorithm>
#include <cstring>
#include <system_error>

#include "lapsurgie/devices/video/stereo_source.hpp"
#include "video/gst_handles.hpp"

namespace lapsurgie::devices::video {

namespace {

using detail::BusPtr;
using detail::ElementPtr;
using detail::MessagePtr;
using detail::SamplePtr;

constexpr const char* kDescription =
    "filesrc name=file ! matroskademux ! h264parse ! avdec_h264 ! videoconvert ! video/x-raw,format=BGRx ! "
    "appsink name=sink sync=false max-buffers=2 drop=false enable-last-sample=false";
constexpr GstClockTime kPullTimeout = 10 * GST_SECOND;
/// Further ahead than this a seek is cheaper than decoding forward (the
/// sender puts a key frame every second).
constexpr std::int64_t kForwardDecodeLimitNs = 2'000'000'000;

std::int64_t pts_of(const SamplePtr& sample) {
  return static_cast<std::int64_t>(GST_BUFFER_PTS(gst_sample_get_buffer(sample.get())));
}

class GstRecordedVideo final : public RecordedVideo {
 public:
  GstRecordedVideo(std::string file, ElementPtr pipeline) : file_(std::move(file)), pipeline_(std::move(pipeline)) {
    sink_.reset(gst_bin_get_by_name(GST_BIN(pipeline_.get()), "sink"));
    bus_.reset(gst_element_get_bus(pipeline_.get()));
  }
  ~GstRecordedVideo() override { gst_element_set_state(pipeline_.get(), GST_STATE_NULL); }

  Expected<void> play() {
    // PAUSED first: a file the demuxer refuses fails here, at once.
    gst_element_set_state(pipeline_.get(), GST_STATE_PAUSED);
    if (gst_element_get_state(pipeline_.get(), nullptr, nullptr, kPullTimeout) != GST_STATE_CHANGE_SUCCESS ||
        gst_element_set_state(pipeline_.get(), GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE) {
      return Error{failure("could not be opened")};
    }
    SamplePtr first;
    if (auto pulled = pull(first); !pulled) return pulled;
    if (!first) return Error{"recorded video \"" + file_ + "\": holds no frame"};
    first_pts_ = pts_of(first);
    current_ = std::move(first);
    gint64 duration = 0;
    if (gst_element_query_duration(pipeline_.get(), GST_FORMAT_TIME, &duration) && duration > 0) duration_ = duration;
    return {};
  }

  Expected<DecodedImage> frame_at(std::int64_t pts_ns) override {
    if (pts_ns < first_pts_) {
      return Error{"recorded video \"" + file_ + "\": " + std::to_string(pts_ns) +
                   " ns is before its first frame (" + std::to_string(first_pts_) + " ns)"};
    }
    const std::int64_t current = pts_of(current_);
    if (pts_ns < current || pts_ns > current + kForwardDecodeLimitNs) {
      if (auto sought = seek_to(pts_ns); !sought) return sought.error();
    }
    while (true) {  // decode forward: the newest frame ≤ pts_ns
      if (!lookahead_) {
        if (at_end_) break;
        if (auto pulled = pull(lookahead_); !pulled) return pulled.error();
        if (!lookahead_) {
          at_end_ = true;
          break;
        }
      }
      if (pts_of(lookahead_) > pts_ns) break;
      current_ = std::move(lookahead_);
    }
    return image(current_);
  }

  [[nodiscard]] std::int64_t duration_ns() const override { return duration_; }

 private:
  // The next decoded frame; null at the end of the file.
  Expected<void> pull(SamplePtr& sample) {
    sample.reset(gst_app_sink_try_pull_sample(GST_APP_SINK(sink_.get()), kPullTimeout));
    if (sample || gst_app_sink_is_eos(GST_APP_SINK(sink_.get()))) return {};
    return Error{failure("gave no frame")};
  }

  // To the key frame at or before pts_ns (a flushing seek); from there frame_at
  // decodes forward. KEY_UNIT rather than ACCURATE: an accurate seek starts
  // the segment at pts_ns and so drops the very frame shown at pts_ns when
  // it began earlier.
  Expected<void> seek_to(std::int64_t pts_ns) {
    lookahead_.reset();
    at_end_ = false;
    const auto key_unit = static_cast<GstSeekFlags>(GST_SEEK_FLAG_FLUSH | GST_SEEK_FLAG_KEY_UNIT |
                                                    GST_SEEK_FLAG_SNAP_BEFORE);
    SamplePtr first;
    if (auto sought = seek_and_pull(key_unit, pts_ns, first); !sought) return sought;
    if (!first || pts_of(first) > pts_ns) {
      // The demuxer knows no key frame before pts_ns (the file's first one
      // is not in its index): from the start of the file.
      if (auto sought = seek_and_pull(GST_SEEK_FLAG_FLUSH, 0, first); !sought) return sought;
    }
    if (!first || pts_of(first) > pts_ns) {
      return Error{failure("found no frame at or before " + std::to_string(pts_ns) + " ns")};
    }
    current_ = std::move(first);
    return {};
  }

  Expected<void> seek_and_pull(GstSeekFlags flags, std::int64_t target, SamplePtr& first) {
    if (!gst_element_seek(pipeline_.get(), 1.0, GST_FORMAT_TIME, flags, GST_SEEK_TYPE_SET,
                          static_cast<gint64>(target), GST_SEEK_TYPE_NONE, -1)) {
      return Error{failure("could not seek to " + std::to_string(target) + " ns")};
    }
    return pull(first);
  }

  Expected<DecodedImage> image(const SamplePtr& sample) const {
    GstVideoInfo info;
    GstCaps* caps = gst_sample_get_caps(sample.get());
    if (caps == nullptr || !gst_video_info_from_caps(&info, caps)) {
      return Error{"recorded video \"" + file_ + "\": a frame without raw video caps"};
    }
    GstVideoFrame frame;
    if (!gst_video_frame_map(&frame, &info, gst_sample_get_buffer(sample.get()), GST_MAP_READ)) {
      return Error{"recorded video \"" + file_ + "\": a frame could not be mapped"};
    }
    DecodedImage decoded;
    decoded.width = GST_VIDEO_FRAME_WIDTH(&frame);
    decoded.height = GST_VIDEO_FRAME_HEIGHT(&frame);
    decoded.stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0);
    decoded.pts_ns = pts_of(sample);
    const auto* data = static_cast<const std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame, 0));
    decoded.bgrx.assign(data, data + static_cast<std::size_t>(decoded.stride) * static_cast<std::size_t>(decoded.height));
    gst_video_frame_unmap(&frame);
    return decoded;
  }

  // "recorded video "F": <what>: <GStreamer's error>".
  std::string failure(const std::string& what) const {
    std::string text = "recorded video \"" + file_ + "\": " + what;
    if (const MessagePtr message{gst_bus_pop_filtered(bus_.get(), GST_MESSAGE_ERROR)}) {
      text += ": " + detail::describe_bus_message(message.get());
    }
    return text;
  }

  const std::string file_;
  ElementPtr pipeline_;
  ElementPtr sink_;
  BusPtr bus_;
  SamplePtr current_;    ///< the frame last shown (pts ≤ the last time asked)
  SamplePtr lookahead_;  ///< decoded, not yet due
  bool at_end_ = false;
  std::int64_t first_pts_ = 0;
  std::int64_t duration_ = 0;
};

}  // namespace

Expected<std::unique_ptr<RecordedVideo>> RecordedVideo::open(const std::filesystem::path& file) {
  ensure_gstreamer();
  std::error_code error_code;
  if (!std::filesystem::is_regular_file(file, error_code)) {
    return Error{"recorded video \"" + file.string() + "\": no such file"};
  }
  std::string error;
  ElementPtr pipeline = detail::parse_pipeline(kDescription, error);
  if (!pipeline) return Error{"recorded video \"" + file.string() + "\": " + error};
  const ElementPtr source(gst_bin_get_by_name(GST_BIN(pipeline.get()), "file"));
  g_object_set(source.get(), "location", file.c_str(), nullptr);
  auto video = std::make_unique<GstRecordedVideo>(file.string(), std::move(pipeline));
  if (auto played = video->play(); !played) return played.error();
  return std::unique_ptr<RecordedVideo>(std::move(video));
}

}  // namespace lapsurgie::devices::video
