#pragma once
// One stereo pair as a source delivers it: both eyes as views into memory the
// frame keeps alive (a mapped GStreamer buffer, never copied on the way), the
// stamp read from the image, and when it arrived.

#include <cstdint>
#include <memory>
#include <optional>

#include "lapsurgie/video/image_planes.hpp"
#include "lapsurgie/video/timestamp_strip.hpp"

namespace lapsurgie::devices::video {

/// Pixel layout of a frame's memory.
enum class PixelFormat {
  i420,  ///< planar Y, U, V (what decoders and cameras give; the GL view converts on the GPU)
  bgrx,  ///< packed 8-bit B, G, R, x (for displays without OpenGL; converted in the pipeline's thread)
};

struct PackedView {
  int width = 0;
  int height = 0;
  const std::uint8_t* data = nullptr;
  int stride = 0;  ///< bytes per row
};

struct StereoFrame {
  PixelFormat format = PixelFormat::i420;
  lapsurgie::video::ConstI420View left_i420, right_i420;  ///< format i420
  PackedView left_packed, right_packed;                   ///< format bgrx
  std::shared_ptr<const void> storage;  ///< owns the pixels the views point into
  std::uint64_t sequence = 0;           ///< frames this source delivered before this one
  std::optional<lapsurgie::video::FrameStamp> stamp;  ///< from the left eye's timestamp strip
  std::int64_t first_packet_steady_ns = 0;  ///< arrival of the frame's first RTP packet; 0 if not RTP
  std::int64_t delivered_steady_ns = 0;     ///< when the source handed it on (decoded)
  /// The buffer's timestamp in the pipeline: in a recording's file the same
  /// frame has this time (RecordedVideo::frame_at). -1 when unknown.
  std::int64_t pts_ns = -1;

  [[nodiscard]] int eye_width() const { return format == PixelFormat::i420 ? left_i420.width : left_packed.width; }
  [[nodiscard]] int eye_height() const { return format == PixelFormat::i420 ? left_i420.height : left_packed.height; }
};

}  // namespace lapsurgie::devices::video
