/* compare_priv — helpers shared by the compare*.c files (not an API):
 * string lists, paths, file copies, and the directory walk. */
#ifndef PDC_COMPARE_PRIV_H
#define PDC_COMPARE_PRIV_H

#include <stddef.h>

typedef struct pdc_strlist {
    char** v;     // strings (n, owned)
    int    n;
    int    cap;
} pdc_strlist;

int   pdc_strlist_push(pdc_strlist* l, const char* s);
void  pdc_strlist_sort(pdc_strlist* l);
void  pdc_strlist_free(pdc_strlist* l);

/* "a/b" (malloc'd); a may be "" or end in '/'. */
char* pdc_path_join(const char* a, const char* b);
/* Copies src to dst atomically, creating dst's directories. */
int   pdc_copy_file(const char* src, const char* dst, char* err, size_t errlen);

enum {
    PDC_WALK_MAX_DEPTH = 64,       // deeper is not a set of outputs
    PDC_WALK_MAX_FILES = 1 << 20,  // more is not either
};

/* Relative paths of the regular files under root, sorted, hidden entries
 * skipped (temporaries of atomic writes, editor files, VCS data).  Each
 * directory is entered once, by device and inode: a second way into one (a
 * symlink loop, or two links to one place) is put in `cut` as "path/". */
int   pdc_walk(const char* root, pdc_strlist* files, pdc_strlist* cut, char* err, size_t errlen);


/* ---- the driver's state, shared by compare.c, compare_video.c, compare_hash.c */

#include "compare/compare.h"
#include "compare/compare_codecs.h"
#include "compare/compare_manifest.h"

typedef struct pdc_hashlib pdc_hashlib;
typedef struct pdc_prefetch pdc_prefetch;

typedef struct pdc_ctx {
    const pdc_settings* s;        // the command line's rules and outputs
    pdc_settings        eff;      // the current pair's rules (s with its manifest line)
    pdc_manifest        manifest; // rules per file (nrule 0 when none)
    pdr_image           mask;     // s->mask_path's pixels (data NULL if none)
    const pdc_codecs*   codecs;   // loaded on the first video, SVG or PDF
    const pdc_codecs*   vcodecs;  // SVG and PDF only (the light binary's small module), until codecs
    pdc_prefetch*       pre;      // -j N: a directory's PNG pairs decoded ahead (NULL: none)
    pdc_hashlib*        lib;      // s->hashes, read (NULL if none)
    pdc_hashlib*        out_lib;  // hashes to write (NULL if none)
    int                 index;    // of the pair in the result (names its report files)
    char*               err;      // where a fatal (output) error goes
    size_t              errlen;
    int                 fatal;    // an output could not be written: stop
} pdc_ctx;

int   pdc_fatal(pdc_ctx* c, int code, const char* msg);
void  pdc_pair_message(pdc_pair* p, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
/* The decoders, loaded once; NULL with the pair's status set to an error. */
const pdc_codecs* pdc_ctx_codecs(pdc_ctx* c, pdc_pair* p);

/* Report images: "img/007-dir__name.png-f00012-expected.png" in *rel. */
pdc_shot* pdc_add_shot(pdc_pair* p, int frame);
int   pdc_report_image(pdc_ctx* c, pdc_pair* p, int frame, const char* which,
                       const char* src_path, const pdr_image* img, char** rel);
int   pdc_report_diff(pdc_ctx* c, pdc_pair* p, int frame, const pdr_image* e,
                      const pdr_image* a, char** rel);
int   pdc_write_diff(pdc_ctx* c, const char* path, const pdr_image* e, const pdr_image* a);

void  pdc_compare_video_pair(pdc_ctx* c, pdc_pair* p, int single);
/* compare_data_pair.c: a CSV / NPZ / JSON pair as numbers (the verdict in p, details in p->data). */
void  pdc_compare_data_pair(pdc_ctx* c, pdc_pair* p);

/* compare_image.c: a PNG pair (either side may be absent: hashes only), the pages of two SVG/PDF files. */
void  pdc_compare_png_pair(pdc_ctx* c, pdc_pair* p, int have_e, int have_a, int single);
int   pdc_compare_vector_files(pdc_ctx* c, pdc_result* res, const char* name, const char* pe,
                               const char* pa, int single);

/* compare_result.c: the result's bookkeeping. */
pdc_pair* pdc_result_add(pdc_result* res, const char* name, const char* e, const char* a, pdc_kind kind);
void  pdc_count_pair(pdc_result* res, const pdc_pair* p);
int   pdc_add_ignored(pdc_result* res, const char* name);
/* The pair's rules into c->eff: the command line's, or its manifest line's. */
int   pdc_pair_rules(pdc_ctx* c, pdc_pair* p, const char* file_name);

/* Hash libraries (compare_hash.c): a JSON object of relative path -> SHA-256. */
int   pdc_hashlib_read(const char* path, pdc_hashlib** lib, char* err, size_t errlen);
pdc_hashlib* pdc_hashlib_new(void);
/* The hex hash of name, or NULL. */
const char* pdc_hashlib_get(const pdc_hashlib* lib, const char* name);
int   pdc_hashlib_set(pdc_hashlib* lib, const char* name, const char* hex);
/* Names in the library (sorted), for those missing on disk. */
int   pdc_hashlib_names(const pdc_hashlib* lib, pdc_strlist* out);
int   pdc_hashlib_write(const pdc_hashlib* lib, const char* path, char* err, size_t errlen);
void  pdc_hashlib_free(pdc_hashlib* lib);
/* SHA-256 of the decoded pixels (size, depth, RGBA rows), 64 hex digits + NUL. */
void  pdc_image_hash(const pdr_image* img, char hex[65]);

/* compare_paths.c: the one check of outputs against inputs.  -EINVAL with
 * the words in err when an output file (junit, diff, write_hashes) or
 * directory (report_dir, generate_dir) is an input file (EXPECTED, ACTUAL,
 * the mask, the manifest; by name after resolving links, or by device and
 * inode) or lies inside an input directory: it would overwrite a baseline or
 * become part of the next comparison.  Called before anything is written. */
int   pdc_check_outputs(const pdc_settings* s, const char* expected, const char* actual,
                        char* err, size_t errlen);
/* -EINVAL unless dst, links resolved (its nearest existing ancestor when it
 * does not exist yet), is root or below it: a symlinked subdirectory or file
 * of root may point inside root but not out of it.  role names the option. */
int   pdc_check_inside(const char* role, const char* root, const char* dst, char* err, size_t errlen);

/* compare_image.c, -j N: pairs of PNG files queued in the walk's order
 * (pdc_prefetch_add creates *f), then decoded ahead on `threads` threads;
 * pdc_compare_png_pair takes a queued pair's images instead of reading the
 * files, and everything else (verdicts, reports, hashes) stays in the
 * walk's thread and order, so the output is -j 1's byte for byte. */
int   pdc_prefetch_add(pdc_prefetch** f, const char* pe, const char* pa, long max_px, int ignore_trns);
int   pdc_prefetch_start(pdc_prefetch* f, int threads);
void  pdc_prefetch_free(pdc_prefetch* f);

/* Baselines (compare_hash.c): copies ACTUAL files per s->update / s->generate_dir. */
int   pdc_update_baselines(pdc_ctx* c, pdc_result* res);

#endif
