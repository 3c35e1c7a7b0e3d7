#include "worker/sim/dem/dem_world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/number_text.hpp"
#include "worker/sim/dem/contact_law_lanes.hpp"

namespace longjump::sim::dem {

void check_field(bool ok, const std::string& field, double value, const std::string& allowed) {
  if (!ok) {
    throw std::invalid_argument(field + " = " + shortest_number_text(value) +
                                " is not allowed (allowed: " + allowed + ")");
  }
}

namespace {

// The rolling radius r* = r_i r_j / (r_i + r_j) of a pair; against a wall (r_j = 0), r_i.
inline double rolling_radius(double r_i, double r_j) {
  return r_j == 0 ? r_i : r_i * r_j / (r_i + r_j);
}

// The integration's loops, on arrays that cannot alias (each is its own vector), so that the
// compiler puts several disks in a register: the same operations on each, the same bits.
// Kick and drift, then a second half kick with the old forces: the dashpots and springs see a
// prediction of the end-of-step velocity rather than the half-step one, which would lag the
// damping by half a step and bias the restitution.
void kick_drift_kick(std::size_t n, double dt, double* __restrict x, double* __restrict y,
                     double* __restrict vx, double* __restrict vy, double* __restrict omega,
                     const double* __restrict fx, const double* __restrict fy,
                     const double* __restrict torque, const double* __restrict inv_mass,
                     const double* __restrict inv_inertia) {
  for (std::size_t i = 0; i < n; ++i) {
    const double half = 0.5 * dt * inv_mass[i];
    const double half_rot = 0.5 * dt * inv_inertia[i];
    vx[i] += half * fx[i];
    vy[i] += half * fy[i];
    omega[i] += half_rot * torque[i];
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
    vx[i] += half * fx[i];
    vy[i] += half * fy[i];
    omega[i] += half_rot * torque[i];
  }
}

// Corrects the prediction with the new forces: v_end = v_half + dt/2 a_new.
void correct_velocities(std::size_t n, double dt, double* __restrict vx, double* __restrict vy,
                        double* __restrict omega, const double* __restrict fx,
                        const double* __restrict fy, const double* __restrict torque,
                        const double* __restrict old_fx, const double* __restrict old_fy,
                        const double* __restrict old_torque, const double* __restrict inv_mass,
                        const double* __restrict inv_inertia) {
  for (std::size_t i = 0; i < n; ++i) {
    const double half = 0.5 * dt * inv_mass[i];
    vx[i] += half * (fx[i] - old_fx[i]);
    vy[i] += half * (fy[i] - old_fy[i]);
    omega[i] += 0.5 * dt * inv_inertia[i] * (torque[i] - old_torque[i]);
  }
}

}  // namespace

bool wall_gap(const Wall& wall, double x, double y, double reach, double& distance_m, double& dir_x,
              double& dir_y) {
  const double rx = x - wall.point_x, ry = y - wall.point_y;
  const double along = -rx * wall.normal_y + ry * wall.normal_x;
  if (along >= wall.from_m && along <= wall.to_m) {
    distance_m = rx * wall.normal_x + ry * wall.normal_y;
    dir_x = wall.normal_x;
    dir_y = wall.normal_y;
    return distance_m < reach;
  }
  const bool before = along < wall.from_m;
  if (!(before ? wall.corner_at_from : wall.corner_at_to)) return false;
  const double end = before ? wall.from_m : wall.to_m;
  const double dx = rx + end * wall.normal_y, dy = ry - end * wall.normal_x;  // centre - end
  const double d = std::sqrt(dx * dx + dy * dy);
  if (!(d < reach) || d == 0) return false;
  distance_m = d;
  dir_x = dx / d;
  dir_y = dy / d;
  return true;
}

LawConstants law_constants(const ContactParams& p) {
  LawConstants law;
  law.k_n = p.k_n_N_per_m;
  law.k_t_over_k_n = p.k_t_over_k_n;
  law.friction = p.friction;
  law.rolling_friction = p.rolling_friction;
  law.unloading_ratio = p.unloading_stiffness_ratio;
  law.zeta = p.damping_ratio();
  law.sqrt_kt_ratio = std::sqrt(p.k_t_over_k_n);
  law.plastic_fraction = 1.0 - 1.0 / p.unloading_stiffness_ratio;
  law.latching = p.unloading_stiffness_ratio != 1.0;
  return law;
}

void validate_contact_params(const ContactParams& p) {
  check_field(p.k_n_N_per_m > 0 && std::isfinite(p.k_n_N_per_m), "sand.normal_stiffness_N_per_m",
              p.k_n_N_per_m, "a finite number > 0");
  check_field(p.k_t_over_k_n > 0 && p.k_t_over_k_n <= 1, "sand.tangential_stiffness_ratio",
              p.k_t_over_k_n, "more than 0 and at most 1");
  check_field(p.restitution > 0 && p.restitution <= 1, "sand.restitution", p.restitution,
              "more than 0 and at most 1");
  check_field(p.friction >= 0 && std::isfinite(p.friction), "sand.friction", p.friction,
              "a finite number >= 0");
  check_field(p.rolling_friction >= 0 && std::isfinite(p.rolling_friction), "sand.rolling_friction",
              p.rolling_friction, "a finite number >= 0");
  check_field(p.unloading_stiffness_ratio >= 1 && std::isfinite(p.unloading_stiffness_ratio),
              "sand.unloading_stiffness_ratio", p.unloading_stiffness_ratio,
              "a finite number >= 1");
}

void Particles::add(double x_m, double y_m, double radius_m, double mass_kg) {
  x.push_back(x_m);
  y.push_back(y_m);
  vx.push_back(0);
  vy.push_back(0);
  omega.push_back(0);
  fx.push_back(0);
  fy.push_back(0);
  torque.push_back(0);
  radius.push_back(radius_m);
  mass.push_back(mass_kg);
  inertia.push_back(0.5 * mass_kg * radius_m * radius_m);
}

DemWorld::DemWorld(const ContactParams& params, double gravity_mps2, std::vector<Wall> walls,
                   Particles particles)
    : params_(params), gravity_(gravity_mps2), walls_(std::move(walls)), p_(std::move(particles)) {
  validate_contact_params(params_);
  law_ = law_constants(params_);
  inv_mass_.resize(p_.size());
  inv_inertia_.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) {
    inv_mass_[i] = 1.0 / p_.mass[i];
    inv_inertia_[i] = 1.0 / p_.inertia[i];
  }
  // Half the smallest radius: a rebuild every few tens of steps at sand speeds, and few
  // candidates that do not touch. (A quarter rebuilt twice as often: 8 % slower in a landing,
  // bench/RESULTS.md.)
  double min_r = std::numeric_limits<double>::infinity();
  for (const double r : p_.radius) min_r = std::min(min_r, r);
  skin_ = p_.size() > 0 ? 0.5 * min_r : 0.0;
  for (const double r : p_.radius) max_radius_ = std::max(max_radius_, r);
}

void DemWorld::set_capsule_law(const CapsuleContactLaw& law) {
  check_field(law.stiffness_N_per_m > 0 && std::isfinite(law.stiffness_N_per_m),
              "sand.body_stiffness_N_per_m", law.stiffness_N_per_m, "a finite number > 0");
  check_field(law.damping_ratio >= 0 && std::isfinite(law.damping_ratio),
              "the body contact's damping ratio (from sand.body_restitution)", law.damping_ratio,
              "a finite number >= 0");
  check_field(law.friction >= 0 && std::isfinite(law.friction), "sand.body_friction", law.friction,
              "a finite number >= 0");
  capsule_law_ = law;
}

void DemWorld::set_capsules(std::span<const KinematicCapsule> capsules) {
  // A capsule needs its law first: set_capsule_law (an unset law is NaN, worker/sim/unset.hpp).
  if (!capsules.empty() && std::isnan(capsule_law_.stiffness_N_per_m)) {
    throw std::logic_error("DemWorld: set_capsule_law before set_capsules");
  }
  if (capsules.size() != capsules_.size()) {
    reactions_.assign(capsules.size(), CapsuleReaction{});
    capsule_evaluations_ = 0;
  }
  capsules_.assign(capsules.begin(), capsules.end());  // no allocation once at its size
}

void DemWorld::reset_capsule_reactions() {
  std::fill(reactions_.begin(), reactions_.end(), CapsuleReaction{});
  capsule_evaluations_ = 0;
}

// Every disk touching a capsule (docs/model.md "Body contact"; the law in capsule_contact.hpp),
// visited through the grid of this evaluation in its fixed order, so the sums are reproducible.
void DemWorld::capsule_forces(double dt_s) {
  if (capsules_.empty()) return;
  ++capsule_evaluations_;
  for (std::size_t k = 0; k < capsules_.size(); ++k) {
    const KinematicCapsule& m = capsules_[k];
    // Sums over the contacts, split into the side's share (side_weight) and the caps': the side's
    // is scaled once its loaded length is known (plane_strain_factor).
    double fx_cap = 0, fy_cap = 0, torque_cap = 0, fx_side = 0, fy_side = 0, torque_side = 0;
    double min_x = std::numeric_limits<double>::infinity();
    const double axis_length = std::hypot(m.bx - m.ax, m.by - m.ay);
    const double ux = axis_length > 0 ? (m.bx - m.ax) / axis_length : 0.0;
    const double uy = axis_length > 0 ? (m.by - m.ay) / axis_length : 0.0;
    double side_from = 0, side_to = 0;  // extent along the axis of the side's contact points
    bool side_loaded = false;
    std::size_t touching = 0;
    const double reach = m.radius_m + max_radius_;
    for_each_near(
        std::min(m.ax, m.bx) - reach, std::min(m.ay, m.by) - reach, std::max(m.ax, m.bx) + reach,
        std::max(m.ay, m.by) + reach, [&](std::uint32_t i) {
          const CapsuleDiskContact c = capsule_disk_contact(m.ax, m.ay, m.bx, m.by, m.radius_m,
                                                            p_.x[i], p_.y[i], p_.radius[i]);
          if (!c.touching) return;
          const double nx = c.normal_x, ny = c.normal_y;
          // The contact point on the capsule's surface, and both bodies' velocities there.
          const double px = c.point_x + nx * m.radius_m;
          const double py = c.point_y + ny * m.radius_m;
          const double body_vx = m.vx - m.omega * (py - m.com_y);
          const double body_vy = m.vy + m.omega * (px - m.com_x);
          const double disk_vx = p_.vx[i] + p_.omega[i] * p_.radius[i] * ny;
          const double disk_vy = p_.vy[i] - p_.omega[i] * p_.radius[i] * nx;
          const double rel_x = disk_vx - body_vx, rel_y = disk_vy - body_vy;
          const double approach = -(rel_x * nx + rel_y * ny);
          const double critical = 2.0 * std::sqrt(p_.mass[i] * capsule_law_.stiffness_N_per_m);
          const double f_n = std::max(0.0, capsule_law_.stiffness_N_per_m * c.overlap_m +
                                               capsule_law_.damping_ratio * critical * approach);
          // Coulomb's friction, regularised to a viscous force below the slip at which it
          // reaches the cap. Its slope is the normal's critical damping, 2 sqrt(m k), where this
          // integrator allows, and m / (4 dt) where not: a step's friction changes the slip by
          // 3 f_t dt / m (the disk's translation and its spin), so past m / (3 dt) the slip
          // overshoots, and the force flipped between +mu f_n and -mu f_n at every step rather
          // than hold the disk (disks under 10.5 mm at the defaults; tests/unit/test_dem.cpp).
          const double slope_N_s_per_m = std::min(critical, p_.mass[i] / (4 * dt_s));
          const double tx = -ny, ty = nx;
          const double slip = rel_x * tx + rel_y * ty;
          const double f_t = -std::copysign(
              std::min(capsule_law_.friction * f_n, slope_N_s_per_m * std::abs(slip)), slip);
          const double fx = f_n * nx + f_t * tx, fy = f_n * ny + f_t * ty;
          p_.fx[i] += fx;
          p_.fy[i] += fy;
          p_.torque[i] -= p_.radius[i] * f_t;
          const double torque = -((px - m.com_x) * fy - (py - m.com_y) * fx);
          // Without a footprint width every contact counts as a cap's: the sums are the slab's.
          const double w =
              m.footprint_width_m > 0 ? side_weight(m.ax, m.ay, m.bx, m.by, nx, ny) : 0.0;
          fx_side -= w * fx;
          fy_side -= w * fy;
          torque_side += w * torque;
          fx_cap -= (1 - w) * fx;
          fy_cap -= (1 - w) * fy;
          torque_cap += (1 - w) * torque;
          if (w >= 0.5) {  // the normal within 45 degrees of the axis' normal: on the side
            const double s = (px - m.ax) * ux + (py - m.ay) * uy;
            side_from = side_loaded ? std::min(side_from, s) : s;
            side_to = side_loaded ? std::max(side_to, s) : s;
            side_loaded = true;
          }
          if (p_.y[i] < mark_height_m_) min_x = std::min(min_x, px);
          ++touching;
        });
    if (touching == 0) continue;
    CapsuleReaction& r = reactions_[k];
    const double side = plane_strain_factor(m.footprint_width_m, side_to - side_from);
    r.fx_N += m.reaction_scale * (fx_cap + side * fx_side);
    r.fy_N += m.reaction_scale * (fy_cap + side * fy_side);
    r.torque_Nm += m.reaction_scale * (torque_cap + side * torque_side);
    r.contacts += touching;
    r.min_contact_x_m = std::min(r.min_contact_x_m, min_x);
  }
}

bool DemWorld::moved_half_a_skin() const {
  const double limit = 0.25 * skin_ * skin_;  // (skin / 2)^2
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double dx = p_.x[i] - x_ref_[i], dy = p_.y[i] - y_ref_[i];
    if (dx * dx + dy * dy > limit) return true;
  }
  return false;
}

PairConstants DemWorld::pair_constants(std::uint32_t i, std::uint32_t j) const {
  // The same expressions the force loop once evaluated each step, so the forces are the same to
  // the bit. A wall (j >= count) has no mass and no radius: the pair's are i's.
  const bool wall = j >= p_.size();
  const double m_star = wall ? p_.mass[i] : p_.mass[i] * p_.mass[j] / (p_.mass[i] + p_.mass[j]);
  return {std::sqrt(m_star * params_.k_n_N_per_m),
          rolling_radius(p_.radius[i], wall ? 0.0 : p_.radius[j])};
}

void DemWorld::find_contacts() {
  const std::size_t n = p_.size();
  std::swap(previous_, contacts_);
  contacts_.clear();
  const bool latching = law_.latching;
  std::swap(previous_peak_overlap_m_, peak_overlap_m_);
  peak_overlap_m_.clear();
  pair_.clear();
  disk_pairs_.clear();
  wall_pairs_.clear();
  if (n == 0) return;
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x, max_r = 0;
  for (std::size_t i = 0; i < n; ++i) {
    min_x = std::min(min_x, p_.x[i]);
    max_x = std::max(max_x, p_.x[i]);
    min_y = std::min(min_y, p_.y[i]);
    max_y = std::max(max_y, p_.y[i]);
    max_r = std::max(max_r, p_.radius[i]);
  }
  // Cells of at least one diameter plus the skin: candidates are then within the 3 x 3 block. A
  // grid much larger than the particle count (scattered particles) is coarsened to bound memory.
  double cell = 2.0 * max_r + skin_;
  const double span_x = max_x - min_x, span_y = max_y - min_y;
  while ((span_x / cell + 1) * (span_y / cell + 1) > 4.0 * static_cast<double>(n) + 16) cell *= 2;
  const auto nx = static_cast<std::size_t>(span_x / cell) + 1;
  const auto ny = static_cast<std::size_t>(span_y / cell) + 1;
  grid_x0_ = min_x;
  grid_y0_ = min_y;
  cell_ = cell;
  nx_ = nx;
  ny_ = ny;
  cell_of_.resize(n);
  start_.assign(nx * ny + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto cx = static_cast<std::size_t>((p_.x[i] - min_x) / cell);
    const auto cy = static_cast<std::size_t>((p_.y[i] - min_y) / cell);
    cell_of_[i] = static_cast<std::uint32_t>(std::min(cy, ny - 1) * nx + std::min(cx, nx - 1));
    ++start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < nx * ny; ++c) start_[c + 1] += start_[c];
  sorted_.resize(n);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);

  std::size_t history = 0;  // merge cursor into previous_ (both sorted by (i, j))
  const auto add_contact = [&](std::uint32_t i, std::uint32_t j) {
    Contact c{i, j};
    while (history < previous_.size() &&
           (previous_[history].i < i || (previous_[history].i == i && previous_[history].j < j))) {
      ++history;
    }
    const bool kept =
        history < previous_.size() && previous_[history].i == i && previous_[history].j == j;
    if (kept) {
      c.tangential_spring_m = previous_[history].tangential_spring_m;
      c.rolling_rad = previous_[history].rolling_rad;
    }
    (j < n ? disk_pairs_ : wall_pairs_).push_back(static_cast<std::uint32_t>(contacts_.size()));
    contacts_.push_back(c);
    if (latching) peak_overlap_m_.push_back(kept ? previous_peak_overlap_m_[history] : 0.0);
    pair_.push_back(pair_constants(i, j));
  };

  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t c = cell_of_[i];
    const std::size_t cx = c % nx, cy = c / nx;
    // Candidates j > i from the 3 x 3 block, collected and then ordered by j.
    neighbours_.clear();
    for (std::size_t yy = cy == 0 ? 0 : cy - 1; yy <= std::min(cy + 1, ny - 1); ++yy) {
      for (std::size_t xx = cx == 0 ? 0 : cx - 1; xx <= std::min(cx + 1, nx - 1); ++xx) {
        const std::size_t cell_index = yy * nx + xx;
        for (std::uint32_t k = start_[cell_index]; k < start_[cell_index + 1]; ++k) {
          const std::uint32_t j = sorted_[k];
          if (j <= i || (inv_mass_[i] == 0 && inv_mass_[j] == 0)) continue;
          const double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i];
          const double reach = p_.radius[i] + p_.radius[j] + skin_;
          if (dx * dx + dy * dy < reach * reach) neighbours_.push_back(j);
        }
      }
    }
    std::sort(neighbours_.begin(), neighbours_.end());
    for (const std::uint32_t j : neighbours_) add_contact(static_cast<std::uint32_t>(i), j);
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      double dist = 0, dir_x = 0, dir_y = 0;
      if (wall_gap(walls_[w], p_.x[i], p_.y[i], p_.radius[i] + skin_, dist, dir_x, dir_y))
        add_contact(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(n + w));
    }
  }
  x_ref_ = p_.x;
  y_ref_ = p_.y;
  rebuild_ = false;
}

void DemWorld::remove(std::span<const std::uint32_t> indices) {
  const std::size_t n = p_.size();
  constexpr std::uint32_t kGone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> new_index(n);
  std::size_t kept = 0;
  for (std::size_t i = 0, r = 0; i < n; ++i) {
    if (r < indices.size() && indices[r] == i) {
      new_index[i] = kGone;
      ++r;
    } else {
      new_index[i] = static_cast<std::uint32_t>(kept++);
    }
  }
  const auto compact = [&](auto& v) {
    for (std::size_t i = 0; i < n; ++i)
      if (new_index[i] != kGone) v[new_index[i]] = v[i];
    v.resize(kept);
  };
  for (auto* v : {&p_.x, &p_.y, &p_.vx, &p_.vy, &p_.omega, &p_.fx, &p_.fy, &p_.torque, &p_.radius,
                  &p_.mass, &p_.inertia, &inv_mass_, &inv_inertia_}) {
    compact(*v);
  }
  // The contacts that remain, renumbered: the order by (i, j) survives, since the renumbering is
  // monotonic and walls (j >= count) stay after every disk.
  const bool latching = law_.latching;
  std::size_t out = 0;
  disk_pairs_.clear();
  wall_pairs_.clear();
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    Contact c = contacts_[k];
    const std::uint32_t i = new_index[c.i];
    const std::uint32_t j = c.j < n ? new_index[c.j] : static_cast<std::uint32_t>(kept + (c.j - n));
    if (i == kGone || j == kGone) continue;
    c.i = i;
    c.j = j;
    contacts_[out] = c;
    if (latching) peak_overlap_m_[out] = peak_overlap_m_[k];
    pair_[out] = pair_[k];  // the particles' masses and radii go with them
    (j < kept ? disk_pairs_ : wall_pairs_).push_back(static_cast<std::uint32_t>(out));
    ++out;
  }
  contacts_.resize(out);
  if (latching) peak_overlap_m_.resize(out);
  pair_.resize(out);
  // The grid's indices and the reference positions are stale until the next search.
  nx_ = ny_ = 0;
  forces_valid_ = false;
  rebuild_ = true;
}

void DemWorld::append(const Particles& more) {
  const std::size_t n = p_.size(), added = more.size();
  const auto extend = [](std::vector<double>& v, const std::vector<double>& w) {
    v.insert(v.end(), w.begin(), w.end());
  };
  extend(p_.x, more.x);
  extend(p_.y, more.y);
  extend(p_.vx, more.vx);
  extend(p_.vy, more.vy);
  extend(p_.omega, more.omega);
  extend(p_.fx, more.fx);
  extend(p_.fy, more.fy);
  extend(p_.torque, more.torque);
  extend(p_.radius, more.radius);
  extend(p_.mass, more.mass);
  extend(p_.inertia, more.inertia);
  for (std::size_t i = 0; i < added; ++i) {
    inv_mass_.push_back(1.0 / more.mass[i]);
    inv_inertia_.push_back(1.0 / more.inertia[i]);
    max_radius_ = std::max(max_radius_, more.radius[i]);
  }
  // Wall contacts are numbered after the disks.
  for (Contact& c : contacts_)
    if (c.j >= n) c.j += static_cast<std::uint32_t>(added);
  nx_ = ny_ = 0;
  forces_valid_ = false;
  rebuild_ = true;
}

void DemWorld::set_frozen(const std::vector<std::uint32_t>& indices, bool frozen) {
  for (const std::uint32_t i : indices) {
    inv_mass_[i] = frozen ? 0.0 : 1.0 / p_.mass[i];
    inv_inertia_[i] = frozen ? 0.0 : 1.0 / p_.inertia[i];
    if (frozen) p_.vx[i] = p_.vy[i] = p_.omega[i] = 0;
  }
  // Pairs of frozen particles are left out of the contact list: a thaw must find them again.
  rebuild_ = true;
  forces_valid_ = false;
}

void DemWorld::compute_forces(double dt, bool advance_history) {
  using Clock = std::chrono::steady_clock;
  const auto started = profiling_ ? Clock::now() : Clock::time_point{};
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) {
    p_.fx[i] = 0;
    p_.fy[i] = -p_.mass[i] * gravity_;
    p_.torque[i] = 0;
  }
  if (rebuild_ || moved_half_a_skin()) find_contacts();
  active_ = 0;
  const auto searched = profiling_ ? Clock::now() : Clock::time_point{};
  const bool latching = law_.latching;
  // Re-evaluated without advancing (after a change of particles, walls or frozen set), the forces
  // are those of the springs as they stand: each contact's history is read into a scratch copy,
  // and the springs do not move.
  const double dt_history = advance_history ? dt : 0.0;
  DiskPairJob job;
  job.x = p_.x.data();
  job.y = p_.y.data();
  job.vx = p_.vx.data();
  job.vy = p_.vy.data();
  job.omega = p_.omega.data();
  job.radius = p_.radius.data();
  job.fx = p_.fx.data();
  job.fy = p_.fy.data();
  job.torque = p_.torque.data();
  job.contacts = contacts_.data();
  job.pair = pair_.data();
  job.peak_overlap_m = latching ? peak_overlap_m_.data() : nullptr;
  job.disk_pairs = disk_pairs_.data();
  job.disk_pair_count = disk_pairs_.size();
  job.law = law_;
  job.dt_s = dt_history;
  job.advance_history = advance_history;
  active_ = disk_pair_forces(disk_pair_kernel_, job);
  // The walls after every disk pair: a disk's wall contacts follow all its pairs in the list's
  // order (by (i, j), walls numbered after the disks), and no later pair involves it, so each
  // disk's force is the same sum in the same order as in one pass over the list.
  for (const std::uint32_t k : wall_pairs_) {
    Contact& c = contacts_[k];
    const std::uint32_t i = c.i;
    double dist = 0, dir_x = 0, dir_y = 0;
    const bool facing =
        wall_gap(walls_[c.j - n], p_.x[i], p_.y[i], p_.radius[i], dist, dir_x, dir_y);
    const double overlap = p_.radius[i] - dist;
    if (!facing || overlap <= 0) {
      if (advance_history) {  // a candidate apart: its springs are gone
        c = Contact{c.i, c.j};
        if (latching) peak_overlap_m_[k] = 0;
      }
      continue;
    }
    const double nx = -dir_x, ny = -dir_y;
    const double spin = p_.omega[i] * p_.radius[i];
    const double rel_x = p_.vx[i] - spin * ny;
    const double rel_y = p_.vy[i] + spin * nx;
    double xi = c.tangential_spring_m, theta = c.rolling_rad;
    double peak = latching ? peak_overlap_m_[k] : 0.0;
    const LawForce<double> f = contact_law<double, ScalarLanes>(
        law_, nx, ny, overlap, rel_x, rel_y, p_.radius[i], p_.omega[i], 0.0, 0.0,
        pair_[k].sqrt_m_k_n, pair_[k].rolling_radius_m, dt_history, xi, theta, peak);
    if (advance_history) {
      c.tangential_spring_m = xi;
      c.rolling_rad = theta;
      if (latching) peak_overlap_m_[k] = peak;
    }
    p_.fx[i] += f.fx;
    p_.fy[i] += f.fy;
    p_.torque[i] += f.torque_i;
    ++active_;
  }
  contact_evaluations_ += active_;
  capsule_forces(dt);
  if (profiling_) {
    const auto done = Clock::now();
    timings_.contact_search_s += std::chrono::duration<double>(searched - started).count();
    timings_.contact_forces_s += std::chrono::duration<double>(done - searched).count();
  }
}

void DemWorld::refresh_forces(double dt_s) {
  if (forces_valid_) return;
  compute_forces(dt_s, false);
  forces_valid_ = true;
}

void DemWorld::step(double dt) {
  using Clock = std::chrono::steady_clock;
  const auto started = profiling_ ? Clock::now() : Clock::time_point{};
  const double before = timings_.contact_search_s + timings_.contact_forces_s;
  const std::size_t n = p_.size();
  refresh_forces(dt);
  old_fx_.assign(p_.fx.begin(), p_.fx.end());
  old_fy_.assign(p_.fy.begin(), p_.fy.end());
  old_torque_.assign(p_.torque.begin(), p_.torque.end());
  kick_drift_kick(n, dt, p_.x.data(), p_.y.data(), p_.vx.data(), p_.vy.data(), p_.omega.data(),
                  p_.fx.data(), p_.fy.data(), p_.torque.data(), inv_mass_.data(),
                  inv_inertia_.data());
  compute_forces(dt, true);
  correct_velocities(n, dt, p_.vx.data(), p_.vy.data(), p_.omega.data(), p_.fx.data(), p_.fy.data(),
                     p_.torque.data(), old_fx_.data(), old_fy_.data(), old_torque_.data(),
                     inv_mass_.data(), inv_inertia_.data());
  ++steps_;
  if (profiling_) {
    const double total = std::chrono::duration<double>(Clock::now() - started).count();
    timings_.integration_s +=
        total - (timings_.contact_search_s + timings_.contact_forces_s - before);
  }
}

double DemWorld::kinetic_energy_J() const {
  double e = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    e += 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]) +
         0.5 * p_.inertia[i] * p_.omega[i] * p_.omega[i];
  }
  return e;
}

double DemWorld::potential_energy_J() const {
  double e = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) e += p_.mass[i] * gravity_ * p_.y[i];
  return e;
}

double DemWorld::elastic_energy_J() const {
  const std::size_t n = p_.size();
  const double k_t = params_.k_t_over_k_n * params_.k_n_N_per_m;
  double e = 0;
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    const Contact& c = contacts_[k];
    double overlap = 0;
    if (c.j < n) {
      const double dx = p_.x[c.j] - p_.x[c.i], dy = p_.y[c.j] - p_.y[c.i];
      overlap = p_.radius[c.i] + p_.radius[c.j] - std::sqrt(dx * dx + dy * dy);
    } else {
      double dist = 0, dir_x = 0, dir_y = 0;
      if (wall_gap(walls_[c.j - n], p_.x[c.i], p_.y[c.i], p_.radius[c.i], dist, dir_x, dir_y))
        overlap = p_.radius[c.i] - dist;
    }
    if (overlap > 0 && params_.unloading_stiffness_ratio == 1.0) {
      e += 0.5 * params_.k_n_N_per_m * overlap * overlap;
    } else if (overlap > 0) {  // what unloading returns: f^2 / (2 k_2) of the latching spring
      const double f = latching_spring_N<double, ScalarLanes>(law_, overlap, peak_overlap_m_[k]);
      e += 0.5 * f * f / (params_.unloading_stiffness_ratio * params_.k_n_N_per_m);
    }
    e += 0.5 * k_t * c.tangential_spring_m * c.tangential_spring_m;
    const double r = rolling_radius(p_.radius[c.i], c.j < n ? p_.radius[c.j] : 0.0);
    e += 0.5 * k_t * r * r * c.rolling_rad * c.rolling_rad;
  }
  return e;
}

}  // namespace longjump::sim::dem
