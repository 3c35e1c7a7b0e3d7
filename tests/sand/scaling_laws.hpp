// Power laws fitted on log-log axes, shared by the tests of the DEM bed and of the
// resistive-force pit, so that both are judged on the same drops, ratios and fits.
#pragma once

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

namespace longjump::sim::scaling {

/// Least-squares slope of log y against log x.
inline double log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const auto n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// Uehara, Ambroso, Ojha & Durian's (2003, PRL 90, 194301) impact law d ~ (rho_i / rho_g)^b H^a,
/// H = h + d the total drop: a over drops h of 5, 20 and 80 cm at density ratio 1, b over
/// density ratios 0.5-4 from 20 cm. `depth(ratio, h)` is the final penetration; the points are
/// printed under `label`.
struct ImpactExponents {
  double drop = 0, density = 0;  // a, b
};
inline ImpactExponents impact_exponents(const std::function<double(double, double)>& depth,
                                        const char* label) {
  std::vector<double> drop, d_drop;
  for (const double h : {0.05, 0.2, 0.8}) {
    const double d = depth(1.0, h);
    std::printf("%s: density ratio 1, h %.2f m: depth %.4f m\n", label, h, d);
    drop.push_back(h + d);
    d_drop.push_back(d);
  }
  std::vector<double> ratio, d_ratio;
  for (const double r : {0.5, 1.0, 2.0, 4.0}) {
    const double d = r == 1.0 ? d_drop[1] : depth(r, 0.2);
    std::printf("%s: density ratio %.1f, h 0.2 m: depth %.4f m\n", label, r, d);
    ratio.push_back(r);
    d_ratio.push_back(d);
  }
  const ImpactExponents e{log_slope(drop, d_drop), log_slope(ratio, d_ratio)};
  std::printf("%s: d ~ H^%.3f rho^%.3f\n", label, e.drop, e.density);
  return e;
}

}  // namespace longjump::sim::scaling
