#include "solver/tangent.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_sens.h"

int pd_tangent_init(pd_tangent* tg, const pd_model* m, double t0)
{
    memset(tg, 0, sizeof *tg);
    int k = 2 * m->nlink;
    tg->k = k;
    tg->t0 = t0;
    tg->P = calloc((size_t)k * (size_t)k, sizeof(double));
    tg->Y = calloc((size_t)k * (size_t)k, sizeof(double));
    tg->Z = calloc((size_t)k * (size_t)k, sizeof(double));
    tg->w = calloc((size_t)k, sizeof(double));
    if (!tg->P || !tg->Y || !tg->Z || !tg->w) {
        pd_tangent_free(tg);
        return -1;
    }
    for (int i = 0; i < k; i++) {
        tg->P[i * k + i] = 1.0;
        tg->w[i] = 1.0 / sqrt((double)k);
    }
    return 0;
}

void pd_tangent_free(pd_tangent* tg)
{
    free(tg->P);
    free(tg->Y);
    free(tg->Z);
    free(tg->w);
    memset(tg, 0, sizeof *tg);
}

/* Y = the vectors' images in minimal coordinates (k x k, column j = S[j]). */
static void images(pd_tangent* tg, const pd_model* m, const double* y, const double* const* S)
{
    for (int j = 0; j < tg->k; j++) pd_sens_to_angles(m, y, S[j], tg->Y + (size_t)j * (size_t)tg->k);
}

static double norm(const double* v, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += v[i] * v[i];
    return sqrt(s);
}

static double norm_core(pd_tangent* tg)
{
    double r = 0;
    for (int j = 0; j < tg->k; j++) r = fmax(r, norm(tg->Y + (size_t)j * (size_t)tg->k, tg->k));
    return r;
}

double pd_tangent_norm(pd_tangent* tg, const pd_model* m, const double* y, const double* const* S)
{
    images(tg, m, y, S);
    return norm_core(tg);
}

double pd_tangent_norm_minimal(pd_tangent* tg, const double* Y)
{
    memcpy(tg->Y, Y, sizeof(double) * (size_t)tg->k * (size_t)tg->k);
    return norm_core(tg);
}

/* Largest eigenvalue of the symmetric k x k matrix A (column-major,
 * overwritten) by cyclic Jacobi rotations. */
static double max_eig(double* A, int k)
{
    if (k < 1) return 0.0;
    for (int sweep = 0; sweep < 60; sweep++) {
        double off = 0, diag = 0;
        for (int j = 0; j < k; j++)
            for (int i = 0; i < k; i++) {
                if (i == j) diag += A[j * k + i] * A[j * k + i];
                else off += A[j * k + i] * A[j * k + i];
            }
        if (off <= 1e-30 * diag) break;
        for (int p = 0; p < k; p++)
            for (int q = p + 1; q < k; q++) {
                double apq = A[q * k + p];
                if (apq == 0.0) continue;
                double app = A[p * k + p], aqq = A[q * k + q];
                double th = (aqq - app) / (2 * apq);
                double t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1));
                double c = 1 / sqrt(t * t + 1), s = t * c;
                for (int r = 0; r < k; r++) {  // columns p, q
                    double arp = A[p * k + r], arq = A[q * k + r];
                    A[p * k + r] = c * arp - s * arq;
                    A[q * k + r] = s * arp + c * arq;
                }
                for (int r = 0; r < k; r++) {  // rows p, q
                    double apr = A[r * k + p], aqr = A[r * k + q];
                    A[r * k + p] = c * apr - s * aqr;
                    A[r * k + q] = s * apr + c * aqr;
                }
            }
    }
    double e = A[0];
    for (int i = 1; i < k; i++) e = fmax(e, A[i * k + i]);
    return e;
}

static void measure_core(pd_tangent* tg, double t, double* lyap, double* ftle)
{
    const int k = tg->k;
    double span = t - tg->t0;
    if (!(span > 0)) {
        *lyap = *ftle = NAN;
        return;
    }
    // Benettin: |Y w|.
    double v2 = 0;
    for (int i = 0; i < k; i++) {
        double s = 0;
        for (int j = 0; j < k; j++) s += tg->Y[j * k + i] * tg->w[j];
        v2 += s * s;
    }
    *lyap = (tg->lsum + 0.5 * log(v2)) / span;
    // FTLE: sigma_max(Y P)^2 = lambda_max((Y P)^T (Y P)).
    double* Z = tg->Z;  // Y P
    double* G = malloc(sizeof(double) * (size_t)k * (size_t)k);
    if (!G) {
        *ftle = NAN;
        return;
    }
    for (int j = 0; j < k; j++)
        for (int i = 0; i < k; i++) {
            double s = 0;
            for (int l = 0; l < k; l++) s += tg->Y[l * k + i] * tg->P[j * k + l];
            Z[j * k + i] = s;
        }
    for (int j = 0; j < k; j++)
        for (int i = 0; i < k; i++) {
            double s = 0;
            for (int l = 0; l < k; l++) s += Z[i * k + l] * Z[j * k + l];
            G[j * k + i] = s;
        }
    double e = max_eig(G, k);
    free(G);
    *ftle = (tg->logscale + 0.5 * log(e)) / span;
}

void pd_tangent_measure(pd_tangent* tg, const pd_model* m, const double* y, const double* const* S,
                        double t, double* lyap, double* ftle)
{
    images(tg, m, y, S);
    measure_core(tg, t, lyap, ftle);
}

void pd_tangent_measure_minimal(pd_tangent* tg, const double* Y, double t, double* lyap, double* ftle)
{
    memcpy(tg->Y, Y, sizeof(double) * (size_t)tg->k * (size_t)tg->k);
    measure_core(tg, t, lyap, ftle);
}

/* Gram-Schmidt on tg->Y (the vectors' images), the same combinations of
 * S[j] (and of Sp[j] unless NULL), ny each. */
static void renorm_core(pd_tangent* tg, double* const* S, double* const* Sp, int ny)
{
    const int k = tg->k;
    double* Y = tg->Y;
    double* R = tg->Z;
    memset(R, 0, sizeof(double) * (size_t)k * (size_t)k);
    // Modified Gram-Schmidt on Y's columns; the same combinations of the
    // vectors themselves (and their derivatives), so that their images
    // become Q's orthonormal columns: S <- S R^-1.
    for (int j = 0; j < k; j++) {
        double* yj = Y + (size_t)j * (size_t)k;
        for (int i = 0; i < j; i++) {
            const double* yi = Y + (size_t)i * (size_t)k;
            double d = 0;
            for (int l = 0; l < k; l++) d += yi[l] * yj[l];
            R[j * k + i] = d;
            for (int l = 0; l < k; l++) yj[l] -= d * yi[l];
            for (int l = 0; l < ny; l++) {
                S[j][l] -= d * S[i][l];
                if (Sp) Sp[j][l] -= d * Sp[i][l];
            }
        }
        double n = norm(yj, k);
        R[j * k + j] = n;
        for (int l = 0; l < k; l++) yj[l] /= n;
        for (int l = 0; l < ny; l++) {
            S[j][l] /= n;
            if (Sp) Sp[j][l] /= n;
        }
    }
    // P <- R P, rescaled; w <- R w, normalised.
    double* Pn = Y;  // Y is free now
    double big = 0;
    for (int j = 0; j < k; j++)
        for (int i = 0; i < k; i++) {
            double s = 0;
            for (int l = i; l < k; l++) s += R[l * k + i] * tg->P[j * k + l];
            Pn[j * k + i] = s;
            big = fmax(big, fabs(s));
        }
    for (int i = 0; i < k * k; i++) tg->P[i] = Pn[i] / big;
    tg->logscale += log(big);
    double wn[256], w2 = 0;
    double* wv = k <= 256 ? wn : malloc(sizeof(double) * (size_t)k);
    if (!wv) return;
    for (int i = 0; i < k; i++) {
        double s = 0;
        for (int l = i; l < k; l++) s += R[l * k + i] * tg->w[l];
        wv[i] = s;
        w2 += s * s;
    }
    double wl = sqrt(w2);
    for (int i = 0; i < k; i++) tg->w[i] = wv[i] / wl;
    tg->lsum += log(wl);
    if (wv != wn) free(wv);
    tg->nrenorm++;
}

void pd_tangent_renorm(pd_tangent* tg, const pd_model* m, const double* y, double* const* S,
                       double* const* Sp, int ny)
{
    images(tg, m, y, (const double* const*)S);
    renorm_core(tg, S, Sp, ny);
}

void pd_tangent_renorm_minimal(pd_tangent* tg, double* Y)
{
    const int k = tg->k;
    double* S[256];
    double** sv = k <= 256 ? S : malloc(sizeof(double*) * (size_t)k);
    if (!sv) return;
    memcpy(tg->Y, Y, sizeof(double) * (size_t)k * (size_t)k);
    for (int j = 0; j < k; j++) sv[j] = Y + (size_t)j * (size_t)k;
    renorm_core(tg, sv, NULL, k);
    if (sv != S) free(sv);
}
