/* model_dae — the IDA family: one chain, four DAE formulations.
 *
 * All four use the unknowns y = (q, u, a, b) in the model's layout (ny) and
 * share the Lagrange equations; they differ in what stands in the a and b
 * slots and which constraint rows they keep:
 *   ha-index1  F = [q' - u - W nu'; M u' - h + W lam'; W^T u; g]   (a, b = lam, nu)
 *   ggl        F = [q' - u - W mu;  M u' - h + W lam;  W^T u; g]   (a, b = lam, mu)
 *   index1     F = [q' - u; M u' - h + W lam; W^T u' + (W^T)' u; b] (a = lam, b = 0)
 *   index3     F = [q' - u; M u' - h + W lam; g; b]                 (a = lam, b = 0)
 * ggl's mu carries ha-index1's sign for nu' (q' = u + W nu'), so the two are
 * comparable column by column.  Every function is pure; work holds ny doubles.
 */
#ifndef PD_MODEL_DAE_H
#define PD_MODEL_DAE_H

#include "model/model.h"

/* F(y, y') of formulation form (ny). */
void pd_dae_residual(int form, const pd_model* m, const double* y, const double* yp, double* F,
                     double* work);
/* dF/dy + cj dF/dy', dense column-major, leading dimension ny. */
void pd_dae_jacobian(int form, const pd_model* m, const double* y, const double* yp, double cj,
                     double* J, double* work);
/* IDA's id vector: 1 for the differential unknowns (q, u; and for ha-index1
 * lam/nu if they are kept in the error test), 0 for the others, which are
 * left out of the error test. */
void pd_dae_id(int form, const pd_model* m, int errtest_lam, int errtest_nu, double* id);
/* The formulation's consistent start from ha-index1's (y0, y0'). */
void pd_dae_initial(int form, const pd_model* m, const double* y0, const double* yp0, double* y,
                    double* yp);
/* The output in ha-index1's layout: (q, u, lam, nu) and their derivatives,
 * NaN for what the formulation does not have. */
void pd_dae_output(int form, const pd_model* m, const double* y, const double* yp, double* yo,
                   double* ypo);

/* What a solver failure of the formulation means, or NULL: index3's is
 * the expected result, not a bug. */
const char* pd_dae_failure_note(int form);

#endif
