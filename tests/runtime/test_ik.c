/* test_ik.c: two-bone IK on a hand-made leg: reachable targets are reached, unreachable
 * ones clamped along the line to them, the end keeps its rotation, a straight chain bends
 * towards the pole, bad input is refused. */
#include "pp_ik.h"
#include "pp_pose.h"
#include "pp_test.h"

#include <math.h>
#include <string.h>

/* hip (0) at 1 m under a root, knee (1) 0.45 m below, ankle (2) 0.42 m below that,
 * knee slightly bent forward (+Z) */
typedef struct leg {
    pp_skeleton sk;
    int16_t parents[4];
    pp_transform rest[4], local[4];
    pp_mat4 model[4];
} leg;

static void leg_init(leg *l, float bend) {
    memset(l, 0, sizeof *l);
    static const char *names[4] = {"root", "hip", "knee", "ankle"};
    l->parents[0] = -1;
    l->parents[1] = 0;
    l->parents[2] = 1;
    l->parents[3] = 2;
    for (int i = 0; i < 4; ++i) l->rest[i] = pp_transform_identity();
    l->rest[0].rotation = pp_quat_axis_angle(pp_v3(0, 1, 0), 0.3f);   /* a turned root */
    l->rest[1].translation = pp_v3(0.1f, 1.0f, 0.0f);
    l->rest[1].rotation = pp_quat_axis_angle(pp_v3(1, 0, 0), -bend);
    l->rest[2].translation = pp_v3(0.0f, -0.45f, 0.0f);
    l->rest[2].rotation = pp_quat_axis_angle(pp_v3(1, 0, 0), 2.0f * bend);
    l->rest[3].translation = pp_v3(0.0f, -0.42f, 0.0f);
    l->rest[3].rotation = pp_quat_axis_angle(pp_v3(1, 0, 0), -bend);
    l->sk.joint_count = 4;
    l->sk.parents = l->parents;
    l->sk.rest = l->rest;
    l->sk.joint_names = names;
    memcpy(l->local, l->rest, sizeof l->rest);
}

static void leg_fk(leg *l, pp_quat *world_rot) {
    pp_local_to_model_job j = {&l->sk, l->local, l->model, 4, NULL};
    PP_CHECK_EQ_INT(pp_local_to_model_run(&j), PP_OK);
    world_rot[0] = l->local[0].rotation;
    for (int i = 1; i < 4; ++i) world_rot[i] = pp_quat_mul(world_rot[i - 1], l->local[i].rotation);
}

static float solve(leg *l, pp_vec3 target, pp_vec3 pole, float *reach_err) {
    pp_quat g[4];
    leg_fk(l, g);
    pp_ik_two_bone_job ik = {pp_mat4_translation(&l->model[1]), pp_mat4_translation(&l->model[2]),
                             pp_mat4_translation(&l->model[3]), g[1], g[2], g[3], g[0], target, pole, 0.999f, true,
                             &l->local[1].rotation, &l->local[2].rotation, &l->local[3].rotation};
    PP_CHECK_EQ_INT(pp_ik_two_bone(&ik, reach_err), PP_OK);
    pp_quat g2[4];
    leg_fk(l, g2);
    /* the end keeps its model rotation */
    PP_CHECK_MSG(fabsf(pp_quat_dot(g2[3], g[3])) > 1.0f - 1e-5f, "end rotation changed (dot %g)",
                 (double)pp_quat_dot(g2[3], g[3]));
    return pp_v3_len(pp_v3_sub(pp_mat4_translation(&l->model[3]), target));
}

static void test_reachable(void) {
    float worst = 0.0f;
    for (int i = 0; i < 200; ++i) {
        leg l;
        leg_init(&l, 0.15f + 0.002f * (float)i);
        pp_quat g[4];
        leg_fk(&l, g);
        pp_vec3 c = pp_mat4_translation(&l.model[3]);
        /* targets around the ankle, all within reach of the 0.87 m leg */
        float a = 0.37f * (float)i;
        pp_vec3 t = pp_v3_add(c, pp_v3(0.12f * cosf(a), 0.06f + 0.05f * sinf(1.3f * a), 0.15f * sinf(a)));
        float err = 0.0f;
        float d = solve(&l, t, pp_v3(0, 0, 1), &err);
        PP_CHECK(err == 0.0f);
        if (d > worst) worst = d;
    }
    printf("  reachable: worst end error %.3g m over 200 targets\n", (double)worst);
    PP_CHECK_MSG(worst < 1e-4f, "end misses a reachable target by %g m", (double)worst);
}

static void test_unreachable_and_pole(void) {
    leg l;
    leg_init(&l, 0.2f);
    pp_quat g[4];
    leg_fk(&l, g);
    pp_vec3 hip = pp_mat4_translation(&l.model[1]);
    pp_vec3 far = pp_v3_add(hip, pp_v3(0.0f, -2.0f, 0.3f));
    float err = 0.0f;
    float d = solve(&l, far, pp_v3(0, 0, 1), &err);
    pp_vec3 end = pp_mat4_translation(&l.model[3]);
    float reach = pp_v3_len(pp_v3_sub(end, hip));
    PP_CHECK_NEAR(reach, 0.999 * 0.87, 1e-3);
    PP_CHECK_NEAR(err, pp_v3_len(pp_v3_sub(far, hip)) - 0.999f * 0.87f, 1e-3);
    PP_CHECK_NEAR(d, err, 1e-3);
    /* on the line to the target */
    pp_vec3 u = pp_v3_normalize(pp_v3_sub(far, hip)), v = pp_v3_normalize(pp_v3_sub(end, hip));
    PP_CHECK(pp_v3_dot(u, v) > 0.9999f);
    /* a straight leg pulled up bends its knee towards the pole (+Z in the model) */
    leg s;
    leg_init(&s, 0.0f);
    pp_vec3 up = pp_v3_add(pp_mat4_translation(&s.model[1]), pp_v3(0.0f, -0.6f, 0.0f));
    leg_fk(&s, g);
    up = pp_v3_add(pp_mat4_translation(&s.model[1]), pp_v3(0.0f, -0.6f, 0.0f));
    d = solve(&s, up, pp_v3(0, 0, 1), &err);
    PP_CHECK_MSG(d < 1e-4f, "straight leg: end misses by %g (reach error %g)", (double)d, (double)err);
    PP_CHECK_MSG(pp_mat4_translation(&s.model[2]).z > 0.05f, "knee at z %.3f, expected forward",
                 (double)pp_mat4_translation(&s.model[2]).z);
}

static void test_bad_input(void) {
    leg l;
    leg_init(&l, 0.2f);
    pp_quat g[4];
    leg_fk(&l, g);
    pp_ik_two_bone_job ik = {pp_mat4_translation(&l.model[1]), pp_mat4_translation(&l.model[2]),
                             pp_mat4_translation(&l.model[3]), g[1], g[2], g[3], g[0], pp_v3(0, 0.2f, 0),
                             pp_v3(0, 0, 1), 0.0f, false, &l.local[1].rotation, &l.local[2].rotation,
                             &l.local[3].rotation};
    pp_transform before[4];
    memcpy(before, l.local, sizeof before);
    ik.target.x = NAN;
    PP_CHECK_EQ_INT(pp_ik_two_bone(&ik, NULL), PP_ERR_INVALID_ARGUMENT);
    ik.target.x = 0.0f;
    ik.b = ik.a; /* zero-length bone */
    PP_CHECK_EQ_INT(pp_ik_two_bone(&ik, NULL), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(memcmp(before, l.local, sizeof before) == 0);
    ik.b = pp_mat4_translation(&l.model[2]);
    ik.a_local = NULL;
    PP_CHECK_EQ_INT(pp_ik_two_bone(&ik, NULL), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_ik_two_bone(NULL, NULL), PP_ERR_INVALID_ARGUMENT);
}

int main(void) {
    PP_RUN(test_reachable);
    PP_RUN(test_unreachable_and_pole);
    PP_RUN(test_bad_input);
    return pp_test_finish();
}
