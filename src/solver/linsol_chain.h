/* linsol_chain — IDA's direct linear solver for long chains, from the
 * chain's structure.
 *
 * In link-vector coordinates every DAE formulation's iteration matrix is
 * dense: the translational mass T_jk = mtail[max(j,k)] and the friction on
 * the tail velocities couple each link with all others.  Taking the
 * absolute velocities V = A u (A lower triangular ones: u_k = V_k - V_{k-1})
 * as the unknowns of the u block and combining the u rows by A^-T (row j
 * minus row j+1), those couplings cancel exactly — the same floating-point
 * entries are subtracted — and with the unknowns ordered link by link what
 * is left is a band a few links wide.  Setup transforms IDA's dense matrix
 * and factors the band with SUNDIALS' band LU (SUNLinSol_Band); a solve
 * costs O(N) and a factorisation O(N) against O(N^2) and O(N^3) dense.
 *
 * The band's widths are read off the formulation's Jacobian at a generic
 * state when the solver is made.  Setup checks that every entry outside the
 * band is exactly zero and fails unrecoverably if one is not (a
 * difference-quotient Jacobian, say): use it with the analytic Jacobian
 * only.  Solutions agree with the dense LU's to rounding, not bit for bit.
 */
#ifndef PD_LINSOL_CHAIN_H
#define PD_LINSOL_CHAIN_H

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_nvector.h>

#include "model/model.h"

/* From this many links pd_run() uses the chain solver by default: below it
 * the dense LU of 6N unknowns is as fast, and short chains keep their
 * published step counts and errors bit for bit. */
#define PD_CHAIN_LS_MIN_LINKS 8

/* The solver for formulation form (formulation.h) of m; y is a template
 * vector of m->ny.  NULL if out of memory. */
SUNLinearSolver pd_linsol_chain(const pd_model* m, int form, N_Vector y, SUNContext ctx);

/* The band's lower and upper widths it found (for tests and benchmarks). */
void pd_linsol_chain_widths(SUNLinearSolver S, int* ml, int* mu);

#endif
