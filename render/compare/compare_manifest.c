/* compare_manifest.c — the tolerances file: parsing and matching. */
#include "compare/compare_manifest.h"

#include <ctype.h>
#include <errno.h>
#include <fnmatch.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The next blank-separated token of *s copied into tok (NULL at the end);
 * the line itself is left intact so the reason can be taken whole. */
static char* next_token(char** s, char* tok, size_t size)
{
    char* p = *s;
    while (*p == ' ' || *p == '\t') p++;
    if (!*p) {
        *s = p;
        return NULL;
    }
    char* t = p;
    while (*p && *p != ' ' && *p != '\t') p++;
    size_t n = (size_t)(p - t) < size - 1 ? (size_t)(p - t) : size - 1;
    memcpy(tok, t, n);
    tok[n] = 0;
    *s = p;
    return tok;
}

static int parse_num(const char* t, double lo, double hi, double* out)
{
    char* end;
    errno = 0;
    double v = strtod(t, &end);
    if (end == t || *end || errno || !isfinite(v) || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

static int parse_pixels(const char* t, pdc_rule* r)
{
    size_t n = strlen(t);
    double v;
    if (strcmp(t, "-") == 0) return 0;
    if (n > 1 && t[n - 1] == '%') {
        char buf[64];
        if (n >= sizeof buf) return -1;
        memcpy(buf, t, n - 1);
        buf[n - 1] = 0;
        if (parse_num(buf, 0, 100, &v) < 0) return -1;
        r->max_pixels_pct = v;
        return 0;
    }
    char* end;
    errno = 0;
    long k = strtol(t, &end, 10);
    if (end == t || *end || errno || k < 0 || t[0] == '+') return -1;
    r->max_pixels = k;
    return 0;
}

/* A whole decimal integer from lo to hi (no wrap-around: 2^32 + 1 is not 1). */
static int parse_int(const char* t, long lo, long hi, int* out)
{
    char* end;
    errno = 0;
    long v = strtol(t, &end, 10);
    if (end == t || *end || errno || v < lo || v > hi) return -1;
    *out = (int)v;
    return 0;
}

static int is_pixel_spec(const char* t)
{
    if (strcmp(t, "-") == 0) return 1;
    // A signed number is a pixel budget written wrong, not the reason.
    if ((t[0] == '-' || t[0] == '+') && isdigit((unsigned char)t[1])) return 1;
    if (!isdigit((unsigned char)t[0])) return 0;
    for (const char* p = t; *p; p++)
        if (!isdigit((unsigned char)*p) && *p != '.' && !(*p == '%' && !p[1])) return 0;
    return 1;
}

static int bad(char* err, size_t errlen, const char* path, int line, const char* fmt, const char* v)
{
    char what[4400];
    snprintf(what, sizeof what, fmt, v);
    snprintf(err, errlen, "%s:%d: %s", path, line, what);
    return -EINVAL;
}

/* One non-comment line into r; -EINVAL with the message in err. */
static int parse_line(char* s, const char* path, int line, pdc_rule* r, char* err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    r->line = line;
    r->tolerance = -1;
    r->max_pixels = -1;
    r->max_pixels_pct = -1;
    r->threshold = -1;
    r->ignore_aa = -1;
    r->color_threshold = -2;
    r->color_metric = -1;
    r->composite = -1;
    r->png_trns = -1;
    r->min_ssim = -2;
    r->max_region = -2;
    char tp[4096], tr[256], tt[256];
    char* pat = next_token(&s, tp, sizeof tp);
    size_t pl = strlen(pat);
    // "tolerance: 5" would be a rule for files named "tolerance:".
    if (pl > 1 && pat[pl - 1] == ':')
        return bad(err, errlen, path, line, "'%s': a 'key: value' line; a rule is PATTERN RMS [PIXELS]"
                   " [OPTIONS] [REASON]", pat);
    char* rms = next_token(&s, tr, sizeof tr);
    if (!rms) return bad(err, errlen, path, line, "'%s': needs a pattern and an RMS tolerance "
                         "(or '-')", pat);
    double v;
    if (strcmp(rms, "-") != 0) {
        if (parse_num(rms, 0, 255, &v) < 0)
            return bad(err, errlen, path, line, "RMS '%s': expected a number from 0 to 255 or '-'", rms);
        r->tolerance = v;
    }
    char* rest = s;
    char* t = next_token(&s, tt, sizeof tt);
    if (t && is_pixel_spec(t)) {
        if (parse_pixels(t, r) < 0)
            return bad(err, errlen, path, line, "pixels '%s': expected N >= 0, P%% (0 to 100) or '-'", t);
        rest = s;
        t = next_token(&s, tt, sizeof tt);
    }
    while (t && strchr(t, '=')) {
        if (strncmp(t, "threshold=", 10) == 0) {
            if (parse_num(t + 10, 0, 255, &v) < 0 || v != floor(v))
                return bad(err, errlen, path, line, "'%s': expected an integer threshold from 0 to 255", t);
            r->threshold = (int)v;
        } else if (strncmp(t, "aa=", 3) == 0) {
            if (strcmp(t + 3, "0") != 0 && strcmp(t + 3, "1") != 0)
                return bad(err, errlen, path, line, "'%s': expected aa=0 or aa=1", t);
            r->ignore_aa = t[3] == '1';
        } else if (strncmp(t, "mask=", 5) == 0) {
            pdc_rect q;
            char f[4][32];
            int nf = 0, okf = 1;
            for (const char* p = t + 5; okf && nf < 4; nf++) {
                const char* c = strchr(p, ',');
                size_t len = c ? (size_t)(c - p) : strlen(p);
                okf = len < sizeof f[0] && (nf < 3 ? c != NULL : c == NULL);
                if (okf) {
                    memcpy(f[nf], p, len);
                    f[nf][len] = 0;
                }
                p = c ? c + 1 : p + len;
            }
            // Each a whole number that fits (an image is at most 2^24 px a side).
            if (!okf || nf != 4 || parse_int(f[0], 0, 1L << 24, &q.x) < 0 || parse_int(f[1], 0, 1L << 24, &q.y) < 0
                || parse_int(f[2], 1, 1L << 24, &q.w) < 0 || parse_int(f[3], 1, 1L << 24, &q.h) < 0)
                return bad(err, errlen, path, line, "'%s': expected mask=X,Y,W,H (whole numbers: X, Y from 0,"
                           " W, H from 1, each at most 16777216)", t);
            if (r->nrect == PDC_MAX_RECTS)
                return bad(err, errlen, path, line, "'%s': more than 16 mask rectangles", t);
            r->rect[r->nrect++] = q;
        } else if (strncmp(t, "color=", 6) == 0) {
            if (strcmp(t + 6, "off") == 0) r->color_threshold = -1;
            else if (parse_num(t + 6, 0, 1, &v) < 0)
                return bad(err, errlen, path, line, "'%s': expected color=T with T from 0 to 1, or color=off", t);
            else r->color_threshold = v;
        } else if (strncmp(t, "metric=", 7) == 0) {
            if (strcmp(t + 7, "oklab") == 0) r->color_metric = PDC_COLOR_OKLAB;
            else if (strcmp(t + 7, "yiq") == 0) r->color_metric = PDC_COLOR_YIQ;
            else return bad(err, errlen, path, line, "'%s': expected metric=oklab or metric=yiq", t);
        } else if (strncmp(t, "composite=", 10) == 0) {
            const char* cv = t + 10;
            memset(r->composite_bg, 255, sizeof r->composite_bg);
            if (strcmp(cv, "0") == 0) r->composite = 0;
            else if (strcmp(cv, "1") == 0) r->composite = 1;
            else if (pdc_parse_color(cv, r->composite_bg) == 0) r->composite = 1;
            else return bad(err, errlen, path, line, "'%s': expected composite=0, 1, white, black or #RRGGBB", t);
        } else if (strncmp(t, "trns=", 5) == 0) {
            if (strcmp(t + 5, "apply") == 0) r->png_trns = PDC_TRNS_APPLY;
            else if (strcmp(t + 5, "matplotlib") == 0) r->png_trns = PDC_TRNS_MATPLOTLIB;
            else return bad(err, errlen, path, line, "'%s': expected trns=apply or trns=matplotlib", t);
        } else if (strncmp(t, "ssim=", 5) == 0) {
            if (parse_num(t + 5, 0, 1, &v) < 0)
                return bad(err, errlen, path, line, "'%s': expected ssim=S with S from 0 to 1", t);
            r->min_ssim = v;
        } else if (strncmp(t, "region=", 7) == 0) {
            if (parse_num(t + 7, 0, 1e15, &v) < 0 || v != floor(v))
                return bad(err, errlen, path, line, "'%s': expected region=N, a pixel count N >= 0", t);
            r->max_region = (long)v;
        } else {
            return bad(err, errlen, path, line, "unknown option '%s' (threshold=, aa=, mask=, color=, "
                       "metric=, composite=, trns=, ssim=, region=)", t);
        }
        rest = s;
        t = next_token(&s, tt, sizeof tt);
    }
    while (*rest == ' ' || *rest == '\t') rest++;
    size_t n = strlen(rest);
    while (n && (rest[n - 1] == ' ' || rest[n - 1] == '\t')) rest[--n] = 0;
    r->pattern = strdup(pat);
    r->reason = n ? strdup(rest) : NULL;
    if (!r->pattern || (n && !r->reason)) {
        snprintf(err, errlen, "out of memory");
        return -ENOMEM;
    }
    return 0;
}

int pdc_manifest_load(const char* path, pdc_manifest* m, char* err, size_t errlen)
{
    memset(m, 0, sizeof *m);
    FILE* f = fopen(path, "r");
    if (!f) {
        int e = errno;
        if (e != ENOENT) snprintf(err, errlen, "%s: cannot open: %s", path, strerror(e));
        return -e;
    }
    m->path = strdup(path);
    char buf[4096];
    int line = 0, r = m->path ? 0 : -ENOMEM;
    while (r == 0 && fgets(buf, sizeof buf, f)) {
        line++;
        size_t n = strlen(buf);
        if (n == sizeof buf - 1 && buf[n - 1] != '\n') {
            r = bad(err, errlen, path, line, "line longer than %s bytes", "4094");
            break;
        }
        while (n && (buf[n - 1] == '\n' || buf[n - 1] == '\r')) buf[--n] = 0;
        char* s = buf;
        while (*s == ' ' || *s == '\t') s++;
        if (!*s || *s == '#') continue;
        if (pdc_drule_is_line(s)) {
            r = pdc_manifest_add_drule(m, s, path, line, err, errlen);
            continue;
        }
        pdc_rule* v = realloc(m->rule, sizeof *v * (size_t)(m->nrule + 1));
        if (!v) {
            r = -ENOMEM;
            break;
        }
        m->rule = v;
        r = parse_line(s, path, line, &m->rule[m->nrule], err, errlen);
        if (r == 0) m->nrule++;
        else {
            free(m->rule[m->nrule].pattern);
            free(m->rule[m->nrule].reason);
        }
    }
    if (r == 0 && ferror(f)) {
        snprintf(err, errlen, "%s: read error", path);
        r = -EIO;
    }
    fclose(f);
    if (r == -ENOMEM) snprintf(err, errlen, "out of memory");
    if (r < 0) pdc_manifest_free(m);
    return r;
}

const pdc_rule* pdc_manifest_match(const pdc_manifest* m, const char* name)
{
    for (int i = 0; m && i < m->nrule; i++)
        if (fnmatch(m->rule[i].pattern, name, 0) == 0) return &m->rule[i];
    return NULL;
}

void pdc_manifest_apply(const pdc_rule* r, pdc_settings* s)
{
    s->tolerance = r->tolerance;
    s->max_pixels = r->max_pixels;
    s->max_pixels_pct = r->max_pixels_pct;
    if (r->threshold >= 0) s->threshold = r->threshold;
    if (r->ignore_aa >= 0) s->ignore_aa = r->ignore_aa;
    if (r->nrect) {
        s->nrect = r->nrect;
        s->rect = r->rect;
    }
    if (r->color_threshold > -1.5) s->color_threshold = r->color_threshold;
    if (r->color_metric >= 0) s->color_metric = r->color_metric;
    if (r->composite >= 0) {
        s->composite = r->composite;
        memcpy(s->composite_bg, r->composite_bg, sizeof s->composite_bg);
    }
    if (r->png_trns >= 0) s->png_trns = r->png_trns;
    if (r->min_ssim > -1.5) s->min_ssim = r->min_ssim;
    if (r->max_region > -1) s->max_region = r->max_region;
}

int pdc_parse_color(const char* s, unsigned char rgb[3])
{
    if (strcmp(s, "white") == 0) {
        rgb[0] = rgb[1] = rgb[2] = 255;
        return 0;
    }
    if (strcmp(s, "black") == 0) {
        rgb[0] = rgb[1] = rgb[2] = 0;
        return 0;
    }
    if (*s == '#') s++;
    if (strlen(s) != 6) return -1;
    for (int i = 0; i < 6; i++)
        if (!isxdigit((unsigned char)s[i])) return -1;
    unsigned long v = strtoul(s, NULL, 16);
    rgb[0] = (unsigned char)(v >> 16);
    rgb[1] = (unsigned char)(v >> 8);
    rgb[2] = (unsigned char)v;
    return 0;
}

void pdc_manifest_free(pdc_manifest* m)
{
    for (int i = 0; i < m->nrule; i++) {
        free(m->rule[i].pattern);
        free(m->rule[i].reason);
    }
    free(m->rule);
    pdc_manifest_free_drules(m);
    free(m->path);
    memset(m, 0, sizeof *m);
}
