/* pp_gen_motion.c: posing the puppet (body parameters + two-bone leg IK) and its clips. */
#include "pp_gen_motion.h"
#include "pp_gen_body.h"
#include "pp_gen_shape.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- joints ------------------------------------------------------------------------ */

typedef struct rig {
    int32_t root, pelvis, spine, chest, neck, head;
    int32_t shoulder[2], upper_arm[2], forearm[2], hand[2];
    int32_t thigh[2], shin[2], foot[2], toe[2];
} rig;

static int find_rig(const pp_gen_character *c, rig *r) {
    static const char *const sides[2] = {"_l", "_r"};
    r->root = pp_gen_find_joint(c, "root");
    r->pelvis = pp_gen_find_joint(c, "pelvis");
    r->spine = pp_gen_find_joint(c, "spine");
    r->chest = pp_gen_find_joint(c, "chest");
    r->neck = pp_gen_find_joint(c, "neck");
    r->head = pp_gen_find_joint(c, "head");
    int ok = r->root >= 0 && r->pelvis >= 0 && r->spine >= 0 && r->chest >= 0 && r->neck >= 0 && r->head >= 0;
    for (int s = 0; s < 2; ++s) {
        char n[PP_GEN_NAME_MAX];
#define FIND(field, base)                                   \
    snprintf(n, sizeof n, "%s%s", base, sides[s]);          \
    r->field[s] = pp_gen_find_joint(c, n);                  \
    ok = ok && r->field[s] >= 0;
        FIND(shoulder, "shoulder")
        FIND(upper_arm, "upper_arm")
        FIND(forearm, "forearm")
        FIND(hand, "hand")
        FIND(thigh, "thigh")
        FIND(shin, "shin")
        FIND(foot, "foot")
        FIND(toe, "toe")
#undef FIND
    }
    return ok;
}

void pp_gen_fk(const pp_gen_character *c, const pp_transform *local, pp_mat4 *model) {
    for (uint32_t j = 0; j < c->joint_count; ++j) {
        pp_mat4 m = pp_mat4_from_transform(&local[j]);
        if (c->parents[j] < 0)
            model[j] = m;
        else
            pp_mat4_mul(&model[j], &model[c->parents[j]], &m);
    }
}

/* ---- rotations ------------------------------------------------------------------- */

static pp_quat qx(float a) { return pp_quat_axis_angle(pp_v3(1, 0, 0), a); }
static pp_quat qy(float a) { return pp_quat_axis_angle(pp_v3(0, 1, 0), a); }
static pp_quat qz(float a) { return pp_quat_axis_angle(pp_v3(0, 0, 1), a); }
/* yaw * pitch * roll */
static pp_quat qypr(float yaw, float pitch, float roll) {
    return pp_quat_normalize(pp_quat_mul(qy(yaw), pp_quat_mul(qx(pitch), qz(roll))));
}
static pp_quat qinv(pp_quat q) { return pp_quat_conjugate(q); }
pp_quat pp_gen_quat_ypr(float yaw, float pitch, float roll) { return qypr(yaw, pitch, roll); }

/* Quaternion of the rotation with matrix columns x, y, z (orthonormal, right-handed). */
pp_quat pp_gen_quat_from_axes(pp_vec3 x, pp_vec3 y, pp_vec3 z) {
    float m00 = x.x, m10 = x.y, m20 = x.z, m01 = y.x, m11 = y.y, m21 = y.z, m02 = z.x, m12 = z.y, m22 = z.z;
    float tr = m00 + m11 + m22;
    pp_quat q;
    if (tr > 0.0f) {
        float s = sqrtf(tr + 1.0f) * 2.0f;
        q.w = 0.25f * s;
        q.x = (m21 - m12) / s;
        q.y = (m02 - m20) / s;
        q.z = (m10 - m01) / s;
    } else if (m00 > m11 && m00 > m22) {
        float s = sqrtf(1.0f + m00 - m11 - m22) * 2.0f;
        q.w = (m21 - m12) / s;
        q.x = 0.25f * s;
        q.y = (m01 + m10) / s;
        q.z = (m02 + m20) / s;
    } else if (m11 > m22) {
        float s = sqrtf(1.0f + m11 - m00 - m22) * 2.0f;
        q.w = (m02 - m20) / s;
        q.x = (m01 + m10) / s;
        q.y = 0.25f * s;
        q.z = (m12 + m21) / s;
    } else {
        float s = sqrtf(1.0f + m22 - m00 - m11) * 2.0f;
        q.w = (m10 - m01) / s;
        q.x = (m02 + m20) / s;
        q.y = (m12 + m21) / s;
        q.z = 0.25f * s;
    }
    return pp_quat_normalize(q);
}

/* ---- the pose parameters ------------------------------------------------------------
 * All floats, so key poses interpolate as vectors. Angles in radians. Pitch > 0 tips a
 * joint's +Y forward (+Z); for limbs hanging down it swings them backward. */
typedef struct body_pose {
    float pelvis_x, pelvis_y, pelvis_z;
    float pelvis_yaw, pelvis_pitch, pelvis_roll;
    float spine_yaw, spine_pitch, spine_roll;
    float chest_yaw, chest_pitch, chest_roll;
    float neck_pitch;
    float head_yaw, head_pitch, head_roll;
    float head_world;          /* 0: head angles are local; 1: world (stabilised head) */
    float shoulder_raise[2];
    float arm_swing[2];        /* upper arm pitch (> 0 backward) */
    float arm_out[2];          /* upper arm abduction (> 0 away from the body) */
    float elbow[2];            /* forearm flexion (> 0 bends forward) */
    float wrist[2];
    float foot_x[2], foot_y[2], foot_z[2]; /* ankle targets, model space */
    float foot_pitch[2];       /* world pitch of the foot (> 0 toe down) */
    float foot_yaw[2];
    float toe_bend[2];         /* > 0 toe up relative to the foot */
} body_pose;
#define POSE_FLOATS (sizeof(body_pose) / sizeof(float))

typedef struct ik_report { float reach[2]; int clamped[2]; } ik_report;

/* Two-bone IK: hip h, target a, lengths l1 l2, pole direction; writes knee position and
 * whether the target was out of reach (then the leg is straightened toward it). */
pp_vec3 pp_gen_two_bone(pp_vec3 h, pp_vec3 a, float l1, float l2, pp_vec3 pole, int *clamped, float *reach) {
    pp_vec3 d = pp_v3_sub(a, h);
    float dist = pp_v3_len(d);
    const float max_d = (l1 + l2) * 0.9995f, min_d = fabsf(l1 - l2) + 1e-3f;
    *clamped = dist > max_d || dist < min_d;
    *reach = dist / (l1 + l2);
    float dd = pp_clampf(dist, min_d, max_d);
    pp_vec3 u = dist > 1e-6f ? pp_v3_scale(d, 1.0f / dist) : pp_v3(0, -1, 0);
    pp_vec3 w = pp_v3_sub(pole, pp_v3_scale(u, pp_v3_dot(pole, u)));
    if (pp_v3_len(w) < 1e-5f) w = pp_v3_cross(u, pp_v3(1, 0, 0));
    w = pp_v3_normalize(w);
    float cos_a = pp_clampf((l1 * l1 + dd * dd - l2 * l2) / (2.0f * l1 * dd), -1.0f, 1.0f);
    float sin_a = sqrtf(1.0f - cos_a * cos_a);
    return pp_v3_add(h, pp_v3_scale(pp_v3_add(pp_v3_scale(u, cos_a), pp_v3_scale(w, sin_a)), l1));
}

/* World rotation of a bone whose rest direction is -Y, given its direction and the hinge
 * side axis hint (the rest X). */
pp_quat pp_gen_bone_rotation(pp_vec3 dir_down, pp_vec3 side_hint) {
    pp_vec3 y = pp_v3_scale(pp_v3_normalize(dir_down), -1.0f);
    pp_vec3 x = pp_v3_sub(side_hint, pp_v3_scale(y, pp_v3_dot(side_hint, y)));
    x = pp_v3_normalize(x);
    pp_vec3 z = pp_v3_cross(x, y);
    return pp_gen_quat_from_axes(x, y, z);
}

/* Writes the local pose of the puppet for p. */
static void build_pose(const pp_gen_character *c, const rig *r, const body_pose *p, pp_transform *out,
                       ik_report *rep) {
    memcpy(out, c->rest, c->joint_count * sizeof(pp_transform));
    const pp_quat q_pelvis = qypr(p->pelvis_yaw, p->pelvis_pitch, p->pelvis_roll);
    out[r->pelvis].translation = pp_v3(p->pelvis_x, p->pelvis_y, p->pelvis_z);
    out[r->pelvis].rotation = q_pelvis;
    const pp_quat q_spine = qypr(p->spine_yaw, p->spine_pitch, p->spine_roll);
    const pp_quat q_chest = qypr(p->chest_yaw, p->chest_pitch, p->chest_roll);
    const pp_quat q_neck = qx(p->neck_pitch);
    out[r->spine].rotation = q_spine;
    out[r->chest].rotation = q_chest;
    out[r->neck].rotation = q_neck;
    const pp_quat neck_world = pp_quat_mul(q_pelvis, pp_quat_mul(q_spine, pp_quat_mul(q_chest, q_neck)));
    const pp_quat head_target = qypr(p->head_yaw, p->head_pitch, p->head_roll);
    const pp_quat head_local_world = pp_quat_normalize(pp_quat_mul(qinv(neck_world), head_target));
    out[r->head].rotation = pp_quat_nlerp(head_target, head_local_world, pp_clampf(p->head_world, 0.0f, 1.0f));
    for (int s = 0; s < 2; ++s) {
        const float side = s == 0 ? 1.0f : -1.0f;
        out[r->shoulder[s]].rotation = qz(side * p->shoulder_raise[s]);
        out[r->upper_arm[s]].rotation = pp_quat_normalize(pp_quat_mul(qz(side * p->arm_out[s]), qx(p->arm_swing[s])));
        out[r->forearm[s]].rotation = qx(-p->elbow[s]);
        out[r->hand[s]].rotation = qx(-p->wrist[s]);
    }
    /* legs */
    const pp_vec3 pelvis_pos = out[r->pelvis].translation;
    for (int s = 0; s < 2; ++s) {
        const pp_vec3 hip = pp_v3_add(pelvis_pos, pp_quat_rotate(q_pelvis, c->rest[r->thigh[s]].translation));
        const pp_vec3 target = pp_v3(p->foot_x[s], p->foot_y[s], p->foot_z[s]);
        const pp_vec3 pole = pp_quat_rotate(q_pelvis, pp_v3(0, 0, 1));
        int clamped;
        float reach;
        const float l1 = -c->rest[r->shin[s]].translation.y, l2 = -c->rest[r->foot[s]].translation.y;
        const pp_vec3 knee = pp_gen_two_bone(hip, target, l1, l2, pole, &clamped, &reach);
        const pp_vec3 thigh_dir = pp_v3_sub(knee, hip);
        const pp_vec3 ankle = pp_v3_add(knee, pp_v3_scale(pp_v3_normalize(pp_v3_sub(target, knee)), l2));
        /* hinge axis: normal of the leg plane, oriented like the pelvis' X */
        pp_vec3 hinge = pp_v3_cross(pp_v3_sub(ankle, hip), pole);
        hinge = pp_v3_len(hinge) > 1e-5f ? pp_v3_normalize(hinge) : pp_quat_rotate(q_pelvis, pp_v3(1, 0, 0));
        if (pp_v3_dot(hinge, pp_quat_rotate(q_pelvis, pp_v3(1, 0, 0))) < 0.0f) hinge = pp_v3_scale(hinge, -1.0f);
        const pp_quat q_thigh = pp_gen_bone_rotation(thigh_dir, hinge);
        const pp_quat q_shin = pp_gen_bone_rotation(pp_v3_sub(ankle, knee), hinge);
        const pp_quat q_foot = qypr(p->foot_yaw[s], p->foot_pitch[s], 0.0f);
        out[r->thigh[s]].rotation = pp_quat_normalize(pp_quat_mul(qinv(q_pelvis), q_thigh));
        out[r->shin[s]].rotation = pp_quat_normalize(pp_quat_mul(qinv(q_thigh), q_shin));
        out[r->foot[s]].rotation = pp_quat_normalize(pp_quat_mul(qinv(q_shin), q_foot));
        out[r->toe[s]].rotation = qx(-p->toe_bend[s]);
        if (rep) {
            rep->clamped[s] = clamped;
            rep->reach[s] = reach;
        }
    }
}

/* The standing pose every standing clip starts from. */
static body_pose stand_pose(void) {
    body_pose p;
    memset(&p, 0, sizeof p);
    p.pelvis_y = 0.445f;
    p.head_world = 1.0f;
    for (int s = 0; s < 2; ++s) {
        const float side = s == 0 ? 1.0f : -1.0f;
        p.arm_out[s] = 0.10f;
        p.elbow[s] = 0.20f;
        p.arm_swing[s] = 0.0f;
        p.foot_x[s] = 0.075f * side;
        p.foot_y[s] = PP_PUPPET_ANKLE_Y;
        p.foot_z[s] = 0.01f;
    }
    return p;
}

/* ---- sole clearance ----------------------------------------------------------------- */

/* Lowest point of the flat-soled shoe below the ankle for a foot pitched by pitch. */
static float sole_drop(float pitch) {
    float lo = 0.0f;
    for (int i = 0; i < 64; ++i) {
        float ph = 2.0f * PP_PI * (float)i / 64.0f;
        float z = 0.04f + 0.085f * cosf(ph);
        float y = (0.038f - PP_PUPPET_ANKLE_Y) + 0.040f * sinf(ph);
        if (y < PP_PUPPET_SOLE_Y - PP_PUPPET_ANKLE_Y) y = PP_PUPPET_SOLE_Y - PP_PUPPET_ANKLE_Y;
        float yr = y * cosf(pitch) - z * sinf(pitch);
        if (yr < lo) lo = yr;
    }
    return lo; /* negative: metres below the ankle */
}

/* ---- locomotion cycles -------------------------------------------------------------- */

typedef struct gait {
    const char *name;
    uint32_t frames;       /* cycle length N; N + 1 keys */
    uint32_t stance;       /* a foot is planted on keys 0..stance of its own phase */
    float speed;           /* m/s */
    float pelvis_y, bob;   /* bob > 0: highest at mid-stance (walk); < 0 lowest (run) */
    float sway, yaw, roll;
    float lean;            /* total forward lean of pelvis + spine + chest */
    float pelvis_share;    /* part of the lean taken by the pelvis */
    float width;           /* foot x */
    float z_offset;        /* stance centre relative to the hip */
    float lift;            /* swing height of the ankle */
    float swing_pitch;     /* toe-off / toe-up amplitude */
    float arm_swing, arm_out, elbow0, elbow1;
    float head_pitch;
} gait;

float pp_gen_hermite(float p0, float m0, float p1, float m1, float u) {
    float u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
}

/* Foot target for a foot whose own phase is frame f in [0, N). */
static void foot_on_cycle(const gait *g, float f, float *y, float *z, float *pitch) {
    const float fps = (float)PP_GEN_FPS;
    const float N = (float)g->frames, S = (float)g->stance;
    const float stance_len = g->speed * S / fps;
    const float z_land = 0.5f * stance_len + g->z_offset;
    if (f <= S) {
        *z = z_land - g->speed * f / fps;
        *y = PP_PUPPET_ANKLE_Y;
        *pitch = 0.0f;
        return;
    }
    const float u = (f - S) / (N - S);
    const float t_swing = (N - S) / fps;
    *z = pp_gen_hermite(z_land - stance_len, -g->speed * t_swing, z_land, -g->speed * t_swing, u);
    *pitch = g->swing_pitch * sinf(PP_PI * u) * (1.0f - 1.6f * u);
    float lift = g->lift * sinf(PP_PI * powf(u, 0.8f));
    /* the ankle must be high enough for the pitched sole to clear the ground */
    float clearance = PP_PUPPET_SOLE_Y + 0.008f * sinf(PP_PI * u);
    float y_min = clearance - sole_drop(*pitch);
    *y = PP_PUPPET_ANKLE_Y + lift;
    if (*y < y_min) *y = y_min;
}

static pp_result make_gait(pp_gen_character *c, const rig *r, const gait *g, pp_diag *diag) {
    const uint32_t N = g->frames;
    pp_gen_clip *clip = pp_gen_add_clip(c, g->name, N + 1, 1, diag);
    if (!clip) return diag ? diag->code : PP_ERR_LIMIT;
    clip->locomotion = 1;
    clip->design_speed = g->speed;
    clip->contact_count = 2;
    for (int s = 0; s < 2; ++s) {
        float start = s == 0 ? 0.0f : 0.5f;
        float end = start + (float)g->stance / (float)N;
        if (end >= 1.0f) end -= 1.0f;
        clip->contacts[s].joint = (uint32_t)r->foot[s];
        clip->contacts[s].start = start;
        clip->contacts[s].end = end;
    }
    const float mid = 0.5f * (float)g->stance / (float)N; /* left mid-stance phase */
    for (uint32_t k = 0; k <= N; ++k) {
        const uint32_t i = k % N; /* the last key repeats the first exactly */
        const float ph = (float)i / (float)N;
        const float w = 2.0f * PP_PI * ph;
        body_pose p = stand_pose();
        p.pelvis_y = g->pelvis_y + g->bob * cosf(2.0f * (w - 2.0f * PP_PI * mid));
        p.pelvis_x = g->sway * cosf(w - 2.0f * PP_PI * mid);
        p.pelvis_z = 0.0f;
        p.pelvis_yaw = -g->yaw * cosf(w);
        p.pelvis_roll = g->roll * cosf(w - 2.0f * PP_PI * mid);
        p.pelvis_pitch = g->lean * g->pelvis_share;
        p.spine_pitch = g->lean * (1.0f - g->pelvis_share) * 0.5f;
        p.chest_pitch = g->lean * (1.0f - g->pelvis_share) * 0.5f;
        p.spine_yaw = 0.5f * g->yaw * cosf(w);
        p.chest_yaw = 0.65f * g->yaw * cosf(w);
        p.spine_roll = -0.6f * p.pelvis_roll;
        p.chest_roll = -0.3f * p.pelvis_roll;
        p.head_world = 1.0f;
        p.head_pitch = g->head_pitch;
        for (int s = 0; s < 2; ++s) {
            const float side = s == 0 ? 1.0f : -1.0f;
            const float swing = side * cosf(w); /* +1: this arm back (its leg forward) */
            p.arm_swing[s] = g->arm_swing * swing - 0.6f * g->lean;
            p.arm_out[s] = g->arm_out;
            p.elbow[s] = g->elbow0 + g->elbow1 * 0.5f * (1.0f - swing);
            p.shoulder_raise[s] = 0.02f + 1.5f * g->bob * cosf(2.0f * (w - 2.0f * PP_PI * mid));
            float f = fmodf((float)i - (s == 0 ? 0.0f : 0.5f * (float)N) + (float)N, (float)N);
            float y, z, pitch;
            foot_on_cycle(g, f, &y, &z, &pitch);
            p.foot_x[s] = g->width * side;
            p.foot_y[s] = y;
            p.foot_z[s] = z;
            p.foot_pitch[s] = pitch;
            p.toe_bend[s] = pitch > 0.0f ? 0.8f * pitch : 0.0f;
        }
        ik_report rep;
        build_pose(c, r, &p, clip->frames + (size_t)k * c->joint_count, &rep);
        for (int s = 0; s < 2; ++s) {
            float f = fmodf((float)i - (s == 0 ? 0.0f : 0.5f * (float)N) + (float)N, (float)N);
            if (rep.clamped[s] && f <= (float)g->stance)
                return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0,
                                   "%s: key %u: stance foot %s out of reach (%.3f of the leg): lower the pelvis or shorten the stride",
                                   g->name, k, s == 0 ? "left" : "right", (double)rep.reach[s]);
        }
    }
    return PP_OK;
}

/* ---- standing clips ----------------------------------------------------------------- */

static pp_result make_idle(pp_gen_character *c, const rig *r, const char *name, uint32_t N, int crouched,
                           pp_diag *diag) {
    pp_gen_clip *clip = pp_gen_add_clip(c, name, N + 1, 1, diag);
    if (!clip) return diag ? diag->code : PP_ERR_LIMIT;
    clip->locomotion = 1;
    clip->design_speed = 0.0f;
    clip->contact_count = 2;
    for (int s = 0; s < 2; ++s) {
        clip->contacts[s].joint = (uint32_t)r->foot[s];
        clip->contacts[s].start = 0.0f;
        clip->contacts[s].end = 1.0f;
    }
    for (uint32_t k = 0; k <= N; ++k) {
        const float w = 2.0f * PP_PI * (float)(k % N) / (float)N;
        body_pose p = stand_pose();
        const float breath = sinf(2.0f * w);   /* two breaths per loop */
        const float shift = sinf(w);           /* one weight shift left-right-left */
        if (!crouched) {
            p.pelvis_x = 0.016f * shift;
            p.pelvis_y = 0.445f - 0.004f * shift * shift;
            p.pelvis_roll = -0.03f * shift;
            p.pelvis_yaw = 0.02f * sinf(w + 0.7f);
            p.spine_roll = 0.025f * shift;
            p.chest_roll = 0.012f * shift;
            p.spine_pitch = 0.02f - 0.015f * breath;
            p.chest_pitch = -0.02f * breath;
            p.neck_pitch = 0.01f * breath;
            p.head_yaw = 0.06f * sinf(w + 1.2f);
            p.head_pitch = 0.03f * sinf(2.0f * w + 0.5f);
            for (int s = 0; s < 2; ++s) {
                p.shoulder_raise[s] = 0.03f * breath;
                p.arm_swing[s] = 0.03f * sinf(w + (s ? 2.0f : 0.0f)) - 0.02f;
                p.arm_out[s] = 0.10f + 0.02f * breath;
                p.elbow[s] = 0.22f + 0.04f * sinf(w + (s ? 1.0f : 2.5f));
            }
        } else {
            p.pelvis_x = 0.008f * shift;
            p.pelvis_y = 0.27f + 0.004f * breath;
            p.pelvis_z = -0.01f;
            p.pelvis_pitch = 0.40f;
            p.pelvis_roll = -0.02f * shift;
            p.spine_pitch = 0.18f - 0.02f * breath;
            p.chest_pitch = 0.08f - 0.02f * breath;
            p.neck_pitch = -0.12f;
            p.head_world = 1.0f;
            p.head_pitch = -0.05f;
            p.head_yaw = 0.08f * sinf(w + 0.4f);
            for (int s = 0; s < 2; ++s) {
                const float side = s == 0 ? 1.0f : -1.0f;
                p.shoulder_raise[s] = 0.02f * breath;
                p.arm_swing[s] = -0.75f + 0.03f * sinf(w + (s ? 1.5f : 0.0f));
                p.arm_out[s] = 0.22f;
                p.elbow[s] = 0.55f + 0.05f * breath;
                /* the feet stay where the standing idle plants them: a height blend
                 * between the two idles must not slide them */
                (void)side;
            }
        }
        ik_report rep;
        build_pose(c, r, &p, clip->frames + (size_t)k * c->joint_count, &rep);
        if (rep.clamped[0] || rep.clamped[1])
            return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "%s: key %u: planted foot out of reach", name, k);
    }
    return PP_OK;
}

static pp_result make_mid_jump(pp_gen_character *c, const rig *r, pp_diag *diag) {
    const uint32_t N = 24;
    pp_gen_clip *clip = pp_gen_add_clip(c, "mid_jump", N + 1, 1, diag);
    if (!clip) return diag ? diag->code : PP_ERR_LIMIT;
    for (uint32_t k = 0; k <= N; ++k) {
        const float w = 2.0f * PP_PI * (float)(k % N) / (float)N;
        body_pose p = stand_pose();
        p.pelvis_y = 0.50f + 0.005f * sinf(w);
        p.pelvis_pitch = 0.10f + 0.03f * sinf(w);
        p.spine_pitch = -0.06f - 0.03f * sinf(w);
        p.chest_pitch = -0.08f;
        p.head_world = 1.0f;
        p.head_pitch = -0.15f + 0.03f * sinf(w + 0.5f);
        for (int s = 0; s < 2; ++s) {
            const float side = s == 0 ? 1.0f : -1.0f;
            const float osc = sinf(w + (s ? PP_PI : 0.0f));
            p.shoulder_raise[s] = 0.20f;
            p.arm_out[s] = 2.35f + 0.12f * sinf(w + (s ? 0.6f : 0.0f));
            p.arm_swing[s] = -0.35f + 0.10f * osc;
            p.elbow[s] = 0.35f + 0.10f * sinf(w + 1.0f);
            p.wrist[s] = 0.1f;
            p.foot_x[s] = 0.08f * side;
            p.foot_y[s] = 0.26f + 0.02f * osc;
            p.foot_z[s] = (s == 0 ? 0.06f : -0.02f) + 0.025f * osc;
            p.foot_pitch[s] = 0.45f + 0.08f * osc;
            p.toe_bend[s] = -0.2f;
        }
        build_pose(c, r, &p, clip->frames + (size_t)k * c->joint_count, NULL);
    }
    return PP_OK;
}

/* ---- get_up: key poses, interpolated smoothly, kept out of the ground ------------------ */

typedef struct key_pose { float time; body_pose pose; } key_pose;

/* Catmull-Rom through the keys (non-uniform times), zero velocity at the ends. */
static void sample_keys(const key_pose *keys, uint32_t n, float t, body_pose *out) {
    uint32_t i = 0;
    while (i + 2 < n && t > keys[i + 1].time) ++i;
    const key_pose *k0 = &keys[i > 0 ? i - 1 : 0], *k1 = &keys[i], *k2 = &keys[i + 1], *k3 = &keys[i + 2 < n ? i + 2 : n - 1];
    const float dt = k2->time - k1->time;
    const float u = pp_clampf((t - k1->time) / dt, 0.0f, 1.0f);
    const float *p0 = &k0->pose.pelvis_x, *p1 = &k1->pose.pelvis_x, *p2 = &k2->pose.pelvis_x, *p3 = &k3->pose.pelvis_x;
    float *o = &out->pelvis_x;
    for (size_t j = 0; j < POSE_FLOATS; ++j) {
        float m1 = (i == 0) ? 0.0f : (p2[j] - p0[j]) / (k2->time - k0->time) * dt;
        float m2 = (i + 2 >= n) ? 0.0f : (p3[j] - p1[j]) / (k3->time - k1->time) * dt;
        o[j] = pp_gen_hermite(p1[j], m1 * 0.8f, p2[j], m2 * 0.8f, u);
    }
}

static pp_result make_get_up(pp_gen_character *c, const rig *r, pp_diag *diag) {
    const uint32_t K = 61; /* 2.0 s */
    pp_gen_clip *clip = pp_gen_add_clip(c, "get_up", K, 0, diag);
    if (!clip) return diag ? diag->code : PP_ERR_LIMIT;
    key_pose keys[8];
    uint32_t n = 0;
    const body_pose stand = stand_pose();
    body_pose lying = stand;
    lying.pelvis_y = 0.095f;
    lying.pelvis_z = -0.22f;
    lying.pelvis_pitch = -0.5f * PP_PI;
    lying.neck_pitch = 0.18f;
    lying.head_world = 0.0f;
    lying.head_pitch = 0.05f;
    lying.head_yaw = 0.15f;
    for (int s = 0; s < 2; ++s) {
        const float side = s == 0 ? 1.0f : -1.0f;
        lying.arm_swing[s] = 0.30f;
        lying.arm_out[s] = 0.30f;
        lying.elbow[s] = 0.15f;
        lying.foot_x[s] = 0.09f * side;
        lying.foot_y[s] = 0.055f;
        lying.foot_z[s] = -0.22f + 0.04f + 0.345f;
        lying.foot_pitch[s] = -0.5f * PP_PI + 0.15f;
        lying.foot_yaw[s] = 0.2f * side;
    }
    keys[n++] = (key_pose){0.0f, lying};
    body_pose stir = lying;
    stir.head_yaw = 0.0f;
    stir.neck_pitch = 0.30f;
    for (int s = 0; s < 2; ++s) stir.foot_z[s] -= 0.03f;
    keys[n++] = (key_pose){0.25f, stir};
    /* curl up: knees drawn in, arms reaching forward, chest coming off the ground */
    body_pose curl = lying;
    curl.pelvis_y = 0.11f;
    curl.pelvis_pitch = -1.05f;
    curl.spine_pitch = 0.35f;
    curl.chest_pitch = 0.30f;
    curl.neck_pitch = 0.25f;
    curl.head_world = 0.3f;
    curl.head_pitch = 0.2f;
    curl.head_yaw = 0.0f;
    for (int s = 0; s < 2; ++s) {
        curl.arm_swing[s] = -1.1f;
        curl.arm_out[s] = 0.25f;
        curl.elbow[s] = 0.3f;
        curl.foot_z[s] = -0.02f;
        curl.foot_y[s] = 0.07f;
        curl.foot_pitch[s] = -0.25f;
        curl.foot_yaw[s] = 0.0f;
    }
    keys[n++] = (key_pose){0.65f, curl};
    /* sitting, rocking forward over the feet: the weight shifts onto the feet */
    body_pose sit = curl;
    sit.pelvis_y = 0.17f;
    sit.pelvis_z = -0.14f;
    sit.pelvis_pitch = -0.35f;
    sit.spine_pitch = 0.45f;
    sit.chest_pitch = 0.35f;
    sit.neck_pitch = -0.1f;
    sit.head_world = 0.8f;
    sit.head_pitch = 0.15f;
    for (int s = 0; s < 2; ++s) {
        sit.arm_swing[s] = -1.35f;
        sit.elbow[s] = 0.25f;
        sit.foot_x[s] = stand.foot_x[s];
        sit.foot_y[s] = PP_PUPPET_ANKLE_Y;
        sit.foot_z[s] = stand.foot_z[s];
        sit.foot_pitch[s] = 0.0f;
    }
    keys[n++] = (key_pose){0.95f, sit};
    /* deep crouch over the feet, arms forward for balance */
    body_pose crouch = sit;
    crouch.pelvis_y = 0.25f;
    crouch.pelvis_z = -0.03f;
    crouch.pelvis_pitch = 0.55f;
    crouch.spine_pitch = 0.25f;
    crouch.chest_pitch = 0.12f;
    crouch.neck_pitch = -0.2f;
    crouch.head_world = 1.0f;
    crouch.head_pitch = 0.1f;
    for (int s = 0; s < 2; ++s) {
        crouch.arm_swing[s] = -1.0f;
        crouch.elbow[s] = 0.35f;
    }
    keys[n++] = (key_pose){1.25f, crouch};
    /* rising: a little overshoot, then settle into the standing pose */
    body_pose rise = stand;
    rise.pelvis_y = 0.40f;
    rise.pelvis_z = -0.01f;
    rise.pelvis_pitch = 0.20f;
    rise.spine_pitch = 0.08f;
    rise.head_pitch = 0.02f;
    for (int s = 0; s < 2; ++s) {
        rise.arm_swing[s] = -0.35f;
        rise.elbow[s] = 0.3f;
    }
    keys[n++] = (key_pose){1.55f, rise};
    body_pose settle = stand;
    settle.pelvis_y = 0.447f;
    settle.spine_pitch = -0.03f;
    for (int s = 0; s < 2; ++s) settle.arm_swing[s] = 0.06f;
    keys[n++] = (key_pose){1.80f, settle};
    keys[n++] = (key_pose){2.0f, stand};

    pp_mat4 model[PP_GEN_MAX_JOINTS];
    for (uint32_t k = 0; k < K; ++k) {
        body_pose p;
        sample_keys(keys, n, (float)k / (float)PP_GEN_FPS, &p);
        pp_transform *frame = clip->frames + (size_t)k * c->joint_count;
        /* keep the body out of the ground: raise the pelvis (the feet stay on their
         * targets through the IK) until the lowest vertex is at the floor */
        for (int iter = 0; iter < 4; ++iter) {
            build_pose(c, r, &p, frame, NULL);
            pp_gen_fk(c, frame, model);
            float lo = pp_gen_mesh_min_y(c, model);
            if (lo >= 0.0f) break;
            p.pelvis_y += -lo + 0.0005f;
        }
        build_pose(c, r, &p, frame, NULL);
    }
    return PP_OK;
}

/* ---- the puppet ----------------------------------------------------------------------- */

pp_result pp_gen_puppet_create(pp_gen_character **out, pp_diag *diag) {
    *out = NULL;
    pp_gen_character *c;
    pp_result res = pp_gen_create_empty("puppet", &c, diag);
    if (res != PP_OK) return res;
    res = pp_gen_puppet_body(c, diag);
    rig r;
    if (res == PP_OK && !find_rig(c, &r)) res = pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "puppet rig incomplete");
    if (res == PP_OK) res = make_idle(c, &r, "idle", 60, 0, diag);
    if (res == PP_OK) {
        const gait walk = {"walk", 24, 14, 0.70f, 0.403f, 0.008f, 0.012f, 0.10f, 0.045f, 0.07f, 0.5f, 0.075f,
                           0.012f, 0.045f, 0.55f, 0.32f, 0.10f, 0.22f, 0.30f, 0.0f};
        res = make_gait(c, &r, &walk, diag);
    }
    if (res == PP_OK) {
        const gait run = {"run", 18, 6, 1.50f, 0.385f, -0.016f, 0.006f, 0.13f, 0.03f, 0.20f, 0.45f, 0.06f,
                          0.03f, 0.11f, 0.45f, 0.65f, 0.12f, 1.25f, 0.25f, 0.05f};
        res = make_gait(c, &r, &run, diag);
    }
    if (res == PP_OK) res = make_idle(c, &r, "idle_crouched", 72, 1, diag);
    if (res == PP_OK) {
        const gait crouch = {"walk_crouched", 36, 22, 0.30f, 0.30f, 0.005f, 0.010f, 0.08f, 0.03f, 0.55f, 0.6f, 0.085f,
                             0.01f, 0.04f, 0.35f, 0.22f, 0.20f, 0.55f, 0.20f, 0.05f};
        res = make_gait(c, &r, &crouch, diag);
    }
    if (res == PP_OK) res = make_get_up(c, &r, diag);
    if (res == PP_OK) res = make_mid_jump(c, &r, diag);
    if (res == PP_OK) {
        snprintf(c->extras_json, sizeof c->extras_json,
                 "{\"puppetphone\":{\"kind\":\"character\",\"height\":1.0,\"up\":\"+Y\",\"forward\":\"+Z\","
                 "\"left\":\"+X\",\"left_foot\":\"foot_l\",\"right_foot\":\"foot_r\",\"left_hand\":\"hand_l\","
                 "\"right_hand\":\"hand_r\",\"root\":\"root\"}}");
        res = pp_gen_validate(c, diag);
    }
    if (res != PP_OK) {
        pp_gen_destroy(c);
        return res;
    }
    *out = c;
    return PP_OK;
}
