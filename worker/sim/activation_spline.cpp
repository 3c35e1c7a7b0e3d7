#include "worker/sim/activation_spline.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace longjump::sim {
namespace {

std::vector<double> checked_values(std::span<const double> values) {
  if (values.size() < 2)
    throw std::invalid_argument("ActivationSpline needs at least 2 control values, got " +
                                std::to_string(values.size()));
  for (std::size_t k = 0; k < values.size(); ++k) {
    // `!(0 <= v && v <= 1)` also rejects NaN.
    if (!(values[k] >= 0.0 && values[k] <= 1.0))
      throw std::invalid_argument("ActivationSpline control value at index " + std::to_string(k) +
                                  " = " + std::to_string(values[k]) +
                                  " is outside the allowed range [0, 1]");
  }
  return {values.begin(), values.end()};
}

double checked_spacing(double spacing_s) {
  if (!(std::isfinite(spacing_s) && spacing_s > 0.0))
    throw std::invalid_argument("ActivationSpline knot spacing = " + std::to_string(spacing_s) +
                                " s is outside the allowed range (0, inf)");
  return spacing_s;
}

}  // namespace

ActivationSpline::ActivationSpline(std::span<const double> values, double knot_spacing_s)
    : values_(checked_values(values)),
      second_derivative_(values_.size(), 0.0),
      spacing_s_(checked_spacing(knot_spacing_s)) {
  // Continuity of S' at interior knots with equal spacing h gives, for i = 1 .. n-2,
  //   M_{i-1} + 4 M_i + M_{i+1} = 6 / h^2 (y_{i-1} - 2 y_i + y_{i+1}),
  // with M_0 = M_{n-1} = 0 (natural ends). The system is strictly diagonally dominant, so the
  // Thomas algorithm needs no pivoting.
  const std::size_t n = values_.size();
  if (n < 3) return;            // a single segment: the natural spline is the straight line
  const std::size_t m = n - 2;  // unknowns M_1 .. M_{n-2}
  const double scale = 6.0 / (spacing_s_ * spacing_s_);
  std::vector<double> c_prime(m);  // modified super-diagonal
  std::vector<double> d_prime(m);  // modified right-hand side
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = k + 1;
    const double rhs = scale * (values_[i - 1] - 2.0 * values_[i] + values_[i + 1]);
    const double denom = k == 0 ? 4.0 : 4.0 - c_prime[k - 1];
    c_prime[k] = 1.0 / denom;
    d_prime[k] = (k == 0 ? rhs : rhs - d_prime[k - 1]) / denom;
  }
  second_derivative_[m] = d_prime[m - 1];
  for (std::size_t k = m - 1; k-- > 0;)
    second_derivative_[k + 1] = d_prime[k] - c_prime[k] * second_derivative_[k + 2];
}

double ActivationSpline::raw(double t_s) const {
  // `!(t > 0)` sends NaN here too, so the index below is always defined.
  if (!(t_s > 0.0)) return values_.front();
  const std::size_t last = values_.size() - 1;
  const double s = t_s / spacing_s_;
  if (s >= static_cast<double>(last)) return values_.back();
  const std::size_t i = std::min(static_cast<std::size_t>(s), last - 1);
  // S = A y_i + B y_{i+1} + ((A^3 - A) M_i + (B^3 - B) M_{i+1}) h^2 / 6 with B = 1 - A the
  // fraction of the piece, but with the linear part written as y_i + B (y_{i+1} - y_i): that is
  // exact at knots (B = 0) and for constant controls, so e.g. an all-zero genome stays exactly 0.
  const double b = s - static_cast<double>(i);
  const double a = 1.0 - b;
  const double h2_6 = spacing_s_ * spacing_s_ / 6.0;
  return values_[i] + b * (values_[i + 1] - values_[i]) +
         ((a * a * a - a) * second_derivative_[i] + (b * b * b - b) * second_derivative_[i + 1]) *
             h2_6;
}

double ActivationSpline::value(double t_s) const {
  return std::clamp(raw(t_s), 0.0, 1.0);
}

}  // namespace longjump::sim
