// The video timestamp-strip decoder (core video read_timestamp_strip) on
// images whose size and pixels come from the input, as a peer's stream
// sets them. Bytes 0-1: width (little endian, mod 2700), byte 2: height
// (mod 80), byte 3: the mode, 0 raw luma tiled from the rest, 1 one flat
// luma per 16 px block from the rest (the decoder's own grain), 2 a round
// trip: the stamp from the next 12 bytes written, then read back exactly.
#include <algorithm>
#include <cstring>
#include <vector>

#include "fuzz_common.hpp"
#include "lapsurgie/video/timestamp_strip.hpp"

namespace {

namespace video = lapsurgie::video;

struct Image {
  int width;
  int height;
  std::vector<std::uint8_t> y, u, v;
  Image(int w, int h)
      : width(w), height(h),
        y(static_cast<std::size_t>(w) * h, 16),
        u(static_cast<std::size_t>((w + 1) / 2) * ((h + 1) / 2), 128),
        v(u.size(), 128) {}
  video::I420View view() {
    return {width, height, y.data(), width, u.data(), (width + 1) / 2, v.data(), (width + 1) / 2};
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const int width = (data[0] | (data[1] << 8)) % 2700;
  const int height = data[2] % 80;
  const int mode = data[3] % 3;
  const std::uint8_t* rest = data + 4;
  const std::size_t n = size - 4;
  Image image(width, height);
  if (mode == 0 && n > 0) {
    // Tiled by whole copies of the input: the harness stays cheap next to the decoder.
    for (std::size_t i = 0; i < image.y.size(); i += n) {
      std::memcpy(image.y.data() + i, rest, std::min(n, image.y.size() - i));
    }
  } else if (mode == 1 && n > 0 && width > 0) {
    const int per_row = (width + 15) / 16;
    std::vector<std::uint8_t> line(static_cast<std::size_t>(width));
    for (int row = 0; row < height; ++row) {
      if (row % 16 == 0) {
        for (int x = 0; x < width; ++x) {
          line[static_cast<std::size_t>(x)] = rest[(static_cast<std::size_t>(row / 16) * per_row + x / 16) % n];
        }
      }
      std::memcpy(image.y.data() + static_cast<std::size_t>(row) * width, line.data(), line.size());
    }
  } else if (mode == 2) {
    if (n < 12) return 0;
    video::FrameStamp stamp;
    std::memcpy(&stamp.capture_ns, rest, 8);
    std::memcpy(&stamp.frame_index, rest + 8, 4);
    if (!video::write_timestamp_strip(image.view(), stamp)) {
      lapsurgie::fuzz::check(width < video::kStampMinWidth || height < video::timestamp_strip_height(width),
                             "a strip that fits was not written");
      return 0;
    }
    const auto read = video::read_timestamp_strip(image.view());
    lapsurgie::fuzz::check(read.has_value() && *read == stamp, "a written stamp does not read back exactly");
    return 0;
  }
  (void)video::read_timestamp_strip(image.view());
  return 0;
}
