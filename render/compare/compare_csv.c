/* compare_csv.c — a CSV file with a header line into a table.
 * RFC 4180: comma-separated, fields optionally in double quotes ("" inside
 * is one quote), LF or CRLF line ends; blank lines are skipped.  Every row
 * must have the header's number of fields; names must be distinct. */
#include "compare/compare_table.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct csv_state {
    const char* name;
    const char* s;
    size_t      n, pos;
    long        line;      // 1-based line of pos
    char*       field;     // the current field, unquoted (cap bytes)
    size_t      flen, fcap;
    char*       err;
    size_t      errlen;
} csv_state;

static int field_put(csv_state* c, char ch)
{
    if (c->flen == c->fcap) {
        size_t cap = c->fcap ? 2 * c->fcap : 256;
        char* p = realloc(c->field, cap);
        if (!p) return -ENOMEM;
        c->field = p;
        c->fcap = cap;
    }
    c->field[c->flen++] = ch;
    return 0;
}

/* The next field into c->field; *eol 1 when it ended its record (or the
 * file).  -EINVAL on an unterminated quote or a NUL byte. */
static int next_field(csv_state* c, int* eol)
{
    c->flen = 0;
    *eol = 0;
    int r;
    if (c->pos < c->n && c->s[c->pos] == '"') {
        long start = c->line;
        c->pos++;
        for (;;) {
            if (c->pos >= c->n) {
                snprintf(c->err, c->errlen, "%s:%ld: a quoted field is not closed (truncated file?)",
                         c->name, start);
                return -EINVAL;
            }
            char ch = c->s[c->pos++];
            if (ch == '"') {
                if (c->pos < c->n && c->s[c->pos] == '"') {
                    c->pos++;
                } else {
                    break;
                }
            }
            if (ch == '\n') c->line++;
            if (ch == 0) goto nul;
            if ((r = field_put(c, ch)) < 0) return r;
        }
        // Only a separator or a line end may follow the closing quote.
        if (c->pos < c->n && c->s[c->pos] != ',' && c->s[c->pos] != '\n' && c->s[c->pos] != '\r') {
            snprintf(c->err, c->errlen, "%s:%ld: text after a closing quote ('%c')", c->name,
                     c->line, c->s[c->pos]);
            return -EINVAL;
        }
    }
    while (c->pos < c->n) {
        char ch = c->s[c->pos];
        if (ch == ',') {
            c->pos++;
            return 0;
        }
        if (ch == '\n' || (ch == '\r' && c->pos + 1 < c->n && c->s[c->pos + 1] == '\n')) {
            c->pos += ch == '\r' ? 2 : 1;
            c->line++;
            *eol = 1;
            return 0;
        }
        if (ch == 0) goto nul;
        if ((r = field_put(c, ch)) < 0) return r;
        c->pos++;
    }
    *eol = 1;
    return 0;
nul:
    snprintf(c->err, c->errlen, "%s:%ld: a NUL byte: not a text file", c->name, c->line);
    return -EINVAL;
}

static int skip_blank_lines(csv_state* c)
{
    while (c->pos < c->n) {
        if (c->s[c->pos] == '\n') {
            c->pos++;
            c->line++;
        } else if (c->s[c->pos] == '\r' && c->pos + 1 < c->n && c->s[c->pos + 1] == '\n') {
            c->pos += 2;
            c->line++;
        } else {
            return 1;
        }
    }
    return 0;
}

static int cmp_names(const void* a, const void* b)
{
    return strcmp(*(char* const*)a, *(char* const*)b);
}

int pdc_csv_parse(const char* name, const char* s, size_t n, pdc_table* t, char* err, size_t errlen)
{
    csv_state c = { name, s, n, 0, 1, NULL, 0, 0, err, errlen };
    int r = 0, eol = 0;
    size_t capcell = 0;
    char** sorted = NULL;
    // A UTF-8 byte order mark is not part of the first name.
    if (n >= 3 && memcmp(s, "\xef\xbb\xbf", 3) == 0) c.pos = 3;
    if (!skip_blank_lines(&c)) {
        snprintf(err, errlen, "%s: empty: a CSV file needs a header line", name);
        r = -EINVAL;
        goto done;
    }
    while (!eol) {
        if ((r = next_field(&c, &eol)) < 0) goto done;
        if ((r = pdc_tbl_add_col(t, c.field ? c.field : "", c.flen)) < 0) {
            if (r == -E2BIG)
                snprintf(err, errlen, "%s:1: more than %d columns", name, PDC_DATA_MAX_COLS);
            goto done;
        }
    }
    sorted = malloc(sizeof *sorted * (size_t)t->ncol);
    if (!sorted) {
        r = -ENOMEM;
        goto done;
    }
    memcpy(sorted, t->col, sizeof *sorted * (size_t)t->ncol);
    qsort(sorted, (size_t)t->ncol, sizeof *sorted, cmp_names);
    for (int i = 1; i < t->ncol; i++)
        if (strcmp(sorted[i - 1], sorted[i]) == 0) {
            snprintf(err, errlen, "%s:1: column '%.100s' appears twice in the header", name, sorted[i]);
            r = -EINVAL;
            goto done;
        }
    while (skip_blank_lines(&c)) {
        long line = c.line;
        int k = 0;
        eol = 0;
        while (!eol) {
            if ((r = next_field(&c, &eol)) < 0) goto done;
            if (k >= t->ncol) {
                snprintf(err, errlen, "%s:%ld: more fields than the header's %d", name, line, t->ncol);
                r = -EINVAL;
                goto done;
            }
            size_t idx = (size_t)t->nrow * (size_t)t->ncol + (size_t)k;
            if (idx >= (size_t)PDC_DATA_MAX_CELLS) {
                snprintf(err, errlen, "%s:%ld: more than %d values: too big to compare", name, line,
                         PDC_DATA_MAX_CELLS);
                r = -E2BIG;
                goto done;
            }
            if (idx >= capcell) {
                size_t cap = capcell ? 2 * capcell : 1024;
                pdc_cell* v = realloc(t->cell, sizeof *v * cap);
                if (!v) {
                    r = -ENOMEM;
                    goto done;
                }
                t->cell = v;
                capcell = cap;
            }
            uint32_t off = 0;
            if (c.flen && (r = pdc_tbl_text(t, c.field, c.flen, &off)) < 0) goto done;
            pdc_cell_classify(c.field ? c.field : "", c.flen, &t->cell[idx], off);
            k++;
        }
        if (k != t->ncol) {
            snprintf(err, errlen, "%s:%ld: %d field%s, the header has %d", name, line, k,
                     k == 1 ? "" : "s", t->ncol);
            r = -EINVAL;
            goto done;
        }
        t->nrow++;
    }
done:
    free(sorted);
    free(c.field);
    return r;
}
