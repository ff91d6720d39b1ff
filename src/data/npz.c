#include "data/npz.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

enum { NPY_ALIGN = 64, MAX_NAME = 200 };
#define Z32 0xFFFFFFFFu

typedef struct zentry {
    uint32_t crc;
    uint64_t size;    // bytes of the .npy (stored = compressed size)
    uint64_t offset;  // of its local header
} zentry;

typedef struct out {
    FILE*    fp;
    uint64_t pos;     // bytes written
    int      err;
} out;

static void put(out* o, const void* p, size_t n)
{
    if (o->err) return;
    if (n && fwrite(p, 1, n, o->fp) != n) o->err = errno ? errno : EIO;
    o->pos += n;
}

static void le16(uint8_t* b, unsigned v) { b[0] = (uint8_t)v; b[1] = (uint8_t)(v >> 8); }
static void le32(uint8_t* b, uint32_t v) { for (int i = 0; i < 4; i++) b[i] = (uint8_t)(v >> 8 * i); }
static void le64(uint8_t* b, uint64_t v) { for (int i = 0; i < 8; i++) b[i] = (uint8_t)(v >> 8 * i); }

static int little_endian(void)
{
    const uint16_t probe = 1;
    return *(const uint8_t*)&probe == 1;
}

/* The .npy header: magic, version 1.0, and the dict padded to NPY_ALIGN. */
static size_t npy_header(uint8_t* h, size_t cap, long n)
{
    char dict[128];
    int dl = snprintf(dict, sizeof dict, "{'descr': '%cf8', 'fortran_order': False, 'shape': (%ld,), }",
                      little_endian() ? '<' : '>', n);
    size_t total = (10 + (size_t)dl + 1 + NPY_ALIGN - 1) / NPY_ALIGN * NPY_ALIGN;
    if (total > cap) return 0;
    memcpy(h, "\x93NUMPY\x01\x00", 8);
    le16(h + 8, (unsigned)(total - 10));
    memcpy(h + 10, dict, (size_t)dl);
    memset(h + 10 + dl, ' ', total - 10 - (size_t)dl - 1);
    h[total - 1] = '\n';
    return total;
}

int pd_npz_write(FILE* fp, int ncol, const char* const* name, const double* const* col, long n)
{
    if (ncol < 0 || n < 0) return -EINVAL;
    zentry* ze = calloc((size_t)(ncol > 0 ? ncol : 1), sizeof *ze);
    if (!ze) return -ENOMEM;
    out o = { fp, 0, 0 };
    uint8_t hdr[256], lh[30 + MAX_NAME + 4 + 20];
    char fname[MAX_NAME + 8];
    const uint16_t date = (0 << 9) | (1 << 5) | 1;  // 1980-01-01: no clock in the bytes
    int rc = 0;
    for (int c = 0; c < ncol; c++) {
        int nl = snprintf(fname, sizeof fname, "%s.npy", name[c]);
        if (nl <= 4 || nl > MAX_NAME) {
            rc = -ENAMETOOLONG;
            goto done;
        }
        size_t hl = npy_header(hdr, sizeof hdr, n);
        if (!hl) {
            rc = -EINVAL;
            goto done;
        }
        uint64_t data = (uint64_t)n * sizeof(double);
        ze[c].size = hl + data;
        ze[c].offset = o.pos;
        uLong crc = crc32(0L, hdr, (uInt)hl);
        crc = crc32_z(crc, (const Bytef*)col[c], (z_size_t)data);
        ze[c].crc = (uint32_t)crc;
        int z64 = ze[c].size >= Z32;
        memset(lh, 0, sizeof lh);
        le32(lh, 0x04034b50);
        le16(lh + 4, z64 ? 45 : 20);
        le16(lh + 12, date);
        le32(lh + 14, ze[c].crc);
        le32(lh + 18, z64 ? Z32 : (uint32_t)ze[c].size);
        le32(lh + 22, z64 ? Z32 : (uint32_t)ze[c].size);
        le16(lh + 26, (unsigned)nl);
        le16(lh + 28, z64 ? 20 : 0);
        memcpy(lh + 30, fname, (size_t)nl);
        size_t len = 30 + (size_t)nl;
        if (z64) {
            le16(lh + len, 0x0001);
            le16(lh + len + 2, 16);
            le64(lh + len + 4, ze[c].size);
            le64(lh + len + 12, ze[c].size);
            len += 20;
        }
        put(&o, lh, len);
        put(&o, hdr, hl);
        put(&o, col[c], (size_t)data);
    }
    // Central directory.
    uint64_t cd_start = o.pos;
    for (int c = 0; c < ncol; c++) {
        uint8_t ch[46 + MAX_NAME + 8 + 28];
        int nl = snprintf(fname, sizeof fname, "%s.npy", name[c]);
        int zs = ze[c].size >= Z32, zo = ze[c].offset >= Z32;
        memset(ch, 0, sizeof ch);
        le32(ch, 0x02014b50);
        le16(ch + 4, zs || zo ? 45 : 20);
        le16(ch + 6, zs || zo ? 45 : 20);
        le16(ch + 14, date);
        le32(ch + 16, ze[c].crc);
        le32(ch + 20, zs ? Z32 : (uint32_t)ze[c].size);
        le32(ch + 24, zs ? Z32 : (uint32_t)ze[c].size);
        le16(ch + 28, (unsigned)nl);
        unsigned xl = (zs ? 16u : 0u) + (zo ? 8u : 0u);
        le16(ch + 30, xl ? xl + 4 : 0);
        le32(ch + 42, zo ? Z32 : (uint32_t)ze[c].offset);
        memcpy(ch + 46, fname, (size_t)nl);
        size_t len = 46 + (size_t)nl;
        if (xl) {
            le16(ch + len, 0x0001);
            le16(ch + len + 2, xl);
            len += 4;
            if (zs) {
                le64(ch + len, ze[c].size);
                le64(ch + len + 8, ze[c].size);
                len += 16;
            }
            if (zo) {
                le64(ch + len, ze[c].offset);
                len += 8;
            }
        }
        put(&o, ch, len);
    }
    uint64_t cd_size = o.pos - cd_start;
    int z64 = cd_start >= Z32 || cd_size >= Z32 || ncol >= 0xFFFF;
    if (z64) {
        uint8_t r[56 + 20];
        uint64_t rec = o.pos;
        memset(r, 0, sizeof r);
        le32(r, 0x06064b50);
        le64(r + 4, 44);
        le16(r + 12, 45);
        le16(r + 14, 45);
        le64(r + 24, (uint64_t)ncol);
        le64(r + 32, (uint64_t)ncol);
        le64(r + 40, cd_size);
        le64(r + 48, cd_start);
        le32(r + 56, 0x07064b50);
        le64(r + 64, rec);
        le32(r + 72, 1);
        put(&o, r, sizeof r);
    }
    uint8_t e[22];
    memset(e, 0, sizeof e);
    le32(e, 0x06054b50);
    le16(e + 8, z64 ? 0xFFFF : (unsigned)ncol);
    le16(e + 10, z64 ? 0xFFFF : (unsigned)ncol);
    le32(e + 12, z64 ? Z32 : (uint32_t)cd_size);
    le32(e + 16, z64 ? Z32 : (uint32_t)cd_start);
    put(&o, e, sizeof e);
    if (!o.err && fflush(fp) != 0) o.err = errno ? errno : EIO;
    rc = o.err ? -o.err : 0;
done:
    free(ze);
    return rc;
}
