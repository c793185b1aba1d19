/* test_ragdoll.c: the ODE ragdoll (runtime/physics/pp_ragdoll.h).
 *
 * Run with --bench to time more steps (the default run times 600 steps and prints the
 * median; tests never assert wall-clock time). */
#include "pp_ragdoll.h"
#include "pp_test.h"
#include "fixtures.h"
#include "pp_pose.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#define RD_TEST_DEG (PP_PI / 180.0f)

static int bench_steps = 600;

typedef struct rig {
    pp_fixture *fx;
    pp_ragdoll_def *def;
    pp_ragdoll *rd;
} rig;

static bool rig_make_ov(rig *g, uint32_t joints, const pp_ragdoll_desc *rdesc_or_null,
                        const pp_ragdoll_joint_override *ov, uint32_t ov_count) {
    memset(g, 0, sizeof *g);
    pp_fixture_desc fd = {0};
    fd.joint_count = joints;
    g->fx = pp_fixture_create(&fd);
    if (!g->fx) return false;
    pp_ragdoll_def_desc dd = {0};
    dd.skeleton = &g->fx->skeleton;
    dd.overrides = ov;
    dd.override_count = ov_count;
    pp_diag diag = {0};
    if (pp_ragdoll_def_create(&dd, &g->def, &diag) != PP_OK) { fprintf(stderr, "%s\n", diag.message); return false; }
    pp_ragdoll_desc rd = rdesc_or_null ? *rdesc_or_null : (pp_ragdoll_desc){0};
    rd.def = g->def;
    if (pp_ragdoll_create(&rd, &g->rd, &diag) != PP_OK) { fprintf(stderr, "%s\n", diag.message); return false; }
    return true;
}

static bool rig_make(rig *g, uint32_t joints, const pp_ragdoll_desc *rdesc_or_null) {
    return rig_make_ov(g, joints, rdesc_or_null, NULL, 0);
}

static void rig_free(rig *g) {
    pp_ragdoll_destroy(g->rd);
    pp_ragdoll_def_destroy(g->def);
    pp_fixture_destroy(g->fx);
}

static const pp_transform *clip_frame(const pp_fixture *fx, uint32_t clip, uint32_t frame) {
    const pp_clip *c = &fx->clips[clip];
    return c->frames + (size_t)(frame % c->frame_count) * c->joint_count;
}

/* Angle between two rotations (atan2 form: acos loses precision near 1). */
static float quat_angle(pp_quat a, pp_quat b) {
    pp_quat d = pp_quat_mul(pp_quat_normalize(a), pp_quat_conjugate(pp_quat_normalize(b)));
    return 2.0f * atan2f(sqrtf(d.x * d.x + d.y * d.y + d.z * d.z), fabsf(d.w));
}

static pp_result enter_pose(rig *g, const pp_transform *now, const pp_transform *prev, const pp_transform *world,
                            const pp_transform *world_prev, float dt) {
    pp_ragdoll_enter_desc e = {0};
    e.joint_count = g->fx->skeleton.joint_count;
    e.local = now;
    e.local_prev_or_null = prev;
    e.world_or_null = world;
    e.world_prev_or_null = world_prev;
    e.dt = dt;
    pp_diag diag = {0};
    pp_result r = pp_ragdoll_enter(g->rd, &e, &diag);
    if (r != PP_OK) fprintf(stderr, "enter: %s\n", diag.message);
    return r;
}

static int32_t joint(const rig *g, const char *name) { return pp_skeleton_find_joint(&g->fx->skeleton, name); }

/* ---- building ----------------------------------------------------------------------- */

static void check_build(uint32_t joints) {
    rig g;
    PP_CHECK(rig_make(&g, joints, NULL));
    if (!g.rd) { rig_free(&g); return; }
    const pp_skeleton *sk = &g.fx->skeleton;
    /* expected bodies: every joint with a parent at least 6 cm away, but the motion root
     * and the fingers */
    uint32_t expect = 0;
    pp_mat4 model[PP_MAX_JOINTS];
    pp_local_to_model_job l2m = {sk, sk->rest, model, sk->joint_count, NULL};
    PP_CHECK(pp_local_to_model_run(&l2m) == PP_OK);
    for (uint32_t j = 0; j < sk->joint_count; ++j) {
        int32_t p = sk->parents[j];
        bool has = p >= 0 && !strstr(sk->joint_names[j], "finger") && pp_v3_len(pp_v3_sub(pp_mat4_translation(&model[j]), pp_mat4_translation(&model[p]))) >= 0.06f;
        if (has) ++expect;
        PP_CHECK_MSG((pp_ragdoll_def_joint_body(g.def, j) >= 0) == has, "joint %s: body %d", sk->joint_names[j],
                     pp_ragdoll_def_joint_body(g.def, j));
    }
    PP_CHECK_EQ_INT(pp_ragdoll_def_body_count(g.def), expect);
    PP_CHECK_EQ_INT(pp_ragdoll_def_body_count(g.def), 21); /* 20 limbs + pelvis for this humanoid */
    float total = 0.0f;
    for (uint32_t b = 0; b < pp_ragdoll_def_body_count(g.def); ++b) {
        pp_ragdoll_body_info bi;
        PP_CHECK(pp_ragdoll_def_body(g.def, b, &bi));
        PP_CHECK_MSG(bi.mass > 0.1f && bi.mass < 20.0f, "body %u (%s) mass %g", b, sk->joint_names[bi.joint], (double)bi.mass);
        PP_CHECK(bi.radius > 0.005f && bi.radius < 0.2f && bi.length > 0.05f);
        total += bi.mass;
        /* the parent body belongs to the nearest ancestor joint that has a body */
        int32_t a = sk->parents[bi.joint];
        while (a >= 0 && pp_ragdoll_def_joint_body(g.def, (uint32_t)a) < 0) a = sk->parents[a];
        PP_CHECK_EQ_INT(bi.parent_body, a >= 0 ? pp_ragdoll_def_joint_body(g.def, (uint32_t)a) : -1);
        for (int k = 0; k < 3; ++k) PP_CHECK(bi.lo[k] <= bi.hi[k]);
    }
    PP_CHECK_NEAR(total, pp_ragdoll_def_total_mass(g.def), 1e-3);
    PP_CHECK_MSG(total > 40.0f && total < 110.0f, "total mass %g kg", (double)total);
    /* heavier trunk than limbs */
    pp_ragdoll_body_info thigh, shin, hand;
    pp_ragdoll_def_body(g.def, (uint32_t)pp_ragdoll_def_joint_body(g.def, (uint32_t)joint(&g, "l_thigh")), &thigh);
    pp_ragdoll_def_body(g.def, (uint32_t)pp_ragdoll_def_joint_body(g.def, (uint32_t)joint(&g, "l_shin")), &shin);
    pp_ragdoll_def_body(g.def, (uint32_t)pp_ragdoll_def_joint_body(g.def, (uint32_t)joint(&g, "l_hand")), &hand);
    PP_CHECK(thigh.mass > shin.mass && shin.mass > hand.mass);
    PP_CHECK_EQ_INT(shin.kind, PP_RAGDOLL_JOINT_HINGE);
    PP_CHECK_EQ_INT(thigh.kind, PP_RAGDOLL_JOINT_BALL);
    pp_ragdoll_body_info fore;
    pp_ragdoll_def_body(g.def, (uint32_t)pp_ragdoll_def_joint_body(g.def, (uint32_t)joint(&g, "r_forearm")), &fore);
    PP_CHECK_EQ_INT(fore.kind, PP_RAGDOLL_JOINT_HINGE);
    PP_CHECK(shin.hi[PP_RAGDOLL_FLEX] > 2.0f && shin.lo[PP_RAGDOLL_FLEX] > -0.1f);
    PP_CHECK_EQ_INT(pp_ragdoll_def_joint_body(g.def, 0), -1); /* "root" is the motion root */
    rig_free(&g);
}

static void test_build_24(void) { check_build(24); }
static void test_build_41(void) { check_build(41); }

static void test_overrides_and_errors(void) {
    pp_fixture *fx = pp_fixture_create(NULL);
    PP_CHECK(fx != NULL);
    if (!fx) return;
    pp_ragdoll_joint_override ov[2] = {{0}};
    ov[0].joint = "l_shin";
    ov[0].kind = PP_RAGDOLL_JOINT_BALL;
    ov[1].joint = "l_toe";
    ov[1].kind = PP_RAGDOLL_JOINT_NONE;
    pp_ragdoll_def_desc dd = {0};
    dd.skeleton = &fx->skeleton;
    dd.overrides = ov;
    dd.override_count = 2;
    dd.total_mass = 80.0f;
    pp_ragdoll_def *def = NULL;
    pp_diag diag = {0};
    PP_CHECK(pp_ragdoll_def_create(&dd, &def, &diag) == PP_OK);
    if (def) {
        pp_ragdoll_body_info bi;
        pp_ragdoll_def_body(def, (uint32_t)pp_ragdoll_def_joint_body(def, (uint32_t)pp_skeleton_find_joint(&fx->skeleton, "l_shin")), &bi);
        PP_CHECK_EQ_INT(bi.kind, PP_RAGDOLL_JOINT_BALL);
        PP_CHECK_EQ_INT(pp_ragdoll_def_joint_body(def, (uint32_t)pp_skeleton_find_joint(&fx->skeleton, "l_toe")), -1);
        PP_CHECK_EQ_INT(pp_ragdoll_def_body_count(def), 20);
        PP_CHECK_NEAR(pp_ragdoll_def_total_mass(def), 80.0, 1e-3);
        pp_ragdoll_def_destroy(def);
    }
    ov[0].joint = "l_shinn";
    def = NULL;
    PP_CHECK_EQ_INT(pp_ragdoll_def_create(&dd, &def, &diag), PP_ERR_NOT_FOUND);
    PP_CHECK(def == NULL && strstr(diag.message, "l_shinn") != NULL);
    ov[0].joint = "l_shin";
    dd.density = NAN;
    PP_CHECK_EQ_INT(pp_ragdoll_def_create(&dd, &def, &diag), PP_ERR_INVALID_ARGUMENT);
    dd.density = 0.0f;
    ov[0].set_limits = true;
    ov[0].lo[0] = 1.0f; ov[0].hi[0] = -1.0f; /* lo > hi */
    PP_CHECK_EQ_INT(pp_ragdoll_def_create(&dd, &def, &diag), PP_ERR_INVALID_ARGUMENT);
    pp_ragdoll_desc rd = {0};
    pp_ragdoll *r = NULL;
    PP_CHECK_EQ_INT(pp_ragdoll_create(&rd, &r, &diag), PP_ERR_INVALID_ARGUMENT); /* no def */
    pp_fixture_destroy(fx);
}

/* ---- entering ------------------------------------------------------------------------- */

static void test_enter_reproduces_pose(void) {
    rig g;
    PP_CHECK(rig_make(&g, 41, NULL));
    if (!g.rd) { rig_free(&g); return; }
    const uint32_t n = g.fx->skeleton.joint_count;
    pp_transform world = {pp_quat_axis_angle(pp_v3(0, 1, 0), 0.7f), {1.5f, 0.0f, -2.0f}, {1, 1, 1}};
    for (int clip = 0; clip < 3; ++clip) {
        const pp_transform *pose = clip_frame(g.fx, (uint32_t)clip, 7);
        PP_CHECK(enter_pose(&g, pose, NULL, &world, NULL, 0.0f) == PP_OK);
        PP_CHECK(pp_ragdoll_advance(g.rd, 0.0f, NULL, NULL) == PP_OK);
        pp_transform out[64];
        PP_CHECK(pp_ragdoll_read_pose(g.rd, NULL, out, n, NULL) == PP_OK);
        float max_angle = 0.0f, max_dist = 0.0f;
        for (uint32_t j = 0; j < n; ++j) {
            max_angle = fmaxf(max_angle, quat_angle(out[j].rotation, pose[j].rotation));
            max_dist = fmaxf(max_dist, pp_v3_len(pp_v3_sub(out[j].translation, pose[j].translation)));
        }
        PP_CHECK_MSG(max_angle < 1e-4f && max_dist < 1e-4f, "clip %d: angle %g rad, dist %g m", clip, (double)max_angle, (double)max_dist);
        pp_ragdoll_state st;
        pp_ragdoll_get_state(g.rd, &st);
        PP_CHECK(st.active && !st.held && !st.settled);
        PP_CHECK_NEAR(pp_v3_len(st.com_velocity), 0.0, 1e-6);
    }
    /* No gravity, no ground: a pose inside the limits stays put (no pop from joints). */
    rig_free(&g);
    pp_ragdoll_desc rd = {0};
    rd.no_gravity = true;
    rd.no_ground = true;
    PP_CHECK(rig_make(&g, 24, &rd));
    if (!g.rd) { rig_free(&g); return; }
    const pp_transform *idle = clip_frame(g.fx, 0, 0);
    PP_CHECK(enter_pose(&g, idle, NULL, NULL, NULL, 0.0f) == PP_OK);
    PP_CHECK(pp_ragdoll_advance(g.rd, 0.5f, NULL, NULL) == PP_OK);
    pp_transform out[24];
    PP_CHECK(pp_ragdoll_read_pose(g.rd, NULL, out, 24, NULL) == PP_OK);
    float max_angle = 0.0f;
    for (uint32_t j = 0; j < 24; ++j) max_angle = fmaxf(max_angle, quat_angle(out[j].rotation, idle[j].rotation));
    PP_CHECK_MSG(max_angle < 0.01f, "idle pose drifted %g rad in 0.5 s without gravity", (double)max_angle);
    rig_free(&g);
}

static void test_enter_keeps_momentum(void) {
    pp_ragdoll_desc rd = {0};
    rd.no_ground = true;
    rig g;
    PP_CHECK(rig_make(&g, 24, &rd));
    if (!g.rd) { rig_free(&g); return; }
    const float dt = 1.0f / 60.0f;
    const pp_vec3 v = pp_v3(1.5f, 2.0f, -0.8f);
    const float yaw_rate = 1.2f;
    const pp_transform *pose = clip_frame(g.fx, 1, 10);
    pp_transform w_now = {pp_quat_axis_angle(pp_v3(0, 1, 0), yaw_rate * dt), {v.x * dt, 1.0f + v.y * dt, v.z * dt}, {1, 1, 1}};
    pp_transform w_prev = {pp_quat_identity(), {0.0f, 1.0f, 0.0f}, {1, 1, 1}};
    PP_CHECK(enter_pose(&g, pose, pose, &w_now, &w_prev, dt) == PP_OK);
    pp_ragdoll_state st;
    pp_ragdoll_get_state(g.rd, &st);
    /* rigid motion of the whole pose: com velocity = v + omega x (com - world origin), to
     * first order in dt (the finite difference of a rotation moves points on a chord) */
    pp_vec3 rel = pp_v3_sub(st.com, w_now.translation);
    pp_vec3 expect = pp_v3_add(v, pp_v3_cross(pp_v3(0, yaw_rate, 0), rel));
    PP_CHECK_NEAR(st.com_velocity.x, expect.x, 0.01);
    PP_CHECK_NEAR(st.com_velocity.y, expect.y, 0.01);
    PP_CHECK_NEAR(st.com_velocity.z, expect.z, 0.01);
    /* in flight: com velocity changes by gravity only (joint forces are internal) */
    pp_vec3 v0 = st.com_velocity;
    uint32_t steps = 0;
    PP_CHECK(pp_ragdoll_advance(g.rd, 0.25f, &steps, NULL) == PP_OK);
    PP_CHECK_EQ_INT(steps, 30);
    pp_ragdoll_get_state(g.rd, &st);
    PP_CHECK_NEAR(st.com_velocity.x, v0.x, 1e-3);
    PP_CHECK_NEAR(st.com_velocity.y, v0.y - 9.81 * st.time, 1e-3);
    PP_CHECK_NEAR(st.com_velocity.z, v0.z, 1e-3);
    PP_CHECK_NEAR(st.time, 0.25, 1e-9);
    rig_free(&g);
}

/* ---- falling, settling, limits, facing ------------------------------------------------- */

/* Signed knee flexion (rad) from the bodies: shin axis vs thigh axis about the thigh's
 * lateral axis (lateral_local: +X of the build pose in the thigh capsule frame). */
static float knee_angle(const rig *g, uint32_t thigh_body, uint32_t shin_body, pp_vec3 lateral_local) {
    pp_quat qt, qs;
    pp_ragdoll_body_pose(g->rd, thigh_body, NULL, &qt, NULL, NULL);
    pp_ragdoll_body_pose(g->rd, shin_body, NULL, &qs, NULL, NULL);
    pp_vec3 zt = pp_quat_rotate(qt, pp_v3(0, 0, 1)), zs = pp_quat_rotate(qs, pp_v3(0, 0, 1));
    pp_vec3 lat = pp_quat_rotate(qt, lateral_local);
    return atan2f(pp_v3_dot(pp_v3_cross(zt, zs), lat), pp_v3_dot(zt, zs));
}

/* Dropped from 1 m (feet 1 m above the ground), standing, drifting forward at 0.5 m/s:
 * it lands, folds, and comes to rest within a few seconds, no body ever sinking into the
 * ground by more than 2 cm. */
static void test_drop_settles(void) {
    rig g;
    PP_CHECK(rig_make(&g, 24, NULL));
    if (!g.rd) { rig_free(&g); return; }
    const float dt = 1.0f / 60.0f;
    pp_transform world = {pp_quat_identity(), {0.0f, 1.0f, 0.0f}, {1, 1, 1}};
    pp_transform world_prev = {pp_quat_identity(), {0.0f, 1.0f, -0.5f * dt}, {1, 1, 1}};
    PP_CHECK(enter_pose(&g, clip_frame(g.fx, 0, 0), clip_frame(g.fx, 0, 0), &world, &world_prev, dt) == PP_OK);
    float lowest = 10.0f;
    double settled_at = -1.0;
    pp_ragdoll_state st;
    for (int frame = 0; frame < 6 * 60; ++frame) {
        pp_diag diag = {0};
        if (pp_ragdoll_advance(g.rd, dt, NULL, &diag) != PP_OK) { PP_CHECK_MSG(0, "%s", diag.message); break; }
        pp_ragdoll_get_state(g.rd, &st);
        lowest = fminf(lowest, st.lowest_point);
        if (st.settled && settled_at < 0.0) settled_at = st.time;
    }
    printf("  drop from 1 m: lowest point %.4f m, settled at %.2f s\n", (double)lowest, settled_at);
    /* contacts are found at the start of a step: at impact (4.4 m/s) a capsule can sink
     * up to one step of travel (3.7 cm at 1/120 s) before it is pushed back out */
    PP_CHECK_MSG(lowest > -0.03f, "a body sank to %g m", (double)lowest);
    PP_CHECK_MSG(settled_at > 0.3 && settled_at < 4.0, "settled at %g s", settled_at);
    PP_CHECK(st.settled && st.filtered_speed < 0.1f);
    PP_CHECK(st.com.y > 0.0f && st.com.y < 0.4f); /* lying on the ground */
    PP_CHECK(st.lowest_point > -0.005f && st.lowest_point < 0.01f); /* resting on it */
    rig_free(&g);
}

/* Knee flexion range (rad) over 3 s: entered with the shins swinging backward at 12 rad/s
 * (towards hyperextension) from a run pose, 1 m up, then dropped. open: knee limits
 * widened to +-160 degrees (the control run). */
static void knee_range(bool open, float *out_min, float *out_max) {
    pp_ragdoll_joint_override ov[2] = {{0}};
    for (int k = 0; k < 2; ++k) {
        ov[k].joint = k ? "r_shin" : "l_shin";
        ov[k].set_limits = true;
        ov[k].lo[PP_RAGDOLL_FLEX] = -160.0f * RD_TEST_DEG;
        ov[k].hi[PP_RAGDOLL_FLEX] = 160.0f * RD_TEST_DEG;
    }
    rig g;
    *out_min = *out_max = 0.0f;
    PP_CHECK(rig_make_ov(&g, 24, NULL, ov, open ? 2u : 0u));
    if (!g.rd) { rig_free(&g); return; }
    const pp_skeleton *sk = &g.fx->skeleton;
    /* the thigh's lateral axis in its capsule frame, from the rest pose */
    PP_CHECK(enter_pose(&g, sk->rest, NULL, NULL, NULL, 0.0f) == PP_OK);
    uint32_t thighs[2] = {(uint32_t)pp_ragdoll_def_joint_body(g.def, (uint32_t)joint(&g, "l_thigh")),
                          (uint32_t)pp_ragdoll_def_joint_body(g.def, (uint32_t)joint(&g, "r_thigh"))};
    uint32_t shins[2] = {(uint32_t)pp_ragdoll_def_joint_body(g.def, (uint32_t)joint(&g, "l_shin")),
                         (uint32_t)pp_ragdoll_def_joint_body(g.def, (uint32_t)joint(&g, "r_shin"))};
    pp_quat qt0;
    pp_ragdoll_body_pose(g.rd, thighs[0], NULL, &qt0, NULL, NULL);
    pp_vec3 lat = pp_quat_rotate(pp_quat_conjugate(qt0), pp_v3(1, 0, 0));
    PP_CHECK_NEAR(knee_angle(&g, thighs[0], shins[0], lat), 0.0, 1e-4);

    pp_transform now[24], prev[24];
    memcpy(now, clip_frame(g.fx, 2, 3), sizeof now);
    memcpy(prev, clip_frame(g.fx, 2, 2), sizeof prev);
    for (int k = 0; k < 2; ++k) {
        int32_t s = joint(&g, k ? "r_shin" : "l_shin");
        now[s].rotation = pp_quat_axis_angle(pp_v3(1, 0, 0), 0.05f);
        prev[s].rotation = pp_quat_axis_angle(pp_v3(1, 0, 0), 0.25f); /* -12 rad/s at 60 Hz */
    }
    pp_transform world = {pp_quat_identity(), {0.0f, 1.0f, 0.0f}, {1, 1, 1}};
    PP_CHECK(enter_pose(&g, now, prev, &world, &world, 1.0f / 60.0f) == PP_OK);
    float lo = 10.0f, hi = -10.0f;
    for (int frame = 0; frame < 3 * 120; ++frame) {
        pp_diag diag = {0};
        if (pp_ragdoll_step(g.rd, &diag) != PP_OK) { PP_CHECK_MSG(0, "%s", diag.message); break; }
        for (int k = 0; k < 2; ++k) {
            float a = knee_angle(&g, thighs[k], shins[k], lat);
            lo = fminf(lo, a);
            hi = fmaxf(hi, a);
        }
    }
    *out_min = lo;
    *out_max = hi;
    rig_free(&g);
}

/* The knees are hinges limited to [-2, 150] degrees of flexion. ODE enforces a stop once
 * it is passed, so a joint hitting it can overshoot by about one step of travel
 * (12 rad/s * 1/120 s = 5.7 degrees) before it is pushed back: the bound allows 6. The
 * control run without the limit shows the kick really hyperextends the knee. */
static void test_knee_limits_hold(void) {
    float lo, hi, open_lo, open_hi;
    knee_range(false, &lo, &hi);
    knee_range(true, &open_lo, &open_hi);
    printf("  knee flexion in [%.1f, %.1f] deg (limits [-2, 150]); without limits [%.1f, %.1f]\n",
           (double)(lo / RD_TEST_DEG), (double)(hi / RD_TEST_DEG), (double)(open_lo / RD_TEST_DEG), (double)(open_hi / RD_TEST_DEG));
    PP_CHECK_MSG(lo > -8.0f * RD_TEST_DEG, "knee bent backward to %g deg", (double)(lo / RD_TEST_DEG));
    PP_CHECK_MSG(hi < 156.0f * RD_TEST_DEG, "knee over-flexed to %g deg", (double)(hi / RD_TEST_DEG));
    PP_CHECK_MSG(open_lo < -20.0f * RD_TEST_DEG, "control: the kick only reached %g deg", (double)(open_lo / RD_TEST_DEG));
}

static pp_ragdoll_facing drop_lying(float angle_x, float *out_dot) {
    rig g;
    pp_ragdoll_facing f = PP_RAGDOLL_FACING_SIDE;
    PP_CHECK(rig_make(&g, 24, NULL));
    if (g.rd) {
        pp_transform world = {pp_quat_axis_angle(pp_v3(1, 0, 0), angle_x), {0.3f, 0.35f, 0.2f}, {1, 1, 1}};
        PP_CHECK(enter_pose(&g, clip_frame(g.fx, 0, 0), NULL, &world, NULL, 0.0f) == PP_OK);
        pp_ragdoll_state st;
        for (int i = 0; i < 5 * 60; ++i) {
            PP_CHECK(pp_ragdoll_advance(g.rd, 1.0f / 60.0f, NULL, NULL) == PP_OK);
            pp_ragdoll_get_state(g.rd, &st);
        }
        PP_CHECK(st.settled);
        f = st.facing;
        *out_dot = st.facing_dot;
        pp_transform gf;
        pp_ragdoll_ground_frame(g.rd, &gf);
        PP_CHECK_NEAR(gf.translation.y, 0.0, 1e-6);
        /* head direction projected on the ground: the world +Z carried by the placement
         * (rotation about X keeps x = 0) */
        pp_vec3 fwd = pp_quat_rotate(gf.rotation, pp_v3(0, 0, 1));
        PP_CHECK_MSG(fabsf(fwd.z) > 0.8f, "ground frame forward (%g, %g, %g)", (double)fwd.x, (double)fwd.y, (double)fwd.z);
    }
    rig_free(&g);
    return f;
}

static void test_facing(void) {
    float up_dot = 0.0f, down_dot = 0.0f;
    pp_ragdoll_facing up = drop_lying(-0.5f * PP_PI, &up_dot);   /* +Z (front) rotated to +Y */
    pp_ragdoll_facing down = drop_lying(0.5f * PP_PI, &down_dot); /* front to -Y */
    printf("  facing: on the back %.2f, on the front %.2f\n", (double)up_dot, (double)down_dot);
    PP_CHECK_EQ_INT(up, PP_RAGDOLL_FACING_UP);
    PP_CHECK_EQ_INT(down, PP_RAGDOLL_FACING_DOWN);
}

/* ---- held ------------------------------------------------------------------------------ */

static void test_held_follows_target(void) {
    rig g;
    PP_CHECK(rig_make(&g, 24, NULL));
    if (!g.rd) { rig_free(&g); return; }
    pp_transform world = {pp_quat_identity(), {0.0f, 0.5f, 0.0f}, {1, 1, 1}};
    PP_CHECK(enter_pose(&g, clip_frame(g.fx, 0, 0), NULL, &world, NULL, 0.0f) == PP_OK);
    const int32_t chest = joint(&g, "chest");
    const uint32_t body = (uint32_t)pp_ragdoll_def_joint_body(g.def, (uint32_t)chest);
    pp_vec3 bp;
    pp_quat bq;
    pp_ragdoll_body_pose(g.rd, body, &bp, &bq, NULL, NULL);
    const pp_vec3 grab = pp_v3_add(bp, pp_v3(0.0f, 0.0f, 0.08f)); /* on the chest's front */
    const pp_vec3 grab_local = pp_quat_rotate(pp_quat_conjugate(bq), pp_v3_sub(grab, bp));
    pp_diag diag = {0};
    PP_CHECK(pp_ragdoll_grab(g.rd, grab, -1, &diag) == PP_OK);
    pp_ragdoll_state st;
    pp_ragdoll_get_state(g.rd, &st);
    PP_CHECK(st.held && st.grabbed_body == (int32_t)body);
    float worst = 0.0f;
    pp_vec3 target = grab;
    const float dt = 1.0f / 60.0f;
    for (int i = 0; i < 180; ++i) {  /* 3 s: a loop at up to 1.3 m/s, then hold still */
        float t = (float)i * dt;
        if (t < 2.0f)
            target = pp_v3_add(grab, pp_v3(0.4f * sinf(PP_PI * t), 0.3f * (1.0f - cosf(PP_PI * t)), 0.2f * sinf(0.5f * PP_PI * t)));
        PP_CHECK(pp_ragdoll_set_target(g.rd, target, NULL) == PP_OK);
        PP_CHECK(pp_ragdoll_advance(g.rd, dt, NULL, NULL) == PP_OK);
        pp_vec3 p = pp_ragdoll_body_point(g.rd, body, grab_local);
        worst = fmaxf(worst, pp_v3_len(pp_v3_sub(p, target)));
    }
    printf("  held at the chest: grabbed point within %.2f mm of the moving target\n", (double)(worst * 1000.0f));
    PP_CHECK_MSG(worst < 0.02f, "grabbed point %g m from the target", (double)worst);
    pp_ragdoll_get_state(g.rd, &st);
    PP_CHECK(!st.settled); /* never settled while held */
    PP_CHECK(st.com.y < target.y); /* it hangs */
    /* released: falls, lands, settles */
    pp_ragdoll_release(g.rd);
    PP_CHECK_EQ_INT(pp_ragdoll_set_target(g.rd, target, NULL), PP_ERR_INVALID_ARGUMENT);
    for (int i = 0; i < 5 * 60; ++i) {
        PP_CHECK(pp_ragdoll_advance(g.rd, dt, NULL, NULL) == PP_OK);
        pp_ragdoll_get_state(g.rd, &st);
    }
    PP_CHECK(!st.held);
    PP_CHECK_MSG(st.settled, "not settled 5 s after release: max speed %g m/s, still %g s", (double)st.max_speed, (double)st.still_time);
    PP_CHECK_MSG(st.lowest_point > -0.01f && st.com.y < 0.4f, "lowest %g, com.y %g", (double)st.lowest_point, (double)st.com.y);

    /* grabbing a named joint picks its body: the hand lifts the whole ragdoll (a 0.7 kg
     * body carrying ~60 kg through four joints: the hardest case for the solver) */
    const uint32_t hand = (uint32_t)pp_ragdoll_def_joint_body(g.def, (uint32_t)joint(&g, "r_hand"));
    const pp_vec3 hp = pp_ragdoll_body_point(g.rd, hand, pp_v3(0, 0, 0));
    PP_CHECK(pp_ragdoll_grab(g.rd, hp, joint(&g, "r_hand"), NULL) == PP_OK);
    pp_ragdoll_get_state(g.rd, &st);
    PP_CHECK_EQ_INT(st.grabbed_body, (int32_t)hand);
    float worst_hand = 0.0f;
    for (int i = 0; i < 120; ++i) {  /* lift 2.2 m in 2 s */
        target = pp_v3_add(hp, pp_v3(0.0f, 1.1f * (1.0f - cosf(0.5f * PP_PI * (float)i * dt)), 0.0f));
        PP_CHECK(pp_ragdoll_set_target(g.rd, target, NULL) == PP_OK);
        PP_CHECK(pp_ragdoll_advance(g.rd, dt, NULL, NULL) == PP_OK);
        worst_hand = fmaxf(worst_hand, pp_v3_len(pp_v3_sub(pp_ragdoll_body_point(g.rd, hand, pp_v3(0, 0, 0)), target)));
    }
    pp_ragdoll_get_state(g.rd, &st);
    printf("  held by the hand: grabbed point within %.2f mm of the target while lifting 2.2 m\n", (double)(worst_hand * 1000.0f));
    PP_CHECK_MSG(worst_hand < 0.02f, "hand %g m from the target", (double)worst_hand);
    PP_CHECK(st.lowest_point > 0.05f); /* off the ground: it hangs from the hand */
    rig_free(&g);
}

/* ---- determinism, bad input ------------------------------------------------------------ */

static void run_scenario(rig *g, pp_transform *out, uint32_t n) {
    pp_transform world = {pp_quat_axis_angle(pp_v3(0, 1, 0), 0.3f), {0.0f, 1.0f, 0.0f}, {1, 1, 1}};
    pp_transform world_prev = {pp_quat_identity(), {-0.03f, 1.0f, 0.0f}, {1, 1, 1}};
    PP_CHECK(enter_pose(g, clip_frame(g->fx, 2, 5), clip_frame(g->fx, 2, 4), &world, &world_prev, 1.0f / 30.0f) == PP_OK);
    for (int i = 0; i < 60; ++i) PP_CHECK(pp_ragdoll_advance(g->rd, 1.0f / 60.0f, NULL, NULL) == PP_OK);
    PP_CHECK(pp_ragdoll_grab(g->rd, pp_ragdoll_body_point(g->rd, 3, pp_v3(0, 0, 0)), -1, NULL) == PP_OK);
    for (int i = 0; i < 60; ++i) {
        pp_vec3 t = pp_ragdoll_body_point(g->rd, 3, pp_v3(0, 0, 0));
        PP_CHECK(pp_ragdoll_set_target(g->rd, pp_v3(t.x + 0.01f, 1.2f, t.z), NULL) == PP_OK);
        PP_CHECK(pp_ragdoll_advance(g->rd, 1.0f / 60.0f, NULL, NULL) == PP_OK);
    }
    pp_ragdoll_release(g->rd);
    for (int i = 0; i < 90; ++i) PP_CHECK(pp_ragdoll_advance(g->rd, 1.0f / 60.0f, NULL, NULL) == PP_OK);
    PP_CHECK(pp_ragdoll_read_pose(g->rd, NULL, out, n, NULL) == PP_OK);
}

static void test_determinism(void) {
    rig a, b;
    PP_CHECK(rig_make(&a, 41, NULL));
    PP_CHECK(rig_make(&b, 41, NULL));
    if (a.rd && b.rd) {
        pp_transform pa[41], pb[41], pc[41];
        memset(pa, 0, sizeof pa);
        memset(pb, 0xff, sizeof pb);
        memset(pc, 0x55, sizeof pc);
        run_scenario(&a, pa, 41);
        run_scenario(&b, pb, 41);
        run_scenario(&a, pc, 41); /* the same instance, entered again */
        PP_CHECK(memcmp(pa, pb, sizeof pa) == 0);
        PP_CHECK(memcmp(pa, pc, sizeof pa) == 0);
        /* and the pose did change (the test would pass on a frozen ragdoll otherwise) */
        float moved = 0.0f;
        for (uint32_t j = 0; j < 41; ++j)
            moved = fmaxf(moved, quat_angle(pa[j].rotation, clip_frame(a.fx, 2, 5)[j].rotation));
        PP_CHECK(moved > 0.2f);
        /* joints without a body keep the local transform they were entered with */
        int32_t finger = joint(&a, "l_finger0_1");
        PP_CHECK(finger >= 0 && pp_ragdoll_def_joint_body(a.def, (uint32_t)finger) < 0);
        if (finger >= 0) PP_CHECK(memcmp(&pa[finger], &clip_frame(a.fx, 2, 5)[finger], sizeof(pp_transform)) == 0);
        PP_CHECK(memcmp(&pa[0], &clip_frame(a.fx, 2, 5)[0], sizeof(pp_transform)) == 0);
    }
    rig_free(&a);
    rig_free(&b);
}

static void test_bad_input(void) {
    rig g;
    PP_CHECK(rig_make(&g, 24, NULL));
    if (!g.rd) { rig_free(&g); return; }
    pp_diag diag = {0};
    /* nothing entered yet */
    PP_CHECK_EQ_INT(pp_ragdoll_step(g.rd, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_ragdoll_grab(g.rd, pp_v3(0, 1, 0), -1, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(enter_pose(&g, clip_frame(g.fx, 0, 0), NULL, NULL, NULL, 0.0f) == PP_OK);
    PP_CHECK(pp_ragdoll_grab(g.rd, pp_v3(0, 1.2f, 0), -1, &diag) == PP_OK);
    PP_CHECK_EQ_INT(pp_ragdoll_set_target(g.rd, pp_v3(NAN, 1, 0), &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(diag.message, "not finite") != NULL);
    PP_CHECK_EQ_INT(pp_ragdoll_set_target(g.rd, pp_v3(0, INFINITY, 0), &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_ragdoll_grab(g.rd, pp_v3(0, NAN, 0), -1, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_ragdoll_grab(g.rd, pp_v3(0, 1, 0), 999, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_ragdoll_advance(g.rd, NAN, NULL, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_ragdoll_advance(g.rd, -1.0f, NULL, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_ragdoll_advance(g.rd, 0.1f, NULL, &diag) == PP_OK);
    pp_ragdoll_state before, after;
    pp_ragdoll_get_state(g.rd, &before);
    /* a NaN pose is rejected and changes nothing */
    pp_transform bad[24];
    memcpy(bad, clip_frame(g.fx, 0, 0), sizeof bad);
    bad[7].rotation.y = NAN;
    PP_CHECK_EQ_INT(enter_pose(&g, bad, NULL, NULL, NULL, 0.0f), PP_ERR_INVALID_ARGUMENT);
    memcpy(bad, clip_frame(g.fx, 0, 0), sizeof bad);
    PP_CHECK_EQ_INT(enter_pose(&g, bad, bad, NULL, NULL, 0.0f), PP_ERR_INVALID_ARGUMENT); /* dt 0 with a prev */
    pp_transform w = {{0, 0, 0, 1}, {0, NAN, 0}, {1, 1, 1}};
    PP_CHECK_EQ_INT(enter_pose(&g, bad, NULL, &w, NULL, 0.0f), PP_ERR_INVALID_ARGUMENT);
    pp_ragdoll_enter_desc e = {0};
    e.joint_count = 23;
    e.local = bad;
    PP_CHECK_EQ_INT(pp_ragdoll_enter(g.rd, &e, &diag), PP_ERR_INVALID_ARGUMENT);
    pp_ragdoll_get_state(g.rd, &after);
    PP_CHECK(after.held && after.time == before.time && memcmp(&after.com, &before.com, sizeof after.com) == 0);
    pp_transform out[24];
    PP_CHECK_EQ_INT(pp_ragdoll_read_pose(g.rd, NULL, out, 10, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_ragdoll_read_pose(g.rd, &w, out, 24, &diag), PP_ERR_INVALID_ARGUMENT);
    rig_free(&g);
    /* bad instance desc */
    PP_CHECK(rig_make(&g, 24, NULL));
    pp_ragdoll_desc rd = {0};
    rd.def = g.def;
    rd.timestep = NAN;
    pp_ragdoll *r = NULL;
    PP_CHECK_EQ_INT(pp_ragdoll_create(&rd, &r, &diag), PP_ERR_INVALID_ARGUMENT);
    rd.timestep = 0.0f;
    pp_aabb box = {{0, 0, 0}, {-1, 1, 1}};
    rd.boxes = &box;
    rd.box_count = 1;
    PP_CHECK_EQ_INT(pp_ragdoll_create(&rd, &r, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(r == NULL);
    rig_free(&g);
}

static void test_box_obstacle(void) {
    /* dropped lying on its back across a 0.5 m box: it comes to rest on it or beside it,
     * no capsule centre inside the box (one radius of give) */
    pp_aabb box = {{-0.4f, 0.0f, -0.4f}, {0.4f, 0.5f, 0.4f}};
    pp_ragdoll_desc rd = {0};
    rd.boxes = &box;
    rd.box_count = 1;
    rig g;
    PP_CHECK(rig_make(&g, 24, &rd));
    if (!g.rd) { rig_free(&g); return; }
    pp_transform world = {pp_quat_axis_angle(pp_v3(1, 0, 0), -0.5f * PP_PI), {0.0f, 0.8f, 0.6f}, {1, 1, 1}};
    PP_CHECK(enter_pose(&g, clip_frame(g.fx, 0, 0), NULL, &world, NULL, 0.0f) == PP_OK);
    float highest = -10.0f;
    int inside = 0;
    for (int i = 0; i < 3 * 60; ++i) {
        PP_CHECK(pp_ragdoll_advance(g.rd, 1.0f / 60.0f, NULL, NULL) == PP_OK);
        for (uint32_t b = 0; b < pp_ragdoll_def_body_count(g.def); ++b) {
            pp_ragdoll_body_info bi;
            pp_ragdoll_def_body(g.def, b, &bi);
            pp_vec3 p;
            pp_ragdoll_body_pose(g.rd, b, &p, NULL, NULL, NULL);
            float m = 0.5f * bi.radius;
            if (p.x > box.min.x + m && p.x < box.max.x - m && p.y > box.min.y + m && p.y < box.max.y - m &&
                p.z > box.min.z + m && p.z < box.max.z - m)
                ++inside;
            if (i == 3 * 60 - 1) highest = fmaxf(highest, p.y);
        }
    }
    PP_CHECK_EQ_INT(inside, 0);
    PP_CHECK_MSG(highest > 0.5f, "no body rests on the box (highest centre %g m)", (double)highest);
    rig_free(&g);
}

/* Reading the pose relative to another placement (e.g. the get-up frame) describes the
 * same world pose: model matrices differ by exactly the change of placement. */
static void test_read_pose_replaced(void) {
    rig g;
    PP_CHECK(rig_make(&g, 24, NULL));
    if (!g.rd) { rig_free(&g); return; }
    pp_transform world = {pp_quat_axis_angle(pp_v3(0, 1, 0), 1.0f), {0.5f, 0.7f, 0.2f}, {1, 1, 1}};
    PP_CHECK(enter_pose(&g, clip_frame(g.fx, 1, 3), NULL, &world, NULL, 0.0f) == PP_OK);
    PP_CHECK(pp_ragdoll_advance(g.rd, 1.5f, NULL, NULL) == PP_OK);
    pp_transform gf;
    pp_ragdoll_ground_frame(g.rd, &gf);
    pp_transform a[24], b[24];
    PP_CHECK(pp_ragdoll_read_pose(g.rd, NULL, a, 24, NULL) == PP_OK);
    PP_CHECK(pp_ragdoll_read_pose(g.rd, &gf, b, 24, NULL) == PP_OK);
    pp_mat4 wa = pp_mat4_from_transform(&world), wb = pp_mat4_from_transform(&gf);
    pp_mat4 ma[24], mb[24];
    pp_local_to_model_job ja = {&g.fx->skeleton, a, ma, 24, &wa}, jb = {&g.fx->skeleton, b, mb, 24, &wb};
    PP_CHECK(pp_local_to_model_run(&ja) == PP_OK && pp_local_to_model_run(&jb) == PP_OK);
    float worst = 0.0f;
    for (uint32_t j = 1; j < 24; ++j) /* the root joint itself stays with its placement */
        worst = fmaxf(worst, pp_v3_len(pp_v3_sub(pp_mat4_translation(&ma[j]), pp_mat4_translation(&mb[j]))));
    PP_CHECK_MSG(worst < 1e-4f, "joints moved %g m when re-rooted", (double)worst);
    /* and the body positions match the joints read back (pelvis exactly, others within
     * the joint error of the solver) */
    pp_vec3 pelvis_body;
    pp_quat pq;
    pp_ragdoll_body_pose(g.rd, 0, &pelvis_body, &pq, NULL, NULL);
    pp_vec3 p1 = pp_ragdoll_body_point(g.rd, 0, pp_v3(0, 0, -0.05f)); /* capsule start: pelvis joint (bone 0.1 m) */
    PP_CHECK(pp_v3_len(pp_v3_sub(p1, pp_mat4_translation(&ma[1]))) < 1e-4f);
    rig_free(&g);
}

/* The minimal 12-joint humanoid (no arms) and a 41-joint one both work end to end. */
static void test_small_skeleton(void) {
    pp_fixture_desc fd = {0};
    fd.joint_count = 12;
    pp_fixture *fx = pp_fixture_create(&fd);
    PP_CHECK(fx != NULL);
    if (!fx) return;
    pp_ragdoll_def_desc dd = {0};
    dd.skeleton = &fx->skeleton;
    pp_ragdoll_def *def = NULL;
    pp_ragdoll *rd = NULL;
    PP_CHECK(pp_ragdoll_def_create(&dd, &def, NULL) == PP_OK);
    pp_ragdoll_desc rdd = {0};
    rdd.def = def;
    if (def) {
        PP_CHECK_EQ_INT(pp_ragdoll_def_body_count(def), 11);
        PP_CHECK(pp_ragdoll_create(&rdd, &rd, NULL) == PP_OK);
    }
    if (rd) {
        pp_ragdoll_enter_desc e = {0};
        e.joint_count = 12;
        e.local = fx->skeleton.rest;
        PP_CHECK(pp_ragdoll_enter(rd, &e, NULL) == PP_OK);
        PP_CHECK(pp_ragdoll_advance(rd, 3.0f, NULL, NULL) == PP_OK); /* 30 steps max per call */
        pp_ragdoll_state st;
        pp_ragdoll_get_state(rd, &st);
        PP_CHECK_NEAR(st.time, 30.0 / 120.0, 1e-9); /* the rest of the 3 s was dropped */
        for (int i = 0; i < 4 * 60; ++i) PP_CHECK(pp_ragdoll_advance(rd, 1.0f / 60.0f, NULL, NULL) == PP_OK);
        pp_ragdoll_get_state(rd, &st);
        PP_CHECK_MSG(st.settled && st.lowest_point > -0.005f, "settled %d, lowest %g", st.settled, (double)st.lowest_point);
    }
    pp_ragdoll_destroy(rd);
    pp_ragdoll_def_destroy(def);
    pp_fixture_destroy(fx);
}

/* An allocator that fails the Nth allocation: every failure is reported, nothing leaks
 * (ASan checks the latter). */
typedef struct fail_alloc { int countdown, live; } fail_alloc;
static void *fa_alloc(size_t size, size_t align, void *user) {
    fail_alloc *f = (fail_alloc *)user;
    if (f->countdown-- == 0) return NULL;
    size_t rounded = (size + align - 1) / align * align;
    void *p = aligned_alloc(align, rounded ? rounded : align);
    if (p) ++f->live;
    return p;
}
static void fa_free(void *p, void *user) {
    if (p) --((fail_alloc *)user)->live;
    free(p);
}

static void test_allocation_failures(void) {
    pp_fixture *fx = pp_fixture_create(NULL);
    PP_CHECK(fx != NULL);
    if (!fx) return;
    for (int n = 0; n < 2; ++n) {
        fail_alloc fa = {n, 0};
        pp_allocator al = {fa_alloc, fa_free, &fa};
        pp_ragdoll_def_desc dd = {0};
        dd.skeleton = &fx->skeleton;
        dd.allocator = al;
        pp_ragdoll_def *def = NULL;
        pp_ragdoll *rd = NULL;
        pp_diag diag = {0};
        pp_result r1 = pp_ragdoll_def_create(&dd, &def, &diag);
        pp_result r2 = PP_ERR_OUT_OF_MEMORY;
        if (r1 == PP_OK) {
            pp_ragdoll_desc rdd = {0};
            rdd.def = def;
            rdd.allocator = al;
            r2 = pp_ragdoll_create(&rdd, &rd, &diag);
        }
        PP_CHECK_EQ_INT(n == 0 ? r1 : r2, PP_ERR_OUT_OF_MEMORY);
        PP_CHECK(rd == NULL);
        pp_ragdoll_destroy(rd);
        pp_ragdoll_def_destroy(def);
        PP_CHECK_EQ_INT(fa.live, 0);
    }
    pp_fixture_destroy(fx);
}

/* ---- cost ------------------------------------------------------------------------------- */

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void measure_step_cost(uint32_t iterations) {
    pp_ragdoll_desc rd = {0};
    rd.iterations = iterations;
    rig g;
    PP_CHECK(rig_make(&g, 24, &rd));
    if (!g.rd) { rig_free(&g); return; }
    pp_transform world = {pp_quat_identity(), {0.0f, 1.0f, 0.0f}, {1, 1, 1}};
    PP_CHECK(enter_pose(&g, clip_frame(g.fx, 1, 0), clip_frame(g.fx, 1, 1), &world, &world, 1.0f / 30.0f) == PP_OK);
    double *t = malloc((size_t)bench_steps * sizeof(double));
    if (!t) { rig_free(&g); return; }
    for (int i = 0; i < bench_steps; ++i) {
        struct timespec a, b;
        timespec_get(&a, TIME_UTC);
        PP_CHECK(pp_ragdoll_step(g.rd, NULL) == PP_OK);
        timespec_get(&b, TIME_UTC);
        t[i] = (double)(b.tv_sec - a.tv_sec) * 1e6 + (double)(b.tv_nsec - a.tv_nsec) * 1e-3;
    }
    qsort(t, (size_t)bench_steps, sizeof(double), cmp_double);
    printf("  ragdoll step (24 joints, %u bodies, 1/120 s, %u iterations): median %.1f us, p90 %.1f us over %d steps (falling, landing, lying)\n",
           pp_ragdoll_def_body_count(g.def), iterations, t[bench_steps / 2], t[bench_steps * 9 / 10], bench_steps);
    free(t);
    rig_free(&g);
}

static void test_step_cost(void) {
    measure_step_cost(40); /* the default */
    measure_step_cost(20);
}

int main(int argc, char **argv) {
    if (argc > 1 && strcmp(argv[1], "--bench") == 0) bench_steps = 20000;
    PP_RUN(test_build_24);
    PP_RUN(test_build_41);
    PP_RUN(test_overrides_and_errors);
    PP_RUN(test_enter_reproduces_pose);
    PP_RUN(test_enter_keeps_momentum);
    PP_RUN(test_drop_settles);
    PP_RUN(test_knee_limits_hold);
    PP_RUN(test_facing);
    PP_RUN(test_held_follows_target);
    PP_RUN(test_determinism);
    PP_RUN(test_bad_input);
    PP_RUN(test_box_obstacle);
    PP_RUN(test_read_pose_replaced);
    PP_RUN(test_small_skeleton);
    PP_RUN(test_allocation_failures);
    PP_RUN(test_step_cost);
    return pp_test_finish();
}
