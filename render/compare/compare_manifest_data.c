/* compare_manifest_data.c — the data lines of the tolerances manifest
 * (compare_data.h: pdc_drule).  A line is a data line when its second
 * token is one of columns=, keys=, abs=, rel=, ignore=, key= — an image line's
 * second token is its RMS, which has no '='.  Data lines are matched per
 * file and column: the first line whose pattern matches the file and whose
 * columns (if any) match the column wins, so several lines for one file
 * with different columns coexist, and a line without columns= after them
 * covers the rest.  Image lines never apply to data files, nor data lines
 * to images. */
#include "compare/compare_data.h"

#include <errno.h>
#include <fnmatch.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char* const data_keys[] = { "columns=", "keys=", "abs=", "rel=", "ignore=", "key=" };

static int starts(const char* s, const char* p)
{
    return strncmp(s, p, strlen(p)) == 0;
}

static int data_key(const char* t)
{
    for (size_t i = 0; i < sizeof data_keys / sizeof data_keys[0]; i++)
        if (starts(t, data_keys[i])) return 1;
    return 0;
}

int pdc_drule_is_line(const char* s)
{
    while (*s && *s != ' ' && *s != '\t') s++;
    while (*s == ' ' || *s == '\t') s++;
    return data_key(s);
}

static int bad(char* err, size_t errlen, const char* path, int line, const char* fmt, const char* v)
{
    char what[4400];
    snprintf(what, sizeof what, fmt, v);
    snprintf(err, errlen, "%s:%d: %s", path, line, what);
    return -EINVAL;
}

static int parse_tol(const char* t, double* out)
{
    char* end;
    errno = 0;
    double v = strtod(t, &end);
    if (end == t || *end || errno || !isfinite(v) || v < 0) return -1;
    *out = v;
    return 0;
}

static int split_globs(const char* list, pdc_drule* r)
{
    const char* p = list;
    for (;;) {
        const char* q = strchr(p, ',');
        size_t n = q ? (size_t)(q - p) : strlen(p);
        if (n == 0) return -1;
        char** v = realloc(r->colglob, sizeof *v * (size_t)(r->ncolglob + 1));
        if (!v) return -ENOMEM;
        r->colglob = v;
        if (!(v[r->ncolglob] = strndup(p, n))) return -ENOMEM;
        r->ncolglob++;
        if (!q) return 0;
        p = q + 1;
    }
}

int pdc_drule_parse(char* s, const char* path, int line, pdc_drule* r, char* err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    r->line = line;
    r->abs_tol = -1;
    r->rel_tol = -1;
    char* p = s;
    while (*p && *p != ' ' && *p != '\t') p++;
    if (!(r->pattern = strndup(s, (size_t)(p - s)))) return -ENOMEM;
    int have_cols = 0;
    for (;;) {
        while (*p == ' ' || *p == '\t') p++;
        char* t = p;
        while (*p && *p != ' ' && *p != '\t') p++;
        if (t == p) break;
        char tok[4096];
        size_t n = (size_t)(p - t);
        if (n >= sizeof tok) return bad(err, errlen, path, line, "option longer than %s bytes", "4095");
        memcpy(tok, t, n);
        tok[n] = 0;
        if (!strchr(tok, '=')) {
            p = t;   // the reason starts here
            break;
        }
        int rc = 0;
        if (starts(tok, "columns=") || starts(tok, "keys=")) {
            if (have_cols)
                return bad(err, errlen, path, line, "'%s': one columns= or keys= a line", tok);
            have_cols = 1;
            rc = split_globs(strchr(tok, '=') + 1, r);
            if (rc == -1)
                return bad(err, errlen, path, line, "'%s': expected a comma-separated list of globs", tok);
        } else if (starts(tok, "abs=")) {
            if (parse_tol(tok + 4, &r->abs_tol) < 0)
                return bad(err, errlen, path, line, "'%s': expected abs=A, a number >= 0", tok);
        } else if (starts(tok, "rel=")) {
            if (parse_tol(tok + 4, &r->rel_tol) < 0)
                return bad(err, errlen, path, line, "'%s': expected rel=R, a number >= 0", tok);
        } else if (starts(tok, "ignore=")) {
            if (strcmp(tok + 7, "0") != 0 && strcmp(tok + 7, "1") != 0)
                return bad(err, errlen, path, line, "'%s': expected ignore=0 or ignore=1", tok);
            r->ignore = tok[7] == '1';
        } else if (starts(tok, "key=")) {
            if (!tok[4] || strstr(tok + 4, ",,") || tok[4] == ',' || tok[n - 1] == ',')
                return bad(err, errlen, path, line, "'%s': expected key=COLUMN[,COLUMN...]", tok);
            free(r->key);
            if (!(r->key = strdup(tok + 4))) return -ENOMEM;
        } else {
            return bad(err, errlen, path, line,
                       "unknown option '%s' for a data line (columns=, keys=, abs=, rel=, ignore=, key=)", tok);
        }
        if (rc < 0) return rc;
    }
    size_t n = strlen(p);
    while (n && (p[n - 1] == ' ' || p[n - 1] == '\t')) p[--n] = 0;
    if (n && !(r->reason = strdup(p))) return -ENOMEM;
    return 0;
}

void pdc_drule_free(pdc_drule* r)
{
    free(r->pattern);
    for (int i = 0; i < r->ncolglob; i++) free(r->colglob[i]);
    free(r->colglob);
    free(r->key);
    free(r->reason);
    memset(r, 0, sizeof *r);
}

const pdc_drule* pdc_drule_match(const pdc_data_rules* dr, const char* file, const char* column)
{
    for (int i = 0; dr && i < dr->ndrule; i++) {
        const pdc_drule* r = &dr->drule[i];
        if (fnmatch(r->pattern, file, 0) != 0) continue;
        if (r->ncolglob == 0) return r;
        for (int k = 0; k < r->ncolglob; k++)
            if (fnmatch(r->colglob[k], column, 0) == 0) return r;
    }
    return NULL;
}

const char* pdc_drule_key(const pdc_data_rules* dr, const char* file)
{
    for (int i = 0; dr && i < dr->ndrule; i++)
        if (dr->drule[i].key && fnmatch(dr->drule[i].pattern, file, 0) == 0) return dr->drule[i].key;
    return NULL;
}

/* ---- the manifest's list (compare_manifest.h) ---------------------------- */

#include "compare/compare_manifest.h"

int pdc_manifest_add_drule(pdc_manifest* m, char* s, const char* path, int line, char* err,
                           size_t errlen)
{
    pdc_drule* v = realloc(m->drule, sizeof *v * (size_t)(m->ndrule + 1));
    if (!v) {
        snprintf(err, errlen, "out of memory");
        return -ENOMEM;
    }
    m->drule = v;
    int r = pdc_drule_parse(s, path, line, &v[m->ndrule], err, errlen);
    if (r < 0) {
        if (r == -ENOMEM) snprintf(err, errlen, "out of memory");
        pdc_drule_free(&v[m->ndrule]);
        return r;
    }
    m->ndrule++;
    return 0;
}

void pdc_manifest_free_drules(pdc_manifest* m)
{
    for (int i = 0; i < m->ndrule; i++) pdc_drule_free(&m->drule[i]);
    free(m->drule);
    m->drule = NULL;
    m->ndrule = 0;
}
