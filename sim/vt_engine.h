/* Internal state of the engine, shared by its translation units (not installed API).
 *
 * Every field of struct vt_sim is marked STATE (the future of the run depends on it: what a
 * checkpoint must save for a bit-exact resume), DERIVED (a pure function of the parameters and
 * the radii, recomputed at creation) or SCRATCH (recomputed before it is read in every step). */
#ifndef VT_ENGINE_H
#define VT_ENGINE_H

#include <stdatomic.h>

#include "vt_sim.h"

/* The history of one contact: what the law needs of the last step (vt_engine.c). 32 bytes, so
 * that the AVX2 kernel reads and writes it as one vector. */
typedef struct vt_sim_hist {
    double ds; /* total shear displacement δs since the contact began, cm */
    double fn; /* normal force at the last step (positive = repulsive), dyn */
    double ft; /* tangential force at the last step, dyn */
    double vn; /* normal relative velocity at the last step, cm/s */
} vt_sim_hist;

/* The disk–disk neighbour list in compressed rows: the pairs of disk i are entries
 * start[i] .. start[i+1]−1, partners j > i in increasing order. Structure of arrays: the loop
 * over all entries each step reads only j, shift, sum2 and active (21 bytes an entry, in L1);
 * the other arrays are touched only for the pairs in contact. Which pairs that do not touch are
 * listed changes no result (such a pair contributes nothing), so of the list only the pairs in
 * contact, their shift and their history are STATE. */
typedef struct vt_sim_list {
    int *start;            /* [n + 1] row starts */
    int *i;                /* row of each entry (for the flat loop of the AVX2 kernel) */
    int *j;                /* partner disk */
    unsigned char *active; /* overlap was positive at the end of the last step */
    double *shift;         /* periodic image: the separation is x_i − x_j − shift */
    double *sum2;          /* (a_i + a_j)², cm² */
    double *me;            /* effective mass m_i m_j / (m_i + m_j), g */
    vt_sim_hist *hist;     /* contact history */
    int cap;               /* entries allocated (the arrays hold 4 more, see VT_SIM_LIST_PAD) */
} vt_sim_list;

/* Entries past the end of the list that the build fills with a harmless pair (i = j = 0,
 * shift = sum2 = 0, inactive), so that 4-wide loads and gathers may run over the end. */
#define VT_SIM_LIST_PAD 4

/* Per-disk arrays hold a whole number of groups of VT_SIM_LANES disks: the disks n .. n4 − 1
 * are inert padding (zero mass inverse, zero force), so the 4-wide loops have no tail. */
#define VT_SIM_LANES 4

/* What the drift tells the list build of the disks it moved: the box of their displacements
 * since the last build (lo x, hi x, lo y, hi y) for the rebuild test, and the range of their
 * heights (lo, hi) for the cell grid. */
#define VT_SIM_BOX 6

/* Doubles per plate-contact record of a part (vt_sim_part.sink). */
#define VT_SIM_SINK_FIELDS 5

/* The list entries of one part's rows that overlap or were active at one step, in list order,
 * and what each of them contributes (vt_kernel_avx2.c). Sized with the part's rows. */
typedef struct vt_sim_touch {
    int *k, *i, *j, *act;   /* entry, its two disks, and whether it was active */
    unsigned char *ongoing; /* 1: an ongoing contact, whose new history the kernel has written
                               to the list */
    double *out;            /* [4 per touch] fxv, fyv (force on i, dyn), a_i F_s, a_j F_s (dyn cm)
                               of an ongoing contact (the geometry n̂, overlap of each group
                               of 4 before the law, vt_sim_kernel_avx2_ongoing) */
    double *edge;           /* [8 per touch] fxv, fyv, F_s, 0, gxv, gyv, G_s, 0 of a contact that
                               begins or ends (force and step average, vt_sim_pair_edge) */
    unsigned char *edge_on; /* 1: that edge contributes */
    int *cross;             /* touches whose partner belongs to a later part, in order */
    double *xterm;          /* [8 per cross touch that contributes] what its partner takes,
                               (vf, vg), packed in cross order so that the partner's thread
                               reads a few contiguous lines instead of one or two a touch */
    int *xj;                /* the partner of each packed term */
    int nxterm;
    int *edges;             /* touches that are not ongoing contacts, in order */
    int nedge;
    int cap;
} vt_sim_touch;

/* The cell grid of one list build: ncx × ncy cells of cw × ch above ymin (vt_neighbor.c). */
typedef struct vt_sim_grid {
    int ncx, ncy, ncell;
    double cw, ch, ymin;
} vt_sim_grid;

/* One thread's share of a step (vt_step.c): the disks it owns, with their rows of the list.
 * SCRATCH: recomputed at every list build, and no result depends on it (vt_step.c keeps the
 * order of every sum whatever the partition). */
typedef struct vt_sim_part {
    /* Each part in its own cache lines (vt_sim_alloc aligns the array to 64 bytes): the
     * counters one thread bumps do not share a line with what another reads. */
    _Alignas(64) int d0; /* disks d0 .. d1 − 1 (d0 a multiple of 8; the last part ends at n) */
    int d1;
    double frac;         /* its share of the step's work units (vt_sim_partition) */
    double busy_us;      /* its thread's time in the touches and totals since the partition */
    vt_sim_touch touch;  /* its touching entries this step */
    int m, ncross;       /* touches, and those with a partner in a later part */
    double box[VT_SIM_BOX]; /* of the disks it drifted (vt_sim_drift_range) */
    int contacts;        /* contacts it found this step */
    int escaped;         /* its first disk that left the box, or −1 */
    double *sink;        /* [VT_SIM_SINK_FIELDS n] (plate overlap, radius, side: +1 bottom −1
                            top, the bottom plate's force at the end of the step and averaged
                            over it) of each plate contact, in disk order: run.json's deepest
                            overlap and F_bottom are summed in that order (vt_step.c) */
    int nsink;
    /* its share of a list build (vt_neighbor.c) */
    int c0, c1;          /* cells whose candidates it finds */
    int *cand_i, *cand_j; /* candidate pairs */
    int cand_cap, ncand;
    long tested;         /* pairs examined */
    int *rowpos;         /* [n + 1] its candidates per row, then its fill cursor in each row */
    int *cellpos;        /* its disks per cell, then its fill cursor in each cell */
    int cellpos_cap;
} vt_sim_part;

/* Whether a team runs its steps on its threads or every part in turn on thread 0 (vt_step.c):
 * the same bytes either way, so the faster is chosen by timing both. Not state. */
typedef struct vt_sim_team_choice {
    int mode;               /* VT_SIM_TEAM_PROBE, VT_SIM_TEAM_THREADS or VT_SIM_TEAM_SERIAL */
    long left;              /* steps left in the mode (when probing: in the block) */
    int block;              /* probe block: even blocks run on the threads, odd ones in turn */
    double us[2];           /* probe time of the timed steps: on the threads, in turn */
    long steps[2];          /* probe steps timed */
    double wait_us, busy_us; /* on the threads: thread 0's time at barriers and working in the
                                current window (vt_step.c: a machine that became busy) */
} vt_sim_team_choice;

enum { VT_SIM_TEAM_PROBE, VT_SIM_TEAM_THREADS, VT_SIM_TEAM_SERIAL };

/* The probe: VT_SIM_PROBE_BLOCKS blocks of VT_SIM_PROBE_BLOCK steps, alternately on the threads
 * and in turn; the faster way then runs VT_SIM_CHOICE_STEPS steps, the threads only when faster
 * by the factor VT_SIM_TEAM_GAIN (a tie runs on one core); on the threads, thread 0's waits are
 * judged over windows of VT_SIM_TEAM_WINDOW_US (vt_step.c). */
#define VT_SIM_PROBE_BLOCK 100
#define VT_SIM_PROBE_BLOCKS 20
#define VT_SIM_CHOICE_STEPS 50000L
#define VT_SIM_TEAM_GAIN 0.97
#define VT_SIM_TEAM_WINDOW_US 50000.0
/* The choice as a pure function of the steps' times (vt_step.c): start a probe; whether the next
 * step runs in turn on thread 0; account for a step of us µs (serial: it ran in turn; woke: it
 * woke a sleeping thread, not timed; waited: thread 0's barrier waits on the threads). */
void vt_sim_team_probe_start(vt_sim_team_choice *c);
int vt_sim_team_serial_next(const vt_sim_team_choice *c);
void vt_sim_team_account(vt_sim_team_choice *c, int serial, double us, int woke, double waited);

struct vt_sim {
    vt_sim_params p;       /* DERIVED: parameters as given */
    int n;                 /* DERIVED: number of disks */
    int n4;                /* DERIVED: n rounded up to VT_SIM_LANES (length of per-disk arrays) */
    /* per disk, structure of arrays [n4] */
    double *x, *y;         /* STATE: position, cm (x unwrapped: periodic images via each pair's
                              shift) */
    double *vx, *vy;       /* STATE: velocity, cm/s */
    double *omega;         /* STATE: angular velocity, rad/s */
    double *th;            /* STATE: rotation angle, rad */
    double *fx, *fy, *tq;  /* STATE: force and torque at the current time (the first half-kick of
                              the next step uses them) */
    double *gx, *gy, *gt;  /* SCRATCH: step-averaged force for the second half-kick (vt_engine.c) */
    double *px, *py;       /* SCRATCH: predicted end-of-step velocities for the dashpot (with the
                              AVX2 kernel they are in rec instead, and these are stale) */
    double *xw;            /* SCRATCH: x wrapped into [0, width), filled for views */
    double *a, *m, *inv_m, *inv_i; /* DERIVED: radius, mass, 1/m, 1/I (0 for padding) */
    double *weight;        /* DERIVED: −m g, dyn: where the force sums start each step */
    double *xb, *yb;       /* STATE of the rebuild schedule only: positions at the last
                              neighbour-list build (the physics does not depend on them, the
                              build counts in run.json do) */
    vt_sim_hist *wall_lo;  /* STATE: [n4] history of the contact with the bottom plate (zero when
                              there is none) */
    vt_sim_hist *wall_hi;  /* STATE: [n4] with the top plate */
    unsigned char *wall_on; /* STATE: [n4] bit 0: the disk overlapped the bottom plate at the end
                               of the last step, bit 1: the top plate (padding: 0) */
    vt_sim_list nb;        /* STATE (its contacts, see vt_sim_list): the neighbour list */
    vt_sim_list nb_old;    /* SCRATCH: the previous list, whose histories a rebuild carries over */
    int nparts;            /* DERIVED: threads that run a step (vt_step.c) */
    vt_sim_part *parts;    /* SCRATCH: [nparts] their shares */
    struct vt_sim_pool *pool;  /* the threads when nparts > 1 (started at the first step) */
    vt_sim_team_choice team; /* not state: whether the team or thread 0 alone runs the steps */
    double *rec;           /* SCRATCH: [8 n4] per disk x, y, px, py, vx, vy, ω, a: what the AVX2
                              kernel reads of a disk, in one cache line (packed by the drift) */
    double *acc;           /* SCRATCH: [8 n] per disk fx, fy, tq, 0, gx, gy, gt, 0: the AVX2
                              kernel's force totals while it sums (copied to fx .. gt at the end) */
    double *rowsum;        /* SCRATCH: [8 n] per disk the sums of its own row of the list, laid out
                              as acc (−0 for a row with no contribution) */
    int use_avx2;          /* DERIVED: 1: forces through the AVX2 kernel and the per-disk passes
                              built for AVX2 (CPU checked at creation); the scalar and baseline
                              code give the same bits */
    int *plate_idx;        /* SCRATCH: [n] disks near a plate (vt_sim_plate_scan) */
    unsigned char *plate_which; /* SCRATCH: [n] for each, bit 0 bottom, bit 1 top */
    vt_sim_grid grid;      /* SCRATCH: of the last build */
    atomic_int build_fail; /* SCRATCH: a thread of the build ran out of memory */
    /* SCRATCH: cell grid used to build the list */
    int *cell_start;       /* [cells + 2] first sorted disk of each cell */
    int cell_cap;
    int *cell_of;          /* [n] cell of each disk (allocated at creation, as the next two) */
    int *cell_disk;        /* [n + 4] disks sorted by cell */
    double *cell_xya;      /* [3 (n + 4)] wrapped x, then y, then radius of the sorted disks */
    int nb_stale;          /* STATE: positions were set by hand: rebuild before the next forces */
    double disp_diag2;     /* SCRATCH: squared diagonal of the box bounding all displacements since
                              the last build (set by the drift, read by the next forces) */
    /* DERIVED */
    double skin;           /* list radius beyond contact, cm */
    double a_max;          /* largest radius, cm */
    double dt, damp, kn, ks, mu, g, width, A, box_h;
    double drive_omega;    /* 2πf, rad/s */
    double half_gdt, inv_1h; /* γ dt / 2 and 1 / (1 + γ dt / 2) for the implicit dashpot */
    int shear_truncate;
    long step0;            /* drive clock step at which the drive starts (−steps per cycle / 4) */
    double y_rest;         /* plate height before the drive starts, cm (= A sin(2πf t_start)) */
    /* STATE: time and switches */
    double t;              /* drive clock, s: plate at A sin(2πft); 0 while resting */
    double plate_y, plate_v; /* SCRATCH (a function of t and drive_on): the bottom plate now */
    long step;             /* steps since the drive started (or since creation while resting) */
    int drive_on, walls_on;
    int forces_valid;      /* fx, fy, tq hold the forces of the current state */
    /* STATE: counters and what the views and run.json report */
    int contacts;          /* contacts with positive overlap after the last step */
    long rebuilds;         /* neighbour-list builds so far */
    long candidates;       /* pairs examined by all builds (O(N) per build in any box) */
    double max_sink;       /* deepest plate overlap seen, as a fraction of the disk's radius */
    double bottom_f;       /* the bottom plate's upward force on the disks at the current state
                              (the next step's first half-kick uses it), dyn */
    double bottom_impulse; /* its impulse on the disks since vt_sim_take_bottom_impulse, dyn s */
    int bottom_n;          /* disks overlapping the bottom plate at the current state */
    const atomic_int *cancel; /* not state: when set, settling stops with VT_ECANCEL (may be
                                 NULL) */
};

/* n zeroed elements of size bytes, 64-byte aligned (the 32-byte vector loads and stores of the
 * kernels then never cross a cache line); free() releases it. NULL when out of memory. */
void *vt_sim_alloc(size_t n, size_t size);

vt_status vt_sim_neighbor_build(vt_sim *s, vt_err *err);
/* The same as thread t of nt (every thread of the step calls it; nt = s->nparts or 1), with the
 * range of all disks' heights in yr and s->build_fail cleared before. */
vt_status vt_sim_neighbor_build_team(vt_sim *s, int t, int nt, const double yr[2], vt_err *err);
/* A barrier of the step's threads, called by thread t (nothing with one). */
void vt_sim_sync(const vt_sim *s, int t);
void vt_sim_list_free(vt_sim_list *l);
/* Room for need entries (and the padding) in every array of the list; contents are not kept.
 * 0, or -1 when out of memory. */
int vt_sim_list_reserve(vt_sim_list *l, int need);
/* A pair that is not listed might touch, given the squared diagonal of the box bounding the
 * displacements since the last build. */
int vt_sim_neighbor_needs_rebuild(const vt_sim *s, double disp_diag2);
/* Threads for a run of n disks (vt_sim_params.threads, 0: from VT_SIM_THREADS_AUTO_N disks on,
 * where a second thread may pay, every core this process may use, the team then timing itself
 * against one thread; at least VT_SIM_PART_MIN disks a thread; one with the scalar kernel), and
 * the cores this process may use. */
#define VT_SIM_THREADS_AUTO_N 1000
#define VT_SIM_PART_MIN 64
int vt_sim_threads_for(const vt_sim_params *p, int n, int use_avx2);
int vt_sim_cores(void);
/* The parts of the disks for nparts threads, about equal in list entries (vt_step.c); called at
 * the end of every build. Returns −1 when out of memory. */
int vt_sim_partition(vt_sim *s);
void vt_sim_parts_free(vt_sim *s);

/* The phases of vt_sim_step (vt_step.c) for a part of the disks; with one part they are the
 * whole step, which the kernel tests run with both kernels side by side:
 *   drift (vt_sim_drift_range), the clock (vt_sim_advance_clock), the list
 *   (vt_sim_neighbor_update), the disk–disk forces (AVX2: select, ongoing, vt_sim_part_edges,
 *   sum; or vt_sim_pair_forces_scalar), the plates (vt_sim_wall_forces), the second half-kick
 *   (vt_sim_kick_range). */
/* First half-kick with fx .. tq, predicted velocities (px, py, or s->rec), drift of disks
 * i0 .. i1 − 1 (i0 a multiple of 4, i1 too or n) and the box of their displacements since the
 * build and of their heights (VT_SIM_BOX); packs s->rec when the AVX2 kernel is on
 * (vt_passes.h, one definition for every vector width). */
void vt_sim_drift_range(vt_sim *s, int i0, int i1, double box[VT_SIM_BOX]);
/* All disks; disp_diag2 set. */
void vt_sim_drift(vt_sim *s);
/* One step further on the clock (and the plate). */
void vt_sim_advance_clock(vt_sim *s);
/* plate_y and plate_v from the clock and the drive switch (a state load restores those two,
 * not the plate). */
void vt_sim_plate_from_clock(vt_sim *s);
/* Rebuild the neighbour list when a pair not listed might touch (with disp_diag2). */
vt_status vt_sim_neighbor_update(vt_sim *s, vt_err *err);
/* Forces at the current state and clock, all parts: fx .. tq, gx .. gt, s->contacts. */
vt_status vt_sim_forces(vt_sim *s, vt_err *err);
/* The disk–disk totals by the scalar loop, the reference of the AVX2 kernel: fx .. gt from the
 * weight, histories updated. Returns the number of overlapping pairs. */
int vt_sim_pair_forces_scalar(vt_sim *s);
/* The part's touches that are not ongoing contacts through the scalar law (vt_sim_pair_edge):
 * their contributions into the touch's edge slot, their contacts into P->contacts. */
void vt_sim_part_edges(vt_sim *s, vt_sim_part *P);
/* The plates' contributions to the part's disks added to their totals, their plate overlaps
 * recorded in P->sink; returns the number of plate contacts. */
int vt_sim_wall_forces(vt_sim *s, vt_sim_part *P);
/* Second half-kick with gx .. gt of disks i0 .. i1 − 1 (as for the drift), the plates at ylo
 * and yhi. Returns the first disk whose centre is not within four radii of the plates (or is
 * not finite), −1 when there is none. */
int vt_sim_kick_range(vt_sim *s, int i0, int i1, double ylo, double yhi);
/* All disks, the plates where they are now. */
int vt_sim_kick(vt_sim *s);
/* The disks of i0 .. i1 − 1 that vt_sim_wall_forces must visit, in increasing order, with bit 0
 * (bottom plate) and bit 1 (top plate) in which: within a radius of the plate or in contact
 * with it at the last step (vt_integrate.c). Returns their number. */
int vt_sim_plate_scan(const vt_sim *s, int i0, int i1, int *idx, unsigned char *which);

/* The AVX2 force kernel (vt_kernel_avx2.c). */
int vt_sim_kernel_avx2_supported(void);
/* Room in s->touch for every entry of the list. */
int vt_sim_kernel_touch_reserve(vt_sim_touch *t, int entries);
void vt_sim_kernel_touch_free(vt_sim_touch *t);
/* Copy the per-disk arrays the kernel reads of disks d0 .. d1 − 1 into s->rec (for forces
 * without a drift before them). */
void vt_sim_kernel_avx2_pack(vt_sim *s, int d0, int d1);
/* The entries of the part's rows that overlap or were active into P->touch; returns their
 * number (also in P->m). */
int vt_sim_kernel_avx2_select(vt_sim *s, vt_sim_part *P);
/* The ongoing-contact law (contact_ongoing in vt_engine.c, operation for operation) for the
 * part's touches: for those that are ongoing (active and still overlapping) the ongoing bits,
 * out, and the new history in the list. The others (contacts that begin or end) are left to
 * vt_sim_part_edges, their history untouched. */
void vt_sim_kernel_avx2_ongoing(vt_sim *s, vt_sim_part *P);
/* What the partners of the part's cross touches (P->touch.cross) take from their totals, packed
 * in cross order into xterm and xj (the contributing ones only). */
void vt_sim_kernel_avx2_cross_terms(const vt_sim *s, vt_sim_part *P);
/* The force totals of part `part`'s disks (pair_forces_scalar's sums and order, lane by lane),
 * once every part has its touches, edges and packed cross terms; returns the number of overlapping
 * pairs among its ongoing touches. */
int vt_sim_kernel_avx2_sum(vt_sim *s, const vt_sim_part *parts, int part);
/* vt_engine.c: list entry k (of row i) through the scalar law, as vt_sim_part_edges does for
 * the contacts that begin or end: its contributions fxv, fyv, ftv, gxv, gyv, gtv in o and its
 * history updated; returns 0 when it contributes nothing, counts it in *contacts when it
 * overlaps. */
int vt_sim_pair_edge(vt_sim *s, int i, int k, int *contacts, double o[6]);
/* The candidate test of the neighbour build for the sorted disks v0 .. v1−1 against disk p at
 * (xp, yp) with reach ap − a_v: the partners within reach appended to tj (p to ti), 4 lanes at a
 * time; returns how many. */
int vt_sim_kernel_avx2_candidates(const double *sx, const double *sy, const double *sa,
                                  const int *cdisk, int v0, int v1, double xp, double yp,
                                  double ap, double w, int p, int *ti, int *tj);

#endif
