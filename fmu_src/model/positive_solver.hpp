// Solves A X = B for a symmetric positive definite A (the mass matrix of
// Eq. 2.43 and its flexible block, Eq. 5.8a), in doubles or in dual numbers.
// A dual system (A + dA eps)(X + dX eps) = B + dB eps is solved with the
// factorization of A alone: A X = B, then A dX = dB - dA X (the tangent of
// A X = B), one more back-substitution instead of a factorization in dual
// arithmetic. Sized once; solving allocates nothing.
#pragma once
#include <Eigen/Dense>
#include <cmath>

#include "dual.hpp"

namespace orbiflex {

// Cholesky A = L L^T of an n x n matrix (its lower triangle is read), column
// by column (left-looking, unblocked: these n are small, and each column's
// update is a contiguous axpy). It fails unless every pivot is positive (a NaN
// pivot passes; the caller checks that the solution is finite).
class Cholesky {
 public:
  explicit Cholesky(int n) : L_(Eigen::MatrixXd::Zero(n, n)) {}
  template <class A> bool compute(const Eigen::MatrixBase<A>& a) {
    const Eigen::Index n = L_.rows();
    for (Eigen::Index j = 0; j < n; ++j) {
      double* __restrict lj = L_.col(j).data();
      for (Eigen::Index i = j; i < n; ++i) lj[i] = a(i, j);
      Eigen::Index k = 0;
      for (; k + 1 < j; k += 2) {  // L(j:n, j) -= L(j:n, k) L(j, k), two columns k at a time
        const double* __restrict l0 = L_.col(k).data();
        const double* __restrict l1 = L_.col(k + 1).data();
        const double a0 = l0[j], a1 = l1[j];
        for (Eigen::Index i = j; i < n; ++i) lj[i] -= l0[i] * a0 + l1[i] * a1;
      }
      if (k < j) {
        const double* __restrict l0 = L_.col(k).data();
        const double a0 = l0[j];
        for (Eigen::Index i = j; i < n; ++i) lj[i] -= l0[i] * a0;
      }
      if (lj[j] <= 0.0) return false;
      lj[j] = std::sqrt(lj[j]);
      const double inverse = 1.0 / lj[j];
      for (Eigen::Index i = j + 1; i < n; ++i) lj[i] *= inverse;
    }
    return true;
  }
  // X := A^-1 X, column by column: L y = x forward, then L^T x = y backward.
  template <class X> void solveInPlace(Eigen::MatrixBase<X>& x) const {
    const Eigen::Index n = L_.rows();
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      double* __restrict xc = x.col(c).data();
      for (Eigen::Index j = 0; j < n; ++j) {
        const double* __restrict lj = L_.col(j).data();
        const double y = xc[j] /= lj[j];
        for (Eigen::Index i = j + 1; i < n; ++i) xc[i] -= lj[i] * y;
      }
      for (Eigen::Index j = n - 1; j >= 0; --j) {
        const double* __restrict lj = L_.col(j).data();
        double s = xc[j];
        for (Eigen::Index i = j + 1; i < n; ++i) s -= lj[i] * xc[i];
        xc[j] = s / lj[j];
      }
    }
  }

 private:
  Eigen::MatrixXd L_;
};

template <class S> class PositiveSolver;

template <> class PositiveSolver<double> {
 public:
  PositiveSolver(int n, int) : factor_(n) {}
  template <class A> bool compute(const Eigen::MatrixBase<A>& a) { return factor_.compute(a); }
  template <class X> void solveInPlace(Eigen::MatrixBase<X>& x) const { factor_.solveInPlace(x); }

 private:
  Cholesky factor_;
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
  template <class X> void solveInPlace(Eigen::MatrixBase<X>& x) {
    x_ = x.unaryExpr([](const Dual<double>& z) { return z.v; });
    factor_.solveInPlace(x_);
    dx_ = x.unaryExpr([](const Dual<double>& z) { return z.d; });
    dx_.noalias() -= dA_ * x_;
    factor_.solveInPlace(dx_);
    x = x_.binaryExpr(dx_, [](double v, double d) { return Dual<double>(v, d); });
  }

 private:
  Cholesky factor_;
  Eigen::MatrixXd dA_, x_, dx_;
};

}  // namespace orbiflex
