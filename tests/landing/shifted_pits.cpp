#include "tests/landing/shifted_pits.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "worker/model_config.hpp"
#include "worker/sim/landing.hpp"

namespace longjump::sim::testing_pits {
namespace {

double sample_variance(const std::vector<double>& v, double mean) {
  double sum = 0;
  for (const double x : v) sum += (x - mean) * (x - mean);
  return sum / static_cast<double>(v.size() - 1);
}

}  // namespace

std::vector<Landed> land_on_shifted_pits(const BodyModel& body, const SandModel& sand,
                                         const Controls& controls, int shifts,
                                         double shift_unit_m) {
  std::vector<Landed> out;
  for (int k = 0; k < shifts; ++k) {
    SandModel shifted = sand;
    shifted.pit_start_m += shift_unit_m * k / shifts;
    LandingTrace trace;
    trace.frame_interval_s = 1e9;  // the body's trace only (and the first and last frames)
    Landed l;
    l.out = simulate_landing(body, shifted, controls, &trace);
    l.rest_x_m = trace.body.com_m.empty() ? 0.0 : trace.body.com_m.back().x;
    l.body = std::move(trace.body);
    out.push_back(std::move(l));
  }
  return out;
}

double mean_disk_diameter_m(const SandModel& sand) {
  double diameter = 0;
  for (const double r : sand.block.particles.radius)
    diameter += 2 * r / static_cast<double>(sand.block.particles.size());
  return diameter;
}

Landings summarise(const std::vector<Landed>& landed, const char* label) {
  Landings out;
  const auto n = static_cast<double>(landed.size());
  for (std::size_t k = 0; k < landed.size(); ++k) {
    const Outcome& o = landed[k].out;
    if (!o.ok)
      out.errors.push_back(std::string(label) + ", shift " + std::to_string(k) + ": " + o.error);
    std::printf(
        "%s, shift %zu: J1 %.4f m, J3 %.0f N, centre of mass at rest %.3f m, %.4g particle-steps\n",
        label, k, o.distance_m, o.peak_joint_load_N, landed[k].rest_x_m,
        static_cast<double>(o.particle_steps));
    std::fflush(stdout);
    out.runs.push_back(o);
    out.J1_m.push_back(o.distance_m);
    out.J3_N.push_back(o.peak_joint_load_N);
    out.rest_x_m.push_back(landed[k].rest_x_m);
    out.mean_J1_m += o.distance_m / n;
    out.mean_J3_N += o.peak_joint_load_N / n;
    out.mean_rest_x_m += landed[k].rest_x_m / n;
    out.mean_particle_steps += static_cast<double>(o.particle_steps) / n;
  }
  return out;
}

Landings land_on_shifted_pits(const RunConfig& config, int shifts, const char* label) {
  const BodyModel body = build_body_model(config);
  const SandModel sand = build_sand_model(config);
  const double diameter = config.sand().min_radius_m() + config.sand().max_radius_m();
  return summarise(land_on_shifted_pits(body, sand, constant_controls(body, 0.0), shifts, diameter),
                   label);
}

double standard_error_of_difference(const std::vector<double>& a, double mean_a,
                                    const std::vector<double>& b, double mean_b) {
  return std::sqrt((sample_variance(a, mean_a) + sample_variance(b, mean_b)) /
                   static_cast<double>(a.size()));
}

}  // namespace longjump::sim::testing_pits
