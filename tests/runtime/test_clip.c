/* test_clip.c: sampling (keys, interpolation, sign fix, loop seam, clamping), root
 * motion accumulation, contacts, clip validation. */
#include "pp_test.h"
#include "fixtures.h"
#include "pp_clip.h"

#include <string.h>

#define NJ 2
#define NF 5

typedef struct hand_clip {
    pp_transform frames[NF * NJ];
    pp_root_sample root[NF];
    pp_clip clip;
} hand_clip;

/* joint 0 rotates about Y by 20 deg per frame and translates by (f, 2f, -f);
 * joint 1 scales by 1 + f/4 and rotates about X by -10 deg per frame. */
static void hand_init(hand_clip *h, uint32_t flags) {
    for (int f = 0; f < NF; ++f) {
        pp_transform *t = &h->frames[f * NJ];
        t[0] = pp_transform_identity();
        t[0].rotation = pp_quat_axis_angle(pp_v3(0, 1, 0), (float)f * 20.0f * PP_PI / 180.0f);
        t[0].translation = pp_v3((float)f, 2.0f * (float)f, -(float)f);
        t[1] = pp_transform_identity();
        t[1].rotation = pp_quat_axis_angle(pp_v3(1, 0, 0), -(float)f * 10.0f * PP_PI / 180.0f);
        t[1].scale = pp_v3(1.0f + (float)f / 4.0f, 1.0f, 1.0f);
        h->root[f].position = pp_v3(0.5f * (float)f, 0.0f, (float)f);
        h->root[f].yaw = 0.0f;
    }
    memset(&h->clip, 0, sizeof h->clip);
    h->clip.name = "hand";
    h->clip.duration = 2.0f;
    h->clip.frame_count = NF;
    h->clip.joint_count = NJ;
    h->clip.flags = flags;
    h->clip.frames = h->frames;
    h->clip.root_motion = (flags & PP_CLIP_ROOT_MOTION) ? h->root : NULL;
}

static float quat_angle_between(pp_quat a, pp_quat b) {
    float d = fabsf(pp_quat_dot(a, b));
    if (d > 1.0f) d = 1.0f;
    return 2.0f * acosf(d);
}

static void check_transform_eq(const pp_transform *a, const pp_transform *b, float tol) {
    PP_CHECK_NEAR(a->translation.x, b->translation.x, tol);
    PP_CHECK_NEAR(a->translation.y, b->translation.y, tol);
    PP_CHECK_NEAR(a->translation.z, b->translation.z, tol);
    PP_CHECK_NEAR(a->scale.x, b->scale.x, tol);
    PP_CHECK_NEAR(a->scale.y, b->scale.y, tol);
    PP_CHECK_NEAR(a->scale.z, b->scale.z, tol);
    PP_CHECK_NEAR(fabsf(pp_quat_dot(a->rotation, b->rotation)), 1.0f, tol);
}

static void test_exact_at_keys(void) {
    hand_clip h;
    hand_init(&h, 0);
    pp_transform out[NJ];
    for (int f = 0; f < NF; ++f) {
        pp_sample_job job = {&h.clip, (float)f / (float)(NF - 1), out, NJ};
        PP_CHECK_EQ_INT(pp_sample_run(&job), PP_OK);
        for (int j = 0; j < NJ; ++j) {
            const pp_transform *k = &h.frames[f * NJ + j];
            PP_CHECK_NEAR(out[j].translation.x, k->translation.x, 1e-5);
            PP_CHECK_NEAR(out[j].translation.y, k->translation.y, 1e-5);
            PP_CHECK_NEAR(out[j].translation.z, k->translation.z, 1e-5);
            PP_CHECK_NEAR(out[j].scale.x, k->scale.x, 1e-6);
            PP_CHECK_NEAR(out[j].rotation.x, k->rotation.x, 1e-6);
            PP_CHECK_NEAR(out[j].rotation.y, k->rotation.y, 1e-6);
            PP_CHECK_NEAR(out[j].rotation.z, k->rotation.z, 1e-6);
            PP_CHECK_NEAR(out[j].rotation.w, k->rotation.w, 1e-6);
        }
    }
}

static void test_interpolation(void) {
    hand_clip h;
    hand_init(&h, 0);
    pp_transform out[NJ];
    /* a quarter of the way between frames 1 and 2 */
    float ratio = (1.25f) / (float)(NF - 1);
    pp_sample_job job = {&h.clip, ratio, out, NJ};
    PP_CHECK_EQ_INT(pp_sample_run(&job), PP_OK);
    PP_CHECK_NEAR(out[0].translation.x, 1.25, 1e-5);
    PP_CHECK_NEAR(out[0].translation.y, 2.5, 1e-5);
    PP_CHECK_NEAR(out[0].translation.z, -1.25, 1e-5);
    PP_CHECK_NEAR(out[1].scale.x, 1.0 + 1.25 / 4.0, 1e-5);
    PP_CHECK_NEAR(pp_quat_dot(out[0].rotation, out[0].rotation), 1.0, 1e-5);
    /* nlerp stays on the Y axis and between the keys: angle in (20, 30) deg, close to 25 */
    float ang = 2.0f * atan2f(out[0].rotation.y, out[0].rotation.w) * 180.0f / PP_PI;
    PP_CHECK(ang > 20.0f && ang < 30.0f);
    PP_CHECK_NEAR(ang, 25.0, 0.1);
    PP_CHECK_NEAR(out[0].rotation.x, 0.0, 1e-7);
    PP_CHECK_NEAR(out[0].rotation.z, 0.0, 1e-7);
    /* the midpoint of nlerp equals slerp exactly */
    job.ratio = 1.5f / (float)(NF - 1);
    PP_CHECK_EQ_INT(pp_sample_run(&job), PP_OK);
    ang = 2.0f * atan2f(out[0].rotation.y, out[0].rotation.w) * 180.0f / PP_PI;
    PP_CHECK_NEAR(ang, 30.0, 1e-3);
}

static void test_sign_fix(void) {
    hand_clip h, neg;
    hand_init(&h, 0);
    hand_init(&neg, 0);
    for (int f = 1; f < NF; f += 2) /* flip every other key to the opposite hemisphere */
        for (int j = 0; j < NJ; ++j) {
            pp_quat *q = &neg.frames[f * NJ + j].rotation;
            q->x = -q->x; q->y = -q->y; q->z = -q->z; q->w = -q->w;
        }
    pp_transform a[NJ], b[NJ];
    for (int i = 0; i <= 40; ++i) {
        float r = (float)i / 40.0f;
        pp_sample_job ja = {&h.clip, r, a, NJ}, jb = {&neg.clip, r, b, NJ};
        PP_CHECK_EQ_INT(pp_sample_run(&ja), PP_OK);
        PP_CHECK_EQ_INT(pp_sample_run(&jb), PP_OK);
        for (int j = 0; j < NJ; ++j) PP_CHECK_NEAR(fabsf(pp_quat_dot(a[j].rotation, b[j].rotation)), 1.0, 1e-6);
    }
}

static void test_clamp_and_wrap(void) {
    hand_clip h;
    hand_init(&h, 0);
    pp_transform out[NJ];
    pp_sample_job job = {&h.clip, 3.0f, out, NJ};
    PP_CHECK_EQ_INT(pp_sample_run(&job), PP_OK);
    check_transform_eq(&out[0], &h.frames[(NF - 1) * NJ], 1e-6f);
    job.ratio = -2.0f;
    PP_CHECK_EQ_INT(pp_sample_run(&job), PP_OK);
    check_transform_eq(&out[0], &h.frames[0], 1e-6f);

    /* looping fixture: wraps, 1.0 == 0.0, 1.25 == 0.25, -0.25 == 0.75 */
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 24});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_clip *walk = &f->clips[1];
    pp_transform a[24], b[24];
    const float pairs[][2] = {{1.0f, 0.0f}, {1.25f, 0.25f}, {-0.25f, 0.75f}, {7.5f, 0.5f}};
    for (size_t p = 0; p < 4; ++p) {
        pp_sample_job ja = {walk, pairs[p][0], a, 24}, jb = {walk, pairs[p][1], b, 24};
        PP_CHECK_EQ_INT(pp_sample_run(&ja), PP_OK);
        PP_CHECK_EQ_INT(pp_sample_run(&jb), PP_OK);
        for (int j = 0; j < 24; ++j) check_transform_eq(&a[j], &b[j], 1e-5f);
    }
    pp_fixture_destroy(f);
}

static void test_loop_seam_continuity(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41});
    if (!f) { PP_CHECK(f != NULL); return; }
    for (uint32_t c = 0; c < f->clip_count; ++c) {
        const pp_clip *clip = &f->clips[c];
        /* largest change between neighbouring samples inside the clip vs across the seam */
        pp_transform prev[41], cur[41];
        const int steps = 400;
        float max_inside_t = 0.0f, max_inside_q = 0.0f;
        for (int i = 0; i <= steps; ++i) {
            pp_sample_job job = {clip, (float)i / (float)steps, cur, 41};
            PP_CHECK_EQ_INT(pp_sample_run(&job), PP_OK);
            if (i > 0)
                for (int j = 0; j < 41; ++j) {
                    float dt = pp_v3_len(pp_v3_sub(cur[j].translation, prev[j].translation));
                    float dq = quat_angle_between(cur[j].rotation, prev[j].rotation);
                    if (dt > max_inside_t) max_inside_t = dt;
                    if (dq > max_inside_q) max_inside_q = dq;
                }
            memcpy(prev, cur, sizeof cur);
        }
        pp_transform before[41], after[41];
        const float eps = 1.0f / (float)steps;
        pp_sample_job jb = {clip, 1.0f - eps * 0.5f, before, 41}, ja = {clip, eps * 0.5f, after, 41};
        PP_CHECK_EQ_INT(pp_sample_run(&jb), PP_OK);
        PP_CHECK_EQ_INT(pp_sample_run(&ja), PP_OK);
        for (int j = 0; j < 41; ++j) {
            float dt = pp_v3_len(pp_v3_sub(before[j].translation, after[j].translation));
            float dq = quat_angle_between(before[j].rotation, after[j].rotation);
            PP_CHECK_MSG(dt <= max_inside_t * 1.01f + 1e-6f, "%s joint %d seam jump %g > %g", clip->name, j,
                         (double)dt, (double)max_inside_t);
            PP_CHECK_MSG(dq <= max_inside_q * 1.01f + 1e-5f, "%s joint %d seam rotation jump %g > %g", clip->name,
                         j, (double)dq, (double)max_inside_q);
        }
        PP_CHECK(max_inside_t > 0.0f); /* the clip really moves */
    }
    pp_fixture_destroy(f);
}

static void test_sample_validation(void) {
    hand_clip h;
    hand_init(&h, 0);
    pp_transform out[NJ];
    memset(out, 0x5a, sizeof out);
    unsigned char before[sizeof out];
    memcpy(before, out, sizeof out);
    pp_sample_job job = {&h.clip, NAN, out, NJ};
    PP_CHECK(!pp_sample_validate(&job));
    PP_CHECK_EQ_INT(pp_sample_run(&job), PP_ERR_INVALID_ARGUMENT);
    job.ratio = INFINITY;
    PP_CHECK_EQ_INT(pp_sample_run(&job), PP_ERR_INVALID_ARGUMENT);
    job.ratio = 0.5f;
    job.output_count = NJ - 1;
    PP_CHECK_EQ_INT(pp_sample_run(&job), PP_ERR_INVALID_ARGUMENT);
    job.output_count = NJ;
    job.clip = NULL;
    PP_CHECK_EQ_INT(pp_sample_run(&job), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(memcmp(before, out, sizeof out) == 0); /* nothing written */
    PP_CHECK_EQ_INT(pp_sample_run(NULL), PP_ERR_INVALID_ARGUMENT);
    job.clip = &h.clip;
    PP_CHECK(pp_sample_validate(&job));
}

static void test_single_frame_clip(void) {
    hand_clip h;
    hand_init(&h, 0);
    h.clip.frame_count = 1;
    h.clip.duration = 0.0f;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, NULL), PP_OK);
    pp_transform out[NJ];
    pp_sample_job job = {&h.clip, 0.7f, out, NJ};
    PP_CHECK_EQ_INT(pp_sample_run(&job), PP_OK);
    check_transform_eq(&out[1], &h.frames[1], 1e-6f);
}

static void test_root_motion_accumulation(void) {
    hand_clip h;
    hand_init(&h, PP_CLIP_LOOP | PP_CLIP_ROOT_MOTION);
    /* make it loop: the pose's last frame equals its first */
    for (int j = 0; j < NJ; ++j) h.frames[(NF - 1) * NJ + j] = h.frames[j];
    pp_root_sample r = pp_clip_root_at(&h.clip, 0.5f);
    PP_CHECK_NEAR(r.position.x, 1.0, 1e-6);
    PP_CHECK_NEAR(r.position.z, 2.0, 1e-6);
    /* full cycle displacement (2, 0, 4): cycle k adds k of it */
    r = pp_clip_root_at(&h.clip, 2.5f);
    PP_CHECK_NEAR(r.position.x, 2.0 * 2 + 1.0, 1e-5);
    PP_CHECK_NEAR(r.position.z, 4.0 * 2 + 2.0, 1e-5);
    r = pp_clip_root_at(&h.clip, 1.0f);
    PP_CHECK_NEAR(r.position.z, 4.0, 1e-5);
    r = pp_clip_root_at(&h.clip, -0.5f); /* half a cycle before the start */
    PP_CHECK_NEAR(r.position.z, -2.0, 1e-5);
    /* non-looping clips clamp */
    h.clip.flags = PP_CLIP_ROOT_MOTION;
    r = pp_clip_root_at(&h.clip, 2.5f);
    PP_CHECK_NEAR(r.position.z, 4.0, 1e-6);
    /* no root motion: zero */
    h.clip.flags = PP_CLIP_LOOP;
    r = pp_clip_root_at(&h.clip, 2.5f);
    PP_CHECK_NEAR(r.position.z, 0.0, 0.0);

    /* turning cycles compose: each cycle starts in the heading the previous one ended in */
    h.clip.flags = PP_CLIP_LOOP | PP_CLIP_ROOT_MOTION;
    const float Y = 0.4f;
    for (int f = 0; f < NF; ++f) h.root[f].yaw = Y * (float)f / (float)(NF - 1);
    for (int k = -3; k <= 4; ++k) {
        /* reference: iterate cycle by cycle (forward, or backward for k < 0) */
        double px = 0, pz = 0, yaw = 0;
        const double dx = 2.0, dz = 4.0;
        if (k >= 0) {
            for (int i = 0; i < k; ++i) {
                px += dx * cos(yaw) + dz * sin(yaw);
                pz += -dx * sin(yaw) + dz * cos(yaw);
                yaw += Y;
            }
        } else {
            for (int i = 0; i < -k; ++i) {
                yaw -= Y;
                px -= dx * cos(yaw) + dz * sin(yaw);
                pz -= -dx * sin(yaw) + dz * cos(yaw);
            }
        }
        /* plus a quarter cycle */
        pp_root_sample q = pp_clip_root_at(&h.clip, 0.25f);
        double qx = q.position.x * cos(yaw) + q.position.z * sin(yaw);
        double qz = -q.position.x * sin(yaw) + q.position.z * cos(yaw);
        r = pp_clip_root_at(&h.clip, (float)k + 0.25f);
        PP_CHECK_NEAR(r.position.x, px + qx, 1e-4);
        PP_CHECK_NEAR(r.position.z, pz + qz, 1e-4);
        PP_CHECK_NEAR(r.yaw, yaw + q.yaw, 1e-5);
    }
}

static void test_fixture_root_motion(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 24, .root_motion = 1});
    if (!f) { PP_CHECK(f != NULL); return; }
    const pp_clip *walk = &f->clips[1];
    PP_CHECK(walk->flags & PP_CLIP_ROOT_MOTION);
    PP_CHECK(!(f->clips[0].flags & PP_CLIP_ROOT_MOTION)); /* idle stands */
    double cycle = (double)f->design_speed[1] * (double)walk->duration;
    pp_root_sample r = pp_clip_root_at(walk, 3.25f);
    PP_CHECK_NEAR(r.position.z, 3.25 * cycle, 1e-4);
    PP_CHECK_NEAR(r.position.x, 0.0, 1e-6);
    pp_fixture_destroy(f);
}

static void test_contacts(void) {
    pp_contact c = {0, 0.2f, 0.6f};
    PP_CHECK(pp_contact_active(&c, 0.2f));
    PP_CHECK(pp_contact_active(&c, 0.4f));
    PP_CHECK(!pp_contact_active(&c, 0.6f));
    PP_CHECK(!pp_contact_active(&c, 0.1f));
    PP_CHECK(pp_contact_active(&c, 1.4f)); /* wraps */
    pp_contact w = {0, 0.8f, 0.1f};      /* across the seam */
    PP_CHECK(pp_contact_active(&w, 0.9f));
    PP_CHECK(pp_contact_active(&w, 0.05f));
    PP_CHECK(!pp_contact_active(&w, 0.5f));
    pp_contact all = {0, 0.0f, 1.0f};
    PP_CHECK(pp_contact_active(&all, 0.0f) && pp_contact_active(&all, 0.999f) && pp_contact_active(&all, 1.0f));
    PP_CHECK(!pp_contact_active(&c, NAN));

    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 24});
    if (!f) { PP_CHECK(f != NULL); return; }
    for (uint32_t i = 1; i < 3; ++i) {
        const pp_clip *clip = &f->clips[i];
        PP_CHECK_EQ_INT(clip->contact_count, 2);
        /* left foot plants at the sync marker, right half a cycle later */
        PP_CHECK(pp_contact_active(&clip->contacts[0], clip->sync_phase));
        PP_CHECK_EQ_INT(clip->contacts[0].joint, (uint32_t)f->left_foot);
        PP_CHECK(pp_contact_active(&clip->contacts[1], clip->sync_phase + 0.5f));
        PP_CHECK(!pp_contact_active(&clip->contacts[0], clip->sync_phase - 0.01f));
    }
    pp_fixture_destroy(f);
}

static void test_clip_validate(void) {
    pp_diag d = {0};
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41, .root_motion = 1});
    if (!f) { PP_CHECK(f != NULL); return; }
    for (uint32_t i = 0; i < f->clip_count; ++i) {
        pp_result r = pp_clip_validate(&f->clips[i], 41, &d);
        PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    }
    PP_CHECK_EQ_INT(pp_clip_validate(&f->clips[1], 40, &d), PP_ERR_CORRUPT);
    PP_CHECK(strstr(d.message, "walk") != NULL);
    pp_fixture_destroy(f);

    hand_clip h;
    hand_init(&h, 0);
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_OK);
    h.frames[3].translation.y = NAN;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);
    PP_CHECK_MSG(strstr(d.message, "'hand'") != NULL && strstr(d.message, "frame 1") != NULL, "%s", d.message);

    hand_init(&h, PP_CLIP_LOOP); /* last frame != first */
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);
    PP_CHECK(strstr(d.message, "loop") != NULL);

    hand_init(&h, 0);
    h.frames[2].rotation.w = 3.0f;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);

    hand_init(&h, PP_CLIP_ROOT_MOTION);
    h.clip.root_motion = NULL;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);
    hand_init(&h, PP_CLIP_ROOT_MOTION);
    h.root[0].position.x = 1.0f;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);

    hand_init(&h, 0);
    h.clip.duration = -1.0f;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);
    hand_init(&h, 0);
    h.clip.sync_phase = 1.0f;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);
    hand_init(&h, 0);
    h.clip.root_joint = NJ;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);
    hand_init(&h, 0);
    h.clip.flags = 1u << 7;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);
    hand_init(&h, 0);
    pp_contact ct = {NJ, 0.0f, 0.5f};
    h.clip.contact_count = 1;
    h.clip.contacts = &ct;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);
    ct.joint = 0;
    ct.end = 1.5f;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_ERR_CORRUPT);
    ct.end = 0.5f;
    PP_CHECK_EQ_INT(pp_clip_validate(&h.clip, NJ, &d), PP_OK);
    PP_CHECK_EQ_INT(pp_clip_validate(NULL, NJ, &d), PP_ERR_INVALID_ARGUMENT);
}

int main(void) {
    PP_RUN(test_exact_at_keys);
    PP_RUN(test_interpolation);
    PP_RUN(test_sign_fix);
    PP_RUN(test_clamp_and_wrap);
    PP_RUN(test_loop_seam_continuity);
    PP_RUN(test_sample_validation);
    PP_RUN(test_single_frame_clip);
    PP_RUN(test_root_motion_accumulation);
    PP_RUN(test_fixture_root_motion);
    PP_RUN(test_contacts);
    PP_RUN(test_clip_validate);
    return pp_test_finish();
}
