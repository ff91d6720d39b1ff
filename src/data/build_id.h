/* build_id — which build wrote a file: the version and the source commit,
 * "0.1.0-g1a2b3c4d5e6f" (plus "-dirty-<hash of the diff>" for uncommitted
 * changes; "0.1.0-src-<hash of the sources>" built outside git).
 *
 * The value lives in one file that meson's vcs_tag generates in the build
 * tree from the .c.in template beside this header (tools/build_id.py prints
 * the id), so a new commit recompiles that file and relinks, nothing more.
 * Data outputs carry it (summary.json, the sweep's metadata); figures,
 * frames and videos do not: their bytes stay the same from commit to
 * commit. */
#ifndef PD_BUILD_ID_H
#define PD_BUILD_ID_H

const char* pd_build_id(void);

#endif
