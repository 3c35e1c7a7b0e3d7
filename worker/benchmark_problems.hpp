// The standard multi-objective test problems, evaluated by workers like any other problem so the
// distributed service can be tested and tuned before (and beside) the long-jump simulation.
//
// ZDT1-4, ZDT6: Zitzler, Deb & Thiele 2000, "Comparison of multiobjective evolutionary
// algorithms: empirical results". DTLZ2: Deb, Thiele, Laumanns & Zitzler 2002, with M = 3.
// All objectives minimised. Decision variables are given in the problem's own box (see
// benchmark_bounds); they come from genes in [0, 1] by a linear map.
//
// Must never: sleep, log or do I/O (the worker adds benchmark_delay_ms around the call).
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "longjump/v1/config.pb.h"

namespace longjump {

/// Lower and upper bound of decision variable i (0-based) of the problem.
std::pair<double, double> benchmark_bounds(v1::Problem problem, std::size_t i);

/// The objective vector of x (in the problem's box). Throws std::invalid_argument on a problem
/// that is not a benchmark or a wrong number of variables.
std::vector<double> evaluate_benchmark(v1::Problem problem, std::span<const double> x);

/// Maps genes in [0, 1] into the problem's box.
std::vector<double> genes_to_variables(v1::Problem problem, std::span<const double> genes);

}  // namespace longjump
