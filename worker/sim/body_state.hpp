// The per-evaluation state of the body (MuJoCo's mjData), reset from the model at take-off.
// Grouped by the stage that fills it.
//
// Must never: be shared between evaluations running at the same time.
#pragma once

#include <vector>

#include "worker/sim/body_model.hpp"

namespace longjump::sim {

struct BodyState {
  // Integrated state.
  double t_s = 0;                  // time since take-off
  std::vector<double> q;           // (3 segments): x, y (m) of the centre of mass, phi (rad)
  std::vector<double> v;           // (3 segments): velocities (m/s, rad/s)
  std::vector<double> activation;  // (muscles): with activation dynamics only
  double effort_integral = 0;      // integral of sum a_i^2 dt (s)

  // Filled by each derivative evaluation (valid for the state at the step's start after step()).
  std::vector<double> joint_angle_rad;           // (joints)
  std::vector<double> joint_velocity_rad_per_s;  // (joints)
  std::vector<double> joint_torque_Nm;           // (joints): muscles + passive, on the child
  std::vector<double> muscle_activation;         // (muscles): a_i(t) used
  std::vector<double> muscle_force_N;            // (muscles)
  std::vector<double> reaction_N;                // (2 joints): lambda_j, force on the parent
};

/// A state at take-off: the take-off posture, every segment at the take-off velocity, no spin.
BodyState takeoff_state(const BodyModel& model);

/// Whole-body centre of mass, kinetic energy, potential energy (zero at y = 0), and angular
/// momentum about the centre of mass (kg m^2/s, counter-clockwise positive).
Vec2 centre_of_mass(const BodyModel& model, const std::vector<double>& q);
double kinetic_energy_J(const BodyModel& model, const std::vector<double>& v);
double potential_energy_J(const BodyModel& model, const std::vector<double>& q);
double angular_momentum_about_com(const BodyModel& model, const std::vector<double>& q,
                                  const std::vector<double>& v);

}  // namespace longjump::sim
