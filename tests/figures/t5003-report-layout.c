/* t5003-report-layout — report.pdf's summary page read back with poppler:
 * the values of all four sections start in one column, the validity
 * warnings of a run that passes 90 degrees three times stay on the one
 * summary page (each on a line of its own, the shared explanation once),
 * and no text runs past the page's right edge.  Runs the pendulum binary
 * (PD_PENDULUM). */
#include <json-c/json.h>
#include <math.h>
#include <poppler.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tap.h"

/* The x of the first match of text on page, or NAN; *count gets the matches. */
static double find_x(PopplerPage* page, const char* text, int* count)
{
    GList* rects = poppler_page_find_text(page, text);
    double x = NAN;
    int n = 0;
    for (GList* l = rects; l; l = l->next, n++) {
        PopplerRectangle* r = l->data;
        if (n == 0) x = fmin(r->x1, r->x2);
        poppler_rectangle_free(r);
    }
    g_list_free(rects);
    if (count) *count = n;
    return x;
}

int main(void)
{
    const char* pd = getenv("PD_PENDULUM");
    if (!pd) {
        ok(0, "PD_PENDULUM not set");
        return tap_done();
    }
    char dir[] = "/tmp/pd_layout_XXXXXX";
    if (!mkdtemp(dir)) {
        ok(0, "mkdtemp");
        return tap_done();
    }
    char cmd[2048], path[512], uri[600];
    snprintf(cmd, sizeof cmd, "'%s' run --set model.spring=1 --set initial.x2d=3 --set initial.y2d=-3"
             " --no-frames --no-video -f pdf -q -o '%s/out'", pd, dir);
    int rc = system(cmd);
    ok(rc == 0, "run with three 90-degree crossings (exit %d)", rc);

    snprintf(path, sizeof path, "%s/out/summary.json", dir);
    json_object* sum = json_object_from_file(path);
    json_object *w = NULL, *e = NULL;
    int nwarn = sum && json_object_object_get_ex(sum, "validity_warnings", &w) ? (int)json_object_array_length(w) : -1;
    double energy = sum && json_object_object_get_ex(sum, "energy_deviation", &e) ? json_object_get_double(e) : NAN;
    ok(nwarn == 3, "summary.json has 3 validity warnings (%d)", nwarn);

    snprintf(uri, sizeof uri, "file://%s/out/report.pdf", dir);
    PopplerDocument* doc = poppler_document_new_from_file(uri, NULL, NULL);
    int pages = doc ? poppler_document_get_n_pages(doc) : -1;
    // diagnostics, torque direction, path, then the summary on one page
    ok(pages == 4, "report.pdf: three figures and ONE summary page (%d pages)", pages);
    PopplerPage* page = pages >= 4 ? poppler_document_get_page(doc, 3) : NULL;
    if (page) {
        double pw, ph;
        poppler_page_get_size(page, &pw, &ph);
        /* One value per section; their left edges must coincide. */
        char ebuf[64];
        snprintf(ebuf, sizeof ebuf, "%.6g J", energy);
        const char* values[4] = { "1 N m/rad", "none needed", "rtol 1e-10", ebuf };
        const char* sections[4] = { "Model", "Initial state", "Solver", "Results" };
        double x[4];
        int all = 1;
        for (int i = 0; i < 4; i++) {
            x[i] = find_x(page, values[i], NULL);
            all &= !isnan(x[i]);
            printf("# %s: '%s' at x = %.2f pt\n", sections[i], values[i], x[i]);
        }
        ok(all, "a value of each section found on the summary page");
        double spread = 0;
        for (int i = 1; i < 4; i++) spread = fmax(spread, fabs(x[i] - x[0]));
        ok(all && spread < 0.5, "values of all sections start in one column (spread %.2f pt)", spread);

        int n90 = 0, nwhy = 0;
        find_x(page, "passed a relative angle of 90 degrees.", &n90);
        find_x(page, "The spring torque between two links", &nwhy);
        ok(n90 == 3, "the 3 warnings are on the summary page, each on one line (%d matches)", n90);
        ok(nwhy == 1, "their shared explanation is printed once (%d)", nwhy);

        /* Nothing runs off the page. */
        PopplerRectangle* rects = NULL;
        guint nrect = 0;
        double right = 0, bottom = 0;
        if (poppler_page_get_text_layout(page, &rects, &nrect)) {
            for (guint i = 0; i < nrect; i++) {
                right = fmax(right, fmax(rects[i].x1, rects[i].x2));
                bottom = fmax(bottom, fmax(rects[i].y1, rects[i].y2));
            }
            g_free(rects);
        }
        ok(nrect > 0 && right < pw && bottom < ph,
           "all %u glyphs inside the %.0f x %.0f pt page (right %.1f, bottom %.1f)", nrect, pw, ph,
           right, bottom);
        g_object_unref(page);
    }
    if (doc) g_object_unref(doc);
    if (sum) json_object_put(sum);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) printf("# could not remove %s\n", dir);
    return tap_done();
}
