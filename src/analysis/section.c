#include "analysis/analysis.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pd_error.h"

#define DEG (180.0 / M_PI)

int pd_section_points_init(pd_section_points* p, int nlink)
{
    memset(p, 0, sizeof *p);
    p->nlink = nlink;
    return nlink > 0 ? 0 : PD_ERR_INPUT;
}

void pd_section_points_free(pd_section_points* p)
{
    free(p->t);
    free(p->theta);
    free(p->omega);
    memset(p, 0, sizeof *p);
}

void pd_phase_angles(const pd_model* m, const double* y, double* theta, double* omega)
{
    for (int i = 0; i < m->nlink; i++) {
        double x = y[m->iq + 2 * i], yy = y[m->iq + 2 * i + 1];
        double xd = y[m->iu + 2 * i], yd = y[m->iu + 2 * i + 1];
        double r2 = x * x + yy * yy;
        theta[i] = atan2(x, -yy) * DEG;  // from the downward vertical, ccw: (-180, 180]
        omega[i] = r2 > 0 ? (x * yd - yy * xd) / r2 * DEG : 0.0;
    }
}

double pd_section_g(void* user, const double* q, const double* u)
{
    const pd_section_ctx* c = user;
    const pd_section_term* s = &c->sec->surface;
    int i = s->link;
    double x = q[2 * i], y = q[2 * i + 1], r = hypot(x, y);
    if (!(r > 0)) return 1.0;
    if (s->var == PD_VAR_THETA) {
        // x = l sin(theta), y = -l cos(theta): sin(theta - c) = (x cos c + y sin c) / l
        double a = s->value / DEG;
        return (x * cos(a) + y * sin(a)) / r;
    }
    return (x * u[2 * i + 1] - y * u[2 * i]) / (r * r) - s->value / DEG;
}

static double wrap_deg(double a)
{
    double w = fmod(a, 360.0);
    if (w > 180.0) w -= 360.0;
    if (w <= -180.0) w += 360.0;
    return w;
}

static int append(pd_section_points* p, double t, const double* th, const double* om)
{
    if (p->n == p->cap) {
        int cap = p->cap ? 2 * p->cap : 256;
        double* nt = realloc(p->t, sizeof(double) * (size_t)cap);
        if (!nt) return PD_ERR_NOMEM;
        p->t = nt;
        double* a = realloc(p->theta, sizeof(double) * (size_t)cap * (size_t)p->nlink);
        if (!a) return PD_ERR_NOMEM;
        p->theta = a;
        double* b = realloc(p->omega, sizeof(double) * (size_t)cap * (size_t)p->nlink);
        if (!b) return PD_ERR_NOMEM;
        p->omega = b;
        p->cap = cap;
    }
    p->t[p->n] = t;
    memcpy(p->theta + (size_t)p->n * (size_t)p->nlink, th, sizeof(double) * (size_t)p->nlink);
    memcpy(p->omega + (size_t)p->n * (size_t)p->nlink, om, sizeof(double) * (size_t)p->nlink);
    p->n++;
    return 0;
}

void pd_section_hit(void* user, double t, const double* y, const double* yp, int dir)
{
    (void)yp; (void)dir;
    pd_section_ctx* c = user;
    const pd_model* m = c->m;
    double thb[64], omb[64];
    double* th = m->nlink <= 64 ? thb : malloc(sizeof(double) * 2 * (size_t)m->nlink);
    if (!th) {
        c->pts->nomem = 1;
        return;
    }
    double* om = m->nlink <= 64 ? omb : th + m->nlink;
    pd_phase_angles(m, y, th, om);
    const pd_section* s = c->sec;
    int ok = 1;
    // sin(theta - c) is zero at c and at c + 180: the surface is the first.
    if (s->surface.var == PD_VAR_THETA && !(fabs(wrap_deg(th[s->surface.link] - s->surface.value)) < 90.0)) ok = 0;
    for (int k = 0; ok && k < s->ncond; k++) {
        const pd_section_term* d = &s->cond[k];
        double v = d->var == PD_VAR_THETA ? th[d->link] : om[d->link];
        if (!(d->op > 0 ? v > d->value : v < d->value)) ok = 0;
    }
    if (ok && !c->pts->nomem && append(c->pts, t, th, om) < 0) c->pts->nomem = 1;
    if (!ok) c->pts->rejected++;
    if (th != thb) free(th);
}

int pd_section_write_csv(const pd_section_points* p, FILE* fp)
{
    fputs("t", fp);
    for (int i = 0; i < p->nlink; i++) fprintf(fp, ",theta%d", i + 1);
    for (int i = 0; i < p->nlink; i++) fprintf(fp, ",omega%d", i + 1);
    fputc('\n', fp);
    for (int r = 0; r < p->n; r++) {
        fprintf(fp, "%.17g", p->t[r]);
        for (int i = 0; i < p->nlink; i++) fprintf(fp, ",%.17g", p->theta[(size_t)r * (size_t)p->nlink + (size_t)i]);
        for (int i = 0; i < p->nlink; i++) fprintf(fp, ",%.17g", p->omega[(size_t)r * (size_t)p->nlink + (size_t)i]);
        fputc('\n', fp);
    }
    return ferror(fp) || fflush(fp) != 0 ? (errno ? -errno : -EIO) : 0;
}

static size_t term(const pd_section_term* t, char* buf, size_t size)
{
    int n = snprintf(buf, size, "%s%d %s %g %s", t->var == PD_VAR_THETA ? "θ" : "ω", t->link + 1,
                     t->op == 0 ? "=" : t->op > 0 ? "&gt;" : "&lt;", t->value,
                     t->var == PD_VAR_THETA ? "deg" : "deg/s");
    return n < 0 ? 0 : (size_t)n;
}

void pd_section_describe(const pd_section* sec, char* buf, size_t size)
{
    size_t o = term(&sec->surface, buf, size);
    for (int k = 0; k < sec->ncond && o + 2 < size; k++) {
        o += (size_t)snprintf(buf + o, size - o, ", ");
        if (o < size) o += term(&sec->cond[k], buf + o, size - o);
    }
}
