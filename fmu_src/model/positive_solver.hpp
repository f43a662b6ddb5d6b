// Solves A X = B for a symmetric positive definite A (the mass matrix of
// Eq. 2.43 and its flexible block, Eq. 5.8a), in doubles or in dual numbers.
// A dual system (A + dA eps)(X + dX eps) = B + dB eps is solved with the
// factorization of A alone: A X = B, then A dX = dB - dA X (the tangent of
// A X = B), one more back-substitution instead of a factorization in dual
// arithmetic. Sized once; solving allocates nothing.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "dual.hpp"

namespace orbiflex {

// Whether a pivot of the factorization of an n x n symmetric matrix is significant: it exceeds n eps
// times its diagonal entry. A smaller one is round-off of a singular matrix, whose sign is chance (at
// the Euler-angle singularity, roll = 90 deg, ng_satellite's yaw pivot is 1.5e-16 of its entry, 4.8e-8
// at 1e-4 rad from it). A NaN pivot passes: the callers check that the solution is finite.
inline bool significantPivot(double pivot, double diagonal, Eigen::Index n) {
  return !(pivot <= n * std::numeric_limits<double>::epsilon() * diagonal);
}

// A = L D L^T of an n x n matrix (its lower triangle is read), L unit lower triangular and D
// diagonal, held as W = L D (W's diagonal is D), column by column (left-looking, unblocked: these
// n are small, and each column's update is a contiguous axpy):
//   W(i, j) = A(i, j) - Σ_{k<j} W(i, k) W(j, k) / d_k  (i >= j),  d_j = W(j, j).
// The scaling by 1/d_k goes into the multipliers W(j, k) / d_k, one per pair (j, k), rather than
// into the columns; and no square root: the chain of dependent steps from one pivot to the next is
// one division, where a Cholesky factor's L L^T has a square root and a division. It fails unless
// every pivot d_j is significant (significantPivot).
class LdltFactor {
 public:
  explicit LdltFactor(int n) : W_(Eigen::MatrixXd::Zero(n, n)), inverse_(Eigen::VectorXd::Zero(n)) {}
  template <class A> bool compute(const Eigen::MatrixBase<A>& a) {
    const Eigen::Index n = W_.rows();
    double* w = W_.data();
    const double* inverse = inverse_.data();
    for (Eigen::Index j = 0; j < n; ++j) {
      double* wj = w + j * n;
      for (Eigen::Index i = j; i < n; ++i) wj[i] = a(i, j);
      const double diagonal = wj[j];
      // W(j:n, j) -= W(j:n, k) W(j, k) / d_k over k < j, four columns k at a time, the j mod 4 others in one pass
      Eigen::Index k = 0;
      for (; k + 3 < j; k += 4) subtract4(n - j, w + k * n + j, n, inverse + k, wj + j);
      switch (j - k) {
        case 3: subtractEach<3>(n - j, w + k * n + j, n, inverse + k, wj + j); break;
        case 2: subtractEach<2>(n - j, w + k * n + j, n, inverse + k, wj + j); break;
        case 1: subtractEach<1>(n - j, w + k * n + j, n, inverse + k, wj + j); break;
        default: break;
      }
      if (!significantPivot(wj[j], diagonal, n)) return false;
      inverse_[j] = 1.0 / wj[j];
    }
    return true;
  }
  // X := A^-1 X, column by column: L y = x forward (with L = W D^-1: x_i -= W(i, j) (y_j / d_j)),
  // then D L^T x = y backward, x_j = (y_j - Σ_{i>j} W(i, j) x_i) / d_j, the latest x, x_{j+1},
  // subtracted last. The chain of dependent steps runs through registers: each step's next unknown
  // (y_{j+1} forward, x_{j+1} backward) is carried in one, not stored and loaded back, and it is
  // multiplied by the pivots' inverses (no division).
  template <class X> void solveInPlace(Eigen::MatrixBase<X>& x) const {
    const Eigen::Index n = W_.rows();
    if (n == 0) return;  // (the steps below start from x_0)
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      double* xc = x.col(c).data();
      double y = xc[0];
      for (Eigen::Index j = 0; j + 1 < n; ++j) {
        const double* wj = W_.col(j).data();
        const double z = y * inverse_[j];
        xc[j] = y;
        y = xc[j + 1] - wj[j + 1] * z;
        axpy(n - j - 2, -z, wj + j + 2, xc + j + 2);
      }
      double next = y * inverse_[n - 1];
      xc[n - 1] = next;
      for (Eigen::Index j = n - 2; j >= 0; --j) {
        const double* wj = W_.col(j).data();
        double value = xc[j];
        for (Eigen::Index i = n - 1; i > j + 1; --i) value -= wj[i] * xc[i];
        next = xc[j] = (value - wj[j + 1] * next) * inverse_[j];
      }
    }
  }

 private:
  // y -= x_k a_k for each of K consecutive columns x_k of W (stride apart), m elements, each
  // multiplied by a_k = x_k[0] / d_k (inverse[k] = 1 / d_k): K < 4 subtractions in turn, in one pass;
  // subtract4: four columns at once, their products summed in pairs.
  template <int K>
  static void subtractEach(Eigen::Index m, const double* __restrict x, Eigen::Index stride,
                           const double* __restrict inverse, double* __restrict y) {
    const double* __restrict x1 = K > 1 ? x + stride : x;  // (only the K columns are addressed)
    const double* __restrict x2 = K > 2 ? x1 + stride : x;
    const double a0 = x[0] * inverse[0], a1 = K > 1 ? x1[0] * inverse[1] : 0.0, a2 = K > 2 ? x2[0] * inverse[2] : 0.0;
    for (Eigen::Index i = 0; i < m; ++i) {
      double v = y[i] - x[i] * a0;
      if constexpr (K > 1) v -= x1[i] * a1;
      if constexpr (K > 2) v -= x2[i] * a2;
      y[i] = v;
    }
  }
  static void subtract4(Eigen::Index m, const double* __restrict x, Eigen::Index stride,
                        const double* __restrict inverse, double* __restrict y) {
    const double* __restrict x1 = x + stride;
    const double* __restrict x2 = x1 + stride;
    const double* __restrict x3 = x2 + stride;
    const double a0 = x[0] * inverse[0], a1 = x1[0] * inverse[1], a2 = x2[0] * inverse[2], a3 = x3[0] * inverse[3];
    for (Eigen::Index i = 0; i < m; ++i) y[i] -= (x[i] * a0 + x1[i] * a1) + (x2[i] * a2 + x3[i] * a3);
  }
  static void axpy(Eigen::Index m, double a, const double* __restrict x, double* __restrict y) {
    for (Eigen::Index i = 0; i < m; ++i) y[i] += a * x[i];
  }
  Eigen::MatrixXd W_;        // L D: lower triangle
  Eigen::VectorXd inverse_;  // 1 / d_j
};

// B := X + dX eps for the dual system (A + dA eps)(X + dX eps) = B, with a solver of A's values
// (its const solveInPlace) and the workspace x, dx: A X = B, then A dX = dB - dA X.
template <class Values, class Storage, class B>
void solveTangent(const Values& values, const Eigen::MatrixXd& dA, Storage& x, Storage& dx, Eigen::MatrixBase<B>& b) {
  x = b.unaryExpr([](const Dual<double>& z) { return z.v; });
  values.solveInPlace(x);
  dx = b.unaryExpr([](const Dual<double>& z) { return z.d; });
  dx.noalias() -= dA * x;
  values.solveInPlace(dx);
  b = x.binaryExpr(dx, [](double v, double d) { return Dual<double>(v, d); });
}

template <class S> class PositiveSolver;

template <> class PositiveSolver<double> {
 public:
  PositiveSolver(int n, int) : factor_(n) {}
  template <class A> bool compute(const Eigen::MatrixBase<A>& a) { return factor_.compute(a); }
  template <class X> void solveInPlace(Eigen::MatrixBase<X>& x) const { factor_.solveInPlace(x); }

 private:
  LdltFactor factor_;
};

// For right-hand sides of `cols` columns.
template <> class PositiveSolver<Dual<double>> {
 public:
  PositiveSolver(int n, int cols)
      : factor_(n), dA_(Eigen::MatrixXd::Zero(n, n)), x_(Eigen::MatrixXd::Zero(n, cols)), dx_(x_) {}
  template <class A> bool compute(const Eigen::MatrixBase<A>& a) {
    dA_ = a.unaryExpr([](const Dual<double>& z) { return z.d; });
    return factor_.compute(a.unaryExpr([](const Dual<double>& z) { return z.v; }));
  }
  template <class X> void solveInPlace(Eigen::MatrixBase<X>& x) { solveTangent(factor_, dA_, x_, dx_, x); }

 private:
  LdltFactor factor_;
  Eigen::MatrixXd dA_, x_, dx_;
};

}  // namespace orbiflex
