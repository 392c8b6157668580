#pragma once
// Text that another process sent (a frame id, a state string, a message):
// made safe to compare, log, show and put into a JSON report. nlohmann's
// dump() throws on invalid UTF-8 and a newline in a log line forges a line.

#include <cstddef>
#include <string>
#include <string_view>

namespace lapsurgie {

/// Longer peer text is cut: frame ids and states are a few bytes; a message
/// of this length is already more than a report line needs.
inline constexpr std::size_t kPeerTextMaxBytes = 256;

/// `text` with every invalid UTF-8 sequence (stray or truncated bytes,
/// overlong forms, surrogates, beyond U+10FFFF) and every control character
/// (C0 including tab and newline, DEL, C1) replaced by U+FFFD, then cut at a
/// character boundary to at most `max_bytes` bytes plus a trailing "…" when
/// something was cut. Valid, printable text comes back unchanged, so
/// comparisons with expected names still hold.
std::string sanitize_peer_text(std::string_view text, std::size_t max_bytes = kPeerTextMaxBytes);

}  // namespace lapsurgie
