// The disk-pair kernel in the compiler's generic vectors, for the baseline instruction set.
#include "worker/sim/dem/pair_forces_lanes.hpp"
#include "worker/sim/dem/vector_lanes.hpp"

namespace longjump::sim::dem {

std::size_t disk_pair_forces_portable(const DiskPairJob& job) {
  using Lanes = VectorLanes<4>;
  return disk_pair_loop<Lanes::V, Lanes, Lanes::kWidth, ScalarLanes>(job);
}

}  // namespace longjump::sim::dem
