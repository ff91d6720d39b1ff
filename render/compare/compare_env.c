/* compare_env.c — environment fingerprints, their differences, --only,
 * accepting commands and GitHub annotations (compare_env.h). */
#include "compare/compare_env.h"
#include "compare/compare_priv.h"
#include "io/afile.h"

#include <errno.h>
#include <fnmatch.h>
#include <json-c/json.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- reading ----------------------------------------------------------- */

void pdc_env_free(pdc_env* e)
{
    for (int i = 0; i < e->n; i++) {
        free(e->key[i]);
        free(e->value[i]);
    }
    free(e->key);
    free(e->value);
    free(e->source);
    memset(e, 0, sizeof *e);
}

/* One line each, in every report: control characters become spaces. */
static void one_line(char* s)
{
    for (; *s; s++)
        if ((unsigned char)*s < 0x20) *s = ' ';
}

/* Adds k = v; a key seen before (after one_line) takes the later value, as
 * JSON's duplicate keys do, so the keys stay unique. */
static int env_push(pdc_env* e, const char* k, const char* v)
{
    char* kk = strdup(k);
    char* vv = strdup(v);
    if (!kk || !vv) goto nomem;
    one_line(kk);
    one_line(vv);
    for (int i = 0; i < e->n; i++)
        if (strcmp(e->key[i], kk) == 0) {
            free(kk);
            free(e->value[i]);
            e->value[i] = vv;
            return 0;
        }
    char** nk = realloc(e->key, sizeof(char*) * (size_t)(e->n + 1));
    if (!nk) goto nomem;
    e->key = nk;
    char** nv = realloc(e->value, sizeof(char*) * (size_t)(e->n + 1));
    if (!nv) goto nomem;
    e->value = nv;
    e->key[e->n] = kk;
    e->value[e->n] = vv;
    e->n++;
    return 0;
nomem:
    free(kk);
    free(vv);
    return -ENOMEM;
}

static int is_dir(const char* path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int file_exists(const char* path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* The JSON document in buf (n bytes) named name, bounded in depth. */
static int parse_json(const char* buf, size_t n, const char* name, json_object** out, char* err,
                      size_t errlen)
{
    *out = NULL;
    if (n > PDC_ENV_MAX_BYTES) {
        snprintf(err, errlen, "%s: %zu bytes, over the limit of %d for an environment file", name, n,
                 PDC_ENV_MAX_BYTES);
        return -EFBIG;
    }
    // summary.json nests a few levels (scenario sections); 16 is plenty.
    json_tokener* tok = json_tokener_new_ex(16);
    if (!tok) {
        snprintf(err, errlen, "%s: out of memory", name);
        return -ENOMEM;
    }
    json_object* o = json_tokener_parse_ex(tok, buf, (int)n);
    enum json_tokener_error je = json_tokener_get_error(tok);
    const char* why = je == json_tokener_continue ? "unexpected end of data"
                    : je != json_tokener_success ? json_tokener_error_desc(je) : NULL;
    if (o && !why) {
        // only white space may follow the document
        for (size_t i = json_tokener_get_parse_end(tok); i < n && !why; i++)
            if (!strchr(" \t\r\n", buf[i]) || !buf[i]) why = "data after the document";
    }
    json_tokener_free(tok);
    if (!o || why) {
        if (o) json_object_put(o);
        snprintf(err, errlen, "%s: not valid JSON (%s)", name, why ? why : "empty");
        return -EINVAL;
    }
    *out = o;
    return 0;
}

/* The JSON document in path, bounded in size and depth. */
static int read_json(const char* path, json_object** out, char* err, size_t errlen)
{
    *out = NULL;
    struct stat st;
    if (stat(path, &st) != 0) {
        int e = errno;
        snprintf(err, errlen, "%s: %s", path, strerror(e));
        return -e;
    }
    if (!S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: not a regular file", path);
        return -EINVAL;
    }
    if (st.st_size > PDC_ENV_MAX_BYTES) {
        snprintf(err, errlen, "%s: %lld bytes, over the limit of %d for an environment file", path,
                 (long long)st.st_size, PDC_ENV_MAX_BYTES);
        return -EFBIG;
    }
    FILE* f = fopen(path, "rb");
    if (!f) {
        int e = errno;
        snprintf(err, errlen, "%s: %s", path, strerror(e));
        return -e;
    }
    size_t n = (size_t)st.st_size;
    char* buf = malloc(n + 1);
    size_t got = buf ? fread(buf, 1, n, f) : 0;
    fclose(f);
    if (!buf) {
        snprintf(err, errlen, "%s: out of memory", path);
        return -ENOMEM;
    }
    buf[got] = 0;
    int r = parse_json(buf, got, path, out, err, errlen);
    free(buf);
    return r;
}

/* The fingerprint in the document o, read from file (for messages). */
static int env_from_json(json_object* o, const char* file, pdc_env* e, char* err, size_t errlen);

static int env_from_json(json_object* o, const char* file, pdc_env* e, char* err, size_t errlen)
{
    int r = 0;
    json_object* env = NULL;
    if (!json_object_is_type(o, json_type_object)) {
        snprintf(err, errlen, "%s: not a JSON object", file);
        r = -EINVAL;
        goto done;
    }
    if (json_object_object_get_ex(o, "environment", &env)) {
        if (!json_object_is_type(env, json_type_object)) {
            snprintf(err, errlen, "%s: key \"environment\" is not an object", file);
            r = -EINVAL;
            goto done;
        }
    } else if (json_object_object_get_ex(o, "software", NULL) || json_object_object_get_ex(o, "scenario", NULL)) {
        // A summary.json written before runs recorded their stack.
        snprintf(err, errlen, "%s: no \"environment\" key (written by a pendulum that did not record it)", file);
        r = -ENOENT;
        goto done;
    } else {
        env = o;   // a flat fingerprint
    }
    json_object_object_foreach(env, k, v) {
        if (e->n >= PDC_ENV_MAX_KEYS) {
            snprintf(err, errlen, "%s: more than %d components", file, PDC_ENV_MAX_KEYS);
            r = -EFBIG;
            goto done;
        }
        if (!json_object_is_type(v, json_type_string) && !json_object_is_type(v, json_type_int)
            && !json_object_is_type(v, json_type_double) && !json_object_is_type(v, json_type_null)) {
            char kk[201];
            snprintf(kk, sizeof kk, "%s", k);
            for (char* p = kk; *p; p++)
                if ((unsigned char)*p < 0x20) *p = ' ';
            snprintf(err, errlen, "%s: key \"environment\".\"%s\": expected a version string, found %s",
                     file, kk, json_type_to_name(json_object_get_type(v)));
            r = -EINVAL;
            goto done;
        }
        const char* s = json_object_is_type(v, json_type_null) ? "" : json_object_get_string(v);
        if ((r = env_push(e, k, s ? s : "")) < 0) {
            snprintf(err, errlen, "out of memory");
            goto done;
        }
    }
done:
    return r;
}

int pdc_env_parse(const char* buf, size_t n, const char* name, pdc_env* e, char* err, size_t errlen)
{
    memset(e, 0, sizeof *e);
    json_object* o = NULL;
    int r = parse_json(buf, n, name, &o, err, errlen);
    if (r == 0) r = env_from_json(o, name, e, err, errlen);
    if (r == 0 && !(e->source = strdup(name))) {
        snprintf(err, errlen, "out of memory");
        r = -ENOMEM;
    }
    if (o) json_object_put(o);
    if (r < 0) pdc_env_free(e);
    return r;
}

int pdc_env_load(const char* path, pdc_env* e, char* err, size_t errlen)
{
    memset(e, 0, sizeof *e);
    char* file = NULL;
    if (is_dir(path)) {
        char* a = pdc_path_join(path, PDC_ENV_FILE);
        char* b = pdc_path_join(path, "summary.json");
        if (!a || !b) {
            free(a);
            free(b);
            snprintf(err, errlen, "out of memory");
            return -ENOMEM;
        }
        if (file_exists(a)) file = a, free(b);
        else if (file_exists(b)) file = b, free(a);
        else {
            snprintf(err, errlen, "%s: no %s and no summary.json: no environment recorded", path, PDC_ENV_FILE);
            free(a);
            free(b);
            return -ENOENT;
        }
    } else if (!(file = strdup(path))) {
        snprintf(err, errlen, "out of memory");
        return -ENOMEM;
    }
    json_object* o = NULL;
    int r = read_json(file, &o, err, errlen);
    if (r < 0) goto done;
    if ((r = env_from_json(o, file, e, err, errlen)) < 0) goto done;
    e->source = file;
    file = NULL;
done:
    if (o) json_object_put(o);
    free(file);
    if (r < 0) pdc_env_free(e);
    return r;
}

/* ---- differences ------------------------------------------------------- */

static const char* env_get(const pdc_env* e, const char* k)
{
    for (int i = 0; i < e->n; i++)
        if (strcmp(e->key[i], k) == 0) return e->value[i];
    return NULL;
}

void pdc_env_changes_free(pdc_env_change* ch, int n)
{
    for (int i = 0; i < n; i++) {
        free(ch[i].component);
        free(ch[i].expected);
        free(ch[i].actual);
    }
    free(ch);
}

static int add_change(pdc_env_change** ch, int* n, const char* k, const char* a, const char* b)
{
    pdc_env_change* v = realloc(*ch, sizeof **ch * (size_t)(*n + 1));
    if (!v) return -ENOMEM;
    *ch = v;
    pdc_env_change* c = &v[*n];
    c->component = strdup(k);
    c->expected = a ? strdup(a) : NULL;
    c->actual = b ? strdup(b) : NULL;
    (*n)++;
    if (!c->component || (a && !c->expected) || (b && !c->actual)) return -ENOMEM;
    return 0;
}

int pdc_env_diff(const pdc_env* a, const pdc_env* b, pdc_env_change** ch, int* n)
{
    *ch = NULL;
    *n = 0;
    int r = 0;
    for (int i = 0; r == 0 && i < a->n; i++) {
        const char* v = env_get(b, a->key[i]);
        if (!v || strcmp(v, a->value[i]) != 0) r = add_change(ch, n, a->key[i], a->value[i], v);
    }
    for (int i = 0; r == 0 && i < b->n; i++)
        if (!env_get(a, b->key[i])) r = add_change(ch, n, b->key[i], NULL, b->value[i]);
    if (r < 0) {
        pdc_env_changes_free(*ch, *n);
        *ch = NULL;
        *n = 0;
    }
    return r;
}

char* pdc_env_changes_text(const pdc_env_change* ch, int n)
{
    if (n <= 0) return NULL;
    size_t len = 1;
    for (int i = 0; i < n; i++)
        len += strlen(ch[i].component) + (ch[i].expected ? strlen(ch[i].expected) : 8)
               + (ch[i].actual ? strlen(ch[i].actual) : 8) + 10;
    char* s = malloc(len);
    if (!s) return NULL;
    size_t k = 0;
    for (int i = 0; i < n; i++)
        k += (size_t)snprintf(s + k, len - k, "%s%s %s -> %s", i ? ", " : "", ch[i].component,
                              ch[i].expected ? ch[i].expected : "(absent)",
                              ch[i].actual ? ch[i].actual : "(absent)");
    return s;
}

int pdc_env_write(const pdc_env* e, const char* path, char* err, size_t errlen)
{
    json_object* o = json_object_new_object();
    json_object* env = json_object_new_object();
    if (!o || !env) {
        json_object_put(o);
        json_object_put(env);
        snprintf(err, errlen, "out of memory");
        return -ENOMEM;
    }
    for (int i = 0; i < e->n; i++) {
        char* c = pdc_utf8_clean(e->value[i]);
        json_object_object_add(env, e->key[i], json_object_new_string(c ? c : ""));
        free(c);
    }
    json_object_object_add(o, "environment", env);
    char* src = e->source ? pdc_utf8_clean(e->source) : NULL;
    json_object_object_add(o, "from", src ? json_object_new_string(src) : NULL);
    free(src);
    const char* txt = json_object_to_json_string_ext(o, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE);
    pdr_afile af;
    int r = pdr_afile_open(&af, path);
    if (r < 0) {
        snprintf(err, errlen, "%s: cannot create: %s", path, strerror(-r));
    } else {
        fputs(txt, af.fp);
        fputc('\n', af.fp);
        r = pdr_afile_commit(&af);
        if (r < 0) snprintf(err, errlen, "%s: write failed: %s", path, strerror(-r));
    }
    json_object_put(o);
    return r;
}

/* ---- the comparison's hooks -------------------------------------------- */

void pdc_env_result_free(pdc_result* res)
{
    pdc_env_changes_free(res->env_change, res->nenv_change);
    res->env_change = NULL;
    res->nenv_change = 0;
    free(res->env_expected);
    free(res->env_actual);
    free(res->env_stored);
    res->env_expected = res->env_actual = res->env_stored = NULL;
}

int pdc_env_attach(const pdc_settings* s, pdc_result* res, char* err, size_t errlen)
{
    (void)s;
    if (!res->directories || !res->expected || !res->actual) return 0;
    pdc_env a, b;
    char msg[512];
    // A side without a fingerprint (or an unreadable one) only means
    // there is nothing to say about the environment: the verdicts stand.
    char* fe = pdc_path_join(res->expected, PDC_ENV_FILE);
    if (!fe) goto nomem;
    int ra = file_exists(fe) ? pdc_env_load(fe, &a, msg, sizeof msg) : -ENOENT;
    free(fe);
    if (ra < 0) return 0;
    int rb = pdc_env_load(res->actual, &b, msg, sizeof msg);
    if (rb < 0) {
        pdc_env_free(&a);
        return 0;
    }
    res->env_expected = strdup(a.source);
    res->env_actual = strdup(b.source);
    int r = pdc_env_diff(&a, &b, &res->env_change, &res->nenv_change);
    pdc_env_free(&a);
    pdc_env_free(&b);
    if (r < 0 || !res->env_expected || !res->env_actual) goto nomem;
    return 0;
nomem:
    snprintf(err, errlen, "out of memory");
    return -ENOMEM;
}

int pdc_env_store(const pdc_settings* s, pdc_result* res, char* err, size_t errlen)
{
    if (!res->directories || !res->actual) return 0;
    const char* root = s->generate_dir ? s->generate_dir : s->update ? res->expected : NULL;
    if (!root) return 0;
    char* dst = pdc_path_join(root, PDC_ENV_FILE);
    if (!dst) goto nomem;
    int exists = file_exists(dst);
    // --update replaces the fingerprint when it accepted something (or there
    // was none); --only accepts single changes and leaves it alone, since
    // the other baselines still come from the recorded stack.
    int write = s->generate_dir ? 1 : !exists || (res->nupdated > 0 && s->nonly == 0);
    if (!write) {
        free(dst);
        return 0;
    }
    pdc_env e;
    char msg[512];
    if (pdc_env_load(res->actual, &e, msg, sizeof msg) < 0) {
        free(dst);
        return 0;   // ACTUAL recorded no environment: nothing to store
    }
    int r = pdc_check_inside(s->generate_dir ? "--generate" : "--update", root, dst, err, errlen);
    if (r == 0) r = pdc_env_write(&e, dst, err, errlen);
    pdc_env_free(&e);
    if (r == 0) {
        free(res->env_stored);
        res->env_stored = dst;
        dst = NULL;
    }
    free(dst);
    return r;
nomem:
    snprintf(err, errlen, "out of memory");
    return -ENOMEM;
}

/* ---- accepting one change ---------------------------------------------- */

/* The pair's file: "x.pdf#page=2" -> "x.pdf" (malloc'd). */
static char* pair_file(const pdc_pair* p)
{
    char* n = strdup(p->name);
    if (n && p->page > 0) {
        char* h = strrchr(n, '#');
        if (h) *h = 0;
    }
    return n;
}

int pdc_only_match(const pdc_settings* s, const pdc_pair* p)
{
    if (s->nonly <= 0) return 1;
    char* f = pair_file(p);
    int hit = 0;
    for (int i = 0; !hit && i < s->nonly; i++)
        hit = fnmatch(s->only[i], p->name, 0) == 0 || (f && fnmatch(s->only[i], f, 0) == 0);
    free(f);
    return hit;
}

char* pdc_shell_quote(const char* s)
{
    int safe = s[0] != 0;
    for (const char* q = s; *q && safe; q++)
        safe = strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%", *q) != NULL;
    if (safe) return strdup(s);
    size_t n = 3;
    for (const char* q = s; *q; q++) n += *q == '\'' ? 4 : 1;
    char* out = malloc(n);
    if (!out) return NULL;
    char* w = out;
    *w++ = '\'';
    for (const char* q = s; *q; q++) {
        if (*q == '\'') {
            memcpy(w, "'\\''", 4);
            w += 4;
        } else {
            *w++ = *q;
        }
    }
    *w++ = '\'';
    *w = 0;
    return out;
}

/* name with fnmatch's special characters escaped: the glob matches it alone. */
static char* glob_literal(const char* name)
{
    char* out = malloc(2 * strlen(name) + 1);
    if (!out) return NULL;
    char* w = out;
    for (const char* q = name; *q; q++) {
        if (strchr("*?[]\\", *q)) *w++ = '\\';
        *w++ = *q;
    }
    *w = 0;
    return out;
}

char* pdc_accept_command(const pdc_settings* s, const pdc_pair* p)
{
    if (!s->accept_argv || s->accept_argc <= 0) return NULL;
    char* file = pair_file(p);
    char* glob = file ? glob_literal(file) : NULL;
    free(file);
    if (!glob) return NULL;
    size_t cap = 64, len = 0;
    char* out = malloc(cap);
    int ok = out != NULL;
    for (int i = 0; ok && i < s->accept_argc + 3; i++) {
        const char* w = i < s->accept_argc ? s->accept_argv[i]
                      : i == s->accept_argc ? "--update" : i == s->accept_argc + 1 ? "--only" : glob;
        char* q = pdc_shell_quote(w);
        if (!q) {
            ok = 0;
            break;
        }
        size_t need = len + strlen(q) + 2;
        if (need > cap) {
            while (cap < need) cap *= 2;
            char* nb = realloc(out, cap);
            if (!nb) {
                free(q);
                ok = 0;
                break;
            }
            out = nb;
        }
        len += (size_t)snprintf(out + len, cap - len, "%s%s", len ? " " : "", q);
        free(q);
    }
    free(glob);
    if (!ok) {
        free(out);
        return NULL;
    }
    return out;
}

int pdc_pair_fails(const pdc_result* res, const pdc_pair* p)
{
    if (p->updated) return 0;
    return p->status == PDC_DIFFER || p->status == PDC_MISSING || p->status == PDC_ERROR
           || (p->status == PDC_NEW && res->strict);
}

/* ---- GitHub annotations ------------------------------------------------- */

char* pdc_github_escape(const char* s, int prop)
{
    char* out = malloc(3 * strlen(s) + 1);
    if (!out) return NULL;
    char* w = out;
    for (const char* q = s; *q; q++) {
        const char* e = *q == '%' ? "%25" : *q == '\r' ? "%0D" : *q == '\n' ? "%0A"
                      : prop && *q == ':' ? "%3A" : prop && *q == ',' ? "%2C" : NULL;
        if (e) {
            memcpy(w, e, 3);
            w += 3;
        } else {
            *w++ = *q;
        }
    }
    *w = 0;
    return out;
}

typedef struct sbuf {
    char*  s;
    size_t len, cap;
    int    oom;
} sbuf;

static void sb_add(sbuf* b, const char* t)
{
    if (b->oom || !t) return;
    size_t n = strlen(t);
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->len + n + 1) cap *= 2;
        char* ns = realloc(b->s, cap);
        if (!ns) {
            b->oom = 1;
            return;
        }
        b->s = ns;
        b->cap = cap;
    }
    memcpy(b->s + b->len, t, n + 1);
    b->len += n;
}

static void sb_own(sbuf* b, char* t)
{
    if (!t) b->oom = 1;
    sb_add(b, t);
    free(t);
}

char* pdc_github_annotations(const pdc_result* res, const pdc_settings* s)
{
    sbuf b = { 0 };
    sb_add(&b, "");
    char* env = pdc_env_changes_text(res->env_change, res->nenv_change);
    for (int i = 0; i < res->npair; i++) {
        const pdc_pair* p = &res->pair[i];
        if (!pdc_pair_fails(res, p)) continue;
        const char* file = p->expected && p->expected[0] ? p->expected : p->actual;
        char title[600], met[200] = "";
        snprintf(title, sizeof title, "pendulum compare: %s %s", pdc_status_name(p->status), p->name);
        if (p->has_metrics)
            snprintf(met, sizeof met, "; rms %.6g, max channel difference %d, %ld differing pixels",
                     p->m.rms, p->m.max_diff, p->m.diff_pixels);
        sb_add(&b, "::error file=");
        sb_own(&b, pdc_github_escape(file ? file : p->name, 1));
        sb_add(&b, ",title=");
        sb_own(&b, pdc_github_escape(title, 1));
        sb_add(&b, "::");
        sb_own(&b, pdc_github_escape(p->message, 0));
        sb_own(&b, pdc_github_escape(met, 0));
        if (env) {
            sb_add(&b, "; environment changed: ");
            sb_own(&b, pdc_github_escape(env, 0));
        }
        char* cmd = pdc_accept_command(s, p);
        if (cmd) {
            sb_add(&b, "%0Aaccept with: ");
            sb_own(&b, pdc_github_escape(cmd, 0));
            free(cmd);
        }
        sb_add(&b, "\n");
    }
    free(env);
    if (b.oom) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

/* ---- the reports' parts ------------------------------------------------- */

static json_object* jstr(const char* s)
{
    if (!s) return NULL;
    char* c = pdc_utf8_clean(s);
    json_object* o = c ? json_object_new_string(c) : NULL;
    free(c);
    return o;
}

void pdc_env_json_add(struct json_object* o, const pdc_result* res, const pdc_settings* s)
{
    json_object* env = json_object_new_object();
    json_object_object_add(env, "expected", jstr(res->env_expected));
    json_object_object_add(env, "actual", jstr(res->env_actual));
    json_object* ch = json_object_new_array();
    for (int i = 0; i < res->nenv_change; i++) {
        const pdc_env_change* c = &res->env_change[i];
        json_object* co = json_object_new_object();
        json_object_object_add(co, "component", jstr(c->component));
        json_object_object_add(co, "expected", jstr(c->expected));
        json_object_object_add(co, "actual", jstr(c->actual));
        json_object_array_add(ch, co);
    }
    json_object_object_add(env, "changed", ch);
    char* txt = pdc_result_exit_code(res) ? pdc_env_changes_text(res->env_change, res->nenv_change) : NULL;
    // The words every report uses, present when a pair fails and the stacks differ.
    json_object_object_add(env, "changed_text", jstr(txt));
    free(txt);
    json_object_object_add(env, "stored", jstr(res->env_stored));
    json_object_object_add(o, "environment", env);
    json_object* pairs = NULL;
    if (!json_object_object_get_ex(o, "pairs", &pairs)) return;
    for (int i = 0; i < res->npair && i < (int)json_object_array_length(pairs); i++) {
        if (!pdc_pair_fails(res, &res->pair[i])) continue;
        char* cmd = pdc_accept_command(s, &res->pair[i]);
        if (cmd) json_object_object_add(json_object_array_get_idx(pairs, (size_t)i), "accept_command", jstr(cmd));
        free(cmd);
    }
}

static void html_esc(FILE* f, const char* s)
{
    char* c = pdc_utf8_clean(s ? s : "");
    for (const char* q = c ? c : ""; *q; q++) {
        switch (*q) {
        case '&':  fputs("&amp;", f); break;
        case '<':  fputs("&lt;", f); break;
        case '>':  fputs("&gt;", f); break;
        case '"':  fputs("&quot;", f); break;
        case '\'': fputs("&#39;", f); break;
        default:   fputc(*q, f);
        }
    }
    free(c);
}

void pdc_env_html(FILE* f, const pdc_result* res)
{
    if (!res->env_expected || !res->env_actual) return;
    if (res->nenv_change == 0) {
        fputs("<p class=\"env\">environment: the same as the goldens' (<code>", f);
        html_esc(f, res->env_expected);
        fputs("</code>)</p>\n", f);
        return;
    }
    if (!pdc_result_exit_code(res)) return;
    fputs("<p class=\"env\"><b>environment changed</b> (<code>", f);
    html_esc(f, res->env_expected);
    fputs("</code> → <code>", f);
    html_esc(f, res->env_actual);
    fputs("</code>): <span id=\"env-changed\">", f);
    char* txt = pdc_env_changes_text(res->env_change, res->nenv_change);
    html_esc(f, txt ? txt : "out of memory");
    free(txt);
    fputs("</span></p>\n", f);
}

void pdc_accept_html(FILE* f, const pdc_settings* s, const pdc_result* res, const pdc_pair* p)
{
    if (!pdc_pair_fails(res, p) || p->status == PDC_ERROR) return;
    char* cmd = pdc_accept_command(s, p);
    if (!cmd) return;
    fputs("<p class=\"accept\">accept this change: <code class=\"accept\">", f);
    html_esc(f, cmd);
    fputs("</code></p>\n", f);
    free(cmd);
}
