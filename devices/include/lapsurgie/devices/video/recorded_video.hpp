#pragma once
// A recorded H.264 file (Matroska, written by a source's recording branch)
// read back for the review window: the frame shown at a file time, decoded
// by GStreamer (hidden), as a packed side-by-side BGRx image the caller owns.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::devices::video {

struct DecodedImage {
  int width = 0;   ///< side by side: both eyes
  int height = 0;
  int stride = 0;  ///< bytes per row
  std::int64_t pts_ns = 0;  ///< the frame's timestamp in the file
  std::vector<std::uint8_t> bgrx;
};

class RecordedVideo {
 public:
  /// Opens the file (refused with the file and GStreamer's reason).
  static Expected<std::unique_ptr<RecordedVideo>> open(const std::filesystem::path& file);
  virtual ~RecordedVideo() = default;
  RecordedVideo(const RecordedVideo&) = delete;
  RecordedVideo& operator=(const RecordedVideo&) = delete;

  /// The newest frame whose timestamp is ≤ pts_ns (the first frame before it).
  /// Sequential calls with increasing times decode forward without seeking.
  virtual Expected<DecodedImage> frame_at(std::int64_t pts_ns) = 0;
  [[nodiscard]] virtual std::int64_t duration_ns() const = 0;

 protected:
  RecordedVideo() = default;
};

}  // namespace lapsurgie::devices::video
