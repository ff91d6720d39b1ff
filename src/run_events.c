#include "run_events.h"

#include <math.h>
#include <stdlib.h>

#include "pd_error.h"

/* Relative width of the band around zero in which a root function counts
 * as positive: a few hundred ulps of its scale. */
#define ROOT_NOISE 1e-13

int pd_run_nroots(const pd_model* m, int has_spring, int flips)
{
    return m->njoint * (has_spring ? 2 : 1) + (flips ? m->nlink : 0);
}

void pd_run_roots(const pd_model* m, int has_spring, int flips, const double* q, double* g)
{
    const int nj = m->njoint;
    pd_joint_hz(m, q, g);
    for (int j = 0; j < nj; j++)
        if (fabs(g[j]) <= ROOT_NOISE * m->jointlen[j]) g[j] = ROOT_NOISE * m->jointlen[j];
    double* gn = g + nj;
    if (has_spring) {
        pd_joint_dot(m, q, gn);
        for (int j = 0; j < nj; j++)
            if (fabs(gn[j]) <= ROOT_NOISE * m->jointlen[j]) gn[j] = ROOT_NOISE * m->jointlen[j];
        gn += nj;
    }
    // A flip: the link's x component crosses zero (the caller keeps only
    // crossings while the link points up).
    if (flips)
        for (int i = 0; i < m->nlink; i++)
            gn[i] = fabs(q[2 * i]) <= ROOT_NOISE * m->length[i] ? ROOT_NOISE * m->length[i] : q[2 * i];
}

int pd_run_add_event(pd_run_data* rd, double t, int joint, int kind, int dir)
{
    if (rd->nevent == rd->cap_event) {
        int cap = rd->cap_event ? 2 * rd->cap_event : 16;
        pd_run_event* e = realloc(rd->event, sizeof(*e) * (size_t)cap);
        if (!e) return PD_ERR_NOMEM;
        rd->event = e;
        rd->cap_event = cap;
    }
    rd->event[rd->nevent++] = (pd_run_event){ t, joint, kind, dir };
    return 0;
}
