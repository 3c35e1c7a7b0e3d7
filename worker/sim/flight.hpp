// One evaluation of the body from take-off: fourth-order Runge-Kutta on the constrained
// multibody system driven by the muscles (paper Fig. 2), with the objectives of docs/design.md §1
// computed on the way. The sand is not here: this is the flight, and a body point "lands" where
// it first crosses the sand surface y = 0.
//
// Must never: do I/O, allocate inside the step loop, or throw on a diverging state (that is a
// FAILED outcome with a reason).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "worker/sim/activation_spline.hpp"
#include "worker/sim/body_model.hpp"
#include "worker/sim/body_state.hpp"
#include "worker/sim/deadline.hpp"
#include "worker/sim/moving_peak.hpp"
#include "worker/sim/multibody.hpp"
#include "worker/sim/outcome.hpp"

namespace longjump::sim {

/// The excitation of every muscle over time: one spline per muscle.
struct Controls {
  std::vector<ActivationSpline> splines;
};

/// Genes in [0, 1], muscle-major (muscle i, control point k at i * points + k), as decoded from
/// the genome. Throws std::invalid_argument on a wrong count.
Controls controls_from_genes(const BodyModel& model, std::span<const double> genes);
/// Every muscle at the same constant excitation (`simulate --zero`, `--constant A`).
Controls constant_controls(const BodyModel& model, double excitation);

/// Time series recorded on request (simulate); empty vectors cost nothing.
struct FlightTrace {
  std::vector<double> time_s;
  std::vector<std::vector<double>> q;                // per sample: 3 per segment
  std::vector<std::vector<double>> joint_angle_rad;  // per sample: per joint
  std::vector<Vec2> com_m;
  std::vector<std::vector<double>> activation;      // per sample: per muscle
  std::vector<std::vector<double>> muscle_force_N;  // per sample: per muscle
  std::vector<std::vector<double>> reaction_N;      // per sample: 2 per joint (on the parent)
  std::vector<std::vector<double>> axial_N;         // per sample: per joint, compressive > 0
};

struct FlightOptions {
  bool baumgarte = true;               // off only in tests that show the drift
  FlightTrace* trace = nullptr;        // record a trace every model.trace_interval_s
  const Deadline* deadline = nullptr;  // the evaluation's wall-clock limit, if any
};

/// The axial (compressive positive) force of joint j along its axial segment's long axis, from the
/// reaction lambda_j (force on the parent).
double axial_joint_force(const BodyModel& model, const std::vector<double>& q,
                         const std::vector<double>& reaction_N, std::size_t joint);

/// Integrates state by one RK4 step; the `*_` fields of the state describe the step's start.
class BodyIntegrator {
 public:
  BodyIntegrator(const BodyModel& model, const Controls& controls, bool baumgarte);
  /// Returns false when the constraint system became singular.
  bool step(BodyState& state, double dt_s);
  /// Fills the derived fields of `state` (angles, torques, forces, reactions) at its time.
  bool evaluate(BodyState& state);
  /// Generalised forces (3 per segment) added to every derivative evaluation until changed, e.g.
  /// the sand's push on the body over one coupled step; nullptr for none. Not owned.
  void set_external(const std::vector<double>* generalised_forces) {
    external_ = generalised_forces;
  }
  /// The largest joint separation of the state (constraint drift).
  double max_separation(const BodyState& state) const {
    return solver_.max_separation(state.q.data());
  }

 private:
  bool derivative(double t_s, const std::vector<double>& y, std::vector<double>& dy,
                  BodyState* record);
  void pack(const BodyState& s, std::vector<double>& y) const;
  void unpack(const std::vector<double>& y, BodyState& s) const;

  const BodyModel& model_;
  const Controls& controls_;
  bool baumgarte_;
  ConstraintSolver solver_;
  const std::vector<double>* external_ = nullptr;
  std::size_t n_;   // dof
  std::size_t na_;  // muscles with activation dynamics, else 0
  std::vector<double> y_, k1_, k2_, k3_, k4_, tmp_;
  std::vector<double> applied_, qdd_, lambda_, theta_, theta_dot_, theta_rest_, activation_;
};

Outcome simulate_flight(const BodyModel& model, const Controls& controls,
                        const FlightOptions& options);

/// What every evaluation loop does after a body step, whatever touches the body: the trace
/// sample, the J3 filter after the first contact, and the divergence checks. Shared by the
/// flight and the landing.
class StepMonitor {
 public:
  /// `deadline_every`: body steps between two readings of the deadline's clock (a landing's step,
  /// up to 10 000 sand steps, reads it at every one).
  StepMonitor(const BodyModel& model, FlightTrace* trace, const Deadline* deadline = nullptr,
              std::uint64_t deadline_every = Deadline::kCheckEvery);
  /// After integrator.step(state): `q_start` is the state's positions at the step's start, which
  /// its derived fields (reactions, forces) describe. Returns a reason if the state diverged, or
  /// if the deadline has passed (read every `deadline_every` steps).
  std::string after_step(std::uint64_t step, double t0_s, const std::vector<double>& q_start,
                         const BodyState& state, const BodyIntegrator& integrator, bool touched);
  double peak_joint_load_N() const { return peak_; }
  double max_joint_separation_m() const { return max_separation_; }
  /// J2: the effort integral over the control span [0, control_duration_s], over its length
  /// (the integral so far if the evaluation ended before it).
  double effort(const BodyState& final_state) const;
  /// True once, after the first contact and the last control knot, every segment's centre of
  /// mass has moved slower than rest_speed_mps for kRestHold_s: the landing is over.
  bool at_rest() const { return rest_steps_ >= rest_hold_steps_; }
  static constexpr double kRestHold_s = 0.1;

 private:
  const BodyModel& model_;
  FlightTrace* trace_;
  const Deadline* deadline_;
  std::uint64_t deadline_every_;
  std::uint64_t trace_every_;
  std::vector<int> loaded_;  // hip, knee, ankle
  std::vector<MovingPeak> peaks_;
  double peak_ = 0;
  double max_separation_ = 0;
  std::uint64_t control_end_step_;  // steps in the control span
  bool effort_captured_ = false;
  double effort_integral_at_end_ = 0;
  std::uint64_t rest_steps_ = 0, rest_hold_steps_;
};

/// Appends one sample of the body (positions q at t_s, derived fields from `derived`).
void record_sample(const BodyModel& model, double t_s, const std::vector<double>& q,
                   const BodyState& derived, FlightTrace& trace);

}  // namespace longjump::sim
