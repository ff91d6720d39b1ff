/* scenario_values — parsers of one value's text: numbers, integers,
 * booleans, number lists, format lists and sizes.
 *
 * Numbers are decimal (strtod/strtol in the C locale; hex, nan and inf are
 * rejected); integers also take integral values like 1e4.  Lists are comma
 * separated; an empty entry is an error.  Each parser returns 0, or -1 with
 * a reason in why that names the bad entry; the caller names the key and
 * its origin.  pd_scn_check_form() is the check done when a key is set.
 */
#include "scenario/scenario_internal.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

const format_name pd_scn_fig_formats[N_FIG_FORMATS] = {
    {"png", PD_FMT_PNG}, {"svg", PD_FMT_SVG}, {"pdf", PD_FMT_PDF},
};

const format_name pd_scn_anim_formats[N_ANIM_FORMATS] = {
    {"mp4", PD_ANIM_MP4}, {"webm", PD_ANIM_WEBM}, {"gif", PD_ANIM_GIF}, {"apng", PD_ANIM_APNG},
};

/* text past leading blanks, or NULL (why: "empty, expected <what>"). */
static const char* skip_blank(const char* text, const char* what, char* why, size_t size)
{
    while (isspace((unsigned char)*text)) text++;
    if (*text) return text;
    snprintf(why, size, "empty, expected %s", what);
    return NULL;
}

int pd_scn_parse_real(const char* text, double* out, char* why, size_t size)
{
    const char* p = skip_blank(text, "a number", why, size);
    if (!p) return -1;
    const char* digits = p + (*p == '+' || *p == '-');
    if (digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
        snprintf(why, size, "not a decimal number");
        return -1;
    }
    char* end;
    errno = 0;
    double v = strtod(p, &end);
    int range = errno == ERANGE;
    if (end == p) {
        snprintf(why, size, "not a number");
        return -1;
    }
    while (isspace((unsigned char)*end)) end++;
    if (*end) {
        snprintf(why, size, "not a number (trailing '%c')", isprint((unsigned char)*end) ? *end : '?');
        return -1;
    }
    if (!isfinite(v)) {
        snprintf(why, size, range ? "out of range of a double" : "not a finite number");
        return -1;
    }
    /* ERANGE with a finite result is an underflow to (nearly) zero: keep it. */
    *out = v;
    return 0;
}

int pd_scn_parse_int(const char* text, long* out, char* why, size_t size)
{
    const char* p = skip_blank(text, "an integer", why, size);
    if (!p) return -1;
    char* end;
    errno = 0;
    long v = strtol(p, &end, 10);
    int range = errno == ERANGE;
    if (end != p) {
        while (isspace((unsigned char)*end)) end++;
        if (!*end) {
            if (range) {
                snprintf(why, size, "out of range of an integer");
                return -1;
            }
            *out = v;
            return 0;
        }
    }
    /* Integral values written like 1e4 or 500.0 are accepted too. */
    double d;
    if (pd_scn_parse_real(p, &d, why, size) < 0) {
        if (strncmp(why, "not a number", 12) == 0) snprintf(why, size, "not an integer");
        return -1;
    }
    if (d != floor(d)) {
        snprintf(why, size, "not an integer");
        return -1;
    }
    if (!(d >= (double)LONG_MIN && d < -(double)LONG_MIN)) {
        snprintf(why, size, "out of range of an integer");
        return -1;
    }
    *out = (long)d;
    return 0;
}

int pd_scn_parse_bool(const char* text, int* out, char* why, size_t size)
{
    static const char* const yes[] = {"1", "true", "yes", "on"};
    static const char* const no[] = {"0", "false", "no", "off"};
    const char* b = text;
    const char* e = text + strlen(text);
    pd_scn_trim_range(&b, &e);
    size_t n = (size_t)(e - b);
    for (size_t i = 0; i < COUNT(yes); i++) {
        if (n == strlen(yes[i]) && strncasecmp(b, yes[i], n) == 0) {
            *out = 1;
            return 0;
        }
        if (n == strlen(no[i]) && strncasecmp(b, no[i], n) == 0) {
            *out = 0;
            return 0;
        }
    }
    snprintf(why, size, "not a boolean (expected 1/0, true/false, yes/no, on/off)");
    return -1;
}

/* Comma-separated entries of text; calls each(entry, index, ctx) on the
 * trimmed entry.  An empty text has no entries; an empty entry is an error. */
typedef int (*entry_fn)(const char* b, size_t n, int index, void* ctx, char* why, size_t size);

static int for_entries(const char* text, entry_fn each, void* ctx, char* why, size_t size)
{
    const char* b = text;
    const char* e = text + strlen(text);
    pd_scn_trim_range(&b, &e);
    if (b == e) return 0;
    int index = 0;
    for (const char* p = b;; index++) {
        const char* comma = memchr(p, ',', (size_t)(e - p));
        const char* q = comma ? comma : e;
        const char* eb = p;
        const char* ee = q;
        pd_scn_trim_range(&eb, &ee);
        if (eb == ee) {
            snprintf(why, size, "entry %d is empty", index + 1);
            return -1;
        }
        if (each(eb, (size_t)(ee - eb), index, ctx, why, size) < 0) return -1;
        if (!comma) break;
        p = comma + 1;
    }
    return 0;
}

static int list_entry(const char* b, size_t n, int index, void* ctx, char* why, size_t size)
{
    list* l = ctx;
    if (index >= PD_MAX_LINKS) {
        snprintf(why, size, "more than %d entries (the link limit)", PD_MAX_LINKS);
        return -1;
    }
    char tmp[64];
    char sub[96];
    if (n >= sizeof tmp) {
        snprintf(why, size, "entry %d is not a number", index + 1);
        return -1;
    }
    memcpy(tmp, b, n);
    tmp[n] = '\0';
    if (pd_scn_parse_real(tmp, &l->v[index], sub, sizeof sub) < 0) {
        snprintf(why, size, "entry %d '%s' is %s", index + 1, tmp, sub);
        return -1;
    }
    l->n = index + 1;
    return 0;
}

int pd_scn_parse_list(const char* text, list* out, char* why, size_t size)
{
    out->n = 0;
    if (for_entries(text, list_entry, out, why, size) < 0) return -1;
    if (out->n == 0) {
        snprintf(why, size, "empty, expected one number or a comma list");
        return -1;
    }
    return 0;
}

/* A comma list of format words from names (n of them), or-ed into bits. */
typedef struct format_list {
    const format_name* names;  // (n)
    size_t             n;
    const char*        what;   // "a format", for messages
    unsigned           bits;
} format_list;

static int format_entry(const char* b, size_t n, int index, void* ctx, char* why, size_t size)
{
    format_list* fl = ctx;
    for (size_t i = 0; i < fl->n; i++) {
        if (n == strlen(fl->names[i].name) && strncasecmp(b, fl->names[i].name, n) == 0) {
            fl->bits |= fl->names[i].bit;
            return 0;
        }
    }
    char expected[64] = "";
    for (size_t i = 0; i < fl->n; i++)
        snprintf(expected + strlen(expected), sizeof expected - strlen(expected), "%s%s",
                 i ? ", " : "", fl->names[i].name);
    snprintf(why, size, "entry %d '%.*s' is not %s (expected %s)", index + 1,
             (int)(n < QUOTE_KEY ? n : QUOTE_KEY), b, fl->what, expected);
    return -1;
}

static int parse_format_list(const char* text, const format_name* names, size_t n,
                             const char* what, unsigned* out, char* why, size_t size)
{
    format_list fl = {.names = names, .n = n, .what = what};
    int rc = for_entries(text, format_entry, &fl, why, size);
    *out = fl.bits;
    return rc;
}

int pd_scenario_parse_formats(const char* text, unsigned* out, char* why, size_t size)
{
    return parse_format_list(text, pd_scn_fig_formats, N_FIG_FORMATS, "a format", out, why, size);
}

int pd_scn_parse_anim_formats(const char* text, unsigned* out, char* why, size_t size)
{
    return parse_format_list(text, pd_scn_anim_formats, N_ANIM_FORMATS, "an animation format",
                             out, why, size);
}

/* [output] max_memory: "auto" (0) or bytes with an optional K/M/G/T
 * suffix (powers of 1024, an optional trailing B or iB); at least 1 MiB. */
int pd_scn_parse_size(const char* text, double* out)
{
    const char* b = text;
    const char* e = text + strlen(text);
    pd_scn_trim_range(&b, &e);
    if (e - b == 4 && strncasecmp(b, "auto", 4) == 0) {
        *out = 0;
        return 0;
    }
    char num[64];
    size_t n = (size_t)(e - b);
    if (n == 0 || n >= sizeof num) return -1;
    memcpy(num, b, n);
    num[n] = 0;
    char* end;
    errno = 0;
    double v = strtod(num, &end);
    if (end == num || !isfinite(v) || (num[0] == '0' && (num[1] == 'x' || num[1] == 'X'))) return -1;
    static const char units[] = "KMGT";
    const char* u = *end ? strchr(units, toupper((unsigned char)*end)) : NULL;
    if (*end && !u) return -1;
    if (u) {
        v *= pow(1024.0, (double)(u - units + 1));
        end++;
        if (*end == 'i' || *end == 'I') end++;
        if (*end == 'b' || *end == 'B') end++;
    } else if (*end == 'b' || *end == 'B') {
        end++;
    }
    if (*end || !(v >= 1024.0 * 1024.0) || v > 9e18) return -1;
    *out = v;
    return 0;
}

int pd_scn_check_form(enum vtype type, const char* text, char* why, size_t size)
{
    long i;
    double r;
    int b;
    unsigned f;
    list* l;
    int rc;
    switch (type) {
    case T_INT:     return pd_scn_parse_int(text, &i, why, size);
    case T_REAL:    return pd_scn_parse_real(text, &r, why, size);
    case T_BOOL:    return pd_scn_parse_bool(text, &b, why, size);
    case T_FORMATS: return pd_scenario_parse_formats(text, &f, why, size);
    case T_TEXT:
        for (const char* p = text; *p; p++) {
            if ((unsigned char)*p < 0x20 || *p == 0x7f) {
                snprintf(why, size, "contains a control character");
                return -1;
            }
        }
        return 0;
    case T_LIST:
        l = malloc(sizeof *l);
        if (!l) {
            snprintf(why, size, "out of memory");
            return -1;
        }
        rc = pd_scn_parse_list(text, l, why, size);
        free(l);
        return rc;
    }
    return -1;
}

/* The form check for one line of a file: a list may still continue on
 * the next (indented) line, so it may be empty or end in a comma for now;
 * pd_scenario_load_buffer() checks the whole value once the file is read. */
int pd_scn_check_line_form(enum vtype type, const char* text, char* why, size_t size)
{
    if (type != T_LIST && type != T_FORMATS) return pd_scn_check_form(type, text, why, size);
    const char* b = text;
    const char* e = text + strlen(text);
    pd_scn_trim_range(&b, &e);
    if (e > b && e[-1] == ',') e--;
    if (e == b) return 0;
    char* head = pd_scn_dup_range(b, (size_t)(e - b));
    if (!head) {
        snprintf(why, size, "out of memory");
        return -1;
    }
    int rc = pd_scn_check_form(type, head, why, size);
    free(head);
    return rc;
}

int pd_scenario_preset_known(const char* name)
{
    size_t n = name ? strlen(name) : 0;
    for (const char* p = PD_X264_PRESET_NAMES; n > 0 && *p;) {
        size_t len = strcspn(p, ", ");
        if (len == n && memcmp(p, name, n) == 0) return 1;
        p += len;
        p += strspn(p, ", ");
    }
    return 0;
}
