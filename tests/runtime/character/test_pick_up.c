/* test_pick_up.c: the pick_up and carry logics (logic_pick_up.h, logic_carry.h) on the
 * fixture humanoid playing its crouch: hand-to-object error at the grasp from 8 approach
 * directions (the character starting on each side of the object, facing every way, the
 * object behind it included) and 3 object heights, a snowball grabbed on its side, and
 * carrying (the object stays in the hand while the character moves; put down on the
 * floor at the end). Prints the figures. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixtures.h"
#include "logic_carry.h"
#include "logic_pick_up.h"
#include "pp_clip.h"
#include "pp_test.h"

#define MAX_J 64
#define DT (1.0f / 60.0f)

static pp_fixture *g_fix;
static pp_pick_up_params g_params;
static pp_transform g_local[MAX_J];
static pp_mat4 g_model[MAX_J];

static void animate(const pp_clip *clip, float t) {
    pp_sample_job job = {clip, t / clip->duration, g_local, MAX_J};
    PP_CHECK(pp_sample_run(&job) == PP_OK);
}

static pp_logic_frame frame_for(pp_world *w, pp_vec3 root, float yaw) {
    pp_logic_frame f;
    memset(&f, 0, sizeof f);
    f.skeleton = &g_fix->skeleton;
    f.local = g_local;
    f.model = g_model;
    f.root = root;
    f.yaw = yaw;
    f.world = w;
    f.world_slot = 0;
    return f;
}

static uint32_t add_prop(pp_world *w, pp_vec3 at, float r) {
    pp_world_object o;
    memset(&o, 0, sizeof o);
    o.kind = PP_OBJECT_PROP;
    o.shape = PP_SHAPE_SPHERE;
    o.position = at;
    o.rotation = pp_quat_identity();
    o.radius = o.max_radius = r;
    o.half_extents = pp_v3(r, r, r);
    o.held_by = -1;
    uint32_t idx = 0;
    PP_CHECK(pp_world_add_object(w, &o, &idx) == PP_OK);
    return idx;
}

/* Runs pick_up until the grasp (or 2 s); returns the hand-to-grab error at the grasp. */
static float pick(pp_world *w, uint32_t obj, pp_vec3 root, float yaw, pp_pick_up_state *st, pp_logic_frame *out_f,
                  float *out_time) {
    const pp_clip *crouch = &g_fix->clips[3];
    animate(crouch, 0.0f);
    pp_logic_frame f = frame_for(w, root, yaw);
    memset(st, 0, sizeof *st);
    st->object = obj;
    PP_CHECK(pp_logic_pick_up.enter(st, &g_params, &f) == PP_OK);
    float t = 0.0f;
    while (!st->grasped && t < 2.0f) {
        t += DT;
        animate(crouch, t);
        f.dt = DT;
        PP_CHECK(pp_logic_pick_up.update(st, &g_params, &f) == PP_OK);
    }
    *out_f = f;
    *out_time = t;
    return st->error;
}

static void test_find_joints(void) {
    const pp_skeleton *sk = &g_fix->skeleton;
    pp_arm l, r;
    PP_CHECK(pp_logic_find_arm(sk, true, &l) == PP_OK);
    PP_CHECK(pp_logic_find_arm(sk, false, &r) == PP_OK);
    PP_CHECK(strcmp(sk->joint_names[l.hand], "l_hand") == 0 && strcmp(sk->joint_names[l.upper], "l_upper_arm") == 0);
    PP_CHECK(strcmp(sk->joint_names[r.hand], "r_hand") == 0 && strcmp(sk->joint_names[r.fore], "r_forearm") == 0);
    PP_CHECK(strcmp(sk->joint_names[g_params.bend], "spine") == 0);
    PP_CHECK(strcmp(sk->joint_names[g_params.pelvis], "pelvis") == 0);
    PP_CHECK(strcmp(sk->joint_names[g_params.legs[0].thigh], "l_thigh") == 0);
}

static void test_eight_directions_three_heights(void) {
    static const float heights[3] = {0.15f, 0.45f, 0.80f};
    float worst = 0.0f, worst_after = 0.0f, worst_time = 0.0f;
    int grasped = 0;
    for (int h = 0; h < 3; ++h) {
        for (int d = 0; d < 8; ++d) {
            const float a = (float)d * PP_PI / 4.0f;
            pp_world w;
            pp_world_init(&w, NULL);
            const pp_vec3 obj_at = pp_v3(0.3f, heights[h], -0.2f);
            const uint32_t obj = add_prop(&w, obj_at, 0.04f);
            /* start 0.7 m away on side a, facing a + 3/4 turn (the object beside or behind it) */
            const pp_vec3 start = pp_v3(obj_at.x + 0.7f * sinf(a), 0.0f, obj_at.z + 0.7f * cosf(a));
            pp_pick_up_state st;
            pp_logic_frame f;
            float t = 0.0f;
            const float err = pick(&w, obj, start, a + 1.5f * PP_PI, &st, &f, &t);
            PP_CHECK_MSG(st.grasped, "height %.2f direction %d: no grasp, hand %.1f mm from the object", (double)heights[h],
                         d, 1000.0 * (double)err);
            grasped += st.grasped;
            if (err > worst) worst = err;
            if (t > worst_time) worst_time = t;
            PP_CHECK_MSG(err < 0.01f, "height %.2f direction %d: %.2f mm", (double)heights[h], d, 1000.0 * (double)err);
            PP_CHECK(w.objects[obj].held_by == 0);
            /* the character faces the object at the end */
            const pp_vec3 to = pp_v3_sub(obj_at, f.root);
            /* turned to face it: the object ahead, beside the reaching shoulder */
            const float ahead = pp_v3_dot(to, pp_v3(sinf(f.yaw), 0, cosf(f.yaw)));
            const float dyaw = fabsf(remainderf(f.yaw - st.goal_yaw, 2.0f * PP_PI));
            PP_CHECK_MSG(ahead > 0.2f && dyaw < 1e-4f, "height %.2f direction %d: ahead %.2f m, yaw off %.4f",
                         (double)heights[h], d, (double)ahead, (double)dyaw);
            /* a few more frames: the object stays in the hand */
            for (int k = 0; k < 10; ++k) {
                t += DT;
                animate(&g_fix->clips[3], t);
                PP_CHECK(pp_logic_pick_up.update(&st, &g_params, &f) == PP_OK);
                const pp_vec3 hand = pp_mat4_translation(&g_model[g_params.arms[st.side].hand]);
                /* attached: the hand-to-grab distance stays what it was at the grasp */
                const float e = fabsf(pp_v3_len(pp_v3_sub(pp_world_object_grab_point(&w.objects[obj]), hand)) - err);
                if (e > worst_after) worst_after = e;
            }
        }
    }
    printf("pick_up: %d/24 grasps; worst hand-to-object error at the grasp %.4f mm (8 directions x heights 0.15, "
           "0.45, 0.80 m); worst drift while held %.4f mm; slowest grasp %.2f s\n",
           grasped, 1000.0 * (double)worst, 1000.0 * (double)worst_after, (double)worst_time);
    PP_CHECK(worst < 0.01f);
    PP_CHECK(worst_after < 1e-4f);
}

/* A snowball is grabbed on its side facing the character, at its centre's height. */
static void test_snowball_side(void) {
    pp_world w;
    pp_world_init(&w, NULL);
    pp_world_object o;
    memset(&o, 0, sizeof o);
    o.kind = PP_OBJECT_SNOWBALL;
    o.shape = PP_SHAPE_SPHERE;
    o.position = pp_v3(0, 0.12f, 1.0f);
    o.rotation = pp_quat_identity();
    o.radius = o.max_radius = 0.12f;
    o.half_extents = pp_v3(0.12f, 0.12f, 0.12f);
    o.held_by = -1;
    uint32_t obj = 0;
    PP_CHECK(pp_world_add_object(&w, &o, &obj) == PP_OK);
    pp_pick_up_state st;
    pp_logic_frame f;
    float t;
    const float err = pick(&w, obj, pp_v3(0, 0, 0), 0.0f, &st, &f, &t);
    PP_CHECK_MSG(st.grasped && err < 0.01f, "snowball: %.2f mm", 1000.0 * (double)err);
    /* on the surface, at the centre's height */
    PP_CHECK_NEAR(pp_v3_len(pp_v3_sub(st.grab_point, o.position)), 0.12, 1e-4);
    PP_CHECK_NEAR(st.grab_point.y, 0.12, 1e-4);
    printf("pick_up snowball r 0.12 m on the floor: %.4f mm at the grasp after %.2f s (bend %.1f deg, pelvis drop %.2f m)\n",
           1000.0 * (double)err, (double)t, (double)(st.bend * 180.0f / PP_PI), (double)st.drop);
}

static void test_carry(void) {
    pp_world w;
    pp_world_init(&w, NULL);
    const uint32_t obj = add_prop(&w, pp_v3(0.2f, 0.45f, 0.6f), 0.05f);
    pp_pick_up_state st;
    pp_logic_frame f;
    float t;
    pick(&w, obj, pp_v3(0, 0, 0), 0.0f, &st, &f, &t);
    PP_CHECK(st.grasped);
    pp_logic_pick_up.exit(&st, &g_params, &f);
    PP_CHECK(w.objects[obj].held_by == 0 && w.objects[obj].attach_joint == g_params.arms[st.side].hand);
    /* carry while walking 1 m forward */
    pp_carry_state cs;
    pp_carry_params cp = {false};
    f.dt = 0.0f;
    PP_CHECK(pp_logic_carry.enter(&cs, &cp, &f) == PP_OK);
    PP_CHECK_EQ_INT(cs.object, (int32_t)obj);
    const int32_t hand = cs.joint;
    PP_CHECK_EQ_INT(hand, g_params.arms[st.side].hand);
    /* the offset of the object in the hand's frame, once */
    const pp_vec3 off = w.objects[obj].attach_offset;
    float worst = 0.0f;
    const pp_vec3 start = f.root;
    for (int k = 1; k <= 60; ++k) {
        animate(&g_fix->clips[1], (float)k * DT);   /* the walk */
        f.root = pp_v3_add(start, pp_v3_scale(pp_v3(sinf(f.yaw), 0, cosf(f.yaw)), (float)k / 60.0f));
        f.dt = DT;
        PP_CHECK(pp_logic_carry.update(&cs, &cp, &f) == PP_OK);
        const pp_vec3 hp = pp_mat4_translation(&g_model[hand]);
        const pp_quat hr = pp_logic_world_rotation(&f, hand);
        const pp_vec3 want = pp_v3_add(hp, pp_quat_rotate(hr, off));
        const float e = pp_v3_len(pp_v3_sub(w.objects[obj].position, want));
        if (e > worst) worst = e;
    }
    PP_CHECK_MSG(worst < 1e-5f, "carried object off its hand by %g m", (double)worst);
    PP_CHECK(pp_v3_len(pp_v3_sub(w.objects[obj].position, pp_v3(0.2f, 0.45f, 0.6f))) > 0.5f);   /* it moved along */
    pp_logic_carry.exit(&cs, &cp, &f);
    PP_CHECK_EQ_INT(w.objects[obj].held_by, -1);
    PP_CHECK_NEAR(w.objects[obj].position.y, 0.05, 1e-6);   /* resting on the floor */
    /* nothing attached: carry cannot start; pick_up needs a world and a free object */
    PP_CHECK(pp_logic_carry.enter(&cs, &cp, &f) == PP_ERR_INVALID_ARGUMENT);
    f.world = NULL;
    st.object = obj;
    PP_CHECK(pp_logic_pick_up.enter(&st, &g_params, &f) == PP_ERR_INVALID_ARGUMENT);
    f.world = &w;
    st.object = 99;
    PP_CHECK(pp_logic_pick_up.enter(&st, &g_params, &f) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_world_hold(&w, obj, 3) == PP_OK);
    st.object = obj;
    PP_CHECK(pp_logic_pick_up.enter(&st, &g_params, &f) == PP_ERR_INVALID_ARGUMENT);   /* someone else holds it */
}

/* Largest second difference of any joint's world position between frames (m per frame^2),
 * fed one frame at a time. */
typedef struct pop_meter { pp_vec3 p0[MAX_J], p1[MAX_J]; int frames; float worst; } pop_meter;
static void pop_add(pop_meter *m, uint32_t n) {
    for (uint32_t j = 0; j < n; ++j) {
        const pp_vec3 p = pp_mat4_translation(&g_model[j]);
        if (m->frames >= 2) {
            const float d = pp_v3_len(pp_v3_add(pp_v3_sub(p, pp_v3_scale(m->p1[j], 2.0f)), m->p0[j]));
            if (d > m->worst) m->worst = d;
        }
        m->p0[j] = m->p1[j];
        m->p1[j] = p;
    }
    ++m->frames;
}

/* Joint pops (issue 14: "no joint pop above the locomotion's own largest second
 * difference"): pick_up's largest second difference of any joint's world position, from
 * 8 directions to an object on the floor, against the fixture's own walk and run (root
 * moving at their design speed), same 60 Hz. */
static void test_pops(void) {
    const uint32_t n = g_fix->skeleton.joint_count;
    pop_meter loco = {0};
    float loco_worst = 0.0f;
    for (int c = 1; c <= 2; ++c, loco_worst = fmaxf(loco_worst, loco.worst), memset(&loco, 0, sizeof loco))
        for (int k = 0; k < 120; ++k) {
            const float t = (float)k * DT;
            animate(&g_fix->clips[c], t);
            pp_logic_frame f = frame_for(NULL, pp_v3(0, 0, g_fix->design_speed[c] * t), 0.0f);
            PP_CHECK(pp_logic_pose_to_world(&f) == PP_OK);
            pop_add(&loco, n);
        }
    float worst_pick = 0.0f;
    for (int d = 0; d < 8; ++d) {
        const float a = (float)d * PP_PI / 4.0f;
        pp_world w;
        pp_world_init(&w, NULL);
        const pp_vec3 obj_at = pp_v3(0.0f, 0.15f, 0.0f);
        const uint32_t obj = add_prop(&w, obj_at, 0.04f);
        pp_logic_frame f = frame_for(&w, pp_v3(0.7f * sinf(a), 0, 0.7f * cosf(a)), a + 1.5f * PP_PI);
        pp_pick_up_state st;
        memset(&st, 0, sizeof st);
        st.object = obj;
        animate(&g_fix->clips[3], 0.0f);
        PP_CHECK(pp_logic_pick_up.enter(&st, &g_params, &f) == PP_OK);
        pop_meter m = {0};
        PP_CHECK(pp_logic_pose_to_world(&f) == PP_OK);
        pop_add(&m, n);
        for (int k = 1; k <= 45; ++k) {
            animate(&g_fix->clips[3], (float)k * DT);
            f.dt = DT;
            PP_CHECK(pp_logic_pick_up.update(&st, &g_params, &f) == PP_OK);
            pop_add(&m, n);
        }
        if (m.worst > worst_pick) worst_pick = m.worst;
    }
    PP_CHECK(loco_worst > 0.0f && worst_pick > 0.0f);
    PP_CHECK_MSG(worst_pick <= loco_worst, "pick_up pops: %g > %g m/frame^2", (double)worst_pick, (double)loco_worst);
    printf("joint second difference at 60 Hz: walk+run %.2f mm/frame^2, pick_up (8 directions, floor) %.2f mm/frame^2 "
           "(ratio %.2f)\n",
           1000.0 * (double)loco_worst, 1000.0 * (double)worst_pick, (double)(worst_pick / loco_worst));
}

int main(void) {
    g_fix = pp_fixture_create(NULL);
    if (!g_fix || g_fix->skeleton.joint_count > MAX_J) {
        printf("fixture failed\n");
        return 1;
    }
    const uint32_t feet[2] = {(uint32_t)g_fix->left_foot, (uint32_t)g_fix->right_foot};
    if (pp_pick_up_params_default(&g_fix->skeleton, feet, 2, &g_params) != PP_OK) {
        printf("no arms in the fixture\n");
        return 1;
    }
    PP_RUN(test_find_joints);
    PP_RUN(test_eight_directions_three_heights);
    PP_RUN(test_snowball_side);
    PP_RUN(test_carry);
    PP_RUN(test_pops);
    int rc = pp_test_finish();
    pp_fixture_destroy(g_fix);
    return rc;
}
