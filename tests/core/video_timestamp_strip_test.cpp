#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "chain_fixtures.hpp"
#include "lapsurgie/video/timestamp_strip.hpp"

namespace lapsurgie::video {
namespace {

// An I420 image owning its planes; rows may be padded past the width.
struct OwnedI420 {
  int width;
  int height;
  int padding;
  std::vector<std::uint8_t> y, u, v;

  OwnedI420(int w, int h, int pad = 0, std::uint8_t luma = 128)
      : width(w), height(h), padding(pad),
        y(static_cast<std::size_t>((w + pad) * h), luma),
        u(static_cast<std::size_t>((w / 2 + pad) * (h / 2)), 128),
        v(static_cast<std::size_t>((w / 2 + pad) * (h / 2)), 128) {}

  I420View view() {
    return I420View{width, height, y.data(), width + padding, u.data(), width / 2 + padding,
                    v.data(), width / 2 + padding};
  }
  [[nodiscard]] ConstI420View const_view() const {
    ConstI420View out;
    out.width = width;
    out.height = height;
    out.y = y.data();
    out.y_stride = width + padding;
    out.u = u.data();
    out.u_stride = width / 2 + padding;
    out.v = v.data();
    out.v_stride = width / 2 + padding;
    return out;
  }
  std::uint8_t& luma(int x, int row) { return y[static_cast<std::size_t>(row * (width + padding) + x)]; }
};

void fill_random(std::vector<std::uint8_t>& plane, std::mt19937_64& engine) {
  std::uniform_int_distribution<int> value(0, 255);
  for (auto& p : plane) p = static_cast<std::uint8_t>(value(engine));
}

FrameStamp random_stamp(std::mt19937_64& engine) {
  FrameStamp stamp;
  stamp.capture_ns = static_cast<std::int64_t>(engine());
  stamp.frame_index = static_cast<std::uint32_t>(engine());
  return stamp;
}

// A 3×3 box blur of the luma plane (edges clamped), as a soft decoder would smear.
void box_blur(OwnedI420& image) {
  const std::vector<std::uint8_t> source = image.y;
  const int stride = image.width + image.padding;
  for (int row = 0; row < image.height; ++row) {
    for (int x = 0; x < image.width; ++x) {
      int sum = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = std::clamp(row + dy, 0, image.height - 1);
          const int xx = std::clamp(x + dx, 0, image.width - 1);
          sum += source[static_cast<std::size_t>(yy * stride + xx)];
        }
      }
      image.luma(x, row) = static_cast<std::uint8_t>((sum + 4) / 9);
    }
  }
}

void add_noise(OwnedI420& image, int amplitude, std::mt19937_64& engine) {
  std::uniform_int_distribution<int> noise(-amplitude, amplitude);
  for (auto& p : image.y) p = static_cast<std::uint8_t>(std::clamp(p + noise(engine), 0, 255));
}

TEST(VideoTimestampStrip, HeightIsWholeMacroblockRowsAndZeroWhenNothingFits) {
  EXPECT_EQ(timestamp_strip_height(2560), 32);  // capped at 80 blocks a row: as 1280
  EXPECT_EQ(timestamp_strip_height(1280), 32);  // 80 + 40 blocks
  EXPECT_EQ(timestamp_strip_height(640), 48);   // 3 × 40
  EXPECT_EQ(timestamp_strip_height(kStampMinWidth), 96);  // 6 × 20
  EXPECT_EQ(timestamp_strip_height(kStampMinWidth - 2), 0);
  for (int width = kStampMinWidth; width <= 4096; width += 2) {
    EXPECT_EQ(timestamp_strip_height(width) % 16, 0) << width;
  }
}

TEST(VideoTimestampStrip, RoundTripsRandomStampsAtSeveralWidths) {
  auto engine = test::seeded_engine("VideoTimestampStrip.RoundTrip", 20260601);
  for (int width : {1280, 640, 2560, 1920, 322}) {
    for (int trial = 0; trial < 20; ++trial) {
      OwnedI420 image(width, 720, trial % 2 == 0 ? 0 : 32);
      fill_random(image.y, engine);
      fill_random(image.u, engine);
      const FrameStamp stamp = random_stamp(engine);
      ASSERT_TRUE(write_timestamp_strip(image.view(), stamp)) << width;
      const auto read = read_timestamp_strip(image.const_view());
      ASSERT_TRUE(read.has_value()) << width << " trial " << trial;
      EXPECT_EQ(*read, stamp) << width;
    }
  }
}

TEST(VideoTimestampStrip, ExtremeValuesRoundTrip) {
  for (const FrameStamp stamp :
       {FrameStamp{0, 0}, FrameStamp{-1, 1}, FrameStamp{std::numeric_limits<std::int64_t>::min(), 0xFFFFFFFFU},
        FrameStamp{std::numeric_limits<std::int64_t>::max(), 0x80000000U},
        FrameStamp{1'767'225'600'123'456'789LL, 42}}) {
    OwnedI420 image(1280, 720);
    ASSERT_TRUE(write_timestamp_strip(image.view(), stamp));
    EXPECT_EQ(read_timestamp_strip(image.const_view()), stamp) << stamp.capture_ns;
  }
}

TEST(VideoTimestampStrip, WritesBlackWhiteLumaAndNeutralChromaOnlyInTheStrip) {
  OwnedI420 image(1280, 720, 0, 77);
  std::fill(image.u.begin(), image.u.end(), 10);
  ASSERT_TRUE(write_timestamp_strip(image.view(), FrameStamp{123456789, 7}));
  for (int row = 0; row < 32; ++row) {
    for (int x = 0; x < 1280; ++x) {
      const std::uint8_t value = image.luma(x, row);
      ASSERT_TRUE(value == 16 || value == 235) << x << "," << row;
      // Blocks are uniform 16 × 16 squares on the macroblock grid.
      ASSERT_EQ(value, image.luma(x / 16 * 16, row / 16 * 16)) << x << "," << row;
    }
  }
  EXPECT_EQ(image.luma(0, 32), 77);  // below the strip: untouched
  EXPECT_EQ(image.u[0], 128);
  EXPECT_EQ(image.u[static_cast<std::size_t>(15 * 640 + 639)], 128);
  EXPECT_EQ(image.u[static_cast<std::size_t>(16 * 640)], 10);
}

TEST(VideoTimestampStrip, StripAcrossSideBySideReadsFromTheLeftEye) {
  OwnedI420 image(2560, 720);
  const FrameStamp stamp{987654321012345678LL, 31337};
  ASSERT_TRUE(write_timestamp_strip(image.view(), stamp));
  EXPECT_EQ(read_timestamp_strip(image.const_view().columns(0, 1280)), stamp);
}

TEST(VideoTimestampStrip, SurvivesNoiseAndBlur) {
  auto engine = test::seeded_engine("VideoTimestampStrip.NoiseAndBlur", 6);
  for (int width : {1280, 640, 2560}) {
    for (int trial = 0; trial < 10; ++trial) {
      OwnedI420 image(width, 720);
      fill_random(image.y, engine);
      const FrameStamp stamp = random_stamp(engine);
      ASSERT_TRUE(write_timestamp_strip(image.view(), stamp));
      box_blur(image);
      add_noise(image, 40, engine);
      EXPECT_EQ(read_timestamp_strip(image.const_view()), stamp) << width << " trial " << trial;
    }
  }
}

TEST(VideoTimestampStrip, AnyFlippedBlockReadsAsNoStamp) {
  OwnedI420 clean(1280, 720);
  ASSERT_TRUE(write_timestamp_strip(clean.view(), FrameStamp{1'700'000'000'000'000'000LL, 99}));
  ASSERT_TRUE(read_timestamp_strip(clean.const_view()).has_value());
  // Every data block and every padding block of the two rows of 80.
  for (int block = 0; block < 160; ++block) {
    OwnedI420 image = clean;
    const int x0 = (block % 80) * 16;
    const int y0 = (block / 80) * 16;
    for (int row = y0; row < y0 + 16; ++row) {
      for (int x = x0; x < x0 + 16; ++x) image.luma(x, row) = image.luma(x, row) == 16 ? 235 : 16;
    }
    EXPECT_FALSE(read_timestamp_strip(image.const_view()).has_value()) << "block " << block;
  }
}

TEST(VideoTimestampStrip, ImagesWithoutAStripReadAsNoStamp) {
  auto engine = test::seeded_engine("VideoTimestampStrip.NoStrip", 11);
  OwnedI420 gray(1280, 720);
  EXPECT_FALSE(read_timestamp_strip(gray.const_view()).has_value());
  OwnedI420 black(1280, 720, 0, 16);
  EXPECT_FALSE(read_timestamp_strip(black.const_view()).has_value());
  OwnedI420 white(1280, 720, 0, 235);
  EXPECT_FALSE(read_timestamp_strip(white.const_view()).has_value());
  for (int trial = 0; trial < 50; ++trial) {
    OwnedI420 noise(1280, 720);
    fill_random(noise.y, engine);
    EXPECT_FALSE(read_timestamp_strip(noise.const_view()).has_value());
  }
  // The second row of blocks lost (mid-gray): ambiguous, not guessed.
  OwnedI420 cut(1280, 720);
  ASSERT_TRUE(write_timestamp_strip(cut.view(), FrameStamp{5, 5}));
  for (int row = 16; row < 32; ++row) {
    for (int x = 0; x < 1280; ++x) cut.luma(x, row) = 128;
  }
  EXPECT_FALSE(read_timestamp_strip(cut.const_view()).has_value());
}

TEST(VideoTimestampStrip, TooSmallImagesAreRefusedAndLeftUntouched) {
  for (const auto& [width, height] : {std::pair{kStampMinWidth - 2, 720}, std::pair{160, 720},
                                      std::pair{1280, 16}, std::pair{640, 32}}) {
    OwnedI420 image(width, height, 0, 77);
    const OwnedI420 before = image;
    EXPECT_FALSE(write_timestamp_strip(image.view(), FrameStamp{1, 2})) << width << "×" << height;
    EXPECT_EQ(image.y, before.y);
    EXPECT_EQ(image.u, before.u);
    EXPECT_FALSE(read_timestamp_strip(image.const_view()).has_value());
  }
  OwnedI420 exact(1280, 32);
  EXPECT_TRUE(write_timestamp_strip(exact.view(), FrameStamp{1, 2}));
  EXPECT_EQ(read_timestamp_strip(exact.const_view()), (FrameStamp{1, 2}));
  EXPECT_FALSE(write_timestamp_strip(I420View{}, FrameStamp{1, 2}));
  EXPECT_FALSE(read_timestamp_strip(ConstI420View{}).has_value());
}

}  // namespace
}  // namespace lapsurgie::video
