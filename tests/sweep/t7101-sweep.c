/* Sweeps without the CLI: [sweep] expansion (linspace, logspace, lists;
 * grid order, zip, random draws), sweep.* overrides, bad definitions and
 * bad run values found up front with the run named; initial angles; flip
 * events and the stop at the first flip. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pd_error.h"
#include "pipeline/pipeline.h"
#include "scenario/scenario.h"
#include "sweep/sweep.h"
#include "tap.h"

static int parse(pd_sweep_def* d, const char* ini, int nset, const char* const* set, char* err, size_t n)
{
    return pd_sweep_def_parse(d, "t.ini", ini, strlen(ini), nset, set, err, n);
}

static void test_expansion(void)
{
    char err[1024] = "";
    pd_sweep_def d;
    int r = parse(&d, "[solver]\ntf = 1\n[sweep]\nmodel.spring = 0:50:11\nsolver.rtol = logspace(-3, -11, 9)\n",
                  0, NULL, err, sizeof err);
    ok(r == 0, "grid of linspace x logspace parses (%s)", err);
    ok(d.nkey == 2 && d.count == 99 && d.mode == PD_SWEEP_GRID, "11 x 9 = 99 runs (%ld)", d.count);
    char b[64];
    ok(d.key[0].n == 11 && pd_sweep_key_num(&d.key[0], 0) == 0 && pd_sweep_key_num(&d.key[0], 10) == 50 &&
       pd_sweep_key_num(&d.key[0], 3) == 15 && strcmp(pd_sweep_key_text(&d.key[0], 3, b, sizeof b), "15") == 0,
       "linspace 0:50:11 = 0, 5, ..., 50 (text '15')");
    ok(d.key[1].n == 9 && pd_sweep_key_num(&d.key[1], 0) == 1e-3 && pd_sweep_key_num(&d.key[1], 8) == 1e-11 &&
       strcmp(pd_sweep_key_text(&d.key[1], 2, b, sizeof b), "1e-05") == 0,
       "logspace(-3, -11, 9) = 1e-3 ... 1e-11 (text '%s')", pd_sweep_key_text(&d.key[1], 2, b, sizeof b));
    ok(pd_sweep_value_index(&d, 0, 0) == 0 && pd_sweep_value_index(&d, 8, 1) == 8 &&
       pd_sweep_value_index(&d, 9, 0) == 1 && pd_sweep_value_index(&d, 9, 1) == 0 &&
       strcmp(pd_sweep_value_text(&d, 98, 0, b, sizeof b), "50") == 0, "grid order: the first key varies slowest");
    pd_scenario sc;
    r = pd_sweep_scenario(&d, 13, NULL, &sc, err, sizeof err);
    ok(r == 0 && sc.model.spring == 5 && sc.solver.rtol == 1e-7 && sc.solver.tf == 1, "run 13: spring 5, rtol 1e-7, the file's tf");
    pd_scenario_free(&sc);
    pd_sweep_def_free(&d);

    const char* sets[2] = { "sweep.model.spring=1,2,3", "solver.tf=2" };
    r = parse(&d, "[sweep]\nmode = zip\nmodel.spring = 7, 8, 9\nmodel.gravity = 1,  2,3\n", 2, sets, err, sizeof err);
    ok(r == 0 && d.mode == PD_SWEEP_ZIP && d.count == 3, "zip of two lists of 3: 3 runs");
    r = pd_sweep_scenario(&d, 2, NULL, &sc, err, sizeof err);
    ok(r == 0 && sc.model.spring == 3 && sc.model.gravity == 3 && sc.solver.tf == 2,
       "--set sweep.KEY replaces the file's list; other --set apply to every run");
    pd_scenario_free(&sc);
    ok(d.nset == 1 && strcmp(d.set[0], "solver.tf=2") == 0, "only the scenario override is kept for the runs");
    pd_sweep_def_free(&d);

    r = parse(&d, "[sweep]\nrandom = 200\nseed = 7\nmodel.spring = 0:10:2\nsolver.rtol = logspace(-8, -4, 2)\n"
              "model.links = 1, 2\n", 0, NULL, err, sizeof err);
    ok(r == 0 && d.mode == PD_SWEEP_RANDOM && d.count == 200, "random = 200: 200 runs");
    int inrange = 1, both = 0, spread = 0;
    for (long i = 0; i < 200; i++) {
        double s = atof(pd_sweep_value_text(&d, i, 0, b, sizeof b));
        double t = atof(pd_sweep_value_text(&d, i, 1, b, sizeof b));
        const char* l = pd_sweep_value_text(&d, i, 2, b, sizeof b);
        inrange &= s >= 0 && s <= 10 && t >= 1e-8 && t <= 1e-4 && (!strcmp(l, "1") || !strcmp(l, "2"));
        both |= !strcmp(l, "2") ? 2 : 1;
        spread += t < 1e-6;
    }
    ok(inrange, "random draws lie in their ranges and lists");
    ok(both == 3 && spread > 60 && spread < 140, "lists drawn from both entries; logspace log-uniform (%d of 200 below 1e-6)", spread);
    pd_sweep_def d2;
    parse(&d2, "[sweep]\nrandom = 200\nseed = 7\nmodel.spring = 0:10:2\nsolver.rtol = logspace(-8, -4, 2)\n"
          "model.links = 1, 2\n", 0, NULL, err, sizeof err);
    char b2[64];
    int same = 1;
    for (long i = 0; i < 200; i++)
        same &= strcmp(pd_sweep_value_text(&d, i, 0, b, sizeof b), pd_sweep_value_text(&d2, i, 0, b2, sizeof b2)) == 0;
    ok(same && d.hash == d2.hash, "same seed, same draws and hash");
    r = pd_sweep_check(&d, 0, 0, NULL, err, sizeof err);
    ok(r == 0 && d.max_links == 2, "all random runs check; max links 2");
    pd_sweep_def_free(&d);
    pd_sweep_def_free(&d2);
}

static void bad(const char* ini, const char* want, const char* what)
{
    char err[1024] = "";
    pd_sweep_def d;
    int r = parse(&d, ini, 0, NULL, err, sizeof err);
    if (r == 0) {
        r = pd_sweep_check(&d, 0, 0, NULL, err, sizeof err);
        pd_sweep_def_free(&d);
    }
    ok(r == PD_ERR_INPUT && strstr(err, want) != NULL, "%s: input error naming '%s' (%s)", what, want, err);
}

static void test_bad(void)
{
    bad("[solver]\ntf = 1\n", "no [sweep] section", "no [sweep]");
    bad("[sweep]\nmode = grid\n", "names no key", "[sweep] without keys");
    bad("[sweep]\nmodel.spring = 0:1\n", "model.spring = 0:1", "two fields");
    bad("[sweep]\nmodel.spring = 0:1:0\n", "count >= 1", "zero count");
    bad("[sweep]\nmodel.spring = logspace(1, 2, 3\n", "')'", "unclosed logspace");
    bad("[sweep]\nmodel.spring = 1,,2\n", "entry 2", "empty list entry");
    bad("[sweep]\nmode = diagonal\nmodel.spring = 1\n", "grid or zip", "unknown mode");
    bad("[sweep]\nkeep = everything\nmodel.spring = 1\n", "summary, data or all", "unknown keep");
    bad("[sweep]\nstop_at = never\nmodel.spring = 1\n", "first_flip", "unknown stop_at");
    bad("[sweep]\nspeed = 3\n", "unknown key", "unknown reserved key");
    bad("[sweep]\nmode = zip\nmodel.spring = 1,2\nmodel.gravity = 1,2,3\n", "one length", "zip of unequal lists");
    bad("[sweep]\nmodel.spring = 1\nmodel.spring = 2\n", "duplicate", "duplicate varied key");
    bad("[sweep]\nmodel.sprung = 1,2\n", "sprung", "unknown scenario key");
    bad("[sweep]\nmodel.spring = 5, 10, -1, 20\n", "run 2 (model.spring = -1)", "a bad value in run 2");
    bad("[model]\nlinks = two\n[sweep]\nmodel.spring = 1\n", "links", "bad base scenario");
    bad("[sweep]\nmodel.links = 1:3:3\ninitial.x3 = 1\n", "run 0", "a key only some runs can take");
}

static void test_angles(void)
{
    char err[512] = "";
    pd_scenario sc;
    pd_scenario_default(&sc);
    int r = pd_scenario_load_string(&sc, "[model]\nlength = 2, 1\n[initial]\ntheta1 = 90\ntheta2 = 180\nomega2 = 57.29577951308232\n",
                                    "a.ini", err, sizeof err);
    if (r == 0) r = pd_scenario_finish(&sc, err, sizeof err);
    ok(r == 0, "theta/omega keys load (%s)", err);
    ok(fabs(sc.initial.pos[0] - 2) < 1e-15 && fabs(sc.initial.pos[1]) < 1e-15 && fabs(sc.initial.pos[2]) < 1e-15 && fabs(sc.initial.pos[3] - 1) < 1e-15,
       "theta1 = 90: link 1 horizontal to the right; theta2 = 180: link 2 straight up");
    ok(sc.initial.vel[0] == 0 && sc.initial.vel[1] == 0, "a link placed by angle without a rate starts at rest");
    ok(fabs(sc.initial.vel[2] + 1) < 1e-12 && fabs(sc.initial.vel[3]) < 1e-12, "omega2 = 1 rad/s at the top: moving left at 1 m/s");
    pd_scenario_free(&sc);
    pd_scenario_default(&sc);
    r = pd_scenario_load_string(&sc, "[initial]\ntheta1 = 30\ny1 = 1\n", "b.ini", err, sizeof err);
    if (r == 0) r = pd_scenario_finish(&sc, err, sizeof err);
    ok(r == PD_ERR_INPUT && strstr(err, "theta1") && strstr(err, "y1"), "theta1 with y1: input error naming both (%s)", err);
    pd_scenario_free(&sc);
    pd_scenario_default(&sc);
    r = pd_scenario_set(&sc, "initial.omega1=10", err, sizeof err);
    if (r == 0) r = pd_scenario_set(&sc, "initial.x1d=1", err, sizeof err);
    if (r == 0) r = pd_scenario_finish(&sc, err, sizeof err);
    ok(r == PD_ERR_INPUT && strstr(err, "omega1") && strstr(err, "x1d"), "omega1 with x1d: input error naming both (%s)", err);
    pd_scenario_free(&sc);
    pd_scenario_default(&sc);
    r = pd_scenario_set(&sc, "initial.theta3=10", err, sizeof err);
    if (r == 0) r = pd_scenario_finish(&sc, err, sizeof err);
    ok(r == PD_ERR_INPUT && strstr(err, "theta3") && strstr(err, "link 3"), "theta3 of a 2-link chain: input error");
    pd_scenario_free(&sc);
}

/* One link, no spring: released at the bottom with enough speed to go
 * over the top, it flips; with too little it swings and never flips. */
static void test_flips(void)
{
    char err[512] = "";
    for (int k = 0; k < 3; k++) {
        pd_scenario sc;
        pd_scenario_default(&sc);
        // l = 1, g = 9.81, inertia m l^2/3 + m l^2 about the pivot: the top
        // needs omega^2 (4/3) l^2 / 2 > 2 g l  ->  omega > 5.42 rad/s.
        const char* w = k == 1 ? "initial.omega1=200" : "initial.omega1=400";
        const char* sets[] = { "model.links=1", "model.length=1", "model.spring=0", "initial.theta1=0", w,
                               "solver.tf=3", "solver.samples=2" };
        int r = 0;
        for (size_t i = 0; r == 0 && i < sizeof sets / sizeof *sets; i++) r = pd_scenario_set(&sc, sets[i], err, sizeof err);
        if (r == 0) r = pd_scenario_finish(&sc, err, sizeof err);
        pd_pipeline_settings ps;
        pd_pipeline_default_settings(&ps);
        ps.data = ps.figures = ps.animation = 0;
        ps.flips = 1;
        ps.stop_at_flip = k == 2;
        pd_pipeline_result res;
        r = r ? r : pd_pipeline_run(&sc, &ps, &res, err, sizeof err);
        int nflip = 0;
        double first = NAN;
        for (int e = 0; e < res.run.nevent; e++)
            if (res.run.event[e].kind == PD_EVENT_FLIP) {
                if (!nflip) first = res.run.event[e].t;
                nflip++;
            }
        if (k == 1) {
            ok(r == 0 && nflip == 0, "200 deg/s from the bottom: swings, no flip (%d)", nflip);
        } else if (k == 0) {
            ok(r == 0 && nflip >= 2 && first > 0.3 && first < 1.5, "400 deg/s: flips every turn (%d, first at %.3f s)", nflip, first);
        } else {
            const double* y = res.run.y_end;
            ok(r == 0 && res.run.success && res.run.stopped_at_flip && nflip == 1 && res.run.t == first,
               "stop_at_flip: a successful run that ends at the flip (t = %.4f)", res.run.t);
            ok(y && fabs(y[0]) < 1e-6 && fabs(y[1] - 1) < 1e-6, "the end state is the upward vertical (x %.2g, y %.6f)",
               y ? y[0] : NAN, y ? y[1] : NAN);
        }
        pd_pipeline_result_free(&res);
        pd_scenario_free(&sc);
    }
}

int main(void)
{
    test_expansion();
    test_bad();
    test_angles();
    test_flips();
    return tap_done();
}
