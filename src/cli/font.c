/* font — the command context's font, resolved once for every command that
 * draws (cli.h: pd_cli_font).  Apart from cli.c because it needs
 * render/plot, which the light launcher must not link. */
#include "cli/cli.h"

#include <stdio.h>

#include "figures/figures.h"

const char* pd_cli_font(pd_cli* c, char* err, size_t errlen)
{
    if (c->font_used[0]) return c->font_used;
    char warn[1200];
    int fallback;
    if (pd_figures_font(c->font_file, c->font_used, sizeof c->font_used, &fallback, warn, sizeof warn, err,
                        errlen) < 0) {
        c->font_used[0] = 0;
        return NULL;
    }
    if (warn[0] && c->err) fprintf(c->err, "pendulum %s: %s\n", c->cmd, warn);
    return c->font_used;
}
