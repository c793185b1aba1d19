/* pp_lookup.c: what the runtime runs of the lookup tables: validation, IDW and dense-grid
 * queries, borders, the zero-copy parse of the LOOK and BORD sections, and the few
 * evaluation primitives the table builder shares (bake/pp_lookup_build.c builds, resamples
 * and encodes tables; the runtime never calls it). */
#include "pp_lookup.h"
#include "pp_math.h"
#include "pp_pose.h"

#include <math.h>
#include <string.h>

/* p values in grids may exceed [0,1] by float rounding of the convex combination. */
#define P_SLACK 1e-4f
/* Distances below this (normalised units) count as "on the border". */
#define BORDER_EPS 1e-6
/* Relative weights below this are dropped (their sum stays far below float precision). */
#define WEIGHT_CUTOFF 1e-12

static uint32_t dim_or_zero(uint32_t dim) { return (dim >= 1 && dim <= PP_LOOKUP_MAX_DIM) ? dim : 0; }

static double axis_scale(const float *u_min, const float *u_max, uint32_t j) {
    double r = (double)u_max[j] - (double)u_min[j];
    return r > 0.0 ? 1.0 / r : 1.0;
}

static bool all_finite(const float *v, size_t n) {
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(v[i])) return false;
    return true;
}

/* ---------------------------------------------------------------------------------- */
/* validation                                                                          */

static pp_result check_range(const float *u_min, const float *u_max, uint32_t dim, const char *what,
                             uint32_t index, pp_diag *diag) {
    for (uint32_t j = 0; j < dim; ++j) {
        if (!isfinite(u_min[j]) || !isfinite(u_max[j]) || u_min[j] > u_max[j])
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "%s %u: axis %u: u range [%g, %g] is not a finite interval", what,
                               index, j, (double)u_min[j], (double)u_max[j]);
    }
    return PP_OK;
}

uint32_t pp_lookup_grid_stored_axes(const pp_lookup_table *t) {
    uint32_t dim = dim_or_zero(t->dim);
    if (t->grid_encoding != PP_LOOKUP_GRID_U16) return dim;
    uint32_t n = 0;
    for (uint32_t j = 0; j < dim; ++j) n += t->axes[j].kind != PP_LOOKUP_AXIS_LINEAR;
    return n;
}

bool pp_lookup_has_grid(const pp_lookup_table *t) {
    return t && (t->grid_p || (t->grid_encoding == PP_LOOKUP_GRID_U16 && t->grid_q)) &&
           pp_lookup_grid_cell_count(t) != 0;
}

size_t pp_lookup_grid_cell_count(const pp_lookup_table *t) {
    uint32_t dim = dim_or_zero(t->dim);
    if (!dim) return 0;
    size_t n = 1;
    for (uint32_t j = 0; j < dim; ++j) {
        if (t->grid_size[j] == 0) return 0;
        if (!pp_size_mul(n, t->grid_size[j], &n)) return 0;
    }
    return n;
}

pp_result pp_lookup_validate(const pp_lookup_table *t, pp_diag *diag) {
    uint32_t b = t->blendspace;
    uint32_t dim = dim_or_zero(t->dim);
    if (!dim)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "lookup table of blend space %u: dimension %u, expected 1..3", b, t->dim);
    for (uint32_t j = 0; j < dim; ++j) {
        const pp_lookup_axis *ax = &t->axes[j];
        if (ax->kind >= PP_LOOKUP_AXIS_KIND_COUNT_)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "lookup table of blend space %u: axis %u has unknown kind %u", b, j,
                               ax->kind);
        if (ax->kind == PP_LOOKUP_AXIS_LINEAR &&
            (!isfinite(ax->a) || !isfinite(ax->b) || ax->a == ax->b))
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "lookup table of blend space %u: linear axis %u has range [%g, %g] "
                               "(need finite a != b)",
                               b, j, (double)ax->a, (double)ax->b);
    }
    if (!isfinite(t->power) || t->power <= 0.0f || t->power > 64.0f)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "lookup table of blend space %u: IDW power %g, expected 0 < q <= 64", b,
                           (double)t->power);
    if (t->nodal >= PP_LOOKUP_NODAL_COUNT_)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "lookup table of blend space %u: nodal kind %u, expected 0 (constant) or 1 (linear)", b,
                           t->nodal);
    if (t->grid_encoding >= PP_LOOKUP_GRID_ENCODING_COUNT_)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "lookup table of blend space %u: dense grid encoding %u, expected 0 (f32) or 1 (u16)", b,
                           t->grid_encoding);
    if (t->sync >= PP_SYNC_MODE_COUNT_)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "lookup table of blend space %u: sync mode %u, expected 0 (phase) or 1 (contacts)", b,
                           t->sync);
    size_t probes = 1;
    for (uint32_t j = 0; j < dim; ++j) {
        if (t->density[j] < 2 || t->density[j] > PP_LOOKUP_MAX_DENSITY)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "lookup table of blend space %u: axis %u has %u probes, expected 2..%u",
                               b, j, t->density[j], PP_LOOKUP_MAX_DENSITY);
        probes *= t->density[j];
    }
    if (probes > PP_LOOKUP_MAX_PROBES || probes != t->probe_count)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "lookup table of blend space %u: probe count %u does not match the grid "
                           "(%zu, at most %u)",
                           b, t->probe_count, probes, PP_LOOKUP_MAX_PROBES);
    if (!t->probe_p || !t->probe_u)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "lookup table of blend space %u: probe arrays missing", b);
    size_t n = probes * dim;
    for (size_t i = 0; i < n; ++i) {
        float p = t->probe_p[i];
        if (!isfinite(p) || p < 0.0f || p > 1.0f)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "lookup table of blend space %u: probe %zu: p = %g outside [0,1]", b,
                               i / dim, (double)p);
        if (!isfinite(t->probe_u[i]))
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "lookup table of blend space %u: probe %zu: u is not finite", b,
                               i / dim);
    }
    pp_result r = check_range(t->u_min, t->u_max, dim, "lookup table of blend space", b, diag);
    if (r != PP_OK) return r;
    bool any = false, none = true;
    for (uint32_t j = 0; j < dim; ++j) {
        if (t->grid_size[j]) none = false;
        else any = true;
    }
    if (!none) {
        if (any)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "lookup table of blend space %u: dense grid size is zero on some axes",
                               b);
        size_t cells = 1;
        for (uint32_t j = 0; j < dim; ++j) {
            if (t->grid_size[j] < 2 || t->grid_size[j] > PP_LOOKUP_MAX_GRID_CELLS)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "lookup table of blend space %u: dense grid axis %u has %u samples",
                                   b, j, t->grid_size[j]);
            cells *= t->grid_size[j];
            if (cells > PP_LOOKUP_MAX_GRID_CELLS)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "lookup table of blend space %u: dense grid exceeds %u samples", b,
                                   PP_LOOKUP_MAX_GRID_CELLS);
        }
        if (t->grid_encoding == PP_LOOKUP_GRID_U16 && pp_lookup_grid_stored_axes(t) == 0)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "lookup table of blend space %u: 16-bit dense grid without a measured axis", b);
        if (!t->grid_p && !(t->grid_encoding == PP_LOOKUP_GRID_U16 && t->grid_q))
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "lookup table of blend space %u: dense grid array missing", b);
        /* 16-bit samples are in [0,1] by construction; float samples are checked */
        size_t gn = t->grid_p ? cells * dim : 0;
        for (size_t i = 0; i < gn; ++i) {
            float p = t->grid_p[i];
            if (!isfinite(p) || p < -P_SLACK || p > 1.0f + P_SLACK)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "lookup table of blend space %u: dense grid sample %zu: p = %g "
                                   "outside [0,1]",
                                   b, i / dim, (double)p);
        }
    }
    if (t->shear) {
        if (none || dim != 2 || t->shear_axis < 0 || t->shear_axis > 1)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "lookup table of blend space %u: grid shear on axis %d invalid (needs a 2D dense grid)",
                               b, (int)t->shear_axis);
        uint32_t go = t->grid_size[1 - t->shear_axis];
        for (uint32_t i = 0; i < go; ++i) {
            float lo = t->shear[2 * i], hi = t->shear[2 * i + 1];
            if (!isfinite(lo) || !isfinite(hi) || lo > hi || lo < -P_SLACK || hi > 1.0f + P_SLACK)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "lookup table of blend space %u: grid shear line %u: extent [%g, %g] invalid", b,
                                   i, (double)lo, (double)hi);
        }
    }
    if (t->warp_knots) {
        uint32_t K = t->warp_knots;
        if (none || K < 2 || K > PP_LOOKUP_MAX_WARP_KNOTS || !t->warp)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "lookup table of blend space %u: grid warp of %u knots invalid%s", b, K,
                               none ? " (no dense grid)" : "");
        for (uint32_t j = 0; j < dim; ++j) {
            const float *w = t->warp + (size_t)j * K;
            if (w[0] != 0.0f || w[K - 1] != 1.0f)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "lookup table of blend space %u: grid warp of axis %u must run 0..1", b, j);
            for (uint32_t i = 1; i < K; ++i)
                if (!isfinite(w[i]) || !(w[i] > w[i - 1]))
                    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                       "lookup table of blend space %u: grid warp of axis %u not increasing at "
                                       "knot %u",
                                       b, j, i);
        }
    }
    return PP_OK;
}

pp_result pp_lookup_border_validate(const pp_lookup_border *bd, pp_diag *diag) {
    uint32_t b = bd->blendspace;
    uint32_t dim = dim_or_zero(bd->dim);
    if (!dim)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "border of blend space %u: dimension %u, expected 1..3", b, bd->dim);
    if (bd->kind >= PP_BORDER_KIND_COUNT_)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "border of blend space %u: unknown kind %u", b, bd->kind);
    if (bd->speed_axis < -1 || bd->speed_axis >= (int32_t)dim)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "border of blend space %u: speed axis %d out of range", b,
                           (int)bd->speed_axis);
    pp_result r = check_range(bd->u_min, bd->u_max, dim, "border of blend space", b, diag);
    if (r != PP_OK) return r;
    uint32_t need = dim == 1 ? 2u : (dim == 2 ? 3u : 4u);
    if (bd->vertex_count < need || bd->vertex_count > PP_LOOKUP_MAX_BORDER_VERTICES ||
        (dim == 1 && bd->vertex_count != 2))
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "border of blend space %u: %u vertices, a %uD border needs %s%u", b,
                           bd->vertex_count, dim, dim == 1 ? "" : "at least ", need);
    if (!bd->vertices || !all_finite(bd->vertices, (size_t)bd->vertex_count * dim))
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "border of blend space %u: vertices missing or not finite", b);
    if (dim == 1 && bd->vertices[0] > bd->vertices[1])
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "border of blend space %u: interval [%g, %g] reversed", b,
                           (double)bd->vertices[0], (double)bd->vertices[1]);
    if (dim == 3) {
        if (bd->triangle_count < 4 || bd->triangle_count > 2u * PP_LOOKUP_MAX_BORDER_VERTICES ||
            !bd->triangles)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "border of blend space %u: %u triangles, a closed mesh needs >= 4", b,
                               bd->triangle_count);
        for (size_t i = 0; i < (size_t)bd->triangle_count * 3; ++i)
            if (bd->triangles[i] >= bd->vertex_count)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "border of blend space %u: triangle %zu uses vertex %u of %u", b,
                                   i / 3, bd->triangles[i], bd->vertex_count);
    } else if (bd->triangle_count != 0) {
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "border of blend space %u: triangles given for a %uD border", b, dim);
    }
    return PP_OK;
}

/* ---------------------------------------------------------------------------------- */
/* building                                                                            */

/* Grid coordinate (0..1) of normalised u (0..1) along axis j, and its inverse. */
static double warp_fwd(const pp_lookup_table *t, uint32_t j, double un) {
    if (!t->warp_knots || !t->warp) return un;
    const uint32_t K = t->warp_knots;
    const float *w = t->warp + (size_t)j * K;
    double x = un * (double)(K - 1);
    size_t k = (size_t)x;
    if (k > K - 2) k = K - 2;
    double f = x - (double)k;
    return (double)w[k] + f * ((double)w[k + 1] - (double)w[k]);
}

static bool sheared(const pp_lookup_table *t) {
    return t->shear && t->dim == 2 && (t->shear_axis == 0 || t->shear_axis == 1);
}

bool pp_lookup_has_shear(const pp_lookup_table *t) { return t && sheared(t); }

/* Feasible extent [lo, hi] of the shear axis at continuous grid position pos of the other axis. */
static void shear_at(const pp_lookup_table *t, double pos, double *lo, double *hi) {
    const uint32_t o = 1u - (uint32_t)t->shear_axis, G = t->grid_size[o];
    if (!(pos > 0.0)) pos = 0.0;
    if (pos > (double)(G - 1)) pos = (double)(G - 1);
    size_t i0 = (size_t)pos;
    if (i0 > G - 2) i0 = G - 2;
    double f = pos - (double)i0;
    *lo = (double)t->shear[2 * i0] + f * ((double)t->shear[2 * i0 + 2] - (double)t->shear[2 * i0]);
    *hi = (double)t->shear[2 * i0 + 1] + f * ((double)t->shear[2 * i0 + 3] - (double)t->shear[2 * i0 + 1]);
}

static double shear_rel(double un, double lo, double hi) {
    double span = hi - lo;
    double r = span > 1e-9 ? (un - lo) / span : 0.0;
    return r < 0.0 ? 0.0 : (r > 1.0 ? 1.0 : r);
}

double pp_lookup_axis_scale(const pp_lookup_table *t, uint32_t axis) { return axis_scale(t->u_min, t->u_max, axis); }

double pp_lookup_warp_coord(const pp_lookup_table *t, uint32_t axis, double un) { return warp_fwd(t, axis, un); }

double pp_lookup_shear_coord(const pp_lookup_table *t, double pos_other, double un) {
    double lo, hi;
    shear_at(t, pos_other, &lo, &hi);
    return shear_rel(un, lo, hi);
}

/* Continuous grid position (0..G-1 per axis) of a normalised u, clamped into the grid. */
static void grid_pos_of(const pp_lookup_table *t, const double *un_in, double *pos) {
    double un[PP_LOOKUP_MAX_DIM];
    for (uint32_t j = 0; j < t->dim; ++j) un[j] = !(un_in[j] > 0.0) ? 0.0 : (un_in[j] > 1.0 ? 1.0 : un_in[j]);
    if (sheared(t)) {
        const uint32_t s = (uint32_t)t->shear_axis, o = 1u - s;
        pos[o] = warp_fwd(t, o, un[o]) * (double)(t->grid_size[o] - 1);
        double lo, hi;
        shear_at(t, pos[o], &lo, &hi);
        pos[s] = warp_fwd(t, s, shear_rel(un_in[s], lo, hi)) * (double)(t->grid_size[s] - 1);
        return;
    }
    for (uint32_t j = 0; j < t->dim; ++j) pos[j] = warp_fwd(t, j, un[j]) * (double)(t->grid_size[j] - 1);
}

/* ---------------------------------------------------------------------------------- */
/* IDW                                                                                 */

/* Linear nodal functions (pp_lookup.h, Nodal functions): G = (d un / d p)^-1 at probe k,
 * row-major, G[a * dim + j] = d p_a / d un_j, from finite differences over the probe
 * grid. Returns false (G unusable: constant nodal value) where the map is singular. */
static bool probe_gradient(const pp_lookup_table *t, uint32_t k, double *G) {
    const uint32_t dim = t->dim;
    uint32_t idx[PP_LOOKUP_MAX_DIM] = {0, 0, 0};
    size_t stride[PP_LOOKUP_MAX_DIM] = {1, 1, 1};
    uint32_t rest = k;
    for (uint32_t a = 0; a < dim; ++a) {
        if (t->density[a] < 2) return false;
        idx[a] = rest % t->density[a];
        rest /= t->density[a];
        if (a > 0) stride[a] = stride[a - 1] * t->density[a - 1];
    }
    double J[9] = {0}, colnorm[PP_LOOKUP_MAX_DIM] = {0, 0, 0};
    for (uint32_t a = 0; a < dim; ++a) {
        size_t lo = idx[a] > 0 ? k - stride[a] : k;
        size_t hi = idx[a] + 1 < t->density[a] ? k + stride[a] : k;
        double dp = (double)t->probe_p[hi * dim + a] - (double)t->probe_p[lo * dim + a];
        if (!(dp > 0.0)) return false;
        for (uint32_t j = 0; j < dim; ++j) {
            double du = ((double)t->probe_u[hi * dim + j] - (double)t->probe_u[lo * dim + j]) *
                        axis_scale(t->u_min, t->u_max, j);
            J[j * dim + a] = du / dp;
            colnorm[a] += J[j * dim + a] * J[j * dim + a];
        }
        colnorm[a] = sqrt(colnorm[a]);
        if (!(colnorm[a] > 1e-9) || !isfinite(colnorm[a])) return false;
    }
    double scale = 1.0;
    for (uint32_t a = 0; a < dim; ++a) scale *= colnorm[a];
    if (dim == 1) {
        G[0] = 1.0 / J[0];
        return isfinite(G[0]);
    }
    if (dim == 2) {
        double det = J[0] * J[3] - J[1] * J[2];
        if (!(fabs(det) > 1e-6 * scale)) return false;
        G[0] = J[3] / det;
        G[1] = -J[1] / det;
        G[2] = -J[2] / det;
        G[3] = J[0] / det;
        return true;
    }
    /* 3x3 by cofactors */
    double c00 = J[4] * J[8] - J[5] * J[7], c01 = J[5] * J[6] - J[3] * J[8], c02 = J[3] * J[7] - J[4] * J[6];
    double det = J[0] * c00 + J[1] * c01 + J[2] * c02;
    if (!(fabs(det) > 1e-6 * scale)) return false;
    double inv = 1.0 / det;
    G[0] = c00 * inv;
    G[1] = (J[2] * J[7] - J[1] * J[8]) * inv;
    G[2] = (J[1] * J[5] - J[2] * J[4]) * inv;
    G[3] = c01 * inv;
    G[4] = (J[0] * J[8] - J[2] * J[6]) * inv;
    G[5] = (J[2] * J[3] - J[0] * J[5]) * inv;
    G[6] = c02 * inv;
    G[7] = (J[1] * J[6] - J[0] * J[7]) * inv;
    G[8] = (J[0] * J[4] - J[1] * J[3]) * inv;
    return true;
}

/* Probe k's nodal value at normalised query q (pk_un: the probe's normalised u). */
static void nodal_value(const pp_lookup_table *t, uint32_t k, const double *pk_un, const double *q, double *out) {
    const uint32_t dim = t->dim;
    for (uint32_t a = 0; a < dim; ++a) out[a] = (double)t->probe_p[(size_t)k * dim + a];
    double G[9];
    if (t->nodal != PP_LOOKUP_NODAL_LINEAR || !probe_gradient(t, k, G)) return;
    for (uint32_t a = 0; a < dim; ++a) {
        double d = 0.0;
        for (uint32_t j = 0; j < dim; ++j) d += G[a * dim + j] * (q[j] - pk_un[j]);
        const double cap = 2.0 / (double)(t->density[a] - 1);
        out[a] += d > cap ? cap : (d < -cap ? -cap : d);
    }
}

/* Relative weight (d2min / d2)^(q/2) with the common q = 7 done without pow. */
static double rel_weight(double r, double half_q, bool q7) {
    if (q7) return r * r * r * sqrt(r);
    return pow(r, half_q);
}

void pp_lookup_nodal_value(const pp_lookup_table *t, uint32_t k, const double *pk_un, const double *un,
                           double *out) {
    nodal_value(t, k, pk_un, un, out);
}

double pp_lookup_relative_weight(double r, double half_q, bool q7) { return rel_weight(r, half_q, q7); }

/* IDW in an already-normalised space. point(k, j) is read through the accessors below so
 * that tables (raw u + normalisation) and plain point arrays share the code. */
typedef struct idw_space {
    uint32_t dim, count;
    const float *points;       /* [count * dim] */
    double offset[PP_LOOKUP_MAX_DIM], scale[PP_LOOKUP_MAX_DIM];
    uint32_t value_dim;
    const float *values;       /* [count * value_dim] */
    double q;
    const pp_lookup_table *table;   /* linear nodal functions when set (value_dim == dim) */
} idw_space;

static double dist2(const idw_space *s, size_t k, const double *qn) {
    double d2 = 0.0;
    const float *pt = s->points + k * s->dim;
    for (uint32_t j = 0; j < s->dim; ++j) {
        double d = ((double)pt[j] - s->offset[j]) * s->scale[j] - qn[j];
        d2 += d * d;
    }
    return d2;
}

/* Returns true on an exact hit (out = that probe's values). */
static bool idw_eval(const idw_space *s, const double *qn, float *out) {
    double d2min = INFINITY;
    size_t kmin = 0;
    for (size_t k = 0; k < s->count; ++k) {
        double d2 = dist2(s, k, qn);
        if (d2 < d2min) {
            d2min = d2;
            kmin = k;
            if (d2 == 0.0) break; /* exact hit: the first such probe wins */
        }
    }
    if (d2min == 0.0 || !(d2min < INFINITY)) {
        for (uint32_t v = 0; v < s->value_dim; ++v) out[v] = s->values[kmin * s->value_dim + v];
        return d2min == 0.0;
    }
    const double half_q = 0.5 * s->q;
    const bool q7 = s->q == 7.0;
    /* (d2min/d2)^(q/2) < WEIGHT_CUTOFF  <=>  d2min/d2 < cutoff_r */
    const double cutoff_r = pow(WEIGHT_CUTOFF, 1.0 / half_q);
    double sum_w = 0.0, acc[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0};
    for (size_t k = 0; k < s->count; ++k) {
        double d2 = dist2(s, k, qn);
        double r = d2min / d2; /* in (0, 1] */
        if (r < cutoff_r) continue;
        double w = rel_weight(r, half_q, q7);
        sum_w += w;
        if (s->table) {
            double pk_un[PP_LOOKUP_MAX_DIM], val[PP_LOOKUP_MAX_DIM];
            for (uint32_t j = 0; j < s->dim; ++j)
                pk_un[j] = ((double)s->points[k * s->dim + j] - s->offset[j]) * s->scale[j];
            nodal_value(s->table, (uint32_t)k, pk_un, qn, val);
            for (uint32_t v = 0; v < s->value_dim; ++v) acc[v] += w * val[v];
            continue;
        }
        for (uint32_t v = 0; v < s->value_dim; ++v) acc[v] += w * (double)s->values[k * s->value_dim + v];
    }
    /* sum_w >= 1 (the nearest probe has weight 1) */
    for (uint32_t v = 0; v < s->value_dim; ++v) out[v] = (float)(acc[v] / sum_w);
    return false;
}

static void table_space(const pp_lookup_table *t, idw_space *s) {
    s->dim = t->dim;
    s->count = t->probe_count;
    s->points = t->probe_u;
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) {
        s->offset[j] = j < t->dim ? (double)t->u_min[j] : 0.0;
        s->scale[j] = j < t->dim ? axis_scale(t->u_min, t->u_max, j) : 1.0;
    }
    s->value_dim = t->dim;
    s->values = t->probe_p;
    s->q = (double)t->power;
    s->table = t->nodal == PP_LOOKUP_NODAL_LINEAR ? t : NULL;
}

bool pp_lookup_idw_normalized(const pp_lookup_table *t, const double *un, float *out_p) {
    idw_space s;
    table_space(t, &s);
    return idw_eval(&s, un, out_p);
}

static bool query_ok(const pp_lookup_table *t, const float *u) {
    if (!t || !u || !dim_or_zero(t->dim) || !t->probe_count || !t->probe_p || !t->probe_u) return false;
    for (uint32_t j = 0; j < t->dim; ++j)
        if (!isfinite(u[j])) return false;
    return isfinite(t->power) && t->power > 0.0f;
}

static void apply_linear_axes(const pp_lookup_table *t, const float *u, float *out_p) {
    for (uint32_t j = 0; j < t->dim; ++j)
        if (t->axes[j].kind == PP_LOOKUP_AXIS_LINEAR) out_p[j] = pp_lookup_axis_linear_p(&t->axes[j], u[j]);
}

void pp_lookup_normalize(const pp_lookup_table *t, const float *u, float *out_un) {
    for (uint32_t j = 0; j < t->dim && j < PP_LOOKUP_MAX_DIM; ++j)
        out_un[j] = (float)(((double)u[j] - (double)t->u_min[j]) * axis_scale(t->u_min, t->u_max, j));
}

pp_result pp_lookup_idw(const pp_lookup_table *t, const float *u, float *out_p) {
    if (!query_ok(t, u) || !out_p) return PP_ERR_INVALID_ARGUMENT;
    idw_space s;
    table_space(t, &s);
    double qn[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0};
    for (uint32_t j = 0; j < t->dim; ++j) qn[j] = ((double)u[j] - s.offset[j]) * s.scale[j];
    /* the exact-hit rule returns p*_k untouched; elsewhere linear axes take their exact map */
    if (!idw_eval(&s, qn, out_p)) apply_linear_axes(t, u, out_p);
    return PP_OK;
}

pp_result pp_lookup_grid(const pp_lookup_table *t, const float *u, float *out_p) {
    if (!query_ok(t, u) || !out_p) return PP_ERR_INVALID_ARGUMENT;
    if (!pp_lookup_has_grid(t)) return PP_ERR_UNSUPPORTED;
    const uint32_t dim = t->dim;
    size_t base = 0, stride[PP_LOOKUP_MAX_DIM] = {0, 0, 0};
    float frac[PP_LOOKUP_MAX_DIM] = {0.0f, 0.0f, 0.0f};
    size_t s = 1;
    double un[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0}, gpos[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0};
    for (uint32_t j = 0; j < dim; ++j) un[j] = ((double)u[j] - (double)t->u_min[j]) * axis_scale(t->u_min, t->u_max, j);
    grid_pos_of(t, un, gpos);
    const size_t stored = pp_lookup_grid_stored_axes(t);
    for (uint32_t j = 0; j < dim; ++j) {
        uint32_t g = t->grid_size[j];
        double pos = gpos[j];
        size_t i0 = (size_t)pos;
        if (i0 > g - 2) i0 = g - 2;
        frac[j] = (float)(pos - (double)i0);
        base += i0 * s;
        stride[j] = s;
        s *= g;
    }
    float acc[PP_LOOKUP_MAX_DIM] = {0.0f, 0.0f, 0.0f};
    for (uint32_t corner = 0; corner < (1u << dim); ++corner) {
        size_t idx = base;
        float w = 1.0f;
        for (uint32_t j = 0; j < dim; ++j) {
            if (corner & (1u << j)) {
                idx += stride[j];
                w *= frac[j];
            } else {
                w *= 1.0f - frac[j];
            }
        }
        if (t->grid_p) {
            for (uint32_t j = 0; j < dim; ++j) acc[j] += w * t->grid_p[idx * dim + j];
        } else { /* 16-bit: the measured axes in order (linear axes are set below) */
            const uint16_t *q = t->grid_q + idx * stored;
            for (uint32_t j = 0, m = 0; j < dim; ++j)
                if (t->axes[j].kind != PP_LOOKUP_AXIS_LINEAR) acc[j] += w * pp_lookup_grid_dequant(q[m++]);
        }
    }
    for (uint32_t j = 0; j < dim; ++j) out_p[j] = pp_clampf(acc[j], 0.0f, 1.0f);
    apply_linear_axes(t, u, out_p);
    return PP_OK;
}

pp_result pp_lookup_query(const pp_lookup_table *t, const float *u, float *out_p) {
    if (pp_lookup_has_grid(t)) return pp_lookup_grid(t, u, out_p);
    return pp_lookup_idw(t, u, out_p);
}

float pp_lookup_axis_linear_p(const pp_lookup_axis *axis, float u) {
    float d = axis->b - axis->a;
    if (!(d != 0.0f) || !isfinite(u)) return 0.0f;
    return pp_clampf((u - axis->a) / d, 0.0f, 1.0f);
}

float pp_lookup_axis_linear_u(const pp_lookup_axis *axis, float p) {
    return axis->a + p * (axis->b - axis->a);
}

pp_result pp_lookup_idw_points(uint32_t dim, uint32_t count, const float *points, uint32_t value_dim,
                               const float *values, float q, const float *query, float *out_values) {
    if (!dim_or_zero(dim) || !count || !points || !values || !query || !out_values || value_dim == 0 ||
        value_dim > PP_LOOKUP_MAX_DIM || !isfinite(q) || q <= 0.0f)
        return PP_ERR_INVALID_ARGUMENT;
    idw_space s;
    s.dim = dim;
    s.count = count;
    s.points = points;
    double qn[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0};
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) {
        s.offset[j] = 0.0;
        s.scale[j] = 1.0;
    }
    for (uint32_t j = 0; j < dim; ++j) {
        if (!isfinite(query[j])) return PP_ERR_INVALID_ARGUMENT;
        qn[j] = (double)query[j];
    }
    s.value_dim = value_dim;
    s.values = values;
    s.q = (double)q;
    s.table = NULL;
    (void)idw_eval(&s, qn, out_values);
    return PP_OK;
}

/* ---------------------------------------------------------------------------------- */
/* border                                                                              */

typedef struct nspace {
    double off[PP_LOOKUP_MAX_DIM], sc[PP_LOOKUP_MAX_DIM];
} nspace;

static void border_space(const pp_lookup_border *b, nspace *n) {
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) {
        n->off[j] = j < b->dim ? (double)b->u_min[j] : 0.0;
        n->sc[j] = j < b->dim ? axis_scale(b->u_min, b->u_max, j) : 1.0;
    }
}

static void vert_n(const pp_lookup_border *b, const nspace *n, uint32_t i, double *out) {
    for (uint32_t j = 0; j < b->dim; ++j)
        out[j] = ((double)b->vertices[(size_t)i * b->dim + j] - n->off[j]) * n->sc[j];
}

/* 2D: crossing number inside test + nearest point over edges, in normalised space. */
static bool poly_inside(const pp_lookup_border *b, const nspace *n, const double *q) {
    bool in = false;
    double a[2], c[2];
    vert_n(b, n, b->vertex_count - 1, a);
    for (uint32_t i = 0; i < b->vertex_count; ++i) {
        vert_n(b, n, i, c);
        if ((c[1] > q[1]) != (a[1] > q[1])) {
            double x = c[0] + (q[1] - c[1]) * (a[0] - c[0]) / (a[1] - c[1]);
            if (q[0] < x) in = !in;
        }
        a[0] = c[0];
        a[1] = c[1];
    }
    return in;
}

static double poly_nearest(const pp_lookup_border *b, const nspace *n, const double *q, double *out) {
    double best = INFINITY, a[2], c[2];
    vert_n(b, n, b->vertex_count - 1, a);
    for (uint32_t i = 0; i < b->vertex_count; ++i) {
        vert_n(b, n, i, c);
        double ex = c[0] - a[0], ey = c[1] - a[1];
        double l2 = ex * ex + ey * ey;
        double t = l2 > 0.0 ? ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / l2 : 0.0;
        if (t < 0.0) t = 0.0;
        if (t > 1.0) t = 1.0;
        double px = a[0] + t * ex, py = a[1] + t * ey;
        double d2 = (px - q[0]) * (px - q[0]) + (py - q[1]) * (py - q[1]);
        if (d2 < best) {
            best = d2;
            out[0] = px;
            out[1] = py;
        }
        a[0] = c[0];
        a[1] = c[1];
    }
    return sqrt(best);
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void sub3(const double *a, const double *b, double *o) {
    o[0] = a[0] - b[0];
    o[1] = a[1] - b[1];
    o[2] = a[2] - b[2];
}

/* Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5). */
static void closest_on_triangle(const double *p, const double *a, const double *b, const double *c,
                                double *out) {
    double ab[3], ac[3], ap[3], bp[3], cp[3];
    sub3(b, a, ab);
    sub3(c, a, ac);
    sub3(p, a, ap);
    double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) { memcpy(out, a, 3 * sizeof(double)); return; }
    sub3(p, b, bp);
    double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) { memcpy(out, b, 3 * sizeof(double)); return; }
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
        double v = d1 / (d1 - d3);
        for (int j = 0; j < 3; ++j) out[j] = a[j] + v * ab[j];
        return;
    }
    sub3(p, c, cp);
    double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) { memcpy(out, c, 3 * sizeof(double)); return; }
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
        double w = d2 / (d2 - d6);
        for (int j = 0; j < 3; ++j) out[j] = a[j] + w * ac[j];
        return;
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
        double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        for (int j = 0; j < 3; ++j) out[j] = b[j] + w * (c[j] - b[j]);
        return;
    }
    double den = va + vb + vc;
    if (!(den != 0.0)) { memcpy(out, a, 3 * sizeof(double)); return; }
    double v = vb / den, w = vc / den;
    for (int j = 0; j < 3; ++j) out[j] = a[j] + ab[j] * v + ac[j] * w;
}

/* 3D inside test: generalised winding number (sum of signed solid angles / 4 pi),
 * robust for closed meshes without a ray-parity corner case. */
static bool mesh_inside(const pp_lookup_border *b, const nspace *n, const double *q) {
    double total = 0.0;
    for (uint32_t t = 0; t < b->triangle_count; ++t) {
        double v[3][3];
        for (int k = 0; k < 3; ++k) {
            vert_n(b, n, b->triangles[t * 3 + (uint32_t)k], v[k]);
            sub3(v[k], q, v[k]);
        }
        double la = sqrt(dot3(v[0], v[0])), lb = sqrt(dot3(v[1], v[1])), lc = sqrt(dot3(v[2], v[2]));
        double cr[3] = {v[1][1] * v[2][2] - v[1][2] * v[2][1], v[1][2] * v[2][0] - v[1][0] * v[2][2],
                        v[1][0] * v[2][1] - v[1][1] * v[2][0]};
        double num = dot3(v[0], cr);
        double den = la * lb * lc + dot3(v[0], v[1]) * lc + dot3(v[0], v[2]) * lb + dot3(v[1], v[2]) * la;
        total += 2.0 * atan2(num, den);
    }
    return fabs(total) > 2.0 * 3.14159265358979323846; /* winding number > 0.5 */
}

static double mesh_nearest(const pp_lookup_border *b, const nspace *n, const double *q, double *out) {
    double best = INFINITY;
    for (uint32_t t = 0; t < b->triangle_count; ++t) {
        double v[3][3], c[3], d[3];
        for (int k = 0; k < 3; ++k) vert_n(b, n, b->triangles[t * 3 + (uint32_t)k], v[k]);
        closest_on_triangle(q, v[0], v[1], v[2], c);
        sub3(c, q, d);
        double d2 = dot3(d, d);
        if (d2 < best) {
            best = d2;
            memcpy(out, c, sizeof c);
        }
    }
    return sqrt(best);
}

static bool border_ok(const pp_lookup_border *b, const float *u) {
    if (!b || !u || !dim_or_zero(b->dim) || !b->vertices) return false;
    if (b->dim == 1 && b->vertex_count != 2) return false;
    if (b->dim == 2 && b->vertex_count < 3) return false;
    if (b->dim == 3 && (!b->triangles || !b->triangle_count)) return false;
    for (uint32_t j = 0; j < b->dim; ++j)
        if (!isfinite(u[j])) return false;
    return true;
}

static bool inside_n(const pp_lookup_border *b, const nspace *n, const double *q, double *nearest,
                     double *dist) {
    if (b->dim == 1) {
        double lo[1], hi[1];
        vert_n(b, n, 0, lo);
        vert_n(b, n, 1, hi);
        if (q[0] < lo[0]) { nearest[0] = lo[0]; *dist = lo[0] - q[0]; return *dist <= BORDER_EPS; }
        if (q[0] > hi[0]) { nearest[0] = hi[0]; *dist = q[0] - hi[0]; return *dist <= BORDER_EPS; }
        nearest[0] = q[0];
        *dist = 0.0;
        return true;
    }
    bool in = b->dim == 2 ? poly_inside(b, n, q) : mesh_inside(b, n, q);
    *dist = b->dim == 2 ? poly_nearest(b, n, q, nearest) : mesh_nearest(b, n, q, nearest);
    return in || *dist <= BORDER_EPS;
}

bool pp_lookup_border_contains(const pp_lookup_border *b, const float *u) {
    if (!border_ok(b, u)) return false;
    nspace n;
    border_space(b, &n);
    double q[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0}, near[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0}, d;
    for (uint32_t j = 0; j < b->dim; ++j) q[j] = ((double)u[j] - n.off[j]) * n.sc[j];
    return inside_n(b, &n, q, near, &d);
}

pp_result pp_lookup_border_project(const pp_lookup_border *b, const float *u, pp_border_projection *out) {
    if (!border_ok(b, u) || !out) return PP_ERR_INVALID_ARGUMENT;
    nspace n;
    border_space(b, &n);
    double q[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0}, near[PP_LOOKUP_MAX_DIM] = {0.0, 0.0, 0.0}, d = 0.0;
    for (uint32_t j = 0; j < b->dim; ++j) q[j] = ((double)u[j] - n.off[j]) * n.sc[j];
    pp_border_projection r;
    memset(&r, 0, sizeof r);
    r.speed_factor = 1.0f;
    if (inside_n(b, &n, q, near, &d)) {
        for (uint32_t j = 0; j < b->dim; ++j) r.u[j] = u[j];
        r.inside = true;
        *out = r;
        return PP_OK;
    }
    r.inside = false;
    r.distance = (float)d;
    for (uint32_t j = 0; j < b->dim; ++j) r.u[j] = (float)(near[j] / n.sc[j] + n.off[j]);
    if (b->speed_axis >= 0) {
        double uv = (double)u[b->speed_axis], pv = (double)r.u[b->speed_axis];
        if (uv > pv && pv > 1e-4) {
            double f = uv / pv;
            r.speed_factor = (float)(f < PP_LOOKUP_MAX_SPEED_FACTOR ? f : PP_LOOKUP_MAX_SPEED_FACTOR);
        }
    }
    *out = r;
    return PP_OK;
}

/* ---------------------------------------------------------------------------------- */
/* sections                                                                            */

static bool host_little_endian(void) {
    const uint32_t one = 1;
    uint8_t b;
    memcpy(&b, &one, 1);
    return b == 1;
}

/* Read cursor over untrusted bytes. */
typedef struct rcur {
    const uint8_t *base;
    size_t size, used;
} rcur;

static bool r_u32(rcur *r, uint32_t *v) {
    if (r->size - r->used < 4) return false;
    *v = pp_rd_u32le(r->base + r->used);
    r->used += 4;
    return true;
}
static bool r_f32(rcur *r, float *f) {
    uint32_t v;
    if (!r_u32(r, &v)) return false;
    memcpy(f, &v, 4);
    return true;
}
/* Borrow n 4-byte words in place; false when they do not fit. */
static bool r_span(rcur *r, size_t words, const void **out) {
    size_t bytes;
    if (!pp_size_mul(words, 4u, &bytes) || bytes > r->size - r->used) return false;
    *out = r->base + r->used;
    r->used += bytes;
    return true;
}

static pp_result parse_prelude(const char *what, const void *bytes, size_t size, uint32_t min_version,
                               uint32_t expect_version, uint32_t *out_version, uint32_t *out_count,
                               uint32_t capacity, rcur *r, pp_diag *diag) {
    if (!host_little_endian())
        return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0,
                           "section %s: zero-copy parse needs a little-endian host", what);
    if (!bytes && size)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "section %s: NULL bytes", what);
    if (((uintptr_t)bytes & 3u) != 0)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "section %s: bytes not 4-byte aligned", what);
    r->base = (const uint8_t *)bytes;
    r->size = size;
    r->used = 0;
    uint32_t version = 0, count = 0, res0 = 0, res1 = 0;
    if (!r_u32(r, &version) || !r_u32(r, &count) || !r_u32(r, &res0) || !r_u32(r, &res1))
        return pp_diag_set(diag, PP_ERR_TRUNCATED, NULL, 0, 0,
                           "section %s: %zu bytes, shorter than its 16-byte header", what, size);
    if (version < min_version || version > expect_version)
        return pp_diag_set(diag, PP_ERR_VERSION, NULL, 0, 0,
                           "section %s: version %u, runtime reads %u..%u: re-bake", what, version,
                           min_version, expect_version);
    *out_version = version;
    if (res0 != 0 || res1 != 0)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "section %s: reserved header words not zero",
                           what);
    if (count > PP_LOOKUP_MAX_TABLES)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "section %s: %u entries, at most %u", what,
                           count, PP_LOOKUP_MAX_TABLES);
    if (count > capacity)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0,
                           "section %s: %u entries, caller has room for %u", what, count, capacity);
    *out_count = count;
    return PP_OK;
}

pp_result pp_lookup_parse(const void *bytes, size_t size, pp_lookup_table *out_tables, uint32_t capacity,
                          uint32_t *out_count, pp_diag *diag) {
    if (!out_count || (capacity && !out_tables))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "section LOOK: NULL output");
    rcur r;
    uint32_t count = 0;
    uint32_t version = 0;
    pp_result res = parse_prelude("LOOK", bytes, size, 1u, PP_LOOKUP_SECTION_VERSION, &version, &count, capacity, &r,
                                  diag);
    if (res != PP_OK) return res;
    for (uint32_t i = 0; i < count; ++i) {
        pp_lookup_table t;
        memset(&t, 0, sizeof t);
        size_t start = r.used;
        uint32_t tsize = 0;
        bool ok = r_u32(&r, &tsize) && r_u32(&r, &t.blendspace) && r_u32(&r, &t.dim);
        for (uint32_t j = 0; ok && j < PP_LOOKUP_MAX_DIM; ++j)
            ok = r_u32(&r, &t.axes[j].kind) && r_f32(&r, &t.axes[j].a) && r_f32(&r, &t.axes[j].b);
        ok = ok && r_f32(&r, &t.power);
        for (uint32_t j = 0; ok && j < PP_LOOKUP_MAX_DIM; ++j) ok = r_u32(&r, &t.density[j]);
        ok = ok && r_u32(&r, &t.probe_count);
        for (uint32_t j = 0; ok && j < PP_LOOKUP_MAX_DIM; ++j) ok = r_f32(&r, &t.u_min[j]);
        for (uint32_t j = 0; ok && j < PP_LOOKUP_MAX_DIM; ++j) ok = r_f32(&r, &t.u_max[j]);
        for (uint32_t j = 0; ok && j < PP_LOOKUP_MAX_DIM; ++j) ok = r_u32(&r, &t.grid_size[j]);
        uint32_t shear_word = 0;
        ok = ok && r_u32(&r, &t.warp_knots) && r_u32(&r, &shear_word);
        if (version >= 2u) ok = ok && r_u32(&r, &t.nodal);   /* v1 tables are constant */
        if (version >= 3u) ok = ok && r_u32(&r, &t.sync);    /* v1, v2 tables are phase-synced */
        if (version >= 4u) ok = ok && r_u32(&r, &t.grid_encoding); /* v1..v3 grids are f32 */
        if (!ok)
            return pp_diag_set(diag, PP_ERR_TRUNCATED, NULL, 0, 0,
                               "section LOOK: table %u: header truncated at byte %zu of %zu", i, r.used,
                               size);
        uint32_t dim = dim_or_zero(t.dim);
        if (!dim)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "section LOOK: table %u: dimension %u", i,
                               t.dim);
        if (t.probe_count > PP_LOOKUP_MAX_PROBES)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "section LOOK: table %u: %u probes", i,
                               t.probe_count);
        size_t cells = pp_lookup_grid_cell_count(&t);
        bool any_grid = false;
        for (uint32_t j = 0; j < dim; ++j) any_grid = any_grid || t.grid_size[j] != 0;
        if (any_grid && (cells == 0 || cells > PP_LOOKUP_MAX_GRID_CELLS))
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "section LOOK: table %u: dense grid size %u x %u x %u invalid", i,
                               t.grid_size[0], t.grid_size[1], t.grid_size[2]);
        if (t.warp_knots > PP_LOOKUP_MAX_WARP_KNOTS || (t.warp_knots && !any_grid))
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "section LOOK: table %u: grid warp of %u knots invalid", i, t.warp_knots);
        t.shear_axis = -1;
        size_t shear_n = 0;
        if (shear_word != 0xFFFFFFFFu) {
            if (dim != 2 || shear_word > 1 || !any_grid)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "section LOOK: table %u: grid shear axis %u invalid", i, shear_word);
            t.shear_axis = (int32_t)shear_word;
            shear_n = 2u * (size_t)t.grid_size[1 - shear_word];
        }
        if (t.grid_encoding >= PP_LOOKUP_GRID_ENCODING_COUNT_)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "section LOOK: table %u: grid encoding %u", i,
                               t.grid_encoding);
        /* grid words: f32 one per value; u16 two values per word, the last word zero-padded */
        const bool u16 = t.grid_encoding == PP_LOOKUP_GRID_U16;
        const size_t stored = pp_lookup_grid_stored_axes(&t), grid_values = cells * stored;
        const size_t grid_words = u16 ? (grid_values + 1u) / 2u : grid_values;
        const void *pp_ = NULL, *pu = NULL, *pg = NULL, *pw = NULL, *psh = NULL;
        size_t pn = (size_t)t.probe_count * dim;
        if (!r_span(&r, pn, &pp_) || !r_span(&r, pn, &pu) || (cells && !r_span(&r, grid_words, &pg)) ||
            (t.warp_knots && !r_span(&r, (size_t)t.warp_knots * dim, &pw)) ||
            (shear_n && !r_span(&r, shear_n, &psh)))
            return pp_diag_set(diag, PP_ERR_TRUNCATED, NULL, 0, 0,
                               "section LOOK: table %u: %u probes and %zu grid samples do not fit in "
                               "%zu bytes",
                               i, t.probe_count, cells, size);
        if ((size_t)tsize != r.used - start)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "section LOOK: table %u: size field %u, contents take %zu bytes", i, tsize,
                               r.used - start);
        if (u16 && cells && (grid_values & 1u) && ((const uint16_t *)pg)[grid_values] != 0)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "section LOOK: table %u: grid padding not zero", i);
        t.probe_p = (const float *)pp_;
        t.probe_u = (const float *)pu;
        t.grid_p = u16 ? NULL : (const float *)pg;
        t.grid_q = u16 ? (const uint16_t *)pg : NULL;
        t.warp = (const float *)pw;
        t.shear = (const float *)psh;
        if (!t.shear) t.shear_axis = -1;
        pp_diag sub = {0};
        if (pp_lookup_validate(&t, &sub) != PP_OK)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "section LOOK: table %u: %s", i, sub.message);
        out_tables[i] = t;
    }
    if (r.used != size)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "section LOOK: %zu trailing bytes after the last table", size - r.used);
    *out_count = count;
    return PP_OK;
}

pp_result pp_lookup_border_parse(const void *bytes, size_t size, pp_lookup_border *out_borders,
                                 uint32_t capacity, uint32_t *out_count, pp_diag *diag) {
    if (!out_count || (capacity && !out_borders))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "section BORD: NULL output");
    rcur r;
    uint32_t count = 0;
    uint32_t version = 0;
    pp_result res = parse_prelude("BORD", bytes, size, PP_BORDER_SECTION_VERSION, PP_BORDER_SECTION_VERSION, &version,
                                  &count, capacity, &r, diag);
    if (res != PP_OK) return res;
    for (uint32_t i = 0; i < count; ++i) {
        pp_lookup_border b;
        memset(&b, 0, sizeof b);
        size_t start = r.used;
        uint32_t bsize = 0, axis = 0;
        bool ok = r_u32(&r, &bsize) && r_u32(&r, &b.blendspace) && r_u32(&r, &b.dim) && r_u32(&r, &b.kind) &&
                  r_u32(&r, &axis);
        for (uint32_t j = 0; ok && j < PP_LOOKUP_MAX_DIM; ++j) ok = r_f32(&r, &b.u_min[j]);
        for (uint32_t j = 0; ok && j < PP_LOOKUP_MAX_DIM; ++j) ok = r_f32(&r, &b.u_max[j]);
        ok = ok && r_u32(&r, &b.vertex_count) && r_u32(&r, &b.triangle_count);
        if (!ok)
            return pp_diag_set(diag, PP_ERR_TRUNCATED, NULL, 0, 0,
                               "section BORD: border %u: header truncated at byte %zu of %zu", i, r.used,
                               size);
        b.speed_axis = axis == 0xFFFFFFFFu ? -1 : (axis < PP_LOOKUP_MAX_DIM ? (int32_t)axis : 99);
        uint32_t dim = dim_or_zero(b.dim);
        if (!dim || b.vertex_count > PP_LOOKUP_MAX_BORDER_VERTICES ||
            b.triangle_count > 2u * PP_LOOKUP_MAX_BORDER_VERTICES)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "section BORD: border %u: dimension %u, %u vertices, %u triangles", i, b.dim,
                               b.vertex_count, b.triangle_count);
        const void *pv = NULL, *pt = NULL;
        if (!r_span(&r, (size_t)b.vertex_count * dim, &pv) ||
            (b.triangle_count && !r_span(&r, (size_t)b.triangle_count * 3u, &pt)))
            return pp_diag_set(diag, PP_ERR_TRUNCATED, NULL, 0, 0,
                               "section BORD: border %u: %u vertices and %u triangles do not fit in %zu "
                               "bytes",
                               i, b.vertex_count, b.triangle_count, size);
        if ((size_t)bsize != r.used - start)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "section BORD: border %u: size field %u, contents take %zu bytes", i, bsize,
                               r.used - start);
        b.vertices = (const float *)pv;
        b.triangles = (const uint32_t *)pt;
        pp_diag sub = {0};
        if (pp_lookup_border_validate(&b, &sub) != PP_OK)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "section BORD: border %u: %s", i, sub.message);
        out_borders[i] = b;
    }
    if (r.used != size)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "section BORD: %zu trailing bytes after the last border", size - r.used);
    *out_count = count;
    return PP_OK;
}

const pp_lookup_table *pp_lookup_find(const pp_lookup_table *tables, uint32_t count, uint32_t bs) {
    for (uint32_t i = 0; tables && i < count; ++i)
        if (tables[i].blendspace == bs) return &tables[i];
    return NULL;
}

const pp_lookup_border *pp_lookup_border_find(const pp_lookup_border *borders, uint32_t count, uint32_t bs) {
    for (uint32_t i = 0; borders && i < count; ++i)
        if (borders[i].blendspace == bs) return &borders[i];
    return NULL;
}
