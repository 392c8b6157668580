#include "lapsurgie/common/sanitize_text.hpp"

#include <cstdint>

namespace lapsurgie {
namespace {

constexpr std::string_view kReplacement = "\xEF\xBF\xBD";  // U+FFFD
constexpr std::string_view kEllipsis = "\xE2\x80\xA6";     // U+2026

struct Decoded {
  char32_t code_point = 0;
  std::size_t length = 1;  ///< bytes consumed; on an invalid sequence, its maximal valid prefix (>= 1)
  bool valid = false;
};

bool in(unsigned char byte, unsigned char low, unsigned char high) { return byte >= low && byte <= high; }

// RFC 3629 (Unicode table 3-7): the second byte's range depends on the first,
// which excludes overlong forms, surrogates and code points past U+10FFFF.
Decoded decode(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[at + k]); };
  const unsigned char lead = byte(0);
  if (lead < 0x80) return {lead, 1, true};
  std::size_t length = 0;
  unsigned char low = 0x80;
  unsigned char high = 0xBF;
  char32_t code_point = 0;
  if (in(lead, 0xC2, 0xDF)) {
    length = 2;
    code_point = lead & 0x1Fu;
  } else if (in(lead, 0xE0, 0xEF)) {
    length = 3;
    code_point = lead & 0x0Fu;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (in(lead, 0xF0, 0xF4)) {
    length = 4;
    code_point = lead & 0x07u;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return {};
  }
  for (std::size_t k = 1; k < length; ++k) {
    if (at + k >= text.size()) return {0, k, false};
    const unsigned char next = byte(k);
    if (!in(next, k == 1 ? low : 0x80, k == 1 ? high : 0xBF)) return {0, k, false};
    code_point = (code_point << 6) | (next & 0x3Fu);
  }
  return {code_point, length, true};
}

bool is_control(char32_t code_point) {
  return code_point < 0x20 || code_point == 0x7F || (code_point >= 0x80 && code_point <= 0x9F);
}

}  // namespace

std::string sanitize_peer_text(std::string_view text, std::size_t max_bytes) {
  std::string out;
  out.reserve(text.size() < max_bytes ? text.size() : max_bytes);
  std::size_t at = 0;
  while (at < text.size()) {
    const Decoded d = decode(text, at);
    const std::string_view piece =
        d.valid && !is_control(d.code_point) ? text.substr(at, d.length) : kReplacement;
    if (out.size() + piece.size() > max_bytes) {
      out += kEllipsis;
      break;
    }
    out += piece;
    at += d.length;
  }
  return out;
}

}  // namespace lapsurgie
