// Disk-size convergence of J1, J3 and the resting place (issues 4 and 8; docs/model.md "Particles
// are coarse-grained"): the zero-activation jump landed in pits of disks of three sizes. The disks
// stand for 0.3 mm grains, so their size is a numerical choice, and the results must not depend
// on it: the default size's J1 is within 2 cm of the finest's. Each size is landed on pits shifted
// by fractions of a disk (J1 moves by a few millimetres with where the heel meets the disks), and
// the means compared. The stiffness and the out-of-plane depth stay the defaults, so the slab's
// bulk properties (density, stiffness per unit area) do not change with the disk size.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/config.hpp"
#include "worker/sim/body_model.hpp"
#include "worker/sim/flight.hpp"
#include "worker/sim/landing.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim {
namespace {

struct Size {
  double min_radius_m, max_radius_m;
};

// What the zero-activation jump gives on one disk size, each a mean over `shifts` pits shifted by
// fractions of a disk: J1, J3 (the peak axial joint force), and where the centre of mass ends.
struct Landed {
  double distance_m = 0, peak_joint_load_N = 0, rest_com_x_m = 0;
};

Landed mean_landing(const Size& size, int shifts) {
  RunConfig c = load_preset("paper-case1");
  c.mutable_sand()->set_min_radius_m(size.min_radius_m);
  c.mutable_sand()->set_max_radius_m(size.max_radius_m);
  const RunConfig effective = make_effective(c);
  const BodyModel body = build_body_model(effective);
  const SandModel sand = build_sand_model(effective);
  const double diameter = size.min_radius_m + size.max_radius_m;
  Landed mean;
  for (int k = 0; k < shifts; ++k) {
    SandModel shifted = sand;
    shifted.pit_start_m += diameter * k / shifts;
    LandingTrace trace;
    const Outcome out = simulate_landing(body, shifted, constant_controls(body, 0.0), &trace);
    EXPECT_TRUE(out.ok) << out.error;
    const double rest_x = trace.body.com_m.empty() ? 0.0 : trace.body.com_m.back().x;
    std::printf(
        "radii %.0f-%.0f mm, shift %d: J1 %.4f m, J3 %.0f N, centre of mass at rest %.3f m\n",
        1e3 * size.min_radius_m, 1e3 * size.max_radius_m, k, out.distance_m, out.peak_joint_load_N,
        rest_x);
    mean.distance_m += out.distance_m / shifts;
    mean.peak_joint_load_N += out.peak_joint_load_N / shifts;
    mean.rest_com_x_m += rest_x / shifts;
  }
  return mean;
}

const Size kDefault{0.008, 0.012};  // paper-case1's sand
const Size kTwoThirds{0.006, 0.009};
const Size kHalf{0.004, 0.006};

void print_means(const char* what, const Landed& a, const Landed& b) {
  std::printf("%s: J1 %.4f / %.4f m, J3 %.0f / %.0f N, centre of mass at rest %.3f / %.3f m\n",
              what, a.distance_m, b.distance_m, a.peak_joint_load_N, b.peak_joint_load_N,
              a.rest_com_x_m, b.rest_com_x_m);
}

// CI: the default against disks two thirds its size. On a single pit J1 scatters by 1-2 cm
// with where the heel meets the disks, so even here the means over three pits are compared.
TEST(DiskSize, DefaultJ1IsWithinTwoCentimetresOfSmallerDisks) {
  const Landed at_default = mean_landing(kDefault, 3);
  const Landed finer = mean_landing(kTwoThirds, 3);
  print_means("default / two thirds", at_default, finer);
  testing::Test::RecordProperty("default_minus_finer_m",
                                std::to_string(at_default.distance_m - finer.distance_m));
  EXPECT_NEAR(at_default.distance_m, finer.distance_m, 0.02);
}

// The study, three pits per size. J1 at the default size is within 2 cm of disks half its size.
// J3 and the resting place are converged only below the default size: disks two thirds and half
// the default agree with each other (J3 within 5 %, the centre of mass at rest within 0.1 m),
// while the default's J3 is 12 % higher and its limp body rests 0.5 m farther (bench/RESULTS.md,
// "Disk-size convergence"). On the model of 2026-12-23 (the latching contact that never pulls,
// the step of t_c / 10) the rest fails: the two finer sizes rest 0.146 m apart (1.8 standard
// errors of the difference over three pits each), while J1 and J3 pass.
TEST(DiskSizeLong, DefaultJ1IsWithinTwoCentimetresOfTheFinest) {
  const Landed at_default = mean_landing(kDefault, 3);
  const Landed two_thirds = mean_landing(kTwoThirds, 3);
  const Landed half = mean_landing(kHalf, 3);
  print_means("default / half", at_default, half);
  print_means("two thirds / half", two_thirds, half);
  testing::Test::RecordProperty("default_minus_finest_m",
                                std::to_string(at_default.distance_m - half.distance_m));
  EXPECT_NEAR(at_default.distance_m, half.distance_m, 0.02);
  EXPECT_NEAR(two_thirds.peak_joint_load_N, half.peak_joint_load_N, 0.05 * half.peak_joint_load_N);
  EXPECT_NEAR(two_thirds.rest_com_x_m, half.rest_com_x_m, 0.1);
}

// Not met: the default size's J3 and resting place within what the two finer sizes agree to.
TEST(DiskSizeLong, DISABLED_DefaultJ3AndRestingPlaceAreConverged) {
  const Landed at_default = mean_landing(kDefault, 3);
  const Landed half = mean_landing(kHalf, 3);
  print_means("default / half", at_default, half);
  EXPECT_NEAR(at_default.peak_joint_load_N, half.peak_joint_load_N, 0.05 * half.peak_joint_load_N);
  EXPECT_NEAR(at_default.rest_com_x_m, half.rest_com_x_m, 0.1);
}

}  // namespace
}  // namespace longjump::sim
