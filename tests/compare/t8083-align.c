/* t8083-align — render/compare/compare_align.h on synthetic frame
 * signatures: in step, a drop, a run of drops, a duplicate, an insert, an
 * offset at either end, a cut or extended end, a changed frame (a pair, not
 * an edit), lossy frames (no two identical) with a drop, many edits, the
 * sentence, the bounds (-E2BIG), and the signature of real pixels. */
#include "compare/compare_align.h"
#include "tap.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

/* Frame k of a sequence: distinct hash and a thumbnail that grows with k;
 * noise > 0 makes a lossy copy (other hash, thumbnail off by up to noise). */
static pdc_sig frame(int k, int noise, unsigned* seed)
{
    pdc_sig s;
    s.hash = 0x1000u + (uint64_t)k * 7919u;
    for (size_t i = 0; i < sizeof s.thumb; i++) {
        int v = (int)((k * 5 + (int)i * 3) % 200);
        if (noise) {
            *seed = *seed * 1103515245u + 12345u;
            v += (int)((*seed >> 16) % (unsigned)(2 * noise + 1)) - noise;
        }
        s.thumb[i] = (uint8_t)(v < 0 ? 0 : v);
    }
    if (noise) s.hash ^= 0xABCDEF0000ull + *seed;
    return s;
}

/* A sequence from a list of frame numbers (-1: an unrelated frame). */
static int build(pdc_sig* out, const int* ks, int n, int noise, unsigned seed)
{
    for (int i = 0; i < n; i++) {
        if (ks[i] >= 0) {
            out[i] = frame(ks[i], noise, &seed);
        } else {
            memset(&out[i], 0, sizeof out[i]);
            out[i].hash = 0xFEEDull + (uint64_t)i;
            memset(out[i].thumb, 250, sizeof out[i].thumb);
        }
    }
    return n;
}

static int range(int* ks, int n, int from, int to)
{
    for (int k = from; k <= to; k++) ks[n++] = k;
    return n;
}

static pdc_sig g_e[400], g_a[400];

/* Aligns 0..ne-1 with the list; checks the one event and the sentence. */
static void one(const char* what, const int* ka, int na, int ne, pdc_event_kind kind, int e, int a,
                int count, const char* words)
{
    int ks[400];
    int n = range(ks, 0, 0, ne - 1);
    build(g_e, ks, n, 0, 1);
    build(g_a, ka, na, 0, 1);
    pdc_alignment al;
    int r = pdc_align(g_e, ne, g_a, na, &al);
    char s[600] = "";
    if (r == 0) pdc_align_sentence(&al, 3, s, sizeof s);
    ok(r == 0 && al.nevent == 1 && al.event[0].kind == kind && al.event[0].e == e
           && al.event[0].a == a && al.event[0].count == count && strcmp(s, words) == 0,
       "%s: %d event(s), kind %d e %d a %d count %d: '%s'", what, r == 0 ? al.nevent : -1,
       r == 0 && al.nevent ? (int)al.event[0].kind : -1, r == 0 && al.nevent ? al.event[0].e : -1,
       r == 0 && al.nevent ? al.event[0].a : -1, r == 0 && al.nevent ? al.event[0].count : -1, s);
    pdc_alignment_free(&al);
}

int main(void)
{
    int ka[400], n;
    pdc_alignment al;
    char s[600];

    n = range(ka, 0, 0, 49);
    build(g_e, ka, n, 0, 1);
    build(g_a, ka, n, 0, 1);
    ok(pdc_align(g_e, 50, g_a, 50, &al) == 0 && al.nevent == 0 && al.npair == 50 && al.nexact == 50,
       "in step: no event, 50 identical pairs");
    pdc_alignment_free(&al);

    g_a[20] = frame(999, 0, &(unsigned){ 1 });
    int r0 = pdc_align(g_e, 50, g_a, 50, &al);
    ok(r0 == 0 && al.nevent == 0 && al.npair == 50 && al.nexact == 49
           && al.pe[20] == 20 && al.pa[20] == 20,
       "a changed frame stays a pair: %d events, %d identical", al.nevent, al.nexact);
    pdc_alignment_free(&al);

    n = range(ka, range(ka, 0, 0, 9), 11, 49);
    one("drop", ka, n, 50, PDC_EV_DROP, 10, 10, 1,
        "ACTUAL drops frame 10; frames 10… match EXPECTED's 11… exactly");
    n = range(ka, range(ka, 0, 0, 9), 13, 49);
    one("three drops", ka, n, 50, PDC_EV_DROP, 10, 10, 3,
        "ACTUAL drops frames 10…12; frames 10… match EXPECTED's 13… exactly");
    n = range(ka, 0, 0, 10);
    ka[n++] = 10;
    n = range(ka, n, 11, 49);
    one("duplicate", ka, n, 50, PDC_EV_DUP, 11, 11, 1,
        "ACTUAL duplicates frame 10 (its frame 11 repeats it); frames 12… match EXPECTED's 11… exactly");
    n = range(ka, 0, 0, 9);
    ka[n++] = -1;
    n = range(ka, n, 10, 49);
    one("insert", ka, n, 50, PDC_EV_INSERT, 10, 10, 1,
        "ACTUAL inserts 1 frame before frame 10 (its frame 10); frames 11… match EXPECTED's 10… exactly");
    n = range(ka, 0, 3, 49);
    one("late start", ka, n, 50, PDC_EV_LEAD_DROP, 0, 0, 3,
        "ACTUAL starts 3 frames late: it lacks EXPECTED's frames 0…2; frames 0… match EXPECTED's 3… exactly");
    ka[0] = ka[1] = -1;
    n = range(ka, 2, 0, 49);
    one("early start", ka, n, 50, PDC_EV_LEAD_EXTRA, 0, 0, 2,
        "ACTUAL starts 2 frames early: its frames 0…1 come before EXPECTED's first; frames 2… match EXPECTED's 0… exactly");
    n = range(ka, 0, 0, 46);
    one("cut end", ka, n, 50, PDC_EV_TAIL_DROP, 47, 47, 3, "ACTUAL lacks EXPECTED's last 3 frames (frames 47…49)");
    n = range(ka, 0, 0, 49);
    ka[n++] = -1;
    one("extra end", ka, n, 50, PDC_EV_TAIL_EXTRA, 50, 50, 1, "ACTUAL has 1 extra frame at the end (its frame 50)");

    // Lossy: no frame identical, the thumbnails off by up to 2; consecutive frames 5 apart.
    n = range(ka, 0, 0, 49);
    build(g_e, ka, n, 2, 7);
    n = range(ka, range(ka, 0, 0, 19), 21, 49);
    build(g_a, ka, n, 2, 99);
    int r = pdc_align(g_e, 50, g_a, n, &al);
    s[0] = 0;
    if (r == 0) pdc_align_sentence(&al, 3, s, sizeof s);
    ok(r == 0 && al.nevent == 1 && al.event[0].kind == PDC_EV_DROP && al.event[0].e == 20 && al.nexact == 0
           && strcmp(s, "ACTUAL drops frame 20; frames 20… pair with EXPECTED's 21… (0 of 29 identical)") == 0,
       "lossy with a drop: '%s'", s);
    pdc_alignment_free(&al);
    n = range(ka, 0, 0, 49);
    build(g_a, ka, n, 2, 99);
    r0 = pdc_align(g_e, 50, g_a, 50, &al);
    ok(r0 == 0 && al.nevent == 0 && al.npair == 50,
       "lossy in step: no event (%d)", al.nevent);
    pdc_alignment_free(&al);

    // Every other frame of 100 doubled: 50 duplicates, more than a few edits.
    n = 0;
    for (int k = 0; k < 100; k++) {
        ka[n++] = k;
        if (k % 2) ka[n++] = k;
    }
    range(ka + 200, 0, 0, 99);
    build(g_e, ka + 200, 100, 0, 1);
    build(g_a, ka, 150, 0, 1);
    r = pdc_align(g_e, 100, g_a, 150, &al);
    ok(r == 0 && al.nevent == 50 && al.nevent > PDC_ALIGN_MAX_EVENTS && al.event[0].kind == PDC_EV_DUP,
       "50 duplicates: %d events, more than the %d said", r == 0 ? al.nevent : -1, PDC_ALIGN_MAX_EVENTS);
    pdc_align_sentence(&al, 3, s, sizeof s);
    ok(strstr(s, "; and 47 more") != NULL, "the sentence stops after 3: '...%s'",
       strlen(s) > 40 ? s + strlen(s) - 40 : s);
    char small[40];
    pdc_align_sentence(&al, 3, small, sizeof small);
    ok(strlen(small) < sizeof small, "a short buffer is cut, terminated");
    pdc_alignment_free(&al);

    // Bounds: the band cannot hold the length difference, or too many frames.
    pdc_sig* big = calloc(100000, sizeof *big);
    ok(big && pdc_align(big, 100000, big, 10, &al) == -E2BIG, "100000 frames against 10: -E2BIG");
    ok(pdc_align(g_e, PDC_ALIGN_MAX_FRAMES + 1, g_a, 10, &al) == -E2BIG, "more than PDC_ALIGN_MAX_FRAMES: -E2BIG");
    for (int i = 0; big && i < 100000; i++) big[i].hash = (uint64_t)i;
    ok(big && pdc_align(big, 100000, big, 100000, &al) == 0 && al.nevent == 0 && al.npair == 100000,
       "100000 frames in step: aligned within the cell budget");
    pdc_alignment_free(&al);
    free(big);
    ok(pdc_align(g_e, 0, g_a, 5, &al) == 0 && al.nevent == 1 && al.npair == 0, "empty EXPECTED: one event");
    pdc_alignment_free(&al);

    // Signatures of pixels: equal pixels, equal signature; one pixel, another hash; tiny frames.
    uint8_t img[40 * 30 * 4], img2[40 * 30 * 4];
    for (size_t i = 0; i < sizeof img; i++) img[i] = (uint8_t)(i * 31 % 251);
    memcpy(img2, img, sizeof img);
    pdc_sig s1, s2;
    pdc_frame_sig(img, 40 * 4, 40, 30, &s1);
    pdc_frame_sig(img2, 40 * 4, 40, 30, &s2);
    ok(s1.hash == s2.hash && memcmp(s1.thumb, s2.thumb, sizeof s1.thumb) == 0, "equal pixels, equal signatures");
    img2[4 * (17 * 40 + 23) + 1] ^= 1;
    pdc_frame_sig(img2, 40 * 4, 40, 30, &s2);
    ok(s1.hash != s2.hash, "one channel of one pixel: another hash");
    uint8_t tiny[3 * 2 * 4];
    memset(tiny, 200, sizeof tiny);
    pdc_frame_sig(tiny, 3 * 4, 3, 2, &s1);
    int filled = 0;
    for (size_t i = 0; i < sizeof s1.thumb; i++) filled += s1.thumb[i] == 200;
    ok(filled == 3 * 2 * 4, "a 3x2 frame fills 6 cells of the thumbnail (%d bytes of 200)", filled);
    return tap_done();
}
