// Constrained planar rigid-body dynamics in maximal coordinates (paper eq. 1-4).
//
// Each segment has q = (x, y, phi) and the diagonal mass matrix diag(m, m, I). A revolute joint
// between parent a and child b at local points r_a, r_b is the two constraints
//   Phi = x_a + R(phi_a) r_a - x_b - R(phi_b) r_b = 0.
// With u = R(phi_a) r_a, w = R(phi_b) r_b and perp(v) = (-v_y, v_x), its Jacobian rows are
//   [ I, perp(u) | -I, -perp(w) ]  and  J' q' = -u omega_a^2 + w omega_b^2.
// The equations of motion M q'' = Q + J^T lambda, with Baumgarte's stabilised constraint
// (eq. 4) J q'' = gamma = -J' q' - 2 alpha Phi' - beta^2 Phi, are solved through the Schur
// complement: M is diagonal, so (J M^-1 J^T) lambda = gamma - J M^-1 Q is a small symmetric
// positive definite system (2 x joints), assembled block by block (two joints couple only
// through a segment they share) and factored by Cholesky. Then q'' = M^-1 (Q + J^T lambda).
//
// lambda_j is the force the joint applies to its parent at the joint point; the child feels
// -lambda_j. These are the joint reaction forces. A joint whose parent is kWorld pins its child's
// point to the fixed world point parent_point_m (used to hang a body in tests).
//
// Must never: allocate after the workspace is built, or do I/O.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "worker/sim/body_model.hpp"

namespace longjump::sim {

class ConstraintSolver {
 public:
  explicit ConstraintSolver(const BodyModel& model);

  /// q'' (3 per segment) and lambda (2 per joint) for positions q, velocities v and applied
  /// generalised forces Q. Returns false if the system is singular (a diverged state).
  bool accelerations(const double* q, const double* v, const double* applied, bool baumgarte,
                     double* qdd, double* lambda);

  /// Largest distance between the two points of any joint (the position constraint violation).
  double max_separation(const double* q) const;
  /// Index of the joint with the largest separation.
  int worst_joint(const double* q) const;
  /// Distance between the two points of joint j.
  double separation(const double* q, std::size_t j) const;

 private:
  const BodyModel& model_;
  Eigen::MatrixXd schur_;  // J M^-1 J^T
  Eigen::VectorXd rhs_;    // gamma - J M^-1 Q, then lambda
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt_;
  std::vector<Vec2> lever_parent_;  // u_j = R(phi_a) r_a
  std::vector<Vec2> lever_child_;   // w_j = R(phi_b) r_b
};

}  // namespace longjump::sim
