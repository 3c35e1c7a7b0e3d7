// The body's segments as the sand sees them: capsules moving rigidly with the segments, for both
// pits (the DEM's kinematic capsules and the resistive-force elements' outlines).
//
// Must never: allocate or do I/O.
#pragma once

#include <cmath>
#include <cstddef>

#include "worker/sim/body_model.hpp"
#include "worker/sim/dem/capsule_contact.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim {

/// Segment s as a kinematic capsule of the sand after moving rigidly for tau with the velocities v
/// from the positions q (3 per segment), its reaction scaled to the segment's breadth.
inline dem::KinematicCapsule capsule_at(const BodyModel& body, const SandModel& sand, std::size_t s,
                                        const double* q, const double* v, double tau) {
  const Segment& seg = body.segments[s];
  const double* qs = q + 3 * s;
  const double* vs = v + 3 * s;
  const double x = qs[0] + vs[0] * tau, y = qs[1] + vs[1] * tau;
  const double angle = seg.rest_direction_rad + qs[2] + vs[2] * tau;
  const double c = std::cos(angle), sn = std::sin(angle);
  const double back = -seg.com_from_proximal_m, front = seg.length_m - seg.com_from_proximal_m;
  return {x + back * c,
          y + back * sn,
          x + front * c,
          y + front * sn,
          seg.capsule_radius_m,
          x,
          y,
          vs[0],
          vs[1],
          vs[2],
          sand.body.scale_for(seg.contact_width_m),
          sand.body.footprint_for(seg.contact_width_m)};
}

}  // namespace longjump::sim
