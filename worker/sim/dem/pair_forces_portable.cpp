// The disk-pair kernel in the compiler's generic vectors, for the baseline instruction set: two
// contacts at a time, one SSE2 register on x86-64 (four, in two registers, went through memory
// and were slower than one at a time: bench/RESULTS.md).
#include "worker/sim/dem/pair_forces_lanes.hpp"
#include "worker/sim/dem/vector_lanes.hpp"

namespace longjump::sim::dem {

std::size_t disk_pair_forces_portable(const DiskPairJob& job) {
  using Lanes = VectorLanes<2>;
  return disk_pair_loop<Lanes::V, Lanes, Lanes::kWidth, ScalarLanes>(job);
}

}  // namespace longjump::sim::dem
