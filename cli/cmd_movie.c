/* Placeholder until the subcommand lands: it says so and fails. */
#include "cli.h"

int vt_cmd_movie(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return vt_cli_failf("'vtube movie' is not implemented yet");
}
