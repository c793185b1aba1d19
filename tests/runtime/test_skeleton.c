/* test_skeleton.c: joint lookup and skeleton validation. */
#include "pp_test.h"
#include "fixtures.h"
#include "pp_skeleton.h"

#include <string.h>

static void test_find_joint(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41});
    PP_CHECK(f != NULL);
    if (!f) return;
    const pp_skeleton *sk = &f->skeleton;
    PP_CHECK_EQ_INT(sk->joint_count, 41);
    PP_CHECK_EQ_INT(pp_skeleton_find_joint(sk, "root"), 0);
    PP_CHECK_EQ_INT(pp_skeleton_find_joint(sk, "pelvis"), f->pelvis);
    PP_CHECK_EQ_INT(pp_skeleton_find_joint(sk, "l_foot"), f->left_foot);
    PP_CHECK_EQ_INT(pp_skeleton_find_joint(sk, "r_foot"), f->right_foot);
    PP_CHECK_EQ_INT(pp_skeleton_find_joint(sk, "no_such_joint"), -1);
    PP_CHECK_EQ_INT(pp_skeleton_find_joint(sk, ""), -1);
    PP_CHECK_EQ_INT(pp_skeleton_find_joint(NULL, "root"), -1);
    pp_fixture_destroy(f);
}

static void test_fixture_skeletons_valid(void) {
    const uint32_t counts[] = {12, 22, 24, 41, 67, 200};
    for (size_t i = 0; i < sizeof counts / sizeof counts[0]; ++i) {
        pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = counts[i], .seed = (uint32_t)i});
        PP_CHECK(f != NULL);
        if (!f) continue;
        pp_diag d = {0};
        pp_result r = pp_skeleton_validate(&f->skeleton, &d);
        PP_CHECK_MSG(r == PP_OK, "%u joints: %s", counts[i], d.message);
        pp_fixture_destroy(f);
    }
    /* too few joints for the humanoid core */
    PP_CHECK(pp_fixture_create(&(pp_fixture_desc){.joint_count = 11}) == NULL);
}

/* A small editable skeleton */
typedef struct small_skel {
    int16_t parents[4];
    pp_transform rest[4];
    const char *names[4];
    pp_skeleton sk;
} small_skel;

static void small_init(small_skel *s) {
    const int16_t p[4] = {-1, 0, 1, 1};
    static const char *const n[4] = {"hips", "spine", "left", "right"};
    for (int i = 0; i < 4; ++i) {
        s->parents[i] = p[i];
        s->rest[i] = pp_transform_identity();
        s->rest[i].translation = pp_v3(0.0f, (float)i, 0.0f);
        s->names[i] = n[i];
    }
    s->sk.joint_count = 4;
    s->sk.parents = s->parents;
    s->sk.rest = s->rest;
    s->sk.inverse_bind = NULL;
    s->sk.joint_names = s->names;
}

static void test_validate_failures(void) {
    small_skel s;
    pp_diag d = {0};
    small_init(&s);
    PP_CHECK_EQ_INT(pp_skeleton_validate(&s.sk, &d), PP_OK);

    small_init(&s);
    s.parents[2] = 3; /* child before parent */
    PP_CHECK_EQ_INT(pp_skeleton_validate(&s.sk, &d), PP_ERR_CORRUPT);
    PP_CHECK_EQ_INT(d.code, PP_ERR_CORRUPT);
    PP_CHECK_MSG(strstr(d.message, "left") != NULL, "message should name the joint: %s", d.message);

    small_init(&s);
    s.parents[1] = -2;
    PP_CHECK_EQ_INT(pp_skeleton_validate(&s.sk, &d), PP_ERR_CORRUPT);

    small_init(&s);
    s.rest[3].translation.x = NAN;
    PP_CHECK_EQ_INT(pp_skeleton_validate(&s.sk, &d), PP_ERR_CORRUPT);
    PP_CHECK_MSG(strstr(d.message, "right") != NULL, "%s", d.message);

    small_init(&s);
    s.rest[1].rotation = (pp_quat){0.0f, 0.0f, 0.0f, 1.1f};
    PP_CHECK_EQ_INT(pp_skeleton_validate(&s.sk, &d), PP_ERR_CORRUPT);
    PP_CHECK_MSG(strstr(d.message, "spine") != NULL, "%s", d.message);

    small_init(&s);
    s.names[3] = "left";
    PP_CHECK_EQ_INT(pp_skeleton_validate(&s.sk, &d), PP_ERR_CORRUPT);
    PP_CHECK_MSG(strstr(d.message, "'left'") != NULL, "%s", d.message);

    small_init(&s);
    s.sk.joint_count = 0;
    PP_CHECK_EQ_INT(pp_skeleton_validate(&s.sk, &d), PP_ERR_CORRUPT);

    small_init(&s);
    pp_mat4 ibm[4];
    for (int i = 0; i < 4; ++i) ibm[i] = pp_mat4_identity();
    ibm[2].m[5] = INFINITY;
    s.sk.inverse_bind = ibm;
    PP_CHECK_EQ_INT(pp_skeleton_validate(&s.sk, &d), PP_ERR_CORRUPT);

    /* names are optional; NULL diag is fine */
    small_init(&s);
    s.sk.joint_names = NULL;
    PP_CHECK_EQ_INT(pp_skeleton_validate(&s.sk, NULL), PP_OK);
    PP_CHECK_EQ_INT(pp_skeleton_find_joint(&s.sk, "hips"), -1);

    PP_CHECK_EQ_INT(pp_skeleton_validate(NULL, &d), PP_ERR_INVALID_ARGUMENT);
}

static void test_fixture_deterministic(void) {
    pp_fixture *a = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41, .seed = 7});
    pp_fixture *b = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41, .seed = 7});
    pp_fixture *c = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41, .seed = 8});
    PP_CHECK(a && b && c);
    if (a && b && c) {
        for (uint32_t i = 0; i < a->clip_count; ++i) {
            PP_CHECK_EQ_INT(a->clips[i].frame_count, b->clips[i].frame_count);
            PP_CHECK(memcmp(a->clips[i].frames, b->clips[i].frames,
                            (size_t)a->clips[i].frame_count * 41 * sizeof(pp_transform)) == 0);
        }
        PP_CHECK(a->design_speed[1] != c->design_speed[1] || a->clips[1].duration != c->clips[1].duration);
    }
    pp_fixture_destroy(a);
    pp_fixture_destroy(b);
    pp_fixture_destroy(c);
}

int main(void) {
    PP_RUN(test_find_joint);
    PP_RUN(test_fixture_skeletons_valid);
    PP_RUN(test_validate_failures);
    PP_RUN(test_fixture_deterministic);
    return pp_test_finish();
}
