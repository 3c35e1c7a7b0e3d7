// build_body_model (worker/model_config.hpp): body.*, the muscles and simulation.* of a RunConfig,
// checked and copied into sim::BodyModel.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "common/number_text.hpp"
#include "worker/model_config.hpp"

namespace longjump {

using sim::BodyModel;
using sim::Joint;
using sim::Muscle;
using sim::Vec2;

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

Vec2 point_of(const std::string& field, const google::protobuf::RepeatedField<double>& p) {
  if (p.size() != 2)
    fail_field(field, std::to_string(p.size()) + " values", "2 values [along, across]");
  require_finite(field + "[0]", p[0]);
  require_finite(field + "[1]", p[1]);
  return {p[0], p[1]};
}

}  // namespace

BodyModel build_body_model(const RunConfig& effective) {
  const v1::BodyConfig& body = effective.body();
  const v1::SimulationConfig& sim = effective.simulation();
  BodyModel m;
  if (body.segments_size() < 1)
    fail_field("body.segments", "empty", "at least one segment (the root first)");
  for (int i = 0; i < body.segments_size(); ++i) {
    const auto& s = body.segments(i);
    const std::string f = "body.segments[" + std::to_string(i) + "] (" + s.name() + ")";
    if (s.name().empty()) fail_field(f + ".name", "\"\"", "a unique non-empty name");
    if (m.segment_index(s.name()) >= 0) fail_field(f + ".name", s.name(), "a name not used before");
    require_positive(f + ".mass_kg", s.mass_kg());
    require_positive(f + ".inertia_kg_m2", s.inertia_kg_m2());
    require_positive(f + ".length_m", s.length_m());
    require_finite(f + ".com_from_proximal_m", s.com_from_proximal_m());
    require_finite(f + ".rest_direction_deg", s.rest_direction_deg());
    require_non_negative(f + ".capsule_radius_m", s.capsule_radius_m());
    require_non_negative(f + ".contact_width_m", s.contact_width_m());
    m.segments.push_back({s.name(), s.mass_kg(), s.inertia_kg_m2(), s.length_m(),
                          s.com_from_proximal_m(), s.rest_direction_deg() * kDegToRad,
                          s.capsule_radius_m(), s.contact_width_m()});
  }
  if (body.joints_size() != body.segments_size() - 1) {
    fail_field("body.joints", std::to_string(body.joints_size()) + " joints",
               std::to_string(body.segments_size() - 1) + " (one per non-root segment: a tree)");
  }
  std::vector<bool> placed(m.segments.size(), false);
  placed[0] = true;
  for (int j = 0; j < body.joints_size(); ++j) {
    const auto& c = body.joints(j);
    const std::string f = "body.joints[" + std::to_string(j) + "] (" + c.name() + ")";
    Joint joint;
    joint.name = c.name();
    if (c.name().empty() || m.joint_index(c.name()) >= 0)
      fail_field(f + ".name", c.name(), "a unique non-empty name");
    joint.parent = m.segment_index(c.parent());
    joint.child = m.segment_index(c.child());
    if (joint.parent < 0 || !placed[joint.parent]) {
      fail_field(f + ".parent", c.parent(), "the root or a segment attached by an earlier joint");
    }
    if (joint.child < 0 || placed[joint.child]) {
      fail_field(f + ".child", c.child(), "a segment not attached yet");
    }
    placed[joint.child] = true;
    joint.parent_point_m = point_of(f + ".parent_point_m", c.parent_point_m());
    joint.child_point_m = point_of(f + ".child_point_m", c.child_point_m());
    require_finite(f + ".min_deg", c.min_deg());
    require_finite(f + ".max_deg", c.max_deg());
    if (!(c.min_deg() < c.max_deg()))
      fail_field(f + ".max_deg", shortest_number_text(c.max_deg()), "more than min_deg");
    require_non_negative(f + ".limit_stiffness_Nm_per_rad", c.limit_stiffness_nm_per_rad());
    require_non_negative(f + ".damping_Nms_per_rad", c.damping_nms_per_rad());
    require_finite(f + ".takeoff_deg", c.takeoff_deg());
    joint.min_rad = c.min_deg() * kDegToRad;
    joint.max_rad = c.max_deg() * kDegToRad;
    joint.stiffness_Nm_per_rad = c.limit_stiffness_nm_per_rad();
    joint.damping_Nms_per_rad = c.damping_nms_per_rad();
    joint.takeoff_rad = c.takeoff_deg() * kDegToRad;
    if (c.has_exponential_limits()) {
      const auto& e = c.exponential_limits();
      const std::string g = f + ".exponential_limits";
      if (c.limit_stiffness_nm_per_rad() != 0) {
        fail_field(f + ".limit_stiffness_Nm_per_rad",
                   shortest_number_text(c.limit_stiffness_nm_per_rad()),
                   "0 when exponential_limits replaces the linear spring");
      }
      require_non_negative(g + ".upper_moment_Nm", e.upper_moment_nm());
      require_positive(g + ".upper_rate_per_rad", e.upper_rate_per_rad());
      require_finite(g + ".upper_angle_deg", e.upper_angle_deg());
      require_non_negative(g + ".lower_moment_Nm", e.lower_moment_nm());
      require_positive(g + ".lower_rate_per_rad", e.lower_rate_per_rad());
      require_finite(g + ".lower_angle_deg", e.lower_angle_deg());
      if (!(e.lower_angle_deg() < e.upper_angle_deg())) {
        fail_field(g + ".upper_angle_deg", shortest_number_text(e.upper_angle_deg()),
                   "more than lower_angle_deg");
      }
      joint.has_exponential_limits = true;
      joint.exponential_limits = {
          e.upper_moment_nm(), e.upper_rate_per_rad(), e.upper_angle_deg() * kDegToRad,
          e.lower_moment_nm(), e.lower_rate_per_rad(), e.lower_angle_deg() * kDegToRad};
    }
    joint.axial_segment = joint.child;
    if (!c.axial_segment().empty()) {
      joint.axial_segment = m.segment_index(c.axial_segment());
      if (joint.axial_segment != joint.parent && joint.axial_segment != joint.child) {
        fail_field(f + ".axial_segment", c.axial_segment(), c.parent() + " or " + c.child());
      }
    }
    m.joints.push_back(joint);
  }

  // The limits' damper (BodyConfig.joint_limit_damping_ratio): c = 2 zeta sqrt(k I).
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    Joint& joint = m.joints[j];
    const double inertia_kg_m2 = joint_effective_inertia_kg_m2(m, j);
    joint.limit_damping_per_sqrt_stiffness =
        2.0 * body.joint_limit_damping_ratio() * std::sqrt(inertia_kg_m2);
    // As written before exponential limits existed, so that eq. 5's results stay bit-identical.
    joint.limit_damping_Nms_per_rad = 2.0 * body.joint_limit_damping_ratio() *
                                      std::sqrt(joint.stiffness_Nm_per_rad * inertia_kg_m2);
  }

  const auto& mm = effective.body().muscle_model();
  m.curves.fl_width = mm.fl_width();
  m.curves.fv_hill_a = mm.fv_hill_a();
  m.curves.v_max_lopt_per_s = mm.v_max_lopt_per_s();
  m.curves.eccentric_plateau = mm.eccentric_plateau();
  m.curves.eccentric_slope_ratio = mm.eccentric_slope_ratio();
  try {
    validate_muscle_curves(m.curves);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("body.muscle_model: ") + e.what());
  }
  require_positive("body.muscle_model.specific_tension_N_per_cm2", mm.specific_tension_n_per_cm2());
  m.activation_dynamics = mm.activation_dynamics();
  require_positive("body.muscle_model.activation_time_constant_s", mm.activation_time_constant_s());
  require_positive("body.muscle_model.deactivation_time_constant_s",
                   mm.deactivation_time_constant_s());
  m.activation_tau_s = mm.activation_time_constant_s();
  m.deactivation_tau_s = mm.deactivation_time_constant_s();

  for (int i = 0; i < body.muscles_size(); ++i) {
    const auto& c = body.muscles(i);
    const std::string f = "body.muscles[" + std::to_string(i) + "] (" + c.name() + ")";
    require_non_negative(f + ".pcsa_cm2", c.pcsa_cm2());
    require_positive(f + ".optimal_fibre_length_m", c.optimal_fibre_length_m());
    require_non_negative(f + ".tendon_slack_length_m", c.tendon_slack_length_m());
    if (c.moment_arm_m_size() != body.joints_size()) {
      fail_field(f + ".moment_arm_m", std::to_string(c.moment_arm_m_size()) + " values",
                 std::to_string(body.joints_size()) + " values, one per joint");
    }
    Muscle muscle;
    muscle.name = c.name();
    muscle.params.f_max_N = c.pcsa_cm2() * mm.specific_tension_n_per_cm2();
    muscle.params.l_opt_m = c.optimal_fibre_length_m();
    muscle.params.l_slack_m = c.tendon_slack_length_m();
    muscle.params.l_rest_m = c.optimal_fibre_length_m() + c.tendon_slack_length_m();
    for (int j = 0; j < c.moment_arm_m_size(); ++j) {
      require_finite(f + ".moment_arm_m[" + std::to_string(j) + "]", c.moment_arm_m(j));
      muscle.moment_arm_m.push_back(c.moment_arm_m(j));
    }
    m.muscles.push_back(std::move(muscle));
  }

  m.gravity_mps2 = body.gravity_mps2();
  require_non_negative("body.gravity_mps2", m.gravity_mps2);
  require_finite("body.takeoff_root_angle_deg", body.takeoff_root_angle_deg());
  m.takeoff_root_angle_rad = body.takeoff_root_angle_deg() * kDegToRad;
  if (body.takeoff_velocity_mps_size() != 2) {
    fail_field("body.takeoff_velocity_mps",
               std::to_string(body.takeoff_velocity_mps_size()) + " values", "2 values [x, y]");
  }
  m.takeoff_velocity_mps = {body.takeoff_velocity_mps(0), body.takeoff_velocity_mps(1)};
  require_finite("body.takeoff_velocity_mps[0]", m.takeoff_velocity_mps.x);
  require_finite("body.takeoff_velocity_mps[1]", m.takeoff_velocity_mps.y);
  m.anchor_segment = m.segment_index(body.takeoff_anchor_segment());
  if (m.anchor_segment < 0)
    fail_field("body.takeoff_anchor_segment", body.takeoff_anchor_segment(), "a segment name");
  m.anchor_point_m = point_of("body.takeoff_anchor_point_m", body.takeoff_anchor_point_m());

  m.duration_s = sim.duration_s();
  require_positive("simulation.duration_s", m.duration_s);
  m.body_dt_s = sim.body_dt_s();
  // From below too: a landing takes duration_s / body_dt_s body steps (2e4 by default).
  if (!(m.body_dt_s >= 1e-6 && m.body_dt_s <= 0.01))
    fail_field("simulation.body_dt_s", shortest_number_text(m.body_dt_s), "from 1e-6 to 0.01");
  m.baumgarte_alpha_per_s = sim.baumgarte_alpha_per_s();
  m.baumgarte_beta_per_s = sim.baumgarte_beta_per_s();
  require_non_negative("simulation.baumgarte_alpha_per_s", m.baumgarte_alpha_per_s);
  require_non_negative("simulation.baumgarte_beta_per_s", m.baumgarte_beta_per_s);
  m.max_joint_separation_m = sim.max_joint_separation_m();
  require_positive("simulation.max_joint_separation_m", m.max_joint_separation_m);
  m.max_joint_overrange_rad = sim.max_joint_overrange_deg() * kDegToRad;
  m.control_spacing_s = sim.control_spacing_s();
  require_positive("simulation.control_spacing_s", m.control_spacing_s);
  m.trace_interval_s = sim.trace_interval_s();
  m.joint_load_filter_s = sim.joint_load_filter_s();
  require_positive("simulation.trace_interval_s", m.trace_interval_s);
  m.control_duration_s = sim.control_duration_s();
  if (!(m.control_duration_s > 0 && m.control_duration_s <= m.duration_s)) {
    fail_field(
        "simulation.control_duration_s", shortest_number_text(m.control_duration_s),
        "more than 0 and at most simulation.duration_s = " + shortest_number_text(m.duration_s));
  }
  m.rest_speed_mps = sim.rest_speed_mps();
  require_non_negative("simulation.rest_speed_mps", m.rest_speed_mps);
  const double intervals = m.control_duration_s / m.control_spacing_s;
  if (std::abs(intervals - std::round(intervals)) > 1e-9) {
    fail_field("simulation.control_spacing_s", shortest_number_text(m.control_spacing_s),
               "a whole fraction of simulation.control_duration_s = " +
                   shortest_number_text(m.control_duration_s));
  }
  return m;
}

}  // namespace longjump
