#include "tests/landing/shifted_pits.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "worker/sim/body_model.hpp"
#include "worker/sim/flight.hpp"
#include "worker/sim/landing.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim::testing_pits {

Landings land_on_shifted_pits(const RunConfig& config, int shifts, const char* label) {
  const BodyModel body = build_body_model(config);
  const SandModel sand = build_sand_model(config);
  const double diameter = config.sand().min_radius_m() + config.sand().max_radius_m();
  Landings out;
  for (int k = 0; k < shifts; ++k) {
    SandModel shifted = sand;
    shifted.pit_start_m += diameter * k / shifts;
    LandingTrace trace;
    trace.frame_interval_s = 1e9;  // the body's trace only (and the first and last frames)
    const Outcome landed = simulate_landing(body, shifted, constant_controls(body, 0.0), &trace);
    if (!landed.ok)
      out.errors.push_back(std::string(label) + ", shift " + std::to_string(k) + ": " +
                           landed.error);
    const double rest_x = trace.body.com_m.empty() ? 0.0 : trace.body.com_m.back().x;
    std::printf(
        "%s, shift %d: J1 %.4f m, J3 %.0f N, centre of mass at rest %.3f m, %.4g particle-steps\n",
        label, k, landed.distance_m, landed.peak_joint_load_N, rest_x,
        static_cast<double>(landed.particle_steps));
    std::fflush(stdout);
    out.J1_m.push_back(landed.distance_m);
    out.J3_N.push_back(landed.peak_joint_load_N);
    out.rest_x_m.push_back(rest_x);
    out.mean_J1_m += landed.distance_m / shifts;
    out.mean_J3_N += landed.peak_joint_load_N / shifts;
    out.mean_rest_x_m += rest_x / shifts;
    out.mean_particle_steps += static_cast<double>(landed.particle_steps) / shifts;
  }
  return out;
}

double sample_variance(const std::vector<double>& v, double mean) {
  double sum = 0;
  for (const double x : v) sum += (x - mean) * (x - mean);
  return sum / static_cast<double>(v.size() - 1);
}

double standard_error_of_difference(const std::vector<double>& a, double mean_a,
                                    const std::vector<double>& b, double mean_b) {
  return std::sqrt((sample_variance(a, mean_a) + sample_variance(b, mean_b)) /
                   static_cast<double>(a.size()));
}

}  // namespace longjump::sim::testing_pits
