/* Placeholder until the subcommand lands: it says so and fails. */
#include "cli.h"

int vt_cmd_render(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return vt_cli_failf("'vtube render' is not implemented yet");
}
