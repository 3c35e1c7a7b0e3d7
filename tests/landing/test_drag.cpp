// A capsule dragged through the pit at 8 m/s (issue 4): the floating window must give the full
// pit's drag-force history and mark, for a third of the particle-steps or less.
//
// One run of a body ploughing sand at this speed is chaotic: in the full pit itself, starting
// the capsule a micrometre further on changes the drag in a 50 ms bin by up to a third. What the
// window must reproduce is therefore the drag of an ensemble: runs whose starts are spread over
// one disk diameter, the same starts in both modes (`long`). The short variant (CI) checks what
// a single run does reproduce: the impact on the sand the window first laid, and the mark. The
// sand the window lays as it follows is checked in CI by the landing's resting place
// (Landing.FloatingWindowMatchesTheFullPitOnTheZeroActivationJump). The cost is bench/'s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/config.hpp"
#include "worker/model_config.hpp"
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
constexpr int kEnsemble = 8;        // runs per mode in the long variant

struct Drag {
  std::vector<double> drag_N;  // mean horizontal resistance per bin
  double mark_x_m = 0;         // the nearest break in the sand
  std::uint64_t particle_steps = 0;
  std::string escaped;  // empty unless a disk left the pit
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

double mean_disk_diameter_m() {
  const auto& r = sand(v1::FULL).block.particles.radius;
  double sum = 0;
  for (const double v : r) sum += v;
  return 2 * sum / static_cast<double>(r.size());
}

// The capsule starts `offset_m` further on; the window's rear is placed as the landing places
// it, a quarter of a window behind.
Drag drag(const SandModel& model, double offset_m) {
  Drag out;
  const double start_x = kStartX + offset_m;
  SandPit pit(model, start_x - 0.25 * model.block_length_m());
  const double dt = model.dt_s;
  const auto steps = static_cast<std::size_t>(kDuration / dt);
  const auto per_bin = static_cast<std::size_t>(kBin / dt);
  double t = 0, bin_sum = 0;
  std::size_t in_bin = 0;
  bool touched = false;
  for (std::size_t s = 0; s < steps; ++s) {
    t += dt;
    // Down into the sand at 45 degrees from just above it, then level at kDepth.
    const double y = std::max(-kDepth, kRadius + 0.01 - kSpeed * t);
    const double vy = y > -kDepth ? -kSpeed : 0.0;
    const double x0 = start_x + kSpeed * t;
    const dem::KinematicCapsule m{x0, y,      x0 + kLength, y,  kRadius, x0 + kLength / 2,
                                  y,  kSpeed, vy,           0.0};
    pit.world().set_capsules({&m, 1});
    pit.world().reset_capsule_reactions();
    pit.world().step(dt);
    // The last step's reaction (the mean over its force evaluations: two after the window moved).
    dem::CapsuleReaction push = pit.world().capsule_reactions()[0];
    push.fx_N /= static_cast<double>(std::max<std::size_t>(1, pit.world().capsule_evaluations()));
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
    if (out.escaped.empty()) out.escaped = pit.escaped();
  }
  out.particle_steps = steps * pit.world().particles().size();
  return out;
}

void expect_window_bookkeeping(const Drag& f, const Drag& g) {
  EXPECT_EQ(f.escaped, "");
  EXPECT_EQ(g.escaped, "");
  EXPECT_NEAR(f.mark_x_m, g.mark_x_m, 0.01);
  std::printf("particle-steps full / floating: %.2f\n",
              static_cast<double>(g.particle_steps) / static_cast<double>(f.particle_steps));
}

// One run: the impact (the first bin, before the window has moved) is the full pit's within 5 %,
// and the mark is the same.
// The floating window never lays sand over the runway, and says when the body reaches below the
// surface behind its rear, where it took its sand away (a silent miss of the mark before).
TEST(Drag, TheWindowKeepsToThePitAndSaysWhenTheBodyGetsBehindIt) {
  const SandModel& model = sand(v1::FLOATING);
  SandPit at_start(model, model.pit_start_m - 0.375);  // laid for a body coming down at the start
  EXPECT_DOUBLE_EQ(at_start.rear_x_m(), model.pit_start_m);
  for (std::size_t i = 0; i < at_start.world().particles().size(); ++i)
    ASSERT_GE(at_start.world().particles().x[i], model.pit_start_m) << "disk " << i;

  SandPit pit(model, 5.0);
  const double rear = pit.rear_x_m();
  const auto capsule = [](double x, double y) {
    return dem::KinematicCapsule{x, y, x + 0.2, y, 0.05, x + 0.1, y, 0, 0, 0};
  };
  const dem::KinematicCapsule in_sand = capsule(rear + 0.1, 0.02);
  const dem::KinematicCapsule above = capsule(rear - 0.5, 0.06);
  const dem::KinematicCapsule behind = capsule(rear - 0.5, 0.03);
  EXPECT_EQ(pit.behind_window({&in_sand, 1}), "");
  EXPECT_EQ(pit.behind_window({&above, 1}), "") << "above the surface, behind the window";
  const std::string why = pit.behind_window({&behind, 1});
  EXPECT_NE(why.find("behind the floating window's rear"), std::string::npos) << why;
  SandPit full(sand(v1::FULL), 5.0);
  EXPECT_EQ(full.behind_window({&behind, 1}), "") << "the full pit has all its sand";
}

TEST(Drag, OneRunMatchesTheImpactAndMark) {
  const Drag f = drag(sand(v1::FLOATING), 0.0);
  const Drag g = drag(sand(v1::FULL), 0.0);
  ASSERT_EQ(f.drag_N.size(), g.drag_N.size());
  EXPECT_NEAR(f.drag_N[0], g.drag_N[0], 0.05 * g.drag_N[0]);
  expect_window_bookkeeping(f, g);
}

struct Ensemble {
  std::vector<double> mean_N, sd_N;  // per bin, across the runs
};

Ensemble ensemble_of(const std::vector<Drag>& runs) {
  Ensemble e;
  const std::size_t bins = runs.front().drag_N.size();
  const auto n = static_cast<double>(runs.size());
  e.mean_N.assign(bins, 0);
  e.sd_N.assign(bins, 0);
  for (std::size_t b = 0; b < bins; ++b) {
    for (const Drag& r : runs) e.mean_N[b] += r.drag_N[b] / n;
    for (const Drag& r : runs) e.sd_N[b] += std::pow(r.drag_N[b] - e.mean_N[b], 2) / (n - 1);
    e.sd_N[b] = std::sqrt(e.sd_N[b]);
  }
  return e;
}

// The ensemble: the impulse history (the drag integrated from the start) within 5 % of the full
// pit's total at every bin; the mean drag in each bin within 5 % of the mean drag, or within
// three standard errors of the difference where the runs' own scatter is larger than that (with
// two, one of the five bins would miss by chance in about one run in four).
TEST(DragLong, EnsembleMatchesTheFullPitsDragHistory) {
  std::vector<Drag> floating, full;
  for (int k = 0; k < kEnsemble; ++k) {
    const double offset = mean_disk_diameter_m() * k / kEnsemble;
    floating.push_back(drag(sand(v1::FLOATING), offset));
    full.push_back(drag(sand(v1::FULL), offset));
    SCOPED_TRACE("run " + std::to_string(k));
    expect_window_bookkeeping(floating.back(), full.back());
  }
  const Ensemble f = ensemble_of(floating), g = ensemble_of(full);
  double total_f = 0, total_g = 0, mean_drag = 0;
  for (const double d : g.mean_N) mean_drag += d / static_cast<double>(g.mean_N.size());
  for (std::size_t b = 0; b < g.mean_N.size(); ++b) total_g += g.mean_N[b] * kBin;
  double impulse_f = 0, impulse_g = 0;
  for (std::size_t b = 0; b < g.mean_N.size(); ++b) {
    impulse_f += f.mean_N[b] * kBin;
    impulse_g += g.mean_N[b] * kBin;
    total_f += f.mean_N[b] * kBin;
    const double standard_error =
        std::sqrt((f.sd_N[b] * f.sd_N[b] + g.sd_N[b] * g.sd_N[b]) / kEnsemble);
    std::printf(
        "bin %zu: floating %6.1f +- %5.1f N, full %6.1f +- %5.1f N; impulse %.2f / %.2f N s\n", b,
        f.mean_N[b], f.sd_N[b], g.mean_N[b], g.sd_N[b], impulse_f, impulse_g);
    EXPECT_NEAR(impulse_f, impulse_g, 0.05 * total_g) << "bin " << b;
    EXPECT_NEAR(f.mean_N[b], g.mean_N[b], std::max(0.05 * mean_drag, 3 * standard_error))
        << "bin " << b;
  }
  testing::Test::RecordProperty("impulse_ratio", std::to_string(total_f / total_g));
}

}  // namespace
}  // namespace longjump::sim
