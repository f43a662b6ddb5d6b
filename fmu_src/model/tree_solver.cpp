#include "tree_solver.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace orbiflex {

TreeFactor::TreeFactor(const Model& model) : n_(model.coordinateCount()) {
  const int size = n_ + 3;
  // Leaves first: the modal coordinates of every body but B_c, children before parents; then the root
  // block, on which every body's motion depends: B_c's modal coordinates, the attitude, U's rows.
  for (auto k = model.treeOrder().rbegin(); k != model.treeOrder().rend(); ++k)
    if (*k != 0)
      for (int r = 0; r < model.body(*k).modeCount(); ++r) order_.push_back(model.offset(*k) + r);
  leafCount_ = static_cast<int>(order_.size());
  for (int r = 0; r < model.body(0).modeCount(); ++r) order_.push_back(model.offset(0) + r);
  for (int row : {0, 1, 2, n_, n_ + 1, n_ + 2}) order_.push_back(row);
  std::vector<int> position(size);
  for (int p = 0; p < size; ++p) position[order_[p]] = p;
  // A's pattern among the leaves: the coordinates one body's motion depends on meet.
  std::vector<std::set<int>> adjacent(leafCount_);
  auto connect = [&](int a, int b) {
    if (a != b && std::min(a, b) < leafCount_ && std::max(a, b) < leafCount_)
      adjacent[std::min(a, b)].insert(std::max(a, b));
  };
  for (int k = 0; k < model.bodyCount(); ++k)
    for (int a : model.activeColumns(k))
      for (int b : model.activeColumns(k))
        if (a < n_ && b < n_) connect(position[a], position[b]);
  // Symbolic elimination: a pivot joins the leaf positions below it (no fill in this order, but any is kept).
  leafStart_.push_back(0);
  for (int j = 0; j < leafCount_; ++j) {
    const std::vector<int> rows(adjacent[j].begin(), adjacent[j].end());
    for (std::size_t p = 0; p < rows.size(); ++p)
      for (std::size_t s = p + 1; s < rows.size(); ++s) connect(rows[p], rows[s]);
    leafRows_.insert(leafRows_.end(), rows.begin(), rows.end());
    leafStart_.push_back(static_cast<int>(leafRows_.size()));
  }
  // Operations: each leaf pivot updates its pattern and the root block, then the root block's own.
  const double root = size - leafCount_;
  double operations = root * root * root / 6.0;
  for (int j = 0; j < leafCount_; ++j) {
    const double below = leafStart_[j + 1] - leafStart_[j] + root;
    operations += below * (below + 1) / 2.0;
  }
  pays_ = 2.0 * operations < double(n_) * n_ * n_ / 6.0;
  factor_ = Eigen::MatrixXd::Zero(size, size);
  permuted_ = inversePivot_ = Eigen::VectorXd::Zero(size);
}

bool TreeFactor::factor(const Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>& mass,
                        const Eigen::Ref<const Eigen::Matrix3Xd>& u, double totalMass) {
  const int size = n_ + 3, nl = leafCount_, ld = static_cast<int>(factor_.outerStride());
  double* L = factor_.data();
  // K by positions, lower triangle: A = M + U^T U / m on the leaves' pattern and the whole root block.
  auto a = [&](int r, int c) { return mass(r, c) + u.col(r).dot(u.col(c)) / totalMass; };
  for (int j = 0; j < n_; ++j) {
    double* __restrict column = L + j * ld;
    const int c = order_[j];
    column[j] = a(c, c);
    if (j < nl)
      for (int p = leafStart_[j]; p < leafStart_[j + 1]; ++p) column[leafRows_[p]] = a(order_[leafRows_[p]], c);
    for (int p = std::max(j + 1, nl); p < n_; ++p) column[p] = a(order_[p], c);
    for (int r = 0; r < 3; ++r) column[n_ + r] = u(r, c);
  }
  for (int j = n_; j < size; ++j) {  // m E
    L[j * ld + j] = totalMass;
    for (int p = j + 1; p < size; ++p) L[j * ld + p] = 0.0;
  }
  // Right-looking Cholesky: a leaf pivot on its leaf pattern, then densely on the root block; each pivot
  // (squared) significant against its diagonal entry of K (significantPivot, positive_solver.hpp).
  for (int j = 0; j < size; ++j) {
    double* __restrict column = L + j * ld;
    if (!significantPivot(column[j], j < n_ ? a(order_[j], order_[j]) : totalMass, size)) return false;
    const double pivot = std::sqrt(column[j]), inverse = inversePivot_[j] = 1.0 / pivot;
    column[j] = pivot;
    const int rootFirst = std::max(j + 1, nl);
    for (int s = rootFirst; s < size; ++s) column[s] *= inverse;
    if (j < nl) {
      const int* rows = leafRows_.data() + leafStart_[j];
      const int count = leafStart_[j + 1] - leafStart_[j];
      for (int p = 0; p < count; ++p) column[rows[p]] *= inverse;
      for (int p = 0; p < count; ++p) {
        double* __restrict target = L + rows[p] * ld;
        const double l = column[rows[p]];
        for (int s = p; s < count; ++s) target[rows[s]] -= column[rows[s]] * l;
        for (int s = nl; s < size; ++s) target[s] -= column[s] * l;
      }
    }
    for (int c = rootFirst; c < size; ++c) {
      double* __restrict target = L + c * ld;
      const double l = column[c];
      for (int s = c; s < size; ++s) target[s] -= column[s] * l;
    }
  }
  return true;
}

// K [x; z] = [b; 0]: L y = [b; 0], then L^T [x; z] = y (multiplied by the pivots' inverses: no
// division in the substitutions' chain of dependent steps).
void TreeFactor::solveInPlace(Eigen::Ref<Eigen::VectorXd> x) const {
  const int size = n_ + 3, nl = leafCount_, ld = static_cast<int>(factor_.outerStride());
  const double* L = factor_.data();
  double* y = permuted_.data();
  for (int j = 0; j < size; ++j) y[j] = order_[j] < n_ ? x(order_[j]) : 0.0;
  for (int j = 0; j < size; ++j) {
    const double* column = L + j * ld;
    const double yj = y[j] *= inversePivot_[j];
    if (j < nl)
      for (int p = leafStart_[j]; p < leafStart_[j + 1]; ++p) y[leafRows_[p]] -= column[leafRows_[p]] * yj;
    for (int s = std::max(j + 1, nl); s < size; ++s) y[s] -= column[s] * yj;
  }
  for (int j = size - 1; j >= 0; --j) {
    const double* column = L + j * ld;
    double value = y[j];
    if (j < nl)
      for (int p = leafStart_[j]; p < leafStart_[j + 1]; ++p) value -= column[leafRows_[p]] * y[leafRows_[p]];
    for (int s = std::max(j + 1, nl); s < size; ++s) value -= column[s] * y[s];
    y[j] = value * inversePivot_[j];
  }
  for (int j = 0; j < size; ++j)
    if (order_[j] < n_) x(order_[j]) = y[j];
}

}  // namespace orbiflex
