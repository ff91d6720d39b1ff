#include <stdio.h>
#include <string.h>

#include "pd_config.h"

int main(int argc, char** argv)
{
    if (argc > 1 && strcmp(argv[1], "--version") == 0) {
        printf("pendulum %s\n", PD_VERSION);
        return 0;
    }
    fprintf(stderr, "pendulum: usage: pendulum run [SCENARIO.ini]\n");
    return 2;
}
