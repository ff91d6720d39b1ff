#include "io/afile.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int pdr_afile_tmpname(const char* path, char* buf, size_t size)
{
    const char* slash = strrchr(path, '/');
    int dirlen = slash ? (int)(slash - path + 1) : 0;
    const char* base = slash ? slash + 1 : path;
    // A hidden name with the pid keeps concurrent runs and globbing readers
    // (frame_*.png) away from unfinished files.
    int n = snprintf(buf, size, "%.*s.%s.tmp.%ld", dirlen, path, base, (long)getpid());
    if (n < 0 || (size_t)n >= size) return -ENAMETOOLONG;
    return 0;
}

int pdr_afile_rename(const char* tmp, const char* path)
{
    if (rename(tmp, path) != 0) {
        int e = errno;
        unlink(tmp);
        return -e;
    }
    return 0;
}

int pdr_mkdirs(const char* dir)
{
    char* p = strdup(dir);
    if (!p) return -ENOMEM;
    int r = 0;
    for (char* s = p + 1;; s++) {
        if (*s != '/' && *s != 0) continue;
        char c = *s;
        *s = 0;
        if (mkdir(p, 0777) != 0 && errno != EEXIST) r = -errno;
        *s = c;
        if (r < 0 || c == 0) break;
    }
    free(p);
    struct stat st;
    if (r == 0 && stat(dir, &st) != 0) r = -errno;
    if (r == 0 && !S_ISDIR(st.st_mode)) r = -ENOTDIR;
    return r;
}

int pdr_afile_open(pdr_afile* f, const char* path)
{
    memset(f, 0, sizeof(*f));
    size_t n = strlen(path) + 64;
    f->path = strdup(path);
    f->tmp = malloc(n);
    if (!f->path || !f->tmp) goto fail_nomem;
    int r = pdr_afile_tmpname(path, f->tmp, n);
    if (r < 0) goto fail;
    f->fp = fopen(f->tmp, "wb");
    if (!f->fp) { r = -errno; goto fail; }
    return 0;
fail_nomem:
    r = -ENOMEM;
fail:
    free(f->path);
    free(f->tmp);
    memset(f, 0, sizeof(*f));
    return r;
}

static void afile_release(pdr_afile* f)
{
    free(f->path);
    free(f->tmp);
    memset(f, 0, sizeof(*f));
}

int pdr_afile_commit(pdr_afile* f)
{
    int r = 0;
    if (!f->fp) return -EBADF;
    // fflush and fclose both report a full disk; either one failing means the
    // temporary is incomplete and must not be renamed.
    if (ferror(f->fp) || fflush(f->fp) != 0) r = errno ? -errno : -EIO;
    if (fclose(f->fp) != 0 && r == 0) r = errno ? -errno : -EIO;
    f->fp = NULL;
    if (r == 0) r = pdr_afile_rename(f->tmp, f->path);
    else unlink(f->tmp);
    afile_release(f);
    return r;
}

void pdr_afile_abort(pdr_afile* f)
{
    if (f->fp) fclose(f->fp);
    if (f->tmp) unlink(f->tmp);
    afile_release(f);
}
