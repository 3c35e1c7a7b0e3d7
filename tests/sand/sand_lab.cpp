#include "tests/sand/sand_lab.hpp"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "worker/model_config.hpp"

namespace longjump::sim::lab {
namespace {

// Capsule k's reaction in the last step, averaged over its force evaluations (a step evaluates
// twice after the world changed).
dem::CapsuleReaction mean_reaction(const dem::DemWorld& world, std::size_t k) {
  dem::CapsuleReaction r = world.capsule_reactions()[k];
  const auto n = static_cast<double>(std::max<std::size_t>(1, world.capsule_evaluations()));
  r.fx_N /= n;
  r.fy_N /= n;
  r.torque_Nm /= n;
  return r;
}

double particle_density(const SandModel& model) {
  const auto& p = model.block.particles;
  return p.mass[0] / (std::numbers::pi * p.radius[0] * p.radius[0] * model.body.slab_depth_m);
}

// The mean drag (-fx) and lift (fy) of the samples from `from_s` on.
Drag mean_drag(const std::vector<Sample>& samples, double from_s) {
  Drag out;
  int n = 0;
  for (const Sample& s : samples) {
    if (s.t_s < from_s) continue;
    out.drag_N -= s.fx_N;
    out.lift_N += s.fy_N;
    ++n;
  }
  out.drag_N /= n;
  out.lift_N /= n;
  return out;
}

}  // namespace

SandModel sand_model(const std::string& overrides) {
  RunConfig c = load_preset("paper-case1");
  if (!overrides.empty()) {
    RunConfig extra;
    if (!google::protobuf::TextFormat::ParseFromString(overrides, &extra))
      throw std::invalid_argument("sand_lab: cannot parse overrides: " + overrides);
    c.MergeFrom(extra);
  }
  c.mutable_sand()->set_mode(v1::FULL);
  return build_sand_model(make_effective(c));
}

dem::DemWorld block_world(const SandModel& model, double length_m) {
  const double L =
      length_m > 0 ? std::min(length_m, model.block_length_m()) : model.block_length_m();
  const double D = model.depth_m();
  std::vector<dem::Wall> walls = {{0, -D, 0, 1}, {0, 0, 1, 0}, {L, 0, -1, 0}};
  const dem::Particles& all = model.block.particles;
  dem::Particles kept;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all.x[i] + all.radius[i] <= L) kept.add(all.x[i], all.y[i], all.radius[i], all.mass[i]);
  }
  return dem::DemWorld(model.contact, model.gravity_mps2, std::move(walls), std::move(kept));
}

double packing_fraction(const SandModel& model) {
  const double margin = 0.05;
  return dem::packing_fraction(model.block.particles, margin, model.block_length_m() - margin,
                               -model.depth_m() + margin, -margin);
}

double bulk_density_kg_m3(const SandModel& model) {
  return particle_density(model) * packing_fraction(model);
}

dem::KinematicCapsule motion_of(const CapsuleShape& shape, const RigidState& s) {
  const double hx = 0.5 * shape.length_m * std::cos(s.angle);
  const double hy = 0.5 * shape.length_m * std::sin(s.angle);
  return {s.x - hx, s.y - hy, s.x + hx, s.y + hy, shape.radius_m,         s.x, s.y,
          s.vx,     s.vy,     s.omega,  1.0,      shape.footprint_width_m};
}

std::vector<Sample> run_intruder(const SandModel& model, dem::DemWorld& world,
                                 const CapsuleShape& shape, RigidState s, double duration_s,
                                 double sample_every_s,
                                 const std::function<RigidState(double)>& kinematic, double mass_kg,
                                 double inertia_kg_m2, double force_scale) {
  const double dt = model.dt_s;
  world.set_capsule_law(model.body.law);
  const auto steps = static_cast<std::size_t>(std::llround(duration_s / dt));
  const auto every = std::max<std::size_t>(1, static_cast<std::size_t>(sample_every_s / dt));
  std::vector<Sample> out;
  double sum_fx = 0, sum_fy = 0;
  std::size_t sum_n = 0, contacts = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k + 1) * dt;
    if (kinematic) s = kinematic(t);
    const dem::KinematicCapsule m = motion_of(shape, s);
    world.set_capsules({&m, 1});
    world.reset_capsule_reactions();
    world.step(dt);
    const dem::CapsuleReaction push = mean_reaction(world, 0);
    const double fx = force_scale * push.fx_N, fy = force_scale * push.fy_N;
    if (!kinematic) {
      s.vx += dt * fx / mass_kg;
      s.vy += dt * (fy / mass_kg - model.gravity_mps2);
      if (inertia_kg_m2 > 0) s.omega += dt * force_scale * push.torque_Nm / inertia_kg_m2;
      s.x += dt * s.vx;
      s.y += dt * s.vy;
      s.angle += dt * s.omega;
    }
    sum_fx += fx;
    sum_fy += fy;
    contacts = std::max(contacts, push.contacts);
    ++sum_n;
    if ((k + 1) % every == 0) {
      const auto n = static_cast<double>(sum_n);
      out.push_back({t, s, sum_fx / n, sum_fy / n, contacts});
      sum_fx = sum_fy = 0;
      sum_n = contacts = 0;
    }
  }
  return out;
}

Biaxial biaxial(const SandModel& model, double x0, double width, double sigma3, double axial_strain,
                double strain_rate) {
  const double depth = model.body.slab_depth_m;
  double L = x0, R = x0 + width, B = -model.depth_m() + 0.01, T = 0.0;  // platen faces
  dem::Particles sample;
  const auto& bp = model.block.particles;
  for (std::size_t i = 0; i < bp.size(); ++i) {
    if (bp.x[i] - bp.radius[i] > L && bp.x[i] + bp.radius[i] < R && bp.y[i] - bp.radius[i] > B &&
        bp.y[i] + bp.radius[i] < T)
      sample.add(bp.x[i], bp.y[i], bp.radius[i], bp.mass[i]);
  }
  Biaxial out;
  out.disks = sample.size();
  dem::DemWorld world(model.contact, 0.0, {}, std::move(sample));
  dem::CapsuleContactLaw platen = model.body.law;
  platen.friction = 0;  // frictionless platens: principal stresses along the axes
  world.set_capsule_law(platen);
  const double pr = 0.05, reach = 0.2;
  const double dt = model.dt_s;
  // Servo: a platen moves out at gain x (its stress - the target), at most 0.1 m/s. The gain
  // closes a 5 kPa error at 5 cm/s: the sample's stiffness (k_n / slab depth ~ 5e7 Pa) makes
  // that a few hundred steps, well damped.
  constexpr double kGain_m_per_s_Pa = 1e-5, kMaxSpeed = 0.1;
  const double consolidation_s = 0.5;
  const double total_s = consolidation_s + axial_strain / strain_rate;
  const auto steps = static_cast<std::size_t>(total_s / dt);
  double H0 = T - B;
  // The stress ratio averaged over bins of 0.5 % of axial strain.
  const double bin = 0.005;
  double bin_sum = 0, bin_end = bin;
  std::size_t bin_n = 0;
  std::vector<double> ratios;
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const auto platen_at = [&](double ax, double ay, double bx, double by) {
      return dem::KinematicCapsule{ax, ay, bx, by, pr, 0.5 * (ax + bx), 0.5 * (ay + by), 0, 0, 0};
    };
    const std::array<dem::KinematicCapsule, 4> platens = {
        platen_at(L - pr, B - reach, L - pr, T + reach),
        platen_at(R + pr, B - reach, R + pr, T + reach),
        platen_at(L - reach, B - pr, R + reach, B - pr),
        platen_at(L - reach, T + pr, R + reach, T + pr)};
    world.set_capsules(platens);
    world.reset_capsule_reactions();
    world.step(dt);
    const dem::CapsuleReaction left = mean_reaction(world, 0), right = mean_reaction(world, 1);
    const dem::CapsuleReaction bottom = mean_reaction(world, 2), top = mean_reaction(world, 3);
    const double H = T - B, W = R - L;
    const double s_lat = 0.5 * (-left.fx_N + right.fx_N) / (H * depth);
    const double s_ax = 0.5 * (-bottom.fy_N + top.fy_N) / (W * depth);
    const double v_lat = std::clamp(kGain_m_per_s_Pa * (s_lat - sigma3), -kMaxSpeed, kMaxSpeed);
    L -= v_lat * dt;
    R += v_lat * dt;
    if (t < consolidation_s) {
      const double v_ax = std::clamp(kGain_m_per_s_Pa * (s_ax - sigma3), -kMaxSpeed, kMaxSpeed);
      B -= v_ax * dt;
      T += v_ax * dt;
      H0 = T - B;
      continue;
    }
    T -= 0.5 * strain_rate * H0 * dt;
    B += 0.5 * strain_rate * H0 * dt;
    const double strain = (H0 - (T - B)) / H0;
    if (s_ax + s_lat > 0) {
      bin_sum += (s_ax - s_lat) / (s_ax + s_lat);
      ++bin_n;
    }
    if (strain >= bin_end) {
      ratios.push_back(bin_n > 0 ? bin_sum / static_cast<double>(bin_n) : 0.0);
      bin_sum = 0;
      bin_n = 0;
      bin_end += bin;
    }
  }
  constexpr double kDeg = 180.0 / std::numbers::pi;
  double peak = 0, tail = 0;
  const std::size_t last = std::min<std::size_t>(4, ratios.size());
  for (std::size_t k = 1; k < ratios.size(); ++k) peak = std::max(peak, ratios[k]);
  for (std::size_t k = ratios.size() - last; k < ratios.size(); ++k)
    tail += ratios[k] / static_cast<double>(last);
  out.peak_friction_angle_deg = std::asin(std::clamp(peak, -1.0, 1.0)) * kDeg;
  out.final_friction_angle_deg = std::asin(std::clamp(tail, -1.0, 1.0)) * kDeg;
  return out;
}

std::vector<BearingPoint> bearing(const SandModel& model, double length_m, double speed_mps,
                                  double max_depth_m) {
  constexpr double kRadius = 0.02;
  dem::DemWorld world = block_world(model, 2.4);
  const CapsuleShape plate{length_m, kRadius};
  const double x = 1.2, start_y = kRadius + 0.002;
  const double duration = (max_depth_m + 0.002) / speed_mps;
  const std::vector<Sample> samples = run_intruder(
      model, world, plate, {}, duration, 0.005 / speed_mps,
      [&](double t) { return RigidState{x, start_y - speed_mps * t, 0, 0, -speed_mps, 0}; }, 0, 0,
      model.body.width_scale);
  const double footprint_m2 =
      (length_m + 2 * kRadius) * model.body.width_scale * model.body.slab_depth_m;
  std::vector<BearingPoint> out;
  for (const Sample& s : samples) {
    const double depth = -(s.state.y - kRadius);
    if (depth > 0) out.push_back({depth, s.fy_N / footprint_m2});
  }
  return out;
}

double plate_intrusion_pressure_Pa(const SandModel& model, double x_m, double speed_mps) {
  constexpr double kRadius = 0.02, kLength = 0.6, kFrom = 0.02, kTo = 0.06;
  dem::DemWorld world = block_world(model);
  const double start_y = kRadius + 0.002;
  const std::vector<Sample> samples = run_intruder(
      model, world, {kLength, kRadius}, {}, (kTo + 0.002) / speed_mps, 0.002 / speed_mps,
      [&](double t) { return RigidState{x_m, start_y - speed_mps * t, 0, 0, -speed_mps, 0}; }, 0, 0,
      model.body.width_scale);
  const double footprint_m2 =
      (kLength + 2 * kRadius) * model.body.width_scale * model.body.slab_depth_m;
  double sum = 0;
  int n = 0;
  for (const Sample& s : samples) {
    const double depth = -(s.state.y - kRadius);
    if (depth >= kFrom && depth <= kTo) {
      sum += s.fy_N / footprint_m2;
      ++n;
    }
  }
  return n > 0 ? sum / n : 0.0;
}

Impact impact(const SandModel& model, double radius_m, double density_ratio, double height_m,
              double x_m) {
  dem::DemWorld world = block_world(model);
  Impact out;
  out.mass_kg = density_ratio * particle_density(model) * std::numbers::pi * radius_m * radius_m *
                model.body.slab_depth_m;
  const double gap = 0.0005;
  const RigidState start{x_m, radius_m + gap, 0, 0, -std::sqrt(2 * model.gravity_mps2 * height_m),
                         0};
  out.samples = run_intruder(model, world, {0.0, radius_m}, start, 0.4, 0.001, {}, out.mass_kg,
                             0.5 * out.mass_kg * radius_m * radius_m, 1.0);
  out.depth_m = -(out.samples.back().state.y - radius_m);
  return out;
}

Drag plate_drag(const SandModel& model, double speed_mps, double depth_m, double distance_m,
                double x0_m) {
  constexpr double kRadius = 0.01, kAbove = 0.1, kLower_mps = 0.2;
  dem::DemWorld world = block_world(model, x0_m + distance_m + 0.7);
  // The heap: the highest disk top within 0.5 m ahead of where the plate stops, at the end,
  // above the highest there before it came.
  const double front = x0_m + distance_m + kRadius;
  const auto top_ahead = [&] {
    double top = -model.depth_m();
    const dem::Particles& p = world.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.x[i] > front && p.x[i] < front + 0.5) top = std::max(top, p.y[i] + p.radius[i]);
    }
    return top;
  };
  const double surface = top_ahead();
  const double length = depth_m + kAbove - 2 * kRadius;
  const double y = -depth_m + kRadius + 0.5 * length;
  const double lowering = (depth_m + 0.005) / kLower_mps;
  const double duration = lowering + distance_m / speed_mps;
  constexpr double kUp = std::numbers::pi / 2;
  const std::vector<Sample> samples = run_intruder(
      model, world, {length, kRadius}, {}, duration, 0.02 * distance_m / speed_mps,
      [&](double t) {
        if (t < lowering)
          return RigidState{x0_m, y + depth_m + 0.005 - kLower_mps * t, kUp, 0, -kLower_mps, 0};
        return RigidState{x0_m + speed_mps * (t - lowering), y, kUp, speed_mps, 0, 0};
      },
      0, 0, model.body.width_scale);
  Drag out = mean_drag(samples, lowering + 0.5 * distance_m / speed_mps);
  out.heap_m = top_ahead() - surface;
  return out;
}

Drag capsule_drag(const SandModel& model, double speed_mps, double depth_m, double length_m,
                  double radius_m) {
  constexpr double kLower_mps = 0.3;
  dem::DemWorld world = block_world(model);
  const double x0 = 0.4 + 0.5 * length_m, y = radius_m - depth_m;
  const double distance = std::clamp(0.4 * speed_mps, 0.4, 1.6);
  const double lowering = (depth_m + 0.002) / kLower_mps;
  const double duration = lowering + distance / speed_mps;
  const std::vector<Sample> samples = run_intruder(
      model, world, {length_m, radius_m}, {}, duration, 0.02 * distance / speed_mps,
      [&](double t) {
        if (t < lowering)
          return RigidState{x0, radius_m + 0.002 - kLower_mps * t, 0, 0, -kLower_mps, 0};
        return RigidState{x0 + speed_mps * (t - lowering), y, 0, speed_mps, 0, 0};
      },
      0, 0, model.body.width_scale);
  return mean_drag(samples, lowering + distance / speed_mps / 3);
}

Sled trunk_sled(const SandModel& model, double vx, double vy, double x_m) {
  constexpr double kMass = 37.8, kInertia = 1.94, kRadius = 0.12, kLength = 0.55;
  dem::DemWorld world = block_world(model);
  const RigidState start{x_m, kRadius + 0.005, 0, vx, vy, 0};
  // As the landing sees a segment as wide as the body: its side's reaction corrected to that
  // footprint (sand.plane_strain_correction).
  const CapsuleShape trunk{kLength, kRadius, model.body.footprint_for(0)};
  const std::vector<Sample> samples = run_intruder(model, world, trunk, start, 1.5, 0.002, {},
                                                   kMass, kInertia, model.body.width_scale);
  Sled out;
  bool touched = false;
  for (const Sample& s : samples) {
    const double sink = -(s.state.y - kRadius);
    touched = touched || s.contacts > 0;
    out.max_sink_m = std::max(out.max_sink_m, sink);
    if (touched) out.rebound_mps = std::max(out.rebound_mps, s.state.vy);
    out.final_sink_m = sink;
    out.distance_m = s.state.x - x_m;
    if (touched && std::hypot(s.state.vx, s.state.vy) < 0.02) {
      out.stopped = true;
      break;
    }
  }
  return out;
}

}  // namespace longjump::sim::lab
