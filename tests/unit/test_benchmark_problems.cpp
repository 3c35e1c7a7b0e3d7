#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "worker/benchmark_problems.hpp"

namespace longjump {
namespace {

// On the Pareto-optimal set of ZDT1-4 and ZDT6, x_2..x_n take their optimal values (0 for ZDT1-3
// and ZDT6, 0 for ZDT4 too) so g = 1 and f2 follows the analytic front.
std::vector<double> optimal(std::size_t n, double x1) {
  std::vector<double> x(n, 0.0);
  x[0] = x1;
  return x;
}

TEST(Benchmarks, Zdt1To4FollowTheirFrontsAtGEqualsOne) {
  for (const double x1 : {0.0, 0.09, 0.25, 0.5, 1.0}) {
    const auto f1 = evaluate_benchmark(v1::ZDT1, optimal(30, x1));
    EXPECT_DOUBLE_EQ(f1[0], x1);
    EXPECT_NEAR(f1[1], 1.0 - std::sqrt(x1), 1e-15);
    const auto f2 = evaluate_benchmark(v1::ZDT2, optimal(30, x1));
    EXPECT_NEAR(f2[1], 1.0 - x1 * x1, 1e-15);
    const auto f3 = evaluate_benchmark(v1::ZDT3, optimal(30, x1));
    EXPECT_NEAR(f3[1], 1.0 - std::sqrt(x1) - x1 * std::sin(10 * std::numbers::pi * x1), 1e-15);
    const auto f4 = evaluate_benchmark(v1::ZDT4, optimal(10, x1));
    EXPECT_NEAR(f4[1], 1.0 - std::sqrt(x1), 1e-12);
  }
}

TEST(Benchmarks, ZdtGrowsAwayFromTheFront) {
  std::vector<double> x = optimal(30, 0.25);
  x[5] = 1.0;  // g = 1 + 9/29
  const double g = 1.0 + 9.0 / 29.0;
  EXPECT_NEAR(evaluate_benchmark(v1::ZDT1, x)[1], g * (1.0 - std::sqrt(0.25 / g)), 1e-14);
  std::vector<double> z = optimal(10, 0.25);
  z[1] = 1.0;  // x^2 - 10 cos(4 pi x) = 1 - 10 at x = 1: g = 1 + 90 + (1 - 10) - 8 * 10
  EXPECT_NEAR(evaluate_benchmark(v1::ZDT4, z)[1], 2.0 * (1.0 - std::sqrt(0.25 / 2.0)), 1e-12);
}

TEST(Benchmarks, Zdt6FrontAndF1) {
  const double x1 = 0.3;
  const auto f = evaluate_benchmark(v1::ZDT6, optimal(10, x1));
  const double f1 = 1.0 - std::exp(-4.0 * x1) * std::pow(std::sin(6.0 * std::numbers::pi * x1), 6);
  EXPECT_NEAR(f[0], f1, 1e-15);
  EXPECT_NEAR(f[1], 1.0 - f1 * f1, 1e-15);
}

TEST(Benchmarks, Dtlz2FrontIsTheUnitSphere) {
  for (const double a : {0.0, 0.3, 1.0}) {
    for (const double b : {0.0, 0.6, 1.0}) {
      std::vector<double> x(12, 0.5);  // g = 0
      x[0] = a;
      x[1] = b;
      const auto f = evaluate_benchmark(v1::DTLZ2, x);
      ASSERT_EQ(f.size(), 3u);
      EXPECT_NEAR(f[0] * f[0] + f[1] * f[1] + f[2] * f[2], 1.0, 1e-14);
      for (const double v : f) EXPECT_GE(v, -1e-16);
    }
  }
  std::vector<double> x(12, 0.5);
  x[2] = 1.0;  // g = 0.25: radius 1.25
  const auto f = evaluate_benchmark(v1::DTLZ2, x);
  EXPECT_NEAR(std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]), 1.25, 1e-14);
}

TEST(Benchmarks, GenesMapIntoTheBox) {
  const std::vector<double> genes = {0.0, 0.0, 1.0, 0.5};
  const auto zdt4 = genes_to_variables(v1::ZDT4, genes);
  EXPECT_EQ(zdt4, (std::vector<double>{0.0, -5.0, 5.0, 0.0}));
  EXPECT_EQ(genes_to_variables(v1::ZDT1, genes), genes);
}

TEST(Benchmarks, WrongSizesAndProblemsThrow) {
  EXPECT_THROW(evaluate_benchmark(v1::ZDT1, std::vector<double>(10, 0.0)), std::invalid_argument);
  EXPECT_THROW(evaluate_benchmark(v1::LONGJUMP, std::vector<double>(10, 0.0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace longjump
