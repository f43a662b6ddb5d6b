// Solves M x = r for the mass matrix of the tree, M = A - U^T U / m (Eq. 2.43
// with the centre-of-mass correction of DESIGN §4.2): A the mass matrix about
// O_c, U = Σ ∫ partial velocities dm (3 x n), m the total mass. The rank-3
// correction couples every pair of coordinates, so M is dense; A is not: two
// modal coordinates meet in A only when one body is an ancestor of the other
// (Model::activeColumns). M is the Schur complement of the augmented matrix
//   K = [ A   U^T ]
//       [ U   m E ],   M = A - U^T (m E)^-1 U,
// so K is positive definite exactly when M is, and K [x; z] = [r; 0] gives
// M x = r (z = -U x / m). Eliminated leaves first (a body's coordinates before
// its parent's, the attitude and the three rows of U last), K's Cholesky factor
// has no fill beyond A's pattern: the cost grows with the number of
// coordinates times the depth of the tree, not with its cube. The root block
// (B_c's modal coordinates, the attitude and U's rows, coupled to everything)
// is factored dense. A is recovered on its pattern as M + U^T U / m, so the
// solver takes M as every other user of it does. A small tree gains nothing
// (instructions per evaluation, tree against dense: pmc, 15 coordinates, 124.3k
// against 124.0k; insat2, 6, 25.2k against 23.6k): the tree's factorization is
// used when it needs less than half the operations of a dense one (the
// hub of 7 beams x 4 modes, 59 coordinates: 435k -> 283k instructions per
// evaluation; 14 x 4, 115 coordinates: 1.64M -> 0.70M). Dual numbers: as PositiveSolver, the
// factorization of the values alone and one more solve for the tangent,
// M dx = dr - dM x. Sized once; allocates nothing.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "dual.hpp"
#include "model.hpp"
#include "positive_solver.hpp"

namespace orbiflex {

// The elimination order, the factor's pattern and the factor of K.
class TreeFactor {
 public:
  explicit TreeFactor(const Model& model);
  // Whether the factorization of K needs less than half the operations of a dense one of M.
  bool pays() const { return pays_; }
  // Cholesky of K from M and U (3 x n); false unless every pivot (squared) is significant against its
  // diagonal entry of K (significantPivot: a NaN pivot passes, the caller checks the solution).
  bool factor(const Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>& mass,
              const Eigen::Ref<const Eigen::Matrix3Xd>& u, double totalMass);
  // M x = b in place (K [x; z] = [b; 0]).
  void solveInPlace(Eigen::Ref<Eigen::VectorXd> x) const;

 private:
  int n_;
  bool pays_;
  std::vector<int> order_;          // position -> row of K (0..n-1: q, n..n+2: the rows of U, the last three)
  int leafCount_;                   // positions [0, leafCount_): the modal coordinates of the bodies but B_c
  std::vector<int> leafStart_, leafRows_;  // leafRows_[leafStart_[j]..leafStart_[j+1]): leaf rows under pivot j
  Eigen::MatrixXd factor_;          // lower triangle, by positions
  Eigen::VectorXd inversePivot_;    // 1 / factor_(j, j)
  mutable Eigen::VectorXd permuted_;
};

template <class S> class TreeSolver;

template <> class TreeSolver<double> {
 public:
  explicit TreeSolver(const Model& model) : tree_(model), dense_(model.coordinateCount(), 1) {}
  bool usesTree() const { return tree_.pays(); }
  bool compute(const Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>& mass,
               const Eigen::Ref<const Eigen::Matrix3Xd>& u, double totalMass) {
    return tree_.pays() ? tree_.factor(mass, u, totalMass) : dense_.compute(mass);
  }
  void solveInPlace(Eigen::Ref<Eigen::VectorXd> x) const {
    if (tree_.pays()) tree_.solveInPlace(x);
    else dense_.solveInPlace(x);
  }

 private:
  TreeFactor tree_;
  PositiveSolver<double> dense_;
};

template <> class TreeSolver<Dual<double>> {
 public:
  explicit TreeSolver(const Model& model)
      : values_(model), mass_(Eigen::MatrixXd::Zero(model.coordinateCount(), model.coordinateCount())), dMass_(mass_),
        u_(Eigen::Matrix3Xd::Zero(3, model.coordinateCount())), x_(Eigen::VectorXd::Zero(model.coordinateCount())),
        dx_(x_) {}
  template <class A, class U> bool compute(const A& mass, const U& u, double totalMass) {
    mass_ = mass.unaryExpr([](const Dual<double>& z) { return z.v; });
    dMass_ = mass.unaryExpr([](const Dual<double>& z) { return z.d; });
    u_ = u.unaryExpr([](const Dual<double>& z) { return z.v; });
    return values_.compute(mass_, u_, totalMass);
  }
  template <class X> void solveInPlace(Eigen::MatrixBase<X>& x) { solveTangent(values_, dMass_, x_, dx_, x); }

 private:
  TreeSolver<double> values_;
  Eigen::MatrixXd mass_, dMass_;
  Eigen::Matrix3Xd u_;
  Eigen::VectorXd x_, dx_;
};

}  // namespace orbiflex
