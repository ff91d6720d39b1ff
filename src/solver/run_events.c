#include "solver/run_events.h"

#include <math.h>
#include <stdio.h>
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

int pd_run_check_streams(const pd_run_settings* s, int nstream, const pd_run_stream* streams,
                         pd_run_data* rd)
{
    for (int k = 0; k < nstream; k++)
        for (int i = 0; i < streams[k].n; i++) {
            double ti = streams[k].t[i];
            if (!(ti >= s->t0 && ti <= s->tf) || (i > 0 && ti < streams[k].t[i - 1])) {
                snprintf(rd->message, sizeof rd->message, "output time %d of stream %d (%.17g) is "
                         "outside [t0, tf] = [%.17g, %.17g] or out of order", i, k, ti, s->t0, s->tf);
                return PD_ERR_INPUT;
            }
        }
    return 0;
}

int pd_run_start_events(const pd_model* m, double t0, const double* y0, pd_run_data* rd)
{
    for (int j = 0; j < m->njoint; j++) {
        const double* q = y0 + m->iq + 2 * j;
        if (q[0] * q[2] + q[1] * q[3] < 0 && pd_run_add_event(rd, t0, j, PD_EVENT_RIGHT_ANGLE, -1) < 0)
            return PD_ERR_NOMEM;
    }
    return 0;
}

double pd_run_next_time(const pd_run_settings* s, int nstream, const pd_run_stream* streams,
                        const int* next)
{
    double tout = INFINITY;
    for (int k = 0; k < nstream; k++)
        if (next[k] < streams[k].n) tout = fmin(tout, streams[k].t[next[k]]);
    return tout == INFINITY ? tout : fmin(tout, s->tf);
}

void pd_run_note_error(pd_run_data* rd, int code, const char* function, const char* msg)
{
    if (code < 0 || rd->message[0] == 0) snprintf(rd->message, sizeof rd->message, "%s: %s", function, msg);
}

int pd_run_interrupted(pd_run_data* rd, double t)
{
    rd->interrupted = 1;
    snprintf(rd->message, sizeof rd->message, "interrupted at t = %.17g", t);
    snprintf(rd->reason, sizeof rd->reason, "interrupted");
    return PD_ERR_INTERRUPTED;
}
