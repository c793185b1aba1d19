/* test_cgal.c: the CGAL shim: Delaunay (1D/2D/3D), hulls, alpha shape, areas. */
#include "pp_cgal.h"
#include "pp_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double tri_area(const float *xy, const uint32_t *t) {
    const float *a = xy + 2 * t[0], *b = xy + 2 * t[1], *c = xy + 2 * t[2];
    return 0.5 * ((double)(b[0] - a[0]) * (c[1] - a[1]) - (double)(b[1] - a[1]) * (c[0] - a[0]));
}

/* barycentric "strictly inside" test */
static int tri_contains(const float *xy, const uint32_t *t, double x, double y) {
    double e[3];
    for (int i = 0; i < 3; ++i) {
        const float *a = xy + 2 * t[i], *b = xy + 2 * t[(i + 1) % 3];
        e[i] = (double)(b[0] - a[0]) * (y - a[1]) - (double)(b[1] - a[1]) * (x - a[0]);
    }
    return e[0] > 1e-9 && e[1] > 1e-9 && e[2] > 1e-9;
}

static void test_delaunay_fig3(void) {
    /* idle (0,1), walk (0.5,1), run (1,1), idle_crouched (0,0), walk_crouched (1,0) */
    const float pts[10] = {0, 1, 0.5f, 1, 1, 1, 0, 0, 1, 0};
    uint32_t *tri = NULL, n = 0;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_cgal_delaunay(2, pts, 5, NULL, &tri, &n, &diag), PP_OK);
    PP_CHECK_EQ_INT(n, 3); /* 5 points, 4 on the hull + 1 on an edge: 3 triangles */
    double sum = 0.0;
    int used[5] = {0};
    for (uint32_t i = 0; i < n; ++i) {
        double a = tri_area(pts, tri + 3 * i);
        PP_CHECK_MSG(a > 0.0, "triangle %u not CCW or degenerate (area %g)", i, a);
        sum += a;
        for (int k = 0; k < 3; ++k) used[tri[3 * i + k]] = 1;
    }
    PP_CHECK_NEAR(sum, 1.0, 1e-9); /* covers the unit square... */
    for (int k = 0; k < 5; ++k) PP_CHECK(used[k]);
    /* ...with no overlap: every interior sample point is inside exactly one triangle */
    int bad = 0;
    for (int i = 0; i < 37; ++i)
        for (int j = 0; j < 37; ++j) {
            double x = (i + 0.37) / 37.0, y = (j + 0.61) / 37.0;
            int hits = 0;
            for (uint32_t t = 0; t < n; ++t) hits += tri_contains(pts, tri + 3 * t, x, y);
            if (hits != 1) ++bad;
        }
    PP_CHECK_MSG(bad == 0, "%d sample points covered %s once", bad, "not exactly");
    /* deterministic: same input, same output */
    uint32_t *tri2 = NULL, n2 = 0;
    PP_CHECK_EQ_INT(pp_cgal_delaunay(2, pts, 5, NULL, &tri2, &n2, &diag), PP_OK);
    PP_CHECK(n2 == n && memcmp(tri, tri2, sizeof(uint32_t) * 3 * n) == 0);
    pp_free(NULL, tri);
    pp_free(NULL, tri2);
}

static void test_delaunay_1d_3d(void) {
    const float p1[4] = {1.0f, 0.0f, 0.25f, 0.6f};
    uint32_t *s = NULL, n = 0;
    PP_CHECK_EQ_INT(pp_cgal_delaunay(1, p1, 4, NULL, &s, &n, NULL), PP_OK);
    PP_CHECK_EQ_INT(n, 3);
    static const uint32_t expect1[6] = {1, 2, 2, 3, 3, 0};
    PP_CHECK(n == 3 && memcmp(s, expect1, sizeof expect1) == 0);
    pp_free(NULL, s);
    /* cube corners + centre: volume 1, positively oriented tetrahedra */
    float p3[27];
    for (int i = 0; i < 8; ++i) {
        p3[3 * i] = (float)(i & 1);
        p3[3 * i + 1] = (float)((i >> 1) & 1);
        p3[3 * i + 2] = (float)((i >> 2) & 1);
    }
    p3[24] = p3[25] = p3[26] = 0.5f;
    PP_CHECK_EQ_INT(pp_cgal_delaunay(3, p3, 9, NULL, &s, &n, NULL), PP_OK);
    double vol = 0.0;
    int neg = 0;
    for (uint32_t t = 0; t < n; ++t) {
        const float *a = p3 + 3 * s[4 * t], *b = p3 + 3 * s[4 * t + 1], *c = p3 + 3 * s[4 * t + 2],
                    *d = p3 + 3 * s[4 * t + 3];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
               w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
        double det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                     u[2] * (v[0] * w[1] - v[1] * w[0]);
        if (det <= 0.0) ++neg;
        vol += det / 6.0;
    }
    PP_CHECK_EQ_INT(neg, 0);
    PP_CHECK_NEAR(vol, 1.0, 1e-9);
    pp_free(NULL, s);
}

static void test_delaunay_errors(void) {
    uint32_t *s = (uint32_t *)0x1, n = 77;
    pp_diag diag = {0};
    const float dup[8] = {0, 0, 1, 0, 0, 1, 1, 0};
    PP_CHECK_EQ_INT(pp_cgal_delaunay(2, dup, 4, NULL, &s, &n, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(diag.message, "points 1 and 3 coincide") != NULL);
    PP_CHECK(s == (uint32_t *)0x1 && n == 77); /* nothing written */
    const float line[6] = {0, 0, 1, 1, 2, 2};
    PP_CHECK_EQ_INT(pp_cgal_delaunay(2, line, 3, NULL, &s, &n, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(diag.message, "collinear") != NULL);
    const float nan_pts[6] = {0, 0, 1, NAN, 0, 1};
    PP_CHECK_EQ_INT(pp_cgal_delaunay(2, nan_pts, 3, NULL, &s, &n, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(diag.message, "point 1") != NULL);
    const float plane[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    PP_CHECK_EQ_INT(pp_cgal_delaunay(3, plane, 4, NULL, &s, &n, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_cgal_delaunay(4, plane, 4, NULL, &s, &n, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_cgal_delaunay(2, dup, 2, NULL, &s, &n, &diag), PP_ERR_INVALID_ARGUMENT);
}

static unsigned rng_state = 99u;
static float frand(void) {
    rng_state = rng_state * 1664525u + 1013904223u;
    return (float)(rng_state >> 8) / 16777216.0f;
}

static void test_hull_2d(void) {
    float pts[400];
    for (int i = 0; i < 200; ++i) {
        float r = sqrtf(frand()), a = 6.2831853f * frand();
        pts[2 * i] = 2.0f + 3.0f * r * cosf(a);
        pts[2 * i + 1] = -1.0f + r * sinf(a);
    }
    uint32_t *h = NULL, n = 0;
    PP_CHECK_EQ_INT(pp_cgal_convex_hull_2d(pts, 200, NULL, &h, &n, NULL), PP_OK);
    PP_CHECK(n >= 3 && n < 200);
    PP_CHECK(pp_cgal_polygon_area(pts, h, n) > 0.0); /* CCW */
    int outside = 0;
    for (int k = 0; k < 200; ++k)
        for (uint32_t e = 0; e < n; ++e) {
            const float *a = pts + 2 * h[e], *b = pts + 2 * h[(e + 1) % n];
            double cr = (double)(b[0] - a[0]) * (pts[2 * k + 1] - a[1]) - (double)(b[1] - a[1]) * (pts[2 * k] - a[0]);
            if (cr < -1e-6) ++outside;
        }
    PP_CHECK_MSG(outside == 0, "%d point/edge pairs outside the hull", outside);
    pp_free(NULL, h);
    const float sq[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    PP_CHECK_NEAR(pp_cgal_polygon_area(sq, NULL, 4), 1.0, 1e-12);
    const uint32_t rev[4] = {3, 2, 1, 0};
    PP_CHECK_NEAR(pp_cgal_polygon_area(sq, rev, 4), -1.0, 1e-12);
    const float line[6] = {0, 0, 1, 1, 2, 2};
    PP_CHECK_EQ_INT(pp_cgal_convex_hull_2d(line, 3, NULL, &h, &n, NULL), PP_ERR_INVALID_ARGUMENT);
}

static void test_hull_3d(void) {
    float pts[300];
    for (int i = 0; i < 100; ++i) {
        pts[3 * i] = frand() * 2.0f;
        pts[3 * i + 1] = frand();
        pts[3 * i + 2] = frand() * 0.5f;
    }
    uint32_t *t = NULL, n = 0;
    PP_CHECK_EQ_INT(pp_cgal_convex_hull_3d(pts, 100, NULL, &t, &n, NULL), PP_OK);
    PP_CHECK(n >= 4);
    int outside = 0;
    for (uint32_t f = 0; f < n; ++f) {
        const float *a = pts + 3 * t[3 * f], *b = pts + 3 * t[3 * f + 1], *c = pts + 3 * t[3 * f + 2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double nn[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        for (int k = 0; k < 100; ++k) {
            double d = nn[0] * (pts[3 * k] - a[0]) + nn[1] * (pts[3 * k + 1] - a[1]) + nn[2] * (pts[3 * k + 2] - a[2]);
            if (d > 1e-6) ++outside; /* outward normals: every point on the inner side */
        }
    }
    PP_CHECK_MSG(outside == 0, "%d point/face pairs outside the 3D hull", outside);
    pp_free(NULL, t);
    const float plane[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    PP_CHECK_EQ_INT(pp_cgal_convex_hull_3d(plane, 4, NULL, &t, &n, NULL), PP_ERR_INVALID_ARGUMENT);
}

static void test_alpha_and_boundary(void) {
    /* an L of grid points (spacing 0.1): concave shape, hull adds the notch */
    float pts[2 * 400];
    uint32_t n = 0;
    for (int i = 0; i <= 20; ++i)
        for (int j = 0; j <= 20; ++j) {
            if (i > 8 && j > 8) continue;
            pts[2 * n] = (float)i * 0.1f;
            pts[2 * n + 1] = (float)j * 0.1f;
            ++n;
        }
    uint32_t *poly = NULL, pc = 0, *h = NULL, hc = 0;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_cgal_alpha_shape_2d(pts, n, 0.0f, NULL, &poly, &pc, &diag), PP_OK);
    PP_CHECK_EQ_INT(pp_cgal_convex_hull_2d(pts, n, NULL, &h, &hc, NULL), PP_OK);
    double a_alpha = pp_cgal_polygon_area(pts, poly, pc), a_hull = pp_cgal_polygon_area(pts, h, hc);
    double a_l = 4.0 - 1.2 * 1.2; /* 2x2 square minus the 1.2x1.2 notch */
    printf("  L shape: alpha %.4f hull %.4f true %.4f\n", a_alpha, a_hull, a_l);
    PP_CHECK(a_alpha > 0.0);
    PP_CHECK_NEAR(a_alpha, a_l, 0.05 * a_l);
    PP_CHECK(a_hull > a_alpha * 1.2);
    pp_free(NULL, poly);
    pp_free(NULL, h);

    uint32_t *b = NULL, bc = 0;
    PP_CHECK_EQ_INT(pp_cgal_grid_boundary_2d(5, 4, NULL, &b, &bc, NULL), PP_OK);
    PP_CHECK_EQ_INT(bc, 2 * (5 + 4) - 4);
    int seen[20] = {0}, bad = 0;
    for (uint32_t i = 0; i < bc; ++i) {
        if (seen[b[i]]++) ++bad;
        uint32_t a0 = b[i], a1 = b[(i + 1) % bc];
        int dx = abs((int)(a0 % 5) - (int)(a1 % 5)), dy = abs((int)(a0 / 5) - (int)(a1 / 5));
        if (dx + dy != 1) ++bad; /* consecutive boundary probes are grid neighbours */
        int interior = (a0 % 5 != 0 && a0 % 5 != 4 && a0 / 5 != 0 && a0 / 5 != 3);
        bad += interior;
    }
    PP_CHECK_EQ_INT(bad, 0);
    pp_free(NULL, b);
    PP_CHECK_EQ_INT(pp_cgal_grid_boundary_2d(1, 4, NULL, &b, &bc, NULL), PP_ERR_INVALID_ARGUMENT);
}

static void test_hull_excess(void) {
    /* probe grid image = a quarter annulus (radii 1..2): concave, known area */
    enum { NX = 33, NY = 33 };
    static float xy[NX * NY * 2];
    for (int j = 0; j < NY; ++j)
        for (int i = 0; i < NX; ++i) {
            float a = 1.5707963f * (float)i / (NX - 1), r = 1.0f + (float)j / (NY - 1);
            xy[2 * (j * NX + i)] = r * cosf(a);
            xy[2 * (j * NX + i) + 1] = r * sinf(a);
        }
    pp_cgal_area_stats st;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_cgal_hull_excess_2d(xy, NX, NY, 1024, &st, &diag), PP_OK);
    /* the probe region is the polygonal annulus (chords, not arcs) */
    double seg = 1.5707963 / (NX - 1), region = 0.5 * (4.0 - 1.0) * sin(seg) * (NX - 1);
    uint32_t *h = NULL, hc = 0;
    PP_CHECK_EQ_INT(pp_cgal_convex_hull_2d(xy, NX * NY, NULL, &h, &hc, NULL), PP_OK);
    double hull = pp_cgal_polygon_area(xy, h, hc);
    pp_free(NULL, h);
    printf("  quarter annulus: hull %.4f region %.4f (true %.4f) excess %.1f%%\n", st.hull_area, st.region_area,
           region, 100.0 * st.excess_ratio);
    PP_CHECK_NEAR(st.hull_area, hull, 1e-9);
    PP_CHECK_NEAR(st.region_area, region, 0.01 * region);
    PP_CHECK_NEAR(st.excess_area, hull - region, 0.02 * (hull - region));
    /* a convex image (shear) adds nothing */
    for (int j = 0; j < NY; ++j)
        for (int i = 0; i < NX; ++i) {
            xy[2 * (j * NX + i)] = (float)i / (NX - 1) + 0.3f * (float)j / (NY - 1);
            xy[2 * (j * NX + i) + 1] = (float)j / (NY - 1);
        }
    PP_CHECK_EQ_INT(pp_cgal_hull_excess_2d(xy, NX, NY, 0, &st, &diag), PP_OK);
    PP_CHECK_NEAR(st.hull_area, 1.0, 1e-6);
    PP_CHECK(st.excess_ratio < 0.002);
    PP_CHECK_EQ_INT(pp_cgal_hull_excess_2d(xy, 1, NY, 0, &st, &diag), PP_ERR_INVALID_ARGUMENT);
}

int main(void) {
    PP_RUN(test_delaunay_fig3);
    PP_RUN(test_delaunay_1d_3d);
    PP_RUN(test_delaunay_errors);
    PP_RUN(test_hull_2d);
    PP_RUN(test_hull_3d);
    PP_RUN(test_alpha_and_boundary);
    PP_RUN(test_hull_excess);
    return pp_test_finish();
}
