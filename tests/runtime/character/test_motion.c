/* test_motion.c: the continuity check (pp_motion.h) sees what it claims to see. The
 * reference is the clips' own motion (positive, the largest over clips; bad dt refused);
 * synthetic frames of the fixture's rest pose carried along by the root: a steady glide
 * measures no acceleration and no body motion, a 20 cm lift in one frame is a root and
 * joint acceleration of 0.2 / dt^2 at that frame, a body turned round while the root
 * stands is its turn rate, ragdoll frames go to their own bucket, state changes keep
 * their window; and a real replay of the fixture character stays within the bounds the
 * scenarios assert. */
#include "pp_test.h"
#include "character_fixture.h"
#include "pp_motion.h"
#include "pp_trace.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static cf_pack g_pack;
static pp_sm_def *g_sm;
static pp_character_def *g_def;

#define DT (1.0f / 60.0f)

static uint32_t state_index(const char *name) {
    for (uint32_t i = 0; i < pp_sm_def_state_count(g_sm); ++i)
        if (!strcmp(pp_sm_def_state(g_sm, i)->name, name)) return i;
    return UINT32_MAX;
}

/* A frame of the rest pose placed at root (yaw about +Y for the body, the root's own
 * rotation root_yaw). */
static void make_frame(pp_character_frame *f, pp_mat4 *world, pp_vec3 root, float body_yaw, float root_yaw,
                       uint32_t state, bool changed, double t) {
    const pp_skeleton *sk = pp_character_def_skeleton(g_def);
    pp_transform rt = pp_transform_identity();
    rt.translation = root;
    rt.rotation = pp_quat_axis_angle(pp_v3(0, 1, 0), body_yaw);
    pp_mat4 root_m = pp_mat4_from_transform(&rt);
    pp_local_to_model_job job = {sk, sk->rest, world, sk->joint_count, &root_m};
    PP_CHECK_EQ_INT(pp_local_to_model_run(&job), PP_OK);
    memset(f, 0, sizeof *f);
    f->time = t;
    f->state = state;
    f->state_changed = changed;
    f->root_position = root;
    f->root_rotation = pp_quat_axis_angle(pp_v3(0, 1, 0), root_yaw);
    f->joint_count = sk->joint_count;
    f->world = world;
}

static void test_reference(void) {
    pp_motion_reference r;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_motion_reference_of_pack(g_pack.pack, DT, NULL, &r, &d), PP_OK);
    PP_CHECK(r.joint_speed > 0.1f && r.joint_speed < 50.0f);
    PP_CHECK(r.joint_accel > 1.0f && r.joint_accel < 5000.0f);
    PP_CHECK(r.speed_clip >= 0 && r.accel_clip >= 0);
    PP_CHECK(r.body_joint < pp_character_def_skeleton(g_def)->joint_count);
    PP_CHECK_EQ_INT(pp_motion_reference_of_pack(g_pack.pack, 0.0f, NULL, &r, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_motion_reference_of_pack(g_pack.pack, 1.0f, NULL, &r, &d), PP_ERR_INVALID_ARGUMENT);
}

static void test_synthetic(void) {
    const uint32_t n = pp_character_def_skeleton(g_def)->joint_count;
    static pp_mat4 world[256];
    PP_CHECK(n <= 256);
    const uint32_t loco = state_index("locomotion"), ragdoll = state_index("ragdoll"), jump = state_index("jump");
    PP_CHECK(loco != UINT32_MAX && ragdoll != UINT32_MAX && jump != UINT32_MAX);
    pp_motion_check m;
    PP_CHECK_EQ_INT(pp_motion_check_init(&m, g_def, NULL), PP_OK);
    pp_character_frame f;
    /* 0..29: a glide at 1 m/s along +Z, root turning with it: nothing moves in the body */
    int k = 0;
    for (; k < 30; ++k) {
        make_frame(&f, world, pp_v3(0, 0, (float)k * DT), 0.0f, 0.0f, loco, false, k * (double)DT);
        PP_CHECK_EQ_INT(pp_motion_check_add(&m, &f, DT), PP_OK);
    }
    pp_motion_summary s;
    pp_motion_check_finish(&m, &s);
    PP_CHECK_EQ_INT((int)s.animated.frames, 28);
    PP_CHECK(s.animated.accel.value < 1e-2f);
    PP_CHECK(s.animated.speed.value < 1e-3f);         /* in the character's frame */
    PP_CHECK_NEAR(s.animated.root_speed.value, 1.0f, 1e-3f);
    PP_CHECK(s.animated.body_turn.value < 1e-3f);
    /* 30: a 20 cm lift in one step (the take-off pop), then it stays up: two frames of
     * 0.2 / dt^2 (up, then the stop) */
    for (; k < 40; ++k) {
        make_frame(&f, world, pp_v3(0, 0.2f, (float)k * DT), 0.0f, 0.0f, jump, k == 30, k * (double)DT);
        PP_CHECK_EQ_INT(pp_motion_check_add(&m, &f, DT), PP_OK);
    }
    pp_motion_check_finish(&m, &s);
    const float pop = 0.2f / (DT * DT);
    PP_CHECK_NEAR(s.animated.root_accel.value, pop, pop * 1e-3f);
    PP_CHECK_NEAR(s.animated.accel.value, pop, pop * 1e-3f);
    PP_CHECK(s.animated.accel.time > 29.5 * DT && s.animated.accel.time < 31.5 * DT);
    PP_CHECK_EQ_INT((int)s.change_count, 1);
    PP_CHECK(s.changes[0].from == loco && s.changes[0].to == jump);
    PP_CHECK_EQ_INT((int)s.changes[0].peaks.frames, (int)PP_MOTION_WINDOW);
    PP_CHECK_NEAR(s.changes[0].peaks.accel.value, pop, pop * 1e-3f);
    /* 40..59: ragdoll frames falling at 9.81 m/s^2: their own bucket */
    for (; k < 60; ++k) {
        const float t = (float)(k - 40) * DT;
        make_frame(&f, world, pp_v3(0, 1.0f - 0.5f * 9.81f * t * t, 0.0f), 0.0f, 0.0f, ragdoll, k == 40, k * (double)DT);
        PP_CHECK_EQ_INT(pp_motion_check_add(&m, &f, DT), PP_OK);
    }
    pp_motion_check_finish(&m, &s);
    PP_CHECK_EQ_INT((int)s.ragdoll.frames, 20);
    PP_CHECK_EQ_INT((int)s.change_count, 2);
    /* 60..99: out of the ragdoll, the body turns round at 6 rad/s while the root stands
     * (the get-up spin); the placement jump at the change itself is not the root's */
    for (; k < 100; ++k) {
        make_frame(&f, world, pp_v3(3.0f, 0, 0), 6.0f * (float)(k - 60) * DT, 0.0f, loco, k == 60, k * (double)DT);
        PP_CHECK_EQ_INT(pp_motion_check_add(&m, &f, DT), PP_OK);
    }
    pp_motion_check_finish(&m, &s);
    PP_CHECK_NEAR(s.animated.body_turn.value, 6.0f, 0.05f);
    PP_CHECK(s.animated.body_turn.time > 60.0 * DT);
    PP_CHECK(s.animated.speed.value > 0.5f);           /* the limbs sweep round */
    PP_CHECK_NEAR(s.animated.root_accel.value, pop, pop * 1e-3f);   /* still the lift's, not the ragdoll exit's */
    /* bad input */
    PP_CHECK_EQ_INT(pp_motion_check_add(&m, &f, 0.0f), PP_ERR_INVALID_ARGUMENT);
    f.joint_count = n + 1;
    PP_CHECK_EQ_INT(pp_motion_check_add(&m, &f, DT), PP_ERR_INVALID_ARGUMENT);
    pp_motion_check_free(&m);
    pp_motion_check_free(&m);   /* twice is harmless */
}

/* A real replay of the fixture character through the jump trace stays within the
 * scenarios' bounds (accel 3x, body turn 4x the clips'). */
static void test_replay(void) {
    char path[512];
    snprintf(path, sizeof path, "%s/content/puppet/traces/jump_valid.trace", PP_SOURCE_DIR);
    pp_trace tr;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_trace_load_file(path, NULL, &tr, &d), PP_OK);
    pp_character *ch = NULL;
    PP_CHECK_EQ_INT(pp_character_create(g_def, NULL, &ch, &d), PP_OK);
    pp_motion_reference ref;
    PP_CHECK_EQ_INT(pp_motion_reference_of_pack(g_pack.pack, DT, NULL, &ref, &d), PP_OK);
    pp_motion_check m;
    PP_CHECK_EQ_INT(pp_motion_check_init(&m, g_def, NULL), PP_OK);
    bool jumped = false;
    for (int k = 0; ch && k < 480; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, pp_trace_start(&tr) + (double)k * DT, &s);
        pp_character_frame f;
        PP_CHECK_EQ_INT(pp_character_update(ch, &s, DT, &f, NULL, &d), PP_OK);
        PP_CHECK_EQ_INT(pp_motion_check_add(&m, &f, DT), PP_OK);
        jumped |= f.state == state_index("jump");
    }
    PP_CHECK(jumped);
    pp_motion_summary s;
    pp_motion_check_finish(&m, &s);
    PP_CHECK(s.animated.frames > 400);
    PP_CHECK_MSG(s.animated.accel.value <= 3.0f * ref.joint_accel, "joint accel %.1f, clips %.1f",
                 (double)s.animated.accel.value, (double)ref.joint_accel);
    PP_CHECK_MSG(s.animated.root_accel.value <= 3.0f * ref.joint_accel, "root accel %.1f, clips %.1f",
                 (double)s.animated.root_accel.value, (double)ref.joint_accel);
    PP_CHECK_MSG(s.animated.body_turn.value <= 4.0f * ref.body_turn, "turn %.2f, clips %.2f",
                 (double)s.animated.body_turn.value, (double)ref.body_turn);
    pp_motion_check_free(&m);
    pp_character_destroy(ch);
    pp_trace_free(&tr);
}

int main(void) {
    pp_diag d = {0};
    if (cf_pack_create(&g_pack, 1, &d) != PP_OK) { printf("fixture pack: %s\n", d.message); return 1; }
    if (pp_sm_def_load_memory(cf_sm_text, strlen(cf_sm_text), "test.sm.yaml", NULL, &g_sm, &d) != PP_OK) {
        printf("%s\n", d.message);
        return 1;
    }
    if (pp_character_def_create(g_pack.pack, g_sm, NULL, &g_def, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    PP_RUN(test_reference);
    PP_RUN(test_synthetic);
    PP_RUN(test_replay);
    pp_character_def_destroy(g_def);
    pp_sm_def_destroy(g_sm);
    cf_pack_destroy(&g_pack);
    return pp_test_finish();
}
