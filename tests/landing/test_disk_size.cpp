// Disk-size convergence of J1 (issue 4; docs/model.md "Particles are coarse-grained"): the
// zero-activation jump landed in pits of disks of three sizes. The disks stand for 0.3 mm
// grains, so their size is a numerical choice, and J1 must not depend on it: the default size's
// J1 is within 2 cm of the finest's. Each size is landed on pits shifted by fractions of a disk
// (J1 moves by a few millimetres with where the heel meets the disks), and the means compared.
// The stiffness and the out-of-plane depth stay the defaults, so the slab's bulk properties
// (density, stiffness per unit area) do not change with the disk size.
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

// The mean J1 of the zero-activation jump over `shifts` pits shifted by fractions of a disk.
double mean_distance_m(const Size& size, int shifts) {
  RunConfig c = load_preset("paper-case1");
  c.mutable_sand()->set_min_radius_m(size.min_radius_m);
  c.mutable_sand()->set_max_radius_m(size.max_radius_m);
  const RunConfig effective = make_effective(c);
  const BodyModel body = build_body_model(effective);
  const SandModel sand = build_sand_model(effective);
  const double diameter = size.min_radius_m + size.max_radius_m;
  double sum = 0;
  for (int k = 0; k < shifts; ++k) {
    SandModel shifted = sand;
    shifted.pit_start_m += diameter * k / shifts;
    const Outcome out = simulate_landing(body, shifted, constant_controls(body, 0.0), nullptr);
    EXPECT_TRUE(out.ok) << out.error;
    std::printf("radii %.0f-%.0f mm, shift %d: J1 %.4f m\n", 1e3 * size.min_radius_m,
                1e3 * size.max_radius_m, k, out.distance_m);
    sum += out.distance_m;
  }
  return sum / shifts;
}

const Size kDefault{0.008, 0.012};  // paper-case1's sand

void expect_converged(const std::vector<Size>& finer, int shifts) {
  const double at_default = mean_distance_m(kDefault, shifts);
  double finest = 0;
  for (const Size& s : finer) finest = mean_distance_m(s, shifts);
  std::printf("mean J1: default %.4f m, finest %.4f m\n", at_default, finest);
  testing::Test::RecordProperty("default_minus_finest_m", std::to_string(at_default - finest));
  EXPECT_NEAR(at_default, finest, 0.02);
}

// CI: the default against disks two thirds its size. On a single pit J1 scatters by 1-2 cm
// with where the heel meets the disks, so even here the means over three pits are compared.
TEST(DiskSize, DefaultJ1IsWithinTwoCentimetresOfSmallerDisks) {
  expect_converged({{0.006, 0.009}}, 3);
}

// The study: disks half the default size, three pits per size.
TEST(DiskSizeLong, DefaultJ1IsWithinTwoCentimetresOfTheFinest) {
  expect_converged({{0.006, 0.009}, {0.004, 0.006}}, 3);
}

}  // namespace
}  // namespace longjump::sim
