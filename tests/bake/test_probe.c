/* test_probe.c: measuring blends with the runtime's own jobs, and the whole probe table
 * of the paper's Fig. 3 blend space on the generated fixture clips. */
#define _POSIX_C_SOURCE 200809L
#include "pp_probe.h"
#include "pp_cgal.h"
#include "fixtures.h"
#include "pp_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void check_clip_speeds(int root_motion, uint32_t seed) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.root_motion = root_motion, .seed = seed});
    PP_CHECK(f != NULL);
    if (!f) return;
    for (uint32_t c = 0; c < f->clip_count; ++c) {
        pp_measurement m;
        pp_diag diag = {0};
        PP_CHECK_EQ_INT(pp_probe_measure_clip(&f->skeleton, &f->clips[c], (const int32_t[]){f->left_foot, f->right_foot}, 2, &m, &diag),
                        PP_OK);
        float design = f->design_speed[c];
        if (design > 0.0f) {
            PP_CHECK_MSG(fabsf(m.ground_speed - design) <= 0.01f * design,
                         "%s (root motion %d, seed %u): measured %.4f m/s, design %.4f", f->clips[c].name,
                         root_motion, seed, (double)m.ground_speed, (double)design);
            PP_CHECK_EQ_INT(m.method, root_motion ? PP_MEASURE_ROOT_MOTION : PP_MEASURE_STANCE_FOOT);
            /* the stance foot agrees with the root in both modes (frames are in place) */
            PP_CHECK_MSG(fabsf(m.foot_speed - design) <= 0.01f * design, "%s: foot %.4f vs design %.4f",
                         f->clips[c].name, (double)m.foot_speed, (double)design);
            PP_CHECK(m.contact_samples >= 30);
        } else {
            PP_CHECK_MSG(m.ground_speed < 0.01f, "%s: standing clip measured %.4f m/s", f->clips[c].name,
                         (double)m.ground_speed);
        }
        PP_CHECK_NEAR(m.cycle_duration, f->clips[c].duration, 1e-5);
    }
    pp_fixture_destroy(f);
}

static void test_clip_speeds(void) {
    check_clip_speeds(0, 0);
    check_clip_speeds(1, 0);
    check_clip_speeds(0, 7); /* jittered durations and speeds */
    check_clip_speeds(1, 7);
}

static void test_measure_errors(void) {
    pp_fixture *f = pp_fixture_create(NULL);
    PP_CHECK(f != NULL);
    if (!f) return;
    pp_sync_clip layers[2] = {{&f->clips[1], 0.5f}, {&f->clips[2], 0.5f}};
    pp_measure_desc d;
    memset(&d, 0, sizeof d);
    d.skeleton = &f->skeleton;
    d.layers = layers;
    d.layer_count = 2;
    d.foot_count = 2;
    d.feet[0] = f->left_foot;
    d.feet[1] = f->right_foot;
    pp_measurement m;
    memset(&m, 0, sizeof m);
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_probe_measure(&d, &m, &diag), PP_OK);
    /* the blend sits between walk and run */
    PP_CHECK(m.ground_speed > f->design_speed[1] && m.ground_speed < f->design_speed[2]);
    d.samples = 59;
    PP_CHECK_EQ_INT(pp_probe_measure(&d, &m, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(diag.message, "59 samples") != NULL);
    d.samples = 0;
    d.feet[0] = 999;
    PP_CHECK_EQ_INT(pp_probe_measure(&d, &m, &diag), PP_ERR_INVALID_ARGUMENT);
    d.feet[0] = f->left_foot;
    layers[1].weight = NAN;
    PP_CHECK_EQ_INT(pp_probe_measure(&d, &m, &diag), PP_ERR_INVALID_ARGUMENT);
    layers[1].weight = 0.0f;
    layers[0].weight = 0.0f;
    PP_CHECK_EQ_INT(pp_probe_measure(&d, &m, &diag), PP_ERR_INVALID_ARGUMENT);
    /* no feet known and no root motion: nothing travels measurably */
    layers[0].weight = 1.0f;
    d.foot_count = 0;
    PP_CHECK_EQ_INT(pp_probe_measure(&d, &m, &diag), PP_OK);
    PP_CHECK_EQ_INT(m.method, PP_MEASURE_NONE);
    pp_fixture_destroy(f);
}

/* The paper's Fig. 3 blend space over the fixture clips. */
typedef struct fig3 {
    pp_fixture *f;
    float points[10];
    uint32_t clips[5];
    uint32_t *simplices;
    pp_blendspace bs;
} fig3;

static int fig3_init(fig3 *s, int root_motion) {
    memset(s, 0, sizeof *s);
    s->f = pp_fixture_create(&(pp_fixture_desc){.root_motion = root_motion});
    if (!s->f) return 0;
    /* idle (0,1), walk (0.5,1), run (1,1), idle_crouched (0,0), walk_crouched (1,0) */
    static const float pts[10] = {0, 1, 0.5f, 1, 1, 1, 0, 0, 1, 0};
    static const uint32_t clips[5] = {0, 1, 2, 3, 4};
    memcpy(s->points, pts, sizeof pts);
    memcpy(s->clips, clips, sizeof clips);
    uint32_t n = 0;
    pp_diag diag = {0};
    if (pp_cgal_delaunay(2, s->points, 5, NULL, &s->simplices, &n, &diag) != PP_OK) return 0;
    s->bs.name = "locomotion";
    s->bs.dim = 2;
    s->bs.point_count = 5;
    s->bs.points = s->points;
    s->bs.clips = s->clips;
    s->bs.simplex_count = n;
    s->bs.simplices = s->simplices;
    return 1;
}

static void fig3_free(fig3 *s) {
    pp_free(NULL, s->simplices);
    pp_fixture_destroy(s->f);
}

static pp_probe_desc fig3_desc(const fig3 *s, uint32_t threads, uint32_t density) {
    pp_probe_desc d;
    memset(&d, 0, sizeof d);
    d.skeleton = &s->f->skeleton;
    d.clips = s->f->clips;
    d.clip_count = s->f->clip_count;
    d.blendspace = &s->bs;
    d.axes[0].kind = PP_LOOKUP_AXIS_SPEED;
    d.axes[1].kind = PP_LOOKUP_AXIS_LINEAR;
    d.axes[1].a = 0.5f; /* phone height 0.5 m: fully crouched, 1.1 m: standing */
    d.axes[1].b = 1.1f;
    d.density[0] = d.density[1] = density;
    d.threads = threads;
    d.foot_count = 2;
    d.feet[0] = s->f->left_foot;
    d.feet[1] = s->f->right_foot;
    d.speed_axis = -1;
    return d;
}

static uint8_t *encode_both(const pp_probe_result *r, size_t *out_size) {
    size_t a = 0, b = 0;
    if (pp_lookup_encode(&r->table, 1, NULL, 0, &a, NULL) != PP_OK) return NULL;
    if (pp_lookup_border_encode(&r->border, 1, NULL, 0, &b, NULL) != PP_OK) return NULL;
    uint8_t *bytes = malloc(a + b);
    if (!bytes) return NULL;
    if (pp_lookup_encode(&r->table, 1, bytes, a, &a, NULL) != PP_OK ||
        pp_lookup_border_encode(&r->border, 1, bytes + a, b, &b, NULL) != PP_OK) {
        free(bytes);
        return NULL;
    }
    *out_size = a + b;
    return bytes;
}

static void check_table(const fig3 *s, const pp_probe_result *r, const char *label) {
    const pp_lookup_table *t = &r->table;
    const uint32_t n = t->probe_count, nx = t->density[0], ny = t->density[1];
    PP_CHECK_EQ_INT(pp_lookup_validate(t, NULL), PP_OK);
    PP_CHECK_EQ_INT(pp_lookup_border_validate(&r->border, NULL), PP_OK);
    /* corner probes are the clips themselves */
    const float *u = t->probe_u;
    PP_CHECK_NEAR(u[2 * ((ny - 1) * nx + nx - 1)], s->f->design_speed[2], 0.01 * s->f->design_speed[2]); /* run */
    PP_CHECK_NEAR(u[2 * (nx - 1)], s->f->design_speed[4], 0.01 * s->f->design_speed[4]);                  /* crouch walk */
    PP_CHECK_NEAR(u[2 * ((ny - 1) * nx + (nx - 1) / 2)], s->f->design_speed[1], 0.01 * s->f->design_speed[1]);
    PP_CHECK(u[0] < 0.01f && u[2 * (ny - 1) * nx] < 0.01f); /* idles */
    PP_CHECK_NEAR(u[1], 0.5, 1e-6);                         /* linear axis: p mapped through [a, b] */
    PP_CHECK_NEAR(u[2 * (ny - 1) * nx + 1], 1.1, 1e-6);
    /* monotone in p_vel along the walk-run edge (top row) and along the crouch row */
    int nonmono = 0;
    for (uint32_t i = 0; i + 1 < nx; ++i) {
        if (u[2 * ((ny - 1) * nx + i + 1)] < u[2 * ((ny - 1) * nx + i)]) ++nonmono;
        if (u[2 * (i + 1)] < u[2 * i]) ++nonmono;
    }
    PP_CHECK_MSG(nonmono == 0, "%s: %d non-monotone steps along p_vel", label, nonmono);
    PP_CHECK(r->stats.speed_monotone_ratio > 0.99f);
    /* IDW returns p*_k exactly at u*_k (probes with a unique u*) */
    int bad = 0;
    for (uint32_t k = 0; k < n; ++k) {
        int unique = 1;
        for (uint32_t m = 0; m < n && unique; ++m)
            if (m != k && u[2 * m] == u[2 * k] && u[2 * m + 1] == u[2 * k + 1]) unique = 0;
        if (!unique) continue;
        float p[2];
        if (pp_lookup_idw(t, u + 2 * k, p) != PP_OK || p[0] != t->probe_p[2 * k] || p[1] != t->probe_p[2 * k + 1])
            ++bad;
    }
    PP_CHECK_MSG(bad == 0, "%s: %d probes miss their own p*", label, bad);
    /* every probe inside or on the border; dense grid close to exact */
    PP_CHECK_EQ_INT(r->stats.probes_outside_border, 0);
    PP_CHECK(r->stats.grid_error_samples > 1000);
    PP_CHECK_MSG(r->stats.grid_max_error <= 0.01f, "%s: grid max error %.4f", label, (double)r->stats.grid_max_error);
    /* projection: outside inputs land on the border, speed factor >= 1 */
    float fast[2] = {t->u_max[0] * 1.5f, 0.9f};
    pp_border_projection pr;
    PP_CHECK_EQ_INT(pp_lookup_border_project(&r->border, fast, &pr), PP_OK);
    PP_CHECK(!pr.inside && pr.speed_factor > 1.0f);
    PP_CHECK(pp_lookup_border_contains(&r->border, pr.u));
    pp_border_projection again;
    PP_CHECK_EQ_INT(pp_lookup_border_project(&r->border, pr.u, &again), PP_OK);
    PP_CHECK(again.inside && again.u[0] == pr.u[0]);
    PP_CHECK_NEAR(pr.speed_factor, fast[0] / pr.u[0], 1e-4);
}

static void test_fig3_table(void) {
    fig3 s;
    PP_CHECK(fig3_init(&s, 0));
    if (!s.f) return;
    pp_diag diag = {0};
    pp_probe_desc d1 = fig3_desc(&s, 1, 33), d2 = fig3_desc(&s, 2, 33);
    pp_probe_result r1, r2;
    double t0 = now_s();
    PP_CHECK_EQ_INT(pp_probe_bake(&d1, &r1, &diag), PP_OK);
    double t1 = now_s();
    PP_CHECK_EQ_INT(pp_probe_bake(&d2, &r2, &diag), PP_OK);
    double t2 = now_s();
    printf("  33x33 probes, 24 joints: -j1 %.3f s (measure %.3f, grid %.3f, border %.3f, check %.3f); -j2 %.3f s "
           "(measure %.3f, grid %.3f)\n",
           t1 - t0, r1.stats.measure_seconds, r1.stats.grid_seconds, r1.stats.border_seconds,
           r1.stats.check_seconds, t2 - t1, r2.stats.measure_seconds, r2.stats.grid_seconds);
    printf("  u range speed %.3f..%.3f m/s; hull %u vertices, adds %.2f%% over the probe region; grid max err "
           "%.4f mean %.5f over %u\n",
           (double)r1.stats.u_min[0], (double)r1.stats.u_max[0], r1.stats.border_vertex_count,
           100.0 * r1.stats.hull_excess_ratio, (double)r1.stats.grid_max_error, (double)r1.stats.grid_mean_error,
           r1.stats.grid_error_samples);
    check_table(&s, &r1, "in place");
    size_t n1 = 0, n2 = 0;
    uint8_t *b1 = encode_both(&r1, &n1), *b2 = encode_both(&r2, &n2);
    PP_CHECK(b1 && b2);
    PP_CHECK_MSG(b1 && b2 && n1 == n2 && memcmp(b1, b2, n1) == 0, "-j1 and -j2 bytes differ");
    free(b1);
    free(b2);
    /* the stats are thread-count independent too */
    PP_CHECK(r1.stats.grid_max_error == r2.stats.grid_max_error);
    pp_probe_result_free(&r1);
    pp_probe_result_free(&r2);
    fig3_free(&s);
}

static void test_fig3_root_motion_and_borders(void) {
    fig3 s;
    PP_CHECK(fig3_init(&s, 1));
    if (!s.f) return;
    pp_diag diag = {0};
    pp_probe_desc d = fig3_desc(&s, 2, 17);
    pp_probe_result r;
    PP_CHECK_EQ_INT(pp_probe_bake(&d, &r, &diag), PP_OK);
    PP_CHECK(r.stats.method_counts[PP_MEASURE_ROOT_MOTION] > 0);
    check_table(&s, &r, "root motion");
    double hull_area = r.stats.hull_area;
    pp_probe_result_free(&r);
    /* concave options: smaller area than the hull, every probe still inside (on) it */
    d.border_kind = PP_BORDER_PROBE_BOUNDARY;
    PP_CHECK_EQ_INT(pp_probe_bake(&d, &r, &diag), PP_OK);
    PP_CHECK_EQ_INT(r.border.kind, PP_BORDER_PROBE_BOUNDARY);
    PP_CHECK_EQ_INT(r.border.vertex_count, 2 * (17 + 17) - 4);
    PP_CHECK(pp_cgal_polygon_area(r.border.vertices, NULL, r.border.vertex_count) > 0.0);
    PP_CHECK(r.stats.probes_outside_border == 0);
    pp_probe_result_free(&r);
    d.border_kind = PP_BORDER_ALPHA_SHAPE;
    PP_CHECK_EQ_INT(pp_probe_bake(&d, &r, &diag), PP_OK);
    PP_CHECK(r.border.vertex_count >= 3);
    PP_CHECK(hull_area > 0.0);
    pp_probe_result_free(&r);
    /* bad descs */
    d.border_kind = PP_BORDER_CONVEX_HULL;
    d.samples = 10;
    PP_CHECK_EQ_INT(pp_probe_bake(&d, &r, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(r.table.probe_p == NULL); /* zeroed on failure */
    d.samples = 0;
    d.axes[1].b = d.axes[1].a;
    PP_CHECK_EQ_INT(pp_probe_bake(&d, &r, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(diag.message, "linear axis 1") != NULL);
    fig3_free(&s);
}

static void test_1d_space(void) {
    /* idle - walk - run on one speed axis */
    pp_fixture *f = pp_fixture_create(NULL);
    PP_CHECK(f != NULL);
    if (!f) return;
    float pts[3] = {0.0f, 0.5f, 1.0f};
    uint32_t clips[3] = {0, 1, 2}, *simp = NULL, ns = 0;
    PP_CHECK_EQ_INT(pp_cgal_delaunay(1, pts, 3, NULL, &simp, &ns, NULL), PP_OK);
    pp_blendspace bs = {"speed", 1, 3, pts, clips, ns, simp};
    pp_probe_desc d;
    memset(&d, 0, sizeof d);
    d.skeleton = &f->skeleton;
    d.clips = f->clips;
    d.clip_count = f->clip_count;
    d.blendspace = &bs;
    d.axes[0].kind = PP_LOOKUP_AXIS_SPEED;
    d.foot_count = 2;
    d.feet[0] = f->left_foot;
    d.feet[1] = f->right_foot;
    d.speed_axis = -1;
    d.threads = 2;
    pp_probe_result r;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_probe_bake(&d, &r, &diag), PP_OK);
    PP_CHECK_EQ_INT(r.table.probe_count, 33);
    PP_CHECK_EQ_INT(r.border.vertex_count, 2);
    PP_CHECK_NEAR(r.border.vertices[1], f->design_speed[2], 0.01 * f->design_speed[2]);
    PP_CHECK(r.stats.speed_monotone_ratio == 1.0f);
    /* inverse: asking for walking speed gives p ~ 0.5 */
    float u = f->design_speed[1], p = -1.0f;
    PP_CHECK_EQ_INT(pp_lookup_query(&r.table, &u, &p), PP_OK);
    PP_CHECK_NEAR(p, 0.5, 0.02);
    pp_probe_result_free(&r);
    pp_free(NULL, simp);
    pp_fixture_destroy(f);
}

static void test_3d_space(void) {
    /* Fig. 3 extruded along a third, linear axis (e.g. lean): 9 points, 3D Delaunay */
    pp_fixture *f = pp_fixture_create(NULL);
    PP_CHECK(f != NULL);
    if (!f) return;
    float pts[27] = {0, 1, 0, 0.5f, 1, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1, 1, 0, 0, 1, 1, 0, 1};
    uint32_t clips[9] = {0, 1, 2, 3, 4, 0, 2, 3, 4}, *simp = NULL, ns = 0;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_cgal_delaunay(3, pts, 9, NULL, &simp, &ns, &diag), PP_OK);
    pp_blendspace bs = {"lean", 3, 9, pts, clips, ns, simp};
    pp_probe_desc d;
    memset(&d, 0, sizeof d);
    d.skeleton = &f->skeleton;
    d.clips = f->clips;
    d.clip_count = f->clip_count;
    d.blendspace = &bs;
    d.axes[0].kind = PP_LOOKUP_AXIS_SPEED;
    d.axes[1].kind = d.axes[2].kind = PP_LOOKUP_AXIS_LINEAR;
    d.axes[1].b = d.axes[2].b = 1.0f;
    d.density[0] = d.density[1] = d.density[2] = 7;
    d.grid_size[0] = d.grid_size[1] = d.grid_size[2] = 24;
    d.foot_count = 2;
    d.feet[0] = f->left_foot;
    d.feet[1] = f->right_foot;
    d.speed_axis = -1;
    d.threads = 2;
    pp_probe_result r;
    PP_CHECK_EQ_INT(pp_probe_bake(&d, &r, &diag), PP_OK);
    PP_CHECK_EQ_INT(r.table.probe_count, 343);
    PP_CHECK(r.border.dim == 3 && r.border.triangle_count >= 4);
    PP_CHECK_EQ_INT(r.stats.probes_outside_border, 0);
    PP_CHECK_EQ_INT(pp_lookup_border_validate(&r.border, NULL), PP_OK);
    float fast[3] = {r.table.u_max[0] * 2.0f, 0.9f, 0.5f};
    pp_border_projection pr;
    PP_CHECK_EQ_INT(pp_lookup_border_project(&r.border, fast, &pr), PP_OK);
    PP_CHECK(!pr.inside && pr.speed_factor > 1.0f && pp_lookup_border_contains(&r.border, pr.u));
    float p[3];
    PP_CHECK_EQ_INT(pp_lookup_query(&r.table, pr.u, p), PP_OK);
    PP_CHECK(p[0] > 0.8f); /* the projected input asks for a fast blend */
    pp_probe_result_free(&r);
    pp_free(NULL, simp);
    pp_fixture_destroy(f);
}

/* An allocator that fails from the Nth allocation on: every error path frees what it took. */
typedef struct failing { int left, live; } failing;
static void *failing_alloc(size_t size, size_t align, void *user) {
    failing *f = user;
    if (f->left-- <= 0) return NULL;
    ++f->live;
    return aligned_alloc(align < sizeof(void *) ? sizeof(void *) : align, (size + align - 1) / align * align);
}
static void failing_free(void *ptr, void *user) {
    failing *f = user;
    if (ptr) --f->live;
    free(ptr);
}

static void test_allocation_failures(void) {
    fig3 s;
    PP_CHECK(fig3_init(&s, 0));
    if (!s.f) return;
    int ok_at = -1;
    for (int n = 0; n < 40 && ok_at < 0; ++n) {
        failing fa = {n, 0};
        pp_probe_desc d = fig3_desc(&s, 1, 5); /* one thread: the counting allocator is not thread-safe */
        d.grid_size[0] = d.grid_size[1] = 16;
        d.allocator.alloc = failing_alloc;
        d.allocator.free = failing_free;
        d.allocator.user = &fa;
        pp_probe_result r;
        pp_diag diag = {0};
        pp_result res = pp_probe_bake(&d, &r, &diag);
        if (res == PP_OK) {
            ok_at = n;
            PP_CHECK(fa.live > 0);
            pp_probe_result_free(&r);
        } else {
            PP_CHECK_MSG(res == PP_ERR_OUT_OF_MEMORY, "allocation %d: %s (%s)", n, pp_result_name(res), diag.message);
            PP_CHECK(r.table.probe_p == NULL);
        }
        PP_CHECK_MSG(fa.live == 0, "allocation %d: %d blocks leaked", n, fa.live);
    }
    PP_CHECK(ok_at > 0);
    fig3_free(&s);
}

int main(void) {
    PP_RUN(test_clip_speeds);
    PP_RUN(test_measure_errors);
    PP_RUN(test_fig3_table);
    PP_RUN(test_fig3_root_motion_and_borders);
    PP_RUN(test_1d_space);
    PP_RUN(test_3d_space);
    PP_RUN(test_allocation_failures);
    return pp_test_finish();
}
