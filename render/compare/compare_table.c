/* compare_table.c — tables of cells: building them, reading a data file
 * (bounded) and dispatching to the CSV, NPZ and JSON readers. */
#include "compare/compare_data.h"
#include "compare/compare_table.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

static int ends_ci(const char* s, const char* suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcasecmp(s + n - m, suffix) == 0;
}

int pdc_is_data_name(const char* name)
{
    return ends_ci(name, ".csv") || ends_ci(name, ".npz") || ends_ci(name, ".json");
}

void pdc_one_line(char* s)
{
    // A name or a cell may hold any byte; a message is one line.
    for (; s && *s; s++)
        if ((unsigned char)*s < 0x20 || *s == 0x7f) *s = '?';
}

void pdc_table_free(pdc_table* t)
{
    for (int i = 0; i < t->ncol; i++) free(t->col[i]);
    free(t->col);
    free(t->cell);
    free(t->text);
    memset(t, 0, sizeof *t);
}

const char* pdc_cell_text(const pdc_table* t, const pdc_cell* c, size_t* len)
{
    *len = c->meta >> 4;
    return *len && t->text ? t->text + c->off : "";
}

double pdc_cell_number(const pdc_cell* c)
{
    switch (pdc_cell_kind(c)) {
    case PDC_CELL_INT: return (double)c->i;
    case PDC_CELL_NUM: return c->v;
    default:           return NAN;
    }
}

int pdc_tbl_text(pdc_table* t, const char* s, size_t n, uint32_t* off)
{
    if (n >= (1u << 28) || t->ntext + n > UINT32_MAX) return -E2BIG;
    if (t->ntext + n > t->captext) {
        size_t cap = t->captext ? t->captext : 4096;
        while (cap < t->ntext + n) cap *= 2;
        char* p = realloc(t->text, cap);
        if (!p) return -ENOMEM;
        t->text = p;
        t->captext = cap;
    }
    memcpy(t->text + t->ntext, s, n);
    *off = (uint32_t)t->ntext;
    t->ntext += n;
    return 0;
}

int pdc_tbl_add_col(pdc_table* t, const char* name, size_t n)
{
    if (t->ncol >= PDC_DATA_MAX_COLS) return -E2BIG;
    if (t->ncol == t->capcol) {
        // Doubling: a header of 65536 names is linear, not quadratic, to build.
        int cap = t->capcol ? 2 * t->capcol : 64;
        char** v = realloc(t->col, sizeof *v * (size_t)cap);
        if (!v) return -ENOMEM;
        t->col = v;
        t->capcol = cap;
    }
    char** v = t->col;
    if (!(v[t->ncol] = strndup(name, n))) return -ENOMEM;
    t->ncol++;
    return 0;
}

static int is_int_text(const char* s, size_t n)
{
    size_t i = 0;
    if (i < n && (s[i] == '+' || s[i] == '-')) i++;
    if (i == n) return 0;
    for (; i < n; i++)
        if (!isdigit((unsigned char)s[i])) return 0;
    return 1;
}

void pdc_cell_classify(const char* s, size_t n, pdc_cell* c, uint32_t off)
{
    // Blanks around a field are not part of its value ("1.5 " is 1.5).
    size_t a = 0, b = n;
    while (a < b && (s[a] == ' ' || s[a] == '\t')) a++;
    while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) b--;
    c->off = off;
    c->meta = (uint32_t)(n << 4);
    c->i = 0;
    if (a == b) {
        c->meta |= PDC_CELL_EMPTY;
        return;
    }
    char buf[128];
    size_t m = b - a;
    if (m < sizeof buf) {
        memcpy(buf, s + a, m);
        buf[m] = 0;
        char* end;
        if (is_int_text(buf, m)) {
            errno = 0;
            long long v = strtoll(buf, &end, 10);
            if (!errno && *end == 0) {
                c->i = v;
                c->meta |= PDC_CELL_INT;
                return;
            }
        }
        // strtod alone: no locale-dependent or hexadecimal oddities matter,
        // a number is what C reads as one in full.
        errno = 0;
        double v = strtod(buf, &end);
        if (end != buf && *end == 0) {
            if (isnan(v)) {
                c->meta |= PDC_CELL_NAN;
            } else {
                c->v = v;
                c->meta |= PDC_CELL_NUM;
            }
            return;
        }
    }
    c->meta |= PDC_CELL_STR;
}

/* Reads a whole file of at most PDC_DATA_MAX_BYTES. */
static int read_file(const char* path, unsigned char** buf, size_t* n, char* err, size_t errlen)
{
    FILE* f = fopen(path, "rb");
    if (!f) {
        int e = errno;
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(e));
        return -e;
    }
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > PDC_DATA_MAX_BYTES) {
        fclose(f);
        snprintf(err, errlen, "%s: %lld bytes, more than the %d a data file may have", path,
                 (long long)st.st_size, PDC_DATA_MAX_BYTES);
        return -E2BIG;
    }
    size_t cap = 1 << 16, len = 0;
    unsigned char* b = malloc(cap);
    int r = b ? 0 : -ENOMEM;
    while (r == 0) {
        if (len == cap) {
            if (cap >= (size_t)PDC_DATA_MAX_BYTES + 1) {
                snprintf(err, errlen, "%s: more than %d bytes, more than a data file may have", path,
                         PDC_DATA_MAX_BYTES);
                r = -E2BIG;
                break;
            }
            cap *= 2;
            if (cap > (size_t)PDC_DATA_MAX_BYTES + 1) cap = (size_t)PDC_DATA_MAX_BYTES + 1;
            unsigned char* p = realloc(b, cap);
            if (!p) {
                r = -ENOMEM;
                break;
            }
            b = p;
        }
        size_t k = fread(b + len, 1, cap - len, f);
        len += k;
        if (k == 0) {
            if (ferror(f)) {
                snprintf(err, errlen, "%s: read error", path);
                r = -EIO;
            }
            break;
        }
    }
    fclose(f);
    if (r == -ENOMEM) snprintf(err, errlen, "out of memory");
    if (r < 0) {
        free(b);
        return r;
    }
    *buf = b;
    *n = len;
    return 0;
}

int pdc_table_parse(pdc_data_format fmt, const char* name, const unsigned char* buf, size_t n,
                    pdc_table* t, char* err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    t->format = fmt;
    int r;
    switch (fmt) {
    case PDC_FMT_CSV:  r = pdc_csv_parse(name, (const char*)buf, n, t, err, errlen); break;
    case PDC_FMT_NPZ:  r = pdc_npz_parse(name, buf, n, t, err, errlen); break;
    default:           r = pdc_json_parse(name, (const char*)buf, n, t, err, errlen); break;
    }
    if (r == -ENOMEM) snprintf(err, errlen, "%s: out of memory", name);
    if (r < 0) {
        pdc_one_line(err);
        pdc_table_free(t);
    }
    return r;
}

int pdc_table_load(const char* path, pdc_table* t, char* err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    unsigned char* buf = NULL;
    size_t n = 0;
    int r = read_file(path, &buf, &n, err, errlen);
    if (r < 0) return r;
    pdc_data_format fmt = PDC_FMT_CSV;
    if (ends_ci(path, ".npz") || (n >= 4 && memcmp(buf, "PK\x03\x04", 4) == 0)) fmt = PDC_FMT_NPZ;
    else if (ends_ci(path, ".json")) fmt = PDC_FMT_JSON;
    r = pdc_table_parse(fmt, path, buf, n, t, err, errlen);
    free(buf);
    return r;
}
