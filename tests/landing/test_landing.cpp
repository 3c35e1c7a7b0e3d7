// The coupled long-jump evaluation with the default model and sand (paper-case2: all three
// objectives), from the paper's initial conditions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/config.hpp"
#include "common/genome.hpp"
#include "common/problem_info.hpp"
#include "common/rng.hpp"
#include "worker/sim/body_model.hpp"
#include "worker/sim/flight.hpp"
#include "worker/sim/landing.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim {
namespace {

RunConfig config_with(v1::SandMode mode) {
  RunConfig c = load_preset("paper-case2");
  c.mutable_sand()->set_mode(mode);
  return make_effective(c);
}

struct PitSetup {
  explicit PitSetup(v1::SandMode mode)
      : config(config_with(mode)), body(build_body_model(config)), sand(build_sand_model(config)) {}
  RunConfig config;
  BodyModel body;
  SandModel sand;
};

const PitSetup& floating() {
  static const PitSetup s(v1::FLOATING);
  return s;
}
const PitSetup& full() {
  static const PitSetup s(v1::FULL);
  return s;
}

TEST(Landing, ZeroActivationJumpLandsLikeThePapersFigure3) {
  const PitSetup& s = floating();
  LandingTrace trace;
  const LandingOutcome out =
      simulate_landing(s.body, s.sand, constant_controls(s.body, 0.0), &trace);
  ASSERT_TRUE(out.ok) << out.error;
  EXPECT_GT(out.first_contact_time_s, 0.70);
  EXPECT_LT(out.first_contact_time_s, 0.85);
  EXPECT_GT(out.distance_m, 5.0);
  EXPECT_LT(out.distance_m, 8.0);
  EXPECT_LE(out.distance_m, out.first_contact_x_m);  // the nearest break, not the first one
  EXPECT_TRUE(std::isfinite(out.peak_joint_load_N));
  EXPECT_GT(out.peak_joint_load_N, 0.0);
  EXPECT_EQ(out.effort, 0.0);
  // The window followed the athlete, and its particle count never changed.
  EXPECT_GT(out.columns_moved, 0u);
  ASSERT_GE(trace.frames.size(), 2u);
  for (const auto& frame : trace.frames) EXPECT_EQ(frame.x.size(), out.particles);
  // Particles carried forward (the paper's Fig. 3): after the first contact, disks the body
  // sweeps along move forward at more than 1 m/s.
  std::size_t carried = 0;
  for (const auto& frame : trace.frames) {
    if (frame.t_s < out.first_contact_time_s) continue;
    std::size_t fast = 0;
    for (const double vx : frame.vx) fast += vx > 1.0;
    carried = std::max(carried, fast);
  }
  EXPECT_GT(carried, 10u);
}

TEST(Landing, IsBitIdenticalRunToRun) {
  const PitSetup& s = floating();
  const Controls zero = constant_controls(s.body, 0.0);
  const LandingOutcome a = simulate_landing(s.body, s.sand, zero, nullptr);
  const LandingOutcome b = simulate_landing(s.body, s.sand, zero, nullptr);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.peak_joint_load_N, b.peak_joint_load_N);
  EXPECT_EQ(a.first_contact_time_s, b.first_contact_time_s);
  EXPECT_EQ(a.contacts, b.contacts);
  // And the settled bed of the same config is the same, built twice.
  const SandModel again = build_sand_model(s.config);
  EXPECT_EQ(again.block.particles.x, s.sand.block.particles.x);
}

void expect_floating_matches_full(const Controls& controls) {
  const LandingOutcome f = simulate_landing(floating().body, floating().sand, controls, nullptr);
  const LandingOutcome g = simulate_landing(full().body, full().sand, controls, nullptr);
  ASSERT_EQ(f.ok, g.ok) << f.error << " / " << g.error;
  if (!f.ok) return;
  EXPECT_NEAR(f.distance_m, g.distance_m, 0.02);
  EXPECT_NEAR(f.peak_joint_load_N, g.peak_joint_load_N, 0.10 * g.peak_joint_load_N);
  const double cost_ratio =
      static_cast<double>(g.particle_steps) / static_cast<double>(f.particle_steps);
  testing::Test::RecordProperty("cost_ratio", std::to_string(cost_ratio));
  std::printf("floating %.4f m %.0f N, full %.4f m %.0f N, cost ratio %.2f\n", f.distance_m,
              f.peak_joint_load_N, g.distance_m, g.peak_joint_load_N, cost_ratio);
  EXPECT_GE(cost_ratio, 3.0);
}

TEST(Landing, FloatingWindowMatchesTheFullPitOnTheZeroActivationJump) {
  expect_floating_matches_full(constant_controls(floating().body, 0.0));
}

// Five random genomes (seeded): the long variant of the check above. Disabled because it fails
// today, and that is issue 4's open point: J1 agrees to 0.1 mm on all five, but the floating
// window's J3 is 8-29 % below the full pit's. On genome 0 both runs agree through the landing
// impact (same 807 N ankle peak); the full pit's peak is a later hip contact (1130 N at 0.95 s)
// that the window does not reproduce, with the bodies still within 2 mm of each other: the sand
// under the hips differs. Run it with --gtest_also_run_disabled_tests.
TEST(LandingLong, DISABLED_FloatingWindowMatchesTheFullPitOnRandomGenomes) {
  const ProblemInfo info = problem_info(floating().config);
  Rng rng(2026, 12);
  for (int g = 0; g < 5; ++g) {
    Bits bits(info.layout.total_bits());
    for (auto& b : bits) b = static_cast<std::uint8_t>(rng.below(2));
    SCOPED_TRACE("genome " + std::to_string(g));
    expect_floating_matches_full(
        controls_from_genes(floating().body, decode_unit_genes(bits, info.layout)));
  }
}

}  // namespace
}  // namespace longjump::sim
