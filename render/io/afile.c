#include "io/afile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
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

/* 1 if the directory part of path resolves into /proc (a descriptor alias). */
static int under_proc(const char* path)
{
    char dir[PATH_MAX], real[PATH_MAX];
    const char* slash = strrchr(path, '/');
    if (!slash) return 0;
    size_t n = slash == path ? 1 : (size_t)(slash - path);
    if (n >= sizeof dir) return 0;
    memcpy(dir, path, n);
    dir[n] = 0;
    if (!realpath(dir, real)) return 0;
    return strcmp(real, "/proc") == 0 || strncmp(real, "/proc/", 6) == 0;
}

/* The rules of afile.h: *final is what to write (owned), *in_place 1 to write
 * it in place, 0 for temporary + rename. */
static int afile_target(const char* path, char** final, int* in_place)
{
    char* cur = strdup(path);
    if (!cur) return -ENOMEM;
    *in_place = 0;
    for (int hops = 0;; hops++) {
        struct stat st;
        if (lstat(cur, &st) != 0) {
            int e = errno;
            // An absent path is created; a dangling link is refused.
            if (hops == 0) break;
            free(cur);
            return -e;
        }
        if (S_ISREG(st.st_mode)) break;
        if (S_ISDIR(st.st_mode)) {
            free(cur);
            return -EISDIR;
        }
        if (!S_ISLNK(st.st_mode) || under_proc(cur)) {
            // A device, FIFO or socket, or a descriptor alias: the name is
            // opened (following links) and written in place.
            *in_place = 1;
            break;
        }
        if (hops == 40) {
            free(cur);
            return -ELOOP;
        }
        char link[PATH_MAX];
        ssize_t len = readlink(cur, link, sizeof link - 1);
        if (len < 0) {
            int e = errno;
            free(cur);
            return -e;
        }
        link[len] = 0;
        const char* slash = strrchr(cur, '/');
        size_t dirlen = link[0] != '/' && slash ? (size_t)(slash - cur + 1) : 0;
        char* next = malloc(dirlen + (size_t)len + 1);
        if (!next) {
            free(cur);
            return -ENOMEM;
        }
        memcpy(next, cur, dirlen);
        memcpy(next + dirlen, link, (size_t)len + 1);
        free(cur);
        cur = next;
    }
    *final = cur;
    return 0;
}

int pdr_afile_open(pdr_afile* f, const char* path)
{
    memset(f, 0, sizeof(*f));
    int in_place, r = afile_target(path, &f->path, &in_place);
    if (r < 0) return r;
    if (in_place) {
        // O_APPEND: a regular file behind /dev/stdout keeps what the shell
        // and this process already wrote to it.
        int fd = open(f->path, O_WRONLY | O_APPEND | O_NOCTTY | O_CLOEXEC);
        if (fd < 0) { r = -errno; goto fail; }
        f->fp = fdopen(fd, "wb");
        if (!f->fp) { r = -errno; close(fd); goto fail; }
        return 0;
    }
    size_t n = strlen(f->path) + 64;
    f->tmp = malloc(n);
    if (!f->tmp) goto fail_nomem;
    r = pdr_afile_tmpname(f->path, f->tmp, n);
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
    // Written in place (no temporary): nothing to rename.
    if (f->tmp && r == 0) r = pdr_afile_rename(f->tmp, f->path);
    else if (f->tmp) unlink(f->tmp);
    afile_release(f);
    return r;
}

void pdr_afile_abort(pdr_afile* f)
{
    if (f->fp) fclose(f->fp);
    if (f->tmp) unlink(f->tmp);
    afile_release(f);
}
