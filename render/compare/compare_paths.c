/* compare_paths.c — the one check of where compare's outputs land against
 * what it reads (compare_priv.h: pdc_check_outputs, pdc_check_inside).
 * Paths are compared in canonical form (realpath, or the realpath of the
 * nearest existing ancestor with the rest appended), so a symbolic link, a
 * "..", or a second spelling cannot hide where a file is really written. */
#include "compare/compare_priv.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Canonical form of path (malloc'd), or NULL when out of memory. */
static char* canonical(const char* path)
{
    char buf[PATH_MAX];
    if (realpath(path, buf)) return strdup(buf);
    size_t n = strlen(path);
    while (n > 1 && path[n - 1] == '/') n--;
    const char* slash = NULL;
    for (size_t i = 0; i < n; i++)
        if (path[i] == '/') slash = path + i;
    char* dir;
    const char* base;
    if (!slash) {
        dir = strdup(".");
        base = path;
    } else {
        dir = strndup(path, slash == path ? 1 : (size_t)(slash - path));
        base = slash + 1;
    }
    if (!dir) return NULL;
    // The parent is shorter, so this ends at "/" or "." at the latest.
    char* head = strcmp(dir, path) == 0 ? strdup(dir) : canonical(dir);
    free(dir);
    if (!head) return NULL;
    size_t lb = n - (size_t)(base - path);
    size_t lh = strlen(head);
    char* out = malloc(lh + lb + 2);
    if (out) snprintf(out, lh + lb + 2, "%s%s%.*s", head, lh && head[lh - 1] == '/' ? "" : "/",
                      (int)lb, base);
    free(head);
    return out;
}

/* 1 if p is root or below it (both canonical). */
static int inside(const char* root, const char* p)
{
    size_t n = strlen(root);
    if (n == 1 && root[0] == '/') return 1;
    return strncmp(p, root, n) == 0 && (p[n] == 0 || p[n] == '/');
}

typedef struct named { const char* role; const char* path; } named;

int pdc_check_outputs(const pdc_settings* s, const char* expected, const char* actual,
                      char* err, size_t errlen)
{
    const named in[] = {
        { "EXPECTED", expected }, { "ACTUAL", actual }, { "--mask", s->mask_path },
        { "--manifest", s->manifest && s->manifest[0] ? s->manifest : NULL },
    };
    const named out[] = {
        { "--junit", s->junit_path }, { "--diff", s->diff_path },
        { "--write-hashes", s->write_hashes }, { "--report", s->report_dir },
        { "--generate", s->generate_dir },
    };
    int r = 0;
    for (size_t i = 0; r == 0 && i < sizeof in / sizeof in[0]; i++) {
        struct stat si;
        if (!in[i].path || stat(in[i].path, &si) != 0) continue;
        char* ci = canonical(in[i].path);
        if (!ci) return -ENOMEM;
        for (size_t j = 0; r == 0 && j < sizeof out / sizeof out[0]; j++) {
            if (!out[j].path) continue;
            char* co = canonical(out[j].path);
            if (!co) {
                r = -ENOMEM;
                break;
            }
            struct stat so;
            int same = strcmp(ci, co) == 0
                       || (stat(out[j].path, &so) == 0 && so.st_dev == si.st_dev && so.st_ino == si.st_ino);
            if (same) {
                snprintf(err, errlen, "%s %s is %s %s itself: refusing to overwrite an input; "
                         "write it elsewhere", out[j].role, out[j].path, in[i].role, in[i].path);
                r = -EINVAL;
            } else if (S_ISDIR(si.st_mode) && inside(ci, co)) {
                snprintf(err, errlen, "%s %s is inside %s %s: it would change what is compared "
                         "(and be compared next time); write it elsewhere",
                         out[j].role, out[j].path, in[i].role, in[i].path);
                r = -EINVAL;
            }
            free(co);
        }
        free(ci);
    }
    return r;
}

int pdc_check_inside(const char* role, const char* root, const char* dst, char* err, size_t errlen)
{
    char* cr = canonical(root);
    char* cd = cr ? canonical(dst) : NULL;
    int r = 0;
    if (!cr || !cd) r = -ENOMEM;
    else if (!inside(cr, cd)) {
        snprintf(err, errlen, "%s: %s resolves to %s, outside %s (a symbolic link on the way): "
                 "refusing to write there; nothing was written", role, dst, cd, root);
        r = -EINVAL;
    }
    free(cr);
    free(cd);
    return r;
}
