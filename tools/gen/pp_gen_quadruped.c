/* pp_gen_quadruped.c: the fox-like quadruped: rig, skinned body, pose parameters with
 * leg IK (two bones to the hock/wrist, the paw bone set by an angle), and its gaits. */
#include "pp_gen_quadruped.h"
#include "pp_gen_motion.h"
#include "pp_gen_shape.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- proportions ------------------------------------------------------------------ */

#define TOP_Y 0.468f       /* hips and shoulders in the bind pose (legs straight down) */
#define PELVIS_Y (TOP_Y + 0.022f)
#define PELVIS_Z (-0.15f)
#define HOCK_MIN_Y 0.08f   /* promise: hocks and wrists never come lower */

enum { LEG_FL, LEG_FR, LEG_HL, LEG_HR, LEGS };
#define IS_FRONT(i) ((i) < 2)
#define SIDE(i) (((i) & 1) ? -1.0f : 1.0f)

static const char *const k_leg_joint[LEGS][4] = {
    {"front_upper_arm_l", "front_forearm_l", "front_wrist_l", "front_paw_l"},
    {"front_upper_arm_r", "front_forearm_r", "front_wrist_r", "front_paw_r"},
    {"hind_thigh_l", "hind_shin_l", "hind_hock_l", "hind_paw_l"},
    {"hind_thigh_r", "hind_shin_r", "hind_hock_r", "hind_paw_r"},
};
/* bone lengths top->knee, knee->hock, hock->paw; front and hind reach the same height */
static const float k_len[2][3] = {{0.175f, 0.175f, 0.10f}, {0.17f, 0.17f, 0.11f}};
static const float k_leg_x[2] = {0.07f, 0.065f};
static const float k_top_z[2] = {0.16f, -0.18f}; /* shoulder, hip (bind, model space) */

typedef struct quad_rig {
    int32_t root, pelvis, spine, chest, neck, head, tail[3];
    int32_t leg[LEGS][4];
} quad_rig;

static const float *leg_len(int i) { return k_len[IS_FRONT(i) ? 0 : 1]; }

/* ---- rotations --------------------------------------------------------------------- */

static pp_quat qinv(pp_quat q) { return pp_quat_conjugate(q); }
static pp_quat mat_rotation(const pp_mat4 *m) {
    return pp_gen_quat_from_axes(pp_v3(m->m[0], m->m[1], m->m[2]), pp_v3(m->m[4], m->m[5], m->m[6]),
                                 pp_v3(m->m[8], m->m[9], m->m[10]));
}

/* ---- pose parameters ---------------------------------------------------------------
 * Pitch > 0 tips a joint's +Z down (nose down for the body, tail up for the tail). */
typedef struct quad_pose {
    float pelvis_y, pelvis_z, pelvis_pitch, pelvis_roll, pelvis_yaw;
    float spine_pitch, spine_yaw, chest_pitch, chest_yaw, chest_roll;
    float neck_pitch, neck_yaw;
    float head_pitch, head_yaw, head_roll; /* world: the head is stabilised */
    float tail_pitch[3], tail_yaw[3];
    float paw_x[LEGS], paw_y[LEGS], paw_z[LEGS]; /* paw joint targets, model space */
    float meta[LEGS]; /* hock->paw bone from vertical; > 0 the paw is ahead of the hock */
    float fold[LEGS]; /* 0: the paw flat (world); 1: turned with its bone */
} quad_pose;

typedef struct quad_ik {
    int clamped[LEGS];
    float reach[LEGS];
    float hock_y[LEGS];
} quad_ik;

static void build_pose(const pp_gen_character *c, const quad_rig *r, const quad_pose *p, pp_transform *out,
                       quad_ik *rep) {
    memcpy(out, c->rest, c->joint_count * sizeof(pp_transform));
    const pp_quat q_pelvis = pp_gen_quat_ypr(p->pelvis_yaw, p->pelvis_pitch, p->pelvis_roll);
    const pp_quat q_spine = pp_gen_quat_ypr(p->spine_yaw, p->spine_pitch, 0.0f);
    const pp_quat q_chest = pp_gen_quat_ypr(p->chest_yaw, p->chest_pitch, p->chest_roll);
    const pp_quat q_neck = pp_gen_quat_ypr(p->neck_yaw, p->neck_pitch, 0.0f);
    out[r->pelvis].translation = pp_v3(0.0f, p->pelvis_y, PELVIS_Z + p->pelvis_z);
    out[r->pelvis].rotation = q_pelvis;
    out[r->spine].rotation = q_spine;
    out[r->chest].rotation = q_chest;
    out[r->neck].rotation = q_neck;
    const pp_quat neck_world = pp_quat_mul(q_pelvis, pp_quat_mul(q_spine, pp_quat_mul(q_chest, q_neck)));
    out[r->head].rotation = pp_quat_normalize(pp_quat_mul(qinv(neck_world), pp_gen_quat_ypr(p->head_yaw, p->head_pitch, p->head_roll)));
    for (int k = 0; k < 3; ++k) out[r->tail[k]].rotation = pp_gen_quat_ypr(p->tail_yaw[k], p->tail_pitch[k], 0.0f);
    pp_mat4 model[PP_GEN_MAX_JOINTS];
    pp_gen_fk(c, out, model);
    for (int i = 0; i < LEGS; ++i) {
        const float *len = leg_len(i);
        const int32_t *j = r->leg[i];
        const int32_t parent = IS_FRONT(i) ? r->chest : r->pelvis;
        const pp_quat q_parent = mat_rotation(&model[parent]);
        const pp_vec3 top = pp_mat4_translation(&model[j[0]]);
        const pp_vec3 paw = pp_v3(p->paw_x[i], p->paw_y[i], p->paw_z[i]);
        const pp_vec3 hock = pp_v3_add(paw, pp_v3(0.0f, len[2] * cosf(p->meta[i]), -len[2] * sinf(p->meta[i])));
        /* knees point forward, elbows backward */
        const pp_vec3 pole = pp_quat_rotate(q_parent, pp_v3(0.0f, 0.0f, IS_FRONT(i) ? -1.0f : 1.0f));
        int clamped;
        float reach;
        const pp_vec3 knee = pp_gen_two_bone(top, hock, len[0], len[1], pole, &clamped, &reach);
        const pp_vec3 hock2 = pp_v3_add(knee, pp_v3_scale(pp_v3_normalize(pp_v3_sub(hock, knee)), len[1]));
        const pp_vec3 hinge = pp_quat_rotate(q_parent, pp_v3(1, 0, 0));
        const pp_quat q0 = pp_gen_bone_rotation(pp_v3_sub(knee, top), hinge);
        const pp_quat q1 = pp_gen_bone_rotation(pp_v3_sub(hock2, knee), hinge);
        const pp_quat q2 = pp_gen_bone_rotation(pp_v3_sub(paw, hock2), hinge);
        const pp_quat q_paw = pp_quat_nlerp(pp_quat_identity(), q2, pp_clampf(p->fold[i], 0.0f, 1.0f));
        out[j[0]].rotation = pp_quat_normalize(pp_quat_mul(qinv(q_parent), q0));
        out[j[1]].rotation = pp_quat_normalize(pp_quat_mul(qinv(q0), q1));
        out[j[2]].rotation = pp_quat_normalize(pp_quat_mul(qinv(q1), q2));
        out[j[3]].rotation = pp_quat_normalize(pp_quat_mul(qinv(q2), q_paw));
        if (rep) {
            rep->clamped[i] = clamped;
            rep->reach[i] = reach;
            rep->hock_y[i] = hock2.y;
        }
    }
}

/* Standing: hips and shoulders at 0.40 m, paws under them, head up, tail low. */
static quad_pose stand_pose(void) {
    quad_pose p;
    memset(&p, 0, sizeof p);
    p.pelvis_y = 0.422f;
    p.neck_pitch = -0.30f;
    p.tail_pitch[0] = -0.55f;
    p.tail_pitch[1] = 0.15f;
    p.tail_pitch[2] = 0.20f;
    for (int i = 0; i < LEGS; ++i) {
        const int f = IS_FRONT(i) ? 0 : 1;
        p.paw_x[i] = SIDE(i) * k_leg_x[f];
        p.paw_y[i] = PP_QUAD_PAW_Y;
        p.paw_z[i] = k_top_z[f] + (f == 0 ? 0.0f : 0.02f);
        p.meta[i] = f == 0 ? 0.10f : 0.28f;
    }
    return p;
}

/* ---- paw clearance: the pad under a turned paw ------------------------------------------ */

/* Lowest point of the paw's pad (in the paw's frame, see the body below) below the paw
 * joint when the paw has world rotation q. */
static float pad_drop(pp_quat q) {
    float lo = 0.0f;
    for (int a = 0; a <= 8; ++a) {
        const float phi = PP_PI * (float)a / 8.0f;
        for (int b = 0; b < 16; ++b) {
            const float th = 2.0f * PP_PI * (float)b / 16.0f;
            pp_vec3 v = pp_v3(0.024f * sinf(phi) * cosf(th), 0.002f + 0.021f * sinf(phi) * sinf(th),
                              0.018f - 0.036f * cosf(phi));
            if (v.y < PP_QUAD_SOLE_Y - PP_QUAD_PAW_Y) v.y = PP_QUAD_SOLE_Y - PP_QUAD_PAW_Y;
            const float y = pp_quat_rotate(q, v).y;
            if (y < lo) lo = y;
        }
    }
    return lo;
}

/* ---- gaits ---------------------------------------------------------------------------- */

typedef struct quad_gait {
    const char *name;
    uint32_t frames;          /* cycle length N; N + 1 keys */
    uint32_t stance;          /* a paw is planted on keys 0..stance of its own phase */
    uint32_t offset[LEGS];    /* key of each paw's touchdown */
    float speed;              /* m/s */
    float height;             /* pelvis y */
    float bob, bob_phase;     /* pelvis_y += bob cos(2 pi (bobs ph - bob_phase)) */
    uint32_t bobs;
    float rock, rock_phase;   /* whole-body pitch oscillation (nose down > 0) */
    float flex, flex_phase;   /* spine flexion: > 0 arched (gathered) */
    float lean;
    float centre[2];          /* stance centre z relative to the bind shoulder / hip */
    float lift[2];            /* swing height of the paw */
    float meta_down[2], meta_off[2]; /* paw bone angle at touchdown and at lift-off */
    float fold_amp[2];        /* extra flexion mid-swing */
    float head_pitch, head_bob, tail_lift, tail_wag;
} quad_gait;

/* Paw target for leg i at its own phase f in [0, N). */
static void paw_on_cycle(const quad_gait *g, int i, float f, float *y, float *z, float *meta, float *fold) {
    const int k = IS_FRONT(i) ? 0 : 1;
    const float fps = (float)PP_GEN_FPS, N = (float)g->frames, S = (float)g->stance;
    const float stance_len = g->speed * S / fps;
    const float z_land = k_top_z[k] + g->centre[k] + 0.5f * stance_len;
    if (f <= S) {
        const float s = f / S;
        *z = z_land - g->speed * f / fps;
        *y = PP_QUAD_PAW_Y;
        *meta = g->meta_down[k] + (g->meta_off[k] - g->meta_down[k]) * s;
        *fold = 0.0f;
        return;
    }
    const float u = (f - S) / (N - S);
    const float t_swing = (N - S) / fps;
    *z = pp_gen_hermite(z_land - stance_len, -g->speed * t_swing, z_land, -g->speed * t_swing, u);
    *y = PP_QUAD_PAW_Y + g->lift[k] * sinf(PP_PI * powf(u, 0.85f));
    const float bend = sinf(PP_PI * u);
    *meta = g->meta_off[k] + (g->meta_down[k] - g->meta_off[k]) * pp_gen_smoothstep(0.0f, 1.0f, u) +
            (k == 0 ? -1.0f : 1.0f) * g->fold_amp[k] * bend;
    *fold = bend;
}

static float own_phase(const quad_gait *g, int i, uint32_t key) {
    const uint32_t N = g->frames;
    return (float)((key % N + N - g->offset[i] % N) % N);
}

/* Builds one key: the pose, then lifts swing paws whose pad would touch the ground. */
static pp_result pose_key(pp_gen_character *c, const quad_rig *r, quad_pose *p, const int *planted, const char *clip,
                          uint32_t key, pp_transform *frame, pp_diag *diag) {
    quad_ik rep;
    pp_mat4 model[PP_GEN_MAX_JOINTS];
    for (int iter = 0;; ++iter) {
        build_pose(c, r, p, frame, &rep);
        pp_gen_fk(c, frame, model);
        if (iter == 4) break; /* the frame holds the pose the checks below see */
        int raised = 0;
        for (int i = 0; i < LEGS; ++i) {
            if (planted[i]) continue;
            const float need = PP_QUAD_SOLE_Y + 0.004f - pad_drop(mat_rotation(&model[r->leg[i][3]]));
            if (p->paw_y[i] < need) {
                p->paw_y[i] = need;
                raised = 1;
            }
        }
        if (!raised) break;
    }
    for (int i = 0; i < LEGS; ++i) {
        if (rep.clamped[i] && planted[i])
            return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0,
                               "%s: key %u: planted paw %s out of reach (%.3f of the leg): lower the body or shorten the stride",
                               clip, key, k_leg_joint[i][3], (double)rep.reach[i]);
        if (rep.hock_y[i] < HOCK_MIN_Y)
            return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "%s: key %u: %s %.3f m high, below %.2f m", clip, key,
                               k_leg_joint[i][2], (double)rep.hock_y[i], (double)HOCK_MIN_Y);
        const pp_vec3 paw = pp_mat4_translation(&model[r->leg[i][3]]);
        if (planted[i] && pp_v3_len(pp_v3_sub(paw, pp_v3(p->paw_x[i], p->paw_y[i], p->paw_z[i]))) > 1e-5f)
            return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "%s: key %u: %s misses its target", clip, key,
                               k_leg_joint[i][3]);
    }
    return PP_OK;
}

static pp_result make_gait(pp_gen_character *c, const quad_rig *r, const quad_gait *g, pp_diag *diag) {
    const uint32_t N = g->frames;
    pp_gen_clip *clip = pp_gen_add_clip(c, g->name, N + 1, 1, diag);
    if (!clip) return diag ? diag->code : PP_ERR_LIMIT;
    clip->locomotion = 1;
    clip->design_speed = g->speed;
    clip->contact_count = LEGS;
    for (int i = 0; i < LEGS; ++i) {
        float start = (float)(g->offset[i] % N) / (float)N;
        float end = (float)((g->offset[i] + g->stance) % N) / (float)N;
        if (end == 0.0f) end = 1.0f; /* a stance ending on the loop point ends at 1, not 0 */
        clip->contacts[i].joint = (uint32_t)r->leg[i][3];
        clip->contacts[i].start = start;
        clip->contacts[i].end = end;
    }
    for (uint32_t k = 0; k <= N; ++k) {
        const uint32_t key = k % N; /* the last key repeats the first exactly */
        const float ph = (float)key / (float)N;
        const float w = 2.0f * PP_PI * ph;
        quad_pose p = stand_pose();
        const float flex = g->flex * cosf(w - 2.0f * PP_PI * g->flex_phase);
        const float rock = g->rock * cosf(w - 2.0f * PP_PI * g->rock_phase);
        p.pelvis_y = g->height + g->bob * cosf((float)g->bobs * w - 2.0f * PP_PI * g->bob_phase);
        p.pelvis_pitch = g->lean + rock - flex;
        p.spine_pitch = flex;
        p.chest_pitch = 0.5f * flex;
        p.head_pitch = g->head_pitch + g->head_bob * cosf((float)g->bobs * w - 2.0f * PP_PI * g->bob_phase);
        p.neck_pitch = -0.30f - 0.5f * (g->lean + rock);
        p.tail_pitch[0] += g->tail_lift;
        for (int t = 0; t < 3; ++t) p.tail_yaw[t] = g->tail_wag * sinf(w - 0.9f * (float)t);
        int planted[LEGS];
        for (int i = 0; i < LEGS; ++i) {
            const float f = own_phase(g, i, key);
            planted[i] = f <= (float)g->stance;
            paw_on_cycle(g, i, f, &p.paw_y[i], &p.paw_z[i], &p.meta[i], &p.fold[i]);
        }
        pp_result res = pose_key(c, r, &p, planted, g->name, k, clip->frames + (size_t)k * c->joint_count, diag);
        if (res != PP_OK) return res;
    }
    return PP_OK;
}

static pp_result make_idle(pp_gen_character *c, const quad_rig *r, pp_diag *diag) {
    const uint32_t N = 60;
    pp_gen_clip *clip = pp_gen_add_clip(c, "idle", N + 1, 1, diag);
    if (!clip) return diag ? diag->code : PP_ERR_LIMIT;
    clip->locomotion = 1;
    clip->design_speed = 0.0f;
    clip->contact_count = LEGS;
    for (int i = 0; i < LEGS; ++i) {
        clip->contacts[i].joint = (uint32_t)r->leg[i][3];
        clip->contacts[i].start = 0.0f;
        clip->contacts[i].end = 1.0f;
    }
    const int planted[LEGS] = {1, 1, 1, 1};
    for (uint32_t k = 0; k <= N; ++k) {
        const float w = 2.0f * PP_PI * (float)(k % N) / (float)N;
        const float breath = sinf(3.0f * w);
        quad_pose p = stand_pose();
        p.pelvis_y += 0.003f * breath;
        p.pelvis_pitch = 0.01f * sinf(w);
        p.spine_pitch = -0.012f * breath;
        p.chest_pitch = 0.012f * breath;
        p.head_yaw = 0.30f * sinf(w);
        p.head_pitch = 0.06f * sinf(2.0f * w + 0.6f);
        p.neck_yaw = 0.10f * sinf(w);
        for (int t = 0; t < 3; ++t) p.tail_yaw[t] = 0.22f * sinf(2.0f * w - 0.8f * (float)t);
        p.tail_pitch[0] += 0.05f * sinf(w);
        pp_result res = pose_key(c, r, &p, planted, "idle", k, clip->frames + (size_t)k * c->joint_count, diag);
        if (res != PP_OK) return res;
    }
    return PP_OK;
}

/* ---- the body ----------------------------------------------------------------------------- */

enum part_kind { PART_BODY, PART_HEAD, PART_EAR, PART_TAIL, PART_LEG, PART_PAW, PART_BLACK, PART_WHITE };
typedef struct part_paint { int kind; int leg; } part_paint;

#define COL_FUR 0xd8692au
#define COL_CREAM 0xf4ede0u
#define COL_DARK 0x2a1d17u
static const uint32_t k_leg_col[LEGS] = {0x2f6fd6u, 0xd9412bu, 0x2aa79cu, 0xb8329au};

static uint32_t darker(uint32_t c) {
    uint32_t r = (c >> 16) & 255u, g = (c >> 8) & 255u, b = c & 255u;
    return ((r * 3u / 5u) << 16) | ((g * 3u / 5u) << 8) | (b * 3u / 5u);
}

static void paint(pp_vec3 p, pp_vec3 n, void *user, uint8_t rgba[4]) {
    const part_paint *pt = (const part_paint *)user;
    uint32_t col = COL_FUR;
    switch (pt->kind) {
    case PART_BODY:
        if (n.y < -0.55f || (p.z > 0.12f && n.z > 0.3f && p.y < 0.50f)) col = COL_CREAM; /* belly and bib */
        break;
    case PART_HEAD:
        if (n.y < -0.35f) col = COL_CREAM; /* jaw and cheeks */
        break;
    case PART_EAR: col = p.y > 0.695f ? COL_DARK : COL_FUR; break;
    case PART_TAIL: col = p.z < -0.555f ? COL_CREAM : COL_FUR; break;
    case PART_LEG: col = p.y < (IS_FRONT(pt->leg) ? 0.29f : 0.30f) ? k_leg_col[pt->leg] : COL_FUR; break;
    case PART_PAW: col = darker(k_leg_col[pt->leg]); break;
    case PART_BLACK: col = 0x141414u; break;
    default: col = 0xffffffu; break;
    }
    pp_gen_rgb(rgba, col);
}

static void add_ellipsoid(pp_gen_shape *sh, pp_vec3 centre, pp_vec3 u, pp_vec3 a, float ru, float ra, float rb,
                          uint16_t joint, uint32_t rings, uint32_t segs, float floor_y, part_paint *pt) {
    pp_gen_ellipsoid e = {0};
    e.centre = centre;
    e.u = pp_v3_normalize(u);
    e.a = pp_v3_normalize(pp_v3_sub(a, pp_v3_scale(e.u, pp_v3_dot(a, e.u))));
    e.b = pp_v3_cross(e.u, e.a); /* a x b = u */
    e.ru = ru;
    e.ra = ra;
    e.rb = rb;
    e.rings = rings;
    e.segments = segs;
    e.joint0 = joint;
    e.floor_y = floor_y;
    e.color = paint;
    e.user = pt;
    pp_gen_shape_ellipsoid(sh, &e);
}

static pp_result build_body(pp_gen_character *c, quad_rig *r, pp_diag *diag) {
    r->root = pp_gen_add_joint(c, "root", -1, pp_v3(0, 0, 0));
    r->pelvis = pp_gen_add_joint(c, "pelvis", r->root, pp_v3(0, PELVIS_Y, PELVIS_Z));
    r->spine = pp_gen_add_joint(c, "spine", r->pelvis, pp_v3(0, 0.01f, 0.13f));
    r->chest = pp_gen_add_joint(c, "chest", r->spine, pp_v3(0, 0.0f, 0.14f));
    r->neck = pp_gen_add_joint(c, "neck", r->chest, pp_v3(0, 0.03f, 0.08f));
    r->head = pp_gen_add_joint(c, "head", r->neck, pp_v3(0, 0.08f, 0.06f));
    r->tail[0] = pp_gen_add_joint(c, "tail_1", r->pelvis, pp_v3(0, 0.02f, -0.08f));
    r->tail[1] = pp_gen_add_joint(c, "tail_2", r->tail[0], pp_v3(0, 0.0f, -0.13f));
    r->tail[2] = pp_gen_add_joint(c, "tail_3", r->tail[1], pp_v3(0, 0.0f, -0.13f));
    const float chest_y = PELVIS_Y + 0.01f;
    for (int i = 0; i < LEGS; ++i) {
        const int f = IS_FRONT(i) ? 0 : 1;
        const float *len = leg_len(i);
        const int32_t parent = f == 0 ? r->chest : r->pelvis;
        const pp_vec3 off = f == 0 ? pp_v3(SIDE(i) * k_leg_x[0], TOP_Y - chest_y, k_top_z[0] - (PELVIS_Z + 0.27f))
                                   : pp_v3(SIDE(i) * k_leg_x[1], TOP_Y - PELVIS_Y, k_top_z[1] - PELVIS_Z);
        r->leg[i][0] = pp_gen_add_joint(c, k_leg_joint[i][0], parent, off);
        r->leg[i][1] = pp_gen_add_joint(c, k_leg_joint[i][1], r->leg[i][0], pp_v3(0, -len[0], 0));
        r->leg[i][2] = pp_gen_add_joint(c, k_leg_joint[i][2], r->leg[i][1], pp_v3(0, -len[1], 0));
        r->leg[i][3] = pp_gen_add_joint(c, k_leg_joint[i][3], r->leg[i][2], pp_v3(0, -len[2], 0));
    }
    if (r->leg[LEGS - 1][3] < 0 || r->head < 0)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "quadruped: too many joints");

    pp_gen_shape sh;
    pp_gen_shape_init(&sh);
    part_paint body_p = {PART_BODY, 0}, head_p = {PART_HEAD, 0}, ear_p = {PART_EAR, 0}, tail_p = {PART_TAIL, 0},
               black_p = {PART_BLACK, 0}, white_p = {PART_WHITE, 0};
    part_paint leg_p[LEGS], paw_p[LEGS];
    for (int i = 0; i < LEGS; ++i) {
        leg_p[i] = (part_paint){PART_LEG, i};
        paw_p[i] = (part_paint){PART_PAW, i};
    }
    /* torso: rump to chest along +Z, deeper than wide */
    {
        const pp_vec3 pts[5] = {pp_v3(0, 0.475f, -0.25f), pp_v3(0, 0.485f, PELVIS_Z), pp_v3(0, 0.49f, -0.02f),
                                pp_v3(0, 0.49f, 0.12f), pp_v3(0, 0.50f, 0.20f)};
        const float radii[5] = {0.074f, 0.086f, 0.078f, 0.090f, 0.068f};
        const uint16_t joints[4] = {(uint16_t)r->pelvis, (uint16_t)r->pelvis, (uint16_t)r->spine, (uint16_t)r->chest};
        pp_gen_chain ch = {pts, radii, joints, 5, 1.22f, 0.05f, pp_v3(1, 0, 0), 28, 0.014f, paint, &body_p};
        pp_gen_shape_capsule_chain(&sh, &ch);
    }
    /* neck and head */
    const pp_vec3 neck = pp_gen_joint_bind_position(c, r->neck), head = pp_gen_joint_bind_position(c, r->head);
    {
        const pp_vec3 pts[3] = {pp_v3(0, 0.49f, 0.14f), neck, head};
        const float radii[3] = {0.062f, 0.05f, 0.042f};
        const uint16_t joints[2] = {(uint16_t)r->chest, (uint16_t)r->neck};
        pp_gen_chain ch = {pts, radii, joints, 3, 1.1f, 0.03f, pp_v3(1, 0, 0), 20, 0.012f, paint, &body_p};
        pp_gen_shape_capsule_chain(&sh, &ch);
    }
    const uint16_t hj = (uint16_t)r->head;
    add_ellipsoid(&sh, pp_v3_add(head, pp_v3(0, 0.005f, 0)), pp_v3(0, 1, 0), pp_v3(0, 0, 1), 0.060f, 0.070f, 0.066f, hj,
                  18, 24, -INFINITY, &head_p);
    add_ellipsoid(&sh, pp_v3_add(head, pp_v3(0, -0.022f, 0.085f)), pp_v3(0, 0, 1), pp_v3(1, 0, 0), 0.058f, 0.030f,
                  0.026f, hj, 14, 18, -INFINITY, &head_p);
    add_ellipsoid(&sh, pp_v3_add(head, pp_v3(0, -0.014f, 0.140f)), pp_v3(0, 0, 1), pp_v3(1, 0, 0), 0.010f, 0.012f,
                  0.010f, hj, 8, 10, -INFINITY, &black_p);
    for (int s = 0; s < 2; ++s) {
        const float x = s == 0 ? 1.0f : -1.0f;
        add_ellipsoid(&sh, pp_v3_add(head, pp_v3(0.034f * x, 0.020f, 0.052f)), pp_v3(0, 1, 0), pp_v3(0, 0, 1), 0.012f,
                      0.008f, 0.011f, hj, 8, 10, -INFINITY, &white_p);
        add_ellipsoid(&sh, pp_v3_add(head, pp_v3(0.036f * x, 0.020f, 0.058f)), pp_v3(0, 1, 0), pp_v3(0, 0, 1), 0.008f,
                      0.005f, 0.007f, hj, 8, 10, -INFINITY, &black_p);
        add_ellipsoid(&sh, pp_v3_add(head, pp_v3(0.036f * x, 0.075f, -0.008f)), pp_v3(0.35f * x, 1, 0), pp_v3(0, 0, 1),
                      0.048f, 0.012f, 0.028f, hj, 12, 14, -INFINITY, &ear_p);
    }
    /* the bushy tail */
    {
        const pp_vec3 pts[4] = {pp_v3(0, 0.50f, -0.25f), pp_gen_joint_bind_position(c, r->tail[1]),
                                pp_gen_joint_bind_position(c, r->tail[2]), pp_v3(0, 0.50f, -0.60f)};
        const float radii[4] = {0.024f, 0.046f, 0.050f, 0.022f};
        const uint16_t joints[3] = {(uint16_t)r->tail[0], (uint16_t)r->tail[1], (uint16_t)r->tail[2]};
        pp_gen_chain ch = {pts, radii, joints, 4, 1.0f, 0.04f, pp_v3(1, 0, 0), 18, 0.014f, paint, &tail_p};
        pp_gen_shape_capsule_chain(&sh, &ch);
    }
    /* legs: hip/shoulder -> knee/elbow -> hock/wrist -> just above the paw; pads */
    for (int i = 0; i < LEGS; ++i) {
        const int f = IS_FRONT(i) ? 0 : 1;
        pp_vec3 pts[4];
        for (int k = 0; k < 4; ++k) pts[k] = pp_gen_joint_bind_position(c, r->leg[i][k]);
        pts[0] = pp_v3_add(pts[0], pp_v3(0, 0.04f, 0));
        pts[3] = pp_v3_add(pts[3], pp_v3(0, 0.008f, 0));
        const float radii[2][4] = {{0.054f, 0.031f, 0.020f, 0.017f}, {0.066f, 0.035f, 0.021f, 0.017f}};
        const uint16_t joints[3] = {(uint16_t)r->leg[i][0], (uint16_t)r->leg[i][1], (uint16_t)r->leg[i][2]};
        pp_gen_chain ch = {pts, radii[f], joints, 4, 1.15f, 0.025f, pp_v3(1, 0, 0), 16, 0.012f, paint, &leg_p[i]};
        pp_gen_shape_capsule_chain(&sh, &ch);
        const pp_vec3 paw = pp_gen_joint_bind_position(c, r->leg[i][3]);
        /* the pad, as pad_drop describes it: centre (0, 0.002, 0.018) from the paw joint */
        add_ellipsoid(&sh, pp_v3_add(paw, pp_v3(0, 0.002f, 0.018f)), pp_v3(0, 0, 1), pp_v3(1, 0, 0), 0.036f, 0.024f,
                      0.021f, (uint16_t)r->leg[i][3], 12, 16, paw.y - PP_QUAD_PAW_Y + PP_QUAD_SOLE_Y, &paw_p[i]);
    }
    return pp_gen_shape_finish(&sh, c, diag);
}

/* ---- the quadruped -------------------------------------------------------------------------- */

pp_result pp_gen_quadruped_create(pp_gen_character **out, pp_diag *diag) {
    *out = NULL;
    pp_gen_character *c;
    pp_result res = pp_gen_create_empty("quadruped", &c, diag);
    if (res != PP_OK) return res;
    quad_rig r;
    res = build_body(c, &r, diag);
    if (res == PP_OK) res = make_idle(c, &r, diag);
    /* offsets: touchdown keys of FL, FR, HL, HR; arrays of two: front, hind */
    static const quad_gait walk = { /* lateral sequence LH LF RH RF, three paws down */
        .name = "walk", .frames = 24, .stance = 18, .offset = {6, 18, 0, 12}, .speed = 0.55f,
        .height = 0.412f, .bob = 0.006f, .bob_phase = 0.10f, .bobs = 2, .rock = 0.015f, .rock_phase = 0.2f,
        .centre = {0.01f, 0.03f}, .lift = {0.05f, 0.055f}, .meta_down = {0.12f, 0.30f}, .meta_off = {-0.35f, -0.30f},
        .fold_amp = {0.9f, 0.6f}, .head_bob = 0.01f, .tail_lift = 0.10f, .tail_wag = 0.12f};
    static const quad_gait trot = { /* diagonal pairs LH+RF, RH+LF */
        .name = "trot", .frames = 16, .stance = 8, .offset = {8, 0, 0, 8}, .speed = 1.20f,
        .height = 0.405f, .bob = -0.008f, .bob_phase = 0.25f, .bobs = 2, .lean = 0.02f,
        .centre = {0.02f, 0.03f}, .lift = {0.07f, 0.07f}, .meta_down = {0.15f, 0.30f}, .meta_off = {-0.40f, -0.35f},
        .fold_amp = {1.3f, 0.8f}, .head_bob = 0.015f, .tail_lift = 0.25f, .tail_wag = 0.08f};
    static const quad_gait gallop = { /* rotary LH RH RF LF, then a gathered flight */
        .name = "gallop", .frames = 16, .stance = 5, .offset = {8, 6, 0, 2}, .speed = 2.40f,
        .height = 0.385f, .bob = 0.012f, .bob_phase = 0.20f, .bobs = 1, .rock = 0.06f, .rock_phase = 0.45f,
        .flex = 0.10f, .flex_phase = 0.95f, .lean = 0.03f,
        .centre = {0.04f, 0.02f}, .lift = {0.10f, 0.09f}, .meta_down = {0.20f, 0.30f}, .meta_off = {-0.45f, -0.40f},
        .fold_amp = {1.5f, 0.9f}, .head_bob = 0.02f, .tail_lift = 0.40f};
    if (res == PP_OK) res = make_gait(c, &r, &walk, diag);
    if (res == PP_OK) res = make_gait(c, &r, &trot, diag);
    if (res == PP_OK) res = make_gait(c, &r, &gallop, diag);
    if (res == PP_OK) {
        snprintf(c->extras_json, sizeof c->extras_json,
                 "{\"puppetphone\":{\"kind\":\"character\",\"height\":0.6,\"up\":\"+Y\",\"forward\":\"+Z\","
                 "\"left\":\"+X\",\"root\":\"root\"}}");
        res = pp_gen_validate(c, diag);
    }
    if (res != PP_OK) {
        pp_gen_destroy(c);
        return res;
    }
    *out = c;
    return PP_OK;
}
