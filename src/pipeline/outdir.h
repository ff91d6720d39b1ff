/* outdir — a run owns its output directory: a lock, a staging area and a
 * manifest of the files the run wrote.
 *
 * pd_outdir_open() creates DIR if needed, takes an exclusive flock on
 * DIR/.pendulum.lock (held until pd_outdir_close(); a second run into the
 * same directory is refused with PD_ERR_INPUT naming the holder's pid),
 * finishes or discards what a killed run left, checks that each planned
 * top-level output can go where it goes (a file where a directory must be,
 * or the other way round, is PD_ERR_INPUT) and makes an empty staging
 * directory DIR/.pendulum.stage where the run writes everything.
 *
 * pd_outdir_commit() makes the staged files the directory's outputs:
 *   1. the list of staged files is written to DIR/.pendulum.commit
 *      (temporary + rename: the commit point), after the header any notes
 *      ("# env KEY = VALUE": the run's environment, pd_outdir_set_notes);
 *   2. each staged file is renamed onto its place, then each file of the
 *      previous run's list (DIR/.pendulum.manifest) that the new list does
 *      not name is removed -- and nothing else (directories only if empty);
 *   3. .pendulum.commit is renamed onto .pendulum.manifest.
 * A kill before 1 leaves the previous run's set untouched (the next open
 * discards the stage); a kill after 1 is rolled forward by the next open.
 * Either way the directory then holds one run's set, never a mix.
 * A stage with no complete file is discarded instead (the previous set
 * stays).  pd_outdir_close() releases the lock and, if this open created
 * DIR and nothing was committed, removes it again: no empty folders.
 * Functions return 0 or a PD_* code with one line in err.
 *
 * Every command that writes a directory of results — run, sweep, study,
 * plot — writes it through this contract.  pd_outdir_prepare() is for the
 * parent of directories that are themselves opened so (a sweep's runs/).
 */
#ifndef PD_OUTDIR_H
#define PD_OUTDIR_H

#include <stddef.h>

typedef struct pd_outdir {
    char* dir;        // the output directory (owned)
    char* stage;      // DIR/.pendulum.stage: where the run writes (owned)
    int   lock_fd;    // the lock, -1 when not held
    int   created;    // this open created DIR
    int   created_lock; // this open created the lock file
    int   committed;  // a commit succeeded
    int   nfile;      // files in the last commit
    char* notes;      // "# ..." lines written after the list's header (owned, NULL: none)
} pd_outdir;

/* planned: top-level names the run will write, a trailing '/' for a
 * directory ("trajectory.csv", "frames/"), NULL-terminated. */
int  pd_outdir_open(pd_outdir* od, const char* dir, const char* const* planned, char* err,
                    size_t errlen);
/* Lines the next commit writes into the manifest after its header, each as
 * "# LINE" (newlines in a line become spaces): the run's environment.
 * Readers of the list skip them.  0 or PD_ERR_NOMEM. */
int  pd_outdir_set_notes(pd_outdir* od, const char* const* lines, int n);
/* PD_ERR_OUTPUT when the list cannot be written (the stage is then
 * discarded and the previous set stays). */
int  pd_outdir_commit(pd_outdir* od, char* err, size_t errlen);
/* Discards the stage (if still there), releases the lock, removes DIR if
 * this open created it and nothing was committed.  Safe on a zeroed od. */
void pd_outdir_close(pd_outdir* od);
/* Creates dir if missing (with parents) and checks it is a writable
 * directory.  0, or a PD_* code with a message naming the path and why. */
int  pd_outdir_prepare(const char* dir, char* err, size_t errlen);
/* Removes the stage's part from the paths in a message, in place: the user
 * knows the files by their final names. */
void pd_outdir_unstage(char* msg);

#endif
