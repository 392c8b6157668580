// Peer text (frame ids, state strings): anything a peer sends comes out as
// valid, printable UTF-8 of bounded length that a JSON report can hold.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "lapsurgie/common/sanitize_text.hpp"

namespace lapsurgie {
namespace {

const std::string kReplacement = "\xEF\xBF\xBD";

TEST(SanitizePeerText, ValidPrintableTextIsUnchanged) {
  for (const std::string text : {"", "base", "ENABLED", "MTML_base", "Grüße, 手術 ✓", "\xF0\x9F\xA4\x96"}) {
    EXPECT_EQ(sanitize_peer_text(text), text);
  }
}

TEST(SanitizePeerText, InvalidSequencesAndControlsBecomeReplacementCharacters) {
  EXPECT_EQ(sanitize_peer_text("ba\xFFse"), "ba" + kReplacement + "se");
  EXPECT_EQ(sanitize_peer_text("\xC3"), kReplacement) << "truncated sequence";
  EXPECT_EQ(sanitize_peer_text("\xC0\xAF"), kReplacement + kReplacement) << "overlong '/'";
  EXPECT_EQ(sanitize_peer_text("\xED\xA0\x80"), kReplacement + kReplacement + kReplacement) << "surrogate";
  EXPECT_EQ(sanitize_peer_text("\xF4\x90\x80\x80").find('\xF4'), std::string::npos) << "beyond U+10FFFF";
  EXPECT_EQ(sanitize_peer_text("ENABLED\n"), "ENABLED" + kReplacement);
  EXPECT_EQ(sanitize_peer_text(std::string("a\0b", 3)), "a" + kReplacement + "b");
  EXPECT_EQ(sanitize_peer_text("\x1B[2J\x7F"), kReplacement + "[2J" + kReplacement);
  EXPECT_EQ(sanitize_peer_text("\xC2\x85"), kReplacement) << "C1 control (NEL)";
}

TEST(SanitizePeerText, LongTextIsCutAtACharacterBoundary) {
  const std::string long_text(10'000, 'a');
  const std::string cut = sanitize_peer_text(long_text);
  EXPECT_EQ(cut, std::string(kPeerTextMaxBytes, 'a') + "\xE2\x80\xA6");
  const std::string cut_multibyte = sanitize_peer_text("ééé", 5);  // 2 bytes each
  EXPECT_EQ(cut_multibyte, "éé\xE2\x80\xA6");
}

TEST(SanitizePeerText, RandomBytesAlwaysGiveTextAJsonReportCanDump) {
  const unsigned seed = 16016;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 random(seed);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string bytes(random() % 300, '\0');
    for (char& c : bytes) c = static_cast<char>(random() & 0xFFu);
    const std::string clean = sanitize_peer_text(bytes);
    EXPECT_LE(clean.size(), kPeerTextMaxBytes + 3);
    const nlohmann::json report = {{"frame_id", clean}};
    EXPECT_NO_THROW((void)report.dump()) << "trial " << trial;
    EXPECT_EQ(sanitize_peer_text(clean, kPeerTextMaxBytes + 3), clean) << "sanitising is idempotent";
  }
}

}  // namespace
}  // namespace lapsurgie
