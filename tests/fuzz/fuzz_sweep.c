/* fuzz_sweep — libFuzzer target for what a sweep reads back: the sweep
 * definition, journal rows and shard metadata (issue 23).
 *
 * Input: a sweep file's text; optionally a line "%%" and journal rows (one
 * per line); optionally another "%%" and a shard.json.  The text goes
 * through pd_sweep_def_parse() and pd_sweep_base() (the base scenario);
 * each row through pd_sweep_row_check() unsharded and as shard 1 of 2, and
 * the rows as a file through pd_sweep_journal_scan(); the metadata through
 * json-c and, as --merge does, its "ini" and "set" back through
 * pd_sweep_def_parse() with the stored "hash" compared to the rebuilt one.
 * Beyond the sanitizers: a failure leaves one non-empty line in err, an
 * accepted row names a run below count, of its shard.
 */
#define _GNU_SOURCE  // memfd_create
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include <json-c/json.h>

#include "sweep/sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static const char separator[] = "\n%%\n";

static void check_message(int rc, const char* err)
{
    if (rc < 0 && (!err[0] || strchr(err, '\n'))) {
        fprintf(stderr, "bad message for rc %d: '%s'\n", rc, err);
        abort();
    }
}

static const char* part(const char* s, const char* end, const char** next)
{
    const char* sep = memmem(s, (size_t)(end - s), separator, sizeof separator - 1);
    *next = sep ? sep + sizeof separator - 1 : NULL;
    return sep ? sep : end;
}

static void rows(const pd_sweep_def* d, const char* s, const char* end)
{
    char why[256];
    for (const char* p = s; p < end;) {
        const char* nl = memchr(p, '\n', (size_t)(end - p));
        size_t len = nl ? (size_t)(nl - p) + 1 : (size_t)(end - p);
        for (int sh = 0; sh < 2; sh++) {
            long run = -1;
            int failed = -1;
            why[0] = 0;
            int rc = pd_sweep_row_check(d, p, len, sh, sh ? 2 : 0, &run, &failed, why, sizeof why);
            check_message(rc, why);
            if (rc == 0 && (run < 0 || run >= d->count || (sh && run % 2 != 1) || (failed != 0 && failed != 1)))
                abort();
        }
        p += len;
    }
    // The same rows as a journal file.
    if (d->count > 1000000) return;
    int fd = memfd_create("rows", 0);
    if (fd < 0) return;
    if (write(fd, s, (size_t)(end - s)) == end - s) {
        char path[64], err[1024] = "";
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
        unsigned char* done = calloc((size_t)d->count, 1);
        long nrows = 0, nfailed = 0;
        long r = done ? pd_sweep_journal_scan(d, path, 0, 0, done, &nrows, &nfailed, err, sizeof err) : 0;
        check_message((int)(r < 0 ? r : 0), err);
        if (r > end - s || nfailed > nrows || nrows > d->count) abort();
        free(done);
    }
    close(fd);
}

static void metadata(const char* s, const char* end)
{
    json_tokener* tok = json_tokener_new();
    json_object* o = tok ? json_tokener_parse_ex(tok, s, (int)(end - s)) : NULL;
    if (tok) json_tokener_free(tok);
    json_object *ini, *set, *hash;
    if (o && json_object_object_get_ex(o, "ini", &ini) && json_object_is_type(ini, json_type_string)) {
        int nset = json_object_object_get_ex(o, "set", &set) && json_object_is_type(set, json_type_array)
                       ? (int)json_object_array_length(set) : 0;
        if (nset > 64) nset = 64;
        const char* sv[64];
        int ns = 0;
        for (int i = 0; i < nset; i++) {
            json_object* v = json_object_array_get_idx(set, (size_t)i);
            if (json_object_is_type(v, json_type_string)) sv[ns++] = json_object_get_string(v);
        }
        const char* text = json_object_get_string(ini);
        pd_sweep_def d;
        char err[2048] = "";
        int rc = pd_sweep_def_parse(&d, "shard.json", text, strlen(text), ns, sv, err, sizeof err);
        check_message(rc, err);
        if (rc == 0) {
            char h[32];
            snprintf(h, sizeof h, "%016" PRIx64, d.hash);
            if (json_object_object_get_ex(o, "hash", &hash) && json_object_is_type(hash, json_type_string))
                (void)strcmp(h, json_object_get_string(hash));
            pd_sweep_def_free(&d);
        }
    }
    json_object_put(o);
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    if (size > 65536) return 0;
    char* s = malloc(size + 1);
    if (!s) return 0;
    memcpy(s, data, size);
    s[size] = 0;
    const char* end = s + size;
    const char *r0 = NULL, *m0 = NULL;
    const char* e0 = part(s, end, &r0);
    const char* e1 = r0 ? part(r0, end, &m0) : NULL;
    pd_sweep_def d;
    char err[2048] = "";
    int rc = pd_sweep_def_parse(&d, "fuzz.ini", s, (size_t)(e0 - s), 0, NULL, err, sizeof err);
    check_message(rc, err);
    if (rc == 0) {
        err[0] = 0;
        rc = pd_sweep_base(&d, err, sizeof err);
        check_message(rc, err);
        if (rc == 0 && r0) rows(&d, r0, e1);
        pd_sweep_def_free(&d);
    }
    if (m0) metadata(m0, end);
    free(s);
    return 0;
}
