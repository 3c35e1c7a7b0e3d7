// What the master and the worker both need to know of a problem, derived from the effective
// config: genome length, objective names (the CSV columns) and which objectives are maximised.
//
// Must never: evaluate anything (that is the worker's job) or do I/O.
#pragma once

#include <string>
#include <vector>

#include "common/config.hpp"
#include "common/control_points.hpp"
#include "common/genome.hpp"

namespace longjump {

struct ProblemInfo {
  GenomeLayout layout;                         // genes x bits_per_gene
  std::vector<std::string> objective_columns;  // archive.csv column names, in result order
  std::vector<bool> maximise;                  // per objective: SPEA2 sees -value when true
};

ProblemInfo problem_info(const RunConfig& effective);

/// Decision variables of a benchmark problem (ZDT1-3: 30, ZDT4, ZDT6: 10, DTLZ2: 12); 0 for any
/// other problem.
std::size_t benchmark_variable_count(v1::Problem problem);

/// The objective vector as SPEA2 minimises it: maximised objectives negated.
std::vector<double> to_minimised(const ProblemInfo& info, const std::vector<double>& objectives);

}  // namespace longjump
