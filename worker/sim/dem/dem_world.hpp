// A 2-D discrete element method of disks (PARAMETERS.md "Sand pit"), the sand half of the
// simulation. Particles are stored as a structure of arrays (the kernel reads a few contiguous
// arrays); contacts are found with a uniform cell grid, visited in a fixed order (by particle
// index, then neighbour index), and keep their tangential spring from step to step, so a run is
// bit-for-bit reproducible.
//
// Integration is velocity Verlet: half kick, drift, forces at the new positions, half kick. The
// velocity-dependent forces (dashpots, the tangential spring's increment) are evaluated with the
// predicted end-of-step velocity v_half + dt/2 a_old, then corrected with the new forces.
//
// Must never: allocate in step() once the contact capacity has grown to its working size, visit
// contacts in an order that depends on anything but the particle positions, or do I/O.
#pragma once

#include <cstdint>
#include <vector>

#include "worker/sim/dem/contact_law.hpp"

namespace longjump::sim::dem {

/// Particle state, one entry per disk in every array.
struct Particles {
  std::vector<double> x, y;              // centre (m)
  std::vector<double> vx, vy;            // velocity (m/s)
  std::vector<double> omega;             // angular velocity (rad/s, counter-clockwise)
  std::vector<double> fx, fy, torque;    // force (N) and torque (N m) of the last evaluation
  std::vector<double> radius;            // (m)
  std::vector<double> mass;              // (kg): density x pi r^2 x out-of-plane depth
  std::vector<double> inertia;           // (kg m^2): m r^2 / 2

  std::size_t size() const { return x.size(); }
  /// Appends a disk at rest.
  void add(double x_m, double y_m, double radius_m, double mass_kg);
};

/// A wall: the half-plane {p : (p - point) . normal >= 0} is free space; disks overlapping its
/// boundary line are pushed back along `normal` (unit length).
struct Wall {
  double point_x = 0, point_y = 0;
  double normal_x = 0, normal_y = 1;
};

/// One active contact. `j` < particle count: another disk; otherwise wall `j - count`.
struct Contact {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  double tangential_spring_m = 0;  // xi: accumulated tangential displacement
};

class DemWorld {
 public:
  DemWorld(const ContactParams& params, double gravity_mps2, std::vector<Wall> walls,
           Particles particles);

  /// Advances by dt_s.
  void step(double dt_s);

  const Particles& particles() const { return p_; }
  Particles& mutable_particles() { return p_; }
  const std::vector<Contact>& contacts() const { return contacts_; }
  std::vector<Wall>& walls() { return walls_; }

  double kinetic_energy_J() const;
  double potential_energy_J() const;   // gravity, zero at y = 0
  double elastic_energy_J() const;     // normal and tangential springs of the current contacts
  std::uint64_t steps() const { return steps_; }
  std::uint64_t contact_evaluations() const { return contact_evaluations_; }

 private:
  void find_contacts();
  void compute_forces(double dt_s);

  ContactParams params_;
  double gravity_;
  std::vector<Wall> walls_;
  Particles p_;
  std::vector<Contact> contacts_;
  std::vector<Contact> previous_;
  // Cell grid (rebuilt each step): particles of cell c are sorted_[start_[c] .. start_[c+1]).
  std::vector<std::uint32_t> cell_of_, start_, sorted_, fill_;
  std::vector<std::uint32_t> neighbours_;  // candidates of one particle, sorted by index
  std::vector<double> old_fx_, old_fy_, old_torque_;  // forces of the previous evaluation
  std::uint64_t steps_ = 0;
  std::uint64_t contact_evaluations_ = 0;
  bool forces_valid_ = false;
};

}  // namespace longjump::sim::dem
