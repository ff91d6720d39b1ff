/* compare_walk.c — string lists, paths, copies and the bounded directory walk. */
#include "compare/compare_priv.h"
#include "io/afile.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int pdc_strlist_push(pdc_strlist* l, const char* s)
{
    if (l->n == l->cap) {
        int cap = l->cap ? l->cap * 2 : 16;
        char** v = realloc(l->v, sizeof(char*) * (size_t)cap);
        if (!v) return -ENOMEM;
        l->v = v;
        l->cap = cap;
    }
    l->v[l->n] = strdup(s);
    if (!l->v[l->n]) return -ENOMEM;
    l->n++;
    return 0;
}

static int cmp_str(const void* a, const void* b)
{
    return strcmp(*(char* const*)a, *(char* const*)b);
}

void pdc_strlist_sort(pdc_strlist* l)
{
    // qsort(NULL, 0, ...) is undefined behaviour: an empty list stays as it is.
    if (l->n > 1) qsort(l->v, (size_t)l->n, sizeof(char*), cmp_str);
}

void pdc_strlist_free(pdc_strlist* l)
{
    for (int i = 0; i < l->n; i++) free(l->v[i]);
    free(l->v);
    memset(l, 0, sizeof *l);
}

char* pdc_path_join(const char* a, const char* b)
{
    size_t la = strlen(a), n = la + strlen(b) + 2;
    char* p = malloc(n);
    if (!p) return NULL;
    if (!la) snprintf(p, n, "%s", b);
    else if (a[la - 1] == '/') snprintf(p, n, "%s%s", a, b);
    else snprintf(p, n, "%s/%s", a, b);
    return p;
}

int pdc_copy_file(const char* src, const char* dst, char* err, size_t errlen)
{
    FILE* in = fopen(src, "rb");
    if (!in) {
        int e = errno;
        snprintf(err, errlen, "%s: cannot open: %s", src, strerror(e));
        return -e;
    }
    char* dir = strdup(dst);
    char* slash = dir ? strrchr(dir, '/') : NULL;
    int r = 0;
    if (slash && slash != dir) {
        *slash = 0;
        r = pdr_mkdirs(dir);
    }
    free(dir);
    if (r < 0) {
        fclose(in);
        snprintf(err, errlen, "%s: cannot create its directory: %s", dst, strerror(-r));
        return r;
    }
    pdr_afile f;
    r = pdr_afile_open(&f, dst);
    if (r < 0) {
        fclose(in);
        snprintf(err, errlen, "%s: cannot create: %s", dst, strerror(-r));
        return r;
    }
    char buf[1 << 16];
    size_t n;
    int bad_out = 0;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, f.fp) != n) {
            bad_out = 1;
            break;
        }
    int bad = ferror(in);
    fclose(in);
    if (bad || bad_out) {
        pdr_afile_abort(&f);
        snprintf(err, errlen, "%s: %s error", bad ? src : dst, bad ? "read" : "write");
        return -EIO;
    }
    r = pdr_afile_commit(&f);
    if (r < 0) snprintf(err, errlen, "%s: write failed: %s", dst, strerror(-r));
    return r;
}

/* Directories entered so far, by device and inode. */
typedef struct dir_id {
    dev_t dev;
    ino_t ino;
} dir_id;

typedef struct walk_ctx {
    const char*  root;
    pdc_strlist* files;
    pdc_strlist* cut;
    dir_id*      seen;     // (nseen)
    int          nseen, capseen;
    char*        err;
    size_t       errlen;
} walk_ctx;

/* 1 if (dev, ino) was entered before, else records it (0), or -ENOMEM. */
static int seen_before(walk_ctx* w, const struct stat* st)
{
    for (int i = 0; i < w->nseen; i++)
        if (w->seen[i].dev == st->st_dev && w->seen[i].ino == st->st_ino) return 1;
    if (w->nseen == w->capseen) {
        int cap = w->capseen ? 2 * w->capseen : 64;
        dir_id* v = realloc(w->seen, sizeof *v * (size_t)cap);
        if (!v) return -ENOMEM;
        w->seen = v;
        w->capseen = cap;
    }
    w->seen[w->nseen++] = (dir_id){ st->st_dev, st->st_ino };
    return 0;
}

static int walk_dir(walk_ctx* w, const char* rel, int depth)
{
    if (depth > PDC_WALK_MAX_DEPTH) {
        snprintf(w->err, w->errlen, "%s/%s: directories nested deeper than %d", w->root, rel,
                 PDC_WALK_MAX_DEPTH);
        return -ELOOP;
    }
    char* dir = pdc_path_join(w->root, rel);
    if (!dir) return -ENOMEM;
    DIR* d = opendir(dir);
    if (!d) {
        int e = errno;
        snprintf(w->err, w->errlen, "%s: cannot read directory: %s", dir, strerror(e));
        free(dir);
        return -e;
    }
    pdc_strlist names = { 0 };
    int r = 0;
    struct dirent* de;
    while ((de = readdir(d)) != NULL) {
        if (de->d_name[0] == '.') continue;
        if ((r = pdc_strlist_push(&names, de->d_name)) < 0) break;
    }
    closedir(d);
    pdc_strlist_sort(&names);
    for (int i = 0; r == 0 && i < names.n; i++) {
        char* full = pdc_path_join(dir, names.v[i]);
        char* sub = pdc_path_join(rel, names.v[i]);
        struct stat st;
        if (!full || !sub) {
            r = -ENOMEM;
        } else if (stat(full, &st) != 0) {
            // A dangling symlink is reported as a file so the pair errors visibly.
            r = pdc_strlist_push(w->files, sub);
        } else if (S_ISDIR(st.st_mode)) {
            int seen = seen_before(w, &st);
            if (seen < 0) {
                r = seen;
            } else if (seen) {
                char* cut = pdc_path_join(sub, "");
                r = cut ? pdc_strlist_push(w->cut, cut) : -ENOMEM;
                free(cut);
            } else {
                r = walk_dir(w, sub, depth + 1);
            }
        } else if (S_ISREG(st.st_mode)) {
            r = pdc_strlist_push(w->files, sub);
        }
        if (r == 0 && w->files->n > PDC_WALK_MAX_FILES) {
            snprintf(w->err, w->errlen, "%s: more than %d files", w->root, PDC_WALK_MAX_FILES);
            r = -E2BIG;
        }
        free(full);
        free(sub);
    }
    pdc_strlist_free(&names);
    free(dir);
    return r;
}

int pdc_walk(const char* root, pdc_strlist* files, pdc_strlist* cut, char* err, size_t errlen)
{
    walk_ctx w = { root, files, cut, NULL, 0, 0, err, errlen };
    struct stat st;
    int r = 0;
    if (stat(root, &st) != 0) {
        r = -errno;
        snprintf(err, errlen, "%s: %s", root, strerror(-r));
        return r;
    }
    r = seen_before(&w, &st);
    if (r == 0) r = walk_dir(&w, "", 0);
    free(w.seen);
    if (r == -ENOMEM) snprintf(err, errlen, "out of memory");
    if (r == 0) {
        pdc_strlist_sort(files);
        pdc_strlist_sort(cut);
    }
    return r;
}
