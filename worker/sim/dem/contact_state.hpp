// A contact candidate's state and constants, what the force loop carries from step to step
// (dem_world.hpp owns the list; pair_forces.hpp's kernels read and move it).
#pragma once

#include <cstdint>

namespace longjump::sim::dem {

/// One active contact. `j` < particle count: another disk; otherwise wall `j - count`.
struct Contact {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  double tangential_spring_m = 0;  // xi: accumulated tangential displacement
  double rolling_rad = 0;          // the pair's relative rotation while in contact (capped)
};

/// A candidate pair's constants, from the two particles' masses and radii: sqrt(m* k_n) with the
/// reduced mass m* (the dashpots), and the rolling radius r* (contact_law.hpp).
struct PairConstants {
  double sqrt_m_k_n = 0;
  double rolling_radius_m = 0;
};

}  // namespace longjump::sim::dem
