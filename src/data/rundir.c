#include "data/rundir.h"

#include <errno.h>
#include <json-c/json.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pd_error.h"
#include "scenario/scenario.h"

static int fail(char* err, size_t errlen, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char* err, size_t errlen, const char* fmt, ...)
{
    if (err && errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
    }
    return PD_ERR_INPUT;
}

/* The whole file, NUL-terminated; NULL with errno set. */
static char* slurp(const char* path, size_t* len)
{
    FILE* fp = fopen(path, "rb");
    if (!fp) return NULL;
    size_t cap = 1 << 16, n = 0;
    char* b = malloc(cap);
    while (b) {
        if (n + 1 >= cap) {
            char* nb = realloc(b, cap *= 2);
            if (!nb) {
                free(b);
                b = NULL;
                errno = ENOMEM;
                break;
            }
            b = nb;
        }
        size_t got = fread(b + n, 1, cap - 1 - n, fp);
        n += got;
        if (got == 0) break;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (!b) return NULL;
    if (bad) {
        free(b);
        errno = EIO;
        return NULL;
    }
    b[n] = 0;
    if (len) *len = n;
    return b;
}

void pd_run_files_free(pd_run_files* rf)
{
    for (int c = 0; c < rf->ncol; c++) {
        free(rf->name ? rf->name[c] : NULL);
        free(rf->col ? rf->col[c] : NULL);
    }
    free(rf->name);
    free(rf->col);
    free(rf->dir);
    memset(rf, 0, sizeof *rf);
}

const double* pd_run_files_col(const pd_run_files* rf, const char* name)
{
    for (int c = 0; c < rf->ncol; c++)
        if (strcmp(rf->name[c], name) == 0) return rf->col[c];
    return NULL;
}

const double* pd_run_files_coli(const pd_run_files* rf, const char* fmt, int i)
{
    char name[64];
    snprintf(name, sizeof name, fmt, i);
    return pd_run_files_col(rf, name);
}

static int line_at(const char* text, size_t off)
{
    int line = 1;
    for (size_t i = 0; i < off && text[i]; i++) line += text[i] == '\n';
    return line;
}

/* Line of the first occurrence of "key" (quoted), else 1. */
static int line_of_key(const char* text, const char* key)
{
    char q[80];
    snprintf(q, sizeof q, "\"%s\"", key);
    const char* p = strstr(text, q);
    return p ? line_at(text, (size_t)(p - text)) : 1;
}

static int read_summary(pd_run_files* rf, const char* path, char* err, size_t errlen)
{
    size_t len = 0;
    char* text = slurp(path, &len);
    if (!text) return fail(err, errlen, "%s: cannot read: %s", path, strerror(errno));
    json_tokener* tok = json_tokener_new();
    if (!tok) {
        free(text);
        return PD_ERR_NOMEM;
    }
    json_object* o = json_tokener_parse_ex(tok, text, (int)len);
    enum json_tokener_error je = json_tokener_get_error(tok);
    size_t end = json_tokener_get_parse_end(tok);
    int rc = 0;
    if (!o || je != json_tokener_success) {
        rc = fail(err, errlen, "%s:%d: not valid JSON: %s", path, line_at(text, end),
                  json_tokener_error_desc(je == json_tokener_success ? json_tokener_error_parse_eof : je));
        goto done;
    }
    for (size_t i = end; i < len; i++)
        if (text[i] != ' ' && text[i] != '\n' && text[i] != '\r' && text[i] != '\t') {
            rc = fail(err, errlen, "%s:%d: text after the JSON object", path, line_at(text, i));
            goto done;
        }
    json_object *sc, *model, *links, *fr;
    if (!json_object_is_type(o, json_type_object) || !json_object_object_get_ex(o, "scenario", &sc)
        || !json_object_is_type(sc, json_type_object)) {
        rc = fail(err, errlen, "%s:1: no \"scenario\" object (not a pendulum summary.json)", path);
        goto done;
    }
    if (!json_object_object_get_ex(sc, "model", &model) || !json_object_is_type(model, json_type_object)) {
        rc = fail(err, errlen, "%s:%d: no scenario.model object", path, line_of_key(text, "scenario"));
        goto done;
    }
    if (!json_object_object_get_ex(model, "links", &links) || !json_object_is_type(links, json_type_int)
        || json_object_get_int64(links) < 1 || json_object_get_int64(links) > PD_MAX_LINKS) {
        rc = fail(err, errlen, "%s:%d: scenario.model.links must be an integer 1..%d", path,
                  line_of_key(text, links ? "links" : "model"), PD_MAX_LINKS);
        goto done;
    }
    if (!json_object_object_get_ex(model, "friction", &fr)
        || !(json_object_is_type(fr, json_type_double) || json_object_is_type(fr, json_type_int))
        || !(json_object_get_double(fr) >= 0) || !isfinite(json_object_get_double(fr))) {
        rc = fail(err, errlen, "%s:%d: scenario.model.friction must be a number >= 0", path,
                  line_of_key(text, fr ? "friction" : "model"));
        goto done;
    }
    rf->nlink = (int)json_object_get_int64(links);
    rf->friction = json_object_get_double(fr);
done:
    json_object_put(o);
    json_tokener_free(tok);
    free(text);
    return rc;
}

/* Splits the header line into names. */
static int read_header(pd_run_files* rf, const char* path, const char* p, const char* eol, char* err, size_t errlen)
{
    int n = 1;
    for (const char* q = p; q < eol; q++) n += *q == ',';
    rf->name = calloc((size_t)n, sizeof(char*));
    rf->col = calloc((size_t)n, sizeof(double*));
    if (!rf->name || !rf->col) return PD_ERR_NOMEM;
    rf->ncol = n;
    for (int c = 0; c < n; c++) {
        const char* e = p;
        while (e < eol && *e != ',') e++;
        const char* ee = e > p && e[-1] == '\r' ? e - 1 : e;
        if (ee == p) return fail(err, errlen, "%s:1: column %d has no name", path, c + 1);
        rf->name[c] = malloc((size_t)(ee - p) + 1);
        if (!rf->name[c]) return PD_ERR_NOMEM;
        memcpy(rf->name[c], p, (size_t)(ee - p));
        rf->name[c][ee - p] = 0;
        for (int d = 0; d < c; d++)
            if (strcmp(rf->name[d], rf->name[c]) == 0)
                return fail(err, errlen, "%s:1: column '%s' appears twice", path, rf->name[c]);
        p = e + 1;
    }
    return 0;
}

static int need_col(const pd_run_files* rf, const char* path, const char* fmt, int i, char* err, size_t errlen)
{
    if (pd_run_files_coli(rf, fmt, i)) return 0;
    char name[64];
    snprintf(name, sizeof name, fmt, i);
    return fail(err, errlen, "%s:1: no column '%s' (written by an older pendulum, or not a trajectory.csv?)", path,
                name);
}

static int read_csv(pd_run_files* rf, const char* path, char* err, size_t errlen)
{
    size_t len = 0;
    char* text = slurp(path, &len);
    if (!text) return fail(err, errlen, "%s: cannot read: %s", path, strerror(errno));
    int rc = 0;
    if (memchr(text, 0, len)) {
        rc = fail(err, errlen, "%s:%d: a NUL byte (not a text file)", path,
                  line_at(text, (size_t)((char*)memchr(text, 0, len) - text)));
        goto done;
    }
    char* eol = strchr(text, '\n');
    if (!eol) {
        rc = fail(err, errlen, "%s:1: no header line", path);
        goto done;
    }
    if ((rc = read_header(rf, path, text, eol, err, errlen)) < 0) goto done;
    // Rows: lines after the header; a final newline is optional.
    long nrow = 0;
    for (const char* q = eol + 1; *q;) {
        const char* e = strchr(q, '\n');
        nrow++;
        if (!e) break;
        q = e + 1;
    }
    if (nrow < 1) {
        rc = fail(err, errlen, "%s:2: no samples", path);
        goto done;
    }
    if (nrow > PD_MAX_SAMPLES) {
        rc = fail(err, errlen, "%s: %ld rows exceed the limit of %d", path, nrow, PD_MAX_SAMPLES);
        goto done;
    }
    rc = PD_ERR_NOMEM;
    for (int c = 0; c < rf->ncol; c++)
        if (!(rf->col[c] = malloc(sizeof(double) * (size_t)nrow))) goto done;
    rc = 0;
    const char* q = eol + 1;
    for (long r = 0; r < nrow; r++) {
        int line = (int)(r + 2);
        for (int c = 0; c < rf->ncol; c++) {
            // An empty field is a value the run did not have (NaN), as the
            // writer leaves it; a missing one is an error.
            int last = c + 1 == rf->ncol;
            if ((!last && *q == ',') || (last && (*q == '\n' || *q == 0 || (*q == '\r' && q[1] == '\n')))) {
                rf->col[c][r] = NAN;
                if (*q == '\r') q++;
                if (*q) q++;
                continue;
            }
            char* end;
            errno = 0;
            double v = strtod(q, &end);
            int sep_ok = c + 1 < rf->ncol ? *end == ',' : (*end == '\n' || *end == 0 || (*end == '\r' && end[1] == '\n'));
            if (end == q || !sep_ok || *q == ' ' || *q == '\t') {
                const char* fe = q;
                while (*fe && *fe != ',' && *fe != '\n') fe++;
                if (*q == '\n' || *q == 0)
                    rc = fail(err, errlen, "%s:%d: %d fields, the header has %d", path, line, c, rf->ncol);
                else if (end != q && (*end == '\n' || *end == 0 || *end == '\r'))
                    rc = fail(err, errlen, "%s:%d: %d fields, the header has %d", path, line, c + 1, rf->ncol);
                else if (c + 1 == rf->ncol && *end == ',')
                    rc = fail(err, errlen, "%s:%d: more fields than the header's %d", path, line, rf->ncol);
                else
                    rc = fail(err, errlen, "%s:%d: field %d (%s) is not a number: '%.*s'", path, line, c + 1,
                              rf->name[c], (int)(fe - q < 40 ? fe - q : 40), q);
                goto done;
            }
            rf->col[c][r] = v;
            q = *end == '\r' ? end + 1 : end;
            if (*q) q++;
        }
    }
    rf->nrow = (int)nrow;
    const double* t = pd_run_files_col(rf, "t");
    if (!t) {
        rc = fail(err, errlen, "%s:1: no column 't'", path);
        goto done;
    }
    for (int r = 1; r < rf->nrow; r++)
        if (!(t[r] >= t[r - 1])) {
            rc = fail(err, errlen, "%s:%d: t = %.17g is before the previous row's %.17g", path, r + 2, t[r], t[r - 1]);
            goto done;
        }
done:
    free(text);
    return rc;
}

int pd_run_files_read(pd_run_files* rf, const char* dir, char* err, size_t errlen)
{
    memset(rf, 0, sizeof *rf);
    size_t n = strlen(dir) + 32;
    char* path = malloc(n);
    rf->dir = strdup(dir);
    int rc = PD_ERR_NOMEM;
    if (!path || !rf->dir) goto done;
    snprintf(path, n, "%s/summary.json", dir);
    if ((rc = read_summary(rf, path, err, errlen)) < 0) goto done;
    snprintf(path, n, "%s/trajectory.csv", dir);
    if ((rc = read_csv(rf, path, err, errlen)) < 0) goto done;
    static const char* const per_link[] = { "X%d", "Y%d", "constraint%d", "lam%dd", "nu%dd" };
    for (int i = 1; i <= rf->nlink; i++)
        for (size_t k = 0; k < sizeof per_link / sizeof *per_link; k++)
            if ((rc = need_col(rf, path, per_link[k], i, err, errlen)) < 0) goto done;
    if (pd_run_files_coli(rf, "X%d", rf->nlink + 1)) {
        rc = fail(err, errlen, "%s:1: columns for more than the %d links summary.json states", path, rf->nlink);
        goto done;
    }
    if ((rc = need_col(rf, path, "total", 0, err, errlen)) < 0) goto done;
    if (rf->friction > 0 && (rc = need_col(rf, path, "dissipated", 0, err, errlen)) < 0) goto done;
    rc = 0;
done:
    if (rc == PD_ERR_NOMEM && err && errlen) snprintf(err, errlen, "%s: out of memory", dir);
    if (rc < 0) pd_run_files_free(rf);
    free(path);
    return rc;
}
