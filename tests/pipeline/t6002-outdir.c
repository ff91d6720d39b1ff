/* outdir: commit replaces the previous set (removing only its files), an
 * empty stage keeps it, a killed run's stage is discarded before its commit
 * point and rolled forward after it, the lock refuses a second holder, and
 * the planned outputs are checked before anything is created. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "pipeline/outdir.h"
#include "pd_error.h"
#include "tap.h"

static char root[256];

static void put(const char* dir, const char* rel, const char* text)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, rel);
    char* s = strrchr(p, '/');
    *s = 0;
    char cmd[1100];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", p);
    if (system(cmd) != 0) return;
    *s = '/';
    FILE* f = fopen(p, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static int exists(const char* dir, const char* rel)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, rel);
    return access(p, F_OK) == 0;
}

static int holds(const char* dir, const char* rel, const char* text)
{
    char p[1024], buf[256] = "";
    snprintf(p, sizeof p, "%s/%s", dir, rel);
    FILE* f = fopen(p, "r");
    if (!f) return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return strcmp(buf, text) == 0;
}

int main(void)
{
    char err[1024] = "";
    snprintf(root, sizeof root, "/tmp/pd_outdir_XXXXXX");
    if (!mkdtemp(root)) return 1;
    char dir[512];
    snprintf(dir, sizeof dir, "%s/out", root);
    static const char* const plan[] = { "trajectory.csv", "frames/", NULL };

    // A first run: the directory is created, the stage committed.
    pd_outdir od;
    int rc = pd_outdir_open(&od, dir, plan, err, sizeof err);
    ok(rc == 0 && od.created && exists(dir, ".pendulum.stage"), "open creates the directory and a stage (%s)", err);
    put(od.stage, "trajectory.csv", "A");
    put(od.stage, "frames/frame_0000.png", "A0");
    put(od.stage, "frames/frame_0001.png", "A1");
    put(od.stage, "frames/.frame_0002.png.tmp.1", "unfinished");
    rc = pd_outdir_commit(&od, err, sizeof err);
    ok(rc == 0 && od.nfile == 3, "commit of 3 complete files (a temporary left out): %d (%s)", od.nfile, err);
    pd_outdir_close(&od);
    ok(holds(dir, "trajectory.csv", "A") && holds(dir, "frames/frame_0001.png", "A1")
       && !exists(dir, "frames/.frame_0002.png.tmp.1") && !exists(dir, ".pendulum.stage"),
       "the files are in place, the stage is gone");

    // A second run writes fewer frames and no trajectory; a user's file stays.
    put(dir, "frames/mine.txt", "user");
    put(dir, "mine.txt", "user");
    rc = pd_outdir_open(&od, dir, plan, err, sizeof err);
    put(od.stage, "frames/frame_0000.png", "B0");
    rc |= pd_outdir_commit(&od, err, sizeof err);
    pd_outdir_close(&od);
    ok(rc == 0 && holds(dir, "frames/frame_0000.png", "B0") && !exists(dir, "frames/frame_0001.png")
       && !exists(dir, "trajectory.csv") && holds(dir, "frames/mine.txt", "user") && holds(dir, "mine.txt", "user"),
       "rerun: the old files it did not write again are gone, nothing else (%s)", err);

    // A run that completes nothing keeps the previous set.
    rc = pd_outdir_open(&od, dir, plan, err, sizeof err);
    rc |= pd_outdir_commit(&od, err, sizeof err);
    pd_outdir_close(&od);
    ok(rc == 0 && holds(dir, "frames/frame_0000.png", "B0"), "an empty stage keeps the previous set");

    // Killed before the commit point: its stage is discarded.
    put(dir, ".pendulum.stage/trajectory.csv", "C");
    rc = pd_outdir_open(&od, dir, plan, err, sizeof err);
    ok(rc == 0 && !exists(od.stage, "trajectory.csv") && !exists(dir, "trajectory.csv"),
       "a stage left before the commit point is discarded (%s)", err);
    pd_outdir_close(&od);

    // Killed after the commit point (list written, one file moved): rolled forward.
    put(dir, ".pendulum.stage/frames/frame_0001.png", "D1");
    put(dir, "trajectory.csv", "D");
    put(dir, ".pendulum.commit", "# pendulum output manifest 1\nframes/frame_0001.png\ntrajectory.csv\n");
    rc = pd_outdir_open(&od, dir, plan, err, sizeof err);
    pd_outdir_close(&od);
    ok(rc == 0 && holds(dir, "frames/frame_0001.png", "D1") && holds(dir, "trajectory.csv", "D")
       && !exists(dir, "frames/frame_0000.png") && !exists(dir, ".pendulum.commit")
       && holds(dir, ".pendulum.manifest", "# pendulum output manifest 1\nframes/frame_0001.png\ntrajectory.csv\n"),
       "a commit interrupted after its commit point is finished by the next open");

    // A manifest naming files outside the directory is not followed.
    put(root, "outside.txt", "keep");
    put(dir, ".pendulum.manifest", "# pendulum output manifest 1\n../outside.txt\n/etc/passwd\n");
    rc = pd_outdir_open(&od, dir, plan, err, sizeof err);
    put(od.stage, "trajectory.csv", "E");
    rc |= pd_outdir_commit(&od, err, sizeof err);
    pd_outdir_close(&od);
    ok(rc == 0 && holds(root, "outside.txt", "keep"), "unsafe manifest lines are ignored");

    // The lock: a second open of the same directory is refused, and leaves
    // the holder's stage alone.
    pd_outdir od2;
    rc = pd_outdir_open(&od, dir, plan, err, sizeof err);
    put(od.stage, "trajectory.csv", "F");
    int rc2 = pd_outdir_open(&od2, dir, plan, err, sizeof err);
    ok(rc == 0 && rc2 == PD_ERR_INPUT && strstr(err, "in use by another pendulum run"), "a second holder is refused (%s)", err);
    ok(exists(od.stage, "trajectory.csv"), "the refused open left the holder's stage alone");
    pd_outdir_close(&od2);
    pd_outdir_close(&od);

    // Planned outputs checked before anything is created.
    char d2[512];
    snprintf(d2, sizeof d2, "%s/blocked", root);
    put(d2, "frames", "a file");
    rc = pd_outdir_open(&od, d2, plan, err, sizeof err);
    pd_outdir_close(&od);
    ok(rc == PD_ERR_INPUT && strstr(err, "'frames'") && !exists(d2, ".pendulum.lock") && !exists(d2, ".pendulum.stage"),
       "a file where frames/ must go: refused, no lock or stage left (%s)", err);
    // A refused open of a directory it created removes it again.
    snprintf(d2, sizeof d2, "%s/new/sub", root);
    rc = pd_outdir_open(&od, d2, plan, err, sizeof err);
    pd_outdir_close(&od);
    ok(rc == 0 && access(d2, F_OK) != 0, "an open that commits nothing removes the directory it created");

    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    if (system(cmd) != 0) return 1;
    return tap_done();
}
