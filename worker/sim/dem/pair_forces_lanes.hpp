// The disk-pair loop of pair_forces.hpp for a lane type V of N contacts (L: its operations, as
// contact_law_lanes.hpp's ScalarLanes), included by each kernel's translation unit. Internal
// linkage, as contact_law_lanes.hpp says why.
//
// A pair's geometry is the scalar loop's: clearly apart without a square root (the margin keeps
// every pair the exact test accepts), else apart if it does not overlap or its centres coincide.
#pragma once

#include <cstring>

#include "worker/sim/dem/contact_law_lanes.hpp"
#include "worker/sim/dem/pair_forces.hpp"

namespace longjump::sim::dem {
namespace {  // NOLINT(cert-dcl59-cpp, google-build-namespaces): internal linkage, above

/// A lane vector back into N doubles (memcpy: V may be double or a vector type).
template <class V, std::size_t N>
void lanes_to(const V& v, double (&a)[N]) {
  static_assert(sizeof(V) == N * sizeof(double));
  std::memcpy(a, &v, sizeof v);
}

/// Contacts first .. first + N - 1 of job.disk_pairs; returns how many touched.
template <class V, class L, std::size_t N>
[[gnu::always_inline]] inline std::size_t disk_pair_block(const DiskPairJob& job,
                                                          std::size_t first) {
  std::uint32_t k[N], i[N], j[N];
  for (std::size_t l = 0; l < N; ++l) {
    k[l] = job.disk_pairs[first + l];
    i[l] = job.contacts[k[l]].i;
    j[l] = job.contacts[k[l]].j;
  }
  // Each lane's numbers straight into the vector (L::build): written to memory one by one and
  // read back as a vector, they would stall on the store-to-load forwarding of every operand.
  const auto at_i = [&](const double* a) {
    return L::build([&](std::size_t l) { return a[i[l]]; });
  };
  const auto at_j = [&](const double* a) {
    return L::build([&](std::size_t l) { return a[j[l]]; });
  };
  const auto of_contact = [&](auto field) {
    return L::build([&](std::size_t l) { return field(k[l]); });
  };
  const V dx = at_j(job.x) - at_i(job.x), dy = at_j(job.y) - at_i(job.y);
  const V r_i = at_i(job.radius), r_j = at_j(job.radius);
  const V sum = r_i + r_j;
  const V d2 = dx * dx + dy * dy;
  const V d = L::sqrt(d2);
  const V overlap = sum - d;
  const auto apart = L::either(L::either(d2 > sum * sum * (1 + 1e-12), overlap <= 0.0), d == 0.0);
  const V nx = dx / d, ny = dy / d;
  const V omega_i = at_i(job.omega), omega_j = at_j(job.omega);
  const V spin = omega_i * r_i + omega_j * r_j;
  const V rel_x = (at_i(job.vx) - at_j(job.vx)) - spin * ny;
  const V rel_y = (at_i(job.vy) - at_j(job.vy)) + spin * nx;
  V xi = of_contact([&](std::uint32_t c) { return job.contacts[c].tangential_spring_m; });
  V theta = of_contact([&](std::uint32_t c) { return job.contacts[c].rolling_rad; });
  V peak = job.peak_overlap_m != nullptr
               ? of_contact([&](std::uint32_t c) { return job.peak_overlap_m[c]; })
               : V{};
  const V sqrt_m_k_n = of_contact([&](std::uint32_t c) { return job.pair[c].sqrt_m_k_n; });
  const V r_star = of_contact([&](std::uint32_t c) { return job.pair[c].rolling_radius_m; });
  const LawForce<V> f = contact_law<V, L>(job.law, nx, ny, overlap, rel_x, rel_y, r_i, omega_i, r_j,
                                          omega_j, sqrt_m_k_n, r_star, job.dt_s, xi, theta, peak);
  double fx[N], fy[N], ti[N], tj[N], xi_a[N], theta_a[N], peak_a[N];
  lanes_to(f.fx, fx);
  lanes_to(f.fy, fy);
  lanes_to(f.torque_i, ti);
  lanes_to(f.torque_other, tj);
  lanes_to(xi, xi_a);
  lanes_to(theta, theta_a);
  lanes_to(peak, peak_a);
  const auto apart_lanes = L::lanes_of(apart);
  std::size_t touching = 0;
  for (std::size_t l = 0; l < N; ++l) {
    const bool touches = !apart_lanes[l];
    if (job.advance_history) {  // a candidate apart loses its springs
      Contact& c = job.contacts[k[l]];
      c.tangential_spring_m = touches ? xi_a[l] : 0.0;
      c.rolling_rad = touches ? theta_a[l] : 0.0;
      if (job.peak_overlap_m != nullptr) job.peak_overlap_m[k[l]] = touches ? peak_a[l] : 0.0;
    }
    if (!touches) continue;
    job.fx[i[l]] += fx[l];
    job.fy[i[l]] += fy[l];
    job.torque[i[l]] += ti[l];
    job.fx[j[l]] -= fx[l];
    job.fy[j[l]] -= fy[l];
    job.torque[j[l]] += tj[l];
    ++touching;
  }
  return touching;
}

/// The whole list: blocks of N, and the rest one at a time with the same law.
template <class V, class L, std::size_t N, class L1>
std::size_t disk_pair_loop(const DiskPairJob& job) {
  std::size_t q = 0, touching = 0;
  for (; q + N <= job.disk_pair_count; q += N) touching += disk_pair_block<V, L, N>(job, q);
  for (; q < job.disk_pair_count; ++q) touching += disk_pair_block<double, L1, 1>(job, q);
  return touching;
}

}  // namespace
}  // namespace longjump::sim::dem
