/* test_snowball.c: OpenSubdiv snowball LODs: counts per level, radius, closed
 * 2-manifold, outward normals and winding, UVs, the Draco round trip, bad cages. */
#include "pp_draco.h"
#include "pp_snowball.h"
#include "pp_test.h"

#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------ topology helpers */

/* Welds vertices with bitwise-equal positions (UV seams split one surface point into
 * several vertices with the same position). out[v] = id of v's point; returns count. */
static const float *g_pos;
static int cmp_pos(const void *a, const void *b) {
    int c = memcmp(g_pos + (size_t)*(const uint32_t *)a * 3, g_pos + (size_t)*(const uint32_t *)b * 3, 12);
    return c;
}
static uint32_t weld(const pp_mesh *m, uint32_t *out) {
    uint32_t *order = malloc(sizeof(uint32_t) * m->vertex_count);
    for (uint32_t i = 0; i < m->vertex_count; ++i) order[i] = i;
    g_pos = m->positions;
    qsort(order, m->vertex_count, sizeof(uint32_t), cmp_pos);
    uint32_t ids = 0;
    for (uint32_t i = 0; i < m->vertex_count; ++i) {
        if (i > 0 && cmp_pos(&order[i], &order[i - 1]) == 0) out[order[i]] = out[order[i - 1]];
        else out[order[i]] = ids++;
    }
    free(order);
    return ids;
}

typedef struct edge { uint32_t a, b; } edge;
static int cmp_edge(const void *x, const void *y) {
    const edge *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    if (p->b != q->b) return p->b < q->b ? -1 : 1;
    return 0;
}

/* Closed, consistently oriented 2-manifold over welded points: every directed edge
 * occurs exactly once and its reverse exactly once. Returns the number of bad edges;
 * writes the welded point count and the undirected edge count. */
static uint32_t manifold_defects(const pp_mesh *m, uint32_t *out_points, uint32_t *out_edges) {
    uint32_t *id = malloc(sizeof(uint32_t) * m->vertex_count);
    *out_points = weld(m, id);
    const uint32_t ne = m->index_count;
    edge *e = malloc(sizeof(edge) * ne);
    for (uint32_t t = 0; t < ne / 3; ++t)
        for (int k = 0; k < 3; ++k)
            e[t * 3 + k] = (edge){id[m->indices[t * 3 + k]], id[m->indices[t * 3 + (k + 1) % 3]]};
    qsort(e, ne, sizeof(edge), cmp_edge);
    uint32_t bad = 0;
    for (uint32_t i = 0; i < ne; ++i) {
        if (e[i].a == e[i].b) { ++bad; continue; }
        if (i + 1 < ne && cmp_edge(&e[i], &e[i + 1]) == 0) { ++bad; continue; } /* directed twice */
        edge rev = {e[i].b, e[i].a};
        if (!bsearch(&rev, e, ne, sizeof(edge), cmp_edge)) ++bad;               /* boundary */
    }
    *out_edges = ne / 2;
    free(e);
    free(id);
    return bad;
}

typedef struct geo_errors { double radius, normal, winding_min, uv_min, uv_max; uint32_t inward; } geo_errors;

static geo_errors geometry(const pp_mesh *m, float radius) {
    geo_errors g = {0, 0, 1e30, 1e30, -1e30, 0};
    for (uint32_t v = 0; v < m->vertex_count; ++v) {
        const float *p = m->positions + v * 3;
        const double r = sqrt((double)p[0] * p[0] + (double)p[1] * p[1] + (double)p[2] * p[2]);
        if (fabs(r - radius) > g.radius) g.radius = fabs(r - radius);
        if (m->normals) {
            const float *n = m->normals + v * 3;
            /* outward: the normal is the radial direction */
            double d = 0;
            for (int k = 0; k < 3; ++k) d += fabs(n[k] - p[k] / r);
            if (d > g.normal) g.normal = d;
        }
        if (m->uvs)
            for (int k = 0; k < 2; ++k) {
                if (m->uvs[v * 2 + k] < g.uv_min) g.uv_min = m->uvs[v * 2 + k];
                if (m->uvs[v * 2 + k] > g.uv_max) g.uv_max = m->uvs[v * 2 + k];
            }
    }
    for (uint32_t t = 0; t < m->index_count / 3; ++t) {
        const float *a = m->positions + m->indices[t * 3] * 3, *b = m->positions + m->indices[t * 3 + 1] * 3,
                    *c = m->positions + m->indices[t * 3 + 2] * 3;
        pp_vec3 A = pp_v3(a[0], a[1], a[2]), B = pp_v3(b[0], b[1], b[2]), C = pp_v3(c[0], c[1], c[2]);
        pp_vec3 n = pp_v3_cross(pp_v3_sub(B, A), pp_v3_sub(C, A));
        pp_vec3 centre = pp_v3_scale(pp_v3_add(pp_v3_add(A, B), C), 1.0f / 3.0f);
        /* cosine between the face normal and the outward radial direction */
        const double cosv = pp_v3_dot(n, centre) / ((double)pp_v3_len(n) * pp_v3_len(centre) + 1e-30);
        if (cosv < g.winding_min) g.winding_min = cosv;
        if (!(cosv > 0)) ++g.inward;
    }
    return g;
}

/* ------------------------------------------------------------ tests */

static void test_cube_lods(void) {
    pp_snowball *ball = NULL;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_snowball_create(NULL, &ball, &d), PP_OK);
    if (!ball) return;
    PP_CHECK_EQ_INT(ball->lod_count, 4);
    for (uint32_t k = 0; k < ball->lod_count; ++k) {
        const pp_snowball_lod *l = &ball->lods[k];
        const pp_mesh *m = &l->mesh;
        const uint32_t L = l->level;
        PP_CHECK_EQ_INT(L, 4 - k); /* LOD0 finest */
        const uint32_t quads = 6u << (2 * L);
        /* Catmull-Clark on a cube: 6 * 4^L quads, 6 * 4^L + 2 surface points. */
        PP_CHECK_EQ_INT(m->index_count, quads * 6);
        PP_CHECK_EQ_INT(l->welded_vertex_count, quads + 2);
        uint32_t points = 0, edges = 0;
        PP_CHECK_EQ_INT(manifold_defects(m, &points, &edges), 0);
        PP_CHECK_EQ_INT(points, l->welded_vertex_count);
        /* Euler characteristic of a sphere. */
        PP_CHECK_EQ_INT((int64_t)points - edges + m->index_count / 3, 2);
        /* Face-varying UVs: each cube face is its own (2^L + 1)^2 chart. */
        const uint32_t side = (1u << L) + 1;
        PP_CHECK_EQ_INT(m->vertex_count, 6 * side * side);
        geo_errors g = geometry(m, 1.0f);
        PP_CHECK_MSG(g.radius <= 1e-5, "LOD %u: radius off by %.3g", k, g.radius);
        PP_CHECK_MSG(g.normal <= 1e-5, "LOD %u: normals off radial by %.3g", k, g.normal);
        PP_CHECK_MSG(g.inward == 0 && g.winding_min > 0.5, "LOD %u: %u inward triangles (min cos %.3f)", k,
                     g.inward, g.winding_min);
        PP_CHECK(g.uv_min >= 0.0 && g.uv_max <= 1.0);
        PP_CHECK_EQ_INT(pp_mesh_validate(m, 0, 0.0f, &d), PP_OK);
        if (k + 1 < ball->lod_count) {
            /* ~4x per level: surface points exactly (6*4^(L)+2)/(6*4^(L-1)+2), in (3.5, 4]. */
            const double ratio = (double)l->welded_vertex_count / ball->lods[k + 1].welded_vertex_count;
            const double vratio = (double)m->vertex_count / ball->lods[k + 1].mesh.vertex_count;
            PP_CHECK_MSG(ratio > 3.5 && ratio <= 4.0, "LOD %u/%u point ratio %.3f", k, k + 1, ratio);
            PP_CHECK_MSG(vratio > 2.7 && vratio <= 4.0, "LOD %u/%u vertex ratio %.3f", k, k + 1, vratio);
        }
        printf("  LOD %u: level %u, %5u vertices (%5u surface points), %5u triangles, draco %6zu B\n", k, L,
               m->vertex_count, l->welded_vertex_count, m->index_count / 3, l->draco.size);
    }
    /* Reproducible: a second build gives the same Draco bytes. */
    pp_snowball *again = NULL;
    PP_CHECK_EQ_INT(pp_snowball_create(NULL, &again, &d), PP_OK);
    if (again)
        for (uint32_t k = 0; k < ball->lod_count; ++k)
            PP_CHECK(again->lods[k].draco.size == ball->lods[k].draco.size &&
                     memcmp(again->lods[k].draco.bytes, ball->lods[k].draco.bytes, ball->lods[k].draco.size) == 0);
    pp_snowball_destroy(again);
    pp_snowball_destroy(ball);
}

static void test_draco_lods(void) {
    pp_snowball *ball = NULL;
    pp_diag d = {0};
    const float radius = 0.35f;
    PP_CHECK_EQ_INT(pp_snowball_create(&(pp_snowball_desc){.radius = radius, .lod_count = 3, .coarsest_level = 2,
                                                           .draco = {.quantization = {.position_bits = 16}}},
                                       &ball, &d),
                    PP_OK);
    if (!ball) return;
    pp_mesh_record recs[PP_SNOWBALL_MAX_LODS];
    const uint32_t n = pp_snowball_records(ball, "snowball", recs, PP_SNOWBALL_MAX_LODS);
    PP_CHECK_EQ_INT(n, 3);
    uint64_t size = 0, written = 0;
    PP_CHECK_EQ_INT(pp_mesh_section_measure(recs, n, &size, &d), PP_OK);
    uint8_t *bytes = malloc((size_t)size);
    PP_CHECK_EQ_INT(pp_mesh_section_write(recs, n, bytes, size, &written, &d), PP_OK);
    pp_mesh_section sec;
    PP_CHECK_EQ_INT(pp_mesh_section_parse(bytes, size, &sec, &d), PP_OK);
    for (uint32_t k = 0; k < n; ++k) {
        const int32_t at = pp_mesh_section_find(&sec, "snowball", k);
        PP_CHECK_EQ_INT(at, (int32_t)k);
        pp_mesh_record rec;
        pp_mesh_section_record(&sec, (uint32_t)at, &rec);
        PP_CHECK_EQ_INT(rec.quantization.position_bits, 16);
        pp_draco_mesh dm;
        PP_CHECK_EQ_INT(pp_draco_decode_record(&rec, NULL, &dm, &d), PP_OK);
        if (!dm.block_) continue;
        const pp_mesh *m = &dm.mesh;
        /* Same surface after decoding (Draco reorders; counts and topology stay). */
        PP_CHECK_EQ_INT(m->index_count, ball->lods[k].mesh.index_count);
        uint32_t points = 0, edges = 0;
        PP_CHECK_EQ_INT(manifold_defects(m, &points, &edges), 0);
        PP_CHECK_EQ_INT(points, ball->lods[k].welded_vertex_count);
        /* Radius within the quantisation bound: |dp| <= sqrt(3) * half a step of the
         * 2r-wide bounding cube. */
        const double bound = sqrt(3.0) * 0.5 * (2.0 * radius) / ((1u << 16) - 1) + 1e-6;
        geo_errors g = geometry(m, radius);
        PP_CHECK_MSG(g.radius <= bound, "LOD %u decoded radius off by %.3g > %.3g", k, g.radius, bound);
        PP_CHECK_MSG(g.inward == 0, "LOD %u decoded: %u inward triangles", k, g.inward);
        PP_CHECK_MSG(g.normal <= 0.02, "LOD %u decoded normals off by %.3g", k, g.normal);
        pp_draco_mesh_free(&dm);
    }
    free(bytes);
    pp_snowball_destroy(ball);
}

static void test_custom_cage(void) {
    /* A box 2 x 1 x 0.6, off-centre-free: still a sphere after projection. */
    const float sx = 1.0f, sy = 0.5f, sz = 0.3f;
    const float pos[8 * 3] = {-sx, -sy, -sz, sx, -sy, -sz, sx, sy, -sz, -sx, sy, -sz,
                              -sx, -sy, sz,  sx, -sy, sz,  sx, sy, sz,  -sx, sy, sz};
    const uint32_t quads[6 * 4] = {0, 3, 2, 1, 4, 5, 6, 7, 0, 4, 7, 3, 1, 2, 6, 5, 0, 1, 5, 4, 3, 7, 6, 2};
    pp_snowball *ball = NULL;
    pp_diag d = {0};
    pp_snowball_desc desc = {.lod_count = 2, .coarsest_level = 2, .cage_positions = pos, .cage_vertex_count = 8,
                             .cage_quads = quads, .cage_quad_count = 6, .skip_draco = 1};
    PP_CHECK_EQ_INT(pp_snowball_create(&desc, &ball, &d), PP_OK);
    if (!ball) return;
    for (uint32_t k = 0; k < ball->lod_count; ++k) {
        geo_errors g = geometry(&ball->lods[k].mesh, 1.0f);
        PP_CHECK(g.radius <= 1e-5 && g.inward == 0);
        uint32_t points, edges;
        PP_CHECK_EQ_INT(manifold_defects(&ball->lods[k].mesh, &points, &edges), 0);
        PP_CHECK(ball->lods[k].draco.bytes == NULL);
    }
    PP_CHECK_EQ_INT(pp_snowball_records(ball, "x", (pp_mesh_record[2]){{0}}, 2), 0); /* no blobs */
    pp_snowball_destroy(ball);

    /* Bad cages and descs. */
    pp_snowball_desc bad = desc;
    bad.cage_quad_count = 5; /* open box */
    PP_CHECK_EQ_INT(pp_snowball_create(&bad, &ball, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(ball == NULL && strstr(d.message, "not closed") != NULL);
    uint32_t flipped[6 * 4];
    memcpy(flipped, quads, sizeof flipped);
    flipped[1] = 1; /* 0,1,2,3: wrong orientation */
    flipped[3] = 3;
    bad = desc;
    bad.cage_quads = flipped;
    PP_CHECK_EQ_INT(pp_snowball_create(&bad, &ball, &d), PP_ERR_INVALID_ARGUMENT);
    uint32_t out_of_range[6 * 4];
    memcpy(out_of_range, quads, sizeof out_of_range);
    out_of_range[5] = 8;
    bad = desc;
    bad.cage_quads = out_of_range;
    PP_CHECK_EQ_INT(pp_snowball_create(&bad, &ball, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(d.message, "vertex 8") != NULL);
    float centre[8 * 3];
    memcpy(centre, pos, sizeof centre);
    centre[0] = centre[1] = centre[2] = 0.0f;
    bad = desc;
    bad.cage_positions = centre;
    PP_CHECK_EQ_INT(pp_snowball_create(&bad, &ball, &d), PP_ERR_INVALID_ARGUMENT);
    centre[0] = NAN;
    PP_CHECK_EQ_INT(pp_snowball_create(&bad, &ball, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_snowball_create(&(pp_snowball_desc){.radius = -1.0f}, &ball, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_snowball_create(&(pp_snowball_desc){.lod_count = 9}, &ball, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_snowball_create(&(pp_snowball_desc){.lod_count = 4, .coarsest_level = 6}, &ball, &d),
                    PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(ball == NULL);
}

int main(void) {
    PP_RUN(test_cube_lods);
    PP_RUN(test_draco_lods);
    PP_RUN(test_custom_cage);
    return pp_test_finish();
}
