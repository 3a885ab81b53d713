/* The scene: what stays fixed over a rendered window (lab frame, colour scales, chart series,
 * layout), built from every frame of the window before the first one is drawn. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vt_render_internal.h"
#include "vt_render_select.h"

void vt_render_opts_default(vt_render_opts *o)
{
    o->width = 1280;
    o->height = 720;
    o->color = VT_RENDER_COLOR_LAYER;
    o->chart = 1;
    o->chart_past = 3;
    o->chart_future = 1;
    o->font = VT_RENDER_FONT;
}

int vt_render_color_parse(const char *text)
{
    if (!strcmp(text, "layer"))
        return VT_RENDER_COLOR_LAYER;
    if (!strcmp(text, "speed"))
        return VT_RENDER_COLOR_SPEED;
    if (!strcmp(text, "spin"))
        return VT_RENDER_COLOR_SPIN;
    return -1;
}

const char *vt_render_color_name(vt_render_color c)
{
    return c == VT_RENDER_COLOR_SPEED ? "speed" : c == VT_RENDER_COLOR_SPIN ? "spin" : "layer";
}

void vt_render_scene_free(vt_render_scene *sc)
{
    if (!sc)
        return;
    free(sc->radius);
    free(sc->layer);
    free(sc->t);
    free(sc->Y);
    free(sc->plate);
    free(sc->speed);
    free(sc->spin);
    free(sc);
}

static int in_range(double v)
{
    return isfinite(v) && fabs(v) <= VT_RENDER_MAX_VALUE;
}

/* The header values the drawing uses, read from a file: finite, in range, layers below n (the
 * legend walks the layers, so an absurd index would make it walk for ever), and a box at least a
 * disk wide (the scale keeps the cell at least 2 pixels wide, so a box of 1e-304 cm drew its
 * disks 1e302 pixels across, and cairo_arc ran for ever; no run writes one: vtube run needs
 * more than 4.2 radii). */
static vt_status check_header(const vt_frames_header *h, vt_err *err)
{
    if (h->n == 0)
        return vt_err_set(err, VT_EINVAL, "the run has no disks");
    if (!(h->width > 0) || !in_range(h->width) || !(h->freq > 0) || !in_range(h->freq) ||
        !in_range(h->gamma) || !in_range(h->amplitude))
        return vt_err_set(err, VT_EFORMAT,
                          "the frames' header holds an impossible width %g, frequency %g, "
                          "Gamma %g or amplitude %g",
                          h->width, h->freq, h->gamma, h->amplitude);
    double rmax = 0;
    for (uint32_t i = 0; i < h->n; i++) {
        if (!(h->radius[i] > 0) || !in_range(h->radius[i]))
            return vt_err_set(err, VT_EFORMAT, "the frames' header gives disk %u radius %g", i,
                              h->radius[i]);
        rmax = h->radius[i] > rmax ? h->radius[i] : rmax;
        if (h->layer && h->layer[i] >= h->n)
            return vt_err_set(err, VT_EFORMAT,
                              "the frames' header puts disk %u in layer %u, but there are only "
                              "%u disks",
                              i, h->layer[i], h->n);
    }
    if (h->width < 2 * rmax)
        return vt_err_set(err, VT_EFORMAT,
                          "the frames' header gives a box %g cm wide, narrower than its largest "
                          "disk (diameter %g cm): each disk would overlap its own periodic image",
                          h->width, 2 * rmax);
    return VT_OK;
}

vt_status vt_render_scene_create(vt_render_scene **out, const vt_frames_header *h,
                                 const vt_render_opts *o, vt_err *err)
{
    *out = NULL;
    if (o->width < 320 || o->height < 180 || o->width > 8192 || o->height > 8192)
        return vt_err_set(err, VT_EINVAL, "image size %dx%d is out of range (320x180 to 8192x8192)",
                          o->width, o->height);
    vt_status st = check_header(h, err);
    if (st != VT_OK)
        return st;
    vt_render_scene *sc = calloc(1, sizeof *sc);
    if (!sc)
        return vt_err_set(err, VT_ENOMEM, "out of memory creating a scene");
    sc->o = *o;
    snprintf(sc->font_buf, sizeof sc->font_buf, "%s", o->font ? o->font : VT_RENDER_FONT);
    sc->o.font = sc->font_buf;
    sc->n = h->n;
    sc->H = h->H;
    sc->freq = h->freq;
    sc->gamma = h->gamma;
    sc->amplitude = h->amplitude;
    sc->width = h->width;
    sc->radius = malloc(h->n * sizeof(double));
    sc->layer = calloc(h->n, sizeof(uint32_t));
    if (!sc->radius || !sc->layer) {
        vt_render_scene_free(sc);
        return vt_err_set(err, VT_ENOMEM, "out of memory creating a scene");
    }
    memcpy(sc->radius, h->radius, h->n * sizeof(double));
    if (h->layer)
        memcpy(sc->layer, h->layer, h->n * sizeof(uint32_t));
    for (uint32_t i = 0; i < h->n; i++)
        if (sc->layer[i] + 1 > sc->n_layers)
            sc->n_layers = sc->layer[i] + 1;
    sc->plate_lo = sc->top_hi = sc->Y_lo = INFINITY;
    sc->plate_hi = sc->Y_hi = -INFINITY;
    sc->top_hi = -INFINITY;
    *out = sc;
    return VT_OK;
}

static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap)
        return 0;
    size_t c = *cap ? *cap : 256;
    while (c < need)
        c *= 2;
    void *q = realloc(*p, c * elem);
    if (!q)
        return -1;
    *p = q;
    *cap = c;
    return 0;
}

/* A frame's values, read from a file: finite and in range (the drawing's loops step through
 * heights, speeds and cycles, and the colour scales are floats). */
static vt_status check_frame(const vt_render_scene *sc, const vt_frame *f, vt_err *err)
{
    if (!in_range(f->t) || !in_range(f->t * sc->freq) || !in_range(f->plate_y))
        return vt_err_set(err, VT_EFORMAT,
                          "a frame at step %llu holds time %g s (drive cycle %g) and plate height "
                          "%g cm: not a frame of a vibrated pile (at most %g)",
                          (unsigned long long)f->step, f->t, f->t * sc->freq, f->plate_y,
                          VT_RENDER_MAX_VALUE);
    const double *const arr[6] = {f->x, f->y, f->theta, f->vx, f->vy, f->omega};
    static const char *const names[6] = {"x", "y", "theta", "vx", "vy", "omega"};
    for (int a = 0; a < 6; a++)
        for (uint32_t i = 0; i < sc->n; i++)
            if (!in_range(arr[a][i]))
                return vt_err_set(err, VT_EFORMAT,
                                  "the frame at t = %g s gives disk %u %s = %g: not finite or "
                                  "beyond %g",
                                  f->t, i, names[a], arr[a][i], VT_RENDER_MAX_VALUE);
    return VT_OK;
}

vt_status vt_render_scene_add(vt_render_scene *sc, const vt_frame *f, int in_window,
                              vt_err *err)
{
    vt_status st = check_frame(sc, f, err);
    if (st != VT_OK)
        return st;
    size_t cap = sc->cap;
    if (sc->count + 1 > cap) {
        size_t c1 = cap, c2 = cap, c3 = cap;
        if (grow((void **)&sc->t, &c1, sc->count + 1, sizeof(double)) ||
            grow((void **)&sc->Y, &c2, sc->count + 1, sizeof(double)) ||
            grow((void **)&sc->plate, &c3, sc->count + 1, sizeof(double)))
            return vt_err_set(err, VT_ENOMEM, "out of memory building the scene");
        sc->cap = c1;
    }
    double sum = 0;
    for (uint32_t i = 0; i < sc->n; i++)
        sum += f->y[i];
    double Y = sum / sc->n; /* the paper's Y(t): particle average */
    sc->t[sc->count] = f->t;
    sc->Y[sc->count] = Y;
    sc->plate[sc->count] = f->plate_y;
    sc->count++;
    if (!in_window)
        return VT_OK;
    sc->window_frames++;
    if (f->plate_y < sc->plate_lo)
        sc->plate_lo = f->plate_y;
    if (f->plate_y > sc->plate_hi)
        sc->plate_hi = f->plate_y;
    if (Y < sc->Y_lo)
        sc->Y_lo = Y;
    if (Y > sc->Y_hi)
        sc->Y_hi = Y;
    size_t cap_before = sc->cap_samples;
    if (grow((void **)&sc->speed, &sc->cap_samples, sc->samples + sc->n, sizeof(float)))
        return vt_err_set(err, VT_ENOMEM, "out of memory building the scene");
    if (sc->cap_samples != cap_before || !sc->spin) { /* spin shares the capacity of speed */
        float *spin = realloc(sc->spin, sc->cap_samples * sizeof(float));
        if (!spin)
            return vt_err_set(err, VT_ENOMEM, "out of memory building the scene");
        sc->spin = spin;
    }
    size_t cs = sc->samples;
    for (uint32_t i = 0; i < sc->n; i++) {
        double top = f->y[i] + sc->radius[i];
        if (top > sc->top_hi && isfinite(top))
            sc->top_hi = top;
        sc->speed[cs + i] = (float)hypot(f->vx[i], f->vy[i]);
        sc->spin[cs + i] = (float)fabs(f->omega[i]);
    }
    sc->samples += sc->n;
    return VT_OK;
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* The q-quantile of v[0..n) (sorts v). */
static double quantile(float *v, size_t n, double q)
{
    if (n == 0)
        return 0;
    qsort(v, n, sizeof *v, cmp_float);
    size_t i = (size_t)(q * (double)(n - 1));
    return v[i];
}

/* Round up to 1, 2 or 5 times a power of ten, so a legend's end is a readable number. */
static double nice_up(double v)
{
    if (!(v > 0))
        return 1;
    double p = pow(10, floor(log10(v)));
    double m = v / p;
    double s = m <= 1 ? 1 : m <= 2 ? 2 : m <= 2.5 ? 2.5 : m <= 5 ? 5 : 10;
    return s * p;
}

static void layout(vt_render_scene *sc)
{
    const double W = sc->o.width, Hpx = sc->o.height;
    /* the layout unit: one pixel of the 1280x720 design, scaled to fit either dimension */
    const double u = fmin(Hpx / 720.0, W / 1280.0);
    sc->unit = u;
    const double m = round(28 * u);
    /* the lab frame panel on the left: the whole lab frame fits its height; the cell takes at
     * most 60% of the available width, and one periodic image of at most a cell's width shows on
     * each side. Every edge is on a whole pixel so clipping stays cheap. */
    double left = m + round(52 * u), top = m + round(22 * u);
    double avail_w = round(sc->o.chart ? 0.43 * W : 0.55 * W) - left, h = Hpx - m - top;
    double ext = sc->y_hi - sc->y_lo;
    double k = h / ext;
    if (k * sc->width > 0.6 * avail_w)
        k = 0.6 * avail_w / sc->width;
    double cell_w = floor(k * sc->width);
    if (cell_w < 2)
        cell_w = 2;
    k = cell_w / sc->width;
    double img_w = fmin(cell_w, floor(0.5 * (avail_w - cell_w)));
    double box_w = cell_w + 2 * img_w;
    /* when the width limited the scale, the panel shrinks to the lab frame, centred vertically */
    double box_h = fmin(h, ceil(k * ext));
    double box_y = top + floor(0.5 * (h - box_h));
    sc->scene_box = (vt_render_rect){left, box_y, box_w, box_h};
    sc->k = k;
    sc->cell_x0 = left + img_w;
    sc->base_y = box_y + box_h;
    sc->cell_box = (vt_render_rect){sc->cell_x0, box_y, cell_w, box_h};

    /* right of it: text, chart and legend, taking the width the lab frame leaves */
    double rx = left + box_w + round(60 * u), rw = W - m - rx;
    sc->info_box = (vt_render_rect){rx, m, rw, round(150 * u)};
    double legend_h = round(92 * u);
    sc->legend_box = (vt_render_rect){rx, Hpx - m - legend_h, rw, legend_h};
    if (sc->o.chart) {
        double ctop = sc->info_box.y + sc->info_box.h + round(36 * u);
        double bottom = sc->legend_box.y - round(66 * u);
        double cx = rx + round(56 * u);
        sc->chart_box = (vt_render_rect){cx, ctop, W - m - cx, bottom - ctop};
    } else {
        sc->chart_box = (vt_render_rect){0, 0, 0, 0};
    }
}

vt_status vt_render_scene_finish(vt_render_scene *sc, vt_err *err)
{
    if (sc->window_frames == 0)
        return vt_err_set(err, VT_EINVAL, "no frames to render");
    if (!isfinite(sc->top_hi) || !isfinite(sc->plate_lo))
        return vt_err_set(err, VT_EFORMAT, "the frames hold non-finite positions");
    double ext = sc->top_hi - sc->plate_lo;
    double rmax = 0;
    for (uint32_t i = 0; i < sc->n; i++)
        if (sc->radius[i] > rmax)
            rmax = sc->radius[i];
    if (ext < 4 * rmax)
        ext = 4 * rmax;
    /* room under the plate's lowest point for the plate bar, a little headroom above the top */
    sc->y_lo = sc->plate_lo - fmax(0.06 * ext, 1.5 * rmax);
    sc->y_hi = sc->top_hi + fmax(0.04 * ext, rmax);
    sc->speed_max = nice_up(quantile(sc->speed, sc->samples, 0.99));
    sc->spin_max = nice_up(quantile(sc->spin, sc->samples, 0.99));
    /* the chart's range covers the plate and Y over every frame fed (the chart shows them all) */
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < sc->count; i++) {
        lo = fmin(lo, fmin(sc->Y[i], sc->plate[i]));
        hi = fmax(hi, fmax(sc->Y[i], sc->plate[i]));
    }
    double pad = 0.08 * (hi - lo) + 1e-3;
    sc->chart_lo = lo - pad;
    sc->chart_hi = hi + pad;
    free(sc->speed);
    free(sc->spin);
    sc->speed = sc->spin = NULL;
    sc->samples = sc->cap_samples = 0;
    layout(sc);
    sc->finished = 1;
    return VT_OK;
}

void vt_render_scene_bounds(const vt_render_scene *sc, double *y_lo, double *y_hi)
{
    *y_lo = sc->y_lo;
    *y_hi = sc->y_hi;
}

void vt_render_scene_size(const vt_render_scene *sc, int *width, int *height)
{
    *width = sc->o.width;
    *height = sc->o.height;
}

vt_status vt_render_scene_from_reader(vt_render_scene **out, const vt_frames_reader *r,
                                      size_t first, size_t last, const vt_render_opts *o,
                                      vt_err *err)
{
    *out = NULL;
    const vt_frames_header *h = vt_frames_reader_header(r);
    vt_render_scene *sc;
    vt_status st = vt_render_scene_create(&sc, h, o, err);
    if (st != VT_OK)
        return st;
    vt_frame f;
    if ((st = vt_frame_alloc(&f, h->n, err)) != VT_OK) {
        vt_render_scene_free(sc);
        return st;
    }
    /* the chart shows chart_past cycles before the cursor: feed those frames too */
    size_t start = first, end = last, cnt = vt_frames_reader_count(r);
    double fpc = vt_render_frames_per_cycle(r, NULL);
    if (o->chart && fpc > 0) {
        /* in doubles: absurd frame times give absurd rates, and no cast may overflow */
        double back = ceil(o->chart_past * fpc), fwd = ceil(o->chart_future * fpc);
        start = back < (double)first ? first - (size_t)back : 0;
        end = fwd < (double)(cnt - 1 - last) ? last + (size_t)fwd : cnt - 1;
    }
    for (size_t k = start; k <= end && st == VT_OK; k++) {
        st = vt_frames_reader_get(r, k, &f, err);
        if (st == VT_OK)
            st = vt_render_scene_add(sc, &f, k >= first && k <= last, err);
    }
    vt_frame_release(&f);
    if (st == VT_OK)
        st = vt_render_scene_finish(sc, err);
    if (st != VT_OK) {
        vt_render_scene_free(sc);
        return st;
    }
    *out = sc;
    return VT_OK;
}
