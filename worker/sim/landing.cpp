#include "worker/sim/landing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "worker/sim/capsule_push.hpp"

namespace longjump::sim {
namespace {

struct Capsule {
  double ax, ay, bx, by;  // axis end points
};

// The segment's axis end points after moving rigidly for tau with velocity v from q.
Capsule capsule_at(const Segment& s, const double* q, const double* v, double tau) {
  const double x = q[0] + v[0] * tau, y = q[1] + v[1] * tau;
  const double angle = s.rest_direction_rad + q[2] + v[2] * tau;
  const double c = std::cos(angle), sn = std::sin(angle);
  const double back = -s.com_from_proximal_m, front = s.length_m - s.com_from_proximal_m;
  return {x + back * c, y + back * sn, x + front * c, y + front * sn};
}

}  // namespace

LandingOutcome simulate_landing(const BodyModel& body, const SandModel& sand,
                                const Controls& controls, LandingTrace* trace, bool profile) {
  using Clock = std::chrono::steady_clock;
  LandingOutcome out;
  BodyState state = takeoff_state(body);
  BodyIntegrator integrator(body, controls, true);
  const std::size_t n_seg = body.segments.size();
  StepMonitor monitor(body, trace ? &trace->body : nullptr);
  std::vector<double> external(body.dof(), 0.0);
  std::vector<double> q_start(body.dof()), v_start(body.dof());
  std::optional<SandPit> pit;
  out.distance_m = std::numeric_limits<double>::infinity();

  const double dt_body = body.body_dt_s;
  const auto n_sub = static_cast<std::size_t>(std::max(1.0, std::ceil(dt_body / sand.dt_s)));
  const double dt_sand = dt_body / static_cast<double>(n_sub);
  const auto total_steps = static_cast<std::uint64_t>(std::llround(body.duration_s / dt_body));
  double next_frame_s = 0;
  double max_disk_radius = 0;
  for (const double r : sand.block.particles.radius) max_disk_radius = std::max(max_disk_radius, r);

  // The sand's push on the body during one coupled step, and the contact bookkeeping.
  double tau = 0;  // time since the body step's start, for the capsules' rigid motion
  double t0 = 0;
  std::size_t evaluations = 0;
  const auto push = [&](dem::Particles& p) {
    ++evaluations;
    for (std::size_t s = 0; s < n_seg; ++s) {
      const Segment& seg = body.segments[s];
      const double* qs = &q_start[3 * s];
      const double* vs = &v_start[3 * s];
      const Capsule cap = capsule_at(seg, qs, vs, tau);
      const CapsuleMotion motion{cap.ax,
                                 cap.ay,
                                 cap.bx,
                                 cap.by,
                                 seg.capsule_radius_m,
                                 qs[0] + vs[0] * tau,
                                 qs[1] + vs[1] * tau,
                                 vs[0],
                                 vs[1],
                                 vs[2]};
      const CapsulePush f = push_sand(pit->world(), p, sand.body, max_disk_radius, motion);
      if (f.contacts == 0) continue;
      out.contacts += f.contacts;
      const double scale = sand.body.scale_for(seg.contact_width_m);
      external[3 * s] += scale * f.fx_N;
      external[3 * s + 1] += scale * f.fy_N;
      external[3 * s + 2] += scale * f.torque_Nm;
      if (!out.touched_sand) {  // evaluations come in time order: the first is the earliest
        out.first_contact_time_s = t0 + tau;
        out.first_contact_x_m = f.min_contact_x_m;
        out.touched_sand = true;
      }
      out.distance_m = std::min(out.distance_m, f.min_contact_x_m);
    }
  };

  const std::function<void(dem::Particles&)> push_fn(push);  // built once, not per sand step

  for (std::uint64_t step = 0; step < total_steps; ++step) {
    t0 = state.t_s;
    std::copy(state.q.begin(), state.q.end(), q_start.begin());
    std::copy(state.v.begin(), state.v.end(), v_start.begin());

    // Lay the sand once a body point nears the surface over the pit.
    if (!pit) {
      double low_y = std::numeric_limits<double>::infinity(), low_x = 0;
      double body_rear = std::numeric_limits<double>::infinity();
      for (std::size_t s = 0; s < n_seg; ++s) {
        const Capsule cap = capsule_at(body.segments[s], &q_start[3 * s], &v_start[3 * s], 0);
        const double r = body.segments[s].capsule_radius_m;
        body_rear = std::min({body_rear, cap.ax - r, cap.bx - r});
        for (const auto& [x, y] : {std::pair{cap.ax, cap.ay}, std::pair{cap.bx, cap.by}}) {
          const double bottom = y - r;
          if (x > sand.pit_start_m - sand.coupling_margin_m && bottom < low_y) {
            low_y = bottom;
            low_x = x;
          }
        }
      }
      if (low_y < sand.coupling_margin_m && t0 > 0) {
        // A quarter of the window behind the first touch, and never in front of a body part
        // trailing behind it (an arm swung back lands too).
        const double rear =
            std::min(low_x - 0.25 * sand.block_length_m(), body_rear - sand.window_rear_margin_m);
        pit.emplace(sand, rear);
        if (profile) pit->world().enable_profiling();
        out.coupled_from_s = t0;
        out.particles = pit->world().particles().size();
      }
    }

    std::fill(external.begin(), external.end(), 0.0);
    if (pit) {
      evaluations = 0;
      for (std::size_t k = 0; k < n_sub; ++k) {
        tau = static_cast<double>(k + 1) * dt_sand;
        pit->world().step(dt_sand, push_fn);
      }
      out.sand_steps += n_sub;
      out.particle_steps += n_sub * pit->world().particles().size();
      for (double& f : external) f /= static_cast<double>(std::max<std::size_t>(1, evaluations));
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
    out.error = monitor.after_step(step, t0, q_start, state, integrator, out.touched_sand);
    if (!out.error.empty()) break;
    if (!pit) {
      // Over the runway, short of the pit: the jump is void, not a landing.
      bool short_landing = false;
      for (std::size_t s = 0; s < n_seg && !short_landing; ++s) {
        const Capsule cap = capsule_at(body.segments[s], &state.q[3 * s], &state.v[3 * s], 0);
        short_landing = std::min(cap.ay, cap.by) < 0 && state.t_s > 0.1;
      }
      if (short_landing) {
        out.error = "the body came down short of the pit (sand.pit_start_m = " +
                    std::to_string(sand.pit_start_m) + " m)";
        break;
      }
      continue;
    }
    double front = -std::numeric_limits<double>::infinity();
    double rear = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < n_seg; ++s) {
      const Capsule cap = capsule_at(body.segments[s], &state.q[3 * s], &state.v[3 * s], 0);
      const double r = body.segments[s].capsule_radius_m;
      front = std::max({front, cap.ax + r, cap.bx + r});
      rear = std::min({rear, cap.ax - r, cap.bx - r});
    }
    pit->follow(front, rear, state.t_s);
    if (monitor.at_rest()) break;  // the landing is over: nothing more will change
    if (std::string why = pit->escaped(); !why.empty()) {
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
  if (out.error.empty() && !out.touched_sand) {
    out.error = "the body never touched the sand within simulation.duration_s";
  }
  out.ok = out.error.empty();
  out.peak_joint_load_N = monitor.peak_joint_load_N();
  out.max_joint_separation_m = monitor.max_joint_separation_m();
  if (!out.touched_sand) out.distance_m = 0;
  out.effort = monitor.effort(state);
  return out;
}

}  // namespace longjump::sim
