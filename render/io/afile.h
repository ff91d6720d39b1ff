/* afile — atomic output files.
 *
 * Every output is written under a temporary name in the same directory and
 * renamed onto its final name only once it is complete, so a reader (or a
 * crash, a full disk, a SIGKILL) never sees a half-written file.
 * pdr_afile_open() gives a FILE*; pdr_afile_commit() flushes, closes and
 * renames; pdr_afile_abort() closes and unlinks.  For libraries that want a
 * path (cairo surfaces), pdr_afile_tmpname() + pdr_afile_rename() do the same.
 * Functions return 0 or a negative errno-style code.
 *
 * What the target gets (pdr_afile_open decides, by lstat):
 *   absent or a regular file   a temporary beside it, renamed over it.
 *   a character or block device, a FIFO, a socket
 *                              opened and written in place, never renamed
 *                              over: /dev/null stays /dev/null, a FIFO stays a
 *                              FIFO and its reader gets the bytes.
 *   a directory                -EISDIR.
 *   a symbolic link            followed, never replaced: the link stays a
 *                              link and what it finally names gets the rules
 *                              above (a regular file is replaced atomically
 *                              in its own directory, a device or FIFO written
 *                              in place).  Replacing the link with a file
 *                              would silently cut what the user pointed it
 *                              at; the user meant the file it names.  Two
 *                              exceptions: a link whose target does not exist
 *                              is refused (-ENOENT), since creating a file
 *                              where a link points is how symlink attacks in
 *                              shared directories work; and a link that goes
 *                              through /proc (/dev/stdout, /dev/fd/N) names
 *                              one of the process's open descriptors, not a
 *                              file, so it is written in place (renaming over
 *                              the file behind `> out.xml` would leave the
 *                              shell's descriptor on the old, unlinked file).
 * In place means not atomic: that is what a device or a pipe is.
 */
#ifndef PDR_AFILE_H
#define PDR_AFILE_H

#include <stdio.h>
#include <stddef.h>

typedef struct pdr_afile {
    FILE* fp;          // open stream on the temporary file
    char* path;        // final name (owned)
    char* tmp;         // temporary name (owned); NULL when written in place
} pdr_afile;

/* Opens path for writing by the rules above. */
int  pdr_afile_open(pdr_afile* f, const char* path);
int  pdr_afile_commit(pdr_afile* f);
void pdr_afile_abort(pdr_afile* f);

/* "<dir>/.<base>.tmp.<pid>" in buf; -ENAMETOOLONG if it does not fit.
 * (The path-based pair knows no rules: for writers that must have a name.
 * Outputs a user names go through pdr_afile_open.) */
int  pdr_afile_tmpname(const char* path, char* buf, size_t size);
/* rename(tmp, path); on failure the temporary is removed. */
int  pdr_afile_rename(const char* tmp, const char* path);

/* mkdir -p: 0 once dir is a directory, -ENOTDIR if a file is in the way, or -errno. */
int  pdr_mkdirs(const char* dir);

#endif
