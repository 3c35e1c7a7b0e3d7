// One paper-case1 evaluation on one core (docs/design.md §9 asks for 2 s or less), with its
// wall-time breakdown: body, contact detection, contact forces (disk-disk, walls and the body's
// capsules), integration of the sand. Also the one-off cost of settling the bed, which a worker
// pays once per config.
#include <benchmark/benchmark.h>

#include <chrono>

#include "common/config.hpp"
#include "worker/model_config.hpp"
#include "worker/sim/body_model.hpp"
#include "worker/sim/flight.hpp"
#include "worker/sim/jump.hpp"
#include "worker/sim/landing.hpp"
#include "worker/sim/sand_model.hpp"

namespace {

using namespace longjump;

RunConfig case1(v1::SandMode mode) {
  RunConfig c = load_preset("paper-case1");
  c.mutable_sand()->set_mode(mode);
  return make_effective(c);
}

void BM_SettleBed(benchmark::State& bench) {
  const RunConfig c = case1(v1::FLOATING);
  std::size_t particles = 0;
  for (auto _ : bench) particles = build_sand_model(c).block.particles.size();
  bench.counters["particles"] = static_cast<double>(particles);
}
BENCHMARK(BM_SettleBed)->Iterations(1)->Unit(benchmark::kSecond);

void landing(benchmark::State& bench, v1::SandMode mode) {
  const RunConfig c = case1(mode);
  const sim::BodyModel body = build_body_model(c);
  const sim::SandModel sand = build_sand_model(c);
  const sim::Controls zero = sim::constant_controls(body, 0.0);
  sim::Outcome out;
  for (auto _ : bench) out = sim::simulate_landing(body, sand, zero, nullptr, true);
  bench.counters["body_s"] = out.body_s;
  bench.counters["contact_search_s"] = out.sand.contact_search_s;
  bench.counters["contact_forces_s"] = out.sand.contact_forces_s;
  bench.counters["integration_s"] = out.sand.integration_s;
  bench.counters["particles"] = static_cast<double>(out.particles);
  bench.counters["particle_steps"] = static_cast<double>(out.particle_steps);
  bench.counters["distance_m"] = out.distance_m;
}

void BM_Case1EvaluationFloating(benchmark::State& bench) {
  landing(bench, v1::FLOATING);
}
void BM_Case1EvaluationFull(benchmark::State& bench) {
  landing(bench, v1::FULL);
}
BENCHMARK(BM_Case1EvaluationFloating)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_Case1EvaluationFull)->Iterations(1)->Unit(benchmark::kSecond);

// The same landing in the resistive-force pit (sand.mode RFT): no disks, a local law per body
// surface element, so nothing but the body to step.
void BM_Case1EvaluationResistiveForce(benchmark::State& bench) {
  const RunConfig c = case1(v1::RFT);
  const sim::BodyModel body = build_body_model(c);
  const sim::SandModel sand = build_sand_model(c);
  const sim::Controls zero = sim::constant_controls(body, 0.0);
  sim::Outcome out;
  for (auto _ : bench) out = sim::simulate_jump(body, &sand, zero, nullptr);
  bench.counters["distance_m"] = out.distance_m;
  bench.counters["steps"] = static_cast<double>(out.steps);
}
BENCHMARK(BM_Case1EvaluationResistiveForce)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
