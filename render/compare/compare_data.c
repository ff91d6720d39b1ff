/* compare_data.c — two tables compared under per-column rules
 * (compare_data.h): columns paired by name, rows by key or index, a
 * numeric key's grids checked (or interpolated onto their union), each
 * column's largest absolute and relative difference, where, and the first
 * row beyond its rule. */
#include "compare/compare_data.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_KEYS = 8 };

void pdc_data_result_free(pdc_data_result* d)
{
    if (!d) return;
    for (int i = 0; i < d->ncol; i++) {
        free(d->col[i].name);
        free(d->col[i].pt_x);
        free(d->col[i].pt_d);
    }
    free(d->col);
    memset(d, 0, sizeof *d);
}

static int col_index(const pdc_table* t, const char* name)
{
    for (int i = 0; i < t->ncol; i++)
        if (strcmp(t->col[i], name) == 0) return i;
    return -1;
}

typedef struct col_ref {
    const char* name;
    int         index;
} col_ref;

static int cmp_ref(const void* a, const void* b)
{
    const col_ref* x = a;
    const col_ref* y = b;
    int c = strcmp(x->name, y->name);
    return c ? c : x->index - y->index;   // duplicates: the first one first
}

/* t's columns sorted by name, for lookups in O(log n) (NULL when out of memory). */
static col_ref* col_sort(const pdc_table* t)
{
    col_ref* v = malloc(sizeof *v * (size_t)(t->ncol ? t->ncol : 1));
    if (!v) return NULL;
    for (int i = 0; i < t->ncol; i++) v[i] = (col_ref){ t->col[i], i };
    if (t->ncol > 1) qsort(v, (size_t)t->ncol, sizeof *v, cmp_ref);
    return v;
}

/* The first column of that name in the sorted list, or -1. */
static int col_find(const col_ref* v, int n, const char* name)
{
    int lo = 0, hi = n;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (strcmp(v[mid].name, name) < 0) lo = mid + 1;
        else hi = mid;
    }
    return lo < n && strcmp(v[lo].name, name) == 0 ? v[lo].index : -1;
}

static const pdc_cell* cell_at(const pdc_table* t, long row, int col)
{
    return &t->cell[(size_t)row * (size_t)t->ncol + (size_t)col];
}

static int is_num(pdc_cell_type k)
{
    return k == PDC_CELL_INT || k == PDC_CELL_NUM;
}

/* A cell for messages: numbers to 12 digits, text quoted and cut. */
static void cell_str(const pdc_table* t, const pdc_cell* c, char* b, size_t n)
{
    size_t len;
    const char* s;
    switch (pdc_cell_kind(c)) {
    case PDC_CELL_ABSENT: snprintf(b, n, "(absent)"); break;
    case PDC_CELL_EMPTY:  snprintf(b, n, "(empty)"); break;
    case PDC_CELL_NAN:    snprintf(b, n, "NaN"); break;
    case PDC_CELL_INT:    snprintf(b, n, "%lld", (long long)c->i); break;
    case PDC_CELL_NUM:    snprintf(b, n, "%.12g", c->v); break;
    case PDC_CELL_BOOL:   snprintf(b, n, "%s", c->i ? "true" : "false"); break;
    case PDC_CELL_NULL:   snprintf(b, n, "null"); break;
    case PDC_CELL_OBJECT: snprintf(b, n, "%s", c->i ? "[]" : "{}"); break;
    default:
        s = t ? pdc_cell_text(t, c, &len) : "";
        if (!t) len = 0;
        snprintf(b, n, "\"%.*s%s\"", (int)(len > 40 ? 40 : len), s, len > 40 ? "..." : "");
    }
}

/* 1 when the pair passes r; numeric pairs also give d = a - e and rel. */
static int cell_pass(const pdc_table* te, const pdc_cell* ce, const pdc_table* ta, const pdc_cell* ca,
                     const pdc_col_result* r, double* d, double* rel, int* numeric)
{
    pdc_cell_type ke = pdc_cell_kind(ce), ka = pdc_cell_kind(ca);
    *numeric = 0;
    if (is_num(ke) && is_num(ka)) {
        *numeric = 1;
        if (ke == PDC_CELL_INT && ka == PDC_CELL_INT && r->exact_int) {
            *d = (double)ca->i - (double)ce->i;
            *rel = ce->i ? fabs(*d) / fabs((double)ce->i) : *d != 0 ? INFINITY : 0;
            return ce->i == ca->i;
        }
        double ve = pdc_cell_number(ce), va = pdc_cell_number(ca);
        if (isinf(ve) || isinf(va)) {
            *d = ve == va ? 0 : INFINITY;
            *rel = *d;
            return ve == va;
        }
        *d = va - ve;
        double ad = fabs(*d);
        *rel = ve != 0 ? ad / fabs(ve) : ad != 0 ? INFINITY : 0;
        return ad <= r->abs_tol || ad <= r->rel_tol * fabs(ve);
    }
    if (ke != ka) return 0;
    switch (ke) {
    case PDC_CELL_BOOL:
    case PDC_CELL_OBJECT:
        return ce->i == ca->i;
    case PDC_CELL_STR: {
        size_t le, la;
        const char* se = pdc_cell_text(te, ce, &le);
        const char* sa = pdc_cell_text(ta, ca, &la);
        return le == la && memcmp(se, sa, le) == 0;
    }
    default:
        return 1;   // empty, NaN, null, absent: equal to their own kind
    }
}

/* Orders rows by their key cells: numbers by value, before text. */
typedef struct key_sort {
    const pdc_table* t;
    const int*       kc;
    int              nk;
} key_sort;

static int key_cmp_cells(const pdc_table* ta, const pdc_cell* a, const pdc_table* tb, const pdc_cell* b)
{
    int na = is_num(pdc_cell_kind(a)), nb = is_num(pdc_cell_kind(b));
    if (na && nb) {
        double x = pdc_cell_number(a), y = pdc_cell_number(b);
        return x < y ? -1 : x > y;
    }
    if (na != nb) return na ? -1 : 1;
    size_t la, lb;
    const char* sa = pdc_cell_text(ta, a, &la);
    const char* sb = pdc_cell_text(tb, b, &lb);
    int c = memcmp(sa, sb, la < lb ? la : lb);
    if (c) return c;
    if (la != lb) return la < lb ? -1 : 1;
    return (int)pdc_cell_kind(a) - (int)pdc_cell_kind(b);
}

static int key_cmp_rows(const pdc_table* ta, const int* ka, long ra, const pdc_table* tb, const int* kb,
                        long rb, int nk)
{
    for (int i = 0; i < nk; i++) {
        int c = key_cmp_cells(ta, cell_at(ta, ra, ka[i]), tb, cell_at(tb, rb, kb[i]));
        if (c) return c;
    }
    return 0;
}

/* Merge sort of row indices by key (stable: duplicate keys pair in order). */
static void sort_rows(const key_sort* ks, long* v, long* tmp, long n)
{
    if (n < 2) return;
    long h = n / 2;
    sort_rows(ks, v, tmp, h);
    sort_rows(ks, v + h, tmp, n - h);
    long i = 0, j = h, k = 0;
    while (i < h && j < n)
        tmp[k++] = key_cmp_rows(ks->t, ks->kc, v[j], ks->t, ks->kc, v[i], ks->nk) < 0 ? v[j++] : v[i++];
    while (i < h) tmp[k++] = v[i++];
    while (j < n) tmp[k++] = v[j++];
    memcpy(v, tmp, sizeof *v * (size_t)n);
}

static void list_add(char* list, size_t cap, int* count, const char* name)
{
    size_t n = strlen(list);
    (*count)++;
    if (n + 8 >= cap || strstr(list, ", ...")) return;
    if (n && n + strlen(name) + 8 >= cap) {
        snprintf(list + n, cap - n, ", ...");
        list[cap - 1] = 0;
        return;
    }
    if (strstr(list, ", ...")) return;
    snprintf(list + n, cap - n, "%s%s", n ? ", " : "", name);
}

/* Keeps the PDC_DATA_PLOT_POINTS points of largest |d| per bucket, in order. */
static int keep_plot(pdc_col_result* c, const double* x, const double* dv, long m)
{
    if (m <= 0) return 0;
    long P = PDC_DATA_PLOT_POINTS;
    long nb = m < P ? m : P;
    c->pt_x = malloc(sizeof(double) * (size_t)nb);
    c->pt_d = malloc(sizeof(double) * (size_t)nb);
    if (!c->pt_x || !c->pt_d) return -ENOMEM;
    for (long b = 0; b < nb; b++) {
        long lo = b * m / nb, hi = (b + 1) * m / nb, best = lo;
        for (long k = lo; k < hi; k++)
            if (fabs(dv[k]) > fabs(dv[best]) || (isnan(dv[best]) && !isnan(dv[k]))) best = k;
        c->pt_x[b] = x[best];
        c->pt_d[b] = dv[best];
    }
    c->npt = (int)nb;
    return 0;
}

/* Linear interpolation of column col at u on the increasing key kc; *cell
 * the cell itself where u is a sample time.  0 when there is no value
 * (u outside, or a bracket that is not a number). */
static int interp_at(const pdc_table* t, int kc, int col, long* pos, double u, pdc_cell* out,
                     const pdc_cell** cell)
{
    long n = t->nrow;
    while (*pos + 1 < n && pdc_cell_number(cell_at(t, *pos + 1, kc)) <= u) (*pos)++;
    long i = *pos;
    double ti = pdc_cell_number(cell_at(t, i, kc));
    *cell = NULL;
    if (ti == u) {
        *cell = cell_at(t, i, col);
        return 1;
    }
    if (u < ti || i + 1 >= n) return 0;
    const pdc_cell* c0 = cell_at(t, i, col);
    const pdc_cell* c1 = cell_at(t, i + 1, col);
    if (!is_num(pdc_cell_kind(c0)) || !is_num(pdc_cell_kind(c1))) return 0;
    double t1 = pdc_cell_number(cell_at(t, i + 1, kc));
    double w = (u - ti) / (t1 - ti);
    double v0 = pdc_cell_number(c0), v1 = pdc_cell_number(c1);
    memset(out, 0, sizeof *out);
    out->meta = PDC_CELL_NUM;
    out->v = v0 + w * (v1 - v0);
    if (isnan(out->v)) out->meta = PDC_CELL_NAN;
    *cell = out;
    return 1;
}

/* The key's text ("t" or "run,a"); columns of e in ke, of a in ka. */
static int resolve_key(const pdc_table* e, const pdc_table* a, const char* name,
                       const pdc_data_rules* dr, pdc_data_result* d, int* ke, int* ka, int* nk)
{
    *nk = 0;
    if (e->format == PDC_FMT_JSON) return 0;
    const char* spec = pdc_drule_key(dr, name);
    int explicit_key = spec != NULL;
    if (!spec && dr->key) {
        spec = dr->key;
        // --key applies to the files that have the column(s).
        char tmp[128];
        snprintf(tmp, sizeof tmp, "%s", spec);
        char* first = strtok(tmp, ",");
        if (first && (col_index(e, first) < 0 && col_index(a, first) < 0)) spec = NULL;
        else explicit_key = 1;
    }
    if (!spec) {
        if (col_index(e, "t") >= 0 && col_index(a, "t") >= 0) spec = "t";
        else if (col_index(e, "run") >= 0 && col_index(a, "run") >= 0) spec = "run";
        else return 0;
    }
    snprintf(d->key, sizeof d->key, "%s", spec);
    char buf[128];
    snprintf(buf, sizeof buf, "%s", spec);
    for (char* tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        if (*nk == MAX_KEYS) {
            snprintf(d->grid, sizeof d->grid, "more than %d key columns in '%.80s'", MAX_KEYS, spec);
            return 1;
        }
        int ie = col_index(e, tok), ia = col_index(a, tok);
        if (ie < 0 || ia < 0) {
            snprintf(d->grid, sizeof d->grid, "key column '%.60s'%s is not in %s", tok,
                     explicit_key ? "" : " (default)", ie < 0 && ia < 0 ? "either file" : ie < 0 ? "EXPECTED" : "ACTUAL");
            return 1;
        }
        ke[*nk] = ie;
        ka[*nk] = ia;
        (*nk)++;
    }
    return 0;
}

static int numeric_column(const pdc_table* t, int c)
{
    for (long i = 0; i < t->nrow; i++)
        if (!is_num(pdc_cell_kind(cell_at(t, i, c)))) return 0;
    return 1;
}

static long increasing_until(const pdc_table* t, int c)
{
    for (long i = 1; i < t->nrow; i++)
        if (!(pdc_cell_number(cell_at(t, i, c)) > pdc_cell_number(cell_at(t, i - 1, c)))) return i;
    return -1;
}

typedef struct plan {
    long  n;          // points compared
    long* re;         // EXPECTED row per point (-1: interpolated)
    long* ra;         // ACTUAL row per point
    double* u;        // key per point (NAN without a numeric key)
} plan;

/* The row pairs (or union times) to compare; d->grid set when the grids differ. */
static int make_plan(const pdc_table* e, const pdc_table* a, const pdc_data_rules* dr, pdc_data_result* d,
                     const int* ke, const int* ka, int nk, plan* pl)
{
    long ne = e->nrow, na = a->nrow, cap = ne + na + 1;
    pl->re = malloc(sizeof(long) * (size_t)cap);
    pl->ra = malloc(sizeof(long) * (size_t)cap);
    pl->u = malloc(sizeof(double) * (size_t)cap);
    if (!pl->re || !pl->ra || !pl->u) return -ENOMEM;
    pl->n = 0;
    if (nk == 0) {
        long n = ne < na ? ne : na;
        for (long i = 0; i < n; i++) {
            pl->re[i] = pl->ra[i] = i;
            pl->u[i] = (double)(i + 1);
        }
        pl->n = n;
        d->rows_only_e = ne - n;
        d->rows_only_a = na - n;
        return 0;
    }
    // A time column is a sample grid (same times, or interpolated); any
    // other key (a run index, swept parameters) pairs rows by equal values.
    int timeish = strcmp(d->key, "t") == 0 || strcmp(d->key, "time") == 0 || dr->interpolate;
    if (nk == 1 && timeish && numeric_column(e, ke[0]) && numeric_column(a, ka[0])) {
        d->numeric_key = 1;
        long diff_at = -1;
        for (long i = 0; i < (ne < na ? ne : na) && diff_at < 0; i++)
            if (pdc_cell_number(cell_at(e, i, ke[0])) != pdc_cell_number(cell_at(a, i, ka[0]))) diff_at = i;
        if (diff_at < 0 && ne == na) {
            for (long i = 0; i < ne; i++) {
                pl->re[i] = pl->ra[i] = i;
                pl->u[i] = pdc_cell_number(cell_at(e, i, ke[0]));
            }
            pl->n = ne;
            if (ne) {
                d->key_lo = pl->u[0];
                d->key_hi = pl->u[ne - 1];
            }
            return 0;
        }
        d->grid_differs = 1;
        double e0 = ne ? pdc_cell_number(cell_at(e, 0, ke[0])) : NAN, e1 = ne ? pdc_cell_number(cell_at(e, ne - 1, ke[0])) : NAN;
        double a0 = na ? pdc_cell_number(cell_at(a, 0, ka[0])) : NAN, a1 = na ? pdc_cell_number(cell_at(a, na - 1, ka[0])) : NAN;
        int k = snprintf(d->grid, sizeof d->grid, "sample grids differ: EXPECTED %ld rows (%s %.6g .. %.6g), "
                         "ACTUAL %ld rows (%.6g .. %.6g)", ne, d->key, e0, e1, na, a0, a1);
        if (diff_at >= 0 && k > 0 && (size_t)k < sizeof d->grid)
            k += snprintf(d->grid + k, sizeof d->grid - (size_t)k, "; first at row %ld: %.12g vs %.12g",
                          diff_at + 1, pdc_cell_number(cell_at(e, diff_at, ke[0])),
                          pdc_cell_number(cell_at(a, diff_at, ka[0])));
        if (!dr->interpolate) {
            if (k > 0 && (size_t)k < sizeof d->grid)
                snprintf(d->grid + k, sizeof d->grid - (size_t)k, " (--interpolate compares on the union of the times)");
            return 0;
        }
        long ie = increasing_until(e, ke[0]), ia = increasing_until(a, ka[0]);
        if (ie >= 0 || ia >= 0 || !ne || !na) {
            if (k > 0 && (size_t)k < sizeof d->grid)
                snprintf(d->grid + k, sizeof d->grid - (size_t)k, "; cannot interpolate: %s not increasing%s",
                         ie >= 0 || !ne ? "EXPECTED's key" : "ACTUAL's key", "");
            return 0;
        }
        // The union of both grids inside the common range; times outside are unmatched.
        d->interpolated = 1;
        double lo = e0 > a0 ? e0 : a0, hi = e1 < a1 ? e1 : a1;
        d->key_lo = lo;
        d->key_hi = hi;
        long i = 0, j = 0;
        while (i < ne || j < na) {
            double ue = i < ne ? pdc_cell_number(cell_at(e, i, ke[0])) : INFINITY;
            double ua = j < na ? pdc_cell_number(cell_at(a, j, ka[0])) : INFINITY;
            double u = ue < ua ? ue : ua;
            int from_e = ue == u, from_a = ua == u;
            if (u < lo || u > hi) {
                if (from_e && !from_a) d->rows_only_e++;
                if (from_a && !from_e) d->rows_only_a++;
            } else {
                pl->re[pl->n] = from_e ? i : -1;
                pl->ra[pl->n] = from_a ? j : -1;
                pl->u[pl->n++] = u;
            }
            if (from_e) i++;
            if (from_a) j++;
        }
        return 0;
    }
    // Text or several key columns: rows paired by equal keys.
    long* se = malloc(sizeof(long) * (size_t)(ne + 1));
    long* sa = malloc(sizeof(long) * (size_t)(na + 1));
    long* tmp = malloc(sizeof(long) * (size_t)(cap));
    int r = 0;
    if (!se || !sa || !tmp) {
        r = -ENOMEM;
        goto done;
    }
    for (long i = 0; i < ne; i++) se[i] = i;
    for (long i = 0; i < na; i++) sa[i] = i;
    key_sort kse = { e, ke, nk }, ksa = { a, ka, nk };
    sort_rows(&kse, se, tmp, ne);
    sort_rows(&ksa, sa, tmp, na);
    long i = 0, j = 0;
    while (i < ne || j < na) {
        int c = i >= ne ? 1 : j >= na ? -1 : key_cmp_rows(e, ke, se[i], a, ka, sa[j], nk);
        if (c == 0) {
            pl->re[pl->n] = se[i++];
            pl->ra[pl->n++] = sa[j++];
        } else if (c < 0) {
            if (!d->rows_only_e++) {
                char kb[80];
                cell_str(e, cell_at(e, se[i], ke[0]), kb, sizeof kb);
                snprintf(d->grid, sizeof d->grid, "rows without a partner; the first only in EXPECTED: row %ld, "
                         "%.40s = %s", se[i] + 1, e->col[ke[0]], kb);
            }
            i++;
        } else {
            if (!d->rows_only_a++ && !d->rows_only_e) {
                char kb[80];
                cell_str(a, cell_at(a, sa[j], ka[0]), kb, sizeof kb);
                snprintf(d->grid, sizeof d->grid, "rows without a partner; the first only in ACTUAL: row %ld, "
                         "%.40s = %s", sa[j] + 1, a->col[ka[0]], kb);
            }
            j++;
        }
    }
    // Report in EXPECTED's row order (each EXPECTED row is paired at most once).
    for (long k = 0; k < ne; k++) tmp[k] = -1;
    for (long k = 0; k < pl->n; k++) tmp[pl->re[k]] = pl->ra[k];
    pl->n = 0;
    for (long k = 0; k < ne; k++)
        if (tmp[k] >= 0) {
            pl->re[pl->n] = k;
            pl->ra[pl->n++] = tmp[k];
        }
    for (long k = 0; k < pl->n; k++) pl->u[k] = NAN;
done:
    free(se);
    free(sa);
    free(tmp);
    return r;
}

static double key_of(const pdc_table* e, const pdc_data_result* d, const plan* pl, long k)
{
    (void)e;
    return d->numeric_key ? pl->u[k] : NAN;
}

/* One column over the plan. */
static int compare_column(const pdc_table* e, const pdc_table* a, int ce, int ca, const int* ke,
                          const int* ka, const plan* pl, pdc_data_result* d, pdc_col_result* c,
                          double* px, double* pd)
{
    long m = 0;
    long pe = 0, pa = 0;
    for (long k = 0; k < pl->n; k++) {
        const pdc_cell *xe, *xa;
        pdc_cell ve, va;
        if (d->interpolated) {
            if (!interp_at(e, ke[0], ce, &pe, pl->u[k], &ve, &xe)) continue;
            if (!interp_at(a, ka[0], ca, &pa, pl->u[k], &va, &xa)) continue;
        } else {
            xe = cell_at(e, pl->re[k], ce);
            xa = cell_at(a, pl->ra[k], ca);
        }
        double dv = 0, rel = 0;
        int numeric = 0;
        int pass = cell_pass(e, xe, a, xa, c, &dv, &rel, &numeric);
        c->ncompared++;
        double key = key_of(e, d, pl, k);
        long row = d->interpolated ? (pl->re[k] >= 0 ? pl->re[k] : -1) : pl->re[k];
        if (numeric) {
            double ad = fabs(dv);
            if (ad > c->max_abs || (c->max_abs_row < 0 && ad > 0)) {
                c->max_abs = ad;
                c->max_abs_row = row;
                c->max_abs_key = key;
            }
            if (rel > c->max_rel) {
                c->max_rel = rel;
                c->max_rel_row = row;
                c->max_rel_key = key;
            }
            px[m] = d->numeric_key ? key : (double)(row + 1);
            pd[m++] = dv;
        }
        if (!pass) {
            c->nfail++;
            if (numeric) c->nnumeric_fail++;
            if (c->first_row < 0 && c->nfail == 1) {
                c->first_row = row;
                c->first_key = key;
                char be[80], ba[80];
                cell_str(e, xe, be, sizeof be);
                cell_str(a, xa, ba, sizeof ba);
                snprintf(c->first, sizeof c->first, "expected %s, actual %s", be, ba);
                if (row < 0) c->first_row = -2;   // an interpolated time
            }
        }
    }
    if (c->nfail && e->format != PDC_FMT_JSON && m > 0) return keep_plot(c, px, pd, m);
    return 0;
}

static int ignored(const pdc_data_rules* dr, const char* name, const char* col)
{
    const pdc_drule* r = pdc_drule_match(dr, name, col);
    return r && r->ignore;
}

int pdc_data_compare(const pdc_table* e, const pdc_table* a, const char* name,
                     const pdc_data_rules* dr, pdc_data_result* d, char* err, size_t errlen)
{
    memset(d, 0, sizeof *d);
    d->format = e->format;
    d->nrow_e = e->nrow;
    d->nrow_a = a->nrow;
    int ke[MAX_KEYS], ka[MAX_KEYS], nk = 0;
    plan pl = { 0, NULL, NULL, NULL };
    double* px = NULL;
    double* pd = NULL;
    int r = 0;
    // Columns on one side only.
    col_ref* se = col_sort(e);
    col_ref* sa = col_sort(a);
    if (!se || !sa) {
        r = -ENOMEM;
        goto done;
    }
    // (a column a rule ignores may be on one side only: timings of stages that did not run)
    for (int i = 0; i < e->ncol; i++)
        if (col_find(sa, a->ncol, e->col[i]) < 0 && !ignored(dr, name, e->col[i]))
            list_add(d->only_e, sizeof d->only_e, &d->ncol_only_e, e->col[i]);
    for (int i = 0; i < a->ncol; i++)
        if (col_find(se, e->ncol, a->col[i]) < 0 && !ignored(dr, name, a->col[i]))
            list_add(d->only_a, sizeof d->only_a, &d->ncol_only_a, a->col[i]);
    if (resolve_key(e, a, name, dr, d, ke, ka, &nk)) {
        d->grid_differs = 1;
        goto done;
    }
    if ((r = make_plan(e, a, dr, d, ke, ka, nk, &pl)) < 0) goto done;
    if (d->grid_differs && !d->interpolated) goto done;
    d->npaired = pl.n;
    px = malloc(sizeof(double) * (size_t)(pl.n + 1));
    pd = malloc(sizeof(double) * (size_t)(pl.n + 1));
    d->col = calloc((size_t)(e->ncol ? e->ncol : 1), sizeof *d->col);
    if (!px || !pd || !d->col) {
        r = -ENOMEM;
        goto done;
    }
    for (int i = 0; i < e->ncol; i++) {
        int ia = col_find(sa, a->ncol, e->col[i]);
        if (ia < 0) continue;
        pdc_col_result* c = &d->col[d->ncol++];
        if (!(c->name = strdup(e->col[i]))) {
            r = -ENOMEM;
            goto done;
        }
        const pdc_drule* ru = pdc_drule_match(dr, name, e->col[i]);
        c->abs_tol = ru && ru->abs_tol >= 0 ? ru->abs_tol : dr->abs_tol;
        c->rel_tol = ru && ru->rel_tol >= 0 ? ru->rel_tol : dr->rel_tol;
        c->exact_int = !ru || (ru->abs_tol < 0 && ru->rel_tol < 0);
        c->ignored = ru && ru->ignore;
        c->rule_line = ru ? ru->line : 0;
        c->max_abs_row = c->max_rel_row = c->first_row = -1;
        c->max_abs_key = c->max_rel_key = c->first_key = NAN;
        if (c->ignored) continue;
        if ((r = compare_column(e, a, i, ia, ke, ka, &pl, d, c, px, pd)) < 0) goto done;
        if (c->nfail) d->ncol_fail++;
    }
done:
    free(se);
    free(sa);
    free(pl.re);
    free(pl.ra);
    free(pl.u);
    free(px);
    free(pd);
    if (r == -ENOMEM) snprintf(err, errlen, "%s: out of memory", name);
    pdc_one_line(d->grid);
    pdc_one_line(d->only_e);
    pdc_one_line(d->only_a);
    for (int i = 0; i < d->ncol; i++) pdc_one_line(d->col[i].first);
    return r;
}

int pdc_data_pass(const pdc_data_result* d)
{
    return (!d->grid_differs || d->interpolated) && !d->rows_only_e && !d->rows_only_a
           && !d->ncol_only_e && !d->ncol_only_a && !d->ncol_fail;
}
