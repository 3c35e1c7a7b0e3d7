#include "worker/evaluator.hpp"

#include <chrono>
#include <exception>
#include <thread>

#include "common/genome.hpp"
#include "common/problem_info.hpp"
#include "worker/sim/benchmark_problems.hpp"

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

}  // namespace

std::unique_ptr<Evaluator> make_evaluator(const RunConfig& effective) {
  if (effective.problem() == v1::LONGJUMP) {
    throw ConfigError(
        "problem = longjump is not available in this build yet: the musculoskeletal body and "
        "the sand pit come with issues 3 and 4 (available now: zdt1, zdt2, zdt3, zdt4, zdt6, "
        "dtlz2)");
  }
  return std::make_unique<BenchmarkEvaluator>(effective);
}

}  // namespace longjump
