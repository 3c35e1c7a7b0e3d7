// SPEA2 mating selection and variation: tournament, two-point crossover, bit-flip mutation.
// Statistical checks use fixed seeds, so they cannot flake; tolerances are 5 binomial standard
// deviations so that a correct implementation passes for essentially any seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/genome.hpp"
#include "common/rng.hpp"
#include "master/spea2/spea2.hpp"
#include "tests/unit/expect_invalid.hpp"

namespace longjump::spea2 {
namespace {

using testing_support::expect_invalid;

// |count - n p| within 5 standard deviations of Binomial(n, p).
void expect_binomial(std::size_t count, std::size_t n, double p, const char* what) {
  const double mean = static_cast<double>(n) * p;
  const double sd = std::sqrt(static_cast<double>(n) * p * (1.0 - p));
  EXPECT_NEAR(static_cast<double>(count), mean, 5.0 * sd) << what;
}

// True when both generators will produce the same next outputs (compares copies).
bool same_state(Rng a, Rng b) {
  for (int i = 0; i < 4; ++i) {
    if (a.next_u64() != b.next_u64()) return false;
  }
  return true;
}

std::size_t count_ones(const Bits& bits) {
  std::size_t n = 0;
  for (const auto b : bits) n += b;
  return n;
}

// ---- binary tournament ---------------------------------------------------------------------

// Replays the documented draws (below(n) for the first member, then for the second) and checks
// that the fitter one is returned, the lower index on equal F.
TEST(BinaryTournament, PicksLowerFOfTheTwoDrawn) {
  const std::vector<double> f{2.5, 0.3, 0.3, 1.0, 0.7};
  Rng rng(42, 0);
  Rng replay = rng;
  const auto picks = binary_tournament(f, 500, rng);
  ASSERT_EQ(picks.size(), 500u);
  std::size_t equal_f_pairs = 0;
  for (const std::size_t pick : picks) {
    const auto a = static_cast<std::size_t>(replay.below(f.size()));
    const auto b = static_cast<std::size_t>(replay.below(f.size()));
    const std::size_t expected = f[a] < f[b] ? a : f[b] < f[a] ? b : std::min(a, b);
    EXPECT_EQ(pick, expected) << "drew " << a << " and " << b;
    if (a != b && f[a] == f[b]) ++equal_f_pairs;
  }
  EXPECT_GT(equal_f_pairs, 0u);          // the tie rule was exercised
  EXPECT_TRUE(same_state(rng, replay));  // exactly two draws per pick
}

// With replacement the worst of three can still win, when it is drawn twice: P = 1/9.
//   P(best) = 1 - (2/3)^2 = 5/9, P(middle) = 2 * (1/3)(1/3) + (1/3)^2 = 3/9, P(worst) = 1/9.
// Without replacement the worst would never be picked.
TEST(BinaryTournament, WithReplacementFrequencies) {
  const std::vector<double> f{0.1, 0.2, 0.3};
  Rng rng(7, 3);
  const std::size_t n = 90000;
  const auto picks = binary_tournament(f, n, rng);
  std::size_t counts[3] = {0, 0, 0};
  for (const std::size_t p : picks) ++counts[p];
  expect_binomial(counts[0], n, 5.0 / 9.0, "best");
  expect_binomial(counts[1], n, 3.0 / 9.0, "middle");
  expect_binomial(counts[2], n, 1.0 / 9.0, "worst");
}

TEST(BinaryTournament, MorePicksThanMembersAndSingleMember) {
  Rng rng(1, 1);
  const auto picks = binary_tournament({0.5}, 10, rng);
  EXPECT_EQ(picks, std::vector<std::size_t>(10, 0));
}

TEST(BinaryTournament, ZeroPicksDrawNothing) {
  Rng rng(1, 1);
  const Rng before = rng;
  EXPECT_TRUE(binary_tournament({}, 0, rng).empty());
  EXPECT_TRUE(binary_tournament({1.0, 2.0}, 0, rng).empty());
  EXPECT_TRUE(same_state(rng, before));
}

TEST(BinaryTournament, BadArgumentsThrow) {
  Rng rng(1, 1);
  expect_invalid([&] { binary_tournament({}, 3, rng); }, "empty");
  expect_invalid(
      [&] {
        binary_tournament({1.0, std::numeric_limits<double>::quiet_NaN()}, 3, rng);
      },
      "archive_fitness[1]");
}

// ---- two-point crossover -------------------------------------------------------------------

// All-zero against all-one parents: after crossover a holds ones exactly on one contiguous
// segment [c1, c2) with 1 <= c1 < c2 <= L-1, and b is its complement.
TEST(TwoPointCrossover, SwapsOneContiguousInnerSegment) {
  const std::size_t len = 20;
  Rng rng(99, 0);
  for (int trial = 0; trial < 2000; ++trial) {
    Bits a(len, 0);
    Bits b(len, 1);
    two_point_crossover(a, b, rng);
    std::size_t first = len;
    std::size_t last = 0;
    for (std::size_t i = 0; i < len; ++i) {
      ASSERT_EQ(a[i] + b[i], 1) << "position " << i;  // one of each per position
      if (a[i] == 1) {
        first = std::min(first, i);
        last = i;
      }
    }
    ASSERT_LT(first, len) << "no bits swapped";
    EXPECT_GE(first, 1u);
    EXPECT_LE(last, len - 2);  // c2 <= L-1, so bit L-1 never moves
    EXPECT_EQ(count_ones(a), last - first + 1) << "segment not contiguous";
  }
}

TEST(TwoPointCrossover, ConservesTheBitsOfEveryPosition) {
  Rng rng(5, 5);
  for (int trial = 0; trial < 500; ++trial) {
    const auto parents = random_population(2, 37, rng);
    Bits a = parents[0];
    Bits b = parents[1];
    two_point_crossover(a, b, rng);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(std::minmax(a[i], b[i]), std::minmax(parents[0][i], parents[1][i])) << i;
      // Each position is either untouched or exchanged as a whole.
      EXPECT_TRUE((a[i] == parents[0][i] && b[i] == parents[1][i]) ||
                  (a[i] == parents[1][i] && b[i] == parents[0][i]));
    }
  }
}

// L = 5: cut points in {1, 2, 3, 4}, so 6 equally likely pairs (c1, c2).
TEST(TwoPointCrossover, CutPairsAreUniform) {
  const std::size_t len = 5;
  const std::size_t n = 60000;
  Rng rng(2024, 9);
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> counts;
  for (std::size_t t = 0; t < n; ++t) {
    Bits a(len, 0);
    Bits b(len, 1);
    two_point_crossover(a, b, rng);
    std::size_t c1 = len;
    std::size_t c2 = 0;
    for (std::size_t i = 0; i < len; ++i) {
      if (a[i] == 1) {
        c1 = std::min(c1, i);
        c2 = i + 1;
      }
    }
    ++counts[{c1, c2}];
  }
  ASSERT_EQ(counts.size(), 6u);
  for (const auto& [cut, count] : counts) {
    EXPECT_GE(cut.first, 1u);
    EXPECT_LE(cut.second, len - 1);
    expect_binomial(count, n, 1.0 / 6.0, "cut pair");
  }
}

// L = 3 has a single pair of cuts (1, 2): only the middle bit is exchanged.
TEST(TwoPointCrossover, LengthThreeSwapsTheMiddleBit) {
  Rng rng(3, 3);
  Bits a{0, 0, 0};
  Bits b{1, 1, 1};
  two_point_crossover(a, b, rng);
  EXPECT_EQ(a, (Bits{0, 1, 0}));
  EXPECT_EQ(b, (Bits{1, 0, 1}));
}

TEST(TwoPointCrossover, ShortGenomesUntouchedAndNothingDrawn) {
  Rng rng(3, 3);
  const Rng before = rng;
  Bits a{0, 0};
  Bits b{1, 1};
  two_point_crossover(a, b, rng);
  EXPECT_EQ(a, (Bits{0, 0}));
  EXPECT_EQ(b, (Bits{1, 1}));
  Bits e1, e2;
  two_point_crossover(e1, e2, rng);
  EXPECT_TRUE(same_state(rng, before));
}

TEST(TwoPointCrossover, MismatchedLengthsThrow) {
  Rng rng(3, 3);
  Bits a(10, 0);
  Bits b(11, 1);
  expect_invalid([&] { two_point_crossover(a, b, rng); }, "same length");
}

// ---- bit-flip mutation ---------------------------------------------------------------------

TEST(BitFlipMutation, RateZeroChangesNothing) {
  Rng rng(11, 0);
  const Bits original = random_population(1, 1000, rng)[0];
  Bits bits = original;
  bit_flip_mutation(bits, 0.0, rng);
  EXPECT_EQ(bits, original);
}

TEST(BitFlipMutation, RateOneFlipsEveryBit) {
  Rng rng(11, 0);
  const Bits original = random_population(1, 1000, rng)[0];
  Bits bits = original;
  bit_flip_mutation(bits, 1.0, rng);
  for (std::size_t i = 0; i < bits.size(); ++i) EXPECT_EQ(bits[i], 1 - original[i]) << i;
}

// 200000 bits at rate 0.02: expected 4000 flips, sd = sqrt(200000 * 0.02 * 0.98) = 62.6.
TEST(BitFlipMutation, EmpiricalFrequencyMatchesRate) {
  Rng rng(31337, 2);
  Bits bits(200000, 0);
  bit_flip_mutation(bits, 0.02, rng);
  expect_binomial(count_ones(bits), bits.size(), 0.02, "flips");
}

// One draw per bit whatever the rate, so the stream position after a mutation is known.
TEST(BitFlipMutation, OneDrawPerBit) {
  Rng rng(8, 8);
  Rng expected = rng;
  Bits bits(123, 0);
  bit_flip_mutation(bits, 0.0, rng);
  for (int i = 0; i < 123; ++i) expected.next_u64();
  EXPECT_TRUE(same_state(rng, expected));
}

TEST(BitFlipMutation, RateOutsideUnitIntervalThrows) {
  Rng rng(1, 1);
  Bits bits(8, 0);
  expect_invalid([&] { bit_flip_mutation(bits, -0.01, rng); }, "rate");
  expect_invalid([&] { bit_flip_mutation(bits, 1.5, rng); }, "[0, 1]");
  expect_invalid([&] { bit_flip_mutation(bits, std::numeric_limits<double>::quiet_NaN(), rng); },
                 "rate");
}

// ---- offspring -----------------------------------------------------------------------------

struct Archive {
  std::vector<Bits> genomes;
  std::vector<double> fitness;
};

Archive sample_archive(std::size_t size, std::size_t n_bits) {
  Rng rng(555, 0);
  Archive a;
  a.genomes = random_population(size, n_bits, rng);
  for (std::size_t i = 0; i < size; ++i) a.fitness.push_back(rng.uniform01());
  return a;
}

TEST(MakeOffspring, SameSeedSameOffspring) {
  const Archive ar = sample_archive(12, 40);
  const VariationSettings s{};
  Rng r1(2001, 17);
  Rng r2(2001, 17);
  Rng r3(2001, 18);
  const auto o1 = make_offspring(ar.genomes, ar.fitness, 20, s, r1);
  const auto o2 = make_offspring(ar.genomes, ar.fitness, 20, s, r2);
  const auto o3 = make_offspring(ar.genomes, ar.fitness, 20, s, r3);
  EXPECT_EQ(o1, o2);
  EXPECT_NE(o1, o3);
}

// The documented draw order, rebuilt from the public pieces on a copy of the stream.
TEST(MakeOffspring, FollowsTheDocumentedDrawOrder) {
  const Archive ar = sample_archive(9, 25);
  const VariationSettings s{0.7, 0.05};
  for (const std::size_t pop : {0u, 1u, 2u, 7u, 10u}) {
    Rng rng(4242, pop);
    Rng replay = rng;
    const auto children = make_offspring(ar.genomes, ar.fitness, pop, s, rng);
    const auto picks = binary_tournament(ar.fitness, pop, replay);
    std::vector<Bits> expected;
    for (std::size_t p = 0; p < pop; p += 2) {
      Bits x = ar.genomes[picks[p]];
      if (p + 1 == pop) {
        bit_flip_mutation(x, s.mutation_rate, replay);
        expected.push_back(x);
        break;
      }
      Bits y = ar.genomes[picks[p + 1]];
      if (replay.bernoulli(s.crossover_rate)) two_point_crossover(x, y, replay);
      bit_flip_mutation(x, s.mutation_rate, replay);
      bit_flip_mutation(y, s.mutation_rate, replay);
      expected.push_back(x);
      expected.push_back(y);
    }
    EXPECT_EQ(children, expected) << "population " << pop;
    EXPECT_TRUE(same_state(rng, replay)) << "population " << pop;
  }
}

// Without crossover and mutation the children are exactly the tournament winners.
TEST(MakeOffspring, NoVariationCopiesTournamentWinners) {
  const Archive ar = sample_archive(6, 16);
  Rng rng(9, 9);
  Rng replay = rng;
  const auto children = make_offspring(ar.genomes, ar.fitness, 11, {0.0, 0.0}, rng);
  const auto picks = binary_tournament(ar.fitness, 11, replay);
  ASSERT_EQ(children.size(), 11u);
  for (std::size_t i = 0; i < children.size(); ++i) EXPECT_EQ(children[i], ar.genomes[picks[i]]);
}

// With certain crossover every pair of children holds, position by position, the bits of its
// two parents; mutation 0 keeps that observable.
TEST(MakeOffspring, PairsAreRecombinedParents) {
  const Archive ar = sample_archive(6, 16);
  Rng rng(10, 10);
  Rng replay = rng;
  const auto children = make_offspring(ar.genomes, ar.fitness, 8, {1.0, 0.0}, rng);
  const auto picks = binary_tournament(ar.fitness, 8, replay);
  for (std::size_t p = 0; p < 8; p += 2) {
    const Bits& pa = ar.genomes[picks[p]];
    const Bits& pb = ar.genomes[picks[p + 1]];
    for (std::size_t i = 0; i < pa.size(); ++i) {
      EXPECT_EQ(std::minmax(children[p][i], children[p + 1][i]), std::minmax(pa[i], pb[i]));
    }
  }
}

TEST(MakeOffspring, BadArgumentsThrow) {
  const Archive ar = sample_archive(4, 8);
  Rng rng(1, 1);
  expect_invalid(
      [&] {
        make_offspring(ar.genomes, ar.fitness, 4, {1.2, 0.02}, rng);
      },
      "crossover_rate");
  expect_invalid(
      [&] {
        make_offspring(ar.genomes, ar.fitness, 4, {1.0, -1.0}, rng);
      },
      "mutation_rate");
  expect_invalid([&] { make_offspring(ar.genomes, {0.1, 0.2}, 4, {}, rng); }, "must match");
  auto ragged = ar.genomes;
  ragged[2].push_back(1);
  expect_invalid([&] { make_offspring(ragged, ar.fitness, 4, {}, rng); }, "genome 2");
  expect_invalid([&] { make_offspring({}, {}, 4, {}, rng); }, "empty");
  EXPECT_TRUE(make_offspring({}, {}, 0, {}, rng).empty());
}

// ---- random population ---------------------------------------------------------------------

TEST(RandomPopulation, ShapeDeterminismAndBalance) {
  Rng r1(77, 0);
  Rng r2(77, 0);
  const auto p1 = random_population(50, 2000, r1);
  const auto p2 = random_population(50, 2000, r2);
  EXPECT_EQ(p1, p2);
  ASSERT_EQ(p1.size(), 50u);
  std::size_t ones = 0;
  for (const auto& g : p1) {
    ASSERT_EQ(g.size(), 2000u);
    for (const auto b : g) ASSERT_TRUE(b == 0 || b == 1);
    ones += count_ones(g);
  }
  expect_binomial(ones, 50 * 2000, 0.5, "ones");
  EXPECT_TRUE(random_population(0, 10, r1).empty());
}

}  // namespace
}  // namespace longjump::spea2
