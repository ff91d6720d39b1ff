/* Consistent start: the example's y' (reference vp0), hidden constraints,
 * projection of small offsets, refusal of large ones. */
#include <math.h>
#include <string.h>

#include "model/model.h"
#include "pd_error.h"
#include "model/start.h"
#include "tap.h"

int main(void)
{
    static const double vp0[12] = { 1, -1, 1, -1, 3.165261639866083, -4.579475202239179,
                                    0.06736690302397874, -1.481580465397074, -2.718358761720019,
                                    -1.234179380860008, 0, 0 };
    double mass[2] = { 1, 1 }, len[2] = { 2, 2 };
    pd_model m;
    pd_model_init(&m, 2, mass, len, 9.81, 0.0, 17.5);
    double s2 = 1.4142135623730951;
    double pos[4] = { s2, s2, s2, s2 }, vel[4] = { 1, -1, 1, -1 };
    double y[12], yp[12];
    pd_start_report rep;
    char err[512] = "";
    ok(pd_start(&m, pos, vel, y, yp, &rep, err, sizeof err) == 0, "seed start: %s", err);
    double worst = 0;
    for (int i = 0; i < 12; i++) worst = fmax(worst, fabs(yp[i] - vp0[i]));
    ok(worst <= 1e-12, "y' equals the reference vp0 to 1e-12 (%.3g)", worst);
    ok(yp[10] == 0 && yp[11] == 0, "nu' = 0");
    ok(rep.res_F <= 1e-13, "|F(t0)| = %.3g", rep.res_F);
    ok(rep.res_Wq <= 1e-13 && rep.res_Wu_dot <= 1e-12, "hidden constraints |W^T q'| = %.3g, |d/dt W^T u| = %.3g",
       rep.res_Wq, rep.res_Wu_dot);

    // A small offset is projected and reported.
    double pos2[4] = { s2 * 1.0004, s2 * 1.0004, s2, s2 * 0.9998 };
    double vel2[4] = { 1.2, -1, 1, -1 };
    ok(pd_start(&m, pos2, vel2, y, yp, &rep, err, sizeof err) == 0, "offset 4e-4 accepted");
    ok(rep.projected && fabs(rep.pos_offset - 4e-4) < 1e-6, "projection reported (offset %.3g)", rep.pos_offset);
    double g0 = y[0] * y[0] + y[1] * y[1] - 4, g1 = y[2] * y[2] + y[3] * y[3] - 4;
    ok(fabs(g0) < 1e-14 && fabs(g1) < 1e-14, "projected onto g = 0 (%.3g, %.3g)", g0, g1);
    double wu = y[0] * y[4] + y[1] * y[5];
    ok(fabs(wu) < 1e-14 && rep.vel_offset > 0.05, "velocity projected onto W^T u = 0 (%.3g)", wu);
    ok(rep.res_F < 1e-12 && rep.res_Wu_dot < 1e-12, "start consistent after projection");

    // A large offset is an input error naming the link.
    double pos3[4] = { s2, s2, s2 * 1.01, s2 };
    int rc = pd_start(&m, pos3, vel, y, yp, &rep, err, sizeof err);
    ok(rc == PD_ERR_INPUT && strstr(err, "link 2") && strstr(err, "x2"), "0.5%% off refused: %s", err);
    pd_model_free(&m);

    // A chain of three links at rest hanging down: u' = 0, lam' carries the weight.
    double mass3[3] = { 1, 2, 3 }, len3[3] = { 1, 1, 1 };
    pd_model_init(&m, 3, mass3, len3, 9.81, 0.1, 2.0);
    double pos4[6] = { 0, -1, 0, -1, 0, -1 }, vel4[6] = { 0 };
    double y3[18], yp3[18];
    ok(pd_start(&m, pos4, vel4, y3, yp3, &rep, err, sizeof err) == 0, "3 links at rest");
    double acc = 0;
    for (int i = 0; i < 6; i++) acc = fmax(acc, fabs(yp3[6 + i]));
    ok(acc < 1e-14, "at rest: u' = 0 (%.3g)", acc);
    // F_y of link 1: g*mtail + 2*y1*lam1' = 0 with y1 = -1 -> lam1' = g*6/2
    ok(fabs(yp3[12] - 9.81 * 6 / 2) < 1e-12, "lam1' balances the weight of the chain (%.6f)", yp3[12]);
    pd_model_free(&m);
    return tap_done();
}
