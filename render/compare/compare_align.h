/* compare_align — which frame of ACTUAL belongs to which frame of EXPECTED.
 *
 * Each decoded frame gets a signature: a 64-bit hash of its pixels (of
 * the decoded planes where they are byte-comparable, else of RGBA; equal
 * hashes: the frames are taken as identical) and an 8 x 8 RGBA thumbnail of
 * cell means (how alike two different frames are).  The two
 * sequences are aligned by a banded edit distance: a pair of identical
 * frames costs 0, a pair of different frames 1 + min(d / 8, 1) (d the mean
 * absolute thumbnail difference, 0..255), a frame on one side only 1.5 -- so
 * one changed frame stays a pair (cost <= 2 < 3), a drop is a gap and not a
 * shifted run of different frames, and in lossy videos, where no frame is
 * identical, the more alike pairing wins.  The band is |i - j| <= W with
 * W = |ne - na| + 16, cut to PDC_ALIGN_MAX_CELLS cells; frames past
 * PDC_ALIGN_MAX_FRAMES a side are not aligned (lockstep only).  Ties put a
 * gap as late as possible, so the second copy of a repeated frame is the
 * extra one.
 *
 * The alignment is read as events, gaps merged into runs: leading and
 * trailing frames of one side only (an offset, a cut end), and inside the
 * video dropped frames (EXPECTED only), duplicated frames (ACTUAL only,
 * equal to the frame before) and inserted frames (ACTUAL only, new).
 * pdc_align_sentence() says it: "ACTUAL drops frame 10; frames 10… match
 * EXPECTED's 11… exactly".  Indices are 0-based.
 */
#ifndef PDC_COMPARE_ALIGN_H
#define PDC_COMPARE_ALIGN_H

#include <stddef.h>
#include <stdint.h>

enum {
    PDC_THUMB = 8,                    // thumbnail side, cells
    PDC_ALIGN_MAX_FRAMES = 1 << 17,   // frames a side that are aligned
    PDC_ALIGN_MAX_CELLS = 1 << 22,    // cells of the banded table (a byte each)
    PDC_ALIGN_BAND = 16,              // band beyond |ne - na|
    PDC_ALIGN_MAX_EVENTS = 8,         // more: the videos are not one another's edit
};

typedef struct pdc_sig {
    uint64_t hash;                             // of width, height and the RGBA rows
    uint8_t  thumb[PDC_THUMB * PDC_THUMB * 4]; // RGBA area means, row-major
} pdc_sig;

typedef enum pdc_event_kind {
    PDC_EV_LEAD_DROP,    // ACTUAL lacks EXPECTED's first `count` frames
    PDC_EV_LEAD_EXTRA,   // ACTUAL has `count` frames before EXPECTED's first
    PDC_EV_DROP,         // ACTUAL lacks EXPECTED's frames e .. e+count-1
    PDC_EV_DUP,          // ACTUAL's frames a .. a+count-1 repeat the frame before (EXPECTED's e-1)
    PDC_EV_INSERT,       // ACTUAL's frames a .. a+count-1 are new, before EXPECTED's e
    PDC_EV_TAIL_DROP,    // ACTUAL lacks EXPECTED's last `count` frames (from e)
    PDC_EV_TAIL_EXTRA,   // ACTUAL has `count` frames after EXPECTED's last (from a)
} pdc_event_kind;

typedef struct pdc_event {
    pdc_event_kind kind;
    int e;               // EXPECTED's frame where it happens (the first dropped, or the next paired)
    int a;               // ACTUAL's frame where it happens (the first extra, or the next paired)
    int count;           // frames in the run
    int next_e, next_a;  // the pair after the event (-1: none), whose run the sentence describes
    int run;             // pairs in that run (up to the next event)
    int run_exact;       // of which identical
} pdc_event;

typedef struct pdc_alignment {
    int        npair;    // aligned pairs
    int*       pe;       // EXPECTED's frame of each pair (npair)
    int*       pa;       // ACTUAL's frame of each pair (npair)
    int        nevent;
    pdc_event* event;    // in order (nevent)
    int        nexact;   // identical pairs
} pdc_alignment;

/* The signature of an RGBA8 frame: the hash of its rows and its thumbnail. */
void pdc_frame_sig(const uint8_t* rgba, int stride, int width, int height, pdc_sig* s);
/* The thumbnail alone (PDC_THUMB^2 * 4 bytes), from about 128 samples a side. */
void pdc_frame_thumb(const uint8_t* rgba, int stride, int width, int height, uint8_t* thumb);
/* h extended by n bytes at p (not cryptographic: equal hashes only pair frames,
 * the pixels are compared afterwards). */
uint64_t pdc_hash_bytes(uint64_t h, const uint8_t* p, size_t n);
/* Aligns se (ne) with sa (na); -ENOMEM, or -E2BIG when the lengths differ by
 * more than the band can hold or a side has more than PDC_ALIGN_MAX_FRAMES. */
int  pdc_align(const pdc_sig* se, int ne, const pdc_sig* sa, int na, pdc_alignment* al);
void pdc_alignment_free(pdc_alignment* al);
/* The events in words, "; " between them, at most `max` of them then "and N
 * more"; "" when there are none. */
void pdc_align_sentence(const pdc_alignment* al, int max, char* out, size_t len);

#endif
