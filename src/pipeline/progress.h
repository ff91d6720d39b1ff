/* progress — how a long stage reports how far it got, without printing.
 *
 * The stage formats one status line ("frames 12/300  41 fps  ETA 7.0 s")
 * and hands it to the caller's printer (src/cli's pd_cli_progress), which
 * decides whether and how often it shows; final != 0 ends the line (line
 * may then be NULL).  A NULL function means nobody is watching.
 */
#ifndef PD_PROGRESS_H
#define PD_PROGRESS_H

typedef void pd_progress_fn(void* user, const char* line, int final);

#endif
