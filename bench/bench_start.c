/* bench_start — how long the `pendulum` executable takes end to end for the
 * short commands CI loops over: `pendulum --version`, and `pendulum compare`
 * of two 700 x 700 PNGs (one pixel apart, like a regression), against
 * `pendulum run --help`, which loads the full module.  Each is run 21 times
 * (fork + exec + wait); the table gives the median wall time and the median
 * CPU time (user + system, which a loaded machine does not inflate).
 * argv[1] is the pendulum executable.  Prints a table; asserts nothing. */
#include "bench_util.h"
#include "io/pngio.h"

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

enum { REPS = 21 };

static void row(const char* what, char* const* argv)
{
    double w[REPS], c[REPS];
    int code = 0;
    for (int i = 0; i < REPS; i++) code = bench_run_child(argv, &w[i], &c[i]);
    qsort(w, REPS, sizeof *w, bench_cmp_double);
    qsort(c, REPS, sizeof *c, bench_cmp_double);
    printf("| %-46s | %8.2f ms | %8.2f ms | %8.2f ms | exit %d\n", what, w[REPS / 2] * 1e3,
           w[0] * 1e3, c[REPS / 2] * 1e3, code);
}

static void make_image(pdr_image* img, int shift)
{
    pdr_image_alloc(img, 700, 700);
    for (int y = 0; y < 700; y++)
        for (int x = 0; x < 700; x++) {
            uint8_t* p = img->data + (size_t)y * (size_t)img->stride + 4 * (size_t)x;
            p[0] = (uint8_t)(128 + 127 * sin(x * 0.031));
            p[1] = (uint8_t)(128 + 127 * cos(y * 0.017));
            p[2] = (uint8_t)((x ^ y) & 0xff);
            p[3] = 255;
        }
    img->data[4 * 350 + (size_t)img->stride * 350] ^= (uint8_t)shift;
}

int main(int argc, char** argv)
{
    const char* pd = argc > 1 ? argv[1] : getenv("PD_PENDULUM");
    if (!pd) {
        fprintf(stderr, "usage: bench_start PENDULUM\n");
        return 2;
    }
    char dir[] = "/tmp/pd_bench_start.XXXXXX";
    if (!mkdtemp(dir)) return 2;
    char a[64], b[64];
    snprintf(a, sizeof a, "%s/a.png", dir);
    snprintf(b, sizeof b, "%s/b.png", dir);
    pdr_image ia, ib;
    make_image(&ia, 0);
    make_image(&ib, 8);
    pdr_png_write(a, ia.data, 700, 700, ia.stride, 0, NULL, 0);
    pdr_png_write(b, ib.data, 700, 700, ib.stride, 0, NULL, 0);
    pdr_image_free(&ia);
    pdr_image_free(&ib);
    printf("| %-46s | %11s | %11s | %11s |\n", "command (21 runs)", "median wall", "best wall",
           "median CPU");
    char* version[] = { (char*)pd, "--version", NULL };
    char* cmp_same[] = { (char*)pd, "compare", a, a, NULL };
    char* cmp_diff[] = { (char*)pd, "compare", a, b, NULL };
    char* run_help[] = { (char*)pd, "run", "--help", NULL };
    row("pendulum --version", version);
    row("pendulum compare a.png a.png (700x700, equal)", cmp_same);
    row("pendulum compare a.png b.png (one pixel off)", cmp_diff);
    row("pendulum run --help (loads the full module)", run_help);
    // One SVG and one PDF pair (issue 20: <= 0.1 s): pendulum-vector.so, not the full module.
    char sa[64], sb[64], qa[64], qb[64], cmd[512];
    snprintf(sa, sizeof sa, "%s/a.svg", dir);
    snprintf(sb, sizeof sb, "%s/b.svg", dir);
    snprintf(qa, sizeof qa, "%s/a.pdf", dir);
    snprintf(qb, sizeof qb, "%s/b.pdf", dir);
    FILE* f = fopen(sa, "w");
    if (f) {
        fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"700\" height=\"700\">"
                   "<rect width=\"700\" height=\"700\" fill=\"#fff\"/><path d=\"M 50 600 C 200 100 "
                   "400 100 650 500\" stroke=\"#1f77b4\" stroke-width=\"3\" fill=\"none\"/>"
                   "<text x=\"60\" y=\"60\" font-size=\"24\">pendulum</text></svg>\n");
        fclose(f);
    }
    snprintf(cmd, sizeof cmd, "sed 's/#1f77b4/#ff7f0e/' %s > %s && rsvg-convert -f pdf -o %s %s && "
             "rsvg-convert -f pdf -o %s %s", sa, sb, qa, sa, qb, sb);
    int have_pdf = system(cmd) == 0;
    char* svg_diff[] = { (char*)pd, "compare", sa, sb, NULL };
    char* pdf_diff[] = { (char*)pd, "compare", qa, qb, NULL };
    row("pendulum compare a.svg b.svg (700x700)", svg_diff);
    if (have_pdf) row("pendulum compare a.pdf b.pdf (rsvg-convert's)", pdf_diff);
    else printf("(rsvg-convert failed: no PDF row)\n");
    unlink(sa);
    unlink(sb);
    unlink(qa);
    unlink(qb);
    unlink(a);
    unlink(b);
    rmdir(dir);
    return 0;
}
