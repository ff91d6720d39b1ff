/* compare_calibrate.c — repeated comparisons into tolerances
 * (compare_calibrate.h). */
#include "compare/compare_calibrate.h"
#include "compare/compare_data.h"
#include "io/afile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void pdc_calib_free(pdc_calib* cal)
{
    for (int i = 0; i < cal->nfile; i++) {
        pdc_calib_file* f = &cal->file[i];
        free(f->name);
        for (int k = 0; k < f->ncol; k++) free(f->col[k].name);
        free(f->col);
        free(f->status);
    }
    free(cal->file);
    memset(cal, 0, sizeof *cal);
}

/* Severity of a verdict, for a PDF's pages taken as one file. */
static int rank(pdc_status s)
{
    switch (s) {
    case PDC_PASS:    return 0;
    case PDC_NEW:     return 1;
    case PDC_DIFFER:  return 2;
    case PDC_MISSING: return 3;
    default:          return 4;
    }
}

static pdc_calib_file* file_of(pdc_calib* cal, const pdc_pair* p)
{
    size_t n = strlen(p->name);
    const char* h = p->page > 0 ? strrchr(p->name, '#') : NULL;
    if (h) n = (size_t)(h - p->name);
    for (int i = 0; i < cal->nfile; i++)
        if (strlen(cal->file[i].name) == n && strncmp(cal->file[i].name, p->name, n) == 0) return &cal->file[i];
    pdc_calib_file* v = realloc(cal->file, sizeof *v * (size_t)(cal->nfile + 1));
    if (!v) return NULL;
    cal->file = v;
    pdc_calib_file* f = &v[cal->nfile];
    memset(f, 0, sizeof *f);
    f->name = strndup(p->name, n);
    f->status = malloc(sizeof *f->status * (size_t)cal->nrun);
    if (!f->name || !f->status) {
        free(f->name);
        free(f->status);
        return NULL;
    }
    // Not compared in a run: missing there (a file of one run only).
    for (int k = 0; k < cal->nrun; k++) f->status[k] = PDC_MISSING;
    f->kind = p->kind;
    f->rms_run = -1;
    cal->nfile++;
    return f;
}

static pdc_calib_col* col_of(pdc_calib_file* f, const char* name)
{
    for (int i = 0; i < f->ncol; i++)
        if (strcmp(f->col[i].name, name) == 0) return &f->col[i];
    pdc_calib_col* v = realloc(f->col, sizeof *v * (size_t)(f->ncol + 1));
    if (!v) return NULL;
    f->col = v;
    pdc_calib_col* c = &v[f->ncol];
    memset(c, 0, sizeof *c);
    if (!(c->name = strdup(name))) return NULL;
    c->run = c->text_run = -1;
    c->row = -1;
    c->key = NAN;
    c->integer = 1;
    f->ncol++;
    return c;
}

static void note(pdc_calib_file* f, int run, const char* msg)
{
    if (!f->note[0]) snprintf(f->note, sizeof f->note, "run %d: %.250s", run + 1, msg);
}

static int take_pair(pdc_calib* cal, int run, const pdc_pair* p, int raw, int* seen)
{
    // A file only in ACTUAL has no baseline to calibrate against.
    if (raw && p->status == PDC_NEW) return 0;
    pdc_calib_file* f = file_of(cal, p);
    if (!f) return -ENOMEM;
    int idx = (int)(f - cal->file);
    if (!seen[idx] || rank(p->status) > rank(f->status[run])) f->status[run] = p->status;
    seen[idx] = 1;
    if (!raw) return 0;
    if (p->status == PDC_MISSING || p->status == PDC_ERROR || p->status == PDC_NEW) {
        note(f, run, p->message[0] ? p->message : pdc_status_name(p->status));
        return 0;
    }
    if (p->kind != PDC_DATA) {
        if (p->has_metrics && p->m.rms > f->max_rms) {
            f->max_rms = p->m.rms;
            f->rms_run = run;
        } else if (p->status == PDC_DIFFER && !p->has_metrics) {
            note(f, run, p->message);
        }
        return 0;
    }
    const pdc_data_result* d = p->data;
    if (!d) {
        if (p->status != PDC_PASS) note(f, run, p->message);
        return 0;
    }
    snprintf(f->key, sizeof f->key, "%s", d->key);
    if ((d->grid_differs && !d->interpolated) || d->ncol_only_e || d->ncol_only_a || d->rows_only_e
        || d->rows_only_a)
        note(f, run, p->message);
    for (int i = 0; i < d->ncol; i++) {
        const pdc_col_result* c = &d->col[i];
        pdc_calib_col* k = col_of(f, c->name);
        if (!k) return -ENOMEM;
        if (c->nfail > c->nnumeric_fail && k->text_run < 0) k->text_run = run;
        if (c->max_abs > k->max_abs) {
            k->max_abs = c->max_abs;
            k->run = run;
            k->key = c->max_abs_key;
            k->row = c->max_abs_row;
        }
    }
    return 0;
}

int pdc_calibrate(const char* expected, const char* const* actual, int nrun, const pdc_settings* s,
                  pdc_calib* cal, char* err, size_t errlen)
{
    memset(cal, 0, sizeof *cal);
    cal->nrun = nrun;
    pdc_settings si = *s;
    // Only verdicts: no report, JUnit, diff, hashes or baselines per run.
    si.report_dir = si.junit_path = si.diff_path = si.write_hashes = si.hashes = NULL;
    si.generate_dir = NULL;
    si.update = 0;
    // The measures (RMS, largest |d|) do not depend on the tolerances, so
    // the manifest stays: its masks and ignore= lines shape what is measured.
    int r = 0;
    for (int run = 0; run < nrun && r == 0; run++) {
        pdc_result res;
        r = pdc_compare(expected, actual[run], &si, &res, err, errlen);
        int* seen = calloc((size_t)(cal->nfile + res.npair + 1), sizeof *seen);
        if (r == 0 && !seen) r = -ENOMEM;
        for (int i = 0; r == 0 && i < res.npair; i++) r = take_pair(cal, run, &res.pair[i], 1, seen);
        free(seen);
        pdc_result_free(&res);
        if (r == -ENOMEM) snprintf(err, errlen, "out of memory");
    }
    if (r < 0) pdc_calib_free(cal);
    return r;
}

int pdc_calib_flaky(const pdc_calib* cal, const pdc_calib_file* f)
{
    for (int k = 1; k < cal->nrun; k++)
        if (f->status[k] != f->status[0]) return 1;
    return 0;
}

/* A file or column name as a glob matching itself: metacharacters escaped,
 * blanks (which end a manifest token) as '?'. */
static void glob_put(FILE* f, const char* s)
{
    for (; *s; s++) {
        if (*s == '*' || *s == '?' || *s == '[' || *s == '\\') fputc('\\', f);
        fputc(*s == ' ' || *s == '\t' || *s == ',' ? '?' : *s, f);
    }
}

/* v rounded up to 3 significant digits, so the printed tolerance is never below v. */
static void fmt_up(char* b, size_t n, double v)
{
    snprintf(b, n, "%.3g", v);
    for (int i = 0; i < 8 && strtod(b, NULL) < v; i++) {
        v *= 1.001;
        snprintf(b, n, "%.3g", v);
    }
}

static void where(char* b, size_t n, const pdc_calib_file* f, const pdc_calib_col* c)
{
    if (c->key == c->key && f->key[0]) snprintf(b, n, " at %.40s = %.6g", f->key, c->key);
    else if (c->row >= 0 && f->kind == PDC_DATA && strcmp(c->name, "$") != 0) snprintf(b, n, " at row %ld", c->row + 1);
    else b[0] = 0;
}

/* The data lines of the manifest that are not tolerances (ignore=1, key=),
 * copied so the calibrated manifest measures what the old one did. */
static void keep_lines(FILE* f, const char* manifest)
{
    FILE* in = manifest ? fopen(manifest, "r") : NULL;
    if (!in) return;
    char buf[4096];
    int first = 1;
    while (fgets(buf, sizeof buf, in)) {
        char* s = buf;
        while (*s == ' ' || *s == '\t') s++;
        if (*s == '#' || !pdc_drule_is_line(s)) continue;
        if (!strstr(s, " ignore=1") && !strstr(s, "\tignore=1") && !strstr(s, " key=") && !strstr(s, "\tkey="))
            continue;
        if (first) fprintf(f, "# Kept from %s (what is compared, not how closely):\n", manifest);
        first = 0;
        fputs(s, f);
        if (!strchr(s, '\n')) fputc('\n', f);
    }
    fclose(in);
}

int pdc_calibrate_write(const pdc_calib* cal, const char* expected, const char* const* actual,
                        double factor, const char* manifest, const char* path, char* err, size_t errlen)
{
    pdr_afile af;
    int r = pdr_afile_open(&af, path);
    if (r < 0) {
        snprintf(err, errlen, "-o %s: cannot create: %s", path, strerror(-r));
        return r;
    }
    FILE* f = af.fp;
    int n = cal->nrun;
    double best = 0;
    int bi = -1;
    for (int i = 0; i < cal->nfile; i++)
        if (cal->file[i].kind != PDC_DATA && cal->file[i].max_rms > best) {
            best = cal->file[i].max_rms;
            bi = i;
        }
    fprintf(f, "# Tolerances calibrated by `pendulum compare --calibrate` from %d run%s against %s\n",
            n, n == 1 ? "" : "s", expected);
    fprintf(f, "# (factor %g): each tolerance is the largest difference observed x %g; files and\n"
               "# columns that never differed stay exact.", factor, factor);
    if (bi >= 0) fprintf(f, "  Largest RMS %.4g in %s (run %d, %s).", best, cal->file[bi].name,
                         cal->file[bi].rms_run + 1, actual[cal->file[bi].rms_run]);
    fputs("\n# Runs:", f);
    for (int k = 0; k < n; k++) fprintf(f, " %d=%s", k + 1, actual[k]);
    fputc('\n', f);
    keep_lines(f, manifest);
    char num[64], w[128];
    for (int i = 0; i < cal->nfile; i++) {
        const pdc_calib_file* cf = &cal->file[i];
        if (cf->note[0]) fprintf(f, "# %s: not calibrated, stays exact: %s\n", cf->name, cf->note);
        if (cf->kind != PDC_DATA) {
            glob_put(f, cf->name);
            if (cf->rms_run < 0 || cf->note[0]) {
                fprintf(f, "  0  -  calibrated from %d runs: %s\n", n, cf->note[0] ? "exact (see above)" : "never differed");
            } else {
                double t = cf->max_rms * factor;
                fmt_up(num, sizeof num, t > 255 ? 255 : t);
                fprintf(f, "  %s  -  calibrated from %d runs, largest RMS %.4g in run %d (%s)\n", num, n,
                        cf->max_rms, cf->rms_run + 1, actual[cf->rms_run]);
            }
            continue;
        }
        int differed = 0;
        for (int k = 0; k < cf->ncol; k++) {
            const pdc_calib_col* c = &cf->col[k];
            if (c->text_run >= 0) {
                fprintf(f, "# %s column %s: text differs in run %d: not calibrated, stays exact\n",
                        cf->name, c->name, c->text_run + 1);
                continue;
            }
            if (c->run < 0 || cf->note[0]) continue;
            differed = 1;
            glob_put(f, cf->name);
            size_t ln = strlen(cf->name);
            fputs(ln > 5 && strcmp(cf->name + ln - 5, ".json") == 0 ? "  keys=" : "  columns=", f);
            glob_put(f, c->name);
            fmt_up(num, sizeof num, c->max_abs * factor);
            where(w, sizeof w, cf, c);
            fprintf(f, "  abs=%s  rel=0  calibrated from %d runs, largest |d| %.4g in run %d (%s)%s\n",
                    num, n, c->max_abs, c->run + 1, actual[c->run], w);
        }
        glob_put(f, cf->name);
        fprintf(f, "  abs=0  rel=0  calibrated from %d runs: %s\n", n,
                cf->note[0] ? "exact (see above)" : differed ? "the other columns never differed" : "never differed");
    }
    r = pdr_afile_commit(&af);
    if (r < 0) snprintf(err, errlen, "-o %s: write failed: %s", path, strerror(-r));
    return r;
}
