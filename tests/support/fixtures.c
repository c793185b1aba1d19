/* fixtures.c: a humanoid skeleton and five locomotion cycles built in code.
 *
 * Skeleton. Joints 0..11 are the minimal core (root, pelvis, spine, chest, neck, head,
 * l_thigh, l_shin, l_foot, r_thigh, r_shin, r_foot); 12..21 add toes and arms; any
 * further joints are finger chains of three joints hung alternately under the hands.
 * The order is parents-before-children for every joint_count >= 12.
 *
 * Clips. idle, walk, run, crouch_idle, crouch_walk; looping; left foot plants at phase 0
 * (sync_phase 0). Each foot's model-space trajectory is analytic: during stance
 * (local foot phase u in [0, s)) the foot joint sits on the ground (y = FOOT_Y) and moves
 * backward along -Z at exactly design_speed relative to the root; during swing it
 * travels forward along a smoothstep arc with a sine lift. The legs get an approximate
 * two-bone IK for looks, and the foot joint's local transform is then computed as
 * inverse(model of shin) * analytic target, which cancels the pelvis bob/sway and any IK
 * error exactly (up to float rounding). The right foot runs half a cycle behind.
 *
 * Root motion. The frames are the same in both modes (the root joint stays at the
 * origin). With desc->root_motion, travelling clips also carry a root_motion track whose
 * root advances along +Z at design_speed, so a stance foot is fixed in world space.
 *
 * Determinism: all motion is a function of the desc (seed 0 = the nominal values; other
 * seeds jitter durations, speeds and amplitudes by up to ~8% with a fixed LCG).
 * Storage: one allocation holds the fixture struct and every array it points to.
 */
#include "fixtures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum {
    J_ROOT, J_PELVIS, J_SPINE, J_CHEST, J_NECK, J_HEAD,
    J_LTHIGH, J_LSHIN, J_LFOOT, J_RTHIGH, J_RSHIN, J_RFOOT,
    J_LTOE, J_RTOE,
    J_LSHOULDER, J_LUPPER, J_LFORE, J_LHAND,
    J_RSHOULDER, J_RUPPER, J_RFORE, J_RHAND,
    J_CORE
};

#define NAME_LEN 32
#define FOOT_Y PP_FIXTURE_FOOT_HEIGHT
#define HIP_X 0.1f
#define SHIN_LEN 0.42f
#define THIGH_LEN 0.42f

typedef struct joint_def { const char *name; int16_t parent; float tx, ty, tz; } joint_def;

static const joint_def core_joints[J_CORE] = {
    {"root", -1, 0.0f, 0.0f, 0.0f},
    {"pelvis", J_ROOT, 0.0f, 0.94f, 0.0f},
    {"spine", J_PELVIS, 0.0f, 0.10f, 0.0f},
    {"chest", J_SPINE, 0.0f, 0.15f, 0.0f},
    {"neck", J_CHEST, 0.0f, 0.20f, 0.0f},
    {"head", J_NECK, 0.0f, 0.10f, 0.0f},
    {"l_thigh", J_PELVIS, HIP_X, -0.05f, 0.0f},
    {"l_shin", J_LTHIGH, 0.0f, -THIGH_LEN, 0.0f},
    {"l_foot", J_LSHIN, 0.0f, -SHIN_LEN, 0.0f},
    {"r_thigh", J_PELVIS, -HIP_X, -0.05f, 0.0f},
    {"r_shin", J_RTHIGH, 0.0f, -THIGH_LEN, 0.0f},
    {"r_foot", J_RSHIN, 0.0f, -SHIN_LEN, 0.0f},
    {"l_toe", J_LFOOT, 0.0f, -0.05f, 0.12f},
    {"r_toe", J_RFOOT, 0.0f, -0.05f, 0.12f},
    {"l_shoulder", J_CHEST, 0.05f, 0.15f, 0.0f},
    {"l_upper_arm", J_LSHOULDER, 0.12f, 0.0f, 0.0f},
    {"l_forearm", J_LUPPER, 0.28f, 0.0f, 0.0f},
    {"l_hand", J_LFORE, 0.25f, 0.0f, 0.0f},
    {"r_shoulder", J_CHEST, -0.05f, 0.15f, 0.0f},
    {"r_upper_arm", J_RSHOULDER, -0.12f, 0.0f, 0.0f},
    {"r_forearm", J_RUPPER, -0.28f, 0.0f, 0.0f},
    {"r_hand", J_RFORE, -0.25f, 0.0f, 0.0f},
};

typedef struct clip_def {
    const char *name;
    float duration, speed, stance, pelvis_y, bob, lift, arm_swing;
} clip_def;

static const clip_def clip_defs[5] = {
    {"idle", 2.0f, 0.0f, 1.0f, 0.93f, 0.008f, 0.0f, 0.03f},
    {"walk", 1.1f, 1.4f, 0.62f, 0.92f, 0.025f, 0.12f, 0.35f},
    {"run", 0.7f, 3.5f, 0.38f, 0.89f, 0.045f, 0.22f, 0.70f},
    {"crouch_idle", 2.0f, 0.0f, 1.0f, 0.66f, 0.008f, 0.0f, 0.03f},
    {"crouch_walk", 1.4f, 0.7f, 0.66f, 0.64f, 0.015f, 0.09f, 0.20f},
};

typedef struct rigid { pp_quat q; pp_vec3 t; } rigid;

static rigid rigid_mul(rigid a, rigid b) {
    rigid r;
    r.q = pp_quat_normalize(pp_quat_mul(a.q, b.q));
    r.t = pp_v3_add(a.t, pp_quat_rotate(a.q, b.t));
    return r;
}
static rigid rigid_of(const pp_transform *t) { rigid r = {t->rotation, t->translation}; return r; }
/* local such that parent * local == target */
static rigid rigid_relative(rigid parent, rigid target) {
    pp_quat ic = pp_quat_conjugate(parent.q);
    rigid r;
    r.q = pp_quat_normalize(pp_quat_mul(ic, target.q));
    r.t = pp_quat_rotate(ic, pp_v3_sub(target.t, parent.t));
    return r;
}

static uint32_t lcg_next(uint32_t *s) {
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}
/* uniform in [-1, 1] */
static float jitter(uint32_t *s) { return (float)lcg_next(s) / (float)(1u << 24) * 2.0f - 1.0f; }

static float frac01(float x) {
    float f = x - floorf(x);
    return f >= 1.0f ? 0.0f : f;
}

static pp_quat qaxis(float x, float y, float z, float angle) { return pp_quat_axis_angle(pp_v3(x, y, z), angle); }


/* Model-space target of a foot (relative to the root) at its own phase u. */
static rigid foot_target(const clip_def *cd, float duration, float speed, float side, float u) {
    rigid r;
    float s = cd->stance;
    float h = speed * duration * s * 0.5f;
    float y = FOOT_Y, z;
    float pitch = 0.0f;
    if (u < s || s >= 1.0f) {
        z = h - speed * duration * u;
    } else {
        float w = (u - s) / (1.0f - s);
        float sm = w * w * (3.0f - 2.0f * w);
        z = -h + 2.0f * h * sm;
        y += cd->lift * sinf(PP_PI * w);
        pitch = -0.35f * sinf(PP_PI * w) * (cd->lift > 0.0f ? 1.0f : 0.0f);
    }
    r.q = qaxis(1, 0, 0, pitch);
    r.t = pp_v3(side * HIP_X, y, z);
    return r;
}

/* Writes one frame (joint_count transforms) of clip cd at ratio r. */
static void build_frame(const clip_def *cd, float duration, float speed, float amp, uint32_t n,
                        float r, pp_transform *out, const pp_transform *rest) {
    const float two_pi = 2.0f * PP_PI;
    int moving = speed > 0.0f;
    for (uint32_t j = 0; j < n; ++j) out[j] = rest[j];

    /* pelvis: bob (two per stride when moving, one breath otherwise) and a small yaw sway */
    float bob = moving ? -cd->bob * cosf(2.0f * two_pi * r) : cd->bob * sinf(two_pi * r);
    out[J_PELVIS].translation = pp_v3(0.0f, cd->pelvis_y + amp * bob, 0.0f);
    out[J_PELVIS].rotation = qaxis(0, 1, 0, (moving ? 0.06f : 0.01f) * amp * sinf(two_pi * r));
    out[J_SPINE].rotation = qaxis(0, 1, 0, -(moving ? 0.08f : 0.01f) * amp * sinf(two_pi * r));
    out[J_CHEST].rotation = qaxis(1, 0, 0, (moving ? 0.05f + 0.1f * speed / 3.5f : 0.02f) * amp);
    out[J_CHEST].scale = pp_v3(1.0f, 1.0f + 0.01f * sinf(two_pi * r), 1.0f);
    out[J_NECK].rotation = qaxis(1, 0, 0, -0.03f * amp * sinf(two_pi * r));
    out[J_HEAD].rotation = qaxis(0, 1, 0, 0.02f * amp * sinf(two_pi * r + 1.0f));

    /* legs: approximate 2-bone IK for the thigh/shin, exact foot from the analytic target */
    rigid root = rigid_of(&out[J_ROOT]);
    rigid pelvis = rigid_mul(root, rigid_of(&out[J_PELVIS]));
    for (int leg = 0; leg < 2; ++leg) {
        int thigh = leg == 0 ? J_LTHIGH : J_RTHIGH;
        float side = leg == 0 ? 1.0f : -1.0f;
        float u = leg == 0 ? frac01(r) : frac01(r + 0.5f);
        rigid target = foot_target(cd, duration, speed, side, u);
        pp_vec3 hip = pp_v3_add(pelvis.t, pp_quat_rotate(pelvis.q, rest[thigh].translation));
        pp_vec3 d = pp_v3_sub(target.t, hip);
        float len = sqrtf(d.y * d.y + d.z * d.z);
        float maxlen = THIGH_LEN + SHIN_LEN - 1e-3f;
        if (len > maxlen) len = maxlen;
        if (len < 0.05f) len = 0.05f;
        float ca = (THIGH_LEN * THIGH_LEN + len * len - SHIN_LEN * SHIN_LEN) / (2.0f * THIGH_LEN * len);
        float cb = (THIGH_LEN * THIGH_LEN + SHIN_LEN * SHIN_LEN - len * len) / (2.0f * THIGH_LEN * SHIN_LEN);
        float alpha = acosf(pp_clampf(ca, -1.0f, 1.0f));
        float beta = acosf(pp_clampf(cb, -1.0f, 1.0f));
        float phi = atan2f(d.z, -d.y) + alpha; /* thigh direction from -Y toward +Z */
        pp_quat pelvis_inv = pp_quat_conjugate(pelvis.q);
        out[thigh].rotation = pp_quat_normalize(pp_quat_mul(pelvis_inv, qaxis(1, 0, 0, -phi)));
        out[thigh + 1].rotation = qaxis(1, 0, 0, PP_PI - beta);
        rigid thigh_m = rigid_mul(pelvis, rigid_of(&out[thigh]));
        rigid shin_m = rigid_mul(thigh_m, rigid_of(&out[thigh + 1]));
        rigid foot_local = rigid_relative(shin_m, target);
        out[thigh + 2].rotation = foot_local.q;
        out[thigh + 2].translation = foot_local.t;
    }

    /* arms swing opposite to the legs */
    if (n > J_RHAND) {
        for (int arm = 0; arm < 2; ++arm) {
            float side = arm == 0 ? 1.0f : -1.0f;
            int upper = arm == 0 ? J_LUPPER : J_RUPPER;
            float swing = cd->arm_swing * amp * sinf(two_pi * r + (arm == 0 ? 0.0f : PP_PI));
            out[upper].rotation = pp_quat_normalize(pp_quat_mul(rest[upper].rotation, qaxis(0, 1, 0, side * swing)));
            out[upper + 1].rotation = qaxis(0, 1, 0, -side * (0.3f + 0.5f * cd->arm_swing * amp));
        }
    }
    /* finger chains curl gently */
    for (uint32_t j = J_CORE; j < n; ++j) {
        uint32_t g = (j - J_CORE) / 3u;
        float side = (g & 1u) ? -1.0f : 1.0f;
        float curl = 0.15f + 0.1f * amp * sinf(two_pi * r + 0.7f * (float)g);
        out[j].rotation = qaxis(0, 0, 1, -side * curl);
    }
}

pp_fixture *pp_fixture_create(const pp_fixture_desc *desc) {
    pp_fixture_desc d = desc ? *desc : (pp_fixture_desc){0};
    if (d.joint_count == 0) d.joint_count = 24;
    if (d.frame_rate == 0) d.frame_rate = 30;
    if (d.joint_count < 12 || d.joint_count > PP_MAX_JOINTS || d.frame_rate > 1000) return NULL;
    const uint32_t n = d.joint_count;
    const uint32_t clip_count = 5;

    /* per-clip parameters, jittered by the seed */
    uint32_t rng = d.seed * 2654435761u + 12345u;
    float durations[5], speeds[5], amps[5];
    uint32_t frames[5];
    for (uint32_t c = 0; c < clip_count; ++c) {
        float jd = d.seed ? 1.0f + 0.08f * jitter(&rng) : 1.0f;
        float js = d.seed ? 1.0f + 0.08f * jitter(&rng) : 1.0f;
        float ja = d.seed ? 1.0f + 0.08f * jitter(&rng) : 1.0f;
        long fc = lroundf(clip_defs[c].duration * jd * (float)d.frame_rate);
        if (fc < 2) fc = 2;
        frames[c] = (uint32_t)fc + 1u;
        durations[c] = (float)fc / (float)d.frame_rate;
        speeds[c] = clip_defs[c].speed * js;
        amps[c] = ja;
    }

    /* one allocation: fixture, parents, rest, inverse bind, names, name chars, frames,
     * root motion, contacts */
    size_t off = pp_align_up(sizeof(pp_fixture), 64);
    size_t off_parents = off; off = pp_align_up(off + n * sizeof(int16_t), 64);
    size_t off_rest = off; off = pp_align_up(off + n * sizeof(pp_transform), 64);
    size_t off_ibm = off; off = pp_align_up(off + n * sizeof(pp_mat4), 64);
    size_t off_names = off; off = pp_align_up(off + n * sizeof(char *), 64);
    size_t off_chars = off; off = pp_align_up(off + (size_t)n * NAME_LEN, 64);
    size_t off_frames[5], off_root[5];
    for (uint32_t c = 0; c < clip_count; ++c) {
        off_frames[c] = off;
        off = pp_align_up(off + (size_t)frames[c] * n * sizeof(pp_transform), 64);
    }
    for (uint32_t c = 0; c < clip_count; ++c) {
        off_root[c] = off;
        off = pp_align_up(off + (size_t)frames[c] * sizeof(pp_root_sample), 64);
    }
    size_t off_contacts = off; off = pp_align_up(off + clip_count * 2 * sizeof(pp_contact), 64);
    unsigned char *mem = aligned_alloc(64, off);
    if (!mem) return NULL;
    memset(mem, 0, off);

    pp_fixture *f = (pp_fixture *)(void *)mem;
    f->storage_ = mem;
    int16_t *parents = (int16_t *)(void *)(mem + off_parents);
    pp_transform *rest = (pp_transform *)(void *)(mem + off_rest);
    pp_mat4 *ibm = (pp_mat4 *)(void *)(mem + off_ibm);
    const char **names = (const char **)(void *)(mem + off_names);
    char *chars = (char *)(mem + off_chars);

    for (uint32_t j = 0; j < n; ++j) {
        char *name = chars + (size_t)j * NAME_LEN;
        rest[j] = pp_transform_identity();
        if (j < J_CORE) {
            const joint_def *jd = &core_joints[j];
            parents[j] = jd->parent;
            rest[j].translation = pp_v3(jd->tx, jd->ty, jd->tz);
            snprintf(name, NAME_LEN, "%s", jd->name);
        } else {
            uint32_t p = j - J_CORE, g = p / 3u, seg = p % 3u;
            float side = (g & 1u) ? -1.0f : 1.0f;
            int16_t hand = (g & 1u) ? J_RHAND : J_LHAND;
            parents[j] = seg == 0 ? hand : (int16_t)(j - 1);
            float spread = ((float)((g / 2u) % 5u) - 2.0f) * 0.02f;
            rest[j].translation = seg == 0 ? pp_v3(side * 0.05f, 0.0f, spread) : pp_v3(side * 0.03f, 0.0f, 0.0f);
            snprintf(name, NAME_LEN, "%s_finger%u_%u", side > 0.0f ? "l" : "r", g / 2u, seg);
        }
        names[j] = name;
    }
    if (n > J_RHAND) {
        rest[J_LUPPER].rotation = qaxis(0, 0, 1, -1.3f);
        rest[J_RUPPER].rotation = qaxis(0, 0, 1, 1.3f);
    }
    /* inverse bind matrices of the rest pose (rigid: rest scales are 1) */
    {
        rigid model[PP_MAX_JOINTS];
        for (uint32_t j = 0; j < n; ++j) {
            rigid l = rigid_of(&rest[j]);
            model[j] = parents[j] < 0 ? l : rigid_mul(model[parents[j]], l);
            rigid inv;
            inv.q = pp_quat_conjugate(model[j].q);
            inv.t = pp_v3_scale(pp_quat_rotate(inv.q, model[j].t), -1.0f);
            pp_transform it = {inv.q, inv.t, {1.0f, 1.0f, 1.0f}};
            ibm[j] = pp_mat4_from_transform(&it);
        }
    }

    f->skeleton.joint_count = n;
    f->skeleton.parents = parents;
    f->skeleton.rest = rest;
    f->skeleton.inverse_bind = ibm;
    f->skeleton.joint_names = (const char *const *)names;
    f->left_foot = J_LFOOT;
    f->right_foot = J_RFOOT;
    f->pelvis = J_PELVIS;
    f->clip_count = clip_count;

    pp_contact *contacts = (pp_contact *)(void *)(mem + off_contacts);
    for (uint32_t c = 0; c < clip_count; ++c) {
        const clip_def *cd = &clip_defs[c];
        pp_transform *fr = (pp_transform *)(void *)(mem + off_frames[c]);
        pp_root_sample *rm = (pp_root_sample *)(void *)(mem + off_root[c]);
        uint32_t fc = frames[c];
        for (uint32_t i = 0; i + 1 < fc; ++i)
            build_frame(cd, durations[c], speeds[c], amps[c], n, (float)i / (float)(fc - 1),
                        fr + (size_t)i * n, rest);
        memcpy(fr + (size_t)(fc - 1) * n, fr, n * sizeof(pp_transform)); /* loop contract */
        int travels = speeds[c] > 0.0f;
        for (uint32_t i = 0; i < fc; ++i) {
            rm[i].position = pp_v3(0.0f, 0.0f, speeds[c] * durations[c] * (float)i / (float)(fc - 1));
            rm[i].yaw = 0.0f;
        }
        pp_contact *ct = contacts + 2 * c;
        ct[0].joint = J_LFOOT;
        ct[0].start = 0.0f;
        ct[0].end = cd->stance >= 1.0f ? 1.0f : cd->stance;
        ct[1].joint = J_RFOOT;
        ct[1].start = cd->stance >= 1.0f ? 0.0f : 0.5f;
        ct[1].end = cd->stance >= 1.0f ? 1.0f : frac01(0.5f + cd->stance);

        pp_clip *clip = &f->clips[c];
        clip->name = cd->name;
        clip->duration = durations[c];
        clip->frame_count = fc;
        clip->joint_count = n;
        clip->flags = PP_CLIP_LOOP;
        clip->root_joint = J_ROOT;
        clip->sync_phase = 0.0f;
        clip->speed = speeds[c];
        clip->frames = fr;
        clip->root_motion = NULL;
        if (d.root_motion && travels) {
            clip->flags |= PP_CLIP_ROOT_MOTION;
            clip->root_motion = rm;
        }
        clip->contact_count = 2;
        clip->contacts = ct;
        f->design_speed[c] = speeds[c];
    }
    return f;
}

void pp_fixture_destroy(pp_fixture *fixture) {
    if (fixture) free(fixture->storage_);
}
