/* test_lookup.c: IDW lookup tables, dense grids, borders and their pack sections. */
#include "fixtures.h"
#include "pp_lookup.h"
#include "pp_lookup_build.h"
#include "pp_pack.h"
#include "pp_pack_write.h"
#include "pp_pose.h"
#include "pp_test.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A realistic non-linear 2D table: axis 0 ground speed measured from blends (grows
 * faster than linearly in p_vel and less when crouched), axis 1 linear phone height. */
static void speed_model(float pv, float ph, float *u) {
    float stand = 0.55f + 0.45f * ph;                /* crouched blends are slower */
    u[0] = stand * (2.2f * pv + 1.6f * pv * pv * pv); /* idle 0, walk ~1.3, run ~3.8 m/s */
    u[1] = 0.3f + ph * (1.2f - 0.3f);                 /* linear axis [0.3, 1.2] m */
}

typedef struct table_fixture {
    pp_lookup_table t;
    float *p, *u, *grid, *warp, *shear;
} table_fixture;

static void make_table(table_fixture *f, uint32_t n, uint32_t g) {
    memset(f, 0, sizeof *f);
    pp_lookup_table *t = &f->t;
    t->dim = 2;
    t->axes[0].kind = PP_LOOKUP_AXIS_SPEED;
    t->axes[1].kind = PP_LOOKUP_AXIS_LINEAR;
    t->axes[1].a = 0.3f;
    t->axes[1].b = 1.2f;
    t->power = PP_LOOKUP_DEFAULT_POWER;
    t->density[0] = t->density[1] = n;
    f->p = malloc(sizeof(float) * n * n * 2);
    f->u = malloc(sizeof(float) * n * n * 2);
    t->probe_count = pp_lookup_grid_points(2, t->density, f->p);
    PP_CHECK_EQ_INT(t->probe_count, n * n);
    for (uint32_t k = 0; k < t->probe_count; ++k) speed_model(f->p[2 * k], f->p[2 * k + 1], f->u + 2 * k);
    t->probe_p = f->p;
    t->probe_u = f->u;
    pp_lookup_compute_range(t);
    if (g) {
        t->grid_size[0] = t->grid_size[1] = g;
        f->warp = malloc(sizeof(float) * 2 * PP_LOOKUP_DEFAULT_WARP_KNOTS);
        f->shear = malloc(sizeof(float) * 2 * g);
        PP_CHECK_EQ_INT(pp_lookup_build_grid_map(t, PP_LOOKUP_DEFAULT_WARP_KNOTS, f->warp, f->shear), PP_OK);
        PP_CHECK(t->warp == f->warp && t->shear == f->shear && t->shear_axis == 0);
        size_t cells = pp_lookup_grid_cell_count(t);
        PP_CHECK_EQ_INT(cells, (size_t)g * g);
        f->grid = malloc(sizeof(float) * cells * 2);
        /* filled in two uneven pieces (the bake's way): the split must not matter */
        size_t ss = pp_lookup_resample_scratch_size(t);
        void *scratch = malloc(ss);
        PP_CHECK_EQ_INT(pp_lookup_resample_binned(t, 0, cells / 3, f->grid, scratch, ss), PP_OK);
        PP_CHECK_EQ_INT(pp_lookup_resample_binned(t, cells / 3, cells - cells / 3, f->grid + (cells / 3) * 2, scratch, ss),
                        PP_OK);
        free(scratch);
        t->grid_p = f->grid;
    }
}

static void free_table(table_fixture *f) {
    free(f->p);
    free(f->u);
    free(f->grid);
    free(f->warp);
    free(f->shear);
}

static void test_exact_hit(void) {
    table_fixture f;
    make_table(&f, 33, 0);
    PP_CHECK_EQ_INT(pp_lookup_validate(&f.t, NULL), PP_OK);
    int bad = 0;
    for (uint32_t k = 0; k < f.t.probe_count; ++k) {
        float p[2];
        PP_CHECK_EQ_INT(pp_lookup_idw(&f.t, f.u + 2 * k, p), PP_OK);
        if (p[0] != f.p[2 * k] || p[1] != f.p[2 * k + 1]) ++bad;
    }
    PP_CHECK_MSG(bad == 0, "%d probes do not return their own p* at their u*", bad);
    /* near (not at) a probe, the result is close to, but not bit-identical with, p*_k */
    float u[2] = {f.u[2 * 500] + 1e-4f, f.u[2 * 500 + 1]}, p[2];
    PP_CHECK_EQ_INT(pp_lookup_idw(&f.t, u, p), PP_OK);
    PP_CHECK_NEAR(p[0], f.p[1000], 0.01);
    free_table(&f);
}

static void test_idw_stable_scales(void) {
    /* 9 points in the unit square with values; the same layout scaled by s must give the
     * same result for q = 7, whatever s (naive 1/d^7 over- or underflows). */
    float pts[18], vals[9], ref = 0.0f;
    for (int i = 0; i < 9; ++i) {
        pts[2 * i] = (float)(i % 3) * 0.5f;
        pts[2 * i + 1] = (float)(i / 3) * 0.5f;
        vals[i] = (float)(i * i) / 64.0f;
    }
    const float q0[2] = {0.31f, 0.77f};
    PP_CHECK_EQ_INT(pp_lookup_idw_points(2, 9, pts, 1, vals, 7.0f, q0, &ref), PP_OK);
    PP_CHECK(ref > 0.0f && ref < 1.0f);
    const float scales[] = {1e-36f, 1e-20f, 1e-8f, 1e8f, 1e20f, 1e36f};
    for (size_t s = 0; s < sizeof scales / sizeof scales[0]; ++s) {
        float sp[18], sq[2], out = -1.0f;
        for (int i = 0; i < 18; ++i) sp[i] = pts[i] * scales[s];
        sq[0] = q0[0] * scales[s];
        sq[1] = q0[1] * scales[s];
        PP_CHECK_EQ_INT(pp_lookup_idw_points(2, 9, sp, 1, vals, 7.0f, sq, &out), PP_OK);
        PP_CHECK_MSG(isfinite(out) && fabsf(out - ref) <= 1e-5f, "scale %g: %.9g vs %.9g", (double)scales[s],
                     (double)out, (double)ref);
    }
    /* a query a hair's breadth from a point gets (almost exactly) that point's value */
    float near_q[2] = {0.5f + 1e-30f, 0.5f}, out = 0.0f;
    near_q[0] = nextafterf(0.5f, 1.0f);
    PP_CHECK_EQ_INT(pp_lookup_idw_points(2, 9, pts, 1, vals, 7.0f, near_q, &out), PP_OK);
    PP_CHECK_NEAR(out, vals[4], 1e-6);
    /* huge distance spread: one point very near, others astronomically far */
    float far_pts[6] = {0.0f, 0.0f, 1e30f, 0.0f, -1e30f, 1e30f}, far_vals[3] = {0.25f, 1.0f, 0.75f};
    float fq[2] = {1e-20f, 0.0f};
    PP_CHECK_EQ_INT(pp_lookup_idw_points(2, 3, far_pts, 1, far_vals, 7.0f, fq, &out), PP_OK);
    PP_CHECK_NEAR(out, 0.25, 1e-6);
    /* midway between two points: equal weights */
    float two[4] = {0.0f, 0.0f, 2.0f, 0.0f}, two_v[2] = {0.0f, 1.0f}, mid[2] = {1.0f, 0.0f};
    PP_CHECK_EQ_INT(pp_lookup_idw_points(2, 2, two, 1, two_v, 7.0f, mid, &out), PP_OK);
    PP_CHECK_NEAR(out, 0.5, 1e-6);
    /* bad input is refused, output untouched */
    float nanq[2] = {NAN, 0.0f};
    out = 123.0f;
    PP_CHECK_EQ_INT(pp_lookup_idw_points(2, 9, pts, 1, vals, 7.0f, nanq, &out), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(out == 123.0f);
    PP_CHECK_EQ_INT(pp_lookup_idw_points(2, 9, pts, 1, vals, 0.0f, q0, &out), PP_ERR_INVALID_ARGUMENT);
}

static void test_grid_vs_exact(void) {
    table_fixture f;
    make_table(&f, 33, pp_lookup_default_grid_size(2));
    PP_CHECK_EQ_INT(pp_lookup_validate(&f.t, NULL), PP_OK);
    /* fine sample of the feasible set: blends between the probes, mapped through the model */
    double max_err = 0.0, sum = 0.0;
    int n = 0;
    for (int i = 0; i <= 150; ++i)
        for (int j = 0; j <= 150; ++j) {
            float u[2], pe[2], pg[2];
            speed_model((float)i / 150.0f, (float)j / 150.0f, u);
            PP_CHECK_EQ_INT(pp_lookup_idw(&f.t, u, pe), PP_OK);
            PP_CHECK_EQ_INT(pp_lookup_grid(&f.t, u, pg), PP_OK);
            for (int a = 0; a < 2; ++a) {
                double e = fabs((double)pe[a] - (double)pg[a]);
                if (e > max_err) max_err = e;
                sum += e;
            }
            ++n;
        }
    printf("  grid %ux%u vs exact IDW over %d samples: max %.5f mean %.6f\n", f.t.grid_size[0],
           f.t.grid_size[1], n, max_err, sum / (2.0 * n));
    PP_CHECK_MSG(max_err <= 0.01, "dense grid error %.5f > 0.01", max_err);
    /* the lookup inverts the model: p(u(p)) ~ p (the IDW is only as good as the probes) */
    float u[2], p[2];
    speed_model(0.4f, 0.6f, u);
    PP_CHECK_EQ_INT(pp_lookup_query(&f.t, u, p), PP_OK);
    PP_CHECK_NEAR(p[0], 0.4, 0.03);
    PP_CHECK_NEAR(p[1], 0.6, 1e-6); /* linear axis: exact map */
    /* outside the box: clamped, finite */
    float far[2] = {100.0f, -5.0f};
    PP_CHECK_EQ_INT(pp_lookup_grid(&f.t, far, p), PP_OK);
    PP_CHECK(p[0] >= 0.0f && p[0] <= 1.0f && p[1] == 0.0f);
    float nanu[2] = {NAN, 0.5f};
    p[0] = 7.0f;
    PP_CHECK_EQ_INT(pp_lookup_grid(&f.t, nanu, p), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_lookup_idw(&f.t, nanu, p), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(p[0] == 7.0f);
    /* resampling in one piece gives identical bytes to the two-piece fill */
    size_t cells = pp_lookup_grid_cell_count(&f.t);
    size_t ss = pp_lookup_resample_scratch_size(&f.t);
    void *scratch = malloc(ss);
    float *binned = malloc(sizeof(float) * cells * 2);
    PP_CHECK_EQ_INT(pp_lookup_resample_binned(&f.t, 0, cells, binned, scratch, ss), PP_OK);
    PP_CHECK(memcmp(binned, f.grid, sizeof(float) * cells * 2) == 0);
    PP_CHECK_EQ_INT(pp_lookup_resample_binned(&f.t, 0, cells, binned, scratch, ss - 1), PP_ERR_INVALID_ARGUMENT);
    /* the binned (bake) resampling agrees with the exact one within its cutoff bound:
     * three stretches of the grid (bottom rows, middle, top) compared sample by sample */
    const size_t nb = 3000, starts[3] = {0, cells / 2 - nb / 2, cells - nb};
    float *exact = malloc(sizeof(float) * nb * 2);
    double bmax = 0.0;
    for (int r = 0; r < 3; ++r) {
        PP_CHECK_EQ_INT(pp_lookup_resample(&f.t, starts[r], nb, exact), PP_OK);
        for (size_t i = 0; i < nb * 2; ++i)
            bmax = fmax(bmax, fabs((double)binned[starts[r] * 2 + i] - (double)exact[i]));
    }
    PP_CHECK_MSG(bmax <= 1089 * PP_LOOKUP_RESAMPLE_CUTOFF, "binned vs exact resample: %.3g", bmax);
    printf("  binned vs exact resample: max %.3g\n", bmax);
    free(exact);
    free(scratch);
    free(binned);
    free_table(&f);
}

static void test_1d_and_3d(void) {
    /* 1D: u = 3 p^2 + p */
    float p1[9], u1[9];
    pp_lookup_table t;
    memset(&t, 0, sizeof t);
    t.dim = 1;
    t.power = 7.0f;
    t.density[0] = 9;
    t.probe_count = pp_lookup_grid_points(1, t.density, p1);
    for (int k = 0; k < 9; ++k) u1[k] = 3.0f * p1[k] * p1[k] + p1[k];
    t.probe_p = p1;
    t.probe_u = u1;
    pp_lookup_compute_range(&t);
    PP_CHECK_NEAR(t.u_max[0], 4.0, 1e-6);
    PP_CHECK_EQ_INT(pp_lookup_validate(&t, NULL), PP_OK);
    float prev = -1.0f, p;
    for (int i = 0; i <= 100; ++i) {
        float u = 4.0f * (float)i / 100.0f;
        PP_CHECK_EQ_INT(pp_lookup_idw(&t, &u, &p), PP_OK);
        PP_CHECK_MSG(p >= prev - 1e-6f, "1D IDW not monotone at u=%g", (double)u);
        prev = p;
    }
    /* 3D: u = p (identity) on a 5^3 grid, trilinear dense grid */
    float *p3 = malloc(sizeof(float) * 125 * 3), *g3 = malloc(sizeof(float) * 9 * 9 * 9 * 3);
    memset(&t, 0, sizeof t);
    t.dim = 3;
    t.power = 7.0f;
    t.density[0] = t.density[1] = t.density[2] = 5;
    t.probe_count = pp_lookup_grid_points(3, t.density, p3);
    PP_CHECK_EQ_INT(t.probe_count, 125);
    t.probe_p = p3;
    t.probe_u = p3;
    pp_lookup_compute_range(&t);
    t.grid_size[0] = t.grid_size[1] = t.grid_size[2] = 9;
    PP_CHECK_EQ_INT(pp_lookup_resample(&t, 0, 729, g3), PP_OK);
    t.grid_p = g3;
    PP_CHECK_EQ_INT(pp_lookup_validate(&t, NULL), PP_OK);
    float u3[3] = {0.5f, 0.25f, 0.75f}, o[3];
    PP_CHECK_EQ_INT(pp_lookup_grid(&t, u3, o), PP_OK); /* on grid nodes that are probes */
    PP_CHECK_NEAR(o[0], 0.5, 1e-6);
    PP_CHECK_NEAR(o[1], 0.25, 1e-6);
    PP_CHECK_NEAR(o[2], 0.75, 1e-6);
    float u4[3] = {0.3f, 0.6f, 0.9f};
    PP_CHECK_EQ_INT(pp_lookup_query(&t, u4, o), PP_OK);
    PP_CHECK_NEAR(o[0], 0.3, 0.07);
    PP_CHECK_NEAR(o[2], 0.9, 0.07);
    free(p3);
    free(g3);
}

/* ---- borders -------------------------------------------------------------------- */

static double seg_dist(const float *a, const float *b, const float *q) {
    double ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey;
    double t = l2 > 0 ? ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / l2 : 0.0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    double dx = a[0] + t * ex - q[0], dy = a[1] + t * ey - q[1];
    return sqrt(dx * dx + dy * dy);
}

static double poly_dist(const float *v, uint32_t n, const float *q) {
    double best = INFINITY;
    for (uint32_t i = 0; i < n; ++i) {
        double d = seg_dist(v + 2 * i, v + 2 * ((i + 1) % n), q);
        if (d < best) best = d;
    }
    return best;
}

static void test_border_2d(void) {
    /* an L-shaped (concave) feasible set in u = (speed m/s, height m), CCW */
    static const float v[12] = {0.0f, 0.3f, 3.0f, 0.3f, 3.0f, 0.7f, 1.5f, 0.7f, 1.5f, 1.2f, 0.0f, 1.2f};
    pp_lookup_border b;
    memset(&b, 0, sizeof b);
    b.dim = 2;
    b.kind = PP_BORDER_PROBE_BOUNDARY;
    b.speed_axis = 0;
    b.u_min[0] = 0.0f;
    b.u_max[0] = 3.0f;
    b.u_min[1] = 0.3f;
    b.u_max[1] = 1.2f;
    b.vertex_count = 6;
    b.vertices = v;
    PP_CHECK_EQ_INT(pp_lookup_border_validate(&b, NULL), PP_OK);
    /* inside points unchanged */
    float in[3][2] = {{1.0f, 1.0f}, {2.5f, 0.5f}, {0.1f, 0.31f}};
    for (int i = 0; i < 3; ++i) {
        pp_border_projection pr;
        PP_CHECK_EQ_INT(pp_lookup_border_project(&b, in[i], &pr), PP_OK);
        PP_CHECK(pr.inside);
        PP_CHECK(pr.u[0] == in[i][0] && pr.u[1] == in[i][1]);
        PP_CHECK(pr.speed_factor == 1.0f);
        PP_CHECK(pp_lookup_border_contains(&b, in[i]));
    }
    /* outside points (incl. inside the notch of the L) land on the border, nearest, factor >= 1 */
    int checked = 0;
    unsigned seed = 12345u;
    for (int i = 0; i < 400; ++i) {
        seed = seed * 1664525u + 1013904223u;
        float q[2] = {-1.0f + 6.0f * (float)(seed >> 8) / 16777216.0f, 0.0f};
        seed = seed * 1664525u + 1013904223u;
        q[1] = -0.2f + 2.0f * (float)(seed >> 8) / 16777216.0f;
        pp_border_projection pr;
        PP_CHECK_EQ_INT(pp_lookup_border_project(&b, q, &pr), PP_OK);
        if (pr.inside) continue;
        ++checked;
        /* on the border (in normalised units: here scales 1/3 and 1/0.9) */
        float n_u[2] = {pr.u[0] / 3.0f, (pr.u[1] - 0.3f) / 0.9f};
        float nv[12];
        for (int k = 0; k < 6; ++k) {
            nv[2 * k] = v[2 * k] / 3.0f;
            nv[2 * k + 1] = (v[2 * k + 1] - 0.3f) / 0.9f;
        }
        PP_CHECK_MSG(poly_dist(nv, 6, n_u) < 1e-5, "projection of (%g,%g) is off the border",
                     (double)q[0], (double)q[1]);
        PP_CHECK(pp_lookup_border_contains(&b, pr.u));
        /* nearest: no border point closer (distance equals the polygon distance) */
        float n_q[2] = {q[0] / 3.0f, (q[1] - 0.3f) / 0.9f};
        PP_CHECK_NEAR(pr.distance, poly_dist(nv, 6, n_q), 1e-5);
        PP_CHECK(pr.speed_factor >= 1.0f);
        if (q[0] > pr.u[0] && pr.u[0] > 0.01f)
            PP_CHECK_NEAR(pr.speed_factor, fminf(q[0] / pr.u[0], PP_LOOKUP_MAX_SPEED_FACTOR), 1e-4);
    }
    PP_CHECK(checked > 100);
    /* too fast at walking height: projected to speed 3 at the same height, factor 5/3 */
    float fast[2] = {5.0f, 0.5f};
    pp_border_projection pr;
    PP_CHECK_EQ_INT(pp_lookup_border_project(&b, fast, &pr), PP_OK);
    PP_CHECK(!pr.inside);
    PP_CHECK_NEAR(pr.u[0], 3.0, 1e-5);
    PP_CHECK_NEAR(pr.u[1], 0.5, 1e-5);
    PP_CHECK_NEAR(pr.speed_factor, 5.0 / 3.0, 1e-5);
    float bad[2] = {INFINITY, 0.5f};
    PP_CHECK_EQ_INT(pp_lookup_border_project(&b, bad, &pr), PP_ERR_INVALID_ARGUMENT);
}

static void test_border_1d_3d(void) {
    static const float iv[2] = {0.0f, 4.0f};
    pp_lookup_border b;
    memset(&b, 0, sizeof b);
    b.dim = 1;
    b.speed_axis = 0;
    b.u_max[0] = 4.0f;
    b.vertex_count = 2;
    b.vertices = iv;
    PP_CHECK_EQ_INT(pp_lookup_border_validate(&b, NULL), PP_OK);
    pp_border_projection pr;
    float u = 6.0f;
    PP_CHECK_EQ_INT(pp_lookup_border_project(&b, &u, &pr), PP_OK);
    PP_CHECK(!pr.inside && pr.u[0] == 4.0f);
    PP_CHECK_NEAR(pr.speed_factor, 1.5, 1e-6);
    u = -1.0f;
    PP_CHECK_EQ_INT(pp_lookup_border_project(&b, &u, &pr), PP_OK);
    PP_CHECK(!pr.inside && pr.u[0] == 0.0f && pr.speed_factor == 1.0f);
    u = 2.0f;
    PP_CHECK_EQ_INT(pp_lookup_border_project(&b, &u, &pr), PP_OK);
    PP_CHECK(pr.inside && pr.u[0] == 2.0f);

    /* 3D: the unit cube [0,1]^3 (12 triangles, outward) */
    static const float cv[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    static const uint32_t ct[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                    2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3};
    memset(&b, 0, sizeof b);
    b.dim = 3;
    b.speed_axis = 0;
    b.u_max[0] = b.u_max[1] = b.u_max[2] = 1.0f;
    b.vertex_count = 8;
    b.vertices = cv;
    b.triangle_count = 12;
    b.triangles = ct;
    PP_CHECK_EQ_INT(pp_lookup_border_validate(&b, NULL), PP_OK);
    float inside[3] = {0.5f, 0.2f, 0.9f};
    PP_CHECK_EQ_INT(pp_lookup_border_project(&b, inside, &pr), PP_OK);
    PP_CHECK(pr.inside && pr.u[0] == 0.5f && pr.u[2] == 0.9f);
    float out3[3] = {2.0f, 0.5f, 0.5f};
    PP_CHECK_EQ_INT(pp_lookup_border_project(&b, out3, &pr), PP_OK);
    PP_CHECK(!pr.inside);
    PP_CHECK_NEAR(pr.u[0], 1.0, 1e-6);
    PP_CHECK_NEAR(pr.u[1], 0.5, 1e-6);
    PP_CHECK_NEAR(pr.speed_factor, 2.0, 1e-5);
    float corner[3] = {1.5f, 1.5f, -0.5f};
    PP_CHECK_EQ_INT(pp_lookup_border_project(&b, corner, &pr), PP_OK);
    PP_CHECK_NEAR(pr.u[0], 1.0, 1e-6);
    PP_CHECK_NEAR(pr.u[1], 1.0, 1e-6);
    PP_CHECK_NEAR(pr.u[2], 0.0, 1e-6);
    PP_CHECK(pp_lookup_border_contains(&b, pr.u));
    /* bad triangle index */
    static const uint32_t bt[36] = {0, 2, 9};
    b.triangles = bt;
    PP_CHECK_EQ_INT(pp_lookup_border_validate(&b, NULL), PP_ERR_CORRUPT);
}

/* ---- sections ------------------------------------------------------------------- */

static void *aligned_copy(const void *src, size_t n) {
    void *d = malloc(n ? n : 4);
    if (n) memcpy(d, src, n);
    return d;
}

static void test_lookup_section(void) {
    table_fixture f;
    make_table(&f, 4, 5);
    f.t.blendspace = 3;
    pp_diag diag = {0};
    size_t size = 0;
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, NULL, 0, &size, &diag), PP_OK);
    PP_CHECK(size > 0);
    uint8_t *bytes = malloc(size);
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, bytes, size - 1, &size, &diag), PP_ERR_LIMIT);
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, bytes, size, &size, &diag), PP_OK);
    pp_lookup_table back[2];
    uint32_t count = 0;
    PP_CHECK_EQ_INT(pp_lookup_parse(bytes, size, back, 2, &count, &diag), PP_OK);
    PP_CHECK_EQ_INT(count, 1);
    PP_CHECK_EQ_INT(back[0].blendspace, 3);
    PP_CHECK_EQ_INT(back[0].probe_count, 16);
    PP_CHECK(back[0].axes[1].kind == PP_LOOKUP_AXIS_LINEAR && back[0].axes[1].b == 1.2f);
    PP_CHECK(memcmp(back[0].probe_u, f.u, sizeof(float) * 32) == 0);
    PP_CHECK(memcmp(back[0].grid_p, f.grid, sizeof(float) * 50) == 0);
    PP_CHECK(pp_lookup_find(back, 1, 3) == &back[0] && pp_lookup_find(back, 1, 0) == NULL);
    /* same query through the parsed view */
    float u[2] = {1.0f, 0.8f}, a[2], b2[2];
    PP_CHECK_EQ_INT(pp_lookup_query(&f.t, u, a), PP_OK);
    PP_CHECK_EQ_INT(pp_lookup_query(&back[0], u, b2), PP_OK);
    PP_CHECK(a[0] == b2[0] && a[1] == b2[1]);
    /* capacity too small */
    PP_CHECK_EQ_INT(pp_lookup_parse(bytes, size, back, 0, &count, &diag), PP_ERR_LIMIT);
    /* every truncation rejected */
    int accepted = 0;
    for (size_t n = 0; n < size; ++n) {
        void *c = aligned_copy(bytes, n);
        pp_result r = pp_lookup_parse(c, n, back, 2, &count, &diag);
        if (r == PP_OK) ++accepted;
        else if (r != PP_ERR_TRUNCATED && r != PP_ERR_CORRUPT) ++accepted;
        free(c);
    }
    PP_CHECK_MSG(accepted == 0, "%d truncations accepted or mis-coded", accepted);
    /* NaN in every float of the payload arrays (after the 16 + 112 header bytes) rejected */
    int nan_ok = 0;
    for (size_t off = 16 + 112; off + 4 <= size; off += 4) {
        uint8_t *c = aligned_copy(bytes, size);
        float nanv = NAN;
        memcpy(c + off, &nanv, 4);
        if (pp_lookup_parse(c, size, back, 2, &count, &diag) != PP_ERR_CORRUPT) ++nan_ok;
        free(c);
    }
    PP_CHECK_MSG(nan_ok == 0, "%d NaN positions accepted", nan_ok);
    /* NaN/garbage in header floats (axis ranges, power, u range) rejected */
    static const size_t header_floats[] = {16 + 12 + 12 + 4, 16 + 12 + 36, 16 + 12 + 36 + 4 + 12 + 4};
    for (size_t i = 0; i < 3; ++i) {
        uint8_t *c = aligned_copy(bytes, size);
        float nanv = NAN;
        memcpy(c + header_floats[i], &nanv, 4);
        PP_CHECK_EQ_INT(pp_lookup_parse(c, size, back, 2, &count, &diag), PP_ERR_CORRUPT);
        free(c);
    }
    /* wrong version, trailing bytes */
    uint8_t *c = malloc(size + 4);
    memcpy(c, bytes, size);
    c[0] = 9;
    PP_CHECK_EQ_INT(pp_lookup_parse(c, size, back, 2, &count, &diag), PP_ERR_VERSION);
    PP_CHECK(strstr(diag.message, "re-bake") != NULL);
    c[0] = 1;
    memset(c + size, 0, 4);
    PP_CHECK_EQ_INT(pp_lookup_parse(c, size + 4, back, 2, &count, &diag), PP_ERR_CORRUPT);
    /* huge probe count does not overflow */
    uint32_t huge = 0xFFFFFFFFu;
    memcpy(c + 16 + 64, &huge, 4);
    PP_CHECK(pp_lookup_parse(c, size, back, 2, &count, &diag) != PP_OK);
    free(c);
    /* encode refuses an invalid table (NaN u) */
    f.u[3] = NAN;
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, NULL, 0, &size, &diag), PP_ERR_INVALID_ARGUMENT);
    free(bytes);
    free_table(&f);
}

static void test_border_section(void) {
    static const float cv[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    static const uint32_t ct[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                    2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3};
    static const float pv[8] = {0, 0, 2, 0, 2, 1, 0, 1};
    pp_lookup_border bs[2];
    memset(bs, 0, sizeof bs);
    bs[0].dim = 2;
    bs[0].blendspace = 0;
    bs[0].speed_axis = 0;
    bs[0].u_max[0] = 2.0f;
    bs[0].u_max[1] = 1.0f;
    bs[0].vertex_count = 4;
    bs[0].vertices = pv;
    bs[1].dim = 3;
    bs[1].blendspace = 1;
    bs[1].speed_axis = -1;
    bs[1].u_max[0] = bs[1].u_max[1] = bs[1].u_max[2] = 1.0f;
    bs[1].vertex_count = 8;
    bs[1].vertices = cv;
    bs[1].triangle_count = 12;
    bs[1].triangles = ct;
    pp_diag diag = {0};
    size_t size = 0;
    PP_CHECK_EQ_INT(pp_lookup_border_encode(bs, 2, NULL, 0, &size, &diag), PP_OK);
    uint8_t *bytes = malloc(size);
    PP_CHECK_EQ_INT(pp_lookup_border_encode(bs, 2, bytes, size, &size, &diag), PP_OK);
    pp_lookup_border back[2];
    uint32_t count = 0;
    PP_CHECK_EQ_INT(pp_lookup_border_parse(bytes, size, back, 2, &count, &diag), PP_OK);
    PP_CHECK_EQ_INT(count, 2);
    PP_CHECK_EQ_INT(back[1].triangle_count, 12);
    PP_CHECK_EQ_INT(back[1].speed_axis, -1);
    PP_CHECK(memcmp(back[1].triangles, ct, sizeof ct) == 0);
    PP_CHECK(pp_lookup_border_find(back, 2, 1) == &back[1]);
    int accepted = 0;
    for (size_t n = 0; n < size; ++n) {
        void *c = aligned_copy(bytes, n);
        pp_result r = pp_lookup_border_parse(c, n, back, 2, &count, &diag);
        if (r != PP_ERR_TRUNCATED && r != PP_ERR_CORRUPT) ++accepted;
        free(c);
    }
    PP_CHECK_MSG(accepted == 0, "%d border truncations accepted or mis-coded", accepted);
    /* NaN in any vertex coordinate */
    size_t first_v0 = 16 + 52, nan_ok = 0;
    for (size_t k = 0; k < 8; ++k) {
        uint8_t *c = aligned_copy(bytes, size);
        float nanv = NAN;
        memcpy(c + first_v0 + 4 * k, &nanv, 4);
        if (pp_lookup_border_parse(c, size, back, 2, &count, &diag) != PP_ERR_CORRUPT) ++nan_ok;
        free(c);
    }
    PP_CHECK_EQ_INT(nan_ok, 0);
    /* out-of-range triangle index in the second border */
    uint8_t *c = aligned_copy(bytes, size);
    size_t tri0 = size - 36 * 4;
    uint32_t big = 8;
    memcpy(c + tri0, &big, 4);
    PP_CHECK_EQ_INT(pp_lookup_border_parse(c, size, back, 2, &count, &diag), PP_ERR_CORRUPT);
    PP_CHECK(strstr(diag.message, "vertex 8") != NULL);
    free(c);
    free(bytes);
}

/* Random byte corruption: never a crash; whatever parses is valid and answers queries. */
static void test_section_random_corruption(void) {
    table_fixture f;
    make_table(&f, 5, 6);
    size_t size = 0;
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, NULL, 0, &size, NULL), PP_OK);
    uint8_t *bytes = malloc(size), *c = malloc(size);
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, bytes, size, &size, NULL), PP_OK);
    unsigned seed = 777u;
    int parsed = 0, rejected = 0;
    for (int it = 0; it < 3000; ++it) {
        memcpy(c, bytes, size);
        seed = seed * 1664525u + 1013904223u;
        int flips = 1 + (int)((seed >> 12) % 4u);
        for (int k = 0; k < flips; ++k) {
            seed = seed * 1664525u + 1013904223u;
            size_t at = (seed >> 8) % size;
            seed = seed * 1664525u + 1013904223u;
            c[at] ^= (uint8_t)(1u + ((seed >> 16) % 255u));
        }
        pp_lookup_table t;
        uint32_t count = 0;
        pp_diag diag = {0};
        pp_result r = pp_lookup_parse(c, size, &t, 1, &count, &diag);
        if (r != PP_OK) {
            ++rejected;
            PP_CHECK(diag.message[0] != '\0');
            continue;
        }
        ++parsed;
        PP_CHECK_EQ_INT(pp_lookup_validate(&t, NULL), PP_OK);
        float u[2] = {1.0f, 0.7f}, p[2] = {-1.0f, -1.0f};
        PP_CHECK_EQ_INT(pp_lookup_query(&t, u, p), PP_OK);
        PP_CHECK(p[0] >= 0.0f && p[0] <= 1.0f && p[1] >= 0.0f && p[1] <= 1.0f);
    }
    PP_CHECK(rejected > 0);
    printf("  random corruption: %d rejected, %d still valid\n", rejected, parsed);
    free(bytes);
    free(c);
    free_table(&f);
}


/* Linear nodal functions (pp_lookup.h): a 1D probe table of a non-linear map u = f(p).
 * The paper's constant form with q = 7 is a staircase in u (p climbs in probe-spacing
 * steps); the linear form follows f^-1 within a small fraction of the spacing, keeps the
 * exact-hit rule and has no steps. Both through the exact IDW and the dense grid. */
static float f_1d(float p) { return 2.2f * p + 1.6f * p * p * p; }

static void nodal_1d_errors(uint32_t nodal, double *max_err, double *max_step, double *true_step, bool grid) {
    enum { N = 17, G = 1024 };
    float p[N], u[N], gp[G], warp[PP_LOOKUP_DEFAULT_WARP_KNOTS];
    pp_lookup_table t;
    memset(&t, 0, sizeof t);
    t.dim = 1;
    t.axes[0].kind = PP_LOOKUP_AXIS_SPEED;
    t.power = 7.0f;
    t.nodal = nodal;
    t.density[0] = N;
    t.density[1] = t.density[2] = 1;
    t.probe_count = pp_lookup_grid_points(1, t.density, p);
    for (uint32_t k = 0; k < N; ++k) u[k] = f_1d(p[k]);
    t.probe_p = p;
    t.probe_u = u;
    pp_lookup_compute_range(&t);
    if (grid) {
        t.grid_size[0] = G;
        PP_CHECK_EQ_INT(pp_lookup_build_grid_map(&t, PP_LOOKUP_DEFAULT_WARP_KNOTS, warp, NULL), PP_OK);
        size_t ss = pp_lookup_resample_scratch_size(&t);
        void *scratch = malloc(ss);
        PP_CHECK_EQ_INT(pp_lookup_resample_binned(&t, 0, G, gp, scratch, ss), PP_OK);
        free(scratch);
        t.grid_p = gp;
    }
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_lookup_validate(&t, &d), PP_OK);
    *max_err = *max_step = *true_step = 0.0;
    float prev = 0.0f, prev_true = 0.0f;
    const int S = 4000;
    for (int i = 0; i <= S; ++i) {
        float uq = f_1d(1.0f) * (float)i / (float)S, out = 0.0f;
        PP_CHECK_EQ_INT(pp_lookup_query(&t, &uq, &out), PP_OK);
        /* the true inverse by bisection */
        float lo = 0.0f, hi = 1.0f;
        for (int it = 0; it < 40; ++it) {
            float mid = 0.5f * (lo + hi);
            if (f_1d(mid) < uq) lo = mid; else hi = mid;
        }
        float truth = 0.5f * (lo + hi);
        double e = fabs((double)(out - truth));
        if (e > *max_err) *max_err = e;
        if (i > 0 && fabs((double)(out - prev)) > *max_step) *max_step = fabs((double)(out - prev));
        if (i > 0 && fabs((double)(truth - prev_true)) > *true_step) *true_step = fabs((double)(truth - prev_true));
        prev = out;
        prev_true = truth;
    }
    /* exact hits return the probe */
    float out = 0.0f;
    if (!grid) {
        PP_CHECK_EQ_INT(pp_lookup_idw(&t, &u[5], &out), PP_OK);
        PP_CHECK(out == p[5]);
    }
}

static void test_nodal_linear(void) {
    double ec, sc, el, sl, ts;
    for (int grid = 0; grid <= 1; ++grid) {
        nodal_1d_errors(PP_LOOKUP_NODAL_CONSTANT, &ec, &sc, &ts, grid != 0);
        nodal_1d_errors(PP_LOOKUP_NODAL_LINEAR, &el, &sl, &ts, grid != 0);
        printf("  1D %s: constant max error %.4f, max step %.5f | linear %.4f, %.5f | true max step %.5f "
               "(probe spacing %.4f)\n", grid ? "grid " : "exact", ec, sc, el, sl, ts, 1.0 / 16.0);
        /* the staircase: errors of a good part of a probe spacing, slopes several times
         * the true one between the plateaus */
        PP_CHECK(ec > 0.15 / 16.0 && sc > 3.0 * ts);
        PP_CHECK_MSG(el < 0.1 * ec, "linear error %.5f vs constant %.5f", el, ec);
        PP_CHECK_MSG(sl < 0.4 * sc && sl < 2.5 * ts, "linear step %.5f vs constant %.5f, true %.5f", sl, sc, ts);
    }
    /* 2D, the realistic model with a linear height axis: error against the model's
     * inverse on a fine sample inside the feasible region */
    table_fixture fc, fl;
    make_table(&fc, 9, 0);
    make_table(&fl, 9, 0);
    fl.t.nodal = PP_LOOKUP_NODAL_LINEAR;
    double e2c = 0.0, e2l = 0.0;
    for (int i = 1; i < 40; ++i)
        for (int j = 0; j <= 10; ++j) {
            float pv = (float)i / 40.0f, ph = (float)j / 10.0f, u[2], a[2], b[2];
            speed_model(pv, ph, u);
            PP_CHECK_EQ_INT(pp_lookup_idw(&fc.t, u, a), PP_OK);
            PP_CHECK_EQ_INT(pp_lookup_idw(&fl.t, u, b), PP_OK);
            e2c = fmax(e2c, fabs((double)(a[0] - pv)));
            e2l = fmax(e2l, fabs((double)(b[0] - pv)));
            PP_CHECK(fabsf(b[1] - ph) < 1e-5f); /* linear axis: exact map */
        }
    printf("  2D exact: p_vel max error constant %.4f, linear %.4f (probe spacing %.4f)\n", e2c, e2l, 1.0 / 8.0);
    PP_CHECK_MSG(e2l < 0.25 * e2c, "2D linear %.5f vs constant %.5f", e2l, e2c);
    /* a bad nodal kind is refused */
    fl.t.nodal = 7;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_lookup_validate(&fl.t, &d), PP_ERR_CORRUPT);
    PP_CHECK(strstr(d.message, "nodal") != NULL);
    free_table(&fc);
    free_table(&fl);
}

/* Section v3 carries the nodal word (entry offset 112) and the sync word (116); a v2
 * section (no sync word) loads as phase-synced, a v1 section (neither) as constant and
 * phase-synced; either word out of range is corrupt; version 4 is from the future. */
static uint8_t *drop_word(const uint8_t *bytes, size_t size, size_t entry_off, uint32_t version) {
    uint8_t *c = aligned_copy(bytes, size);
    memmove(c + 16 + entry_off, c + 16 + entry_off + 4, size - (16 + entry_off + 4));
    memcpy(c, &version, 4);
    uint32_t esize;
    memcpy(&esize, c + 16, 4);
    esize -= 4;
    memcpy(c + 16, &esize, 4);
    return c;
}

static void test_lookup_section_versions(void) {
    table_fixture f;
    make_table(&f, 4, 5);
    f.t.nodal = PP_LOOKUP_NODAL_LINEAR;
    f.t.sync = PP_SYNC_CONTACTS;
    pp_diag diag = {0};
    size_t size = 0;
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, NULL, 0, &size, &diag), PP_OK);
    uint8_t *bytes = malloc(size);
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, bytes, size, &size, &diag), PP_OK);
    uint32_t word;
    memcpy(&word, bytes, 4);
    PP_CHECK_EQ_INT(word, 4);
    pp_lookup_table back[1];
    uint32_t count = 0;
    PP_CHECK_EQ_INT(pp_lookup_parse(bytes, size, back, 1, &count, &diag), PP_OK);
    PP_CHECK_EQ_INT(back[0].nodal, PP_LOOKUP_NODAL_LINEAR);
    PP_CHECK_EQ_INT(back[0].sync, PP_SYNC_CONTACTS);
    PP_CHECK_EQ_INT(back[0].grid_encoding, PP_LOOKUP_GRID_F32);
    /* nodal word (entry offset 112), sync word (116) and grid encoding word (120) out of range */
    for (int k = 0; k < 3; ++k) {
        uint8_t *c = aligned_copy(bytes, size);
        word = 2;
        memcpy(c + 16 + 112 + 4 * k, &word, 4);
        PP_CHECK_EQ_INT(pp_lookup_parse(c, size, back, 1, &count, &diag), PP_ERR_CORRUPT);
        PP_CHECK_MSG(strstr(diag.message, k == 2 ? "encoding" : k ? "sync" : "nodal") != NULL, "%s", diag.message);
        free(c);
    }
    /* the same table as a v3 section: no grid encoding word (f32 grid) */
    uint8_t *v3 = drop_word(bytes, size, 120, 3);
    PP_CHECK_EQ_INT(pp_lookup_parse(v3, size - 4, back, 1, &count, &diag), PP_OK);
    PP_CHECK_EQ_INT(back[0].sync, PP_SYNC_CONTACTS);
    PP_CHECK_EQ_INT(back[0].grid_encoding, PP_LOOKUP_GRID_F32);
    PP_CHECK(back[0].grid_p != NULL && back[0].grid_q == NULL);
    free(bytes);
    bytes = v3;
    size -= 4;
    /* the same table as a v2 section: no sync word */
    uint8_t *v2 = drop_word(bytes, size, 116, 2);
    PP_CHECK_EQ_INT(pp_lookup_parse(v2, size - 4, back, 1, &count, &diag), PP_OK);
    PP_CHECK_EQ_INT(back[0].nodal, PP_LOOKUP_NODAL_LINEAR);
    PP_CHECK_EQ_INT(back[0].sync, PP_SYNC_PHASE);
    PP_CHECK(memcmp(back[0].probe_u, f.u, sizeof(float) * 32) == 0);
    /* and as a v1 section: neither word */
    uint8_t *v1 = drop_word(v2, size - 4, 112, 1);
    PP_CHECK_EQ_INT(pp_lookup_parse(v1, size - 8, back, 1, &count, &diag), PP_OK);
    PP_CHECK_EQ_INT(back[0].nodal, PP_LOOKUP_NODAL_CONSTANT);
    PP_CHECK_EQ_INT(back[0].sync, PP_SYNC_PHASE);
    PP_CHECK_EQ_INT(back[0].probe_count, 16);
    PP_CHECK(memcmp(back[0].probe_u, f.u, sizeof(float) * 32) == 0);
    /* version 5 is from the future */
    word = 5;
    memcpy(v1, &word, 4);
    PP_CHECK_EQ_INT(pp_lookup_parse(v1, size - 8, back, 1, &count, &diag), PP_ERR_VERSION);
    free(v1);
    free(v2);
    free(bytes);
    free_table(&f);
}

/* LOOK v4's 16-bit grid: only the measured axis stored, in steps of 1/65535; the parsed
 * table answers every query exactly as the bake's float table rounded to those steps; about
 * a quarter of the f32 grid's bytes; truncations, a bad encoding and nonzero padding refused. */
static void test_lookup_u16_grid(void) {
    table_fixture f;
    make_table(&f, 9, 7); /* 49 samples: an odd count, so the last word is padded */
    pp_diag diag = {0};
    size_t size32 = 0, size = 0;
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, NULL, 0, &size32, &diag), PP_OK);
    f.t.grid_encoding = PP_LOOKUP_GRID_U16;
    PP_CHECK_EQ_INT(pp_lookup_grid_stored_axes(&f.t), 1); /* axis 1 is linear */
    pp_lookup_grid_quantize(&f.t, f.grid);
    PP_CHECK_EQ_INT(pp_lookup_validate(&f.t, &diag), PP_OK);
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, NULL, 0, &size, &diag), PP_OK);
    /* 49 * 2 floats against 25 words */
    PP_CHECK_EQ_INT(size32 - size, 4u * (49u * 2u - 25u));
    uint8_t *bytes = malloc(size);
    PP_CHECK_EQ_INT(pp_lookup_encode(&f.t, 1, bytes, size, &size, &diag), PP_OK);
    pp_lookup_table back[1];
    uint32_t count = 0;
    PP_CHECK_EQ_INT(pp_lookup_parse(bytes, size, back, 1, &count, &diag), PP_OK);
    PP_CHECK_EQ_INT(back[0].grid_encoding, PP_LOOKUP_GRID_U16);
    PP_CHECK(back[0].grid_p == NULL && back[0].grid_q != NULL && pp_lookup_has_grid(&back[0]));
    int differ = 0;
    for (int i = 0; i <= 40; ++i)
        for (int k = 0; k <= 10; ++k) {
            float u[2] = {-0.1f + 1.8f * (float)i / 40.0f, 0.2f + 1.1f * (float)k / 10.0f}, a[2], b[2];
            PP_CHECK_EQ_INT(pp_lookup_query(&f.t, u, a), PP_OK);
            PP_CHECK_EQ_INT(pp_lookup_query(&back[0], u, b), PP_OK);
            differ += a[0] != b[0] || a[1] != b[1];
        }
    PP_CHECK_MSG(differ == 0, "%d queries differ between the bake's table and the parsed 16-bit one", differ);
    /* re-encoding the parsed table gives the same bytes */
    uint8_t *again = malloc(size);
    size_t size2 = 0;
    PP_CHECK_EQ_INT(pp_lookup_encode(&back[0], 1, again, size, &size2, &diag), PP_OK);
    PP_CHECK(size2 == size && memcmp(again, bytes, size) == 0);
    free(again);
    int accepted = 0;
    for (size_t n = 0; n < size; ++n) {
        void *c = aligned_copy(bytes, n);
        pp_result r = pp_lookup_parse(c, n, back, 1, &count, &diag);
        if (r != PP_ERR_TRUNCATED && r != PP_ERR_CORRUPT) ++accepted;
        free(c);
    }
    PP_CHECK_MSG(accepted == 0, "%d truncations of the 16-bit table accepted or mis-coded", accepted);
    /* the pad half-word after the 49th sample: grid starts after header + probes */
    size_t grid_at = 16 + 124 + 2 * 81 * 2 * 4;
    uint8_t *c = aligned_copy(bytes, size);
    c[grid_at + 49 * 2] = 1;
    PP_CHECK_EQ_INT(pp_lookup_parse(c, size, back, 1, &count, &diag), PP_ERR_CORRUPT);
    PP_CHECK_MSG(strstr(diag.message, "padding") != NULL, "%s", diag.message);
    free(c);
    /* in a pack: the loader's section, parsed and queried like the bare bytes. The pack is
     * also the fuzz seed tests/fuzz/corpus/pack/look-v4-u16.pack (written to the build tree;
     * the committed copy is this output) */
    pp_fixture *fx = pp_fixture_create(&(pp_fixture_desc){.joint_count = 12});
    pp_pack_writer *w = NULL;
    PP_CHECK(fx != NULL);
    if (fx && pp_pack_writer_create(NULL, &w, &diag) == PP_OK) {
        const void *pb = NULL;
        size_t pn = 0;
        PP_CHECK_EQ_INT(pp_pack_writer_set_skeleton(w, &fx->skeleton, &diag), PP_OK);
        PP_CHECK_EQ_INT(pp_pack_writer_add_section(w, PP_SECTION_LOOKUP, bytes, size, 0, &diag), PP_OK);
        PP_CHECK_EQ_INT(pp_pack_writer_finish(w, &pb, &pn, &diag), PP_OK);
        pp_pack *pk = NULL;
        PP_CHECK_MSG(pb && pp_pack_load_memory(pb, pn, NULL, &pk, &diag) == PP_OK, "%s", diag.message);
        uint64_t ln = 0;
        const void *look = pk ? pp_pack_section(pk, PP_SECTION_LOOKUP, &ln) : NULL;
        PP_CHECK(look && ln == size && pp_lookup_parse(look, (size_t)ln, back, 1, &count, &diag) == PP_OK);
        FILE *seed = fopen(PP_BINARY_DIR "/look-v4-u16.pack", "wb");
        if (seed && pb) fwrite(pb, 1, pn, seed);
        if (seed) fclose(seed);
        pp_pack_destroy(pk);
        pp_pack_writer_destroy(w);
    }
    pp_fixture_destroy(fx);
    /* a 16-bit grid without a measured axis has nothing to store */
    pp_lookup_table lin = f.t;
    lin.axes[0] = lin.axes[1];
    PP_CHECK_EQ_INT(pp_lookup_validate(&lin, &diag), PP_ERR_CORRUPT);
    free(bytes);
    free_table(&f);
}

int main(void) {
    PP_RUN(test_exact_hit);
    PP_RUN(test_lookup_u16_grid);
    PP_RUN(test_idw_stable_scales);
    PP_RUN(test_grid_vs_exact);
    PP_RUN(test_1d_and_3d);
    PP_RUN(test_border_2d);
    PP_RUN(test_border_1d_3d);
    PP_RUN(test_lookup_section);
    PP_RUN(test_border_section);
    PP_RUN(test_section_random_corruption);
    PP_RUN(test_nodal_linear);
    PP_RUN(test_lookup_section_versions);
    return pp_test_finish();
}
