// A probe for studies of the sand (bench/RESULTS.md, "The contacts' stiffness"): the trunk sled
// of test_granular_laws.cpp, or the zero-activation landing on shifted pits of
// tests/landing/shifted_pits.hpp, on paper-case1's sand with any config overrides. Not a test:
// it prints what it measures and checks nothing.
//
//   probe_sand sled    ['sand { normal_stiffness_N_per_m: 6.4e5 }'] [positions, default 4] [VX VY]
//                      (the launch velocity, m/s; default 5 -4)
//   probe_sand landing ['sand { bed_seed: 2 }']                     [pits, default 8]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "common/config.hpp"
#include "tests/landing/shifted_pits.hpp"
#include "tests/sand/sand_lab.hpp"

namespace {

using namespace longjump;

int usage() {
  std::fprintf(stderr, "usage: probe_sand sled|landing [OVERRIDES] [COUNT]\n");
  return 2;
}

int sled(const std::string& overrides, int positions, double vx_mps, double vy_mps) {
  const sim::SandModel model = sim::lab::sand_model(overrides);
  for (int k = 0; k < positions; ++k) {
    // The positions of GranularLawsLong.DISABLED_TrunkSledSinksAndStops.
    const sim::lab::Sled s = sim::lab::trunk_sled(model, vx_mps, vy_mps, 0.4 + 0.07 * k);
    std::printf(
        "sled %d: deepest %.4f m, at rest %.4f m after %.3f m (stopped %d), rebound %.3f m/s\n", k,
        s.max_sink_m, s.final_sink_m, s.distance_m, s.stopped, s.rebound_mps);
    std::fflush(stdout);
  }
  return 0;
}

int landing(const std::string& overrides, int pits) {
  RunConfig c = load_preset("paper-case1");
  if (!overrides.empty()) overlay(c, parse_textproto(overrides, "the overrides"));
  const sim::testing_pits::Landings l =
      sim::testing_pits::land_on_shifted_pits(make_effective(c), pits, "landing");
  for (const std::string& error : l.errors) std::printf("failed: %s\n", error.c_str());
  std::printf(
      "mean over %d pits: J1 %.4f m, J3 %.0f N, centre of mass at rest %.3f m, %.4g "
      "particle-steps\n",
      pits, l.mean_J1_m, l.mean_J3_N, l.mean_rest_x_m, l.mean_particle_steps);
  return l.errors.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string what = argv[1];
  const std::string overrides = argc > 2 ? argv[2] : "";
  const int count = argc > 3 ? std::atoi(argv[3]) : (what == "sled" ? 4 : 8);
  if (count < 1 || count > 1000) {
    std::fprintf(stderr, "probe_sand: COUNT = %s is not allowed (allowed: 1 to 1000)\n", argv[3]);
    return 2;
  }
  try {
    const double vx = argc > 4 ? std::atof(argv[4]) : 5.0;
    const double vy = argc > 5 ? std::atof(argv[5]) : -4.0;
    if (what == "sled") return sled(overrides, count, vx, vy);
    if (what == "landing") return landing(overrides, count);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "probe_sand: %s\n", e.what());
    return 1;
  }
  return usage();
}
