/* sweep_def — the [sweep] section: parsing, expansion into runs, each run's
 * scenario and the up-front check of all of them.
 *
 * The sweep file is read twice: by pd_scenario_load_buffer() with [sweep]
 * passed over (the scenario, checked as any scenario), and by libinih for
 * [sweep] alone.  A run's scenario is the file, then the command line's
 * scenario overrides, then the run's values, as if given with --set.
 */
#include "pipeline/preflight.h"
#include "sweep/sweep.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "pd_error.h"

/* Shortest %g that reads back as v (all integer digits of numbers below
 * 10^15 written out: 10, not 1e+01). */
static void shortest(double v, char* buf, size_t size)
{
    int p0 = fabs(v) >= 1 && fabs(v) < 1e15 ? (int)floor(log10(fabs(v))) + 1 : 1;
    for (int p = p0; p <= 17; p++) {
        snprintf(buf, size, "%.*g", p, v);
        if (strtod(buf, NULL) == v) return;
    }
}

static char* trimdup(const char* b, const char* e)
{
    while (b < e && isspace((unsigned char)*b)) b++;
    while (e > b && isspace((unsigned char)e[-1])) e--;
    char* s = malloc((size_t)(e - b) + 1);
    if (s) {
        memcpy(s, b, (size_t)(e - b));
        s[e - b] = 0;
    }
    return s;
}

static int number(const char* s, double* v)
{
    char* end;
    errno = 0;
    while (isspace((unsigned char)*s)) s++;
    if (!*s) return -1;
    *v = strtod(s, &end);
    while (isspace((unsigned char)*end)) end++;
    return *end || errno == ERANGE || !isfinite(*v) ? -1 : 0;
}

/* A count of values: 1 to PD_SWEEP_MAX_RUNS.  why gets the words for a bad one. */
static int count_of(const char* s, long* n, char* why, size_t size)
{
    double v;
    if (number(s, &v) < 0 || v != floor(v) || v < 1) {
        snprintf(why, size, "expected a count >= 1 (a whole number), not '%s'", s);
        return -1;
    }
    if (v > PD_SWEEP_MAX_RUNS) {
        snprintf(why, size, "the count %s is beyond the limit of %ld", s, PD_SWEEP_MAX_RUNS);
        return -1;
    }
    *n = (long)v;
    return 0;
}

/* Value j of an evenly spaced key, computed on demand (a key of 10^8 values
 * holds no array): as a number rounded to 15 digits (-178.2 + 3.6 i is 1.8,
 * not 1.8000000000000114). */
static double spaced(const pd_sweep_key* k, long j)
{
    long n = k->n;
    double t = n > 1 ? (double)j / (double)(n - 1) : 0;
    double v = j == n - 1 && n > 1 ? k->hi : k->lo + (k->hi - k->lo) * t;
    if (k->kind == PD_SPEC_LOG) v = pow(10, v);
    char buf[64];
    snprintf(buf, sizeof buf, "%.15g", v);
    return strtod(buf, NULL);
}

double pd_sweep_key_num(const pd_sweep_key* k, long j)
{
    return k->kind == PD_SPEC_LIST ? k->num[j] : spaced(k, j);
}

const char* pd_sweep_key_text(const pd_sweep_key* k, long j, char* buf, size_t size)
{
    if (k->kind == PD_SPEC_LIST) return k->text[j];
    shortest(spaced(k, j), buf, size);
    return buf;
}

static void key_free(pd_sweep_key* k)
{
    for (int i = 0; k->text && i < k->n; i++) free(k->text[i]);
    free(k->text);
    free(k->num);
    free(k->name);
    free(k->spec);
    memset(k, 0, sizeof *k);
}

/* Fills k from its spec; why on failure. */
static int parse_spec(pd_sweep_key* k, char* why, size_t size)
{
    const char* s = k->spec;
    size_t len = strlen(s);
    double a, b;
    long n = 0;
    if (strncmp(s, "logspace(", 9) == 0 || strchr(s, ':')) {
        int log = strncmp(s, "logspace(", 9) == 0;
        char* f[3] = { NULL, NULL, NULL };
        const char* p = log ? s + 9 : s;
        const char* end = s + len;
        if (log) {
            if (len < 10 || s[len - 1] != ')') {
                snprintf(why, size, "logspace(start, stop, count) lacks its ')'");
                return PD_ERR_INPUT;
            }
            end--;
        }
        char sep = log ? ',' : ':';
        int nf = 0, rc = 0;
        while (nf < 3) {
            const char* q = memchr(p, sep, (size_t)(end - p));
            f[nf++] = trimdup(p, q ? q : end);
            if (!q) break;
            p = q + 1;
            if (nf == 3) rc = -1;  // a fourth field
        }
        char cwhy[160] = "";
        if (rc == 0 && (nf != 3 || number(f[0], &a) < 0 || number(f[1], &b) < 0)) rc = -1;
        if (rc == 0 && count_of(f[2], &n, cwhy, sizeof cwhy) < 0) rc = -2;
        for (int i = 0; i < 3; i++) free(f[i]);
        if (rc == -2) {
            snprintf(why, size, "%s", cwhy);
            return PD_ERR_INPUT;
        }
        if (rc < 0) {
            snprintf(why, size, log ? "expected logspace(START, STOP, COUNT): exponents of ten and a count >= 1"
                                    : "expected START:STOP:COUNT with numbers and a count >= 1");
            return PD_ERR_INPUT;
        }
        // A range whose width overflows gives no values, only -nan.
        if (!isfinite(b - a)) {
            snprintf(why, size, "the range from %g to %g overflows a double", a, b);
            return PD_ERR_INPUT;
        }
        if (log && (fabs(a) > 300 || fabs(b) > 300)) {
            snprintf(why, size, "logspace exponents beyond +-300");
            return PD_ERR_INPUT;
        }
        k->kind = log ? PD_SPEC_LOG : PD_SPEC_LIN;
        k->lo = a;
        k->hi = b;
    } else {
        k->kind = PD_SPEC_LIST;
        n = 1;
        for (const char* p = s; *p; p++) n += *p == ',';
    }
    k->n = (int)n;
    if (k->kind != PD_SPEC_LIST) return 0;  // values computed on demand
    k->text = calloc((size_t)n, sizeof(char*));
    k->num = malloc(sizeof(double) * (size_t)n);
    if (!k->text || !k->num) return PD_ERR_NOMEM;
    const char* p = s;
    for (long i = 0; i < n; i++) {
        const char* q = strchr(p, ',');
        k->text[i] = trimdup(p, q ? q : p + strlen(p));
        if (!k->text[i]) return PD_ERR_NOMEM;
        if (!k->text[i][0]) {
            snprintf(why, size, "entry %ld of the list is empty", i + 1);
            return PD_ERR_INPUT;
        }
        p = q ? q + 1 : p;
        double v;
        k->num[i] = number(k->text[i], &v) == 0 ? v : NAN;
    }
    k->lo = 0;
    k->hi = n;
    return 0;
}

typedef struct parse_ctx {
    pd_sweep_def* d;
    const char*   origin;   // for messages
    int           from_set; // a later value replaces an earlier one
    int           seen[8];  // reserved keys given in the file
    int           nsweep;   // pairs in [sweep]
    int           rc;
    char*         err;
    size_t        errlen;
    /* reserved values as text until all are read */
    char          mode[16], keep[16], stop_at[32];
} parse_ctx;

static const char* const reserved[] = { "mode", "random", "seed", "keep", "stop_at" };

static int on_pair(void* user, const char* section, const char* name, const char* value)
{
    parse_ctx* c = user;
    pd_sweep_def* d = c->d;
    if (c->rc || strcmp(section, "sweep") != 0) return 1;
    c->nsweep++;
    char why[256] = "";
    if (strchr(name, '.')) {
        int k = 0;
        while (k < d->nkey && strcmp(d->key[k].name, name) != 0) k++;
        if (k < d->nkey && !c->from_set) {
            snprintf(why, sizeof why, "duplicate key");
            goto fail;
        }
        if (k == d->nkey) {
            if (d->nkey == PD_SWEEP_MAX_KEYS) {
                snprintf(why, sizeof why, "more than %d varied keys", PD_SWEEP_MAX_KEYS);
                goto fail;
            }
            d->nkey++;
        }
        pd_sweep_key* key = &d->key[k];
        key_free(key);
        key->name = strdup(name);
        key->spec = trimdup(value, value + strlen(value));
        if (!key->name || !key->spec) {
            c->rc = PD_ERR_NOMEM;
            snprintf(c->err, c->errlen, "out of memory");
            return 0;
        }
        int r = parse_spec(key, why, sizeof why);
        if (r == PD_ERR_NOMEM) {
            c->rc = r;
            snprintf(c->err, c->errlen, "out of memory");
            return 0;
        }
        if (r < 0) goto fail;
        return 1;
    }
    size_t q = 0;
    while (q < sizeof reserved / sizeof *reserved && strcmp(name, reserved[q]) != 0) q++;
    if (q == sizeof reserved / sizeof *reserved) {
        snprintf(why, sizeof why, "unknown key (known: mode, random, seed, keep, stop_at, or a"
                 " scenario key as section.key)");
        goto fail;
    }
    if (c->seen[q] && !c->from_set) {
        snprintf(why, sizeof why, "duplicate key");
        goto fail;
    }
    c->seen[q] = 1;
    char* v = trimdup(value, value + strlen(value));
    if (!v) {
        c->rc = PD_ERR_NOMEM;
        return 0;
    }
    double x;
    int bad = 0;
    switch (q) {
    case 0:
        bad = strcmp(v, "grid") && strcmp(v, "zip");
        if (bad) snprintf(why, sizeof why, "expected grid or zip");
        else snprintf(c->mode, sizeof c->mode, "%s", v);
        break;
    case 1:
        bad = count_of(v, &d->random, why, sizeof why) < 0;
        break;
    case 2:
        bad = number(v, &x) < 0 || x != floor(x) || x < 0 || x > 9007199254740992.0;
        if (bad) snprintf(why, sizeof why, "expected a non-negative integer");
        else d->seed = (uint64_t)x;
        break;
    case 3:
        bad = strcmp(v, "summary") && strcmp(v, "data") && strcmp(v, "all");
        if (bad) snprintf(why, sizeof why, "expected summary, data or all");
        else snprintf(c->keep, sizeof c->keep, "%s", v);
        break;
    case 4:
        bad = strcmp(v, "none") && strcmp(v, "first_flip");
        if (bad) snprintf(why, sizeof why, "expected none or first_flip");
        else snprintf(c->stop_at, sizeof c->stop_at, "%s", v);
        break;
    }
    free(v);
    if (bad) goto fail;
    return 1;
fail:
    snprintf(c->err, c->errlen, "%s: [sweep] %s = %s: %s", c->origin, name, value, why);
    c->rc = PD_ERR_INPUT;
    return 0;
}

void pd_sweep_def_free(pd_sweep_def* d)
{
    for (int k = 0; k < d->nkey; k++) key_free(&d->key[k]);
    for (int i = 0; i < d->nset; i++) free(d->set[i]);
    free(d->set);
    for (int i = 0; i < d->nargset; i++) free(d->argset[i]);
    free(d->argset);
    free(d->ini);
    free(d->path);
    memset(d, 0, sizeof *d);
}

static uint64_t fnv(uint64_t h, const void* p, size_t n)
{
    const unsigned char* s = p;
    for (size_t i = 0; i < n; i++) h = (h ^ s[i]) * 1099511628211ull;
    return h;
}

int pd_sweep_def_parse(pd_sweep_def* d, const char* path, const char* ini, size_t len, int nset,
                       const char* const* set, char* err, size_t errlen)
{
    memset(d, 0, sizeof *d);
    d->seed = 1;
    parse_ctx c = { .d = d, .origin = path, .err = err, .errlen = errlen };
    int rc = PD_ERR_NOMEM;
    d->path = strdup(path);
    d->ini = malloc(len + 1);
    d->set = calloc((size_t)(nset > 0 ? nset : 1), sizeof(char*));
    d->argset = calloc((size_t)(nset > 0 ? nset : 1), sizeof(char*));
    if (!d->path || !d->ini || !d->set || !d->argset) goto nomem;
    for (; d->nargset < nset; d->nargset++)
        if (!(d->argset[d->nargset] = strdup(set[d->nargset]))) goto nomem;
    memcpy(d->ini, ini, len);
    d->ini[len] = 0;
    d->ini_len = len;
    if (memchr(ini, 0, len)) {
        snprintf(err, errlen, "%s: a NUL byte in the file", path);
        rc = PD_ERR_INPUT;
        goto fail;
    }
    // The scenario part first: it checks the file as a scenario (syntax,
    // UTF-8, keys) with [sweep] passed over.
    pd_scenario sc;
    if ((rc = pd_scenario_default(&sc)) < 0) goto nomem;
    pd_scenario_ignore_section(&sc, "sweep");
    rc = pd_scenario_load_buffer(&sc, ini, len, path, err, errlen);
    pd_scenario_free(&sc);
    if (rc < 0) goto fail;
    ini_parse_string(d->ini, on_pair, &c);
    if ((rc = c.rc) < 0) goto fail;
    if (c.nsweep == 0 && nset == 0) {
        snprintf(err, errlen, "%s: no [sweep] section (it names the keys that vary)", path);
        rc = PD_ERR_INPUT;
        goto fail;
    }
    // Command-line overrides: sweep.* change the definition, the rest the runs.
    c.from_set = 1;
    for (int i = 0; i < nset; i++) {
        const char* a = set[i];
        const char* eq = strchr(a, '=');
        if (strncmp(a, "sweep.", 6) == 0 && eq) {
            char name[256];
            snprintf(name, sizeof name, "%.*s", (int)(eq - a - 6), a + 6);
            char origin[300];
            snprintf(origin, sizeof origin, "--set %s", a);
            c.origin = origin;
            on_pair(&c, "sweep", name, eq + 1);
            c.origin = path;
            if ((rc = c.rc) < 0) goto fail;
        } else if (!(d->set[d->nset++] = strdup(a))) {
            goto nomem;
        }
    }
    // A --set of a key the sweep varies would be overwritten by every run's
    // value: say so rather than drop it.
    for (int i = 0; i < d->nset; i++) {
        const char* a = d->set[i];
        const char* eq = strchr(a, '=');
        size_t kl = eq ? (size_t)(eq - a) : strlen(a);
        while (kl > 0 && isspace((unsigned char)a[kl - 1])) kl--;
        for (int k = 0; k < d->nkey; k++)
            if (strlen(d->key[k].name) == kl && strncmp(d->key[k].name, a, kl) == 0) {
                snprintf(err, errlen, "--set %s: %s is varied by the sweep (%s: [sweep] %s = %s); change its"
                         " values with --set sweep.%s=SPEC", a, d->key[k].name, path, d->key[k].name,
                         d->key[k].spec, d->key[k].name);
                rc = PD_ERR_INPUT;
                goto fail;
            }
    }
    if (d->nkey == 0) {
        snprintf(err, errlen, "%s: [sweep] names no key to vary (section.key = START:STOP:COUNT, ...)", path);
        rc = PD_ERR_INPUT;
        goto fail;
    }
    d->mode = strcmp(c.mode, "zip") == 0 ? PD_SWEEP_ZIP : PD_SWEEP_GRID;
    if (d->random) {
        if (c.mode[0]) {
            snprintf(err, errlen, "%s: [sweep] random = %ld cannot be combined with mode = %s", path,
                     d->random, c.mode);
            rc = PD_ERR_INPUT;
            goto fail;
        }
        d->mode = PD_SWEEP_RANDOM;
    }
    d->keep = !strcmp(c.keep, "data") ? PD_KEEP_DATA : !strcmp(c.keep, "all") ? PD_KEEP_ALL : PD_KEEP_SUMMARY;
    d->stop_at_flip = strcmp(c.stop_at, "first_flip") == 0;
    if (d->mode == PD_SWEEP_RANDOM) {
        d->count = d->random;
    } else if (d->mode == PD_SWEEP_ZIP) {
        d->count = d->key[0].n;
        for (int k = 1; k < d->nkey; k++)
            if (d->key[k].n != d->count) {
                snprintf(err, errlen, "%s: [sweep] mode = zip needs lists of one length: %s has %d values,"
                         " %s has %d", path, d->key[0].name, d->key[0].n, d->key[k].name, d->key[k].n);
                rc = PD_ERR_INPUT;
                goto fail;
            }
    } else {
        double n = 1;
        for (int k = 0; k < d->nkey; k++) n *= d->key[k].n;
        if (n > PD_SWEEP_MAX_RUNS) {
            snprintf(err, errlen, "%s: [sweep] the grid has %.0f runs, beyond the limit of %ld", path, n,
                     PD_SWEEP_MAX_RUNS);
            rc = PD_ERR_INPUT;
            goto fail;
        }
        d->count = (long)n;
    }
    uint64_t h = fnv(1469598103934665603ull, d->ini, d->ini_len);
    for (int i = 0; i < nset; i++) h = fnv(fnv(h, set[i], strlen(set[i])), "\n", 1);
    d->hash = h;
    return 0;
nomem:
    snprintf(err, errlen, "out of memory");
    rc = PD_ERR_NOMEM;
fail:
    pd_sweep_def_free(d);
    return rc;
}

int pd_sweep_def_load(pd_sweep_def* d, const char* path, int nset, const char* const* set,
                      char* err, size_t errlen)
{
    memset(d, 0, sizeof *d);
    FILE* fp = fopen(path, "rb");
    if (!fp) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return PD_ERR_INPUT;
    }
    char* buf = malloc(PD_MAX_INI_BYTES + 1);
    size_t n = buf ? fread(buf, 1, PD_MAX_INI_BYTES + 1, fp) : 0;
    int bad = ferror(fp);
    fclose(fp);
    if (!buf) {
        snprintf(err, errlen, "out of memory");
        return PD_ERR_NOMEM;
    }
    if (bad || n > PD_MAX_INI_BYTES) {
        snprintf(err, errlen, "%s: %s", path, bad ? "read error" : "longer than the limit for a scenario");
        free(buf);
        return PD_ERR_INPUT;
    }
    int rc = pd_sweep_def_parse(d, path, buf, n, nset, set, err, errlen);
    free(buf);
    return rc;
}

/* splitmix64: a fixed, portable stream for the random draws. */
static uint64_t mix(uint64_t x)
{
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

static double uniform(const pd_sweep_def* d, long i, int k)
{
    uint64_t x = mix(mix(mix(d->seed) ^ (uint64_t)i) ^ (uint64_t)k);
    return (double)(x >> 11) * 0x1.0p-53;
}

int pd_sweep_value_index(const pd_sweep_def* d, long i, int k)
{
    if (d->mode == PD_SWEEP_ZIP) return (int)i;
    if (d->mode == PD_SWEEP_RANDOM) {
        if (d->key[k].kind != PD_SPEC_LIST) return -1;
        int j = (int)(uniform(d, i, k) * d->key[k].n);
        return j < d->key[k].n ? j : d->key[k].n - 1;
    }
    // Grid: the first key varies slowest.
    for (int q = d->nkey - 1; q > k; q--) i /= d->key[q].n;
    return (int)(i % d->key[k].n);
}

const char* pd_sweep_value_text(const pd_sweep_def* d, long i, int k, char* buf, size_t size)
{
    const pd_sweep_key* key = &d->key[k];
    int j = pd_sweep_value_index(d, i, k);
    if (j >= 0) return pd_sweep_key_text(key, j, buf, size);
    double u = uniform(d, i, k), v = key->lo + (key->hi - key->lo) * u;
    if (key->kind == PD_SPEC_LOG) v = pow(10, v);
    shortest(v, buf, size);
    return buf;
}

static int set_kv(pd_scenario* sc, const char* name, const char* value, char* err, size_t errlen)
{
    char a[1024];
    if ((size_t)snprintf(a, sizeof a, "%s=%s", name, value) >= sizeof a) {
        snprintf(err, errlen, "%s = %.40s...: value too long", name, value);
        return PD_ERR_INPUT;
    }
    return pd_scenario_set(sc, a, err, errlen);
}

int pd_sweep_scenario(const pd_sweep_def* d, long i, const char* outdir, pd_scenario* sc,
                      char* err, size_t errlen)
{
    int rc = pd_scenario_default(sc);
    if (rc < 0) {
        snprintf(err, errlen, "out of memory");
        return rc;
    }
    pd_scenario_ignore_section(sc, "sweep");
    rc = pd_scenario_load_buffer(sc, d->ini, d->ini_len, d->path, err, errlen);
    for (int s = 0; rc == 0 && s < d->nset; s++) rc = pd_scenario_set(sc, d->set[s], err, errlen);
    char buf[64];
    for (int k = 0; rc == 0 && i >= 0 && k < d->nkey; k++)
        rc = set_kv(sc, d->key[k].name, pd_sweep_value_text(d, i, k, buf, sizeof buf), err, errlen);
    if (rc == 0 && outdir) rc = set_kv(sc, "output.dir", outdir, err, errlen);
    if (rc == 0) rc = pd_scenario_finish(sc, err, errlen);
    return rc;
}

static void human(char* buf, size_t size, double b)
{
    static const char* const u[] = { "B", "KiB", "MiB", "GiB", "TiB", "PiB" };
    int i = 0;
    while (b >= 1024 && i < 5) {
        b /= 1024;
        i++;
    }
    snprintf(buf, size, "%.3g %s", b, u[i]);
}

double pd_sweep_row_bytes(const pd_sweep_def* d)
{
    // run index, each value (as the runs get it: ~20 characters), the
    // success flag and a short message, the numbers (%.12g, ~12 each, some empty).
    return 16 + 20.0 * d->nkey + 6 + 32 + 12.0 * (7 + 2 * d->max_links);
}

double pd_sweep_book_bytes(const pd_sweep_def* d, long rows)
{
    // The finished-run marks (a byte a run), and for the table the journal
    // text, a pointer and a length per row, and the table itself.
    return (double)d->count + (double)rows * (2 * pd_sweep_row_bytes(d) + 2 * sizeof(void*));
}

/* The key whose count to lower: the one with the most values. */
static const char* biggest_key(const pd_sweep_def* d, char* buf, size_t size)
{
    if (d->mode == PD_SWEEP_RANDOM) {
        snprintf(buf, size, "[sweep] random = %ld", d->random);
        return buf;
    }
    int b = 0;
    for (int k = 1; k < d->nkey; k++)
        if (d->key[k].n > d->key[b].n) b = k;
    snprintf(buf, size, "[sweep] %s = %s (%d values)", d->key[b].name, d->key[b].spec, d->key[b].n);
    return buf;
}

int pd_sweep_budget(const pd_sweep_def* d, long rows, double per_run, char* err, size_t errlen)
{
    double book = pd_sweep_book_bytes(d, rows);
    if (book + per_run <= d->budget) return 0;
    char b[32], t[32], r[32], bud[32], key[400];
    human(b, sizeof b, book);
    human(t, sizeof t, book + per_run);
    human(r, sizeof r, per_run);
    human(bud, sizeof bud, d->budget);
    snprintf(err, errlen, "%s: the sweep has %ld runs: its table would hold about %s (%ld rows of about %.0f"
             " bytes, twice, while it is assembled) and a run %s, %s in all, above [output] max_memory (%s);"
             " lower the count of %s, split it with --shard K/N, or raise [output] max_memory",
             d->path, d->count, b, rows, pd_sweep_row_bytes(d), r, t, bud, biggest_key(d, key, sizeof key));
    return PD_ERR_INPUT;
}

int pd_sweep_base(pd_sweep_def* d, char* err, size_t errlen)
{
    pd_scenario sc;
    char msg[1024];
    int rc = pd_sweep_scenario(d, -1, NULL, &sc, msg, sizeof msg);
    if (rc == 0) {
        d->formats = sc.output.formats;
        d->fig_width = sc.figures.width;
        d->dpi = sc.figures.dpi;
        d->max_links = sc.model.links;
        d->budget = sc.output.max_memory > 0 ? sc.output.max_memory : pd_preflight_auto_budget(NULL);
        pd_preflight_need need;
        pd_preflight_estimate(&sc, d->keep == PD_KEEP_ALL, d->keep == PD_KEEP_ALL, &need);
        d->run_bytes = need.total;
    }
    pd_scenario_free(&sc);
    if (rc < 0) {
        snprintf(err, errlen, "%s", msg);
        return rc;
    }
    // The table's per-link columns: from the values of links itself, so
    // every shard agrees without building the others' runs.
    for (int k = 0; k < d->nkey; k++) {
        const pd_sweep_key* key = &d->key[k];
        if (strcmp(key->name, "model.links") != 0) continue;
        double top = key->kind == PD_SPEC_LIST || d->mode != PD_SWEEP_RANDOM ? -1 : fmax(key->lo, key->hi);
        if (key->kind == PD_SPEC_LIST) {
            for (int j = 0; j < key->n; j++)
                if (isfinite(key->num[j])) top = fmax(top, key->num[j]);
        } else {
            top = fmax(top, fmax(pd_sweep_key_num(key, 0), pd_sweep_key_num(key, key->n - 1)));
        }
        if (top > d->max_links) d->max_links = top < PD_MAX_LINKS ? (int)top : PD_MAX_LINKS;
    }
    return 0;
}

int pd_sweep_check(pd_sweep_def* d, int shard, int nshard, const volatile sig_atomic_t* cancel, char* err,
                   size_t errlen)
{
    pd_scenario sc;
    char msg[1024];
    int rc = pd_sweep_base(d, err, errlen);
    if (rc < 0) return rc;
    // Estimate first: what the table will hold, against the budget, before
    // 10^8 scenarios are built.
    long rows = nshard > 0 ? (d->count - shard + nshard - 1) / nshard : d->count;
    if ((rc = pd_sweep_budget(d, rows, d->run_bytes, err, errlen)) < 0) return rc;
    for (long i = nshard > 0 ? shard : 0; i < d->count; i += nshard > 0 ? nshard : 1) {
        if (cancel && *cancel) {
            snprintf(err, errlen, "interrupted while checking the runs (at run %ld of %ld)", i, d->count);
            return PD_ERR_INTERRUPTED;
        }
        rc = pd_sweep_scenario(d, i, NULL, &sc, msg, sizeof msg);
        // the run's memory budget too: refused here, before anything is written
        if (rc == 0)
            rc = pd_preflight_memory(&sc, d->keep == PD_KEEP_ALL, d->keep == PD_KEEP_ALL, msg, sizeof msg);
        if (rc == 0) {
            pd_preflight_need need;
            pd_preflight_estimate(&sc, d->keep == PD_KEEP_ALL, d->keep == PD_KEEP_ALL, &need);
            if (need.total > d->run_bytes) d->run_bytes = need.total;
        }
        pd_scenario_free(&sc);
        if (rc < 0) {
            char vals[512] = "";
            size_t o = 0;
            char buf[64];
            for (int k = 0; k < d->nkey && o < sizeof vals; k++)
                o += (size_t)snprintf(vals + o, sizeof vals - o, "%s%s = %s", k ? ", " : "", d->key[k].name,
                                      pd_sweep_value_text(d, i, k, buf, sizeof buf));
            snprintf(err, errlen, "%s: [sweep] run %ld (%s): %s", d->path, i, vals, msg);
            return rc;
        }
    }
    if ((rc = pd_sweep_budget(d, rows, d->run_bytes, err, errlen)) < 0) return rc;
    return 0;
}

int pd_sweep_jobs_fit(const pd_sweep_def* d, long rows, int jobs)
{
    double room = d->budget - pd_sweep_book_bytes(d, rows);
    double fit = d->run_bytes > 0 ? floor(room / d->run_bytes) : jobs;
    if (fit < 1) fit = 1;
    return fit < jobs ? (int)fit : jobs;
}
