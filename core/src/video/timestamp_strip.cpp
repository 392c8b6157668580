#include "lapsurgie/video/timestamp_strip.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace lapsurgie::video {
namespace {

using Bits = std::array<bool, kStampBits>;

constexpr std::uint8_t kSync = 0xB4;
constexpr int kSyncBits = 8;
constexpr std::uint8_t kLumaZero = 16;
constexpr std::uint8_t kLumaOne = 235;
constexpr std::uint8_t kChromaNeutral = 128;
constexpr double kMidpoint = 0.5 * (kLumaZero + kLumaOne);
// A block whose mean is this close to the midpoint is neither black nor
// white: the strip is damaged or absent, not a coin toss.
constexpr double kAmbiguity = 40.0;
// The inner part of a block that is averaged: away from the edges that blur
// and ringing around a macroblock boundary touch.
constexpr int kInnerOffset = 4;
constexpr int kInnerSize = kStampBlockSize - 2 * kInnerOffset;

int blocks_per_row(int image_width) {
  return std::min(kStampMaxBlocksPerRow, image_width / kStampBlockSize);
}

int block_rows(int image_width) {
  const int per_row = blocks_per_row(image_width);
  return (kStampBits + per_row - 1) / per_row;
}

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor.
std::uint16_t crc16_ccitt(const std::array<std::uint8_t, 12>& bytes) {
  std::uint16_t crc = 0xFFFF;
  for (std::uint8_t byte : bytes) {
    crc = static_cast<std::uint16_t>(crc ^ (static_cast<unsigned>(byte) << 8));
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000) != 0 ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021)
                                : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

std::array<std::uint8_t, 12> payload_bytes(const FrameStamp& stamp) {
  std::array<std::uint8_t, 12> bytes{};
  const auto time = static_cast<std::uint64_t>(stamp.capture_ns);
  for (int i = 0; i < 8; ++i) bytes[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(time >> (56 - 8 * i));
  for (int i = 0; i < 4; ++i) {
    bytes[static_cast<std::size_t>(8 + i)] = static_cast<std::uint8_t>(stamp.frame_index >> (24 - 8 * i));
  }
  return bytes;
}

void put(Bits& bits, int& at, std::uint64_t value, int count) {
  for (int i = count - 1; i >= 0; --i) bits[static_cast<std::size_t>(at++)] = ((value >> i) & 1U) != 0;
}

std::uint64_t take(const Bits& bits, int& at, int count) {
  std::uint64_t value = 0;
  for (int i = 0; i < count; ++i) value = (value << 1) | (bits[static_cast<std::size_t>(at++)] ? 1U : 0U);
  return value;
}

Bits encode(const FrameStamp& stamp) {
  Bits bits{};
  int at = 0;
  put(bits, at, kSync, kSyncBits);
  put(bits, at, static_cast<std::uint64_t>(stamp.capture_ns), 64);
  put(bits, at, stamp.frame_index, 32);
  put(bits, at, crc16_ccitt(payload_bytes(stamp)), 16);
  return bits;
}

template <typename View>
bool fits(const View& image) {
  return image.width >= kStampMinWidth && image.height >= timestamp_strip_height(image.width) &&
         image.y != nullptr && image.u != nullptr && image.v != nullptr &&
         image.y_stride >= image.width && image.u_stride >= image.width / 2 &&
         image.v_stride >= image.width / 2;
}

// Mean luma of the inner part of block `index`.
double block_mean(const ConstI420View& image, int per_row, int index) {
  const int x0 = (index % per_row) * kStampBlockSize + kInnerOffset;
  const int y0 = (index / per_row) * kStampBlockSize + kInnerOffset;
  int sum = 0;
  for (int y = y0; y < y0 + kInnerSize; ++y) {
    const std::uint8_t* row = image.y + static_cast<std::ptrdiff_t>(y) * image.y_stride;
    for (int x = x0; x < x0 + kInnerSize; ++x) sum += row[x];
  }
  return static_cast<double>(sum) / (kInnerSize * kInnerSize);
}

}  // namespace

int timestamp_strip_height(int image_width) {
  if (image_width < kStampMinWidth) return 0;
  return block_rows(image_width) * kStampBlockSize;
}

bool write_timestamp_strip(const I420View& image, const FrameStamp& stamp) {
  if (!fits(image)) return false;
  const Bits bits = encode(stamp);
  const int per_row = blocks_per_row(image.width);
  const int rows = block_rows(image.width);
  const int strip_width = per_row * kStampBlockSize;
  for (int y = 0; y < rows * kStampBlockSize; ++y) {
    std::uint8_t* row = image.y + static_cast<std::ptrdiff_t>(y) * image.y_stride;
    for (int x = 0; x < strip_width; ++x) {
      const int index = (y / kStampBlockSize) * per_row + x / kStampBlockSize;
      row[x] = index < kStampBits && bits[static_cast<std::size_t>(index)] ? kLumaOne : kLumaZero;
    }
  }
  for (int y = 0; y < rows * kStampBlockSize / 2; ++y) {
    std::fill_n(image.u + static_cast<std::ptrdiff_t>(y) * image.u_stride, strip_width / 2, kChromaNeutral);
    std::fill_n(image.v + static_cast<std::ptrdiff_t>(y) * image.v_stride, strip_width / 2, kChromaNeutral);
  }
  return true;
}

std::optional<FrameStamp> read_timestamp_strip(const ConstI420View& image) {
  if (!fits(image)) return std::nullopt;
  const int per_row = blocks_per_row(image.width);
  const int blocks = block_rows(image.width) * per_row;
  Bits bits{};
  for (int index = 0; index < blocks; ++index) {
    const double mean = block_mean(image, per_row, index);
    if (std::abs(mean - kMidpoint) < kAmbiguity) return std::nullopt;
    const bool one = mean > kMidpoint;
    if (index < kStampBits) {
      bits[static_cast<std::size_t>(index)] = one;
    } else if (one) {
      return std::nullopt;  // padding must be black
    }
  }
  int at = 0;
  if (take(bits, at, kSyncBits) != kSync) return std::nullopt;
  FrameStamp stamp;
  stamp.capture_ns = static_cast<std::int64_t>(take(bits, at, 64));
  stamp.frame_index = static_cast<std::uint32_t>(take(bits, at, 32));
  const auto crc = static_cast<std::uint16_t>(take(bits, at, 16));
  if (crc != crc16_ccitt(payload_bytes(stamp))) return std::nullopt;
  return stamp;
}

}  // namespace lapsurgie::video
