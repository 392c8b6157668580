#pragma once
// One pixel of a rendered side-by-side I420 endoscope image, read in one
// eye's own coordinates (the sim_render tests share it).
#include "lapsurgie/sim/endoscope_renderer.hpp"

namespace lapsurgie::sim {

struct Pixel {
  int y;
  int u;
  int v;
};

/// The pixel at (column, row) of `eye`'s half of `image` (eyes `eye_width` wide).
inline Pixel pixel_at(const I420Image& image, int eye_width, Eye eye, int column, int row) {
  const video::ConstI420View v = image.view();
  const int x = column + (eye == Eye::right ? eye_width : 0);
  return {v.y[row * v.y_stride + x], v.u[(row / 2) * v.u_stride + x / 2], v.v[(row / 2) * v.v_stride + x / 2]};
}

}  // namespace lapsurgie::sim
