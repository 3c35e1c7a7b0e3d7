#include "common/genome.hpp"

#include <stdexcept>

namespace longjump {

std::string pack_bits(const Bits& bits) {
  std::string packed((bits.size() + 7) / 8, '\0');
  for (std::size_t i = 0; i < bits.size(); ++i) {
    if (bits[i] != 0) packed[i / 8] = static_cast<char>(packed[i / 8] | (0x80u >> (i % 8)));
  }
  return packed;
}

Bits unpack_bits(std::string_view packed, std::size_t n_bits) {
  const std::size_t want = (n_bits + 7) / 8;
  if (packed.size() != want) {
    throw std::invalid_argument("genome has " + std::to_string(packed.size()) +
                                " bytes, expected " + std::to_string(want) + " for " +
                                std::to_string(n_bits) + " bits");
  }
  Bits bits(n_bits);
  for (std::size_t i = 0; i < n_bits; ++i) {
    bits[i] = (static_cast<unsigned char>(packed[i / 8]) >> (7 - i % 8)) & 1u;
  }
  for (std::size_t i = n_bits; i < want * 8; ++i) {
    if ((static_cast<unsigned char>(packed[i / 8]) >> (7 - i % 8)) & 1u) {
      throw std::invalid_argument("genome padding bit " + std::to_string(i) +
                                  " is set; only the first " + std::to_string(n_bits) +
                                  " bits may be");
    }
  }
  return bits;
}

std::vector<double> decode_unit_genes(const Bits& bits, const GenomeLayout& layout) {
  if (layout.bits_per_gene == 0 || layout.bits_per_gene > 32) {
    throw std::invalid_argument("bits_per_gene is " + std::to_string(layout.bits_per_gene) +
                                ", allowed 1 to 32");
  }
  if (bits.size() != layout.total_bits()) {
    throw std::invalid_argument("genome has " + std::to_string(bits.size()) +
                                " bits, layout needs " + std::to_string(layout.total_bits()));
  }
  const double full_scale = static_cast<double>((std::uint64_t{1} << layout.bits_per_gene) - 1);
  std::vector<double> values(layout.genes);
  for (std::size_t g = 0; g < layout.genes; ++g) {
    std::uint64_t integer = 0;
    for (unsigned b = 0; b < layout.bits_per_gene; ++b) {
      integer = (integer << 1) | (bits[g * layout.bits_per_gene + b] & 1u);
    }
    values[g] = static_cast<double>(integer) / full_scale;
  }
  return values;
}

std::string to_hex(std::string_view bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(bytes.size() * 2);
  for (const char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    hex.push_back(kDigits[u >> 4]);
    hex.push_back(kDigits[u & 0xF]);
  }
  return hex;
}

namespace {
int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

std::string from_hex(std::string_view hex) {
  if (hex.size() % 2 != 0) {
    throw std::invalid_argument("hex string has odd length " + std::to_string(hex.size()));
  }
  std::string bytes(hex.size() / 2, '\0');
  for (std::size_t i = 0; i < hex.size(); ++i) {
    const int v = hex_value(hex[i]);
    if (v < 0) {
      throw std::invalid_argument("hex string has a non-hex character at position " +
                                  std::to_string(i));
    }
    bytes[i / 2] = static_cast<char>(bytes[i / 2] | (i % 2 == 0 ? v << 4 : v));
  }
  return bytes;
}

}  // namespace longjump
