/* compare_junit.c — the result as JUnit XML, the shape GitLab, Jenkins
 * (junit-10.xsd) and junitparser read: <testsuites> with one <testsuite>,
 * one <testcase> per pair.  A differing or missing pair (or a new one with
 * strict) is a <failure> whose message holds the reason, the metrics and
 * the diff image's path; an unreadable one an <error>; a new one without
 * strict is <skipped>.  Text is valid UTF-8 with XML's forbidden control
 * characters replaced. */
#include "compare/compare.h"
#include "io/afile.h"
#include "compare/compare_data_report.h"
#include "compare/compare_env.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* s escaped for an XML attribute or text; C0 controls other than tab and
 * newline (not allowed in XML 1.0) become U+FFFD. */
static void xml_text(FILE* f, const char* s)
{
    char* c = pdc_utf8_clean(s ? s : "");
    for (const char* q = c ? c : ""; *q; q++) {
        unsigned char ch = (unsigned char)*q;
        switch (ch) {
        case '&':  fputs("&amp;", f); break;
        case '<':  fputs("&lt;", f); break;
        case '>':  fputs("&gt;", f); break;
        case '"':  fputs("&quot;", f); break;
        case '\'': fputs("&apos;", f); break;
        case '\n': fputs("&#10;", f); break;
        case '\t': fputs("&#9;", f); break;
        default:
            if (ch < 0x20) fputs("\xef\xbf\xbd", f);
            else fputc(ch, f);
        }
    }
    free(c);
}

static void metrics_line(char* b, size_t n, const pdc_pair* p)
{
    b[0] = 0;
    if (p->data) {
        pdc_data_junit_line(p->data, b, n);
        return;
    }
    if (!p->has_metrics) return;
    int k = snprintf(b, n, "rms %.6f, max channel difference %d, %ld differing pixels (%.4g%%)",
                     p->m.rms, p->m.max_diff, p->m.diff_pixels, p->m.diff_fraction * 100);
    if (p->kind == PDC_VIDEO && k > 0 && (size_t)k < n)
        k += snprintf(b + k, n - (size_t)k, ", worst frame %d of %d, %d failing", p->worst_frame,
                      p->frames_compared, p->nfail_frame);
    double ssim = p->kind == PDC_VIDEO && p->ssim_min_frame >= 0 ? p->ssim_min : p->m.ssim;
    if (k > 0 && (size_t)k < n)
        k += snprintf(b + k, n - (size_t)k, ", ssim %.6f", ssim);
    if (p->m.regions && k > 0 && (size_t)k < n)
        snprintf(b + k, n - (size_t)k, ", %d regions, largest %ld px", p->m.regions, p->m.region_area);
}

static const char* first_diff(const pdc_pair* p)
{
    for (int i = 0; i < p->nshot; i++)
        if (p->shot[i].diff) return p->shot[i].diff;
    return NULL;
}

static int fails(const pdc_result* res, const pdc_pair* p)
{
    if (p->updated) return 0;
    return p->status == PDC_DIFFER || p->status == PDC_MISSING || (p->status == PDC_NEW && res->strict);
}

static void testcase(FILE* f, const pdc_result* res, const pdc_settings* s, const pdc_pair* p)
{
    char met[2048];
    metrics_line(met, sizeof met, p);
    fputs("    <testcase classname=\"pendulum.compare\" name=\"", f);
    xml_text(f, p->name);
    fputs("\" time=\"0\">\n", f);
    const char* diff = first_diff(p);
    if (p->status == PDC_ERROR) {
        fputs("      <error type=\"unreadable\" message=\"", f);
        xml_text(f, p->message);
        fputs("\"/>\n", f);
    } else if (fails(res, p)) {
        fprintf(f, "      <failure type=\"%s\" message=\"", pdc_status_name(p->status));
        xml_text(f, p->message);
        if (met[0]) {
            fputs("; ", f);
            xml_text(f, met);
        }
        if (diff && s->report_dir) {
            fputs("; diff: ", f);
            xml_text(f, s->report_dir);
            fputs("/", f);
            xml_text(f, diff);
        }
        char* env = pdc_env_changes_text(res->env_change, res->nenv_change);
        if (env) {
            fputs("; environment changed: ", f);
            xml_text(f, env);
            free(env);
        }
        fputs("\">", f);
        fputs("EXPECTED ", f);
        xml_text(f, p->expected);
        fputs("\nACTUAL ", f);
        xml_text(f, p->actual);
        if (p->reason) {
            fputs("\nrule: ", f);
            xml_text(f, p->reason);
        }
        char* cmd = pdc_accept_command(s, p);
        if (cmd) {
            fputs("\naccept: ", f);
            xml_text(f, cmd);
            free(cmd);
        }
        fputs("</failure>\n", f);
    } else if (p->status == PDC_NEW && !p->updated) {
        fputs("      <skipped message=\"", f);
        xml_text(f, p->message);
        fputs("\"/>\n", f);
    }
    if (met[0] || p->updated) {
        fputs("      <system-out>", f);
        xml_text(f, met);
        if (p->updated) xml_text(f, met[0] ? "; baseline updated from ACTUAL" : "baseline updated from ACTUAL");
        fputs("</system-out>\n", f);
    }
    fputs("    </testcase>\n", f);
}

int pdc_write_junit(const pdc_result* res, const pdc_settings* s, const char* path,
                    char* err, size_t errlen)
{
    int nfail = 0, nerr = 0, nskip = 0;
    for (int i = 0; i < res->npair; i++) {
        const pdc_pair* p = &res->pair[i];
        if (p->status == PDC_ERROR) nerr++;
        else if (fails(res, p)) nfail++;
        else if (p->status == PDC_NEW && !p->updated) nskip++;
    }
    pdr_afile af;
    int r = pdr_afile_open(&af, path);
    if (r < 0) {
        snprintf(err, errlen, "--junit %s: cannot create: %s", path, strerror(-r));
        return r;
    }
    FILE* f = af.fp;
    char counts[200];
    snprintf(counts, sizeof counts, "tests=\"%d\" failures=\"%d\" errors=\"%d\" skipped=\"%d\" time=\"%.3f\"",
             res->npair, nfail, nerr, nskip, res->seconds);
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", f);
    // junit-10.xsd has no skipped count on <testsuites>.
    fprintf(f, "<testsuites name=\"pendulum compare\" tests=\"%d\" failures=\"%d\" errors=\"%d\" "
               "time=\"%.3f\">\n", res->npair, nfail, nerr, res->seconds);
    fprintf(f, "  <testsuite name=\"pendulum compare\" %s>\n", counts);
    fputs("    <properties>\n      <property name=\"expected\" value=\"", f);
    xml_text(f, res->expected ? res->expected : "");
    fputs("\"/>\n      <property name=\"actual\" value=\"", f);
    xml_text(f, res->actual);
    fputs("\"/>\n    </properties>\n", f);
    for (int i = 0; i < res->npair; i++) testcase(f, res, s, &res->pair[i]);
    fputs("  </testsuite>\n</testsuites>\n", f);
    r = pdr_afile_commit(&af);
    if (r < 0) snprintf(err, errlen, "--junit %s: write failed: %s", path, strerror(-r));
    return r;
}
