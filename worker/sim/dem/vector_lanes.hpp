// Several contacts side by side for contact_law_lanes.hpp: GCC's generic vectors of doubles,
// which the compiler lowers to the instruction set of the translation unit that includes this
// (two lanes: one SSE2 register on x86-64; four: one AVX register with -mavx2). Each operation is
// the scalar one lane by lane, to the bit: IEEE arithmetic, square root and division are correctly
// rounded in every instruction set, max and min are the comparisons std::max and std::min make, abs
// and copysign are the sign bit. Internal linkage, as contact_law_lanes.hpp says why.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace longjump::sim::dem {
namespace {  // NOLINT(cert-dcl59-cpp, google-build-namespaces): internal linkage, above

/// W doubles side by side, as wide as the instruction set's registers: wider, GCC passes them
/// through memory (eight lanes on AVX2 were twice as slow as four, four on SSE2 1.7 times slower
/// than one contact at a time; two on SSE2 are faster than one).
template <std::size_t W>
struct VectorOf;  // GCC drops a vector_size that depends on a template parameter: one each
template <>
struct VectorOf<2> {
  typedef double type __attribute__((vector_size(16)));  // NOLINT(modernize-use-using)
};
template <>
struct VectorOf<4> {
  typedef double type __attribute__((vector_size(32)));  // NOLINT(modernize-use-using)
};

template <std::size_t W>
struct VectorLanes {
  using V = typename VectorOf<W>::type;
  using Mask = decltype(V{} < V{});  // each lane all ones (true) or zero
  static constexpr std::size_t kWidth = W;
  static constexpr std::int64_t kSignBit = std::int64_t{1} << 63;

  static V max(V a, V b) { return a < b ? b : a; }
  static V min(V a, V b) { return b < a ? b : a; }
  static V abs(V a) { return reinterpret_cast<V>(bits(a) & ~sign_mask()); }
  static V copysign(V magnitude, V sign) {
    return reinterpret_cast<V>((bits(magnitude) & ~sign_mask()) | (bits(sign) & sign_mask()));
  }
  static V select(Mask m, V a, V b) { return m ? a : b; }
  static V sqrt(V a) {
#if defined(__AVX__)
    using Part = __m256d;
    constexpr auto root = [](Part r) { return _mm256_sqrt_pd(r); };
#elif defined(__SSE2__)
    using Part = __m128d;
    constexpr auto root = [](Part r) { return _mm_sqrt_pd(r); };
#endif
#if defined(__SSE2__)
    static_assert(sizeof(V) % sizeof(Part) == 0);
    Part part[sizeof(V) / sizeof(Part)];
    std::memcpy(part, &a, sizeof a);
    for (Part& r : part) r = root(r);
    std::memcpy(&a, part, sizeof a);
#else
    for (std::size_t l = 0; l < W; ++l) a[l] = __builtin_sqrt(a[l]);
#endif
    return a;
  }
  static Mask either(Mask a, Mask b) {
    return a | b;
  }
  template <class F>
  static V build(F&& lane) {
    return build(lane, std::make_index_sequence<W>{});
  }
  struct Lanes {
    std::int64_t set[W];
    bool operator[](std::size_t l) const { return set[l] != 0; }
  };
  static Lanes lanes_of(Mask m) {
    Lanes out;
    std::memcpy(out.set, &m, sizeof m);
    return out;
  }

 private:
  template <class F, std::size_t... L>
  static V build(F& lane, std::index_sequence<L...>) {
    return V{lane(L)...};
  }
  static Mask bits(V a) {
    return reinterpret_cast<Mask>(a);
  }
  static Mask sign_mask() {
    return Mask{} | kSignBit;
  }
};

}  // namespace
}  // namespace longjump::sim::dem
