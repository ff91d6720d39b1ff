/* compare_data_report.c — a data pair in the reports: its verdict and its
 * failing columns as text lines, its JSON object, its HTML section (a table
 * of the failing columns and, for each, an inline SVG plot of actual −
 * expected over the key) and its JUnit message. */
#include "compare/compare_data_report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- text ------------------------------------------------------------------ */

static int where(char* b, size_t n, const pdc_data_result* d, long row, double key)
{
    if (d->format == PDC_FMT_JSON) return snprintf(b, n, "%s", "");
    if (d->numeric_key && row >= 0) return snprintf(b, n, " at %.60s = %.10g (row %ld)", d->key, key, row + 1);
    if (d->numeric_key) return snprintf(b, n, " at %.60s = %.10g (interpolated)", d->key, key);
    return snprintf(b, n, " at row %ld", row + 1);
}

void pdc_data_col_line(const pdc_data_result* d, const pdc_col_result* c, char* buf, size_t len)
{
    char w1[240], w2[240], w3[240], tol[120];
    if (c->exact_int && c->abs_tol == 0 && c->rel_tol == 0) snprintf(tol, sizeof tol, "exact");
    else snprintf(tol, sizeof tol, "abs %.3g / rel %.3g", c->abs_tol, c->rel_tol);
    where(w1, sizeof w1, d, c->first_row, c->first_key);
    where(w2, sizeof w2, d, c->max_abs_row, c->max_abs_key);
    where(w3, sizeof w3, d, c->max_rel_row, c->max_rel_key);
    if (d->format == PDC_FMT_JSON) {
        int k = snprintf(buf, len, "%s: %s (%s", c->name, c->first, tol);
        if (c->nnumeric_fail && k > 0 && (size_t)k < len)
            k += snprintf(buf + k, len - (size_t)k, "; |d| %.3g, rel %.3g", c->max_abs, c->max_rel);
        if (k > 0 && (size_t)k < len) snprintf(buf + k, len - (size_t)k, ")");
        pdc_one_line(buf);
        return;
    }
    int k;
    if (d->numeric_key && c->first_key == c->first_key)
    {
        char rw[40] = " (interpolated)";
        if (c->first_row >= 0) snprintf(rw, sizeof rw, " (row %ld)", c->first_row + 1);
        k = snprintf(buf, len, "%s: agrees to %s until %.60s = %.10g%s: %s", c->name, tol, d->key,
                     c->first_key, rw, c->first);
    }
    else
        k = snprintf(buf, len, "%s: agrees to %s until row %ld: %s", c->name, tol, c->first_row + 1, c->first);
    if (k < 0 || (size_t)k >= len) return;
    if (c->nnumeric_fail)
        k += snprintf(buf + k, len - (size_t)k, "; max |d| %.3g%s; max rel %.3g%s", c->max_abs, w2,
                      c->max_rel, w3);
    if (k < 0 || (size_t)k >= len) return;
    snprintf(buf + k, len - (size_t)k, "; %ld of %ld values beyond", c->nfail, c->ncompared);
    pdc_one_line(buf);
    (void)w1;
}

void pdc_data_message(const pdc_data_result* d, char* buf, size_t len)
{
    buf[0] = 0;
    int k = 0;
#define ADD(...) do { if (k >= 0 && (size_t)k < len) k += snprintf(buf + k, len - (size_t)k, __VA_ARGS__); } while (0)
    if (d->grid[0]) ADD("%s", d->grid);
    const char* what = d->format == PDC_FMT_JSON ? "key" : "column";
    if (d->ncol_only_e) ADD("%s%d %s%s only in EXPECTED: %s", k ? "; " : "", d->ncol_only_e, what,
                            d->ncol_only_e == 1 ? "" : "s", d->only_e);
    if (d->ncol_only_a) ADD("%s%d %s%s only in ACTUAL: %s", k ? "; " : "", d->ncol_only_a, what,
                            d->ncol_only_a == 1 ? "" : "s", d->only_a);
    if (!d->grid[0] && (d->rows_only_e || d->rows_only_a))
        ADD("%s%ld row%s only in EXPECTED, %ld only in ACTUAL (%ld and %ld rows)", k ? "; " : "",
            d->rows_only_e, d->rows_only_e == 1 ? "" : "s", d->rows_only_a, d->nrow_e, d->nrow_a);
    else if (d->interpolated && (d->rows_only_e || d->rows_only_a))
        ADD("; %ld EXPECTED and %ld ACTUAL times outside the common range", d->rows_only_e, d->rows_only_a);
    if (d->ncol_fail) {
        ADD("%s%d of %d %s beyond tolerance:", k ? "; " : "", d->ncol_fail, d->ncol,
            d->format == PDC_FMT_JSON ? "values" : "columns");
        int shown = 0;
        for (int i = 0; i < d->ncol && shown < PDC_DATA_REPORT_COLS; i++)
            if (d->col[i].nfail) ADD("%s %s", shown++ ? "," : "", d->col[i].name);
        if (shown < d->ncol_fail) ADD(", ...");
    }
    if (d->interpolated) ADD("%scompared on the union of %ld times (%s %.6g .. %.6g) by linear interpolation",
                             k ? "; " : "", d->npaired, d->key, d->key_lo, d->key_hi);
#undef ADD
    pdc_one_line(buf);
}

/* ---- JSON, HTML, JUnit ----------------------------------------------------- */

static json_object* jnum(double v)
{
    if (!isfinite(v)) return NULL;
    char b[40];
    snprintf(b, sizeof b, "%.12g", v);
    return json_object_new_double_s(v, b);
}

static json_object* jstr(const char* s)
{
    char* c = pdc_utf8_clean(s);
    json_object* o = c ? json_object_new_string(c) : NULL;
    free(c);
    return o;
}

static const char* fmt_name(pdc_data_format f)
{
    return f == PDC_FMT_CSV ? "csv" : f == PDC_FMT_NPZ ? "npz" : "json";
}

json_object* pdc_data_json(const pdc_data_result* d)
{
    json_object* o = json_object_new_object();
    if (!o) return NULL;
    json_object_object_add(o, "format", json_object_new_string(fmt_name(d->format)));
    json_object_object_add(o, "rows_expected", json_object_new_int64(d->nrow_e));
    json_object_object_add(o, "rows_actual", json_object_new_int64(d->nrow_a));
    json_object_object_add(o, "key", d->key[0] ? jstr(d->key) : NULL);
    json_object_object_add(o, "grid_differs", json_object_new_boolean(d->grid_differs));
    json_object_object_add(o, "grid", d->grid[0] ? jstr(d->grid) : NULL);
    json_object_object_add(o, "interpolated", json_object_new_boolean(d->interpolated));
    json_object_object_add(o, "compared_points", json_object_new_int64(d->npaired));
    json_object_object_add(o, "rows_only_expected", json_object_new_int64(d->rows_only_e));
    json_object_object_add(o, "rows_only_actual", json_object_new_int64(d->rows_only_a));
    json_object_object_add(o, "columns_only_expected", d->ncol_only_e ? jstr(d->only_e) : NULL);
    json_object_object_add(o, "columns_only_actual", d->ncol_only_a ? jstr(d->only_a) : NULL);
    json_object_object_add(o, "failing_columns", json_object_new_int(d->ncol_fail));
    json_object* cols = json_object_new_array();
    for (int i = 0; i < d->ncol; i++) {
        const pdc_col_result* c = &d->col[i];
        json_object* co = json_object_new_object();
        json_object_object_add(co, "name", jstr(c->name));
        json_object_object_add(co, "status", json_object_new_string(c->ignored ? "ignored" : c->nfail ? "differ" : "pass"));
        json_object_object_add(co, "abs", jnum(c->abs_tol));
        json_object_object_add(co, "rel", jnum(c->rel_tol));
        json_object_object_add(co, "exact_integers", json_object_new_boolean(c->exact_int));
        json_object_object_add(co, "manifest_line", c->rule_line ? json_object_new_int(c->rule_line) : NULL);
        json_object_object_add(co, "compared", json_object_new_int64(c->ncompared));
        json_object_object_add(co, "failed", json_object_new_int64(c->nfail));
        json_object_object_add(co, "max_abs", jnum(c->max_abs));
        json_object_object_add(co, "max_abs_row", c->max_abs_row >= 0 ? json_object_new_int64(c->max_abs_row + 1) : NULL);
        json_object_object_add(co, "max_abs_key", jnum(c->max_abs_key));
        json_object_object_add(co, "max_rel", jnum(c->max_rel));
        json_object_object_add(co, "max_rel_row", c->max_rel_row >= 0 ? json_object_new_int64(c->max_rel_row + 1) : NULL);
        json_object_object_add(co, "max_rel_key", jnum(c->max_rel_key));
        json_object_object_add(co, "first_fail_row", c->first_row >= 0 ? json_object_new_int64(c->first_row + 1) : NULL);
        json_object_object_add(co, "first_fail_key", c->nfail ? jnum(c->first_key) : NULL);
        json_object_object_add(co, "first_fail", c->nfail ? jstr(c->first) : NULL);
        json_object_array_add(cols, co);
    }
    json_object_object_add(o, "columns", cols);
    return o;
}

static void esc(FILE* f, const char* s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        default:  fputc(*s, f);
        }
    }
}

/* actual − expected over the key: a polyline in a 600 × 150 box, the zero
 * line and, where it fits, ±abs dashed. */
static void svg_plot(FILE* f, const pdc_data_result* d, const pdc_col_result* c)
{
    if (c->npt < 1) return;
    const double W = 600, H = 150, L = 70, R = 10, T = 10, B = 24;
    double x0 = c->pt_x[0], x1 = c->pt_x[0], m = 0;
    for (int i = 0; i < c->npt; i++) {
        if (c->pt_x[i] < x0) x0 = c->pt_x[i];
        if (c->pt_x[i] > x1) x1 = c->pt_x[i];
        if (isfinite(c->pt_d[i]) && fabs(c->pt_d[i]) > m) m = fabs(c->pt_d[i]);
    }
    if (x1 <= x0) x1 = x0 + 1;
    if (m <= 0) m = 1;
    fprintf(f, "<svg class=\"dplot\" xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" "
               "viewBox=\"0 0 %g %g\" role=\"img\" aria-label=\"", W, H, W, H);
    esc(f, c->name);
    fputs(": actual minus expected\">\n", f);
    fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"#fafafa\" stroke=\"#999\"/>\n",
            L, T, W - L - R, H - T - B);
    double ym = T + (H - T - B) / 2;
    fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#bbb\"/>\n", L, ym, W - R, ym);
    if (c->abs_tol > 0 && c->abs_tol < m)
        for (int sgn = -1; sgn <= 1; sgn += 2)
            fprintf(f, "<line x1=\"%g\" y1=\"%.2f\" x2=\"%g\" y2=\"%.2f\" stroke=\"#0a0\" stroke-dasharray=\"4 3\"/>\n",
                    L, ym - sgn * c->abs_tol / m * (H - T - B) / 2, W - R, ym - sgn * c->abs_tol / m * (H - T - B) / 2);
    fputs("<polyline fill=\"none\" stroke=\"#c00\" stroke-width=\"1.2\" points=\"", f);
    for (int i = 0; i < c->npt; i++) {
        double v = isfinite(c->pt_d[i]) ? c->pt_d[i] : (c->pt_d[i] > 0 ? m : -m);
        fprintf(f, "%.2f,%.2f ", L + (c->pt_x[i] - x0) / (x1 - x0) * (W - L - R),
                ym - v / m * (H - T - B) / 2);
    }
    fputs("\"/>\n", f);
    fprintf(f, "<text x=\"%g\" y=\"%g\" font-size=\"10\" text-anchor=\"end\">%.3g</text>\n", L - 4, T + 8, m);
    fprintf(f, "<text x=\"%g\" y=\"%g\" font-size=\"10\" text-anchor=\"end\">0</text>\n", L - 4, ym + 3);
    fprintf(f, "<text x=\"%g\" y=\"%g\" font-size=\"10\" text-anchor=\"end\">%.3g</text>\n", L - 4, H - B, -m);
    fprintf(f, "<text x=\"%g\" y=\"%g\" font-size=\"10\">%.6g</text>\n", L, H - 8, x0);
    fprintf(f, "<text x=\"%g\" y=\"%g\" font-size=\"10\" text-anchor=\"end\">%.6g</text>\n", W - R, H - 8, x1);
    fprintf(f, "<text x=\"%g\" y=\"%g\" font-size=\"10\" text-anchor=\"middle\">", (L + W - R) / 2, H - 8);
    esc(f, d->numeric_key ? d->key : "row");
    fputs("</text>\n</svg>\n", f);
}

void pdc_data_html(FILE* f, const pdc_data_result* d)
{
    char line[1024];
    fprintf(f, "<p class=\"data\">%s: %ld rows expected, %ld actual", fmt_name(d->format), d->nrow_e, d->nrow_a);
    if (d->key[0]) {
        fputs("; rows paired by <code>", f);
        esc(f, d->key);
        fputs("</code>", f);
    } else if (d->format != PDC_FMT_JSON) {
        fputs("; rows paired by index", f);
    }
    if (d->interpolated)
        fprintf(f, "; <b>compared on the union of %ld times by linear interpolation</b>", d->npaired);
    fprintf(f, "; %d of %d %s beyond their rules</p>\n", d->ncol_fail, d->ncol,
            d->format == PDC_FMT_JSON ? "values" : "columns");
    if (!d->ncol_fail) return;
    fputs("<table class=\"dcols\">\n<tr><th>column</th><th>rule</th><th>failing</th><th>max |Δ|</th>"
          "<th>where</th><th>max rel Δ</th><th>first beyond the rule</th></tr>\n", f);
    for (int i = 0; i < d->ncol; i++) {
        const pdc_col_result* c = &d->col[i];
        if (!c->nfail) continue;
        fputs("<tr><td><code>", f);
        esc(f, c->name);
        fprintf(f, "</code></td><td>abs %.3g, rel %.3g", c->abs_tol, c->rel_tol);
        if (c->rule_line) fprintf(f, " (manifest line %d)", c->rule_line);
        fprintf(f, "</td><td class=\"n\">%ld of %ld</td>", c->nfail, c->ncompared);
        fprintf(f, "<td class=\"n\">%.4g</td><td>", c->max_abs);
        if (d->numeric_key && c->max_abs_key == c->max_abs_key) fprintf(f, "%s = %.8g", d->key, c->max_abs_key);
        if (c->max_abs_row >= 0) fprintf(f, " (row %ld)", c->max_abs_row + 1);
        fprintf(f, "</td><td class=\"n\">%.4g</td><td>", c->max_rel);
        if (d->numeric_key && c->first_key == c->first_key) fprintf(f, "%s = %.8g", d->key, c->first_key);
        if (c->first_row >= 0) fprintf(f, " (row %ld)", c->first_row + 1);
        fputs(": ", f);
        esc(f, c->first);
        fputs("</td></tr>\n", f);
    }
    fputs("</table>\n", f);
    for (int i = 0; i < d->ncol; i++) {
        const pdc_col_result* c = &d->col[i];
        if (!c->nfail || c->npt < 1) continue;
        pdc_data_col_line(d, c, line, sizeof line);
        fputs("<figure class=\"dplot\">\n", f);
        svg_plot(f, d, c);
        fputs("<figcaption>", f);
        esc(f, line);
        fputs("</figcaption></figure>\n", f);
    }
}

void pdc_data_junit_line(const pdc_data_result* d, char* b, size_t n)
{
    b[0] = 0;
    size_t k = 0;
    int shown = 0;
    for (int i = 0; i < d->ncol && shown < 4 && k + 2 < n; i++) {
        const pdc_col_result* c = &d->col[i];
        if (!c->nfail) continue;
        if (shown++) k += (size_t)snprintf(b + k, n - k, "; ");
        if (k + 2 >= n) break;
        pdc_data_col_line(d, c, b + k, n - k);
        k = strlen(b);
    }
    if (shown < d->ncol_fail && k + 40 < n) snprintf(b + k, n - k, "; %d more failing", d->ncol_fail - shown);
}
