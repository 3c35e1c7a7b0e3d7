// The genome codec: bit strings, their packed wire form, and their decoding into control values.
//
// A genome is `genes * bits_per_gene` bits, gene-major, most significant bit first. Gene i's
// value is integer / (2^bits - 1), in [0, 1] (docs/design.md §1). On the wire the bits are packed
// eight to a byte, most significant first, the unused low bits of the last byte zero.
//
// Must never: know about problems, sockets or files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace longjump {

/// One element per bit, each 0 or 1. Kept unpacked because the GA flips and crosses bits.
using Bits = std::vector<std::uint8_t>;

struct GenomeLayout {
  std::size_t genes = 0;       // number of decision variables
  unsigned bits_per_gene = 0;  // 1 ... 32
  std::size_t total_bits() const { return genes * bits_per_gene; }
  std::size_t packed_bytes() const { return (total_bits() + 7) / 8; }
};

/// Packs 0/1 bits into bytes, most significant bit first.
std::string pack_bits(const Bits& bits);

/// Inverse of pack_bits. Throws std::invalid_argument when `packed` does not hold exactly
/// `n_bits` bits (wrong length, or padding bits set), naming both sizes.
Bits unpack_bits(std::string_view packed, std::size_t n_bits);

/// Gene values integer / (2^bits - 1) in [0, 1]. Throws std::invalid_argument if the bit count
/// does not match the layout.
std::vector<double> decode_unit_genes(const Bits& bits, const GenomeLayout& layout);

/// Lower-case hexadecimal of bytes (two characters a byte).
std::string to_hex(std::string_view bytes);

/// Inverse of to_hex (accepts upper or lower case). Throws std::invalid_argument on an odd
/// length or a non-hex character, naming its position.
std::string from_hex(std::string_view hex);

}  // namespace longjump
