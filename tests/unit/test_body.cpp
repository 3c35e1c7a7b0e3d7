// The musculoskeletal body against physical laws: ballistic flight, conservation of angular
// momentum and energy, constraint drift with and without Baumgarte, RK4's order, reaction forces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "common/config.hpp"
#include "common/problem_info.hpp"
#include "worker/model_config.hpp"
#include "worker/objective_values.hpp"
#include "worker/sim/body_model.hpp"
#include "worker/sim/body_state.hpp"
#include "worker/sim/deadline.hpp"
#include "worker/sim/flight.hpp"
#include "worker/sim/jump.hpp"
#include "worker/sim/moving_peak.hpp"
#include "worker/sim/multibody.hpp"

namespace longjump::sim {
namespace {

RunConfig paper_config(const std::function<void(RunConfig&)>& edit = {}) {
  RunConfig c = load_preset("paper-case1");
  c.mutable_sand()->set_mode(v1::NONE);
  if (edit) edit(c);
  return make_effective(c);
}

// No damping and no limits (linear or exponential): with zero activation the body is then a
// free, conservative system of rigid bodies.
void passive_off(RunConfig& c) {
  for (auto& j : *c.mutable_body()->mutable_joints()) {
    j.set_damping_nms_per_rad(0);
    j.set_limit_stiffness_nm_per_rad(0);
    j.clear_exponential_limits();
  }
}

// Velocities consistent with the joints: each segment's own angular velocity `omega`, the root's
// linear velocity `root_v`, and every child's linear velocity following from its joint.
void set_consistent_velocity(const BodyModel& m, BodyState& s, Vec2 root_v,
                             const std::vector<double>& omega) {
  s.v[0] = root_v.x;
  s.v[1] = root_v.y;
  for (std::size_t i = 0; i < m.segments.size(); ++i) s.v[3 * i + 2] = omega[i];
  for (const Joint& j : m.joints) {
    const auto lever = [&](int seg, const Vec2& local) {
      const double a = m.segments[seg].rest_direction_rad + s.q[3 * seg + 2];
      return Vec2{local.x * std::cos(a) - local.y * std::sin(a),
                  local.x * std::sin(a) + local.y * std::cos(a)};
    };
    const Vec2 u = lever(j.parent, j.parent_point_m);
    const Vec2 w = lever(j.child, j.child_point_m);
    const double wp = s.v[3 * j.parent + 2], wc = s.v[3 * j.child + 2];
    // Joint point velocity: v + omega x r, equal from both sides.
    s.v[3 * j.child] = s.v[3 * j.parent] - wp * u.y + wc * w.y;
    s.v[3 * j.child + 1] = s.v[3 * j.parent + 1] + wp * u.x - wc * w.x;
  }
}

double total_mass(const BodyModel& m) {
  double mass = 0;
  for (const auto& s : m.segments) mass += s.mass_kg;
  return mass;
}

struct Integration {
  BodyState state;
  double max_separation = 0;
};

Integration integrate(const BodyModel& m, const Controls& controls, BodyState s, double dt,
                      double t_end, bool baumgarte) {
  BodyIntegrator integrator(m, controls, baumgarte);
  ConstraintSolver solver(m);
  Integration r;
  const auto steps = static_cast<long>(std::llround(t_end / dt));
  for (long i = 0; i < steps; ++i) {
    EXPECT_TRUE(integrator.step(s, dt));
    r.max_separation = std::max(r.max_separation, solver.max_separation(s.q.data()));
  }
  r.state = std::move(s);
  return r;
}

// Objectives are mapped in one place (objective_values), which never passes a non-finite
// one as a result: the master would drop it as unusable and strike every worker that sent it.
TEST(Body, ANonFiniteObjectiveIsAFailureNamingIt) {
  Outcome landed;
  landed.ok = true;
  landed.touched = true;
  landed.distance_m = 6.1;
  landed.effort = 1.5;
  landed.peak_joint_load_N = std::numeric_limits<double>::quiet_NaN();
  const std::vector<int> two = {v1::DISTANCE, v1::EFFORT},
                         three = {v1::DISTANCE, v1::EFFORT, v1::JOINT_LOAD};
  const ObjectiveValues ok = objective_values(landed, two);
  ASSERT_TRUE(ok.ok()) << ok.error;
  EXPECT_EQ(ok.values, (std::vector<double>{6.1, 1.5}));
  const ObjectiveValues bad = objective_values(landed, three);
  EXPECT_FALSE(bad.ok());
  EXPECT_TRUE(bad.values.empty());
  EXPECT_NE(bad.error.find("peak joint load objective is nan"), std::string::npos) << bad.error;
  landed.effort = std::numeric_limits<double>::infinity();
  EXPECT_NE(objective_values(landed, two).error.find("effort objective is inf"), std::string::npos);
}

TEST(Body, PresetModelIsComplete) {
  const BodyModel m = build_body_model(paper_config());
  EXPECT_EQ(m.segments.size(), 8u);
  EXPECT_EQ(m.joints.size(), 7u);
  EXPECT_EQ(m.muscles.size(), 19u);
  EXPECT_NEAR(total_mass(m), 75.0, 0.1);
  EXPECT_EQ(m.control_points_per_muscle(), 7u);
  // F_max = PCSA x 61 N/cm^2 (VAS: 2 x 72.4 cm^2 lumped).
  EXPECT_DOUBLE_EQ(m.muscles[static_cast<std::size_t>(10)].params.f_max_N, 144.8 * 61.0);
}

// The limits' damper: c = 2 zeta sqrt(k I), with I the joint's two sides turning about it. The
// toe (0.3 kg, 0.0002 kg m^2, its centre 35 mm from the joint) against the rest of the body
// (74.7 kg, metres away): I = 0.0002 + 0.3 * 0.035^2 to well within 1 %.
TEST(Body, LimitDampingIsCriticalForTheJointsInertia) {
  const BodyModel m = build_body_model(paper_config());
  const std::size_t toe = static_cast<std::size_t>(m.joint_index("toe"));
  const double toe_about_joint = 0.0002 + 0.3 * 0.035 * 0.035;
  EXPECT_NEAR(joint_effective_inertia_kg_m2(m, toe), toe_about_joint, 0.005 * toe_about_joint);
  const Joint& j = m.joints[toe];
  EXPECT_NEAR(j.limit_damping_Nms_per_rad,
              2.0 * std::sqrt(j.stiffness_Nm_per_rad * joint_effective_inertia_kg_m2(m, toe)),
              1e-12);
  // Ratio 0 is the paper's eq. 5 alone.
  const BodyModel undamped = build_body_model(
      paper_config([](RunConfig& c) { c.mutable_body()->set_joint_limit_damping_ratio(0); }));
  for (const Joint& joint : undamped.joints) EXPECT_EQ(joint.limit_damping_Nms_per_rad, 0.0);
}

TEST(Body, TakeoffPutsTheAnchorPointAtTheOriginWithJointsTogether) {
  const BodyModel m = build_body_model(paper_config());
  const BodyState s = takeoff_state(m);
  const Vec2 tip =
      world_point(m.segments[m.anchor_segment], &s.q[3 * m.anchor_segment], m.anchor_point_m);
  EXPECT_NEAR(tip.x, 0.0, 1e-15);
  EXPECT_NEAR(tip.y, 0.0, 1e-15);
  ConstraintSolver solver(m);
  EXPECT_LT(solver.max_separation(s.q.data()), 1e-15);
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    const double angle = s.q[3 * m.joints[j].child + 2] - s.q[3 * m.joints[j].parent + 2];
    EXPECT_NEAR(angle, m.joints[j].takeoff_rad, 1e-15) << m.joints[j].name;
  }
}

// The rules: a jump counts from the foul line (x = 0), and the take-off foot must not touch the
// ground beyond it; the board is the level y = 0. At take-off every segment's capsule (its axis
// and radius, as the sand sees it) lies on or above the board, the take-off foot (the toe and the
// foot it is jointed to) lies behind the line, and the toe, the last part to leave the board,
// touches both to within 0.1 mm. Until 2026-12-25 the preset put the toe capsule's axis tip at
// the origin, so that the toe stood 2 cm past the line and 2 cm into the board. A micrometre is
// allowed for the preset's rounding of its anchor point.
TEST(Body, AtTakeoffTheToeTouchesTheBoardAndTheLineAndNothingCrossesThem) {
  const BodyModel m = build_body_model(paper_config());
  const BodyState s = takeoff_state(m);
  std::vector<int> foot = {m.anchor_segment};
  for (const Joint& j : m.joints) {
    if (j.child == m.anchor_segment) foot.push_back(j.parent);
  }
  ASSERT_EQ(foot.size(), 2U);
  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    const Segment& seg = m.segments[i];
    const double angle = seg.rest_direction_rad + s.q[3 * i + 2];
    double front = -std::numeric_limits<double>::infinity();
    double bottom = std::numeric_limits<double>::infinity();
    for (const double along : {-seg.com_from_proximal_m, seg.length_m - seg.com_from_proximal_m}) {
      front = std::max(front, s.q[3 * i] + along * std::cos(angle) + seg.capsule_radius_m);
      bottom = std::min(bottom, s.q[3 * i + 1] + along * std::sin(angle) - seg.capsule_radius_m);
    }
    EXPECT_GE(bottom, -1e-6) << seg.name;
    if (std::find(foot.begin(), foot.end(), static_cast<int>(i)) != foot.end()) {
      EXPECT_LE(front, 1e-6) << seg.name;
    }
    if (static_cast<int>(i) == m.anchor_segment) {
      EXPECT_GT(front, -1e-4) << seg.name;
      EXPECT_LT(bottom, 1e-4) << seg.name;
    }
  }
}

TEST(Body, ZeroActivationCentreOfMassIsBallistic) {
  const BodyModel m = build_body_model(paper_config(passive_off));
  const BodyState s0 = takeoff_state(m);
  const Vec2 c0 = centre_of_mass(m, s0.q);
  const Controls zero = constant_controls(m, 0.0);
  BodyIntegrator integrator(m, zero, true);
  BodyState s = s0;
  double worst = 0;
  for (int i = 0; i < 12000; ++i) {
    ASSERT_TRUE(integrator.step(s, m.body_dt_s));
    const double t = s.t_s;
    const Vec2 c = centre_of_mass(m, s.q);
    const double x = c0.x + 8.53 * t;
    const double y = c0.y + 3.52 * t - 0.5 * 9.81 * t * t;
    worst = std::max(worst, std::hypot(c.x - x, c.y - y));
  }
  EXPECT_NEAR(s.t_s, 1.2, 1e-9);
  EXPECT_LT(worst, 1e-3);
}

TEST(Body, AngularMomentumAndEnergyAreConserved) {
  const BodyModel m = build_body_model(paper_config(passive_off));
  BodyState s = takeoff_state(m);
  // Every segment spinning differently: the joints move, the body tumbles.
  set_consistent_velocity(m, s, {8.53, 3.52}, {1.0, -6.0, 4.0, -3.0, 5.0, -4.0, 7.0, -8.0});
  const double l0 = angular_momentum_about_com(m, s.q, s.v);
  const double e0 = kinetic_energy_J(m, s.v) + potential_energy_J(m, s.q);
  ASSERT_GT(std::abs(l0), 1.0);
  const Integration r = integrate(m, constant_controls(m, 0.0), s, m.body_dt_s, 1.2, true);
  const double l1 = angular_momentum_about_com(m, r.state.q, r.state.v);
  const double e1 = kinetic_energy_J(m, r.state.v) + potential_energy_J(m, r.state.q);
  EXPECT_LT(std::abs(l1 - l0) / std::abs(l0), 1e-6) << l0 << " -> " << l1;
  EXPECT_LT(std::abs(e1 - e0) / std::abs(e0), 1e-4) << e0 << " -> " << e1;
}

TEST(Body, DampingDissipatesAndConservesAngularMomentum) {
  const BodyModel m = build_body_model(paper_config([](RunConfig& c) {
    for (auto& j : *c.mutable_body()->mutable_joints()) j.set_limit_stiffness_nm_per_rad(0);
  }));
  BodyState s = takeoff_state(m);
  set_consistent_velocity(m, s, {8.53, 3.52}, {1.0, -6.0, 4.0, -3.0, 5.0, -4.0, 7.0, -8.0});
  const double l0 = angular_momentum_about_com(m, s.q, s.v);
  const double e0 = kinetic_energy_J(m, s.v) + potential_energy_J(m, s.q);
  const Integration r = integrate(m, constant_controls(m, 0.0), s, m.body_dt_s, 0.6, true);
  // Internal torques cannot change the angular momentum; dampers only take energy out.
  EXPECT_LT(std::abs(angular_momentum_about_com(m, r.state.q, r.state.v) - l0) / std::abs(l0),
            1e-6);
  EXPECT_LT(kinetic_energy_J(m, r.state.v) + potential_energy_J(m, r.state.q), e0 - 1.0);
}

TEST(Body, BaumgarteKeepsJointsTogetherAndItsAbsenceDrifts) {
  // Every muscle fully active: large accelerations, the hardest case for the constraints.
  const BodyModel m = build_body_model(paper_config());
  const BodyState s = takeoff_state(m);
  const Controls full = constant_controls(m, 1.0);
  const Integration with = integrate(m, full, s, m.body_dt_s, 1.2, true);
  const Integration without = integrate(m, full, s, m.body_dt_s, 1.2, false);
  EXPECT_LT(with.max_separation, 1e-6);
  EXPECT_GT(without.max_separation, 1e-6);
  EXPECT_GT(without.max_separation, 10 * with.max_separation);
}

TEST(Body, Rk4IsFourthOrder) {
  // Passive resistance off: the hand's damping (c / I = 1000 /s) would make the coarse steps
  // unstable rather than inaccurate. The tumbling, articulated body is nonlinear enough.
  const BodyModel m = build_body_model(paper_config(passive_off));
  BodyState s = takeoff_state(m);
  set_consistent_velocity(m, s, {8.53, 3.52}, {1.0, -6.0, 4.0, -3.0, 5.0, -4.0, 7.0, -8.0});
  const Controls zero = constant_controls(m, 0.0);
  const double t_end = 0.4;
  // Without Baumgarte the exact solution does not depend on the step (the stabilisation term
  // is step-independent too, but off is the plain ODE).
  const auto final_q = [&](double dt) { return integrate(m, zero, s, dt, t_end, false).state.q; };
  const auto reference = final_q(1.25e-4);
  const auto error = [&](double dt) {
    const auto q = final_q(dt);
    double e = 0;
    for (std::size_t i = 0; i < q.size(); ++i) e = std::max(e, std::abs(q[i] - reference[i]));
    return e;
  };
  const double e1 = error(4e-3), e2 = error(2e-3), e3 = error(1e-3);
  EXPECT_NEAR(e1 / e2, 16.0, 3.0) << e1 << " " << e2;
  EXPECT_NEAR(e2 / e3, 16.0, 3.0) << e2 << " " << e3;
}

// The body hung from a world pin at the upper body's top, every segment straight down and at
// rest: `q` its positions, the pin the model's first joint.
struct Hanging {
  BodyModel model;
  std::vector<double> q;
};

Hanging hanging_body() {
  Hanging h{build_body_model(paper_config()), {}};
  BodyModel& m = h.model;
  for (auto& seg : m.segments) seg.rest_direction_rad = -std::numbers::pi / 2;  // all hanging
  Joint pin;
  pin.name = "pin";
  pin.parent = kWorld;
  pin.child = 0;
  pin.parent_point_m = {0.0, 2.0};
  pin.child_point_m = {-m.segments[0].com_from_proximal_m, 0.0};
  // Straight down only if every joint point lies on its segment's axis.
  for (auto& j : m.joints) {
    j.parent_point_m.y = 0;
    j.child_point_m.y = 0;
  }
  m.joints.insert(m.joints.begin(), pin);
  // A chain pinned at the top: upper body, then the rest hanging off it at their joint points.
  std::vector<double>& q = h.q;
  q.assign(m.dof(), 0.0);
  q[1] = 2.0 - m.segments[0].com_from_proximal_m;
  for (std::size_t j = 1; j < m.joints.size(); ++j) {
    const Joint& jt = m.joints[j];
    const Vec2 at = world_point(m.segments[jt.parent], &q[3 * jt.parent], jt.parent_point_m);
    const Vec2 off =
        world_point(m.segments[jt.child], std::array<double, 3>{0, 0, 0}.data(), jt.child_point_m);
    q[3 * jt.child] = at.x - off.x;
    q[3 * jt.child + 1] = at.y - off.y;
  }
  return h;
}

// The joint reactions of a hanging body at rest under gravity g (negative: pulling up).
std::vector<double> hanging_reactions(const Hanging& h, double gravity_mps2) {
  const BodyModel& m = h.model;
  std::vector<double> v(m.dof(), 0.0), applied(m.dof(), 0.0), qdd(m.dof()),
      lambda(2 * m.joints.size());
  for (std::size_t i = 0; i < m.segments.size(); ++i)
    applied[3 * i + 1] = -m.segments[i].mass_kg * gravity_mps2;
  ConstraintSolver solver(m);
  EXPECT_TRUE(
      solver.accelerations(h.q.data(), v.data(), applied.data(), true, qdd.data(), lambda.data()));
  for (const double a : qdd) EXPECT_NEAR(a, 0.0, 1e-9);
  return lambda;
}

TEST(Body, HangingBodyCarriesExactlyItsWeight) {
  const Hanging h = hanging_body();
  const BodyModel& m = h.model;
  ConstraintSolver solver(m);
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    ASSERT_LT(solver.separation(h.q.data(), j), 1e-12) << m.joints[j].name;
  }
  const std::vector<double> lambda = hanging_reactions(h, m.gravity_mps2);
  const double weight = total_mass(m) * m.gravity_mps2;
  // The pin holds the body up: the child (the body) feels -lambda = +weight.
  EXPECT_NEAR(-lambda[1], weight, 1e-9 * weight);
  EXPECT_NEAR(lambda[0], 0.0, 1e-9 * weight);
}

// J3's axial force, where its answer is known: in the hanging body the knee carries the shank,
// foot and toe in tension (a negative compressive force, -m g), and with gravity reversed (the
// chain pressed onto its pin) the same weight in compression (+m g). The sign convention
// (compression positive, docs/design.md section 1) is what J3 minimises.
TEST(Body, AxialJointForceIsCompressionPositive) {
  const Hanging h = hanging_body();
  const BodyModel& m = h.model;
  const std::size_t knee = static_cast<std::size_t>(m.joint_index("knee"));
  double below = 0;
  for (const char* name : {"shank", "foot", "toe"})
    below += m.segments[static_cast<std::size_t>(m.segment_index(name))].mass_kg;
  const double g = m.gravity_mps2;
  EXPECT_NEAR(axial_joint_force(m, h.q, hanging_reactions(h, g), knee), -below * g, 1e-9);
  EXPECT_NEAR(axial_joint_force(m, h.q, hanging_reactions(h, -g), knee), below * g, 1e-9);
}

// J3's filter: the peak of a trailing average over W samples. A load held for at least W samples
// reaches its full value; a pulse of W/4 samples reaches a quarter of it; nothing before the
// first full window counts.
TEST(Body, JointLoadFilterAveragesOverItsWindow) {
  const auto peak_of = [](std::size_t pulse, std::size_t window) {
    MovingPeak p(window);
    for (std::size_t k = 0; k < 400; ++k) p.add(0.0);
    for (std::size_t k = 0; k < pulse; ++k) p.add(1000.0);
    for (std::size_t k = 0; k < 400; ++k) p.add(0.0);
    return p.peak();
  };
  EXPECT_DOUBLE_EQ(peak_of(300, 300), 1000.0);
  EXPECT_DOUBLE_EQ(peak_of(600, 300), 1000.0);
  EXPECT_NEAR(peak_of(75, 300), 250.0, 1e-9);
  MovingPeak early(10);
  for (int k = 0; k < 9; ++k) early.add(5000.0);
  EXPECT_EQ(early.peak(), 0.0);
}

TEST(Body, ZeroActivationFlightLandsInThePapersWindow) {
  const BodyModel m = build_body_model(paper_config());
  const Outcome out = simulate_flight(m, constant_controls(m, 0.0), {});
  ASSERT_TRUE(out.ok) << out.error;
  ASSERT_TRUE(out.touched);
  EXPECT_GT(out.first_contact_time_s, 0.70);
  EXPECT_LT(out.first_contact_time_s, 0.85);
  EXPECT_EQ(out.effort, 0.0);
  EXPECT_LT(out.max_joint_separation_m, 1e-6);
}

// RunConfig.max_evaluation_wall_time_s: a deadline that has passed cuts the flight off with a
// reason naming the field; a generous one changes no bit of what the flight computes.
TEST(Body, AWallClockDeadlineCutsTheEvaluationOffAndChangesNothingElse) {
  const BodyModel m = build_body_model(paper_config());
  const Controls controls = constant_controls(m, 0.3);
  const Deadline passed(1e-9);
  const Outcome cut = simulate_flight(m, controls, {true, nullptr, &passed});
  EXPECT_FALSE(cut.ok);
  EXPECT_NE(cut.error.find("max_evaluation_wall_time_s = "), std::string::npos) << cut.error;
  EXPECT_NE(cut.error.find("machine's speed"), std::string::npos) << cut.error;
  EXPECT_LE(cut.steps, Deadline::kCheckEvery);

  const Outcome free = simulate_flight(m, controls, {});
  const Deadline generous(3600);
  const Outcome timed = simulate_flight(m, controls, {true, nullptr, &generous});
  ASSERT_TRUE(free.ok && timed.ok) << free.error << timed.error;
  EXPECT_EQ(timed.steps, free.steps);
  EXPECT_EQ(timed.distance_m, free.distance_m);
  EXPECT_EQ(timed.effort, free.effort);
  EXPECT_EQ(timed.peak_joint_load_N, free.peak_joint_load_N);
  EXPECT_EQ(timed.first_contact_time_s, free.first_contact_time_s);
}

TEST(Body, EffortIsTheMeanSquaredActivationSum) {
  const BodyModel m = build_body_model(paper_config());
  const Outcome out = simulate_flight(m, constant_controls(m, 0.5), {});
  ASSERT_TRUE(out.ok) << out.error;
  // a_i = 0.5 for all 19 muscles: (1/t_f) integral of 19 * 0.25 dt = 4.75.
  EXPECT_NEAR(out.effort, 19 * 0.25, 1e-9);
}

// A genome that drives a joint far past its range fails as unphysical, naming the joint and the
// rule. Every muscle fully on drives the knee and hip 15-17 deg past their ranges in flight; the
// limp body does not leave its ranges at all. At a 10 deg allowance the first fails, the second
// does not; at the default 45 neither does.
TEST(Body, AJointDrivenFarPastItsRangeFailsAndSaysWhich) {
  const auto flight = [](double allowance_deg, double activation) {
    const BodyModel m = build_body_model(paper_config(
        [&](RunConfig& c) { c.mutable_simulation()->set_max_joint_overrange_deg(allowance_deg); }));
    return simulate_flight(m, constant_controls(m, activation), {});
  };
  const Outcome strained = flight(10, 1.0);
  ASSERT_FALSE(strained.ok);
  EXPECT_TRUE(strained.error.starts_with("the knee at ") ||
              strained.error.starts_with("the hip at "))
      << strained.error;
  EXPECT_NE(strained.error.find("past its range"), std::string::npos) << strained.error;
  EXPECT_NE(strained.error.find("simulation.max_joint_overrange_deg = 10"), std::string::npos);
  EXPECT_TRUE(flight(10, 0.0).ok);
  EXPECT_TRUE(flight(45, 1.0).ok);
}

// Full VAS alone, in flight: the knee comes to rest where VAS's moment (eq. 6 at v = 0, F_max r
// F_l = 380 N m x F_l) meets the knee's passive moment. With the preset's exponential limits
// (Anderson & Pandy 1999, both knees) that is 0.13 + ln(M / 12.18) / 33.94 rad; eq. 5's linear
// spring (1000 N m/rad from 0) let the same muscle hold the knee 20 degrees hyperextended.
TEST(Body, FullVastiHoldTheKneeWhereAndersonAndPandysLimitSays) {
  const auto resting_knee_deg = [](bool linear) {
    const BodyModel m = build_body_model(paper_config([&](RunConfig& c) {
      for (auto& j : *c.mutable_body()->mutable_joints()) {
        if (j.name() != "knee" || !linear) continue;
        j.clear_exponential_limits();
        j.set_limit_stiffness_nm_per_rad(1000);
      }
    }));
    std::size_t knee = 0, vas = 0;
    while (m.joints[knee].name != "knee") ++knee;
    while (m.muscles[vas].name != "VAS") ++vas;
    const std::size_t points = m.control_points_per_muscle();
    std::vector<double> genes(m.muscles.size() * points, 0.0);
    for (std::size_t k = 0; k < points; ++k) genes[vas * points + k] = 1.0;
    FlightTrace trace;
    const Outcome out = simulate_flight(m, controls_from_genes(m, genes), {true, &trace});
    EXPECT_TRUE(out.ok) << out.error;
    // The last 0.2 s of the flight, long after the knee met its limit (about 0.1 s in).
    double sum = 0, spread = 0, first = 0;
    int n = 0;
    for (std::size_t i = 0; i < trace.time_s.size(); ++i) {
      if (trace.time_s[i] < trace.time_s.back() - 0.2) continue;
      const double q = trace.joint_angle_rad[i][knee];
      if (n == 0) first = q;
      sum += q;
      spread = std::max(spread, std::abs(q - first));
      ++n;
    }
    EXPECT_GT(n, 5);
    EXPECT_LT(spread, 0.5 * std::numbers::pi / 180) << "the knee is still moving";
    return sum / n * 180 / std::numbers::pi;
  };
  // VAS is 0.043 x 0.23 = 1 cm shorter there: F_l = exp(-(0.0099 / 0.087)^2 / 0.45) = 0.972,
  // M = 369 N m, q = 0.13 + ln(369 / 12.18) / 33.94 = 0.2305 rad = 13.2 degrees.
  EXPECT_NEAR(resting_knee_deg(false), 13.2, 0.5);
  // Linear: 380 F_l(q) = 1000 q near q = 0.355 rad (F_l 0.934): 20.3 degrees.
  EXPECT_NEAR(resting_knee_deg(true), 20.3, 0.7);
}

// The genome the master breeds (problem_info) and the controls the simulation decodes from it
// have one knot count, whatever the span and its whole fraction: a genome of problem_info's
// length decodes (0.7 / 0.1 is 6.999999999999999 in binary).
TEST(Body, TheGenomesLengthIsWhatTheSimulationDecodes) {
  for (const auto& [span_s, spacing_s] : std::vector<std::pair<double, double>>{
           {1.2, 0.2}, {1.2, 0.3}, {1.0, 0.25}, {0.7, 0.1}, {1.4, 0.35}}) {
    const RunConfig c = paper_config([&](RunConfig& r) {
      r.mutable_simulation()->set_control_duration_s(span_s);
      r.mutable_simulation()->set_control_spacing_s(spacing_s);
    });
    const BodyModel m = build_body_model(c);
    const std::size_t genes = problem_info(c).layout.genes;
    EXPECT_EQ(genes, m.muscles.size() * m.control_points_per_muscle())
        << span_s << " " << spacing_s;
    EXPECT_NO_THROW(controls_from_genes(m, std::vector<double>(genes, 0.5)));
  }
}

TEST(Body, ActivationDynamicsDelaysTheRise) {
  const BodyModel m = build_body_model(paper_config([](RunConfig& c) {
    c.mutable_body()->mutable_muscle_model()->set_activation_dynamics(true);
  }));
  const Outcome out = simulate_flight(m, constant_controls(m, 1.0), {});
  ASSERT_TRUE(out.ok) << out.error;
  // From a = 0 under u = 1: a = 1 - exp(-t / tau), so
  // integral of a^2 = T - 2 tau (1 - e^(-T/tau)) + tau/2 (1 - e^(-2T/tau)).
  const double tau = m.activation_tau_s, t = m.control_duration_s;  // J2's span
  const double integral =
      t - 2 * tau * (1 - std::exp(-t / tau)) + tau / 2 * (1 - std::exp(-2 * t / tau));
  EXPECT_NEAR(out.effort, 19.0 * integral / t, 1e-9);
}

// J2 is the effort over the controls' span (docs/design.md: t_f = 1.2 s, the paper's evaluation
// time), however long the simulation runs on holding the last control value: a genome whose
// last knot is 1 and the others 0 gives the same J2 simulated for 1.2 s or 2 s, though the
// muscles are fully active from 1.2 s to 2 s in the longer one.
TEST(Body, EffortIsOverTheControlSpanWhateverTheDuration) {
  const auto effort_for = [](double duration_s) {
    const BodyModel m = build_body_model(paper_config([&](RunConfig& c) {
      c.mutable_simulation()->set_duration_s(duration_s);
      c.mutable_simulation()->set_control_duration_s(1.2);
      c.mutable_sand()->set_mode(v1::NONE);
    }));
    const std::size_t points = m.control_points_per_muscle();
    std::vector<double> genes(m.muscles.size() * points, 0.0);
    for (std::size_t i = 0; i < m.muscles.size(); ++i) genes[i * points + points - 1] = 1.0;
    const Outcome out = simulate_flight(m, controls_from_genes(m, genes), {});
    EXPECT_EQ(points, 7u);
    return out.effort;
  };
  const double short_run = effort_for(1.2), long_run = effort_for(2.0);
  EXPECT_GT(short_run, 0.0);
  EXPECT_EQ(short_run, long_run);
}

TEST(Body, DivergenceIsAFailedOutcomeWithAReason) {
  const BodyModel m = build_body_model(paper_config([](RunConfig& c) {
    c.mutable_simulation()->set_max_joint_separation_m(1e-16);
    c.mutable_simulation()->set_body_dt_s(0.01);
  }));
  const Outcome out = simulate_flight(m, constant_controls(m, 1.0), {});
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.error.find("simulation.max_joint_separation_m"), std::string::npos) << out.error;
}

TEST(Body, BadModelNumbersNameTheField) {
  const auto error_for = [](const std::function<void(RunConfig&)>& edit) -> std::string {
    try {
      build_body_model(paper_config(edit));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_for([](RunConfig& c) {
              c.mutable_body()->mutable_segments(2)->set_mass_kg(-1);
            }).find("mass_kg"),
            std::string::npos);
  EXPECT_NE(error_for([](RunConfig& c) {
              c.mutable_body()->mutable_muscles(0)->clear_moment_arm_m();
            }).find("moment_arm_m"),
            std::string::npos);
  EXPECT_NE(error_for([](RunConfig& c) {
              c.mutable_body()->mutable_joints(1)->set_parent("nope");
            }).find("parent"),
            std::string::npos);
  EXPECT_NE(error_for([](RunConfig& c) {
              c.mutable_simulation()->set_body_dt_s(0.5);
            }).find("simulation.body_dt_s"),
            std::string::npos);
  // From below too: 1e-9 s would be 2e9 body steps a landing.
  EXPECT_NE(error_for([](RunConfig& c) {
              c.mutable_simulation()->set_body_dt_s(1e-9);
            }).find("simulation.body_dt_s = 1e-09 is not allowed (allowed: from 1e-6 to 0.01)"),
            std::string::npos);
  // The knee (joint 4) has exponential limits in the preset.
  ASSERT_TRUE(load_preset("paper-case1").body().joints(4).has_exponential_limits());
  EXPECT_NE(
      error_for([](RunConfig& c) {
        c.mutable_body()->mutable_joints(4)->mutable_exponential_limits()->set_upper_rate_per_rad(
            0);
      }).find("body.joints[4] (knee).exponential_limits.upper_rate_per_rad"),
      std::string::npos);
  EXPECT_NE(
      error_for([](RunConfig& c) {
        c.mutable_body()->mutable_joints(4)->mutable_exponential_limits()->set_lower_angle_deg(10);
      }).find("exponential_limits.upper_angle_deg = 7.448"),
      std::string::npos);
  // Both a linear spring and exponential limits: one must go.
  EXPECT_NE(error_for([](RunConfig& c) {
              c.mutable_body()->mutable_joints(4)->set_limit_stiffness_nm_per_rad(1000);
            })
                .find("limit_stiffness_Nm_per_rad = 1000 is not allowed (allowed: 0 when "
                      "exponential_limits"),
            std::string::npos);
}

}  // namespace
}  // namespace longjump::sim
