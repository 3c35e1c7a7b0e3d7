// The disk contact law of contact_law.hpp, written once for any number of contacts at a time: a
// template over a lane type V, either double (one contact) or a vector of doubles (several
// contacts side by side, pair_forces_*.cpp). Every lane performs the same IEEE operations, in the
// same order, as one contact on its own: branches on a contact's numbers are selects, so a vector
// of contacts gives the bits the scalar law gives (Dem.EveryDiskPairKernelGivesTheSameBits).
//
// Everything here has internal linkage (an unnamed namespace), on purpose: the vector kernels are
// compiled for instruction sets that not every machine has, and an inline function with external
// linkage compiled there could be the one copy the linker keeps for every caller.
//
// Must never: reorder an operation, contract a multiply and an add, or use anything but builtins
// (no library function: its out-of-line copy would carry the vector kernel's instruction set).
#pragma once

#include <cstddef>
#include <cstdint>

#include "worker/sim/dem/contact_law.hpp"

namespace longjump::sim::dem {
namespace {  // NOLINT(cert-dcl59-cpp, google-build-namespaces): internal linkage, above

/// The rolling spring's dashpot, as a fraction of critical for the pair's rolling inertia:
/// enough to stop a held disk ringing (Ai et al. 2011 use 0.3).
constexpr double kRollingDampingRatio = 0.3;
constexpr double kSqrt2 = 1.4142135623730951;

/// One lane: a contact on its own. Each operation is the standard library's, by the builtin it
/// is made of (std::max(a, b) is a < b ? b : a).
struct ScalarLanes {
  using Mask = bool;
  static double max(double a, double b) { return a < b ? b : a; }
  static double min(double a, double b) { return b < a ? b : a; }
  static double abs(double a) { return __builtin_fabs(a); }
  static double copysign(double magnitude, double sign) {
    return __builtin_copysign(magnitude, sign);
  }
  static double select(bool m, double a, double b) { return m ? a : b; }
  static double sqrt(double a) { return __builtin_sqrt(a); }
  static bool either(bool a, bool b) { return a || b; }
  template <class F>
  static double build(F&& lane) {
    return lane(0);
  }
  struct Lane {
    bool set;
    bool operator[](std::size_t) const { return set; }
  };
  static Lane lanes_of(bool m) { return {m}; }
};

/// The latching spring's force at `overlap` below its largest overlap `peak` (contact_law.hpp:
/// Walton & Braun 1986).
template <class V, class L>
V latching_spring_N(const LawConstants& p, V overlap, V peak) {
  const V plastic = peak * p.plastic_fraction;
  const V unloading = p.unloading_ratio * p.k_n * (overlap - plastic);
  return L::max(V{}, L::min(p.k_n * overlap, unloading));
}

template <class V>
struct LawForce {
  V fx{}, fy{};      // on i
  V torque_i{};      // on i
  V torque_other{};  // on the other body (a wall ignores it)
};

/// The law of contact_law.hpp for contacts whose geometry is known: n points from i to the other
/// body, `rel_*` is the velocity of i's contact point relative to the other's; `sqrt_m_k_n` and
/// `r_star` are the pair's constants (PairConstants). Moves the contact's tangential spring xi,
/// rolling rotation theta and (latching) largest overlap `peak` over dt (0: read, not moved).
template <class V, class L>
LawForce<V> contact_law(const LawConstants& p, V nx, V ny, V overlap, V rel_x, V rel_y, V r_i,
                        V omega_i, V r_other, V omega_other, V sqrt_m_k_n, V r_star, double dt,
                        V& xi, V& theta, V& peak) {
  const V zero{};
  const V tx = -ny, ty = nx;
  const V u_n = rel_x * nx + rel_y * ny;  // approach speed
  const V u_t = rel_x * tx + rel_y * ty;
  // One square root serves both dashpots: c_t = c_n sqrt(k_t / k_n), the same damping ratio.
  const V c_n = 2.0 * p.zeta * sqrt_m_k_n;
  V spring = p.k_n * overlap;
  if (p.latching) {  // the latching spring, remembering its largest overlap
    peak = L::max(peak, overlap);
    spring = latching_spring_N<V, L>(p, overlap, peak);
  }
  V f_n = spring + c_n * u_n;
  // Never a pull with the latch (contact_law.hpp): below the plastic overlap the spring is slack,
  // and the dashpot alone would hold a separating pair back until it stopped, still overlapping.
  if (p.latching) f_n = L::max(zero, f_n);
  const double k_t = p.k_t_over_k_n * p.k_n;
  xi += u_t * dt;
  V f_t = -k_t * xi - c_n * p.sqrt_kt_ratio * u_t;
  const V cap = p.friction * L::max(f_n, zero);
  const auto slides = L::abs(f_t) > cap;
  f_t = L::select(slides, L::copysign(cap, f_t), f_t);
  xi = L::select(slides, -f_t / k_t, xi);  // the spring slides: it holds exactly Coulomb's force
  LawForce<V> out;
  out.fx = -f_n * nx + f_t * tx;
  out.fy = -f_n * ny + f_t * ty;
  out.torque_i = r_i * f_t;
  out.torque_other = r_other * f_t;
  if (p.rolling_friction > 0) {
    // Rolling resistance (Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206, 269: the elastic-
    // plastic spring-dashpot, their "type C"): a spring on the pair's relative rotation theta, of
    // Iwashita & Oda's (1998) stiffness k_r = k_t r*^2 (Ai et al.'s is 3.5 % less at the
    // defaults), holding at most mu_r r* f_n, with a dashpot in its elastic range. The
    // relative rotation makes it objective: a pair turning rigidly together feels nothing. The
    // dashpot is kRollingDampingRatio of critical for the pair's rolling inertia, taken as
    // 2 m* r*^2 (exact for two equal disks): sqrt(I k_r) = r*^2 sqrt(2 m* k_t).
    const V sqrt_m_k_t = sqrt_m_k_n * p.sqrt_kt_ratio;
    const V spin = omega_i - omega_other;
    theta += spin * dt;
    const V k_r = p.k_t_over_k_n * p.k_n * r_star * r_star;
    const V rolling_cap = p.rolling_friction * r_star * L::max(f_n, zero);
    const V elastic = -k_r * theta;
    const auto yields = L::abs(elastic) > rolling_cap;
    const V damped =
        elastic - 2.0 * kRollingDampingRatio * kSqrt2 * r_star * r_star * sqrt_m_k_t * spin;
    const V m_r = L::select(yields, L::copysign(rolling_cap, elastic), damped);
    theta = L::select(yields, L::copysign(rolling_cap, theta) / k_r, theta);  // it holds the cap
    out.torque_i += m_r;
    out.torque_other -= m_r;
  }
  return out;
}

}  // namespace
}  // namespace longjump::sim::dem
