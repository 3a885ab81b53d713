/* Colour maps chosen to stay distinguishable for colour-blind viewers: the Okabe-Ito
 * categorical palette for layers, viridis for speed, a blue-white-orange diverging map for spin. */
#include <math.h>

#include "vt_render_internal.h"

static vt_render_rgb hex(unsigned v)
{
    vt_render_rgb c = {((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0};
    return c;
}

/* Linear interpolation in a table of m evenly spaced colours over u in [0, 1]. */
static vt_render_rgb lerp_table(const unsigned *tab, int m, double u)
{
    if (!(u > 0))
        u = 0;
    if (u > 1)
        u = 1;
    double s = u * (m - 1);
    int i = (int)s;
    if (i >= m - 1)
        i = m - 2;
    return vt_render_rgb_mix(hex(tab[i]), hex(tab[i + 1]), s - i);
}

vt_render_rgb vt_render_rgb_mix(vt_render_rgb a, vt_render_rgb b, double w)
{
    vt_render_rgb c = {a.r + (b.r - a.r) * w, a.g + (b.g - a.g) * w, a.b + (b.b - a.b) * w};
    return c;
}

double vt_render_rgb_luma(vt_render_rgb c)
{
    return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
}

vt_render_rgb vt_render_palette_layer(uint32_t layer)
{
    /* Okabe & Ito (2008) without black, ordered so neighbouring layers contrast in lightness */
    static const unsigned okabe_ito[VT_RENDER_LAYER_COLORS] = {
        0x0072B2, 0xE69F00, 0x56B4E9, 0xD55E00, 0x009E73, 0xF0E442, 0xCC79A7};
    return hex(okabe_ito[layer % VT_RENDER_LAYER_COLORS]);
}

vt_render_rgb vt_render_palette_viridis(double u)
{
    /* matplotlib's viridis at u = 0, 0.1, ..., 1 */
    static const unsigned viridis[11] = {0x440154, 0x482475, 0x414487, 0x355f8d,
                                         0x2a788e, 0x21918c, 0x22a884, 0x44bf70,
                                         0x7ad151, 0xbddf26, 0xfde725};
    return lerp_table(viridis, 11, u);
}

vt_render_rgb vt_render_palette_diverging(double u)
{
    /* ColorBrewer RdBu's blue half joined to PuOr's orange half through a light grey */
    static const unsigned div[9] = {0x2166ac, 0x4393c3, 0x92c5de, 0xd1e5f0, 0xf2f2f2,
                                    0xfee0b6, 0xfdb863, 0xe08214, 0xb35806};
    return lerp_table(div, 9, 0.5 * (u + 1));
}

uint32_t vt_render_layer_bands(const vt_render_scene *sc)
{
    uint32_t nl = sc->n_layers ? sc->n_layers : 1;
    if (nl <= VT_RENDER_LAYER_COLORS)
        return nl;
    /* bands of equal thickness when some count from 7 down to 4 divides the layers */
    for (uint32_t b = VT_RENDER_LAYER_COLORS; b >= 4; b--)
        if (nl % b == 0)
            return b;
    return VT_RENDER_LAYER_COLORS;
}

uint32_t vt_render_layer_band(const vt_render_scene *sc, uint32_t layer)
{
    /* consecutive layers share a band so that every band has its own colour: a disordered pile
     * then shows as strata, and mixing as strata blurring */
    uint32_t nb = vt_render_layer_bands(sc), nl = sc->n_layers ? sc->n_layers : 1;
    uint32_t b = (uint32_t)((uint64_t)layer * nb / nl);
    return b < nb ? b : nb - 1;
}
