// The settled bed: packing fraction and determinism.
#include <gtest/gtest.h>

#include <cstdio>

#include "worker/sim/dem/settled_bed.hpp"

namespace longjump::sim::dem {
namespace {

BedSpec small_bed() {
  BedSpec spec;
  spec.length_m = 0.3;
  spec.depth_m = 0.15;
  spec.contact.k_n_N_per_m = 1e4;
  spec.contact.restitution = 0.4;
  spec.contact.friction = 0.5;
  spec.contact.rolling_friction = 0.2;
  return spec;
}

TEST(SandBed, SettlesToARandomDensePacking) {
  const BedSpec spec = small_bed();
  const SettledBed bed = settle_bed(spec);
  ASSERT_TRUE(bed.settled) << "after " << bed.settle_time_s << " s";
  std::printf("packing test: %zu disks settled in %.3f s simulated\n", bed.particles.size(),
              bed.settle_time_s);
  // Away from the walls and the cut surface by two diameters.
  const double margin = 4 * spec.max_radius_m;
  const double phi = packing_fraction(bed.particles, margin, spec.length_m - margin,
                                      -spec.depth_m + margin, -margin);
  EXPECT_GE(phi, 0.80);
  EXPECT_LE(phi, 0.85);
  for (std::size_t i = 0; i < bed.particles.size(); ++i) {
    // Level with the surface, but for the top layer's elastic rebound once the weight above it
    // is cut away.
    EXPECT_LE(bed.particles.y[i] + bed.particles.radius[i], 0.05 * spec.max_radius_m);
    EXPECT_GE(bed.particles.y[i] - bed.particles.radius[i], -spec.depth_m - 1e-3);
  }
}

TEST(SandBed, IsBitIdenticalForTheSameSpecAndDiffersWithTheSeed) {
  BedSpec spec = small_bed();
  spec.length_m = 0.12;
  spec.depth_m = 0.08;
  const SettledBed a = settle_bed(spec), b = settle_bed(spec);
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.y, b.particles.y);
  spec.seed = 2;
  EXPECT_NE(settle_bed(spec).particles.x, a.particles.x);
}

}  // namespace
}  // namespace longjump::sim::dem
