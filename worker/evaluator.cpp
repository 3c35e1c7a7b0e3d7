#include "worker/evaluator.hpp"

#include <chrono>
#include <exception>
#include <optional>
#include <thread>

#include "common/genome.hpp"
#include "common/problem_info.hpp"
#include "common/utf8_text.hpp"
#include "common/wire_limits.hpp"
#include "worker/benchmark_problems.hpp"
#include "worker/model_config.hpp"
#include "worker/objective_values.hpp"
#include "worker/sim/body_model.hpp"
#include "worker/sim/deadline.hpp"
#include "worker/sim/jump.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump {
namespace {

class BenchmarkEvaluator final : public Evaluator {
 public:
  explicit BenchmarkEvaluator(const RunConfig& effective)
      : problem_(effective.problem()),
        layout_(problem_info(effective).layout),
        delay_(std::chrono::milliseconds(effective.benchmark_delay_ms())),
        limit_s_(effective.max_evaluation_wall_time_s()) {}

  EvaluationOutcome evaluate(std::string_view packed_genome) const override {
    EvaluationOutcome out;
    try {
      const Bits bits = unpack_bits(packed_genome, layout_.total_bits());
      const auto x = genes_to_variables(problem_, decode_unit_genes(bits, layout_));
      out.objectives = evaluate_benchmark(problem_, x);
      out.ok = true;
      out.counters.set_steps(1);
    } catch (const std::exception& e) {
      out.error = e.what();
    }
    if (delay_.count() == 0) return out;
    // The delay stands in for a simulation, so the wall-clock limit cuts it off as it would one:
    // a delay at or beyond the limit sleeps until the limit and FAILS (the objectives, computed
    // in microseconds, are never the reason).
    const std::chrono::duration<double> limit(limit_s_);
    if (limit_s_ > 0 && delay_ >= limit) {
      const sim::Deadline deadline(limit_s_);
      std::this_thread::sleep_for(limit);
      EvaluationOutcome cut;
      cut.error = deadline.reason(-1);
      return cut;
    }
    std::this_thread::sleep_for(delay_);
    return out;
  }

 private:
  v1::Problem problem_;
  GenomeLayout layout_;
  std::chrono::milliseconds delay_;
  double limit_s_;
};

// The long jump: the model is built once; each evaluation decodes the genome into activation
// splines and simulates from take-off.
class LongjumpEvaluator final : public Evaluator {
 public:
  explicit LongjumpEvaluator(const RunConfig& effective)
      : model_(build_body_model(effective)),
        layout_(problem_info(effective).layout),
        objectives_(effective.objectives().begin(), effective.objectives().end()),
        limit_s_(effective.max_evaluation_wall_time_s()) {
    // The settled bed is built here, once per config: never per evaluation.
    if (effective.sand().mode() != v1::NONE) sand_.emplace(build_sand_model(effective));
  }

  EvaluationOutcome evaluate(std::string_view packed_genome) const override {
    EvaluationOutcome out;
    try {
      const Bits bits = unpack_bits(packed_genome, layout_.total_bits());
      const sim::Controls controls =
          sim::controls_from_genes(model_, decode_unit_genes(bits, layout_));
      // Started here, so that the limit covers the whole evaluation but its decoding.
      const sim::Deadline deadline(limit_s_);
      const sim::Outcome jump =
          sim::simulate_jump(model_, sand_ ? &*sand_ : nullptr, controls, nullptr, &deadline);
      out.counters.set_steps(jump.steps);
      out.counters.set_particle_steps(jump.particle_steps);
      out.counters.set_contacts(jump.contacts);
      ObjectiveValues values = objective_values(jump, objectives_);
      if (!values.ok()) {
        out.error = std::move(values.error);
        return out;
      }
      out.objectives = std::move(values.values);
      out.ok = true;
    } catch (const std::bad_alloc&) {
      out = {};
      out.unavailable = true;
      out.error = "this worker ran out of memory during the evaluation";
    } catch (const std::exception& e) {
      out.error = e.what();
    }
    return out;
  }

 private:
  sim::BodyModel model_;
  std::optional<sim::SandModel> sand_;
  GenomeLayout layout_;
  std::vector<int> objectives_;
  double limit_s_;
};

}  // namespace

std::unique_ptr<Evaluator> make_evaluator(const RunConfig& effective) {
  if (effective.problem() != v1::LONGJUMP) return std::make_unique<BenchmarkEvaluator>(effective);
  return std::make_unique<LongjumpEvaluator>(effective);
}

void validate_problem(const RunConfig& effective) {
  if (effective.problem() != v1::LONGJUMP) {
    make_evaluator(effective);
    return;
  }
  build_body_model(effective);
  // Every sand number is checked, but the bed is not settled here: that is the workers' job.
  if (effective.sand().mode() != v1::NONE) build_sand_model(effective, false);
}

v1::Result to_result(const EvaluationOutcome& outcome, std::uint64_t task_id, std::uint32_t attempt,
                     double wall_s) {
  v1::Result result;
  result.set_task_id(task_id);
  result.set_attempt(attempt);
  result.set_status(outcome.unavailable ? v1::UNAVAILABLE : outcome.ok ? v1::OK : v1::FAILED);
  for (const double v : outcome.objectives) result.add_objectives(v);
  result.set_error(utf8_prefix(outcome.error, kMaxErrorTextBytes));  // the wire's size limit
  *result.mutable_counters() = outcome.counters;
  result.mutable_counters()->set_wall_s(wall_s);
  return result;
}

}  // namespace longjump
