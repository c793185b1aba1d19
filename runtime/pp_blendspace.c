/* pp_blendspace.c: barycentric weights in 1..3-D triangulations, boundary fallback.
 *
 * Inside: the simplex whose barycentric coordinates are all >= -eps (the most interior
 * one when several qualify, e.g. on a shared facet); coordinates clamped and
 * renormalised. Outside: the boundary is the set of facets used by exactly one
 * non-degenerate simplex; the point is projected to the closest point on those facets
 * and weighted by its barycentric coordinates within that facet. Degenerate simplices
 * (relative volume below 1e-6) are skipped everywhere. With no usable simplex at all,
 * the nearest clip point gets weight 1. No allocation: facet bookkeeping is on the stack,
 * bounded by PP_BLENDSPACE_MAX_SIMPLICES. */
#include "pp_blendspace.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define INSIDE_EPS 1e-6
#define DEGENERATE_REL 1e-6

typedef struct vec { double v[3]; } vec;

static vec point_of(const pp_blendspace *bs, uint32_t i) {
    vec r = {{0, 0, 0}};
    for (uint32_t k = 0; k < bs->dim; ++k) r.v[k] = (double)bs->points[(size_t)i * bs->dim + k];
    return r;
}
static vec vsub(vec a, vec b) { vec r = {{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]}}; return r; }
static double vdot(vec a, vec b) { return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2]; }
static vec vcross(vec a, vec b) {
    vec r = {{a.v[1] * b.v[2] - a.v[2] * b.v[1], a.v[2] * b.v[0] - a.v[0] * b.v[2], a.v[0] * b.v[1] - a.v[1] * b.v[0]}};
    return r;
}
static double vlen(vec a) { return sqrt(vdot(a, a)); }

static int structure_ok(const pp_blendspace *bs) {
    if (!bs || bs->dim < 1 || bs->dim > PP_BLENDSPACE_MAX_DIM) return 0;
    if (bs->point_count < 1 || bs->point_count > PP_BLENDSPACE_MAX_POINTS || !bs->points) return 0;
    if (bs->simplex_count > PP_BLENDSPACE_MAX_SIMPLICES) return 0;
    if (bs->simplex_count > 0 && !bs->simplices) return 0;
    const size_t m = (size_t)bs->simplex_count * (bs->dim + 1);
    for (size_t i = 0; i < m; ++i)
        if (bs->simplices[i] >= bs->point_count) return 0;
    return 1;
}

/* Barycentric coordinates of p in simplex s (dim+1 values). Returns 0 when degenerate. */
static int barycentric(const pp_blendspace *bs, const uint32_t *s, vec p, double *lambda) {
    const uint32_t d = bs->dim;
    vec v0 = point_of(bs, s[0]);
    vec e[3] = {{{0, 0, 0}}, {{0, 0, 0}}, {{0, 0, 0}}};
    double lenprod = 1.0;
    for (uint32_t k = 0; k < d; ++k) {
        e[k] = vsub(point_of(bs, s[k + 1]), v0);
        lenprod *= vlen(e[k]);
    }
    vec q = vsub(p, v0);
    double det;
    double x[3] = {0, 0, 0};
    if (d == 1) {
        det = e[0].v[0];
        if (lenprod <= 0.0 || fabs(det) <= DEGENERATE_REL * lenprod) return 0;
        x[0] = q.v[0] / det;
    } else if (d == 2) {
        det = e[0].v[0] * e[1].v[1] - e[0].v[1] * e[1].v[0];
        if (lenprod <= 0.0 || fabs(det) <= DEGENERATE_REL * lenprod) return 0;
        x[0] = (q.v[0] * e[1].v[1] - q.v[1] * e[1].v[0]) / det;
        x[1] = (e[0].v[0] * q.v[1] - e[0].v[1] * q.v[0]) / det;
    } else {
        det = vdot(e[0], vcross(e[1], e[2]));
        if (lenprod <= 0.0 || fabs(det) <= DEGENERATE_REL * lenprod) return 0;
        x[0] = vdot(q, vcross(e[1], e[2])) / det;
        x[1] = vdot(e[0], vcross(q, e[2])) / det;
        x[2] = vdot(e[0], vcross(e[1], q)) / det;
    }
    double sum = 0.0;
    for (uint32_t k = 0; k < d; ++k) {
        lambda[k + 1] = x[k];
        sum += x[k];
    }
    lambda[0] = 1.0 - sum;
    return 1;
}

/* Closest point to p on a facet of `count` points (1: point, 2: segment, 3: triangle);
 * writes the facet barycentric coordinates and returns the squared distance. */
static double closest_on_facet(const pp_blendspace *bs, const uint32_t *f, uint32_t count, vec p, double *bary,
                               vec *out_point) {
    vec a = point_of(bs, f[0]);
    if (count == 1) {
        bary[0] = 1.0;
        *out_point = a;
        return vdot(vsub(p, a), vsub(p, a));
    }
    vec b = point_of(bs, f[1]);
    if (count == 2) {
        vec ab = vsub(b, a);
        double l2 = vdot(ab, ab);
        double t = l2 > 0.0 ? vdot(vsub(p, a), ab) / l2 : 0.0;
        if (t < 0.0) t = 0.0;
        if (t > 1.0) t = 1.0;
        bary[0] = 1.0 - t;
        bary[1] = t;
        vec c = {{a.v[0] + ab.v[0] * t, a.v[1] + ab.v[1] * t, a.v[2] + ab.v[2] * t}};
        *out_point = c;
        return vdot(vsub(p, c), vsub(p, c));
    }
    /* triangle (Ericson, Real-Time Collision Detection 5.1.5) */
    vec c = point_of(bs, f[2]);
    vec ab = vsub(b, a), ac = vsub(c, a), ap = vsub(p, a);
    double d1 = vdot(ab, ap), d2 = vdot(ac, ap);
    double u, v, w;
    if (d1 <= 0.0 && d2 <= 0.0) {
        u = 1; v = 0; w = 0;
    } else {
        vec bp = vsub(p, b);
        double d3 = vdot(ab, bp), d4 = vdot(ac, bp);
        vec cp = vsub(p, c);
        double d5 = vdot(ab, cp), d6 = vdot(ac, cp);
        double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
        if (d3 >= 0.0 && d4 <= d3) {
            u = 0; v = 1; w = 0;
        } else if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
            double t = d1 / (d1 - d3);
            u = 1 - t; v = t; w = 0;
        } else if (d6 >= 0.0 && d5 <= d6) {
            u = 0; v = 0; w = 1;
        } else if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
            double t = d2 / (d2 - d6);
            u = 1 - t; v = 0; w = t;
        } else if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
            double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
            u = 0; v = 1 - t; w = t;
        } else {
            double den = va + vb + vc;
            if (!(fabs(den) > 0.0)) { u = 1; v = 0; w = 0; }
            else { v = vb / den; w = vc / den; u = 1.0 - v - w; }
        }
    }
    bary[0] = u;
    bary[1] = v;
    bary[2] = w;
    vec q = {{a.v[0] * u + b.v[0] * v + c.v[0] * w, a.v[1] * u + b.v[1] * v + c.v[1] * w,
              a.v[2] * u + b.v[2] * v + c.v[2] * w}};
    *out_point = q;
    return vdot(vsub(p, q), vsub(p, q));
}

typedef struct facet { uint32_t v[3]; } facet;

static int facet_cmp(const void *pa, const void *pb) {
    const facet *a = pa, *b = pb;
    for (int k = 0; k < 3; ++k)
        if (a->v[k] != b->v[k]) return a->v[k] < b->v[k] ? -1 : 1;
    return 0;
}

static void sort3(uint32_t *v, uint32_t n) {
    for (uint32_t i = 1; i < n; ++i)
        for (uint32_t j = i; j > 0 && v[j - 1] > v[j]; --j) {
            uint32_t t = v[j - 1];
            v[j - 1] = v[j];
            v[j] = t;
        }
}

static void write_weights(const pp_blendspace *bs, float *out, const uint32_t *idx, const double *bary,
                          uint32_t count) {
    double tmp[PP_BLENDSPACE_MAX_POINTS];
    for (uint32_t i = 0; i < bs->point_count; ++i) tmp[i] = 0.0;
    double sum = 0.0;
    for (uint32_t k = 0; k < count; ++k) {
        double b = bary[k] > 0.0 ? bary[k] : 0.0;
        tmp[idx[k]] += b;
        sum += b;
    }
    if (!(sum > 0.0)) {
        tmp[idx[0]] = 1.0;
        sum = 1.0;
    }
    for (uint32_t i = 0; i < bs->point_count; ++i) out[i] = (float)(tmp[i] / sum);
}

pp_result pp_blendspace_weights(const pp_blendspace *bs, const float *p_in, float *out_weights,
                                float *out_projected_or_null) {
    if (!structure_ok(bs) || !p_in || !out_weights) return PP_ERR_INVALID_ARGUMENT;
    const uint32_t d = bs->dim, sv = d + 1;
    vec p = {{0, 0, 0}};
    for (uint32_t k = 0; k < d; ++k) p.v[k] = isfinite(p_in[k]) ? (double)p_in[k] : 0.0;

    /* inside: the most interior containing simplex */
    int best = -1;
    double best_min = -INSIDE_EPS, best_bary[4] = {0, 0, 0, 0};
    int usable = 0;
    for (uint32_t s = 0; s < bs->simplex_count; ++s) {
        double lambda[4];
        if (!barycentric(bs, bs->simplices + (size_t)s * sv, p, lambda)) continue;
        usable = 1;
        double mn = lambda[0];
        for (uint32_t k = 1; k < sv; ++k) mn = lambda[k] < mn ? lambda[k] : mn;
        if (mn >= best_min) {
            best_min = mn;
            best = (int)s;
            memcpy(best_bary, lambda, sizeof best_bary);
        }
    }
    if (best >= 0) {
        write_weights(bs, out_weights, bs->simplices + (size_t)best * sv, best_bary, sv);
        if (out_projected_or_null)
            for (uint32_t k = 0; k < d; ++k) out_projected_or_null[k] = (float)p.v[k];
        return PP_OK;
    }

    vec proj = p;
    if (!usable) {
        /* no usable simplex: nearest clip point */
        uint32_t nearest = 0;
        double nd = INFINITY;
        for (uint32_t i = 0; i < bs->point_count; ++i) {
            vec q = vsub(p, point_of(bs, i));
            double dd = vdot(q, q);
            if (dd < nd) { nd = dd; nearest = i; }
        }
        double one = 1.0;
        write_weights(bs, out_weights, &nearest, &one, 1);
        proj = point_of(bs, nearest);
    } else {
        /* boundary facets: used by exactly one non-degenerate simplex */
        facet facets[PP_BLENDSPACE_MAX_SIMPLICES * 4];
        uint32_t fc = 0;
        for (uint32_t s = 0; s < bs->simplex_count; ++s) {
            const uint32_t *sx = bs->simplices + (size_t)s * sv;
            double lambda[4];
            if (!barycentric(bs, sx, p, lambda)) continue;
            for (uint32_t skip = 0; skip < sv; ++skip) {
                facet f = {{UINT32_MAX, UINT32_MAX, UINT32_MAX}};
                uint32_t m = 0;
                for (uint32_t k = 0; k < sv; ++k)
                    if (k != skip) f.v[m++] = sx[k];
                sort3(f.v, d);
                facets[fc++] = f;
            }
        }
        qsort(facets, fc, sizeof(facet), facet_cmp);
        double best_d = INFINITY, fb[3] = {1, 0, 0};
        uint32_t best_f[3] = {0, 0, 0};
        for (uint32_t i = 0; i < fc;) {
            uint32_t j = i + 1;
            while (j < fc && facet_cmp(&facets[i], &facets[j]) == 0) ++j;
            if (j - i == 1) {
                double bary[3];
                vec cp;
                double dd = closest_on_facet(bs, facets[i].v, d, p, bary, &cp);
                if (dd < best_d) {
                    best_d = dd;
                    memcpy(fb, bary, sizeof fb);
                    memcpy(best_f, facets[i].v, sizeof best_f);
                    proj = cp;
                }
            }
            i = j;
        }
        write_weights(bs, out_weights, best_f, fb, d);
    }
    if (out_projected_or_null)
        for (uint32_t k = 0; k < d; ++k) out_projected_or_null[k] = (float)proj.v[k];
    return PP_OK;
}

pp_result pp_blendspace_validate(const pp_blendspace *bs, uint32_t clip_count, pp_diag *diag) {
    if (!bs) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "blend space: NULL");
    const char *nm = bs->name && bs->name[0] ? bs->name : "(unnamed)";
    if (bs->dim < 1 || bs->dim > PP_BLENDSPACE_MAX_DIM)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "blend space '%s': dimension %u (supported: 1..3)", nm,
                           bs->dim);
    if (bs->point_count < 1 || bs->point_count > PP_BLENDSPACE_MAX_POINTS)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "blend space '%s': %u points (supported: 1..%d)", nm,
                           bs->point_count, PP_BLENDSPACE_MAX_POINTS);
    if (!bs->points || !bs->clips)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "blend space '%s': missing %s array", nm,
                           bs->points ? "clip" : "point");
    if (bs->simplex_count > PP_BLENDSPACE_MAX_SIMPLICES)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "blend space '%s': %u simplices (at most %d)", nm,
                           bs->simplex_count, PP_BLENDSPACE_MAX_SIMPLICES);
    if (bs->simplex_count > 0 && !bs->simplices)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "blend space '%s': missing simplex array", nm);
    for (uint32_t i = 0; i < bs->point_count; ++i) {
        for (uint32_t k = 0; k < bs->dim; ++k)
            if (!isfinite(bs->points[(size_t)i * bs->dim + k]))
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "blend space '%s': point %u is not finite", nm,
                                   i);
        if (bs->clips[i] >= clip_count)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "blend space '%s': point %u refers to clip %u, the pack has %u clips", nm, i,
                               bs->clips[i], clip_count);
    }
    for (uint32_t s = 0; s < bs->simplex_count; ++s)
        for (uint32_t k = 0; k <= bs->dim; ++k) {
            uint32_t v = bs->simplices[(size_t)s * (bs->dim + 1) + k];
            if (v >= bs->point_count)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "blend space '%s': simplex %u uses point %u, there are %u points", nm, s, v,
                                   bs->point_count);
        }
    return PP_OK;
}
