/* sweep_fig — figures of a sweep table.
 *
 * One varied key (grid): every metric against it, one panel each.  Two
 * varied keys (grid): a heatmap per metric, the first key across, the second
 * up, viridis with a colorbar in the metric's units, and failed runs (and
 * runs without the event a time measures) in the NaN colour the legend
 * names.  Logspace keys are drawn over their exponents; lists that are not
 * evenly spaced numbers over their positions.  Other sweeps (zip, random,
 * three or more keys) have no figures: the table is the result.
 */
#include "sweep/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figures/figures.h"
#include "io/afile.h"
#include "plot/canvas.h"
#include "pd_error.h"
#include "plot/plot.h"
#include "plot/plot_image.h"
#include "plot/text.h"

typedef struct metric {
    const char* col;     // column of sweep.csv
    const char* label;   // markup
    const char* brief;   // a panel's y label (markup)
    const char* units;   // markup or NULL
    const char* nan;     // what a NaN cell means
    int         log;     // log scale when every value is positive
} metric;

static const metric metrics[] = {
    { "first_flip_t", "time to the first flip", "first flip", "s", "no flip by t<sub>f</sub>, or failed run", 1 },
    { "energy_deviation", "energy deviation", "ΔE", "J", "failed run", 1 },
    { "steps", "IDA steps", "steps", NULL, "failed run", 0 },
    { "torque_switches", "torque switches", "switches", NULL, "failed run", 0 },
    { "first_switch_t", "first torque switch", "1st switch", "s", "no switch, or failed run", 0 },
    { "max_abs_constraint", "max |g|", "max |g|", "m<sup>2</sup>", "failed run", 1 },
    { "t_end", "end time", "t<sub>end</sub>", "s", "failed run", 0 },
    /* [analysis] lyapunov (issue 19): drawn only when the runs have them */
    { "ftle", "finite-time Lyapunov exponent", "FTLE", "1/s", "no tangent dynamics, or failed run", 0 },
    { "lyapunov_max", "largest Lyapunov exponent", "λ<sub>max</sub>", "1/s", "no tangent dynamics, or failed run", 0 },
};
enum { NMETRIC = sizeof metrics / sizeof metrics[0], NMETRIC_BASE = NMETRIC - 2 };

/* Field f of a CSV line [p, e) as a number; NaN when empty or not a number. */
static double field_num(const char* p, const char* e, int f)
{
    int k = 0, quoted = 0;
    for (; p < e && k < f; p++) {
        if (*p == '"') quoted = !quoted;
        else if (*p == ',' && !quoted) k++;
    }
    if (k < f || p >= e || *p == ',' || *p == '\n') return NAN;
    char* end;
    double v = strtod(p, &end);
    return end == p || (*end != ',' && *end != '\n') ? NAN : v;
}

/* A failed run's numbers stand for nothing: its cells are NaN. */
static int failed_row(const char* s, int nkey)
{
    int fi = 0, q = 0;
    for (; *s && *s != '\n'; s++) {
        if (*s == '"') q = !q;
        else if (*s == ',' && !q && ++fi == nkey + 1) break;
    }
    return *s == ',' && strncmp(s + 1, "false", 5) == 0;
}

static int column(const char* header, const char* name)
{
    const char* p = header;
    for (int k = 0; *p && *p != '\n'; k++) {
        const char* q = p;
        while (*q && *q != ',' && *q != '\n') q++;
        if ((size_t)(q - p) == strlen(name) && strncmp(p, name, (size_t)(q - p)) == 0) return k;
        if (*q != ',') break;
        p = q + 1;
    }
    return -1;
}

/* Units of the keys people sweep most, for axis labels ("" if none). */
static const char* key_units(const char* name)
{
    static const struct { const char* prefix; const char* units; } u[] = {
        { "initial.theta", " [deg]" }, { "initial.omega", " [deg/s]" }, { "model.spring", " [N·m/rad]" },
        { "model.friction", " [N·s/m]" }, { "model.gravity", " [m/s<sup>2</sup>]" }, { "model.mass", " [kg]" },
        { "model.length", " [m]" }, { "solver.tf", " [s]" }, { "solver.t0", " [s]" },
    };
    for (size_t i = 0; i < sizeof u / sizeof *u; i++)
        if (strncmp(name, u[i].prefix, strlen(u[i].prefix)) == 0) return u[i].units;
    return "";
}

/* Axis coordinates of key k's values and their cell extent; label in buf. */
static void axis(const pd_sweep_key* key, double* c, double ext[2], char* label, size_t size)
{
    int n = key->n, numeric = 1;
    for (int i = 0; i < n; i++) numeric &= isfinite(pd_sweep_key_num(key, i));
    int uniform = numeric;
    if (key->kind == PD_SPEC_LOG) {
        for (int i = 0; i < n; i++) c[i] = log10(pd_sweep_key_num(key, i));
        snprintf(label, size, "log<sub>10</sub> %s%s", key->name, key_units(key->name));
    } else if (numeric) {
        for (int i = 0; i < n; i++) c[i] = pd_sweep_key_num(key, i);
        snprintf(label, size, "%s%s", key->name, key_units(key->name));
    } else {
        for (int i = 0; i < n; i++) c[i] = i;
        snprintf(label, size, "%s (position in its list)", key->name);
    }
    double step = n > 1 ? (c[n - 1] - c[0]) / (n - 1) : 1;
    for (int i = 1; i < n && uniform; i++) uniform = fabs(c[i] - c[0] - i * step) <= 1e-9 * fabs(c[n - 1] - c[0]);
    if (!uniform || step == 0) {
        for (int i = 0; i < n; i++) c[i] = i;
        snprintf(label, size, "%s (position in its list)", key->name);
        step = 1;
    }
    ext[0] = c[0] - step / 2;
    ext[1] = c[n - 1] + step / 2;
}

static int write_all(pdp_figure* f, const pd_sweep_def* d, const char* dir, const char* base, int* nfig,
                     char* err, size_t errlen)
{
    const pd_figure_format* fm = pd_figure_formats;
    for (int k = 0; k < PD_FIGURE_NFORMATS; k++) {
        if (!(d->formats & fm[k].bit)) continue;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s.%s", dir, base, pdr_format_ext(fm[k].fmt));
        int r = pdp_figure_write(f, path, fm[k].fmt, err, errlen);
        if (r < 0) return pd_err_from_render(r);
        (*nfig)++;
    }
    return 0;
}

int pd_sweep_figures(const pd_sweep_def* d, const char* csv, size_t len, const char* dir,
                     const char* font_file, int* nfig, char* err, size_t errlen)
{
    *nfig = 0;
    // The varied keys: those of more than one value.
    int kv[2], nv = 0;
    for (int k = 0; k < d->nkey; k++)
        if (d->key[k].n > 1) {
            if (nv == 2) return 0;
            kv[nv++] = k;
        }
    if (d->mode != PD_SWEEP_GRID || nv == 0 || !d->formats) return 0;
    const pd_sweep_key* kx = &d->key[kv[0]];
    const pd_sweep_key* ky = nv == 2 ? &d->key[kv[1]] : NULL;
    int rc = PD_ERR_NOMEM;
    long n = d->count;
    const char** line = malloc(sizeof(char*) * (size_t)n);
    double* v = malloc(sizeof(double) * (size_t)n);
    double* z = malloc(sizeof(double) * (size_t)n);
    double* cx = malloc(sizeof(double) * (size_t)kx->n);
    double* cy = ky ? malloc(sizeof(double) * (size_t)ky->n) : NULL;
    double* xs = malloc(sizeof(double) * (size_t)n);
    pdr_text* text = NULL;
    if (!line || !v || !z || !cx || !xs || (ky && !cy)) goto fail;
    const char* p = memchr(csv, '\n', len);
    for (long i = 0; i < n; i++) {
        line[i] = p + 1;
        p = memchr(p + 1, '\n', (size_t)(csv + len - p - 1));
    }
    int mr = pdr_mkdirs(dir);
    if (mr < 0) {
        rc = pd_err_errno(-mr, err, errlen, "%s: cannot create the figures directory", dir);
        goto fail;
    }
    if (pdr_text_create(&text, font_file, err, errlen) < 0) {
        rc = PD_ERR_RENDER;
        goto fail;
    }
    char xl[300], yl[300];
    double ex[2], ey[2] = { 0, 1 };
    axis(kx, cx, ex, xl, sizeof xl);
    if (ky) axis(ky, cy, ey, yl, sizeof yl);
    pdp_figure_settings fs;
    pdp_figure_default_settings(&fs);
    fs.width = d->fig_width;
    fs.dpi = d->dpi;
    fs.xlabel = xl;
    pdp_figure* f = NULL;
    if (!ky) {
        fs.height = d->fig_width * 9 / 8;
        char title[400];
        snprintf(title, sizeof title, "Sweep over %s (%ld runs)", kx->name, n);
        fs.title = title;
        if (pdp_figure_create(&f, text, &fs) < 0) goto fail;
        int m1 = kx->n - 1;
        pdp_figure_set_xlimits(f, fmin(cx[0], cx[m1]), fmax(cx[0], cx[m1]));
        for (long i = 0; i < n; i++) xs[i] = cx[pd_sweep_value_index(d, i, kv[0])];
        for (int m = 0; m < NMETRIC_BASE - 1; m++) {
            int col = column(csv, metrics[m].col);
            int pos = 1;
            for (long i = 0; i < n; i++) {
                v[i] = failed_row(line[i], d->nkey) ? NAN : field_num(line[i], csv + len, col);
                pos &= !(v[i] <= 0);
            }
            pdp_panel* pn = pdp_figure_add_panel(f);
            char yl1[200];
            snprintf(yl1, sizeof yl1, "%s%s%s%s", metrics[m].brief, metrics[m].units ? " [" : "",
                     metrics[m].units ? metrics[m].units : "", metrics[m].units ? "]" : "");
            pdp_panel_set_ylabel(pn, yl1);
            if (metrics[m].log && pos) pdp_panel_set_yscale(pn, PDP_SCALE_LOG);
            pdp_panel_line(pn, xs, v, (int)n, NULL, NULL);
        }
        char base[300];
        snprintf(base, sizeof base, "sweep_%s", kx->name);
        rc = write_all(f, d, dir, base, nfig, err, errlen);
        pdp_figure_destroy(f);
        if (rc < 0) goto fail;
    } else {
        int nx = kx->n, ny = ky->n;
        fs.height = d->fig_width * 7 / 8;
        for (int m = 0; m < NMETRIC; m++) {
            int col = column(csv, metrics[m].col);
            int pos = 1, any = 0;
            for (long i = 0; i < n; i++) {
                double val = field_num(line[i], csv + len, col);
                if (failed_row(line[i], d->nkey)) val = NAN;
                int a = pd_sweep_value_index(d, i, kv[0]), b = pd_sweep_value_index(d, i, kv[1]);
                z[(long)b * nx + a] = val;
                pos &= !(val <= 0);
                any |= isfinite(val);
            }
            if (m >= NMETRIC_BASE && !any) continue;
            char title[400];
            snprintf(title, sizeof title, "%s over %s and %s (%d × %d runs)", metrics[m].label, kx->name,
                     ky->name, nx, ny);
            fs.title = title;
            if (pdp_figure_create(&f, text, &fs) < 0) goto fail;
            pdp_panel* pn = pdp_figure_add_panel(f);
            pdp_panel_set_ylabel(pn, yl);
            pdp_colorscale cs;
            pdp_colorscale_default(&cs);
            if (metrics[m].log && pos && any) cs.scale = PDP_SCALE_LOG;
            pdp_panel_set_colorscale(pn, &cs);
            double ext[4] = { ex[0], ex[1], ey[0], ey[1] };
            pdp_panel_image(pn, z, nx, ny, ext, metrics[m].nan);
            pdp_panel_colorbar(pn, metrics[m].label, metrics[m].units);
            char base[64];
            snprintf(base, sizeof base, "heatmap_%s", metrics[m].col);
            rc = write_all(f, d, dir, base, nfig, err, errlen);
            pdp_figure_destroy(f);
            if (rc < 0) goto fail;
        }
    }
    rc = 0;
fail:
    if (rc == PD_ERR_NOMEM) snprintf(err, errlen, "out of memory drawing the sweep figures");
    if (text) pdr_text_destroy(text);
    free((void*)line);
    free(v);
    free(z);
    free(cx);
    free(cy);
    free(xs);
    return rc;
}
