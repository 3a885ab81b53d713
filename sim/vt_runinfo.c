#include "vt_runinfo.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static int put_real(json_t *o, const char *k, double v)
{
    return json_object_set_new(o, k, isfinite(v) ? json_real(v) : json_null());
}

vt_status vt_sim_runinfo_write(const char *path, const vt_sim_params *p, const vt_sim_runinfo *info,
                               vt_err *err)
{
    json_t *o = json_object();
    if (!o)
        return vt_err_set(err, VT_ENOMEM, "out of memory");
    double tc_pp, tc_pw;
    double e_pp = vt_sim_restitution_pair(p->kn, info->damping, p->density, p->radius_mean,
                                          p->radius_mean, &tc_pp);
    double e_pw =
        vt_sim_restitution_pair(p->kn, info->damping, p->density, p->radius_mean, 0.0, &tc_pw);
    double rmin = INFINITY, rmax = -INFINITY, rsum = 0;
    for (int i = 0; i < info->n; i++) {
        rmin = fmin(rmin, info->radius[i]);
        rmax = fmax(rmax, info->radius[i]);
        rsum += info->radius[i];
    }
    double lo, hi;
    vt_sim_radius_bounds(p, &lo, &hi);
    int bad = 0;
    bad |= json_object_set_new(o, "version", json_string(VT_VERSION));
    bad |= put_real(o, "freq", p->freq);
    bad |= put_real(o, "gamma", p->gamma);
    bad |= put_real(o, "amplitude", info->amplitude);
    bad |= json_object_set_new(o, "H", json_integer(info->H));
    bad |= json_object_set_new(o, "N", json_integer(info->n));
    bad |= json_object_set_new(o, "sized_by", json_string(p->n_particles ? "particles" : "H"));
    bad |= json_object_set_new(o, "seed", json_integer((json_int_t)p->seed));
    bad |= put_real(o, "dt", info->dt);
    bad |= put_real(o, "dt_requested", p->dt);
    bad |= json_object_set_new(o, "cycles", json_integer(p->cycles));
    bad |= json_object_set_new(o, "transient", json_integer(p->transient));
    bad |= json_object_set_new(o, "samples_per_cycle", json_integer(p->samples_per_cycle));
    bad |= json_object_set_new(o, "frames_per_cycle", json_integer(p->frames_per_cycle));
    bad |= json_object_set_new(o, "frames_include_transient", json_boolean(p->frames_all));
    bad |= json_object_set_new(o, "frames", json_integer(info->frames));
    bad |= put_real(o, "width", p->width);
    bad |= put_real(o, "box_height", p->box_height);
    bad |= put_real(o, "gravity", p->gravity);
    bad |= put_real(o, "kn", p->kn);
    bad |= put_real(o, "ks", p->ks);
    bad |= put_real(o, "damping", info->damping);
    bad |= put_real(o, "mu", p->mu);
    bad |= put_real(o, "density", p->density);
    bad |= json_object_set_new(o, "restitution_requested",
                               p->restitution > 0 ? json_real(p->restitution) : json_null());
    bad |= json_object_set_new(
        o, "shear", json_string(p->shear == VT_SIM_SHEAR_TRUNCATE ? "truncate" : "literal"));
    bad |= put_real(o, "radius_mean", p->radius_mean);
    bad |= put_real(o, "radius_sd", p->radius_sd);
    bad |= put_real(o, "radius_min", p->radius_sd > 0 ? lo : p->radius_mean);
    bad |= put_real(o, "radius_max", p->radius_sd > 0 ? hi : p->radius_mean);
    json_t *drawn = json_object();
    bad |= !drawn;
    if (drawn) {
        bad |= put_real(drawn, "min", rmin);
        bad |= put_real(drawn, "max", rmax);
        bad |= put_real(drawn, "mean", rsum / info->n);
        bad |= json_object_set_new(o, "radius_drawn", drawn);
    }
    bad |= put_real(o, "e_pp", e_pp);
    bad |= put_real(o, "e_pw", e_pw);
    bad |= put_real(o, "tc_pp", tc_pp);
    bad |= put_real(o, "tc_pw", tc_pw);
    bad |= put_real(o, "settle_time", info->settle_time);
    bad |= json_object_set_new(o, "settled", json_boolean(info->settled));
    bad |= put_real(o, "settle_speed", p->settle_speed);
    bad |= json_object_set_new(o, "steps", json_integer(info->steps));
    bad |= json_object_set_new(o, "neighbor_rebuilds", json_integer(info->rebuilds));
    bad |= put_real(o, "neighbor_candidates_per_disk_build",
                    info->rebuilds > 0 ? (double)info->candidates / info->rebuilds / info->n : 0);
    bad |= put_real(o, "max_plate_overlap_over_radius", info->max_sink);
    bad |= json_object_set_new(o, "time_origin",
                               json_string("plate y = A sin(2 pi f t); the drive starts at rest "
                                           "at the lowest point, t = -T/4"));
    bad |= put_real(o, "drive_start", info->drive_start);
    bad |= put_real(o, "wall_seconds", info->wall_seconds);
    bad |= json_object_set_new(o, "settle_steps", json_integer(info->settle_steps));
    /* Every step the engine integrated, settling included, over the whole wall time. */
    bad |= put_real(o, "particle_steps_per_second",
                    info->wall_seconds > 0 ? (double)info->n *
                                                 (double)(info->steps + info->settle_steps) /
                                                 info->wall_seconds
                                           : NAN);
    if (bad) {
        json_decref(o);
        return vt_err_set(err, VT_ENOMEM, "out of memory building run.json");
    }
    FILE *fp = fopen(path, "w");
    if (!fp) {
        json_decref(o);
        return vt_err_set(err, VT_EIO, "cannot create %s: %s", path, strerror(errno));
    }
    int rc = json_dumpf(o, fp, JSON_INDENT(2) | JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
    json_decref(o);
    if (rc != 0 || fputc('\n', fp) == EOF || fflush(fp) != 0 || ferror(fp)) {
        fclose(fp);
        return vt_err_set(err, VT_EIO, "cannot write %s: %s", path, strerror(errno));
    }
    if (fclose(fp) != 0)
        return vt_err_set(err, VT_EIO, "cannot write %s: %s", path, strerror(errno));
    return VT_OK;
}
