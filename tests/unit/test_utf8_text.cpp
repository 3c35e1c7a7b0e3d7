// common/utf8_text.hpp against RFC 3629's well-formed byte sequences (its section 4, and the
// examples of its section 7), and against protobuf's own check: a Result carrying the text
// parses back.
#include <gtest/gtest.h>

#include <string>

#include "common/utf8_text.hpp"
#include "common/wire_limits.hpp"
#include "longjump/v1/wire.pb.h"

namespace longjump {
namespace {

TEST(Utf8Prefix, AsciiAndWholeCharactersPassUnchanged) {
  EXPECT_EQ(utf8_prefix("joint angle", 100), "joint angle");
  const std::string mixed = "\xCE\x91\xE2\x89\xA2\xF0\x9F\x98\x80 30\xC2\xB0";  // Α≢😀 30°
  EXPECT_EQ(utf8_prefix(mixed, 100), mixed);
}

TEST(Utf8Prefix, TheCutFallsBetweenCharacters) {
  const std::string degrees = "30\xC2\xB0";  // "30°": the degree sign is 2 bytes
  EXPECT_EQ(utf8_prefix(degrees, 3), "30");
  EXPECT_EQ(utf8_prefix(degrees, 4), degrees);
  const std::string emoji = "\xF0\x9F\x98\x80";
  for (std::size_t n = 0; n < 4; ++n) EXPECT_EQ(utf8_prefix(emoji, n), "") << n;
}

TEST(Utf8Prefix, IllFormedBytesBecomeQuestionMarks) {
  EXPECT_EQ(utf8_prefix(std::string("a\xFF"
                                    "b",
                                    3),
                        10),
            "a?b");
  EXPECT_EQ(utf8_prefix("\xC0\xAF", 10), "??");            // overlong '/'
  EXPECT_EQ(utf8_prefix("\xED\xA0\x80", 10), "???");       // a surrogate, U+D800
  EXPECT_EQ(utf8_prefix("\xF4\x90\x80\x80", 10), "????");  // past U+10FFFF
  EXPECT_EQ(utf8_prefix("\xE2\x89", 10), "??");            // cut short in the input
}

// What the master would receive: the worker's error text, cut to the wire's limit, in a Result
// that protobuf parses (a cut inside the last character made it refuse the whole message).
TEST(Utf8Prefix, AResultWithALongNonAsciiErrorParsesBack) {
  // "yy" then "x°x°...": a cut at 4096 bytes falls after the first byte of a degree sign.
  std::string error = "yy";
  while (error.size() <= kMaxErrorTextBytes) error += "x\xC2\xB0";
  for (const std::size_t limit : {kMaxErrorTextBytes, kMaxErrorTextBytes - 1}) {
    v1::Result result;
    result.set_error(utf8_prefix(error, limit));
    EXPECT_LE(result.error().size(), limit);
    EXPECT_GE(result.error().size(), limit - 2);
    v1::Result back;
    EXPECT_TRUE(back.ParseFromString(result.SerializeAsString())) << limit;
  }
  v1::Result cut_by_bytes;
  cut_by_bytes.set_error(error.substr(0, kMaxErrorTextBytes));
  v1::Result back;
  EXPECT_FALSE(back.ParseFromString(cut_by_bytes.SerializeAsString()))
      << "the byte cut should land inside a character here, or the test shows nothing";
}

// Text a peer chose goes into the master's log lines: a newline in it would end the line and
// let the peer write the next one (log forging), an escape would drive the terminal. Each control
// character (Unicode's C0, DEL and C1 sets) becomes a visible escape; printable text, UTF-8
// included, is kept as it is.
TEST(PrintableText, ControlCharactersBecomeVisibleEscapesAndTheRestIsKept) {
  EXPECT_EQ(printable_text("worker-a:17:ff"), "worker-a:17:ff");
  EXPECT_EQ(printable_text("30\xC2\xB0 \xCE\x91"), "30\xC2\xB0 \xCE\x91");  // 30° Α
  EXPECT_EQ(printable_text("a\nb"), "a\\x0ab");
  EXPECT_EQ(printable_text("x\r\n2026-12-25 info [master] run complete"),
            "x\\x0d\\x0a2026-12-25 info [master] run complete");
  EXPECT_EQ(printable_text("\x1b[31mred"), "\\x1b[31mred");
  EXPECT_EQ(printable_text(std::string("\0\x7f", 2)), "\\x00\\x7f");
  EXPECT_EQ(printable_text("\xC2\x9B"
                           "31m"),
            "\\u009b31m");                            // C1's CSI
  EXPECT_EQ(printable_text("\xC2\xA0"), "\xC2\xA0");  // U+00A0 is not a control
  EXPECT_EQ(printable_text("end\xC2"), "end\xC2");    // a lone lead byte at the end is not C1
  EXPECT_EQ(printable_text("C:\\x0a"), "C:\\\\x0a");  // typed, not an escaped newline
}

TEST(PrintableText, TheFirstControlCharacterIsFound) {
  EXPECT_EQ(first_control_character("vm:17:ab"), std::string_view::npos);
  EXPECT_EQ(first_control_character("vm\t17"), 2u);
  EXPECT_EQ(first_control_character("ab\xC2\x85"), 2u);  // NEL
  EXPECT_EQ(first_control_character("\xC2\xB0"), std::string_view::npos);
}

}  // namespace
}  // namespace longjump
