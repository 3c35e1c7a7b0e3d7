#include <gtest/gtest.h>

#include <stdexcept>

#include "common/genome.hpp"

namespace longjump {
namespace {

TEST(Genome, PacksMostSignificantBitFirst) {
  const Bits bits = {1, 0, 0, 0, 0, 0, 0, 1, 1, 1};
  const std::string packed = pack_bits(bits);
  ASSERT_EQ(packed.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(packed[0]), 0x81);
  EXPECT_EQ(static_cast<unsigned char>(packed[1]), 0xC0);  // padding bits zero
  EXPECT_EQ(unpack_bits(packed, bits.size()), bits);
}

TEST(Genome, RoundTripsThePaperGenomeLength) {
  Bits bits(1330);
  for (std::size_t i = 0; i < bits.size(); ++i)
    bits[i] = static_cast<std::uint8_t>((i * 7 + i / 3) % 2);
  const std::string packed = pack_bits(bits);
  EXPECT_EQ(packed.size(), 167u);  // ceil(1330 / 8)
  EXPECT_EQ(unpack_bits(packed, 1330), bits);
}

TEST(Genome, RejectsWrongLengthAndSetPaddingBits) {
  EXPECT_THROW(unpack_bits(std::string(3, '\0'), 10), std::invalid_argument);
  std::string packed = pack_bits(Bits(10, 0));
  packed[1] = 0x01;  // a padding bit
  EXPECT_THROW(unpack_bits(packed, 10), std::invalid_argument);
}

TEST(Genome, DecodesIntegerOverFullScale) {
  const GenomeLayout layout{3, 10};
  Bits bits(30, 0);
  for (int b = 0; b < 10; ++b) bits[static_cast<std::size_t>(10 + b)] = 1;  // gene 1: 1023
  bits[20] = 1;                                                             // gene 2: 512
  const auto values = decode_unit_genes(bits, layout);
  ASSERT_EQ(values.size(), 3u);
  EXPECT_EQ(values[0], 0.0);
  EXPECT_EQ(values[1], 1.0);
  EXPECT_DOUBLE_EQ(values[2], 512.0 / 1023.0);
}

TEST(Genome, DecodeRejectsMismatchedLayout) {
  EXPECT_THROW(decode_unit_genes(Bits(29), GenomeLayout{3, 10}), std::invalid_argument);
  EXPECT_THROW(decode_unit_genes(Bits(33), GenomeLayout{1, 33}), std::invalid_argument);
}

TEST(Genome, HexRoundTrip) {
  const std::string bytes = {'\x00', '\x7f', '\xff', '\x10'};
  EXPECT_EQ(to_hex(bytes), "007fff10");
  EXPECT_EQ(from_hex("007FFF10"), bytes);
  EXPECT_THROW(from_hex("abc"), std::invalid_argument);
  EXPECT_THROW(from_hex("zz"), std::invalid_argument);
}

}  // namespace
}  // namespace longjump
