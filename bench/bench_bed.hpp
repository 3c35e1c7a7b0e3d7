// The settled bed the DEM benchmarks run on: about 2000 disks of 4-6 mm in a slab 0.65 m long and
// 0.3 m deep (tests/support/lab_bed.hpp: k_n 1e4 N/m, friction 0.5, rolling friction 0.35).
// One definition, so that bench_dem and the LIGGGHTS peer (bench/liggghts/) step the same disks.
#pragma once

#include "tests/support/lab_bed.hpp"
#include "worker/sim/dem/settled_bed.hpp"

namespace longjump::bench {

inline sim::dem::BedSpec bench_bed_spec() {
  return testing::lab_bed_spec(0.65, 0.3);
}

inline const sim::dem::SettledBed& bench_bed() {
  static const sim::dem::SettledBed bed = sim::dem::settle_bed(bench_bed_spec());
  return bed;
}

}  // namespace longjump::bench
