#include "video/srtp_session.hpp"

#include <gst/rtp/gstrtpbuffer.h>

#include <cstring>

#include "lapsurgie/devices/internal_error.hpp"
#include "video/gst_handles.hpp"
#include "video/streaming_handover.hpp"

namespace lapsurgie::devices::video::detail {

namespace {

// A GstBuffer holding a copy of the key (libsrtp copies it again).
GstBuffer* key_buffer(const SrtpKey& key) {
  GstBuffer* buffer = gst_buffer_new_allocate(nullptr, SrtpKey::kBytes, nullptr);
  gst_buffer_fill(buffer, 0, key.bytes.data(), SrtpKey::kBytes);
  return buffer;
}

// The SSRC of an RTP packet (its header is not encrypted); false when it is not RTP.
bool packet_ssrc(GstBuffer* packet, std::uint32_t& ssrc) {
  GstRTPBuffer rtp = GST_RTP_BUFFER_INIT;
  if (!gst_rtp_buffer_map(packet, GST_MAP_READ, &rtp)) return false;
  ssrc = gst_rtp_buffer_get_ssrc(&rtp);
  gst_rtp_buffer_unmap(&rtp);
  return true;
}

void add_probe(GstElement* element, const char* pad_name, GstPadProbeCallback callback, gpointer self) {
  const PadPtr pad(gst_element_get_static_pad(element, pad_name));
  if (pad) gst_pad_add_probe(pad.get(), GST_PAD_PROBE_TYPE_BUFFER, callback, self, nullptr);
}

}  // namespace

void configure_srtp_encoder(GstElement* srtpenc, const SrtpKey& key) {
  GstBuffer* buffer = key_buffer(key);
  g_object_set(srtpenc, "key", buffer, nullptr);
  gst_buffer_unref(buffer);
  gst_util_set_object_arg(G_OBJECT(srtpenc), "rtp-cipher", kSrtpCipher);
  gst_util_set_object_arg(G_OBJECT(srtpenc), "rtp-auth", kSrtpAuth);
  gst_util_set_object_arg(G_OBJECT(srtpenc), "rtcp-cipher", kSrtpCipher);
  gst_util_set_object_arg(G_OBJECT(srtpenc), "rtcp-auth", kSrtpAuth);
}

void SrtpReceiver::attach(GstElement* udp_source, GstElement* srtp_decoder, const SrtpKey& key,
                          std::atomic<std::uint64_t>* received, std::atomic<std::uint64_t>* passed) {
  decoder_ = srtp_decoder;
  key_ = key;
  received_ = received;
  passed_ = passed;
  publish_to_streaming_threads(this);
  g_signal_connect(srtp_decoder, "request-key", G_CALLBACK(&SrtpReceiver::on_request_key), this);
  add_probe(udp_source, "src", &SrtpReceiver::on_received, this);
  add_probe(srtp_decoder, "rtp_src", &SrtpReceiver::on_passed, this);
}

GstCaps* SrtpReceiver::on_request_key(GstElement* /*decoder*/, guint ssrc, gpointer self) {
  receive_on_streaming_thread(self);
  auto* receiver = static_cast<SrtpReceiver*>(self);
  std::uint32_t roc = 0;
  {
    const std::lock_guard lock(receiver->mutex_);
    roc = receiver->streams_[ssrc].roc_guess;
  }
  GstBuffer* buffer = key_buffer(receiver->key_);
  GstCaps* caps = gst_caps_new_simple("application/x-srtp", "srtp-key", GST_TYPE_BUFFER, buffer, "srtp-cipher",
                                      G_TYPE_STRING, kSrtpCipher, "srtp-auth", G_TYPE_STRING, kSrtpAuth,
                                      "srtcp-cipher", G_TYPE_STRING, kSrtpCipher, "srtcp-auth", G_TYPE_STRING,
                                      kSrtpAuth, "roc", G_TYPE_UINT, roc, nullptr);
  gst_buffer_unref(buffer);
  return caps;
}

GstPadProbeReturn SrtpReceiver::on_received(GstPad* /*pad*/, GstPadProbeInfo* info, gpointer self) {
  receive_on_streaming_thread(self);
  run_guarded("video SRTP packet probe",
              [&] { static_cast<SrtpReceiver*>(self)->note_received(GST_PAD_PROBE_INFO_BUFFER(info)); });
  return GST_PAD_PROBE_OK;
}

GstPadProbeReturn SrtpReceiver::on_passed(GstPad* /*pad*/, GstPadProbeInfo* /*info*/, gpointer self) {
  receive_on_streaming_thread(self);
  auto* receiver = static_cast<SrtpReceiver*>(self);
  receiver->passed_->fetch_add(1);
  receiver->last_passed_ = true;
  return GST_PAD_PROBE_OK;
}

void SrtpReceiver::note_received(GstBuffer* packet) {
  // udpsrc pushes into srtpdec in this thread: by the next packet, srtpdec
  // has passed the previous one or refused it.
  received_->fetch_add(1);
  std::uint32_t ssrc = 0;
  const bool is_rtp = packet_ssrc(packet, ssrc);
  bool forget_key = false;
  std::uint32_t forget_ssrc = 0;
  {
    const std::lock_guard lock(mutex_);
    if (has_last_) {
      Stream& last = streams_[last_ssrc_];
      if (last_passed_) {
        last.passed = true;
        last.failures = 0;
      } else if (!last.passed && ++last.failures >= kFailuresPerGuess) {
        last.failures = 0;
        last.roc_guess = (last.roc_guess + 1) % kRocGuesses;
        forget_key = true;
        forget_ssrc = last_ssrc_;
      }
    }
    if (streams_.size() > kMaxStreams) {
      // Forged packets with ever new SSRCs: forget the ones that never passed.
      for (auto it = streams_.begin(); it != streams_.end();) it = it->second.passed ? std::next(it) : streams_.erase(it);
    }
    has_last_ = is_rtp;
    last_ssrc_ = ssrc;
    last_passed_ = false;
  }
  // Not inside srtpdec's chain: its lock is free. Its next packet of that
  // SSRC asks for the key again, with the next ROC.
  if (forget_key) g_signal_emit_by_name(decoder_, "remove-key", static_cast<guint>(forget_ssrc));
}

}  // namespace lapsurgie::devices::video::detail
