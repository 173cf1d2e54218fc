// Well-formed UTF-8 (RFC 3629), for text from outside that goes where malformed UTF-8 does harm:
// the server's JSON (nlohmann throws on it) and the hand files' URDF (TinyXML 2.6, under
// liburdfdom, reads past the end of its buffer on a truncated or stray multi-byte sequence:
// fuzz_hand, session 9).
#pragma once

#include <cstddef>
#include <string_view>

namespace prehend {

/// The length (1-4) of the well-formed UTF-8 sequence that starts at `text[at]`, or 0 when the
/// bytes there are not one (a stray continuation byte, a truncated, overlong or surrogate
/// sequence, a code point past U+10FFFF).
inline std::size_t utf8_sequence_length(std::string_view text, std::size_t at) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data()) + at;
  const unsigned char c = s[0];
  const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
  bool ok = n > 0 && at + n <= text.size();
  for (std::size_t k = 1; ok && k < n; ++k) ok = (s[k] & 0xc0) == 0x80;
  if (ok && n == 2) ok = c >= 0xc2;  // overlong
  if (ok && n == 3) ok = !(c == 0xe0 && s[1] < 0xa0) && !(c == 0xed && s[1] >= 0xa0);
  if (ok && n == 4) ok = !(c == 0xf0 && s[1] < 0x90) && !(c == 0xf4 && s[1] >= 0x90) && c <= 0xf4;
  return ok ? n : 0;
}

/// The offset of the first byte of `text` that is not part of well-formed UTF-8, or npos.
inline std::size_t first_invalid_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence_length(text, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string_view::npos;
}

}  // namespace prehend
