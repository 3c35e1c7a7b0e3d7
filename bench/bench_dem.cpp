// The DEM kernel on a settled bed of about 2000 disks (docs/design.md §9 asks for at least 3e7
// particle-steps per second per core on such a bed): one step of the resting bed, contact search
// included.
#include <benchmark/benchmark.h>

#include "worker/sim/dem/settled_bed.hpp"

namespace {

using namespace longjump::sim::dem;

const SettledBed& bed_2000() {
  static const SettledBed bed = [] {
    BedSpec spec;
    spec.length_m = 0.65;
    spec.depth_m = 0.3;
    spec.contact.k_n_N_per_m = 1e4;
    return settle_bed(spec);
  }();
  return bed;
}

void BM_DemStepSettledBed(benchmark::State& bench) {
  const SettledBed& bed = bed_2000();
  BedSpec spec;
  spec.contact.k_n_N_per_m = 1e4;
  DemWorld world(spec.contact, 9.81,
                 {{0, -bed.depth_m, 0, 1}, {0, 0, 1, 0}, {bed.length_m, 0, -1, 0}}, bed.particles);
  const double dt = bed_time_step_s(spec);
  for (auto _ : bench) world.step(dt);
  bench.SetItemsProcessed(bench.iterations() * static_cast<long>(bed.particles.size()));
  bench.counters["particles"] = static_cast<double>(bed.particles.size());
  bench.counters["contacts"] = static_cast<double>(world.active_contacts());
}
BENCHMARK(BM_DemStepSettledBed);

}  // namespace
