// The forces between touching disks, the DEM's inner loop (bench/RESULTS.md: three quarters of a
// landing's time), for several contacts at a time. The law is contact_law_lanes.hpp's; this is
// how the contacts reach it: a block of candidates is gathered into lanes, their law evaluated
// side by side, and each contact's force then added to its two disks one lane after the other,
// in the candidates' order, so that every disk's force is the same sum, in the same order, as
// one contact at a time would make it. The kernels differ in lane width and instruction set, not
// in bits (Dem.EveryDiskPairKernelGivesTheSameBits).
//
// Must never: allocate, add a force out of the candidates' order, or do I/O.
#pragma once

#include <cstddef>
#include <cstdint>

#include "worker/sim/dem/contact_law.hpp"
#include "worker/sim/dem/contact_state.hpp"

namespace longjump::sim::dem {

/// Which code evaluates the disk pairs. `best`: AVX2 where the processor has it, else
/// `portable`. The others are for tests and benchmarks.
enum class DiskPairKernel {
  best,
  one_at_a_time,  // one contact a step of the loop (the law's scalar instantiation)
  portable,       // two contacts at a time in the compiler's generic vectors (SSE2 on x86-64)
  avx2,           // four at a time in AVX2 registers (only where the processor has AVX2)
};

/// True if this processor can run DiskPairKernel::avx2.
bool avx2_available();

/// What a kernel reads and writes: the particles (structure of arrays), the contact candidates
/// with their constants, and the indices of the disk-disk ones, ascending.
struct DiskPairJob {
  const double *x = nullptr, *y = nullptr, *vx = nullptr, *vy = nullptr, *omega = nullptr,
               *radius = nullptr;
  double *fx = nullptr, *fy = nullptr, *torque = nullptr;  // added to
  Contact* contacts = nullptr;
  const PairConstants* pair = nullptr;  // one per candidate
  double* peak_overlap_m = nullptr;     // one per candidate with the latching spring, else null
  const std::uint32_t* disk_pairs = nullptr;
  std::size_t disk_pair_count = 0;
  LawConstants law;
  double dt_s = 0;               // 0: the springs are read, not moved
  bool advance_history = false;  // write the springs back (else each contact's are a scratch copy)
};

/// Adds the forces of the touching pairs; a pair apart loses its springs (if advance_history).
/// Returns how many touched.
std::size_t disk_pair_forces(DiskPairKernel kernel, const DiskPairJob& job);

// The kernels, one per translation unit (each compiled for its instruction set).
std::size_t disk_pair_forces_one_at_a_time(const DiskPairJob& job);
std::size_t disk_pair_forces_portable(const DiskPairJob& job);
std::size_t disk_pair_forces_avx2(const DiskPairJob& job);

}  // namespace longjump::sim::dem
