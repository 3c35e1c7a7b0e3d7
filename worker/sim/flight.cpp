#include "worker/sim/flight.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "worker/sim/muscle.hpp"

namespace longjump::sim {
namespace {

bool all_finite(const std::vector<double>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// The body points that can land: both ends of every segment's axis.
struct EndPoint {
  int segment;
  Vec2 local;
};

std::vector<EndPoint> end_points(const BodyModel& model) {
  std::vector<EndPoint> points;
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    const auto& s = model.segments[i];
    points.push_back({static_cast<int>(i), {-s.com_from_proximal_m, 0.0}});
    points.push_back({static_cast<int>(i), {s.length_m - s.com_from_proximal_m, 0.0}});
  }
  return points;
}

std::vector<int> load_joints(const BodyModel& model) {
  std::vector<int> joints;
  for (const char* name : {"hip", "knee", "ankle"}) {
    const int j = model.joint_index(name);
    if (j >= 0) joints.push_back(j);
  }
  return joints;
}

}  // namespace

Controls controls_from_genes(const BodyModel& model, std::span<const double> genes) {
  const std::size_t points = model.control_points_per_muscle();
  if (genes.size() != points * model.muscles.size()) {
    throw std::invalid_argument(
        "longjump genome has " + std::to_string(genes.size()) +
        " control values, the model needs " + std::to_string(points * model.muscles.size()) + " (" +
        std::to_string(model.muscles.size()) + " muscles x " + std::to_string(points) + " points)");
  }
  Controls c;
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    c.splines.emplace_back(genes.subspan(i * points, points), model.control_spacing_s);
  }
  return c;
}

Controls constant_controls(const BodyModel& model, double excitation) {
  const std::vector<double> values(model.control_points_per_muscle(), excitation);
  Controls c;
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    c.splines.emplace_back(values, model.control_spacing_s);
  }
  return c;
}

double axial_joint_force(const BodyModel& model, const std::vector<double>& q,
                         const std::vector<double>& reaction_N, std::size_t joint) {
  const Joint& j = model.joints[joint];
  const int s = j.axial_segment;
  const double angle = model.segments[s].rest_direction_rad + q[3 * s + 2];
  // The child feels -lambda at its proximal joint, and compression pushes it distally (+axis);
  // the parent feels +lambda at its distal joint, and compression pushes it proximally (-axis).
  // Both give the same expression.
  return -(reaction_N[2 * joint] * std::cos(angle) + reaction_N[2 * joint + 1] * std::sin(angle));
}

BodyIntegrator::BodyIntegrator(const BodyModel& model, const Controls& controls, bool baumgarte)
    : model_(model),
      controls_(controls),
      baumgarte_(baumgarte),
      solver_(model),
      n_(model.dof()),
      na_(model.activation_dynamics ? model.muscles.size() : 0) {
  const std::size_t size = 2 * n_ + na_ + 1;
  for (auto* v : {&y_, &k1_, &k2_, &k3_, &k4_, &tmp_}) v->assign(size, 0.0);
  applied_.assign(n_, 0.0);
  qdd_.assign(n_, 0.0);
  lambda_.assign(2 * model.joints.size(), 0.0);
  theta_.assign(model.joints.size(), 0.0);
  theta_dot_.assign(model.joints.size(), 0.0);
  // The rest posture, where muscles have their rest length, is the zero posture by definition of
  // the joint angles (upright standing).
  theta_rest_.assign(model.joints.size(), 0.0);
  activation_.assign(model.muscles.size(), 0.0);
}

void BodyIntegrator::pack(const BodyState& s, std::vector<double>& y) const {
  std::copy(s.q.begin(), s.q.end(), y.begin());
  std::copy(s.v.begin(), s.v.end(), y.begin() + static_cast<std::ptrdiff_t>(n_));
  for (std::size_t i = 0; i < na_; ++i) y[2 * n_ + i] = s.activation[i];
  y[2 * n_ + na_] = s.effort_integral;
}

void BodyIntegrator::unpack(const std::vector<double>& y, BodyState& s) const {
  std::copy(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n_), s.q.begin());
  std::copy(y.begin() + static_cast<std::ptrdiff_t>(n_),
            y.begin() + static_cast<std::ptrdiff_t>(2 * n_), s.v.begin());
  for (std::size_t i = 0; i < na_; ++i) s.activation[i] = y[2 * n_ + i];
  s.effort_integral = y[2 * n_ + na_];
}

bool BodyIntegrator::derivative(double t_s, const std::vector<double>& y, std::vector<double>& dy,
                                BodyState* record) {
  const double* q = y.data();
  const double* v = y.data() + n_;
  const auto& joints = model_.joints;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const bool world = joints[j].parent == kWorld;  // the world does not turn
    theta_[j] = q[3 * joints[j].child + 2] - (world ? 0.0 : q[3 * joints[j].parent + 2]);
    theta_dot_[j] = v[3 * joints[j].child + 2] - (world ? 0.0 : v[3 * joints[j].parent + 2]);
  }
  // Joint torques: passive resistance (eq. 5) plus muscles (eq. 9).
  std::fill(applied_.begin(), applied_.end(), 0.0);
  double effort_rate = 0;
  for (std::size_t i = 0; i < model_.muscles.size(); ++i) {
    const double excitation = controls_.splines[i].value(t_s);
    double a = excitation;
    if (na_ > 0) {
      a = std::clamp(y[2 * n_ + i], 0.0, 1.0);
      dy[2 * n_ + i] =
          activation_rate(excitation, a, model_.activation_tau_s, model_.deactivation_tau_s);
    }
    activation_[i] = a;
    effort_rate += a * a;
  }
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    double torque = joint_passive_torque(joint, theta_[j], theta_dot_[j]);
    applied_[3 * joint.child + 2] += torque;
    if (joint.parent != kWorld) applied_[3 * joint.parent + 2] -= torque;
    if (record) record->joint_torque_Nm[j] = torque;
  }
  for (std::size_t i = 0; i < model_.muscles.size(); ++i) {
    const Muscle& muscle = model_.muscles[i];
    double force = 0;
    if (activation_[i] > 0) {
      const double length =
          musculotendon_length(muscle.params, muscle.moment_arm_m, theta_, theta_rest_);
      const double velocity = musculotendon_velocity(muscle.moment_arm_m, theta_dot_);
      force = muscle_force(muscle.params, model_.curves, activation_[i], length, velocity);
      for (std::size_t j = 0; j < joints.size(); ++j) {
        const double torque = muscle.moment_arm_m[j] * force;
        if (torque == 0) continue;
        applied_[3 * joints[j].child + 2] += torque;
        if (joints[j].parent != kWorld) applied_[3 * joints[j].parent + 2] -= torque;
        if (record) record->joint_torque_Nm[j] += torque;
      }
    }
    if (record) {
      record->muscle_force_N[i] = force;
      record->muscle_activation[i] = activation_[i];
    }
  }
  for (std::size_t s = 0; s < model_.segments.size(); ++s) {
    applied_[3 * s + 1] -= model_.segments[s].mass_kg * model_.gravity_mps2;
  }
  if (external_) {
    for (std::size_t k = 0; k < n_; ++k) applied_[k] += (*external_)[k];
  }
  if (!solver_.accelerations(q, v, applied_.data(), baumgarte_, qdd_.data(), lambda_.data())) {
    return false;
  }
  std::copy(v, v + n_, dy.begin());
  std::copy(qdd_.begin(), qdd_.end(), dy.begin() + static_cast<std::ptrdiff_t>(n_));
  dy[2 * n_ + na_] = effort_rate;
  if (record) {
    std::copy(theta_.begin(), theta_.end(), record->joint_angle_rad.begin());
    std::copy(theta_dot_.begin(), theta_dot_.end(), record->joint_velocity_rad_per_s.begin());
    std::copy(lambda_.begin(), lambda_.end(), record->reaction_N.begin());
  }
  return true;
}

bool BodyIntegrator::evaluate(BodyState& state) {
  pack(state, y_);
  return derivative(state.t_s, y_, k1_, &state);
}

bool BodyIntegrator::step(BodyState& state, double dt) {
  pack(state, y_);
  const double t = state.t_s;
  const std::size_t size = y_.size();
  if (!derivative(t, y_, k1_, &state)) return false;
  for (std::size_t i = 0; i < size; ++i) tmp_[i] = y_[i] + 0.5 * dt * k1_[i];
  if (!derivative(t + 0.5 * dt, tmp_, k2_, nullptr)) return false;
  for (std::size_t i = 0; i < size; ++i) tmp_[i] = y_[i] + 0.5 * dt * k2_[i];
  if (!derivative(t + 0.5 * dt, tmp_, k3_, nullptr)) return false;
  for (std::size_t i = 0; i < size; ++i) tmp_[i] = y_[i] + dt * k3_[i];
  if (!derivative(t + dt, tmp_, k4_, nullptr)) return false;
  for (std::size_t i = 0; i < size; ++i) {
    y_[i] += dt / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
  }
  unpack(y_, state);
  state.t_s = t + dt;
  return true;
}

Outcome simulate_flight(const BodyModel& model, const Controls& controls,
                        const FlightOptions& options) {
  Outcome out;
  BodyState state = takeoff_state(model);
  BodyIntegrator integrator(model, controls, options.baumgarte);
  StepMonitor monitor(model, options.trace, options.deadline);
  const auto points = end_points(model);
  std::vector<double> xs(points.size()), ys(points.size());
  std::vector<double> previous_x(points.size()), previous_y(points.size());
  const auto locate_points = [&](const std::vector<double>& q, std::vector<double>& x,
                                 std::vector<double>& y) {
    for (std::size_t p = 0; p < points.size(); ++p) {
      const int s = points[p].segment;
      const Vec2 w = world_point(model.segments[s], &q[3 * s], points[p].local);
      x[p] = w.x;
      y[p] = w.y;
    }
  };
  locate_points(state.q, previous_x, previous_y);

  const auto total_steps =
      static_cast<std::uint64_t>(std::llround(model.duration_s / model.body_dt_s));
  std::vector<double> q_start(state.q.size());
  out.distance_m = std::numeric_limits<double>::infinity();

  for (std::uint64_t step = 0; step < total_steps; ++step) {
    const double t0 = state.t_s;
    std::copy(state.q.begin(), state.q.end(), q_start.begin());
    if (!integrator.step(state, model.body_dt_s)) {
      out.error = "the constraint system became singular at t = " + std::to_string(t0) + " s";
      break;
    }
    ++out.steps;
    out.error = monitor.after_step(step, t0, q_start, state, integrator, out.touched);
    if (!out.error.empty()) break;
    locate_points(state.q, xs, ys);
    for (std::size_t p = 0; p < points.size(); ++p) {
      if (!(previous_y[p] > 0 && ys[p] <= 0)) continue;
      // Linear interpolation inside the step: second order, like the step's position error.
      const double f = previous_y[p] / (previous_y[p] - ys[p]);
      const double t_cross = t0 + f * model.body_dt_s;
      const double x_cross = previous_x[p] + f * (xs[p] - previous_x[p]);
      if (!out.touched || t_cross < out.first_contact_time_s) {
        out.first_contact_time_s = t_cross;
        out.first_contact_x_m = x_cross;
      }
      out.touched = true;
      out.distance_m = std::min(out.distance_m, x_cross);
    }
    std::swap(previous_x, xs);
    std::swap(previous_y, ys);
  }
  if (out.error.empty()) {
    out.ok = true;
    if (integrator.evaluate(state) && options.trace)
      record_sample(model, state.t_s, state.q, state, *options.trace);
  }
  if (!out.touched) out.distance_m = 0;
  out.effort = monitor.effort(state);
  out.peak_joint_load_N = monitor.peak_joint_load_N();
  out.max_joint_separation_m = monitor.max_joint_separation_m();
  return out;
}

void record_sample(const BodyModel& model, double t_s, const std::vector<double>& q,
                   const BodyState& derived, FlightTrace& trace) {
  trace.time_s.push_back(t_s);
  trace.q.push_back(q);
  trace.joint_angle_rad.push_back(derived.joint_angle_rad);
  trace.com_m.push_back(centre_of_mass(model, q));
  trace.activation.push_back(derived.muscle_activation);
  trace.muscle_force_N.push_back(derived.muscle_force_N);
  trace.reaction_N.push_back(derived.reaction_N);
  std::vector<double> axial(model.joints.size());
  for (std::size_t j = 0; j < model.joints.size(); ++j)
    axial[j] = axial_joint_force(model, q, derived.reaction_N, j);
  trace.axial_N.push_back(std::move(axial));
}

StepMonitor::StepMonitor(const BodyModel& model, FlightTrace* trace, const Deadline* deadline,
                         std::uint64_t deadline_every)
    : model_(model),
      trace_(trace),
      deadline_(deadline),
      deadline_every_(std::max<std::uint64_t>(1, deadline_every)),
      trace_every_(std::max<std::uint64_t>(
          1, static_cast<std::uint64_t>(std::llround(model.trace_interval_s / model.body_dt_s)))),
      loaded_(load_joints(model)),
      peaks_(loaded_.size(), MovingPeak(model.joint_load_filter_steps())),
      control_end_step_(
          static_cast<std::uint64_t>(std::llround(model.control_duration_s / model.body_dt_s))),
      rest_hold_steps_(static_cast<std::uint64_t>(std::llround(kRestHold_s / model.body_dt_s))) {}

double StepMonitor::effort(const BodyState& final_state) const {
  const double integral = effort_captured_ ? effort_integral_at_end_ : final_state.effort_integral;
  return integral / model_.control_duration_s;
}

std::string StepMonitor::after_step(std::uint64_t step, double t0_s,
                                    const std::vector<double>& q_start, const BodyState& state,
                                    const BodyIntegrator& integrator, bool touched) {
  if (trace_ && step % trace_every_ == 0) record_sample(model_, t0_s, q_start, state, *trace_);
  if (deadline_ && step % deadline_every_ == 0 && deadline_->passed())
    return deadline_->reason(t0_s);
  if (step + 1 == control_end_step_) {
    effort_captured_ = true;
    effort_integral_at_end_ = state.effort_integral;
  }
  if (touched && step + 1 >= control_end_step_ && model_.rest_speed_mps > 0) {
    double fastest = 0;
    for (std::size_t s = 0; s < model_.segments.size(); ++s)
      fastest = std::max(fastest, std::hypot(state.v[3 * s], state.v[3 * s + 1]));
    rest_steps_ = fastest < model_.rest_speed_mps ? rest_steps_ + 1 : 0;
  }
  if (touched) {
    for (std::size_t k = 0; k < loaded_.size(); ++k) {
      peaks_[k].add(axial_joint_force(model_, q_start, state.reaction_N,
                                      static_cast<std::size_t>(loaded_[k])));
      peak_ = std::max(peak_, peaks_[k].peak());
    }
  }
  if (!all_finite(state.q) || !all_finite(state.v)) {
    return "the body state is not finite at t = " + std::to_string(state.t_s) + " s";
  }
  const double separation = integrator.max_separation(state);
  max_separation_ = std::max(max_separation_, separation);
  char why[256];
  if (separation > model_.max_joint_separation_m) {
    // The numbers in full precision (a tolerance of 1e-6 m would print as 0.000000 otherwise).
    std::snprintf(why, sizeof why,
                  "joint constraint drift of %.3g m at t = %.4f s exceeds "
                  "simulation.max_joint_separation_m = %g m",
                  separation, state.t_s, model_.max_joint_separation_m);
    return why;
  }
  // A joint far past its range: the controls asked for what no body does.
  for (const Joint& joint : model_.joints) {
    const double theta = state.q[3 * joint.child + 2] -
                         (joint.parent == kWorld ? 0.0 : state.q[3 * joint.parent + 2]);
    const double past = std::max(theta - joint.max_rad, joint.min_rad - theta);
    if (past <= model_.max_joint_overrange_rad) continue;
    constexpr double kDeg = 180.0 / std::numbers::pi;
    std::snprintf(why, sizeof why,
                  "the %s at %.1f deg is %.1f deg past its range [%g, %g] deg at t = %.4f s, more "
                  "than simulation.max_joint_overrange_deg = %g: no body bends that far",
                  joint.name.c_str(), theta * kDeg, past * kDeg, joint.min_rad * kDeg,
                  joint.max_rad * kDeg, state.t_s, model_.max_joint_overrange_rad * kDeg);
    return why;
  }
  return {};
}

}  // namespace longjump::sim
