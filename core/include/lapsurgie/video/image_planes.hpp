#pragma once
// A view of one 8-bit planar I420 image (BT.709 limited range): Y at full
// resolution, U and V at half width and half height. Views never own pixels.

#include <cstdint>

namespace lapsurgie::video {

struct I420View {
  int width = 0;   ///< px, even
  int height = 0;  ///< px, even
  std::uint8_t* y = nullptr;
  int y_stride = 0;  ///< bytes per row
  std::uint8_t* u = nullptr;
  int u_stride = 0;
  std::uint8_t* v = nullptr;
  int v_stride = 0;
};

struct ConstI420View {
  int width = 0;
  int height = 0;
  const std::uint8_t* y = nullptr;
  int y_stride = 0;
  const std::uint8_t* u = nullptr;
  int u_stride = 0;
  const std::uint8_t* v = nullptr;
  int v_stride = 0;

  ConstI420View() = default;
  ConstI420View(const I420View& view)  // NOLINT(google-explicit-constructor)
      : width(view.width), height(view.height), y(view.y), y_stride(view.y_stride), u(view.u),
        u_stride(view.u_stride), v(view.v), v_stride(view.v_stride) {}

  /// The sub-image x ∈ [x0, x0 + w) (x0 and w even), all rows.
  [[nodiscard]] ConstI420View columns(int x0, int w) const {
    ConstI420View out = *this;
    out.width = w;
    out.y = y + x0;
    out.u = u + x0 / 2;
    out.v = v + x0 / 2;
    return out;
  }
};

}  // namespace lapsurgie::video
