// The immutable musculoskeletal model (MuJoCo's mjModel): segments, joints, muscles and the
// take-off state, built once from a RunConfig (build_body_model, worker/model_config.hpp) and
// shared read-only by every evaluation.
//
// Coordinates are maximal: each segment i has q = (x, y, phi), its centre of mass and its angle,
// phi = 0 in the rest posture (upright standing, docs/model.md). The segment's axis points along
// rest_direction + phi. Joints are revolute constraints between a point of the parent and a point
// of the child; the joint angle is phi_child - phi_parent.
//
// Must never: hold per-evaluation state, do I/O, or know the config's protobuf types (the
// builder validates every number and names the field of a bad one).
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "common/control_points.hpp"
#include "worker/sim/muscle.hpp"
#include "worker/sim/unset.hpp"

namespace longjump::sim {

struct Vec2 {
  double x = 0;
  double y = 0;
};

struct Segment {
  std::string name;
  double mass_kg = 0;
  double inertia_kg_m2 = 0;
  double length_m = 0;
  double com_from_proximal_m = 0;
  double rest_direction_rad = 0;
  double capsule_radius_m = 0;
  double contact_width_m = 0;  // across the body, for the sand's forces; 0: sand.body_width_m
};

/// A joint parent that is the fixed world rather than a segment.
inline constexpr int kWorld = -1;

struct Joint {
  std::string name;
  int parent = 0;       // segment index, or kWorld
  int child = 0;        // segment index
  Vec2 parent_point_m;  // local (along, across) from the parent's centre of mass
  Vec2 child_point_m;   // local (along, across) from the child's centre of mass
  double min_rad = 0;
  double max_rad = 0;
  double stiffness_Nm_per_rad = 0;
  double damping_Nms_per_rad = 0;        // everywhere (eq. 5)
  double limit_damping_Nms_per_rad = 0;  // beyond a limit only, with the spring
  // Exponential limits in place of the linear spring (JointConfig.exponential_limits), and their
  // dampers' 2 zeta sqrt(I): c = this x sqrt(local stiffness).
  bool has_exponential_limits = false;
  ExponentialLimits exponential_limits;
  double limit_damping_per_sqrt_stiffness = 0;
  double takeoff_rad = 0;
  int axial_segment = 0;  // segment whose long axis defines the axial joint force (J3)
};

struct Muscle {
  std::string name;
  MuscleParams params;
  std::vector<double> moment_arm_m;  // one per joint
};

struct BodyModel {
  std::vector<Segment> segments;
  std::vector<Joint> joints;  // parents before children (tree order from the root)
  std::vector<Muscle> muscles;
  MuscleCurves curves;
  // The model's numbers come from the config (build_body_model), which owns their defaults
  // (common/config.cpp): unset here (worker/sim/unset.hpp), not a second default that could
  // disagree with it.
  bool activation_dynamics = false;
  double activation_tau_s = kUnset;
  double deactivation_tau_s = kUnset;
  double gravity_mps2 = kUnset;

  double takeoff_root_angle_rad = kUnset;
  Vec2 takeoff_velocity_mps;
  int anchor_segment = 0;
  Vec2 anchor_point_m;

  double duration_s = kUnset;
  double body_dt_s = kUnset;
  double baumgarte_alpha_per_s = kUnset;
  double baumgarte_beta_per_s = kUnset;
  double max_joint_separation_m = kUnset;
  double max_joint_overrange_rad = kUnset;  // past either end of a joint's range: FAILED
  double control_spacing_s = kUnset;
  double control_duration_s = kUnset;  // the knots span [0, this]; J2 is the effort over it
  double rest_speed_mps = kUnset;      // after contact and the last knot: at rest below this
  double trace_interval_s = kUnset;
  double joint_load_filter_s = kUnset;
  /// Body steps in the J3 filter window (at least 1).
  std::size_t joint_load_filter_steps() const {
    return std::max<std::size_t>(1,
                                 static_cast<std::size_t>(joint_load_filter_s / body_dt_s + 0.5));
  }

  std::size_t dof() const { return 3 * segments.size(); }
  std::size_t control_points_per_muscle() const {
    return control_point_count(control_duration_s, control_spacing_s);  // as the genome's
  }
  int segment_index(const std::string& name) const;  // -1 if none
  int joint_index(const std::string& name) const;    // -1 if none
};

/// A point's world position, given the segment's coordinates (x, y, phi) and its local point.
Vec2 world_point(const Segment& segment, const double* q_segment, const Vec2& local);

/// The take-off posture: coordinates q (3 per segment) with every joint at its take-off angle, the
/// root at its take-off angle, and the anchor point at the origin.
std::vector<double> takeoff_positions(const BodyModel& model);

/// The passive torque (N m) of a joint at angle theta and rate theta_dot: eq. 5 with its limits'
/// dampers, or the joint's exponential limits when it has them.
double joint_passive_torque(const Joint& joint, double theta_rad, double theta_dot_rad_per_s);

/// The effective inertia (kg m^2) of joint j's relative rotation in the rest posture: the segments
/// on either side of it taken as two rigid bodies turning about the joint, I_d I_p / (I_d + I_p),
/// each side's inertia about the joint point. An estimate for choosing the limit's damping, not a
/// dynamic quantity: the real one depends on the posture and on the other joints.
double joint_effective_inertia_kg_m2(const BodyModel& model, std::size_t j);

}  // namespace longjump::sim
