/* A step split into parts gives the bytes of the whole step: one engine on one part, one on
 * three parts run by three threads, and one on three parts run in turn on one thread (what
 * vt_step.c runs when the threads are not faster), compared after every step on a
 * wide pile that rebuilds its list and whose parts exchange pairs. Skipped (77) without AVX2,
 * where a run has one part. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "vt_engine.h"

/* The team runs every step its own way, however fast each way is on this machine. */
static void keep_mode(vt_sim *s, int mode)
{
    s->team = (vt_sim_team_choice){.mode = mode, .left = 1L << 30};
}

static int same_state(const vt_sim *a, const vt_sim *b)
{
    const size_t bytes = (size_t)a->n * sizeof(double);
    return !memcmp(a->x, b->x, bytes) && !memcmp(a->y, b->y, bytes) &&
           !memcmp(a->vx, b->vx, bytes) && !memcmp(a->vy, b->vy, bytes) &&
           !memcmp(a->omega, b->omega, bytes) && !memcmp(a->th, b->th, bytes) &&
           !memcmp(a->fx, b->fx, bytes) && !memcmp(a->fy, b->fy, bytes) &&
           !memcmp(a->tq, b->tq, bytes) && a->contacts == b->contacts &&
           a->max_sink == b->max_sink && a->rebuilds == b->rebuilds;
}

int main(void)
{
    if (!vt_sim_kernel_avx2_supported()) {
        printf("test_parts: skipped (no AVX2: one part only)\n");
        return 77;
    }
    vt_sim_params p;
    vt_sim_params_default(&p);
    p.n_particles = 517;
    p.width = 8;
    p.gamma = 3;
    p.settle_time_max = 0.3;
    vt_sim *one, *team, *turns;
    vt_err err = {0};
    p.threads = 1;
    REQUIRE(vt_sim_create(&one, &p, &err) == VT_OK, "%s", err.msg);
    p.threads = 3;
    REQUIRE(vt_sim_create(&team, &p, &err) == VT_OK, "%s", err.msg);
    REQUIRE(vt_sim_create(&turns, &p, &err) == VT_OK, "%s", err.msg);
    REQUIRE(one->nparts == 1 && team->nparts == 3 && turns->nparts == 3,
            "parts %d, %d, %d (expected 1, 3, 3)", one->nparts, team->nparts, turns->nparts);
    vt_sim *e[3] = {one, team, turns};
    const char *name[3] = {"one part", "three threads", "three parts in turn"};
    long step = 0, fails = 0;
    for (int phase = 0; phase < 2 && !fails; phase++) {
        for (int k = 0; k < 3; k++)
            vt_sim_set_drive(e[k], phase); /* settling, then the drive */
        for (int n = 0; n < 2500 && !fails; n++, step++) {
            keep_mode(team, VT_SIM_TEAM_THREADS);
            keep_mode(turns, VT_SIM_TEAM_SERIAL);
            for (int k = 0; k < 3; k++)
                REQUIRE(vt_sim_step(e[k], &err) == VT_OK, "%s, step %ld: %s", name[k], step,
                        err.msg);
            for (int k = 1; k < 3; k++)
                if (!same_state(one, e[k])) {
                    CHECK(0, "%s differs from one part at step %ld", name[k], step);
                    fails++;
                }
        }
    }
    CHECK(one->rebuilds > 10, "only %ld list builds", one->rebuilds);
    printf("  %d disks, %ld steps, %ld list builds, parts of the team: [%d, %d) [%d, %d) [%d, %d)\n",
           one->n, step, one->rebuilds, team->parts[0].d0, team->parts[0].d1, team->parts[1].d0,
           team->parts[1].d1, team->parts[2].d0, team->parts[2].d1);
    for (int k = 0; k < 3; k++)
        vt_sim_free(e[k]);
    return check_done("test_parts");
}
