// The DEM of disks against analytic answers: restitution, contact duration, energy conservation
// without dissipation, rolling and sliding on an incline, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/lab_bed.hpp"
#include "worker/sim/dem/dem_world.hpp"
#include "worker/sim/dem/settled_bed.hpp"

namespace longjump::sim::dem {
namespace {

constexpr double kRadius = 0.005;    // m
constexpr double kDensity = 2650.0;  // kg/m^3
constexpr double kDepth = 0.01;      // out-of-plane depth, m
const double kMass = kDensity * std::numbers::pi * kRadius * kRadius * kDepth;

ContactParams params(double restitution, double friction, double rolling = 0.0) {
  ContactParams p;
  p.k_n_N_per_m = 1e4;
  p.k_t_over_k_n = 2.0 / 7.0;         // equal normal and tangential periods
  p.unloading_stiffness_ratio = 1.0;  // elastic
  p.restitution = restitution;
  p.friction = friction;
  p.rolling_friction = rolling;
  return p;
}

const Wall kFloor{0, 0, 0, 1};

struct Impact {
  double rebound_speed = 0;
  double contact_time_s = 0;
  double least_force_N = 0;  // the most negative vertical force on the disk at any step
};

// A disk hits the floor at `speed` without gravity; returns the rebound speed and how long the
// contact lasted.
Impact bounce(const ContactParams& p, double speed, double dt) {
  Particles particles;
  particles.add(0.0, kRadius + 1e-4, kRadius, kMass);
  particles.vy[0] = -speed;
  DemWorld world(p, 0.0, {kFloor}, particles);
  Impact out;
  // Contact begins and ends where the gap y - r crosses zero, interpolated within the step.
  double t = 0, gap = world.particles().y[0] - kRadius, t_in = -1;
  for (int i = 0; i < 100000; ++i) {
    world.step(dt);
    out.least_force_N = std::min(out.least_force_N, world.particles().fy[0]);
    const double new_gap = world.particles().y[0] - kRadius;
    const double crossing = t + dt * gap / (gap - new_gap);
    t += dt;
    if (gap > 0 && new_gap <= 0) t_in = crossing;
    if (gap <= 0 && new_gap > 0 && t_in >= 0) {
      out.contact_time_s = crossing - t_in;
      break;
    }
    gap = new_gap;
  }
  out.rebound_speed = world.particles().vy[0];
  return out;
}

TEST(Dem, BounceHasTheConfiguredRestitution) {
  for (const double e : {0.3, 0.5, 0.8}) {
    const ContactParams p = params(e, 0.5);
    const double dt = p.contact_duration_s(kMass) / 50;
    const Impact impact = bounce(p, 1.0, dt);
    EXPECT_NEAR(impact.rebound_speed / 1.0, e, 0.01 * e) << "e = " << e;
  }
}

TEST(Dem, ContactLastsTheDampedHalfPeriod) {
  for (const double e : {0.3, 0.5, 1.0}) {
    const ContactParams p = params(e, 0.5);
    const double t_c = p.contact_duration_s(kMass);
    const Impact impact = bounce(p, 0.5, t_c / 50);
    EXPECT_NEAR(impact.contact_time_s, t_c, 0.02 * t_c) << "e = " << e;
  }
  // The closed form itself: undamped, t_c = pi sqrt(m / k).
  EXPECT_NEAR(params(1.0, 0).contact_duration_s(kMass), std::numbers::pi * std::sqrt(kMass / 1e4),
              1e-15);
}

// Walton & Braun's latching spring (J. Rheol. 30, 949, 1986), no dashpot: the pair loads along
// k_1 to F_max = sqrt(m k_1) v and unloads along k_2 = ratio k_1, which returns F_max^2 / (2 k_2)
// of the F_max^2 / (2 k_1) it stored, so e = sqrt(k_1 / k_2). Each branch is a quarter period of
// its own spring, (pi / 2) (sqrt(m / k_1) + sqrt(m / k_2)); the force ends at the plastic overlap
// delta_0 = delta_max (1 - 1 / ratio), delta_max = v sqrt(m / k_1), which the disk then leaves at
// e v: the geometric contact lasts delta_0 / (e v) longer.
TEST(Dem, LatchingSpringReboundsWithTheRootOfItsStiffnessRatio) {
  for (const double ratio : {4.0, 6.25, 16.0}) {
    ContactParams p = params(1.0, 0.5);
    p.unloading_stiffness_ratio = ratio;
    // contact_duration_s is the unloading spring's, the one the step must resolve.
    const double t_unload = p.contact_duration_s(kMass);
    EXPECT_NEAR(t_unload, std::numbers::pi * std::sqrt(kMass / (ratio * 1e4)), 1e-15);
    const Impact impact = bounce(p, 1.0, t_unload / 50);
    EXPECT_NEAR(impact.rebound_speed, 1.0 / std::sqrt(ratio), 0.01 / std::sqrt(ratio))
        << "ratio " << ratio;
    const double e = 1.0 / std::sqrt(ratio);
    const double plastic_m = std::sqrt(kMass / 1e4) * (1.0 - 1.0 / ratio);
    const double t_c =
        0.5 * std::numbers::pi * (std::sqrt(kMass / 1e4) + std::sqrt(kMass / (ratio * 1e4))) +
        plastic_m / e;
    EXPECT_NEAR(impact.contact_time_s, t_c, 0.02 * t_c) << "ratio " << ratio;
  }
}

// The latch with its dashpot on top (the default sand's law): a cohesionless contact never pulls.
// The rebound is checked against the law itself, m x'' = -max(0, f_spring(x, x_max) + c_n x'),
// integrated here by classical RK4 at a thousandth of the contact's duration; and no step's
// force on the disk may point into the floor. Unclipped, the dashpot braked the separating disk
// to a stop inside its plastic overlap, where the spring is slack: it stayed there, stuck, and
// every free pair's restitution was 0.
double latching_dashpot_rebound(const ContactParams& p, double speed) {
  const double k_1 = p.k_n_N_per_m, k_2 = p.unloading_stiffness_ratio * k_1;
  const double c = p.damping_N_s_per_m(kMass);
  double x = 0, v = speed, x_max = 0;  // overlap and its rate (approach positive)
  const auto accel = [&](double xi, double vi) {
    const double peak = std::max(x_max, xi);
    const double spring = std::max(0.0, std::min(k_1 * xi, k_2 * (xi - peak * (1.0 - k_1 / k_2))));
    return -std::max(0.0, spring + c * vi) / kMass;
  };
  const double h = p.contact_duration_s(kMass) / 1000;
  while (x >= 0) {
    const double a1 = accel(x, v), x2 = x + 0.5 * h * v, v2 = v + 0.5 * h * a1;
    const double a2 = accel(x2, v2), x3 = x + 0.5 * h * v2, v3 = v + 0.5 * h * a2;
    const double a3 = accel(x3, v3), x4 = x + h * v3, v4 = v + h * a3;
    const double a4 = accel(x4, v4);
    x += h / 6 * (v + 2 * v2 + 2 * v3 + v4);
    v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    x_max = std::max(x_max, x);
  }
  return -v;
}
TEST(Dem, LatchingContactWithItsDashpotNeverPulls) {
  for (const double restitution : {0.4, 0.7}) {
    ContactParams p = params(restitution, 0.5);
    p.unloading_stiffness_ratio = 6.25;
    const Impact impact = bounce(p, 1.0, p.contact_duration_s(kMass) / 50);
    const double expected = latching_dashpot_rebound(p, 1.0);
    EXPECT_GT(expected, 0.05);
    EXPECT_LT(expected, 1.0 / std::sqrt(6.25));  // the dashpot takes some of the spring's 0.4
    EXPECT_NEAR(impact.rebound_speed, expected, 0.02 * expected) << restitution;
    EXPECT_GE(impact.least_force_N, 0.0) << restitution;
  }
}

// Why the default step can be t_c / 10 (docs/model.md): the latching contact's rebound does not
// drift with the step. From 50 steps a contact down to 8 it scatters within 3 % (where the step
// meets the point the force reaches zero), with no trend, while the elastic spring's falls
// steadily, by 5 % at 10 steps and 8 % at 8 (its restitution is the dashpot's, which the step
// resolves).
TEST(Dem, LatchingContactReboundDoesNotDependOnTheStep) {
  ContactParams p = params(0.4, 0.5);
  p.unloading_stiffness_ratio = 6.25;
  const double t_c = p.contact_duration_s(kMass);
  const double fine = bounce(p, 1.0, t_c / 50).rebound_speed;
  for (const double steps : {20.0, 15.0, 12.0, 10.0, 8.0})
    EXPECT_NEAR(bounce(p, 1.0, t_c / steps).rebound_speed, fine, 0.03 * fine) << steps;
  const ContactParams elastic = params(0.4, 0.5);
  const double t_e = elastic.contact_duration_s(kMass);
  const double elastic_fine = bounce(elastic, 1.0, t_e / 50).rebound_speed;
  EXPECT_LT(bounce(elastic, 1.0, t_e / 8).rebound_speed, 0.95 * elastic_fine);
}

// Without the latch (ratio 1) the law is the elastic one bit for bit: the same bounce.
TEST(Dem, LatchingSpringOfRatioOneIsTheElasticSpring) {
  ContactParams latched = params(0.5, 0.5);
  latched.unloading_stiffness_ratio = 1.0;
  const ContactParams elastic = params(0.5, 0.5);
  const double dt = elastic.contact_duration_s(kMass) / 50;
  EXPECT_EQ(bounce(latched, 1.0, dt).rebound_speed, bounce(elastic, 1.0, dt).rebound_speed);
}

TEST(Dem, EnergyIsConservedWithoutDampingAndFriction) {
  // Disks in a closed box, no gravity, elastic and frictionless.
  const ContactParams p = params(1.0, 0.0);
  Particles particles;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 5; ++col) {
      particles.add(0.02 + 0.025 * col, 0.02 + 0.025 * row,
                    kRadius * (1.0 + 0.1 * ((row + col) % 3)), kMass);
      particles.vx.back() = 0.3 * std::cos(1.7 * (row * 5 + col));
      particles.vy.back() = 0.3 * std::sin(2.3 * (row * 5 + col));
    }
  }
  for (std::size_t i = 0; i < particles.size(); ++i) {
    particles.mass[i] =
        kDensity * std::numbers::pi * particles.radius[i] * particles.radius[i] * kDepth;
    particles.inertia[i] = 0.5 * particles.mass[i] * particles.radius[i] * particles.radius[i];
  }
  const std::vector<Wall> box = {{0, 0, 0, 1}, {0, 0.12, 0, -1}, {0, 0, 1, 0}, {0.14, 0, -1, 0}};
  DemWorld world(p, 0.0, box, particles);
  const double e0 = world.kinetic_energy_J();
  const double dt = p.contact_duration_s(kMass / 2) / 50;
  std::size_t collisions = 0, previous = 0;
  double worst = 0;
  while (collisions < 1000) {
    world.step(dt);
    const std::size_t now = world.active_contacts();
    if (now > previous) collisions += now - previous;
    previous = now;
    const double e = world.kinetic_energy_J() + world.elastic_energy_J();
    worst = std::max(worst, std::abs(e - e0) / e0);
    ASSERT_LT(world.steps(), 10000000u);
  }
  EXPECT_LT(worst, 1e-3);
}

// A disk released on an incline of angle theta: it rolls at (2/3) g sin(theta) while
// tan(theta) <= 3 mu, and slides at g (sin(theta) - mu cos(theta)) beyond.
struct Incline {
  double acceleration_mps2 = 0;  // along the slope, once the contact has settled
  double travel_m = 0;           // down the slope over the same time
};

Incline release_on_incline(double theta, double mu, double rolling = 0.0) {
  const double g = 9.81;
  const ContactParams p = params(0.4, mu, rolling);
  // The incline's surface through the origin; the disk rests on it (static overlap).
  const double nx = -std::sin(theta), ny = std::cos(theta);
  const double overlap = kMass * g * std::cos(theta) / p.k_n_N_per_m;
  Particles particles;
  particles.add(nx * (kRadius - overlap), ny * (kRadius - overlap), kRadius, kMass);
  DemWorld world(p, g, {{0, 0, nx, ny}}, particles);
  const double dt = p.contact_duration_s(kMass) / 50;
  // Let the contact settle into steady rolling, then measure velocity change along the slope.
  const double down_x = -std::cos(theta), down_y = -std::sin(theta);
  const auto speed = [&] {
    return world.particles().vx[0] * down_x + world.particles().vy[0] * down_y;
  };
  for (int i = 0; i < 2000; ++i) world.step(dt);
  const double v0 = speed();
  const double x0 = world.particles().x[0], y0 = world.particles().y[0];
  const int steps = 20000;
  for (int i = 0; i < steps; ++i) world.step(dt);
  Incline out;
  out.acceleration_mps2 = (speed() - v0) / (steps * dt);
  out.travel_m = (world.particles().x[0] - x0) * down_x + (world.particles().y[0] - y0) * down_y;
  return out;
}

double incline_acceleration(double theta, double mu, double rolling = 0.0) {
  return release_on_incline(theta, mu, rolling).acceleration_mps2;
}

TEST(Dem, DiskRollsDownAnInclineAtTwoThirdsGSinTheta) {
  for (const double degrees : {10.0, 20.0, 30.0}) {
    const double theta = degrees * std::numbers::pi / 180;
    const double mu = 0.5;  // tan(30 deg) = 0.58 <= 1.5
    EXPECT_NEAR(incline_acceleration(theta, mu), 2.0 / 3.0 * 9.81 * std::sin(theta),
                0.005 * 2.0 / 3.0 * 9.81 * std::sin(theta))
        << degrees << " deg";
  }
}

TEST(Dem, DiskSlidesBeyondThePureRollingLimit) {
  const double theta = 40 * std::numbers::pi / 180;
  const double mu = 0.2;  // tan(40 deg) = 0.84 > 3 mu = 0.6
  const double expected = 9.81 * (std::sin(theta) - mu * std::cos(theta));
  EXPECT_NEAR(incline_acceleration(theta, mu), expected, 0.005 * expected);
}

// Rolling resistance against a wall: the lever arm is the disk's radius, so the torque it holds is
// at most mu_r r N. The disk stays put while tan(theta) <= mu_r (a torque that only opposed the
// spin could not hold it: it would creep), and beyond it rolls at (2/3) g (sin - mu_r cos).
TEST(Dem, RollingResistanceHoldsADiskBelowItsAngleAndSlowsItAbove) {
  const double mu_r = 0.2;  // holds up to atan(0.2) = 11.3 deg
  for (const double degrees : {5.0, 11.0}) {
    // Held: it moves no more than its contact springs stretch, about a micrometre (a torque
    // that only opposed the spin would let it creep at r omega = 2 g sin(theta) dt: 0.03 to
    // 0.06 mm over this time).
    const Incline held = release_on_incline(degrees * std::numbers::pi / 180, 0.5, mu_r);
    EXPECT_LT(std::abs(held.travel_m), 1e-6) << degrees << " deg";
    EXPECT_NEAR(held.acceleration_mps2, 0.0, 1e-3) << degrees << " deg";
  }
  for (const double degrees : {15.0, 25.0}) {
    const double theta = degrees * std::numbers::pi / 180;
    const double expected = 2.0 / 3.0 * 9.81 * (std::sin(theta) - mu_r * std::cos(theta));
    EXPECT_NEAR(incline_acceleration(theta, 0.5, mu_r), expected, 0.005 * expected)
        << degrees << " deg";
  }
}

// Rolling resistance acts on the pair's relative rotation (Ai et al. 2011), so it is objective:
// two touching disks spinning together at the same rate (as a pair turning rigidly would) feel
// no rolling torque and keep their spin, while two spinning against each other are slowed,
// equally and oppositely. (A law on each disk's own spin slows both in either case: it resists
// the mean rotation a sheared bed must have, and made the bed several times too strong.)
TEST(Dem, RollingResistanceIsOnTheRelativeRotationOnly) {
  const auto spins_after = [](double omega_a, double omega_b) {
    Particles p;
    const double gap = 2 * kRadius - 1e-5;  // touching, barely overlapping
    p.add(0.0, 0.0, kRadius, kMass);
    p.add(gap, 0.0, kRadius, kMass);
    p.omega[0] = omega_a;
    p.omega[1] = omega_b;
    DemWorld world(params(0.4, 0.0, 0.5), 0.0, {}, p);  // frictionless: no tangential force
    for (int k = 0; k < 20; ++k) world.step(1e-6);
    return std::pair{world.particles().omega[0], world.particles().omega[1]};
  };
  const auto [a, b] = spins_after(5.0, 5.0);
  EXPECT_EQ(a, 5.0);
  EXPECT_EQ(b, 5.0);
  const auto [c, d] = spins_after(5.0, -5.0);
  EXPECT_LT(c, 5.0);
  EXPECT_GT(d, -5.0);
  EXPECT_NEAR(c, -d, 1e-12);
}

// A wall may be a stretch of its line: past an open end a disk feels nothing; past an end with
// a corner it is pushed away from the corner point, along the line from it to the centre.
TEST(Dem, WallStretchesEndOpenOrAtACorner) {
  const Wall open{0, 0, 0, 1, -1.0, 0.0, false, false};  // floor y = 0 for x in [0, 1]
  const Wall cornered{0, 0, 0, 1, -1.0, 0.0, true, true};
  double d = 0, nx = 0, ny = 0;
  ASSERT_TRUE(wall_gap(open, 0.5, 0.003, 0.005, d, nx, ny));  // over the stretch
  EXPECT_DOUBLE_EQ(d, 0.003);
  EXPECT_DOUBLE_EQ(ny, 1.0);
  EXPECT_FALSE(wall_gap(open, -0.002, 0.003, 0.005, d, nx, ny));    // beyond an open end
  ASSERT_TRUE(wall_gap(cornered, -0.003, 0.004, 0.01, d, nx, ny));  // beyond the corner at x = 0
  EXPECT_NEAR(d, 0.005, 1e-15);
  EXPECT_NEAR(nx, -0.6, 1e-15);
  EXPECT_NEAR(ny, 0.8, 1e-15);
  EXPECT_FALSE(wall_gap(cornered, -0.003, 0.004, 0.005, d, nx, ny));  // out of reach
  // Behind the stretch (below the floor) the distance is negative: pushed back up, not through.
  ASSERT_TRUE(wall_gap(open, 0.5, -0.001, 0.005, d, nx, ny));
  EXPECT_DOUBLE_EQ(d, -0.001);

  // A disk dropped onto the corner of a step bounces off along the corner's normal.
  Particles particles;
  particles.add(-0.6 * (kRadius + 1e-4), 0.8 * (kRadius + 1e-4), kRadius, kMass);
  particles.vx[0] = 0.6;
  particles.vy[0] = -0.8;
  DemWorld world(params(1.0, 0.0), 0.0, {cornered}, particles);
  const double dt = params(1.0, 0.0).contact_duration_s(kMass) / 50;
  for (int i = 0; i < 200; ++i) world.step(dt);
  EXPECT_NEAR(world.particles().vx[0], -0.6, 1e-6);
  EXPECT_NEAR(world.particles().vy[0], 0.8, 1e-6);
}

// A frozen disk is a fixed obstacle: gravity and the disk resting on it leave it in place, and
// the resting disk settles at the static overlap m g / k_n on it. Thawed, it falls again.
TEST(Dem, FrozenDiskHoldsItsPlaceAndCarriesALoad) {
  const ContactParams p = params(0.4, 0.5);
  Particles particles;
  particles.add(0.0, 0.0, kRadius, kMass);
  particles.add(0.0, 2 * kRadius + 1e-4, kRadius, kMass);
  DemWorld world(p, 9.81, {}, particles);
  world.set_frozen({0}, true);
  const double dt = p.contact_duration_s(kMass) / 50;
  for (int i = 0; i < 50000; ++i) world.step(dt);
  EXPECT_EQ(world.particles().x[0], 0.0);
  EXPECT_EQ(world.particles().y[0], 0.0);
  const double overlap = 2 * kRadius - world.particles().y[1];
  EXPECT_NEAR(overlap, kMass * 9.81 / p.k_n_N_per_m, 1e-3 * kMass * 9.81 / p.k_n_N_per_m);
  world.set_frozen({0}, false);
  for (int i = 0; i < 100; ++i) world.step(dt);
  EXPECT_LT(world.particles().vy[0], 0.0);
}

// The plane-strain correction (capsule_contact.hpp, plane_strain_factor): a capsule lying on a
// row of frozen disks touches them all on its side. Its reaction is the slab's with no footprint
// width or one wider than the loaded length, and breadth / loaded length of it with a narrower
// one; a capsule standing on a disk touches it at its cap's tip, which keeps the slab's reaction.
double capsule_fy(const std::vector<std::pair<double, double>>& disks, KinematicCapsule capsule,
                  double footprint_width_m) {
  const ContactParams p = params(0.4, 0.5);
  Particles particles;
  std::vector<std::uint32_t> all;
  for (const auto& [x, y] : disks) {
    all.push_back(static_cast<std::uint32_t>(particles.size()));
    particles.add(x, y, kRadius, kMass);
  }
  DemWorld world(p, 0.0, {}, particles);
  world.set_frozen(all, true);
  capsule.footprint_width_m = footprint_width_m;
  world.set_capsule_law({1e4, 0.5, 0.6});
  world.set_capsules({&capsule, 1});
  world.reset_capsule_reactions();
  world.step(p.contact_duration_s(kMass) / 50);
  return world.capsule_reactions()[0].fy_N / static_cast<double>(world.capsule_evaluations());
}

TEST(Dem, LyingCapsuleSideBearsAsAFootingOfItsWidth) {
  // 15 disks 2 cm apart under the cylinder of a capsule from x = 0 to 0.4 m, each overlapped by
  // 1 mm: contact points from x = 0.06 to 0.34 m, a loaded length of 0.28 m.
  std::vector<std::pair<double, double>> row;
  for (int i = 0; i < 15; ++i) row.emplace_back(0.06 + 0.02 * i, 0.0);
  const double r = 0.05, y = kRadius + r - 0.001;
  const KinematicCapsule lying{0, y, 0.4, y, r, 0.2, y, 0, 0, 0};
  const double slab = capsule_fy(row, lying, 0);
  EXPECT_NEAR(slab, 15 * 1e4 * 0.001, 1e-9);  // 15 springs of 10^4 N/m at 1 mm
  EXPECT_EQ(capsule_fy(row, lying, 0.5), slab);
  EXPECT_NEAR(capsule_fy(row, lying, 0.07), slab * 0.07 / 0.28, 1e-12);
  // On end, on one disk: its cap's tip carries the load, whatever the footprint.
  const KinematicCapsule standing{0.06, y, 0.06, y + 0.3, r, 0.06, y + 0.15, 0, 0, 0};
  const double tip = capsule_fy({{0.06, 0.0}}, standing, 0);
  EXPECT_NEAR(tip, 1e4 * 0.001, 1e-9);
  EXPECT_EQ(capsule_fy({{0.06, 0.0}}, standing, 0.001), tip);
}

// A mark is a contact with sand in the bed (DemWorld::set_mark_height), not with a grain in
// flight that hits a trailing limb: the capsule's contact force acts either way.
TEST(Dem, AGrainInFlightLeavesNoMark) {
  const auto reaction = [](double disk_y, bool mark_height_set) {
    Particles particles;
    particles.add(5.0, disk_y, kRadius, kMass);
    DemWorld world(params(0.4, 0.5), 0.0, {}, particles);
    if (mark_height_set) world.set_mark_height(kRadius);
    const double r = 0.05, y = disk_y + kRadius + r - 0.001;  // 1 mm into the disk, above it
    const KinematicCapsule capsule{4.9, y, 5.3, y, r, 5.1, y, 0, 0, 0};
    world.set_capsule_law({1e4, 0.5, 0.6});
    world.set_capsules({&capsule, 1});
    world.reset_capsule_reactions();
    world.step(1e-6);
    return world.capsule_reactions()[0];
  };
  const CapsuleReaction in_flight = reaction(0.25, true);
  EXPECT_GE(in_flight.contacts, 1u);  // once per force evaluation
  EXPECT_GT(in_flight.fy_N, 0.0);
  EXPECT_EQ(in_flight.min_contact_x_m, std::numeric_limits<double>::infinity());
  EXPECT_NEAR(reaction(0.25, false).min_contact_x_m, 5.0, 1e-9);  // every contact counted
  const CapsuleReaction in_bed = reaction(-0.01, true);
  EXPECT_NEAR(in_bed.min_contact_x_m, 5.0, 1e-9);
}

// A disk of the default sand (8 mm, 2100 kg/m^3 on the 2 cm slab) resting on a floor that moves
// along under it (a capsule at 0.2 m/s), with the default body contact (10^6 N/m, restitution
// 0.2, friction 0.6) at a step of t_c / 10 of that contact (3.2e-5 s; the landing's is 2e-5 s).
// Rigid-body mechanics says friction takes it to rolling without slip and then vanishes: the
// impulse J that stops the slip gives m v = J and I omega = J r, and v + omega r = v_floor, so v =
// v_floor / 3 for a disk (I = m r^2 / 2). The viscous regularisation of Coulomb's law was 2 sqrt(m
// k) steep, past what this integrator keeps stable (3 c dt / m < 1; here 2.1, and 0.75 with the
// slope m / (4 dt); at the landing's step, every disk under 10.5 mm was past it): the force then
// flipped between +mu f_n and -mu f_n at every step and the disk crept, its contact slipping at
// cm/s.
TEST(Dem, ADiskOnAMovingBodyRollsWithItWithoutSlipAndTheFrictionVanishes) {
  constexpr double r = 0.008, density = 2100, slab = 0.02, floor_speed = 0.2, g = 9.81;
  const double m = density * std::numbers::pi * r * r * slab;
  ContactParams body_law;  // what sand_model_config builds from the body's numbers
  body_law.k_n_N_per_m = 1e6;
  body_law.restitution = 0.2;
  body_law.unloading_stiffness_ratio = 1.0;
  const double dt = body_law.contact_duration_s(m) / 10;
  Particles particles;
  particles.add(0.0, r - m * g / 1e6, r, m);  // on the floor's top (y = 0), at its static overlap
  DemWorld world(params(0.4, 0.5), g, {}, particles);
  world.set_capsule_law({1e6, body_law.damping_ratio(), 0.6});
  constexpr double capsule_r = 0.05;
  double floor_x = 0;
  std::vector<double> friction_N;
  for (int i = 0; i < 20000; ++i) {                       // 0.65 s
    const double vx = i * dt < 0.05 ? 0.0 : floor_speed;  // settled first, then moving
    const KinematicCapsule floor{floor_x - 1, -capsule_r, floor_x + 1, -capsule_r, capsule_r,
                                 floor_x,     -capsule_r, vx,          0,          0};
    world.set_capsules({&floor, 1});
    world.reset_capsule_reactions();
    world.step(dt);
    floor_x += vx * dt;
    friction_N.push_back(-world.capsule_reactions()[0].fx_N /
                         static_cast<double>(world.capsule_evaluations()));
  }
  const Particles& p = world.particles();
  EXPECT_NEAR(p.vx[0], floor_speed / 3, 1e-3 * floor_speed);
  EXPECT_NEAR(p.vx[0] + p.omega[0] * r, floor_speed, 1e-4);  // the contact point does not slip
  const double cap = 0.6 * m * g;
  for (std::size_t k = friction_N.size() - 100; k < friction_N.size(); ++k)
    ASSERT_LT(std::abs(friction_N[k]), 1e-3 * cap) << "step " << k << ": " << friction_N[k] << " N";
}

// A change of particles leaves the forces stale, and the next step evaluates them before it moves
// anything. That evaluation must see the capsules where they are at the step's start: the landing
// sets them for the step's end before calling step, so it refreshes them first, with the capsules
// of the start. Velocity Verlet then kicks a disk with the mean of the two evaluations: here the
// capsule at A pushes k delta and at B none, so v = k delta dt / (2 m). Evaluated against B alone
// (the landing before 2026-12-25), the disk would not move.
// Each body contact's friction keeps its slope under m / (4 dt), the limit for one contact; a disk
// touching two segments at once has two of them. Rigid-body mechanics again gives the answer
// once the friction has caught it: held between two segments moving together (a foot on it, the
// floor under it), the disk moves with them without spinning; lying where two segments meet under
// it (the foot and the toe at their joint, their round ends at the same point), it rolls without
// slip at a third of their speed, as on one. Neither flips, at the landing's sand step.
TEST(Dem, ADiskTouchingTwoMovingSegmentsIsCaughtByBoth) {
  constexpr double r = 0.008, density = 2100, slab = 0.02, speed = 0.2, g = 9.81;
  constexpr double capsule_r = 0.05, squeeze = 2e-5, dt = 2e-5;  // the landing's step
  const double m = density * std::numbers::pi * r * r * slab;
  ContactParams body_law;
  body_law.k_n_N_per_m = 1e6;
  body_law.restitution = 0.2;
  body_law.unloading_stiffness_ratio = 1.0;
  const auto run = [&](bool held) {
    Particles particles;
    particles.add(0.0, r, r, m);
    DemWorld world(params(0.4, 0.5), g, {}, particles);
    world.set_capsule_law({1e6, body_law.damping_ratio(), 0.6});
    double x = 0, worst_slip = 0;
    for (int i = 0; i < 30000; ++i) {  // 0.6 s: still 0.05 s, then moving
      const double vx = i * dt < 0.05 ? 0.0 : speed, floor_y = -capsule_r + squeeze;
      const double roof_y = 2 * r + capsule_r - squeeze;
      const KinematicCapsule two[2] = {
          held ? KinematicCapsule{x - 1, floor_y, x + 1, floor_y, capsule_r, x, floor_y, vx, 0, 0}
               : KinematicCapsule{x - 1, floor_y, x, floor_y, capsule_r, x, floor_y, vx, 0, 0},
          held ? KinematicCapsule{x - 1, roof_y, x + 1, roof_y, capsule_r, x, roof_y, vx, 0, 0}
               : KinematicCapsule{x, floor_y, x + 1, floor_y, capsule_r, x, floor_y, vx, 0, 0}};
      world.set_capsules({two, 2});
      world.step(dt);
      x += vx * dt;
      const Particles& p = world.particles();
      if (i > 25000)
        worst_slip = std::max(worst_slip, std::abs(p.vx[0] + (held ? 0 : p.omega[0] * r) - speed));
    }
    return std::pair{world.particles(), worst_slip};
  };
  const auto [held, held_slip] = run(true);
  EXPECT_NEAR(held.vx[0], speed, 1e-4);
  EXPECT_NEAR(held.omega[0], 0.0, 1e-3);
  EXPECT_LT(held_slip, 1e-4);
  const auto [lying, lying_slip] = run(false);
  EXPECT_NEAR(lying.vx[0], speed / 3, 1e-3 * speed);
  EXPECT_LT(lying_slip, 1e-4);
}

TEST(Dem, StaleForcesAreRefreshedAgainstTheCapsulesWhereTheyAreNow) {
  constexpr double r = 0.01, capsule_r = 0.05, overlap = 1e-4, k = 1e6, dt = 1e-6;
  Particles particles;
  particles.add(0, 0, r, kMass);
  DemWorld world(params(0.4, 0.5), 0.0, {}, particles);  // no gravity: the capsule alone acts
  world.set_capsule_law({k, 0.0, 0.0});
  const double x_a = -(r + capsule_r - overlap);
  const KinematicCapsule at_a{x_a, -1, x_a, 1, capsule_r, x_a, 0, 0, 0, 0};
  const KinematicCapsule at_b{-1, -1, -1, 1, capsule_r, -1, 0, 0, 0, 0};  // clear of the disk
  world.set_capsules({&at_a, 1});
  world.refresh_forces(dt);
  world.set_capsules({&at_b, 1});
  world.step(dt);
  EXPECT_NEAR(world.particles().vx[0], k * overlap * dt / (2 * kMass),
              1e-9 * k * overlap * dt / kMass);
  // Current forces are left alone: no evaluation is added, whatever the capsules are now.
  world.set_capsules({&at_a, 1});
  world.reset_capsule_reactions();
  world.refresh_forces(dt);
  EXPECT_EQ(world.capsule_evaluations(), 0U);
}

TEST(Dem, RunsAreBitIdentical) {
  const auto run = [] {
    Particles particles;
    for (int i = 0; i < 60; ++i) {
      particles.add(0.011 * (i % 10) + 0.006, 0.006 + 0.011 * (i / 10) + 0.0005 * (i % 3), kRadius,
                    kMass);
    }
    DemWorld world(params(0.4, 0.5, 0.2), 9.81, {{0, 0, 0, 1}, {0, 0, 1, 0}, {0.115, 0, -1, 0}},
                   particles);
    for (int s = 0; s < 3000; ++s) world.step(2e-5);
    return world.particles();
  };
  const Particles a = run(), b = run();
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.omega, b.omega);
}

// Taking disks out (the sand the floating window leaves behind) and putting new ones in (the
// column it lays at its front) must not disturb the others: a pile in a box, with friction,
// rolling resistance and the latching spring, so that its contacts carry history, moves bit for
// bit as the same pile alone, whether three free-falling disks leave it midway or join it midway.
// (The pile alone removes or appends no disks at the same step, since either change re-evaluates
// the forces before the next step.) A contact renumbered wrong, or its history dropped, would
// change the pile's next steps.
Particles pile() {
  Particles particles;
  for (int i = 0; i < 60; ++i) {
    // Odd rows offset by 4 mm: each disk lands off-centre on the two below, and slides and rolls.
    particles.add(0.0105 * (i % 10) + 0.006 + 0.004 * ((i / 10) % 2),
                  0.006 + 0.0105 * (i / 10) + 0.0005 * (i % 3), kRadius, kMass);
  }
  return particles;
}

ContactParams pile_params() {
  ContactParams p = params(0.4, 0.5, 0.2);
  p.unloading_stiffness_ratio = 2.0;
  return p;
}

const std::vector<Wall> kBox{{0, 0, 0, 1}, {0, 0, 1, 0}, {0.115, 0, -1, 0}};
constexpr double kPileDt = 2e-5;
constexpr int kPileSteps = 1500;

// Three disks high above the pile: they fall freely for the test's 0.06 s.
Particles strays() {
  Particles particles;
  for (int k = 0; k < 3; ++k) particles.add(0.02 + 0.03 * k, 0.5, kRadius, kMass);
  return particles;
}

void expect_same_pile(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.omega, b.omega);
}

// The pile alone, with an empty removal or append midway.
Particles pile_alone(bool remove) {
  DemWorld world(pile_params(), 9.81, kBox, pile());
  for (int s = 0; s < kPileSteps; ++s) world.step(kPileDt);
  if (remove) {
    world.remove({});
  } else {
    world.append({});
  }
  for (int s = 0; s < kPileSteps; ++s) world.step(kPileDt);
  return world.particles();
}

TEST(Dem, RemovingDisksLeavesTheOthersAsIfTheyHadNeverBeen) {
  // The strays interleaved with the pile (at indices 0, 21 and 42), so that removal renumbers.
  Particles mixed;
  const Particles p = pile(), s = strays();
  std::vector<std::uint32_t> stray_indices;
  for (std::size_t i = 0, k = 0; i < p.size(); ++i) {
    if (i % 20 == 0) {
      stray_indices.push_back(static_cast<std::uint32_t>(mixed.size()));
      mixed.add(s.x[k], s.y[k], s.radius[k], s.mass[k]);
      ++k;
    }
    mixed.add(p.x[i], p.y[i], p.radius[i], p.mass[i]);
  }
  DemWorld world(pile_params(), 9.81, kBox, mixed);
  for (int step = 0; step < kPileSteps; ++step) world.step(kPileDt);
  std::size_t with_history = 0;  // the pile has landed: its contacts carry history
  for (const Contact& c : world.contacts())
    with_history += c.tangential_spring_m != 0 && c.rolling_rad != 0 ? 1 : 0;
  EXPECT_GT(with_history, 10u);
  world.remove(stray_indices);
  for (int step = 0; step < kPileSteps; ++step) world.step(kPileDt);
  expect_same_pile(world.particles(), pile_alone(true));
}

TEST(Dem, AppendedDisksLeaveTheOthersAloneAndMoveThemselves) {
  DemWorld world(pile_params(), 9.81, kBox, pile());
  for (int step = 0; step < kPileSteps; ++step) world.step(kPileDt);
  world.append(strays());
  for (int step = 0; step < kPileSteps; ++step) world.step(kPileDt);
  Particles piled = world.particles();
  // The appended disks fell freely for the second half: y = y0 - g t^2 / 2 (velocity Verlet is
  // exact under a constant force).
  const double t = kPileSteps * kPileDt;
  for (std::size_t k = 60; k < 63; ++k) {
    EXPECT_NEAR(piled.y[k], 0.5 - 0.5 * 9.81 * t * t, 1e-12);
    EXPECT_NEAR(piled.vy[k], -9.81 * t, 1e-12);
  }
  for (auto* v : {&piled.x, &piled.y, &piled.vx, &piled.omega}) v->resize(60);
  expect_same_pile(piled, pile_alone(false));
}

// The disk-pair kernels (pair_forces.hpp) differ in how many contacts they take at a time and in
// their instruction set, and must not differ in a bit: the law's selects, the lanes' gathers and
// the order of each disk's sums are all in play. The pile above, struck by three disks falling
// from 5 cm (its contacts load, slide, roll and part), with the latching spring and without,
// and with disks taken out midway (a re-evaluation that reads the springs without moving them).
struct KernelRun {
  Particles particles;
  std::vector<Contact> contacts;
  std::size_t most_candidates_apart = 0;
};

KernelRun run_with(DiskPairKernel kernel, bool latching) {
  Particles disks = pile();
  for (int k = 0; k < 3; ++k) disks.add(0.025 + 0.03 * k, 0.125, kRadius, kMass);
  ContactParams p = pile_params();
  if (!latching) p.unloading_stiffness_ratio = 1.0;
  DemWorld world(p, 9.81, kBox, disks);
  world.set_disk_pair_kernel(kernel);
  KernelRun run;
  for (int step = 0; step < 2 * kPileSteps; ++step) {
    if (step == kPileSteps) world.remove(std::vector<std::uint32_t>{3, 30});
    world.step(kPileDt);
    run.most_candidates_apart =
        std::max(run.most_candidates_apart, world.contacts().size() - world.active_contacts());
  }
  run.particles = world.particles();
  run.contacts = world.contacts();
  return run;
}

void expect_same_bits(const KernelRun& a, const KernelRun& b) {
  expect_same_pile(a.particles, b.particles);
  EXPECT_EQ(a.particles.vy, b.particles.vy);
  EXPECT_EQ(a.particles.fx, b.particles.fx);
  EXPECT_EQ(a.particles.torque, b.particles.torque);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  std::size_t springs_apart = 0;
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    springs_apart += a.contacts[k].tangential_spring_m != b.contacts[k].tangential_spring_m ||
                     a.contacts[k].rolling_rad != b.contacts[k].rolling_rad;
  }
  EXPECT_EQ(springs_apart, 0u) << "contacts whose springs differ";
}

// A bed of about 900 disks, settled, whose side wall is then taken away: the sand slumps, and
// every lane of every block meets pairs that load, slide, roll and part. (The pile alone missed
// a kernel built for AVX-512, where GCC 12 fused a multiply with an add despite
// -ffp-contract=off and this bed's forces differed in their last bit from the third step.)
KernelRun slump_with(DiskPairKernel kernel, bool latching) {
  BedSpec spec = testing::lab_bed_spec(0.25, 0.12);
  spec.contact.unloading_stiffness_ratio = latching ? 2.0 : 1.0;
  static const SettledBed latched = settle_bed(spec);
  spec.contact.unloading_stiffness_ratio = 1.0;
  static const SettledBed elastic = settle_bed(spec);
  spec.contact.unloading_stiffness_ratio = latching ? 2.0 : 1.0;
  const SettledBed& bed = latching ? latched : elastic;
  DemWorld world(spec.contact, 9.81, {{0, -bed.depth_m, 0, 1}, {0, 0, 1, 0}}, bed.particles);
  world.set_disk_pair_kernel(kernel);
  KernelRun run;
  for (int step = 0; step < 400; ++step) {
    world.step(bed_time_step_s(spec));
    run.most_candidates_apart =
        std::max(run.most_candidates_apart, world.contacts().size() - world.active_contacts());
  }
  run.particles = world.particles();
  run.contacts = world.contacts();
  return run;
}

TEST(Dem, EveryDiskPairKernelGivesTheSameBits) {
  for (const auto& [scene, name] :
       {std::pair{&run_with, "the struck pile"}, std::pair{&slump_with, "the slumping bed"}}) {
    for (const bool latching : {true, false}) {
      SCOPED_TRACE(std::string(name) + (latching ? ", latching spring" : ", elastic spring"));
      const KernelRun one = scene(DiskPairKernel::one_at_a_time, latching);
      EXPECT_GT(one.most_candidates_apart, 0u);  // some pairs parted
      expect_same_bits(one, scene(DiskPairKernel::portable, latching));
      expect_same_bits(one, scene(DiskPairKernel::best, latching));
      if (avx2_available()) {
        expect_same_bits(one, scene(DiskPairKernel::avx2, latching));
      } else {
        std::printf("this processor has no AVX2: its kernel was not compared\n");
      }
    }
  }
}

TEST(Dem, BadParametersNameTheField) {
  ContactParams p = params(0.4, 0.5);
  p.restitution = 0;
  try {
    validate_contact_params(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sand.restitution"), std::string::npos);
  }
  p = params(0.4, 0.5);
  p.k_n_N_per_m = -1;
  EXPECT_THROW(validate_contact_params(p), std::invalid_argument);
  p = params(0.4, 0.5);
  p.unloading_stiffness_ratio = 0.5;  // unloading softer than loading would create energy
  try {
    validate_contact_params(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sand.unloading_stiffness_ratio = 0.5"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(">= 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace longjump::sim::dem
