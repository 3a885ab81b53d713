/* The grid of a sweep: value lists for H, Γ, f and the seeds, and the deterministic run id and
 * seed of every grid point (pure functions, so a task list for a cluster gives the same runs). */
#ifndef VT_CLI_SWEEP_GRID_H
#define VT_CLI_SWEEP_GRID_H

#include <stddef.h>
#include <stdint.h>

#include "vt_sim.h"

typedef struct vt_sweep_list {
    size_t n;
    double v[4096];
} vt_sweep_list;

/* Parse "a:b", "a:b:step" or comma-separated values and ranges ("1:5,8,12:30:2") into l,
 * keeping the order and dropping repeats. integer: only whole numbers. Returns 0, or -1 with a
 * reason in why. */
int vt_sweep_parse_list(const char *text, int integer, double lo, double hi, vt_sweep_list *l,
                        char *why, size_t why_size);

/* The seed of seed index k (1-based) of a sweep whose base seed is base: base + k - 1. It does
 * not depend on the grid point, so `vtube run --seed S` with the same options repeats a run. */
uint64_t vt_sweep_seed(uint64_t base, int k);

/* The run id of p: "<H12|N1>_G<gamma>_f<freq>_s<seed>", then "_" and the variant tokens of the
 * options that differ from def (vt_sim_params_default), in a fixed order, e.g. "_c40_e0.8". */
void vt_sweep_run_id(const vt_sim_params *p, const vt_sim_params *def, char *buf, size_t size);

/* Tokens that only change how long or how densely a run is recorded, not its physics. */
int vt_sweep_token_is_measurement(const char *token);

#endif
