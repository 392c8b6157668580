#pragma once
// Stereo frames built in memory for the video GUI tests (no GStreamer): each
// eye a solid colour with a 2-px border and a 2-px grid in a second colour,
// as BGRx or as BT.709 limited-range I420, owned through frame.storage.
#include <QColor>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "lapsurgie/devices/video/stereo_frame.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"

namespace lapsurgie::gui_test {

struct EyePattern {
  QColor fill;
  QColor grid;
  int grid_pitch = 64;  ///< px between grid lines; the 2-px border is always drawn
};

/// Whether (x, y) of a width × height eye is on its border or grid.
inline bool on_grid(int x, int y, int width, int height, int pitch) {
  const bool border = x < 2 || y < 2 || x >= width - 2 || y >= height - 2;
  return border || x % pitch < 2 || y % pitch < 2;
}

inline devices::video::StereoFrame bgrx_frame(int width, int height, const EyePattern& left, const EyePattern& right,
                                              std::uint64_t sequence = 0) {
  const int stride = width * 4 + 64;  // padded rows, as GStreamer may give them
  auto pixels = std::make_shared<std::vector<std::uint8_t>>(static_cast<std::size_t>(stride) * height * 2, 0);
  devices::video::StereoFrame frame;
  frame.format = devices::video::PixelFormat::bgrx;
  for (int eye = 0; eye < 2; ++eye) {
    const EyePattern& pattern = eye == 0 ? left : right;
    std::uint8_t* base = pixels->data() + static_cast<std::size_t>(eye) * stride * height;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const QColor& colour = on_grid(x, y, width, height, pattern.grid_pitch) ? pattern.grid : pattern.fill;
        std::uint8_t* pixel = base + static_cast<std::ptrdiff_t>(y) * stride + 4 * x;
        pixel[0] = static_cast<std::uint8_t>(colour.blue());
        pixel[1] = static_cast<std::uint8_t>(colour.green());
        pixel[2] = static_cast<std::uint8_t>(colour.red());
        pixel[3] = 0xff;
      }
    }
    (eye == 0 ? frame.left_packed : frame.right_packed) = devices::video::PackedView{width, height, base, stride};
  }
  frame.storage = pixels;
  frame.sequence = sequence;
  return frame;
}

struct Yuv {
  std::uint8_t y, u, v;
};
/// BT.709 limited range.
inline Yuv to_yuv(const QColor& colour) {
  const double r = colour.redF(), g = colour.greenF(), b = colour.blueF();
  const double luma = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double cb = (b - luma) / 1.8556;
  const double cr = (r - luma) / 1.5748;
  auto byte = [](double value) { return static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L)); };
  return Yuv{byte(16.0 + 219.0 * luma), byte(128.0 + 224.0 * cb), byte(128.0 + 224.0 * cr)};
}

/// Both eyes side by side in one I420 image (as the RTP source gives them),
/// the eyes' views its halves. The grid is on even pixels so chroma matches.
inline devices::video::StereoFrame i420_frame(int width, int height, const EyePattern& left, const EyePattern& right,
                                              std::uint64_t sequence = 0) {
  const int full_width = 2 * width;
  const int y_stride = full_width + 32;
  const int c_stride = full_width / 2 + 16;
  const std::size_t y_size = static_cast<std::size_t>(y_stride) * height;
  const std::size_t c_size = static_cast<std::size_t>(c_stride) * (height / 2);
  auto pixels = std::make_shared<std::vector<std::uint8_t>>(y_size + 2 * c_size, 0);
  std::uint8_t* y_plane = pixels->data();
  std::uint8_t* u_plane = y_plane + y_size;
  std::uint8_t* v_plane = u_plane + c_size;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < full_width; ++x) {
      const EyePattern& pattern = x < width ? left : right;
      const int ex = x % width;
      const Yuv yuv = to_yuv(on_grid(ex & ~1, y & ~1, width, height, pattern.grid_pitch) ? pattern.grid : pattern.fill);
      y_plane[static_cast<std::ptrdiff_t>(y) * y_stride + x] = yuv.y;
      if (x % 2 == 0 && y % 2 == 0) {
        u_plane[static_cast<std::ptrdiff_t>(y / 2) * c_stride + x / 2] = yuv.u;
        v_plane[static_cast<std::ptrdiff_t>(y / 2) * c_stride + x / 2] = yuv.v;
      }
    }
  }
  const lapsurgie::video::ConstI420View whole{lapsurgie::video::I420View{full_width, height, y_plane, y_stride, u_plane,
                                                                         c_stride, v_plane, c_stride}};
  devices::video::StereoFrame frame;
  frame.format = devices::video::PixelFormat::i420;
  frame.left_i420 = whole.columns(0, width);
  frame.right_i420 = whole.columns(width, width);
  frame.storage = pixels;
  frame.sequence = sequence;
  return frame;
}

/// Clocks a test moves by hand (GUI thread only).
struct ManualClocks {
  std::int64_t steady_ns = 1'000'000'000;
  std::int64_t realtime_ns = 1'700'000'000'000'000'000;
  void advance(double seconds) {
    const auto ns = static_cast<std::int64_t>(seconds * 1e9);
    steady_ns += ns;
    realtime_ns += ns;
  }
  ui::video::FeedClocks clocks() {
    return ui::video::FeedClocks{[this] { return steady_ns; }, [this] { return realtime_ns; }};
  }
};

}  // namespace lapsurgie::gui_test
