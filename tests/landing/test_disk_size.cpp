// Disk-size convergence of J1, J3 and the resting place (issues 4 and 8; docs/model.md "Particles
// are coarse-grained"): the zero-activation jump landed in pits of disks of three sizes. The disks
// stand for 0.3 mm grains, so their size is a numerical choice, and the results must not depend
// on it: the default size's J1 is within 2 cm of the finest's. Each size is landed on pits shifted
// by fractions of a disk (J1 moves by a few millimetres with where the heel meets the disks), and
// the means compared. The stiffness and the out-of-plane depth stay the defaults, so the slab's
// bulk properties (density, stiffness per unit area) do not change with the disk size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

#include "common/config.hpp"
#include "tests/landing/shifted_pits.hpp"

namespace longjump::sim {
namespace {

struct Size {
  double min_radius_m, max_radius_m;
};

using testing_pits::Landings;
using testing_pits::standard_error_of_difference;

// The zero-activation jump on `shifts` pits of one disk size.
Landings mean_landing(const Size& size, int shifts) {
  RunConfig c = load_preset("paper-case1");
  c.mutable_sand()->set_min_radius_m(size.min_radius_m);
  c.mutable_sand()->set_max_radius_m(size.max_radius_m);
  char label[64];
  std::snprintf(label, sizeof label, "radii %.0f-%.0f mm", 1e3 * size.min_radius_m,
                1e3 * size.max_radius_m);
  Landings landed = testing_pits::land_on_shifted_pits(make_effective(c), shifts, label);
  for (const std::string& error : landed.errors) ADD_FAILURE() << error;
  return landed;
}

const Size kDefault{0.008, 0.012};  // paper-case1's sand
const Size kTwoThirds{0.006, 0.009};
const Size kHalf{0.004, 0.006};

void print_means(const char* what, const Landings& a, const Landings& b) {
  std::printf("%s: J1 %.4f / %.4f m, J3 %.0f / %.0f N, centre of mass at rest %.3f / %.3f m\n",
              what, a.mean_J1_m, b.mean_J1_m, a.mean_J3_N, b.mean_J3_N, a.mean_rest_x_m,
              b.mean_rest_x_m);
}

// CI: the default against disks two thirds its size. On a single pit J1 scatters by 1-2 cm
// with where the heel meets the disks, so even here the means over three pits are compared.
TEST(DiskSize, DefaultJ1IsWithinTwoCentimetresOfSmallerDisks) {
  const Landings at_default = mean_landing(kDefault, 3);
  const Landings finer = mean_landing(kTwoThirds, 3);
  print_means("default / two thirds", at_default, finer);
  testing::Test::RecordProperty("default_minus_finer_m",
                                std::to_string(at_default.mean_J1_m - finer.mean_J1_m));
  EXPECT_NEAR(at_default.mean_J1_m, finer.mean_J1_m, 0.02);
}

// The study, eight pits per size. J1 at the default size is within 2 cm of disks half its size;
// J3 and the resting place, chaotic at the scale of a disk (on one pit J3 scatters by a standard
// deviation of 5-10 %, the resting place by 0.06-0.12 m), are compared as the floating window is
// against the full pit (test_landing.cpp): the means within three standard errors of their
// difference, and at least within 5 % (J3) or 0.1 m (rest), for the two finer sizes and for the
// default against the finest. Until 2026-12-24 the rest was held to a fixed 0.1 m on three pits,
// about one standard error of the difference there: it failed by chance (0.146 m between the two
// finer sizes on the model of 2026-12-23, 1.8 standard errors; 0.059 m on eight pits). On today's
// model the default's resting place is 0.139 m beyond the finest's, 2.99 standard errors: it
// passes at the edge (bench/RESULTS.md, "Disk-size convergence").
TEST(DiskSizeLong, TheDefaultSizeIsConvergedAgainstTheFinest) {
  constexpr int kPits = 8;
  const Landings at_default = mean_landing(kDefault, kPits);
  const Landings two_thirds = mean_landing(kTwoThirds, kPits);
  const Landings half = mean_landing(kHalf, kPits);
  testing::Test::RecordProperty("default_minus_finest_m",
                                std::to_string(at_default.mean_J1_m - half.mean_J1_m));
  EXPECT_NEAR(at_default.mean_J1_m, half.mean_J1_m, 0.02);
  for (const auto& [what, coarser] :
       {std::pair{"default / half", &at_default}, std::pair{"two thirds / half", &two_thirds}}) {
    print_means(what, *coarser, half);
    const double j3_se =
        standard_error_of_difference(coarser->J3_N, coarser->mean_J3_N, half.J3_N, half.mean_J3_N);
    const double rest_se = standard_error_of_difference(coarser->rest_x_m, coarser->mean_rest_x_m,
                                                        half.rest_x_m, half.mean_rest_x_m);
    std::printf("%s: standard errors of the differences: J3 %.0f N, rest %.3f m\n", what, j3_se,
                rest_se);
    EXPECT_NEAR(coarser->mean_J3_N, half.mean_J3_N, std::max(0.05 * half.mean_J3_N, 3 * j3_se))
        << what;
    EXPECT_NEAR(coarser->mean_rest_x_m, half.mean_rest_x_m, std::max(0.1, 3 * rest_se)) << what;
  }
}

}  // namespace
}  // namespace longjump::sim
