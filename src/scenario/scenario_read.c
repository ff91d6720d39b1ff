/* scenario_read — scenario text in: INI files and strings (libinih), --set.
 *
 * Each assignment is checked for form only and stored in its key's slot
 * with its origin ("path:line" or "--set a.b=c"); ranges and cross-key
 * rules wait for pd_scenario_finish().  A key given twice in one load is an
 * error; later loads and --set win.  Text must be UTF-8 without control
 * characters, at most PD_MAX_INI_BYTES; lists may continue on indented
 * lines.
 *
 * libinih is driven through ini_parse_stream() with our own line reader for
 * files and strings alike: Debian's libinih calls the handler without a
 * line number (INI_HANDLER_LINENO 0) and silently splits lines longer than
 * its buffer, so the reader counts lines and rejects the long ones itself.
 */
#include "scenario/scenario_internal.h"

#include <ctype.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <ini.h>

#include "pd_error.h"

typedef struct loader {
    state*      st;
    const char* name;      // file name or origin label for messages
    int         load;      // this load's number
    /* the line reader over the text */
    const char* p;         // next unread byte
    const char* end;       // end of text
    int         line;      // lines handed to libinih
    const char* buf;       // libinih's line buffer (last read)
    size_t      bufsize;   // its size
    int         long_line; // first line too long for the buffer, 0 = none
    size_t      room;      // characters a line may have
    /* first error found by the handler */
    int         status;    // 0 or negative code
    int         err_line;
    char*       err;
    size_t      errlen;
} loader;

/* A "[section]" line with more than a comment after the ']': libinih
 * would silently drop the rest. */
static int section_junk(const char* p, size_t n)
{
    const char* e = p + n;
    while (p < e && isspace((unsigned char)*p)) p++;
    if (p == e || *p != '[') return 0;
    const char* close = memchr(p, ']', (size_t)(e - p));
    if (!close) return 0;  // libinih reports the missing ']' itself
    for (p = close + 1; p < e && isspace((unsigned char)*p); p++) {}
    return p < e && *p != ';' && *p != '#';
}

/* fgets for libinih over the text in memory, counting lines. */
static char* read_line(char* str, int num, void* stream)
{
    loader* L = stream;
    if (L->status || L->long_line || L->p >= L->end || num < 4) return NULL;
    const char* nl = memchr(L->p, '\n', (size_t)(L->end - L->p));
    const char* stop = nl ? nl + 1 : L->end;
    size_t len = (size_t)(stop - L->p);
    size_t text = len - (nl != NULL);
    if (text && L->p[text - 1] == '\r') text--;
    L->line++;
    /* libinih needs room for "\r\n" and the terminator after a line. */
    L->room = (size_t)num - 3;
    if (text > L->room) {
        L->long_line = L->line;
        return NULL;
    }
    if (section_junk(L->p, text)) {
        L->status = PD_ERR_INPUT;
        L->err_line = L->line;
        char ql[4 * QUOTE_VALUE + 4], tmp[QUOTE_VALUE + 2];
        size_t m = text < sizeof tmp - 1 ? text : sizeof tmp - 1;
        memcpy(tmp, L->p, m);
        tmp[m] = '\0';
        pd_scn_say(L->err, L->errlen, "%s:%d: '%s': text after the section header's ']'"
                   " (expected [section], optionally followed by a ; or # comment)", L->name,
                   L->line, pd_scn_quote(ql, sizeof ql, tmp, QUOTE_VALUE));
        return NULL;
    }
    memcpy(str, L->p, len);
    str[len] = '\0';
    L->buf = str;
    L->bufsize = (size_t)num;
    L->p = stop;
    return str;
}

static int handler_fail(loader* L, int rc)
{
    L->status = rc;
    L->err_line = L->line;
    return 0;
}

/* libinih's callback for each name = value (and each continuation line). */
static int on_pair(void* user, const char* section, const char* name, const char* value)
{
    loader* L = user;
    state* st = L->st;
    char why[512];
    char* joined = NULL;
    int rc = PD_ERR_INPUT;
    if (L->status) return 0;
    if (st->skip[0] && strcmp(section, st->skip) == 0) return 1;
    char* origin = pd_scn_dup_printf("%s:%d", L->name, L->line);
    if (!origin) return handler_fail(L, PD_ERR_NOMEM);
    /* libinih passes a continuation line's value with the previous name,
     * kept outside the line buffer; a new pair's name lies inside it. */
    uintptr_t np = (uintptr_t)name, bp = (uintptr_t)L->buf;
    int continued = !(L->buf && np >= bp && np < bp + L->bufsize);

    int k = pd_scn_find_slot(section, name);
    if (k < 0) {
        pd_scn_unknown_key_why(section, name, why, sizeof why);
        goto fail;
    }
    slot* sl = &st->keys[k];
    enum vtype type = pd_scn_slot_type(k);
    if (continued) {
        if ((type != T_LIST && type != T_FORMATS) || sl->load != L->load || !sl->value) {
            snprintf(why, sizeof why, "an indented line continues the value above, which is not"
                     " a list (remove the indentation)");
            goto fail;
        }
        size_t n = strlen(sl->value);
        int sep = n && sl->value[n - 1] != ',' && value[0] != ',';
        joined = pd_scn_dup_printf("%s%s%s", sl->value, sep ? "," : "", value);
        if (!joined) {
            rc = PD_ERR_NOMEM;
            snprintf(why, sizeof why, "out of memory");
            goto fail;
        }
        value = joined;
    } else if (sl->load == L->load) {
        snprintf(why, sizeof why, "duplicate key, first given on line %d", sl->line);
        goto fail;
    }
    if (pd_scn_check_line_form(type, value, why, sizeof why) < 0) goto fail;
    if (continued) {
        /* The value keeps the origin of its first line. */
        free(origin);
        origin = strdup(sl->origin);
        rc = pd_scn_slot_store(st, k, value, origin, L->load, sl->line);
    } else {
        rc = pd_scn_slot_store(st, k, value, origin, L->load, L->line);
    }
    origin = NULL;
    free(joined);
    if (rc < 0) {
        pd_scn_say(L->err, L->errlen, "%s:%d: out of memory", L->name, L->line);
        return handler_fail(L, rc);
    }
    return 1;

fail:
    pd_scn_report(L->err, L->errlen, origin, section, name, value, why);
    free(origin);
    free(joined);
    return handler_fail(L, rc);
}

/* A scenario is UTF-8 text without control characters: anything else is a
 * binary or mangled file, better named as such than parsed as garbage. */
static int check_text(const char* data, size_t len, const char* name, char* err, size_t errlen)
{
    char qn[4 * 256 + 4];
    pd_scn_quote(qn, sizeof qn, name, 256);
    if (len > PD_MAX_INI_BYTES) {
        pd_scn_say(err, errlen, "%s: larger than the limit of %d bytes for a scenario file", qn,
                   PD_MAX_INI_BYTES);
        return PD_ERR_INPUT;
    }
    const unsigned char* u = (const unsigned char*)data;
    int line = 1;
    size_t bol = 0;
    for (size_t i = 0; i < len;) {
        unsigned c = u[i];
        size_t n = 1;
        if (c == '\n') {
            line++;
            bol = i + 1;
        } else if (c >= 0x80) {
            n = pd_scn_utf8_len(u + i, len - i);
            if (!n) {
                pd_scn_say(err, errlen, "%s:%d: byte 0x%02x at column %zu is not UTF-8 text", qn,
                           line, c, i - bol + 1);
                return PD_ERR_INPUT;
            }
        } else if (c == '\r' && (i + 1 >= len || u[i + 1] != '\n')) {
            // A lone CR would glue lines together for the parser (old Mac
            // line ends): every key after it would be taken as garbage.
            pd_scn_say(err, errlen, "%s:%d: carriage return without line feed at column %zu (CR"
                       " line ends are not supported: save the file with LF or CRLF line ends)", qn,
                       line, i - bol + 1);
            return PD_ERR_INPUT;
        } else if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) {
            pd_scn_say(err, errlen, "%s:%d: %s byte 0x%02x at column %zu: not a text file", qn,
                       line, c ? "control" : "NUL", c, i - bol + 1);
            return PD_ERR_INPUT;
        }
        i += n;
    }
    return 0;
}

/* Line number n (from 1) of data, trimmed, quoted into out. */
static const char* quote_line(char* out, size_t size, const char* data, size_t len, int n)
{
    const char* p = data;
    const char* end = data + len;
    for (int i = 1; i < n && p < end; i++) {
        const char* nl = memchr(p, '\n', (size_t)(end - p));
        p = nl ? nl + 1 : end;
    }
    const char* nl = memchr(p, '\n', (size_t)(end - p));
    const char* e = nl ? nl : end;
    pd_scn_trim_range(&p, &e);
    char tmp[QUOTE_VALUE + 2];
    size_t m = (size_t)(e - p);
    if (m > QUOTE_VALUE + 1) m = QUOTE_VALUE + 1;   // pd_scn_quote() marks the cut
    memcpy(tmp, p, m);
    tmp[m] = '\0';
    return pd_scn_quote(out, size, tmp, QUOTE_VALUE);
}

int pd_scenario_load_buffer(pd_scenario* s, const char* data, size_t len, const char* origin,
                            char* err, size_t errlen)
{
    state* st = s ? s->priv : NULL;
    if (!origin) origin = "<string>";
    if (!st || (!data && len)) {
        pd_scn_say(err, errlen, "%s: no scenario to load into", origin);
        return PD_ERR_INPUT;
    }
    if (!data) data = "";
    int rc = check_text(data, len, origin, err, errlen);
    if (rc < 0) return rc;

    loader L = {
        .st = st, .name = origin, .load = ++st->loads,
        .p = data, .end = data + len, .err = err, .errlen = errlen,
    };
    int r = ini_parse_stream(read_line, &L, on_pair, &L);
    char qo[4 * 256 + 4], ql[4 * QUOTE_VALUE + 4];
    pd_scn_quote(qo, sizeof qo, origin, 256);
    if (r == -2) {
        pd_scn_say(err, errlen, "%s: out of memory", qo);
        return PD_ERR_NOMEM;
    }
    /* Report the first of: a line libinih could not parse (it keeps going
     * after those), the handler's error, a line too long for the buffer. */
    int syntax = r > 0 && !(L.status && r == L.err_line) ? r : 0;
    if (syntax && (!L.status || syntax < L.err_line) && (!L.long_line || syntax < L.long_line)) {
        pd_scn_say(err, errlen, "%s:%d: '%s': expected [section] or key = value", qo, syntax,
                   quote_line(ql, sizeof ql, data, len, syntax));
        return PD_ERR_INPUT;
    }
    if (L.status) return L.status;
    if (L.long_line) {
        pd_scn_say(err, errlen, "%s:%d: line longer than %zu characters (a long list may"
                   " continue on indented lines)", qo, L.long_line, L.room);
        return PD_ERR_INPUT;
    }
    /* Lists are complete now; check them whole. */
    for (int k = 0; k < N_FIXED; k++) {
        char why[512];
        if (st->keys[k].load != L.load) continue;
        if (pd_scn_check_form(pd_scn_slot_type(k), st->keys[k].value, why, sizeof why) < 0)
            return pd_scn_report_slot(st, k, err, errlen, "%s", why);
    }
    char* src = strdup(origin);
    if (!src) {
        pd_scn_say(err, errlen, "%s: out of memory", qo);
        return PD_ERR_NOMEM;
    }
    free(s->source);
    s->source = src;
    return 0;
}

int pd_scenario_load_string(pd_scenario* s, const char* text, const char* origin, char* err,
                            size_t errlen)
{
    return pd_scenario_load_buffer(s, text, text ? strlen(text) : 0, origin, err, errlen);
}

/* The whole file, at most PD_MAX_INI_BYTES + 1 bytes (check_text tells). */
static int read_file(const char* path, char** out, size_t* outlen, char* err, size_t errlen)
{
    char qp[4 * 256 + 4];
    pd_scn_quote(qp, sizeof qp, path, 256);
    char* data = NULL;
    size_t len = 0, cap = 0;
    int rc = PD_ERR_INPUT;
    FILE* f = fopen(path, "rb");
    if (!f) {
        pd_scn_say(err, errlen, "%s: cannot open: %s", qp, strerror(errno));
        return PD_ERR_INPUT;
    }
    struct stat sb;
    if (fstat(fileno(f), &sb) == 0 && S_ISDIR(sb.st_mode)) {
        pd_scn_say(err, errlen, "%s: is a directory, not a scenario file", qp);
        goto fail;
    }
    for (;;) {
        if (len == cap) {
            if (cap > PD_MAX_INI_BYTES) break;
            size_t ncap = cap ? 2 * cap : 4096;
            if (ncap > (size_t)PD_MAX_INI_BYTES + 1) ncap = (size_t)PD_MAX_INI_BYTES + 1;
            char* d = realloc(data, ncap);
            if (!d) {
                pd_scn_say(err, errlen, "%s: out of memory", qp);
                rc = PD_ERR_NOMEM;
                goto fail;
            }
            data = d;
            cap = ncap;
        }
        size_t n = fread(data + len, 1, cap - len, f);
        len += n;
        if (n == 0) break;
    }
    if (ferror(f)) {
        pd_scn_say(err, errlen, "%s: cannot read: %s", qp, strerror(errno));
        goto fail;
    }
    fclose(f);
    *out = data;
    *outlen = len;
    return 0;

fail:
    fclose(f);
    free(data);
    return rc;
}

int pd_scenario_load(pd_scenario* s, const char* path, char* err, size_t errlen)
{
    if (!path) return pd_scenario_load_string(s, pd_seed_ini, ORIGIN_EMBEDDED, err, errlen);
    char* data = NULL;
    size_t len = 0;
    int rc = read_file(path, &data, &len, err, errlen);
    if (rc < 0) return rc;
    rc = pd_scenario_load_buffer(s, data, len, path, err, errlen);
    free(data);
    return rc;
}

/* ------------------------------------------------------------- --set ---- */

int pd_scenario_ignore_section(pd_scenario* s, const char* section)
{
    state* st = s ? s->priv : NULL;
    if (!st || strlen(section) >= sizeof st->skip || pd_scn_known_section(section))
        return PD_ERR_INPUT;
    snprintf(st->skip, sizeof st->skip, "%s", section);
    return 0;
}

int pd_scenario_set(pd_scenario* s, const char* assignment, char* err, size_t errlen)
{
    state* st = s ? s->priv : NULL;
    const char* a = assignment ? assignment : "";
    char qa[4 * 256 + 4], why[512];
    char *section = NULL, *name = NULL, *value = NULL, *origin = NULL;
    int rc = PD_ERR_INPUT;
    pd_scn_quote(qa, sizeof qa, a, 256);
    if (!st) {
        pd_scn_say(err, errlen, "--set '%s': no scenario to set", qa);
        return PD_ERR_INPUT;
    }
    const char* eq = strchr(a, '=');
    const char* dot = eq ? memchr(a, '.', (size_t)(eq - a)) : NULL;
    if (!dot) {
        pd_scn_say(err, errlen, "--set '%s': expected section.key=value", qa);
        return PD_ERR_INPUT;
    }
    const char *sb = a, *se = dot, *kb = dot + 1, *ke = eq, *vb = eq + 1, *ve = eq + strlen(eq);
    pd_scn_trim_range(&sb, &se);
    pd_scn_trim_range(&kb, &ke);
    pd_scn_trim_range(&vb, &ve);
    if (sb == se || kb == ke) {
        pd_scn_say(err, errlen, "--set '%s': expected section.key=value", qa);
        return PD_ERR_INPUT;
    }
    section = pd_scn_dup_range(sb, (size_t)(se - sb));
    name = pd_scn_dup_range(kb, (size_t)(ke - kb));
    value = pd_scn_dup_range(vb, (size_t)(ve - vb));
    origin = pd_scn_dup_printf("--set %s", a);
    if (!section || !name || !value || !origin) {
        pd_scn_say(err, errlen, "--set '%s': out of memory", qa);
        rc = PD_ERR_NOMEM;
        goto done;
    }
    int k = pd_scn_find_slot(section, name);
    if (k < 0) {
        pd_scn_unknown_key_why(section, name, why, sizeof why);
        pd_scn_report(err, errlen, origin, section, name, value, why);
        goto done;
    }
    if (ve - vb > MAX_SET_VALUE) {
        snprintf(why, sizeof why, "longer than %d characters", MAX_SET_VALUE);
        pd_scn_report(err, errlen, origin, section, name, value, why);
        goto done;
    }
    if (pd_scn_check_form(pd_scn_slot_type(k), value, why, sizeof why) < 0) {
        pd_scn_report(err, errlen, origin, section, name, value, why);
        goto done;
    }
    rc = pd_scn_slot_store(st, k, value, origin, 0, 0);
    origin = NULL;
    if (rc < 0) pd_scn_say(err, errlen, "--set '%s': out of memory", qa);

done:
    free(section);
    free(name);
    free(value);
    free(origin);
    return rc;
}
