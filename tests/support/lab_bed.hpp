// The small beds of the DEM's unit tests and benchmarks: disks of 4-6 mm, 2650 kg/m3 (quartz),
// 10 mm deep out of the plane, k_n 1e4 N/m, restitution 0.4, friction 0.5, rolling friction 0.35,
// an elastic spring, poured compact (friction 0.1). Not the pit's sand (the config's, sand.*):
// a bed small enough for a unit test to settle in a second, whose numbers are the test's inputs.
// One definition, so that bench_dem, the LIGGGHTS peer (bench/liggghts/) and the tests that
// compare with them step the same kind of disks.
#pragma once

#include "worker/sim/dem/settled_bed.hpp"

namespace longjump::testing {

inline sim::dem::BedSpec lab_bed_spec(double length_m, double depth_m) {
  sim::dem::BedSpec spec;
  spec.length_m = length_m;
  spec.depth_m = depth_m;
  spec.min_radius_m = 0.004;
  spec.max_radius_m = 0.006;
  spec.particle_density_kg_m3 = 2650;
  spec.out_of_plane_depth_m = 0.01;
  spec.contact.k_n_N_per_m = 1e4;
  spec.contact.k_t_over_k_n = 2.0 / 7.0;
  spec.contact.restitution = 0.4;
  spec.contact.friction = 0.5;
  spec.contact.rolling_friction = 0.35;
  spec.contact.unloading_stiffness_ratio = 1.0;
  spec.gravity_mps2 = 9.81;
  spec.settle_time_limit_s = 2.0;
  spec.settle_speed_mps = 0.005;
  spec.seed = 1;
  spec.pour_friction = 0.1;
  return spec;
}

}  // namespace longjump::testing
