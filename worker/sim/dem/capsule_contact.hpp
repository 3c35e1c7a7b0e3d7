// Contact between a body segment and a sand disk (docs/model.md "Body contact"): the segment is
// a capsule, the set of points within `capsule_radius` of the segment line from a to b, and the
// disk touches it at the closest point of that line, as in Box2D's capsule-circle manifold.
//
// The capsules are kinematic shapes of the DEM world (DemWorld::set_capsules): the caller places
// them before each step, as it places walls, and the world's force pass applies the law below to
// every disk touching one and sums each capsule's reaction.
//
// The law: normal, a spring-dashpot on the capsule-disk overlap (damping ratio on the disk's mass:
// the body is far heavier), never pulling; tangential, Coulomb friction regularised to a viscous
// force below the slip speed at which it reaches the cap, its slope limited to what the DEM's
// integrator keeps stable (DemWorld::capsule_forces).
//
// Must never: allocate or do I/O (it runs for every disk near the body at every step).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "worker/sim/unset.hpp"

namespace longjump::sim::dem {

/// The capsule-disk contact law (from sand.body_stiffness_N_per_m, body_restitution,
/// body_friction; no defaults of its own, worker/sim/unset.hpp).
struct CapsuleContactLaw {
  double stiffness_N_per_m = kUnset;
  double damping_ratio = kUnset;  // zeta, of the critical damping 2 sqrt(m_disk k)
  double friction = kUnset;
};

/// A capsule's shape and rigid motion at the instant of the next step's force evaluations.
struct KinematicCapsule {
  double ax = 0, ay = 0, bx = 0, by = 0;  // axis end points (m)
  double radius_m = 0;
  double com_x = 0, com_y = 0;       // the point its velocity and torque refer to
  double vx = 0, vy = 0, omega = 0;  // velocity of that point, angular velocity
  /// The reaction is summed times this: the breadth the slab's depth stands for (a body segment
  /// 0.35 m across on a 2 cm slab: 17.5), 1 for the slab's own forces.
  double reaction_scale = 1;
  /// The segment's breadth across the slab (m), for the plane-strain correction below; 0 turns it
  /// off (the slab's own reaction, as the sand tests measure it).
  double footprint_width_m = 0;
};

/// The plane-strain correction of a capsule's side (docs/model.md "The plane-strain width"). The
/// slab is a plane-strain cut through the body's middle, so a segment lying along the sand presses
/// a strip as long as its loaded side: the sand under it must escape along that length, where in a
/// pit it escapes across the segment's breadth. A strip's bearing grows with its width (Terzaghi
/// 1943: q = gamma D N_q + 1/2 gamma B N_gamma, the second term dominating at the depths of a
/// landing), so where the loaded side is longer than the breadth its reaction is scaled by
/// breadth / loaded length: the pressure of a footing as wide as the segment. A shorter side (a
/// heel, a shank end-on, any segment with footprint_width_m 0) keeps the slab's reaction.
inline double plane_strain_factor(double footprint_width_m, double loaded_length_m) {
  if (footprint_width_m <= 0 || loaded_length_m <= footprint_width_m) return 1.0;
  return footprint_width_m / loaded_length_m;
}

/// How much of a contact's force acts on the capsule's side rather than its caps: the squared
/// cosine between the contact normal and the axis' normal (1 on the cylinder, 0 at a cap's tip,
/// 0 for a capsule of no length, which has no side).
inline double side_weight(double ax, double ay, double bx, double by, double normal_x,
                          double normal_y) {
  const double ex = bx - ax, ey = by - ay;
  const double length = std::sqrt(ex * ex + ey * ey);
  if (length <= 0) return 0.0;
  const double c = (-ey * normal_x + ex * normal_y) / length;
  return c * c;
}

/// What the sand did to one capsule, summed over the force evaluations since the last reset.
struct CapsuleReaction {
  double fx_N = 0, fy_N = 0;
  double torque_Nm = 0;      // about (com_x, com_y)
  std::size_t contacts = 0;  // disk contacts, summed over the evaluations
  // The rearmost contact point with a disk in the bed (DemWorld::set_mark_height): the mark.
  double min_contact_x_m = std::numeric_limits<double>::infinity();
};

struct CapsuleDiskContact {
  bool touching = false;
  double overlap_m = 0;  // capsule radius + disk radius - distance to the segment line
  double normal_x = 0;   // unit, from the capsule's axis toward the disk centre
  double normal_y = 0;
  double point_x = 0;  // closest point on the segment line a-b
  double point_y = 0;
  double along = 0;  // its parameter in [0, 1] from a to b
};

inline CapsuleDiskContact capsule_disk_contact(double ax, double ay, double bx, double by,
                                               double capsule_radius_m, double px, double py,
                                               double disk_radius_m) {
  CapsuleDiskContact c;
  const double ex = bx - ax, ey = by - ay;
  const double length2 = ex * ex + ey * ey;
  const double t =
      length2 > 0 ? std::clamp(((px - ax) * ex + (py - ay) * ey) / length2, 0.0, 1.0) : 0.0;
  c.along = t;
  c.point_x = ax + t * ex;
  c.point_y = ay + t * ey;
  const double dx = px - c.point_x, dy = py - c.point_y;
  const double distance = std::sqrt(dx * dx + dy * dy);
  c.overlap_m = capsule_radius_m + disk_radius_m - distance;
  if (c.overlap_m <= 0) return c;
  c.touching = true;
  if (distance > 0) {
    c.normal_x = dx / distance;
    c.normal_y = dy / distance;
  } else {
    // The disk centre on the axis itself: push it out perpendicular to the segment (up when the
    // segment is degenerate), a choice that only matters for a disk already deep inside the body.
    const double length = std::sqrt(length2);
    c.normal_x = length > 0 ? -ey / length : 0.0;
    c.normal_y = length > 0 ? ex / length : 1.0;
  }
  return c;
}

}  // namespace longjump::sim::dem
