/* compare_json.c — a JSON document (json-c) into a one-row table whose
 * columns are its leaves' key paths: object keys joined by '.', array
 * elements by their index ("timings_s.total", "torque_switch_times.0.3");
 * a document that is a bare value has the one column "$".  Empty objects
 * and arrays are leaves of their own kind.  Nesting is bounded by
 * PDC_DATA_MAX_DEPTH (the tokener's depth), leaves by PDC_DATA_MAX_COLS. */
#include "compare/compare_table.h"

#include <errno.h>
#include <json-c/json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct json_walk {
    pdc_table* t;
    size_t     capcell;
    char*      path;       // current key path (cap bytes)
    size_t     cap;
} json_walk;

static int add_leaf(json_walk* w, size_t plen, json_object* o)
{
    pdc_table* t = w->t;
    const char* nm = plen ? w->path : "$";
    int r = pdc_tbl_add_col(t, nm, plen ? plen : 1);
    if (r < 0) return r;
    if ((size_t)t->ncol > w->capcell) {
        size_t cap = w->capcell ? 2 * w->capcell : 256;
        pdc_cell* v = realloc(t->cell, sizeof *v * cap);
        if (!v) return -ENOMEM;
        t->cell = v;
        w->capcell = cap;
    }
    pdc_cell* c = &t->cell[t->ncol - 1];
    memset(c, 0, sizeof *c);
    switch (json_object_get_type(o)) {
    case json_type_null:
        c->meta = PDC_CELL_NULL;
        break;
    case json_type_boolean:
        c->meta = PDC_CELL_BOOL;
        c->i = json_object_get_boolean(o);
        break;
    case json_type_int: {
        // Beyond int64 json-c keeps a uint64: compare it as a number.
        int64_t v = json_object_get_int64(o);
        if (v == INT64_MAX && json_object_get_uint64(o) > (uint64_t)INT64_MAX) {
            c->meta = PDC_CELL_NUM;
            c->v = (double)json_object_get_uint64(o);
        } else {
            c->meta = PDC_CELL_INT;
            c->i = v;
        }
        break;
    }
    case json_type_double: {
        double v = json_object_get_double(o);
        if (isnan(v)) {
            c->meta = PDC_CELL_NAN;
        } else {
            c->meta = PDC_CELL_NUM;
            c->v = v;
        }
        break;
    }
    case json_type_string: {
        size_t n = (size_t)json_object_get_string_len(o);
        uint32_t off = 0;
        if (n && (r = pdc_tbl_text(t, json_object_get_string(o), n, &off)) < 0) return r;
        c->off = off;
        c->meta = (uint32_t)(n << 4) | PDC_CELL_STR;
        break;
    }
    case json_type_array:
        c->meta = PDC_CELL_OBJECT;
        c->i = 1;
        break;
    default:
        c->meta = PDC_CELL_OBJECT;
        break;
    }
    return 0;
}

static int path_append(json_walk* w, size_t plen, const char* key, size_t klen)
{
    size_t need = plen + klen + 2;
    if (need > w->cap) {
        size_t cap = w->cap ? w->cap : 256;
        while (cap < need) cap *= 2;
        char* p = realloc(w->path, cap);
        if (!p) return -ENOMEM;
        w->path = p;
        w->cap = cap;
    }
    if (plen) w->path[plen++] = '.';
    memcpy(w->path + plen, key, klen);
    w->path[plen + klen] = 0;
    return 0;
}

static int walk(json_walk* w, size_t plen, json_object* o)
{
    int r = 0;
    if (json_object_is_type(o, json_type_object) && json_object_object_length(o) > 0) {
        json_object_object_foreach(o, k, v) {
            if ((r = path_append(w, plen, k, strlen(k))) < 0) return r;
            if ((r = walk(w, strlen(w->path), v)) < 0) return r;
            w->path[plen] = 0;
        }
        return 0;
    }
    if (json_object_is_type(o, json_type_array) && json_object_array_length(o) > 0) {
        size_t n = json_object_array_length(o);
        for (size_t i = 0; i < n; i++) {
            char idx[32];
            int k = snprintf(idx, sizeof idx, "%zu", i);
            if ((r = path_append(w, plen, idx, (size_t)k)) < 0) return r;
            if ((r = walk(w, strlen(w->path), json_object_array_get_idx(o, i))) < 0) return r;
            w->path[plen] = 0;
        }
        return 0;
    }
    return add_leaf(w, plen, o);
}

int pdc_json_parse(const char* name, const char* s, size_t n, pdc_table* t, char* err, size_t errlen)
{
    if (n > (size_t)INT32_MAX) return -E2BIG;
    json_tokener* tok = json_tokener_new_ex(PDC_DATA_MAX_DEPTH);
    if (!tok) return -ENOMEM;
    json_object* root = json_tokener_parse_ex(tok, s, (int)n);
    enum json_tokener_error je = json_tokener_get_error(tok);
    size_t used = json_tokener_get_parse_end(tok);
    int r = 0;
    if (je == json_tokener_continue || (!root && je == json_tokener_success)) {
        snprintf(err, errlen, "%s: JSON ends early at byte %zu (truncated file?)", name, n);
        r = -EINVAL;
    } else if (je != json_tokener_success) {
        snprintf(err, errlen, "%s: not JSON at byte %zu: %s%s", name, used, json_tokener_error_desc(je),
                 je == json_tokener_error_depth ? " (nested deeper than 64)" : "");
        r = -EINVAL;
    } else {
        for (size_t i = used; i < n && r == 0; i++)
            if (s[i] != ' ' && s[i] != '\n' && s[i] != '\r' && s[i] != '\t') {
                snprintf(err, errlen, "%s: text after the JSON document at byte %zu", name, i);
                r = -EINVAL;
            }
    }
    json_tokener_free(tok);
    if (r == 0) {
        json_walk w = { t, 0, NULL, 0 };
        t->nrow = 1;
        r = walk(&w, 0, root);
        free(w.path);
        if (r == -E2BIG) snprintf(err, errlen, "%s: more than %d values: too big to compare", name,
                                  PDC_DATA_MAX_COLS);
    }
    json_object_put(root);
    return r;
}
