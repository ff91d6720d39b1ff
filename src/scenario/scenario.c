/* scenario — the scenario's lifetime and its slot store.
 *
 * pd_scenario_default() gives every fixed key its built-in default (the
 * values of seed.ini, from the key table) and resolves them;
 * pd_scenario_free() releases the slots and the public fields.  The slot
 * store keeps for each key the text it was last given, its origin and its
 * order; reading (scenario_read.c) writes it and pd_scenario_finish()
 * (scenario_finish.c) reads it.  The contract of the whole module is
 * scenario.h; the private layout is scenario_internal.h.
 */
#include "scenario/scenario_internal.h"

#include <stdlib.h>
#include <string.h>

#include "pd_error.h"

static void slot_clear(slot* sl)
{
    free(sl->value);
    free(sl->origin);
    memset(sl, 0, sizeof *sl);
}

int pd_scn_slot_store(state* st, int k, const char* value, char* origin, int load, int line)
{
    char* v = strdup(value);
    if (!v || !origin) {
        free(v);
        free(origin);
        return PD_ERR_NOMEM;
    }
    slot* sl = &st->keys[k];
    free(sl->value);
    free(sl->origin);
    sl->value = v;
    sl->origin = origin;
    sl->seq = ++st->seq;
    sl->load = load;
    sl->line = line;
    return 0;
}

void pd_scn_free_fields(pd_scenario* s)
{
    free(s->model.mass);
    free(s->model.length);
    free(s->initial.pos);
    free(s->initial.vel);
    free(s->animation.preset);
    free(s->output.dir);
    free(s->analysis.section_text);
}

const char* pd_scenario_value(const pd_scenario* s, const char* section, const char* name)
{
    const state* st = s ? s->priv : NULL;
    if (!st || !section || !name) return NULL;
    int k = pd_scn_find_slot(section, name);
    return k < 0 ? NULL : st->keys[k].value;
}

int pd_scenario_default(pd_scenario* s)
{
    memset(s, 0, sizeof *s);
    state* st = calloc(1, sizeof *st);
    if (!st) return PD_ERR_NOMEM;
    s->priv = st;
    int rc = PD_ERR_NOMEM;
    for (int k = 0; k < N_FIXED; k++)
        if (pd_scn_slot_store(st, k, pd_scn_slot_default(k), strdup(ORIGIN_DEFAULT), 0, 0) < 0)
            goto fail;
    s->source = strdup(ORIGIN_DEFAULT);
    if (!s->source) goto fail;
    rc = pd_scenario_finish(s, NULL, 0);
    if (rc < 0) goto fail;
    return 0;

fail:
    pd_scenario_free(s);
    return rc;
}

void pd_scenario_free(pd_scenario* s)
{
    if (!s) return;
    state* st = s->priv;
    if (st) {
        for (int k = 0; k < N_SLOTS; k++) slot_clear(&st->keys[k]);
        free(st);
    }
    pd_scn_free_fields(s);
    free(s->source);
    memset(s, 0, sizeof *s);
}
