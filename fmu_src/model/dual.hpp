// Forward-mode dual numbers a + b eps (eps^2 = 0). Dual<double> carries one
// directional derivative through the equations of motion (linearization.hpp);
// nesting Dual<Dual<double>> gives exact second derivatives, with which the
// slow test path differentiates the Lagrangian (DESIGN §4.4).
#pragma once
#include <Eigen/Core>
#include <cmath>

#include "slew.hpp"

namespace orbiflex {

template <class T>
struct Dual {
  T v{}, d{};
  Dual() = default;
  Dual(double x) : v(x), d(0.0) {}  // NOLINT: constants promote implicitly
  Dual(const T& value, const T& derivative) : v(value), d(derivative) {}
};

template <class T> Dual<T> operator+(const Dual<T>& a, const Dual<T>& b) { return {a.v + b.v, a.d + b.d}; }
template <class T> Dual<T> operator-(const Dual<T>& a, const Dual<T>& b) { return {a.v - b.v, a.d - b.d}; }
template <class T> Dual<T> operator-(const Dual<T>& a) { return {-a.v, -a.d}; }
template <class T> Dual<T> operator*(const Dual<T>& a, const Dual<T>& b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
template <class T> Dual<T> operator/(const Dual<T>& a, const Dual<T>& b) {
  return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)};
}
template <class T> Dual<T> operator+(const Dual<T>& a, double b) { return {a.v + b, a.d}; }
template <class T> Dual<T> operator+(double a, const Dual<T>& b) { return {a + b.v, b.d}; }
template <class T> Dual<T> operator-(const Dual<T>& a, double b) { return {a.v - b, a.d}; }
template <class T> Dual<T> operator-(double a, const Dual<T>& b) { return {a - b.v, -b.d}; }
template <class T> Dual<T> operator*(const Dual<T>& a, double b) { return {a.v * b, a.d * b}; }
template <class T> Dual<T> operator*(double a, const Dual<T>& b) { return {a * b.v, a * b.d}; }
template <class T> Dual<T> operator/(const Dual<T>& a, double b) { return {a.v / b, a.d / b}; }
template <class T> Dual<T>& operator+=(Dual<T>& a, const Dual<T>& b) { return a = a + b; }
template <class T> Dual<T>& operator-=(Dual<T>& a, const Dual<T>& b) { return a = a - b; }
template <class T> Dual<T>& operator*=(Dual<T>& a, const Dual<T>& b) { return a = a * b; }
template <class T> Dual<T>& operator/=(Dual<T>& a, const Dual<T>& b) { return a = a / b; }
template <class T> Dual<T>& operator+=(Dual<T>& a, double b) { return a = a + b; }
// Comparisons see the values only (as a branch of the computation does).
template <class T> bool operator<(const Dual<T>& a, const Dual<T>& b) { return a.v < b.v; }
template <class T> bool operator>(const Dual<T>& a, const Dual<T>& b) { return a.v > b.v; }
template <class T> bool operator==(const Dual<T>& a, const Dual<T>& b) { return a.v == b.v; }
template <class T> bool operator!=(const Dual<T>& a, const Dual<T>& b) { return a.v != b.v; }

template <class T> Dual<T> sin(const Dual<T>& a) { using std::sin; using std::cos; return {sin(a.v), a.d * cos(a.v)}; }
template <class T> Dual<T> cos(const Dual<T>& a) { using std::sin; using std::cos; return {cos(a.v), -(a.d * sin(a.v))}; }
template <class T> Dual<T> exp(const Dual<T>& a) { using std::exp; const T e = exp(a.v); return {e, a.d * e}; }
template <class T> Dual<T> atan2(const Dual<T>& y, const Dual<T>& x) {
  using std::atan2;
  return {atan2(y.v, x.v), (x.v * y.d - y.v * x.d) / (x.v * x.v + y.v * y.v)};
}
template <class T> Dual<T> sqrt(const Dual<T>& a) { using std::sqrt; const T s = sqrt(a.v); return {s, a.d / (s + s)}; }

// The real part, recursively down to double (found by argument-dependent lookup).
template <class T> double scalarValue(const Dual<T>& a) {
  using orbiflex::scalarValue;
  return scalarValue(a.v);
}

}  // namespace orbiflex

namespace Eigen {
template <class T>
struct NumTraits<orbiflex::Dual<T>> : NumTraits<double> {
  using Real = orbiflex::Dual<T>;
  using NonInteger = orbiflex::Dual<T>;
  using Nested = orbiflex::Dual<T>;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = 2, AddCost = 4, MulCost = 8 };
};
// Dual and double matrices combine (a constant shape integral times a dual state).
template <class T, class Op> struct ScalarBinaryOpTraits<orbiflex::Dual<T>, double, Op> {
  using ReturnType = orbiflex::Dual<T>;
};
template <class T, class Op> struct ScalarBinaryOpTraits<double, orbiflex::Dual<T>, Op> {
  using ReturnType = orbiflex::Dual<T>;
};
}  // namespace Eigen
