#include "figures/figure_phase.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "plot/plot_image.h"

/* The spectrum's x axis ends at this many times the highest dominant
 * frequency (or at the Nyquist frequency). */
#define SPECTRUM_SPAN 3.0

static double wrap_deg(double a)
{
    double w = fmod(a, 360.0);
    if (w > 180.0) w -= 360.0;
    if (w <= -180.0) w += 360.0;
    return w;
}

static int finish(pdp_figure* f, pdp_figure** out)
{
    int r = pdp_figure_status(f);
    if (r < 0) {
        pdp_figure_destroy(f);
        return r;
    }
    *out = f;
    return 0;
}

int pd_phase_figure(pdp_figure** out, pdr_text* text, const pdp_figure_settings* fs0, const pd_traj* tr)
{
    *out = NULL;
    pdp_figure_settings fs = *fs0;
    fs.title = "Phase portraits: each link's angle against its rate";
    fs.xlabel = "<i>θ<sub>i</sub></i> [deg], from the downward vertical, wrapped to (−180, 180]";
    pdp_figure* f;
    int r = pdp_figure_create(&f, text, &fs);
    if (r < 0) return r;
    const int n = tr->nrow;
    double* x = malloc(sizeof(double) * (size_t)(n ? n : 1));
    if (!x) {
        pdp_figure_destroy(f);
        return -ENOMEM;
    }
    const double* t = tr->col[tr->c_t];
    for (int i = 0; i < tr->nlink; i++) {
        pdp_panel* p = pdp_figure_add_panel(f);
        if (!p) break;
        char buf[96];
        snprintf(buf, sizeof buf, "Link %d", i + 1);
        pdp_panel_set_title(p, buf);
        snprintf(buf, sizeof buf, "<i>ω</i><sub>%d</sub> [deg/s]", i + 1);
        pdp_panel_set_ylabel(p, buf);
        pdp_panel_set_legend(p, PDP_LEGEND_NONE);
        if (n > 1 && t[n - 1] > t[0]) {
            pdp_colorscale cs;
            pdp_colorscale_default(&cs);
            cs.lo = t[0];
            cs.hi = t[n - 1];
            pdp_panel_set_colorscale(p, &cs);
        }
        const double* th = tr->col[tr->c_theta + i];
        const double* om = tr->col[tr->c_omega + i];
        for (int k = 0; k < n; k++) x[k] = wrap_deg(th[k]);
        // One coloured line per stretch between wraps: a jump of 360 deg
        // is the angle's branch, not motion.
        int a = 0, pieces = 0;
        for (int k = 1; k <= n; k++) {
            if (k < n && fabs(x[k] - x[k - 1]) < 180.0) continue;
            if (k - a >= 2) pdp_panel_cline(p, x + a, om + a, t + a, k - a, NULL, NULL);
            else if (k - a == 1) pdp_panel_points(p, x + a, om + a, 1, NULL, NULL);
            a = k;
            pieces++;
        }
        pdp_panel_colorbar(p, "time", "s");
        if (pieces > 1) {
            snprintf(buf, sizeof buf, "wraps %d time%s", pieces - 1, pieces == 2 ? "" : "s");
            pdp_panel_add_note(p, buf);
        }
    }
    free(x);
    return finish(f, out);
}

int pd_poincare_link(const pd_section* sec, int nlink)
{
    if (nlink < 2) return 0;
    return sec->surface.link == 0 ? 1 : 0;
}

int pd_poincare_figure(pdp_figure** out, pdr_text* text, const pdp_figure_settings* fs0,
                       const pd_section* sec, const pd_section_points* pts)
{
    *out = NULL;
    char desc[256], title[400], xl[128], yl[128];
    pd_section_describe(sec, desc, sizeof desc);
    snprintf(title, sizeof title, "Poincaré section at %s: %d crossing%s", desc, pts->n, pts->n == 1 ? "" : "s");
    int j = pd_poincare_link(sec, pts->nlink);
    snprintf(xl, sizeof xl, "<i>θ</i><sub>%d</sub> [deg], wrapped to (−180, 180]", j + 1);
    snprintf(yl, sizeof yl, "<i>ω</i><sub>%d</sub> [deg/s]", j + 1);
    pdp_figure_settings fs = *fs0;
    fs.title = title;
    fs.xlabel = xl;
    pdp_figure* f;
    int r = pdp_figure_create(&f, text, &fs);
    if (r < 0) return r;
    pdp_panel* p = pdp_figure_add_panel(f);
    if (!p) return finish(f, out);
    pdp_panel_set_ylabel(p, yl);
    pdp_panel_set_legend(p, PDP_LEGEND_NONE);
    double* x = malloc(sizeof(double) * (size_t)(pts->n ? pts->n : 1));
    double* y = malloc(sizeof(double) * (size_t)(pts->n ? pts->n : 1));
    if (!x || !y) {
        free(x);
        free(y);
        pdp_figure_destroy(f);
        return -ENOMEM;
    }
    for (int k = 0; k < pts->n; k++) {
        x[k] = pts->theta[(size_t)k * (size_t)pts->nlink + (size_t)j];
        y[k] = pts->omega[(size_t)k * (size_t)pts->nlink + (size_t)j];
    }
    pdp_style st;
    pdp_style_default(&st);
    st.color = 0x1f3b73;
    st.width_pt = pts->n > 5000 ? 1.2 : 2.0;
    pdp_panel_points(p, x, y, pts->n, NULL, &st);
    pdp_panel_add_note(p, "regular motion: closed curves; chaos: a scatter");
    free(x);
    free(y);
    return finish(f, out);
}

int pd_spectrum_figure(pdp_figure** out, pdr_text* text, const pdp_figure_settings* fs0,
                       const pd_spectrum* sp)
{
    *out = NULL;
    pdp_figure_settings fs = *fs0;
    fs.title = "Power spectra of the link angles (Hann window, linear trend removed)";
    fs.xlabel = "Frequency [Hz]";
    pdp_figure* f;
    int r = pdp_figure_create(&f, text, &fs);
    if (r < 0) return r;
    double fnyq = (sp->nfreq - 1) * sp->df, fhi = 0;
    for (int k = 0; k < sp->npeak; k++) fhi = fmax(fhi, sp->peak_hz[k]);
    double fmax_ = fhi > 0 ? fmin(fnyq, SPECTRUM_SPAN * fhi) : fmin(fnyq, 5.0);
    int nb = (int)floor(fmax_ / sp->df);
    if (nb > sp->nfreq - 1) nb = sp->nfreq - 1;
    if (nb < 2) nb = sp->nfreq > 2 ? 2 : sp->nfreq - 1;
    double* fr = malloc(sizeof(double) * (size_t)(nb > 0 ? nb : 1));
    if (!fr) {
        pdp_figure_destroy(f);
        return -ENOMEM;
    }
    for (int k = 1; k <= nb; k++) fr[k - 1] = k * sp->df;  // DC left out: the mean is removed
    pdp_figure_set_xlimits(f, 0, nb * sp->df);
    for (int i = 0; i < sp->nlink; i++) {
        pdp_panel* p = pdp_figure_add_panel(f);
        if (!p) break;
        char buf[96];
        snprintf(buf, sizeof buf, "Link %d", i + 1);
        pdp_panel_set_title(p, buf);
        snprintf(buf, sizeof buf, "PSD of <i>θ</i><sub>%d</sub> [rad²/Hz]", i + 1);
        pdp_panel_set_ylabel(p, buf);
        pdp_panel_set_yscale(p, PDP_SCALE_LOG);
        pdp_panel_line(p, fr, sp->power + (size_t)i * (size_t)sp->nfreq + 1, nb, NULL, NULL);
        pdp_style st;
        pdp_style_default(&st);
        st.color = 0x7f7f7f;
        st.dashed = 1;
        st.width_pt = 0.8;
        if (sp->npeak > 0) pdp_panel_vlines(p, sp->peak_hz, sp->npeak, i == 0 ? "dominant frequencies" : NULL, &st);
        if (i == 0 && sp->npeak > 0) {
            char note[160];
            snprintf(note, sizeof note, "strongest %.4g Hz", sp->peak_hz[0]);
            pdp_panel_add_note(p, note);
        }
    }
    free(fr);
    return finish(f, out);
}
