/* test_pose.c: N-way blending, phase-synchronised blends, local-to-model, skinning,
 * and the fixture's analytic foot trajectories. */
#include "pp_test.h"
#include "fixtures.h"
#include "pp_pose.h"

#include <stdlib.h>
#include <string.h>

#define FOOT_Y PP_FIXTURE_FOOT_HEIGHT

static pp_transform trs(pp_quat q, pp_vec3 t, pp_vec3 s) {
    pp_transform r = {q, t, s};
    return r;
}

static pp_vec3 model_pos(const pp_mat4 *m) { return pp_mat4_translation(m); }

/* model-space matrices of a local pose */
static void l2m(const pp_skeleton *sk, const pp_transform *local, pp_mat4 *model) {
    pp_local_to_model_job job = {sk, local, model, sk->joint_count, NULL};
    PP_CHECK_EQ_INT(pp_local_to_model_run(&job), PP_OK);
}

static void test_blend_weights(void) {
    pp_transform rest[1] = {pp_transform_identity()};
    pp_transform a[1] = {trs(pp_quat_identity(), pp_v3(0, 0, 0), pp_v3(1, 1, 1))};
    pp_transform b[1] = {trs(pp_quat_axis_angle(pp_v3(0, 0, 1), 1.0f), pp_v3(4, -8, 2), pp_v3(3, 1, 2))};
    pp_transform out[1], out2[1];
    pp_blend_layer layers[2] = {{a, 1.0f}, {b, 3.0f}};
    pp_blend_job job = {layers, 2, rest, 1, out};
    PP_CHECK_EQ_INT(pp_blend_run(&job), PP_OK);
    PP_CHECK_NEAR(out[0].translation.x, 3.0, 1e-6);
    PP_CHECK_NEAR(out[0].translation.y, -6.0, 1e-6);
    PP_CHECK_NEAR(out[0].translation.z, 1.5, 1e-6);
    PP_CHECK_NEAR(out[0].scale.x, 2.5, 1e-6);
    PP_CHECK_NEAR(out[0].scale.z, 1.75, 1e-6);
    /* nlerp: normalised 0.25 a + 0.75 b, about Z */
    float qz = 0.75f * sinf(0.5f), qw = 0.25f + 0.75f * cosf(0.5f);
    float n = sqrtf(qz * qz + qw * qw);
    PP_CHECK_NEAR(out[0].rotation.z, qz / n, 1e-6);
    PP_CHECK_NEAR(out[0].rotation.w, qw / n, 1e-6);
    /* unnormalised weights: same result */
    layers[0].weight = 0.5f;
    layers[1].weight = 1.5f;
    pp_blend_job job2 = {layers, 2, rest, 1, out2};
    PP_CHECK_EQ_INT(pp_blend_run(&job2), PP_OK);
    PP_CHECK_NEAR(out2[0].translation.y, out[0].translation.y, 1e-6);
    PP_CHECK_NEAR(out2[0].rotation.z, out[0].rotation.z, 1e-6);
    /* a zero-weight layer contributes nothing, even with NULL pose */
    pp_blend_layer three[3] = {{a, 1.0f}, {NULL, 0.0f}, {b, 3.0f}};
    pp_blend_job job3 = {three, 3, rest, 1, out2};
    PP_CHECK_EQ_INT(pp_blend_run(&job3), PP_OK);
    PP_CHECK_NEAR(out2[0].translation.x, 3.0, 1e-6);
}

static void test_blend_sign_fix(void) {
    pp_transform rest[1] = {pp_transform_identity()};
    pp_quat q1 = pp_quat_axis_angle(pp_v3(1, 2, 3), 0.7f), q2 = pp_quat_axis_angle(pp_v3(-1, 0, 2), 1.9f);
    pp_quat nq2 = {-q2.x, -q2.y, -q2.z, -q2.w};
    pp_transform a[1] = {trs(q1, pp_v3(0, 0, 0), pp_v3(1, 1, 1))};
    pp_transform b[1] = {trs(q2, pp_v3(0, 0, 0), pp_v3(1, 1, 1))};
    pp_transform c[1] = {trs(nq2, pp_v3(0, 0, 0), pp_v3(1, 1, 1))};
    for (int i = 0; i <= 10; ++i) {
        float w = (float)i / 10.0f;
        pp_transform o1[1], o2[1];
        pp_blend_layer l1[2] = {{a, 1.0f - w}, {b, w}}, l2[2] = {{a, 1.0f - w}, {c, w}};
        pp_blend_job j1 = {l1, 2, rest, 1, o1}, j2 = {l2, 2, rest, 1, o2};
        PP_CHECK_EQ_INT(pp_blend_run(&j1), PP_OK);
        PP_CHECK_EQ_INT(pp_blend_run(&j2), PP_OK);
        PP_CHECK_NEAR(fabsf(pp_quat_dot(o1[0].rotation, o2[0].rotation)), 1.0, 1e-6);
        /* the blend is the short-way nlerp */
        pp_quat ref = pp_quat_nlerp(q1, q2, w);
        PP_CHECK_NEAR(fabsf(pp_quat_dot(o1[0].rotation, ref)), 1.0, 1e-6);
    }
    /* q and -q blend to q */
    pp_quat nq1 = {-q1.x, -q1.y, -q1.z, -q1.w};
    pp_transform d[1] = {trs(nq1, pp_v3(0, 0, 0), pp_v3(1, 1, 1))}, o[1];
    pp_blend_layer l[2] = {{a, 0.5f}, {d, 0.5f}};
    pp_blend_job j = {l, 2, rest, 1, o};
    PP_CHECK_EQ_INT(pp_blend_run(&j), PP_OK);
    PP_CHECK_NEAR(fabsf(pp_quat_dot(o[0].rotation, q1)), 1.0, 1e-6);
}

static void test_blend_zero_weight_and_validation(void) {
    pp_transform rest[2] = {trs(pp_quat_axis_angle(pp_v3(0, 1, 0), 0.3f), pp_v3(1, 2, 3), pp_v3(1, 1, 1)),
                            trs(pp_quat_identity(), pp_v3(0, 1, 0), pp_v3(2, 2, 2))};
    pp_transform a[2] = {pp_transform_identity(), pp_transform_identity()};
    pp_transform out[2];
    pp_blend_layer l[2] = {{a, 0.0f}, {a, 0.0f}};
    pp_blend_job job = {l, 2, rest, 2, out};
    PP_CHECK_EQ_INT(pp_blend_run(&job), PP_OK);
    PP_CHECK(memcmp(out, rest, sizeof rest) == 0);
    pp_blend_job none = {NULL, 0, rest, 2, out};
    memset(out, 0, sizeof out);
    PP_CHECK_EQ_INT(pp_blend_run(&none), PP_OK);
    PP_CHECK(memcmp(out, rest, sizeof rest) == 0);

    memset(out, 0x77, sizeof out);
    unsigned char before[sizeof out];
    memcpy(before, out, sizeof out);
    l[0].weight = -1.0f;
    l[1].weight = 2.0f;
    PP_CHECK(!pp_blend_validate(&job));
    PP_CHECK_EQ_INT(pp_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    l[0].weight = NAN;
    PP_CHECK_EQ_INT(pp_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    l[0].weight = INFINITY;
    PP_CHECK_EQ_INT(pp_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    l[0].weight = 3e38f; /* each finite, the sum overflows */
    l[1].weight = 3e38f;
    PP_CHECK_EQ_INT(pp_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    l[1].weight = 2.0f;
    l[0].weight = 1.0f;
    l[0].pose = NULL;
    PP_CHECK_EQ_INT(pp_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(memcmp(out, before, sizeof out) == 0);
    PP_CHECK_EQ_INT(pp_blend_run(NULL), PP_ERR_INVALID_ARGUMENT);
}

static void test_sync_duration_and_advance(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 24});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_clip *walk = &f->clips[1], *run = &f->clips[2];
    pp_sync_clip layers[2] = {{walk, 1.0f}, {run, 3.0f}};
    float D = pp_sync_duration(layers, 2);
    PP_CHECK_NEAR(D, (walk->duration + 3.0f * run->duration) / 4.0f, 1e-6);
    layers[0].weight = 0.0f;
    PP_CHECK_NEAR(pp_sync_duration(layers, 2), run->duration, 1e-6);
    layers[1].weight = 0.0f;
    PP_CHECK_NEAR(pp_sync_duration(layers, 2), 0.0, 0.0);
    PP_CHECK_NEAR(pp_sync_advance(layers, 2, 0.3f, 0.1f, 1.0f), 0.3, 1e-7); /* no duration: phase holds */
    layers[0].weight = 1.0f;
    layers[1].weight = 1.0f;
    D = pp_sync_duration(layers, 2);
    float p = pp_sync_advance(layers, 2, 0.1f, 0.05f, 1.0f);
    PP_CHECK_NEAR(p, 0.1 + 0.05 / D, 1e-6);
    p = pp_sync_advance(layers, 2, 0.1f, 0.05f, 2.0f); /* speed factor */
    PP_CHECK_NEAR(p, 0.1 + 0.1 / D, 1e-6);
    p = pp_sync_advance(layers, 2, 0.9f, D * 0.25f, 1.0f); /* wraps */
    PP_CHECK_NEAR(p, 0.15, 1e-5);
    p = pp_sync_advance(layers, 2, 0.1f, -D * 0.2f, 1.0f); /* backwards wraps too */
    PP_CHECK_NEAR(p, 0.9, 1e-5);
    PP_CHECK(p >= 0.0f && p < 1.0f);
    /* frame-rate independence: 1000 small steps == 10 large ones */
    float a = 0.0f, b = 0.0f;
    for (int i = 0; i < 1000; ++i) a = pp_sync_advance(layers, 2, a, 0.0013f, 1.0f);
    for (int i = 0; i < 10; ++i) b = pp_sync_advance(layers, 2, b, 0.13f, 1.0f);
    PP_CHECK_NEAR(a, b, 1e-4);
    pp_fixture_destroy(f);
}

/* Reference: sample each clip into scratch at its sync ratio, then blend. */
static void reference_blend(const pp_skeleton *sk, const pp_sync_clip *layers, uint32_t count, float phase,
                            pp_transform *out) {
    pp_transform scratch[8][128];
    pp_blend_layer bl[8];
    for (uint32_t i = 0; i < count; ++i) {
        pp_sample_job sj = {layers[i].clip, pp_sync_clip_ratio(layers[i].clip, phase), scratch[i], 128};
        PP_CHECK_EQ_INT(pp_sample_run(&sj), PP_OK);
        bl[i].pose = scratch[i];
        bl[i].weight = layers[i].weight;
    }
    pp_blend_job bj = {bl, count, sk->rest, sk->joint_count, out};
    PP_CHECK_EQ_INT(pp_blend_run(&bj), PP_OK);
}

static void test_fused_matches_reference(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 67, .seed = 3});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_skeleton *sk = &f->skeleton;
    srand(12345);
    float max_t = 0.0f, max_q = 0.0f, max_m = 0.0f;
    for (int it = 0; it < 200; ++it) {
        uint32_t count = 1u + (uint32_t)(it % 5);
        pp_sync_clip layers[5];
        for (uint32_t i = 0; i < count; ++i) {
            layers[i].clip = &f->clips[(uint32_t)(it + (int)i * 2) % f->clip_count];
            layers[i].weight = (float)(rand() % 100) / 50.0f;
        }
        layers[0].weight += 0.01f;
        float phase = (float)rand() / (float)RAND_MAX;
        pp_transform fused[67], ref[67];
        pp_sync_blend_job job = {sk, layers, count, phase, fused, 67, PP_SYNC_PHASE, NULL};
        PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_OK);
        reference_blend(sk, layers, count, phase, ref);
        pp_mat4 mf[67], mr[67];
        l2m(sk, fused, mf);
        l2m(sk, ref, mr);
        for (int j = 0; j < 67; ++j) {
            float dm = pp_v3_len(pp_v3_sub(model_pos(&mf[j]), model_pos(&mr[j])));
            if (dm > max_m) max_m = dm;
            float dt = pp_v3_len(pp_v3_sub(fused[j].translation, ref[j].translation));
            float ds = pp_v3_len(pp_v3_sub(fused[j].scale, ref[j].scale));
            float dq = 1.0f - fabsf(pp_quat_dot(fused[j].rotation, ref[j].rotation));
            if (dt > max_t) max_t = dt;
            if (ds > max_t) max_t = ds;
            if (dq > max_q) max_q = dq;
            PP_CHECK_NEAR(pp_quat_dot(fused[j].rotation, fused[j].rotation), 1.0, 1e-5);
        }
    }
    PP_CHECK_MSG(max_t < 1e-5f, "fused vs reference translation/scale differ by %g", (double)max_t);
    PP_CHECK_MSG(max_q < 1e-5f, "fused vs reference rotation differ: 1-|dot| = %g", (double)max_q);
    PP_CHECK_MSG(max_m < 1e-5f, "fused vs reference joint positions in model space differ by %g m", (double)max_m);
    pp_fixture_destroy(f);
}

/* A joint that turns a lot between two frames (60 degrees, as the Knight's lower leg in
 * its walk): the fused path must weigh that layer by its weight alone, as the reference
 * does. An un-normalised lerp between the frames is shorter by cos(15 deg) at mid-frame,
 * so that layer would lose ~3% of its weight and the chain's tip would move by
 * millimetres. Model space, metres, phases between frames. */
static void test_fused_reference_large_turn(void) {
    enum { J = 3, F = 7 };
    const int16_t parents[J] = {-1, 0, 1};
    pp_transform rest[J];
    for (int j = 0; j < J; ++j) rest[j] = trs(pp_quat_identity(), pp_v3(0, j ? -0.5f : 1.0f, 0), pp_v3(1, 1, 1));
    const pp_skeleton sk = {J, parents, rest, NULL, NULL};
    static pp_transform fa[F * J], fb[F * J];
    for (int f = 0; f < F; ++f)
        for (int j = 0; j < J; ++j) {
            /* clip a: joint 1 swings 60 degrees per frame; clip b: a slow sway */
            float angle_a = j == 1 ? (float)f * 1.0471976f : 0.1f * (float)j;
            float angle_b = j == 1 ? -0.3f + 0.05f * (float)f : 0.05f * (float)f;
            fa[f * J + j] = trs(pp_quat_axis_angle(pp_v3(1, 0, 0), angle_a), rest[j].translation, pp_v3(1, 1, 1));
            fb[f * J + j] = trs(pp_quat_axis_angle(pp_v3(1, 0, 0), angle_b), rest[j].translation, pp_v3(1, 1, 1));
        }
    pp_clip ca = {"a", 1.0f, F, J, 0, 0, 0.0f, 0.0f, fa, NULL, 0, NULL};
    pp_clip cb = ca;
    cb.name = "b";
    cb.frames = fb;
    double worst = 0.0;
    for (int i = 0; i < 97; ++i) {
        float phase = ((float)i + 0.5f) / 97.0f; /* never on a frame of these 7-frame clips */
        pp_sync_clip layers[2] = {{&ca, 0.7f}, {&cb, 0.3f}};
        pp_transform fused[J], ref[J];
        pp_mat4 mf[J], mr[J];
        pp_sync_blend_job job = {&sk, layers, 2, phase, fused, J, PP_SYNC_PHASE, NULL};
        PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_OK);
        reference_blend(&sk, layers, 2, phase, ref);
        l2m(&sk, fused, mf);
        l2m(&sk, ref, mr);
        for (int j = 0; j < J; ++j) {
            double d = (double)pp_v3_len(pp_v3_sub(model_pos(&mf[j]), model_pos(&mr[j])));
            if (d > worst) worst = d;
        }
    }
    PP_CHECK_MSG(worst < 1e-6, "fused vs reference in model space: %.3g m", worst);
}

/* A copy of clip whose cycle starts `shift` frames later (sync marker moves accordingly),
 * stretched to another duration. Frames are owned by the caller's buffer. */
static pp_clip shifted_copy(const pp_clip *src, uint32_t shift, float duration, pp_transform *buf) {
    uint32_t fc = src->frame_count, n = src->joint_count, cyc = fc - 1;
    for (uint32_t f = 0; f < cyc; ++f)
        memcpy(buf + (size_t)f * n, src->frames + (size_t)((f + shift) % cyc) * n, n * sizeof(pp_transform));
    memcpy(buf + (size_t)cyc * n, buf, n * sizeof(pp_transform));
    pp_clip c = *src;
    c.frames = buf;
    c.duration = duration;
    c.sync_phase = (float)(cyc - shift % cyc) / (float)cyc;
    if (c.sync_phase >= 1.0f) c.sync_phase -= 1.0f;
    c.root_motion = NULL;
    c.flags &= ~(uint32_t)PP_CLIP_ROOT_MOTION;
    return c;
}


/* pp_sync_blend_joints_run writes exactly what the full job writes, for the listed joints
 * only; others are untouched; bad indices are refused. */
static void test_sync_blend_joint_subset(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 67, .seed = 5});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_skeleton *sk = &f->skeleton;
    static const uint16_t chain[] = {0, 3, 17, 40, 66};
    for (int it = 0; it < 50; ++it) {
        pp_sync_clip layers[3];
        uint32_t count = 1u + (uint32_t)(it % 3);
        for (uint32_t i = 0; i < count; ++i) {
            layers[i].clip = &f->clips[(uint32_t)(it + (int)i) % f->clip_count];
            layers[i].weight = 0.2f + 0.3f * (float)i;
        }
        float phase = (float)it / 50.0f;
        pp_transform full[67], part[67];
        memset(part, 0xAB, sizeof part);
        pp_sync_blend_job job = {sk, layers, count, phase, full, 67, PP_SYNC_PHASE, NULL};
        PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_OK);
        job.output = part;
        PP_CHECK_EQ_INT(pp_sync_blend_joints_run(&job, chain, 5), PP_OK);
        for (int j = 0; j < 67; ++j) {
            bool listed = j == 0 || j == 3 || j == 17 || j == 40 || j == 66;
            uint8_t marker[sizeof(pp_transform)];
            memset(marker, 0xAB, sizeof marker);
            if (listed) PP_CHECK(memcmp(&part[j], &full[j], sizeof(pp_transform)) == 0);
            else PP_CHECK(memcmp(&part[j], marker, sizeof marker) == 0);
        }
    }
    pp_transform out[67];
    pp_sync_clip one = {&f->clips[0], 1.0f};
    pp_sync_blend_job job = {sk, &one, 1, 0.3f, out, 67, PP_SYNC_PHASE, NULL};
    static const uint16_t bad[] = {1, 67};
    PP_CHECK_EQ_INT(pp_sync_blend_joints_run(&job, bad, 2), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_sync_blend_joints_run(&job, NULL, 1), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_sync_blend_joints_run(&job, NULL, 0), PP_OK);
    pp_fixture_destroy(f);
}

static void test_phase_sync_markers(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_skeleton *sk = &f->skeleton;
    const pp_clip *walk = &f->clips[1];
    pp_transform *buf = malloc((size_t)walk->frame_count * 41 * sizeof(pp_transform));
    if (!buf) { PP_CHECK(buf != NULL); pp_fixture_destroy(f); return; }
    /* the same cycle, starting 9 frames later and lasting twice as long: a synchronised
     * blend with the original must reproduce the original at every phase */
    pp_clip other = shifted_copy(walk, 9, walk->duration * 2.0f, buf);
    PP_CHECK_EQ_INT(pp_clip_validate(&other, 41, NULL), PP_OK);
    PP_CHECK(other.sync_phase > 0.0f);
    for (int i = 0; i < 50; ++i) {
        float phase = (float)i / 50.0f;
        pp_transform alone[41], mixed[41];
        pp_sync_clip one[1] = {{walk, 1.0f}}, two[2] = {{walk, 0.4f}, {&other, 0.6f}};
        pp_sync_blend_job j1 = {sk, one, 1, phase, alone, 41, PP_SYNC_PHASE, NULL}, j2 = {sk, two, 2, phase, mixed, 41, PP_SYNC_PHASE, NULL};
        PP_CHECK_EQ_INT(pp_sync_blend_run(&j1), PP_OK);
        PP_CHECK_EQ_INT(pp_sync_blend_run(&j2), PP_OK);
        for (int j = 0; j < 41; ++j) {
            PP_CHECK_NEAR(pp_v3_len(pp_v3_sub(alone[j].translation, mixed[j].translation)), 0.0, 1e-5);
            PP_CHECK_NEAR(fabsf(pp_quat_dot(alone[j].rotation, mixed[j].rotation)), 1.0, 1e-5);
        }
    }
    free(buf);
    pp_fixture_destroy(f);
}

/* Left foot (model space) of a blend of walk/run/crouch walk, either synchronised by
 * phase or (control) with every clip at its own time t / duration. */
static pp_vec3 blended_left_foot(const pp_fixture *f, const pp_sync_clip *layers, uint32_t count, float phase,
                                 int synced, float t) {
    const pp_skeleton *sk = &f->skeleton;
    pp_transform local[41];
    pp_mat4 model[41];
    if (synced) {
        pp_sync_blend_job job = {sk, layers, count, phase, local, 41, PP_SYNC_PHASE, NULL};
        PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_OK);
    } else {
        static pp_transform scratch[3][41];
        pp_blend_layer bl[3];
        for (uint32_t i = 0; i < count; ++i) {
            pp_sample_job sj = {layers[i].clip, t / layers[i].clip->duration, scratch[i], 41};
            PP_CHECK_EQ_INT(pp_sample_run(&sj), PP_OK);
            bl[i].pose = scratch[i];
            bl[i].weight = layers[i].weight;
        }
        pp_blend_job bj = {bl, count, sk->rest, 41, local};
        PP_CHECK_EQ_INT(pp_blend_run(&bj), PP_OK);
    }
    l2m(sk, local, model);
    return model_pos(&model[f->left_foot]);
}

static void test_phase_sync_feet_in_step(void) {
    /* walk, run and crouch walk last 1.1, 0.7 and 1.4 s. Blended by shared phase, the left
     * foot plants at phase 0 and moves backward through the common stance window for
     * every weight mix (never stumbling forward); for walk/run mixes (similar posture)
     * it also stays on the ground. Blending upright with crouched legs in local space
     * changes the leg length, so height is not checked for those mixes. */
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_clip *walk = &f->clips[1], *run = &f->clips[2], *cwalk = &f->clips[4];
    PP_CHECK(walk->duration != run->duration && run->duration != cwalk->duration);
    const float mixes[][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5f, 0.5f, 0}, {0.25f, 0.75f, 0},
                              {0.3f, 0.3f, 0.4f}, {0, 0.6f, 0.4f}, {2.0f, 1.0f, 0.5f}};
    int checked = 0;
    for (size_t m = 0; m < sizeof mixes / sizeof mixes[0]; ++m) {
        pp_sync_clip layers[3] = {{walk, mixes[m][0]}, {run, mixes[m][1]}, {cwalk, mixes[m][2]}};
        const int upright = mixes[m][2] == 0.0f || (mixes[m][0] == 0.0f && mixes[m][1] == 0.0f);
        float prev_z = INFINITY;
        for (int i = 0; i <= 35; ++i) {
            float phase = 0.36f * (float)i / 35.0f; /* run's stance ends at 0.38 */
            pp_vec3 lf = blended_left_foot(f, layers, 3, phase, 1, 0.0f);
            if (upright)
                PP_CHECK_MSG(fabsf(lf.y - FOOT_Y) < 0.025f, "mix %zu phase %g: left foot at height %g", m,
                             (double)phase, (double)lf.y);
            PP_CHECK_MSG(lf.z < prev_z, "mix %zu phase %g: left foot moved forward in stance", m, (double)phase);
            prev_z = lf.z;
            ++checked;
        }
        /* just before phase 0 the left foot is still swinging forward, ahead of where it plants */
        pp_vec3 before = blended_left_foot(f, layers, 3, 0.97f, 1, 0.0f);
        pp_vec3 plant = blended_left_foot(f, layers, 3, 0.0f, 1, 0.0f);
        if (upright) PP_CHECK(before.y > FOOT_Y + 0.005f);
        PP_CHECK(before.z < plant.z);
        /* the plant (the foot's forward-most point) falls on phase 0 for every mix */
        float best_z = -INFINITY, best_phase = 0.5f;
        for (int i = 0; i < 100; ++i) {
            pp_vec3 lf = blended_left_foot(f, layers, 3, (float)i / 100.0f, 1, 0.0f);
            if (lf.z > best_z) { best_z = lf.z; best_phase = (float)i / 100.0f; }
        }
        PP_CHECK_MSG(best_phase <= 0.03f || best_phase >= 0.97f, "mix %zu: left foot plants at phase %g, not 0", m,
                     (double)best_phase);
    }
    PP_CHECK_EQ_INT(checked, 8 * 36);

    /* control: without phase sync the same walk/run blend stumbles (the foot moves
     * forward while it should be planted), so the checks above can fail */
    pp_sync_clip wr[2] = {{walk, 0.5f}, {run, 0.5f}};
    int stumbles = 0;
    float prev_z = INFINITY;
    for (int i = 0; i <= 40; ++i) {
        float t = 0.5f * walk->duration * (float)i / 40.0f; /* walk's left stance covers 0.62 of it */
        pp_vec3 lf = blended_left_foot(f, wr, 2, 0.0f, 0, t);
        if (lf.z > prev_z) ++stumbles;
        prev_z = lf.z;
    }
    PP_CHECK(stumbles > 0);
    pp_fixture_destroy(f);
}

static void test_fused_sign_fix(void) {
    /* the same walk stored with every other key in the opposite hemisphere (q and -q are
     * the same rotation): synchronised blends must not change */
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 24});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_clip *walk = &f->clips[1], *run = &f->clips[2];
    size_t count = (size_t)walk->frame_count * 24;
    pp_transform *flipped = malloc(count * sizeof(pp_transform));
    if (!flipped) { PP_CHECK(flipped != NULL); pp_fixture_destroy(f); return; }
    memcpy(flipped, walk->frames, count * sizeof(pp_transform));
    for (uint32_t fr = 1; fr < walk->frame_count; fr += 2)
        for (uint32_t j = 0; j < 24; ++j) {
            pp_quat *q = &flipped[(size_t)fr * 24 + j].rotation;
            q->x = -q->x; q->y = -q->y; q->z = -q->z; q->w = -q->w;
        }
    pp_clip fw = *walk;
    fw.frames = flipped;
    PP_CHECK_EQ_INT(pp_clip_validate(&fw, 24, NULL), PP_OK);
    for (int i = 0; i < 40; ++i) {
        float phase = ((float)i + 0.37f) / 40.0f;
        pp_sync_clip a[2] = {{walk, 0.6f}, {run, 0.4f}}, b[2] = {{&fw, 0.6f}, {run, 0.4f}};
        pp_transform pa[24], pb[24];
        pp_sync_blend_job ja = {&f->skeleton, a, 2, phase, pa, 24, PP_SYNC_PHASE, NULL}, jb = {&f->skeleton, b, 2, phase, pb, 24, PP_SYNC_PHASE, NULL};
        PP_CHECK_EQ_INT(pp_sync_blend_run(&ja), PP_OK);
        PP_CHECK_EQ_INT(pp_sync_blend_run(&jb), PP_OK);
        for (int j = 0; j < 24; ++j) PP_CHECK_NEAR(fabsf(pp_quat_dot(pa[j].rotation, pb[j].rotation)), 1.0, 1e-6);
        /* and with the flipped clip first (the reference hemisphere of the sum changes) */
        pp_sync_clip c[2] = {{run, 0.4f}, {&fw, 0.6f}};
        pp_sync_blend_job jc = {&f->skeleton, c, 2, phase, pb, 24, PP_SYNC_PHASE, NULL};
        PP_CHECK_EQ_INT(pp_sync_blend_run(&jc), PP_OK);
        for (int j = 0; j < 24; ++j) PP_CHECK_NEAR(fabsf(pp_quat_dot(pa[j].rotation, pb[j].rotation)), 1.0, 1e-6);
    }
    free(flipped);
    pp_fixture_destroy(f);
}

static void test_sync_blend_zero_and_validation(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 24});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_skeleton *sk = &f->skeleton;
    pp_transform out[24];
    pp_sync_clip layers[2] = {{&f->clips[1], 0.0f}, {&f->clips[2], 0.0f}};
    pp_sync_blend_job job = {sk, layers, 2, 0.3f, out, 24, PP_SYNC_PHASE, NULL};
    PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_OK);
    PP_CHECK(memcmp(out, sk->rest, sizeof out) == 0);

    memset(out, 0x33, sizeof out);
    unsigned char before[sizeof out];
    memcpy(before, out, sizeof out);
    layers[0].weight = 1.0f;
    job.phase = NAN;
    PP_CHECK(!pp_sync_blend_validate(&job));
    PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    job.phase = 0.3f;
    job.output_count = 23;
    PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    job.output_count = 24;
    layers[1].weight = -0.5f;
    PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    layers[0].weight = 3e38f;
    layers[1].weight = 3e38f;
    PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    layers[0].weight = 1.0f;
    layers[1].weight = 0.5f;
    pp_clip small = f->clips[2];
    small.joint_count = 12;
    layers[1].clip = &small;
    PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    layers[1].clip = NULL;
    PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(memcmp(out, before, sizeof out) == 0);
    layers[1].clip = &f->clips[2];
    PP_CHECK(pp_sync_blend_validate(&job));
    job.phase = 7.3f; /* wrapped */
    pp_transform out2[24];
    PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_OK);
    memcpy(out2, out, sizeof out);
    job.phase = 0.3f;
    PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_OK);
    for (int j = 0; j < 24; ++j) PP_CHECK_NEAR(out[j].translation.y, out2[j].translation.y, 1e-5);
    pp_fixture_destroy(f);
}

static void test_root_velocity(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 24, .root_motion = 1});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_clip *idle = &f->clips[0], *walk = &f->clips[1], *run = &f->clips[2];
    pp_sync_clip one[1] = {{walk, 2.0f}};
    pp_root_velocity v = pp_sync_root_velocity(one, 1, 0.3f);
    PP_CHECK_NEAR(v.linear.z, f->design_speed[1], 1e-3);
    PP_CHECK_NEAR(v.linear.x, 0.0, 1e-6);
    PP_CHECK_NEAR(v.yaw_rate, 0.0, 1e-6);
    /* walk+run: each clip's displacement per cycle, over the blended cycle duration */
    pp_sync_clip two[2] = {{walk, 1.0f}, {run, 1.0f}};
    double D = 0.5 * ((double)walk->duration + (double)run->duration);
    double expect = 0.5 * ((double)f->design_speed[1] * walk->duration + (double)f->design_speed[2] * run->duration) / D;
    v = pp_sync_root_velocity(two, 2, 0.7f);
    PP_CHECK_NEAR(v.linear.z, expect, 1e-3);
    /* idle (no root motion) dilutes it */
    pp_sync_clip three[2] = {{walk, 1.0f}, {idle, 1.0f}};
    D = 0.5 * ((double)walk->duration + (double)idle->duration);
    v = pp_sync_root_velocity(three, 2, 0.1f);
    PP_CHECK_NEAR(v.linear.z, 0.5 * (double)f->design_speed[1] * walk->duration / D, 1e-3);
    pp_sync_clip none[1] = {{walk, 0.0f}};
    v = pp_sync_root_velocity(none, 1, 0.1f);
    PP_CHECK_NEAR(v.linear.z, 0.0, 0.0);
    pp_fixture_destroy(f);
}

static void test_local_to_model_hand(void) {
    const int16_t parents[3] = {-1, 0, 1};
    pp_transform local[3];
    /* root: at (1,0,0), 90 deg about Z; child: (0,1,0) with scale 2; grandchild: (1,0,0) */
    local[0] = trs(pp_quat_axis_angle(pp_v3(0, 0, 1), PP_PI * 0.5f), pp_v3(1, 0, 0), pp_v3(1, 1, 1));
    local[1] = trs(pp_quat_identity(), pp_v3(0, 1, 0), pp_v3(2, 2, 2));
    local[2] = trs(pp_quat_axis_angle(pp_v3(1, 0, 0), PP_PI), pp_v3(1, 0, 0), pp_v3(1, 1, 1));
    pp_skeleton sk = {3, parents, local, NULL, NULL};
    pp_mat4 m[3];
    l2m(&sk, local, m);
    /* root maps x->y, y->-x */
    PP_CHECK_NEAR(m[0].m[0], 0.0, 1e-6);
    PP_CHECK_NEAR(m[0].m[1], 1.0, 1e-6);
    PP_CHECK_NEAR(m[0].m[4], -1.0, 1e-6);
    PP_CHECK_NEAR(m[0].m[5], 0.0, 1e-6);
    PP_CHECK_NEAR(m[0].m[12], 1.0, 1e-6);
    PP_CHECK_NEAR(m[0].m[15], 1.0, 0.0);
    /* child at root * (0,1,0) = (1,0,0) + (-1,0,0) = (0,0,0), scaled by 2 */
    pp_vec3 c = model_pos(&m[1]);
    PP_CHECK_NEAR(c.x, 0.0, 1e-6);
    PP_CHECK_NEAR(c.y, 0.0, 1e-6);
    PP_CHECK_NEAR(m[1].m[1], 2.0, 1e-6); /* x axis -> 2 y */
    /* grandchild at child * (1,0,0) = 2 * R(x) = (0,2,0) */
    pp_vec3 g = model_pos(&m[2]);
    PP_CHECK_NEAR(g.x, 0.0, 1e-6);
    PP_CHECK_NEAR(g.y, 2.0, 1e-6);
    PP_CHECK_NEAR(g.z, 0.0, 1e-6);
    /* its z axis: R_x(pi) flips z, then root rotates about z and scales by 2: (0,0,-2) */
    PP_CHECK_NEAR(m[2].m[8], 0.0, 1e-6);
    PP_CHECK_NEAR(m[2].m[10], -2.0, 1e-6);
    PP_CHECK_NEAR(m[2].m[3] + m[2].m[7] + m[2].m[11], 0.0, 0.0);

    /* same as the generic matrix product */
    for (int i = 0; i < 3; ++i) {
        pp_mat4 l = pp_mat4_from_transform(&local[i]), r;
        if (parents[i] < 0) r = l;
        else pp_mat4_mul(&r, &m[parents[i]], &l);
        for (int k = 0; k < 16; ++k) PP_CHECK_NEAR(m[i].m[k], r.m[k], 1e-5);
    }
    /* world transform on the root */
    pp_mat4 world = pp_mat4_identity(), mw[3];
    world.m[13] = 5.0f;
    pp_local_to_model_job job = {&sk, local, mw, 3, &world};
    PP_CHECK_EQ_INT(pp_local_to_model_run(&job), PP_OK);
    PP_CHECK_NEAR(model_pos(&mw[2]).y, 7.0, 1e-6);
    /* validation */
    job.output_count = 2;
    PP_CHECK(!pp_local_to_model_validate(&job));
    PP_CHECK_EQ_INT(pp_local_to_model_run(&job), PP_ERR_INVALID_ARGUMENT);
    job.output_count = 3;
    job.input = NULL;
    PP_CHECK_EQ_INT(pp_local_to_model_run(&job), PP_ERR_INVALID_ARGUMENT);
}

static void test_skinning(void) {
    const int16_t parents[2] = {-1, 0};
    pp_transform local[2] = {trs(pp_quat_identity(), pp_v3(1, 2, 3), pp_v3(1, 1, 1)),
                             trs(pp_quat_axis_angle(pp_v3(0, 1, 0), PP_PI * 0.5f), pp_v3(0, 1, 0), pp_v3(1, 1, 1))};
    pp_mat4 ibm[2] = {pp_mat4_identity(), pp_mat4_identity()};
    ibm[0].m[12] = -1.0f; /* inverse bind: translate by (-1, 0, 0) */
    ibm[1].m[14] = 2.0f;  /* translate by (0, 0, 2) */
    pp_skeleton sk = {2, parents, local, ibm, NULL};
    pp_mat4 model[2], skin[2];
    l2m(&sk, local, model);
    pp_skinning_job job = {&sk, model, skin, 2};
    PP_CHECK_EQ_INT(pp_skinning_run(&job), PP_OK);
    /* joint 0: translate (1,2,3) then (-1,0,0) first: (0,2,3) */
    PP_CHECK_NEAR(skin[0].m[12], 0.0, 1e-6);
    PP_CHECK_NEAR(skin[0].m[13], 2.0, 1e-6);
    PP_CHECK_NEAR(skin[0].m[14], 3.0, 1e-6);
    /* joint 1: model = T(1,3,3) R_y(90); R_y(90) maps (0,0,2) to (2,0,0): translation (3,3,3) */
    PP_CHECK_NEAR(skin[1].m[12], 3.0, 1e-6);
    PP_CHECK_NEAR(skin[1].m[13], 3.0, 1e-6);
    PP_CHECK_NEAR(skin[1].m[14], 3.0, 1e-6);
    /* no inverse bind: copy */
    sk.inverse_bind = NULL;
    PP_CHECK_EQ_INT(pp_skinning_run(&job), PP_OK);
    PP_CHECK(memcmp(skin, model, sizeof skin) == 0);
    job.output_count = 1;
    PP_CHECK_EQ_INT(pp_skinning_run(&job), PP_ERR_INVALID_ARGUMENT);

    /* fixture: the rest pose skins to identity */
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 67});
    if (!f) { PP_CHECK(f != NULL); return; }
    pp_mat4 fm[67], fs[67];
    l2m(&f->skeleton, f->skeleton.rest, fm);
    pp_skinning_job fj = {&f->skeleton, fm, fs, 67};
    PP_CHECK_EQ_INT(pp_skinning_run(&fj), PP_OK);
    pp_mat4 id = pp_mat4_identity();
    for (int j = 0; j < 67; ++j)
        for (int k = 0; k < 16; ++k) PP_CHECK_NEAR(fs[j].m[k], id.m[k], 1e-5);
    pp_fixture_destroy(f);
}

static void test_fixture_feet_analytic(void) {
    for (int rm = 0; rm < 2; ++rm) {
        pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41, .root_motion = rm, .frame_rate = 60});
        if (!f) { PP_CHECK(f != NULL); return; }
        const pp_skeleton *sk = &f->skeleton;
        for (uint32_t c = 0; c < f->clip_count; ++c) {
            const pp_clip *clip = &f->clips[c];
            const float v = f->design_speed[c];
            const float stance = clip->contacts[0].end;
            uint32_t cyc = clip->frame_count - 1;
            pp_vec3 prev = {0, 0, 0};
            double prev_world = 0.0;
            for (uint32_t i = 0; i < cyc; ++i) {
                float r = (float)i / (float)cyc;
                pp_transform local[41];
                pp_mat4 model[41];
                pp_sample_job sj = {clip, r, local, 41};
                PP_CHECK_EQ_INT(pp_sample_run(&sj), PP_OK);
                l2m(sk, local, model);
                pp_vec3 lf = model_pos(&model[f->left_foot]);
                pp_root_sample root = pp_clip_root_at(clip, r);
                double world_z = (double)lf.z + (double)root.position.z;
                if (r < stance) {
                    PP_CHECK_NEAR(lf.y, FOOT_Y, 1e-4);
                    if (i > 0 && (float)(i - 1) / (float)cyc < stance) {
                        float dz = (lf.z - prev.z) / (clip->duration / (float)cyc);
                        PP_CHECK_NEAR(dz, -v, 1e-3);
                        if (rm && v > 0.0f) PP_CHECK_NEAR(world_z, prev_world, 1e-4); /* planted in world */
                    }
                } else {
                    PP_CHECK(lf.y >= FOOT_Y - 1e-4f);
                }
                prev = lf;
                prev_world = world_z;
            }
        }
        pp_fixture_destroy(f);
    }
}

/* A clip with contacts only (ratios and contact shares read nothing else). */
static pp_clip contact_clip(const pp_contact *c, uint32_t n, float sync_phase) {
    pp_clip k;
    memset(&k, 0, sizeof k);
    k.name = "c";
    k.duration = 1.0f;
    k.frame_count = 2;
    k.contacts = c;
    k.contact_count = n;
    k.sync_phase = sync_phase;
    return k;
}

/* PP_SYNC_CONTACTS: two gaits with the same event order (touchdown L, lift-off L,
 * touchdown R, lift-off R) but other duty factors. Every marker lands at the weighted
 * mean of the layers' markers, ratios are continuous and increase through the cycle, and
 * the blend's contacts switch at once for both layers. */
static void test_sync_registration(void) {
    const pp_contact ca[2] = {{1, 0.0f, 0.40f}, {2, 0.50f, 0.80f}};       /* walk-like: 40% stance */
    const pp_contact cb[2] = {{1, 0.20f, 0.37f}, {2, 0.70f, 0.84f}};      /* run-like: 17% stance */
    pp_clip a = contact_clip(ca, 2, 0.0f), b = contact_clip(cb, 2, 0.20f);
    pp_sync_clip layers[2] = {{&a, 1.0f}, {&b, 1.0f}};
    float r[2], sl[2];
    /* markers: a at 0, .40, .50, .80; b (relative to its sync) at 0, .17, .50, .64 */
    const float E1 = 0.285f, E2 = 0.5f, E3 = 0.72f;
    pp_sync_ratios(layers, 2, E1, PP_SYNC_CONTACTS, r, sl);
    PP_CHECK_NEAR(r[0], 0.40, 1e-5);
    PP_CHECK_NEAR(r[1], 0.37, 1e-5);
    pp_sync_ratios(layers, 2, E3, PP_SYNC_CONTACTS, r, sl);
    PP_CHECK_NEAR(r[0], 0.80, 1e-5);
    PP_CHECK_NEAR(r[1], 0.84, 1e-5);
    pp_sync_ratios(layers, 2, 0.1f, PP_SYNC_CONTACTS, r, sl);
    PP_CHECK_NEAR(sl[0], 0.40 / E1, 1e-4);
    PP_CHECK_NEAR(sl[1], 0.17 / E1, 1e-4);
    PP_CHECK_NEAR(r[0], 0.1 * 0.40 / E1, 1e-5);
    /* continuous and increasing over the cycle (unwrapped from each sync marker) */
    float prev[2] = {0.0f, 0.0f};
    for (int i = 0; i <= 1000; ++i) {
        float ph = (float)i / 1000.0f;
        if (i == 1000) ph = 0.99999f;
        pp_sync_ratios(layers, 2, ph, PP_SYNC_CONTACTS, r, sl);
        for (int k = 0; k < 2; ++k) {
            float u = r[k] - layers[k].clip->sync_phase;
            if (u < -1e-6f) u += 1.0f;
            PP_CHECK_MSG(u >= prev[k] - 1e-5f && u - prev[k] < 0.01f, "layer %d at %g: %g after %g", k,
                         (double)ph, (double)u, (double)prev[k]);
            PP_CHECK(sl[k] > 0.0f);
            prev[k] = u;
        }
    }
    /* contacts switch together: just before lift-off both layers stand, just after neither */
    PP_CHECK_NEAR(pp_sync_contact_share(layers, 2, E1 - 0.01f, PP_SYNC_CONTACTS, 1), 1.0, 1e-6);
    PP_CHECK_NEAR(pp_sync_contact_share(layers, 2, E1 + 0.01f, PP_SYNC_CONTACTS, 1), 0.0, 1e-6);
    PP_CHECK_NEAR(pp_sync_contact_share(layers, 2, E2 + 0.01f, PP_SYNC_CONTACTS, 2), 1.0, 1e-6);
    /* phase sync at the same instant: the run has lifted its foot, the walk has not */
    PP_CHECK_NEAR(pp_sync_contact_share(layers, 2, E1 - 0.01f, PP_SYNC_PHASE, 1), 0.5, 1e-6);
    /* weights move the markers: all on a, a's own timing */
    layers[1].weight = 0.0f;
    pp_sync_ratios(layers, 2, 0.33f, PP_SYNC_CONTACTS, r, sl);
    PP_CHECK_NEAR(r[0], 0.33, 1e-6);
    PP_CHECK_NEAR(sl[0], 1.0, 1e-6);
    /* PP_SYNC_PHASE is frac(phase + sync_phase) */
    layers[1].weight = 1.0f;
    pp_sync_ratios(layers, 2, 0.9f, PP_SYNC_PHASE, r, sl);
    PP_CHECK_NEAR(r[0], pp_sync_clip_ratio(&a, 0.9f), 1e-7);
    PP_CHECK_NEAR(r[1], pp_sync_clip_ratio(&b, 0.9f), 1e-7);
    PP_CHECK_NEAR(sl[1], 1.0, 1e-7);
    /* another event order (double support: touchdown L, lift-off R, touchdown R, lift-off
     * L): only the touchdowns are matched */
    const pp_contact cd[2] = {{1, 0.0f, 0.60f}, {2, 0.45f, 0.10f}};
    pp_clip d = contact_clip(cd, 2, 0.0f);
    pp_sync_clip mixed[2] = {{&a, 1.0f}, {&d, 1.0f}};
    pp_sync_ratios(mixed, 2, 0.475f, PP_SYNC_CONTACTS, r, sl);
    PP_CHECK_NEAR(r[0], 0.50, 1e-5);
    PP_CHECK_NEAR(r[1], 0.45, 1e-5);
    pp_sync_ratios(mixed, 2, 0.2f, PP_SYNC_CONTACTS, r, sl);
    PP_CHECK_NEAR(r[0], 0.2 * 0.50 / 0.475, 1e-5);
}

/* Shares are weighted votes of the labelled layers (an idle votes "planted" throughout,
 * layers without a label for the foot do not vote, -1 when none does); the contact
 * threshold is 0.5 under PP_SYNC_PHASE and 1 - PP_SYNC_LIFT_SHARE under
 * PP_SYNC_CONTACTS: a walk of 30% in its swing takes a 70% idle's foot off the ground,
 * one of 20% does not. */
static void test_sync_contact_share(void) {
    const pp_contact cw[2] = {{1, 0.0f, 0.40f}, {2, 0.50f, 0.90f}};
    const pp_contact ci[2] = {{1, 0.0f, 1.0f}, {2, 0.0f, 1.0f}};
    pp_clip walk = contact_clip(cw, 2, 0.0f), idle = contact_clip(ci, 2, 0.0f), bare = contact_clip(NULL, 0, 0.0f);
    const float tc = pp_sync_contact_threshold(PP_SYNC_CONTACTS), tp = pp_sync_contact_threshold(PP_SYNC_PHASE);
    PP_CHECK_NEAR(tc, 1.0 - PP_SYNC_LIFT_SHARE, 1e-7);
    PP_CHECK_NEAR(tp, 0.5, 1e-7);
    pp_sync_clip layers[3] = {{&walk, 0.3f}, {&idle, 0.7f}, {&bare, 5.0f}};
    float s = pp_sync_contact_share(layers, 3, 0.6f, PP_SYNC_CONTACTS, 1); /* walk swings */
    PP_CHECK_NEAR(s, 0.7, 1e-6);
    PP_CHECK(!(s > tc) && s > tp);
    PP_CHECK_NEAR(pp_sync_contact_share(layers, 3, 0.2f, PP_SYNC_CONTACTS, 1), 1.0, 1e-6);
    layers[0].weight = 0.2f;
    layers[1].weight = 0.8f;
    PP_CHECK(pp_sync_contact_share(layers, 3, 0.6f, PP_SYNC_CONTACTS, 1) > tc);
    PP_CHECK_NEAR(pp_sync_contact_share(layers + 1, 2, 0.6f, PP_SYNC_CONTACTS, 1), 1.0, 1e-6);
    PP_CHECK_NEAR(pp_sync_contact_share(layers + 2, 1, 0.6f, PP_SYNC_CONTACTS, 1), -1.0, 1e-6);
    PP_CHECK_NEAR(pp_sync_contact_share(layers, 3, 0.6f, PP_SYNC_CONTACTS, 7), -1.0, 1e-6);
    /* the idle has no markers: it plays at frac(phase + sync_phase) */
    float r[3];
    pp_sync_ratios(layers, 3, 0.6f, PP_SYNC_CONTACTS, r, NULL);
    PP_CHECK_NEAR(r[1], 0.6, 1e-6);
}


/* Four feet (a quadruped's joints 10..13: LF, RF, LH, RH). Walk (lateral sequence, three
 * paws down) against trot (diagonal pairs land together) against gallop (rotary, with a
 * flight): the layers' orders differ, so registration falls back to the longest run of
 * touchdowns they share; at the shared phase where the lead's touchdown of such a key
 * falls, every layer's clip is at its own touchdown of it. */
static void test_sync_quadruped(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 24});
    if (!f) { PP_CHECK(f != NULL); return; }
    enum { LF = 10, RF = 11, LH = 12, RH = 13 };
    const pp_contact walk_c[4] = {{LH, 0.0f, 0.75f}, {LF, 0.25f, 1.0f}, {RH, 0.5f, 0.25f}, {RF, 0.75f, 0.5f}};
    const pp_contact trot_c[4] = {{LH, 0.0f, 0.5f}, {RF, 0.0f, 0.5f}, {RH, 0.5f, 1.0f}, {LF, 0.5f, 1.0f}};
    const pp_contact gallop_c[4] = {{LH, 0.0f, 0.3125f}, {RH, 0.125f, 0.4375f}, {RF, 0.375f, 0.6875f}, {LF, 0.5f, 0.8125f}};
    pp_clip walk = f->clips[1], trot = f->clips[1], gallop = f->clips[2];
    walk.contacts = walk_c; walk.contact_count = 4; walk.sync_phase = 0.0f;
    trot.contacts = trot_c; trot.contact_count = 4; trot.sync_phase = 0.0f;
    gallop.contacts = gallop_c; gallop.contact_count = 4; gallop.sync_phase = 0.0f;
    const pp_clip *pairs[2][2] = {{&walk, &trot}, {&trot, &gallop}};
    for (int p = 0; p < 2; ++p) {
        pp_sync_markers m[2];
        pp_sync_markers_of(pairs[p][0], &m[0]);
        pp_sync_markers_of(pairs[p][1], &m[1]);
        PP_CHECK_EQ_INT(m[0].count, 8);
        PP_CHECK_EQ_INT(m[1].count, 8);   /* feet landing together share a phase, not drop the set */
        pp_sync_clip layers[2] = {{pairs[p][0], 0.5f}, {pairs[p][1], 0.5f}};
        /* every touchdown both clips have: find the shared phase where layer 0 reaches it,
         * then layer 1 must be at its own touchdown of the same foot there, for the keys
         * that registration kept (at least two: the sync marker and one more) */
        uint32_t agree = 0;
        for (uint32_t k = 0; k < 4; ++k) {
            const uint32_t foot = walk_c[k].joint;
            float t0 = -1.0f, t1 = -1.0f;
            for (uint32_t q = 0; q < 4; ++q) {
                if (pairs[p][0]->contacts[q].joint == foot) t0 = pairs[p][0]->contacts[q].start;
                if (pairs[p][1]->contacts[q].joint == foot) t1 = pairs[p][1]->contacts[q].start;
            }
            /* scan the shared phase for layer 0's ratio crossing t0 */
            float best = 1.0f, at1 = -1.0f;
            for (int i = 0; i < 4096; ++i) {
                float ph = (float)i / 4096.0f, r[2];
                pp_sync_ratios_markers(layers, m, 2, ph, PP_SYNC_CONTACTS, r, NULL);
                float d = fabsf(r[0] - t0);
                if (d > 0.5f) d = 1.0f - d;
                if (d < best) { best = d; at1 = r[1]; }
            }
            float e = fabsf(at1 - t1);
            if (e > 0.5f) e = 1.0f - e;
            if (e < 2e-3f) ++agree;
        }
        printf("  quadruped pair %d: %u of 4 touchdowns land together\n", p, agree);
        PP_CHECK_MSG(agree >= 2, "pair %d: %u touchdowns registered", p, agree);
    }
    pp_fixture_destroy(f);
}

/* The fused blend under PP_SYNC_CONTACTS is the reference blend at pp_sync_ratios. */
static void test_sync_contacts_blend(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41, .seed = 5});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_skeleton *sk = &f->skeleton;
    /* the run's right foot lands at 0.6 of its cycle, the walk's at 0.5 */
    pp_clip run = f->clips[2];
    const pp_contact rc[2] = {{(uint32_t)f->left_foot, 0.0f, 0.3f}, {(uint32_t)f->right_foot, 0.6f, 0.9f}};
    run.contacts = rc;
    run.contact_count = 2;
    pp_sync_clip layers[3] = {{&f->clips[0], 0.3f}, {&f->clips[1], 0.5f}, {&run, 0.4f}};
    float worst = 0.0f, moved = 0.0f;
    for (int i = 0; i < 64; ++i) {
        float phase = (float)i / 64.0f;
        pp_transform fused[41], ref[41], plain[41];
        pp_sync_blend_job job = {sk, layers, 3, phase, fused, 41, PP_SYNC_CONTACTS, NULL};
        PP_CHECK_EQ_INT(pp_sync_blend_run(&job), PP_OK);
        pp_sync_blend_job pj = {sk, layers, 3, phase, plain, 41, PP_SYNC_PHASE, NULL};
        PP_CHECK_EQ_INT(pp_sync_blend_run(&pj), PP_OK);
        float r[3];
        pp_sync_ratios(layers, 3, phase, PP_SYNC_CONTACTS, r, NULL);
        pp_transform scratch[3][41];
        pp_blend_layer bl[3];
        for (int k = 0; k < 3; ++k) {
            pp_sample_job sj = {layers[k].clip, r[k], scratch[k], 41};
            PP_CHECK_EQ_INT(pp_sample_run(&sj), PP_OK);
            bl[k].pose = scratch[k];
            bl[k].weight = layers[k].weight;
        }
        pp_blend_job bj = {bl, 3, sk->rest, 41, ref};
        PP_CHECK_EQ_INT(pp_blend_run(&bj), PP_OK);
        for (int j = 0; j < 41; ++j) {
            float d = pp_v3_len(pp_v3_sub(fused[j].translation, ref[j].translation));
            if (d > worst) worst = d;
            float m = pp_v3_len(pp_v3_sub(fused[j].translation, plain[j].translation)) +
                      (1.0f - fabsf(pp_quat_dot(fused[j].rotation, plain[j].rotation)));
            if (m > moved) moved = m;
        }
    }
    PP_CHECK_MSG(worst < 1e-5f, "fused vs reference at the registered ratios: %g", (double)worst);
    PP_CHECK_MSG(moved > 1e-3f, "registration changed nothing (%g): walk and run stances differ", (double)moved);
    pp_fixture_destroy(f);
}

/* Root motion under registration: the ratio runs faster or slower between markers, and
 * the velocity follows (times d ratio / d phase), so a cycle still covers each clip's
 * distance: the cycle-mean velocity equals the phase-synced one. */
static void test_sync_contacts_root_velocity(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 24, .root_motion = 1});
    if (!f) { PP_CHECK(f != NULL); return; }
    pp_clip run = f->clips[2];
    const pp_contact rc[2] = {{(uint32_t)f->left_foot, 0.0f, 0.3f}, {(uint32_t)f->right_foot, 0.6f, 0.9f}};
    run.contacts = rc;
    run.contact_count = 2;
    pp_sync_clip layers[2] = {{&f->clips[1], 0.6f}, {&run, 0.4f}};
    double mc = 0.0, mp = 0.0, spread = 0.0;
    const int N = 4000;
    for (int i = 0; i < N; ++i) {
        float ph = ((float)i + 0.5f) / (float)N;
        pp_root_velocity c = pp_sync_root_velocity_mode(layers, 2, ph, PP_SYNC_CONTACTS);
        pp_root_velocity p = pp_sync_root_velocity_mode(layers, 2, ph, PP_SYNC_PHASE);
        mc += c.linear.z / N;
        mp += p.linear.z / N;
        spread = fmax(spread, fabs((double)c.linear.z - (double)p.linear.z));
    }
    PP_CHECK_MSG(fabs(mc - mp) < 2e-3 * fabs(mp), "cycle means: registered %g, phase %g", mc, mp);
    PP_CHECK_MSG(spread > 1e-3, "registration did not change the velocity profile (%g)", spread);
    pp_root_velocity a = pp_sync_root_velocity(layers, 2, 0.3f), b = pp_sync_root_velocity_mode(layers, 2, 0.3f, PP_SYNC_PHASE);
    PP_CHECK(a.linear.z == b.linear.z && a.yaw_rate == b.yaw_rate);
    pp_fixture_destroy(f);
}

int main(void) {
    PP_RUN(test_blend_weights);
    PP_RUN(test_sync_blend_joint_subset);
    PP_RUN(test_blend_sign_fix);
    PP_RUN(test_blend_zero_weight_and_validation);
    PP_RUN(test_sync_duration_and_advance);
    PP_RUN(test_fused_matches_reference);
    PP_RUN(test_fused_reference_large_turn);
    PP_RUN(test_phase_sync_markers);
    PP_RUN(test_phase_sync_feet_in_step);
    PP_RUN(test_fused_sign_fix);
    PP_RUN(test_sync_blend_zero_and_validation);
    PP_RUN(test_root_velocity);
    PP_RUN(test_local_to_model_hand);
    PP_RUN(test_skinning);
    PP_RUN(test_fixture_feet_analytic);
    PP_RUN(test_sync_registration);
    PP_RUN(test_sync_contact_share);
    PP_RUN(test_sync_contacts_blend);
    PP_RUN(test_sync_quadruped);
    PP_RUN(test_sync_contacts_root_velocity);
    return pp_test_finish();
}
