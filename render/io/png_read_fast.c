#include "io/png_read_fast.h"

#include <errno.h>
#include <libdeflate.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

static uint32_t be32(const uint8_t* p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static int is_letter(uint8_t c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
}

/* What the chunk walk found. */
typedef struct png_layout {
    uint32_t       w, h;        // px
    int            ct;          // colour type
    int            bpp;         // bytes a pixel in the image data
    uint8_t        pal[256][3]; // PLTE entries (npal)
    int            npal;
    const uint8_t* idat;        // the one IDAT's data, or NULL when there are several
    size_t         nidat;       // bytes of IDAT data in all
    int            idat_chunks; // IDAT chunks (consecutive)
} png_layout;

/* Walks the chunks: 0, or DECLINED for anything not plainly well-formed. */
static int walk(const uint8_t* buf, size_t len, long max_pixels, png_layout* L)
{
    static const uint8_t sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    if (len < 8 + 25 || memcmp(buf, sig, 8) != 0) return PDR_PNG_FAST_DECLINED;
    size_t at = 8;
    int seen_iend = 0, idat_done = 0, nchunk = 0;
    while (!seen_iend) {
        if (len - at < 12) return PDR_PNG_FAST_DECLINED;   // truncated: libpng says so
        uint32_t n = be32(buf + at);
        const uint8_t* type = buf + at + 4;
        if (n > 0x7fffffffu || n > len - at - 12) return PDR_PNG_FAST_DECLINED;
        for (int i = 0; i < 4; i++)
            if (!is_letter(type[i])) return PDR_PNG_FAST_DECLINED;
        const uint8_t* data = type + 4;
        int critical = !(type[0] & 0x20);
        // Critical chunks' CRC, as libpng checks it (ancillary ones do not
        // change pixels here: a bad one is only a warning to libpng).
        if (critical && libdeflate_crc32(0, type, 4 + (size_t)n) != be32(data + n))
            return PDR_PNG_FAST_DECLINED;
        int is_idat = memcmp(type, "IDAT", 4) == 0;
        if (nchunk == 0) {
            if (memcmp(type, "IHDR", 4) != 0 || n != 13) return PDR_PNG_FAST_DECLINED;
            L->w = be32(data);
            L->h = be32(data + 4);
            int bd = data[8];
            L->ct = data[9];
            if (L->w == 0 || L->h == 0 || L->w > 1u << 15 || L->h > 1u << 15) return PDR_PNG_FAST_DECLINED;
            if ((double)L->w * (double)L->h > (double)max_pixels) return PDR_PNG_FAST_DECLINED;
            if (bd != 8 || data[10] != 0 || data[11] != 0 || data[12] != 0) return PDR_PNG_FAST_DECLINED;
            static const int bpp_of[7] = { 1, 0, 3, 1, 2, 0, 4 };
            if (L->ct > 6 || !bpp_of[L->ct]) return PDR_PNG_FAST_DECLINED;
            L->bpp = bpp_of[L->ct];
        } else if (memcmp(type, "IHDR", 4) == 0) {
            return PDR_PNG_FAST_DECLINED;
        } else if (is_idat) {
            if (idat_done || (L->ct == 3 && !L->npal)) return PDR_PNG_FAST_DECLINED;
            if (L->idat_chunks++ == 0) L->idat = data;
            L->nidat += n;
        } else if (memcmp(type, "PLTE", 4) == 0) {
            // A PLTE of an RGB image is a suggestion libpng keeps aside; of grey, an error.
            if (L->npal || L->idat_chunks || n % 3 || n == 0 || n > 768 || L->ct == 0 || L->ct == 4)
                return PDR_PNG_FAST_DECLINED;
            L->npal = (int)(n / 3);
            memcpy(L->pal, data, n);
        } else if (memcmp(type, "IEND", 4) == 0) {
            if (n != 0 || !L->idat_chunks) return PDR_PNG_FAST_DECLINED;
            seen_iend = 1;
        } else if (critical || memcmp(type, "tRNS", 4) == 0) {
            // Unknown critical chunks are libpng's error; tRNS is its business.
            return PDR_PNG_FAST_DECLINED;
        }
        if (L->idat_chunks && !is_idat) idat_done = 1;
        at += 12 + (size_t)n;
        nchunk++;
    }
    if (L->idat_chunks > 1) L->idat = NULL;
    return 0;
}

/* Buffers of 1 MiB and more in transparent huge pages where the system
 * allows it: a 4000 x 3000 image is 12,000 page faults in 4 KiB pages, a
 * fifth of its decoding on a virtual machine, and the two 700 x 700 images
 * of a frame comparison were 960 of its 1,090 faults, 11 of its 24 ms of
 * CPU.  free() releases it. */
static void* big_alloc(size_t n)
{
    const size_t huge = 2u << 20;
    if (n < huge / 2) return malloc(n);
    void* p = NULL;
    size_t up = (n + huge - 1) / huge * huge;
    if (posix_memalign(&p, huge, up) != 0) return NULL;
#ifdef MADV_HUGEPAGE
    madvise(p, up, MADV_HUGEPAGE);   // advice only: failure changes nothing
#endif
    return p;
}

static inline int iabs(int v)
{
    return v < 0 ? -v : v;
}

#ifdef __SSE2__
/* Sub, Average and Paeth depend on the pixel to the left: one pixel (bpp =
 * 3 or 4 bytes, a constant after inlining) at a time in 16-bit lanes, as
 * libpng's own SSE2 code does. */
static inline __attribute__((always_inline)) void
sse_row(uint8_t* out, const uint8_t* in, const uint8_t* prior, size_t n, int filter, const int bpp)
{
    const __m128i zero = _mm_setzero_si128();
    __m128i a = zero, c = zero;   // left pixel unfiltered, and the one above it
    for (size_t i = 0; i < n; i += (size_t)bpp) {
        // Four bytes even for a 3-byte pixel (a byte-wise copy would stall
        // the load on the stores): lane 3 then carries junk, never read.
        uint32_t w, u;
        memcpy(&w, in + i, 4);
        memcpy(&u, prior + i, 4);
        __m128i d = _mm_unpacklo_epi8(_mm_cvtsi32_si128((int)w), zero);
        __m128i b = _mm_unpacklo_epi8(_mm_cvtsi32_si128((int)u), zero);
        __m128i pred;
        if (filter == 1) {
            pred = a;
        } else if (filter == 3) {
            pred = _mm_srli_epi16(_mm_add_epi16(a, b), 1);
        } else {
            __m128i p = _mm_sub_epi16(b, c), q = _mm_sub_epi16(a, c), r = _mm_add_epi16(p, q);
            __m128i pa = _mm_max_epi16(p, _mm_sub_epi16(zero, p));
            __m128i pb = _mm_max_epi16(q, _mm_sub_epi16(zero, q));
            __m128i pc = _mm_max_epi16(r, _mm_sub_epi16(zero, r));
            __m128i lo = _mm_min_epi16(pc, _mm_min_epi16(pa, pb));
            // a where pa is smallest, else b where pb is, else c (the PNG rule's order)
            __m128i ma = _mm_cmpeq_epi16(pa, lo), mb = _mm_cmpeq_epi16(pb, lo);
            pred = _mm_or_si128(_mm_and_si128(mb, b), _mm_andnot_si128(mb, c));
            pred = _mm_or_si128(_mm_and_si128(ma, a), _mm_andnot_si128(ma, pred));
        }
        a = _mm_and_si128(_mm_add_epi16(d, pred), _mm_set1_epi16(0xff));
        c = b;
        uint32_t v = (uint32_t)_mm_cvtsi128_si32(_mm_packus_epi16(a, zero));
        memcpy(out + i, &v, 4);   // one byte past a 3-byte pixel: the slack or the next pixel
    }
}
#endif

/* Undoes a row's filter: in (filtered, n bytes) to out; prior is the row
 * above, unfiltered (zeros for the first).  out, in and prior have 16
 * readable bytes of slack. */
static int unfilter(uint8_t* out, const uint8_t* in, const uint8_t* prior, size_t n, int bpp,
                    int filter)
{
    const size_t B = (size_t)bpp;
    switch (filter) {
    case 0:
        memcpy(out, in, n);
        return 0;
    case 2:
        for (size_t i = 0; i < n; i++) out[i] = (uint8_t)(in[i] + prior[i]);
        return 0;
    case 1:
    case 3:
    case 4:
        break;
    default:
        return -1;
    }
#ifdef __SSE2__
    if (bpp == 3) {
        sse_row(out, in, prior, n, filter, 3);
        return 0;
    }
    if (bpp == 4) {
        sse_row(out, in, prior, n, filter, 4);
        return 0;
    }
#endif
    for (size_t i = 0; i < B; i++) {
        int b = prior[i];
        out[i] = (uint8_t)(in[i] + (filter == 1 ? 0 : filter == 3 ? b >> 1 : b));
    }
    for (size_t i = B; i < n; i++) {
        int a = out[i - B], b = prior[i], c = prior[i - B], pred;
        if (filter == 1) {
            pred = a;
        } else if (filter == 3) {
            pred = (a + b) >> 1;
        } else {
            int pa = iabs(b - c), pb = iabs(a - c), pc = iabs(a + b - 2 * c);
            pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
        }
        out[i] = (uint8_t)(in[i] + pred);
    }
    return 0;
}

/* One unfiltered row of the image data to RGBA8; -1 on a palette index past the palette. */
static int to_rgba(uint8_t* d, const uint8_t* s, uint32_t w, const png_layout* L)
{
    switch (L->ct) {
    case 0:
        for (uint32_t x = 0; x < w; x++, d += 4) d[0] = d[1] = d[2] = s[x], d[3] = 255;
        return 0;
    case 2:
        for (uint32_t x = 0; x < w; x++, d += 4, s += 3) d[0] = s[0], d[1] = s[1], d[2] = s[2], d[3] = 255;
        return 0;
    case 3: {
        int bad = 0;
        for (uint32_t x = 0; x < w; x++, d += 4) {
            int i = s[x];
            bad |= i >= L->npal;
            d[0] = L->pal[i][0], d[1] = L->pal[i][1], d[2] = L->pal[i][2], d[3] = 255;
        }
        return bad ? -1 : 0;
    }
    case 4:
        for (uint32_t x = 0; x < w; x++, d += 4, s += 2) d[0] = d[1] = d[2] = s[0], d[3] = s[1];
        return 0;
    default:
        memcpy(d, s, (size_t)w * 4);
        return 0;
    }
}

/* Decodes buf; own != 0: buf is ours to rearrange (several IDATs are joined in place). */
static int read_buf(uint8_t* own, const uint8_t* buf, size_t len, long max_pixels, pdr_image* img)
{
    memset(img, 0, sizeof *img);
    png_layout L;
    memset(&L, 0, sizeof L);
    if (walk(buf, len, max_pixels, &L) != 0) return PDR_PNG_FAST_DECLINED;
    const size_t rowbytes = (size_t)L.w * (size_t)L.bpp;
    const size_t rawlen = (rowbytes + 1) * L.h;
    const size_t outlen = (size_t)L.w * 4 * L.h;
    // The image data is inflated into the end of the pixel buffer and each
    // row, unfiltered in a row buffer, written from its start: RGBA row y ends
    // at or before the start of raw row y + 1, so no extra 1.x bytes a pixel
    // to allocate and fault in.
    // + 16: the SSE2 unfilter reads a byte past a row of 3-byte pixels.
    const size_t alloc = (outlen > rawlen ? outlen : rawlen) + 16;
    uint8_t* zbuf = NULL;
    uint8_t* out = big_alloc(alloc);
    uint8_t* rows = calloc(2, rowbytes + 16);
    struct libdeflate_decompressor* dec = libdeflate_alloc_decompressor();
    if (!out || !rows || !dec) goto decline;
    uint8_t* raw = out + (alloc - 16 - rawlen);
    const uint8_t* z = L.idat;
    if (!z) {
        // Several IDAT chunks: their data joined, in place when buf is ours.
        zbuf = own ? NULL : malloc(L.nidat);
        uint8_t* dst = own ? own : zbuf;
        if (!dst) goto decline;
        size_t at = 8, k = 0;
        while (k < L.nidat) {
            uint32_t n = be32(buf + at);
            if (memcmp(buf + at + 4, "IDAT", 4) == 0) {
                memmove(dst + k, buf + at + 8, n);
                k += n;
            }
            at += 12 + (size_t)n;
        }
        z = dst;
    }
    size_t in_used = 0, out_got = 0;
    // libpng is told to ignore the Adler-32 (pngio.c); a stream libdeflate
    // refuses for it alone goes to libpng, which then reads it.
    enum libdeflate_result dr = libdeflate_zlib_decompress_ex(dec, z, L.nidat, raw, rawlen,
                                                              &in_used, &out_got);
    if (dr != LIBDEFLATE_SUCCESS || out_got != rawlen || in_used != L.nidat) goto decline;
    uint8_t* prior = rows;                  // zeros: the row above the first
    uint8_t* cur = rows + rowbytes + 16;
    for (uint32_t y = 0; y < L.h; y++) {
        const uint8_t* row = raw + (size_t)y * (rowbytes + 1);
        if (unfilter(cur, row + 1, prior, rowbytes, L.bpp, row[0]) < 0) goto decline;
        if (to_rgba(out + (size_t)y * L.w * 4, cur, L.w, &L) < 0) goto decline;
        uint8_t* t = prior;
        prior = cur;
        cur = t;
    }
    free(rows);
    free(zbuf);
    libdeflate_free_decompressor(dec);
    img->width = (int)L.w;
    img->height = (int)L.h;
    img->stride = (int)(L.w * 4);
    img->depth = 8;
    img->data = out;
    return 0;
decline:
    free(out);
    free(rows);
    free(zbuf);
    if (dec) libdeflate_free_decompressor(dec);
    return PDR_PNG_FAST_DECLINED;
}

int pdr_png_fast_read_mem(const uint8_t* buf, size_t len, long max_pixels, pdr_image* img)
{
    return read_buf(NULL, buf, len, max_pixels, img);
}

int pdr_png_fast_read_fd(int fd, long max_pixels, pdr_image* img)
{
    memset(img, 0, sizeof *img);
    struct stat st;
    // Regular files only (pipes and devices stream through libpng), and of a
    // size a PNG within the budget can have: the image data at worst as
    // stored deflate blocks, plus 64 MiB of other chunks.
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size < 8 + 25) return PDR_PNG_FAST_DECLINED;
    double most = (double)max_pixels * 4 * 1.01 + 32768.0 * 5 + (64 << 20);
    if ((double)st.st_size > most || (uint64_t)st.st_size > SIZE_MAX) return PDR_PNG_FAST_DECLINED;
    size_t len = (size_t)st.st_size;
    // Read, not mapped: a file cut short meanwhile must be an error, not SIGBUS.
    uint8_t* buf = big_alloc(len);
    if (!buf) return PDR_PNG_FAST_DECLINED;
    size_t got = 0;
    while (got < len) {
        ssize_t k = pread(fd, buf + got, len - got, (off_t)got);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) break;
        got += (size_t)k;
    }
    int r = got == len ? read_buf(buf, buf, len, max_pixels, img) : PDR_PNG_FAST_DECLINED;
    free(buf);
    return r;
}
