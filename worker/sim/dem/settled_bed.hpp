// A settled sand bed: disks poured into a box (floor and two end walls) on a jittered grid,
// settled under gravity until every disk is slower than a threshold, then cut level with the
// sand surface y = 0. Deterministic: the radii and jitter come from Rng(seed, stream) and the
// DEM is bit-reproducible, so a config's bed is the same on every worker (which caches it by
// the config's hash; settling never runs per evaluation).
//
// Must never: depend on anything but the BedSpec.
#pragma once

#include <cstdint>

#include "worker/sim/dem/dem_world.hpp"
#include "worker/sim/unset.hpp"

namespace longjump::sim::dem {

// The numbers a config sets (sand.*) have no defaults here (worker/sim/unset.hpp); the last
// three, which no config sets, are the settling's own.
struct BedSpec {
  double length_m = kUnset;  // along x, from x = 0
  double depth_m = kUnset;   // the bed fills y in [-depth, 0]
  double min_radius_m = kUnset;
  double max_radius_m = kUnset;
  double particle_density_kg_m3 = kUnset;
  double out_of_plane_depth_m = kUnset;  // disks are cylinders of this length
  ContactParams contact;
  double gravity_mps2 = kUnset;
  double dt_s = 0;                      // 0: t_c / 20 of the lightest pair
  double settle_time_limit_s = kUnset;  // at most this much settling
  double settle_speed_mps = kUnset;     // settled when every disk is slower
  std::uint64_t seed = 0;               // sand.bed_seed (an integer: no unset value)
  // Friction while pouring: below the real friction it packs the bed denser than frictional
  // disks settle to by themselves (a compacted bed); the pit's raked bed pours with the real
  // friction (the presets). The cut bed then settles again with the real friction.
  double pour_friction = kUnset;
  // The pour settles with the stiffness scaled by this (a step 1/sqrt(scale) times longer), then
  // the bed settles briefly at the real stiffness: the same rest state at a fraction of the cost.
  double pour_stiffness_scale = 0.1;
  double final_settle_time_s = 0.5;  // at most this long at the real stiffness
};

struct SettledBed {
  Particles particles;  // x in [0, length], y in [-depth, 0] (centres; tops below 0)
  double length_m = 0;
  double depth_m = 0;
  double settle_time_s = 0;  // simulated time the settling took
  std::uint64_t steps = 0;
  bool settled = false;  // reached settle_speed_mps within the time limit
};

/// The mass of a disk of radius r under the spec (density x pi r^2 x out-of-plane depth).
double disk_mass_kg(const BedSpec& spec, double radius_m);

/// The integration step: spec.dt_s, or t_c / 20 of two of the lightest disks.
double bed_time_step_s(const BedSpec& spec);

/// Throws std::invalid_argument naming the field, its value and what is allowed for anything
/// settle_bed refuses, without settling: the master checks a config with it, so that no config
/// it serves is one every worker refuses. Bounds what a settling can cost: the settling time
/// (at most kMaxSettleTimeS), its steps (kMaxSettleSteps) and the disks (kMaxBedDisks, estimated
/// from above as the bed's area over a smallest disk's).
void validate_bed_spec(const BedSpec& spec);
inline constexpr double kMaxSettleTimeS = 60;
inline constexpr double kMaxSettleSteps = 1e8;
inline constexpr double kMaxBedDisks = 1e6;
/// The disks a bed of length x depth holds at most (its area over a smallest disk's).
double most_disks(double length_m, double depth_m, double min_radius_m);

SettledBed settle_bed(const BedSpec& spec);

/// Solid area fraction of the disks whose centres lie in [x0, x1] x [y0, y1].
double packing_fraction(const Particles& particles, double x0, double x1, double y0, double y1);

}  // namespace longjump::sim::dem
