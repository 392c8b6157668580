#pragma once
// The capture time and frame number of a video frame, written into the image
// itself as a strip of black and white blocks along its top edge, so that it
// survives H.264 (and any other lossy path) and the console can measure
// glass-to-glass latency on display. Blocks are macroblock-aligned and coded
// at luma 16 / 235 with neutral chroma; a sync pattern and a CRC-16 make a
// damaged or absent strip read as "no stamp", never as a wrong time.

#include <cstdint>
#include <optional>

#include "lapsurgie/video/image_planes.hpp"

namespace lapsurgie::video {

struct FrameStamp {
  /// Capture (render) time, CLOCK_REALTIME ns since the epoch; 0 = unknown
  /// (a replayed recording: numbered frames, no capture time to measure from).
  std::int64_t capture_ns = 0;
  std::uint32_t frame_index = 0;   ///< the sender's frame counter, +1 per frame
  friend bool operator==(const FrameStamp&, const FrameStamp&) = default;
};

/// The strip's layout. One bit per 16×16 px block, exactly one H.264
/// macroblock (an 8-px-wide block would share its macroblock with a
/// neighbour and smear at ~8 Mbit/s); luma 235 = 1, 16 = 0; chroma 128 under
/// the whole strip. 120 bits, most significant first: sync 0xB4 (8),
/// capture_ns (64, two's complement), frame_index (32), CRC-16/CCITT-FALSE
/// (16; poly 0x1021, init 0xFFFF) over the 12 big-endian bytes of capture_ns
/// and frame_index. Blocks run left to right from (0, 0) in rows of at most
/// 80 (1280 px), wrapping into further rows when the image is narrower; the
/// unused blocks of the last row are black and must read black. The cap makes
/// the layout the same for every width ≥ 1280, so a strip written across a
/// 2560-wide side-by-side image reads the same from its 1280-wide left eye.
/// Widths ≥ 1280: 2 rows (32 px); 640: 3 rows (48 px); below 320: no strip.
/// Decoding averages the inner 8×8 px of each block and thresholds at the
/// midpoint 125.5; a block within 40 of the midpoint, a wrong sync, a black
/// padding block reading white or a CRC mismatch all read as "no stamp".
inline constexpr int kStampBlockSize = 16;        ///< px, square
inline constexpr int kStampBits = 120;
inline constexpr int kStampMaxBlocksPerRow = 80;
inline constexpr int kStampMinWidth = 320;        ///< px; narrower images carry no strip

/// Rows at the top of the image the strip occupies (a multiple of 16); 0 when
/// image_width < kStampMinWidth (no strip fits).
[[nodiscard]] int timestamp_strip_height(int image_width);

/// Writes the strip into the top rows of `image` (width ≥ the strip's width,
/// height ≥ timestamp_strip_height). Returns false, writing nothing, when the
/// image is too small.
bool write_timestamp_strip(const I420View& image, const FrameStamp& stamp);

/// Reads the strip back; nullopt when there is none or it does not check.
[[nodiscard]] std::optional<FrameStamp> read_timestamp_strip(const ConstI420View& image);

}  // namespace lapsurgie::video
