#include "worker/sim/dem/settled_bed.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/number_text.hpp"
#include "common/rng.hpp"

namespace longjump::sim::dem {
namespace {

constexpr double kPi = std::numbers::pi;
// The pour fills this much more height than the settled bed needs, so that cutting level at
// y = 0 leaves a full surface.
constexpr double kOverfill = 1.25;
constexpr double kExpectedPacking = 0.82;

double max_speed(const Particles& p) {
  double v2 = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
  return std::sqrt(v2);
}

// Steps until every disk is slower than the threshold (checked every few steps) or the limit.
void settle(DemWorld& world, double dt, double limit_s, double speed, SettledBed& bed) {
  const auto limit = static_cast<std::uint64_t>(limit_s / dt);
  for (std::uint64_t s = 0; s < limit; ++s) {
    world.step(dt);
    ++bed.steps;
    bed.settle_time_s += dt;
    if (s % 50 == 49 && max_speed(world.particles()) < speed) {
      bed.settled = true;
      return;
    }
  }
  bed.settled = max_speed(world.particles()) < speed;
}

}  // namespace

double disk_mass_kg(const BedSpec& spec, double radius_m) {
  return spec.particle_density_kg_m3 * kPi * radius_m * radius_m * spec.out_of_plane_depth_m;
}

double bed_time_step_s(const BedSpec& spec) {
  if (spec.dt_s > 0) return spec.dt_s;
  return spec.contact.contact_duration_s(disk_mass_kg(spec, spec.min_radius_m) / 2) / 20;
}

double most_disks(double length_m, double depth_m, double min_radius_m) {
  return length_m * depth_m / (kPi * min_radius_m * min_radius_m);
}

void validate_bed_spec(const BedSpec& spec) {
  // Each number a config sets, by its field (NaN: left unset, worker/sim/unset.hpp).
  check_field(spec.particle_density_kg_m3 > 0 && std::isfinite(spec.particle_density_kg_m3),
              "sand.particle_density_kg_m3", spec.particle_density_kg_m3, "a finite number > 0");
  check_field(spec.out_of_plane_depth_m > 0 && std::isfinite(spec.out_of_plane_depth_m),
              "sand.out_of_plane_depth_m", spec.out_of_plane_depth_m, "a finite number > 0");
  check_field(std::isfinite(spec.gravity_mps2), "body.gravity_mps2", spec.gravity_mps2,
              "a finite number");
  check_field(spec.settle_time_limit_s >= 0 && spec.settle_time_limit_s <= kMaxSettleTimeS,
              "sand.settle_time_limit_s", spec.settle_time_limit_s,
              "from 0 to " + shortest_number_text(kMaxSettleTimeS));
  check_field(spec.settle_speed_mps > 0 && std::isfinite(spec.settle_speed_mps),
              "sand.settle_speed_mps", spec.settle_speed_mps, "a finite number > 0");
  check_field(spec.pour_friction >= 0 && std::isfinite(spec.pour_friction), "sand.pour_friction",
              spec.pour_friction, "a finite number >= 0");
  validate_contact_params(spec.contact);
  if (!(spec.min_radius_m > 0 && spec.min_radius_m <= spec.max_radius_m)) {
    throw std::invalid_argument("sand radii: need 0 < min_radius_m <= max_radius_m");
  }
  if (!(spec.pour_stiffness_scale > 0 && spec.pour_stiffness_scale <= 1)) {
    throw std::invalid_argument("sand bed: pour_stiffness_scale must be in (0, 1]");
  }
  if (!(spec.length_m > 4 * spec.max_radius_m && spec.depth_m > 4 * spec.max_radius_m)) {
    throw std::invalid_argument("sand bed: length and depth must be more than 4 disk radii");
  }
  const double disks = most_disks(spec.length_m, spec.depth_m, spec.min_radius_m);
  check_field(disks <= kMaxBedDisks, "sand.min_radius_m", spec.min_radius_m,
              "radii that leave at most 1e6 disks in the bed (this one, " +
                  shortest_number_text(spec.length_m) + " m by " +
                  shortest_number_text(spec.depth_m) + " m, would hold up to " +
                  std::to_string(static_cast<long long>(disks)) +
                  "); or a shorter sand.window_length_m or sand.pit_depth_m");
  // The pour's step is the bed's own, longer by 1/sqrt(pour_stiffness_scale); the settling at
  // the real stiffness takes the bed's step.
  const double steps = spec.settle_time_limit_s / bed_time_step_s(spec);
  check_field(steps <= kMaxSettleSteps, "sand.settle_time_limit_s", spec.settle_time_limit_s,
              "at most 1e8 steps of the bed's " + shortest_number_text(bed_time_step_s(spec)) +
                  " s (t_c / 20 of its lightest disks): a shorter limit, softer contacts "
                  "(sand.normal_stiffness_N_per_m) or larger disks");
}

SettledBed settle_bed(const BedSpec& spec) {
  validate_bed_spec(spec);
  Rng rng(spec.seed, 0x5a4d);
  const double r_max = spec.max_radius_m;
  const double spacing = 2.2 * r_max;
  const auto columns = static_cast<std::size_t>((spec.length_m - 2 * r_max) / spacing) + 1;
  const double mean_r = 0.5 * (spec.min_radius_m + spec.max_radius_m);
  const double needed =
      kOverfill * spec.length_m * spec.depth_m * kExpectedPacking / (kPi * mean_r * mean_r);
  const auto rows = static_cast<std::size_t>(needed / static_cast<double>(columns)) + 1;

  Particles p;
  for (std::size_t row = 0; row < rows; ++row) {
    for (std::size_t col = 0; col < columns; ++col) {
      const double r =
          spec.min_radius_m + (spec.max_radius_m - spec.min_radius_m) * rng.uniform01();
      const double jitter = (rng.uniform01() - 0.5) * 0.2 * r_max;
      const double x = r_max + spacing * static_cast<double>(col) + jitter;
      const double y = -spec.depth_m + r_max + spacing * static_cast<double>(row);
      p.add(x, y, r, disk_mass_kg(spec, r));
    }
  }
  const std::vector<Wall> box = {{0, -spec.depth_m, 0, 1}, {0, 0, 1, 0}, {spec.length_m, 0, -1, 0}};
  // A world built from the block starts each contact on its loading branch (no memory of a
  // largest overlap), so the block must rest under those springs. With a latching spring (Walton
  // & Braun) the bed is therefore poured and relaxed with the elastic loading spring: latched,
  // each phase would keep the larger overlaps of the one before as plastic ones, and every world
  // made from the block would find them pushing at its first step.
  ContactParams loading = spec.contact;
  loading.unloading_stiffness_ratio = 1.0;
  ContactParams pouring = loading;
  pouring.friction = spec.pour_friction;
  pouring.k_n_N_per_m *= spec.pour_stiffness_scale;
  DemWorld world(pouring, spec.gravity_mps2, box, std::move(p));
  const double dt = bed_time_step_s(spec);
  SettledBed bed;
  bed.length_m = spec.length_m;
  bed.depth_m = spec.depth_m;
  settle(world, dt / std::sqrt(spec.pour_stiffness_scale), spec.settle_time_limit_s,
         spec.settle_speed_mps, bed);
  const bool poured = bed.settled;
  // At the real stiffness the bed relaxes a little (its overlaps shrink) before it is cut.
  DemWorld stiff(loading, spec.gravity_mps2, box, world.particles());
  settle(stiff, dt, spec.final_settle_time_s, spec.settle_speed_mps, bed);

  // Cut level with the surface and let the top layer settle again without the weight above.
  const Particles& settled = stiff.particles();
  Particles kept;
  for (std::size_t i = 0; i < settled.size(); ++i) {
    if (settled.y[i] + settled.radius[i] <= 0)
      kept.add(settled.x[i], settled.y[i], settled.radius[i], settled.mass[i]);
  }
  DemWorld cut(loading, spec.gravity_mps2, box, std::move(kept));
  settle(cut, dt, spec.final_settle_time_s, spec.settle_speed_mps, bed);
  bed.settled = bed.settled && poured;
  bed.particles = cut.particles();
  for (std::size_t i = 0; i < bed.particles.size(); ++i) {
    bed.particles.vx[i] = bed.particles.vy[i] = bed.particles.omega[i] = 0;
  }
  return bed;
}

double packing_fraction(const Particles& p, double x0, double x1, double y0, double y1) {
  double area = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i] >= x0 && p.x[i] <= x1 && p.y[i] >= y0 && p.y[i] <= y1)
      area += kPi * p.radius[i] * p.radius[i];
  }
  return area / ((x1 - x0) * (y1 - y0));
}

}  // namespace longjump::sim::dem
