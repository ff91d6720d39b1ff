/* analysis — the dynamics of one run in phase space (issue 19): the
 * surface of section and its crossings (Poincare section), and the power
 * spectrum of the link angles with its dominant frequencies.
 *
 * Pure numerics on the model's states, no SUNDIALS: the solver finds the
 * crossings by root finding on pd_section_g() (pd_run_settings.section_g)
 * and hands the state at each root to pd_section_hit(), which keeps the
 * crossings the surface's branch and conditions accept — so a long run
 * keeps only its crossings, never its samples.  Angles here are theta_i,
 * link i's absolute angle from the downward vertical, counter-clockwise,
 * wrapped to (-180, 180] deg; omega_i its rate, deg/s.  The spectrum is
 * FFTW's real transform of each link's unwrapped angle on uniform samples
 * (the integrator's interpolant), linear trend removed, Hann window.
 * Every function is thread-safe (FFTW's planner is made so).
 */
#ifndef PD_ANALYSIS_H
#define PD_ANALYSIS_H

#include <stddef.h>
#include <stdio.h>

#include "model/model.h"
#include "scenario/scenario.h"

/* The crossings kept, one row each. */
typedef struct pd_section_points {
    int      nlink;      // N
    int      n, cap;     // rows kept, allocated
    double*  t;          // s (n)
    double*  theta;      // deg, wrapped, row-major (n x nlink)
    double*  omega;      // deg/s, row-major (n x nlink)
    int      nomem;      // an append failed (rows after it are lost)
    long     rejected;   // roots the branch or the conditions turned down
} pd_section_points;

/* What the solver's callbacks get as their user pointer. */
typedef struct pd_section_ctx {
    const pd_model*    m;
    const pd_section*  sec;
    pd_section_points* pts;
} pd_section_ctx;

int    pd_section_points_init(pd_section_points* p, int nlink);
void   pd_section_points_free(pd_section_points* p);
/* The surface's root function at (q, u) (user: pd_section_ctx*):
 * sin(theta_i - value) for a theta surface (zero on both branches; the hit
 * keeps theta_i = value), omega_i - value (rad/s) for an omega surface. */
double pd_section_g(void* user, const double* q, const double* u);
/* A root at time t with the state y (ha-index1 layout): kept if on the
 * surface's branch and every condition holds. */
void   pd_section_hit(void* user, double t, const double* y, const double* yp, int dir);
/* theta_i (deg, wrapped) and omega_i (deg/s) of state y (nlink each). */
void   pd_phase_angles(const pd_model* m, const double* y, double* theta, double* omega);
/* poincare.csv: t, theta1..thetaN, omega1..omegaN; "%.17g". 0 or -errno. */
int    pd_section_write_csv(const pd_section_points* p, FILE* fp);
/* "θ1 = 0 deg, ω1 &gt; 0 deg/s" into buf: Pango markup, for titles. */
void   pd_section_describe(const pd_section* sec, char* buf, size_t size);

/* Uniform samples the spectrum takes on [t0, tf]: PD_SPECTRUM_RATE per
 * second, at least PD_SPECTRUM_MIN_SAMPLES, at most PD_SPECTRUM_MAX_SAMPLES. */
#define PD_SPECTRUM_RATE        64.0
#define PD_SPECTRUM_MIN_SAMPLES 4096
#define PD_SPECTRUM_MAX_SAMPLES (1 << 18)
int    pd_spectrum_nsamples(double t0, double tf);

/* Peaks reported: local maxima at least PD_PEAK_REL of their link's
 * largest, merged over links, at most max(4, 2N). */
#define PD_PEAK_REL 1e-2

typedef struct pd_spectrum {
    int      nlink;      // N
    int      nfreq;      // one-sided bins, n/2 + 1
    double   df;         // Hz, bin width 1/(n dt)
    double*  power;      // rad^2/Hz, one-sided PSD, row-major (nlink x nfreq)
    int      npeak;      // dominant frequencies, strongest first
    double*  peak_hz;    // Hz (npeak), interpolated between bins
    double*  peak_rel;   // power over its link's largest (npeak)
    int*     peak_link;  // 0-based link whose spectrum has it (npeak)
} pd_spectrum;

/* theta: n uniform samples dt apart of each link's unwrapped angle, rad,
 * row-major (n x nlink).  0, PD_ERR_INPUT (n < 16 or dt <= 0) or PD_ERR_NOMEM. */
int    pd_spectrum_compute(pd_spectrum* sp, int nlink, int n, double dt, const double* theta);
void   pd_spectrum_free(pd_spectrum* sp);

#endif
