/* compare_hash.c — hash libraries and baselines.
 *
 * A hash library is a JSON object mapping a relative path to the SHA-256
 * (nettle) of the file's decoded pixels: "pdc-rgba", width, height and depth
 * as 32-bit little-endian numbers, then the RGBA rows (16-bit channels
 * little-endian).  So re-encoding a PNG, or changing its metadata, keeps its
 * hash; grey and RGB files of the same picture hash alike.  This is
 * pytest-mpl's --mpl-hash-library idea on pixels instead of file bytes.
 *
 * Baselines: update copies the ACTUAL file of every new or failing pair
 * into EXPECTED; generate_dir receives every ACTUAL file of a pair. */
#include "io/afile.h"
#include "compare/compare_priv.h"
#include "compare/compare_env.h"

#include <ctype.h>
#include <errno.h>
#include <json-c/json.h>
#include <nettle/sha2.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct pdc_hashlib {
    json_object* o;   // name -> hex string
};

static int is_hex64(const char* s)
{
    if (!s || strlen(s) != 64) return 0;
    for (int i = 0; i < 64; i++)
        if (!((s[i] >= '0' && s[i] <= '9') || (s[i] >= 'a' && s[i] <= 'f'))) return 0;
    return 1;
}

int pdc_hashlib_read(const char* path, pdc_hashlib** lib, char* err, size_t errlen)
{
    *lib = NULL;
    FILE* f = fopen(path, "rb");
    if (!f) {
        int e = errno;
        snprintf(err, errlen, "--hashes %s: cannot open: %s", path, strerror(e));
        return -e;
    }
    json_tokener* tok = json_tokener_new();
    json_object* o = NULL;
    char buf[1 << 14];
    size_t n;
    enum json_tokener_error je = json_tokener_continue;
    long total = 0, line = 1, tail_line = 0;
    char tail[24] = "";
    while (tok && (n = fread(buf, 1, sizeof buf, f)) > 0) {
        total += (long)n;
        o = json_tokener_parse_ex(tok, buf, (int)n);
        je = json_tokener_get_error(tok);
        if (je != json_tokener_continue || total > (64L << 20)) break;
        for (size_t i = 0; i < n; i++) line += buf[i] == '\n';
    }
    if (o && je == json_tokener_success) {
        // Only blanks may follow the object: text after it is a file that
        // is not what it seems (two libraries pasted together, a stray edit).
        size_t off = json_tokener_get_parse_end(tok);
        for (size_t i = 0; i < off && i < n; i++) line += buf[i] == '\n';
        for (;;) {
            for (size_t i = off; i < n && !tail_line; i++) {
                if (buf[i] == '\n') line++;
                else if (!isspace((unsigned char)buf[i])) {
                    tail_line = line;
                    size_t k = 0;
                    while (i + k < n && k < sizeof tail - 1 && buf[i + k] != '\n' && buf[i + k] != '\r') k++;
                    memcpy(tail, buf + i, k);
                    tail[k] = 0;
                }
            }
            if (tail_line || total > (64L << 20) || (n = fread(buf, 1, sizeof buf, f)) == 0) break;
            total += (long)n;
            off = 0;
        }
    }
    fclose(f);
    if (tok) json_tokener_free(tok);
    if (tail_line) {
        json_object_put(o);
        snprintf(err, errlen, "--hashes %s:%ld: text after the JSON object: '%s'", path, tail_line, tail);
        return -EINVAL;
    }
    if (!o || je != json_tokener_success) {
        json_object_put(o);
        snprintf(err, errlen, "--hashes %s: not valid JSON%s%s", path, je != json_tokener_success ? ": " : "",
                 je != json_tokener_success ? json_tokener_error_desc(je) : "");
        return -EINVAL;
    }
    if (!json_object_is_type(o, json_type_object)) {
        json_object_put(o);
        snprintf(err, errlen, "--hashes %s: expected a JSON object of \"path\": \"sha256\"", path);
        return -EINVAL;
    }
    json_object_object_foreach(o, key, val) {
        if (!json_object_is_type(val, json_type_string) || !is_hex64(json_object_get_string(val))) {
            snprintf(err, errlen, "--hashes %s: \"%.200s\": expected 64 lowercase hex digits", path, key);
            json_object_put(o);
            return -EINVAL;
        }
    }
    *lib = malloc(sizeof **lib);
    if (!*lib) {
        json_object_put(o);
        return -ENOMEM;
    }
    (*lib)->o = o;
    return 0;
}

pdc_hashlib* pdc_hashlib_new(void)
{
    pdc_hashlib* lib = malloc(sizeof *lib);
    if (!lib) return NULL;
    lib->o = json_object_new_object();
    if (!lib->o) {
        free(lib);
        return NULL;
    }
    return lib;
}

const char* pdc_hashlib_get(const pdc_hashlib* lib, const char* name)
{
    json_object* v;
    return lib && json_object_object_get_ex(lib->o, name, &v) ? json_object_get_string(v) : NULL;
}

int pdc_hashlib_set(pdc_hashlib* lib, const char* name, const char* hex)
{
    json_object* v = json_object_new_string(hex);
    if (!v) return -ENOMEM;
    return json_object_object_add(lib->o, name, v) == 0 ? 0 : -ENOMEM;
}

int pdc_hashlib_names(const pdc_hashlib* lib, pdc_strlist* out)
{
    json_object_object_foreach(lib->o, key, val) {
        (void)val;
        if (pdc_strlist_push(out, key) < 0) return -ENOMEM;
    }
    pdc_strlist_sort(out);
    return 0;
}

int pdc_hashlib_write(const pdc_hashlib* lib, const char* path, char* err, size_t errlen)
{
    // Sorted keys: the same images give the same file.
    pdc_strlist names = { 0 };
    json_object* o = json_object_new_object();
    int r = o ? pdc_hashlib_names(lib, &names) : -ENOMEM;
    for (int i = 0; r == 0 && i < names.n; i++) {
        char* clean = pdc_utf8_clean(names.v[i]);
        json_object* v = json_object_new_string(pdc_hashlib_get(lib, names.v[i]));
        if (!clean || !v || json_object_object_add(o, clean, v) != 0) r = -ENOMEM;
        free(clean);
    }
    pdc_strlist_free(&names);
    const char* txt = r == 0 ? json_object_to_json_string_ext(o, JSON_C_TO_STRING_PRETTY
                                                                 | JSON_C_TO_STRING_SPACED
                                                                 | JSON_C_TO_STRING_NOSLASHESCAPE)
                             : NULL;
    if (r == 0 && !txt) r = -ENOMEM;
    if (r < 0) {
        snprintf(err, errlen, "out of memory");
        json_object_put(o);
        return r;
    }
    pdr_afile af;
    r = pdr_afile_open(&af, path);
    if (r < 0) {
        snprintf(err, errlen, "--write-hashes %s: cannot create: %s", path, strerror(-r));
        json_object_put(o);
        return r;
    }
    fputs(txt, af.fp);
    fputc('\n', af.fp);
    json_object_put(o);
    r = pdr_afile_commit(&af);
    if (r < 0) snprintf(err, errlen, "--write-hashes %s: write failed: %s", path, strerror(-r));
    return r;
}

void pdc_hashlib_free(pdc_hashlib* lib)
{
    if (!lib) return;
    json_object_put(lib->o);
    free(lib);
}

static void put32(uint8_t* b, uint32_t v)
{
    b[0] = (uint8_t)v, b[1] = (uint8_t)(v >> 8), b[2] = (uint8_t)(v >> 16), b[3] = (uint8_t)(v >> 24);
}

void pdc_image_hash(const pdr_image* img, char hex[65])
{
    struct sha256_ctx h;
    sha256_init(&h);
    int depth = img->depth == 16 ? 16 : 8;
    uint8_t head[8 + 12];
    memcpy(head, "pdc-rgba", 8);
    put32(head + 8, (uint32_t)img->width);
    put32(head + 12, (uint32_t)img->height);
    put32(head + 16, (uint32_t)depth);
    sha256_update(&h, sizeof head, head);
    size_t rowbytes = (size_t)img->width * (size_t)(depth / 2);
    uint8_t le[4096];
    for (int y = 0; y < img->height; y++) {
        const uint8_t* row = img->data + (size_t)y * (size_t)img->stride;
        if (depth == 8) {
            sha256_update(&h, rowbytes, row);
            continue;
        }
        // 16-bit channels in a fixed byte order, whatever the machine's.
        const uint16_t* v = (const uint16_t*)row;
        size_t nv = rowbytes / 2;
        for (size_t i = 0; i < nv;) {
            size_t k = 0;
            for (; i < nv && k + 2 <= sizeof le; i++, k += 2) {
                le[k] = (uint8_t)v[i];
                le[k + 1] = (uint8_t)(v[i] >> 8);
            }
            sha256_update(&h, k, le);
        }
    }
    uint8_t d[SHA256_DIGEST_SIZE];
    sha256_digest(&h, sizeof d, d);
    for (int i = 0; i < SHA256_DIGEST_SIZE; i++) snprintf(hex + 2 * i, 3, "%02x", d[i]);
}

/* ---- baselines --------------------------------------------------------- */

/* A pair's file name without a page suffix ("x.pdf#page=2" -> "x.pdf"). */
static char* file_of(const pdc_pair* p)
{
    char* n = strdup(p->name);
    if (n && p->page > 0) {
        char* h = strrchr(n, '#');
        if (h) *h = 0;
    }
    return n;
}

static int already_copied(const pdc_result* res, int upto, const pdc_pair* p)
{
    for (int i = 0; i < upto; i++)
        if ((res->pair[i].updated || res->pair[i].generated) && strcmp(res->pair[i].actual, p->actual) == 0) return 1;
    return 0;
}

/* One copy of update / generate, or with dry its check alone: a baseline
 * lands inside its root (EXPECTED, the generate directory), links resolved. */
static int place(int dry, const char* role, const char* root, const char* src, const char* dst,
                 char* msg, size_t len)
{
    if (dry) return root ? pdc_check_inside(role, root, dst, msg, len) : 0;
    return pdc_copy_file(src, dst, msg, len);
}

/* Copies (dry 0) or checks (dry 1) every file update / generate writes. */
static int update_pass(pdc_ctx* c, pdc_result* res, int dry)
{
    const pdc_settings* s = c->s;
    char msg[1024];
    for (int i = 0; i < res->npair; i++) {
        pdc_pair* p = &res->pair[i];
        if (!p->actual[0] || p->status == PDC_MISSING || p->status == PDC_ERROR) continue;
        if (!pdc_only_match(s, p)) continue;   // --only: the named pairs and nothing else
        int failing = p->status == PDC_DIFFER || p->status == PDC_NEW;
        if (!dry && already_copied(res, i, p)) {
            p->updated = failing && s->update;
            p->generated = s->generate_dir != NULL;
            continue;
        }
        char* rel = file_of(p);
        if (!rel) return pdc_fatal(c, -ENOMEM, "out of memory");
        int r = 0, upd = 0, gen = 0;
        const char* eroot = res->directories ? res->expected : NULL;
        if (s->generate_dir) {
            char* dst = pdc_path_join(s->generate_dir, res->directories ? rel : p->name);
            r = dst ? place(dry, "--generate", s->generate_dir, p->actual, dst, msg, sizeof msg) : -ENOMEM;
            free(dst);
            gen = r == 0;
        }
        if (r == 0 && s->update && failing && p->expected[0]) {
            r = place(dry, "--update", eroot, p->actual, p->expected, msg, sizeof msg);
            upd = r == 0;
        } else if (r == 0 && s->update && failing && res->directories && res->expected) {
            char* dst = pdc_path_join(res->expected, rel);
            r = dst ? place(dry, "--update", eroot, p->actual, dst, msg, sizeof msg) : -ENOMEM;
            free(dst);
            upd = r == 0;
        }
        free(rel);
        if (r == -ENOMEM) return pdc_fatal(c, r, "out of memory");
        if (r < 0) return pdc_fatal(c, r, msg);
        // Only a baseline replaced in EXPECTED (--update) passes its pair;
        // a copy into the --generate directory leaves the verdict as it was.
        if (!dry && upd) p->updated = 1;
        if (!dry && gen) p->generated = 1;
        if (!dry && (p->updated || p->generated)) res->nupdated++;
    }
    return 0;
}

int pdc_update_baselines(pdc_ctx* c, pdc_result* res)
{
    // Every destination is checked before the first copy: a refusal leaves
    // nothing half updated.
    int r = update_pass(c, res, 1);
    return r < 0 ? r : update_pass(c, res, 0);
}
