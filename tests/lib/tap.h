/* tap — a minimal TAP producer for meson's `protocol: 'tap'`.
 * ok(cond, fmt, ...) prints one test point; tap_done() prints the plan and
 * returns the exit status.  Header-only so each test is one program. */
#ifndef PD_TAP_H
#define PD_TAP_H

#include <stdarg.h>
#include <stdio.h>

typedef struct tap_state { int n, failed; } tap_state;

static tap_state tap_;

static int ok(int cond, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
static int ok(int cond, const char* fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    printf("%s %d - ", cond ? "ok" : "not ok", ++tap_.n);
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    if (!cond) tap_.failed++;
    fflush(stdout);
    return cond;
}

static int tap_done(void)
{
    printf("1..%d\n", tap_.n);
    fflush(stdout);
    return tap_.failed ? 1 : 0;
}

#endif
