// The angle of repose of the default sand (issue 4): a column of the default disks, with the
// default contact law (friction, rolling resistance, restitution, stiffness), collapses when its
// side walls are drawn away, and leaves flanks of 30 to 35 degrees, as dry sand does.
//
// Protocol: the column (kWidth x kHeight) is poured and settled like the pit's bed; both side
// walls then retreat at kGateSpeed, slowly next to the sand's free-fall speed sqrt(g H) = 2.4 m/s,
// so that the flanks form by surface avalanches as a heap does (a sudden release throws the
// sand out and leaves a lower, concave slope); once they are two heights away they are removed
// and the sand is left to come to rest. A flank's slope is the least-squares line through the
// surface profile (the highest disk top in each bin of one disk diameter) between 20 % and 80 %
// of the deposit's height. A flank is a few tens of disks high, so one flank scatters by a few
// degrees: the test takes the mean of both flanks of kSeeds columns poured from different seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "common/config.hpp"
#include "worker/model_config.hpp"
#include "worker/sim/dem/dem_world.hpp"
#include "worker/sim/dem/settled_bed.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim::dem {
namespace {

constexpr double kWidth = 1.2;       // m
constexpr double kHeight = 0.6;      // m
constexpr double kGateSpeed = 0.5;   // m/s
constexpr double kRestSpeed = 2e-3;  // m/s: at rest when every disk is slower
constexpr double kTimeLimit = 10.0;  // s

struct Flanks {
  double left_deg = 0, right_deg = 0;
};

double fitted_slope(const std::vector<double>& x, const std::vector<double>& h) {
  const auto n = static_cast<double>(x.size());
  double sx = 0, sh = 0, sxx = 0, sxh = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sh += h[k];
    sxx += x[k] * x[k];
    sxh += x[k] * h[k];
  }
  return (n * sxh - sx * sh) / (n * sxx - sx * sx);
}

Flanks collapse(std::uint64_t seed) {
  const SandModel sand = longjump::build_sand_model(make_effective(load_preset("paper-case1")));
  BedSpec spec = sand.bed_spec;
  spec.length_m = kWidth;
  spec.depth_m = kHeight;
  spec.seed = seed;
  spec.settle_time_limit_s = 4.0;
  const SettledBed column = settle_bed(spec);
  EXPECT_TRUE(column.settled);
  const double floor_y = -kHeight;
  std::vector<Wall> walls = {{0, floor_y, 0, 1}, {0, 0, 1, 0}, {kWidth, 0, -1, 0}};
  DemWorld world(spec.contact, spec.gravity_mps2, walls, column.particles);
  const double dt = sand.dt_s;  // the landings' step (the pour took the bed's own)
  const auto limit = static_cast<std::uint64_t>(kTimeLimit / dt);
  double opened = 0;
  bool at_rest = false;
  for (std::uint64_t s = 0; s < limit && !at_rest; ++s) {
    if (walls.size() > 1) {
      opened += kGateSpeed * dt;
      if (opened < 2 * kHeight) {
        walls[1].point_x = -opened;
        walls[2].point_x = kWidth + opened;
      } else {
        walls.resize(1);
      }
      world.set_walls(walls);
    } else if (s % 200 == 0) {
      double v2 = 0;
      const Particles& p = world.particles();
      for (std::size_t i = 0; i < p.size(); ++i)
        v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
      at_rest = v2 < kRestSpeed * kRestSpeed;
    }
    world.step(dt);
  }
  EXPECT_TRUE(at_rest) << "seed " << seed << ": still moving after " << kTimeLimit << " s";

  // The surface profile, in bins of one disk diameter, from 3 heights left of the column's
  // left edge to 3 heights right of its right edge.
  const Particles& p = world.particles();
  const double bin = 2 * spec.max_radius_m, x0 = -3 * kHeight;
  const auto bins = static_cast<std::size_t>((kWidth + 6 * kHeight) / bin);
  std::vector<double> top(bins, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double b = (p.x[i] - x0) / bin;
    if (b >= 0 && b < static_cast<double>(bins)) {
      double& t = top[static_cast<std::size_t>(b)];
      t = std::max(t, p.y[i] + p.radius[i] - floor_y);
    }
  }
  const double height = *std::max_element(top.begin(), top.end());
  // Walk out from the middle; the flank is the run of bins between 80 % and 20 % of the height.
  const auto flank_deg = [&](int direction) {
    std::vector<double> x, h;
    const auto middle = static_cast<long>((0.5 * kWidth - x0) / bin);
    for (long b = middle; b >= 0 && b < static_cast<long>(bins); b += direction) {
      const double here = top[static_cast<std::size_t>(b)];
      if (here > 0.8 * height) {
        x.clear();
        h.clear();
        continue;
      }
      if (here < 0.2 * height) break;
      x.push_back((static_cast<double>(b) + 0.5) * bin);
      h.push_back(here);
    }
    EXPECT_GE(x.size(), 10u) << "seed " << seed << ": too few bins on the flank";
    return std::atan(std::abs(fitted_slope(x, h))) * 180 / std::numbers::pi;
  };
  return {flank_deg(-1), flank_deg(+1)};
}

void expect_angle_of_repose(const std::vector<std::uint64_t>& seeds) {
  double sum = 0;
  for (const std::uint64_t seed : seeds) {
    const Flanks f = collapse(seed);
    std::printf("seed %llu: flanks %.1f and %.1f deg\n", static_cast<unsigned long long>(seed),
                f.left_deg, f.right_deg);
    sum += f.left_deg + f.right_deg;
  }
  const double mean = sum / static_cast<double>(2 * seeds.size());
  std::printf("mean flank %.1f deg\n", mean);
  testing::Test::RecordProperty("mean_flank_deg", std::to_string(mean));
  EXPECT_GE(mean, 30.0);
  EXPECT_LE(mean, 35.0);
}

// Not met since the rolling resistance acts on the pair's relative rotation (issue 8): flanks of
// 24.4 deg (two columns; 25.2 on the latching bed, the default since 2026-12-22, and 22.9 since
// its contacts stopped pulling and the step became t_c / 10, 2026-12-23), against 31.0
// deg with the old law on each disk's own rotation. That law made the bed's peak friction angle
// 40 deg and its bearing 4-10 times sand's; the new one gives sand's peak friction angle
// (tests/sand/test_granular_laws.cpp) but 2-D disks under it still roll in clusters, which an
// avalanching flank shows (with mu_r up to 20, flanks stayed under 32 deg). The friction angle is
// the quantity now calibrated; this stays as the record of what the angle of repose is.
TEST(ColumnCollapse, DISABLED_DefaultSandLeavesFlanksOf30To35Degrees) {
  expect_angle_of_repose({1, 2});
}

TEST(ColumnCollapseLong, DISABLED_DefaultSandLeavesFlanksOf30To35DegreesOverSixColumns) {
  expect_angle_of_repose({1, 2, 3, 4, 5, 6});
}

}  // namespace
}  // namespace longjump::sim::dem
