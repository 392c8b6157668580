#pragma once
// One recording branch of a receiving pipeline (docs/recording.md "Video"):
// a new src pad of the pipeline's H.264 tee → queue → h264parse (to AVC) →
// matroskamux → filesink, in its own bin. It passes nothing until the first
// key frame (a file opens with a decodable frame), and its queue is leaky, so
// a slow disk drops recorded frames instead of stalling the display. Block
// times are written in ns (timecodescale 1): a frame's running time in the
// pipeline is exactly its time in the file.

#include <gst/gst.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

namespace lapsurgie::devices::video::detail {

class H264RecordingBranch {
 public:
  /// Builds the branch writing `file`, adds it to `pipeline` (brought to the
  /// pipeline's state) and links it to a new pad of `tee`. Null with `error`.
  static std::unique_ptr<H264RecordingBranch> attach(GstElement* pipeline, GstElement* tee, const std::string& file,
                                                     std::string& error);
  /// Detaches without waiting for the file to end, if detach() was not called.
  ~H264RecordingBranch();
  H264RecordingBranch(const H264RecordingBranch&) = delete;
  H264RecordingBranch& operator=(const H264RecordingBranch&) = delete;

  /// Unlinks from the tee between two buffers (the display branch goes on),
  /// then, with finish_file, sends end-of-stream into the branch and waits
  /// up to `timeout` for it to reach the file (matroskamux then writes the
  /// index and duration); then removes the branch. False if the end did not
  /// arrive in time (the file is still playable, without an index).
  bool detach(bool finish_file, std::chrono::milliseconds timeout);

  /// Whether `object` (a bus message's source) is one of the branch's elements.
  [[nodiscard]] bool contains(GstObject* object) const;
  [[nodiscard]] const std::string& file() const { return file_; }
  /// Frames passed into the file so far (0 until the first key frame).
  [[nodiscard]] std::uint64_t frames_written() const;

 private:
  /// What the pad probes use: it outlives the branch (each probe holds a
  /// reference) so that a probe running late never sees freed memory.
  struct Shared;
  H264RecordingBranch() = default;
  void remove_from_pipeline();

  std::string file_;
  GstElement* pipeline_ = nullptr;  ///< ref held
  GstElement* tee_ = nullptr;       ///< ref held
  GstElement* bin_ = nullptr;       ///< ref held; in pipeline_ until removed
  std::shared_ptr<Shared> shared_;
  bool detached_ = false;
};

/// FILE with "_<index>" before its extension ("video_0.mkv", 2 → "video_0_2.mkv"); index 0: FILE.
std::string numbered_file(const std::string& file, int index);

}  // namespace lapsurgie::devices::video::detail
