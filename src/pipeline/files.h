/* files — the output directory: created if missing (with parents), and
 * checked to be a writable directory before anything is written into it, so
 * bad output paths are input errors found up front. */
#ifndef PD_FILES_H
#define PD_FILES_H

#include <stddef.h>

/* Returns 0 or PD_ERR_INPUT with a message naming the path and the reason. */
int pd_outdir_prepare(const char* dir, char* err, size_t errlen);

#endif
