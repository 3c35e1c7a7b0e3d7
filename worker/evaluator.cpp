#include "worker/evaluator.hpp"

#include <chrono>
#include <exception>
#include <thread>

#include "common/genome.hpp"
#include "common/problem_info.hpp"
#include "worker/sim/benchmark_problems.hpp"
#include "worker/sim/body_model.hpp"
#include "worker/sim/flight.hpp"

namespace longjump {
namespace {

class BenchmarkEvaluator final : public Evaluator {
 public:
  explicit BenchmarkEvaluator(const RunConfig& effective)
      : problem_(effective.problem()),
        layout_(problem_info(effective).layout),
        delay_(std::chrono::milliseconds(effective.benchmark_delay_ms())) {}

  EvaluationOutcome evaluate(std::string_view packed_genome) const override {
    EvaluationOutcome out;
    try {
      const Bits bits = unpack_bits(packed_genome, layout_.total_bits());
      const auto x = sim::genes_to_variables(problem_, decode_unit_genes(bits, layout_));
      out.objectives = sim::evaluate_benchmark(problem_, x);
      out.ok = true;
      out.counters.set_steps(1);
    } catch (const std::exception& e) {
      out.error = e.what();
    }
    if (delay_.count() > 0) std::this_thread::sleep_for(delay_);
    return out;
  }

 private:
  v1::Problem problem_;
  GenomeLayout layout_;
  std::chrono::milliseconds delay_;
};

// The long jump: the model is built once; each evaluation decodes the genome into activation
// splines and simulates from take-off.
class LongjumpEvaluator final : public Evaluator {
 public:
  explicit LongjumpEvaluator(const RunConfig& effective)
      : model_(sim::build_body_model(effective)),
        layout_(problem_info(effective).layout),
        objectives_(effective.objectives().begin(), effective.objectives().end()) {}

  EvaluationOutcome evaluate(std::string_view packed_genome) const override {
    EvaluationOutcome out;
    try {
      const Bits bits = unpack_bits(packed_genome, layout_.total_bits());
      const sim::Controls controls =
          sim::controls_from_genes(model_, decode_unit_genes(bits, layout_));
      const sim::FlightOutcome flight = sim::simulate_flight(model_, controls, {});
      out.counters.set_steps(flight.steps);
      if (!flight.ok) {
        out.error = flight.error;
        return out;
      }
      if (!flight.touched_down) {
        out.error = "the body never reached the sand surface within simulation.duration_s";
        return out;
      }
      for (const int o : objectives_) {
        out.objectives.push_back(o == v1::DISTANCE ? flight.distance_m
                                 : o == v1::EFFORT ? flight.effort
                                                   : flight.peak_joint_load_N);
      }
      out.ok = true;
    } catch (const std::exception& e) {
      out.error = e.what();
    }
    return out;
  }

 private:
  sim::BodyModel model_;
  GenomeLayout layout_;
  std::vector<int> objectives_;
};

}  // namespace

std::unique_ptr<Evaluator> make_evaluator(const RunConfig& effective) {
  if (effective.problem() != v1::LONGJUMP) return std::make_unique<BenchmarkEvaluator>(effective);
  if (effective.sand().mode() != v1::NONE) {
    throw ConfigError("sand.mode = " + v1::SandMode_Name(effective.sand().mode()) +
                      " needs the DEM sand pit, which is not in this build yet (issue 4); "
                      "allowed now: NONE (flag --sand none), which simulates the flight only");
  }
  return std::make_unique<LongjumpEvaluator>(effective);
}

void validate_problem(const RunConfig& effective) { make_evaluator(effective); }

}  // namespace longjump
