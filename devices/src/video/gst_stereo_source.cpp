#include "video/gst_stereo_source.hpp"

#include <algorithm>
#include <chrono>

#include "lapsurgie/devices/internal_error.hpp"
#include "video/pipeline_descriptions.hpp"
#include "video/streaming_handover.hpp"

namespace lapsurgie::devices::video::detail {

namespace {

std::int64_t seconds_to_ns(double seconds) { return static_cast<std::int64_t>(seconds * 1e9); }

// Posts an error on the bus from a streaming thread: the supervisor treats
// it like any element's error (lost, restart).
void post_error(GstElement* element, const std::string& text) {
  GError* error = g_error_new_literal(GST_STREAM_ERROR, GST_STREAM_ERROR_FORMAT, text.c_str());
  gst_element_post_message(element, gst_message_new_error(GST_OBJECT(element), error, nullptr));
  g_error_free(error);
}

// Both eyes of one frame, kept alive together.
struct MappedPair {
  std::unique_ptr<MappedSample> left, right;
};

}  // namespace

GstStereoSource::GstStereoSource(lapsurgie::video::VideoSourceConfig config, SourceOptions options,
                                 std::string description, bool side_by_side, std::optional<SrtpKey> srtp_key)
    : config_(std::move(config)),
      options_(options),
      description_(std::move(description)),
      side_by_side_(side_by_side),
      srtp_key_(std::move(srtp_key)),
      health_(seconds_to_ns(config_.stall_timeout)) {
  sink_contexts_[0] = {this, SinkRole::side_by_side};
  sink_contexts_[1] = {this, SinkRole::left};
  sink_contexts_[2] = {this, SinkRole::right};
  std::string error;
  if (const ElementPtr pipeline = parse_pipeline(description_, error)) {
    const ElementPtr tee(gst_bin_get_by_name(GST_BIN(pipeline.get()), kH264Tee));
    recordable_ = tee != nullptr;
  }
}

GstStereoSource::~GstStereoSource() { stop(); }

Expected<bool> GstStereoSource::start(SourceCallbacks callbacks) {
  {
    const std::lock_guard lock(control_mutex_);
    if (supervisor_.joinable()) return Error{"video source already started: " + description_};
    stopping_ = false;
  }
  // The description was checked when the source was made; check again that
  // it builds now (plugins can go away), so that start() names the fault.
  std::string error;
  if (!parse_pipeline(description_, error)) return Error{error};
  callbacks_ = std::move(callbacks);
  health_.enable(callbacks_.on_event);
  supervisor_ = std::thread([this] {
    // An exception leaving the thread would be std::terminate: report it,
    // end the pipeline and say the source is lost.
    if (run_guarded("video supervisor", [this] { supervise(); })) return;
    run_guarded("video supervisor teardown", [this] {
      delivering_ = false;
      teardown();
      health_.on_lost(monotonic_ns(), "internal error in the video supervisor: " + description_);
    });
  });
  return true;
}

void GstStereoSource::stop() {
  {
    const std::lock_guard lock(control_mutex_);
    if (!supervisor_.joinable()) return;
    stopping_ = true;
    if (bus_ != nullptr) {
      gst_bus_post(bus_, gst_message_new_application(nullptr, gst_structure_new_empty("lapsurgie-stop")));
    }
  }
  control_changed_.notify_all();
  supervisor_.join();  // tears the pipeline down: its streaming threads have ended
  health_.disable();
  {
    // The supervisor ended the file at teardown.
    const std::lock_guard recording(recording_mutex_);
    recording_base_.clear();
    set_recording_file({});
  }
  const std::lock_guard lock(pair_mutex_);
  pending_left_.reset();
  pending_right_.reset();
}

SourceCounters GstStereoSource::counters() const {
  SourceCounters counters;
  health_.fill(counters);
  counters.rtp_packets = rtp_packets_.load();
  counters.frames_replaced = frames_replaced_.load();
  counters.srtp = srtp_key_.has_value();
  // Read passed first: a packet counted in between is never "rejected".
  const std::uint64_t passed = srtp_passed_.load();
  const std::uint64_t received = srtp_received_.load();
  counters.srtp_rejected_packets = received > passed ? received - passed : 0;
  return counters;
}

void GstStereoSource::supervise() {
  bool first_attempt = true;
  while (true) {
    if (!first_attempt) {
      std::unique_lock lock(control_mutex_);
      const auto interval = std::chrono::nanoseconds(seconds_to_ns(config_.restart_interval));
      if (control_changed_.wait_for(lock, interval, [this] { return stopping_; })) break;
      lock.unlock();
      health_.on_restart();
    }
    first_attempt = false;
    std::string error;
    if (!build_and_play(error)) {
      if (!error.empty()) health_.on_lost(monotonic_ns(), error);
      teardown();
      if (error.empty()) break;  // stopping
      continue;
    }
    const std::string loss = watch_bus();
    delivering_ = false;
    if (!loss.empty()) health_.on_lost(monotonic_ns(), loss);
    teardown();
    if (loss.empty()) break;
  }
}

bool GstStereoSource::connect_sink(GstElement* pipeline, const char* name, SinkContext& context,
                                   std::string& error) {
  const ElementPtr sink(gst_bin_get_by_name(GST_BIN(pipeline), name));
  if (!sink || !GST_IS_APP_SINK(sink.get())) {
    error = std::string("pipeline \"") + description_ + "\": no appsink named \"" + name + "\"";
    return false;
  }
  // Whatever a custom description says: never wait for a clock, never queue.
  g_object_set(sink.get(), "sync", FALSE, "max-buffers", 1U, "drop", TRUE, "enable-last-sample", FALSE, nullptr);
  GstAppSinkCallbacks callbacks{};
  callbacks.new_sample = &GstStereoSource::on_new_sample;
  gst_app_sink_set_callbacks(GST_APP_SINK(sink.get()), &callbacks, &context, nullptr);
  return true;
}

bool GstStereoSource::build_and_play(std::string& error) {
  auto running = std::make_unique<Running>();
  running->pipeline = parse_pipeline(description_, error);
  if (!running->pipeline) return false;
  GstElement* pipeline = running->pipeline.get();
  if (side_by_side_) {
    if (!connect_sink(pipeline, kSideBySideSink, sink_contexts_[0], error)) return false;
  } else if (!connect_sink(pipeline, kLeftSink, sink_contexts_[1], error) ||
             !connect_sink(pipeline, kRightSink, sink_contexts_[2], error)) {
    return false;
  }
  if (const ElementPtr udp = find_by_factory(GST_BIN(pipeline), "udpsrc")) {
    running->arrivals.attach(udp.get(), &rtp_packets_);
    running->has_arrivals = true;
    const ElementPtr decoder = find_by_factory(GST_BIN(pipeline), "srtpdec");
    if (srtp_key_ && decoder) {
      running->srtp.attach(udp.get(), decoder.get(), *srtp_key_, &srtp_received_, &srtp_passed_);
    }
  }
  if (const ElementPtr left_source{gst_bin_get_by_name(GST_BIN(pipeline), kLeftTestSource)}) {
    GstElementFactory* factory = gst_element_get_factory(left_source.get());
    if (factory != nullptr && g_strcmp0(GST_OBJECT_NAME(factory), "videotestsrc") == 0) {
      running->stamper.attach(left_source.get());
    }
  }
  if (options_.output == PixelFormat::bgrx) {
    const ElementPtr converter{gst_bin_get_by_name(GST_BIN(pipeline), side_by_side_ ? kConvert : kLeftConvert)};
    if (converter) {
      running->stamps.attach(converter.get(), side_by_side_ ? 2 : 1);
      running->has_stamp_reader = true;
    }
  }
  lower_streaming_thread_priority(pipeline);
  running->bus.reset(gst_element_get_bus(pipeline));
  {
    const std::lock_guard lock(control_mutex_);
    running_ = std::move(running);
    if (stopping_) return false;  // error stays empty
    bus_ = running_->bus.get();
  }
  const std::string recording_note = join_recording(pipeline);
  for (const SinkContext& context : sink_contexts_) publish_to_streaming_threads(&context);
  // PAUSED first: a live source opens its device here but sends nothing, so
  // an absent device fails before `started`, and `started` precedes frames.
  auto fail_with_bus_error = [&](const char* what) {
    const MessagePtr message(gst_bus_pop_filtered(bus_, GST_MESSAGE_ERROR));
    error = message ? describe_bus_message(message.get()) : std::string(what);
    return false;
  };
  if (gst_element_set_state(pipeline, GST_STATE_PAUSED) == GST_STATE_CHANGE_FAILURE) {
    return fail_with_bus_error("the pipeline could not be paused");
  }
  health_.on_started(monotonic_ns(), "playing: " + description_ + recording_note);
  delivering_ = true;
  if (gst_element_set_state(pipeline, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE) {
    delivering_ = false;
    return fail_with_bus_error("the pipeline could not be played");
  }
  return true;
}

std::string GstStereoSource::watch_bus() {
  const auto wanted = static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_EOS | GST_MESSAGE_APPLICATION);
  std::int64_t wait_ns = health_.check_stall(monotonic_ns());
  while (true) {
    {
      const std::lock_guard lock(control_mutex_);
      if (stopping_) return {};
    }
    // The bus wakes us for an error, EOS or stop(); otherwise at the stall deadline.
    const MessagePtr message(gst_bus_timed_pop_filtered(bus_, static_cast<GstClockTime>(std::max<std::int64_t>(wait_ns, 1'000'000)), wanted));
    if (message && GST_MESSAGE_TYPE(message.get()) != GST_MESSAGE_APPLICATION &&
        !absorb_recording_error(message.get())) {
      return describe_bus_message(message.get());
    }
    wait_ns = health_.check_stall(monotonic_ns());
  }
}

void GstStereoSource::teardown() {
  leave_recording();
  // NULL first: it joins the streaming threads, which read running_.
  if (running_ && running_->pipeline) gst_element_set_state(running_->pipeline.get(), GST_STATE_NULL);
  std::unique_ptr<Running> running;
  {
    const std::lock_guard lock(control_mutex_);
    running = std::move(running_);
    bus_ = nullptr;
  }
  const std::lock_guard lock(pair_mutex_);
  pending_left_.reset();  // the next pipeline's eyes pair among themselves
  pending_right_.reset();
}

GstFlowReturn GstStereoSource::on_new_sample(GstAppSink* sink, gpointer context) {
  receive_on_streaming_thread(context);
  auto* sink_context = static_cast<SinkContext*>(context);
  try {
    return sink_context->source->take_sample(sink, sink_context->role);
  } catch (...) {
    // The owner's on_frame (or our mapping) threw on GStreamer's streaming
    // thread: report it, and fail the pipeline so that it is rebuilt.
    report_current_exception("video appsink callback", sink_context->source->description_.c_str());
    return GST_FLOW_ERROR;
  }
}

GstFlowReturn GstStereoSource::take_sample(GstAppSink* sink, SinkRole role) {
  GstSample* sample = gst_app_sink_pull_sample(sink);
  if (sample == nullptr) return GST_FLOW_EOS;
  // Running time: what matroskamux writes for the same buffer (h264_recorder.hpp).
  std::int64_t pts_ns = -1;
  if (GstBuffer* buffer = gst_sample_get_buffer(sample); buffer != nullptr && GST_BUFFER_PTS_IS_VALID(buffer)) {
    const GstSegment* segment = gst_sample_get_segment(sample);
    const GstClockTime running = segment != nullptr && segment->format == GST_FORMAT_TIME
                                     ? gst_segment_to_running_time(segment, GST_FORMAT_TIME, GST_BUFFER_PTS(buffer))
                                     : GST_BUFFER_PTS(buffer);
    if (GST_CLOCK_TIME_IS_VALID(running)) pts_ns = static_cast<std::int64_t>(running);
  }
  std::string error;
  std::unique_ptr<MappedSample> mapped = MappedSample::map(sample, error);
  if (!mapped) {
    post_error(GST_ELEMENT(sink), error);
    return GST_FLOW_ERROR;
  }
  if (!delivering_) return GST_FLOW_OK;
  if (side_by_side_ && mapped->pixel_format() == PixelFormat::i420 && mapped->format().width % 4 != 0) {
    post_error(GST_ELEMENT(sink), "a side-by-side I420 image needs a width that is a multiple of 4, got " +
                                      to_string(mapped->format()));
    return GST_FLOW_ERROR;
  }
  if (role == SinkRole::side_by_side) {
    deliver_side_by_side(std::move(mapped), pts_ns);
  } else {
    deliver_pair(std::move(mapped), role, pts_ns);
  }
  return GST_FLOW_OK;
}

void GstStereoSource::finish_frame(StereoFrame& frame, const MappedSample& left, const StreamFormat& format) {
  const GstClockTime pts = left.pts();
  if (frame.format == PixelFormat::i420) {
    frame.stamp = read_left_stamp(frame.left_i420);
  } else if (running_ && running_->has_stamp_reader) {
    frame.stamp = running_->stamps.stamp_for(pts);
  }
  if (running_ && running_->has_arrivals) frame.first_packet_steady_ns = running_->arrivals.first_arrival_for(pts);
  // A frame that says it is older than the stall timeout (a backlog after a
  // network stall, a loaded machine) is not live: drop it, let the stall show.
  if (frame.stamp && frame.stamp->capture_ns > 0 && health_.reject_stale(realtime_ns() - frame.stamp->capture_ns)) {
    return;
  }
  frame.sequence = sequence_++;
  frame.delivered_steady_ns = monotonic_ns();
  health_.on_frame(frame.delivered_steady_ns, format);
  if (callbacks_.on_frame) callbacks_.on_frame(frame);
}

void GstStereoSource::deliver_side_by_side(std::unique_ptr<MappedSample> mapped, std::int64_t pts_ns) {
  const std::lock_guard lock(pair_mutex_);
  const StreamFormat format = mapped->format();
  const int eye_width = format.width / 2;
  StereoFrame frame;
  frame.pts_ns = pts_ns;
  frame.format = mapped->pixel_format();
  if (frame.format == PixelFormat::i420) {
    frame.left_i420 = mapped->i420(0, eye_width);
    frame.right_i420 = mapped->i420(eye_width, eye_width);
  } else {
    frame.left_packed = mapped->packed(0, eye_width);
    frame.right_packed = mapped->packed(eye_width, eye_width);
  }
  const MappedSample& left = *mapped;
  frame.storage = std::shared_ptr<const MappedSample>(std::move(mapped));
  finish_frame(frame, left, format);
}

void GstStereoSource::deliver_pair(std::unique_ptr<MappedSample> mapped, SinkRole role, std::int64_t pts_ns) {
  const std::lock_guard lock(pair_mutex_);
  std::unique_ptr<MappedSample>& slot = role == SinkRole::left ? pending_left_ : pending_right_;
  if (slot) frames_replaced_.fetch_add(1);  // its partner has not come yet: the newest wins
  slot = std::move(mapped);
  if (role == SinkRole::left) pending_left_pts_ns_ = pts_ns;
  if (!pending_left_ || !pending_right_) return;
  auto pair = std::make_shared<MappedPair>(MappedPair{std::move(pending_left_), std::move(pending_right_)});
  const StreamFormat format = pair->left->format();
  StereoFrame frame;
  frame.pts_ns = pending_left_pts_ns_;
  frame.format = pair->left->pixel_format();
  if (frame.format == PixelFormat::i420) {
    frame.left_i420 = pair->left->i420(0, format.width);
    frame.right_i420 = pair->right->i420(0, pair->right->format().width);
  } else {
    frame.left_packed = pair->left->packed(0, format.width);
    frame.right_packed = pair->right->packed(0, pair->right->format().width);
  }
  const MappedSample& left = *pair->left;
  frame.storage = std::shared_ptr<const MappedPair>(std::move(pair));
  finish_frame(frame, left, format);
}

}  // namespace lapsurgie::devices::video::detail
