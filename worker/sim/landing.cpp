#include "worker/sim/landing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include "worker/sim/body_capsules.hpp"

namespace longjump::sim {

Outcome simulate_landing(const BodyModel& body, const SandModel& sand, const Controls& controls,
                         LandingTrace* trace, bool profile, const Deadline* deadline) {
  using Clock = std::chrono::steady_clock;
  Outcome out;
  BodyState state = takeoff_state(body);
  BodyIntegrator integrator(body, controls, true);
  const std::size_t n_seg = body.segments.size();
  // The deadline is read at every body step: each holds n_sub sand steps, and a config may make
  // one take seconds.
  StepMonitor monitor(body, trace ? &trace->body : nullptr, deadline, 1);
  std::vector<double> external(body.dof(), 0.0);
  std::vector<double> q_start(body.dof()), v_start(body.dof());
  std::vector<dem::KinematicCapsule> capsules(n_seg);
  // The body's capsules where they are now (tau 0 from q, v).
  const auto place = [&](const std::vector<double>& q, const std::vector<double>& v) {
    for (std::size_t s = 0; s < n_seg; ++s)
      capsules[s] = capsule_at(body, sand, s, q.data(), v.data(), 0);
  };
  std::optional<SandPit> pit;
  out.distance_m = std::numeric_limits<double>::infinity();

  const double dt_body = body.body_dt_s;
  const auto n_sub = static_cast<std::size_t>(std::max(1.0, std::ceil(dt_body / sand.dt_s)));
  const double dt_sand = dt_body / static_cast<double>(n_sub);
  const auto total_steps = static_cast<std::uint64_t>(std::llround(body.duration_s / dt_body));
  double next_frame_s = 0;

  for (std::uint64_t step = 0; step < total_steps; ++step) {
    const double t0 = state.t_s;
    std::copy(state.q.begin(), state.q.end(), q_start.begin());
    std::copy(state.v.begin(), state.v.end(), v_start.begin());

    // The pit decides when and where its sand is laid, once a body point nears it.
    if (!pit && t0 > 0) {
      place(q_start, v_start);
      if (const std::optional<double> rear = SandPit::lay_rear_x(sand, capsules)) {
        pit.emplace(sand, *rear);
        if (profile) pit->world().enable_profiling();
        out.coupled_from_s = t0;
        out.particles = pit->world().particles().size();
      }
    }

    // Body and sand step together: the capsules move rigidly with the step-start velocities
    // through the sand steps; their reaction, averaged over the force evaluations, acts on the
    // body during its step.
    std::fill(external.begin(), external.end(), 0.0);
    if (pit) {
      dem::DemWorld& world = pit->world();
      // The disks start the step where the body is at its start: forces left stale by the pit's
      // laying or the window's move are evaluated against the capsules there (tau 0, where
      // `capsules` holds them now: placed after the last body step, or as the pit was laid), not
      // those of the first sand step's end, and that evaluation is not one of the step's n_sub.
      world.set_capsules(capsules);
      world.refresh_forces(dt_sand);
      world.reset_capsule_reactions();
      for (std::size_t k = 0; k < n_sub; ++k) {
        const double tau = static_cast<double>(k + 1) * dt_sand;
        for (std::size_t s = 0; s < n_seg; ++s)
          capsules[s] = capsule_at(body, sand, s, q_start.data(), v_start.data(), tau);
        world.set_capsules(capsules);
        world.step(dt_sand);
        if (out.touched) continue;
        for (const dem::CapsuleReaction& r : world.capsule_reactions()) {
          if (r.contacts == 0 || !std::isfinite(r.min_contact_x_m)) continue;  // no mark yet
          out.first_contact_time_s = t0 + tau;
          out.first_contact_x_m = r.min_contact_x_m;
          out.touched = true;
          break;
        }
      }
      out.sand_steps += n_sub;
      out.particle_steps += n_sub * world.particles().size();
      const auto evaluations =
          static_cast<double>(std::max<std::size_t>(1, world.capsule_evaluations()));
      for (std::size_t s = 0; s < n_seg; ++s) {
        const dem::CapsuleReaction& r = world.capsule_reactions()[s];
        if (r.contacts == 0) continue;
        out.contacts += r.contacts;
        external[3 * s] = r.fx_N / evaluations;
        external[3 * s + 1] = r.fy_N / evaluations;
        external[3 * s + 2] = r.torque_Nm / evaluations;
        out.distance_m = std::min(out.distance_m, r.min_contact_x_m);
      }
      integrator.set_external(&external);
    }
    const auto body_started = profile ? Clock::now() : Clock::time_point{};
    const bool stepped = integrator.step(state, dt_body);
    if (profile) out.body_s += std::chrono::duration<double>(Clock::now() - body_started).count();
    if (!stepped) {
      out.error = "the constraint system became singular at t = " + std::to_string(t0) + " s";
      break;
    }
    integrator.set_external(nullptr);
    ++out.steps;
    if (trace && pit && t0 >= next_frame_s) {
      trace->frames.push_back(pit->snapshot(t0));
      next_frame_s = t0 + trace->frame_interval_s;
    }
    out.error = monitor.after_step(step, t0, q_start, state, integrator, out.touched);
    if (!out.error.empty()) break;
    place(state.q, state.v);
    // Into the runway, short of the pit: the jump is void, not a landing. Before the pit is laid
    // the body can be below the board's level only there; once it is, a part that comes down
    // behind the pit's start, after the landing began in front of it, touches the runway too (a
    // foul by the rules), not sand. The take-off toe leaves the board in the first 0.1 s.
    if (state.t_s > 0.1 && SandPit::touches_the_runway(sand, capsules, pit.has_value())) {
      out.error = "the body came down short of the pit (sand.pit_start_m = " +
                  std::to_string(sand.pit_start_m) + " m)";
      break;
    }
    if (!pit) continue;
    pit->follow(capsules, state.t_s);
    if (monitor.at_rest()) break;  // the landing is over: nothing more will change
    if (std::string why = pit->escaped(); !why.empty()) {
      out.error = why + " at t = " + std::to_string(state.t_s) + " s";
      break;
    }
    if (std::string why = pit->behind_window(capsules); !why.empty()) {
      out.error = why + " at t = " + std::to_string(state.t_s) + " s";
      break;
    }
  }
  if (pit) {
    out.columns_moved = pit->columns_moved();
    out.contacts += pit->world().contact_evaluations();
    out.sand = pit->world().timings();
    if (trace) {
      trace->marks = pit->marks();
      trace->frames.push_back(pit->snapshot(state.t_s));
    }
  }
  finish_landing(out, monitor, state);
  return out;
}

void finish_landing(Outcome& out, const StepMonitor& monitor, const BodyState& final_state) {
  if (out.error.empty() && !out.touched) {
    out.error = "the body never touched the sand within simulation.duration_s";
  }
  out.ok = out.error.empty();
  out.peak_joint_load_N = monitor.peak_joint_load_N();
  out.max_joint_separation_m = monitor.max_joint_separation_m();
  if (!out.touched) out.distance_m = 0;
  out.effort = monitor.effort(final_state);
  out.at_rest = out.touched && monitor.at_rest();
  out.end_time_s = final_state.t_s;
}

}  // namespace longjump::sim
