#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "worker/sim/activation_spline.hpp"

namespace longjump::sim {
namespace {

constexpr double kH = 0.2;  // the paper's knot spacing (7 points over 0 .. 1.2 s)

// S'' by a central difference; exact for a cubic piece as long as all three points lie in it.
double second_derivative(const ActivationSpline& s, double t, double d) {
  return (s.raw(t - d) - 2.0 * s.raw(t) + s.raw(t + d)) / (d * d);
}

TEST(ActivationSpline, PassesThroughEveryControlPoint) {
  const std::vector<double> v = {0.1, 0.9, 0.3, 0.0, 1.0, 0.55, 0.2};
  const ActivationSpline s(v, kH);
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double t = static_cast<double>(k) * kH;
    EXPECT_NEAR(s.raw(t), v[k], 1e-15) << k;
    EXPECT_NEAR(s.value(t), v[k], 1e-15) << k;
  }
}

TEST(ActivationSpline, MatchesHandSolvedThreePointSpline) {
  // Knots (0, 0), (h, 1), (2h, 0): 4 M_1 = 6/h^2 (0 - 2 + 0), so M_1 = -3/h^2. At t = h/2
  // (A = B = 1/2): S = 1/2 + (1/8 - 1/2) M_1 h^2 / 6 = 1/2 + 3/16 = 11/16.
  const std::vector<double> v = {0.0, 1.0, 0.0};
  const ActivationSpline s(v, kH);
  EXPECT_NEAR(s.raw(0.5 * kH), 11.0 / 16.0, 1e-15);
  EXPECT_NEAR(s.raw(1.5 * kH), 11.0 / 16.0, 1e-15);
  EXPECT_NEAR(second_derivative(s, kH - 1e-3, 5e-4), -3.0 / (kH * kH) * (1.0 - 1e-3 / kH), 1e-4);
}

TEST(ActivationSpline, HasNaturalEndConditions) {
  const std::vector<double> v = {0.1, 0.9, 0.3, 0.0, 1.0, 0.55, 0.2};
  const ActivationSpline s(v, kH);
  const double e = 1e-3, d = 5e-4;
  // S'' is linear on the end pieces, so extrapolate from two interior samples to the end.
  const double at_start = 2.0 * second_derivative(s, e, d) - second_derivative(s, 2 * e, d);
  const double end = s.duration_s();
  const double at_end =
      2.0 * second_derivative(s, end - e, d) - second_derivative(s, end - 2 * e, d);
  EXPECT_NEAR(at_start, 0.0, 1e-4);
  EXPECT_NEAR(at_end, 0.0, 1e-4);
  // Not vacuous: the curvature inside is large.
  EXPECT_GT(std::abs(second_derivative(s, kH + 0.01, d)), 10.0);
}

TEST(ActivationSpline, IsTwiceContinuouslyDifferentiableAtInteriorKnots) {
  const std::vector<double> v = {0.1, 0.9, 0.3, 0.0, 1.0, 0.55, 0.2};
  const ActivationSpline s(v, kH);
  const double d = 1e-4, e = 1e-3, ds = 1e-5;
  for (std::size_t k = 1; k + 1 < v.size(); ++k) {
    const double t = static_cast<double>(k) * kH;
    // One-sided slopes and curvatures, extrapolated to the knot from each piece.
    const double slope_left = (3 * s.raw(t) - 4 * s.raw(t - ds) + s.raw(t - 2 * ds)) / (2 * ds);
    const double slope_right = (-3 * s.raw(t) + 4 * s.raw(t + ds) - s.raw(t + 2 * ds)) / (2 * ds);
    EXPECT_NEAR(slope_left, slope_right, 1e-5) << k;
    const double curv_left =
        2.0 * second_derivative(s, t - e, d) - second_derivative(s, t - 2 * e, d);
    const double curv_right =
        2.0 * second_derivative(s, t + e, d) - second_derivative(s, t + 2 * e, d);
    EXPECT_NEAR(curv_left, curv_right, 1e-3) << k;
  }
}

TEST(ActivationSpline, ReproducesALineExactly) {
  const std::vector<double> v = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  const ActivationSpline s(v, kH);
  for (double t = 0.0; t <= 1.2; t += 0.001) EXPECT_NEAR(s.raw(t), 0.1 + 0.5 * t, 1e-14) << t;
}

TEST(ActivationSpline, TwoPointsGiveTheStraightLine) {
  const std::vector<double> v = {0.8, 0.2};
  const ActivationSpline s(v, 0.5);
  EXPECT_NEAR(s.raw(0.25), 0.5, 1e-15);
  EXPECT_NEAR(s.raw(0.1), 0.8 - 0.6 * 0.2, 1e-15);
}

TEST(ActivationSpline, ConstantControlsGiveAConstant) {
  for (const double c : {0.0, 0.37, 1.0}) {
    const std::vector<double> v(7, c);
    const ActivationSpline s(v, kH);
    for (double t = -0.1; t <= 1.4; t += 0.001) EXPECT_EQ(s.value(t), c) << t;
  }
}

TEST(ActivationSpline, HoldsEndValuesOutsideTheKnots) {
  const std::vector<double> v = {0.3, 0.9, 0.1, 0.6};
  const ActivationSpline s(v, kH);
  EXPECT_DOUBLE_EQ(s.duration_s(), 3 * kH);
  for (const double t : {-1.0, -1e-12, -0.0}) EXPECT_EQ(s.raw(t), 0.3) << t;
  for (const double t : {0.6 + 1e-12, 0.7, 100.0, std::numeric_limits<double>::infinity()})
    EXPECT_EQ(s.raw(t), 0.6) << t;
  EXPECT_EQ(s.raw(std::numeric_limits<double>::quiet_NaN()), 0.3);
}

TEST(ActivationSpline, ValueNeverLeavesUnitIntervalForAdversarialControls) {
  const std::vector<std::vector<double>> cases = {
      {0, 1, 0, 1, 0, 1, 0}, {1, 1, 0, 0, 1, 1, 0}, {0, 0, 1, 1, 0, 0, 1}, {1, 0, 0, 0, 0, 0, 1}};
  for (const auto& v : cases) {
    const ActivationSpline s(v, kH);
    bool overshoots = false;
    for (double t = -0.2; t <= 1.4; t += 1e-4) {
      const double a = s.value(t);
      EXPECT_GE(a, 0.0) << t;
      EXPECT_LE(a, 1.0) << t;
      const double r = s.raw(t);
      overshoots = overshoots || r < 0.0 || r > 1.0;
      // Clamping must not change values that were already inside.
      if (r >= 0.0 && r <= 1.0) {
        EXPECT_EQ(a, r);
      }
    }
    EXPECT_TRUE(overshoots) << "case does not exercise the clamp";
  }
}

TEST(ActivationSpline, RejectsBadInputs) {
  const std::vector<double> one = {0.5};
  const std::vector<double> none;
  const std::vector<double> ok = {0.0, 0.5, 1.0};
  EXPECT_THROW(ActivationSpline(one, kH), std::invalid_argument);
  EXPECT_THROW(ActivationSpline(none, kH), std::invalid_argument);
  for (const double h : {0.0, -0.2, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()})
    EXPECT_THROW(ActivationSpline(ok, h), std::invalid_argument) << h;
  for (const double bad : {-0.01, 1.01, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    const std::vector<double> v = {0.2, 0.4, 0.6, bad, 0.1};
    try {
      const ActivationSpline s(v, kH);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("index 3"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace longjump::sim
