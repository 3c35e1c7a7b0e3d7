// The sand on its own, judged with rigid intruders and no muscles (tests/sand): a biaxial test of
// a sample cut from the bed (friction angle), a plate pushed slowly into the bed (bearing), a
// disk dropped onto it (impact), a vertical plate and a lying capsule dragged through it (slow
// and fast drag, lift), a trunk-sized capsule launched along it (a lying trunk's sled). Each runs
// on the config's settled block (one floating window long, 3.5 m by default), closed by a floor
// and walls at its ends.
//
// Forces are reported as the body would feel them: the slab's reaction times the body's breadth
// over the slab's depth (sand.body_width_m / sand.out_of_plane_depth_m), as the landing scales
// them; pressures are those forces over the footprint (in-plane length x body breadth).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "common/config.hpp"
#include "worker/sim/dem/dem_world.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim::lab {

/// The paper-case1 sand (FULL mode), with `overrides` (textproto of a RunConfig) merged on top.
SandModel sand_model(const std::string& overrides_textproto = "");

/// A world holding the model's settled block (its first `length_m`, if given), with a floor and
/// walls at both ends.
dem::DemWorld block_world(const SandModel& model, double length_m = 0);

/// The packing fraction of the bed's interior (5 cm in from its walls, floor and surface).
double packing_fraction(const SandModel& model);
/// The bed's bulk density (kg/m^3): packing_fraction times the disks' density.
double bulk_density_kg_m3(const SandModel& model);

struct CapsuleShape {
  double length_m = 0.55;  // axis length; 0 for a disk
  double radius_m = 0.12;
  double footprint_width_m = 0;  // 0: the slab's own reaction (dem::plane_strain_factor)
};

/// A rigid capsule's state: centre, angle of its axis (0 = along +x), velocities.
struct RigidState {
  double x = 0, y = 0, angle = 0, vx = 0, vy = 0, omega = 0;
};

struct Sample {
  double t_s = 0;
  RigidState state;
  double fx_N = 0, fy_N = 0;  // the sand's force on the intruder, averaged over the sample
  std::size_t contacts = 0;   // most disks touching in the sample
};

/// The capsule as the sand sees it: a kinematic capsule of the world, its reaction the slab's
/// (reaction_scale 1), corrected to the shape's footprint width if it has one.
dem::KinematicCapsule motion_of(const CapsuleShape& shape, const RigidState& s);

/// Moves the capsule through `world` for `duration_s`: `kinematic` gives its state at each time
/// (a prescribed motion), or, if empty, the capsule is free with `mass_kg` and `inertia_kg_m2`
/// under gravity and the sand's force times `force_scale` (semi-implicit Euler at the sand's
/// step). Samples every `sample_every_s`.
std::vector<Sample> run_intruder(const SandModel& model, dem::DemWorld& world,
                                 const CapsuleShape& shape, RigidState start, double duration_s,
                                 double sample_every_s,
                                 const std::function<RigidState(double)>& kinematic, double mass_kg,
                                 double inertia_kg_m2, double force_scale);

/// Biaxial test (plane strain): a sample cut from the bed between x0 and x0 + width, gravity off,
/// frictionless rigid platens; the side platens hold sigma3 (servo), the top and bottom close at
/// `strain_rate_per_s` to `axial_strain`. Returns the peak friction angle of the stress ratio
/// averaged over 0.5 % of strain, sin phi = (s1 - s3) / (s1 + s3).
struct Biaxial {
  double peak_friction_angle_deg = 0;
  double final_friction_angle_deg = 0;  // the mean over the last 2 % of strain
  std::size_t disks = 0;
};
Biaxial biaxial(const SandModel& model, double x0_m, double width_m, double sigma3_Pa,
                double axial_strain = 0.15, double strain_rate_per_s = 0.05);

/// A horizontal plate (a capsule `length_m` long, radius 2 cm) pushed down at `speed_mps` into
/// the bed (1.2 m from the end wall of a 2.4 m stretch) to `max_depth_m`: pressure on its
/// footprint, (length + 2 r) x body breadth, at each sampled depth.
struct BearingPoint {
  double depth_m = 0, pressure_Pa = 0;
};
std::vector<BearingPoint> bearing(const SandModel& model, double length_m, double speed_mps,
                                  double max_depth_m);

/// A flat plate (a capsule 0.6 m long, radius 2 cm, lying along x) centred at `x_m` and pushed
/// straight down at a constant `speed_mps` into the whole block: its mean pressure on its
/// footprint, (length + 2 r) x body breadth (body-scaled as bearing() reports it), while its
/// bottom goes from 2 to 6 cm below the surface.
double plate_intrusion_pressure_Pa(const SandModel& model, double x_m, double speed_mps);

/// A disk of radius R and density ratio (to the disks' own density) dropped from height H (its
/// bottom H above the surface) at x: its final penetration (bottom below the surface), and the
/// trajectory sampled every 1 ms (slab forces: force_scale 1).
struct Impact {
  double depth_m = 0;
  double mass_kg = 0;  // per slab
  std::vector<Sample> samples;
};
Impact impact(const SandModel& model, double radius_m, double density_ratio, double height_m,
              double x_m);

/// A vertical plate (a capsule of radius 1 cm standing from `depth_m` below the surface to 10 cm
/// above it, at x0_m) lowered at 0.2 m/s, then dragged along x at `speed_mps` for `distance_m`:
/// its mean drag and lift (body-scaled) over the last half of the drag, and the heap it pushes:
/// how far the highest disk top within 0.5 m ahead of where it stops rises above the highest
/// there before. In a slab the sand a plate sweeps cannot flow round it, so the heap grows with
/// the distance dragged.
struct Drag {
  double drag_N = 0, lift_N = 0;
  double heap_m = 0;  // plate_drag only
};
Drag plate_drag(const SandModel& model, double speed_mps, double depth_m, double distance_m = 0.3,
                double x0_m = 0.6);
/// A lying capsule (axis along x, `length_m`, radius `radius_m`) lowered until its bottom is
/// `depth_m` below the surface, then dragged along x at `speed_mps` (over 0.4 to 1.6 m).
Drag capsule_drag(const SandModel& model, double speed_mps, double depth_m, double length_m,
                  double radius_m);

/// The trunk sled: a lying trunk-sized capsule (0.55 m, radius 0.12 m, 37.8 kg, 1.94 kg m^2)
/// launched just above the surface at (vx, vy); the sand's forces body-scaled and, as in a landing,
/// its side corrected to the body's width (sand.plane_strain_correction). Returns its
/// deepest sinkage, the sinkage and distance travelled once at rest, and its largest upward
/// speed after touching (a bounce).
struct Sled {
  double max_sink_m = 0, final_sink_m = 0, distance_m = 0, rebound_mps = 0;
  bool stopped = false;
};
Sled trunk_sled(const SandModel& model, double vx_mps, double vy_mps, double x_m);

}  // namespace longjump::sim::lab
