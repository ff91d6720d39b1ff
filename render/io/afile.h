/* afile — atomic output files.
 *
 * Every output is written under a temporary name in the same directory and
 * renamed onto its final name only once it is complete, so a reader (or a
 * crash, a full disk, a SIGKILL) never sees a half-written file.
 * pdr_afile_open() gives a FILE*; pdr_afile_commit() flushes, closes and
 * renames; pdr_afile_abort() closes and unlinks.  For libraries that want a
 * path (cairo surfaces), pdr_afile_tmpname() + pdr_afile_rename() do the same.
 * Functions return 0 or a negative errno-style code.
 */
#ifndef PDR_AFILE_H
#define PDR_AFILE_H

#include <stdio.h>
#include <stddef.h>

typedef struct pdr_afile {
    FILE* fp;          // open stream on the temporary file
    char* path;        // final name (owned)
    char* tmp;         // temporary name (owned)
} pdr_afile;

int  pdr_afile_open(pdr_afile* f, const char* path);
int  pdr_afile_commit(pdr_afile* f);
void pdr_afile_abort(pdr_afile* f);

/* "<dir>/.<base>.tmp.<pid>" in buf; -ENAMETOOLONG if it does not fit. */
int  pdr_afile_tmpname(const char* path, char* buf, size_t size);
/* rename(tmp, path); on failure the temporary is removed. */
int  pdr_afile_rename(const char* tmp, const char* path);

/* mkdir -p: 0 once dir is a directory, -ENOTDIR if a file is in the way, or -errno. */
int  pdr_mkdirs(const char* dir);

#endif
