/* The pipeline as a library call: a run in memory writes nothing, keeps the
 * samples on request, matches the reference, agrees with itself on two
 * threads at once, and reports a solver stop with the partial result. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "pd_error.h"
#include "pipeline/pipeline.h"
#include "tap.h"

static int scenario(pd_scenario* sc, const char* const* set, int nset)
{
    char err[512];
    if (pd_scenario_default(sc) < 0) return -1;
    for (int i = 0; i < nset; i++)
        if (pd_scenario_set(sc, set[i], err, sizeof err) < 0) return -1;
    return pd_scenario_finish(sc, err, sizeof err);
}

typedef struct job {
    const pd_scenario* sc;
    pd_pipeline_result res;
    int rc;
} job;

static void* worker(void* arg)
{
    job* j = arg;
    pd_pipeline_settings ps;
    pd_pipeline_default_settings(&ps);
    ps.data = ps.figures = ps.animation = 0;
    ps.keep_traj = 1;
    char err[512];
    j->rc = pd_pipeline_run(j->sc, &ps, &j->res, err, sizeof err);
    return NULL;
}

int main(void)
{
    char dir[] = "/tmp/pd_pipeline_XXXXXX";
    if (!mkdtemp(dir)) return 1;
    char outdir[600], set_dir[700];
    snprintf(outdir, sizeof outdir, "%s/never", dir);
    snprintf(set_dir, sizeof set_dir, "output.dir=%s", outdir);
    const char* set[] = { set_dir };
    pd_scenario sc;
    ok(scenario(&sc, set, 1) == 0, "default scenario resolves");

    job a = { &sc, { 0 }, 0 }, b = { &sc, { 0 }, 0 };
    pthread_t ta, tb;
    pthread_create(&ta, NULL, worker, &a);
    pthread_create(&tb, NULL, worker, &b);
    pthread_join(ta, NULL);
    pthread_join(tb, NULL);
    struct stat st;
    ok(a.rc == 0 && b.rc == 0 && a.res.run.success, "both runs succeed (%d, %d)", a.rc, b.rc);
    ok(stat(outdir, &st) != 0, "a run without outputs creates no directory");
    ok(a.res.traj.nrow == sc.solver.samples, "samples kept (%d of %d)", a.res.traj.nrow, sc.solver.samples);
    ok(a.res.y_end && a.res.t_end == sc.solver.tf, "final state at tf (%.17g)", a.res.t_end);
    int same = a.res.run.stats.steps == b.res.run.stats.steps && a.res.y_end && b.res.y_end &&
               memcmp(a.res.y_end, b.res.y_end, sizeof(double) * (size_t)a.res.model.ny) == 0;
    ok(same, "two threads at once give identical results (%ld steps)", a.res.run.stats.steps);
    // 11 torque switches in the published run (reference README).
    ok(a.res.digest.njoint == 1 && a.res.digest.nswitch[0] == 11, "11 torque switches (%d)",
       a.res.digest.nswitch ? a.res.digest.nswitch[0] : -1);
    double r = hypot(a.res.y_end[0], a.res.y_end[1]);
    ok(fabs(r - 2.0) < 1e-8, "final link 1 keeps its length (%.12g)", r);
    pd_pipeline_result_free(&a.res);
    pd_pipeline_result_free(&b.res);
    pd_scenario_free(&sc);

    // A solver stop: the partial result and a message that says where.
    const char* stop[] = { set_dir, "solver.max_steps=20" };
    ok(scenario(&sc, stop, 2) == 0, "max_steps scenario resolves");
    job c = { &sc, { 0 }, 0 };
    worker(&c);
    ok(c.rc == PD_ERR_SOLVER && !c.res.run.success, "solver stop is PD_ERR_SOLVER (%d)", c.rc);
    ok(c.res.traj.nrow > 0 && c.res.traj.nrow < sc.solver.samples, "partial samples kept (%d)", c.res.traj.nrow);
    ok(strstr(c.res.run.message, "t = ") != NULL, "message says where: %s", c.res.run.message);
    pd_pipeline_result_free(&c.res);
    pd_scenario_free(&sc);
    rmdir(dir);
    return tap_done();
}
