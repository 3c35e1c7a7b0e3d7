// The DEM kernel on a settled bed of about 2000 disks (docs/design.md §9 asks for at least 3e7
// particle-steps per second per core on such a bed): one step of the resting bed, contact search
// included; and the same step with each of the disk-pair kernels.
#include <benchmark/benchmark.h>

#include "bench/bench_bed.hpp"

namespace {

using namespace longjump::sim::dem;

void step_settled_bed(benchmark::State& bench, DiskPairKernel kernel) {
  const SettledBed& bed = longjump::bench::bench_bed();
  const BedSpec spec = longjump::bench::bench_bed_spec();
  DemWorld world(spec.contact, 9.81,
                 {{0, -bed.depth_m, 0, 1}, {0, 0, 1, 0}, {bed.length_m, 0, -1, 0}}, bed.particles);
  world.set_disk_pair_kernel(kernel);
  const double dt = bed_time_step_s(spec);
  for (auto _ : bench) world.step(dt);
  bench.SetItemsProcessed(bench.iterations() * static_cast<long>(bed.particles.size()));
  bench.counters["particles"] = static_cast<double>(bed.particles.size());
  bench.counters["contacts"] = static_cast<double>(world.active_contacts());
  bench.counters["candidates"] = static_cast<double>(world.contacts().size());
}
// The default kernel (pair_forces.hpp: AVX2 where the processor has it), which
// bench/liggghts/run.sh compares with LIGGGHTS.
void BM_DemStepSettledBed(benchmark::State& bench) {
  step_settled_bed(bench, DiskPairKernel::best);
}
BENCHMARK(BM_DemStepSettledBed);

// Each kernel on the same bed, to compare them in one run (the same bits from each).
void BM_DemStepSettledBedOneContactAtATime(benchmark::State& bench) {
  step_settled_bed(bench, DiskPairKernel::one_at_a_time);
}
BENCHMARK(BM_DemStepSettledBedOneContactAtATime);
void BM_DemStepSettledBedPortableVectors(benchmark::State& bench) {
  step_settled_bed(bench, DiskPairKernel::portable);
}
BENCHMARK(BM_DemStepSettledBedPortableVectors);

}  // namespace
