// The coupled long-jump evaluation with the default model and sand (paper-case2: all three
// objectives), from the paper's initial conditions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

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

// J3 is chaotic: its peak is a knee or hip load on sand the feet have already stirred, or the
// heel's impact on whichever disks lie under it, and shifting the whole full pit by a third of a
// disk moves it by up to a quarter (the floating window's pit moves it as much). So a landing is
// compared on kShifts pits shifted by fractions of a disk diameter, in both modes: J1 within
// 2 cm on every pit, the mean J3 within 10 %, the particle-steps at most a third.
constexpr int kShifts = 3;

struct Landings {
  std::vector<LandingOutcome> runs;
  double mean_J3_N = 0;
  double particle_steps = 0;
};

Landings land_on_shifted_pits(const PitSetup& setup, const Controls& controls) {
  Landings out;
  double diameter = 0;
  for (const double r : setup.sand.block.particles.radius)
    diameter += 2 * r / static_cast<double>(setup.sand.block.particles.size());
  for (int k = 0; k < kShifts; ++k) {
    SandModel shifted = setup.sand;
    shifted.pit_start_m += diameter * k / kShifts;
    out.runs.push_back(simulate_landing(setup.body, shifted, controls, nullptr));
    out.mean_J3_N += out.runs.back().peak_joint_load_N / kShifts;
    out.particle_steps += static_cast<double>(out.runs.back().particle_steps);
  }
  return out;
}

void expect_floating_matches_full(const Controls& controls, const std::string& name) {
  const Landings f = land_on_shifted_pits(floating(), controls);
  const Landings p = land_on_shifted_pits(full(), controls);
  for (int k = 0; k < kShifts; ++k) {
    const LandingOutcome& a = f.runs[static_cast<std::size_t>(k)];
    const LandingOutcome& b = p.runs[static_cast<std::size_t>(k)];
    ASSERT_EQ(a.ok, b.ok) << a.error << " / " << b.error;
    ASSERT_TRUE(a.ok) << a.error;
    EXPECT_NEAR(a.distance_m, b.distance_m, 0.02) << "shift " << k;
    std::printf("%s, shift %d: floating %.4f m %.0f N, full %.4f m %.0f N\n", name.c_str(), k,
                a.distance_m, a.peak_joint_load_N, b.distance_m, b.peak_joint_load_N);
  }
  const double cost_ratio = p.particle_steps / f.particle_steps;
  std::printf("%s: mean J3 floating %.0f N, full %.0f N (%+.1f %%), cost ratio %.2f\n",
              name.c_str(), f.mean_J3_N, p.mean_J3_N, 100 * (f.mean_J3_N / p.mean_J3_N - 1),
              cost_ratio);
  testing::Test::RecordProperty(name + "_cost_ratio", std::to_string(cost_ratio));
  EXPECT_NEAR(f.mean_J3_N, p.mean_J3_N, 0.10 * p.mean_J3_N);
  EXPECT_GE(cost_ratio, 3.0);
}

TEST(Landing, FloatingWindowMatchesTheFullPitOnTheZeroActivationJump) {
  expect_floating_matches_full(constant_controls(floating().body, 0.0), "zero activation");
}

// Five random genomes (seeded): the long variant of the check above.
TEST(LandingLong, FloatingWindowMatchesTheFullPitOnRandomGenomes) {
  const ProblemInfo info = problem_info(floating().config);
  Rng rng(2026, 12);
  for (int g = 0; g < 5; ++g) {
    Bits bits(info.layout.total_bits());
    for (auto& b : bits) b = static_cast<std::uint8_t>(rng.below(2));
    SCOPED_TRACE("genome " + std::to_string(g));
    expect_floating_matches_full(
        controls_from_genes(floating().body, decode_unit_genes(bits, info.layout)),
        "genome " + std::to_string(g));
  }
}

}  // namespace
}  // namespace longjump::sim
