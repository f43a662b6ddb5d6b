#include "modes.hpp"

#include "constants.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace orbiflex {

namespace {

// Newton on cos(beta) - sign / cosh(beta) = 0, i.e. cos cosh = sign.
double frequencyRoot(double guess, double sign) {
  double b = guess;
  for (int it = 0; it < 100; ++it) {
    const double f = std::cos(b) - sign / std::cosh(b);
    const double df = -std::sin(b) + sign * std::tanh(b) / std::cosh(b);
    const double step = f / df;
    b -= step;
    if (std::abs(step) < 1e-15 * b) break;
  }
  return b;
}

void requireModeNumber(int r) {
  if (r < 1 || r > 40) throw std::invalid_argument("mode number must be in 1..40 (got " + std::to_string(r) + ")");
}
}  // namespace

double cantileverEigenvalue(int r) {
  requireModeNumber(r);
  return frequencyRoot(r == 1 ? 1.875 : (r - 0.5) * kPi, -1.0);
}

double freeFreeEigenvalue(int r) {
  requireModeNumber(r);
  return frequencyRoot((r + 0.5) * kPi, +1.0);
}

BeamFunction BeamFunction::cantilever(int r) {
  // psi = cosh - cos - s (sinh - sin), s = (sinh b - sin b)/(cosh b + cos b),
  // which satisfies psi(0) = psi'(0) = psi''(1) = psi'''(1) = 0.
  BeamFunction f;
  const double b = cantileverEigenvalue(r);
  f.beta_ = b;
  const double den = 1.0 + std::exp(-2.0 * b) + 2.0 * std::cos(b) * std::exp(-b);  // 2 cosh(b) + 2 cos(b) over e^b
  // 1 - s = (e^{-b} + cos b + sin b) / (cosh b + cos b); the e^{b xi} coefficient
  // (1 - s)/2 is stored times e^{b} so that a e^{b (xi - 1)} never overflows.
  f.a_ = (std::exp(-b) + std::cos(b) + std::sin(b)) / den;
  const double s = (std::sinh(b) - std::sin(b)) / (std::cosh(b) + std::cos(b));
  f.b_ = 0.5 * (1.0 + s);
  f.c_ = -1.0;
  f.d_ = s;
  const double tip = f(1.0);
  f.a_ /= tip; f.b_ /= tip; f.c_ /= tip; f.d_ /= tip;
  return f;
}

BeamFunction BeamFunction::freeFree(int r) {
  // psi = cosh + cos - s (sinh + sin), s = (cosh b - cos b)/(sinh b - sin b),
  // which satisfies psi'' = psi''' = 0 at both ends.
  BeamFunction f;
  const double b = freeFreeEigenvalue(r);
  f.beta_ = b;
  const double den = 1.0 - std::exp(-2.0 * b) - 2.0 * std::sin(b) * std::exp(-b);  // (sinh b - sin b) 2 / e^b
  // 1 - s = (cos b - sin b - e^{-b}) / (sinh b - sin b), stored times e^{b}.
  f.a_ = (std::cos(b) - std::sin(b) - std::exp(-b)) / den;
  const double s = (std::cosh(b) - std::cos(b)) / (std::sinh(b) - std::sin(b));
  f.b_ = 0.5 * (1.0 + s);
  f.c_ = 1.0;
  f.d_ = -s;
  const double tip = f(1.0);
  f.a_ /= tip; f.b_ /= tip; f.c_ /= tip; f.d_ /= tip;
  return f;
}

BeamFunction BeamFunction::constant() {
  BeamFunction f;
  f.c_ = 1.0;  // beta = 0: c cos(0) = 1 and every derivative vanishes
  return f;
}

double BeamFunction::operator()(double xi, int k) const {
  const double b = beta_;
  const double bx = b * xi;
  const double bk = std::pow(b, k);
  const double growing = a_ * std::exp(b * (xi - 1.0));
  const double decaying = b_ * std::exp(-bx);
  const double hyper = growing + ((k % 2) ? -decaying : decaying);
  double trig;
  switch (k % 4) {
    case 0: trig = c_ * std::cos(bx) + d_ * std::sin(bx); break;
    case 1: trig = -c_ * std::sin(bx) + d_ * std::cos(bx); break;
    case 2: trig = -c_ * std::cos(bx) - d_ * std::sin(bx); break;
    default: trig = c_ * std::sin(bx) - d_ * std::cos(bx); break;
  }
  if (k > 0 && b == 0.0) return 0.0;
  return bk * (hyper + trig);
}

}  // namespace orbiflex
