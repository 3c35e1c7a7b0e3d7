// The immutable sand of a config (the sand half of the Model): the contact laws, and one settled
// block of bed, one floating window long, that tiles the whole pit. Built once per config by the
// worker (settling is the expensive part and never runs per evaluation).
//
// Tiling: the pit from pit_start_m is the block repeated along x. The block is cut into `columns`
// equal columns; global column k of the pit holds block column k mod columns. A floating window
// of `columns` consecutive columns therefore starts with every block particle exactly once, and
// the column entering at its front is block column k mod columns, settled (docs/design.md §1,
// paper section III-B).
//
// Must never: hold per-evaluation state, do I/O, or know the config's protobuf types (the
// builder, build_sand_model in worker/model_config.hpp, fills it from sand.* and names the field of
// a bad value).
#pragma once

#include <cstdint>
#include <vector>

#include "worker/sim/dem/capsule_contact.hpp"
#include "worker/sim/dem/settled_bed.hpp"
#include "worker/sim/rft.hpp"
#include "worker/sim/unset.hpp"

namespace longjump::sim {

// Set by build_sand_model from the config (no defaults of its own, worker/sim/unset.hpp).
struct BodySandContact {
  dem::CapsuleContactLaw law;      // each segment's capsule against a disk
  double width_scale = kUnset;     // body width / out-of-plane depth: slab forces to body forces
  double slab_depth_m = kUnset;    // the slab's out-of-plane depth
  bool plane_strain_correction{};  // sand.plane_strain_correction

  /// Slab forces to body forces for a segment `width_m` across (0: the body's width).
  double scale_for(double width_m) const {
    return width_m > 0 ? width_m / slab_depth_m : width_scale;
  }
  /// The breadth across the body of a segment `width_m` across (0: the body's width).
  double breadth_for(double width_m) const {
    return width_m > 0 ? width_m : width_scale * slab_depth_m;
  }
  /// The footprint width a segment `width_m` across corrects its side's reaction to
  /// (dem::plane_strain_factor), 0 with the correction off.
  double footprint_for(double width_m) const {
    return plane_strain_correction ? scale_for(width_m) * slab_depth_m : 0.0;
  }
};

/// The pit's kind (sand.mode; with no sand there is no SandModel): the paper's floating window of
/// disks, the whole pit of disks (for validation), or the resistive-force law (no disks).
enum class SandMode { kFloating, kFull, kRft };

struct SandModel {
  SandMode mode = SandMode::kFloating;
  dem::ContactParams contact;
  BodySandContact body;
  rft::Law rft;           // RFT: the resistive-force law (no bed, no disks)
  dem::BedSpec bed_spec;  // what the block is settled from (its length is the window's)
  dem::SettledBed block;  // x in [0, block length], y in [-depth, 0]
  std::size_t columns = 1;
  double column_width_m = 0;
  std::vector<std::uint32_t> column_of;  // block particle -> its block column
  double pit_start_m = 0;
  double pit_length_m = 0;  // whole blocks (rounded up)
  double window_lead_m = 0;
  double window_rear_margin_m = 0;
  double coupling_margin_m = 0;
  double escape_distance_m = 0;
  double dt_s = 0;  // the sand's step (also the coupled body's substep)
  double gravity_mps2 = kUnset;  // body.gravity_mps2, set by the builder

  double block_length_m() const { return block.length_m; }
  double depth_m() const { return block.depth_m; }
};

}  // namespace longjump::sim
