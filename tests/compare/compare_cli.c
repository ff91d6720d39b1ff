/* compare_cli — `pendulum compare` as a program of its own, linked with the
 * whole module: the report and matplotlib checks run it.  Like
 * pendulum, it takes the word "compare" first (and also works without it). */
#include "cli/cmd_compare.h"

#include <stdio.h>
#include <string.h>

int main(int argc, char** argv)
{
    char name[] = "compare";
    if (argc > 1 && strcmp(argv[1], "compare") == 0) {
        argv++;
        argc--;
    }
    argv[0] = name;
    pd_cli cli = { .cmd = "compare", .out = stdout, .err = stderr };
    int code = pd_cmd_compare(&cli, argc, argv);
    fflush(stdout);
    return code;
}
