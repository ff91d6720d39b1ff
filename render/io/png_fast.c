#include "io/png_fast.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <libdeflate.h>

typedef struct bits {
    uint8_t* out;   // compressed bytes
    size_t   n;     // bytes in out
    uint64_t acc;   // pending bits, LSB first
    int      nacc;  // count of pending bits
} bits;

/* Appends n <= 25 bits; whole 32-bit words go out at once (little-endian
 * order is the stream's byte order), the rest waits in acc. */
static inline void put_bits(bits* b, uint32_t v, int n)
{
    b->acc |= (uint64_t)v << b->nacc;
    b->nacc += n;
    if (b->nacc >= 32) {
        uint8_t w[4] = { (uint8_t)b->acc, (uint8_t)(b->acc >> 8), (uint8_t)(b->acc >> 16),
                         (uint8_t)(b->acc >> 24) };
        memcpy(b->out + b->n, w, 4);
        b->n += 4;
        b->acc >>= 32;
        b->nacc -= 32;
    }
}

/* Writes out the pending whole bytes (fewer than 8 bits stay in acc). */
static void flush_bytes(bits* b)
{
    while (b->nacc >= 8) {
        b->out[b->n++] = (uint8_t)b->acc;
        b->acc >>= 8;
        b->nacc -= 8;
    }
}

static uint32_t reverse(uint32_t v, int n)
{
    uint32_t r = 0;
    for (int i = 0; i < n; i++) r |= ((v >> i) & 1u) << (n - 1 - i);
    return r;
}

/* Fixed Huffman codes, bit-reversed for the LSB-first stream. */
typedef struct codes {
    uint16_t lit[288];     // codes of literal/length symbols
    uint8_t  litlen[288];  // their lengths
    uint16_t len_sym[259]; // match length 3..258 -> symbol 257..285
    uint8_t  len_xb[259];  // extra bits of that length
    uint16_t len_xv[259];  // their value
} codes;

static void make_codes(codes* c)
{
    for (int v = 0; v < 288; v++) {
        uint32_t code;
        int len;
        if (v < 144) { code = 0x30 + (uint32_t)v; len = 8; }
        else if (v < 256) { code = 0x190 + (uint32_t)(v - 144); len = 9; }
        else if (v < 280) { code = (uint32_t)(v - 256); len = 7; }
        else { code = 0xc0 + (uint32_t)(v - 280); len = 8; }
        c->lit[v] = (uint16_t)reverse(code, len);
        c->litlen[v] = (uint8_t)len;
    }
    static const uint16_t base[29] = { 3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27,
                                       31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258 };
    static const uint8_t xb[29] = { 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4,
                                    5, 5, 5, 5, 0 };
    for (int s = 0; s < 29; s++) {
        int hi = s == 28 ? 258 : base[s] + (1 << xb[s]) - 1;
        if (s == 27) hi = 257;  // 227 + 31 = 258 is symbol 285's own
        for (int L = base[s]; L <= hi && L <= 258; L++) {
            c->len_sym[L] = (uint16_t)(257 + s);
            c->len_xb[L] = xb[s];
            c->len_xv[L] = (uint16_t)(L - base[s]);
        }
    }
}

/* Codes n bytes of s; s[-1] (prev) is the byte before them in the stream, -1 if none. */
static void encode(bits* b, const codes* c, const uint8_t* s, size_t n, int* prev)
{
    size_t i = 0;
    int p = *prev;
    while (i < n) {
        if (p >= 0 && s[i] == (uint8_t)p) {
            size_t j = i + 1;
            // Eight bytes at a time through the long runs of flat areas.
            const uint64_t pat = (uint64_t)(uint8_t)p * 0x0101010101010101u;
            while (j + 8 <= n && j + 8 - i <= 258) {
                uint64_t w;
                memcpy(&w, s + j, 8);
                if (w != pat) break;
                j += 8;
            }
            while (j < n && j - i < 258 && s[j] == (uint8_t)p) j++;
            size_t L = j - i;
            if (L >= 3) {
                put_bits(b, c->lit[c->len_sym[L]], c->litlen[c->len_sym[L]]);
                if (c->len_xb[L]) put_bits(b, c->len_xv[L], c->len_xb[L]);
                put_bits(b, 0, 5);  // distance 1: code 0, no extra bits
                i = j;
                continue;
            }
        }
        p = s[i];
        put_bits(b, c->lit[p], c->litlen[p]);
        i++;
    }
    *prev = p;
}

static void be32(uint8_t* d, uint32_t v)
{
    d[0] = (uint8_t)(v >> 24);
    d[1] = (uint8_t)(v >> 16);
    d[2] = (uint8_t)(v >> 8);
    d[3] = (uint8_t)v;
}

/* A chunk: length, type, data, CRC of type + data. */
static int chunk(FILE* fp, const char* type, const uint8_t* data, size_t n)
{
    uint8_t h[8];
    be32(h, (uint32_t)n);
    memcpy(h + 4, type, 4);
    uint32_t crc = libdeflate_crc32(0, type, 4);
    if (n) crc = libdeflate_crc32(crc, data, n);
    uint8_t t[4];
    be32(t, (uint32_t)crc);
    if (fwrite(h, 1, 8, fp) != 8 || (n && fwrite(data, 1, n, fp) != n) || fwrite(t, 1, 4, fp) != 4)
        return errno ? -errno : -EIO;
    return 0;
}

/* RGBA -> RGB, one 4-byte store a pixel (d needs one byte of slack past
 * 3 * width); 1 if every alpha is 255. */
static int pack_rgb(uint8_t* d, const uint8_t* s, int width)
{
    uint32_t all = 0xffffffffu;
    for (int x = 0; x < width; x++, d += 3, s += 4) {
        uint32_t p;
        memcpy(&p, s, 4);
        memcpy(d, &p, 4);
        all &= p;
    }
    uint8_t a[4];
    memcpy(a, &all, 4);
    return a[3] == 255;
}

int pdr_png_fast_write(FILE* fp, const uint8_t* rgba, int width, int height, int stride)
{
    if (width < 1 || height < 1) return -EINVAL;
    // Opaque until a row says otherwise (then it starts over as RGBA): the
    // alpha test rides on the RGB packing instead of a pass of its own.
    int opaque = 1;
again:;
    const int bpp = opaque ? 3 : 4;
    const size_t row = (size_t)width * (size_t)bpp + 1;
    const size_t raw = row * (size_t)height;
    // Worst case: 9 bits a byte, plus the header, the block end and Adler-32.
    size_t cap = raw + raw / 8 + 64;
    codes* c = malloc(sizeof *c);
    uint8_t* cur = malloc(row);
    uint8_t* prevrow = calloc(1, row + 3);  // + 3: pack_rgb's last 4-byte store
    uint8_t* rawrow = malloc(row + 3);
    bits b = { malloc(cap), 0, 0, 0 };
    int r = -ENOMEM;
    if (!c || !cur || !prevrow || !rawrow || !b.out) goto done;
    make_codes(c);
    b.out[b.n++] = 0x78;  // zlib: deflate, 32K window
    b.out[b.n++] = 0x01;  // fastest; (0x78 * 256 + 0x01) % 31 == 0
    put_bits(&b, 1, 1);   // BFINAL
    put_bits(&b, 1, 2);   // BTYPE = fixed Huffman
    uint32_t adler = 1;  // Adler-32's initial value
    int prevbyte = -1;
    memset(prevrow, 0, row);
    for (int y = 0; y < height; y++) {
        const uint8_t* s = rgba + (size_t)y * (size_t)stride;
        rawrow[0] = 0;
        if (opaque) {
            if (!pack_rgb(rawrow + 1, s, width)) {
                opaque = 0;
                free(c);
                free(cur);
                free(prevrow);
                free(rawrow);
                free(b.out);
                goto again;
            }
        } else {
            memcpy(rawrow + 1, s, (size_t)width * 4);
        }
        // Up filter: each byte minus the one above it.
        cur[0] = 2;
        for (size_t i = 1; i < row; i++) cur[i] = (uint8_t)(rawrow[i] - prevrow[i]);
        uint8_t* t = prevrow;
        prevrow = rawrow;
        rawrow = t;
        adler = libdeflate_adler32(adler, cur, row);
        encode(&b, c, cur, row, &prevbyte);
    }
    put_bits(&b, c->lit[256], c->litlen[256]);  // end of block
    flush_bytes(&b);
    if (b.nacc) put_bits(&b, 0, 8 - b.nacc);
    flush_bytes(&b);
    be32(b.out + b.n, (uint32_t)adler);
    b.n += 4;

    static const uint8_t sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    uint8_t ihdr[13];
    be32(ihdr, (uint32_t)width);
    be32(ihdr + 4, (uint32_t)height);
    ihdr[8] = 8;                // bit depth
    ihdr[9] = opaque ? 2 : 6;   // RGB or RGBA
    ihdr[10] = ihdr[11] = ihdr[12] = 0;
    r = fwrite(sig, 1, 8, fp) == 8 ? 0 : (errno ? -errno : -EIO);
    if (r == 0) r = chunk(fp, "IHDR", ihdr, sizeof ihdr);
    if (r == 0) r = chunk(fp, "IDAT", b.out, b.n);
    if (r == 0) r = chunk(fp, "IEND", NULL, 0);
done:
    free(c);
    free(cur);
    free(prevrow);
    free(rawrow);
    free(b.out);
    return r;
}

/* The header chunks of an 8-bit RGB (opaque) or RGBA image. */
static int write_head(FILE* fp, int width, int height, int opaque)
{
    static const uint8_t sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    uint8_t ihdr[13];
    be32(ihdr, (uint32_t)width);
    be32(ihdr + 4, (uint32_t)height);
    ihdr[8] = 8;
    ihdr[9] = opaque ? 2 : 6;
    ihdr[10] = ihdr[11] = ihdr[12] = 0;
    int r = fwrite(sig, 1, 8, fp) == 8 ? 0 : (errno ? -errno : -EIO);
    return r == 0 ? chunk(fp, "IHDR", ihdr, sizeof ihdr) : r;
}

int pdr_png_fast_write_rows(FILE* fp, int width, int height, pdr_png_row_fn row_fn, void* ctx)
{
    if (width < 1 || height < 1) return -EINVAL;
    enum { IDAT_MAX = 1 << 20 };   // bytes of compressed data a chunk
    const size_t row = (size_t)width * 3 + 1;
    codes* c = malloc(sizeof *c);
    uint8_t* rgba = malloc((size_t)width * 4);
    uint8_t* cur = malloc(row);
    uint8_t* prevrow = calloc(1, row + 3);  // + 3: pack_rgb's last 4-byte store
    uint8_t* rawrow = malloc(row + 3);
    // A row codes to at most 9 bits a byte: the buffer never overflows
    // between two flushes.
    bits b = { malloc(IDAT_MAX + row + row / 8 + 64), 0, 0, 0 };
    int r = -ENOMEM;
    if (!c || !rgba || !cur || !prevrow || !rawrow || !b.out) goto done;
    make_codes(c);
    r = write_head(fp, width, height, 1);
    if (r < 0) goto done;
    b.out[b.n++] = 0x78;  // zlib: deflate, 32K window
    b.out[b.n++] = 0x01;
    put_bits(&b, 1, 1);   // BFINAL
    put_bits(&b, 1, 2);   // BTYPE = fixed Huffman
    uint32_t adler = 1;
    int prevbyte = -1;
    for (int y = 0; y < height; y++) {
        row_fn(ctx, y, rgba);
        rawrow[0] = 0;
        pack_rgb(rawrow + 1, rgba, width);   // opaque by the contract: alpha dropped
        cur[0] = 2;  // Up
        for (size_t i = 1; i < row; i++) cur[i] = (uint8_t)(rawrow[i] - prevrow[i]);
        uint8_t* t = prevrow;
        prevrow = rawrow;
        rawrow = t;
        adler = libdeflate_adler32(adler, cur, row);
        encode(&b, c, cur, row, &prevbyte);
        if (b.n >= IDAT_MAX) {
            if ((r = chunk(fp, "IDAT", b.out, b.n)) < 0) goto done;
            b.n = 0;
        }
    }
    put_bits(&b, c->lit[256], c->litlen[256]);  // end of block
    flush_bytes(&b);
    if (b.nacc) put_bits(&b, 0, 8 - b.nacc);
    flush_bytes(&b);
    be32(b.out + b.n, (uint32_t)adler);
    b.n += 4;
    r = chunk(fp, "IDAT", b.out, b.n);
    if (r == 0) r = chunk(fp, "IEND", NULL, 0);
done:
    free(c);
    free(rgba);
    free(cur);
    free(prevrow);
    free(rawrow);
    free(b.out);
    return r;
}
