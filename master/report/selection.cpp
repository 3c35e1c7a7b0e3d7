#include "master/report/selection.hpp"

#include <algorithm>
#include <cmath>

namespace longjump::report {
namespace {

// The member with the least `primary`, ties broken by the least `secondary`, then by index.
std::size_t best_by(const std::vector<std::vector<double>>& v, std::size_t primary,
                    std::size_t secondary) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (v[i][primary] < v[best][primary] ||
        (v[i][primary] == v[best][primary] && v[i][secondary] < v[best][secondary]))
      best = i;
  }
  return best;
}

}  // namespace

std::optional<std::size_t> knee_point(const std::vector<std::vector<double>>& minimised,
                                      std::size_t a, std::size_t b) {
  if (minimised.size() < 3) return std::nullopt;
  const std::size_t ea = best_by(minimised, a, b), eb = best_by(minimised, b, a);
  const double a0 = minimised[ea][a], a1 = minimised[eb][a];
  const double b0 = minimised[eb][b], b1 = minimised[ea][b];
  if (!(a1 > a0) || !(b1 > b0)) return std::nullopt;  // one member is best at both
  std::optional<std::size_t> knee;
  double farthest = 0;
  for (std::size_t i = 0; i < minimised.size(); ++i) {
    const double u = (minimised[i][a] - a0) / (a1 - a0);
    const double v = (minimised[i][b] - b0) / (b1 - b0);
    // Distance from the line u + v = 1, positive toward the ideal point (0, 0).
    const double distance = (1.0 - u - v) / std::sqrt(2.0);
    if (distance > farthest) {
      farthest = distance;
      knee = i;
    }
  }
  return knee;
}

std::vector<Selection> select_solutions(const RunConfig& config, const ProblemInfo& info,
                                        const std::vector<std::vector<double>>& front) {
  if (config.problem() != v1::LONGJUMP || front.empty()) return {};
  std::vector<std::vector<double>> minimised;
  for (const auto& f : front) minimised.push_back(to_minimised(info, f));
  const auto index_of = [&](v1::Objective o) -> std::optional<std::size_t> {
    for (int i = 0; i < config.objectives_size(); ++i)
      if (config.objectives(i) == o) return static_cast<std::size_t>(i);
    return std::nullopt;
  };
  const auto distance = index_of(v1::DISTANCE), effort = index_of(v1::EFFORT),
             load = index_of(v1::JOINT_LOAD);

  std::vector<Selection> chosen;
  const auto add = [&](std::size_t member, const char* name, const char* title) {
    for (auto& s : chosen) {
      if (s.member == member) {
        s.names.push_back(name);
        s.titles.push_back(title);
        return;
      }
    }
    chosen.push_back({{name}, {title}, member});
  };
  // The second key breaks ties by the other objective of the trade-off (or J1 for J3).
  if (distance)
    add(best_by(minimised, *distance, effort.value_or(*distance)), "longest-jump", "longest jump");
  if (effort)
    add(best_by(minimised, *effort, distance.value_or(*effort)), "least-effort", "least effort");
  if (distance && effort) {
    if (const auto knee = knee_point(minimised, *distance, *effort))
      add(*knee, "knee", "knee point");
  }
  if (load)
    add(best_by(minimised, *load, distance.value_or(*load)), "lowest-joint-load",
        "lowest joint load");
  return chosen;
}

}  // namespace longjump::report
