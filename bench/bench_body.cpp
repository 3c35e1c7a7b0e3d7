// Cost of the musculoskeletal body: one RK4 step of the constrained 8-segment, 19-muscle body,
// and one whole 1.2 s flight from the paper's take-off (what a sand-free evaluation costs).
#include <benchmark/benchmark.h>

#include "common/config.hpp"
#include "worker/model_config.hpp"
#include "worker/sim/body_model.hpp"
#include "worker/sim/flight.hpp"

namespace {

using namespace longjump;

sim::BodyModel paper_model() {
  RunConfig c = load_preset("paper-case1");
  c.mutable_sand()->set_mode(v1::NONE);
  return build_body_model(make_effective(c));
}

void BM_BodyStep(benchmark::State& bench) {
  const sim::BodyModel model = paper_model();
  const sim::Controls controls = sim::constant_controls(model, 0.3);
  sim::BodyIntegrator integrator(model, controls, true);
  sim::BodyState state = sim::takeoff_state(model);
  for (auto _ : bench) {
    if (state.t_s > 1.0) state = sim::takeoff_state(model);
    benchmark::DoNotOptimize(integrator.step(state, model.body_dt_s));
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_BodyStep);

void BM_Flight(benchmark::State& bench) {
  const sim::BodyModel model = paper_model();
  const sim::Controls controls = sim::constant_controls(model, 0.3);
  for (auto _ : bench) {
    const sim::Outcome out = sim::simulate_flight(model, controls, {});
    benchmark::DoNotOptimize(out.distance_m);
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_Flight)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
