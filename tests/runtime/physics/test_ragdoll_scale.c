/* test_ragdoll_scale.c: the ragdoll on scaled skeletons (runtime/physics/pp_ragdoll.h,
 * "Scale"). A rig and its rescaled twin (root joint scale 0.01 with every translation
 * below it x100, and scale 100 with translations x0.01) describe the same character in
 * metres: same bodies, entering and reading back round-trip to the same world joints, and
 * a drop comes to rest the same way. */
#include "pp_ragdoll.h"
#include "pp_test.h"
#include "fixtures.h"
#include "pp_pose.h"

#include <stdlib.h>
#include <string.h>

#define NJ 24

typedef struct twin {
    pp_fixture *fx;
    pp_skeleton sk;
    pp_transform rest[NJ];
    pp_ragdoll_def *def;
    pp_ragdoll *rd;
    float s;
} twin;

static bool below(const pp_skeleton *sk, uint32_t j, int32_t a) {
    for (int32_t p = sk->parents[j]; p >= 0; p = sk->parents[p])
        if (p == a) return true;
    return false;
}

/* in -> out for the twin scaled by s (uniform) at joint a: a's scale times s, the
 * translation of every joint below a divided by s (each descendant frame is scaled by s,
 * so all of their translations are in s-scaled units). */
static void twin_pose(const pp_skeleton *sk, const pp_transform *in, pp_transform *out, int32_t a, float s) {
    memcpy(out, in, sk->joint_count * sizeof *out);
    out[a].scale = pp_v3_scale(out[a].scale, s);
    for (uint32_t j = 0; j < sk->joint_count; ++j)
        if (below(sk, j, a)) out[j].translation = pp_v3_scale(out[j].translation, 1.0f / s);
}

static bool twin_make(twin *t, float s, const pp_ragdoll_desc *rdesc_or_null) {
    memset(t, 0, sizeof *t);
    t->s = s;
    pp_fixture_desc fd = {0};
    fd.joint_count = NJ;
    t->fx = pp_fixture_create(&fd);
    if (!t->fx) return false;
    t->sk = t->fx->skeleton;
    twin_pose(&t->fx->skeleton, t->fx->skeleton.rest, t->rest, 0, s);
    t->sk.rest = t->rest;
    t->sk.inverse_bind = NULL;
    pp_ragdoll_def_desc dd = {0};
    dd.skeleton = &t->sk;
    pp_diag diag = {0};
    if (pp_ragdoll_def_create(&dd, &t->def, &diag) != PP_OK) { fprintf(stderr, "scale %g: %s\n", (double)s, diag.message); return false; }
    pp_ragdoll_desc rd = rdesc_or_null ? *rdesc_or_null : (pp_ragdoll_desc){0};
    rd.def = t->def;
    if (pp_ragdoll_create(&rd, &t->rd, &diag) != PP_OK) { fprintf(stderr, "%s\n", diag.message); return false; }
    return true;
}

static void twin_free(twin *t) {
    pp_ragdoll_destroy(t->rd);
    pp_ragdoll_def_destroy(t->def);
    pp_fixture_destroy(t->fx);
}

static const pp_transform *clip_frame(const pp_fixture *fx, uint32_t clip, uint32_t frame) {
    const pp_clip *c = &fx->clips[clip];
    return c->frames + (size_t)(frame % c->frame_count) * c->joint_count;
}

static pp_result twin_enter(twin *t, const pp_transform *now_unscaled, const pp_transform *prev_unscaled,
                            const pp_transform *world, const pp_transform *world_prev, float dt) {
    pp_transform now[NJ], prev[NJ];
    twin_pose(&t->sk, now_unscaled, now, 0, t->s);
    if (prev_unscaled) twin_pose(&t->sk, prev_unscaled, prev, 0, t->s);
    pp_ragdoll_enter_desc e = {0};
    e.joint_count = NJ;
    e.local = now;
    e.local_prev_or_null = prev_unscaled ? prev : NULL;
    e.world_or_null = world;
    e.world_prev_or_null = world_prev;
    e.dt = dt;
    pp_diag diag = {0};
    pp_result r = pp_ragdoll_enter(t->rd, &e, &diag);
    if (r != PP_OK) fprintf(stderr, "enter: %s\n", diag.message);
    return r;
}

/* World joint positions of a local pose under a placement. */
static void world_joints(const pp_skeleton *sk, const pp_transform *local, const pp_transform *world, pp_vec3 *out) {
    pp_mat4 m[NJ];
    pp_mat4 w = pp_mat4_from_transform(world);
    pp_local_to_model_job job = {sk, local, m, NJ, &w};
    PP_CHECK(pp_local_to_model_run(&job) == PP_OK);
    for (uint32_t j = 0; j < NJ; ++j) out[j] = pp_mat4_translation(&m[j]);
}

/* Largest distance between each body's joint end (capsule start) and that joint in the
 * world pose given. */
static float bodies_vs_joints(const twin *t, const pp_vec3 *joints) {
    float worst = 0.0f;
    for (uint32_t b = 0; b < pp_ragdoll_def_body_count(t->def); ++b) {
        pp_ragdoll_body_info bi;
        pp_ragdoll_def_body(t->def, b, &bi);
        pp_vec3 start = pp_ragdoll_body_point(t->rd, b, pp_v3(0, 0, -0.5f * bi.length));
        worst = fmaxf(worst, pp_v3_len(pp_v3_sub(start, joints[bi.joint])));
    }
    return worst;
}

static const float scales[3] = {1.0f, 0.01f, 100.0f};

/* The same bodies for a rig and its twins (metres, kilograms). */
static void test_same_bodies(void) {
    twin t[3];
    bool ok = true;
    for (int k = 0; k < 3; ++k) ok = twin_make(&t[k], scales[k], NULL) && ok;
    PP_CHECK(ok);
    if (ok) {
        const uint32_t nb = pp_ragdoll_def_body_count(t[0].def);
        PP_CHECK_EQ_INT(nb, 21);
        for (int k = 1; k < 3; ++k) {
            PP_CHECK_EQ_INT(pp_ragdoll_def_body_count(t[k].def), nb);
            PP_CHECK_EQ_INT(pp_ragdoll_def_nonuniform_count(t[k].def), 0);
            PP_CHECK_EQ_INT(pp_ragdoll_def_root_body(t[k].def), pp_ragdoll_def_root_body(t[0].def));
            PP_CHECK_NEAR(pp_ragdoll_def_total_mass(t[k].def), pp_ragdoll_def_total_mass(t[0].def), 1e-3 * pp_ragdoll_def_total_mass(t[0].def));
            for (uint32_t b = 0; b < nb; ++b) {
                pp_ragdoll_body_info a, c;
                pp_ragdoll_def_body(t[0].def, b, &a);
                pp_ragdoll_def_body(t[k].def, b, &c);
                PP_CHECK_EQ_INT(c.joint, a.joint);
                PP_CHECK_EQ_INT(c.parent_body, a.parent_body);
                PP_CHECK_EQ_INT(c.kind, a.kind);
                PP_CHECK_MSG(fabsf(c.length - a.length) < 1e-4f && fabsf(c.radius - a.radius) < 1e-4f && fabsf(c.mass - a.mass) < 1e-3f * a.mass,
                             "scale %g body %u: length %g vs %g, radius %g vs %g, mass %g vs %g", (double)scales[k], b,
                             (double)c.length, (double)a.length, (double)c.radius, (double)a.radius, (double)c.mass, (double)a.mass);
            }
        }
    }
    for (int k = 0; k < 3; ++k) twin_free(&t[k]);
}

/* Enter from a pose, read back at once: the same world joints (1 mm), the bodies on the
 * true joints (of the build scales), local translations and scales kept (only rotations
 * and the pelvis placement are written). */
static void test_round_trip(void) {
    const pp_transform world = {pp_quat_axis_angle(pp_v3(0, 1, 0), 0.7f), {1.5f, 0.3f, -2.0f}, {1, 1, 1}};
    for (int k = 0; k < 3; ++k) {
        twin t;
        PP_CHECK(twin_make(&t, scales[k], NULL));
        if (!t.rd) { twin_free(&t); continue; }
        for (uint32_t clip = 0; clip < 3; ++clip) {
            pp_transform in[NJ], out[NJ];
            twin_pose(&t.sk, clip_frame(t.fx, clip, 7), in, 0, t.s);
            PP_CHECK(twin_enter(&t, clip_frame(t.fx, clip, 7), NULL, &world, NULL, 0.0f) == PP_OK);
            PP_CHECK(pp_ragdoll_read_pose(t.rd, NULL, out, NJ, NULL) == PP_OK);
            pp_vec3 a[NJ], b[NJ], ref[NJ];
            world_joints(&t.sk, in, &world, a);
            world_joints(&t.sk, out, &world, b);
            world_joints(&t.fx->skeleton, clip_frame(t.fx, clip, 7), &world, ref); /* the unscaled rig */
            float worst = 0.0f, worst_ref = 0.0f, worst_t = 0.0f;
            for (uint32_t j = 0; j < NJ; ++j) {
                worst = fmaxf(worst, pp_v3_len(pp_v3_sub(a[j], b[j])));
                worst_ref = fmaxf(worst_ref, pp_v3_len(pp_v3_sub(a[j], ref[j])));
                PP_CHECK(memcmp(&out[j].scale, &in[j].scale, sizeof in[j].scale) == 0);
                const int32_t bj = pp_ragdoll_def_joint_body(t.def, j);
                const int32_t p = t.sk.parents[j];
                if (!(bj >= 0 && (p < 0 || pp_ragdoll_def_joint_body(t.def, (uint32_t)p) < 0)))
                    PP_CHECK(memcmp(&out[j].translation, &in[j].translation, sizeof in[j].translation) == 0);
                else /* the pelvis: solved back in the parent's units */
                    worst_t = fmaxf(worst_t, pp_v3_len(pp_v3_sub(out[j].translation, in[j].translation)) / fmaxf(pp_v3_len(in[j].translation), 1e-6f));
            }
            PP_CHECK_MSG(worst < 1e-3f, "scale %g clip %u: read-back joints %g m from the entered ones", (double)t.s, clip, (double)worst);
            PP_CHECK_MSG(worst_ref < 1e-3f, "scale %g: twin joints %g m from the unscaled rig", (double)t.s, (double)worst_ref);
            PP_CHECK_MSG(worst_t < 1e-4f, "scale %g: pelvis translation off by %g (relative)", (double)t.s, (double)worst_t);
            /* the bodies sit on the joints of the pose with the rig's build scales (the
             * clips' squash of the spine, a few mm, is not something rigid bodies follow) */
            pp_transform in_build[NJ];
            memcpy(in_build, in, sizeof in_build);
            for (uint32_t j = 0; j < NJ; ++j) in_build[j].scale = t.rest[j].scale;
            pp_vec3 c[NJ];
            world_joints(&t.sk, in_build, &world, c);
            float on = bodies_vs_joints(&t, c);
            PP_CHECK_MSG(on < 1e-3f, "scale %g clip %u: bodies %g m off their joints", (double)t.s, clip, (double)on);
        }
        twin_free(&t);
    }
}

typedef struct drop_outcome {
    bool ok, settled;
    double settled_at;
    float lowest, final_lowest, com_y, worst_joint_y, body_joint_gap, facing_dot;
    pp_vec3 com;
    pp_ragdoll_facing facing;
    pp_transform pose[NJ];
} drop_outcome;

/* Dropped from 1 m drifting forward (as test_ragdoll's drop), 6 s; then the read-back
 * pose is put through local-to-model. */
static drop_outcome drop(float s) {
    drop_outcome o;
    memset(&o, 0, sizeof o);
    twin t;
    if (!twin_make(&t, s, NULL)) { twin_free(&t); return o; }
    const float dt = 1.0f / 60.0f;
    pp_transform world = {pp_quat_identity(), {0.0f, 1.0f, 0.0f}, {1, 1, 1}};
    pp_transform world_prev = {pp_quat_identity(), {0.0f, 1.0f, -0.5f * dt}, {1, 1, 1}};
    if (twin_enter(&t, clip_frame(t.fx, 0, 0), clip_frame(t.fx, 0, 0), &world, &world_prev, dt) != PP_OK) { twin_free(&t); return o; }
    o.lowest = 10.0f;
    o.settled_at = -1.0;
    pp_ragdoll_state st;
    for (int frame = 0; frame < 6 * 60; ++frame) {
        pp_diag diag = {0};
        if (pp_ragdoll_advance(t.rd, dt, NULL, &diag) != PP_OK) { PP_CHECK_MSG(0, "%s", diag.message); twin_free(&t); return o; }
        pp_ragdoll_get_state(t.rd, &st);
        o.lowest = fminf(o.lowest, st.lowest_point);
        if (st.settled && o.settled_at < 0.0) o.settled_at = st.time;
    }
    o.settled = st.settled;
    o.final_lowest = st.lowest_point;
    o.com = st.com;
    o.com_y = st.com.y;
    o.facing = st.facing;
    o.facing_dot = st.facing_dot;
    PP_CHECK(pp_ragdoll_read_pose(t.rd, NULL, o.pose, NJ, NULL) == PP_OK);
    pp_vec3 j[NJ];
    world_joints(&t.sk, o.pose, &world, j);
    o.worst_joint_y = INFINITY;
    for (uint32_t k = 0; k < NJ; ++k) o.worst_joint_y = fminf(o.worst_joint_y, j[k].y);
    o.body_joint_gap = bodies_vs_joints(&t, j);
    o.ok = true;
    twin_free(&t);
    return o;
}

static void test_drop_same_outcome(void) {
    drop_outcome o[3];
    for (int k = 0; k < 3; ++k) {
        o[k] = drop(scales[k]);
        PP_CHECK(o[k].ok);
        printf("  scale %-5g: settled at %.2f s, lowest %.4f m (rest %.4f), com (%.3f, %.3f, %.3f), facing %.2f, lowest joint %.3f m, bodies vs read-back joints %.2f mm\n",
               (double)scales[k], o[k].settled_at, (double)o[k].lowest, (double)o[k].final_lowest, (double)o[k].com.x,
               (double)o[k].com.y, (double)o[k].com.z, (double)o[k].facing_dot, (double)o[k].worst_joint_y, (double)(o[k].body_joint_gap * 1000.0f));
        if (!o[k].ok) continue;
        PP_CHECK_MSG(o[k].settled && o[k].settled_at > 0.3 && o[k].settled_at < 4.0, "scale %g: settled at %g s", (double)scales[k], o[k].settled_at);
        PP_CHECK(o[k].lowest > -0.03f && o[k].final_lowest > -0.005f && o[k].final_lowest < 0.01f);
        PP_CHECK(o[k].com_y > 0.0f && o[k].com_y < 0.4f);
        PP_CHECK_MSG(o[k].worst_joint_y > -0.02f, "scale %g: a read-back joint at %g m", (double)scales[k], (double)o[k].worst_joint_y);
        /* the read-back pose, with the entered scales, puts the joints where the bodies are
         * (within the solver's joint error); a read-back that lost the scale is off by metres */
        PP_CHECK_MSG(o[k].body_joint_gap < 0.01f, "scale %g: read-back joints %g m from the bodies", (double)scales[k], (double)o[k].body_joint_gap);
    }
    if (o[0].ok && o[1].ok && o[2].ok)
        for (int k = 1; k < 3; ++k) {
            /* the twins start from the same bodies to float rounding; the landing is chaotic
             * enough that rounding shows, but the outcome is the same */
            PP_CHECK_EQ_INT(o[k].facing, o[0].facing);
            PP_CHECK_MSG(fabs(o[k].settled_at - o[0].settled_at) < 1.0, "scale %g settles at %g s, unscaled %g s", (double)scales[k], o[k].settled_at, o[0].settled_at);
            PP_CHECK_MSG(pp_v3_len(pp_v3_sub(o[k].com, o[0].com)) < 0.25f, "scale %g rests %g m from the unscaled rig",
                         (double)scales[k], (double)pp_v3_len(pp_v3_sub(o[k].com, o[0].com)));
        }
}

/* Lying on its back / front: facing detected on the scaled twins as on the rig. */
static void test_facing_scaled(void) {
    for (int k = 0; k < 3; ++k)
        for (int side = 0; side < 2; ++side) {
            twin t;
            PP_CHECK(twin_make(&t, scales[k], NULL));
            if (!t.rd) { twin_free(&t); continue; }
            const float ax = side ? 0.5f * PP_PI : -0.5f * PP_PI;
            pp_transform world = {pp_quat_axis_angle(pp_v3(1, 0, 0), ax), {0.3f, 0.35f, 0.2f}, {1, 1, 1}};
            PP_CHECK(twin_enter(&t, clip_frame(t.fx, 0, 0), NULL, &world, NULL, 0.0f) == PP_OK);
            pp_ragdoll_state st;
            for (int i = 0; i < 5 * 60; ++i) PP_CHECK(pp_ragdoll_advance(t.rd, 1.0f / 60.0f, NULL, NULL) == PP_OK);
            pp_ragdoll_get_state(t.rd, &st);
            PP_CHECK(st.settled);
            PP_CHECK_MSG(st.facing == (side ? PP_RAGDOLL_FACING_DOWN : PP_RAGDOLL_FACING_UP), "scale %g side %d: facing %d (%g)",
                         (double)scales[k], side, st.facing, (double)st.facing_dot);
            twin_free(&t);
        }
}

/* A scaled rig is as deterministic as any: two instances, same bits. */
static void test_determinism_scaled(void) {
    pp_transform out[2][NJ];
    memset(out[0], 0, sizeof out[0]);
    memset(out[1], 0xff, sizeof out[1]);
    for (int r = 0; r < 2; ++r) {
        twin t;
        PP_CHECK(twin_make(&t, 0.01f, NULL));
        if (!t.rd) { twin_free(&t); return; }
        pp_transform world = {pp_quat_axis_angle(pp_v3(0, 1, 0), 0.3f), {0.0f, 1.0f, 0.0f}, {1, 1, 1}};
        pp_transform world_prev = {pp_quat_identity(), {-0.03f, 1.0f, 0.0f}, {1, 1, 1}};
        PP_CHECK(twin_enter(&t, clip_frame(t.fx, 2, 5), clip_frame(t.fx, 2, 4), &world, &world_prev, 1.0f / 30.0f) == PP_OK);
        for (int i = 0; i < 120; ++i) PP_CHECK(pp_ragdoll_advance(t.rd, 1.0f / 60.0f, NULL, NULL) == PP_OK);
        PP_CHECK(pp_ragdoll_read_pose(t.rd, NULL, out[r], NJ, NULL) == PP_OK);
        twin_free(&t);
    }
    PP_CHECK(memcmp(out[0], out[1], sizeof out[0]) == 0);
}

/* Non-uniform scale (1, 1.5, 1) on the pelvis with the translations below it re-solved: the build pose is the same in metres, so are the bodies; it is counted,
 * and entering then reading back still round-trips. */
static void test_nonuniform(void) {
    pp_fixture_desc fd = {0};
    fd.joint_count = NJ;
    pp_fixture *fx = pp_fixture_create(&fd);
    PP_CHECK(fx != NULL);
    if (!fx) return;
    const int32_t pelvis = fx->pelvis;
    pp_transform rest[NJ];
    memcpy(rest, fx->skeleton.rest, sizeof rest);
    const pp_vec3 s = pp_v3(1.0f, 1.5f, 1.0f);
    rest[pelvis].scale = pp_v3_mul(rest[pelvis].scale, s);
    /* every translation below the pelvis re-solved so that the joints stay where they were */
    pp_skeleton sk = fx->skeleton;
    sk.rest = rest;
    sk.inverse_bind = NULL;
    const pp_transform id0 = pp_transform_identity();
    pp_vec3 target[NJ];
    world_joints(&fx->skeleton, fx->skeleton.rest, &id0, target);
    for (uint32_t j = 0; j < NJ; ++j) {
        if (!below(&sk, j, pelvis)) continue;
        pp_mat4 m[NJ];
        pp_local_to_model_job job = {&sk, rest, m, NJ, NULL};
        PP_CHECK(pp_local_to_model_run(&job) == PP_OK);
        const float *a = m[sk.parents[j]].m;
        pp_vec3 d = pp_v3_sub(target[j], pp_mat4_translation(&m[sk.parents[j]]));
        pp_vec3 c0 = pp_v3(a[0], a[1], a[2]), c1 = pp_v3(a[4], a[5], a[6]), c2 = pp_v3(a[8], a[9], a[10]);
        float det = pp_v3_dot(c0, pp_v3_cross(c1, c2));
        rest[j].translation = pp_v3(pp_v3_dot(pp_v3_cross(c1, c2), d) / det, pp_v3_dot(pp_v3_cross(c2, c0), d) / det,
                                    pp_v3_dot(pp_v3_cross(c0, c1), d) / det);
    }
    pp_ragdoll_def_desc dd = {0};
    pp_ragdoll_def *plain = NULL, *def = NULL;
    dd.skeleton = &fx->skeleton;
    PP_CHECK(pp_ragdoll_def_create(&dd, &plain, NULL) == PP_OK);
    dd.skeleton = &sk;
    PP_CHECK(pp_ragdoll_def_create(&dd, &def, NULL) == PP_OK);
    if (plain && def) {
        PP_CHECK_EQ_INT(pp_ragdoll_def_nonuniform_count(plain), 0);
        uint32_t expect = 0; /* the pelvis and everything below it */
        for (uint32_t j = 0; j < NJ; ++j) expect += (j == (uint32_t)pelvis || below(&sk, j, pelvis)) ? 1u : 0u;
        PP_CHECK_EQ_INT(pp_ragdoll_def_nonuniform_count(def), expect);
        PP_CHECK_EQ_INT(pp_ragdoll_def_body_count(def), pp_ragdoll_def_body_count(plain));
        for (uint32_t b = 0; b < pp_ragdoll_def_body_count(def); ++b) {
            pp_ragdoll_body_info a, c;
            pp_ragdoll_def_body(plain, b, &a);
            pp_ragdoll_def_body(def, b, &c);
            PP_CHECK(fabsf(a.length - c.length) < 1e-4f && fabsf(a.radius - c.radius) < 1e-4f);
        }
        pp_ragdoll *rd = NULL;
        pp_ragdoll_desc rdd = {0};
        rdd.def = def;
        PP_CHECK(pp_ragdoll_create(&rdd, &rd, NULL) == PP_OK);
        if (rd) {
            pp_ragdoll_enter_desc e = {0};
            e.joint_count = NJ;
            e.local = rest;
            PP_CHECK(pp_ragdoll_enter(rd, &e, NULL) == PP_OK);
            pp_transform out[NJ];
            PP_CHECK(pp_ragdoll_read_pose(rd, NULL, out, NJ, NULL) == PP_OK);
            pp_transform id = pp_transform_identity();
            pp_vec3 a[NJ], b[NJ];
            world_joints(&sk, rest, &id, a);
            world_joints(&sk, out, &id, b);
            float worst = 0.0f;
            for (uint32_t j = 0; j < NJ; ++j) worst = fmaxf(worst, pp_v3_len(pp_v3_sub(a[j], b[j])));
            PP_CHECK_MSG(worst < 1e-3f, "non-uniform round trip: %g m", (double)worst);
            for (int i = 0; i < 120; ++i) PP_CHECK(pp_ragdoll_step(rd, NULL) == PP_OK); /* and it simulates */
            PP_CHECK(pp_ragdoll_read_pose(rd, NULL, out, NJ, NULL) == PP_OK);
            for (uint32_t j = 0; j < NJ; ++j)
                PP_CHECK(isfinite(out[j].rotation.w) && isfinite(out[j].translation.y));
        }
        pp_ragdoll_destroy(rd);
    }
    pp_ragdoll_def_destroy(plain);
    pp_ragdoll_def_destroy(def);
    pp_fixture_destroy(fx);
}

/* A skeleton whose scales make it centimetres in size is still refused, with the size. */
static void test_too_small(void) {
    twin t;
    memset(&t, 0, sizeof t);
    pp_fixture_desc fd = {0};
    fd.joint_count = NJ;
    t.fx = pp_fixture_create(&fd);
    PP_CHECK(t.fx != NULL);
    if (!t.fx) return;
    t.sk = t.fx->skeleton;
    memcpy(t.rest, t.fx->skeleton.rest, sizeof t.rest);
    t.rest[0].scale = pp_v3(0.01f, 0.01f, 0.01f); /* no compensation: a 1.8 cm character */
    t.sk.rest = t.rest;
    pp_ragdoll_def_desc dd = {0};
    dd.skeleton = &t.sk;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_ragdoll_def_create(&dd, &t.def, &diag), PP_ERR_CORRUPT);
    PP_CHECK(t.def == NULL && strstr(diag.message, "too small") != NULL);
    pp_fixture_destroy(t.fx);
}


/* A Blender IK rig in miniature, scale 100 on its root "Bone" (translations in
 * hundredths): the rig root on the floor, the pole target and the knee IK get no body;
 * the foot, parented to the rig root, hangs off the shin, which is stretched to reach it;
 * the pelvis-like "Body" is the root body and the ragdoll is one piece. */
static void test_ik_rig(void) {
    enum { N = 9 };
    static const char *const names[N] = {"Bone", "Foot.L", "Body", "Spine", "Head", "UpperLeg.L", "LowerLeg.L", "PoleTarget.L", "kneeIK.l"};
    const int16_t parents[N] = {-1, 0, 0, 2, 3, 2, 5, 0, 0};
    const pp_vec3 at[N] = {{0, 0, 0}, {0.1f, 0.05f, 0.05f}, {0, 1.0f, 0}, {0, 0.35f, 0}, {0, 0.35f, 0},
                           {0.1f, -0.05f, 0}, {0, -0.45f, 0}, {0.1f, 0.5f, 0.5f}, {0.1f, 0.5f, 0.3f}};
    pp_transform rest[N];
    for (int j = 0; j < N; ++j) {
        rest[j] = pp_transform_identity();
        rest[j].translation = j > 0 ? pp_v3_scale(at[j], 0.01f) : at[j]; /* everything is under the x100 root */
    }
    rest[0].scale = pp_v3(100.0f, 100.0f, 100.0f);
    pp_skeleton sk = {N, parents, rest, NULL, names};
    pp_ragdoll_def_desc dd = {0};
    dd.skeleton = &sk;
    pp_ragdoll_def *def = NULL;
    pp_diag diag = {0};
    PP_CHECK_MSG(pp_ragdoll_def_create(&dd, &def, &diag) == PP_OK, "%s", diag.message);
    if (!def) return;
    PP_CHECK_EQ_INT(pp_ragdoll_def_joint_body(def, 0), -1); /* rig root */
    PP_CHECK_EQ_INT(pp_ragdoll_def_joint_body(def, 7), -1); /* pole target */
    PP_CHECK_EQ_INT(pp_ragdoll_def_joint_body(def, 8), -1); /* knee IK */
    PP_CHECK_EQ_INT(pp_ragdoll_def_body_count(def), 6);
    PP_CHECK_EQ_INT(pp_ragdoll_def_root_body(def), pp_ragdoll_def_joint_body(def, 2));
    const int32_t foot = pp_ragdoll_def_joint_body(def, 1), shin = pp_ragdoll_def_joint_body(def, 6);
    PP_CHECK(foot >= 0 && shin >= 0);
    if (foot >= 0 && shin >= 0) {
        pp_ragdoll_body_info fi, si;
        pp_ragdoll_def_body(def, (uint32_t)foot, &fi);
        pp_ragdoll_def_body(def, (uint32_t)shin, &si);
        PP_CHECK_EQ_INT(fi.parent_body, shin);
        PP_CHECK_EQ_INT(fi.kind, PP_RAGDOLL_JOINT_BALL);
        /* shin joint at (0.1, 0.5, 0), foot at (0.1, 0.05, 0.05): 0.4528 m */
        PP_CHECK_NEAR(si.length, 0.4528, 1e-3);
    }
    uint32_t free_bodies = 0;
    for (uint32_t b = 0; b < pp_ragdoll_def_body_count(def); ++b) {
        pp_ragdoll_body_info bi;
        pp_ragdoll_def_body(def, b, &bi);
        free_bodies += bi.parent_body < 0 ? 1u : 0u;
    }
    PP_CHECK_EQ_INT(free_bodies, 1);
    pp_ragdoll_def_destroy(def);
}

int main(void) {
    PP_RUN(test_same_bodies);
    PP_RUN(test_round_trip);
    PP_RUN(test_drop_same_outcome);
    PP_RUN(test_facing_scaled);
    PP_RUN(test_determinism_scaled);
    PP_RUN(test_nonuniform);
    PP_RUN(test_too_small);
    PP_RUN(test_ik_rig);
    return pp_test_finish();
}
