#include "worker/sim/multibody.hpp"

#include <cmath>

namespace longjump::sim {
namespace {

Vec2 rotate(double angle, const Vec2& v) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {v.x * c - v.y * s, v.x * s + v.y * c};
}

Vec2 perp(const Vec2& v) {
  return {-v.y, v.x};
}

}  // namespace

ConstraintSolver::ConstraintSolver(const BodyModel& model)
    : model_(model),
      schur_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(2 * model.joints.size()),
                                   static_cast<Eigen::Index>(2 * model.joints.size()))),
      rhs_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * model.joints.size()))),
      llt_(schur_),
      lever_parent_(model.joints.size()),
      lever_child_(model.joints.size()) {}

bool ConstraintSolver::accelerations(const double* q, const double* v, const double* applied,
                                     bool baumgarte, double* qdd, double* lambda) {
  const auto& segments = model_.segments;
  const auto& joints = model_.joints;
  const std::size_t nj = joints.size();
  for (std::size_t j = 0; j < nj; ++j) {
    const Joint& joint = joints[j];
    // A world joint's "lever" is its fixed world point: the parent terms below then vanish.
    lever_parent_[j] =
        joint.parent == kWorld
            ? joint.parent_point_m
            : rotate(segments[joint.parent].rest_direction_rad + q[3 * joint.parent + 2],
                     joint.parent_point_m);
    lever_child_[j] = rotate(segments[joint.child].rest_direction_rad + q[3 * joint.child + 2],
                             joint.child_point_m);
  }

  // The Schur complement J M^-1 J^T, block (j, k) summed over the segments j and k share.
  schur_.setZero();
  for (std::size_t j = 0; j < nj; ++j) {
    for (std::size_t k = j; k < nj; ++k) {
      const Joint& a = joints[j];
      const Joint& b = joints[k];
      double block[2][2] = {{0, 0}, {0, 0}};
      for (const int s : {a.parent, a.child}) {
        if (s == kWorld || (s != b.parent && s != b.child)) continue;
        const double sign_a = s == a.parent ? 1.0 : -1.0;
        const double sign_b = s == b.parent ? 1.0 : -1.0;
        const Vec2 pa = perp(s == a.parent ? lever_parent_[j] : lever_child_[j]);
        const Vec2 pb = perp(s == b.parent ? lever_parent_[k] : lever_child_[k]);
        const double inv_m = 1.0 / segments[s].mass_kg;
        const double inv_i = 1.0 / segments[s].inertia_kg_m2;
        const double sign = sign_a * sign_b;
        block[0][0] += sign * (inv_m + pa.x * pb.x * inv_i);
        block[0][1] += sign * (pa.x * pb.y * inv_i);
        block[1][0] += sign * (pa.y * pb.x * inv_i);
        block[1][1] += sign * (inv_m + pa.y * pb.y * inv_i);
      }
      for (int r = 0; r < 2; ++r) {
        for (int c = 0; c < 2; ++c) {
          const auto row = static_cast<Eigen::Index>(2 * j + r);
          const auto col = static_cast<Eigen::Index>(2 * k + c);
          schur_(row, col) = block[r][c];
          schur_(col, row) = block[r][c];
        }
      }
    }
  }

  // gamma - J M^-1 Q.
  const double alpha2 = baumgarte ? 2.0 * model_.baumgarte_alpha_per_s : 0.0;
  const double beta_sq =
      baumgarte ? model_.baumgarte_beta_per_s * model_.baumgarte_beta_per_s : 0.0;
  for (std::size_t j = 0; j < nj; ++j) {
    const Joint& joint = joints[j];
    static constexpr double kAtRest[3] = {0, 0, 0};
    const bool world = joint.parent == kWorld;
    const double* qa = world ? kAtRest : &q[3 * joint.parent];
    const double* qb = &q[3 * joint.child];
    const double* va = world ? kAtRest : &v[3 * joint.parent];
    const double* vb = &v[3 * joint.child];
    const double* Qa = world ? kAtRest : &applied[3 * joint.parent];
    const double* Qb = &applied[3 * joint.child];
    const Vec2 u = lever_parent_[j];
    const Vec2 w = lever_child_[j];
    const Vec2 pu = perp(u);
    const Vec2 pw = perp(w);
    const double phi[2] = {qa[0] + u.x - qb[0] - w.x, qa[1] + u.y - qb[1] - w.y};
    const double phi_dot[2] = {va[0] + pu.x * va[2] - vb[0] - pw.x * vb[2],
                               va[1] + pu.y * va[2] - vb[1] - pw.y * vb[2]};
    const double wa2 = va[2] * va[2];
    const double wb2 = vb[2] * vb[2];
    const double ma = world ? 1.0 : segments[joint.parent].mass_kg;  // Qa = 0 there
    const double mb = segments[joint.child].mass_kg;
    const double ia = world ? 1.0 : segments[joint.parent].inertia_kg_m2;
    const double ib = segments[joint.child].inertia_kg_m2;
    const double jmq[2] = {Qa[0] / ma + pu.x * Qa[2] / ia - Qb[0] / mb - pw.x * Qb[2] / ib,
                           Qa[1] / ma + pu.y * Qa[2] / ia - Qb[1] / mb - pw.y * Qb[2] / ib};
    const double gamma[2] = {u.x * wa2 - w.x * wb2 - alpha2 * phi_dot[0] - beta_sq * phi[0],
                             u.y * wa2 - w.y * wb2 - alpha2 * phi_dot[1] - beta_sq * phi[1]};
    rhs_(static_cast<Eigen::Index>(2 * j)) = gamma[0] - jmq[0];
    rhs_(static_cast<Eigen::Index>(2 * j + 1)) = gamma[1] - jmq[1];
  }

  llt_.compute(schur_);
  if (llt_.info() != Eigen::Success) return false;
  llt_.solveInPlace(rhs_);

  // q'' = M^-1 (Q + J^T lambda).
  for (std::size_t s = 0; s < segments.size(); ++s) {
    qdd[3 * s] = applied[3 * s];
    qdd[3 * s + 1] = applied[3 * s + 1];
    qdd[3 * s + 2] = applied[3 * s + 2];
  }
  for (std::size_t j = 0; j < nj; ++j) {
    const Joint& joint = joints[j];
    const double lx = rhs_(static_cast<Eigen::Index>(2 * j));
    const double ly = rhs_(static_cast<Eigen::Index>(2 * j + 1));
    lambda[2 * j] = lx;
    lambda[2 * j + 1] = ly;
    const Vec2 pu = perp(lever_parent_[j]);
    const Vec2 pw = perp(lever_child_[j]);
    if (joint.parent != kWorld) {
      double* fa = &qdd[3 * joint.parent];
      fa[0] += lx;
      fa[1] += ly;
      fa[2] += pu.x * lx + pu.y * ly;
    }
    double* fb = &qdd[3 * joint.child];
    fb[0] -= lx;
    fb[1] -= ly;
    fb[2] -= pw.x * lx + pw.y * ly;
  }
  for (std::size_t s = 0; s < segments.size(); ++s) {
    qdd[3 * s] /= segments[s].mass_kg;
    qdd[3 * s + 1] /= segments[s].mass_kg;
    qdd[3 * s + 2] /= segments[s].inertia_kg_m2;
  }
  return true;
}

double ConstraintSolver::max_separation(const double* q) const {
  const int j = worst_joint(q);
  if (j < 0) return 0.0;
  return separation(q, static_cast<std::size_t>(j));
}

double ConstraintSolver::separation(const double* q, std::size_t j) const {
  const Joint& joint = model_.joints[j];
  const Vec2 a = joint.parent == kWorld ? joint.parent_point_m
                                        : world_point(model_.segments[joint.parent],
                                                      &q[3 * joint.parent], joint.parent_point_m);
  const Vec2 b =
      world_point(model_.segments[joint.child], &q[3 * joint.child], joint.child_point_m);
  return std::hypot(a.x - b.x, a.y - b.y);
}

int ConstraintSolver::worst_joint(const double* q) const {
  int worst = -1;
  double largest = -1;
  for (std::size_t j = 0; j < model_.joints.size(); ++j) {
    const double d = separation(q, j);
    if (!(d <= largest)) {  // NaN counts as the worst
      largest = d;
      worst = static_cast<int>(j);
    }
  }
  return worst;
}

}  // namespace longjump::sim
