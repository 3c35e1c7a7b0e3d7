// A 2-D discrete element method of disks (docs/model.md "Sand pit"), the sand half of the
// simulation. Particles are stored as a structure of arrays (the kernel reads a few contiguous
// arrays). Contact candidates (a Verlet list: pairs closer than their radii plus a skin) are found
// with a uniform cell grid and kept until some disk has moved half a skin; they are visited in a
// fixed order (by particle index, then neighbour index) and keep their tangential spring from step
// to step, so a run is bit-for-bit reproducible.
//
// Integration is velocity Verlet: half kick, drift, forces at the new positions, half kick. The
// velocity-dependent forces (dashpots, the tangential spring's increment) are evaluated with the
// predicted end-of-step velocity v_half + dt/2 a_old, then corrected with the new forces.
//
// Must never: allocate in step() once the contact capacity has grown to its working size, visit
// contacts in an order that depends on anything but the particle positions, or do I/O.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "worker/sim/dem/capsule_contact.hpp"
#include "worker/sim/dem/contact_law.hpp"
#include "worker/sim/dem/contact_state.hpp"
#include "worker/sim/dem/pair_forces.hpp"

namespace longjump::sim::dem {

/// Particle state, one entry per disk in every array.
struct Particles {
  std::vector<double> x, y;            // centre (m)
  std::vector<double> vx, vy;          // velocity (m/s)
  std::vector<double> omega;           // angular velocity (rad/s, counter-clockwise)
  std::vector<double> fx, fy, torque;  // force (N) and torque (N m) of the last evaluation
  std::vector<double> radius;          // (m)
  std::vector<double> mass;            // (kg): density x pi r^2 x out-of-plane depth
  std::vector<double> inertia;         // (kg m^2): m r^2 / 2

  std::size_t size() const { return x.size(); }
  /// Appends a disk at rest.
  void add(double x_m, double y_m, double radius_m, double mass_kg);
};

/// A wall: the line through `point` whose unit `normal` points into the sand, or a stretch of it.
/// Along the tangent t = (-normal_y, normal_x), measured from `point`, the wall spans [from_m,
/// to_m] (the whole line by default). An end with a corner pushes a disk beyond it away from the
/// end point; an open end just stops, for a corner that a neighbouring wall owns (one corner, one
/// force).
struct Wall {
  double point_x = 0, point_y = 0;
  double normal_x = 0, normal_y = 1;
  double from_m = -std::numeric_limits<double>::infinity();
  double to_m = std::numeric_limits<double>::infinity();
  bool corner_at_from = false, corner_at_to = false;
};

/// Where a disk centred at (x, y) meets the wall: false if it lies beyond an open end or farther
/// than `reach` from the wall; else the distance from the wall (signed, negative behind it, along
/// the stretch; from the end point, at a corner) and the unit direction from the wall to the
/// centre.
bool wall_gap(const Wall& wall, double x, double y, double reach, double& distance_m, double& dir_x,
              double& dir_y);

/// Where a step's time goes, accumulated when profiling is on (wall seconds; never in results).
struct DemTimings {
  double contact_search_s = 0;  // grid and contact list
  double contact_forces_s = 0;  // the contact law, disks with disks, walls and capsules
  double integration_s = 0;     // kicks and drift
};

class DemWorld {
 public:
  DemWorld(const ContactParams& params, double gravity_mps2, std::vector<Wall> walls,
           Particles particles);

  /// Advances by dt_s.
  void step(double dt_s);
  /// Evaluates the forces at the current positions, with the capsules as set now, if a change of
  /// particles (remove, append) left them stale; the next step would otherwise evaluate them with the
  /// capsules it is given, which are those of its end. Does nothing when they are current.
  void refresh_forces(double dt_s);

  /// The kinematic capsules (the body's segments, or a rig's platens) at the instant of the next
  /// step's force evaluations. The world never moves them; its force pass applies `law` to every
  /// disk touching one, after the disks' and walls' contacts, and adds each capsule's reaction
  /// (times its reaction_scale) to capsule_reactions(). A different number of capsules than
  /// before resets the reactions.
  void set_capsules(std::span<const KinematicCapsule> capsules);
  /// Throws std::invalid_argument naming a field out of range; set_capsules needs it first.
  void set_capsule_law(const CapsuleContactLaw& law);
  /// A capsule's contact counts as a mark in the sand (CapsuleReaction::min_contact_x_m) only
  /// with a disk whose centre lies below `y_m`: sand in the bed or lying on it, not grains in
  /// flight (the splash a landing throws up, which may hit a trailing limb). Every contact counts
  /// until this is set.
  void set_mark_height(double y_m) { mark_height_m_ = y_m; }
  /// Zeroes the reactions and the evaluation count (e.g. at the start of a body step).
  void reset_capsule_reactions();
  /// One per capsule, summed over the force evaluations since the last reset.
  const std::vector<CapsuleReaction>& capsule_reactions() const { return reactions_; }
  /// Force evaluations since the last reset (a step evaluates once, or twice after a change of
  /// particles or walls).
  std::size_t capsule_evaluations() const { return capsule_evaluations_; }

  /// Calls f(i) for every particle whose centre lies in the box, using the cell grid of the last
  /// force evaluation (so it sees the positions of the last step), in ascending cell then index
  /// order. Particles more than one cell outside the grid's bounds are not seen.
  template <typename F>
  void for_each_near(double x0, double y0, double x1, double y1, F&& f) const {
    // (The box is widened by the skin below: disks seen may lie slightly outside it.)
    // Disks have moved by up to half a skin since the grid was built.
    x0 -= skin_;
    y0 -= skin_;
    x1 += skin_;
    y1 += skin_;
    if (nx_ == 0 || x1 < grid_x0_ - cell_ || y1 < grid_y0_ - cell_) return;
    const auto clamp_cell = [](double v, std::size_t n) {
      return v <= 0 ? std::size_t{0} : std::min(n - 1, static_cast<std::size_t>(v));
    };
    const std::size_t cx0 = clamp_cell((x0 - grid_x0_) / cell_, nx_),
                      cx1 = clamp_cell((x1 - grid_x0_) / cell_, nx_);
    const std::size_t cy0 = clamp_cell((y0 - grid_y0_) / cell_, ny_),
                      cy1 = clamp_cell((y1 - grid_y0_) / cell_, ny_);
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      for (std::size_t cx = cx0; cx <= cx1; ++cx) {
        const std::size_t c = cy * nx_ + cx;
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) f(sorted_[k]);
      }
    }
  }

  /// Takes the particles at `indices` (ascending, no repeats) out of the world, with their
  /// contacts (sand the floating window leaves behind). The others keep their order, state and
  /// contact history; an index above a removed one moves down by one for each removed below it.
  /// Forces are re-evaluated before the next step.
  void remove(std::span<const std::uint32_t> indices);
  /// Appends `more`'s disks, in its order and with its state, with no contact history (settled
  /// sand the floating window lays at its front). Forces are re-evaluated before the next step.
  void append(const Particles& more);

  /// Frozen particles keep their place (infinite mass) while the others still push on them: the
  /// settled sand just beyond the floating window's front, holding its ragged face as the pit's
  /// sand would. Freezing stops a particle; contacts between two frozen ones are not evaluated.
  void set_frozen(const std::vector<std::uint32_t>& indices, bool frozen);
  bool frozen(std::size_t i) const { return inv_mass_[i] == 0; }

  const Particles& particles() const { return p_; }
  /// The contact candidates (touching or within the skin), sorted by (i, j).
  const std::vector<Contact>& contacts() const { return contacts_; }
  /// How many candidates touched at the last force evaluation.
  std::size_t active_contacts() const { return active_; }
  const std::vector<Wall>& walls() const { return walls_; }
  void set_walls(std::vector<Wall> walls) {
    walls_ = std::move(walls);
    rebuild_ = true;
  }

  double kinetic_energy_J() const;
  double potential_energy_J() const;  // gravity, zero at y = 0
  double elastic_energy_J() const;    // normal and tangential springs of the current contacts
  std::uint64_t steps() const { return steps_; }
  /// Starts accumulating timings (off by default: a clock read costs little, but nothing).
  void enable_profiling() { profiling_ = true; }
  const DemTimings& timings() const { return timings_; }
  /// Which code evaluates the disk pairs (pair_forces.hpp); each gives the same bits.
  void set_disk_pair_kernel(DiskPairKernel kernel) { disk_pair_kernel_ = kernel; }
  std::uint64_t contact_evaluations() const { return contact_evaluations_; }

 private:
  void find_contacts();
  PairConstants pair_constants(std::uint32_t i, std::uint32_t j) const;
  bool moved_half_a_skin() const;
  /// The forces at the current positions. `advance_history`: the step's evaluation, which moves
  /// the contacts' tangential and rolling springs over dt_s and the latching spring's peaks;
  /// otherwise they are read, not moved (a re-evaluation before a step, after a change).
  void compute_forces(double dt_s, bool advance_history);
  void capsule_forces(double dt_s);

  ContactParams params_;
  LawConstants law_;  // from params_
  DiskPairKernel disk_pair_kernel_ = DiskPairKernel::best;
  double gravity_;
  std::vector<Wall> walls_;
  Particles p_;
  std::vector<Contact> contacts_;
  std::vector<Contact> previous_;
  // The latching spring's memory, each contact's largest overlap, beside contacts_ (only with
  // unloading_stiffness_ratio != 1): kept out of Contact, whose size the elastic law's force
  // loop feels (24 bytes against 32: about 10 % of a landing).
  std::vector<double> peak_overlap_m_;
  std::vector<double> previous_peak_overlap_m_;
  std::vector<PairConstants> pair_;  // beside contacts_, one per candidate
  // The candidates' indices in contacts_, ascending: disk pairs (the kernel's) and walls.
  std::vector<std::uint32_t> disk_pairs_, wall_pairs_;
  // Cell grid (rebuilt each step): particles of cell c are sorted_[start_[c] .. start_[c+1]).
  std::vector<std::uint32_t> cell_of_, start_, sorted_, fill_;
  std::vector<std::uint32_t> neighbours_;             // candidates of one particle, sorted by index
  std::vector<double> old_fx_, old_fy_, old_torque_;  // forces of the previous evaluation
  std::uint64_t steps_ = 0;
  std::uint64_t contact_evaluations_ = 0;
  bool forces_valid_ = false;
  bool rebuild_ = true;
  double skin_ = 0;                    // Verlet skin (m)
  std::vector<double> x_ref_, y_ref_;  // positions at the last rebuild
  std::size_t active_ = 0;
  bool profiling_ = false;
  DemTimings timings_;
  // The grid of the last contact search.
  double grid_x0_ = 0, grid_y0_ = 0, cell_ = 1;
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<double> inv_mass_, inv_inertia_;  // 0 for a frozen particle
  double max_radius_ = 0;
  std::vector<KinematicCapsule> capsules_;
  std::vector<CapsuleReaction> reactions_;
  CapsuleContactLaw capsule_law_;
  double mark_height_m_ = std::numeric_limits<double>::infinity();
  std::size_t capsule_evaluations_ = 0;
};

}  // namespace longjump::sim::dem
