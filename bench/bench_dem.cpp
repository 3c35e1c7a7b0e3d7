// The DEM kernel on a settled bed of about 2000 disks (docs/design.md §9 asks for at least 3e7
// particle-steps per second per core on such a bed): one step of the resting bed, contact search
// included.
#include <benchmark/benchmark.h>

#include "bench/bench_bed.hpp"

namespace {

using namespace longjump::sim::dem;

void BM_DemStepSettledBed(benchmark::State& bench) {
  const SettledBed& bed = longjump::bench::bench_bed();
  const BedSpec spec = longjump::bench::bench_bed_spec();
  DemWorld world(spec.contact, 9.81,
                 {{0, -bed.depth_m, 0, 1}, {0, 0, 1, 0}, {bed.length_m, 0, -1, 0}}, bed.particles);
  const double dt = bed_time_step_s(spec);
  for (auto _ : bench) world.step(dt);
  bench.SetItemsProcessed(bench.iterations() * static_cast<long>(bed.particles.size()));
  bench.counters["particles"] = static_cast<double>(bed.particles.size());
  bench.counters["contacts"] = static_cast<double>(world.active_contacts());
  bench.counters["candidates"] = static_cast<double>(world.contacts().size());
}
BENCHMARK(BM_DemStepSettledBed);

}  // namespace
