/* The table of run options, and what is derived from it: parsing, checking and formatting a
 * value, conflicts, and the run id. */
#include "vt_sim_options.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define F(field) offsetof(vt_sim_params, field)
#define BIG 1e300

static const vt_sim_opt_choice shear_choices[] = {
    {"literal", VT_SIM_SHEAR_LITERAL, "lit",
     "the paper's eq. (2) read literally, the spring growing with the total shear displacement "
     "past the Coulomb cap (not passive)"},
    {"truncate", VT_SIM_SHEAR_TRUNCATE, "trunc",
     "Cundall-Strack slip, the spring held at k_s |ds| = mu |Fn| while sliding (passive, as "
     "LAMMPS)"},
};

/* In the order of the help text; id_rank orders the tokens of a run id (the order ids have
 * always had, so that existing sweep directories resume). */
static const vt_sim_option table[] = {
    {.name = "H", .json_key = "H", .type = VT_SIM_OPT_INT, .offset = F(H), .lo = 1, .hi = 100000,
     .def = 12, .meta = "LAYERS",
     .help = "layers of disks: H layers make round(H width / (2 radius-mean)) disks",
     .section = "pile and drive", .conflicts = "particles",
     .conflict_why = "both size the pile", .role = VT_SIM_OPT_PHYSICS,
     .flags = VT_SIM_OPT_AXIS | VT_SIM_OPT_DERIVED},
    {.name = "particles", .json_key = "N", .type = VT_SIM_OPT_INT, .offset = F(n_particles),
     .lo = 1, .hi = 10000000, .def = 0, .def_text = "sized by --H", .meta = "N",
     .help = "number of disks, instead of --H (1: the single ball)", .replaces = "H",
     .role = VT_SIM_OPT_PHYSICS, .flags = VT_SIM_OPT_AXIS | VT_SIM_OPT_DERIVED},
    {.name = "gamma", .json_key = "gamma", .type = VT_SIM_OPT_DOUBLE, .offset = F(gamma),
     .lo = 0, .hi = 1000, .def = 2, .meta = "G",
     .help = "dimensionless acceleration A (2 pi f)^2 / g", .role = VT_SIM_OPT_PHYSICS,
     .flags = VT_SIM_OPT_AXIS},
    {.name = "freq", .json_key = "freq", .type = VT_SIM_OPT_DOUBLE, .offset = F(freq),
     .lo = 1e-3, .hi = 1e5, .def = 10, .meta = "F", .help = "drive frequency f, Hz",
     .role = VT_SIM_OPT_PHYSICS, .flags = VT_SIM_OPT_AXIS},
    {.name = "cycles", .json_key = "cycles", .type = VT_SIM_OPT_INT, .offset = F(cycles), .lo = 1,
     .hi = 100000000, .def = 200, .meta = "C", .help = "measured drive cycles", .token = "c",
     .id_rank = 1, .role = VT_SIM_OPT_RECORDING},
    {.name = "transient", .json_key = "transient", .type = VT_SIM_OPT_INT,
     .offset = F(transient), .lo = 0, .hi = 100000000, .def = 20, .meta = "C",
     .help = "drive cycles discarded before measuring", .token = "tr", .id_rank = 2,
     .role = VT_SIM_OPT_RECORDING},
    {.name = "seed", .json_key = "seed", .type = VT_SIM_OPT_U64, .offset = F(seed), .def = 1,
     .meta = "S", .help = "random seed for the radii and placement",
     .sweep_help = "base seed: the K runs of --seeds K at each grid point have the seeds S, "
                   "S+1, ..., S+K-1",
     .role = VT_SIM_OPT_PHYSICS, .flags = VT_SIM_OPT_AXIS | VT_SIM_OPT_NO_LIST},
    {.name = "width", .json_key = "width", .type = VT_SIM_OPT_DOUBLE, .offset = F(width),
     .lo = 1e-6, .hi = 1e6, .def = 1, .meta = "W", .help = "periodic box width, cm",
     .token = "w", .id_rank = 7, .role = VT_SIM_OPT_PHYSICS},

    {.name = "radius-mean", .json_key = "radius_mean", .type = VT_SIM_OPT_DOUBLE,
     .offset = F(radius_mean), .lo = 1e-9, .hi = 1e6, .def = 0.1, .meta = "A",
     .help = "mean radius, cm", .section = "disks and contacts (CGS)", .token = "a",
     .id_rank = 13, .role = VT_SIM_OPT_PHYSICS},
    {.name = "radius-sd", .json_key = "radius_sd", .type = VT_SIM_OPT_DOUBLE,
     .offset = F(radius_sd), .lo = 0, .hi = 1e6, .def = 0.02, .meta = "S",
     .help = "radius standard deviation, cm; 0 = monodisperse", .token = "sd", .id_rank = 14,
     .role = VT_SIM_OPT_PHYSICS},
    {.name = "radius-min", .json_key = "radius_min", .type = VT_SIM_OPT_DOUBLE,
     .offset = F(radius_min), .lo = 1e-9, .hi = 1e6, .def = -1, .def_text = "mean - 2.5 sd",
     .meta = "A", .help = "lower truncation of the radius Gaussian, cm", .token = "amin",
     .id_rank = 15, .role = VT_SIM_OPT_PHYSICS, .flags = VT_SIM_OPT_DERIVED},
    {.name = "radius-max", .json_key = "radius_max", .type = VT_SIM_OPT_DOUBLE,
     .offset = F(radius_max), .lo = 1e-9, .hi = 1e6, .def = -1, .def_text = "mean + 2.5 sd",
     .meta = "A", .help = "upper truncation of the radius Gaussian, cm", .token = "amax",
     .id_rank = 16, .role = VT_SIM_OPT_PHYSICS, .flags = VT_SIM_OPT_DERIVED},
    {.name = "density", .json_key = "density", .type = VT_SIM_OPT_DOUBLE, .offset = F(density),
     .lo = 1e-12, .hi = BIG, .def = 5, .meta = "RHO", .help = "areal density, g/cm^2",
     .token = "rho", .id_rank = 17, .role = VT_SIM_OPT_PHYSICS},
    {.name = "kn", .json_key = "kn", .type = VT_SIM_OPT_DOUBLE, .offset = F(kn), .lo = 1e-12,
     .hi = BIG, .def = 5e4, .meta = "K", .help = "normal spring constant, dyn/cm", .token = "kn",
     .id_rank = 8, .role = VT_SIM_OPT_PHYSICS},
    {.name = "ks", .json_key = "ks", .type = VT_SIM_OPT_DOUBLE, .offset = F(ks), .lo = 0,
     .hi = BIG, .def = 5e4, .meta = "K", .help = "tangential spring constant, dyn/cm",
     .token = "ks", .id_rank = 9, .role = VT_SIM_OPT_PHYSICS},
    {.name = "damping", .json_key = "damping", .type = VT_SIM_OPT_DOUBLE, .offset = F(damping),
     .lo = 0, .hi = BIG, .def = 1e3, .meta = "G", .help = "normal damping gamma, 1/s",
     .token = "damp", .id_rank = 11, .overridden_by = "restitution",
     .conflicts = "restitution", .conflict_why = "both set gamma", .role = VT_SIM_OPT_PHYSICS,
     .flags = VT_SIM_OPT_DERIVED},
    {.name = "restitution", .json_key = "restitution_requested", .type = VT_SIM_OPT_DOUBLE,
     .offset = F(restitution), .lo = 0, .hi = 1, .def = -1, .meta = "E",
     .help = "set gamma so that two disks of the mean radius rebound with this restitution", .token = "e",
     .id_rank = 10, .role = VT_SIM_OPT_PHYSICS, .flags = VT_SIM_OPT_OFF | VT_SIM_OPT_OPEN},
    {.name = "mu", .json_key = "mu", .type = VT_SIM_OPT_DOUBLE, .offset = F(mu), .lo = 0,
     .hi = 1e6, .def = 0.2, .meta = "M", .help = "Coulomb friction coefficient", .token = "mu",
     .id_rank = 12, .role = VT_SIM_OPT_PHYSICS},
    {.name = "shear", .json_key = "shear", .type = VT_SIM_OPT_CHOICE, .offset = F(shear),
     .def = VT_SIM_SHEAR_TRUNCATE, .help = "shear law", .id_rank = 18,
     .role = VT_SIM_OPT_PHYSICS, .choices = shear_choices,
     .n_choices = (int)(sizeof shear_choices / sizeof shear_choices[0])},

    {.name = "dt", .json_key = "dt_requested", .type = VT_SIM_OPT_DOUBLE, .offset = F(dt),
     .lo = 1e-12, .hi = 1, .def = 1e-4, .meta = "S",
     .help = "time step, s; lowered to the nearest step that divides the sample interval; must "
             "be below a tenth of the shortest contact time",
     .section = "integration and output", .token = "dt", .id_rank = 6,
     .role = VT_SIM_OPT_PHYSICS},
    {.name = "samples-per-cycle", .json_key = "samples_per_cycle", .type = VT_SIM_OPT_INT,
     .offset = F(samples_per_cycle), .lo = 2, .hi = 1000000, .def = 100, .meta = "K",
     .help = "rows of series.csv per drive cycle", .token = "spc", .id_rank = 3,
     .role = VT_SIM_OPT_RECORDING},
    {.name = "frames-per-cycle", .json_key = "frames_per_cycle", .type = VT_SIM_OPT_INT,
     .offset = F(frames_per_cycle), .lo = 0, .hi = 100000, .def = 0, .meta = "K",
     .help = "snapshots per cycle into frames.vtf (0 = none; 24 for movies)", .token = "fr",
     .id_rank = 4, .role = VT_SIM_OPT_RECORDING},
    {.name = "frames-transient", .json_key = "frames_include_transient",
     .type = VT_SIM_OPT_FLAG, .offset = F(frames_all), .lo = 0, .hi = 1, .def = 0,
     .help = "record frames during the transient too", .token = "frall", .id_rank = 5,
     .role = VT_SIM_OPT_RECORDING, .flags = VT_SIM_OPT_NO_LIST},
    {.name = "threads", .json_key = NULL, .type = VT_SIM_OPT_INT, .offset = F(threads), .lo = 0,
     .hi = 1024, .def = 0, .def_text = "0: automatic", .meta = "N",
     .help = "threads for this one run: 0 = every core for piles of 1000 disks or more (one "
             "below, where a second thread does not pay); a team that times itself slower than "
             "one thread runs on one; the results are the same bytes for every count",
     .role = VT_SIM_OPT_ENGINE, .flags = VT_SIM_OPT_NO_LIST, .sweep_value = 1},
    {.name = "checkpoint-every", .json_key = NULL, .type = VT_SIM_OPT_INT,
     .offset = F(checkpoint_every), .lo = 0, .hi = 100000000, .def = 50, .meta = "C",
     .help = "drive cycles between checkpoints (RUN/checkpoint.vtc, also written after settling, "
             "on SIGINT/SIGTERM and at the end; 0: only then); vtube resume and vtube extend "
             "continue from it bit for bit",
     .role = VT_SIM_OPT_ENGINE, .flags = VT_SIM_OPT_NO_LIST, .sweep_value = 50},
    {.name = "settle-time", .json_key = "settle_time_max", .type = VT_SIM_OPT_DOUBLE,
     .offset = F(settle_time_max), .lo = 0, .hi = 1e6, .def = 5, .meta = "S",
     .help = "longest settling with the plate at rest, s", .token = "st", .id_rank = 19,
     .role = VT_SIM_OPT_PHYSICS},
    {.name = "settle-speed", .json_key = "settle_speed", .type = VT_SIM_OPT_DOUBLE,
     .offset = F(settle_speed), .lo = 0, .hi = 1e6, .def = 1, .meta = "V",
     .help = "settling ends when every disk is slower than this, cm/s", .token = "ss",
     .id_rank = 20, .role = VT_SIM_OPT_PHYSICS},
};
enum { N_OPTIONS = sizeof table / sizeof table[0] };
_Static_assert(N_OPTIONS <= VT_SIM_OPTIONS_MAX, "vt_sim_options_given holds a bit per option");
_Static_assert(sizeof(vt_sim_shear) == sizeof(int), "choice fields are int-sized enums");

size_t vt_sim_options_count(void)
{
    return N_OPTIONS;
}

const vt_sim_option *vt_sim_option_at(size_t i)
{
    return i < N_OPTIONS ? &table[i] : NULL;
}

const vt_sim_option *vt_sim_option_find(const char *name)
{
    for (size_t i = 0; name && i < N_OPTIONS; i++)
        if (!strcmp(table[i].name, name))
            return &table[i];
    return NULL;
}

size_t vt_sim_option_index(const vt_sim_option *o)
{
    return (size_t)(o - table);
}

/* ---- field access ---- */

static void *field(const vt_sim_option *o, vt_sim_params *p)
{
    return (char *)p + o->offset;
}

static const void *cfield(const vt_sim_option *o, const vt_sim_params *p)
{
    return (const char *)p + o->offset;
}

double vt_sim_option_get(const vt_sim_option *o, const vt_sim_params *p)
{
    switch (o->type) {
    case VT_SIM_OPT_INT:
    case VT_SIM_OPT_FLAG:
        return (double)*(const int *)cfield(o, p);
    case VT_SIM_OPT_DOUBLE:
        return *(const double *)cfield(o, p);
    case VT_SIM_OPT_U64:
        return (double)*(const uint64_t *)cfield(o, p);
    case VT_SIM_OPT_CHOICE:
        return (double)*(const vt_sim_shear *)cfield(o, p);
    }
    return NAN;
}

void vt_sim_option_set(const vt_sim_option *o, vt_sim_params *p, double v)
{
    switch (o->type) {
    case VT_SIM_OPT_INT:
    case VT_SIM_OPT_FLAG:
        *(int *)field(o, p) = (int)v;
        break;
    case VT_SIM_OPT_DOUBLE:
        *(double *)field(o, p) = v;
        break;
    case VT_SIM_OPT_U64:
        *(uint64_t *)field(o, p) = (uint64_t)v;
        break;
    case VT_SIM_OPT_CHOICE:
        /* Every choice field is an enum of int size (the shear law today). */
        *(vt_sim_shear *)field(o, p) = (vt_sim_shear)(int)v;
        break;
    }
}

/* ---- parsing and checking ---- */

int vt_sim_option_choice_value(const vt_sim_option *o, const char *name, int *value)
{
    for (int i = 0; i < o->n_choices; i++)
        if (!strcmp(o->choices[i].name, name)) {
            *value = o->choices[i].value;
            return 0;
        }
    return -1;
}

const char *vt_sim_option_choice_name(const vt_sim_option *o, int v)
{
    for (int i = 0; i < o->n_choices; i++)
        if (o->choices[i].value == v)
            return o->choices[i].name;
    return NULL;
}

const char *vt_sim_option_choice_list(const vt_sim_option *o, const char *sep, char *buf,
                                      size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < o->n_choices && used < size; i++) {
        int w = snprintf(buf + used, size - used, "%s%s", i ? sep : "", o->choices[i].name);
        if (w < 0)
            break;
        used += (size_t)w;
    }
    return buf;
}

static vt_status range_error(const vt_sim_option *o, const char *text, vt_err *err)
{
    if (o->flags & VT_SIM_OPT_OPEN)
        return vt_err_set(err, VT_EINVAL, "--%s: %s must be strictly between %g and %g",
                          o->name, text, o->lo, o->hi);
    if (o->type == VT_SIM_OPT_INT)
        return vt_err_set(err, VT_EINVAL, "--%s: %s is out of range [%ld, %ld]", o->name, text,
                          (long)o->lo, (long)o->hi);
    return vt_err_set(err, VT_EINVAL, "--%s: %s is out of range [%g, %g]", o->name, text, o->lo,
                      o->hi);
}

static int in_range(const vt_sim_option *o, double v)
{
    if (o->flags & VT_SIM_OPT_OPEN)
        return v > o->lo && v < o->hi;
    return v >= o->lo && v <= o->hi;
}

vt_status vt_sim_option_check_value(const vt_sim_option *o, double v, vt_err *err)
{
    char text[64];
    snprintf(text, sizeof text, "%.17g", v);
    switch (o->type) {
    case VT_SIM_OPT_INT:
        if (v != floor(v))
            return vt_err_set(err, VT_EINVAL, "--%s: %s is not a whole number", o->name, text);
        /* fall through */
    case VT_SIM_OPT_DOUBLE:
        if (!isfinite(v) || !in_range(o, v))
            return range_error(o, text, err);
        return VT_OK;
    case VT_SIM_OPT_CHOICE:
        if (v == floor(v) && fabs(v) < 1e9 && vt_sim_option_choice_name(o, (int)v))
            return VT_OK;
        return vt_err_set(err, VT_EINVAL, "--%s: %s is not one of its choices", o->name, text);
    case VT_SIM_OPT_FLAG:
        return v == 0 || v == 1 ? VT_OK
                                : vt_err_set(err, VT_EINVAL, "--%s takes no value", o->name);
    case VT_SIM_OPT_U64:
        break;
    }
    return vt_err_set(err, VT_EINVAL, "--%s takes one value, not a list", o->name);
}

static vt_status parse_u64(const vt_sim_option *o, const char *text, uint64_t *out, vt_err *err)
{
    if (text[0] < '0' || text[0] > '9')
        return vt_err_set(err, VT_EINVAL, "--%s: '%s' is not a non-negative whole number",
                          o->name, text);
    char *end = NULL;
    errno = 0;
    unsigned long long v = strtoull(text, &end, 10);
    if (*end != '\0')
        return vt_err_set(err, VT_EINVAL, "--%s: '%s' is not a non-negative whole number",
                          o->name, text);
    if (errno == ERANGE || v > VT_SIM_SEED_MAX)
        return vt_err_set(err, VT_EINVAL,
                          "--%s: %s is above %llu = 2^63 - 1, the largest seed that run.json "
                          "stores exactly",
                          o->name, text, (unsigned long long)VT_SIM_SEED_MAX);
    *out = (uint64_t)v;
    return VT_OK;
}

static vt_status parse_number(const vt_sim_option *o, const char *text, double *v, vt_err *err)
{
    char *end = NULL;
    errno = 0;
    if (o->type == VT_SIM_OPT_INT) {
        long l = strtol(text, &end, 10);
        if (end == text || *end != '\0' || errno == ERANGE)
            return vt_err_set(err, VT_EINVAL, "--%s: '%s' is not a whole number", o->name, text);
        *v = (double)l;
    } else {
        *v = strtod(text, &end);
        if (end == text || *end != '\0' || errno == ERANGE || !isfinite(*v))
            return vt_err_set(err, VT_EINVAL, "--%s: '%s' is not a number", o->name, text);
    }
    return in_range(o, *v) ? VT_OK : range_error(o, text, err);
}

vt_status vt_sim_option_parse(const vt_sim_option *o, const char *text, vt_sim_params *p,
                              vt_sim_options_given *given, vt_err *err)
{
    vt_status st = VT_OK;
    if (o->type == VT_SIM_OPT_FLAG) {
        if (text)
            return vt_err_set(err, VT_EINVAL, "--%s takes no value", o->name);
        vt_sim_option_set(o, p, 1);
    } else if (!text) {
        return vt_err_set(err, VT_EINVAL, "--%s needs a value", o->name);
    } else if (o->type == VT_SIM_OPT_U64) {
        uint64_t u = 0;
        if ((st = parse_u64(o, text, &u, err)) == VT_OK)
            *(uint64_t *)field(o, p) = u;
    } else if (o->type == VT_SIM_OPT_CHOICE) {
        int v;
        if (vt_sim_option_choice_value(o, text, &v) != 0) {
            char names[128];
            return vt_err_set(err, VT_EINVAL, "--%s: '%s' is not %s", o->name, text,
                              vt_sim_option_choice_list(o, " or ", names, sizeof names));
        }
        vt_sim_option_set(o, p, v);
    } else {
        double v = 0;
        if ((st = parse_number(o, text, &v, err)) == VT_OK)
            vt_sim_option_set(o, p, v);
    }
    if (st == VT_OK && given)
        given->bits |= (uint64_t)1 << vt_sim_option_index(o);
    return st;
}

/* ---- formatting ---- */

/* The shortest %g text that reads back as v, without an exponent where one is not needed
 * (10, not 1e+01). */
static void format_exact(double v, char *buf, size_t size)
{
    int best = 0;
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, size, "%.*g", prec, v);
        if (strtod(buf, NULL) != v)
            continue;
        if (!best)
            best = prec;
        if (!strchr(buf, 'e'))
            return;
    }
    snprintf(buf, size, "%.*g", best ? best : 17, v);
}

const char *vt_sim_option_format(const vt_sim_option *o, const vt_sim_params *p, char *buf,
                                 size_t size)
{
    switch (o->type) {
    case VT_SIM_OPT_INT:
        snprintf(buf, size, "%d", *(const int *)cfield(o, p));
        return buf;
    case VT_SIM_OPT_DOUBLE:
        format_exact(*(const double *)cfield(o, p), buf, size);
        return buf;
    case VT_SIM_OPT_U64:
        snprintf(buf, size, "%llu", (unsigned long long)*(const uint64_t *)cfield(o, p));
        return buf;
    case VT_SIM_OPT_CHOICE: {
        const char *n = vt_sim_option_choice_name(o, (int)vt_sim_option_get(o, p));
        snprintf(buf, size, "%s", n ? n : "?");
        return buf;
    }
    case VT_SIM_OPT_FLAG:
        break;
    }
    return NULL;
}

const char *vt_sim_option_default_text(const vt_sim_option *o, char *buf, size_t size)
{
    if (o->def_text)
        snprintf(buf, size, "%s", o->def_text);
    else if (o->flags & VT_SIM_OPT_OFF)
        snprintf(buf, size, "off");
    else if (o->type == VT_SIM_OPT_CHOICE)
        snprintf(buf, size, "%s", vt_sim_option_choice_name(o, (int)o->def));
    else if (o->type == VT_SIM_OPT_FLAG)
        snprintf(buf, size, "off");
    else
        snprintf(buf, size, "%g", o->def);
    return buf;
}

/* ---- after parsing ---- */

static int was_given(const vt_sim_options_given *g, const vt_sim_option *o)
{
    return g && o && (g->bits >> vt_sim_option_index(o) & 1u);
}

vt_status vt_sim_options_resolve(vt_sim_params *p, const vt_sim_options_given *given,
                                 vt_err *err)
{
    for (size_t i = 0; i < N_OPTIONS; i++) {
        const vt_sim_option *o = &table[i], *other = vt_sim_option_find(o->conflicts);
        if (was_given(given, o) && was_given(given, other))
            return vt_err_set(err, VT_EINVAL, "--%s and --%s %s; give only one", o->name,
                              other->name, o->conflict_why ? o->conflict_why : "conflict");
    }
    for (size_t i = 0; i < N_OPTIONS; i++) {
        const vt_sim_option *o = &table[i], *r = vt_sim_option_find(table[i].replaces);
        if (r && was_given(given, o))
            vt_sim_option_set(r, p, 0);
    }
    return VT_OK;
}

vt_status vt_sim_options_check(const vt_sim_params *p, vt_err *err)
{
    vt_status st = vt_sim_params_check(p, err);
    if (st != VT_OK)
        return st;
    vt_sim *s = NULL;
    st = vt_sim_create(&s, p, err);
    vt_sim_free(s);
    return st;
}

/* ---- run ids ---- */

static int is_default(const vt_sim_option *o, const vt_sim_params *p)
{
    return vt_sim_option_get(o, p) == o->def;
}

/* The id token of o in p when o is away from its default and not overridden, else NULL. */
static const char *token_of(const vt_sim_option *o, const vt_sim_params *p, char *buf,
                            size_t size)
{
    if (!o->token && o->type != VT_SIM_OPT_CHOICE)
        return NULL;
    if (o->role == VT_SIM_OPT_ENGINE || (o->flags & VT_SIM_OPT_AXIS) || is_default(o, p))
        return NULL;
    const vt_sim_option *over = vt_sim_option_find(o->overridden_by);
    if (over && !is_default(over, p))
        return NULL;
    if (o->type == VT_SIM_OPT_FLAG)
        snprintf(buf, size, "%s", o->token);
    else if (o->type == VT_SIM_OPT_CHOICE) {
        int v = (int)vt_sim_option_get(o, p);
        for (int i = 0; i < o->n_choices; i++)
            if (o->choices[i].value == v)
                snprintf(buf, size, "%s", o->choices[i].token);
    } else
        /* %g keeps ids short and free of '/'. */
        snprintf(buf, size, "%s%g", o->token, vt_sim_option_get(o, p));
    return buf;
}

vt_status vt_sim_run_id(const vt_sim_params *p, char *buf, size_t size, vt_err *err)
{
    int n;
    if (p->n_particles > 0)
        n = snprintf(buf, size, "N%d_G%g_f%g_s%llu", p->n_particles, p->gamma, p->freq,
                     (unsigned long long)p->seed);
    else
        n = snprintf(buf, size, "H%d_G%g_f%g_s%llu", p->H, p->gamma, p->freq,
                     (unsigned long long)p->seed);
    size_t used = n > 0 ? (size_t)n : 0;
    int max_rank = 0;
    for (size_t i = 0; i < N_OPTIONS; i++)
        if (table[i].id_rank > max_rank)
            max_rank = table[i].id_rank;
    for (int rank = 1; rank <= max_rank && used < size; rank++)
        for (size_t i = 0; i < N_OPTIONS && used < size; i++) {
            char tok[64];
            if (table[i].id_rank != rank || !token_of(&table[i], p, tok, sizeof tok))
                continue;
            n = snprintf(buf + used, size - used, "_%s", tok);
            used += n > 0 ? (size_t)n : 0;
        }
    if (used >= size || used >= VT_SIM_RUN_ID_MAX)
        return vt_err_set(err, VT_EINVAL,
                          "the run id %.60s... is longer than %d characters: too many options "
                          "away from their defaults",
                          buf, VT_SIM_RUN_ID_MAX - 1);
    return VT_OK;
}

const vt_sim_option *vt_sim_option_of_token(const char *t)
{
    for (size_t i = 0; i < N_OPTIONS; i++) {
        const vt_sim_option *o = &table[i];
        if (o->type == VT_SIM_OPT_CHOICE) {
            for (int c = 0; c < o->n_choices; c++)
                if (!strcmp(t, o->choices[c].token))
                    return o;
            continue;
        }
        if (!o->token)
            continue;
        size_t n = strlen(o->token);
        if (strncmp(t, o->token, n) != 0)
            continue;
        if (o->type == VT_SIM_OPT_FLAG ? t[n] == '\0'
                                       : (t[n] >= '0' && t[n] <= '9') || t[n] == '-')
            return o;
    }
    return NULL;
}
