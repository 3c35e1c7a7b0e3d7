// The disk contact law of the sand (README, "The sand"): a linear spring-dashpot in the normal
// direction with its damping set by the coefficient of restitution, a tangential spring-dashpot
// capped by Coulomb friction (Cundall & Strack 1979), and rolling resistance.
//
// Normal: f_n = k_n delta + c_n u_n, with delta the overlap, u_n the approach speed and
//   c_n = 2 zeta sqrt(m* k_n),  zeta = -ln e / sqrt(pi^2 + ln^2 e),  m* = m_i m_j / (m_i + m_j).
// For a free pair this is a damped oscillator: the contact lasts t_c = pi / (omega_0 sqrt(1 -
// zeta^2)) with omega_0 = sqrt(k_n / m*), and the pair separates with exactly e times its approach
// speed (the force is not clipped at zero, so the closed form holds).
// Tangential: the spring xi accumulates the tangential slip velocity; f_t = -k_t xi - c_t u_t
// with the same damping ratio (c_t = c_n sqrt(k_t / k_n)), and when |f_t| > mu f_n the spring is
// shortened to the cap (sliding). Without the dashpot the tangential springs of a bed ring.
// Plastic normal (optional, Walton & Braun 1986, J. Rheol. 30, 949): loading follows k_n; below
// the contact's largest overlap delta_max the spring follows k_2 = ratio k_n from the plastic
// overlap delta_0 = delta_max (1 - 1 / ratio), f = max(0, min(k_n delta, k_2 (delta - delta_0))).
// A free pair without a dashpot separates with e = sqrt(k_n / k_2): the loss does not depend on
// the rate, as in sand's oedometer cycles (unloading several times stiffer than loading), where a
// dashpot tuned at a grain's collision frequency hardly damps a bed compressed over milliseconds.
// With the latch, spring and dashpot together never pull (f_n >= 0, as Walton & Braun's law and
// cohesionless grains): from delta_0 down the spring is slack, and an unclipped dashpot would
// brake a separating pair to a stop there, still overlapping, a viscous glue that took every
// free pair's restitution to 0 (Dem.LatchingContactWithItsDashpotNeverPulls).
// Rolling: the elastic-plastic spring-dashpot of Ai, Chen, Rotter & Ooi 2011 (Powder Technol.
// 206, 269), on the pair's relative rotation, capped at mu_r r* f_n, with the rolling radius
// r* = r_i r_j / (r_i + r_j); its stiffness is Iwashita & Oda's (1998), k_r = k_t r*^2, where
// Ai et al. take 2.25 k_n mu_r^2 r*^2 (3.5 % less at the defaults). It is objective (a pair turning rigidly together
// feels nothing). An earlier law here acted on each disk's own spin: it resisted the mean
// rotation a sheared bed must have, and made the bed 4-10 times too strong in bearing (measured:
// tests/sand/test_granular_laws.cpp, bench/RESULTS.md).
//
// The law's code is contact_law_lanes.hpp (one definition for one contact or several side by
// side); this holds its parameters.
//
// Must never: allocate, branch on anything but the contact's own numbers, or do I/O.
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "worker/sim/unset.hpp"

namespace longjump::sim::dem {

// No defaults (worker/sim/unset.hpp): the sand's come from the config (sand.*).
struct ContactParams {
  double k_n_N_per_m = kUnset;       // normal stiffness (per unit out-of-plane depth folded in)
  double k_t_over_k_n = kUnset;      // tangential stiffness ratio (2/7 gives equal periods)
  double restitution = kUnset;       // normal coefficient of restitution, (0, 1]
  double friction = kUnset;          // Coulomb coefficient mu
  double rolling_friction = kUnset;  // mu_r, dimensionless (times r* gives a lever arm)
  // Walton & Braun 1986: the normal spring unloads this many times stiffer than it loads (1: an
  // elastic spring). A free pair then separates with sqrt(1 / ratio) of its approach speed from
  // the spring alone, before the dashpot's loss.
  double unloading_stiffness_ratio = kUnset;

  /// zeta of the normal dashpot for this restitution.
  double damping_ratio() const {
    const double ln_e = std::log(restitution);
    return -ln_e / std::sqrt(std::numbers::pi * std::numbers::pi + ln_e * ln_e);
  }
  /// c_n for a pair of reduced mass m*.
  double damping_N_s_per_m(double reduced_mass_kg) const {
    return 2.0 * damping_ratio() * std::sqrt(reduced_mass_kg * k_n_N_per_m);
  }
  /// Contact duration of a free pair of reduced mass m*, for the stiffest branch of the spring
  /// (the unloading one): what the time step must resolve.
  double contact_duration_s(double reduced_mass_kg) const {
    const double omega0 = std::sqrt(unloading_stiffness_ratio * k_n_N_per_m / reduced_mass_kg);
    const double zeta = damping_ratio();
    return std::numbers::pi / (omega0 * std::sqrt(1.0 - zeta * zeta));
  }
};

/// The law's constants, derived from ContactParams once per world (a log, square roots and
/// divisions per contact would cost a large part of the force loop).
struct LawConstants {
  double k_n = 0;               // k_n_N_per_m
  double k_t_over_k_n = 0;      // the tangential spring's ratio
  double friction = 0;          // mu
  double rolling_friction = 0;  // mu_r
  double unloading_ratio = 1;   // unloading_stiffness_ratio
  double zeta = 0;              // damping_ratio()
  double sqrt_kt_ratio = 0;     // sqrt(k_t / k_n): the tangential dashpot from the normal one
  double plastic_fraction = 0;  // 1 - 1 / unloading_ratio: the latch's plastic overlap
  bool latching = false;        // unloading_ratio != 1
};
LawConstants law_constants(const ContactParams& p);

/// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate_contact_params(const ContactParams& p);
/// Throws std::invalid_argument "field = value is not allowed (allowed: ...)" unless ok.
void check_field(bool ok, const std::string& field, double value, const std::string& allowed);

}  // namespace longjump::sim::dem
