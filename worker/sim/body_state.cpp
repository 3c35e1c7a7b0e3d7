#include "worker/sim/body_state.hpp"

namespace longjump::sim {

BodyState takeoff_state(const BodyModel& model) {
  BodyState s;
  s.q = takeoff_positions(model);
  s.v.assign(model.dof(), 0.0);
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    s.v[3 * i] = model.takeoff_velocity_mps.x;
    s.v[3 * i + 1] = model.takeoff_velocity_mps.y;
  }
  s.activation.assign(model.muscles.size(), 0.0);
  s.joint_angle_rad.assign(model.joints.size(), 0.0);
  s.joint_velocity_rad_per_s.assign(model.joints.size(), 0.0);
  s.joint_torque_Nm.assign(model.joints.size(), 0.0);
  s.muscle_activation.assign(model.muscles.size(), 0.0);
  s.muscle_force_N.assign(model.muscles.size(), 0.0);
  s.reaction_N.assign(2 * model.joints.size(), 0.0);
  return s;
}

Vec2 centre_of_mass(const BodyModel& model, const std::vector<double>& q) {
  double m = 0, x = 0, y = 0;
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    const double mi = model.segments[i].mass_kg;
    m += mi;
    x += mi * q[3 * i];
    y += mi * q[3 * i + 1];
  }
  return {x / m, y / m};
}

double kinetic_energy_J(const BodyModel& model, const std::vector<double>& v) {
  double e = 0;
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    const auto& s = model.segments[i];
    e += 0.5 * s.mass_kg * (v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1]) +
         0.5 * s.inertia_kg_m2 * v[3 * i + 2] * v[3 * i + 2];
  }
  return e;
}

double potential_energy_J(const BodyModel& model, const std::vector<double>& q) {
  double e = 0;
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    e += model.segments[i].mass_kg * model.gravity_mps2 * q[3 * i + 1];
  }
  return e;
}

double angular_momentum_about_com(const BodyModel& model, const std::vector<double>& q,
                                  const std::vector<double>& v) {
  const Vec2 c = centre_of_mass(model, q);
  double m = 0, vx = 0, vy = 0;
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    const double mi = model.segments[i].mass_kg;
    m += mi;
    vx += mi * v[3 * i];
    vy += mi * v[3 * i + 1];
  }
  vx /= m;
  vy /= m;
  double l = 0;
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    const auto& s = model.segments[i];
    const double rx = q[3 * i] - c.x, ry = q[3 * i + 1] - c.y;
    const double ux = v[3 * i] - vx, uy = v[3 * i + 1] - vy;
    l += s.mass_kg * (rx * uy - ry * ux) + s.inertia_kg_m2 * v[3 * i + 2];
  }
  return l;
}

}  // namespace longjump::sim
