/* rundir — a finished run read back from its directory, for `pendulum
 * plot`: trajectory.csv (every column, by name) and summary.json (links,
 * friction, the energy balance).
 *
 * Everything is validated before anything is returned: the CSV header must
 * name t, total, X_i Y_i, constraint_i, lam_id, nu_id for the summary's
 * links (and dissipated when it says friction > 0); every row has as many
 * fields as the header, each a complete number or empty (NaN: a value the
 * run's formulation does not have); t never decreases; the JSON
 * parses and holds scenario.model.links (1..64) and scenario.model.friction
 * (>= 0).  A failure returns PD_ERR_INPUT (or PD_ERR_NOMEM) with one line
 * "file:line: what is wrong" in err.
 */
#ifndef PD_RUN_READ_H
#define PD_RUN_READ_H

#include <stddef.h>

typedef struct pd_run_files {
    char*    dir;           // the run's directory
    int      nlink;         // links (from summary.json)
    double   friction;      // N s/m (from summary.json)
    int      nrow;          // samples
    int      ncol;          // CSV columns
    char**   name;          // column names (ncol)
    double** col;           // column data (ncol) x (nrow)
} pd_run_files;

int  pd_run_files_read(pd_run_files* rf, const char* dir, char* err, size_t errlen);
void pd_run_files_free(pd_run_files* rf);
/* The column called name, or NULL. */
const double* pd_run_files_col(const pd_run_files* rf, const char* name);
/* The same for a name printf'ed with one int (e.g. "X%d", 2). */
const double* pd_run_files_coli(const pd_run_files* rf, const char* fmt, int i);

#endif
