/* Engine invariants: momentum in a free oblique collision, energy never rising without drive,
 * tiny and monodisperse systems at rest, determinism, and an O(N) neighbour search in a wide box.
 * (The AVX2 kernel against the scalar code: test_kernels.c.) */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "vt_engine.h"

/* Work stored in a shear spring whose force is capped at L = μ|F_n|: ½ k_s δs² up to the cap,
 * then L |δs| − L²/(2 k_s). The truncated law never passes the cap, so this is ½ k_s δs². */
static double shear_energy(const vt_sim *s, const vt_sim_hist *c)
{
    double L = s->mu * fabs(c->fn), d = fabs(c->ds);
    if (s->ks * d <= L)
        return 0.5 * s->ks * d * d;
    return L * d - L * L / (2 * s->ks);
}

/* Mechanical energy: kinetic (translation + rotation, I = m a²/2), gravity, and the elastic
 * energy of the contact springs. */
static double energy(const vt_sim *s)
{
    double e = 0;
    for (int i = 0; i < s->n; i++) {
        e += 0.5 * s->m[i] * (s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i]);
        e += 0.25 * s->m[i] * s->a[i] * s->a[i] * s->omega[i] * s->omega[i];
        e += s->m[i] * s->g * s->y[i];
    }
    for (int i = 0; i < s->n; i++)
        for (int k = s->nb.start[i]; k < s->nb.start[i + 1]; k++) {
            int j = s->nb.j[k];
            double dx = s->x[i] - s->x[j] - s->nb.shift[k], dy = s->y[i] - s->y[j];
            double ov = (s->a[i] + s->a[j]) - sqrt(dx * dx + dy * dy);
            if (ov > 0)
                e += 0.5 * s->kn * ov * ov + shear_energy(s, &s->nb.hist[k]);
        }
    for (int i = 0; i < s->n; i++) {
        double ov = s->a[i] - (s->y[i] - s->y_rest);
        if (ov > 0)
            e += 0.5 * s->kn * ov * ov + shear_energy(s, &s->wall_lo[i]);
    }
    return e;
}

static void momentum_oblique(void)
{
    vt_sim_params p;
    vt_sim_params_default(&p);
    p.gravity = 0;
    double radii[2] = {0.08, 0.12};
    vt_sim *s;
    vt_err err = {0};
    REQUIRE(vt_sim_create_with_radii(&s, &p, 2, radii, &err) == VT_OK, "%s", err.msg);
    vt_sim_set_walls(s, 0);
    /* Off-centre approach with spin: friction and rotation act during the contact. */
    vt_sim_set_disk(s, 0, 0.50, 5000.3, 3.0, -12.0, 40.0);
    vt_sim_set_disk(s, 1, 0.55, 5000.0, -1.0, 4.0, -10.0);
    double px0 = s->m[0] * s->vx[0] + s->m[1] * s->vx[1];
    double py0 = s->m[0] * s->vy[0] + s->m[1] * s->vy[1];
    double scale = s->m[0] * hypot(3, 12) + s->m[1] * hypot(1, 4);
    int touched = 0;
    for (int k = 0; k < 20000; k++) {
        REQUIRE(vt_sim_step(s, &err) == VT_OK, "%s", err.msg);
        touched |= s->contacts > 0;
    }
    CHECK(touched, "the disks never touched");
    double px = s->m[0] * s->vx[0] + s->m[1] * s->vx[1];
    double py = s->m[0] * s->vy[0] + s->m[1] * s->vy[1];
    CHECK(fabs(px - px0) <= 1e-13 * scale && fabs(py - py0) <= 1e-13 * scale,
          "momentum changed: (%g, %g) -> (%g, %g)", px0, py0, px, py);
    CHECK(fabs(s->omega[0] - 40.0) > 1e-3, "friction should have changed the spin (%g)", s->omega[0]);
    vt_sim_free(s);
}

static void energy_settle(vt_sim_shear shear, double mu, const char *name)
{
    vt_sim_params p;
    vt_sim_params_default(&p);
    p.H = 8;
    p.shear = shear;
    p.mu = mu;
    vt_sim *s;
    vt_err err = {0};
    REQUIRE(vt_sim_create(&s, &p, &err) == VT_OK, "%s", err.msg);
    /* Throw the column down with a spin so every force acts. */
    for (int i = 0; i < s->n; i++) {
        s->vy[i] = -20.0;
        s->omega[i] = (i % 2 ? 30.0 : -30.0);
    }
    vt_sim_set_drive(s, 0);
    double e0 = energy(s), prev = e0, worst = 0;
    for (int k = 1; k <= 20000; k++) {
        REQUIRE(vt_sim_step(s, &err) == VT_OK, "%s", err.msg);
        if (k % 100 == 0) {
            double e = energy(s);
            if (e - prev > worst)
                worst = e - prev;
            prev = e;
        }
    }
    /* Sampled every 10 ms, the energy must never rise (beyond 1e-9 of the energy scale). */
    CHECK(worst <= 1e-9 * fabs(e0), "%s: energy rose by %g (scale %g)", name, worst, e0);
    printf("  %s: energy %g -> %g, largest 10-ms rise %g\n", name, e0, prev, worst);
    vt_sim_free(s);
}

/* At rest on the plate (at y_rest) a disk's overlap balances its weight: k_n δ = m g, so its
 * centre is at y_rest + a − m g / k_n (a one-line force balance, independent of the engine). */
static double rest_height(const vt_sim *s, int i)
{
    return s->y_rest + s->a[i] - s->m[i] * s->p.gravity / s->p.kn;
}

static void single_disk(void)
{
    vt_sim_params p;
    vt_sim_params_default(&p);
    p.n_particles = 1;
    p.radius_sd = 0;
    vt_sim *s;
    vt_err err = {0};
    REQUIRE(vt_sim_create(&s, &p, &err) == VT_OK, "%s", err.msg);
    CHECK(s->n == 1 && s->a[0] == 0.1, "one disk of the mean radius (n %d, a %g)", s->n, s->a[0]);
    double ts;
    int settled = 0;
    CHECK(vt_sim_settle(s, &ts, &settled, &err) == VT_OK && settled, "single disk settles");
    CHECK_NEAR(s->y[0], rest_height(s, 0), 1e-6);
    vt_sim_free(s);
}

/* Five disks of radius 0.1 fill the width-1 box in one row: settled, every one rests on the
 * plate at the height of its own weight, and the plate carries the whole weight. */
static void five_monodisperse(void)
{
    vt_sim_params p;
    vt_sim_params_default(&p);
    p.n_particles = 5;
    p.radius_sd = 0;
    vt_sim *s;
    vt_err err = {0};
    REQUIRE(vt_sim_create(&s, &p, &err) == VT_OK, "%s", err.msg);
    double ts;
    int settled = 0;
    REQUIRE(vt_sim_settle(s, &ts, &settled, &err) == VT_OK, "%s", err.msg);
    CHECK(settled, "five disks did not settle within %g s", p.settle_time_max);
    double weight = 0, carried = 0, vmax = 0;
    for (int i = 0; i < s->n; i++) {
        weight += s->m[i] * p.gravity;
        carried += s->wall_lo[i].fn;
        vmax = fmax(vmax, hypot(s->vx[i], s->vy[i]));
        CHECK(s->wall_on[i] & 1, "disk %d is not on the plate", i);
        CHECK(fabs(s->y[i] - rest_height(s, i)) < 1e-4, "disk %d at %.6g, resting height %.6g", i,
              s->y[i], rest_height(s, i));
    }
    CHECK(vmax < p.settle_speed, "settled with a disk at %g cm/s", vmax);
    CHECK_REL(carried, weight, 0.01, "plate force against the weight of the row");
    vt_sim_free(s);
}

static void determinism(void)
{
    vt_sim_params p;
    vt_sim_params_default(&p);
    p.H = 6;
    p.seed = 7;
    vt_sim *a, *b;
    vt_err err = {0};
    REQUIRE(vt_sim_create(&a, &p, &err) == VT_OK && vt_sim_create(&b, &p, &err) == VT_OK, "%s",
            err.msg);
    vt_sim_set_drive(a, 1);
    vt_sim_set_drive(b, 1);
    for (int k = 0; k < 5000; k++) {
        REQUIRE(vt_sim_step(a, &err) == VT_OK, "step %d: %s", k, err.msg);
        REQUIRE(vt_sim_step(b, &err) == VT_OK, "step %d: %s", k, err.msg);
    }
    size_t bytes = (size_t)a->n * sizeof(double);
    CHECK(!memcmp(a->x, b->x, bytes) && !memcmp(a->y, b->y, bytes) &&
              !memcmp(a->omega, b->omega, bytes),
          "same seed gave different states");
    vt_sim_free(b);
    p.seed = 8;
    REQUIRE(vt_sim_create(&b, &p, &err) == VT_OK, "%s", err.msg);
    CHECK(memcmp(a->a, b->a, bytes) != 0, "another seed should draw other radii");
    vt_sim_free(a);
    vt_sim_free(b);
}

/* An engine with the default parameters but H layers in a box of the given width. */
static vt_sim *create_box(int H, double width)
{
    vt_sim_params p;
    vt_sim_params_default(&p);
    p.H = H;
    p.width = width;
    vt_sim *s = NULL;
    vt_err err = {0};
    REQUIRE(vt_sim_create(&s, &p, &err) == VT_OK, "%s", err.msg);
    return s;
}

/* Pairs examined per disk per list build, in a box of the given width. */
static double candidates_per_disk(double width)
{
    vt_sim *s = create_box(6, width);
    vt_err err = {0};
    vt_sim_set_drive(s, 1);
    for (int k = 0; k < 3000; k++)
        REQUIRE(vt_sim_step(s, &err) == VT_OK, "%s", err.msg);
    double c = (double)s->candidates / (double)s->rebuilds / s->n;
    printf("  width %g: %d disks, %.1f candidate pairs per disk per build\n", width, s->n, c);
    vt_sim_free(s);
    return c;
}

/* The neighbour list against all pairs, at the positions of its build: every pair within reach
 * (gap below the skin, nearest periodic image) is listed once, as i < j in row i, and nothing
 * else; each row is in ascending j (the order every force sum follows). Skins of 2 and 4 a_max
 * (every reach still below half the width) make rows of every length the row sort handles (its
 * networks up to 8 entries, insertion beyond). */
static void list_against_all_pairs(double width, double skin_over_amax)
{
    vt_sim *s = create_box(12, width);
    vt_err err = {0};
    vt_sim_set_drive(s, 1);
    for (int k = 0; k < 2000; k++)
        REQUIRE(vt_sim_step(s, &err) == VT_OK, "%s", err.msg);
    s->skin = skin_over_amax * s->a_max;
    s->nb_stale = 1;
    REQUIRE(vt_sim_step(s, &err) == VT_OK, "%s", err.msg);
    const int n = s->n;
    long missing = 0, extra = 0, unsorted = 0, longest = 0;
    for (int i = 0; i < n; i++) {
        const int e0 = s->nb.start[i], e1 = s->nb.start[i + 1];
        longest = e1 - e0 > longest ? e1 - e0 : longest;
        for (int e = e0; e < e1; e++)
            unsorted += s->nb.j[e] <= i || (e > e0 && s->nb.j[e] <= s->nb.j[e - 1]);
        int e = e0;
        for (int j = i + 1; j < n; j++) {
            double dx = fabs(s->xb[i] - s->xb[j]);
            dx = fmod(dx, width);
            dx = fmin(dx, width - dx);
            const double dy = s->yb[i] - s->yb[j], reach = s->a[i] + s->a[j] + s->skin;
            const int within = dx * dx + dy * dy < reach * reach;
            const int listed = e < e1 && s->nb.j[e] == j;
            e += listed;
            missing += within && !listed;
            extra += listed && !within;
        }
    }
    printf("  list at width %g, skin %g a_max: %d entries, longest row %ld; %ld missing, %ld "
           "extra, %ld out of order\n",
           width, skin_over_amax, s->nb.start[n], longest, missing, extra, unsorted);
    CHECK(missing == 0 && extra == 0 && unsorted == 0,
          "neighbour list at width %g, skin %g a_max: %ld pairs missing, %ld extra, %ld rows "
          "out of order",
          width, skin_over_amax, missing, extra, unsorted);
    vt_sim_free(s);
}

/* The skin changes no result: a pair beyond contact adds nothing, and a row's touching pairs
 * keep their order (by j) whatever else is listed. So two copies of a driven pile with skins
 * of 0.6 (the default) and 1.5 a_max, whose lists are built at different steps and hold
 * different pairs, must stay bit for bit the same; this checks that every build hands each
 * listed pair its state and history (the merge with the old list), not just the list's pairs. */
static void skin_changes_no_result(double width)
{
    vt_sim *a = create_box(12, width), *b = create_box(12, width);
    vt_err err = {0};
    b->skin = 1.5 * b->a_max;
    vt_sim_set_drive(a, 1);
    vt_sim_set_drive(b, 1);
    const int steps = 6000;
    for (int k = 0; k < steps; k++) {
        REQUIRE(vt_sim_step(a, &err) == VT_OK, "step %d: %s", k, err.msg);
        REQUIRE(vt_sim_step(b, &err) == VT_OK, "step %d: %s", k, err.msg);
    }
    const size_t bytes = (size_t)a->n * sizeof(double);
    const int same = !memcmp(a->x, b->x, bytes) && !memcmp(a->y, b->y, bytes) &&
                     !memcmp(a->vx, b->vx, bytes) && !memcmp(a->vy, b->vy, bytes) &&
                     !memcmp(a->omega, b->omega, bytes);
    printf("  width %g, %d steps: %ld list builds at skin 0.6 a_max, %ld at 1.5; states %s\n",
           width, steps, a->rebuilds, b->rebuilds, same ? "identical" : "differ");
    CHECK(a->rebuilds > b->rebuilds + 20, "the skins gave %ld and %ld builds: not different "
          "schedules", a->rebuilds, b->rebuilds);
    CHECK(same, "width %g: the skin changed the state", width);
    vt_sim_free(a);
    vt_sim_free(b);
}

/* The initial column of a box of width w: no two disks overlap (all pairs, nearest periodic
 * image), every disk lies above the resting plate and inside [0, w); a box of width 8 or more is
 * filled in strips of 4 to 8, each with its share of consecutive indices (so that the threads'
 * index ranges are side by side, vt_setup.c). */
static void initial_column(double width)
{
    vt_sim *s = create_box(12, width);
    const int n = s->n;
    const int strips = width >= 8 ? (int)(width / 4) : 1;
    long overlaps = 0, outside = 0, wrong_strip = 0;
    for (int i = 0; i < n; i++) {
        if (!(s->x[i] - s->a[i] >= 0 && s->x[i] + s->a[i] <= width) || s->y[i] - s->a[i] < s->y_rest)
            outside++;
        for (int j = i + 1; j < n; j++) {
            double dx = fabs(s->x[i] - s->x[j]);
            dx = fmin(dx, width - dx);
            const double dy = s->y[i] - s->y[j], r = s->a[i] + s->a[j];
            overlaps += dx * dx + dy * dy < r * r;
        }
    }
    /* Strip k holds indices n k / strips .. n (k + 1) / strips − 1, all within its x range. */
    const double w = width / strips;
    for (int k = 0; k < strips; k++)
        for (int i = (int)((long)n * k / strips); i < (int)((long)n * (k + 1) / strips); i++)
            wrong_strip += s->x[i] - s->a[i] < k * w || s->x[i] + s->a[i] > (k + 1) * w;
    printf("  width %g: %d disks in %d strip(s): %ld overlaps, %ld outside, %ld off their strip\n",
           width, n, strips, overlaps, outside, wrong_strip);
    CHECK(overlaps == 0 && outside == 0 && wrong_strip == 0,
          "initial column of width %g: %ld overlapping pairs, %ld disks outside, %ld off their strip",
          width, overlaps, outside, wrong_strip);
    vt_sim_free(s);
}

/* A disk shot through the lid: the error names the lid, not the bottom plate. */
static void escape_through_lid(void)
{
    vt_sim_params p;
    vt_sim_params_default(&p);
    p.box_height = 2.0;
    p.gamma = 0;
    const double r = 0.1;
    vt_sim *s;
    vt_err err = {0};
    REQUIRE(vt_sim_create_with_radii(&s, &p, 1, &r, &err) == VT_OK, "%s", err.msg);
    /* 1.5 cm below the lid, 1e4 cm/s up: past the lid and more than two diameters beyond it. */
    vt_sim_set_disk(s, 0, 0.5, 0.5, 0, 1e4, 0);
    vt_status st = VT_OK;
    for (int k = 0; k < 100 && st == VT_OK; k++)
        st = vt_sim_step(s, &err);
    CHECK(st == VT_EPHYSICS && strstr(err.msg, "top plate (lid)") &&
              !strstr(err.msg, "bottom plate"),
          "escape through the lid: %s", err.msg);
    vt_sim_free(s);
}

int main(void)
{
    escape_through_lid();
    const double widths[] = {1, 4, 7.9, 8, 16, 21.5, 64};
    for (size_t k = 0; k < sizeof widths / sizeof widths[0]; k++)
        initial_column(widths[k]);
    momentum_oblique();
    /* Without drive the energy never rises: with the truncated shear law, and with the literal
     * law when there is no friction. With friction the literal law (δs keeps growing past the
     * cap) is not passive: when μ|F_n| grows while δs is beyond the cap the spring force grows
     * without work, and a frictional pile gains up to ~1% of its energy in 10 ms at any dt (see
     * README, "The model"). */
    energy_settle(VT_SIM_SHEAR_TRUNCATE, 0.2, "truncate, mu 0.2");
    energy_settle(VT_SIM_SHEAR_LITERAL, 0.0, "literal, mu 0");
    single_disk();
    five_monodisperse();
    list_against_all_pairs(1.0, 0.6);
    list_against_all_pairs(4.0, 4.0);
    list_against_all_pairs(7.0, 2.0);
    determinism();
    skin_changes_no_result(1.0);
    skin_changes_no_result(16.0);
    /* An all-pairs search would examine N/2 pairs per disk: 150 at width 20, 30 at width 4. */
    double c4 = candidates_per_disk(4.0), c20 = candidates_per_disk(20.0);
    CHECK(c20 < 1.5 * c4 && c20 < 20, "neighbour search is not O(N): %g vs %g", c20, c4);
    return check_done("test_engine");
}
