/* test_snowman.c: the snowman's fit to its balls and eq. (4) (runtime/world/pp_snowman.h),
 * every figure worked out by hand in the comments. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pp_snowman.h"
#include "pp_test.h"

#define CHECK_V3(v, X, Y, Z, tol)          \
    do {                                    \
        PP_CHECK_NEAR((v).x, (X), (tol));   \
        PP_CHECK_NEAR((v).y, (Y), (tol));   \
        PP_CHECK_NEAR((v).z, (Z), (tol));   \
    } while (0)

/* Eq. (4) with b = 0.3, pelvis P0 = (0, 1, 0), chest P2 = (0.4, 1.6, 0) (bent forward
 * along +x), the chest upright p_up = (0, 1.72, 0):
 *   p1 = (P0 + 0.7 P2 + 0.3 p_up) / 2
 *      = ((0 + 0.28 + 0) / 2, (1 + 1.12 + 0.516) / 2, 0) = (0.14, 1.318, 0)
 *   B(0.5)  = 0.25 P0 + 0.5 p1 + 0.25 P2 = (0.07 + 0.1, 0.25 + 0.659 + 0.4, 0) = (0.17, 1.309, 0)
 *             (the straight spine's midpoint is (0.2, 1.3): the curve bows toward upright)
 *   B(0.25) = 0.5625 P0 + 0.375 p1 + 0.0625 P2
 *           = (0.0525 + 0.025, 0.5625 + 0.49425 + 0.1, 0) = (0.0775, 1.15675, 0)
 *   B(0) = P0, B(1) = P2; upright (P2 = p_up): p1 = (P0 + P2) / 2, B(t) = P0 + t (P2 - P0). */
static void test_eq4_by_hand(void) {
    const pp_vec3 p0 = pp_v3(0, 1, 0), p2 = pp_v3(0.4f, 1.6f, 0), up = pp_v3(0, 1.72f, 0);
    const pp_vec3 p1 = pp_snowman_control_point(p0, p2, up, 0.3f);
    CHECK_V3(p1, 0.14, 1.318, 0.0, 1e-6);
    CHECK_V3(pp_snowman_bezier(p0, p1, p2, 0.5f), 0.17, 1.309, 0.0, 1e-6);
    CHECK_V3(pp_snowman_bezier(p0, p1, p2, 0.25f), 0.0775, 1.15675, 0.0, 1e-6);
    CHECK_V3(pp_snowman_bezier(p0, p1, p2, 0.0f), 0.0, 1.0, 0.0, 1e-7);
    CHECK_V3(pp_snowman_bezier(p0, p1, p2, 1.0f), 0.4, 1.6, 0.0, 1e-6);
    /* upright: the curve is the straight spine, uniformly parametrised */
    const pp_vec3 q1 = pp_snowman_control_point(p0, up, up, 0.3f);
    CHECK_V3(q1, 0.0, 1.36, 0.0, 1e-6);
    CHECK_V3(pp_snowman_bezier(p0, q1, up, 0.25f), 0.0, 1.18, 0.0, 1e-6);
    /* b = 0: p1 = (P0 + P2) / 2, no bend */
    CHECK_V3(pp_snowman_control_point(p0, p2, up, 0.0f), 0.2, 1.3, 0.0, 1e-6);
}

static pp_snowman_desc desc_of(const float *radii, uint32_t n, bool head) {
    pp_snowman_desc d;
    pp_snowman_desc_init(&d);
    d.radii = radii;
    d.ball_count = n;
    d.has_head = head;
    return d;
}

/* Bottom 0.5, middle 0.35, head 0.25:
 *   settling bottom/middle 0.15 * 0.35 = 0.0525: middle centre 0.5 + 0.35 - 0.105 = 0.745
 *   above the pelvis = the spine length; spine and chest bones 0.3725 each;
 *   settling middle/head 0.15 * 0.25 = 0.0375: neck 0.35 - 0.0375 = 0.3125 (top of the
 *   middle ball), head 0.25 - 0.0375 = 0.2125; head centre 0.745 + 0.525 = 1.27, top 1.52;
 *   scale 0.5 / 0.35 = 1.428571, legs 4 * 0.5 = 2.0 x the puppet's;
 *   model offsets = offsets / scale: spine 0.3725 * 0.7 = 0.26075.
 *   Twigs from the middle ball: shoulder (0.45, 0.30) * 0.35 = (0.1575, 0.105), upper arm
 *   (0.40, -0.05) * 0.35 = (0.14, -0.0175), each twig 0.8 * 0.35 / sqrt 2 = 0.19799 along x and -y. */
static void test_fit_by_hand(void) {
    const float r[3] = {0.5f, 0.35f, 0.25f};
    pp_snowman_desc d = desc_of(r, 3, true);
    pp_snowman_fit f;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_snowman_fit_compute(&d, &f, &diag), PP_OK);
    PP_CHECK_EQ_INT(f.body_count, 2);
    PP_CHECK_NEAR(f.spine_length, 0.745, 1e-6);
    PP_CHECK_NEAR(f.rest_height[0], 0.0, 1e-7);
    PP_CHECK_NEAR(f.rest_height[1], 0.745, 1e-6);
    PP_CHECK_NEAR(f.rest_height[2], 1.27, 1e-6);
    PP_CHECK_NEAR(f.top_height, 1.52, 1e-6);
    PP_CHECK_NEAR(f.t[0], 0.0, 1e-7);
    PP_CHECK_NEAR(f.t[1], 1.0, 1e-7);
    PP_CHECK_NEAR(f.t[2], -1.0, 1e-7);
    PP_CHECK_NEAR(f.scale, 1.4285714, 1e-6);
    PP_CHECK_NEAR(f.leg_scale, 2.0, 1e-6);
    PP_CHECK_NEAR(f.bend, 0.3, 1e-7);
    CHECK_V3(f.offset[PP_SNOWMAN_SPINE], 0, 0.3725, 0, 1e-6);
    CHECK_V3(f.offset[PP_SNOWMAN_CHEST], 0, 0.3725, 0, 1e-6);
    CHECK_V3(f.offset[PP_SNOWMAN_NECK], 0, 0.3125, 0, 1e-6);
    CHECK_V3(f.offset[PP_SNOWMAN_HEAD], 0, 0.2125, 0, 1e-6);
    CHECK_V3(f.model_offset[PP_SNOWMAN_SPINE], 0, 0.26075, 0, 1e-6);
    CHECK_V3(f.offset[PP_SNOWMAN_SHOULDER_L], 0.1575, 0.105, 0, 1e-6);
    CHECK_V3(f.offset[PP_SNOWMAN_SHOULDER_R], -0.1575, 0.105, 0, 1e-6);
    CHECK_V3(f.offset[PP_SNOWMAN_UPPER_ARM_L], 0.14, -0.0175, 0, 1e-6);
    CHECK_V3(f.offset[PP_SNOWMAN_FOREARM_R], -0.197990, -0.197990, 0, 1e-5);
    CHECK_V3(f.offset[PP_SNOWMAN_HAND_L], 0.197990, -0.197990, 0, 1e-5);
    for (uint32_t j = 0; j < PP_SNOWMAN_JOINT_COUNT; ++j) PP_CHECK(pp_snowman_joint_name((pp_snowman_joint)j) != NULL);
    PP_CHECK(pp_snowman_joint_name(PP_SNOWMAN_JOINT_COUNT) == NULL);
}

/* A 14-joint skeleton with the snowman's names (the puppet's spine chain and arms). */
static const char *const k_names[14] = {"root",       "pelvis",      "spine",     "chest",  "neck",
                                        "head",       "shoulder_l",  "upper_arm_l", "forearm_l", "hand_l",
                                        "shoulder_r", "upper_arm_r", "forearm_r", "hand_r"};
static const int16_t k_parents[14] = {-1, 0, 1, 2, 3, 4, 3, 6, 7, 8, 3, 10, 11, 12};

/* Three body balls 0.5 / 0.4 / 0.3, no head:
 *   middle centre 0.5 + 0.4 - 2 * 0.15 * 0.4 = 0.78, top 0.78 + 0.4 + 0.3 - 2 * 0.15 * 0.3 = 1.39
 *   = the spine length; the middle ball's t = 0.78 / 1.39 = 0.561151.
 * Posed: pelvis (0, 1, 0), chest (0.6, 2.2, 0), p_up = (0, 2.39, 0):
 *   p1 = ((0.7 * 0.6) / 2, (1 + 0.7 * 2.2 + 0.3 * 2.39) / 2, 0) = (0.21, 1.6285, 0)
 *   (1-t)^2 = 0.192588, 2t(1-t) = 0.492521, t^2 = 0.314891:
 *   middle = (0.492521 * 0.21 + 0.314891 * 0.6, 0.192588 + 0.492521 * 1.6285 + 0.314891 * 2.2)
 *          = (0.292364, 1.687418, 0)
 *   (the straight spine would put it at (0.336691, 1.673381): the curve keeps it more upright).
 * At rest (chest at (0, 2.39, 0)) the middle ball is at (0, 1.78, 0). */
static void test_place_balls_by_hand(void) {
    const float r[3] = {0.5f, 0.4f, 0.3f};
    pp_snowman_desc d = desc_of(r, 3, false);
    pp_snowman_fit f;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_snowman_fit_compute(&d, &f, &diag), PP_OK);
    PP_CHECK_EQ_INT(f.body_count, 3);
    PP_CHECK_NEAR(f.spine_length, 1.39, 1e-6);
    PP_CHECK_NEAR(f.t[1], 0.5611511, 1e-6);
    PP_CHECK_NEAR(f.top_height, 1.69, 1e-6);
    pp_transform rest[14];
    for (int j = 0; j < 14; ++j) rest[j] = pp_transform_identity();
    pp_skeleton sk = {14, k_parents, rest, NULL, k_names};
    pp_snowman_binding b;
    PP_CHECK_EQ_INT(pp_snowman_bind(&f, &sk, &b, &diag), PP_OK);
    pp_mat4 world[14];
    for (int j = 0; j < 14; ++j) world[j] = pp_mat4_identity();
    world[1].m[13] = 1.0f;                                       /* pelvis */
    world[3].m[12] = 0.6f, world[3].m[13] = 2.2f;                /* chest */
    pp_vec3 c[PP_SNOWMAN_MAX_BALLS];
    PP_CHECK_EQ_INT(pp_snowman_place_balls(&b, world, 14, c, PP_SNOWMAN_MAX_BALLS), PP_OK);
    CHECK_V3(c[0], 0, 1, 0, 1e-6);
    CHECK_V3(c[1], 0.292364, 1.687418, 0, 2e-6);
    CHECK_V3(c[2], 0.6, 2.2, 0, 1e-6);
    world[3].m[12] = 0.0f, world[3].m[13] = 2.39f;
    PP_CHECK_EQ_INT(pp_snowman_place_balls(&b, world, 14, c, PP_SNOWMAN_MAX_BALLS), PP_OK);
    CHECK_V3(c[1], 0, 1.78, 0, 1e-6);
    /* short buffers: nothing written */
    c[0] = pp_v3(9, 9, 9);
    PP_CHECK_EQ_INT(pp_snowman_place_balls(&b, world, 14, c, 2), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_snowman_place_balls(&b, world, 13, c, 4), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(c[0].x == 9.0f);
    /* the head ball follows the head joint */
    const float rh[3] = {0.5f, 0.35f, 0.25f};
    pp_snowman_desc dh = desc_of(rh, 3, true);
    PP_CHECK_EQ_INT(pp_snowman_fit_compute(&dh, &f, &diag), PP_OK);
    PP_CHECK_EQ_INT(pp_snowman_bind(&f, &sk, &b, &diag), PP_OK);
    world[5].m[12] = 0.25f, world[5].m[13] = 2.5f, world[5].m[14] = -0.1f;
    PP_CHECK_EQ_INT(pp_snowman_place_balls(&b, world, 14, c, PP_SNOWMAN_MAX_BALLS), PP_OK);
    CHECK_V3(c[2], 0.25, 2.5, -0.1, 1e-6);
}

static void test_pose_job(void) {
    const float r[3] = {0.2f, 0.15f, 0.1f};
    pp_snowman_desc d = desc_of(r, 3, true);
    pp_snowman_fit f;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_snowman_fit_compute(&d, &f, &diag), PP_OK);
    pp_transform rest[14], in[14], out[14];
    for (int j = 0; j < 14; ++j) {
        rest[j] = pp_transform_identity();
        in[j] = pp_transform_identity();
        in[j].translation = pp_v3((float)j, 0, 0);
        in[j].rotation = pp_quat_axis_angle(pp_v3(1, 0, 0), 0.1f * (float)j);
    }
    pp_skeleton sk = {14, k_parents, rest, NULL, k_names};
    pp_snowman_binding b;
    PP_CHECK_EQ_INT(pp_snowman_bind(&f, &sk, &b, &diag), PP_OK);
    pp_snowman_pose_job job = {&b, in, out, 14};
    PP_CHECK_EQ_INT(pp_snowman_pose_run(&job), PP_OK);
    /* bottom 0.2, middle 0.15: spine 0.2 + 0.15 - 0.045 = 0.305, bones 0.1525 m, at scale
     * 0.2 / 0.35 = 0.571429 that is 0.266875 in the reference pack's units */
    CHECK_V3(out[2].translation, 0, 0.266875, 0, 1e-6);
    CHECK_V3(out[0].translation, 0, 0, 0, 0);
    CHECK_V3(out[1].translation, 1, 0, 0, 0);       /* the pelvis keeps the clip's */
    PP_CHECK_NEAR(out[7].rotation.x, in[7].rotation.x, 0); /* rotations untouched */
    pp_snowman_pose_job in_place = {&b, in, in, 14};
    PP_CHECK_EQ_INT(pp_snowman_pose_run(&in_place), PP_OK);
    PP_CHECK(memcmp(in, out, sizeof in) == 0);
    pp_snowman_pose_job short_job = {&b, in, out, 13};
    PP_CHECK(!pp_snowman_pose_validate(&short_job));
    PP_CHECK_EQ_INT(pp_snowman_pose_run(&short_job), PP_ERR_INVALID_ARGUMENT);
    /* a skeleton without a neck */
    const char *names[14];
    memcpy(names, k_names, sizeof names);
    names[4] = "collar";
    pp_skeleton bad = {14, k_parents, rest, NULL, names};
    PP_CHECK_EQ_INT(pp_snowman_bind(&f, &bad, &b, &diag), PP_ERR_NOT_FOUND);
    PP_CHECK(strstr(diag.message, "'neck'") != NULL);
}

static void expect_bad(const float *radii, uint32_t n, bool head, float bend, const char *needle) {
    pp_snowman_desc d = desc_of(radii, n, head);
    d.bend = bend;
    pp_snowman_fit f;
    memset(&f, 0x5a, sizeof f);
    pp_snowman_fit before = f;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_snowman_fit_compute(&d, &f, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_MSG(strstr(diag.message, needle) != NULL, "'%s' not in '%s'", needle, diag.message);
    PP_CHECK(memcmp(&f, &before, sizeof f) == 0);
}

static void test_bad_radii(void) {
    const float zero[3] = {0.3f, 0.0f, 0.1f}, neg[3] = {-0.3f, 0.2f, 0.1f}, nan3[3] = {0.3f, 0.2f, NAN},
                inf3[3] = {INFINITY, 0.2f, 0.1f}, huge[3] = {6.0f, 0.2f, 0.1f}, topple[3] = {0.2f, 0.5f, 0.1f},
                five[5] = {0.5f, 0.4f, 0.3f, 0.2f, 0.1f}, ok[3] = {0.3f, 0.2f, 0.1f};
    expect_bad(zero, 3, true, 0.3f, "ball 1 (top body) has radius 0");
    expect_bad(neg, 3, true, 0.3f, "ball 0 (bottom) has radius -0.3");
    expect_bad(nan3, 3, true, 0.3f, "ball 2 (head) has radius nan");
    expect_bad(inf3, 3, true, 0.3f, "radius inf");
    expect_bad(huge, 3, true, 0.3f, "at most 5 m");
    expect_bad(topple, 3, true, 0.3f, "topple");
    expect_bad(five, 5, true, 0.3f, "too many balls");       /* 4 body balls + head */
    expect_bad(five, 4, false, 0.3f, "too many balls");      /* 4 body balls */
    expect_bad(ok, 2, true, 0.3f, "too few balls");          /* 1 body ball + head */
    expect_bad(ok, 0, false, 0.3f, "too few balls");
    expect_bad(ok, 3, true, 1.5f, "bend factor 1.5");
    expect_bad(ok, 3, true, NAN, "bend factor");
    pp_snowman_desc d = desc_of(NULL, 3, true);
    pp_snowman_fit f;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_snowman_fit_compute(&d, &f, &diag), PP_ERR_INVALID_ARGUMENT);
    /* the largest stack: three body balls and a head */
    d = desc_of(five, 4, true);
    PP_CHECK_EQ_INT(pp_snowman_fit_compute(&d, &f, &diag), PP_OK);
    PP_CHECK_EQ_INT(f.body_count, 3);
}

/* The world's stack: bottom 0.5 at (1, 0.5, 2); middle 0.35 settled into it, 0.745 higher
 * (0.5 + 0.35 - 2 * 0.0525) and 0.02 to the side; head 0.25 another 0.525 higher, 0.01 to
 * the side: three balls = two body balls and a head; it stands at (1, 0, 2) at scale
 * 0.5 / 0.35 = 1.428571. */
static void test_from_stack(void) {
    const float r[3] = {0.5f, 0.35f, 0.25f};
    pp_vec3 c[3] = {pp_v3(1, 0.5f, 2), pp_v3(1.02f, 1.245f, 2), pp_v3(1.02f, 1.77f, 2.01f)};
    pp_snowman_fit f;
    pp_snowman_placement pl;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_snowman_from_stack(c, r, 3, 0.0f, &f, &pl, &d), PP_OK);
    PP_CHECK(f.has_head && f.body_count == 2);
    CHECK_V3(pl.position, 1, 0, 2, 0);
    PP_CHECK_NEAR(pl.scale, 1.4285714, 1e-6);
    PP_CHECK_NEAR(f.spine_length, 0.745, 1e-6);
    /* two balls: a body without a head */
    PP_CHECK_EQ_INT(pp_snowman_from_stack(c, r, 2, 0.0f, &f, &pl, &d), PP_OK);
    PP_CHECK(!f.has_head && f.body_count == 2);
    /* beside the bottom ball (0.3 m to the side > half of 0.35), floating, under it */
    pp_vec3 beside[2] = {c[0], pp_v3(1.3f, 1.2f, 2)}, floating[2] = {c[0], pp_v3(1, 1.5f, 2)},
            under[2] = {c[0], pp_v3(1, 0.4f, 2)};
    PP_CHECK_EQ_INT(pp_snowman_from_stack(beside, r, 2, 0.0f, &f, &pl, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(d.message, "ball 1 does not rest on ball 0") != NULL);
    PP_CHECK_EQ_INT(pp_snowman_from_stack(floating, r, 2, 0.0f, &f, &pl, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_snowman_from_stack(under, r, 2, 0.0f, &f, &pl, &d), PP_ERR_INVALID_ARGUMENT);
    /* one ball, five balls, a NaN centre */
    PP_CHECK_EQ_INT(pp_snowman_from_stack(c, r, 1, 0.0f, &f, &pl, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(d.message, "too few balls") != NULL);
    const float r5[5] = {0.5f, 0.4f, 0.3f, 0.2f, 0.1f};
    pp_vec3 c5[5];
    for (int i = 0; i < 5; ++i) c5[i] = pp_v3(0, (float)i, 0);
    PP_CHECK_EQ_INT(pp_snowman_from_stack(c5, r5, 5, 0.0f, &f, &pl, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(d.message, "too many balls") != NULL);
    pp_vec3 cn[3] = {c[0], pp_v3(NAN, 1.245f, 2), c[2]};
    PP_CHECK_EQ_INT(pp_snowman_from_stack(cn, r, 3, 0.0f, &f, &pl, &d), PP_ERR_INVALID_ARGUMENT);
}

int main(void) {
    PP_RUN(test_eq4_by_hand);
    PP_RUN(test_fit_by_hand);
    PP_RUN(test_place_balls_by_hand);
    PP_RUN(test_pose_job);
    PP_RUN(test_bad_radii);
    PP_RUN(test_from_stack);
    return pp_test_finish();
}
