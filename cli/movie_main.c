/* vtube-movie: the movie encoder of vtube, a program of its own so that only it loads libav
 * (helper_exec.c). vtube runs it as `vtube-movie movie ARGS...` for `vtube movie ARGS...`. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "movie") != 0) {
        fprintf(stderr, "vtube-movie: the movie encoder of vtube; run it as 'vtube movie' "
                        "('vtube help movie' describes it)\n");
        return VT_EXIT_USAGE;
    }
    return vt_cli_finish(vt_cmd_movie(argc - 1, argv + 1));
}
