#include "video/stream_probes.hpp"

#include <gst/rtp/gstrtpbuffer.h>

#include "lapsurgie/devices/internal_error.hpp"
#include "video/gst_handles.hpp"
#include "video/mapped_sample.hpp"
#include "video/streaming_handover.hpp"

namespace lapsurgie::devices::video::detail {

namespace {

void add_buffer_probe(GstElement* element, const char* pad_name, GstPadProbeCallback callback, gpointer self) {
  const PadPtr pad(gst_element_get_static_pad(element, pad_name));
  if (pad) gst_pad_add_probe(pad.get(), GST_PAD_PROBE_TYPE_BUFFER, callback, self, nullptr);
}

}  // namespace

void RtpArrivalProbe::attach(GstElement* udp_source, std::atomic<std::uint64_t>* packets) {
  packets_ = packets;
  publish_to_streaming_threads(this);
  add_buffer_probe(udp_source, "src", &RtpArrivalProbe::on_buffer, this);
}

GstPadProbeReturn RtpArrivalProbe::on_buffer(GstPad* /*pad*/, GstPadProbeInfo* info, gpointer self) {
  receive_on_streaming_thread(self);
  run_guarded("video RTP arrival probe", [&] { static_cast<RtpArrivalProbe*>(self)->note(GST_PAD_PROBE_INFO_BUFFER(info)); });
  return GST_PAD_PROBE_OK;
}

void RtpArrivalProbe::note(GstBuffer* packet) {
  // The probe runs right after udpsrc received the packet, in its thread.
  const std::int64_t arrival_ns = monotonic_ns();
  GstRTPBuffer rtp = GST_RTP_BUFFER_INIT;
  if (!gst_rtp_buffer_map(packet, GST_MAP_READ, &rtp)) return;  // not RTP: the depayloader will say so
  const std::uint32_t rtp_time = gst_rtp_buffer_get_timestamp(&rtp);
  gst_rtp_buffer_unmap(&rtp);
  packets_->fetch_add(1);
  const std::lock_guard lock(mutex_);
  if (!current_rtp_time_ || *current_rtp_time_ != rtp_time) {
    current_rtp_time_ = rtp_time;
    current_first_arrival_ns_ = arrival_ns;
  }
  ring_[next_] = Entry{GST_BUFFER_PTS(packet), current_first_arrival_ns_};
  next_ = (next_ + 1) % kEntries;
}

std::int64_t RtpArrivalProbe::first_arrival_for(GstClockTime pts) const {
  if (!GST_CLOCK_TIME_IS_VALID(pts)) return 0;
  const std::lock_guard lock(mutex_);
  for (std::size_t back = 1; back <= kEntries; ++back) {  // newest first: the frame just decoded
    const Entry& entry = ring_[(next_ + kEntries - back) % kEntries];
    if (entry.pts == pts) return entry.first_arrival_ns;
  }
  return 0;
}

void StampReaderProbe::attach(GstElement* converter, int left_width_divisor) {
  left_width_divisor_ = left_width_divisor;
  publish_to_streaming_threads(this);
  add_buffer_probe(converter, "sink", &StampReaderProbe::on_buffer, this);
}

GstPadProbeReturn StampReaderProbe::on_buffer(GstPad* pad, GstPadProbeInfo* info, gpointer self) {
  receive_on_streaming_thread(self);
  // A probe is GStreamer's streaming thread calling in: nothing may escape.
  run_guarded("video stamp reader probe", [&] { read(pad, info, self); });
  return GST_PAD_PROBE_OK;
}

void StampReaderProbe::read(GstPad* pad, GstPadProbeInfo* info, gpointer self) {
  auto* reader = static_cast<StampReaderProbe*>(self);
  GstBuffer* buffer = GST_PAD_PROBE_INFO_BUFFER(info);
  GstCaps* caps = gst_pad_get_current_caps(pad);
  std::optional<lapsurgie::video::FrameStamp> stamp;
  with_i420_buffer(caps, buffer, GST_MAP_READ, [&](const lapsurgie::video::I420View& image) {
    const int left_width = (image.width / reader->left_width_divisor_) & ~1;
    stamp = read_left_stamp(lapsurgie::video::ConstI420View(image).columns(0, left_width));
  });
  if (caps != nullptr) gst_caps_unref(caps);
  const std::lock_guard lock(reader->mutex_);
  reader->ring_[reader->next_] = Entry{GST_BUFFER_PTS(buffer), stamp};
  reader->next_ = (reader->next_ + 1) % kEntries;
}

std::optional<lapsurgie::video::FrameStamp> StampReaderProbe::stamp_for(GstClockTime pts) const {
  const std::lock_guard lock(mutex_);
  for (const Entry& entry : ring_) {
    if (entry.pts == pts && GST_CLOCK_TIME_IS_VALID(pts)) return entry.stamp;
  }
  return std::nullopt;
}

void TestPatternStamper::attach(GstElement* test_source) {
  publish_to_streaming_threads(this);
  add_buffer_probe(test_source, "src", &TestPatternStamper::on_buffer, this);
}

GstPadProbeReturn TestPatternStamper::on_buffer(GstPad* pad, GstPadProbeInfo* info, gpointer self) {
  receive_on_streaming_thread(self);
  run_guarded("video test pattern stamper probe", [&] { write_stamp(pad, info, self); });
  return GST_PAD_PROBE_OK;
}

void TestPatternStamper::write_stamp(GstPad* pad, GstPadProbeInfo* info, gpointer self) {
  auto* stamper = static_cast<TestPatternStamper*>(self);
  // videotestsrc's buffer is normally ours alone; make_writable copies it if not.
  GstBuffer* buffer = gst_buffer_make_writable(GST_PAD_PROBE_INFO_BUFFER(info));
  GST_PAD_PROBE_INFO_DATA(info) = buffer;
  GstCaps* caps = gst_pad_get_current_caps(pad);
  const lapsurgie::video::FrameStamp stamp{realtime_ns(), stamper->next_index_};
  if (with_i420_buffer(caps, buffer, GST_MAP_WRITE,
                       [&](const lapsurgie::video::I420View& image) { lapsurgie::video::write_timestamp_strip(image, stamp); })) {
    ++stamper->next_index_;
  }
  if (caps != nullptr) gst_caps_unref(caps);
}

}  // namespace lapsurgie::devices::video::detail
