#include "pipeline/preflight.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "pd_error.h"

/* Frames in flight in render/frames (its default ring) and the buffers per
 * frame: the GL read-back, the overlay, the PNG rows and the encoder's
 * planes. */
enum { FRAME_SLOTS = 4, FRAME_BUFFERS = 4 };
#define PD_ANIM_ADDRESS_BASE (40.0 * 1024 * 1024)  // bytes of address space GL and the encoder reserve

static double read_cgroup_limit(void)
{
    static const char* const paths[] = {
        "/sys/fs/cgroup/memory.max",                    // cgroup v2
        "/sys/fs/cgroup/memory/memory.limit_in_bytes",  // cgroup v1
    };
    for (size_t i = 0; i < sizeof paths / sizeof paths[0]; i++) {
        FILE* f = fopen(paths[i], "r");
        if (!f) continue;
        char buf[64] = "";
        int got = fgets(buf, sizeof buf, f) != NULL;
        fclose(f);
        if (!got) continue;
        char* end;
        double v = strtod(buf, &end);
        if (end != buf && v > 0) return v;
    }
    return INFINITY;
}

double pd_preflight_auto_budget(double* from)
{
    double m = INFINITY;
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0) m = (double)pages * (double)page;
    struct rlimit rl;
    if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) m = fmin(m, (double)rl.rlim_cur);
    if (getrlimit(RLIMIT_DATA, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) m = fmin(m, (double)rl.rlim_cur);
    m = fmin(m, read_cgroup_limit());
    if (!isfinite(m)) m = 8.0 * 1024 * 1024 * 1024;  // nothing known: assume 8 GiB
    if (from) *from = m;
    return 0.5 * m;
}

void pd_preflight_estimate(const pd_scenario* sc, int figures, int animation, pd_preflight_need* need)
{
    const double d = sizeof(double);
    double n = sc->model.links, ny = 8.0 * n, samples = sc->solver.samples;
    memset(need, 0, sizeof *need);
    need->traj = samples * (10 * n + 4 + 1) * d;
    if (animation && (sc->output.frames || sc->output.video)) {
        double nframe = floor((sc->solver.tf - sc->solver.t0) * sc->animation.fps) + 2;
        double px = (double)sc->animation.width * sc->animation.height * 4;
        need->frames = nframe * (2 * n + 1) * d + FRAME_SLOTS * FRAME_BUFFERS * px * sc->animation.msaa;
        // An ensemble: every chain's link vectors at every frame, and the
        // trail's points per chain (issue 19).
        need->frames += (sc->animation.ensemble - 1) * nframe * (2 * n + 4) * d;
    }
    if (figures && sc->output.formats) {
        // Series are drawn from the samples, with a column or so per link
        // of working copies (measured); a few surfaces.
        double px = (double)sc->figures.width * (sc->figures.height + sc->figures.torque_height) * 4;
        need->figures = samples * (n + 4) * d + 4 * px;
    }
    need->solver = 6 * ny * ny * d + 64 * ny * d;
    need->total = need->traj + need->frames + need->figures + need->solver;
}

static void human(char* buf, size_t size, double b)
{
    static const char* const u[] = { "B", "KiB", "MiB", "GiB", "TiB", "PiB" };
    int i = 0;
    while (b >= 1024 && i < 5) {
        b /= 1024;
        i++;
    }
    snprintf(buf, size, "%.3g %s", b, u[i]);
}

int pd_preflight_memory(const pd_scenario* sc, int figures, int animation, char* err, size_t errlen)
{
    pd_preflight_need need;
    pd_preflight_estimate(sc, figures, animation, &need);
    double from = 0, budget = sc->output.max_memory > 0 ? sc->output.max_memory : pd_preflight_auto_budget(&from);
    if (need.total <= budget) return 0;
    char t[32], b[32], f[32], tr[32], fr[32], fg[32];
    human(t, sizeof t, need.total);
    human(b, sizeof b, budget);
    human(f, sizeof f, from);
    human(tr, sizeof tr, need.traj);
    human(fr, sizeof fr, need.frames);
    human(fg, sizeof fg, need.figures);
    char what[128];
    if (sc->output.max_memory > 0) snprintf(what, sizeof what, "%s", b);
    else snprintf(what, sizeof what, "auto = %s, half of %s usable", b, f);
    const char* big = need.traj >= need.frames && need.traj >= need.figures
                          ? "lower [solver] samples or [model] links"
                      : need.frames >= need.figures
                          ? "lower [animation] fps, width, height or msaa, shorten tf - t0, or turn "
                            "off [output] frames and video"
                          : "lower [solver] samples or the [figures] sizes, or set [output] formats "
                            "empty";
    snprintf(err, errlen, "this run would hold about %s, above [output] max_memory (%s): samples %s "
             "([solver] samples = %d rows of %d doubles for [model] links = %d), frames %s, figures %s; "
             "%s, or raise [output] max_memory", t, what, tr, sc->solver.samples, 10 * sc->model.links + 5,
             sc->model.links, fr, fg, big);
    return PD_ERR_INPUT;
}

int pd_preflight_address_space(const pd_scenario* sc, char* err, size_t errlen)
{
    struct rlimit rl;
    if (getrlimit(RLIMIT_AS, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY) return 0;
    FILE* f = fopen("/proc/self/statm", "r");
    unsigned long pages = 0;
    int got = f && fscanf(f, "%lu", &pages) == 1;
    if (f) fclose(f);
    long page = sysconf(_SC_PAGESIZE);
    if (!got || page <= 0) return 0;
    double used = (double)pages * (double)page, room = (double)rl.rlim_cur - used;
    // The GL context (Mesa's llvmpipe: its threads, LLVM's compiler), the
    // encoder and the frame ring: measured ~60 MB above a run without
    // animation at 700 x 700, plus the ring itself.
    double px = (double)sc->animation.width * sc->animation.height * 4;
    double need = PD_ANIM_ADDRESS_BASE + FRAME_SLOTS * FRAME_BUFFERS * px * (sc->animation.msaa > 1 ? sc->animation.msaa : 1);
    if (room >= need) return 0;
    char r[32], n[32], l[32];
    human(r, sizeof r, room > 0 ? room : 0);
    human(n, sizeof n, need);
    human(l, sizeof l, (double)rl.rlim_cur);
    snprintf(err, errlen, "the address-space limit (%s, ulimit -v) leaves %s; the animation needs about %s"
             " (GL, encoder, frame ring): raise the limit, lower [animation] width, height or msaa, or turn off"
             " [output] frames and video", l, r, n);
    return PD_ERR_NOMEM;
}

int pd_preflight_start(const pd_model* m, const pd_scenario* sc, const double* y0, const double* yp0,
                       char* err, size_t errlen)
{
    // IDA's first step is about 1/||y'||_WRMS with weights 1/(rtol |y| + atol)
    // over the differential components (q, u); an overflow there leaves it
    // with a zero step.
    double norm = 0;
    int finite = 1;
    for (int i = 0; i < m->ny; i++) finite &= isfinite(y0[i]) && isfinite(yp0[i]);
    for (int i = 0; finite && i < 2 * m->nq; i++) {
        double w = yp0[i] / (sc->solver.rtol * fabs(y0[i]) + sc->solver.atol);
        norm += w * w;
    }
    if (finite && isfinite(norm) && norm < 1e300) return 0;
    snprintf(err, errlen, "the model's scales are beyond double precision: the initial rates are %s "
             "(gravity = %g, spring = %g, friction = %g, with the [model] masses and lengths and "
             "[solver] atol = %g); lower [model] gravity, spring or friction, or bring mass and "
             "length nearer 1", finite ? "too large to integrate" : "not finite", sc->model.gravity,
             sc->model.spring, sc->model.friction, sc->solver.atol);
    return PD_ERR_INPUT;
}
