/* vt_synth_frames OUT.vtf [H] [cycles] [frames-per-cycle]: write a synthetic frames.vtf (a pile
 * of H layers on an analytic trajectory, see synth.h) for movie tests and the benchmark. */
#include <stdio.h>
#include <stdlib.h>

#include "synth.h"

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 5) {
        fprintf(stderr, "usage: vt_synth_frames OUT.vtf [H=28] [cycles=4] [frames-per-cycle=24]\n");
        return 2;
    }
    int H = argc > 2 ? atoi(argv[2]) : 28;
    int cycles = argc > 3 ? atoi(argv[3]) : 4;
    int fpc = argc > 4 ? atoi(argv[4]) : 24;
    if (H < 1 || cycles < 1 || fpc < 1) {
        fprintf(stderr, "vt_synth_frames: H, cycles and frames-per-cycle must be positive\n");
        return 2;
    }
    synth_run s;
    if (synth_create(&s, H) != 0)
        return 1;
    int rc = synth_write(&s, argv[1], cycles * fpc + 1, fpc) == 0 ? 0 : 1;
    synth_free(&s);
    return rc;
}
