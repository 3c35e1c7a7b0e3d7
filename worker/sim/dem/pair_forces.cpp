#include "worker/sim/dem/pair_forces.hpp"

#include "worker/sim/dem/pair_forces_lanes.hpp"

namespace longjump::sim::dem {

std::size_t disk_pair_forces_one_at_a_time(const DiskPairJob& job) {
  std::size_t touching = 0;
  for (std::size_t q = 0; q < job.disk_pair_count; ++q)
    touching += disk_pair_block<double, ScalarLanes, 1>(job, q);
  return touching;
}

bool avx2_available() {
#if defined(__x86_64__) || defined(__i386__)
  // (__builtin_cpu_init first: this may run before libgcc's constructor has filled in the model,
  // from another static initializer.)
  static const bool available = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return available;
#else
  return false;
#endif
}

std::size_t disk_pair_forces(DiskPairKernel kernel, const DiskPairJob& job) {
  switch (kernel) {
    case DiskPairKernel::one_at_a_time:
      return disk_pair_forces_one_at_a_time(job);
    case DiskPairKernel::portable:
      return disk_pair_forces_portable(job);
    case DiskPairKernel::avx2:
    case DiskPairKernel::best:
      break;
  }
  // Asked for AVX2 on a processor without it, the portable kernel gives the same bits.
  return avx2_available() ? disk_pair_forces_avx2(job) : disk_pair_forces_portable(job);
}

}  // namespace longjump::sim::dem
