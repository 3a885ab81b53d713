/* The vtube engine: a 2D discrete-element simulation of inelastic disks between two plates that
 * oscillate vertically (J. Lee 1998). All lengths in cm, times in s, masses in g (CGS). */
#ifndef VT_SIM_H
#define VT_SIM_H

#include <stddef.h>
#include <stdatomic.h>
#include <stdint.h>

#include "vt_err.h"
#include "vt_sections.h"

typedef enum vt_sim_shear {
    VT_SIM_SHEAR_LITERAL = 0,  /* paper eq. (2): spring on the total shear displacement, force capped */
    VT_SIM_SHEAR_TRUNCATE = 1  /* Coulomb-truncated spring: δs is clipped to μ|Fn|/ks while sliding */
} vt_sim_shear;

/* Every parameter of a run. vt_sim_params_default() gives the paper's values. */
typedef struct vt_sim_params {
    int H;                  /* layers; N = round(H width / (2 radius_mean)); 0 when n_particles is set (12) */
    int n_particles;        /* number of disks instead of H (0 = use H) */
    double freq;            /* drive frequency f, Hz (10) */
    double gamma;           /* Γ = A (2πf)²/g (2) */
    int cycles;             /* measured drive cycles (200) */
    int transient;          /* discarded drive cycles before measuring (20) */
    uint64_t seed;          /* RNG seed (1) */
    double dt;              /* requested time step, s (1e-4); see vt_sim_effective_dt() */
    double width;           /* periodic width, cm (1) */
    double kn;              /* normal spring constant k_n, dyn/cm (5e4) */
    double ks;              /* tangential spring constant k_s, dyn/cm (5e4) */
    double damping;         /* normal damping γ, 1/s (1e3); overridden by restitution */
    double mu;              /* Coulomb friction coefficient μ (0.2) */
    double radius_mean;     /* mean radius, cm (0.1) */
    double radius_sd;       /* radius standard deviation, cm (0.02) */
    double radius_min;      /* truncation: radii outside [min, max] are redrawn (mean - 2.5 sd) */
    double radius_max;      /* (mean + 2.5 sd); negative = derive from mean and sd */
    double density;         /* areal density ρ, g/cm² (5) */
    double restitution;     /* if > 0: choose γ so that e_pp at radius_mean equals this (-1 = off) */
    vt_sim_shear shear;     /* shear law (truncate: Cundall-Strack slip, passive) */
    int samples_per_cycle;  /* rows of series.csv per drive cycle (100) */
    int frames_per_cycle;   /* frames.vtf snapshots per cycle (0 = no frames) */
    int frames_all;         /* 1: also record frames during the transient (0) */
    double gravity;         /* g, cm/s² (981) */
    double box_height;      /* top plate above the bottom plate, cm (1e4) */
    double settle_time_max; /* longest settling before the drive starts, s (5) */
    double settle_speed;    /* settling ends when every disk is slower than this, cm/s (1) */
    int checkpoint_every;   /* drive cycles between a run's checkpoints (50; 0: only after settling,
                               on SIGINT/SIGTERM and at the end); the results do not depend on it */
    int scalar_kernel;      /* 1: never use the AVX2 force kernel (0: use it when the CPU has
                               AVX2); both give the same bytes, a test compares them */
    int threads;            /* threads for this one run: 0 = automatic: every core for piles of
                               1000 disks or more (the team then times itself against one
                               thread and takes the faster), one below (where a second thread
                               does not pay); the results are the same bytes for every count.
                               Sweeps, which run runs side by side, set 1 (0) */
} vt_sim_params;

void vt_sim_params_default(vt_sim_params *p);

/* Check ranges and consistency; on failure err names the option (as spelled on the command line)
 * and the reason. Needs the radii to check the time step, so it is done in vt_sim_create too. */
vt_status vt_sim_params_check(const vt_sim_params *p, vt_err *err);

/* Derived quantities. */
double vt_sim_amplitude(const vt_sim_params *p);        /* A = Γ g / (2πf)² */
int vt_sim_particle_count(const vt_sim_params *p);      /* N */
double vt_sim_damping(const vt_sim_params *p);          /* γ actually used (restitution applied) */
/* The step actually used: the largest step <= dt that puts a whole number of steps in each sample
 * interval, so that series.csv is sampled exactly at k T / samples_per_cycle. */
double vt_sim_effective_dt(const vt_sim_params *p, long *steps_per_sample);

/* Analytic restitution and contact time of the linear damped contact (paper eq. 1):
 * e = exp(-γ t_c / 2), t_c = π / sqrt(k/m_e - γ²/4). Returns 0 with *tc = INFINITY when the
 * contact is overdamped. Radius ai or aj = 0 means a wall (m_e = m_i). */
double vt_sim_restitution_pair(double kn, double gamma, double density, double ai, double aj,
                               double *tc);
/* γ such that two disks of radius a have restitution e. */
double vt_sim_damping_for_restitution(double kn, double density, double a, double e);
/* Truncation bounds of the radius distribution (mean ± 2.5 sd unless set). */
void vt_sim_radius_bounds(const vt_sim_params *p, double *lo, double *hi);

/* ---- the engine state ---- */

typedef struct vt_sim vt_sim;

/* Draw radii from the seed, place the disks in a column without overlap (plate at rest). */
vt_status vt_sim_create(vt_sim **s, const vt_sim_params *p, vt_err *err);
/* n disks with the given radii, all at rest at x = y = 0: place them with vt_sim_set_disk().
 * Used by validation and tests. */
vt_status vt_sim_create_with_radii(vt_sim **s, const vt_sim_params *p, int n, const double *radius,
                                   vt_err *err);
void vt_sim_free(vt_sim *s);

void vt_sim_set_disk(vt_sim *s, int i, double x, double y, double vx, double vy, double omega);
/* Plate motion. 0: at rest at A sin(2πf t_start) (settling). 1: y = A sin(2πft) from t_start on,
 * t_start = −T/4 (rounded to a step): the drive begins at the plate's lowest point, at rest. */
void vt_sim_set_drive(vt_sim *s, int on);
/* Remove the plates (free-space experiments such as a pair collision). */
void vt_sim_set_walls(vt_sim *s, int on);

/* Advance one step. Fails with VT_EPHYSICS naming the disk if one leaves the box. */
vt_status vt_sim_step(vt_sim *s, vt_err *err);
/* A flag that, once set (e.g. by a signal handler), makes vt_sim_settle stop with VT_ECANCEL;
 * NULL for none. vt_sim_run_to_dir sets it from its hooks. */
void vt_sim_set_cancel(vt_sim *s, const atomic_int *flag);
/* Let the pile settle with the plate at rest: returns the settling time used via *t_settle. */
vt_status vt_sim_settle(vt_sim *s, double *t_settle, int *settled, vt_err *err);

typedef struct vt_sim_view {
    int n;
    const double *x, *y, *vx, *vy, *theta, *omega, *radius, *mass;
    double t;          /* drive clock (plate at A sin 2πft), s; 0 before the drive starts */
    long step;         /* steps since the drive started */
    long clock_step;   /* t / dt (negative during the first quarter cycle of the drive) */
    double plate_y;    /* bottom plate position, cm */
    double plate_v;    /* bottom plate velocity, cm/s */
    double dt;         /* step used, s */
    int contacts;      /* disk-disk plus disk-plate contacts with positive overlap */
    double max_sink;   /* deepest plate overlap so far as a fraction of that disk's radius
                          (> 1: a centre went below the plate surface) */
    long neighbor_builds;     /* neighbour-list builds so far */
    long neighbor_candidates; /* pairs the builds examined */
} vt_sim_view;

/* A view of the current state (x wrapped into [0, width)); valid until the next step. */
void vt_sim_get_view(vt_sim *s, vt_sim_view *v);

/* Drive clock, bottom plate height and contact count, without building a whole view. */
void vt_sim_get_clock(const vt_sim *s, double *t, double *plate_y, int *contacts);

/* What series.csv records of the pile at one instant (docs/formats.md, series.csv). */
typedef struct vt_sim_obs {
    double Y;      /* centre of mass height, sum m y / sum m, cm (the paper's Y) */
    double Ymean;  /* plain mean height of the disks, cm */
    double R;      /* dispersion sqrt(<y^2> - <y>^2) over the disks, unweighted as the paper, cm */
    double KE;     /* kinetic energy, translation and rotation (I = m a^2 / 2), erg */
} vt_sim_obs;

void vt_sim_observables(const vt_sim *s, vt_sim_obs *o);

/* The bottom plate: the impulse its contacts gave the disks since the last call (dyn s, upward
 * positive: the push of the disks on the plate, by action and reaction), exactly as the
 * integrator's half-kicks gave it, so that over whole cycles it balances the pile's weight; and
 * the number of disks overlapping it now. The impulse is reset. */
double vt_sim_take_bottom_impulse(vt_sim *s, int *touching);

/* The state a checkpoint saves: everything the future of the run depends on, as little-endian
 * bytes (docs/formats.md), and back into an engine made by vt_sim_create from the same
 * parameters (the radii are checked). A corrupt state is refused (VT_EFORMAT), never half-used:
 * the engine must then be freed. */
vt_status vt_sim_state_save(const vt_sim *s, vt_le_writer *w, vt_err *err);
vt_status vt_sim_state_load(vt_sim *s, vt_le_reader *r, vt_err *err);

/* ---- a whole run into a directory ---- */

typedef struct vt_sim_run_hooks {
    /* called about every 1% of the work: phase is "settle", "transient" or "measure" */
    void (*progress)(void *user, const char *phase, double done, double total);
    void *user;
    const atomic_int *cancel; /* when non-NULL and set, the run stops with VT_ECANCEL */
} vt_sim_run_hooks;

/* Run the paper's protocol into dir (which must exist): series.csv and (frames_per_cycle > 0)
 * frames.vtf as the run goes, checkpoint.vtc after settling, every checkpoint_every cycles, on a
 * cancel and at the end, and run.json last: a directory with run.json holds a complete run. A
 * cancel (hooks->cancel) returns VT_ECANCEL after a checkpoint, so vt_sim_run_resume continues
 * the run; any other failure after the first checkpoint leaves it resumable too, and one before
 * it leaves nothing. hooks may be NULL. */
vt_status vt_sim_run_to_dir(const vt_sim_params *p, const char *dir, const vt_sim_run_hooks *hooks,
                            vt_err *err);
/* Continue an interrupted run from dir/checkpoint.vtc to its planned end; series.csv and
 * frames.vtf are cut to what the checkpoint counts, and the result is byte for byte that of a
 * run never interrupted. A checkpoint of another vtube, another layout or with a bad checksum
 * is refused naming the reason (VT_EFORMAT), before anything is changed. */
vt_status vt_sim_run_resume(const char *dir, const vt_sim_run_hooks *hooks, vt_err *err);
/* Add more_cycles measured cycles to a complete run (from its final checkpoint): run.json and
 * the analysis files go first, and come back (run.json recording the extension) when the
 * longer run is complete, equal byte for byte to a run planned that long. */
vt_status vt_sim_run_extend(const char *dir, int more_cycles, const vt_sim_run_hooks *hooks,
                            vt_err *err);

/* What a directory holds. */
typedef enum vt_sim_run_state {
    VT_SIM_RUN_NONE = 0,    /* no run: neither run.json nor a checkpoint */
    VT_SIM_RUN_INTERRUPTED, /* a checkpoint and no run.json: vtube resume continues it */
    VT_SIM_RUN_COMPLETE     /* run.json */
} vt_sim_run_state;

typedef struct vt_sim_run_info {
    vt_sim_run_state state;
    double cycle;          /* drive cycles done at the checkpoint (since the drive started) */
    int cycles_planned;    /* transient + measured cycles of the plan */
} vt_sim_run_info;

/* Check a checkpoint file whole, without running anything: every checksum, the parameters, the
 * engine state loaded into a fresh engine, the run section. Piles above max_disks (0: any) are
 * refused before anything is built (for the fuzz target). */
vt_status vt_sim_checkpoint_verify(const char *path, int max_disks, vt_err *err);

/* Look at dir without changing it; a checkpoint that cannot be read is an error naming why. */
vt_status vt_sim_run_probe(const char *dir, vt_sim_run_info *info, vt_err *err);

#endif
