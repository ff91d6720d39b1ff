/* compare_align.c — frame signatures, the banded alignment and its events
 * (contract in compare_align.h). */
#include "compare/compare_align.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum {
    COST_GAP = 1500,     // a frame on one side only
    COST_DIFF = 1000,    // a pair of different frames, at least
    COST_DIFF_MAX = 1000 // plus at most this for unlike thumbnails
};

enum { MOVE_PAIR = 0, MOVE_DROP = 1, MOVE_EXTRA = 2 };  // (i-1,j-1), (i-1,j), (i,j-1)

static uint64_t mix(uint64_t h, uint64_t v)
{
    h ^= v;
    h *= 0x9E3779B97F4A7C15ull;
    return h ^ (h >> 29);
}

uint64_t pdc_hash_bytes(uint64_t h, const uint8_t* p, size_t n)
{
    // Four independent lanes: the multiplies do not wait on one another.
    uint64_t l[4] = { h, h ^ 0x243F6A8885A308D3ull, h ^ 0x13198A2E03707344ull, h ^ 0xA4093822299F31D0ull };
    size_t k = 0;
    for (; k + 32 <= n; k += 32) {
        for (int q = 0; q < 4; q++) {
            uint64_t v;
            memcpy(&v, p + k + 8 * (size_t)q, 8);
            l[q] = (l[q] ^ v) * 0x9E3779B97F4A7C15ull;
        }
    }
    uint64_t r = mix(mix(mix(mix(0, l[0]), l[1]), l[2]), l[3]);
    for (; k < n; k++) r = mix(r, p[k]);
    return mix(r, n);
}

void pdc_frame_thumb(const uint8_t* rgba, int stride, int width, int height, uint8_t* thumb)
{
    uint32_t sum[PDC_THUMB][PDC_THUMB][4];
    uint32_t cnt[PDC_THUMB][PDC_THUMB];
    memset(sum, 0, sizeof sum);
    memset(cnt, 0, sizeof cnt);
    // A sample every `step` rows and columns (about 128 a side): the means
    // of 8 x 8 cells do not need every pixel, and a frame costs ~16k reads.
    int side = width < height ? width : height;
    int step = side / 128 > 1 ? side / 128 : 1;
    for (int y = 0; y < height; y += step) {
        const uint8_t* row = rgba + (size_t)y * (size_t)stride;
        int cy = (int)((long long)y * PDC_THUMB / height);
        for (int x = 0; x < width; x += step) {
            int cx = (int)((long long)x * PDC_THUMB / width);
            const uint8_t* px = row + 4 * (size_t)x;
            for (int c = 0; c < 4; c++) sum[cy][cx][c] += px[c];
            cnt[cy][cx]++;
        }
    }
    for (int cy = 0; cy < PDC_THUMB; cy++)
        for (int cx = 0; cx < PDC_THUMB; cx++)
            for (int c = 0; c < 4; c++) {
                uint32_t n = cnt[cy][cx];
                thumb[(cy * PDC_THUMB + cx) * 4 + c] = (uint8_t)(n ? (sum[cy][cx][c] + n / 2) / n : 0);
            }
}

void pdc_frame_sig(const uint8_t* rgba, int stride, int width, int height, pdc_sig* s)
{
    uint64_t h = mix(0x243F6A8885A308D3ull, ((uint64_t)(uint32_t)width << 32) | (uint32_t)height);
    for (int y = 0; y < height; y++)
        h = pdc_hash_bytes(h, rgba + (size_t)y * (size_t)stride, (size_t)width * 4);
    s->hash = h;
    pdc_frame_thumb(rgba, stride, width, height, s->thumb);
}

static int same_frame(const pdc_sig* a, const pdc_sig* b)
{
    return a->hash == b->hash && memcmp(a->thumb, b->thumb, sizeof a->thumb) == 0;
}

static long long pair_cost(const pdc_sig* a, const pdc_sig* b)
{
    if (same_frame(a, b)) return 0;
    long sad = 0;
    for (size_t k = 0; k < sizeof a->thumb; k++) {
        int d = (int)a->thumb[k] - (int)b->thumb[k];
        sad += d < 0 ? -d : d;
    }
    // d = sad / 256 (mean over the cells' bytes); d / 8 saturates at 1.
    long long extra = (long long)sad * COST_DIFF_MAX / (256 * 8);
    return COST_DIFF + (extra < COST_DIFF_MAX ? extra : COST_DIFF_MAX);
}

void pdc_alignment_free(pdc_alignment* al)
{
    free(al->pe);
    free(al->pa);
    free(al->event);
    memset(al, 0, sizeof *al);
}

static int push_event(pdc_alignment* al, pdc_event_kind kind, int e, int a, int count)
{
    pdc_event* v = realloc(al->event, sizeof *v * (size_t)(al->nevent + 1));
    if (!v) return -ENOMEM;
    al->event = v;
    pdc_event* ev = &v[al->nevent++];
    memset(ev, 0, sizeof *ev);
    ev->kind = kind;
    ev->e = e;
    ev->a = a;
    ev->count = count;
    ev->next_e = ev->next_a = -1;
    return 0;
}

/* Gap runs of the move list into events; the pairs into pe / pa. */
static int read_moves(const uint8_t* mv, int nmv, const pdc_sig* se, const pdc_sig* sa,
                      pdc_alignment* al)
{
    int i = 0, j = 0, paired = 0;
    for (int k = 0; k < nmv;) {
        if (mv[k] == MOVE_PAIR) {
            al->pe[al->npair] = i;
            al->pa[al->npair] = j;
            al->nexact += same_frame(&se[i], &sa[j]);
            al->npair++;
            paired = 1;
            i++, j++, k++;
            continue;
        }
        int m = mv[k], n = 0;
        while (k < nmv && mv[k] == m) n++, k++;
        int after = 0;
        for (int q = k; q < nmv && !after; q++) after = mv[q] == MOVE_PAIR;
        pdc_event_kind kind;
        if (m == MOVE_DROP) {
            kind = !paired ? PDC_EV_LEAD_DROP : !after ? PDC_EV_TAIL_DROP : PDC_EV_DROP;
        } else if (!paired) {
            kind = PDC_EV_LEAD_EXTRA;
        } else if (!after) {
            kind = PDC_EV_TAIL_EXTRA;
        } else {
            kind = PDC_EV_DUP;
            for (int q = 0; q < n && kind == PDC_EV_DUP; q++)
                if (!same_frame(&sa[j + q], &sa[j - 1])) kind = PDC_EV_INSERT;
        }
        if (push_event(al, kind, i, j, n) < 0) return -ENOMEM;
        if (m == MOVE_DROP) i += n;
        else j += n;
    }
    // Each event's following run: the pairs up to the next event.
    for (int q = 0, p = 0; q < al->nevent; q++) {
        pdc_event* ev = &al->event[q];
        int ei = ev->kind == PDC_EV_DROP || ev->kind == PDC_EV_LEAD_DROP || ev->kind == PDC_EV_TAIL_DROP
                     ? ev->e + ev->count : ev->e;
        while (p < al->npair && al->pe[p] < ei) p++;
        if (p >= al->npair) continue;
        ev->next_e = al->pe[p];
        ev->next_a = al->pa[p];
        int stop_e = q + 1 < al->nevent ? al->event[q + 1].e : 1 << 30;
        int stop_a = q + 1 < al->nevent ? al->event[q + 1].a : 1 << 30;
        for (int r = p; r < al->npair && al->pe[r] < stop_e && al->pa[r] < stop_a; r++) {
            ev->run++;
            ev->run_exact += same_frame(&se[al->pe[r]], &sa[al->pa[r]]);
        }
    }
    return 0;
}

int pdc_align(const pdc_sig* se, int ne, const pdc_sig* sa, int na, pdc_alignment* al)
{
    memset(al, 0, sizeof *al);
    if (ne < 0 || na < 0 || ne > PDC_ALIGN_MAX_FRAMES || na > PDC_ALIGN_MAX_FRAMES) return -E2BIG;
    int dn = ne > na ? ne - na : na - ne;
    long long w = (long long)dn + PDC_ALIGN_BAND;
    long long wmax = ((long long)PDC_ALIGN_MAX_CELLS / (ne + 1) - 1) / 2;
    if (w > wmax) w = wmax;
    if (w < dn) return -E2BIG;
    int W = (int)w, span = 2 * W + 1;
    uint8_t* back = malloc((size_t)(ne + 1) * (size_t)span);
    long long* prev = malloc(sizeof *prev * (size_t)span);
    long long* cur = malloc(sizeof *cur * (size_t)span);
    uint8_t* mv = malloc((size_t)ne + (size_t)na + 1);
    int r = -ENOMEM;
    if (!back || !prev || !cur || !mv) goto fail;
    const long long inf = 1ll << 60;
    // Row i holds j = i - W .. i + W at offset j - i + W.
    for (int i = 0; i <= ne; i++) {
        for (int o = 0; o < span; o++) {
            int j = i - W + o;
            long long best = inf;
            uint8_t how = MOVE_PAIR;
            if (j < 0 || j > na) {
                cur[o] = inf;
                back[(size_t)i * (size_t)span + (size_t)o] = how;
                continue;
            }
            if (i == 0 && j == 0) best = 0;
            // (i-1, j-1) is offset o in row i-1; (i-1, j) is o+1; (i, j-1) is o-1.
            if (i > 0 && j > 0 && prev[o] < inf) best = prev[o] + pair_cost(&se[i - 1], &sa[j - 1]);
            // Ties prefer a gap: walked back from the end, gaps come as late as they can.
            if (i > 0 && o + 1 < span && prev[o + 1] < inf && prev[o + 1] + COST_GAP <= best)
                best = prev[o + 1] + COST_GAP, how = MOVE_DROP;
            if (j > 0 && o > 0 && cur[o - 1] < inf && cur[o - 1] + COST_GAP <= best)
                best = cur[o - 1] + COST_GAP, how = MOVE_EXTRA;
            cur[o] = best;
            back[(size_t)i * (size_t)span + (size_t)o] = how;
        }
        long long* t = prev;
        prev = cur;
        cur = t;
    }
    int nmv = 0, i = ne, j = na;
    while (i > 0 || j > 0) {
        uint8_t how = back[(size_t)i * (size_t)span + (size_t)(j - i + W)];
        if (i == 0) how = MOVE_EXTRA;
        else if (j == 0) how = MOVE_DROP;
        mv[nmv++] = how;
        if (how == MOVE_PAIR) i--, j--;
        else if (how == MOVE_DROP) i--;
        else j--;
    }
    for (int a = 0, b = nmv - 1; a < b; a++, b--) {
        uint8_t t = mv[a];
        mv[a] = mv[b];
        mv[b] = t;
    }
    int np = ne < na ? ne : na;
    al->pe = malloc(sizeof *al->pe * (size_t)(np + 1));
    al->pa = malloc(sizeof *al->pa * (size_t)(np + 1));
    if (!al->pe || !al->pa) goto fail;
    r = read_moves(mv, nmv, se, sa, al);
fail:
    free(back);
    free(prev);
    free(cur);
    free(mv);
    if (r < 0) pdc_alignment_free(al);
    return r;
}

/* "frame 7" or "frames 7…9". */
static void frames(char* buf, size_t len, int first, int count)
{
    if (count == 1) snprintf(buf, len, "frame %d", first);
    else snprintf(buf, len, "frames %d…%d", first, first + count - 1);
}

void pdc_align_sentence(const pdc_alignment* al, int max, char* out, size_t len)
{
    size_t n = 0;
    out[0] = 0;
    for (int q = 0; q < al->nevent && n + 1 < len; q++) {
        if (q == max) {
            snprintf(out + n, len - n, "; and %d more", al->nevent - max);
            break;
        }
        const pdc_event* ev = &al->event[q];
        char f[64], w[300];
        int c = ev->count;
        switch (ev->kind) {
        case PDC_EV_LEAD_DROP:
            frames(f, sizeof f, 0, c);
            snprintf(w, sizeof w, "ACTUAL starts %d frame%s late: it lacks EXPECTED's %s", c,
                     c == 1 ? "" : "s", f);
            break;
        case PDC_EV_LEAD_EXTRA:
            frames(f, sizeof f, 0, c);
            snprintf(w, sizeof w, "ACTUAL starts %d frame%s early: its %s come before EXPECTED's first",
                     c, c == 1 ? "" : "s", f);
            break;
        case PDC_EV_DROP:
            frames(f, sizeof f, ev->e, c);
            snprintf(w, sizeof w, "ACTUAL drops %s", f);
            break;
        case PDC_EV_DUP:
            frames(f, sizeof f, ev->a, c);
            if (c == 1) snprintf(w, sizeof w, "ACTUAL duplicates frame %d (its %s repeats it)", ev->e - 1, f);
            else snprintf(w, sizeof w, "ACTUAL repeats frame %d %d more times (its %s)", ev->e - 1, c, f);
            break;
        case PDC_EV_INSERT:
            frames(f, sizeof f, ev->a, c);
            snprintf(w, sizeof w, "ACTUAL inserts %d frame%s before frame %d (its %s)", c,
                     c == 1 ? "" : "s", ev->e, f);
            break;
        case PDC_EV_TAIL_DROP:
            frames(f, sizeof f, ev->e, c);
            snprintf(w, sizeof w, "ACTUAL lacks EXPECTED's last %d frame%s (%s)", c, c == 1 ? "" : "s", f);
            break;
        case PDC_EV_TAIL_EXTRA:
            frames(f, sizeof f, ev->a, c);
            snprintf(w, sizeof w, "ACTUAL has %d extra frame%s at the end (its %s)", c, c == 1 ? "" : "s", f);
            break;
        }
        int k = snprintf(out + n, len - n, "%s%s", q ? "; " : "", w);
        if (k < 0) break;
        n += (size_t)k;
        if (n >= len) break;
        if (ev->next_e >= 0) {
            if (ev->run_exact == ev->run)
                k = snprintf(out + n, len - n, "; frames %d… match EXPECTED's %d… exactly", ev->next_a,
                             ev->next_e);
            else
                k = snprintf(out + n, len - n, "; frames %d… pair with EXPECTED's %d… (%d of %d identical)",
                             ev->next_a, ev->next_e, ev->run_exact, ev->run);
            if (k < 0) break;
            n += (size_t)k;
        }
    }
    if (n >= len && len > 0) out[len - 1] = 0;
}
