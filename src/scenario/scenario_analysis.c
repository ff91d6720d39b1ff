/* scenario_analysis — the values of the dynamics keys (issue 19):
 * [figures] analysis (which of phase, poincare, spectrum) and [analysis]
 * section (the surface of section and its conditions).  Pure parsers; the
 * range checks against `links` are theirs too, so pd_scenario_finish() only
 * names the slot. */
#include "scenario/scenario_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "pd_error.h"

static const format_name analysis_figs[] = {
    { "phase", PD_AFIG_PHASE }, { "poincare", PD_AFIG_POINCARE }, { "spectrum", PD_AFIG_SPECTRUM },
};

int pd_scenario_parse_analysis_figs(const char* text, unsigned* bits, char* why, size_t size)
{
    *bits = 0;
    const char* p = text ? text : "";
    const char* tb = p;
    const char* te = p + strlen(p);
    pd_scn_trim_range(&tb, &te);
    if (tb == te || (te - tb == 4 && strncasecmp(tb, "none", 4) == 0)) return 0;  // no analysis figures
    for (;;) {
        const char* e = strchr(p, ',');
        if (!e) e = p + strlen(p);
        const char* b = p;
        pd_scn_trim_range(&b, &e);
        size_t n = (size_t)(e - b);
        unsigned bit = 0;
        for (size_t i = 0; i < COUNT(analysis_figs); i++)
            if (n == strlen(analysis_figs[i].name) && strncasecmp(b, analysis_figs[i].name, n) == 0)
                bit = analysis_figs[i].bit;
        if (!bit) {
            snprintf(why, size, "unknown analysis figure '%.*s' (known: phase, poincare, spectrum)",
                     (int)(n > 40 ? 40 : n), b);
            return PD_ERR_INPUT;
        }
        *bits |= bit;
        if (!*e) break;
        p = e + 1;
    }
    return 0;
}

/* One term "theta<i>=v", "omega<i>>v", ...; [b, e) trimmed. */
static int parse_term(const char* b, const char* e, int links, pd_section_term* t, char* why, size_t size)
{
    int n = (int)(e - b);
    const char* p = b;
    if (e - p >= 5 && strncmp(p, "theta", 5) == 0) t->var = PD_VAR_THETA;
    else if (e - p >= 5 && strncmp(p, "omega", 5) == 0) t->var = PD_VAR_OMEGA;
    else {
        snprintf(why, size, "'%.*s': expected theta<i> or omega<i> followed by =, > or <", n > 40 ? 40 : n, b);
        return PD_ERR_INPUT;
    }
    p += 5;
    long i = 0;
    if (p >= e || *p < '1' || *p > '9') {
        snprintf(why, size, "'%.*s': a link number i = 1..links follows %s", n > 40 ? 40 : n, b,
                 t->var == PD_VAR_THETA ? "theta" : "omega");
        return PD_ERR_INPUT;
    }
    while (p < e && *p >= '0' && *p <= '9' && i <= PD_MAX_LINKS) i = 10 * i + (*p++ - '0');
    if (i > links) {
        snprintf(why, size, "'%.*s': link %ld does not exist (links = %d)", n > 40 ? 40 : n, b, i, links);
        return PD_ERR_INPUT;
    }
    t->link = (int)i - 1;
    while (p < e && isspace((unsigned char)*p)) p++;
    if (p >= e || (*p != '=' && *p != '>' && *p != '<')) {
        snprintf(why, size, "'%.*s': expected =, > or < after the variable", n > 40 ? 40 : n, b);
        return PD_ERR_INPUT;
    }
    t->op = *p == '=' ? 0 : *p == '>' ? 1 : -1;
    p++;
    char num[64];
    const char* nb = p;
    const char* ne = e;
    pd_scn_trim_range(&nb, &ne);
    if (ne - nb <= 0 || ne - nb >= (long)sizeof num) {
        snprintf(why, size, "'%.*s': expected a number after the comparison", n > 40 ? 40 : n, b);
        return PD_ERR_INPUT;
    }
    memcpy(num, nb, (size_t)(ne - nb));
    num[ne - nb] = 0;
    char nwhy[128];
    if (pd_scn_parse_real(num, &t->value, nwhy, sizeof nwhy) < 0) {
        snprintf(why, size, "'%.*s': %s", n > 40 ? 40 : n, b, nwhy);
        return PD_ERR_INPUT;
    }
    return 0;
}

int pd_scenario_parse_section(const char* text, int links, pd_section* sec, char* why, size_t size)
{
    memset(sec, 0, sizeof *sec);
    const char* p = text ? text : "";
    int k = 0;
    for (;;) {
        const char* e = strchr(p, ',');
        if (!e) e = p + strlen(p);
        const char* b = p;
        const char* te = e;
        pd_scn_trim_range(&b, &te);
        if (b == te) {
            snprintf(why, size, k == 0 ? "empty: expected a surface such as theta1=0,omega1>0"
                                       : "an empty entry between commas");
            return PD_ERR_INPUT;
        }
        pd_section_term t;
        int rc = parse_term(b, te, links, &t, why, size);
        if (rc < 0) return rc;
        if (k == 0) {
            if (t.op != 0) {
                snprintf(why, size, "the first entry is the surface and takes '=' (e.g. theta1=0)");
                return PD_ERR_INPUT;
            }
            if (t.var == PD_VAR_THETA && fabs(t.value) > 1e6) {
                snprintf(why, size, "the surface angle %.17g deg is beyond 1e6", t.value);
                return PD_ERR_INPUT;
            }
            sec->surface = t;
        } else {
            if (t.op == 0) {
                snprintf(why, size, "only the first entry is a surface; conditions take > or <");
                return PD_ERR_INPUT;
            }
            if (sec->ncond == PD_SECTION_MAX_COND) {
                snprintf(why, size, "more than %d conditions", PD_SECTION_MAX_COND);
                return PD_ERR_INPUT;
            }
            sec->cond[sec->ncond++] = t;
        }
        k++;
        if (!*e) break;
        p = e + 1;
    }
    return 0;
}

int pd_scenario_parse_spread(const char* text, int links, double* number, int* n,
                             pd_section_term* terms, char* why, size_t size)
{
    *n = 0;
    *number = NAN;
    const char* t = text ? text : "";
    char nwhy[128];
    double v;
    if (!strpbrk(t, ":,") && pd_scn_parse_real(t, &v, nwhy, sizeof nwhy) == 0) {
        if (!(v >= 0)) {
            snprintf(why, size, "must not be negative (radians on theta1)");
            return PD_ERR_INPUT;
        }
        *number = v;
        terms[0] = (pd_section_term){ PD_VAR_THETA, 0, 0, v };
        *n = 1;
        return 0;
    }
    const char* p = t;
    for (;;) {
        const char* e = strchr(p, ',');
        if (!e) e = p + strlen(p);
        const char* b = p;
        const char* te = e;
        pd_scn_trim_range(&b, &te);
        const char* colon = memchr(b, ':', (size_t)(te - b));
        if (b == te || !colon) {
            if (*n == 0 && b == te) snprintf(why, size, "empty: expected a number (rad on theta1) or theta<i>:VALUE, ...");
            else if (*n == 0 && !strpbrk(t, ":,")) snprintf(why, size, "expected a number (rad on theta1) or a list theta<i>:VALUE, omega<i>:VALUE");
            else snprintf(why, size, "'%.*s': expected theta<i>:VALUE or omega<i>:VALUE", (int)(te - b > 40 ? 40 : te - b), b);
            return PD_ERR_INPUT;
        }
        if (*n == PD_MAX_SPREAD) {
            snprintf(why, size, "more than %d keys", PD_MAX_SPREAD);
            return PD_ERR_INPUT;
        }
        // "theta1:v" is read as the term "theta1=v".
        char term[96];
        int len = (int)(te - b);
        if (len >= (int)sizeof term) len = (int)sizeof term - 1;
        memcpy(term, b, (size_t)len);
        term[len] = 0;
        term[colon - b < len ? colon - b : len - 1] = '=';
        pd_section_term tt;
        int rc = parse_term(term, term + len, links, &tt, why, size);
        if (rc < 0) return rc;
        if (!(fabs(tt.value) <= 1e6)) {
            snprintf(why, size, "'%s': at most 1e6 in size", term);
            return PD_ERR_INPUT;
        }
        terms[(*n)++] = tt;
        if (!*e) break;
        p = e + 1;
    }
    return 0;
}
