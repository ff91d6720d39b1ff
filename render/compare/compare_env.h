/* compare_env — environment fingerprints beside goldens, what changed
 * between two of them, and accepting one change at a time.
 *
 * A fingerprint is a flat JSON object of component -> version ("FreeType":
 * "2.12.1"), as a run writes it under "environment" in summary.json
 * (src/pipeline/environment.h).  It is read from a directory
 * (DIR/environment.json, else DIR/summary.json), a summary.json, or an
 * environment file (an object with an "environment" object, or the flat
 * object itself).  Files over PDC_ENV_MAX_BYTES, nesting or more than
 * PDC_ENV_MAX_KEYS components are refused with a message naming the file.
 *
 * `--update` / `--generate` write EXPECTED/environment.json (or the
 * generate directory's) from ACTUAL's fingerprint; when a pair fails and the
 * two differ, pdc_compare puts the changed components in the result and
 * every report names them.  `--only GLOB` limits update / generate to the
 * pairs whose name matches (fnmatch without flags, as the manifest), and the
 * HTML report shows each failing pair's accepting command, shell-quoted.
 * `--format github` prints one GitHub Actions annotation per failing pair.
 */
#ifndef PDC_COMPARE_ENV_H
#define PDC_COMPARE_ENV_H

#include <stddef.h>
#include <stdio.h>

#include "compare/compare.h"

enum {
    PDC_ENV_MAX_BYTES = 16 << 20,   // an environment or summary file
    PDC_ENV_MAX_KEYS  = 1024,       // components of one fingerprint
};

#define PDC_ENV_FILE "environment.json"   // beside the goldens

typedef struct pdc_env {
    int    n;          // components
    char** key;        // names, in file order (n, owned)
    char** value;      // versions (n, owned)
    char*  source;     // the file read (owned)
} pdc_env;

/* Reads a fingerprint from path (see above).  -ENOENT with a message when
 * a directory holds neither file or a file has no "environment". */
int   pdc_env_load(const char* path, pdc_env* e, char* err, size_t errlen);
/* The same from n bytes in memory, named name in messages (the fuzzer's way in). */
int   pdc_env_parse(const char* buf, size_t n, const char* name, pdc_env* e, char* err, size_t errlen);
void  pdc_env_free(pdc_env* e);
/* The components whose version differs between a and b (absent on one side
 * counts), a's order first; *n = 0 when they agree.  -ENOMEM. */
int   pdc_env_diff(const pdc_env* a, const pdc_env* b, pdc_env_change** ch, int* n);
void  pdc_env_changes_free(pdc_env_change* ch, int n);
/* "FreeType 2.12.1 -> 2.13.2, Mesa 22.3.6 -> 24.0.1" (malloc'd; NULL when n = 0 or out of memory). */
char* pdc_env_changes_text(const pdc_env_change* ch, int n);
/* Writes e as {"environment": {...}, "from": source} through afile.h. */
int   pdc_env_write(const pdc_env* e, const char* path, char* err, size_t errlen);

/* 1 if s->only is empty or one of its globs matches the pair (its name, or
 * a PDF page's file name). */
int   pdc_only_match(const pdc_settings* s, const pdc_pair* p);
/* s in single quotes for a POSIX shell ('it'\''s'); bare when only safe
 * characters (malloc'd). */
char* pdc_shell_quote(const char* s);
/* The command that accepts pair p: s->accept_argv, then --update --only
 * with p's file name, its glob characters escaped (malloc'd; NULL without
 * accept_argv or out of memory). */
char* pdc_accept_command(const pdc_settings* s, const pdc_pair* p);
/* 1 when p fails the comparison (differ, missing, unreadable, new with strict) and was not updated. */
int   pdc_pair_fails(const pdc_result* res, const pdc_pair* p);
/* GitHub Actions workflow commands, one "::error file=...,title=...::message"
 * line per failing pair, escaped as GitHub's toolkit does (message: % CR LF;
 * properties also ':' and ','); malloc'd, "" when nothing fails. */
char* pdc_github_annotations(const pdc_result* res, const pdc_settings* s);
/* GitHub's escapes: a property value (prop = 1) or the message (malloc'd). */
char* pdc_github_escape(const char* s, int prop);

/* compare.c's hooks: after the comparison, the fingerprints of EXPECTED
 * and ACTUAL (directories only) into res; after update / generate, the
 * environment file beside the baselines. */
int   pdc_env_attach(const pdc_settings* s, pdc_result* res, char* err, size_t errlen);
int   pdc_env_store(const pdc_settings* s, pdc_result* res, char* err, size_t errlen);
void  pdc_env_result_free(pdc_result* res);

/* The reports' parts: report.json's "environment" object (and each failing
 * pair's "accept_command"), added to o, the result's JSON object; the HTML
 * paragraph on the environment; a failing pair's accepting command. */
struct json_object;
void  pdc_env_json_add(struct json_object* o, const pdc_result* res, const pdc_settings* s);
void  pdc_env_html(FILE* f, const pdc_result* res);
void  pdc_accept_html(FILE* f, const pdc_settings* s, const pdc_result* res, const pdc_pair* p);

#endif
