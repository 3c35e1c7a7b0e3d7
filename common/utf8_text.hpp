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

/// The bytes of the control character at text[i]: 1 for C0 (U+0000-U+001F) or DEL, 2 for C1
/// (U+0080-U+009F, as UTF-8), 0 for anything else.
inline std::size_t control_character_bytes(std::string_view text, std::size_t i) {
  const auto b = static_cast<unsigned char>(text[i]);
  if (b < 0x20 || b == 0x7f) return 1;
  if (b != 0xc2 || i + 1 >= text.size()) return 0;
  const auto c = static_cast<unsigned char>(text[i + 1]);
  return c >= 0x80 && c <= 0x9f ? 2 : 0;
}

/// The first byte of `text` that starts a control character, or npos if none.
inline std::size_t first_control_character(std::string_view text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (control_character_bytes(text, i) != 0) return i;
  }
  return std::string_view::npos;
}

/// `text` fit for one line of a log or a terminal: each control character becomes a visible
/// escape (\x0a, \x7f, \u009b) and a backslash is doubled, so that text a peer chose (a worker's
/// id or error) cannot end a log line and forge the next one, nor send a terminal an escape
/// sequence, and an escape cannot be told from the same characters typed. Everything else is
/// copied as it is.
inline std::string printable_text(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::size_t n = control_character_bytes(text, i);
    if (text[i] == '\\') {
      out += "\\\\";
      continue;
    }
    if (n == 0) {
      out += text[i];
      continue;
    }
    const auto code = static_cast<unsigned char>(text[i + n - 1]);
    out += n == 1 ? "\\x" : "\\u00";
    out += kHex[code >> 4];
    out += kHex[code & 0xf];
    i += n - 1;
  }
  return out;
}

}  // namespace longjump
