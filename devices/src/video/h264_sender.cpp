#include "lapsurgie/devices/video/h264_sender.hpp"

#include <gst/app/gstappsrc.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <optional>
#include <thread>

#include "lapsurgie/devices/video/srtp_key.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"
#include "video/gst_handles.hpp"
#include "video/h264_encoding.hpp"
#include "video/srtp_session.hpp"

namespace lapsurgie::devices::video {

namespace detail {

std::string h264_encoder(const H264SenderOptions& options, const std::string& more_caps) {
  // zerolatency: no lookahead, no B-frames, sliced threads (one slice per
  // thread: a frame is encoded and decoded in parallel, never delayed).
  const unsigned threads = std::clamp(std::thread::hardware_concurrency(), 1U, 4U);
  const long key_interval = std::max(1L, std::lround(options.fps));
  return "x264enc tune=zerolatency speed-preset=ultrafast bitrate=" + std::to_string(options.bitrate_kbps) +
         " key-int-max=" + std::to_string(key_interval) + " bframes=0 threads=" + std::to_string(threads) +
         " ! video/x-h264,profile=constrained-baseline" + more_caps;
}

std::string rtp_h264_sender(const std::string& host, int port, bool sync_to_clock, bool srtp) {
  return std::string("rtph264pay config-interval=-1 pt=96 mtu=1400 ! ") +
         (srtp ? std::string("srtpenc name=") + kSrtpEncoder + " ! " : std::string()) + "udpsink name=udp host=" + host +
         " port=" + std::to_string(port) + (sync_to_clock ? " sync=true" : " sync=false") + " async=false";
}

}  // namespace detail

struct H264Sender::Impl {
  H264SenderOptions options;
  detail::ElementPtr pipeline;
  detail::ElementPtr source;
  detail::BusPtr bus;
  GstVideoInfo info{};
  GstClockTime frame_duration = 0;
  bool finished = false;
  std::atomic<std::uint64_t> pushed{0};
  std::atomic<std::uint64_t> dropped{0};
  std::mutex error_mutex;
  std::string error;

  /// An error the pipeline posted, if any (kept once seen).
  std::string pipeline_error() {
    const std::lock_guard lock(error_mutex);
    if (error.empty()) {
      if (const detail::MessagePtr message{gst_bus_pop_filtered(bus.get(), GST_MESSAGE_ERROR)}) {
        error = detail::describe_bus_message(message.get());
      }
    }
    return error;
  }
};

H264Sender::H264Sender(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

H264Sender::~H264Sender() {
  if (!impl_->finished && !impl_->options.file.empty()) finish();  // complete the file
  gst_element_set_state(impl_->pipeline.get(), GST_STATE_NULL);
}

Expected<std::unique_ptr<H264Sender>> H264Sender::create(const H264SenderOptions& options) {
  ensure_gstreamer();
  if (options.width <= 0 || options.height <= 0 || options.width % 2 != 0 || options.height % 2 != 0 ||
      options.fps <= 0.0 || options.bitrate_kbps <= 0) {
    return Error{"H.264 sender: width and height must be even and positive, fps and bitrate positive"};
  }
  const bool to_file = !options.file.empty();
  const bool srtp = !options.srtp_key_file.empty();
  if (to_file && srtp) return Error{"H.264 sender: SRTP is for the UDP stream, not a file"};
  std::optional<SrtpKey> key;
  if (srtp) {
    auto loaded = load_srtp_key(options.srtp_key_file);
    if (!loaded) return Error{"H.264 sender: " + loaded.error().message};
    key = std::move(loaded).value();
  }
  // File output is not live: push() waits for the encoder instead of dropping.
  const std::string description =
      std::string("appsrc name=src format=time ") +
      (to_file ? "is-live=false block=true" : "is-live=true do-timestamp=true block=false") + " ! " +
      detail::h264_encoder(options, to_file ? ",stream-format=byte-stream,alignment=au" : "") + " ! " +
      (to_file ? "filesink name=file" : detail::rtp_h264_sender(options.host, options.port, false, srtp));
  std::string error;
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->pipeline = detail::parse_pipeline(description, error);
  if (!impl->pipeline) return Error{"H.264 sender: " + error};
  GstElement* pipeline = impl->pipeline.get();
  impl->source.reset(gst_bin_get_by_name(GST_BIN(pipeline), "src"));
  if (key) {
    const detail::ElementPtr encoder(gst_bin_get_by_name(GST_BIN(pipeline), detail::kSrtpEncoder));
    detail::configure_srtp_encoder(encoder.get(), *key);
    key->bytes.fill(0);
  }
  if (to_file) {
    const detail::ElementPtr file(gst_bin_get_by_name(GST_BIN(pipeline), "file"));
    g_object_set(file.get(), "location", options.file.c_str(), nullptr);
  }
  gst_video_info_set_format(&impl->info, GST_VIDEO_FORMAT_I420, static_cast<guint>(options.width),
                            static_cast<guint>(options.height));
  gst_util_double_to_fraction(options.fps, &impl->info.fps_n, &impl->info.fps_d);
  impl->frame_duration = gst_util_uint64_scale_int(GST_SECOND, impl->info.fps_d, impl->info.fps_n);
  GstCaps* caps = gst_video_info_to_caps(&impl->info);
  // Room for one frame waiting while the encoder works on the one before.
  g_object_set(impl->source.get(), "caps", caps, "max-bytes", static_cast<guint64>(impl->info.size),
               "max-buffers", static_cast<guint64>(to_file ? 2 : 1), nullptr);
  gst_caps_unref(caps);
  detail::lower_streaming_thread_priority(pipeline);
  impl->bus.reset(gst_element_get_bus(pipeline));
  if (gst_element_set_state(pipeline, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE) {
    const std::string reason = impl->pipeline_error();
    gst_element_set_state(pipeline, GST_STATE_NULL);
    return Error{"H.264 sender could not start \"" + description + "\": " +
                 (reason.empty() ? std::string("state change failed") : reason)};
  }
  return std::unique_ptr<H264Sender>(new H264Sender(std::move(impl)));
}

bool H264Sender::push(const lapsurgie::video::ConstI420View& image, std::int64_t capture_ns) {
  Impl& impl = *impl_;
  if (impl.finished || !impl.pipeline_error().empty()) return false;
  if (image.width != GST_VIDEO_INFO_WIDTH(&impl.info) || image.height != GST_VIDEO_INFO_HEIGHT(&impl.info)) {
    const std::lock_guard lock(impl.error_mutex);
    impl.error = "H.264 sender: pushed a " + std::to_string(image.width) + "×" + std::to_string(image.height) +
                 " image into a " + std::to_string(GST_VIDEO_INFO_WIDTH(&impl.info)) + "×" +
                 std::to_string(GST_VIDEO_INFO_HEIGHT(&impl.info)) + " stream";
    return false;
  }
  auto* source = GST_APP_SRC(impl.source.get());
  if (impl.options.file.empty() && gst_app_src_get_current_level_buffers(source) > 0) {
    impl.dropped.fetch_add(1);  // the encoder has not taken the previous frame yet
    return false;
  }
  GstBuffer* buffer = gst_buffer_new_allocate(nullptr, impl.info.size, nullptr);
  GstMapInfo map;
  gst_buffer_map(buffer, &map, GST_MAP_WRITE);
  const std::uint8_t* planes[3] = {image.y, image.u, image.v};
  const int strides[3] = {image.y_stride, image.u_stride, image.v_stride};
  for (int plane = 0; plane < 3; ++plane) {
    const int rows = plane == 0 ? image.height : image.height / 2;
    const auto row_bytes = static_cast<std::size_t>(plane == 0 ? image.width : image.width / 2);
    std::uint8_t* destination = map.data + GST_VIDEO_INFO_PLANE_OFFSET(&impl.info, plane);
    const int destination_stride = GST_VIDEO_INFO_PLANE_STRIDE(&impl.info, plane);
    for (int row = 0; row < rows; ++row) {
      std::memcpy(destination + static_cast<std::ptrdiff_t>(row) * destination_stride,
                  planes[plane] + static_cast<std::ptrdiff_t>(row) * strides[plane], row_bytes);
    }
  }
  gst_buffer_unmap(buffer, &map);
  GST_BUFFER_DURATION(buffer) = impl.frame_duration;
  if (!impl.options.file.empty()) {
    // A file has its own time line: frame n at n / fps.
    GST_BUFFER_PTS(buffer) = impl.pushed.load() * impl.frame_duration;
  }
  (void)capture_ns;  // the capture time travels in the image's stamp strip; do-timestamp gives the PTS
  if (gst_app_src_push_buffer(source, buffer) != GST_FLOW_OK) return false;
  impl.pushed.fetch_add(1);
  return true;
}

void H264Sender::finish() {
  Impl& impl = *impl_;
  if (impl.finished) return;
  impl.finished = true;
  gst_app_src_end_of_stream(GST_APP_SRC(impl.source.get()));
  const detail::MessagePtr message(gst_bus_timed_pop_filtered(
      impl.bus.get(), 30 * GST_SECOND, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR)));
  if (message && GST_MESSAGE_TYPE(message.get()) == GST_MESSAGE_ERROR) {
    const std::lock_guard lock(impl.error_mutex);
    impl.error = detail::describe_bus_message(message.get());
  }
  gst_element_set_state(impl.pipeline.get(), GST_STATE_NULL);
}

SenderCounters H264Sender::counters() const { return {impl_->pushed.load(), impl_->dropped.load()}; }

std::string H264Sender::error() const {
  return impl_->pipeline_error();
}

}  // namespace lapsurgie::devices::video
