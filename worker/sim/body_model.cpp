#include "worker/sim/body_model.hpp"

#include <cmath>
#include <numbers>

namespace longjump::sim {

int BodyModel::segment_index(const std::string& name) const {
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (segments[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int BodyModel::joint_index(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Vec2 world_point(const Segment& segment, const double* q, const Vec2& local) {
  const double angle = segment.rest_direction_rad + q[2];
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {q[0] + local.x * c - local.y * s, q[1] + local.x * s + local.y * c};
}

namespace {

// Coordinates with the root at `root_angle_rad` and each joint at its take-off angle (or at 0, the
// rest posture), the root's centre of mass at the origin.
std::vector<double> posture_positions(const BodyModel& model, double root_angle_rad,
                                      bool takeoff_angles) {
  std::vector<double> q(model.dof(), 0.0);
  q[2] = root_angle_rad;
  for (const Joint& j : model.joints) {
    double* qp = &q[3 * j.parent];
    double* qc = &q[3 * j.child];
    qc[2] = qp[2] + (takeoff_angles ? j.takeoff_rad : 0.0);
    // Place the child so that its joint point meets the parent's.
    const Vec2 at = world_point(model.segments[j.parent], qp, j.parent_point_m);
    qc[0] = 0;
    qc[1] = 0;
    const Vec2 offset = world_point(model.segments[j.child], qc, j.child_point_m);
    qc[0] = at.x - offset.x;
    qc[1] = at.y - offset.y;
  }
  return q;
}

}  // namespace

double joint_passive_torque(const Joint& joint, double theta_rad, double theta_dot_rad_per_s) {
  if (joint.has_exponential_limits) {
    return exponential_passive_joint_torque(theta_rad, theta_dot_rad_per_s,
                                            joint.exponential_limits, joint.damping_Nms_per_rad,
                                            joint.limit_damping_per_sqrt_stiffness);
  }
  return passive_joint_torque(theta_rad, theta_dot_rad_per_s, joint.min_rad, joint.max_rad,
                              joint.stiffness_Nm_per_rad, joint.damping_Nms_per_rad,
                              joint.limit_damping_Nms_per_rad);
}

double joint_effective_inertia_kg_m2(const BodyModel& model, std::size_t j) {
  const std::vector<double> q = posture_positions(model, 0.0, false);
  const Joint& joint = model.joints.at(j);
  const Vec2 pivot =
      world_point(model.segments[joint.child], &q[3 * joint.child], joint.child_point_m);
  std::vector<int> parent_of(model.segments.size(), kWorld);
  for (const Joint& other : model.joints) parent_of[other.child] = other.parent;
  double distal = 0, proximal = 0;
  for (std::size_t s = 0; s < model.segments.size(); ++s) {
    bool beyond = false;
    for (int at = static_cast<int>(s); at != kWorld && !beyond; at = parent_of[at])
      beyond = at == joint.child;
    const Segment& seg = model.segments[s];
    const double dx = q[3 * s] - pivot.x, dy = q[3 * s + 1] - pivot.y;
    (beyond ? distal : proximal) += seg.inertia_kg_m2 + seg.mass_kg * (dx * dx + dy * dy);
  }
  // A joint to the fixed world (a test rig) has an immovable proximal side.
  if (joint.parent == kWorld) return distal;
  return distal * proximal / (distal + proximal);
}

std::vector<double> takeoff_positions(const BodyModel& model) {
  std::vector<double> q = posture_positions(model, model.takeoff_root_angle_rad, true);
  const Vec2 anchor = world_point(model.segments[model.anchor_segment],
                                  &q[3 * model.anchor_segment], model.anchor_point_m);
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    q[3 * i] -= anchor.x;
    q[3 * i + 1] -= anchor.y;
  }
  return q;
}

}  // namespace longjump::sim
