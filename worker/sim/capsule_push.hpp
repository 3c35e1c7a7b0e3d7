// One capsule pushing on the sand during one force evaluation: the body-sand contact law
// (docs/model.md "Body contact"), shared by the landing's body segments and by tests that drag a
// capsule through the pit.
//
// Normal: a spring-dashpot on the capsule-disk overlap (damping ratio from body_restitution,
// on the disk's mass: the body is far heavier), never pulling. Tangential: Coulomb friction,
// regularised to a viscous force below the slip speed at which it reaches the cap.
//
// Must never: allocate, or do I/O.
#pragma once

#include <cstddef>

#include "worker/sim/dem/dem_world.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim {

/// A capsule's shape and rigid motion at the instant of the evaluation.
struct CapsuleMotion {
  double ax = 0, ay = 0, bx = 0, by = 0;  // axis end points (m)
  double radius_m = 0;
  double com_x = 0, com_y = 0;       // the point its velocity and torque refer to
  double vx = 0, vy = 0, omega = 0;  // velocity of that point, angular velocity
};

/// What the sand did to the capsule (slab forces, before any width scaling).
struct CapsulePush {
  double fx_N = 0, fy_N = 0;
  double torque_Nm = 0;  // about (com_x, com_y)
  std::size_t contacts = 0;
  double min_contact_x_m = 0;  // valid when contacts > 0
};

/// Adds the capsule's forces to the disks it touches (`particles` are `world`'s, mutable during
/// its force evaluation) and returns the reaction on the capsule.
CapsulePush push_sand(const dem::DemWorld& world, dem::Particles& particles,
                      const BodySandContact& law, double max_disk_radius_m, const CapsuleMotion& m);

}  // namespace longjump::sim
