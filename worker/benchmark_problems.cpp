#include "worker/benchmark_problems.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/problem_info.hpp"

namespace longjump {
namespace {

constexpr double kPi = std::numbers::pi;

std::size_t variable_count(v1::Problem problem) {
  const std::size_t n = benchmark_variable_count(problem);
  if (n == 0)
    throw std::invalid_argument("problem " + std::to_string(problem) + " is not a benchmark");
  return n;
}

// g of ZDT1-3: 1 + 9 * mean of x_2..x_n.
double zdt_g_linear(std::span<const double> x) {
  double sum = 0;
  for (std::size_t i = 1; i < x.size(); ++i) sum += x[i];
  return 1.0 + 9.0 * sum / static_cast<double>(x.size() - 1);
}

}  // namespace

std::pair<double, double> benchmark_bounds(v1::Problem problem, std::size_t i) {
  if (problem == v1::ZDT4 && i > 0) return {-5.0, 5.0};
  return {0.0, 1.0};
}

std::vector<double> genes_to_variables(v1::Problem problem, std::span<const double> genes) {
  std::vector<double> x(genes.size());
  for (std::size_t i = 0; i < genes.size(); ++i) {
    const auto [lo, hi] = benchmark_bounds(problem, i);
    x[i] = lo + (hi - lo) * genes[i];
  }
  return x;
}

std::vector<double> evaluate_benchmark(v1::Problem problem, std::span<const double> x) {
  const std::size_t n = variable_count(problem);
  if (x.size() != n) {
    throw std::invalid_argument("benchmark expects " + std::to_string(n) + " variables, got " +
                                std::to_string(x.size()));
  }
  switch (problem) {
    case v1::ZDT1: {
      const double g = zdt_g_linear(x);
      return {x[0], g * (1.0 - std::sqrt(x[0] / g))};
    }
    case v1::ZDT2: {
      const double g = zdt_g_linear(x);
      return {x[0], g * (1.0 - (x[0] / g) * (x[0] / g))};
    }
    case v1::ZDT3: {
      const double g = zdt_g_linear(x);
      const double r = x[0] / g;
      return {x[0], g * (1.0 - std::sqrt(r) - r * std::sin(10.0 * kPi * x[0]))};
    }
    case v1::ZDT4: {
      double sum = 0;
      for (std::size_t i = 1; i < n; ++i) sum += x[i] * x[i] - 10.0 * std::cos(4.0 * kPi * x[i]);
      const double g = 1.0 + 10.0 * static_cast<double>(n - 1) + sum;
      return {x[0], g * (1.0 - std::sqrt(x[0] / g))};
    }
    case v1::ZDT6: {
      const double f1 = 1.0 - std::exp(-4.0 * x[0]) * std::pow(std::sin(6.0 * kPi * x[0]), 6);
      double sum = 0;
      for (std::size_t i = 1; i < n; ++i) sum += x[i];
      const double g = 1.0 + 9.0 * std::pow(sum / static_cast<double>(n - 1), 0.25);
      return {f1, g * (1.0 - (f1 / g) * (f1 / g))};
    }
    case v1::DTLZ2: {
      // M = 3 objectives, k = n - M + 1 = 10 distance variables.
      double g = 0;
      for (std::size_t i = 2; i < n; ++i) g += (x[i] - 0.5) * (x[i] - 0.5);
      const double a0 = x[0] * kPi / 2.0;
      const double a1 = x[1] * kPi / 2.0;
      return {(1.0 + g) * std::cos(a0) * std::cos(a1), (1.0 + g) * std::cos(a0) * std::sin(a1),
              (1.0 + g) * std::sin(a0)};
    }
    default:
      break;
  }
  throw std::invalid_argument("problem " + std::to_string(problem) + " is not a benchmark");
}

}  // namespace longjump
