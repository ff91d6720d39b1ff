#include "data/trajectory.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "data/fmt17.h"

static int add_col(pd_traj* tr, const char* fmt, int i)
{
    char buf[64];
    snprintf(buf, sizeof buf, fmt, i);
    tr->name[tr->ncol] = strdup(buf);
    tr->col[tr->ncol] = calloc((size_t)tr->cap, sizeof(double));
    if (!tr->name[tr->ncol] || !tr->col[tr->ncol]) {
        free(tr->name[tr->ncol]);
        free(tr->col[tr->ncol]);
        return -ENOMEM;
    }
    tr->ncol++;
    return 0;
}

int pd_traj_init(pd_traj* tr, int nlink, int cap)
{
    memset(tr, 0, sizeof(*tr));
    if (nlink < 1 || cap < 1) return -EINVAL;
    tr->nlink = nlink;
    tr->njoint = nlink - 1;
    tr->cap = cap;
    // t, 2N q, 2N u, N lam, N nu, N lam', N nu', N constraints, 4 energies, N-1 torques
    // + dissipated, 2N absolute positions, N angles, N rates
    int ncol_max = 1 + 4 * nlink + 5 * nlink + 4 + tr->njoint + 1 + 4 * nlink;
    tr->name = calloc((size_t)ncol_max, sizeof(char*));
    tr->col = calloc((size_t)ncol_max, sizeof(double*));
    tr->scratch = malloc(sizeof(double) * (size_t)nlink);
    if (!tr->name || !tr->col || !tr->scratch) goto fail;
    static const char* const energy[4] = { "kinetic", "potential", "spring", "total" };
    int r = 0;
    tr->c_t = tr->ncol;
    r |= add_col(tr, "t", 0);
    tr->c_q = tr->ncol;
    for (int i = 1; i <= nlink; i++) r |= add_col(tr, "x%d", i) | add_col(tr, "y%d", i);
    tr->c_u = tr->ncol;
    for (int i = 1; i <= nlink; i++) r |= add_col(tr, "x%dd", i) | add_col(tr, "y%dd", i);
    tr->c_lam = tr->ncol;
    for (int i = 1; i <= nlink; i++) r |= add_col(tr, "lam%d", i);
    tr->c_nu = tr->ncol;
    for (int i = 1; i <= nlink; i++) r |= add_col(tr, "nu%d", i);
    tr->c_lamd = tr->ncol;
    for (int i = 1; i <= nlink; i++) r |= add_col(tr, "lam%dd", i);
    tr->c_nud = tr->ncol;
    for (int i = 1; i <= nlink; i++) r |= add_col(tr, "nu%dd", i);
    tr->c_constraint = tr->ncol;
    for (int i = 1; i <= nlink; i++) r |= add_col(tr, "constraint%d", i);
    tr->c_energy = tr->ncol;
    for (int i = 0; i < 4; i++) r |= add_col(tr, energy[i], 0);
    tr->c_dissipated = tr->ncol;
    r |= add_col(tr, "dissipated", 0);
    tr->c_torque = tr->ncol;
    for (int j = 1; j <= tr->njoint; j++) r |= add_col(tr, "torque_dir%d", j);
    tr->c_abs = tr->ncol;
    for (int i = 1; i <= nlink; i++) r |= add_col(tr, "X%d", i) | add_col(tr, "Y%d", i);
    tr->c_theta = tr->ncol;
    for (int i = 1; i <= nlink; i++) r |= add_col(tr, "theta%d", i);
    tr->c_omega = tr->ncol;
    for (int i = 1; i <= nlink; i++) r |= add_col(tr, "omega%d", i);
    if (r) goto fail;
    return 0;
fail:
    pd_traj_free(tr);
    return -ENOMEM;
}

void pd_traj_free(pd_traj* tr)
{
    for (int c = 0; c < tr->ncol; c++) {
        free(tr->name[c]);
        free(tr->col[c]);
    }
    free(tr->name);
    free(tr->col);
    free(tr->scratch);
    memset(tr, 0, sizeof(*tr));
}

int pd_traj_find(const pd_traj* tr, const char* name)
{
    for (int c = 0; c < tr->ncol; c++)
        if (strcmp(tr->name[c], name) == 0) return c;
    return -1;
}

int pd_traj_append(pd_traj* tr, const pd_model* m, double t, const double* y, const double* yp)
{
    return pd_traj_append_w(tr, m, t, y, yp, NAN);
}

int pd_traj_append_w(pd_traj* tr, const pd_model* m, double t, const double* y, const double* yp,
                     double dissipated)
{
    if (tr->nrow >= tr->cap) return -ENOSPC;
    const int r = tr->nrow++, N = m->nlink;
    tr->col[tr->c_t][r] = t;
    for (int i = 0; i < m->nq; i++) {
        tr->col[tr->c_q + i][r] = y[m->iq + i];
        tr->col[tr->c_u + i][r] = y[m->iu + i];
    }
    pd_constraints(m, y + m->iq, tr->scratch);
    for (int i = 0; i < N; i++) {
        tr->col[tr->c_lam + i][r] = y[m->ilam + i];
        tr->col[tr->c_nu + i][r] = y[m->inu + i];
        tr->col[tr->c_lamd + i][r] = yp[m->ilam + i];
        tr->col[tr->c_nud + i][r] = yp[m->inu + i];
        tr->col[tr->c_constraint + i][r] = tr->scratch[i];
    }
    double e[PD_NENERGY];
    pd_energies(m, y, e);
    for (int k = 0; k < PD_NENERGY; k++) tr->col[tr->c_energy + k][r] = e[k];
    tr->col[tr->c_dissipated][r] = dissipated;
    const double deg = 180.0 / M_PI;
    double X = 0, Y = 0;
    for (int i = 0; i < N; i++) {
        double x = y[m->iq + 2 * i], yy = y[m->iq + 2 * i + 1];
        double xd = y[m->iu + 2 * i], yd = y[m->iu + 2 * i + 1];
        X += x;
        Y += yy;
        tr->col[tr->c_abs + 2 * i][r] = X;
        tr->col[tr->c_abs + 2 * i + 1][r] = Y;
        // From the downward vertical, counter-clockwise: (x, y) = l (sin th, -cos th).
        double th = atan2(x, -yy) * deg;
        if (r > 0 && isfinite(th)) {
            // Continuous in time: the turn nearest to the previous sample.
            double prev = tr->col[tr->c_theta + i][r - 1];
            if (isfinite(prev)) th += 360.0 * nearbyint((prev - th) / 360.0);
        }
        tr->col[tr->c_theta + i][r] = th;
        tr->col[tr->c_omega + i][r] = (x * yd - yy * xd) / (x * x + yy * yy) * deg;
    }
    pd_joint_hz(m, y + m->iq, tr->scratch);
    // The example's Piecewise: +1 if h > 0 else -1 (h = 0 gives -1).
    for (int j = 0; j < m->njoint; j++) tr->col[tr->c_torque + j][r] = tr->scratch[j] > 0 ? 1.0 : -1.0;
    return 0;
}

int pd_traj_write_csv(const pd_traj* tr, FILE* fp)
{
    for (int c = 0; c < tr->ncol; c++) fprintf(fp, "%s%s", c ? "," : "", tr->name[c]);
    fputc('\n', fp);
    // Rows formatted into one buffer (pd_fmt17: "%.17g", byte for byte) and
    // written in large blocks: printf's formatting was 80 % of a long run.
    enum { BUF = 1 << 16 };
    char buf[BUF];
    size_t n = 0;
    for (int r = 0; r < tr->nrow; r++) {
        for (int c = 0; c < tr->ncol; c++) {
            if (n + 40 > BUF) {
                fwrite(buf, 1, n, fp);
                n = 0;
            }
            if (c) buf[n++] = ',';
            // NaN = a value the formulation does not have: an empty field.
            if (!isnan(tr->col[c][r])) n += (size_t)pd_fmt17(tr->col[c][r], buf + n);
        }
        buf[n++] = '\n';
    }
    fwrite(buf, 1, n, fp);
    return ferror(fp) || fflush(fp) != 0 ? (errno ? -errno : -EIO) : 0;
}
