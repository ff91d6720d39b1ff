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
#include <math.h>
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

static int is_num(const char* b, const char* e, int integer)
{
    if (b == e) return 1;  // empty: no such value
    char buf[64];
    if ((size_t)(e - b) >= sizeof buf) return 0;
    memcpy(buf, b, (size_t)(e - b));
    buf[e - b] = 0;
    char* end;
    errno = 0;
    if (integer) {
        long long v = strtoll(buf, &end, 10);
        return !*end && errno == 0 && v >= 0;
    }
    double v = strtod(buf, &end);
    return !*end && errno != ERANGE && isfinite(v);
}

int pd_sweep_row_check(const pd_sweep_def* d, const char* row, size_t len, int shard, int nshard, long* run,
                       int* failed, char* why, size_t whylen)
{
    const char* end = row + len;
    if (len && end[-1] == '\n') end--;
    long i = row_index(row, end);
    if (i < 0 || i >= d->count) {
        snprintf(why, whylen, "no run index of this sweep (0 to %ld) at its start", d->count - 1);
        return PD_ERR_INPUT;
    }
    if (nshard > 0 && i % nshard != shard) {
        snprintf(why, whylen, "run %ld is not of shard %d-of-%d", i, shard, nshard);
        return PD_ERR_INPUT;
    }
    char* pre = NULL;
    size_t plen = 0;
    if (pd_sweep_row_prefix(d, i, &pre, &plen) < 0) {
        snprintf(why, whylen, "out of memory");
        return PD_ERR_NOMEM;
    }
    int same = plen < (size_t)(end - row) && memcmp(row, pre, plen) == 0 && row[plen] == ',';
    free(pre);
    if (!same) {
        snprintf(why, whylen, "run %ld's values are not the ones the sweep gives run %ld", i, i);
        return PD_ERR_INPUT;
    }
    // The fields, the CSV way (a message may be quoted).
    int want = 1 + d->nkey + 9 + 2 * d->max_links, nf = 0, quoted = 0, bad = 0;
    const char* f = row;
    for (const char* p = row;; p++) {
        if (p < end && *p == '"') quoted = !quoted;
        if (p < end && (*p != ',' || quoted)) continue;
        int k = nf++ - d->nkey;  // 1: success, 2: message, 3.. numbers
        if (k == 1) {
            if (p - f == 4 && memcmp(f, "true", 4) == 0) *failed = 0;
            else if (p - f == 5 && memcmp(f, "false", 5) == 0) *failed = 1;
            else bad = 1;
        } else if (k >= 3 && nf <= want && !is_num(f, p, k == 4 || k == 7)) {
            bad = 2;
        }
        if (bad) break;
        f = p + 1;
        if (p == end) break;
    }
    if (quoted || memchr(row, '\n', (size_t)(end - row)) || memchr(row, '\r', (size_t)(end - row))) bad = 3;
    if (bad || nf != want) {
        snprintf(why, whylen, "run %ld's row %s", i,
                 bad == 1 ? "has no success field true or false" : bad == 2 ? "has a number that is not one"
                 : bad == 3 ? "has a broken quote or line" : "has the wrong number of fields");
        if (!bad) snprintf(why + strlen(why), whylen - strlen(why), " (%d, the header has %d)", nf, want);
        return PD_ERR_INPUT;
    }
    *run = i;
    return 0;
}

long pd_sweep_journal_scan(const pd_sweep_def* d, const char* path, int shard, int nshard, unsigned char* done,
                           long* nrows, long* nfailed, char* err, size_t errlen)
{
    *nrows = 0;
    *nfailed = 0;
    FILE* fp = fopen(path, "rb");
    if (!fp) {
        if (errno == ENOENT) return 0;
        return pd_err_errno(errno, err, errlen, "%s: cannot read", path) < 0 ? PD_ERR_INPUT : 0;
    }
    char* ln = NULL;
    size_t cap = 0;
    long whole = 0, lineno = 0, rc = 0;
    ssize_t k;
    while ((k = getline(&ln, &cap, fp)) > 0) {
        lineno++;
        if (ln[k - 1] != '\n') break;  // torn last line
        if (memchr(ln, 0, (size_t)k)) {
            snprintf(err, errlen, "%s line %ld: not a row of this sweep: a NUL byte", path, lineno);
            rc = PD_ERR_INPUT;
            break;
        }
        long i;
        int failed = 0;
        char why[256];
        int r = pd_sweep_row_check(d, ln, (size_t)k, shard, nshard, &i, &failed, why, sizeof why);
        if (r == 0 && done[i]) {
            snprintf(why, sizeof why, "run %ld has a row already", i);
            r = PD_ERR_INPUT;
        }
        if (r < 0) {
            snprintf(err, errlen, "%s line %ld: not a row of this sweep: %s", path, lineno, why);
            rc = r;
            break;
        }
        done[i] = 1;
        (*nrows)++;
        *nfailed += failed;
        whole += k;
    }
    if (rc == 0 && ferror(fp)) rc = pd_err_errno(errno, err, errlen, "%s: cannot read", path) < 0 ? PD_ERR_INPUT : 0;
    free(ln);
    fclose(fp);
    return rc < 0 ? rc : whole;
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
        long lineno = 0;
        for (size_t o = 0; o < tlen[j];) {
            char* nl = memchr(text[j] + o, '\n', tlen[j] - o);
            if (!nl) break;
            lineno++;
            size_t rl = (size_t)(nl - (text[j] + o)) + 1;
            long i;
            int f = 0;
            char why[256];
            int r = memchr(text[j] + o, 0, rl) ? (snprintf(why, sizeof why, "a NUL byte"), PD_ERR_INPUT)
                    : pd_sweep_row_check(d, text[j] + o, rl, nj > 1 ? j : 0, nj > 1 ? nj : 0, &i, &f, why,
                                         sizeof why);
            if (r == 0 && row[i]) {
                snprintf(why, sizeof why, "run %ld has a row already", i);
                r = PD_ERR_INPUT;
            }
            if (r < 0) {
                snprintf(err, errlen, "%s line %ld: not a row of this sweep: %s", journals[j], lineno, why);
                rc = r;
                goto fail;
            }
            row[i] = text[j] + o;
            rlen[i] = rl;
            *failed += f;
            o += rl;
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
    for (long i = 0; i < d->count; i++) {
        memcpy(out + o, row[i], rlen[i]);
        o += rlen[i];
    }
    out[o] = 0;
    char path[4096];
    snprintf(path, sizeof path, "%s/sweep.csv", dir);
    pdr_afile f;
    int r = pdr_afile_open(&f, path);
    if (r == 0) {
        errno = 0;
        if (fwrite(out, 1, o, f.fp) != o) {
            r = errno ? -errno : -EIO;
            pdr_afile_abort(&f);
        } else {
            r = pdr_afile_commit(&f);
        }
    }
    if (r < 0) {
        rc = pd_err_errno(-r, err, errlen, "%s: cannot write", path);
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
