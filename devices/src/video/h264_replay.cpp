// replay_h264_over_rtp: the file's access units are read once into memory
// (filesrc → h264parse → appsink), then sent in a loop, each re-timed to
// n / fps, through appsrc → rtph264pay → udpsink sync=true: the sink's clock
// wait paces the stream in real time, so reading the file never delays it.
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/gst.h>

#include <cmath>
#include <vector>

#include "lapsurgie/devices/video/h264_sender.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"
#include "video/gst_handles.hpp"
#include "video/h264_encoding.hpp"

namespace lapsurgie::devices::video {

namespace {

struct AccessUnits {
  std::vector<detail::SamplePtr> samples;
  std::string error;
};

AccessUnits read_access_units(const std::filesystem::path& file) {
  AccessUnits units;
  const std::string description =
      "filesrc name=file ! h264parse ! video/x-h264,stream-format=byte-stream,alignment=au ! "
      "appsink name=sink sync=false";
  const detail::ElementPtr pipeline = detail::parse_pipeline(description, units.error);
  if (!pipeline) return units;
  const detail::ElementPtr source(gst_bin_get_by_name(GST_BIN(pipeline.get()), "file"));
  g_object_set(source.get(), "location", file.c_str(), nullptr);
  const detail::ElementPtr sink(gst_bin_get_by_name(GST_BIN(pipeline.get()), "sink"));
  if (gst_element_set_state(pipeline.get(), GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE) {
    // pull_sample returns null at EOS or on an error.
    while (GstSample* sample = gst_app_sink_pull_sample(GST_APP_SINK(sink.get()))) {
      units.samples.emplace_back(sample);
    }
  }
  const detail::BusPtr bus(gst_element_get_bus(pipeline.get()));
  if (const detail::MessagePtr message{gst_bus_pop_filtered(bus.get(), GST_MESSAGE_ERROR)}) {
    units.error = "replay of " + file.string() + ": " + detail::describe_bus_message(message.get());
  } else if (units.samples.empty()) {
    units.error = "replay of " + file.string() + ": no H.264 frames in it";
  }
  gst_element_set_state(pipeline.get(), GST_STATE_NULL);
  return units;
}

}  // namespace

Expected<std::uint64_t> replay_h264_over_rtp(const ReplayOptions& options) {
  ensure_gstreamer();
  if (options.fps <= 0.0 || options.seconds <= 0.0) return Error{"replay: fps and seconds must be positive"};
  AccessUnits units = read_access_units(options.file);
  if (!units.error.empty()) return Error{units.error};

  const std::string description =
      "appsrc name=src format=time is-live=false block=true max-buffers=2 ! " +
      detail::rtp_h264_sender(options.host, options.port, true);
  std::string error;
  const detail::ElementPtr pipeline = detail::parse_pipeline(description, error);
  if (!pipeline) return Error{"replay: " + error};
  const detail::ElementPtr source(gst_bin_get_by_name(GST_BIN(pipeline.get()), "src"));
  g_object_set(source.get(), "caps", gst_sample_get_caps(units.samples.front().get()), nullptr);
  const detail::BusPtr bus(gst_element_get_bus(pipeline.get()));
  if (gst_element_set_state(pipeline.get(), GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE) {
    const detail::MessagePtr message(gst_bus_pop_filtered(bus.get(), GST_MESSAGE_ERROR));
    gst_element_set_state(pipeline.get(), GST_STATE_NULL);
    return Error{"replay could not start \"" + description + "\"" +
                 (message ? ": " + detail::describe_bus_message(message.get()) : std::string())};
  }
  int fps_n = 0;
  int fps_d = 1;
  gst_util_double_to_fraction(options.fps, &fps_n, &fps_d);
  const auto frames = static_cast<std::uint64_t>(std::llround(options.seconds * options.fps));
  std::uint64_t sent = 0;
  for (; sent < frames; ++sent) {
    GstBuffer* unit = gst_buffer_copy(gst_sample_get_buffer(units.samples[sent % units.samples.size()].get()));
    GST_BUFFER_PTS(unit) = gst_util_uint64_scale(sent, GST_SECOND * static_cast<guint64>(fps_d),
                                                 static_cast<guint64>(fps_n));
    GST_BUFFER_DTS(unit) = GST_BUFFER_PTS(unit);
    GST_BUFFER_DURATION(unit) = gst_util_uint64_scale(GST_SECOND, static_cast<guint64>(fps_d),
                                                      static_cast<guint64>(fps_n));
    if (gst_app_src_push_buffer(GST_APP_SRC(source.get()), unit) != GST_FLOW_OK) break;  // flushing: an error
  }
  gst_app_src_end_of_stream(GST_APP_SRC(source.get()));
  const detail::MessagePtr message(gst_bus_timed_pop_filtered(
      bus.get(), GST_CLOCK_TIME_NONE, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR)));
  gst_element_set_state(pipeline.get(), GST_STATE_NULL);
  if (message && GST_MESSAGE_TYPE(message.get()) == GST_MESSAGE_ERROR) {
    return Error{"replay of " + options.file.string() + " stopped after " + std::to_string(sent) +
                 " frames: " + detail::describe_bus_message(message.get())};
  }
  return sent;
}

}  // namespace lapsurgie::devices::video
