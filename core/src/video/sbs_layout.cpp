#include "lapsurgie/video/sbs_layout.hpp"

#include <cstdint>

namespace lapsurgie::video {
namespace {

// a / b rounded to the nearest integer, halves up (a ≥ 0, b > 0).
std::int64_t round_div(std::int64_t a, std::int64_t b) { return (2 * a + b) / (2 * b); }

// a / b rounded to the nearest integer, halves away from zero (b > 0, even).
int round_div_away(int a, int b) { return a >= 0 ? (a + b / 2) / b : -((-a + b / 2) / b); }

// The largest rectangle of aspect aspect_w : aspect_h inside box_w × box_h,
// centred (the odd pixel of the margin after it).
PixelRect fit(std::int64_t aspect_w, std::int64_t aspect_h, int box_w, int box_h) {
  PixelRect out;
  if (aspect_w * box_h <= aspect_h * box_w) {  // the height binds (pillarbox or exact)
    out.height = box_h;
    out.width = static_cast<int>(round_div(aspect_w * box_h, aspect_h));
  } else {  // the width binds (letterbox)
    out.width = box_w;
    out.height = static_cast<int>(round_div(aspect_h * box_w, aspect_w));
  }
  out.x = (box_w - out.width) / 2;
  out.y = (box_h - out.height) / 2;
  return out;
}

}  // namespace

std::string_view to_string(SbsMode mode) {
  switch (mode) {
    case SbsMode::full: return "full";
    case SbsMode::half: return "half";
  }
  return "unknown";
}

std::optional<SbsMode> sbs_mode_from_string(std::string_view text) {
  for (SbsMode mode : {SbsMode::full, SbsMode::half}) {
    if (text == to_string(mode)) return mode;
  }
  return std::nullopt;
}

SbsLayout sbs_layout(SbsMode mode, int eye_width, int eye_height, int output_width,
                     int output_height) {
  SbsLayout layout;
  layout.output_width = output_width;
  layout.output_height = output_height;
  const int half_width = output_width / 2;
  if (eye_width <= 0 || eye_height <= 0 || half_width <= 0 || output_height <= 0) return layout;
  // In half mode the display doubles every output pixel's width, so in output
  // pixels the eye's aspect is halved: eye_width / (2 · eye_height).
  const std::int64_t aspect_h = mode == SbsMode::half ? 2LL * eye_height : eye_height;
  layout.left = fit(eye_width, aspect_h, half_width, output_height);
  layout.right = layout.left;
  layout.right.x += half_width;
  return layout;
}

HudDisparity hud_disparity(SbsMode mode, int disparity_px) {
  // ±d/2 per eye, in output pixels: d/2 in full mode, d/4 in half mode.
  const int divisor = mode == SbsMode::half ? 4 : 2;
  const int left_dx = round_div_away(disparity_px, divisor);
  return HudDisparity{left_dx, -left_dx};
}

}  // namespace lapsurgie::video
