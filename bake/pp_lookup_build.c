/* pp_lookup_build.c: building, resampling and encoding lookup tables (the bake's side of
 * runtime/pp_lookup.c; see pp_lookup_build.h). */
#include "pp_lookup_build.h"
#include "pp_math.h"

#include <math.h>
#include <string.h>

static uint32_t dim_or_zero(uint32_t dim) { return (dim >= 1 && dim <= PP_LOOKUP_MAX_DIM) ? dim : 0; }

uint32_t pp_lookup_grid_points(uint32_t dim, const uint32_t *density, float *out_p) {
    if (!dim_or_zero(dim)) return 0;
    size_t n = 1;
    for (uint32_t j = 0; j < dim; ++j) {
        if (density[j] < 2 || density[j] > PP_LOOKUP_MAX_DENSITY) return 0;
        n *= density[j];
    }
    if (n > PP_LOOKUP_MAX_PROBES) return 0;
    for (size_t k = 0; k < n; ++k) {
        size_t rest = k;
        for (uint32_t j = 0; j < dim; ++j) {
            size_t i = rest % density[j];
            rest /= density[j];
            out_p[k * dim + j] = (float)((double)i / (double)(density[j] - 1));
        }
    }
    return (uint32_t)n;
}

void pp_lookup_compute_range(pp_lookup_table *t) {
    uint32_t dim = dim_or_zero(t->dim);
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) t->u_min[j] = t->u_max[j] = 0.0f;
    if (!dim || !t->probe_count || !t->probe_u) return;
    for (uint32_t j = 0; j < dim; ++j) t->u_min[j] = t->u_max[j] = t->probe_u[j];
    for (size_t k = 1; k < t->probe_count; ++k)
        for (uint32_t j = 0; j < dim; ++j) {
            float v = t->probe_u[k * dim + j];
            if (v < t->u_min[j]) t->u_min[j] = v;
            if (v > t->u_max[j]) t->u_max[j] = v;
        }
}

uint32_t pp_lookup_default_grid_size(uint32_t dim) {
    switch (dim) {
    case 1: return 1024;
    case 2: return 384;
    case 3: return 40;
    default: return 0;
    }
}

/* Warp of one axis from coordinates x(k) in [0,1] of the probes. */
typedef double (*coord_fn)(const pp_lookup_table *t, uint32_t j, size_t k);

static double coord_un(const pp_lookup_table *t, uint32_t j, size_t k) {
    return ((double)t->probe_u[k * t->dim + j] - (double)t->u_min[j]) * pp_lookup_axis_scale(t, j);
}

static void warp_axis(const pp_lookup_table *t, uint32_t j, uint32_t knots, coord_fn fn, float *w) {
    uint32_t counts[PP_LOOKUP_MAX_WARP_KNOTS];
    const uint32_t bins = knots - 1;
    {
        memset(counts, 0, sizeof(uint32_t) * bins);
        for (size_t k = 0; k < t->probe_count; ++k) {
            double x = fn(t, j, k) * (double)bins;
            uint32_t bi = !(x > 0.0) ? 0u : (x >= (double)(bins - 1) ? bins - 1 : (uint32_t)x);
            ++counts[bi];
        }
        double acc = 0.0;
        w[0] = 0.0f;
        for (uint32_t i = 0; i < bins; ++i) {
            acc += 0.5 * (double)counts[i] / (double)t->probe_count + 0.5 / (double)bins;
            w[i + 1] = (float)acc;
        }
        w[bins] = 1.0f;
        /* float rounding must not break strict monotonicity near the end */
        for (uint32_t i = bins; i-- > 1;)
            if (!(w[i] < w[i + 1])) w[i] = nextafterf(w[i + 1], 0.0f);
    }
}

pp_result pp_lookup_build_warp(const pp_lookup_table *t, uint32_t knots, float *out_warp) {
    if (!t || !out_warp || !dim_or_zero(t->dim) || !t->probe_count || !t->probe_u || knots < 2 ||
        knots > PP_LOOKUP_MAX_WARP_KNOTS)
        return PP_ERR_INVALID_ARGUMENT;
    for (uint32_t j = 0; j < t->dim; ++j) warp_axis(t, j, knots, coord_un, out_warp + (size_t)j * knots);
    return PP_OK;
}


static double warp_inv(const pp_lookup_table *t, uint32_t j, double g) {
    if (!t->warp_knots || !t->warp) return g;
    const uint32_t K = t->warp_knots;
    const float *w = t->warp + (size_t)j * K;
    size_t lo = 0, hi = K - 1; /* w[lo] <= g <= w[hi] */
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if ((double)w[mid] <= g) lo = mid;
        else hi = mid;
    }
    double span = (double)w[hi] - (double)w[lo];
    double f = span > 0.0 ? (g - (double)w[lo]) / span : 0.0;
    return ((double)lo + f) / (double)(K - 1);
}


/* Normalised u of grid sample c (axis 0 fastest). */
static void grid_sample_un(const pp_lookup_table *t, size_t c, double *un) {
    size_t idx[PP_LOOKUP_MAX_DIM] = {0, 0, 0}, rest = c;
    for (uint32_t j = 0; j < t->dim; ++j) {
        idx[j] = rest % t->grid_size[j];
        rest /= t->grid_size[j];
        un[j] = warp_inv(t, j, (double)idx[j] / (double)(t->grid_size[j] - 1));
    }
    if (pp_lookup_has_shear(t)) {
        const uint32_t s = (uint32_t)t->shear_axis, o = 1u - s;
        double lo = t->shear[2 * idx[o]], hi = t->shear[2 * idx[o] + 1];
        un[s] = lo + un[s] * (hi - lo);
    }
}

static double coord_sheared(const pp_lookup_table *t, uint32_t j, size_t k) {
    const uint32_t o = 1u - j;
    double pos = pp_lookup_warp_coord(t, o, coord_un(t, o, k)) * (double)(t->grid_size[o] - 1);
    return pp_lookup_shear_coord(t, pos, coord_un(t, j, k));
}

pp_result pp_lookup_build_grid_map(pp_lookup_table *t, uint32_t knots, float *out_warp, float *out_shear_or_null) {
    if (!t || !out_warp || !dim_or_zero(t->dim) || !t->probe_count || !t->probe_u || knots < 2 ||
        knots > PP_LOOKUP_MAX_WARP_KNOTS || !pp_lookup_grid_cell_count(t))
        return PP_ERR_INVALID_ARGUMENT;
    for (uint32_t j = 0; j < t->dim; ++j)
        if (t->grid_size[j] < 2) return PP_ERR_INVALID_ARGUMENT;
    t->shear = NULL;
    t->shear_axis = -1;
    pp_result r = pp_lookup_build_warp(t, knots, out_warp);
    if (r != PP_OK) return r;
    t->warp_knots = knots;
    t->warp = out_warp;
    if (t->dim != 2 || !out_shear_or_null) return PP_OK;
    int32_t s = -1;
    for (uint32_t j = 0; j < 2 && s < 0; ++j)
        if (t->axes[j].kind != PP_LOOKUP_AXIS_LINEAR) s = (int32_t)j;
    if (s < 0) return PP_OK;
    const uint32_t su = (uint32_t)s, o = 1u - su, G = t->grid_size[o];
    const uint32_t nx = t->density[0], ny = t->density[1];
    /* extent of the image of the probe grid along s at each grid line of o: the probe
     * grid edges crossing that line (the cell images' boundaries are such edges) */
    for (uint32_t i = 0; i < G; ++i) {
        double v = warp_inv(t, o, (double)i / (double)(G - 1));
        double lo = INFINITY, hi = -INFINITY;
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t x = 0; x < nx; ++x) {
                size_t k = (size_t)y * nx + x;
                size_t nb[2] = {x + 1 < nx ? k + 1 : SIZE_MAX, y + 1 < ny ? k + nx : SIZE_MAX};
                double ak = coord_un(t, o, k), sk = coord_un(t, su, k);
                if (ak == v) {
                    lo = fmin(lo, sk);
                    hi = fmax(hi, sk);
                }
                for (int e = 0; e < 2; ++e) {
                    if (nb[e] == SIZE_MAX) continue;
                    double an = coord_un(t, o, nb[e]), sn = coord_un(t, su, nb[e]);
                    if ((ak < v && an > v) || (ak > v && an < v)) {
                        double f = (v - ak) / (an - ak), x_s = sk + f * (sn - sk);
                        lo = fmin(lo, x_s);
                        hi = fmax(hi, x_s);
                    }
                }
            }
        if (!(lo <= hi)) {
            lo = 0.0;
            hi = 1.0;
        }
        out_shear_or_null[2 * i] = (float)lo;
        out_shear_or_null[2 * i + 1] = (float)hi;
    }
    t->shear_axis = s;
    t->shear = out_shear_or_null;
    /* the warp of s follows the probes' distribution in sheared coordinates */
    warp_axis(t, su, knots, coord_sheared, out_warp + (size_t)su * knots);
    return PP_OK;
}


pp_result pp_lookup_resample(const pp_lookup_table *t, size_t first, size_t count, float *out) {
    if (!t || !out || !dim_or_zero(t->dim) || !t->probe_count || !t->probe_p || !t->probe_u)
        return PP_ERR_INVALID_ARGUMENT;
    size_t cells = pp_lookup_grid_cell_count(t);
    if (!cells || first > cells || count > cells - first) return PP_ERR_INVALID_ARGUMENT;
    for (uint32_t j = 0; j < t->dim; ++j)
        if (t->grid_size[j] < 2) return PP_ERR_INVALID_ARGUMENT;
    for (size_t c = first; c < first + count; ++c) {
        double qn[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0};
        grid_sample_un(t, c, qn);
        float *o = out + (c - first) * t->dim;
        (void)pp_lookup_idw_normalized(t, qn, o);
        for (uint32_t j = 0; j < t->dim; ++j) o[j] = pp_clampf(o[j], 0.0f, 1.0f);
    }
    return PP_OK;
}

/* ---- binned resampling ---------------------------------------------------------- */

typedef struct bins {
    uint32_t dim, B;          /* B bins per axis */
    uint32_t *start;          /* [B^dim + 1] */
    uint32_t *order;          /* [probe_count] probe indices, grouped by bin */
    double *pn;               /* [probe_count * dim] normalised probe coordinates, bin order */
} bins;

static uint32_t bins_per_axis(const pp_lookup_table *t) {
    double b = pow((double)t->probe_count, 1.0 / (double)t->dim);
    uint32_t B = (uint32_t)(b + 0.5);
    if (B < 1) B = 1;
    uint32_t cap = t->dim == 1 ? 4096u : (t->dim == 2 ? 128u : 32u);
    return B > cap ? cap : B;
}

static size_t bins_cells(uint32_t dim, uint32_t B) {
    size_t n = 1;
    for (uint32_t j = 0; j < dim; ++j) n *= B;
    return n;
}

size_t pp_lookup_resample_scratch_size(const pp_lookup_table *t) {
    if (!t || !dim_or_zero(t->dim) || !t->probe_count) return 0;
    uint32_t B = bins_per_axis(t);
    size_t cells = bins_cells(t->dim, B);
    return 16u + sizeof(uint32_t) * (cells + 1) + sizeof(uint32_t) * t->probe_count + 8u +
           sizeof(double) * (size_t)t->probe_count * t->dim + 8u;
}

static uint32_t bin_coord(double x, uint32_t B) {
    double b = x * (double)B;
    if (!(b > 0.0)) return 0;
    if (b >= (double)(B - 1)) return B - 1;
    return (uint32_t)b;
}

static void bins_build(const pp_lookup_table *t, void *scratch, bins *bn) {
    const uint32_t dim = t->dim, B = bins_per_axis(t), n = t->probe_count;
    const size_t cells = bins_cells(dim, B);
    uintptr_t p = ((uintptr_t)scratch + 7u) & ~(uintptr_t)7u;
    bn->pn = (double *)p;
    p += sizeof(double) * (size_t)n * dim;
    bn->start = (uint32_t *)p;
    p += sizeof(uint32_t) * (cells + 1);
    bn->order = (uint32_t *)p;
    bn->dim = dim;
    bn->B = B;
    memset(bn->start, 0, sizeof(uint32_t) * (cells + 1));
    double sc[PP_LOOKUP_MAX_DIM];
    for (uint32_t j = 0; j < dim; ++j) sc[j] = pp_lookup_axis_scale(t, j);
    /* counting sort of probes by bin (stable: probe order within a bin) */
    for (uint32_t k = 0; k < n; ++k) {
        size_t c = 0, s = 1;
        for (uint32_t j = 0; j < dim; ++j) {
            double x = ((double)t->probe_u[(size_t)k * dim + j] - (double)t->u_min[j]) * sc[j];
            c += bin_coord(x, B) * s;
            s *= B;
        }
        ++bn->start[c + 1];
    }
    for (size_t c = 0; c < cells; ++c) bn->start[c + 1] += bn->start[c];
    for (uint32_t k = 0; k < n; ++k) {
        size_t c = 0, s = 1;
        double x[PP_LOOKUP_MAX_DIM];
        for (uint32_t j = 0; j < dim; ++j) {
            x[j] = ((double)t->probe_u[(size_t)k * dim + j] - (double)t->u_min[j]) * sc[j];
            c += bin_coord(x[j], B) * s;
            s *= B;
        }
        /* place using the running start (restored below) */
        uint32_t slot = bn->start[c]++;
        bn->order[slot] = k;
        for (uint32_t j = 0; j < dim; ++j) bn->pn[(size_t)slot * dim + j] = x[j];
    }
    for (size_t c = cells; c > 0; --c) bn->start[c] = bn->start[c - 1];
    bn->start[0] = 0;
}

/* Visits the bins of the box [lo, hi] (bin coordinates, inclusive) calling fn per probe. */
typedef struct bin_query {
    const bins *bn;
    const double *q;
    double d2min;
    uint32_t kmin;           /* probe index of the nearest (lowest index on exact ties at 0) */
    size_t smin;             /* its slot */
} bin_query;

static void visit_nearest(bin_query *bq, const uint32_t *lo, const uint32_t *hi, uint32_t ring,
                          const uint32_t *center) {
    const bins *bn = bq->bn;
    const uint32_t dim = bn->dim, B = bn->B;
    uint32_t idx[PP_LOOKUP_MAX_DIM];
    for (uint32_t j = 0; j < dim; ++j) idx[j] = lo[j];
    for (;;) {
        uint32_t cheb = 0;
        size_t c = 0, s = 1;
        for (uint32_t j = 0; j < dim; ++j) {
            uint32_t d = idx[j] > center[j] ? idx[j] - center[j] : center[j] - idx[j];
            if (d > cheb) cheb = d;
            c += idx[j] * s;
            s *= B;
        }
        if (cheb == ring) {
            for (uint32_t sl = bn->start[c]; sl < bn->start[c + 1]; ++sl) {
                double d2 = 0.0;
                for (uint32_t j = 0; j < dim; ++j) {
                    double d = bn->pn[(size_t)sl * dim + j] - bq->q[j];
                    d2 += d * d;
                }
                uint32_t k = bn->order[sl];
                if (d2 < bq->d2min || (d2 == bq->d2min && k < bq->kmin)) {
                    bq->d2min = d2;
                    bq->kmin = k;
                    bq->smin = sl;
                }
            }
        }
        uint32_t j = 0;
        while (j < dim && idx[j] == hi[j]) {
            idx[j] = lo[j];
            ++j;
        }
        if (j == dim) break;
        ++idx[j];
    }
}

static void binned_eval(const pp_lookup_table *t, const bins *bn, const double *q, float *out) {
    const uint32_t dim = bn->dim, B = bn->B;
    uint32_t center[PP_LOOKUP_MAX_DIM], lo[PP_LOOKUP_MAX_DIM], hi[PP_LOOKUP_MAX_DIM];
    for (uint32_t j = 0; j < dim; ++j) center[j] = bin_coord(q[j], B);
    bin_query bq = {bn, q, INFINITY, UINT32_MAX, 0};
    const double bw = 1.0 / (double)B;
    for (uint32_t ring = 0; ring <= B; ++ring) {
        for (uint32_t j = 0; j < dim; ++j) {
            lo[j] = center[j] >= ring ? center[j] - ring : 0;
            hi[j] = center[j] + ring < B ? center[j] + ring : B - 1;
        }
        visit_nearest(&bq, lo, hi, ring, center);
        /* unvisited bins are at least ring * bw away (q lies inside its own bin; probes
         * outside [0,1] sit in the edge bins, which only makes them farther) */
        double reach = (double)ring * bw;
        if (bq.kmin != UINT32_MAX && reach * reach >= bq.d2min) break;
    }
    if (bq.kmin == UINT32_MAX) return; /* no probes: cannot happen for a valid table */
    if (bq.d2min == 0.0) {
        for (uint32_t j = 0; j < dim; ++j) out[j] = t->probe_p[(size_t)bq.kmin * dim + j];
        return;
    }
    const double half_q = 0.5 * (double)t->power;
    const bool q7 = t->power == 7.0f;
    const double r_cut = pow(PP_LOOKUP_RESAMPLE_CUTOFF, 1.0 / half_q);
    const double R2 = bq.d2min / r_cut, R = sqrt(R2);
    for (uint32_t j = 0; j < dim; ++j) {
        lo[j] = bin_coord(q[j] - R, B);
        hi[j] = bin_coord(q[j] + R, B);
    }
    double sum_w = 0.0, acc[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0};
    uint32_t idx[PP_LOOKUP_MAX_DIM];
    for (uint32_t j = 0; j < dim; ++j) idx[j] = lo[j];
    for (;;) {
        size_t c = 0, s = 1;
        for (uint32_t j = 0; j < dim; ++j) {
            c += idx[j] * s;
            s *= B;
        }
        for (uint32_t sl = bn->start[c]; sl < bn->start[c + 1]; ++sl) {
            double d2 = 0.0;
            for (uint32_t j = 0; j < dim; ++j) {
                double d = bn->pn[(size_t)sl * dim + j] - q[j];
                d2 += d * d;
            }
            if (d2 > R2) continue;
            double w = pp_lookup_relative_weight(bq.d2min / d2, half_q, q7);
            sum_w += w;
            double val[PP_LOOKUP_MAX_DIM];
            pp_lookup_nodal_value(t, bn->order[sl], bn->pn + (size_t)sl * dim, q, val);
            for (uint32_t j = 0; j < dim; ++j) acc[j] += w * val[j];
        }
        uint32_t j = 0;
        while (j < dim && idx[j] == hi[j]) {
            idx[j] = lo[j];
            ++j;
        }
        if (j == dim) break;
        ++idx[j];
    }
    for (uint32_t j = 0; j < dim; ++j) out[j] = (float)(acc[j] / sum_w);
}

pp_result pp_lookup_resample_binned(const pp_lookup_table *t, size_t first, size_t count, float *out,
                                    void *scratch, size_t scratch_size) {
    if (!t || !out || !scratch || !dim_or_zero(t->dim) || !t->probe_count || !t->probe_p || !t->probe_u ||
        scratch_size < pp_lookup_resample_scratch_size(t))
        return PP_ERR_INVALID_ARGUMENT;
    size_t cells = pp_lookup_grid_cell_count(t);
    if (!cells || first > cells || count > cells - first) return PP_ERR_INVALID_ARGUMENT;
    for (uint32_t j = 0; j < t->dim; ++j)
        if (t->grid_size[j] < 2) return PP_ERR_INVALID_ARGUMENT;
    if (!isfinite(t->power) || !(t->power > 0.0f)) return PP_ERR_INVALID_ARGUMENT;
    bins bn;
    bins_build(t, scratch, &bn);
    for (size_t c = first; c < first + count; ++c) {
        double qn[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0};
        grid_sample_un(t, c, qn);
        float *o = out + (c - first) * t->dim;
        binned_eval(t, &bn, qn, o);
        for (uint32_t j = 0; j < t->dim; ++j) o[j] = pp_clampf(o[j], 0.0f, 1.0f);
    }
    return PP_OK;
}


typedef struct wcur {
    uint8_t *p;    /* NULL: size only */
    size_t used;
} wcur;

static void w_u32(wcur *w, uint32_t v) {
    if (w->p) pp_wr_u32le(w->p + w->used, v);
    w->used += 4;
}
static void w_f32(wcur *w, float f) {
    uint32_t v;
    memcpy(&v, &f, 4);
    w_u32(w, v);
}
static void w_f32s(wcur *w, const float *f, size_t n) {
    for (size_t i = 0; i < n; ++i) w_f32(w, f[i]);
}

uint16_t pp_lookup_grid_quant(float p) {
    const float c = pp_clampf(p, 0.0f, 1.0f);
    return (uint16_t)lrintf(c * 65535.0f);
}

void pp_lookup_grid_quantize(const pp_lookup_table *t, float *grid) {
    const size_t cells = pp_lookup_grid_cell_count(t);
    for (size_t c = 0; c < cells; ++c)
        for (uint32_t j = 0; j < t->dim; ++j)
            if (t->axes[j].kind != PP_LOOKUP_AXIS_LINEAR)
                grid[c * t->dim + j] = pp_lookup_grid_dequant(pp_lookup_grid_quant(grid[c * t->dim + j]));
}

/* Words of the grid: f32 one per value; u16 two per word, the last one zero-padded. */
static size_t grid_words(const pp_lookup_table *t, size_t cells) {
    size_t values = cells * pp_lookup_grid_stored_axes(t);
    return t->grid_encoding == PP_LOOKUP_GRID_U16 ? (values + 1u) / 2u : values;
}

static size_t table_bytes(const pp_lookup_table *t) {
    size_t cells = pp_lookup_has_grid(t) ? pp_lookup_grid_cell_count(t) : 0;
    size_t warp = (cells && t->warp) ? (size_t)t->warp_knots * t->dim : 0;
    size_t shear = (cells && pp_lookup_has_shear(t)) ? 2u * (size_t)t->grid_size[1 - t->shear_axis] : 0;
    return 4u * (PP_LOOKUP_TABLE_HEADER_WORDS + 2u * (size_t)t->probe_count * t->dim + grid_words(t, cells) + warp +
                 shear);
}

/* The 16-bit grid: the measured axes of each sample in order, from the float grid of a built
 * table or the 16-bit one of a parsed table. */
static void write_grid_u16(wcur *w, const pp_lookup_table *t, size_t cells) {
    const size_t stored = pp_lookup_grid_stored_axes(t), values = cells * stored;
    uint32_t pending = 0;
    for (size_t v = 0; v < values; ++v) {
        uint16_t q;
        if (t->grid_p) {
            size_t c = v / stored, m = v % stored, j = 0;
            for (uint32_t a = 0, seen = 0; a < t->dim; ++a)
                if (t->axes[a].kind != PP_LOOKUP_AXIS_LINEAR && seen++ == m) j = a;
            q = pp_lookup_grid_quant(t->grid_p[c * t->dim + j]);
        } else {
            q = t->grid_q[v];
        }
        if (v & 1u) w_u32(w, pending | ((uint32_t)q << 16));
        else pending = q;
    }
    if (values & 1u) w_u32(w, pending);
}

static void write_table(wcur *w, const pp_lookup_table *t) {
    size_t cells = pp_lookup_has_grid(t) ? pp_lookup_grid_cell_count(t) : 0;
    w_u32(w, (uint32_t)table_bytes(t));
    w_u32(w, t->blendspace);
    w_u32(w, t->dim);
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) {
        bool used = j < t->dim;
        w_u32(w, used ? t->axes[j].kind : 0u);
        w_f32(w, used ? t->axes[j].a : 0.0f);
        w_f32(w, used ? t->axes[j].b : 0.0f);
    }
    w_f32(w, t->power);
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) w_u32(w, j < t->dim ? t->density[j] : 1u);
    w_u32(w, t->probe_count);
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) w_f32(w, j < t->dim ? t->u_min[j] : 0.0f);
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) w_f32(w, j < t->dim ? t->u_max[j] : 0.0f);
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) w_u32(w, (j < t->dim && cells) ? t->grid_size[j] : 0u);
    uint32_t knots = (cells && t->warp) ? t->warp_knots : 0u;
    bool sh = cells && pp_lookup_has_shear(t);
    w_u32(w, knots);
    w_u32(w, sh ? (uint32_t)t->shear_axis : 0xFFFFFFFFu);
    w_u32(w, t->nodal);
    w_u32(w, t->sync);
    w_u32(w, t->grid_encoding);
    w_f32s(w, t->probe_p, (size_t)t->probe_count * t->dim);
    w_f32s(w, t->probe_u, (size_t)t->probe_count * t->dim);
    if (cells && t->grid_encoding == PP_LOOKUP_GRID_U16) write_grid_u16(w, t, cells);
    else if (cells) w_f32s(w, t->grid_p, cells * t->dim);
    if (knots) w_f32s(w, t->warp, (size_t)knots * t->dim);
    if (sh) w_f32s(w, t->shear, 2u * (size_t)t->grid_size[1 - t->shear_axis]);
}

pp_result pp_lookup_encode(const pp_lookup_table *tables, uint32_t count, void *out_or_null,
                           size_t capacity, size_t *out_size, pp_diag *diag) {
    if (!out_size || (count && !tables))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "lookup encode: NULL argument");
    if (count > PP_LOOKUP_MAX_TABLES)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "lookup encode: %u tables, at most %u", count,
                           PP_LOOKUP_MAX_TABLES);
    size_t total = 4u * PP_LOOKUP_SECTION_HEADER_WORDS;
    for (uint32_t i = 0; i < count; ++i) {
        pp_result r = pp_lookup_validate(&tables[i], diag);
        if (r != PP_OK) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "lookup encode: %s",
                                           diag ? diag->message : "invalid table");
        total += table_bytes(&tables[i]);
    }
    *out_size = total;
    if (!out_or_null) return PP_OK;
    if (capacity < total)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "lookup encode: buffer of %zu bytes, need %zu",
                           capacity, total);
    wcur w = {(uint8_t *)out_or_null, 0};
    w_u32(&w, PP_LOOKUP_SECTION_VERSION);
    w_u32(&w, count);
    w_u32(&w, 0u);
    w_u32(&w, 0u);
    for (uint32_t i = 0; i < count; ++i) write_table(&w, &tables[i]);
    return PP_OK;
}

static size_t border_bytes(const pp_lookup_border *b) {
    return 4u * (PP_LOOKUP_BORDER_HEADER_WORDS + (size_t)b->vertex_count * b->dim +
                 (b->dim == 3 ? (size_t)b->triangle_count * 3u : 0u));
}

pp_result pp_lookup_border_encode(const pp_lookup_border *borders, uint32_t count, void *out_or_null,
                                  size_t capacity, size_t *out_size, pp_diag *diag) {
    if (!out_size || (count && !borders))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "border encode: NULL argument");
    if (count > PP_LOOKUP_MAX_TABLES)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "border encode: %u borders, at most %u", count,
                           PP_LOOKUP_MAX_TABLES);
    size_t total = 4u * PP_LOOKUP_SECTION_HEADER_WORDS;
    for (uint32_t i = 0; i < count; ++i) {
        pp_result r = pp_lookup_border_validate(&borders[i], diag);
        if (r != PP_OK) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "border encode: %s",
                                           diag ? diag->message : "invalid border");
        total += border_bytes(&borders[i]);
    }
    *out_size = total;
    if (!out_or_null) return PP_OK;
    if (capacity < total)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "border encode: buffer of %zu bytes, need %zu",
                           capacity, total);
    wcur w = {(uint8_t *)out_or_null, 0};
    w_u32(&w, PP_BORDER_SECTION_VERSION);
    w_u32(&w, count);
    w_u32(&w, 0u);
    w_u32(&w, 0u);
    for (uint32_t i = 0; i < count; ++i) {
        const pp_lookup_border *b = &borders[i];
        w_u32(&w, (uint32_t)border_bytes(b));
        w_u32(&w, b->blendspace);
        w_u32(&w, b->dim);
        w_u32(&w, b->kind);
        w_u32(&w, (uint32_t)b->speed_axis);
        for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) w_f32(&w, j < b->dim ? b->u_min[j] : 0.0f);
        for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) w_f32(&w, j < b->dim ? b->u_max[j] : 0.0f);
        w_u32(&w, b->vertex_count);
        w_u32(&w, b->dim == 3 ? b->triangle_count : 0u);
        w_f32s(&w, b->vertices, (size_t)b->vertex_count * b->dim);
        if (b->dim == 3)
            for (size_t k = 0; k < (size_t)b->triangle_count * 3; ++k) w_u32(&w, b->triangles[k]);
    }
    return PP_OK;
}

