#include "figures/figure_tangent.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figures/figures.h"
#include "pd_config.h"
#include "pd_error.h"
#include "plot/plot.h"

static void settings(const pd_scenario_figures* fig, pdp_figure_settings* fs, const char* title)
{
    pdp_figure_default_settings(fs);
    fs->width = fig->width;
    fs->height = fig->torque_height * 2 > 200 ? fig->torque_height * 2 : 200;
    fs->dpi = fig->dpi;
    fs->xlabel = "Time [s]";
    fs->title = title;
    fs->software = "pendulum " PD_VERSION;
}

static int build_sens(const pd_sens_table* st, pdr_text* text, const pd_scenario_figures* fig,
                      pdp_figure** out)
{
    pdp_figure_settings fs;
    settings(fig, &fs, "Forward sensitivities of the positions");
    int r = pdp_figure_create(out, text, &fs);
    if (r < 0) return r;
    pdp_panel* p = pdp_figure_add_panel(*out);
    if (!p) return pdp_figure_status(*out);
    pdp_panel_set_yscale(p, PDP_SCALE_LOG);
    pdp_panel_set_ylabel(p, "|∂<i>q</i>/∂<i>p</i>|");
    pdp_panel_add_note(p, "q = every x<sub>i</sub>, y<sub>i</sub>; per rad, rad/s, kg, m, m/s², N s/m, N m/rad");
    double* v = malloc(sizeof(double) * (size_t)(st->nrow > 0 ? st->nrow : 1));
    if (!v) return -ENOMEM;
    for (int j = 0; j < st->nparam; j++) {
        for (int k = 0; k < st->nrow; k++) v[k] = pd_sens_table_qnorm(st, j, k);
        char name[32];
        pd_sens_name(&st->param[j], name, sizeof name);
        pdp_style sty;
        pdp_style_default(&sty);
        sty.color = pdp_cycle_color(j);
        sty.dashed = j >= 10;
        pdp_panel_line(p, st->col[0], v, st->nrow, name, &sty);
    }
    free(v);
    return pdp_figure_status(*out);
}

static int build_lyap(const pd_run_data* rd, pdr_text* text, const pd_scenario_figures* fig,
                      pdp_figure** out)
{
    pdp_figure_settings fs;
    settings(fig, &fs, "Lyapunov exponents over [t<sub>0</sub>, t]");
    int r = pdp_figure_create(out, text, &fs);
    if (r < 0) return r;
    pdp_panel* p = pdp_figure_add_panel(*out);
    if (!p) return pdp_figure_status(*out);
    pdp_panel_set_ylabel(p, "exponent [1/s]");
    int n = rd->nlyap;
    double* t = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    double* a = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    double* b = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    if (!t || !a || !b) {
        free(t);
        free(a);
        free(b);
        return -ENOMEM;
    }
    for (int k = 0; k < n; k++) {
        t[k] = rd->lyap_hist[3 * k];
        a[k] = rd->lyap_hist[3 * k + 1];
        b[k] = rd->lyap_hist[3 * k + 2];
    }
    pdp_style sty;
    pdp_style_default(&sty);
    sty.color = pdp_cycle_color(0);
    pdp_panel_line(p, t, a, n, "largest Lyapunov exponent (Benettin)", &sty);
    sty.color = pdp_cycle_color(1);
    sty.dashed = 1;
    pdp_panel_line(p, t, b, n, "FTLE (state-transition matrix)", &sty);
    char note[160];
    snprintf(note, sizeof note, "metric: (θ [rad], ω [rad/s]); at t<sub>end</sub>: %.4g and %.4g 1/s",
             rd->lyap_max, rd->ftle);
    pdp_panel_add_note(p, note);
    free(t);
    free(a);
    free(b);
    return pdp_figure_status(*out);
}

int pd_tangent_figures_write(const pd_tangent_figures_input* in, const pd_scenario_figures* fig,
                             unsigned formats, const char* outdir, char* err, size_t errlen)
{
    pdr_text* text = NULL;
    pdp_figure* f[2] = { NULL, NULL };
    static const char* const base[2] = { "sensitivity", "lyapunov" };
    char terr[256], path[4200];
    int r = 0, e;
    if ((e = pdr_text_create(&text, in->font_file, terr, sizeof terr)) < 0) {
        snprintf(err, errlen, "%s", terr);
        return PD_ERR_RENDER;
    }
    if (in->sens && in->sens->nparam > 0 && (e = build_sens(in->sens, text, fig, &f[0])) < 0) goto bad;
    if (in->lyapunov && (e = build_lyap(in->run, text, fig, &f[1])) < 0) goto bad;
    for (int i = 0; i < PD_FIGURE_NFORMATS && r == 0; i++) {
        if (!(formats & pd_figure_formats[i].bit)) continue;
        for (int k = 0; k < 2 && r == 0; k++) {
            if (!f[k]) continue;
            snprintf(path, sizeof path, "%.4000s/figures/%s.%s", outdir, base[k],
                     pdr_format_ext(pd_figure_formats[i].fmt));
            if ((e = pdp_figure_write(f[k], path, pd_figure_formats[i].fmt, err, errlen)) < 0)
                r = pd_err_is_class(e) ? e : pd_err_from_errno(-e);
        }
    }
    goto done;
bad:
    r = e == -ENOMEM ? PD_ERR_NOMEM : PD_ERR_RENDER;
    snprintf(err, errlen, "tangent figures: %s (figure %dx%d px at %g dpi)", strerror(-e), fig->width,
             fig->torque_height * 2, fig->dpi);
done:
    pdp_figure_destroy(f[0]);
    pdp_figure_destroy(f[1]);
    pdr_text_destroy(text);
    return r;
}
