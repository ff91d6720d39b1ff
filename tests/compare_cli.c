/* compare_cli — `pendulum compare` as a program of its own, until src/main.c
 * dispatches to it: the CLI tests, the report check and golden_check.sh run it. */
#include "cmd_compare.h"

#include <stdio.h>

int main(int argc, char** argv)
{
    char name[] = "compare";
    argv[0] = name;
    int code = pd_cmd_compare(argc, argv);
    fflush(stdout);
    return code;
}
