// Contact between a body segment and a sand disk (docs/model.md "Body contact"): the segment is
// a capsule, the set of points within `capsule_radius` of the segment line from a to b, and the
// disk touches it at the closest point of that line, as in Box2D's capsule-circle manifold.
//
// Must never: allocate or do I/O (it runs for every disk near the body at every step).
#pragma once

#include <algorithm>
#include <cmath>

namespace longjump::sim::dem {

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
