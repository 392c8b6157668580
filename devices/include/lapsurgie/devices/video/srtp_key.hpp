#pragma once
// The SRTP master key of the endoscope stream (docs/security.md "Video
// (SRTP)"): 30 bytes, the AES-128 master key (16) followed by the master
// salt (14), for AES-128-ICM + HMAC-SHA1-80 on RTP and RTCP alike.
//
// Key file: one line of exactly 60 hex digits (a final newline allowed, no
// other text), a regular file readable by its owner only (mode 0600 or
// stricter). The key's bytes are never logged nor put in a message or a
// pipeline description.

#include <array>
#include <cstdint>
#include <string>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::devices::video {

struct SrtpKey {
  static constexpr std::size_t kBytes = 30;  ///< master key 16 + master salt 14
  std::array<std::uint8_t, kBytes> bytes{};
};

/// Reads a key file; the error names the file and the rule it breaks
/// (length, a non-hex character, group/world access), never its content.
Expected<SrtpKey> load_srtp_key(const std::string& path);

/// The key file of a keystore: KEYSTORE/video/srtp.key.
std::string keystore_srtp_key_path(const std::string& keystore_dir);

/// KEYSTORE/video/srtp.key, created (30 bytes from getrandom(), mode 0600,
/// KEYSTORE/video mode 0700) when absent, checked like load_srtp_key when
/// present. KEYSTORE must exist. Two processes creating it at once agree on
/// one key (the file appears atomically, never overwritten). Returns its path.
Expected<std::string> ensure_keystore_srtp_key(const std::string& keystore_dir);

/// A new key from getrandom() as key-file text (60 hex digits and a newline).
Expected<std::string> random_srtp_key_text();

}  // namespace lapsurgie::devices::video
