#include "data/sensitivity.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "data/fmt17.h"

int pd_sens_table_init(pd_sens_table* st, const pd_model* m, int nparam, const pd_sens_param* param,
                       int cap)
{
    memset(st, 0, sizeof *st);
    st->nparam = nparam;
    st->nstate = 2 * m->nq;
    st->ncol = 1 + nparam * st->nstate;
    st->cap = cap;
    st->name = calloc((size_t)st->ncol, sizeof(char*));
    st->col = calloc((size_t)st->ncol, sizeof(double*));
    st->param = malloc(sizeof(pd_sens_param) * (size_t)(nparam > 0 ? nparam : 1));
    if (!st->name || !st->col || !st->param) goto nomem;
    memcpy(st->param, param, sizeof(pd_sens_param) * (size_t)nparam);
    for (int c = 0; c < st->ncol; c++) {
        char buf[64], pn[32];
        if (c == 0) {
            snprintf(buf, sizeof buf, "t");
        } else {
            int j = (c - 1) / st->nstate, k = (c - 1) % st->nstate;
            int link = (k % m->nq) / 2 + 1;
            snprintf(buf, sizeof buf, "d%s%d%s/d%s", k % 2 ? "y" : "x", link, k >= m->nq ? "d" : "",
                     pd_sens_name(&param[j], pn, sizeof pn));
        }
        st->name[c] = strdup(buf);
        st->col[c] = malloc(sizeof(double) * (size_t)(cap > 0 ? cap : 1));
        if (!st->name[c] || !st->col[c]) goto nomem;
    }
    return 0;
nomem:
    pd_sens_table_free(st);
    return -ENOMEM;
}

void pd_sens_table_free(pd_sens_table* st)
{
    for (int c = 0; st->name && c < st->ncol; c++) free(st->name[c]);
    for (int c = 0; st->col && c < st->ncol; c++) free(st->col[c]);
    free(st->name);
    free(st->col);
    free(st->param);
    memset(st, 0, sizeof *st);
}

int pd_sens_table_append(pd_sens_table* st, const pd_model* m, double t, const double* s)
{
    if (st->nrow >= st->cap) return -ENOSPC;
    int r = st->nrow++;
    st->col[0][r] = t;
    for (int j = 0; j < st->nparam; j++) {
        const double* v = s + (size_t)j * (size_t)m->ny;
        for (int k = 0; k < st->nstate; k++)
            st->col[1 + j * st->nstate + k][r] = k < m->nq ? v[m->iq + k] : v[m->iu + k - m->nq];
    }
    return 0;
}

int pd_sens_table_write_csv(const pd_sens_table* st, FILE* fp)
{
    for (int c = 0; c < st->ncol; c++) {
        fputs(st->name[c], fp);
        fputc(c + 1 < st->ncol ? ',' : '\n', fp);
    }
    char buf[40];
    for (int r = 0; r < st->nrow; r++)
        for (int c = 0; c < st->ncol; c++) {
            double v = st->col[c][r];
            if (isfinite(v)) {
                pd_fmt17(v, buf);
                fputs(buf, fp);
            }
            fputc(c + 1 < st->ncol ? ',' : '\n', fp);
        }
    return ferror(fp) || fflush(fp) != 0 ? (errno ? -errno : -EIO) : 0;
}

double pd_sens_table_qnorm(const pd_sens_table* st, int j, int r)
{
    double s = 0;
    for (int k = 0; k < st->nstate / 2; k++) {
        double v = st->col[1 + j * st->nstate + k][r];
        s += v * v;
    }
    return sqrt(s);
}
