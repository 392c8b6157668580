#pragma once
// SRTP inside the video pipelines (docs/security.md "Video (SRTP)"):
// AES-128-ICM + HMAC-SHA1-80 for RTP and RTCP, one 30-byte master key.
// - configure_srtp_encoder: the sender's srtpenc gets the key as a property.
// - SrtpReceiver: the console's srtpdec asks for the key of every new SSRC
//   ("request-key"); the key never appears in a caps string or description.
//   It counts packets in (udpsrc's src pad) and out (srtpdec's src pad):
//   the difference is what srtpdec refused (failed authentication, replays,
//   not RTP). A stream joined late may be past a sequence-number wrap: its
//   rollover counter (ROC) is then unknown, and every packet fails. While an
//   SSRC has never passed, each kFailuresPerGuess refusals in a row make the
//   receiver forget its key and offer the next ROC (0, 1, 2, …); an SSRC
//   that has passed keeps its key and ROC (libsrtp follows wraps itself).

#include <gst/gst.h>

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>

#include "lapsurgie/devices/video/srtp_key.hpp"

namespace lapsurgie::devices::video::detail {

inline constexpr const char* kSrtpCipher = "aes-128-icm";
inline constexpr const char* kSrtpAuth = "hmac-sha1-80";

/// Sets key, ciphers and authentication of an srtpenc (before it leaves NULL).
void configure_srtp_encoder(GstElement* srtpenc, const SrtpKey& key);

class SrtpReceiver {
 public:
  static constexpr unsigned kFailuresPerGuess = 2;
  static constexpr std::uint32_t kRocGuesses = 1U << 16;
  static constexpr std::size_t kMaxStreams = 256;  ///< SSRCs remembered (forgers may send many)

  SrtpReceiver() = default;
  SrtpReceiver(const SrtpReceiver&) = delete;
  SrtpReceiver& operator=(const SrtpReceiver&) = delete;

  /// Lives as long as the pipeline (whose streaming threads call it).
  /// `received` and `passed` are the source's counters (across restarts).
  void attach(GstElement* udp_source, GstElement* srtp_decoder, const SrtpKey& key,
              std::atomic<std::uint64_t>* received, std::atomic<std::uint64_t>* passed);

 private:
  struct Stream {
    std::uint32_t roc_guess = 0;
    unsigned failures = 0;  ///< refused in a row since the current guess
    bool passed = false;
  };
  static GstCaps* on_request_key(GstElement* decoder, guint ssrc, gpointer self);
  static GstPadProbeReturn on_received(GstPad* pad, GstPadProbeInfo* info, gpointer self);
  static GstPadProbeReturn on_passed(GstPad* pad, GstPadProbeInfo* info, gpointer self);
  void note_received(GstBuffer* packet);

  GstElement* decoder_ = nullptr;  ///< the pipeline owns it
  SrtpKey key_;
  std::atomic<std::uint64_t>* received_ = nullptr;
  std::atomic<std::uint64_t>* passed_ = nullptr;
  std::mutex mutex_;
  std::map<std::uint32_t, Stream> streams_;
  bool has_last_ = false;  ///< the packet before this one: its SSRC, and whether srtpdec passed it
  std::uint32_t last_ssrc_ = 0;
  std::atomic<bool> last_passed_{false};
};

}  // namespace lapsurgie::devices::video::detail
