#include "common/problem_info.hpp"

#include <cmath>

namespace longjump {
std::size_t benchmark_variable_count(v1::Problem p) {
  switch (p) {
    case v1::ZDT1:
    case v1::ZDT2:
    case v1::ZDT3:
      return 30;
    case v1::ZDT4:
    case v1::ZDT6:
      return 10;
    case v1::DTLZ2:
      return 12;
    default:
      return 0;
  }
}

ProblemInfo problem_info(const RunConfig& effective) {
  ProblemInfo info;
  info.layout.bits_per_gene = effective.bits_per_gene();
  if (effective.problem() == v1::LONGJUMP) {
    // One gene per control point of every muscle (paper: 19 x 7 at t = 0, 0.2, ..., 1.2 s).
    const auto& sim = effective.simulation();
    info.layout.genes = static_cast<std::size_t>(effective.body().muscles_size()) *
                        control_point_count(sim.control_duration_s(), sim.control_spacing_s());
    for (const int o : effective.objectives()) {
      switch (o) {
        case v1::DISTANCE:
          info.objective_columns.emplace_back("distance_m");
          info.maximise.push_back(true);
          break;
        case v1::EFFORT:
          info.objective_columns.emplace_back("effort");
          info.maximise.push_back(false);
          break;
        case v1::JOINT_LOAD:
          info.objective_columns.emplace_back("joint_load_N");
          info.maximise.push_back(false);
          break;
        default:
          break;
      }
    }
    return info;
  }
  info.layout.genes = benchmark_variable_count(effective.problem());
  const std::size_t n = effective.problem() == v1::DTLZ2 ? 3 : 2;
  for (std::size_t i = 1; i <= n; ++i) {
    info.objective_columns.push_back("f" + std::to_string(i));
    info.maximise.push_back(false);
  }
  return info;
}

std::vector<double> to_minimised(const ProblemInfo& info, const std::vector<double>& objectives) {
  std::vector<double> minimised(objectives);
  for (std::size_t i = 0; i < minimised.size() && i < info.maximise.size(); ++i) {
    if (info.maximise[i]) minimised[i] = -minimised[i];
  }
  return minimised;
}

}  // namespace longjump
