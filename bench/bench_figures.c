/* Times the report figures for a 500-sample synthetic run (both figures in
 * PNG, SVG and PDF plus report.pdf; target <= 150 ms) and the animation
 * overlay per 700x700 frame (target <= 1 ms), and prints a table.  Times are
 * wall clock, best and median of several repetitions. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <pango/pangocairo.h>

#include "pd_config.h"
#include "bench_util.h"
#include "figures/figures.h"
#include "frames/overlay.h"
#include "plot/text.h"

#define SAMPLES 500
#define REPS    7
#define FRAMES  151

static void fill(pd_traj* tr)
{
    tr->nrow = SAMPLES;
    for (int k = 0; k < SAMPLES; k++) {
        double t = 10.0 * k / (SAMPLES - 1);
        tr->col[tr->c_t][k] = t;
        for (int i = 0; i < tr->nlink; i++) {
            tr->col[tr->c_constraint + i][k] = 1e-6 * sin(7 * t + i);
            tr->col[tr->c_lamd + i][k] = 10 * sin(2 * t + i);
            tr->col[tr->c_nud + i][k] = k % 50 ? 1e-8 * exp(-t) * sin(5 * t + i) : 0;
        }
        tr->col[tr->c_energy + 0][k] = 50 * (1 + cos(2 * t));
        tr->col[tr->c_energy + 1][k] = 40 * cos(2 * t);
        tr->col[tr->c_energy + 2][k] = 3 * sin(t) * sin(t);
        tr->col[tr->c_energy + 3][k] = 47.28697 + 2e-3 * sin(3 * t);
        tr->col[tr->c_torque][k] = sin(1.7 * t) > 0 ? 1 : -1;
    }
}

/* Best and median of REPS runs of pd_figures_write with these formats, ms. */
static int time_figures(const pd_figures_input* in, unsigned formats, const char* dir,
                        double* best, double* med)
{
    pd_scenario s;
    memset(&s, 0, sizeof s);
    s.figures.width = 800;
    s.figures.height = 900;
    s.figures.torque_height = 300;
    s.figures.dpi = 100;
    s.output.formats = formats;
    double t[REPS];
    char err[512];
    for (int r = 0; r < REPS; r++) {
        double t0 = bench_now();
        if (pd_figures_write(in, &s.figures, s.output.formats, dir, err, sizeof err) != 0) {
            fprintf(stderr, "bench_figures: %s\n", err);
            return -1;
        }
        t[r] = (bench_now() - t0) * 1e3;
    }
    qsort(t, REPS, sizeof t[0], bench_cmp_double);
    *best = t[0];
    *med = t[REPS / 2];
    return 0;
}

int main(void)
{
    char dir[] = "/tmp/pd-bench-figures.XXXXXX";
    if (!mkdtemp(dir)) {
        perror("bench_figures: mkdtemp");
        return 1;
    }
    pd_traj tr;
    if (pd_traj_init(&tr, 2, SAMPLES) < 0) return 1;
    fill(&tr);
    double sw[5];
    int nsw = 0;
    for (int m = 1; m <= 5; m++) sw[nsw++] = m * M_PI / 1.7;
    const double* swp[1] = { sw };
    const char* k[2] = { "links", "samples" };
    const char* v[2] = { "2", "500" };
    pd_report_section sec = { "Run", 2, k, v };
    pd_figures_input in = { &tr, 0.0, 1, &nsw, swp, NULL, 1, &sec, NULL, 0, NULL, NULL, NULL };

    double t0 = bench_now();
    pdr_text* text;
    char err[256];
    if (pdr_text_create(&text, PD_FONT_FILE, err, sizeof err) < 0) {
        fprintf(stderr, "bench_figures: %s\n", err);
        return 1;
    }
    double first_font = (bench_now() - t0) * 1e3;
    pdr_text_destroy(text);
    t0 = bench_now();
    pdr_text_create(&text, PD_FONT_FILE, err, sizeof err);
    double later_font = (bench_now() - t0) * 1e3;
    pdr_text_destroy(text);

    struct { const char* name; unsigned formats; double best, med; } row[] = {
        { "report.pdf only (formats = none)", 0, 0, 0 },
        { "+ both figures as PNG", 1, 0, 0 },
        { "+ both figures as SVG", 2, 0, 0 },
        { "+ both figures as PDF", 4, 0, 0 },
        { "all: png,svg,pdf + report.pdf", 7, 0, 0 },
    };
    int nrow = (int)(sizeof row / sizeof row[0]);
    for (int i = 0; i < nrow; i++)
        if (time_figures(&in, row[i].formats, dir, &row[i].best, &row[i].med) < 0) return 1;

    // Overlay: static layer once, then title + composite per frame.
    pdr_overlay_settings os = { 700, 700, -4.25, 4.25, -4.25, 4.25, "x", "y", 0, PD_FONT_FILE };
    pdr_overlay* ov;
    t0 = bench_now();
    if (pdr_overlay_create(&ov, &os) < 0) return 1;
    double ov_create = (bench_now() - t0) * 1e3;
    uint8_t* frame = malloc(700 * 700 * 4);
    memset(frame, 255, 700 * 700 * 4);
    double ft[FRAMES];
    for (int f = 0; f < FRAMES; f++) {
        char title[64];
        snprintf(title, sizeof title, "Running time: %.2f sec", f / 15.0);
        double a = bench_now();
        pdr_overlay_draw(ov, frame, 700 * 4, title);
        ft[f] = (bench_now() - a) * 1e3;
    }
    double total = 0;
    for (int f = 0; f < FRAMES; f++) total += ft[f];
    qsort(ft, FRAMES, sizeof ft[0], bench_cmp_double);
    pdr_overlay_destroy(ov);
    free(frame);

    printf("%-44s %10s %10s\n", "figures, 500 samples (wall ms)", "best", "median");
    for (int i = 0; i < nrow; i++) {
        double b = row[i].best, m = row[i].med;
        if (i > 0 && i < nrow - 1) {
            b -= row[0].best;
            m -= row[0].med;
        }
        printf("%-44s %10.2f %10.2f\n", row[i].name, b, m);
    }
    printf("%-44s %10.2f\n", "font set-up, first in process", first_font);
    printf("%-44s %10.2f\n", "font set-up, later", later_font);
    printf("\n%-44s %10s %10s %10s\n", "overlay 700x700 (wall ms)", "best", "median", "mean");
    printf("%-44s %10.2f\n", "create (static layer)", ov_create);
    printf("%-44s %10.3f %10.3f %10.3f\n", "per frame: title + composite", ft[0], ft[FRAMES / 2],
           total / FRAMES);
    printf("%-44s %10.2f\n", "151 frames", total);

    char path[256];
    static const char* const files[] = {
        "figures/diagnostics.png", "figures/diagnostics.svg", "figures/diagnostics.pdf",
        "figures/torque_direction.png", "figures/torque_direction.svg",
        "figures/torque_direction.pdf", "report.pdf", "figures", NULL,
    };
    for (int i = 0; files[i]; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        if (remove(path) != 0 && errno != ENOENT) perror(path);
    }
    rmdir(dir);
    pd_traj_free(&tr);
    pango_cairo_font_map_set_default(NULL);
    cairo_debug_reset_static_data();
    FcFini();
    return 0;
}
