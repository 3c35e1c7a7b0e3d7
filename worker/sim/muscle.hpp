// Hill-type muscles with a rigid tendon (paper eq. 6-9).
//
//   f = a * F_l(l_ce / l_opt) * F_v(v_ce / v_max) * F_max,   l_ce = l_mt - l_slack,
//   l_mt = l_rest - sum_j r_j (theta_j - theta_rest_j),        v_mt = -sum_j r_j theta_dot_j,
//   tau_j = sum_i r_ij f_i.
//
// F_l is Thelen's (2003) Gaussian. F_v is Hill's hyperbola for shortening (v < 0) and, for
// lengthening, a hyperbola rising to an eccentric plateau, joined at v = 0 with value 1 and a
// chosen slope ratio (slope just above 0 over slope just below 0, the latter being 1 + 1/a), so
// the curve is always continuous and is C1 exactly when eccentric_slope_ratio = 1 (muscle.cpp
// has the derivation).
//
// The per-call functions do not check MuscleCurves (they run 19 muscles x 4 RK4 stages x every
// step): call validate_muscle_curves once where the configuration is read.
//
// Must never: allocate per call, keep state, or do I/O.
#pragma once

#include <span>

namespace longjump::sim {

/// Shape of the force-length and force-velocity curves; non-dimensional unless named.
struct MuscleCurves {
  double fl_width = 0.45;              // Thelen's gamma: F_l = exp(-(l/l_opt - 1)^2 / width)
  double fv_hill_a = 0.25;             // Hill's a / F0 (curvature of the concentric hyperbola)
  double v_max_lopt_per_s = 10.0;      // maximum shortening velocity, optimal lengths per second
  double eccentric_plateau = 1.5;      // F_v as the lengthening velocity goes to infinity
  double eccentric_slope_ratio = 2.0;  // dF_v/dv just above 0 over dF_v/dv just below 0
};

struct MuscleParams {
  double f_max_N = 0;    // maximum isometric force (PCSA x specific tension)
  double l_opt_m = 0;    // optimal fibre length
  double l_slack_m = 0;  // tendon slack length
  double l_rest_m = 0;   // musculotendon length at the rest posture (l_opt + l_slack)
};

/// Throws std::invalid_argument naming the first field outside its range: fl_width > 0,
/// fv_hill_a > 0, v_max_lopt_per_s > 0, eccentric_plateau > 1, eccentric_slope_ratio > 0 (all
/// finite). The curve functions below assume curves that passed this.
void validate_muscle_curves(const MuscleCurves& curves);

/// F_l at normalised fibre length l_ce / l_opt: 1 at 1, symmetric Gaussian.
double force_length(double l_norm, const MuscleCurves& curves);

/// F_v at normalised fibre velocity v_ce / v_max (v_max = v_max_lopt_per_s * l_opt; negative is
/// shortening): 0 at -1 and below, 1 at 0, tends to eccentric_plateau as v -> +infinity.
double force_velocity(double v_norm, const MuscleCurves& curves);

/// Musculotendon force in newtons for activation a in [0, 1] at length l_mt_m and lengthening
/// velocity v_mt_mps (rigid tendon: the fibre takes all of both). Never negative.
double muscle_force(const MuscleParams& muscle, const MuscleCurves& curves, double activation,
                    double l_mt_m, double v_mt_mps);

/// Musculotendon length (eq. 7) and lengthening velocity (eq. 8) of one muscle from its moment
/// arms r_j (metres, one per joint) and the joint angles/velocities (rad, rad/s).
double musculotendon_length(const MuscleParams& muscle, std::span<const double> moment_arms_m,
                            std::span<const double> theta_rad,
                            std::span<const double> theta_rest_rad);
double musculotendon_velocity(std::span<const double> moment_arms_m,
                              std::span<const double> theta_dot_rad_per_s);

/// Passive joint torque (eq. 5), applied at both limits: -c theta_dot everywhere, plus, beyond
/// either limit, the spring k (limit - theta) with the limit's own damper -c_limit theta_dot.
/// The limit's pair only pushes back toward the range: when the damper would pull the joint
/// further out (it is leaving the limit faster than the spring pushes), the pair gives zero, as
/// a contact does (Hunt & Crossley 1975). With c_limit = 2 sqrt(k I) (critical), a joint of
/// inertia I that meets its limit leaves it with e^-2 = 13.5 % of its speed.
double passive_joint_torque(double theta_rad, double theta_dot_rad_per_s, double min_rad,
                            double max_rad, double stiffness_Nm_per_rad, double damping_Nms_per_rad,
                            double limit_damping_Nms_per_rad);

/// Stiff passive moments toward the ends of a joint's range (config ExponentialLimits), in
/// radians: -upper_moment e^{upper_rate (theta - upper)} + lower_moment e^{-lower_rate (theta -
/// lower)}.
struct ExponentialLimits {
  double upper_moment_Nm = 0;
  double upper_rate_per_rad = 0;
  double upper_rad = 0;
  double lower_moment_Nm = 0;
  double lower_rate_per_rad = 0;
  double lower_rad = 0;
};

/// Passive joint torque with exponential limits: -c theta_dot everywhere, plus each exponential
/// term with its own damper -2 zeta sqrt(k I) theta_dot, k = rate x |term| its local stiffness
/// (damping_per_sqrt_stiffness = 2 zeta sqrt(I)). As in passive_joint_torque, each term and its
/// damper only push back toward the range.
double exponential_passive_joint_torque(double theta_rad, double theta_dot_rad_per_s,
                                        const ExponentialLimits& limits, double damping_Nms_per_rad,
                                        double damping_per_sqrt_stiffness);

/// First-order activation dynamics: da/dt = (u - a) / tau with tau = tau_act when u > a, else
/// tau_deact. Thelen 2003 also scales tau with a (tau_act (0.5 + 1.5 a)); this does not. The
/// presets turn it off (body.muscle_model.activation_dynamics): the paper drives a(t) directly.
double activation_rate(double excitation, double activation, double tau_act_s, double tau_deact_s);

}  // namespace longjump::sim
