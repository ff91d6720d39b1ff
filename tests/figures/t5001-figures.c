/* The report figures of a run, from a synthetic trajectory filled with
 * analytic columns: files per format, sizes, page counts, reproducibility,
 * the stopped-early notice, N links, bad input, and an RMS comparison with
 * golden PNGs in tests/golden/ (PD_GOLDEN_UPDATE=1 rewrites them). */
#include <errno.h>
#include <math.h>

#include "pd_config.h"
#include "figtest.h"
#include "figures/figures.h"
#include "pd_error.h"
#include "tap.h"

/* Largest RMS (0..255 per channel) a golden comparison accepts: antialiasing
 * differences between library builds stay far below it, a moved line or a
 * changed label does not. */
#define GOLDEN_RMS 1.5

#define SAMPLES 500

typedef struct run_data {
    pd_traj tr;
    int     nswitch[PD_MAX_LINKS];
    double* switch_t[PD_MAX_LINKS];
} run_data;

/* A chain swinging with known functions; switch times are the zeros of the
 * torque-direction functions. */
static int make_traj(run_data* d, int nlink)
{
    memset(d, 0, sizeof(*d));
    pd_traj* tr = &d->tr;
    if (pd_traj_init(tr, nlink, SAMPLES) < 0) return -1;
    tr->nrow = SAMPLES;
    for (int k = 0; k < SAMPLES; k++) {
        double t = 10.0 * k / (SAMPLES - 1);
        tr->col[tr->c_t][k] = t;
        for (int i = 0; i < nlink; i++) {
            double phi = 0.8 * sin(1.3 * t + i);
            tr->col[tr->c_q + 2 * i][k] = 2 * sin(phi);
            tr->col[tr->c_q + 2 * i + 1][k] = -2 * cos(phi);
            tr->col[tr->c_constraint + i][k] = 1e-6 * sin(7 * t + i) * exp(-0.2 * t);
            tr->col[tr->c_lamd + i][k] = 10 * sin(2 * t + i) + 5 * i;
            // Exact zeros every 50 samples: the log panel must leave them out.
            tr->col[tr->c_nud + i][k] = k % 50 == 0 ? 0 : 1e-8 * exp(-0.5 * t) * sin(5 * t + i);
        }
        double kin = 50 * (1 + cos(2 * t)), pot = 40 * cos(2 * t + 0.3), spr = 3 * sin(t) * sin(t);
        tr->col[tr->c_energy + 0][k] = kin;
        tr->col[tr->c_energy + 1][k] = pot;
        tr->col[tr->c_energy + 2][k] = spr;
        tr->col[tr->c_energy + 3][k] = 47.28697 + 4.5e-3 * sin(3 * t) * 0.5;
        for (int j = 0; j < tr->njoint; j++)
            tr->col[tr->c_torque + j][k] = sin(1.7 * t + j) > 0 ? 1 : -1;
    }
    for (int j = 0; j < tr->njoint; j++) {
        d->switch_t[j] = malloc(sizeof(double) * 16);
        for (int m = 1; m < 16; m++) {
            double ts = (m * M_PI - j) / 1.7;
            if (ts > 0 && ts < 10) d->switch_t[j][d->nswitch[j]++] = ts;
        }
    }
    return 0;
}

static void free_traj(run_data* d)
{
    for (int j = 0; j < d->tr.njoint; j++) free(d->switch_t[j]);
    pd_traj_free(&d->tr);
}

static void scenario(pd_scenario* s, unsigned formats)
{
    memset(s, 0, sizeof(*s));
    s->figures.width = 800;
    s->figures.height = 900;
    s->figures.torque_height = 300;
    s->figures.dpi = 100;
    s->output.formats = formats;
}

static const char* const keys[] = { "links", "solver", "rtol", "steps" };
static const char* const vals[] = { "2", "IDA <SUNDIALS> & friends", "1e-10", "5210" };

static void input(pd_figures_input* in, run_data* d, const pd_report_section* sec, int nsec)
{
    memset(in, 0, sizeof(*in));
    in->traj = &d->tr;
    in->friction = 0.0;
    in->njoint = d->tr.njoint;
    in->nswitch = d->nswitch;
    in->switch_t = (const double* const*)d->switch_t;
    in->nsection = nsec;
    in->section = sec;
    in->font_file = PD_FONT_FILE;
}

static int write_to(const pd_figures_input* in, const pd_scenario* s, const char* dir, char* err)
{
    return pd_figures_write(in, &s->figures, s->output.formats, dir, err, 512);
}

static const char* const names[] = { "diagnostics", "torque_direction" };
static const char* const exts[] = { "png", "svg", "pdf" };

/* Pixels of the stopped-early red (#cc0000, unlike the plots' #d62728) in the
 * top fifth of a PNG. */
static int red_on_top(const char* path)
{
    pdr_image img;
    char err[256];
    if (pdr_png_read(path, &img, err, sizeof err) < 0) return -1;
    int n = 0;
    for (int y = 0; y < img.height / 5; y++)
        for (int x = 0; x < img.width; x++) {
            const uint8_t* p = img.data + (size_t)y * img.stride + 4 * (size_t)x;
            n += p[0] > 150 && p[1] < 20 && p[2] < 20;
        }
    pdr_image_free(&img);
    return n;
}

static void golden(const char* dir)
{
    const char* root = getenv("PD_SOURCE_ROOT");
    int update = getenv("PD_GOLDEN_UPDATE") && strcmp(getenv("PD_GOLDEN_UPDATE"), "1") == 0;
    for (int i = 0; i < 2; i++) {
        char got[512], want[1024];
        snprintf(got, sizeof got, "%s/figures/%s.png", dir, names[i]);
        snprintf(want, sizeof want, "%s/tests/golden/synthetic_%s.png", root ? root : ".", names[i]);
        if (update) {
            size_t n;
            char* b = ft_read(got, &n);
            FILE* f = b ? fopen(want, "wb") : NULL;
            int good = f && fwrite(b, 1, n, f) == n;
            if (f) fclose(f);
            free(b);
            ok(good, "golden %s rewritten", want);
            continue;
        }
        if (!ft_exists(want)) {
            ok(1, "golden %s # SKIP not present", want);
            continue;
        }
        double rms = ft_png_rms(got, want);
        ok(rms >= 0 && rms <= GOLDEN_RMS, "%s matches its golden: RMS %.3f <= %.1f", names[i], rms,
           GOLDEN_RMS);
    }
}

int main(void)
{
    run_data d;
    make_traj(&d, 2);
    pd_report_section sec = { "Run", 4, keys, vals };
    pd_figures_input in;
    input(&in, &d, &sec, 1);
    pd_scenario s;
    scenario(&s, PD_FMT_PNG | PD_FMT_SVG | PD_FMT_PDF);
    char dir1[256], dir2[256], err[512], a[512], b[512];
    ft_tmpdir(dir1, sizeof dir1, "fig1");
    ft_tmpdir(dir2, sizeof dir2, "fig2");

    int r = write_to(&in, &s, dir1, err);
    ok(r == 0 && err[0] == 0, "figures written (err '%s')", err);
    int all = 1;
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 3; k++) {
            snprintf(a, sizeof a, "%s/figures/%s.%s", dir1, names[i], exts[k]);
            all &= ft_exists(a);
        }
    ok(all, "figures/diagnostics and torque_direction in png, svg and pdf");
    int w, h;
    snprintf(a, sizeof a, "%s/figures/diagnostics.png", dir1);
    ok(ft_png_size(a, &w, &h) == 0 && w == 800 && h == 900, "diagnostics.png is 800x900");
    snprintf(a, sizeof a, "%s/figures/torque_direction.png", dir1);
    ok(ft_png_size(a, &w, &h) == 0 && w == 800 && h == 300, "torque_direction.png is 800x300");
    for (int i = 0; i < 2; i++) {
        snprintf(a, sizeof a, "%s/figures/%s.svg", dir1, names[i]);
        int v = ft_svg_ok(a);
        ok(v != 0, "%s.svg parses as XML%s", names[i], v < 0 ? " # SKIP no libxml2" : "");
        snprintf(a, sizeof a, "%s/figures/%s.pdf", dir1, names[i]);
        ok(ft_pdf_pages(a) == 1, "%s.pdf has one page", names[i]);
    }
    snprintf(a, sizeof a, "%s/figures/diagnostics.svg", dir1);
    char* svg = ft_read(a, NULL);
    ok(svg && strstr(svg, "width=\"576pt\"") && strstr(svg, "height=\"648pt\""),
       "diagnostics.svg is 576x648 pt (800x900 px at 100 dpi)");
    free(svg);
    snprintf(a, sizeof a, "%s/report.pdf", dir1);
    ok(ft_pdf_pages(a) == 4, "report.pdf: three figures (diagnostics, torque direction, path) and one summary page (%d)", ft_pdf_pages(a));

    r = write_to(&in, &s, dir2, err);
    int same = r == 0;
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 3; k++) {
            snprintf(a, sizeof a, "%s/figures/%s.%s", dir1, names[i], exts[k]);
            snprintf(b, sizeof b, "%s/figures/%s.%s", dir2, names[i], exts[k]);
            if (!ft_same(a, b)) {
                same = 0;
                printf("# differs: %s\n", b);
            }
        }
    snprintf(a, sizeof a, "%s/report.pdf", dir1);
    snprintf(b, sizeof b, "%s/report.pdf", dir2);
    same &= ft_same(a, b);
    ok(same, "a second call gives byte-identical PNG, SVG, PDF and report.pdf");
    snprintf(a, sizeof a, "%s/figures/diagnostics.png", dir1);
    ok(red_on_top(a) == 0, "a complete run shows no red notice");
    golden(dir1);
    ft_rmtree(dir2);

    // Stopped early: every figure says so.
    ft_tmpdir(dir2, sizeof dir2, "fig3");
    in.stopped_early = "IDA could not converge (IDA_CONV_FAIL)";
    r = write_to(&in, &s, dir2, err);
    snprintf(a, sizeof a, "%s/figures/diagnostics.png", dir2);
    snprintf(b, sizeof b, "%s/figures/torque_direction.png", dir2);
    ok(r == 0 && red_on_top(a) > 50 && red_on_top(b) > 50, "stopped early: red notice on both figures");
    in.stopped_early = NULL;
    ft_rmtree(dir2);

    // Only PNG asked for; report.pdf all the same.
    ft_tmpdir(dir2, sizeof dir2, "fig4");
    scenario(&s, PD_FMT_PNG);
    r = write_to(&in, &s, dir2, err);
    snprintf(a, sizeof a, "%s/figures/diagnostics.svg", dir2);
    snprintf(b, sizeof b, "%s/figures/diagnostics.pdf", dir2);
    int only = r == 0 && !ft_exists(a) && !ft_exists(b);
    snprintf(a, sizeof a, "%s/figures/diagnostics.png", dir2);
    snprintf(b, sizeof b, "%s/report.pdf", dir2);
    ok(only && ft_exists(a) && ft_exists(b), "formats = png: PNGs and report.pdf only");
    ft_rmtree(dir2);

    // A long summary breaks onto more pages.
    enum { NKEY = 150 };
    const char* lk[NKEY];
    const char* lv[NKEY];
    char kbuf[NKEY][16];
    for (int i = 0; i < NKEY; i++) {
        snprintf(kbuf[i], sizeof kbuf[i], "key %d", i);
        lk[i] = kbuf[i];
        lv[i] = "a value long enough to wrap onto a second line when the column is narrow, "
                "which it is not, so it stays on one or two lines";
    }
    pd_report_section longsec[2] = { { "Run", 4, keys, vals }, { "Many lines", NKEY, lk, lv } };
    input(&in, &d, longsec, 2);
    scenario(&s, PD_FMT_PNG);
    ft_tmpdir(dir2, sizeof dir2, "fig5");
    r = write_to(&in, &s, dir2, err);
    snprintf(a, sizeof a, "%s/report.pdf", dir2);
    int pages = ft_pdf_pages(a);
    ok(r == 0 && pages > 4, "a long summary takes several pages (%d)", pages);
    ft_rmtree(dir2);

    // NaN samples: success, with a warning.
    d.tr.col[d.tr.c_lamd][100] = NAN;
    d.tr.col[d.tr.c_energy][200] = INFINITY;
    input(&in, &d, &sec, 1);
    ft_tmpdir(dir2, sizeof dir2, "fig6");
    r = write_to(&in, &s, dir2, err);
    ok(r == 0 && strstr(err, "warning") && strstr(err, "2 non-finite"),
       "NaN/Inf samples: figures written, warning '%s'", err);
    ft_rmtree(dir2);
    free_traj(&d);

    // Three links: every column plotted, one torque panel per joint.
    make_traj(&d, 3);
    input(&in, &d, &sec, 1);
    ft_tmpdir(dir2, sizeof dir2, "fig7");
    r = write_to(&in, &s, dir2, err);
    snprintf(a, sizeof a, "%s/figures/torque_direction.png", dir2);
    ok(r == 0 && ft_png_size(a, &w, &h) == 0 && w == 800 && h == 500,
       "3 links: torque figure grows to two panels, 800x500 (%dx%d)", w, h);
    ft_rmtree(dir2);
    free_traj(&d);

    // One link: no joint, still a torque figure saying so.
    make_traj(&d, 1);
    input(&in, &d, &sec, 1);
    ft_tmpdir(dir2, sizeof dir2, "fig8");
    r = write_to(&in, &s, dir2, err);
    snprintf(a, sizeof a, "%s/figures/torque_direction.png", dir2);
    ok(r == 0 && ft_exists(a), "1 link: figures written");
    ft_rmtree(dir2);

    // No samples at all (the solver failed at once).
    d.tr.nrow = 0;
    ft_tmpdir(dir2, sizeof dir2, "fig9");
    r = write_to(&in, &s, dir2, err);
    ok(r == 0, "empty trajectory: empty axes, no crash (err '%s')", err);
    ft_rmtree(dir2);
    free_traj(&d);

    // Bad output places and sizes.
    make_traj(&d, 2);
    input(&in, &d, &sec, 1);
    r = write_to(&in, &s, "/nonexistent-dir/out", err);
    ok(r == PD_ERR_INPUT && strstr(err, "/nonexistent-dir/out/figures"),
       "missing output directory: PD_ERR_INPUT naming it (%s)", err);
    scenario(&s, PD_FMT_PNG);
    s.figures.width = 0;
    ft_tmpdir(dir2, sizeof dir2, "fig10");
    r = write_to(&in, &s, dir2, err);
    ok(r == PD_ERR_INPUT && err[0], "zero figure width: PD_ERR_INPUT (%s)", err);
    ft_rmtree(dir2);
    free_traj(&d);

    ft_rmtree(dir1);
    ft_xml_cleanup();
    ft_font_teardown();
    return tap_done();
}
