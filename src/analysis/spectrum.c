#include "analysis/analysis.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pd_error.h"

int pd_spectrum_nsamples(double t0, double tf)
{
    double n = ceil((tf - t0) * PD_SPECTRUM_RATE) + 1;
    if (!(n >= PD_SPECTRUM_MIN_SAMPLES)) n = PD_SPECTRUM_MIN_SAMPLES;
    if (n > PD_SPECTRUM_MAX_SAMPLES) n = PD_SPECTRUM_MAX_SAMPLES;
    return (int)n;
}

void pd_spectrum_free(pd_spectrum* sp)
{
    free(sp->power);
    free(sp->peak_hz);
    free(sp->peak_rel);
    free(sp->peak_link);
    memset(sp, 0, sizeof *sp);
}

/* A peak candidate: bin position (fractional), relative power, link. */
typedef struct peak { double bin, rel; int link; } peak;

static int by_rel(const void* a, const void* b)
{
    const peak* p = a;
    const peak* q = b;
    if (p->rel != q->rel) return p->rel < q->rel ? 1 : -1;
    if (p->bin != q->bin) return p->bin < q->bin ? -1 : 1;
    return p->link - q->link;
}

int pd_spectrum_compute(pd_spectrum* sp, int nlink, int n, double dt, const double* theta)
{
    memset(sp, 0, sizeof *sp);
    if (n < 16 || !(dt > 0) || nlink < 1) return PD_ERR_INPUT;
    int rc = PD_ERR_NOMEM;
    const int nf = n / 2 + 1;
    double* in = fftw_malloc(sizeof(double) * (size_t)n);
    fftw_complex* out = fftw_malloc(sizeof(fftw_complex) * (size_t)nf);
    double* w = malloc(sizeof(double) * (size_t)n);
    sp->power = malloc(sizeof(double) * (size_t)nf * (size_t)nlink);
    int maxpeak = 2 * nlink > 4 ? 2 * nlink : 4;
    peak* cand = NULL;
    int ncand = 0, capcand = 0;
    fftw_plan plan = NULL;
    if (!in || !out || !w || !sp->power) goto fail;
    sp->nlink = nlink;
    sp->nfreq = nf;
    sp->df = 1.0 / (n * dt);
    // Planning is FFTW's only thread-unsafe step; the planner is made
    // thread-safe once (idempotent) so that sweep workers may call this.
    fftw_make_planner_thread_safe();
    plan = fftw_plan_dft_r2c_1d(n, in, out, FFTW_ESTIMATE);
    if (!plan) goto fail;
    double wsum2 = 0;
    for (int k = 0; k < n; k++) {
        w[k] = 0.5 - 0.5 * cos(2 * M_PI * k / (n - 1));  // Hann
        wsum2 += w[k] * w[k];
    }
    // The linear trend's regressors: k - kmean, for the least-squares line.
    double km = 0.5 * (n - 1), skk = 0;
    for (int k = 0; k < n; k++) skk += (k - km) * (k - km);
    for (int i = 0; i < nlink; i++) {
        double mean = 0, slope = 0;
        for (int k = 0; k < n; k++) mean += theta[(size_t)k * (size_t)nlink + (size_t)i];
        mean /= n;
        for (int k = 0; k < n; k++) slope += (k - km) * theta[(size_t)k * (size_t)nlink + (size_t)i];
        slope /= skk;
        for (int k = 0; k < n; k++)
            in[k] = w[k] * (theta[(size_t)k * (size_t)nlink + (size_t)i] - mean - slope * (k - km));
        fftw_execute(plan);
        double* P = sp->power + (size_t)i * (size_t)nf;
        double pmax = 0;
        for (int k = 0; k < nf; k++) {
            // One-sided PSD, rad^2/Hz: |X|^2 dt / sum(w^2), doubled but for DC and Nyquist.
            double p = (out[k][0] * out[k][0] + out[k][1] * out[k][1]) * dt / wsum2;
            P[k] = (k == 0 || (n % 2 == 0 && k == nf - 1)) ? p : 2 * p;
            if (k > 0 && P[k] > pmax) pmax = P[k];
        }
        if (!(pmax > 0)) continue;
        for (int k = 1; k + 1 < nf; k++) {
            if (!(P[k] > P[k - 1] && P[k] >= P[k + 1] && P[k] >= PD_PEAK_REL * pmax)) continue;
            // Parabola through the log powers of the three bins.
            double a = log(P[k - 1] > 0 ? P[k - 1] : 1e-300), b = log(P[k]), c = log(P[k + 1] > 0 ? P[k + 1] : 1e-300);
            double den = a - 2 * b + c;
            double d = den < 0 ? 0.5 * (a - c) / den : 0.0;
            if (d > 0.5) d = 0.5;
            if (d < -0.5) d = -0.5;
            if (ncand == capcand) {
                int cap = capcand ? 2 * capcand : 32;
                peak* np = realloc(cand, sizeof(peak) * (size_t)cap);
                if (!np) goto fail;
                cand = np;
                capcand = cap;
            }
            cand[ncand++] = (peak){ k + d, P[k] / pmax, i };
        }
    }
    qsort(cand, (size_t)ncand, sizeof(peak), by_rel);
    sp->peak_hz = malloc(sizeof(double) * (size_t)maxpeak);
    sp->peak_rel = malloc(sizeof(double) * (size_t)maxpeak);
    sp->peak_link = malloc(sizeof(int) * (size_t)maxpeak);
    if (!sp->peak_hz || !sp->peak_rel || !sp->peak_link) goto fail;
    // The same mode seen in several links' spectra is one frequency: a
    // weaker peak within 1.5 bins of a stronger one is dropped.
    for (int j = 0; j < ncand && sp->npeak < maxpeak; j++) {
        int dup = 0;
        for (int q = 0; q < sp->npeak && !dup; q++)
            dup = fabs(cand[j].bin * sp->df - sp->peak_hz[q]) < 1.5 * sp->df;
        if (dup) continue;
        sp->peak_hz[sp->npeak] = cand[j].bin * sp->df;
        sp->peak_rel[sp->npeak] = cand[j].rel;
        sp->peak_link[sp->npeak] = cand[j].link;
        sp->npeak++;
    }
    rc = 0;
fail:
    if (plan) fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(out);
    free(w);
    free(cand);
    if (rc < 0) pd_spectrum_free(sp);
    return rc;
}
