// build_sand_model (worker/model_config.hpp): sand.* of a RunConfig, checked and copied into
// sim::SandModel, and its bed settled.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "worker/model_config.hpp"

namespace longjump {

using sim::SandMode;
using sim::SandModel;
namespace dem = sim::dem;
namespace rft = sim::rft;
namespace {

// Bounds on what one evaluation can cost, whatever the config: a sand step resolves a contact in
// at most this many steps (10 by default, validation codes use 50), and a body step takes at most
// this many sand steps (5 by default).
constexpr double kMaxStepsPerContact = 1000;
constexpr double kMaxSandStepsPerBodyStep = 1e4;

[[noreturn]] void fail(const std::string& field, double value, const std::string& allowed) {
  fail_field(field, shortest_number_text(value), allowed);
}

// The resistive-force law (sand.rft_*), checked in every mode: a bad value is an error wherever it
// is. Its fields are left unset by make_effective, so that the hash of a config written before
// they existed is unchanged; their defaults are here, and only here. Sources: docs/model.md, "The
// resistive-force pit"; the calibrations in tests/sand/test_rft_laws.cpp.
rft::Law rft_law(const v1::SandConfig& c) {
  rft::Law law;
  // zeta: the DEM bed's 0.3 x 0.6 m footprint bearing, 28 kPa averaged over 2-10 cm, / 6 cm [M].
  law.scale_N_per_m3 = c.has_rft_scale_n_per_m3() ? c.rft_scale_n_per_m3() : 4.67e5;
  // C: the fast drag's published 1-2, its middle for a half-buried lying capsule (2/3 of C) [M].
  law.dynamic_coefficient = c.has_rft_dynamic_coefficient() ? c.rft_dynamic_coefficient() : 2.25;
  // Raked pit sand, 1600-1650 kg/m^3 [R].
  law.bulk_density_kg_m3 = c.has_rft_bulk_density_kg_m3() ? c.rft_bulk_density_kg_m3() : 1640;
  law.regularisation_speed_mps =
      c.has_rft_regularisation_speed_mps() ? c.rft_regularisation_speed_mps() : 0.02;
  // The body's surface on sand: the same coefficient as the DEM's capsule contacts.
  law.surface_friction = c.body_friction();
  require_positive("sand.rft_scale_N_per_m3", law.scale_N_per_m3);
  if (!(law.dynamic_coefficient >= 0 && std::isfinite(law.dynamic_coefficient)))
    fail("sand.rft_dynamic_coefficient", law.dynamic_coefficient, "a finite number >= 0");
  require_positive("sand.rft_bulk_density_kg_m3", law.bulk_density_kg_m3);
  require_positive("sand.rft_regularisation_speed_mps", law.regularisation_speed_mps);
  return law;
}

}  // namespace

SandModel build_sand_model(const RunConfig& effective, bool settle) {
  const v1::SandConfig& c = effective.sand();
  SandModel m;
  switch (c.mode()) {
    case v1::FLOATING:
      m.mode = SandMode::kFloating;
      break;
    case v1::FULL:
      m.mode = SandMode::kFull;
      break;
    case v1::RFT:
      m.mode = SandMode::kRft;
      break;
    default:
      fail_field("sand.mode", v1::SandMode_Name(c.mode()), "FLOATING, FULL or RFT (a pit)");
  }
  require_positive("sand.min_radius_m", c.min_radius_m());
  if (!(c.max_radius_m() >= c.min_radius_m()))
    fail("sand.max_radius_m", c.max_radius_m(), "at least sand.min_radius_m");
  require_positive("sand.particle_density_kg_m3", c.particle_density_kg_m3());
  require_positive("sand.out_of_plane_depth_m", c.out_of_plane_depth_m());
  if (!(c.steps_per_contact() > 0 && c.steps_per_contact() <= kMaxStepsPerContact)) {
    fail("sand.steps_per_contact", c.steps_per_contact(), "more than 0 and at most 1000");
  }
  require_positive("sand.pit_depth_m", c.pit_depth_m());
  require_positive("sand.pit_length_m", c.pit_length_m());
  require_positive("sand.window_length_m", c.window_length_m());
  require_positive("sand.body_stiffness_N_per_m", c.body_stiffness_n_per_m());
  require_positive("sand.body_width_m", c.body_width_m());
  require_positive("sand.coupling_margin_m", c.coupling_margin_m());
  require_positive("sand.escape_distance_m", c.escape_distance_m());
  if (!(c.window_lead_m() >= 0 && c.window_lead_m() < c.window_length_m())) {
    fail("sand.window_lead_m", c.window_lead_m(), "0 or more and less than sand.window_length_m");
  }
  if (!(c.window_rear_margin_m() >= 0 && c.window_rear_margin_m() < c.window_length_m())) {
    fail("sand.window_rear_margin_m", c.window_rear_margin_m(),
         "0 or more and less than sand.window_length_m");
  }
  if (!(c.body_restitution() > 0 && c.body_restitution() <= 1))
    fail("sand.body_restitution", c.body_restitution(), "more than 0 and at most 1");
  if (!(c.body_friction() >= 0)) fail("sand.body_friction", c.body_friction(), "0 or more");
  if (!std::isfinite(c.pit_start_m())) fail("sand.pit_start_m", c.pit_start_m(), "a finite number");

  m.contact.k_n_N_per_m = c.normal_stiffness_n_per_m();
  m.contact.k_t_over_k_n = c.tangential_stiffness_ratio();
  m.contact.restitution = c.restitution();
  m.contact.friction = c.friction();
  m.contact.rolling_friction = c.rolling_friction();
  m.contact.unloading_stiffness_ratio = c.unloading_stiffness_ratio();
  try {
    dem::validate_contact_params(m.contact);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  dem::ContactParams body_law;
  body_law.k_n_N_per_m = c.body_stiffness_n_per_m();
  body_law.restitution = c.body_restitution();
  body_law.unloading_stiffness_ratio = 1.0;  // the body's contact is elastic (with its dashpot)
  m.body.law.stiffness_N_per_m = c.body_stiffness_n_per_m();
  m.body.law.damping_ratio = body_law.damping_ratio();
  m.body.law.friction = c.body_friction();
  m.body.width_scale = c.body_width_m() / c.out_of_plane_depth_m();
  m.body.slab_depth_m = c.out_of_plane_depth_m();
  m.body.plane_strain_correction = c.plane_strain_correction();
  m.gravity_mps2 = effective.body().gravity_mps2();
  m.pit_start_m = c.pit_start_m();
  m.rft = rft_law(c);
  if (m.mode == SandMode::kRft) return m;  // no bed; like the floating window, no far end

  dem::BedSpec spec;
  spec.length_m = c.window_length_m();
  spec.depth_m = c.pit_depth_m();
  spec.min_radius_m = c.min_radius_m();
  spec.max_radius_m = c.max_radius_m();
  spec.particle_density_kg_m3 = c.particle_density_kg_m3();
  spec.out_of_plane_depth_m = c.out_of_plane_depth_m();
  spec.contact = m.contact;
  spec.gravity_mps2 = effective.body().gravity_mps2();
  spec.settle_time_limit_s = c.settle_time_limit_s();
  spec.settle_speed_mps = c.settle_speed_mps();
  spec.seed = c.bed_seed();
  spec.pour_friction = c.pour_friction();
  // The step resolves the stiffest contact of the lightest disk: disk-disk (reduced mass m/2)
  // or disk-body (the body is far heavier: reduced mass m).
  const double light = dem::disk_mass_kg(spec, spec.min_radius_m);
  const double t_disks = m.contact.contact_duration_s(light / 2);
  const double t_body = body_law.contact_duration_s(light);
  m.dt_s = std::min(t_disks, t_body) / c.steps_per_contact();
  // The bed is poured and settled at its own step, t_c / 20 of the lightest pair (0:
  // dem::bed_time_step_s), once per config: the pit's settled state does not depend on the
  // landings' step.
  spec.dt_s = 0;
  m.bed_spec = spec;
  // The pour needs a few disks in each direction (dem::settle_bed checks the same).
  if (!(spec.length_m > 4 * spec.max_radius_m)) {
    fail("sand.window_length_m", spec.length_m, "more than 4 disk radii (sand.max_radius_m)");
  }
  if (!(spec.depth_m > 4 * spec.max_radius_m)) {
    fail("sand.pit_depth_m", spec.depth_m, "more than 4 disk radii (sand.max_radius_m)");
  }
  // What the workers' settling refuses is refused here too, where the master checks the config:
  // a config every worker refuses would leave the run waiting for good.
  try {
    dem::validate_bed_spec(spec);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("sand: ") + e.what());
  }
  // The work of a landing's body step, and of the full pit's disks, is bounded like the bed's.
  const double sand_steps = std::ceil(effective.simulation().body_dt_s() / m.dt_s);
  if (!(sand_steps <= kMaxSandStepsPerBodyStep)) {
    fail("sand.normal_stiffness_N_per_m", c.normal_stiffness_n_per_m(),
         "a stiffness, sand.steps_per_contact and disk size whose sand step (here " +
             shortest_number_text(m.dt_s) + " s) leaves at most 10000 a body step of " +
             "simulation.body_dt_s = " + shortest_number_text(effective.simulation().body_dt_s()) +
             " s");
  }
  if (m.mode == SandMode::kFull &&
      !(dem::most_disks(c.pit_length_m(), spec.depth_m, spec.min_radius_m) <= dem::kMaxBedDisks)) {
    fail("sand.pit_length_m", c.pit_length_m(),
         "a full pit (sand.mode FULL) of at most 1e6 disks of sand.min_radius_m: up to " +
             std::to_string(static_cast<long long>(dem::kMaxBedDisks * std::numbers::pi *
                                                   spec.min_radius_m * spec.min_radius_m /
                                                   spec.depth_m)) +
             " m here");
  }
  if (!settle) return m;
  try {
    m.block = dem::settle_bed(spec);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("sand: ") + e.what());
  }
  m.columns =
      std::max<std::size_t>(1, static_cast<std::size_t>(spec.length_m / (10 * spec.max_radius_m)));
  m.column_width_m = spec.length_m / static_cast<double>(m.columns);
  m.column_of.resize(m.block.particles.size());
  for (std::size_t i = 0; i < m.block.particles.size(); ++i) {
    const double x = std::clamp(m.block.particles.x[i], 0.0, spec.length_m * (1 - 1e-12));
    m.column_of[i] = static_cast<std::uint32_t>(
        std::min(m.columns - 1, static_cast<std::size_t>(x / m.column_width_m)));
  }
  m.pit_length_m = std::ceil(c.pit_length_m() / spec.length_m) * spec.length_m;
  m.window_lead_m = c.window_lead_m();
  m.window_rear_margin_m = c.window_rear_margin_m();
  m.coupling_margin_m = c.coupling_margin_m();
  m.escape_distance_m = c.escape_distance_m();
  return m;
}

}  // namespace longjump
