#pragma once
// The one StereoSource implementation: a gst-launch pipeline ending in one
// appsink "sink" (both eyes side by side, split by views) or two appsinks
// "left" and "right" (paired newest with newest). A supervisor thread per
// source plays the pipeline, waits on its bus (with the stall deadline as
// timeout: no polling), and rebuilds it every restart_interval after a loss.

#include <gst/app/gstappsink.h>
#include <gst/gst.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "lapsurgie/devices/video/stereo_source.hpp"
#include "video/gst_handles.hpp"
#include "video/h264_recorder.hpp"
#include "video/mapped_sample.hpp"
#include "video/source_health.hpp"
#include "video/srtp_session.hpp"
#include "video/stream_probes.hpp"

namespace lapsurgie::devices::video::detail {

enum class SinkRole { side_by_side, left, right };

class GstStereoSource final : public StereoSource {
 public:
  /// srtp_key: the pipeline's srtpdec is keyed with it (config.srtp).
  GstStereoSource(lapsurgie::video::VideoSourceConfig config, SourceOptions options, std::string description,
                  bool side_by_side, std::optional<SrtpKey> srtp_key = std::nullopt);
  ~GstStereoSource() override;

  Expected<bool> start(SourceCallbacks callbacks) override;
  void stop() override;
  [[nodiscard]] std::string description() const override { return description_; }
  [[nodiscard]] SourceCounters counters() const override;
  // Recording (gst_stereo_source_recording.cpp, docs/recording.md "Video").
  Expected<void> start_recording(const std::string& file) override;
  void stop_recording() override;
  [[nodiscard]] std::string recording_file() const override;

 private:
  struct SinkContext {
    GstStereoSource* source = nullptr;
    SinkRole role = SinkRole::side_by_side;
  };
  /// What lives as long as one pipeline.
  struct Running {
    ElementPtr pipeline;
    BusPtr bus;
    RtpArrivalProbe arrivals;
    bool has_arrivals = false;
    StampReaderProbe stamps;
    bool has_stamp_reader = false;
    TestPatternStamper stamper;
    SrtpReceiver srtp;
  };

  void supervise();
  /// Builds and plays a new pipeline; false with `error` (empty when stopping).
  bool build_and_play(std::string& error);
  /// Waits on the bus until the pipeline fails or ends (its message) or stop() ("").
  std::string watch_bus();
  void teardown();
  bool connect_sink(GstElement* pipeline, const char* name, SinkContext& context, std::string& error);

  static GstFlowReturn on_new_sample(GstAppSink* sink, gpointer context);
  GstFlowReturn take_sample(GstAppSink* sink, SinkRole role);
  void deliver_side_by_side(std::unique_ptr<MappedSample> mapped, std::int64_t pts_ns);
  void deliver_pair(std::unique_ptr<MappedSample> mapped, SinkRole role, std::int64_t pts_ns);
  void finish_frame(StereoFrame& frame, const MappedSample& left, const StreamFormat& format);

  /// Supervisor, a new pipeline built (not yet paused): it may take a
  /// recording branch now; returns what the `started` event adds about it.
  std::string join_recording(GstElement* pipeline);
  /// Supervisor, before teardown: the pipeline's file is ended (playable).
  void leave_recording();
  /// Supervisor: an error from the recording branch ends the recording
  /// only (true); one from an element no longer in the pipeline is ignored.
  bool absorb_recording_error(GstMessage* message);
  void set_recording_file(std::string file);

  const lapsurgie::video::VideoSourceConfig config_;
  const SourceOptions options_;
  const std::string description_;
  const bool side_by_side_;
  const std::optional<SrtpKey> srtp_key_;

  SourceCallbacks callbacks_;
  SourceHealth health_;
  SinkContext sink_contexts_[3];

  mutable std::mutex control_mutex_;  ///< stopping_, bus_ (for stop's wake-up)
  std::condition_variable control_changed_;
  bool stopping_ = false;
  GstBus* bus_ = nullptr;
  std::atomic<bool> delivering_{false};  ///< frames of the current pipeline go out
  std::thread supervisor_;
  std::unique_ptr<Running> running_;  ///< supervisor thread only (and the streaming threads it owns)

  std::mutex pair_mutex_;  ///< the eyes' slots, and one on_frame at a time
  std::unique_ptr<MappedSample> pending_left_, pending_right_;
  std::int64_t pending_left_pts_ns_ = -1;
  std::uint64_t sequence_ = 0;  ///< under pair_mutex_ (side by side: one streaming thread)
  std::atomic<std::uint64_t> frames_replaced_{0};
  std::atomic<std::uint64_t> rtp_packets_{0};
  std::atomic<std::uint64_t> srtp_received_{0};  ///< packets into srtpdec
  std::atomic<std::uint64_t> srtp_passed_{0};    ///< packets out of it (authenticated)

  // Recording. recording_mutex_ is taken before control_mutex_, never in a
  // streaming thread; the file name has its own lock so that callbacks may
  // read it while a recording is being ended.
  bool recordable_ = false;  ///< the pipeline has the H.264 tee
  std::mutex recording_mutex_;
  std::string recording_base_;  ///< the file asked for; empty: not recording
  int recording_index_ = 0;     ///< the file of the current pipeline: numbered_file(base, index)
  bool index_used_ = false;     ///< frames went into that file (a rebuilt pipeline takes the next)
  std::unique_ptr<H264RecordingBranch> branch_;
  ElementPtr live_pipeline_, live_tee_;  ///< the pipeline a branch may join (supervisor sets them)
  mutable std::mutex file_mutex_;
  std::string recording_file_;
};

}  // namespace lapsurgie::devices::video::detail
