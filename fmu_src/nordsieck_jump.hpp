// Carrying CVODE's BDF history through a jump of the right-hand side (an input held by a
// zero-order hold changed at a communication point), instead of restarting it at order 1.
//
// CVODE keeps the solution as a Nordsieck array z_j = h^j / j! y^(j)(t_n), j = 0..q (h the step the
// array is scaled with, CVODE's hscale). At t_n the input jumps from u- to u+: the solution y stays
// continuous (z_0 is kept: CVODE stopped at t_n exactly), its rate jumps to f(t_n, y, u+), and
//   z_1 = h f(t_n, y, u+)
// makes z_1 = h y'(t_n+) again (one right-hand side). The higher z_j are kept: the jumps of y'',
// y''', ... (J^(j-1) Delta f to first order, J = df/dy, Delta f = f(t_n, y, u+) - f(t_n, y, u-))
// are left to CVODE's error test, which sees them as a larger local error and shortens the next
// steps, at the order it ran at. Measured (cosimulation.hpp has the table): correcting z_2..z_q too,
// by h^j / j! J^(j-1) Delta f (with the last Jacobian, or with fresh difference quotients), or by the
// polynomial through the jumped solutions' values at the past steps, takes about half the restart's
// right-hand sides but drifts 3.7e-7 (7.6e-7) rad off on a sampled loop whose restart is 5.2e-10 rad
// off: the error test does not see the error such a history makes. With z_1 alone it is 1.9e-10.
// This reads and writes CVODE's internal memory (cvode_impl.h): it is pinned to the CVODE the FMU
// compiles (build.sh: SUNDIALS 6.4.1).
#pragma once
#include <nvector/nvector_serial.h>

namespace orbiflex {

// Sets z_1 of the CVODE instance `memory`, stopped at time t, from `rate` = f(t, y, u+). Returns
// false, changing nothing, where it does not: not BDF, no step taken since the last
// (re)initialization, or not stopped at t.
bool continueWithRate(void* memory, double t, N_Vector rate);

}  // namespace orbiflex
