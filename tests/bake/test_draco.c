/* test_draco.c: Draco round trip of skinned meshes (bake encoder -> runtime decoder).
 *
 * Checks decoded attributes against the source within bounds computed from the
 * quantisation bits and the bounding box, joint indices exact, weights summing to 1,
 * the same triangles, bad input and corrupt or truncated bytes rejected cleanly, the
 * MESH record path, allocator ownership; and prints compression ratio and timings
 * for a mesh of realistic size (not asserted: tests never check wall-clock time). */
#include "pp_draco.h"
#include "pp_draco_encode.h"
#include "pp_mesh.h"
#include "pp_test.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef PP_HAVE_IMPORT
#include "pp_import.h"
#endif

/* ---------------------------------------------------------------- fixture mesh */

/* A skinned surface of revolution (a crude body, 1.8 m tall) with a UV seam: rings x
 * segments grid, the seam column duplicated with u = 0 and u = 1. JOINTS joints up
 * the height, four influences per vertex. */
enum { JOINTS = 24 };

typedef struct owned_mesh {
    pp_mesh m;
    float *pos, *nrm, *uv, *w;
    uint16_t *j;
    uint32_t *idx;
} owned_mesh;

static void owned_free(owned_mesh *o) {
    free(o->pos);
    free(o->nrm);
    free(o->uv);
    free(o->w);
    free(o->j);
    free(o->idx);
    memset(o, 0, sizeof *o);
}

static void make_body(owned_mesh *o, uint32_t rings, uint32_t segs) {
    memset(o, 0, sizeof *o);
    const uint32_t n = (rings + 1) * (segs + 1);
    const uint32_t ni = rings * segs * 6;
    o->pos = malloc(sizeof(float) * n * 3);
    o->nrm = malloc(sizeof(float) * n * 3);
    o->uv = malloc(sizeof(float) * n * 2);
    o->w = malloc(sizeof(float) * n * 4);
    o->j = malloc(sizeof(uint16_t) * n * 4);
    o->idx = malloc(sizeof(uint32_t) * ni);
    const float height = 1.8f;
    for (uint32_t r = 0; r <= rings; ++r) {
        const float v = (float)r / (float)rings, y = v * height;
        const float rad = 0.22f + 0.06f * sinf(v * 9.0f) + 0.03f * cosf(v * 23.0f);
        const float drad = (0.06f * 9.0f * cosf(v * 9.0f) - 0.03f * 23.0f * sinf(v * 23.0f)) / height;
        for (uint32_t s = 0; s <= segs; ++s) {
            const uint32_t i = r * (segs + 1) + s;
            const float u = (float)s / (float)segs, th = u * 2.0f * PP_PI;
            const float c = s == segs ? 1.0f : cosf(th), sn = s == segs ? 0.0f : sinf(th);
            o->pos[i * 3 + 0] = rad * c;
            o->pos[i * 3 + 1] = y;
            o->pos[i * 3 + 2] = rad * sn;
            pp_vec3 nn = pp_v3_normalize(pp_v3(c, -drad, sn));
            o->nrm[i * 3 + 0] = nn.x;
            o->nrm[i * 3 + 1] = nn.y;
            o->nrm[i * 3 + 2] = nn.z;
            o->uv[i * 2 + 0] = u;
            o->uv[i * 2 + 1] = v;
            /* Joints along the height: the two nearest get most weight, their
             * neighbours a little (deterministic, sum normalised in float). */
            const float t = v * (JOINTS - 1);
            int j0 = (int)floorf(t);
            if (j0 > JOINTS - 2) j0 = JOINTS - 2;
            const float f = t - (float)j0;
            int js[4] = {j0, j0 + 1, j0 - 1, j0 + 2};
            float ws[4] = {1.0f - f, f, 0.15f * (1.0f - f), 0.15f * f};
            float sum = 0;
            for (int k = 0; k < 4; ++k) {
                if (js[k] < 0 || js[k] >= JOINTS) { js[k] = 0; ws[k] = 0.0f; }
                sum += ws[k];
            }
            for (int k = 0; k < 4; ++k) {
                o->j[i * 4 + k] = (uint16_t)js[k];
                o->w[i * 4 + k] = ws[k] / sum;
            }
        }
    }
    uint32_t at = 0;
    for (uint32_t r = 0; r < rings; ++r)
        for (uint32_t s = 0; s < segs; ++s) {
            const uint32_t a = r * (segs + 1) + s, b = a + 1, c = a + segs + 1, d = c + 1;
            /* outward (counter-clockwise seen from outside) */
            o->idx[at++] = a; o->idx[at++] = c; o->idx[at++] = b;
            o->idx[at++] = b; o->idx[at++] = c; o->idx[at++] = d;
        }
    o->m = (pp_mesh){.name = "body", .vertex_count = n, .index_count = ni, .positions = o->pos,
                     .normals = o->nrm, .uvs = o->uv, .joints = o->j, .weights = o->w, .indices = o->idx,
                     .texture = -1, .rigid_joint = -1};
}

static double now_s(void) {
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---------------------------------------------------------------- bounds */

typedef struct bounds {
    double pos, nrm, uv, w;
} bounds;

static double extent(const float *v, uint32_t n, int comps) {
    double lo[4], hi[4], r = 0;
    for (int k = 0; k < comps; ++k) lo[k] = hi[k] = v[k];
    for (uint32_t i = 0; i < n; ++i)
        for (int k = 0; k < comps; ++k) {
            double x = v[(size_t)i * comps + k];
            if (x < lo[k]) lo[k] = x;
            if (x > hi[k]) hi[k] = x;
        }
    for (int k = 0; k < comps; ++k) r = hi[k] - lo[k] > r ? hi[k] - lo[k] : r;
    return r;
}

/* Draco snaps a float attribute to a grid of 2^bits - 1 steps over its largest extent:
 * error <= half a step (plus float rounding). Normals: octahedral grid with
 * 2^bits - 2 steps over [-1, 1]; half a step in the two octahedral coordinates moves a
 * unit vector by at most 3 * sqrt(2) / (2^bits - 2). Weights: quantised like UVs, then
 * renormalised, which can add up to 4 such errors times the weight. */
static bounds bounds_for(const pp_mesh *m, pp_mesh_quantization q) {
    bounds b = {0};
    const double pr = extent(m->positions, m->vertex_count, 3);
    b.pos = 0.5 * pr / (double)((1u << q.position_bits) - 1) + 8 * FLT_EPSILON * (pr + 1.0);
    if (m->normals) b.nrm = 3.0 * sqrt(2.0) / (double)((1u << q.normal_bits) - 2) + 1e-6;
    if (m->uvs) {
        const double ur = extent(m->uvs, m->vertex_count, 2);
        b.uv = 0.5 * ur / (double)((1u << q.uv_bits) - 1) + 8 * FLT_EPSILON * (ur + 1.0);
    }
    if (m->weights) {
        const double wr = extent(m->weights, m->vertex_count, 4);
        const double e = 0.5 * wr / (double)((1u << q.weight_bits) - 1) + 8 * FLT_EPSILON;
        b.w = 5.0 * e;
    }
    return b;
}

/* ---------------------------------------------------------------- matching */

static const pp_mesh *g_sort_mesh;
static int cmp_by_x(const void *a, const void *b) {
    const float xa = g_sort_mesh->positions[(size_t)*(const uint32_t *)a * 3];
    const float xb = g_sort_mesh->positions[(size_t)*(const uint32_t *)b * 3];
    return xa < xb ? -1 : xa > xb ? 1 : 0;
}

static double maxabs_diff(const float *a, const float *b, int n) {
    double e = 0;
    for (int k = 0; k < n; ++k) {
        double d = fabs((double)a[k] - (double)b[k]);
        if (d > e) e = d;
    }
    return e;
}
static double vec_dist(const float *a, const float *b, int n) {
    double s = 0;
    for (int k = 0; k < n; ++k) s += ((double)a[k] - b[k]) * ((double)a[k] - b[k]);
    return sqrt(s);
}

typedef struct errors {
    double pos, nrm, uv, w, wsum;
    uint32_t joint_mismatch, unmatched;
} errors;

/* For each decoded vertex, the source vertex it came from (within the position bound,
 * closest in the other attributes); -1 when none. Accumulates the largest errors. */
static int32_t *match_vertices(const pp_mesh *src, const pp_mesh *dec, bounds b, errors *err) {
    memset(err, 0, sizeof *err);
    uint32_t *order = malloc(sizeof(uint32_t) * src->vertex_count);
    for (uint32_t i = 0; i < src->vertex_count; ++i) order[i] = i;
    g_sort_mesh = src;
    qsort(order, src->vertex_count, sizeof(uint32_t), cmp_by_x);
    int32_t *map = malloc(sizeof(int32_t) * dec->vertex_count);
    for (uint32_t v = 0; v < dec->vertex_count; ++v) {
        const float *p = dec->positions + (size_t)v * 3;
        /* lower bound of x >= p.x - bound */
        uint32_t lo = 0, hi = src->vertex_count;
        while (lo < hi) {
            uint32_t mid = (lo + hi) / 2;
            if (src->positions[(size_t)order[mid] * 3] < p[0] - b.pos) lo = mid + 1; else hi = mid;
        }
        int32_t best = -1;
        double best_score = 1e300;
        for (uint32_t k = lo; k < src->vertex_count; ++k) {
            const uint32_t s = order[k];
            const float *q = src->positions + (size_t)s * 3;
            if (q[0] > p[0] + b.pos) break;
            if (maxabs_diff(p, q, 3) > b.pos) continue;
            double score = 0;
            if (src->uvs) score += vec_dist(dec->uvs + (size_t)v * 2, src->uvs + (size_t)s * 2, 2);
            if (src->normals) score += vec_dist(dec->normals + (size_t)v * 3, src->normals + (size_t)s * 3, 3);
            if (src->weights) score += maxabs_diff(dec->weights + (size_t)v * 4, src->weights + (size_t)s * 4, 4);
            if (src->joints && memcmp(dec->joints + (size_t)v * 4, src->joints + (size_t)s * 4, 8) != 0) score += 10;
            if (score < best_score) { best_score = score; best = (int32_t)s; }
        }
        map[v] = best;
        if (best < 0) { ++err->unmatched; continue; }
        const size_t s = (size_t)best;
        double e = maxabs_diff(p, src->positions + s * 3, 3);
        if (e > err->pos) err->pos = e;
        if (src->normals) {
            e = vec_dist(dec->normals + (size_t)v * 3, src->normals + s * 3, 3);
            if (e > err->nrm) err->nrm = e;
        }
        if (src->uvs) {
            e = maxabs_diff(dec->uvs + (size_t)v * 2, src->uvs + s * 2, 2);
            if (e > err->uv) err->uv = e;
        }
        if (src->weights) {
            e = maxabs_diff(dec->weights + (size_t)v * 4, src->weights + s * 4, 4);
            if (e > err->w) err->w = e;
            const float *w = dec->weights + (size_t)v * 4;
            e = fabs((double)(((w[0] + w[1]) + w[2]) + w[3]) - 1.0);
            if (e > err->wsum) err->wsum = e;
            if (memcmp(dec->joints + (size_t)v * 4, src->joints + s * 4, 8) != 0) ++err->joint_mismatch;
        }
    }
    free(order);
    return map;
}

/* Triangles as (a, b, c) rotated so the smallest index leads (winding kept), sorted. */
typedef struct tri { uint32_t v[3]; } tri;
static int cmp_tri(const void *a, const void *b) {
    const tri *x = a, *y = b;
    for (int k = 0; k < 3; ++k)
        if (x->v[k] != y->v[k]) return x->v[k] < y->v[k] ? -1 : 1;
    return 0;
}
static tri canon(uint32_t a, uint32_t b, uint32_t c) {
    tri t;
    if (a <= b && a <= c) { t.v[0] = a; t.v[1] = b; t.v[2] = c; }
    else if (b <= a && b <= c) { t.v[0] = b; t.v[1] = c; t.v[2] = a; }
    else { t.v[0] = c; t.v[1] = a; t.v[2] = b; }
    return t;
}

/* Two source vertices closer than the quantisation can tell apart (every attribute
 * within twice its bound, same joints) are one vertex after decoding: real assets have
 * such near-duplicates along seams. rep[v] is the smallest index of v's class. */
static int32_t uf_find(int32_t *parent, int32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
}
static int indistinguishable(const pp_mesh *m, uint32_t a, uint32_t c, bounds b) {
    if (maxabs_diff(m->positions + (size_t)a * 3, m->positions + (size_t)c * 3, 3) > 2 * b.pos) return 0;
    if (m->normals && vec_dist(m->normals + (size_t)a * 3, m->normals + (size_t)c * 3, 3) > 2 * b.nrm) return 0;
    if (m->uvs && maxabs_diff(m->uvs + (size_t)a * 2, m->uvs + (size_t)c * 2, 2) > 2 * b.uv) return 0;
    if (m->weights && maxabs_diff(m->weights + (size_t)a * 4, m->weights + (size_t)c * 4, 4) > 2 * b.w) return 0;
    if (m->joints && memcmp(m->joints + (size_t)a * 4, m->joints + (size_t)c * 4, 8) != 0) return 0;
    if (m->colors && memcmp(m->colors + (size_t)a * 4, m->colors + (size_t)c * 4, 4) != 0) return 0;
    return 1;
}
static uint32_t *representatives(const pp_mesh *m, bounds b, uint32_t *out_merged) {
    const uint32_t n = m->vertex_count;
    uint32_t *order = malloc(sizeof(uint32_t) * n), *rep = malloc(sizeof(uint32_t) * n);
    int32_t *parent = malloc(sizeof(int32_t) * n);
    for (uint32_t i = 0; i < n; ++i) { order[i] = i; parent[i] = (int32_t)i; }
    g_sort_mesh = m;
    qsort(order, n, sizeof(uint32_t), cmp_by_x);
    for (uint32_t i = 0; i < n; ++i)
        for (uint32_t k = i + 1; k < n; ++k) {
            if (m->positions[(size_t)order[k] * 3] > m->positions[(size_t)order[i] * 3] + 2 * b.pos) break;
            if (!indistinguishable(m, order[i], order[k], b)) continue;
            int32_t ra = uf_find(parent, (int32_t)order[i]), rb = uf_find(parent, (int32_t)order[k]);
            if (ra != rb) parent[ra > rb ? ra : rb] = ra < rb ? ra : rb;
        }
    uint32_t merged = 0;
    for (uint32_t i = 0; i < n; ++i) {
        rep[i] = (uint32_t)uf_find(parent, (int32_t)i);
        merged += rep[i] != i;
    }
    if (out_merged) *out_merged = merged;
    free(parent);
    free(order);
    return rep;
}

/* Returns 1 when the decoded triangles, mapped to source vertices, are exactly the
 * source's non-degenerate triangles (as a multiset, same winding). */
static int same_triangles(const pp_mesh *src, const pp_mesh *dec, const int32_t *map_in, bounds b,
                          uint32_t *out_merged) {
    uint32_t ns = 0, nd = dec->index_count / 3;
    uint32_t *rep = representatives(src, b, out_merged);
    int32_t *map = malloc(sizeof(int32_t) * dec->vertex_count);
    for (uint32_t v = 0; v < dec->vertex_count; ++v) map[v] = map_in[v] < 0 ? -1 : (int32_t)rep[map_in[v]];
    tri *ts = malloc(sizeof(tri) * (src->index_count / 3 + 1));
    tri *td = malloc(sizeof(tri) * (nd + 1));
    for (uint32_t t = 0; t < src->index_count / 3; ++t) {
        const uint32_t *ix = src->indices + (size_t)t * 3;
        if (ix[0] == ix[1] || ix[1] == ix[2] || ix[0] == ix[2]) continue;
        ts[ns++] = canon(rep[ix[0]], rep[ix[1]], rep[ix[2]]);
    }
    int ok = ns == nd;
    for (uint32_t t = 0; t < nd && ok; ++t) {
        const uint32_t *ix = dec->indices + (size_t)t * 3;
        if (map[ix[0]] < 0 || map[ix[1]] < 0 || map[ix[2]] < 0) ok = 0;
        else td[t] = canon((uint32_t)map[ix[0]], (uint32_t)map[ix[1]], (uint32_t)map[ix[2]]);
    }
    if (ok) {
        qsort(ts, ns, sizeof(tri), cmp_tri);
        qsort(td, nd, sizeof(tri), cmp_tri);
        ok = memcmp(ts, td, sizeof(tri) * ns) == 0;
    }
    free(ts);
    free(td);
    free(rep);
    free(map);
    return ok;
}


static size_t raw_bytes(const pp_mesh *m) {
    size_t per = 12;
    if (m->normals) per += 12;
    if (m->uvs) per += 8;
    if (m->joints) per += 8 + 16;
    if (m->colors) per += 4;
    return per * m->vertex_count + 4u * m->index_count;
}

/* Encodes, decodes and checks everything; returns the blob size. */
static size_t roundtrip_check(const pp_mesh *src, uint32_t joint_count, const pp_draco_encode_desc *desc,
                              const char *label, int print_figures, errors *out_err) {
    pp_diag d = {0};
    pp_draco_blob blob;
    double t0 = now_s();
    pp_result r = pp_draco_encode(src, joint_count, desc, &blob, &d);
    double t1 = now_s();
    PP_CHECK_MSG(r == PP_OK, "%s: encode: %s", label, d.message);
    if (r != PP_OK) return 0;
    PP_CHECK(blob.size > 0 && blob.bytes != NULL);
    const pp_mesh_quantization q = blob.quantization;
    pp_draco_mesh dm;
    pp_draco_decode_desc dd = {.joint_count = joint_count, .expect_vertex_count = blob.vertex_count,
                               .expect_index_count = blob.index_count};
    double t2 = now_s();
    r = pp_draco_decode(blob.bytes, blob.size, &dd, &dm, &d);
    double t3 = now_s();
    PP_CHECK_MSG(r == PP_OK, "%s: decode: %s", label, d.message);
    if (r != PP_OK) { pp_draco_blob_free(&blob); return 0; }
    PP_CHECK_EQ_INT(dm.attributes, pp_mesh_attributes(src));
    PP_CHECK_EQ_INT(pp_mesh_validate(&dm.mesh, joint_count, 1e-6f, &d), PP_OK);
    const bounds b = bounds_for(src, q);
    errors e;
    int32_t *map = match_vertices(src, &dm.mesh, b, &e);
    PP_CHECK_MSG(e.unmatched == 0, "%s: %u decoded vertices match no source vertex", label, e.unmatched);
    PP_CHECK_MSG(e.pos <= b.pos, "%s: position error %.3g > bound %.3g", label, e.pos, b.pos);
    PP_CHECK_MSG(e.nrm <= b.nrm, "%s: normal error %.3g > bound %.3g", label, e.nrm, b.nrm);
    PP_CHECK_MSG(e.uv <= b.uv, "%s: uv error %.3g > bound %.3g", label, e.uv, b.uv);
    PP_CHECK_MSG(e.w <= b.w, "%s: weight error %.3g > bound %.3g", label, e.w, b.w);
    PP_CHECK_MSG(e.wsum <= 1e-6, "%s: weights sum off 1 by %.3g", label, e.wsum);
    PP_CHECK_MSG(e.joint_mismatch == 0, "%s: %u vertices with wrong joint indices", label, e.joint_mismatch);
    uint32_t merged = 0;
    PP_CHECK_MSG(same_triangles(src, &dm.mesh, map, b, &merged), "%s: decoded triangles differ from the source",
                 label);
    if (print_figures) {
        printf("  %-28s %6u verts %6u tris: raw %8zu B -> draco %7zu B (ratio %5.2f), encode %7.2f ms, "
               "decode %6.2f ms; bits %u/%u/%u/%u; max err pos %.2e (bound %.2e) nrm %.2e uv %.2e w %.2e; "
               "%u near-duplicate vertices\n",
               label, src->vertex_count, src->index_count / 3, raw_bytes(src), blob.size,
               (double)raw_bytes(src) / (double)blob.size, (t1 - t0) * 1e3, (t3 - t2) * 1e3, q.position_bits,
               q.normal_bits, q.uv_bits, q.weight_bits, e.pos, b.pos, e.nrm, e.uv, e.w, merged);
    }
    if (out_err) *out_err = e;
    size_t size = blob.size;
    free(map);
    pp_draco_mesh_free(&dm);
    PP_CHECK(dm.block_ == NULL && dm.mesh.positions == NULL);
    pp_draco_blob_free(&blob);
    return size;
}

/* ---------------------------------------------------------------- tests */

static void test_roundtrip_default(void) {
    owned_mesh o;
    make_body(&o, 160, 96); /* 15617 vertices, 30720 triangles: a game character's size */
    roundtrip_check(&o.m, JOINTS, NULL, "body default (edgebreaker)", 1, NULL);
    owned_free(&o);
}

static void test_roundtrip_sequential_keeps_order(void) {
    owned_mesh o;
    make_body(&o, 40, 24);
    pp_draco_encode_desc desc = {.sequential = 1};
    roundtrip_check(&o.m, JOINTS, &desc, "body sequential", 1, NULL);
    /* Sequential coding keeps the vertex order: decoded vertex i is source vertex i. */
    pp_draco_blob blob;
    pp_draco_mesh dm;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, &desc, &blob, &d), PP_OK);
    PP_CHECK_EQ_INT(pp_draco_decode(blob.bytes, blob.size, NULL, &dm, &d), PP_OK);
    PP_CHECK_EQ_INT(dm.mesh.vertex_count, o.m.vertex_count);
    const bounds b = bounds_for(&o.m, blob.quantization);
    uint32_t off = 0;
    for (uint32_t v = 0; v < o.m.vertex_count && v < dm.mesh.vertex_count; ++v)
        off += maxabs_diff(dm.mesh.positions + v * 3, o.m.positions + v * 3, 3) > b.pos;
    PP_CHECK_EQ_INT(off, 0);
    pp_draco_mesh_free(&dm);
    pp_draco_blob_free(&blob);
    owned_free(&o);
}

static void test_bits_trade_size_for_error(void) {
    owned_mesh o;
    make_body(&o, 60, 48);
    errors lo_e, hi_e;
    pp_draco_encode_desc lo = {.quantization = {10, 8, 10, 8}}, hi = {.quantization = {18, 14, 16, 14}};
    size_t lo_size = roundtrip_check(&o.m, JOINTS, &lo, "body 10/8/10/8 bits", 1, &lo_e);
    size_t hi_size = roundtrip_check(&o.m, JOINTS, &hi, "body 18/14/16/14 bits", 1, &hi_e);
    PP_CHECK(hi_size > lo_size);
    PP_CHECK(hi_e.pos < lo_e.pos && hi_e.nrm < lo_e.nrm && hi_e.uv < lo_e.uv);
    /* level 1 (fastest) vs 10 (smallest) */
    pp_draco_encode_desc fast = {.compression_level = 1}, small = {.compression_level = 10};
    size_t fast_size = roundtrip_check(&o.m, JOINTS, &fast, "body level 1", 1, NULL);
    size_t small_size = roundtrip_check(&o.m, JOINTS, &small, "body level 10", 1, NULL);
    PP_CHECK(small_size <= fast_size);
    owned_free(&o);
}

static void test_unskinned_and_colours(void) {
    owned_mesh o;
    make_body(&o, 12, 10);
    uint8_t *col = malloc(o.m.vertex_count * 4);
    for (uint32_t i = 0; i < o.m.vertex_count * 4; ++i) col[i] = (uint8_t)(i * 37);
    pp_mesh m = o.m;
    m.joints = NULL;
    m.weights = NULL;
    m.colors = col;
    m.normals = NULL;
    pp_diag d = {0};
    pp_draco_blob blob;
    PP_CHECK_EQ_INT(pp_draco_encode(&m, 0, NULL, &blob, &d), PP_OK);
    PP_CHECK_EQ_INT(blob.attributes, PP_MESH_ATTR_UVS | PP_MESH_ATTR_COLORS);
    PP_CHECK_EQ_INT(blob.quantization.normal_bits, 0);
    PP_CHECK_EQ_INT(blob.quantization.weight_bits, 0);
    pp_draco_mesh dm;
    PP_CHECK_EQ_INT(pp_draco_decode(blob.bytes, blob.size, NULL, &dm, &d), PP_OK);
    PP_CHECK(dm.mesh.joints == NULL && dm.mesh.weights == NULL && dm.mesh.normals == NULL);
    PP_CHECK(dm.mesh.colors != NULL && dm.mesh.uvs != NULL);
    /* Colours are exact: every decoded vertex's colour is its source vertex's colour. */
    errors e;
    int32_t *map = match_vertices(&m, &dm.mesh, bounds_for(&m, blob.quantization), &e);
    uint32_t bad = 0;
    for (uint32_t v = 0; v < dm.mesh.vertex_count; ++v)
        bad += map[v] < 0 || memcmp(dm.mesh.colors + v * 4, col + (size_t)map[v] * 4, 4) != 0;
    PP_CHECK_EQ_INT(bad, 0);
    free(map);
    pp_draco_mesh_free(&dm);
    pp_draco_blob_free(&blob);
    free(col);
    owned_free(&o);
}

static void test_weights_renormalised(void) {
    owned_mesh o;
    make_body(&o, 10, 8);
    /* Messy source weights (sum 0.8 .. 1.3): the decoder delivers sums of exactly 1
     * and the same proportions. */
    for (uint32_t v = 0; v < o.m.vertex_count; ++v)
        for (int k = 0; k < 4; ++k) o.w[v * 4 + k] *= 0.8f + 0.5f * (float)(v % 7) / 6.0f;
    pp_diag d = {0};
    pp_draco_blob blob;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, &(pp_draco_encode_desc){.sequential = 1}, &blob, &d), PP_OK);
    pp_draco_mesh dm;
    PP_CHECK_EQ_INT(pp_draco_decode(blob.bytes, blob.size, NULL, &dm, &d), PP_OK);
    double worst_sum = 0, worst_prop = 0;
    for (uint32_t v = 0; v < dm.mesh.vertex_count; ++v) {
        const float *w = dm.mesh.weights + v * 4, *s = o.w + v * 4;
        double ws = ((w[0] + w[1]) + w[2]) + w[3], ss = (double)s[0] + s[1] + s[2] + s[3];
        if (fabs(ws - 1.0) > worst_sum) worst_sum = fabs(ws - 1.0);
        for (int k = 0; k < 4; ++k)
            if (fabs(w[k] - s[k] / ss) > worst_prop) worst_prop = fabs(w[k] - s[k] / ss);
    }
    PP_CHECK_MSG(worst_sum <= 1e-6, "weight sum off by %.3g", worst_sum);
    PP_CHECK_MSG(worst_prop <= 0.01, "renormalised weights off by %.3g", worst_prop);
    pp_draco_mesh_free(&dm);
    pp_draco_blob_free(&blob);
    owned_free(&o);
}

static void test_encode_rejects_bad_meshes(void) {
    owned_mesh o;
    make_body(&o, 6, 6);
    pp_diag d = {0};
    pp_draco_blob blob;
    o.pos[7] = NAN;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, NULL, &blob, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(d.message, "body") && strstr(d.message, "vertex 2"));
    PP_CHECK(blob.bytes == NULL && blob.size == 0);
    o.pos[7] = 0.0f;
    o.idx[5] = o.m.vertex_count;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, NULL, &blob, &d), PP_ERR_INVALID_ARGUMENT);
    o.idx[5] = 0;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, 3, NULL, &blob, &d), PP_ERR_INVALID_ARGUMENT); /* joints >= 3 */
    PP_CHECK(strstr(d.message, "joint") != NULL);
    for (int k = 0; k < 4; ++k) o.w[8 + k] = 0.0f;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, NULL, &blob, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(d.message, "vertex 2") != NULL);
    o.w[8] = 1.0f;
    o.w[9] = -0.5f;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, NULL, &blob, &d), PP_ERR_INVALID_ARGUMENT);
    o.w[9] = 0.0f;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, &(pp_draco_encode_desc){.quantization = {.position_bits = 31}},
                                    &blob, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, &(pp_draco_encode_desc){.compression_level = 11}, &blob, &d),
                    PP_ERR_INVALID_ARGUMENT);
    /* All triangles degenerate. */
    pp_mesh m = o.m;
    uint32_t deg[3] = {0, 0, 1};
    m.indices = deg;
    m.index_count = 3;
    PP_CHECK_EQ_INT(pp_draco_encode(&m, JOINTS, NULL, &blob, &d), PP_ERR_INVALID_ARGUMENT);
    /* Some degenerate: dropped, the rest kept. */
    o.idx[1] = o.idx[0];
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, NULL, &blob, &d), PP_OK);
    PP_CHECK_EQ_INT(blob.index_count, o.m.index_count - 3);
    pp_draco_blob_free(&blob);
    PP_CHECK(blob.bytes == NULL);
    owned_free(&o);
}

static void test_decode_rejects_bad_bytes(void) {
    owned_mesh o;
    make_body(&o, 8, 8);
    pp_diag d = {0};
    pp_draco_blob blob;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, NULL, &blob, &d), PP_OK);
    pp_draco_mesh dm;
    /* Garbage, empty, a wrong magic. */
    const char junk[] = "this is not a draco stream at all, just text";
    PP_CHECK_EQ_INT(pp_draco_decode(junk, sizeof junk, NULL, &dm, &d), PP_ERR_CORRUPT);
    PP_CHECK(dm.mesh.positions == NULL && dm.block_ == NULL);
    PP_CHECK(strstr(d.message, "Draco") != NULL);
    PP_CHECK_EQ_INT(pp_draco_decode(blob.bytes, 0, NULL, &dm, &d), PP_ERR_TRUNCATED);
    /* Every truncation fails cleanly. */
    uint32_t accepted = 0;
    for (size_t n = 1; n < blob.size; ++n) {
        uint8_t *cut = malloc(n);
        memcpy(cut, blob.bytes, n);
        pp_result r = pp_draco_decode(cut, n, &(pp_draco_decode_desc){.joint_count = JOINTS}, &dm, &d);
        if (r == PP_OK) {
            ++accepted;
            pp_draco_mesh_free(&dm);
        } else {
            PP_CHECK(dm.block_ == NULL && dm.mesh.vertex_count == 0);
            PP_CHECK(d.message[0] != '\0');
        }
        free(cut);
    }
    PP_CHECK_MSG(accepted == 0, "%u of %zu truncations decoded", accepted, blob.size - 1);
    /* Byte flips in the stream's header, metadata and connectivity header: never a
     * crash; what decodes is a valid mesh. (Flips deeper in the attribute data are not
     * run here: Draco 1.5.5 spends seconds and gigabytes on some of them before failing;
     * packs catch accidental corruption with their section CRC first.) */
    uint8_t *work = malloc(blob.size);
    uint32_t ok_count = 0, err_count = 0;
    const size_t flip_end = blob.size < 48 ? blob.size : 48;
    for (size_t at = 0; at < flip_end; ++at) {
        const uint8_t vals[3] = {0x00, 0xFF, (uint8_t)(blob.bytes[at] ^ 0x5A)};
        for (int k = 0; k < 3; ++k) {
            memcpy(work, blob.bytes, blob.size);
            if (work[at] == vals[k]) continue;
            work[at] = vals[k];
            const double t0 = now_s();
            const pp_result r = pp_draco_decode(work, blob.size, &(pp_draco_decode_desc){.joint_count = JOINTS}, &dm, &d);
            if (now_s() - t0 > 0.05) printf("  slow flip at %zu -> %02x: %.3f s (%s)\n", at, vals[k], now_s() - t0, d.message);
            if (r == PP_OK) {
                ++ok_count;
                PP_CHECK_EQ_INT(pp_mesh_validate(&dm.mesh, JOINTS, 1e-5f, &d), PP_OK);
                pp_draco_mesh_free(&dm);
            } else {
                ++err_count;
            }
        }
    }
    PP_CHECK(err_count > 0);
    printf("  byte flips in the first %zu bytes of a %zu-byte blob: %u rejected, %u decoded to valid meshes\n",
           flip_end, blob.size, err_count, ok_count);
    free(work);
    /* The record's promises are checked. */
    PP_CHECK_EQ_INT(pp_draco_decode(blob.bytes, blob.size, &(pp_draco_decode_desc){.joint_count = 5}, &dm, &d),
                    PP_ERR_CORRUPT);
    PP_CHECK(strstr(d.message, "joint") != NULL);
    PP_CHECK_EQ_INT(pp_draco_decode(blob.bytes, blob.size,
                                    &(pp_draco_decode_desc){.expect_vertex_count = blob.vertex_count + 1}, &dm, &d),
                    PP_ERR_CORRUPT);
    PP_CHECK_EQ_INT(pp_draco_decode(blob.bytes, blob.size,
                                    &(pp_draco_decode_desc){.expect_index_count = blob.index_count + 3}, &dm, &d),
                    PP_ERR_CORRUPT);
    pp_draco_blob_free(&blob);
    owned_free(&o);
}

/* Allocators: one block per decoded mesh, freed by pp_draco_mesh_free; failures clean. */
typedef struct counting { int live, total, fail_at; } counting;
static void *count_alloc(size_t size, size_t align, void *user) {
    counting *c = user;
    if (c->fail_at && c->total + 1 == c->fail_at) { ++c->total; return NULL; }
    ++c->total;
    ++c->live;
    if (align < sizeof(void *)) align = sizeof(void *);
    return aligned_alloc(align, (size + align - 1) / align * align);
}
static void count_free(void *p, void *user) {
    counting *c = user;
    if (p) { --c->live; free(p); }
}

static void test_allocators_and_record(void) {
    owned_mesh o;
    make_body(&o, 20, 16);
    counting c = {0};
    pp_allocator a = {count_alloc, count_free, &c};
    pp_diag d = {0};
    pp_draco_blob blob;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, &(pp_draco_encode_desc){.allocator = a}, &blob, &d), PP_OK);
    PP_CHECK_EQ_INT(c.live, 1);
    /* Through a MESH section, the way a pack carries it. */
    pp_mesh_record rec = pp_draco_blob_record(&blob, "body", JOINTS);
    rec.texture = 3;
    uint64_t size = 0, written = 0;
    PP_CHECK_EQ_INT(pp_mesh_section_measure(&rec, 1, &size, &d), PP_OK);
    uint8_t *sec_bytes = malloc((size_t)size);
    PP_CHECK_EQ_INT(pp_mesh_section_write(&rec, 1, sec_bytes, size, &written, &d), PP_OK);
    pp_draco_blob_free(&blob);
    PP_CHECK_EQ_INT(c.live, 0);
    pp_mesh_section sec;
    PP_CHECK_EQ_INT(pp_mesh_section_parse(sec_bytes, size, &sec, &d), PP_OK);
    pp_mesh_record got;
    PP_CHECK_EQ_INT(pp_mesh_section_record(&sec, 0, &got), PP_OK);
    pp_draco_mesh dm;
    PP_CHECK_EQ_INT(pp_draco_decode_record(&got, &(pp_draco_decode_desc){.allocator = a}, &dm, &d), PP_OK);
    PP_CHECK_EQ_INT(c.live, 1);
    PP_CHECK(dm.mesh.name && strcmp(dm.mesh.name, "body") == 0);
    PP_CHECK_EQ_INT(dm.mesh.texture, 3);
    PP_CHECK_EQ_INT(dm.mesh.vertex_count, got.vertex_count);
    pp_draco_mesh_free(&dm);
    PP_CHECK_EQ_INT(c.live, 0);
    /* A record whose attributes disagree with the stream is corrupt. */
    got.attributes &= ~(uint32_t)PP_MESH_ATTR_UVS;
    PP_CHECK_EQ_INT(pp_draco_decode_record(&got, &(pp_draco_decode_desc){.allocator = a}, &dm, &d), PP_ERR_CORRUPT);
    PP_CHECK(strstr(d.message, "body") != NULL);
    PP_CHECK_EQ_INT(c.live, 0);
    /* Failing allocations. */
    c.fail_at = c.total + 1;
    PP_CHECK_EQ_INT(pp_draco_decode_record(&got, &(pp_draco_decode_desc){.allocator = a}, &dm, &d),
                    PP_ERR_OUT_OF_MEMORY);
    c.fail_at = c.total + 1;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, &(pp_draco_encode_desc){.allocator = a}, &blob, &d),
                    PP_ERR_OUT_OF_MEMORY);
    PP_CHECK_EQ_INT(c.live, 0);
    free(sec_bytes);
    owned_free(&o);
}

/* Same mesh and desc, same bytes (bakes must be reproducible). */
static void test_deterministic(void) {
    owned_mesh o;
    make_body(&o, 30, 20);
    pp_diag d = {0};
    pp_draco_blob a, b;
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, NULL, &a, &d), PP_OK);
    PP_CHECK_EQ_INT(pp_draco_encode(&o.m, JOINTS, NULL, &b, &d), PP_OK);
    PP_CHECK(a.size == b.size && a.size > 0 && memcmp(a.bytes, b.bytes, a.size) == 0);
    pp_draco_blob_free(&a);
    pp_draco_blob_free(&b);
    owned_free(&o);
}

static void test_knight(void) {
#ifdef PP_HAVE_IMPORT
    char path[1024];
    if (!pp_test_shared_path("kaykit-knight/Knight.glb", path, sizeof path)) {
        printf("  (Knight.glb absent: skipped)\n");
        return;
    }
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(path, &(pp_import_desc){.frame_rate = 30}, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "import: %s", d.message);
    if (r != PP_OK) return;
    PP_CHECK(imp->mesh_count > 0);
    size_t raw = 0, packed = 0;
    for (uint32_t i = 0; i < imp->mesh_count; ++i) {
        const pp_mesh *m = &imp->meshes[i];
        char label[64];
        snprintf(label, sizeof label, "Knight %s", m->name ? m->name : "?");
        size_t s = roundtrip_check(m, imp->skeleton.joint_count, NULL, label, 1, NULL);
        raw += raw_bytes(m);
        packed += s;
    }
    if (packed) printf("  Knight total: raw %zu B -> draco %zu B (ratio %.2f)\n", raw, packed, (double)raw / (double)packed);
    pp_import_destroy(imp);
#else
    printf("  (importer not in this build: Knight case skipped)\n");
#endif
}

int main(void) {
    PP_RUN(test_roundtrip_default);
    PP_RUN(test_roundtrip_sequential_keeps_order);
    PP_RUN(test_bits_trade_size_for_error);
    PP_RUN(test_unskinned_and_colours);
    PP_RUN(test_weights_renormalised);
    PP_RUN(test_encode_rejects_bad_meshes);
    PP_RUN(test_decode_rejects_bad_bytes);
    PP_RUN(test_allocators_and_record);
    PP_RUN(test_deterministic);
    PP_RUN(test_knight);
    return pp_test_finish();
}
