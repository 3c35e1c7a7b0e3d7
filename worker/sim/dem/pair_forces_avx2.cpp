// The disk-pair kernel compiled with -mavx2 (worker/CMakeLists.txt; never -mfma: a fused
// multiply-add rounds once where the scalar law rounds twice). Called only where the processor
// has AVX2 (pair_forces.cpp).
#include "worker/sim/dem/pair_forces_lanes.hpp"
#include "worker/sim/dem/vector_lanes.hpp"

namespace longjump::sim::dem {

std::size_t disk_pair_forces_avx2(const DiskPairJob& job) {
  using Lanes = VectorLanes<4>;
  return disk_pair_loop<Lanes::V, Lanes, Lanes::kWidth, ScalarLanes>(job);
}

}  // namespace longjump::sim::dem
