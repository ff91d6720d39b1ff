#define _XOPEN_SOURCE 700
#define _DEFAULT_SOURCE
#include "pipeline/outdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/afile.h"
#include "pd_error.h"

#define LOCK_NAME     ".pendulum.lock"
#define STAGE_NAME    ".pendulum.stage"
#define MANIFEST_NAME ".pendulum.manifest"
#define COMMIT_NAME   ".pendulum.commit"
#define LIST_HEADER   "# pendulum output manifest 1"

typedef struct strlist {
    char** v;   // (n)
    int    n, cap;
} strlist;

static void list_free(strlist* l)
{
    for (int i = 0; i < l->n; i++) free(l->v[i]);
    free(l->v);
    memset(l, 0, sizeof *l);
}

static int list_add(strlist* l, const char* s)
{
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 64;
        char** v = realloc(l->v, sizeof(char*) * (size_t)cap);
        if (!v) return PD_ERR_NOMEM;
        l->v = v;
        l->cap = cap;
    }
    if (!(l->v[l->n] = strdup(s))) return PD_ERR_NOMEM;
    l->n++;
    return 0;
}

static int cmp_str(const void* a, const void* b)
{
    return strcmp(*(char* const*)a, *(char* const*)b);
}

static int list_has(const strlist* l, const char* s)
{
    return l->n && bsearch(&s, l->v, (size_t)l->n, sizeof(char*), cmp_str) != NULL;
}

static char* join(const char* a, const char* b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char* p = malloc(n);
    if (p) snprintf(p, n, "%s/%s", a, b);
    return p;
}

/* A name from a list file may only point inside the directory. */
static int safe_relpath(const char* s)
{
    if (!s[0] || s[0] == '/') return 0;
    for (const char* p = s; *p;) {
        const char* e = strchr(p, '/');
        size_t n = e ? (size_t)(e - p) : strlen(p);
        if (n == 0 || (n == 1 && p[0] == '.') || (n == 2 && p[0] == '.' && p[1] == '.')) return 0;
        p += n + (e != NULL);
    }
    return 1;
}

static int rm_entry(const char* path, const struct stat* sb, int flag, struct FTW* ftw)
{
    (void)sb;
    (void)ftw;
    if (flag == FTW_DP) rmdir(path);
    else unlink(path);
    return 0;
}

static void rm_tree(const char* path)
{
    nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* Regular files under root/rel, as paths relative to root; hidden names
 * (temporaries of unfinished files) are left out. */
static int walk(const char* root, const char* rel, strlist* out)
{
    char* path = rel[0] ? join(root, rel) : strdup(root);
    if (!path) return PD_ERR_NOMEM;
    DIR* d = opendir(path);
    free(path);
    if (!d) return 0;
    int rc = 0;
    struct dirent* de;
    while (rc == 0 && (de = readdir(d))) {
        if (de->d_name[0] == '.' || strchr(de->d_name, '\n')) continue;
        char* sub = rel[0] ? join(rel, de->d_name) : strdup(de->d_name);
        char* full = sub ? join(root, sub) : NULL;
        struct stat st;
        if (!sub || !full) rc = PD_ERR_NOMEM;
        else if (lstat(full, &st) != 0) rc = 0;
        else if (S_ISDIR(st.st_mode)) rc = walk(root, sub, out);
        else if (S_ISREG(st.st_mode)) rc = list_add(out, sub);
        free(sub);
        free(full);
    }
    closedir(d);
    return rc;
}

/* A list file: the header line, then one relative path a line.  A missing
 * file is an empty list; unsafe lines are skipped. */
static int read_list(const char* path, strlist* out)
{
    FILE* f = fopen(path, "r");
    if (!f) return 0;
    char line[4096];
    int rc = 0, first = 1;
    while (rc == 0 && fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = 0;
        if (first && strcmp(line, LIST_HEADER) != 0) break;  // not ours: trust nothing in it
        // "# ..." after the header is a note (the run's environment), not a file.
        if (!first && strncmp(line, "# ", 2) != 0 && safe_relpath(line)) rc = list_add(out, line);
        first = 0;
    }
    fclose(f);
    if (out->n) qsort(out->v, (size_t)out->n, sizeof(char*), cmp_str);
    return rc;
}

static int write_list_fn(FILE* fp, const strlist* l, const char* notes)
{
    fprintf(fp, "%s\n", LIST_HEADER);
    if (notes) fputs(notes, fp);
    for (int i = 0; i < l->n; i++) fprintf(fp, "%s\n", l->v[i]);
    return ferror(fp) ? -EIO : 0;
}

static int write_list(const char* path, const strlist* l, const char* notes)
{
    pdr_afile f;
    int r = pdr_afile_open(&f, path);
    if (r < 0) return r;
    errno = 0;
    if ((r = write_list_fn(f.fp, l, notes)) < 0) {
        pdr_afile_abort(&f);
        return r;
    }
    return pdr_afile_commit(&f);
}

/* rmdir the parents of rel inside dir, innermost first, while empty. */
static void rm_empty_parents(const char* dir, const char* rel)
{
    char* p = strdup(rel);
    if (!p) return;
    for (char* s; (s = strrchr(p, '/'));) {
        *s = 0;
        char* full = join(dir, p);
        int r = full ? rmdir(full) : -1;
        free(full);
        if (r != 0) break;
    }
    free(p);
}

/* mkdir the parents of rel inside dir. */
static void mk_parents(const char* dir, const char* rel)
{
    char* p = join(dir, rel);
    if (!p) return;
    char* s = strrchr(p, '/');
    if (s) {
        *s = 0;
        pdr_mkdirs(p);
    }
    free(p);
}

/* Steps 2 and 3 of a commit, from the list in .pendulum.commit: idempotent,
 * so a kill in the middle is finished by the next open. */
static int roll_forward(const char* dir, const char* stage)
{
    strlist next = { 0 }, prev = { 0 };
    char* commit = join(dir, COMMIT_NAME);
    char* manifest = join(dir, MANIFEST_NAME);
    int rc = PD_ERR_NOMEM;
    if (!commit || !manifest) goto done;
    if ((rc = read_list(commit, &next)) < 0 || (rc = read_list(manifest, &prev)) < 0) goto done;
    for (int i = 0; i < next.n; i++) {
        char* from = join(stage, next.v[i]);
        char* to = join(dir, next.v[i]);
        if (from && to && access(from, F_OK) == 0) {
            mk_parents(dir, next.v[i]);
            rename(from, to);
        }
        free(from);
        free(to);
    }
    for (int i = 0; i < prev.n; i++) {
        if (list_has(&next, prev.v[i])) continue;
        char* p = join(dir, prev.v[i]);
        if (p && unlink(p) == 0) rm_empty_parents(dir, prev.v[i]);
        free(p);
    }
    rc = rename(commit, manifest) == 0 ? 0 : PD_ERR_OUTPUT;
    rm_tree(stage);
done:
    list_free(&next);
    list_free(&prev);
    free(commit);
    free(manifest);
    return rc;
}

/* A full disk or an I/O error is an output error even before the first
 * write (exit 5); anything else about the place is the user's input. */
static int io_code(int e)
{
    return e == ENOSPC || e == EDQUOT || e == EIO ? PD_ERR_OUTPUT : PD_ERR_INPUT;
}

static int fail(char* err, size_t errlen, int rc, const char* fmt, const char* dir, const char* what)
{
    snprintf(err, errlen, fmt, dir, what);
    return rc;
}

int pd_outdir_open(pd_outdir* od, const char* dir, const char* const* planned, char* err,
                   size_t errlen)
{
    memset(od, 0, sizeof *od);
    od->lock_fd = -1;
    struct stat st;
    if (!dir[0]) return fail(err, errlen, PD_ERR_INPUT, "output directory%s: [output] dir = '': empty path%s", "", "");
    if (stat(dir, &st) == 0) {
        if (!S_ISDIR(st.st_mode))
            return fail(err, errlen, PD_ERR_INPUT, "output directory '%.900s' exists and is not a directory%s", dir, "");
    } else {
        int r = pdr_mkdirs(dir);
        if (r < 0)
            return fail(err, errlen, io_code(-r), "output directory '%.900s' cannot be created: %s", dir, strerror(-r));
        od->created = 1;
    }
    od->dir = strdup(dir);
    od->stage = join(dir, STAGE_NAME);
    char* lock = join(dir, LOCK_NAME);
    char* commit = join(dir, COMMIT_NAME);
    int rc = PD_ERR_NOMEM;
    if (!od->dir || !od->stage || !lock || !commit) goto out;
    rc = PD_ERR_INPUT;
    // Read-only checks first: a refused run leaves no trace.
    for (int i = 0; planned && planned[i]; i++) {
        size_t len = strlen(planned[i]);
        int want_dir = len && planned[i][len - 1] == '/';
        char name[256];
        snprintf(name, sizeof name, "%.*s", (int)(len - (size_t)want_dir), planned[i]);
        char* p = join(dir, name);
        if (!p) { rc = PD_ERR_NOMEM; goto out; }
        int bad = stat(p, &st) == 0 && (want_dir ? !S_ISDIR(st.st_mode) : S_ISDIR(st.st_mode));
        int noaccess = !bad && want_dir && stat(p, &st) == 0 && access(p, W_OK | X_OK) != 0;
        free(p);
        if (bad || noaccess) {
            snprintf(err, errlen, "output directory '%.900s': '%s' %s (remove it or choose another "
                     "[output] dir)", dir, name, noaccess ? "is not writable"
                     : want_dir ? "is in the way: a directory must go there"
                     : "is a directory where a file must go");
            goto out;
        }
    }
    od->lock_fd = open(lock, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (od->lock_fd >= 0) od->created_lock = 1;
    else if (errno == EEXIST) od->lock_fd = open(lock, O_RDWR | O_CLOEXEC);
    if (od->lock_fd < 0) {
        rc = fail(err, errlen, io_code(errno), "output directory '%.900s' is not writable: %s", dir, strerror(errno));
        goto out;
    }
    if (flock(od->lock_fd, LOCK_EX | LOCK_NB) != 0) {
        char pid[32] = "";
        ssize_t n = pread(od->lock_fd, pid, sizeof pid - 1, 0);
        pid[n > 0 ? n : 0] = 0;
        pid[strcspn(pid, "\n")] = 0;
        snprintf(err, errlen, "output directory '%.900s' is in use by another pendulum run (pid %s): "
                 "wait for it to finish or choose another [output] dir", dir, pid[0] ? pid : "?");
        close(od->lock_fd);
        od->lock_fd = -1;
        goto out;
    }
    char pid[32];
    int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
    if (ftruncate(od->lock_fd, 0) != 0 || pwrite(od->lock_fd, pid, (size_t)n, 0) != n) {
        rc = fail(err, errlen, io_code(errno), "output directory '%.900s' is not writable: %s", dir, strerror(errno));
        goto out;
    }
    // A killed run: past its commit point it is finished, before it its
    // stage is dropped.
    if (access(commit, F_OK) == 0) roll_forward(dir, od->stage);
    rm_tree(od->stage);
    if (mkdir(od->stage, 0777) != 0) {
        rc = fail(err, errlen, io_code(errno), "output directory '%.900s' is not writable: %s", dir, strerror(errno));
        goto out;
    }
    rc = 0;
out:
    free(commit);
    if (rc < 0) {
        // Nobody can wait on the lock (LOCK_NB), so removing a lock file
        // this open created while holding it is safe.
        if (od->created_lock && od->lock_fd >= 0 && !od->created) unlink(lock);
        pd_outdir_close(od);
    }
    free(lock);
    return rc;
}

int pd_outdir_set_notes(pd_outdir* od, const char* const* lines, int n)
{
    size_t len = 1;
    for (int i = 0; i < n; i++) len += strlen(lines[i]) + 3;
    char* s = malloc(len);
    if (!s) return PD_ERR_NOMEM;
    size_t k = 0;
    for (int i = 0; i < n; i++) {
        s[k++] = '#';
        s[k++] = ' ';
        for (const char* q = lines[i]; *q; q++) s[k++] = *q == '\n' || *q == '\r' ? ' ' : *q;
        s[k++] = '\n';
    }
    s[k] = 0;
    free(od->notes);
    od->notes = s;
    return 0;
}

int pd_outdir_commit(pd_outdir* od, char* err, size_t errlen)
{
    strlist files = { 0 };
    char* commit = join(od->dir, COMMIT_NAME);
    int rc = commit ? walk(od->stage, "", &files) : PD_ERR_NOMEM;
    if (rc < 0) goto done;
    if (files.n == 0) {  // nothing complete: the previous set stays
        rm_tree(od->stage);
        goto done;
    }
    qsort(files.v, (size_t)files.n, sizeof(char*), cmp_str);
    int r = write_list(commit, &files, od->notes);
    if (r < 0) {
        snprintf(err, errlen, "%.900s: cannot write the list of outputs: %s (the previous outputs are "
                 "kept)", commit, strerror(-r));
        rm_tree(od->stage);
        rc = PD_ERR_OUTPUT;
        goto done;
    }
    rc = roll_forward(od->dir, od->stage);
    if (rc < 0) snprintf(err, errlen, "%.900s: cannot finish the outputs: %s", od->dir, strerror(errno));
    od->committed = 1;
    od->nfile = files.n;
done:
    list_free(&files);
    free(commit);
    return rc;
}

void pd_outdir_close(pd_outdir* od)
{
    if (od->stage && od->lock_fd >= 0) rm_tree(od->stage);  // only a holder of the lock
    if (od->created && !od->committed && od->dir) {
        char* lock = join(od->dir, LOCK_NAME);
        if (lock) unlink(lock);
        free(lock);
        rmdir(od->dir);  // only if empty
    }
    if (od->lock_fd >= 0) close(od->lock_fd);
    free(od->notes);
    free(od->dir);
    free(od->stage);
    memset(od, 0, sizeof *od);
    od->lock_fd = -1;
}

void pd_outdir_unstage(char* msg)
{
    static const char tag[] = "/" STAGE_NAME;
    for (char* p; (p = strstr(msg, tag));) memmove(p, p + sizeof tag - 1, strlen(p + sizeof tag - 1) + 1);
}

int pd_outdir_prepare(const char* dir, char* err, size_t errlen)
{
    struct stat st;
    if (!dir[0]) {
        snprintf(err, errlen, "output directory: [output] dir = '': empty path");
        return PD_ERR_INPUT;
    }
    if (stat(dir, &st) == 0 && !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "output directory '%s' exists and is not a directory", dir);
        return PD_ERR_INPUT;
    }
    int r = pdr_mkdirs(dir);
    if (r < 0) return pd_err_errno(-r, err, errlen, "output directory '%s' cannot be created", dir);
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "output directory '%s' is not a directory", dir);
        return PD_ERR_INPUT;
    }
    // access(W_OK) is not enough for root or read-only mounts: try a file.
    char probe[4096];
    char path[4096];
    snprintf(path, sizeof path, "%s/.probe", dir);
    if (pdr_afile_tmpname(path, probe, sizeof probe) < 0) {
        snprintf(err, errlen, "output directory '%s': path too long", dir);
        return PD_ERR_INPUT;
    }
    int fd = open(probe, O_WRONLY | O_CREAT | O_EXCL, 0666);
    if (fd < 0) return pd_err_errno(errno, err, errlen, "output directory '%s' is not writable", dir);
    close(fd);
    unlink(probe);
    return 0;
}
