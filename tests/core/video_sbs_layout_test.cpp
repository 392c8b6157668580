#include <gtest/gtest.h>

#include <ostream>

#include "lapsurgie/video/sbs_layout.hpp"

namespace lapsurgie::video {

std::ostream& operator<<(std::ostream& out, const PixelRect& r) {
  return out << "{" << r.x << ", " << r.y << ", " << r.width << ", " << r.height << "}";
}

namespace {

TEST(VideoSbsLayout, FullModeMatchingEyesFillEachHalf) {
  const SbsLayout hd = sbs_layout(SbsMode::full, 1920, 1080, 3840, 1080);
  EXPECT_EQ(hd.left, (PixelRect{0, 0, 1920, 1080}));
  EXPECT_EQ(hd.right, (PixelRect{1920, 0, 1920, 1080}));
  EXPECT_EQ(hd.output_width, 3840);
  EXPECT_EQ(hd.output_height, 1080);

  const SbsLayout endoscope = sbs_layout(SbsMode::full, 1280, 720, 2560, 720);
  EXPECT_EQ(endoscope.left, (PixelRect{0, 0, 1280, 720}));
  EXPECT_EQ(endoscope.right, (PixelRect{1280, 0, 1280, 720}));
}

TEST(VideoSbsLayout, FullModeScalesEyesToTheHalf) {
  // 1280×720 eyes on a 3840×1080 display: scaled up by 1.5.
  const SbsLayout up = sbs_layout(SbsMode::full, 1280, 720, 3840, 1080);
  EXPECT_EQ(up.left, (PixelRect{0, 0, 1920, 1080}));
  EXPECT_EQ(up.right, (PixelRect{1920, 0, 1920, 1080}));
}

TEST(VideoSbsLayout, HalfModeSqueezesEachEyeTwoToOne) {
  const SbsLayout half = sbs_layout(SbsMode::half, 1280, 720, 1920, 1080);
  EXPECT_EQ(half.left, (PixelRect{0, 0, 960, 1080}));
  EXPECT_EQ(half.right, (PixelRect{960, 0, 960, 1080}));

  const SbsLayout same = sbs_layout(SbsMode::half, 1920, 1080, 1920, 1080);
  EXPECT_EQ(same.left, (PixelRect{0, 0, 960, 1080}));
  EXPECT_EQ(same.right, (PixelRect{960, 0, 960, 1080}));
}

TEST(VideoSbsLayout, OtherAspectsAreBoxedAndCentred) {
  // 4:3 eyes in a 16:9 half (full mode): pillarbox, 240 px each side.
  const SbsLayout pillar = sbs_layout(SbsMode::full, 1440, 1080, 3840, 1080);
  EXPECT_EQ(pillar.left, (PixelRect{240, 0, 1440, 1080}));
  EXPECT_EQ(pillar.right, (PixelRect{2160, 0, 1440, 1080}));
  const SbsLayout pillar_small = sbs_layout(SbsMode::full, 640, 480, 3840, 1080);
  EXPECT_EQ(pillar_small.left, (PixelRect{240, 0, 1440, 1080}));

  // 16:9 eyes on a 4:3-per-half display (2 × 1440×1080): letterbox.
  const SbsLayout letter = sbs_layout(SbsMode::full, 1920, 1080, 2880, 1080);
  EXPECT_EQ(letter.left, (PixelRect{0, 135, 1440, 810}));
  EXPECT_EQ(letter.right, (PixelRect{1440, 135, 1440, 810}));

  // Half mode, 4:3 eyes on a 16:9 display: shown 1440 wide, drawn 720 wide.
  const SbsLayout half_pillar = sbs_layout(SbsMode::half, 640, 480, 1920, 1080);
  EXPECT_EQ(half_pillar.left, (PixelRect{120, 0, 720, 1080}));
  EXPECT_EQ(half_pillar.right, (PixelRect{1080, 0, 720, 1080}));
}

TEST(VideoSbsLayout, OddSizesRoundDeterministically) {
  // Odd output width: halves of 1000, the last column unused.
  const SbsLayout odd = sbs_layout(SbsMode::full, 1280, 720, 2001, 563);
  EXPECT_EQ(odd.left, (PixelRect{0, 0, 1000, 563}));  // height 562.5 rounds up to 563: fits exactly
  EXPECT_EQ(odd.right.x, 1000);
  // A 1001 × 720 eye in a 1280 × 720 half: the height binds; margin 279 → x 139.
  const SbsLayout odd_eye = sbs_layout(SbsMode::full, 1001, 720, 2560, 720);
  EXPECT_EQ(odd_eye.left, (PixelRect{139, 0, 1001, 720}));
  // 3 × 2 eye into 1000 × 1000: 1000 × 666.67 → 667, margin 333 → y 166.
  const SbsLayout third = sbs_layout(SbsMode::full, 3, 2, 2000, 1000);
  EXPECT_EQ(third.left, (PixelRect{0, 166, 1000, 667}));
  // Same inputs, same answer.
  EXPECT_EQ(sbs_layout(SbsMode::half, 1279, 719, 1921, 1079).left,
            sbs_layout(SbsMode::half, 1279, 719, 1921, 1079).left);
}

TEST(VideoSbsLayout, RightIsLeftShiftedByHalfTheOutputAndInsideIt) {
  for (SbsMode mode : {SbsMode::full, SbsMode::half}) {
    for (int eye_w : {640, 1280, 1440, 1920, 1001}) {
      for (int eye_h : {480, 720, 1080, 999}) {
        for (int out_w : {1920, 2560, 3840, 2001}) {
          for (int out_h : {720, 1080, 1200}) {
            const SbsLayout l = sbs_layout(mode, eye_w, eye_h, out_w, out_h);
            PixelRect shifted = l.left;
            shifted.x += out_w / 2;
            EXPECT_EQ(l.right, shifted);
            EXPECT_GE(l.left.x, 0);
            EXPECT_GE(l.left.y, 0);
            EXPECT_LE(l.left.x + l.left.width, out_w / 2);
            EXPECT_LE(l.left.y + l.left.height, out_h);
            EXPECT_TRUE(l.left.width == out_w / 2 || l.left.height == out_h) << l.left;
          }
        }
      }
    }
  }
}

TEST(VideoSbsLayout, DegenerateSizesGiveEmptyRectangles) {
  const SbsLayout none = sbs_layout(SbsMode::full, 0, 720, 2560, 720);
  EXPECT_EQ(none.left, PixelRect{});
  EXPECT_EQ(none.right, PixelRect{});
  EXPECT_EQ(sbs_layout(SbsMode::half, 1280, 720, 1, 720).left, PixelRect{});
  EXPECT_EQ(sbs_layout(SbsMode::half, 1280, 720, 1920, -5).left, PixelRect{});
}

TEST(VideoSbsLayout, HudDisparityIsSymmetricAndHalvedInHalfMode) {
  EXPECT_EQ(hud_disparity(SbsMode::full, 20).left_dx, 10);
  EXPECT_EQ(hud_disparity(SbsMode::full, 20).right_dx, -10);
  EXPECT_EQ(hud_disparity(SbsMode::half, 20).left_dx, 5);
  EXPECT_EQ(hud_disparity(SbsMode::half, 20).right_dx, -5);
  EXPECT_EQ(hud_disparity(SbsMode::full, 5).left_dx, 3);   // 2.5 → 3
  EXPECT_EQ(hud_disparity(SbsMode::full, -5).left_dx, -3);
  EXPECT_EQ(hud_disparity(SbsMode::half, 9).left_dx, 2);   // 2.25 → 2
  EXPECT_EQ(hud_disparity(SbsMode::full, 0).left_dx, 0);
  for (int d = -50; d <= 50; ++d) {
    for (SbsMode mode : {SbsMode::full, SbsMode::half}) {
      EXPECT_EQ(hud_disparity(mode, d).right_dx, -hud_disparity(mode, d).left_dx) << d;
    }
  }
}

TEST(VideoSbsLayout, ModeNamesRoundTrip) {
  EXPECT_EQ(to_string(SbsMode::full), "full");
  EXPECT_EQ(to_string(SbsMode::half), "half");
  EXPECT_EQ(sbs_mode_from_string("full"), SbsMode::full);
  EXPECT_EQ(sbs_mode_from_string("half"), SbsMode::half);
  EXPECT_FALSE(sbs_mode_from_string("Full").has_value());
  EXPECT_FALSE(sbs_mode_from_string("").has_value());
}

}  // namespace
}  // namespace lapsurgie::video
