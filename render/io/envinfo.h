/* envinfo — the stack that decides a run's pixels and numbers, as named
 * components and their versions ("FreeType" -> "2.12.1").
 *
 * Each layer adds the libraries it calls itself (pdr_io_env here,
 * pdr_plot_env, pdr_video_env, ...), asking the library at run time where
 * it has a version call, so the value is the library actually loaded, not
 * the headers built against; a value known only at compile time says so in
 * its key ("libdeflate (compile-time)").  The caller (src/pipeline)
 * assembles the whole list and writes it into summary.json and the run
 * manifest; `pendulum compare` reads it back as a flat JSON object.
 * Keys are display names, unique; adding a key twice replaces its value.
 * Values are one line (control characters become spaces) and are cut at
 * PDR_ENV_VALUE bytes.  No allocation: the list is a fixed array.
 */
#ifndef PDR_ENVINFO_H
#define PDR_ENVINFO_H

enum {
    PDR_ENV_MAX   = 48,    // components in one list
    PDR_ENV_KEY   = 48,    // bytes of a key, NUL included
    PDR_ENV_VALUE = 256,   // bytes of a value, NUL included
};

typedef struct pdr_env {
    int  n;                                   // components in use
    char key[PDR_ENV_MAX][PDR_ENV_KEY];       // display names ("FreeType")
    char value[PDR_ENV_MAX][PDR_ENV_VALUE];   // versions ("2.12.1")
} pdr_env;

/* Sets key to the formatted value (replacing an earlier one); a full list
 * drops the component and returns -ENOSPC. */
int  pdr_env_add(pdr_env* e, const char* key, const char* fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* The value of key, or NULL. */
const char* pdr_env_get(const pdr_env* e, const char* key);
/* render/io's libraries: libpng, zlib, libdeflate. */
void pdr_io_env(pdr_env* e);
/* The loaded shared object whose file name starts with prefix ("libx264.so"),
 * as its resolved file name ("libx264.so.164") in out; -ENOENT when none is. */
int  pdr_env_loaded_lib(const char* prefix, char* out, int outlen);

#endif
