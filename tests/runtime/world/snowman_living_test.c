/* snowman_living_test.c PACK SM: snowmen made from stacks of balls come alive on the
 * snowman pack (content/snowman/snowman.bake.yaml): pp_snowman_from_stack -> the fit and
 * the placement -> a character at that scale (pp_character_desc.scale) -> the fitted pose
 * (pp_snowman_pose_run) and the balls on eq. (4)'s curve (pp_snowman_place_balls).
 * Standing (idle, 2 s) a small (0.2 m) and a big (0.5 m) snowman: root where the bottom
 * ball was; the boots on the floor (ankle at 0.06 x the legs' scale); the bottom ball at
 * the pelvis, clear of the floor; the body ball a spine length above it (the idle bends
 * the spine a little: 95-100%); the head ball the neck + head bones above the body
 * (r1 + r2 less the settling); the fit moves no foot (legs are the pack's, scaled). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pp_character.h"
#include "pp_snowman.h"
#include "pp_test.h"

static const pp_pack *g_pack;
static const pp_character_def *g_def;

static void living(float r0) {
    const float r[3] = {r0, r0 * 5.0f / 7.0f, r0 * 0.5f};
    const float s01 = 0.15f * r[1], s12 = 0.15f * r[2];
    /* a stack on the floor: settled centres, the world's snowballs */
    const pp_vec3 c[3] = {pp_v3(0.5f, r[0], -1.0f), pp_v3(0.5f, r[0] + r[0] + r[1] - 2 * s01, -1.0f),
                          pp_v3(0.5f, r[0] + r[0] + 2 * r[1] - 2 * s01 + r[2] - 2 * s12, -1.0f)};
    pp_snowman_fit fit;
    pp_snowman_placement pl;
    pp_snowman_binding bind;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_snowman_from_stack(c, r, 3, 0.0f, &fit, &pl, &d), PP_OK);
    PP_CHECK_EQ_INT(pp_snowman_bind(&fit, pp_character_def_skeleton(g_def), &bind, &d), PP_OK);
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.position = pl.position;
    cd.scale = pl.scale;
    pp_character *ch = NULL;
    PP_CHECK_EQ_INT(pp_character_create(g_def, &cd, &ch, &d), PP_OK);
    if (!ch) return;
    pp_character_frame f;
    memset(&f, 0, sizeof f);
    for (int i = 0; i < 120; ++i) {
        pp_phone_sample smp = {(double)i / 60.0, pp_v3(0, 1, -4), pp_quat_identity(), false};
        PP_CHECK_EQ_INT(pp_character_update(ch, &smp, 1.0f / 60.0f, &f, NULL, &d), PP_OK);
    }
    const uint32_t n = f.joint_count;
    pp_transform local[64];
    pp_mat4 world[64];
    PP_CHECK(n <= 64);
    if (n > 64) {
        pp_character_destroy(ch);
        return;
    }
    pp_snowman_pose_job job = {&bind, f.local, local, n};
    PP_CHECK_EQ_INT(pp_snowman_pose_run(&job), PP_OK);
    pp_transform rt = pp_transform_identity();
    rt.translation = f.root_position;
    rt.rotation = f.root_rotation;
    rt.scale = pp_v3(pl.scale, pl.scale, pl.scale);
    const pp_mat4 root_m = pp_mat4_from_transform(&rt);
    pp_local_to_model_job l2m = {pp_character_def_skeleton(g_def), local, world, n, &root_m};
    PP_CHECK_EQ_INT(pp_local_to_model_run(&l2m), PP_OK);
    pp_vec3 balls[PP_SNOWMAN_MAX_BALLS];
    PP_CHECK_EQ_INT(pp_snowman_place_balls(&bind, world, n, balls, PP_SNOWMAN_MAX_BALLS), PP_OK);
    const float k = fit.leg_scale;
    printf("r %.2f: root (%.3f, %.3f), balls at y %.4f %.4f %.4f, feet at y %.4f %.4f (ankle %.4f)\n", (double)r0,
           (double)f.root_position.x, (double)f.root_position.z, (double)balls[0].y, (double)balls[1].y,
           (double)balls[2].y, (double)f.foot_world[0].y, (double)f.foot_world[1].y, (double)(0.06f * k));
    PP_CHECK_NEAR(f.root_position.x, 0.5, 1e-5);
    PP_CHECK_NEAR(f.root_position.z, -1.0, 1e-5);
    PP_CHECK_EQ_INT(f.foot_count, 2);
    for (uint32_t i = 0; i < f.foot_count; ++i) {
        PP_CHECK_NEAR(f.foot_world[i].y, 0.06f * k, 0.01f * k);
        /* the fit leaves the legs alone: the fitted pose's feet are the character's */
        const pp_vec3 fw = pp_mat4_translation(&world[pp_character_def_foot_joint(g_def, i)]);
        PP_CHECK(pp_v3_len(pp_v3_sub(fw, f.foot_world_final[i])) < 1e-5f);
    }
    PP_CHECK(balls[0].y - r[0] > 0.05f * r[0]);                    /* the bottom ball clear of the floor */
    PP_CHECK_NEAR(balls[0].y, 0.445f * k, 0.02f * k);               /* at the pelvis, the idle's height */
    const float body = pp_v3_len(pp_v3_sub(balls[1], balls[0]));
    PP_CHECK_MSG(body >= 0.95f * fit.spine_length && body <= 1.0001f * fit.spine_length, "body ball %g m above, spine %g",
                 (double)body, (double)fit.spine_length);
    const float head = pp_v3_len(pp_v3_sub(balls[2], balls[1]));
    PP_CHECK_NEAR(head, r[1] + r[2] - 2.0f * s12, 0.05f * (r[1] + r[2]));
    PP_CHECK(balls[2].y > balls[1].y && balls[1].y > balls[0].y);
    pp_character_destroy(ch);
}

static void test_small(void) { living(0.2f); }
static void test_big(void) { living(0.5f); }

int main(int argc, char **argv) {
    if (argc < 3) {
        printf("usage: snowman_living_test PACK SM\n");
        return 2;
    }
    pp_pack *pack = NULL;
    pp_sm_def *sm = NULL;
    pp_character_def *def = NULL;
    pp_diag d = {0};
    if (pp_pack_load_file(argv[1], NULL, &pack, &d) != PP_OK) {
        printf("skip: %s\n", d.message);
        return 77;
    }
    if (pp_sm_def_load_file(argv[2], NULL, &sm, &d) != PP_OK || pp_character_def_create(pack, sm, NULL, &def, &d) != PP_OK) {
        printf("%s\n", d.message);
        return 1;
    }
    g_pack = pack;
    g_def = def;
    PP_RUN(test_small);
    PP_RUN(test_big);
    pp_character_def_destroy(def);
    pp_sm_def_destroy(sm);
    pp_pack_destroy(pack);
    return pp_test_finish();
}
