// Text a peer or an exception produced, made fit for a protobuf `string` field: proto3 refuses
// to parse a message whose string is not UTF-8, so a worker's Result with a bad error text was
// dropped whole by the master (as not protobuf), and its task waited out its lease (600 s).
// Such text comes from exceptions (file names, a library's message) and from a cut at a byte
// limit that can fall inside a character.
//
// Header-only, pure.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>

namespace longjump {

/// At most `max_bytes` of `text` as valid UTF-8: each byte that starts no well-formed sequence
/// (RFC 3629: no overlong form, no surrogate, nothing past U+10FFFF) becomes '?', and the cut
/// falls between characters.
inline std::string utf8_prefix(std::string_view text, std::size_t max_bytes) {
  std::string out;
  out.reserve(std::min(text.size(), max_bytes));
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char b = byte(i);
    std::size_t length = 0;  // of the well-formed sequence starting at i, 0 if none
    if (b < 0x80) {
      length = 1;
    } else {
      std::size_t n = 0;
      unsigned char low = 0x80, high = 0xBF;  // the second byte's range (RFC 3629, section 4)
      if (b >= 0xC2 && b <= 0xDF) {
        n = 2;
      } else if (b >= 0xE0 && b <= 0xEF) {
        n = 3;
        if (b == 0xE0) low = 0xA0;
        if (b == 0xED) high = 0x9F;
      } else if (b >= 0xF0 && b <= 0xF4) {
        n = 4;
        if (b == 0xF0) low = 0x90;
        if (b == 0xF4) high = 0x8F;
      }
      bool ok = n > 0 && i + n <= text.size();
      for (std::size_t k = 1; ok && k < n; ++k) {
        const unsigned char c = byte(i + k);
        ok = k == 1 ? (c >= low && c <= high) : (c >= 0x80 && c <= 0xBF);
      }
      length = ok ? n : 0;
    }
    const std::size_t taken = length == 0 ? 1 : length;
    if (out.size() + taken > max_bytes) break;
    if (length == 0) {
      out += '?';
    } else {
      out.append(text.substr(i, length));
    }
    i += taken;
  }
  return out;
}

}  // namespace longjump
