/* compare_data_pair.c — a data pair of the driver: both files read (an
 * unreadable one is the pair's error), compared under the command line's
 * tolerances and the manifest's data lines, the verdict and its message. */
#include "compare/compare_data.h"
#include "compare/compare_priv.h"

#include <errno.h>
#include <fnmatch.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char* format_name(pdc_data_format f)
{
    return f == PDC_FMT_CSV ? "CSV" : f == PDC_FMT_NPZ ? "NPZ" : "JSON";
}

void pdc_compare_data_pair(pdc_ctx* c, pdc_pair* p)
{
    const pdc_settings* s = c->s;
    pdc_table e, a;
    char msg[512];
    memset(&e, 0, sizeof e);
    memset(&a, 0, sizeof a);
    p->tolerance = -1;   // no RMS rule: the rules are per column
    // The pair's rule line and reason: the first data line for its file.
    for (int i = 0; i < c->manifest.ndrule; i++) {
        const pdc_drule* r = &c->manifest.drule[i];
        if (fnmatch(r->pattern, p->name, 0) == 0) {
            p->rule_line = r->line;
            free(p->reason);
            p->reason = r->reason ? strdup(r->reason) : NULL;
            break;
        }
    }
    if (pdc_table_load(p->expected, &e, msg, sizeof msg) < 0
        || pdc_table_load(p->actual, &a, msg, sizeof msg) < 0) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "%s", msg);
        goto done;
    }
    if (e.format != a.format) {
        p->status = PDC_DIFFER;
        pdc_pair_message(p, "EXPECTED is %s, ACTUAL is %s", format_name(e.format), format_name(a.format));
        goto done;
    }
    pdc_data_rules dr = { s->abs_tol, s->rel_tol, s->key, s->interpolate, c->manifest.ndrule,
                          c->manifest.drule };
    p->data = calloc(1, sizeof *p->data);
    if (!p->data) {
        pdc_fatal(c, -ENOMEM, "out of memory");
        goto done;
    }
    int r = pdc_data_compare(&e, &a, p->name, &dr, p->data, msg, sizeof msg);
    if (r < 0) {
        pdc_fatal(c, r, msg);
        goto done;
    }
    p->status = pdc_data_pass(p->data) ? PDC_PASS : PDC_DIFFER;
    pdc_data_message(p->data, p->message, sizeof p->message);
    if (p->status == PDC_PASS && !p->data->interpolated) p->message[0] = 0;
done:
    pdc_table_free(&e);
    pdc_table_free(&a);
}
