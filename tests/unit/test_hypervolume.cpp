// Exact hypervolume against hand-computed areas and volumes and analytic fronts.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/rng.hpp"
#include "master/spea2/hypervolume.hpp"
#include "tests/unit/expect_invalid.hpp"

namespace longjump::spea2 {
namespace {

using Points = std::vector<std::vector<double>>;

using testing_support::expect_invalid;

// ---- 2-D -----------------------------------------------------------------------------------

TEST(Hypervolume2D, EmptySetIsZero) {
  EXPECT_EQ(hypervolume({}, {1.0, 1.0}), 0.0);
  EXPECT_EQ(hypervolume({}, {1.0, 1.0, 1.0}), 0.0);
}

// (1,2) to (4,6): a 3 x 4 rectangle.
TEST(Hypervolume2D, SinglePointIsARectangle) {
  EXPECT_DOUBLE_EQ(hypervolume({{1, 2}}, {4, 6}), 12.0);
}

// (1,3) and (2,1) with reference (4,4):
//   [1,4] x [3,4] = 3, [2,4] x [1,4] = 6, overlap [2,4] x [3,4] = 2 -> union 3 + 6 - 2 = 7.
TEST(Hypervolume2D, TwoPointsUnion) {
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {2, 1}}, {4, 4}), 7.0);
  EXPECT_DOUBLE_EQ(hypervolume({{2, 1}, {1, 3}}, {4, 4}), 7.0);
}

TEST(Hypervolume2D, DominatedAndDuplicatePointsAddNothing) {
  // (3,3) is dominated by (2,1); (2,3) by both; (2,1) repeated; (1,3) repeated.
  EXPECT_DOUBLE_EQ(hypervolume({{3, 3}, {1, 3}, {2, 1}, {2, 3}, {2, 1}, {1, 3}}, {4, 4}), 7.0);
  // Points sharing one coordinate: (1,3) and (1,2): the second dominates the first.
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {1, 2}}, {4, 4}), 6.0);
}

// A point beyond the reference in one objective lies outside the box: counting it naively
// would add a negative or spurious area. Points on the reference boundary add zero.
TEST(Hypervolume2D, PointsNotStrictlyBetterThanReferenceAreIgnored) {
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {2, 1}, {5, 0}}, {4, 4}), 7.0);
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {2, 1}, {0, 5}}, {4, 4}), 7.0);
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {2, 1}, {4, 0}, {0, 4}}, {4, 4}), 7.0);
  EXPECT_EQ(hypervolume({{5, 5}, {4, 4}}, {4, 4}), 0.0);
}

// Linear front x + y = 1 sampled at x = i/10, reference (1,1): the front's dominated area is 1/2,
// the staircase misses one triangle of area (1/10)^2 / 2 per gap, 10 gaps:
//   1/2 - 10 * 1/200 = 0.45.
TEST(Hypervolume2D, SampledLinearFrontStaircase) {
  Points pts;
  for (int i = 0; i <= 10; ++i) pts.push_back({i / 10.0, 1.0 - i / 10.0});
  EXPECT_NEAR(hypervolume(pts, {1, 1}), 0.45, 1e-12);
}

// ZDT1's true front f2 = 1 - sqrt(f1), f1 in [0, 1], reference (1.1, 1.1). The region of the box
// [0, 1.1]^2 not dominated by the front is the area under the curve, integral_0^1 (1 - sqrt f) df
// = 1 - 2/3 = 1/3, so the exact hypervolume is 1.21 - 1/3 = 0.876666...
// Sampled at f1 = i/2000 the staircase loses, on each gap [x_i, x_i+1], less than
// h * (f(x_i) - f(x_i+1)); summed, less than h * (f(0) - f(1)) = 1/2000. So the sampled value is
// in (exact - 1/2000, exact].
TEST(Hypervolume2D, Zdt1FrontApproachesAnalyticValue) {
  const int n = 2000;
  Points pts;
  for (int i = 0; i <= n; ++i) {
    const double f1 = static_cast<double>(i) / n;
    pts.push_back({f1, 1.0 - std::sqrt(f1)});
  }
  const double exact = 1.21 - 1.0 / 3.0;
  const double hv = hypervolume(pts, {1.1, 1.1});
  EXPECT_LE(hv, exact + 1e-12);
  EXPECT_GT(hv, exact - 1.0 / n);
}

// ---- 3-D -----------------------------------------------------------------------------------

// (1,1,1) to (2,3,4): 1 x 2 x 3.
TEST(Hypervolume3D, SinglePointIsABox) {
  EXPECT_DOUBLE_EQ(hypervolume({{1, 1, 1}}, {2, 3, 4}), 6.0);
}

// Reference (2,2,3):
//   p = (0,0,2): box [0,2]x[0,2]x[2,3] = 4
//   q = (1,1,0): box [1,2]x[1,2]x[0,3] = 3
//   r = (0,1,1): box [0,2]x[1,2]x[1,3] = 4
// Pairwise overlaps: p&q [1,2]x[1,2]x[2,3] = 1, p&r [0,2]x[1,2]x[2,3] = 2,
// q&r [1,2]x[1,2]x[1,3] = 2; triple p&q&r = [1,2]x[1,2]x[2,3] = 1.
//   p u q = 4 + 3 - 1 = 6;  p u q u r = 4 + 3 + 4 - 1 - 2 - 2 + 1 = 7.
TEST(Hypervolume3D, UnionOfBoxes) {
  EXPECT_DOUBLE_EQ(hypervolume({{0, 0, 2}, {1, 1, 0}}, {2, 2, 3}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume({{0, 0, 2}, {1, 1, 0}, {0, 1, 1}}, {2, 2, 3}), 7.0);
  EXPECT_DOUBLE_EQ(hypervolume({{0, 1, 1}, {0, 0, 2}, {1, 1, 0}}, {2, 2, 3}), 7.0);
}

TEST(Hypervolume3D, DominatedDuplicateAndOutsidePointsAddNothing) {
  const Points base{{0, 0, 2}, {1, 1, 0}, {0, 1, 1}};
  Points more = base;
  more.push_back({1, 1, 2});    // dominated by p and q
  more.push_back({0, 1, 1});    // duplicate of r
  more.push_back({3, 0, 0});    // beyond the reference in x
  more.push_back({0, 0, 3});    // on the reference in z
  more.push_back({-1, -1, 5});  // beyond in z
  EXPECT_DOUBLE_EQ(hypervolume(more, {2, 2, 3}), 7.0);
}

// Points sharing the third objective form one slab: their 2-D union times the slab height.
//   (1,3,0.5), (2,1,0.5) with reference (4,4,2.5): 7 * 2 = 14.
TEST(Hypervolume3D, EqualThirdObjectiveIsTwoDTimesHeight) {
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3, 0.5}, {2, 1, 0.5}}, {4, 4, 2.5}), 14.0);
}

// The measure does not depend on which objective is sliced: permuting coordinates of points and
// reference together must give the same value.
TEST(Hypervolume3D, InvariantUnderPermutationOfObjectives) {
  Rng rng(31, 4);
  Points pts;
  for (int i = 0; i < 150; ++i) {
    // A coarse grid so that equal coordinates occur in every objective.
    pts.push_back({static_cast<double>(rng.below(20)) / 20.0,
                   static_cast<double>(rng.below(20)) / 20.0,
                   static_cast<double>(rng.below(20)) / 20.0});
  }
  const std::vector<double> ref{1.0, 0.9, 1.1};
  const double hv = hypervolume(pts, ref);
  std::array<std::size_t, 3> perm{0, 1, 2};
  while (std::next_permutation(perm.begin(), perm.end())) {
    Points permuted;
    for (const auto& p : pts) permuted.push_back({p[perm[0]], p[perm[1]], p[perm[2]]});
    const std::vector<double> r{ref[perm[0]], ref[perm[1]], ref[perm[2]]};
    EXPECT_NEAR(hypervolume(permuted, r), hv, 1e-12);
  }
}

// DTLZ2's front is the unit sphere in the positive octant, reference (1.1, 1.1, 1.1). The part of
// the box not dominated by the front is the inside of the ball's octant (a point inside has no
// front point below it; a point p outside is dominated by p / |p|), so the exact value is
//   1.1^3 - (4/3) pi / 8 = 1.331 - pi/6 = 0.80740...
// The front sampled on an (N+1) x (N+1) grid of angles: each sample lies on the front, so the
// value is below the exact one; the grid for 2N contains the grid for N, so the value grows with
// N; and the shortfall is first order in the angular step pi / (2N): at most about the front's
// area pi/2 times a mean staircase gap of half a step, (pi/2) * (pi/400) = 0.012 at N = 100, so
// 0.02 bounds it with margin while still catching a lost slab or a wrong sign.
TEST(Hypervolume3D, Dtlz2SphereApproachesAnalyticValue) {
  const auto sampled = [](int n) {
    Points pts;
    const double step = std::numbers::pi / 2.0 / n;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const double theta = step * i;
        const double phi = step * j;
        pts.push_back(
            {std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), std::sin(theta)});
      }
    }
    return hypervolume(pts, {1.1, 1.1, 1.1});
  };
  const double exact = 1.331 - std::numbers::pi / 6.0;
  const double hv25 = sampled(25);
  const double hv50 = sampled(50);
  const double hv100 = sampled(100);
  EXPECT_LE(hv25, hv50 + 1e-12);
  EXPECT_LE(hv50, hv100 + 1e-12);
  EXPECT_LE(hv100, exact + 1e-12);
  EXPECT_NEAR(hv100, exact, 0.02);
  // First order: doubling N should roughly halve the shortfall.
  EXPECT_LT(exact - hv100, 0.75 * (exact - hv50));
}

// ---- arguments -----------------------------------------------------------------------------

TEST(Hypervolume, BadArgumentsThrow) {
  expect_invalid([] { hypervolume({{1.0}}, {2.0}); }, "only 2 or 3");
  expect_invalid([] { hypervolume({{1, 1, 1, 1}}, {2, 2, 2, 2}); }, "only 2 or 3");
  expect_invalid([] { hypervolume({}, {}); }, "only 2 or 3");
  expect_invalid([] { hypervolume({{1, 1}, {1, 1, 1}}, {2, 2}); }, "point 1");
  expect_invalid([] { hypervolume({{1, 1}}, {2, 2, 2}); }, "must match");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_invalid([&] { hypervolume({{1, nan}}, {2, 2}); }, "finite");
  expect_invalid([&] { hypervolume({{1, 1}}, {2, inf}); }, "reference[1]");
}

}  // namespace
}  // namespace longjump::spea2
