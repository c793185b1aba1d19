/* test_blendspace.c: barycentric weights in 1-, 2- and 3-D, boundary fallback outside,
 * degenerate simplices, validation. */
#include "pp_test.h"
#include "pp_blendspace.h"
#include "pp_math.h"

#include <stdlib.h>
#include <string.h>

static const uint32_t clip_ids[PP_BLENDSPACE_MAX_POINTS] = {0};

static pp_blendspace make_bs(uint32_t dim, uint32_t np, const float *pts, uint32_t ns, const uint32_t *simp) {
    pp_blendspace bs = {"test", dim, np, pts, clip_ids, ns, simp};
    return bs;
}

/* sum of weights is 1, all >= 0, and sum w_i p_i reproduces `target` */
static void check_weights(const pp_blendspace *bs, const float *w, const float *target, double tol) {
    double sum = 0.0, rp[3] = {0, 0, 0};
    for (uint32_t i = 0; i < bs->point_count; ++i) {
        PP_CHECK(w[i] >= 0.0f);
        sum += w[i];
        for (uint32_t k = 0; k < bs->dim; ++k) rp[k] += (double)w[i] * bs->points[i * bs->dim + k];
    }
    PP_CHECK_NEAR(sum, 1.0, 1e-6);
    for (uint32_t k = 0; k < bs->dim; ++k) PP_CHECK_NEAR(rp[k], target[k], tol);
}

/* unit square as a 3x3 grid of points, 8 triangles */
static float grid_pts[18];
static uint32_t grid_tris[24];
static pp_blendspace grid(void) {
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x) {
            grid_pts[(y * 3 + x) * 2 + 0] = 0.5f * (float)x;
            grid_pts[(y * 3 + x) * 2 + 1] = 0.5f * (float)y;
        }
    int t = 0;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) {
            uint32_t a = (uint32_t)(y * 3 + x), b = a + 1, c = a + 3, d = a + 4;
            uint32_t tri[6] = {a, b, d, a, d, c};
            memcpy(grid_tris + t * 6, tri, sizeof tri);
            ++t;
        }
    return make_bs(2, 9, grid_pts, 8, grid_tris);
}

static void test_inside_2d(void) {
    const float pts[] = {0, 0, 1, 0, 0, 1, 1, 1};
    const uint32_t tris[] = {0, 1, 3, 0, 3, 2};
    pp_blendspace bs = make_bs(2, 4, pts, 2, tris);
    float w[4], proj[2];
    const float p[2] = {0.75f, 0.25f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, p, w, proj), PP_OK);
    check_weights(&bs, w, p, 1e-6);
    PP_CHECK_NEAR(w[0], 0.25, 1e-6);
    PP_CHECK_NEAR(w[1], 0.5, 1e-6);
    PP_CHECK_NEAR(w[3], 0.25, 1e-6);
    PP_CHECK_NEAR(w[2], 0.0, 1e-7);
    PP_CHECK_NEAR(proj[0], 0.75, 0.0);
    PP_CHECK_NEAR(proj[1], 0.25, 0.0);
    /* on a vertex: that clip alone */
    const float v[2] = {0.0f, 1.0f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, v, w, NULL), PP_OK);
    PP_CHECK_NEAR(w[2], 1.0, 1e-6);
    /* on the shared diagonal */
    const float dgl[2] = {0.4f, 0.4f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, dgl, w, NULL), PP_OK);
    check_weights(&bs, w, dgl, 1e-6);
    PP_CHECK_NEAR(w[0], 0.6, 1e-6);
    PP_CHECK_NEAR(w[3], 0.4, 1e-6);
}

static void test_random_grid(void) {
    pp_blendspace bs = grid();
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 1, NULL), PP_OK);
    srand(99);
    for (int i = 0; i < 2000; ++i) {
        float p[2] = {(float)rand() / (float)RAND_MAX * 3.0f - 1.0f, (float)rand() / (float)RAND_MAX * 3.0f - 1.0f};
        float w[9], proj[2];
        PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, p, w, proj), PP_OK);
        /* the square is convex: the closest boundary point is p clamped to it */
        float c[2] = {pp_clampf(p[0], 0.0f, 1.0f), pp_clampf(p[1], 0.0f, 1.0f)};
        PP_CHECK_NEAR(proj[0], c[0], 1e-5);
        PP_CHECK_NEAR(proj[1], c[1], 1e-5);
        check_weights(&bs, w, c, 1e-5);
        /* a point is blended from at most the 3 corners of one triangle */
        int nz = 0;
        for (int k = 0; k < 9; ++k) nz += w[k] > 1e-6f;
        PP_CHECK(nz >= 1 && nz <= 3);
    }
}

static void test_outside_lands_on_boundary(void) {
    /* an L-shaped (non-convex) region: the notch at [1,2]x[1,2] is outside; its points
     * must project to the notch's boundary edges, never through the interior */
    const float pts[] = {0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2, 1, 0, 0, 1};
    /* points: 0 (0,0) 1 (2,0) 2 (2,1) 3 (1,1) 4 (1,2) 5 (0,2) 6 (1,0) 7 (0,1) */
    const uint32_t tris[] = {0, 6, 3, 0, 3, 7, 6, 1, 2, 6, 2, 3, 7, 3, 4, 7, 4, 5};
    pp_blendspace bs = make_bs(2, 8, pts, 6, tris);
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 1, NULL), PP_OK);
    float w[8], proj[2];
    const float p[2] = {1.5f, 1.2f}; /* closest boundary: edge (2,1)-(1,1) at (1.5, 1) */
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, p, w, proj), PP_OK);
    PP_CHECK_NEAR(proj[0], 1.5, 1e-6);
    PP_CHECK_NEAR(proj[1], 1.0, 1e-6);
    check_weights(&bs, w, proj, 1e-6);
    PP_CHECK_NEAR(w[2], 0.5, 1e-6);
    PP_CHECK_NEAR(w[3], 0.5, 1e-6);
    const float q[2] = {1.1f, 1.9f}; /* edge (1,1)-(1,2) at (1, 1.9) */
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, q, w, proj), PP_OK);
    PP_CHECK_NEAR(proj[0], 1.0, 1e-6);
    PP_CHECK_NEAR(proj[1], 1.9, 1e-6);
    check_weights(&bs, w, proj, 1e-6);
    /* far outside at a corner: that corner alone */
    const float r[2] = {3.0f, -2.0f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, r, w, proj), PP_OK);
    PP_CHECK_NEAR(w[1], 1.0, 1e-6);
    /* interior edges are never a projection target: sample many outside points and check
     * the projection lies on one of the 8 boundary edges */
    const int boundary[8][2] = {{0, 6}, {6, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 7}, {7, 0}};
    srand(7);
    for (int i = 0; i < 500; ++i) {
        float s[2] = {(float)rand() / (float)RAND_MAX * 4.0f - 1.0f, (float)rand() / (float)RAND_MAX * 4.0f - 1.0f};
        int inside = (s[0] >= 0 && s[0] <= 2 && s[1] >= 0 && s[1] <= 1) || (s[0] >= 0 && s[0] <= 1 && s[1] >= 0 && s[1] <= 2);
        if (inside) continue;
        PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, s, w, proj), PP_OK);
        check_weights(&bs, w, proj, 1e-5);
        double best = INFINITY, got = INFINITY;
        for (int e = 0; e < 8; ++e) {
            const float *a = &pts[boundary[e][0] * 2], *b = &pts[boundary[e][1] * 2];
            double abx = b[0] - a[0], aby = b[1] - a[1];
            for (int which = 0; which < 2; ++which) {
                const float *x = which ? proj : s;
                double t = ((x[0] - a[0]) * abx + (x[1] - a[1]) * aby) / (abx * abx + aby * aby);
                t = t < 0 ? 0 : (t > 1 ? 1 : t);
                double dx = x[0] - (a[0] + abx * t), dy = x[1] - (a[1] + aby * t);
                double d = sqrt(dx * dx + dy * dy);
                if (which) { if (d < got) got = d; }
                else if (d < best) best = d;
            }
        }
        PP_CHECK_NEAR(got, 0.0, 1e-5); /* on the boundary */
        double dd = sqrt((s[0] - proj[0]) * (s[0] - proj[0]) + (s[1] - proj[1]) * (s[1] - proj[1]));
        PP_CHECK_NEAR(dd, best, 1e-5); /* and the closest such point */
    }
}

static void test_degenerate_simplex(void) {
    /* triangle {0,1,3} is collinear (zero area): skipped, not divided by */
    const float pts[] = {0, 0, 1, 0, 0, 1, 2, 0};
    const uint32_t tris[] = {0, 1, 2, 0, 1, 3, 1, 1, 2};
    pp_blendspace bs = make_bs(2, 4, pts, 3, tris);
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 1, NULL), PP_OK);
    float w[4], proj[2];
    const float p[2] = {1.5f, 0.0f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, p, w, proj), PP_OK);
    for (int i = 0; i < 4; ++i) PP_CHECK(isfinite(w[i]));
    PP_CHECK_NEAR(w[1], 1.0, 1e-6);
    PP_CHECK_NEAR(w[3], 0.0, 0.0);
    PP_CHECK_NEAR(proj[0], 1.0, 1e-6);
    const float in[2] = {0.2f, 0.3f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, in, w, NULL), PP_OK);
    check_weights(&bs, w, in, 1e-6);
    /* only degenerate simplices: nearest point */
    const uint32_t only[] = {0, 1, 3};
    pp_blendspace d = make_bs(2, 4, pts, 1, only);
    PP_CHECK_EQ_INT(pp_blendspace_weights(&d, p, w, proj), PP_OK);
    PP_CHECK(w[1] == 1.0f || w[3] == 1.0f);
    PP_CHECK_NEAR(w[0] + w[1] + w[2] + w[3], 1.0, 1e-6);
    const float near2[2] = {1.9f, 0.3f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&d, near2, w, proj), PP_OK);
    PP_CHECK_NEAR(w[3], 1.0, 0.0);
    PP_CHECK_NEAR(proj[0], 2.0, 0.0);
    /* single point */
    pp_blendspace one = make_bs(2, 1, pts, 0, NULL);
    PP_CHECK_EQ_INT(pp_blendspace_weights(&one, p, w, NULL), PP_OK);
    PP_CHECK_NEAR(w[0], 1.0, 0.0);
}

static void test_1d(void) {
    /* points out of order, segments between neighbours */
    const float pts[] = {1.0f, 0.0f, 0.5f};
    const uint32_t segs[] = {1, 2, 2, 0};
    pp_blendspace bs = make_bs(1, 3, pts, 2, segs);
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 1, NULL), PP_OK);
    float w[3], proj[1];
    const float a[1] = {0.25f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, a, w, proj), PP_OK);
    PP_CHECK_NEAR(w[1], 0.5, 1e-6);
    PP_CHECK_NEAR(w[2], 0.5, 1e-6);
    PP_CHECK_NEAR(w[0], 0.0, 0.0);
    const float b[1] = {0.9f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, b, w, proj), PP_OK);
    PP_CHECK_NEAR(w[0], 0.8, 1e-6);
    PP_CHECK_NEAR(w[2], 0.2, 1e-6);
    const float c[1] = {1.7f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, c, w, proj), PP_OK);
    PP_CHECK_NEAR(w[0], 1.0, 1e-6);
    PP_CHECK_NEAR(proj[0], 1.0, 1e-6);
    const float d[1] = {-0.3f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, d, w, proj), PP_OK);
    PP_CHECK_NEAR(w[1], 1.0, 1e-6);
    PP_CHECK_NEAR(proj[0], 0.0, 1e-6);
    const float nanp[1] = {NAN}; /* treated as 0 */
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, nanp, w, proj), PP_OK);
    PP_CHECK_NEAR(w[1], 1.0, 1e-6);
}

static void test_3d(void) {
    const float pts[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const uint32_t tet[] = {0, 1, 2, 3};
    pp_blendspace bs = make_bs(3, 4, pts, 1, tet);
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 1, NULL), PP_OK);
    float w[4], proj[3];
    const float in[3] = {0.1f, 0.2f, 0.3f};
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, in, w, proj), PP_OK);
    PP_CHECK_NEAR(w[0], 0.4, 1e-6);
    PP_CHECK_NEAR(w[1], 0.1, 1e-6);
    PP_CHECK_NEAR(w[2], 0.2, 1e-6);
    PP_CHECK_NEAR(w[3], 0.3, 1e-6);
    const float out[3] = {1.0f, 1.0f, 1.0f}; /* closest: the slanted face's centroid */
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, out, w, proj), PP_OK);
    PP_CHECK_NEAR(w[0], 0.0, 1e-6);
    for (int k = 1; k < 4; ++k) PP_CHECK_NEAR(w[k], 1.0 / 3.0, 1e-6);
    for (int k = 0; k < 3; ++k) PP_CHECK_NEAR(proj[k], 1.0 / 3.0, 1e-6);
    const float side[3] = {-1.0f, 0.2f, 0.3f}; /* face x = 0 */
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, side, w, proj), PP_OK);
    PP_CHECK_NEAR(proj[0], 0.0, 1e-6);
    PP_CHECK_NEAR(proj[1], 0.2, 1e-6);
    PP_CHECK_NEAR(proj[2], 0.3, 1e-6);
    check_weights(&bs, w, proj, 1e-6);
    PP_CHECK_NEAR(w[1], 0.0, 1e-6);
    const float edge[3] = {2.0f, 2.0f, -1.0f}; /* closest: edge (1,0,0)-(0,1,0) midpoint */
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, edge, w, proj), PP_OK);
    PP_CHECK_NEAR(w[1], 0.5, 1e-6);
    PP_CHECK_NEAR(w[2], 0.5, 1e-6);

    /* a cube split into 5 tetrahedra (+ a degenerate flat one): random points inside reproduce */
    const float cube[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1};
    const uint32_t tets[] = {0, 1, 2, 4, 1, 2, 3, 7, 1, 4, 5, 7, 2, 4, 6, 7, 1, 2, 4, 7, 0, 1, 2, 3};
    pp_blendspace cb = make_bs(3, 8, cube, 6, tets);
    srand(5);
    for (int i = 0; i < 500; ++i) {
        float p[3];
        for (int k = 0; k < 3; ++k) p[k] = (float)rand() / (float)RAND_MAX * 2.0f - 0.5f;
        float cw[8], cp[3];
        PP_CHECK_EQ_INT(pp_blendspace_weights(&cb, p, cw, cp), PP_OK);
        for (int k = 0; k < 3; ++k) PP_CHECK_NEAR(cp[k], pp_clampf(p[k], 0.0f, 1.0f), 1e-5);
        check_weights(&cb, cw, cp, 1e-5);
    }
}

static void test_validation(void) {
    const float pts[] = {0, 0, 1, 0, 0, 1};
    uint32_t tris[] = {0, 1, 2};
    uint32_t clips[3] = {0, 1, 2};
    pp_blendspace bs = {"walkrun", 2, 3, pts, clips, 1, tris};
    pp_diag d = {0};
    float w[3];
    const float p[2] = {0.2f, 0.2f};
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 3, &d), PP_OK);
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 2, &d), PP_ERR_CORRUPT); /* clip 2 missing */
    PP_CHECK(strstr(d.message, "walkrun") != NULL);
    tris[2] = 3;
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 3, &d), PP_ERR_CORRUPT);
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, p, w, NULL), PP_ERR_INVALID_ARGUMENT);
    tris[2] = 2;
    bs.dim = 4;
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 3, &d), PP_ERR_CORRUPT);
    PP_CHECK_EQ_INT(pp_blendspace_weights(&bs, p, w, NULL), PP_ERR_INVALID_ARGUMENT);
    bs.dim = 0;
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 3, &d), PP_ERR_CORRUPT);
    bs.dim = 2;
    bs.point_count = 0;
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 3, &d), PP_ERR_CORRUPT);
    bs.point_count = 3;
    const float bad[] = {0, 0, NAN, 0, 0, 1};
    bs.points = bad;
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 3, &d), PP_ERR_CORRUPT);
    bs.points = pts;
    bs.simplex_count = PP_BLENDSPACE_MAX_SIMPLICES + 1;
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 3, &d), PP_ERR_LIMIT);
    bs.simplex_count = 1;
    bs.simplices = NULL;
    PP_CHECK_EQ_INT(pp_blendspace_validate(&bs, 3, &d), PP_ERR_CORRUPT);
    PP_CHECK_EQ_INT(pp_blendspace_validate(NULL, 3, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_blendspace_weights(NULL, p, w, NULL), PP_ERR_INVALID_ARGUMENT);
}

int main(void) {
    PP_RUN(test_inside_2d);
    PP_RUN(test_random_grid);
    PP_RUN(test_outside_lands_on_boundary);
    PP_RUN(test_degenerate_simplex);
    PP_RUN(test_1d);
    PP_RUN(test_3d);
    PP_RUN(test_validation);
    return pp_test_finish();
}
