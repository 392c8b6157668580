// BoundedText: text up to the capacity is kept exactly, longer text is cut
// at a character boundary and marked, formatting never writes past the end.
#include <gtest/gtest.h>

#include <string>

#include "lapsurgie/common/bounded_text.hpp"

namespace lapsurgie {
namespace {

bool valid_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto lead = static_cast<unsigned char>(text[i]);
    const std::size_t length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || i + length > text.size()) return false;
    for (std::size_t k = 1; k < length; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return false;
    }
    i += length;
  }
  return true;
}

TEST(BoundedText, KeepsTextThatFitsExactly) {
  BoundedText<16> text("left arm");
  text.append(": ").append_format("%d ms", 32);
  EXPECT_EQ(text, "left arm: 32 ms");
  EXPECT_EQ(text.size(), 15u);
  EXPECT_FALSE(text.truncated());
  EXPECT_EQ(std::string(text.c_str()), "left arm: 32 ms");
  text.append("x");  // exactly the capacity: still whole
  EXPECT_EQ(text.size(), 16u);
  EXPECT_FALSE(text.truncated());
}

TEST(BoundedText, CutsLongTextAndSaysSo) {
  // From a string, not the literal: with a literal's length known, GCC 12 at
  // -O1 (the asan preset) warns of the whole-copy branch the cut never takes.
  const std::string long_text = "the master sample is far too old";
  BoundedText<16> text(long_text);
  EXPECT_TRUE(text.truncated());
  EXPECT_EQ(text, "the master sa...");
  text.append(" more");  // nothing is appended after a cut
  EXPECT_EQ(text, "the master sa...");
  text.clear();
  EXPECT_TRUE(text.empty());
  EXPECT_FALSE(text.truncated());
}

TEST(BoundedText, FormattingIsCutLikeAppending) {
  BoundedText<12> text("θ1 = ");
  text.append_format("%.6f deg and more", 47.123456);
  EXPECT_TRUE(text.truncated());
  EXPECT_EQ(text.size(), 12u);
  EXPECT_TRUE(text.ends_with("..."));
  EXPECT_EQ(std::string(text.c_str()).size(), text.size()) << "terminated where it ends";
}

TEST(BoundedText, NeverCutsInsideAUtf8Character) {
  // Each "°" is two bytes: at every offset some cut falls inside one.
  for (std::size_t prefix = 0; prefix < 8; ++prefix) {
    const std::string long_text = std::string(prefix, 'a') + "°°°°°°°°°°°°°°°°";
    const BoundedText<12> text(long_text);
    SCOPED_TRACE(long_text);
    EXPECT_TRUE(text.truncated());
    EXPECT_TRUE(valid_utf8(text.view())) << text;
    EXPECT_TRUE(text.ends_with("..."));
    EXPECT_LE(text.size(), 12u);
    EXPECT_GE(text.size(), 11u) << "at most one byte given up";
  }
}

TEST(BoundedText, ConvertsBetweenCapacitiesAndToStrings) {
  const BoundedText<64> wide("robot_link_lost");
  const BoundedText<8> narrow(wide);
  EXPECT_TRUE(narrow.truncated());
  EXPECT_EQ(narrow, "robot...");
  const std::string joined = std::string("fault: ") + wide;
  EXPECT_EQ(joined, "fault: robot_link_lost");
  EXPECT_EQ(wide.find("link"), 6u);
}

}  // namespace
}  // namespace lapsurgie
