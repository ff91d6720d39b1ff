/* sweep_table — journals of finished rows and the table made from them.
 *
 * A journal holds one CSV row per finished run, in the order runs finished.
 * Resuming reads it back (whole lines only) to skip those runs; the table
 * sweep.csv is the header plus the journals' rows in index order, so it is
 * the same bytes however the runs were spread over threads, processes and
 * shards.
 */
#include "sweep/sweep.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/afile.h"
#include "pd_error.h"

static char* slurp(const char* path, size_t* len, int* missing)
{
    *missing = 0;
    FILE* fp = fopen(path, "rb");
    if (!fp) {
        *missing = errno == ENOENT;
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char* buf = malloc(cap);
    while (buf) {
        size_t k = fread(buf + n, 1, cap - n - 1, fp);
        n += k;
        if (n < cap - 1) break;
        char* b = realloc(buf, cap * 2);
        if (!b) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = b;
        cap *= 2;
    }
    if (buf && ferror(fp)) {
        free(buf);
        buf = NULL;
    }
    fclose(fp);
    if (buf) buf[n] = 0;
    *len = n;
    return buf;
}

/* Index at the start of a row: digits then a comma; -1 otherwise. */
static long row_index(const char* p, const char* end)
{
    long i = 0;
    const char* q = p;
    while (q < end && *q >= '0' && *q <= '9' && i < PD_SWEEP_MAX_RUNS) i = i * 10 + (*q++ - '0');
    return q > p && q < end && *q == ',' ? i : -1;
}

long pd_sweep_journal_scan(const char* path, long count, unsigned char* done, long* nrows)
{
    size_t len = 0;
    int missing;
    *nrows = 0;
    char* s = slurp(path, &len, &missing);
    if (!s) return missing ? 0 : PD_ERR_INPUT;
    size_t whole = 0;
    for (size_t o = 0; o < len;) {
        const char* nl = memchr(s + o, '\n', len - o);
        if (!nl) break;  // torn last line
        long i = row_index(s + o, nl);
        if (i < 0 || i >= count) {
            free(s);
            return PD_ERR_INPUT;
        }
        if (!done[i]) (*nrows)++;
        done[i] = 1;
        o = (size_t)(nl - s) + 1;
        whole = o;
    }
    free(s);
    return (long)whole;
}

int pd_sweep_assemble(const pd_sweep_def* d, int nj, const char* const* journals, const char* dir,
                      char** table, size_t* len, long* failed, char* err, size_t errlen)
{
    int rc = PD_ERR_NOMEM;
    char** text = calloc((size_t)(nj > 0 ? nj : 1), sizeof(char*));
    size_t* tlen = calloc((size_t)(nj > 0 ? nj : 1), sizeof(size_t));
    const char** row = calloc((size_t)d->count, sizeof(char*));
    size_t* rlen = calloc((size_t)d->count, sizeof(size_t));
    char* header = NULL;
    char* out = NULL;
    *table = NULL;
    *failed = 0;
    if (!text || !tlen || !row || !rlen || pd_sweep_csv_header(d, &header) < 0) goto nomem;
    for (int j = 0; j < nj; j++) {
        int missing;
        text[j] = slurp(journals[j], &tlen[j], &missing);
        if (!text[j]) {
            snprintf(err, errlen, "%s: cannot read: %s", journals[j], missing ? "no such file" : strerror(errno));
            rc = PD_ERR_INPUT;
            goto fail;
        }
        for (size_t o = 0; o < tlen[j];) {
            char* nl = memchr(text[j] + o, '\n', tlen[j] - o);
            if (!nl) break;
            long i = row_index(text[j] + o, nl);
            if (i >= 0 && i < d->count && !row[i]) {
                row[i] = text[j] + o;
                rlen[i] = (size_t)(nl - (text[j] + o)) + 1;
            }
            o = (size_t)(nl - text[j]) + 1;
        }
    }
    size_t total = strlen(header);
    long missing = 0, first_missing = -1;
    for (long i = 0; i < d->count; i++) {
        if (!row[i]) {
            if (first_missing < 0) first_missing = i;
            missing++;
        }
        total += rlen[i];
    }
    if (missing) {
        snprintf(err, errlen, "%ld of %ld runs have no row (first: run %ld)", missing, d->count, first_missing);
        rc = PD_ERR_INPUT;
        goto fail;
    }
    if (!(out = malloc(total + 1))) goto nomem;
    size_t o = strlen(header);
    memcpy(out, header, o);
    // The success column follows the run index and the varied values; a
    // value may be quoted, so count fields the CSV way.
    for (long i = 0; i < d->count; i++) {
        memcpy(out + o, row[i], rlen[i]);
        const char* p = row[i];
        int field = 0, quoted = 0;
        for (; p < row[i] + rlen[i]; p++) {
            if (*p == '"') quoted = !quoted;
            else if (*p == ',' && !quoted && ++field == d->nkey + 1) break;
        }
        *failed += strncmp(p + 1, "false", 5) == 0;
        o += rlen[i];
    }
    out[o] = 0;
    char path[4096];
    snprintf(path, sizeof path, "%s/sweep.csv", dir);
    pdr_afile f;
    int r = pdr_afile_open(&f, path);
    if (r == 0) {
        if (fwrite(out, 1, o, f.fp) != o) {
            pdr_afile_abort(&f);
            r = -EIO;
        } else {
            r = pdr_afile_commit(&f);
        }
    }
    if (r < 0) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(-r));
        rc = PD_ERR_INPUT;
        goto fail;
    }
    *table = out;
    *len = o;
    out = NULL;
    rc = 0;
    goto fail;
nomem:
    snprintf(err, errlen, "out of memory");
fail:
    for (int j = 0; text && j < nj; j++) free(text[j]);
    free(text);
    free(tlen);
    free((void*)row);
    free(rlen);
    free(header);
    free(out);
    return rc;
}
