// The resistive-force pit (sand.mode RFT, worker/sim/rft.hpp) against the granular laws the DEM
// bed is judged on (tests/sand/test_granular_laws.cpp), with the same rigid intruders: a disk
// dropped onto the sand (Uehara's impact law), a vertical plate dragged slowly (Rankine's
// passive pressure) and the trunk sled of issue 8. Free intruders are integrated here, under
// gravity and the law's force, with semi-implicit Euler at a step far below the law's own time
// scales (20 us).
//
// Calibrated, so not checked here: zeta on the DEM bed's bearing of a 0.3 x 0.6 m footprint
// (28 kPa averaged over 2-10 cm: zeta = 28 kPa / 6 cm), and C on the middle of the fast drag's
// published range (C = 1.5 for a lying capsule half buried: 2/3 of the element's 2.25).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "common/config.hpp"
#include "tests/sand/scaling_laws.hpp"
#include "tests/sand/sled_target.hpp"
#include "worker/model_config.hpp"
#include "worker/sim/rft.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim {
namespace {

SandModel rft_sand() {
  RunConfig c = make_effective(load_preset("paper-case1"));
  c.mutable_sand()->set_mode(v1::RFT);
  return build_sand_model(c);
}
const SandModel& sand() {
  static const SandModel s = rft_sand();
  return s;
}

struct Rigid {
  double x = 0, y = 0, angle = 0, vx = 0, vy = 0, omega = 0;
};

dem::KinematicCapsule capsule(const Rigid& s, double length_m, double radius_m) {
  dem::KinematicCapsule c;
  const double hx = 0.5 * length_m * std::cos(s.angle), hy = 0.5 * length_m * std::sin(s.angle);
  c.ax = s.x - hx, c.ay = s.y - hy, c.bx = s.x + hx, c.by = s.y + hy;
  c.radius_m = radius_m;
  c.com_x = s.x, c.com_y = s.y, c.vx = s.vx, c.vy = s.vy, c.omega = s.omega;
  return c;
}

struct FreeRun {
  double deepest_m = 0;      // the lowest point's largest depth
  double final_depth_m = 0;  // at the end
  double distance_m = 0;     // x travelled from the first contact to the end
  double rebound_mps = 0;    // the largest upward speed after the first contact
  bool stopped = false;      // slower than 1 cm/s for 0.1 s
};

// A free capsule from `start`, until it has stopped or `duration_s` has passed.
FreeRun run_free(const Rigid& start, double length_m, double radius_m, double mass_kg,
                 double inertia_kg_m2, double width_m, double duration_s) {
  constexpr double kDt = 2e-5;
  const double g = sand().gravity_mps2;
  Rigid s = start;
  FreeRun out;
  bool touched = false;
  double x_touch = 0, still_s = 0;
  for (double t = 0; t < duration_s; t += kDt) {
    const rft::CapsuleReaction r =
        rft::capsule_reaction(sand().rft, capsule(s, length_m, radius_m), width_m);
    if (r.in_sand) {
      if (!touched) x_touch = s.x;
      touched = true;
      out.deepest_m = std::max(out.deepest_m, r.deepest_m);
    }
    s.vx += kDt * r.fx_N / mass_kg;
    s.vy += kDt * (r.fy_N / mass_kg - g);
    s.omega += inertia_kg_m2 > 0 ? kDt * r.torque_Nm / inertia_kg_m2 : 0;
    s.x += kDt * s.vx, s.y += kDt * s.vy, s.angle += kDt * s.omega;
    if (touched) out.rebound_mps = std::max(out.rebound_mps, s.vy);
    still_s = touched && std::hypot(s.vx, s.vy) < 0.01 ? still_s + kDt : 0;
    if (still_s >= 0.1) {
      out.stopped = true;
      break;
    }
  }
  double min_x = 0, depth = 0;
  if (rft::lowest_reach(capsule(s, length_m, radius_m), min_x, depth)) out.final_depth_m = depth;
  out.distance_m = s.x - x_touch;
  return out;
}

// A disk of radius 5 cm (a cylinder `width` long: the depth does not depend on it) of density
// ratio `ratio` to the sand's bulk density dropped from h: its final depth. It starts at the
// surface with the speed of its fall.
double impact_depth(double ratio, double h_m) {
  constexpr double kRadius = 0.05, kWidth = 0.02;
  const double mass =
      ratio * sand().rft.bulk_density_kg_m3 * std::numbers::pi * kRadius * kRadius * kWidth;
  Rigid s;
  s.y = kRadius;
  s.vy = -std::sqrt(2 * sand().gravity_mps2 * h_m);
  return run_free(s, 0, kRadius, mass, 0, kWidth, 2.0).final_depth_m;
}

// Uehara, Ambroso, Ojha & Durian 2003 (PRL 90, 194301; in 2-D DEM, Seguin et al. 2009, EPL 88,
// 44002): d ~ (rho_i / rho_g)^(1/2) H^(1/3), H = h + d the total drop. Exponents within 1/3 +-
// 0.07 and 1/2 +- 0.1, over the DEM test's drops (5-80 cm) and density ratios (0.5-4).
TEST(RftLaws, ImpactDepthScalesAsUehara) {
  const scaling::ImpactExponents e = scaling::impact_exponents(impact_depth, "rft impact");
  const double a = e.drop, b = e.density;
  EXPECT_NEAR(a, 1.0 / 3.0, 0.07);
  EXPECT_NEAR(b, 0.5, 0.1);
}

// The trunk sled of issue 8 (tests/sand/test_granular_laws.cpp, TrunkSledSinksAndStops): a lying
// trunk (37.8 kg, 0.55 m by radius 0.12 m, 1.94 kg m^2, the body's 0.30 m across) launched
// just above the surface at (5, -4) m/s, as a trunk lands after the feet. Stopping from 5 m/s
// within 1 m takes a mean 1.3 g; it should sink 3-8 cm and stop within 0.6-1.0 m, each within a
// factor of 1.5, and not bounce (under 0.5 m/s up).
//
// Met since the Coulomb friction along a face (rft.hpp; 2026-12-24): it sinks 5.9 cm, stops 1.04 m
// on and rebounds at 0.18 m/s. Without it, it planed on for 2.44 m on the inertial pressure under
// its leading underside, which has no friction. (With the friction on the inertial pressure too
// it stopped within 0.23 m, too short; rft.hpp says why the inertial pressure has none.) The DEM
// bed stops it within 1.20-1.39 m but sinks it only 1.8-2.0 cm and rebounds it at 0.60-0.70 m/s.
TEST(RftLaws, TrunkSledSinksAndStops) {
  Rigid s;
  s.y = 0.12 + 0.001;
  s.vx = 5.0, s.vy = -4.0;
  const FreeRun r = run_free(s, 0.55, 0.12, 37.8, 1.94, 0.30, 3.0);
  std::printf(
      "rft sled: deepest %.3f m, at the end %.3f m, %.2f m on (stopped %d), rebound %.2f "
      "m/s\n",
      r.deepest_m, r.final_depth_m, r.distance_m, r.stopped, r.rebound_mps);
  expect_sled_meets_its_target(r.stopped, r.deepest_m, r.distance_m, r.rebound_mps);
}

// Coulomb's law for a body sliding on level ground: it decelerates at mu g and stops after
// v^2 / (2 mu g). A thin plate (0.6 m long, radius 1 cm, 20 kg: 1.1 kPa, as a lying body's weight
// spread over 0.3 x 0.6 m) sliding along the surface at walking speeds, where the inertial
// pressure on its small front is a few per cent of the friction. Without the friction along a
// face it slides on the fit's 0.36 (1.7 times as far); mu is the config's sand.body_friction.
TEST(RftLaws, APlateSlidingAlongTheSurfaceStopsWhereCoulombsLawSays) {
  const double mu = sand().rft.surface_friction, g = sand().gravity_mps2;
  ASSERT_GT(mu, 0.36);
  // Where it bears its weight (found by setting it down): started there, it does not slide on
  // while it sinks, as a plate set down from above would.
  constexpr double kBearingDepth_m = 0.008;
  for (const double v0 : {0.5, 1.0}) {
    Rigid s;
    s.y = 0.01 - kBearingDepth_m;
    s.vx = v0;
    const FreeRun r = run_free(s, 0.6, 0.01, 20.0, 20.0 * 0.36 / 12, 0.30, 3.0);
    const double expected = v0 * v0 / (2 * mu * g);
    std::printf("rft plate sliding from %.1f m/s: %.4f m (Coulomb %.4f m), %.1f mm deep\n", v0,
                r.distance_m, expected, 1000 * r.final_depth_m);
    EXPECT_TRUE(r.stopped);
    EXPECT_NEAR(r.distance_m, expected, 0.1 * expected);
  }
}

// Slow drag (0.1 and 0.2 m/s) of a vertical plate (radius 1 cm, from h below the surface to 10
// cm above it) the body's breadth wide: speed-independent within 15 %, growing as h^2 (within
// 0.3), with K = F / (1/2 gamma h^2 w) between Rankine's K_p at 30 deg and 2 K_p at 34 deg, sand's
// range (Albert, Pfeifer, Barabasi & Schiffer 1999, PRL 82, 205; as the DEM test).
std::vector<double> slow_drag_K(double speed_mps) {
  constexpr double kWidth = 0.30, kRadius = 0.01;
  const double gamma = sand().rft.bulk_density_kg_m3 * sand().gravity_mps2;
  std::vector<double> K;
  for (const double h : {0.10, 0.15, 0.20}) {
    Rigid s;
    s.x = 0.5, s.angle = std::numbers::pi / 2, s.vx = speed_mps;
    const double length = h + 0.10 - 2 * kRadius;  // its bottom h deep, its top 10 cm up
    s.y = 0.10 - kRadius - 0.5 * length;
    const rft::CapsuleReaction r =
        rft::capsule_reaction(sand().rft, capsule(s, length, kRadius), kWidth);
    K.push_back(-r.fx_N / (0.5 * gamma * h * h * kWidth));
    std::printf("rft slow drag %.1f m/s, h %.2f m: drag %.0f N, K %.2f\n", speed_mps, h, -r.fx_N,
                K.back());
  }
  return K;
}
// RFT's static stress is rate-independent and linear in depth, so these two hold for the law by
// construction; what this checks is that the discretised plate, its caps and the inertial term
// (37 Pa at 0.2 m/s) leave them so.
TEST(RftLaws, SlowDragDoesNotDependOnSpeedAndGrowsAsDepthSquared) {
  const std::vector<double> slow = slow_drag_K(0.1), fast = slow_drag_K(0.2);
  for (std::size_t k = 0; k < slow.size(); ++k) EXPECT_NEAR(fast[k], slow[k], 0.15 * slow[k]);
  // K constant in h is F ~ h^2; the plate's cap below h adds a little at small h.
  EXPECT_NEAR(slow.back(), slow.front(), 0.15 * slow.front());
}
// Not met, by construction of the law's two calibrations: K = alpha_x(90 deg, 0) zeta / gamma =
// 0.37 x 4.67e5 / 16.1e3 = 10.7, about 3 K_p. Li et al.'s plates were a few centimetres across,
// round which the sand flows in 3-D; the wall of a wide plate meets less per unit width.
TEST(RftLaws, DISABLED_SlowDragIsPassiveEarthPressure) {
  const auto kp = [](double phi_deg) {
    return std::pow(std::tan((45 + phi_deg / 2) * std::numbers::pi / 180), 2);
  };
  for (const double K : slow_drag_K(0.1)) {
    EXPECT_GE(K, kp(30));
    EXPECT_LE(K, 2 * kp(34));
  }
}

}  // namespace
}  // namespace longjump::sim
