#include "nordsieck_jump.hpp"

#include <cvode/cvode.h>

#include <cmath>

// CVODE's private header (it defines functions this file does not use).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <sundials_src/cvode_impl.h>
#pragma GCC diagnostic pop

namespace orbiflex {

bool continueWithRate(void* memory, double t, N_Vector rate) {
  auto* cv = static_cast<CVodeMem>(memory);
  if (!cv || cv->cv_lmm != CV_BDF || cv->cv_nst == 0) return false;
  // CVODE stops at its stop time exactly (cvode.c sets t_n to it within round-off): z_0 = y(t).
  if (std::abs(cv->cv_tn - t) > 100 * cv->cv_uround * (std::abs(t) + std::abs(cv->cv_hscale))) return false;
  // z_1 = h y'(t+) (nordsieck_jump.hpp).
  N_VScale(cv->cv_hscale, rate, cv->cv_zn[1]);
  return true;
}

}  // namespace orbiflex
