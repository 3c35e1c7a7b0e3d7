// Muscle activation from the genome's control points (docs/design.md §1): a natural cubic spline
// through the control values placed at t = 0, dt, 2 dt, ..., clamped to [0, 1] because a cubic
// overshoots between points. Before the first and after the last knot the end value holds.
//
// Must never: allocate in value(), or do I/O.
#pragma once

#include <span>
#include <vector>

namespace longjump::sim {

class ActivationSpline {
 public:
  /// `values` in [0, 1] at knots t_k = k * knot_spacing_s, at least 2 of them.
  ActivationSpline(std::span<const double> values, double knot_spacing_s);

  /// The clamped spline at time t_s.
  double value(double t_s) const;
  /// The unclamped cubic (for tests of interpolation).
  double raw(double t_s) const;

  double duration_s() const { return spacing_s_ * static_cast<double>(values_.size() - 1); }

 private:
  std::vector<double> values_;
  std::vector<double> second_derivative_;  // at the knots; 0 at both ends (natural spline)
  double spacing_s_;
};

}  // namespace longjump::sim
