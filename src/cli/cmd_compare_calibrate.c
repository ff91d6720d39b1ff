/* cmd_compare_calibrate.c — `pendulum compare --calibrate / --flaky` (issue 21). */
#include "cli/cmd_compare_calibrate.h"
#include "pd_error.h"

#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "compare/compare_calibrate.h"

static int usage_error(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char* fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("pendulum compare: ", stderr);
    pd_cli_vtextf(stderr, fmt, ap);
    fputs(" (see pendulum compare --help)\n", stderr);
    va_end(ap);
    return 2;
}

/* 1 if path (or, not existing yet, its directory) lies inside dir. */
static int lies_inside(const char* path, const char* dir)
{
    char d[PATH_MAX], p[PATH_MAX], parent[PATH_MAX];
    if (!realpath(dir, d)) return 0;
    if (!realpath(path, p)) {
        snprintf(parent, sizeof parent, "%s", path);
        char* slash = strrchr(parent, '/');
        if (slash == parent) slash[1] = 0;
        else if (slash) *slash = 0;
        else snprintf(parent, sizeof parent, ".");
        if (!realpath(parent, p)) return 0;
    }
    size_t n = strlen(d);
    return strncmp(p, d, n) == 0 && (p[n] == 0 || p[n] == '/');
}

static const char* status_word(pdc_status s)
{
    return s == PDC_MISSING ? "missing/absent" : pdc_status_name(s);
}

/* "flaky   frames/f.png: pass in runs 1, 3; differ in run 2" */
static void print_flaky(FILE* o, const pdc_calib* cal, const pdc_calib_file* f)
{
    pd_cli_textf(o, "flaky   %s:", f->name);
    int groups = 0;
    for (int st = PDC_PASS; st <= PDC_ERROR; st++) {
        int cnt = 0;
        for (int k = 0; k < cal->nrun; k++) cnt += (int)f->status[k] == st;
        if (!cnt) continue;
        fprintf(o, "%s %s in run%s", groups++ ? ";" : "", status_word((pdc_status)st), cnt > 1 ? "s" : "");
        int any = 0;
        for (int k = 0; k < cal->nrun; k++)
            if ((int)f->status[k] == st) fprintf(o, "%s %d", any++ ? "," : "", k + 1);
    }
    fputc('\n', o);
}

int pd_cmd_compare_calibrate(pd_cli* cli, const pdc_settings* s, int nop, char** op, int calibrate,
                             int flaky, double factor, const char* output, int json)
{
    if (json) return usage_error("--json is not for --calibrate / --flaky");
    if (s->report_dir || s->junit_path || s->diff_path || s->update || s->generate_dir || s->write_hashes)
        return usage_error("--calibrate and --flaky write no reports or baselines; "
                           "run a plain comparison for those");
    if (nop < (flaky && !calibrate ? 3 : 2))
        return usage_error("%s needs EXPECTED and %s", calibrate ? "--calibrate" : "--flaky",
                           flaky && !calibrate ? "two ACTUAL directories or more" : "one ACTUAL or more");
    if (calibrate && !output) return usage_error("--calibrate needs -o FILE (the manifest to write)");
    if (!calibrate && output) return usage_error("-o is for --calibrate");
    const char* expected = op[0];
    const char* const* actual = (const char* const*)(op + 1);
    int n = nop - 1;
    for (int i = 0; output && i < n; i++)
        if (lies_inside(output, actual[i]))
            return usage_error("-o %s is inside ACTUAL %s: it would be compared next time; write it elsewhere",
                               output, actual[i]);
    struct stat st;
    if (output && stat(output, &st) == 0 && !S_ISREG(st.st_mode) && S_ISDIR(st.st_mode))
        return usage_error("-o %s is a directory; give the manifest's file name", output);
    char err[512];
    int code = 0;
    pdc_calib cal;
    int r = pdc_calibrate(expected, actual, n, s, &cal, err, sizeof err);
    if (r < 0) {
        pd_cli_textf(stderr, "pendulum compare: %s\n", err);
        return pd_cli_exit(r);
    }
    if (calibrate) {
        // The manifest the runs were judged by: --manifest, else EXPECTED/tolerances.
        char* dflt = NULL;
        const char* man = s->manifest;
        if (!man && stat(expected, &st) == 0 && S_ISDIR(st.st_mode)) {
            size_t len = strlen(expected) + 16;
            if ((dflt = malloc(len))) snprintf(dflt, len, "%s/tolerances", expected);
            man = dflt;
        }
        r = pdc_calibrate_write(&cal, expected, actual, factor, man && man[0] ? man : NULL, output,
                                err, sizeof err);
        free(dflt);
        if (r < 0) {
            pdc_calib_free(&cal);
            pd_cli_textf(stderr, "pendulum compare: %s\n", err);
            return pd_cli_exit(r);
        }
        pd_cli_textf(stdout, "calibrated %d files from %d runs (factor %g): %s\n", cal.nfile, n, factor, output);
    }
    if (flaky) {
        int nf = 0;
        for (int i = 0; i < cal.nfile; i++)
            if (pdc_calib_flaky(&cal, &cal.file[i])) {
                print_flaky(stdout, &cal, &cal.file[i]);
                nf++;
            }
        pd_cli_textf(stdout, "pendulum compare: %d of %d files flaky across %d runs\n", nf, cal.nfile, n);
        if (nf) code = 1;
    }
    pdc_calib_free(&cal);
    if (pd_cli_check_stdout(cli)) code = PD_EXIT_OUTPUT;
    return code;
}
