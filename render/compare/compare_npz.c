/* compare_npz.c — numpy's .npz (a zip of .npy arrays, stored or deflated,
 * zip64 too) into a table: a 1-D array is a column named after it, a 2-D
 * array one column per index "name[j]", a 0-d array one row.  Shorter
 * arrays leave absent cells.  Types: little or big endian f4, f8, i1..i8,
 * u1..u8, b1; anything else is refused with its dtype named.  Every size
 * and offset is checked against the file before it is used. */
#include "compare/compare_table.h"

#include <errno.h>
#include <libdeflate.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rd(const unsigned char* p, int n)
{
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; i--) v = v << 8 | p[i];
    return v;
}

typedef struct npy_array {
    char*    name;       // without .npy (owned)
    char     kind;       // 'f', 'i', 'u', 'b'
    int      size;       // bytes per element
    int      big;        // 1: big endian
    int      fortran;
    int      ndim;
    uint64_t shape[2];
    const unsigned char* data;
    unsigned char* own;  // inflated bytes (owned, NULL when stored)
} npy_array;

static int bad(char* err, size_t errlen, const char* name, const char* what)
{
    snprintf(err, errlen, "%s: not a readable NPZ file: %s", name, what);
    return -EINVAL;
}

/* The .npy header dict's fields. */
static int npy_header(const char* name, const char* member, const unsigned char* b, uint64_t n,
                      npy_array* a, char* err, size_t errlen)
{
    char what[300];
    if (n < 10 || memcmp(b, "\x93NUMPY", 6) != 0) {
        snprintf(what, sizeof what, "%.200s is not a .npy array", member);
        return bad(err, errlen, name, what);
    }
    int major = b[6];
    uint64_t hl = major == 1 ? rd(b + 8, 2) : rd(b + 8, 4);
    uint64_t start = major == 1 ? 10 : 12;
    if (major < 1 || major > 3 || hl > 65536 || start + hl > n) {
        snprintf(what, sizeof what, "%.200s: bad .npy header", member);
        return bad(err, errlen, name, what);
    }
    char h[65537];
    memcpy(h, b + start, (size_t)hl);
    h[hl] = 0;
    const char* d = strstr(h, "'descr'");
    const char* f = strstr(h, "'fortran_order'");
    const char* s = strstr(h, "'shape'");
    char descr[32] = "";
    if (d) sscanf(d + 7, " : '%31[^']'", descr);
    if (!d || !f || !s || !descr[0]) {
        snprintf(what, sizeof what, "%.200s: .npy header without descr, fortran_order or shape", member);
        return bad(err, errlen, name, what);
    }
    char bo = descr[0], k = descr[1];
    int sz = atoi(descr + 2);
    int ok = (bo == '<' || bo == '>' || bo == '|' || bo == '=')
             && ((k == 'f' && (sz == 4 || sz == 8)) || ((k == 'i' || k == 'u') && (sz == 1 || sz == 2 || sz == 4 || sz == 8))
                 || (k == 'b' && sz == 1));
    if (!ok || strlen(descr) > 4) {
        snprintf(err, errlen, "%s: array %.200s has dtype '%s': only numbers (f4, f8, i1..i8, u1..u8, b1) "
                 "are compared", name, a->name, descr);
        return -EINVAL;
    }
    a->kind = k;
    a->size = sz;
    a->big = bo == '>';
    char fo[8] = "";
    sscanf(f + 15, " : %7[A-Za-z]", fo);
    a->fortran = strcmp(fo, "True") == 0;
    const char* p = strchr(s, '(');
    const char* q = p ? strchr(p, ')') : NULL;
    if (!p || !q) {
        snprintf(what, sizeof what, "%.200s: bad shape", member);
        return bad(err, errlen, name, what);
    }
    a->ndim = 0;
    uint64_t total = 1;
    for (p++; p < q;) {
        while (p < q && (*p == ' ' || *p == ',')) p++;
        if (p >= q) break;
        char* end;
        unsigned long long v = strtoull(p, &end, 10);
        if (end == p || a->ndim == 2) {
            snprintf(err, errlen, "%s: array %.200s: shape %.*s: only 0-, 1- and 2-D arrays are compared",
                     name, a->name, (int)(q - s), s);
            return -EINVAL;
        }
        if (v > (unsigned long long)PDC_DATA_MAX_CELLS) {
            snprintf(err, errlen, "%s: array %.200s: %llu elements: too big to compare", name, a->name, v);
            return -E2BIG;
        }
        a->shape[a->ndim++] = v;
        total *= v;
        if (total > (uint64_t)PDC_DATA_MAX_CELLS) {
            snprintf(err, errlen, "%s: array %.200s: more than %d elements: too big to compare", name,
                     a->name, PDC_DATA_MAX_CELLS);
            return -E2BIG;
        }
        p = end;
    }
    if (start + hl + total * (uint64_t)sz > n) {
        snprintf(err, errlen, "%s: array %.200s: %llu elements of %d bytes but %llu bytes of data "
                 "(truncated file?)", name, a->name, (unsigned long long)total, sz,
                 (unsigned long long)(n - start - hl));
        return -EINVAL;
    }
    a->data = b + start + hl;
    return 0;
}

static double npy_value(const npy_array* a, uint64_t k, int* is_int, int64_t* iv)
{
    unsigned char tmp[8];
    const unsigned char* p = a->data + k * (uint64_t)a->size;
    for (int i = 0; i < a->size; i++) tmp[i] = p[a->big ? a->size - 1 - i : i];
    uint64_t u = rd(tmp, a->size);
    *is_int = a->kind != 'f';
    if (a->kind == 'f') {
        if (a->size == 8) {
            double d;
            memcpy(&d, &u, 8);
            return d;
        }
        uint32_t u32 = (uint32_t)u;
        float f;
        memcpy(&f, &u32, 4);
        return (double)f;
    }
    if (a->kind == 'i' && a->size < 8 && (u >> (8 * a->size - 1)) & 1) u |= ~0ull << (8 * a->size);
    if (a->kind == 'u' && u > (uint64_t)INT64_MAX) {
        *is_int = 0;
        return (double)u;
    }
    *iv = (int64_t)u;
    return (double)*iv;
}

int pdc_npz_parse(const char* name, const unsigned char* b, size_t n, pdc_table* t, char* err,
                  size_t errlen)
{
    // The end of central directory record: within the last 64 KiB + 22 bytes.
    long eocd = -1;
    for (long i = (long)n - 22; i >= 0 && i >= (long)n - 22 - 65535; i--)
        if (memcmp(b + i, "PK\x05\x06", 4) == 0) {
            eocd = i;
            break;
        }
    if (eocd < 0) return bad(err, errlen, name, "no zip directory (truncated file?)");
    uint64_t count = rd(b + eocd + 10, 2), cdsize = rd(b + eocd + 12, 4), cdoff = rd(b + eocd + 16, 4);
    if ((count == 0xFFFF || cdoff == 0xFFFFFFFFu) && eocd >= 20 && memcmp(b + eocd - 20, "PK\x06\x07", 4) == 0) {
        uint64_t z = rd(b + eocd - 20 + 8, 8);
        if (z + 56 > n || memcmp(b + z, "PK\x06\x06", 4) != 0) return bad(err, errlen, name, "bad zip64 directory");
        count = rd(b + z + 32, 8);
        cdsize = rd(b + z + 40, 8);
        cdoff = rd(b + z + 48, 8);
    }
    if (cdoff > n || cdsize > n - cdoff) return bad(err, errlen, name, "zip directory outside the file");
    if (count > (uint64_t)PDC_DATA_MAX_COLS) return bad(err, errlen, name, "too many members");
    npy_array* arr = calloc(count ? count : 1, sizeof *arr);
    if (!arr) return -ENOMEM;
    int na = 0, r = 0;
    uint64_t p = cdoff;
    struct libdeflate_decompressor* dec = NULL;
    for (uint64_t e = 0; e < count && r == 0; e++) {
        if (p + 46 > cdoff + cdsize || memcmp(b + p, "PK\x01\x02", 4) != 0) {
            r = bad(err, errlen, name, "bad zip directory entry");
            break;
        }
        unsigned method = (unsigned)rd(b + p + 10, 2);
        uint64_t csize = rd(b + p + 20, 4), usize = rd(b + p + 24, 4);
        uint64_t nl = rd(b + p + 28, 2), xl = rd(b + p + 30, 2), cl = rd(b + p + 32, 2);
        uint64_t loff = rd(b + p + 42, 4);
        if (p + 46 + nl + xl + cl > cdoff + cdsize) {
            r = bad(err, errlen, name, "bad zip directory entry");
            break;
        }
        const unsigned char* nm = b + p + 46;
        // zip64 sizes and offset in the extra field, in this order, where the 32-bit ones are full.
        for (uint64_t x = 0; x + 4 <= xl;) {
            const unsigned char* xp = b + p + 46 + nl + x;
            uint64_t id = rd(xp, 2), len = rd(xp + 2, 2);
            if (x + 4 + len > xl) break;
            if (id == 1) {
                uint64_t q = 4;
                if (usize == 0xFFFFFFFFu && q + 8 <= 4 + len) { usize = rd(xp + q, 8); q += 8; }
                if (csize == 0xFFFFFFFFu && q + 8 <= 4 + len) { csize = rd(xp + q, 8); q += 8; }
                if (loff == 0xFFFFFFFFu && q + 8 <= 4 + len) { loff = rd(xp + q, 8); q += 8; }
            }
            x += 4 + len;
        }
        p += 46 + nl + xl + cl;
        if (nl < 4 || memcmp(nm + nl - 4, ".npy", 4) != 0) continue;   // not an array
        npy_array* a = &arr[na];
        if (!(a->name = strndup((const char*)nm, (size_t)(nl - 4)))) {
            r = -ENOMEM;
            break;
        }
        na++;
        if (loff + 30 > n || memcmp(b + loff, "PK\x03\x04", 4) != 0) {
            r = bad(err, errlen, name, "bad local header (truncated file?)");
            break;
        }
        uint64_t data = loff + 30 + rd(b + loff + 26, 2) + rd(b + loff + 28, 2);
        if (data > n || csize > n - data) {
            r = bad(err, errlen, name, "member data past the end (truncated file?)");
            break;
        }
        const unsigned char* mb = b + data;
        uint64_t mlen = csize;
        if (method == 8) {
            if (usize > (uint64_t)PDC_DATA_MAX_BYTES) {
                snprintf(err, errlen, "%s: array %.200s inflates to %llu bytes: too big to compare",
                         name, a->name, (unsigned long long)usize);
                r = -E2BIG;
                break;
            }
            if (!dec && !(dec = libdeflate_alloc_decompressor())) {
                r = -ENOMEM;
                break;
            }
            if (!(a->own = malloc(usize ? usize : 1))) {
                r = -ENOMEM;
                break;
            }
            size_t got = 0;
            if (libdeflate_deflate_decompress(dec, mb, (size_t)csize, a->own, (size_t)usize, &got)
                    != LIBDEFLATE_SUCCESS || got != usize) {
                r = bad(err, errlen, name, "a deflated member does not inflate (corrupt file?)");
                break;
            }
            mb = a->own;
            mlen = usize;
        } else if (method != 0) {
            r = bad(err, errlen, name, "a member compressed other than stored or deflate");
            break;
        }
        char member[256];
        snprintf(member, sizeof member, "%.200s.npy", a->name);
        r = npy_header(name, member, mb, mlen, a, err, errlen);
    }
    libdeflate_free_decompressor(dec);
    // Columns, rows, cells.
    uint64_t nrow = 0, ncell = 0;
    for (int i = 0; r == 0 && i < na; i++) {
        npy_array* a = &arr[i];
        uint64_t rows = a->ndim == 0 ? 1 : a->shape[0];
        uint64_t cols = a->ndim == 2 ? a->shape[1] : 1;
        if (rows > nrow) nrow = rows;
        ncell += cols;
        if (ncell > (uint64_t)PDC_DATA_MAX_COLS) r = bad(err, errlen, name, "too many columns");
        for (uint64_t j = 0; r == 0 && j < cols; j++) {
            char cn[300];
            int k = a->ndim == 2 ? snprintf(cn, sizeof cn, "%.200s[%llu]", a->name, (unsigned long long)j)
                                 : snprintf(cn, sizeof cn, "%.200s", a->name);
            r = pdc_tbl_add_col(t, cn, (size_t)k);
        }
    }
    if (r == 0 && nrow * (uint64_t)t->ncol > (uint64_t)PDC_DATA_MAX_CELLS) {
        snprintf(err, errlen, "%s: more than %d values: too big to compare", name, PDC_DATA_MAX_CELLS);
        r = -E2BIG;
    }
    if (r == 0 && t->ncol && nrow && !(t->cell = calloc(nrow * (uint64_t)t->ncol, sizeof *t->cell))) r = -ENOMEM;
    if (r == 0) {
        t->nrow = (long)nrow;
        int col = 0;
        for (int i = 0; i < na; i++) {
            npy_array* a = &arr[i];
            uint64_t rows = a->ndim == 0 ? 1 : a->shape[0];
            uint64_t cols = a->ndim == 2 ? a->shape[1] : 1;
            for (uint64_t j = 0; j < cols; j++, col++)
                for (uint64_t k = 0; k < nrow; k++) {
                    pdc_cell* c = &t->cell[k * (uint64_t)t->ncol + (uint64_t)col];
                    if (k >= rows) {
                        c->meta = PDC_CELL_ABSENT;
                        continue;
                    }
                    uint64_t idx = a->ndim < 2 ? k : a->fortran ? j * rows + k : k * cols + j;
                    int is_int = 0;
                    int64_t iv = 0;
                    double v = npy_value(a, idx, &is_int, &iv);
                    if (is_int) {
                        c->meta = PDC_CELL_INT;
                        c->i = iv;
                    } else if (isnan(v)) {
                        c->meta = PDC_CELL_NAN;
                    } else {
                        c->meta = PDC_CELL_NUM;
                        c->v = v;
                    }
                }
        }
    }
    for (int i = 0; i < na; i++) {
        free(arr[i].name);
        free(arr[i].own);
    }
    free(arr);
    return r;
}
