// The sand of one evaluation (the sand half of the State): the DEM world holding either the
// whole pit (FULL) or the floating window (FLOATING), and the window's bookkeeping.
//
// The floating window covers `columns` consecutive global columns [first, first + columns). When
// the athlete's front gets within window_lead of the window's front (and the athlete is clear of
// the rearmost column by window_rear_margin), the sand behind the rearmost column's front edge
// leaves the world (its state goes to `marks`, the imprint left behind) and the next column enters
// at the front, settled as in the block: sand that enters is settled sand, not loose. What leaves
// is whatever lies behind that edge, so the sand the landing threw or pushed forward stays with the
// body, and the particle count changes only by what the body carries on (a few per cent). The
// front column is frozen in its settled place, so the window's ragged face meets the sand the pit
// would have there, and thaws when the next column enters in front of it. Beyond each end, a rigid
// surface at y = 0 carries the sand thrown or pushed out of the window.
//
// Must never: do I/O.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "worker/sim/dem/dem_world.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump::sim {

struct SandSnapshot {
  double t_s = 0;
  std::vector<double> x, y, radius, vx, vy;
};

class SandPit {
 public:
  /// FULL: the whole pit. FLOATING: a window whose rear is the column containing `rear_x_m`.
  SandPit(const SandModel& model, double rear_x_m);

  dem::DemWorld& world() { return world_; }
  const dem::DemWorld& world() const { return world_; }
  double rear_x_m() const;
  double front_x_m() const;

  /// Whether the sand is to be laid for a body made of these capsules, and where: once a capsule's
  /// end over the pit (beyond pit_start_m - coupling_margin_m) comes within coupling_margin_m of
  /// the surface. Returns the rear x to construct the pit with: a quarter of the window behind
  /// that point, and never in front of a body part trailing behind it (an arm swung back lands
  /// too), or nothing while the body is still clear of the sand.
  static std::optional<double> lay_rear_x(const SandModel& model,
                                          std::span<const dem::KinematicCapsule> body);

  /// Whether a body made of these capsules touches the runway, short of the pit: a capsule's
  /// surface below the board's level (y = 0) at an end behind pit_start_m, or anywhere while the
  /// sand is not laid yet (`laid` false: the body is then nowhere near the pit's surface). The
  /// surface, not the axis: a heel whose round end grazes the runway has touched it.
  static bool touches_the_runway(const SandModel& model,
                                 std::span<const dem::KinematicCapsule> body, bool laid);

  /// FLOATING: moves rear columns to the front while the front is less than the lead ahead of
  /// the body's front and the rear column lies wholly more than the rear margin behind the body's
  /// rearmost point. Returns how many columns moved.
  std::size_t follow(double body_front_x_m, double body_rear_x_m, double t_s);
  /// The same for a body made of these capsules (its extent: their ends and radii).
  std::size_t follow(std::span<const dem::KinematicCapsule> body, double t_s);

  /// Empty if every disk is inside the pit's bounds (widened by escape_distance_m); otherwise
  /// why not.
  std::string escaped() const;
  /// FLOATING: empty unless a capsule reaches below the surface's level (y < 0) behind the
  /// window's rear but not behind the pit's start (the runway), where the sand has been taken away:
  /// it would meet no sand and leave no mark, so J1 and the landing's forces would be wrong. Then
  /// why, naming the capsule's point and the window's rear (sand.window_rear_margin_m keeps sand
  /// behind the body).
  std::string behind_window(std::span<const dem::KinematicCapsule> body) const;

  SandSnapshot snapshot(double t_s) const;
  const std::vector<SandSnapshot>& marks() const { return marks_; }
  std::size_t columns_moved() const { return moved_; }

 private:
  void set_walls();
  /// The world indices of the window's front column, frozen in its settled place: the last
  /// front_count_ particles (each column enters at the end).
  std::vector<std::uint32_t> front_members() const;

  // Declared before world_, whose construction fills them.
  const SandModel& model_;
  long first_column_ = 0;        // FLOATING: global index of the rear column
  std::size_t front_count_ = 0;  // FLOATING: particles in the front column
  dem::DemWorld world_;
  std::vector<SandSnapshot> marks_;
  std::size_t moved_ = 0;
};

}  // namespace longjump::sim
