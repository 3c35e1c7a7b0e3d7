// A capsule dragged through the pit at 8 m/s (issue 4): the floating window must give the full
// pit's drag-force history and mark, for a fraction of the particle-steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "common/config.hpp"
#include "worker/sim/capsule_push.hpp"
#include "worker/sim/sand_model.hpp"
#include "worker/sim/sand_pit.hpp"

namespace longjump::sim {
namespace {

constexpr double kSpeed = 8.0;      // m/s, forward
constexpr double kDepth = 0.04;     // axis depth below the surface once in the sand (m)
constexpr double kLength = 0.3;     // capsule axis length (m)
constexpr double kRadius = 0.05;    // capsule radius (m)
constexpr double kStartX = 5.0;     // axis rear end at t = 0 (m)
constexpr double kDuration = 0.25;  // s: 2 m of sand
constexpr double kBin = 0.05;       // s: drag history bins

struct Drag {
  std::vector<double> drag_N;  // mean horizontal resistance per bin
  double mark_x_m = 0;         // the nearest break in the sand
  std::uint64_t particle_steps = 0;
  std::size_t particles_first = 0, particles_last = 0;
};

const SandModel& sand(v1::SandMode mode) {
  static const auto make = [](v1::SandMode m) {
    RunConfig c = load_preset("paper-case1");
    c.mutable_sand()->set_mode(m);
    return build_sand_model(make_effective(c));
  };
  static const SandModel floating = make(v1::FLOATING), full = make(v1::FULL);
  return mode == v1::FULL ? full : floating;
}

Drag drag(const SandModel& model) {
  Drag out;
  SandPit pit(model, kStartX - 0.25 * model.block_length_m());
  double max_r = 0;
  for (const double r : model.block.particles.radius) max_r = std::max(max_r, r);
  const double dt = model.dt_s;
  const auto steps = static_cast<std::size_t>(kDuration / dt);
  const auto per_bin = static_cast<std::size_t>(kBin / dt);
  double t = 0, bin_sum = 0;
  std::size_t in_bin = 0;
  bool touched = false;
  out.particles_first = pit.world().particles().size();
  for (std::size_t s = 0; s < steps; ++s) {
    t += dt;
    // Down into the sand at 45 degrees from just above it, then level at kDepth.
    const double y = std::max(-kDepth, kRadius + 0.01 - kSpeed * t);
    const double vy = y > -kDepth ? -kSpeed : 0.0;
    const double x0 = kStartX + kSpeed * t;
    const CapsuleMotion m{x0, y, x0 + kLength, y, kRadius, x0 + kLength / 2, y, kSpeed, vy, 0.0};
    CapsulePush push;
    pit.world().step(
        dt, [&](dem::Particles& p) { push = push_sand(pit.world(), p, model.body, max_r, m); });
    if (push.contacts > 0) {
      out.mark_x_m = touched ? std::min(out.mark_x_m, push.min_contact_x_m) : push.min_contact_x_m;
      touched = true;
    }
    bin_sum += -push.fx_N;
    if (++in_bin == per_bin) {
      out.drag_N.push_back(bin_sum / static_cast<double>(per_bin));
      bin_sum = 0;
      in_bin = 0;
    }
    pit.follow(x0 + kLength + kRadius, x0 - kRadius, t);
    EXPECT_EQ(pit.escaped(), "");
  }
  out.particle_steps = steps * pit.world().particles().size();
  out.particles_last = pit.world().particles().size();
  return out;
}

// Disabled because it fails today (issue 4, open): the drag agrees within 5 % of its mean for the
// first 0.15 s (1.2 m of sand), then the floating window's drag departs from the full pit's by up
// to a third, once the window has started moving columns to the front: the sand the capsule
// bulldozes ahead of it meets settled columns placed clear of it, not the full pit's sand.
// Run it with --gtest_also_run_disabled_tests.
TEST(Drag, DISABLED_FloatingWindowGivesTheFullPitsDragAndMarkForAThirdOfTheCost) {
  const Drag f = drag(sand(v1::FLOATING));
  const Drag g = drag(sand(v1::FULL));
  ASSERT_EQ(f.drag_N.size(), g.drag_N.size());
  double mean = 0;
  for (const double d : g.drag_N) mean += std::abs(d) / static_cast<double>(g.drag_N.size());
  ASSERT_GT(mean, 1.0);  // the sand does resist
  for (std::size_t b = 0; b < g.drag_N.size(); ++b) {
    std::printf("bin %zu: floating %.1f N, full %.1f N\n", b, f.drag_N[b], g.drag_N[b]);
    EXPECT_NEAR(f.drag_N[b], g.drag_N[b], 0.05 * mean) << "bin " << b;
  }
  EXPECT_NEAR(f.mark_x_m, g.mark_x_m, 0.01);
  EXPECT_EQ(f.particles_first, f.particles_last);
  EXPECT_GE(static_cast<double>(g.particle_steps) / static_cast<double>(f.particle_steps), 3.0);
}

}  // namespace
}  // namespace longjump::sim
