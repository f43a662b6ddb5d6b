// Carrying CVODE's BDF history through a jump of the right-hand side (an input held by a
// zero-order hold changed at a communication point), instead of restarting it at order 1.
//
// CVODE keeps the solution as a Nordsieck array z_j = h^j / j! y^(j)(t_n), j = 0..q (h the step the
// array is scaled with, CVODE's hscale). At t_n the input jumps from u- to u+: the solution y stays
// continuous (z_0 is kept: CVODE stopped at t_n exactly), its rate jumps by
//   Delta f = f(t_n, y, u+) - f(t_n, y, u-),
// and z_1 += h Delta f makes z_1 = h y'(t_n+) again (two right-hand sides). The higher z_j are
// kept: the jumps of y'', y''', ... (J^(j-1) Delta f to first order, J = df/dy) are left to CVODE's
// error test, which sees them as a larger local error and shortens the next steps, at the order
// it ran at. Measured (insat2 + qclc sampled every 1 s, 4308 s, rtol 1e-8; the plant driven by the
// loop's torques against the restart's run at rtol 1e-12; cosimulation.hpp has the table):
// correcting z_2..z_q too, by h^j / j! J^(j-1) Delta f (the last Jacobian, or fresh difference
// quotients) takes 49 % fewer right-hand sides than the restart but drifts 3.7e-7 rad off, as does
// the polynomial through the jumped solutions' values at the past steps (7.6e-7 rad); the error test
// does not see an error the corrected history makes. Only z_1 keeps the accuracy (2.0e-10 rad, the
// restart 5.2e-10) at 29 % fewer right-hand sides.
// This reads and writes CVODE's internal memory (cvode_impl.h): it is pinned to the CVODE the FMU
// compiles (build.sh: SUNDIALS 6.4.1).
#pragma once
#include <nvector/nvector_serial.h>

namespace orbiflex {

// Corrects the history of the CVODE instance `memory`, stopped at time t, for the jump `rateJump`
// = Delta f of its right-hand side there. Returns false, changing nothing, where it does not: not
// BDF, no step taken since the last (re)initialization, or not stopped at t.
bool correctHistoryForJump(void* memory, double t, N_Vector rateJump);

}  // namespace orbiflex
