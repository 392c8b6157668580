#pragma once
// Where each eye goes on a side-by-side head-mounted display. Full SBS: the
// display takes both eyes at full width (e.g. 3840×1080, each half an eye at
// its own aspect). Half SBS: the display takes a normal-width frame and
// stretches each half back to full width, so each eye is squeezed 2:1
// horizontally (e.g. 1920×1080, each eye 960×1080). Each eye is fitted into
// its half keeping its aspect (as the display will show it) and centred.

#include <string_view>
#include <optional>

namespace lapsurgie::video {

enum class SbsMode { full, half };

[[nodiscard]] std::string_view to_string(SbsMode mode);
[[nodiscard]] std::optional<SbsMode> sbs_mode_from_string(std::string_view text);

struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  friend bool operator==(const PixelRect&, const PixelRect&) = default;
};

struct SbsLayout {
  PixelRect left;   ///< where the left eye's image is drawn, in output pixels
  PixelRect right;  ///< the right eye's; right.x ≥ output_width / 2
  int output_width = 0;
  int output_height = 0;
};

/// Layout for an output of output_width × output_height showing eyes of
/// eye_width × eye_height. Integer pixels; the right eye is the left eye's
/// rectangle shifted by exactly output_width / 2 (output_width even).
/// Rounding, for every size: each half is output_width / 2 (integer
/// division; an odd output leaves its last column unused); the eye fills the
/// half's height or width, whichever binds, the other side rounded to the
/// nearest pixel (halves up); the left-over margin is split with the extra
/// pixel after the image (offset = margin / 2). A non-positive size gives
/// empty (all-zero) rectangles.
[[nodiscard]] SbsLayout sbs_layout(SbsMode mode, int eye_width, int eye_height, int output_width,
                                   int output_height);

/// Horizontal offset (px, in output pixels) of an overlay drawn in each eye so
/// that it appears at one depth: +d/2 in the left eye, −d/2 in the right.
/// disparity_px is the disparity as the eye sees it (display pixels): in half
/// mode an output pixel is shown two wide, so the offsets are halved. Both
/// eyes get the same magnitude, rounded to the nearest output pixel (halves
/// away from zero): right_dx == −left_dx always. Positive: in front of the
/// display plane.
struct HudDisparity {
  int left_dx = 0;
  int right_dx = 0;
};
[[nodiscard]] HudDisparity hud_disparity(SbsMode mode, int disparity_px);

}  // namespace lapsurgie::video
