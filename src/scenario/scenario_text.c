/* scenario_text — text helpers of the scenario code and its one-line messages.
 *
 * Messages quote user text (origins, keys, values) through pd_scn_quote(),
 * so a control byte or an overlong value can never break the one line or
 * overflow the caller's err buffer.  Every message about a key has the form
 * "<origin>: [section] key = 'value': why".
 */
#include "scenario/scenario_internal.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pd_error.h"

char* pd_scn_dup_range(const char* p, size_t n)
{
    char* d = malloc(n + 1);
    if (d) {
        memcpy(d, p, n);
        d[n] = '\0';
    }
    return d;
}

char* pd_scn_dup_printf(const char* fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0) return NULL;
    char* d = malloc((size_t)n + 1);
    if (!d) return NULL;
    va_start(ap, fmt);
    vsnprintf(d, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return d;
}

const char* pd_scn_quote(char* out, size_t size, const char* text, size_t max)
{
    size_t o = 0, i = 0;
    for (; text[i] && i < max && o + 5 < size; i++) {
        unsigned char c = (unsigned char)text[i];
        if (c < 0x20 || c == 0x7f) o += (size_t)snprintf(out + o, size - o, "\\x%02x", c);
        else out[o++] = (char)c;
    }
    if (text[i] && o + 4 <= size) {
        memcpy(out + o, "...", 3);
        o += 3;
    }
    out[o] = '\0';
    return out;
}

void pd_scn_say(char* err, size_t errlen, const char* fmt, ...)
{
    if (!err || !errlen) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

void pd_scn_trim_range(const char** b, const char** e)
{
    while (*b < *e && isspace((unsigned char)**b)) (*b)++;
    while (*e > *b && isspace((unsigned char)(*e)[-1])) (*e)--;
}

size_t pd_scn_utf8_len(const unsigned char* p, size_t n)
{
    unsigned lo = 0x80, hi = 0xbf;
    size_t need;
    if (p[0] >= 0xc2 && p[0] <= 0xdf) {
        need = 1;
    } else if (p[0] >= 0xe0 && p[0] <= 0xef) {
        need = 2;
        if (p[0] == 0xe0) lo = 0xa0;   // overlong
        if (p[0] == 0xed) hi = 0x9f;   // surrogates
    } else if (p[0] >= 0xf0 && p[0] <= 0xf4) {
        need = 3;
        if (p[0] == 0xf0) lo = 0x90;   // overlong
        if (p[0] == 0xf4) hi = 0x8f;   // beyond U+10FFFF
    } else {
        return 0;
    }
    if (n <= need || p[1] < lo || p[1] > hi) return 0;
    for (size_t i = 2; i <= need; i++)
        if (p[i] < 0x80 || p[i] > 0xbf) return 0;
    return need + 1;
}

void pd_scn_report(char* err, size_t errlen, const char* origin, const char* section,
                   const char* name, const char* value, const char* why)
{
    char qo[4 * 256 + 4], qs[4 * QUOTE_KEY + 4], qn[4 * QUOTE_KEY + 4], qv[4 * QUOTE_VALUE + 4];
    char qw[4 * 512 + 4];   // why may quote user text too
    pd_scn_say(err, errlen, "%s: [%s] %s = '%s': %s",
               pd_scn_quote(qo, sizeof qo, origin, 256),
               pd_scn_quote(qs, sizeof qs, section, QUOTE_KEY),
               pd_scn_quote(qn, sizeof qn, name, QUOTE_KEY),
               pd_scn_quote(qv, sizeof qv, value ? value : "", QUOTE_VALUE),
               pd_scn_quote(qw, sizeof qw, why, 512));
}

int pd_scn_report_slot(const state* st, int k, char* err, size_t errlen, const char* fmt, ...)
{
    char why[512], name[16];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    const slot* sl = &st->keys[k];
    pd_scn_report(err, errlen, sl->origin ? sl->origin : ORIGIN_DEFAULT, pd_scn_slot_section(k),
                  pd_scn_slot_name(k, name, sizeof name), sl->value, why);
    return PD_ERR_INPUT;
}
