/* pp_ragdoll.c: capsule ragdoll on ODE (see pp_ragdoll.h for the contract).
 *
 * Frames. Every body is a capsule along its local +Z. Its frame relative to the joint it
 * moves (off_q, off_t) is fixed at build time, so joint -> body and body -> joint are one
 * rigid product each way; entering writes bodies from joints, reading writes joints from
 * bodies. ODE joints are created while the bodies sit at the build pose, because ODE
 * measures hinge angles and Euler motor angles from the relative pose at creation: the
 * limits are then angles from the build pose, whatever pose the ragdoll is entered from.
 *
 * ODE conventions used: joints are attached (child, parent), so hinge and Euler angles
 * are the child's rotation relative to the parent about the axis (right-hand rule).
 * Euler motor: axis 0 (twist, the child's bone) is anchored to the child, axis 2 (flex)
 * to the parent, axis 1 = flex x twist (abduction, limited below pi/2).
 */
#include "pp_ragdoll.h"
#include "pp_roles.h"

#include <ode/ode.h>

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <threads.h>

#define RD_MAX_CONTACTS 160
#define RD_CONTACTS_PER_PAIR 4
#define RD_DEG (PP_PI / 180.0f)
#define RD_SETTLE_TAU 0.15
#define RD_MASS_RATIO 8.0f     /* a body's mass within 1/8..8x of its parent body's */
#define RD_INERTIA_RATIO 15.0  /* principal moments >= 1/15 of the neighbours' largest */
#define RD_JOINT_DAMPING 10.0f /* 1/s: viscous joint damping, times the lighter body's inertia */

/* ---- ODE lifetime (reference counted) --------------------------------------------- */

static once_flag ode_once = ONCE_FLAG_INIT;
static mtx_t ode_mutex;
static unsigned ode_users;

static void ode_mutex_init(void) { mtx_init(&ode_mutex, mtx_plain); }

static bool ode_acquire(void) {
    call_once(&ode_once, ode_mutex_init);
    mtx_lock(&ode_mutex);
    bool ok = true;
    if (ode_users == 0) ok = dInitODE2(0) != 0;
    if (ok) {
        ++ode_users;
        ok = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
        if (!ok && --ode_users == 0) dCloseODE();
    }
    mtx_unlock(&ode_mutex);
    return ok;
}

static void ode_release(void) {
    call_once(&ode_once, ode_mutex_init);
    mtx_lock(&ode_mutex);
    if (ode_users > 0 && --ode_users == 0) dCloseODE();
    mtx_unlock(&ode_mutex);
}

/* ---- small rigid math -------------------------------------------------------------- */

typedef struct rigid { pp_quat q; pp_vec3 t; } rigid;

static rigid rigid_mul(rigid a, rigid b) {
    rigid r;
    r.q = pp_quat_normalize(pp_quat_mul(a.q, b.q));
    r.t = pp_v3_add(a.t, pp_quat_rotate(a.q, b.t));
    return r;
}

/* A joint's world frame with scale. Joint positions are exact: t goes through the full
 * affine chain (translation, rotation, scale of every ancestor, as pp_local_to_model
 * does), b is the world linear part (column-major 3x3, rotation * scale products). The
 * orientation q is the product of the rotations alone: it is the joint's true world
 * rotation whenever every ancestor's scale is uniform and positive (the case of rigs with
 * a 0.01 or 100 scaled root), and otherwise the documented approximation (pp_ragdoll.h,
 * "Scale"). Bodies hang off (q, t), which is rigid and in metres. */
typedef struct frame {
    pp_quat q;
    pp_vec3 t;
    float b[9];
    float s;                       /* uniform world scale, when similar */
    bool similar;                  /* b == s * R(q): positions by quaternion (bitwise the rigid chain at s = 1) */
} frame;

static pp_vec3 m3_apply(const float *m, pp_vec3 v) {
    return pp_v3(m[0] * v.x + m[3] * v.y + m[6] * v.z, m[1] * v.x + m[4] * v.y + m[7] * v.z,
                 m[2] * v.x + m[5] * v.y + m[8] * v.z);
}

/* The linear part of local (rotation * scale) applied after parent's. */
static frame frame_mul(const frame *parent, const pp_transform *local) {
    frame f;
    const pp_quat lq = pp_quat_normalize(local->rotation);
    f.q = pp_quat_normalize(pp_quat_mul(parent->q, lq));
    if (parent->similar) f.t = pp_v3_add(parent->t, pp_quat_rotate(parent->q, pp_v3_scale(local->translation, parent->s)));
    else f.t = pp_v3_add(parent->t, m3_apply(parent->b, local->translation));
    const pp_vec3 ls = local->scale;
    f.similar = parent->similar && ls.x > 0.0f && fabsf(ls.x - ls.y) <= 1e-5f * ls.x && fabsf(ls.x - ls.z) <= 1e-5f * ls.x;
    /* a unit scale off by float rounding (blended poses average scales) counts as 1, so
     * unscaled rigs run bitwise as the rigid chains did */
    const float lsx = fabsf(ls.x - 1.0f) <= 1e-5f ? 1.0f : ls.x;
    f.s = f.similar ? parent->s * lsx : 0.0f;
    const pp_vec3 axes[3] = {pp_v3(local->scale.x, 0, 0), pp_v3(0, local->scale.y, 0), pp_v3(0, 0, local->scale.z)};
    for (int k = 0; k < 3; ++k) {
        pp_vec3 c = m3_apply(parent->b, pp_quat_rotate(lq, axes[k]));
        f.b[3 * k] = c.x;
        f.b[3 * k + 1] = c.y;
        f.b[3 * k + 2] = c.z;
    }
    return f;
}

/* The frame of a character placement (or of a root's parent: the identity). */
static frame frame_of(const pp_transform *t_or_null) {
    static const float id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    frame f = {pp_quat_identity(), {0.0f, 0.0f, 0.0f}, {0}, 1.0f, true};
    memcpy(f.b, id, sizeof id);
    if (!t_or_null) return f;
    /* a placement is rotation + translation: its scale is ignored (as documented). The
     * rotation is normalised once, as the rigid chains always were (bitwise the same). */
    f.q = pp_quat_normalize(t_or_null->rotation);
    f.t = t_or_null->translation;
    for (int k = 0; k < 3; ++k) {
        pp_vec3 c = pp_quat_rotate(f.q, pp_v3(k == 0 ? 1.0f : 0.0f, k == 1 ? 1.0f : 0.0f, k == 2 ? 1.0f : 0.0f));
        f.b[3 * k] = c.x;
        f.b[3 * k + 1] = c.y;
        f.b[3 * k + 2] = c.z;
    }
    return f;
}

/* Solves b x = v (x in the frame's local units); false when b is singular. */
static bool m3_solve(const float *m, pp_vec3 v, pp_vec3 *out) {
    const pp_vec3 c0 = pp_v3(m[0], m[1], m[2]), c1 = pp_v3(m[3], m[4], m[5]), c2 = pp_v3(m[6], m[7], m[8]);
    const pp_vec3 x01 = pp_v3_cross(c0, c1), x12 = pp_v3_cross(c1, c2), x20 = pp_v3_cross(c2, c0);
    const float det = pp_v3_dot(c0, x12);
    const float l0 = pp_v3_len(c0), l1 = pp_v3_len(c1), l2 = pp_v3_len(c2);
    if (!(fabsf(det) > 1e-9f * l0 * l1 * l2) || !(fabsf(det) > 1e-30f)) return false;
    /* inverse rows are the cross products over det */
    *out = pp_v3(pp_v3_dot(x12, v) / det, pp_v3_dot(x20, v) / det, pp_v3_dot(x01, v) / det);
    return true;
}

/* true when b is a rotation times a positive uniform scale (within 1e-3 relative). */
static bool m3_similar(const float *m) {
    const pp_vec3 c0 = pp_v3(m[0], m[1], m[2]), c1 = pp_v3(m[3], m[4], m[5]), c2 = pp_v3(m[6], m[7], m[8]);
    const float l0 = pp_v3_len(c0), l1 = pp_v3_len(c1), l2 = pp_v3_len(c2);
    const float lmax = fmaxf(l0, fmaxf(l1, l2)), lmin = fminf(l0, fminf(l1, l2));
    if (!(lmin > 0.0f) || lmax > lmin * 1.001f) return false;
    const float tol = 1e-3f * lmax * lmax;
    if (fabsf(pp_v3_dot(c0, c1)) > tol || fabsf(pp_v3_dot(c1, c2)) > tol || fabsf(pp_v3_dot(c2, c0)) > tol) return false;
    return pp_v3_dot(c0, pp_v3_cross(c1, c2)) > 0.0f;
}

static rigid rigid_of_frame(const frame *f) {
    rigid r = {f->q, f->t};
    return r;
}

/* Shortest-arc rotation taking +Z to unit d. */
static pp_quat quat_from_z(pp_vec3 d) {
    float w = 1.0f + d.z;
    if (w < 1e-6f) { pp_quat q = {1.0f, 0.0f, 0.0f, 0.0f}; return q; } /* d = -Z: half turn about X */
    pp_quat q = {-d.y, d.x, 0.0f, w};                                       /* (z x d, 1 + z.d) */
    return pp_quat_normalize(q);
}

static float point_segment_distance(pp_vec3 p, pp_vec3 a, pp_vec3 b) {
    pp_vec3 ab = pp_v3_sub(b, a);
    float l2 = pp_v3_dot(ab, ab);
    float t = l2 > 0.0f ? pp_clampf(pp_v3_dot(pp_v3_sub(p, a), ab) / l2, 0.0f, 1.0f) : 0.0f;
    return pp_v3_len(pp_v3_sub(p, pp_v3_add(a, pp_v3_scale(ab, t))));
}

/* Sampled segment-segment distance (load time only; exact enough for an overlap test). */
static float segment_distance(pp_vec3 a0, pp_vec3 a1, pp_vec3 b0, pp_vec3 b1) {
    float best = INFINITY;
    for (int i = 0; i <= 16; ++i) {
        float t = (float)i / 16.0f;
        float da = point_segment_distance(pp_v3_lerp(a0, a1, t), b0, b1);
        float db = point_segment_distance(pp_v3_lerp(b0, b1, t), a0, a1);
        if (da < best) best = da;
        if (db < best) best = db;
    }
    return best;
}

static bool v3_finite(pp_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
static bool quat_finite(pp_quat q) { return isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w); }

static bool transform_ok(const pp_transform *t) {
    if (!quat_finite(t->rotation) || !v3_finite(t->translation) || !v3_finite(t->scale)) return false;
    return pp_quat_dot(t->rotation, t->rotation) > 1e-12f;
}

/* ---- limb classes (joint roles, pp_roles.h) --------------------------------------------- */

typedef enum limb {
    L_OTHER, L_TORSO, L_NECK, L_HEAD, L_CLAVICLE, L_UPPER_ARM, L_FOREARM, L_HAND,
    L_THIGH, L_SHIN, L_FOOT, L_TOE, L_FINGER, L_COUNT_
} limb;

typedef struct limb_info {
    float radius_frac;            /* of the skeleton size; 0 = a quarter of the bone */
    pp_ragdoll_joint_kind kind;
    float lo[3], hi[3];           /* degrees, [FLEX, ABDUCT, TWIST] */
} limb_info;

static const limb_info limb_table[L_COUNT_] = {
    [L_OTHER] = {0.0f, PP_RAGDOLL_JOINT_BALL, {-30, -30, -20}, {30, 30, 20}},
    [L_TORSO] = {0.07f, PP_RAGDOLL_JOINT_BALL, {-30, -20, -20}, {20, 20, 20}},
    [L_NECK] = {0.035f, PP_RAGDOLL_JOINT_BALL, {-40, -30, -40}, {40, 30, 40}},
    [L_HEAD] = {0.06f, PP_RAGDOLL_JOINT_BALL, {-30, -20, -30}, {30, 20, 30}},
    [L_CLAVICLE] = {0.025f, PP_RAGDOLL_JOINT_BALL, {-15, -15, -10}, {15, 15, 10}},
    [L_UPPER_ARM] = {0.028f, PP_RAGDOLL_JOINT_BALL, {-110, -80, -60}, {60, 80, 60}},
    [L_FOREARM] = {0.022f, PP_RAGDOLL_JOINT_HINGE, {-150, 0, 0}, {2, 0, 0}},
    [L_HAND] = {0.025f, PP_RAGDOLL_JOINT_BALL, {-60, -30, -20}, {60, 30, 20}},
    [L_THIGH] = {0.045f, PP_RAGDOLL_JOINT_BALL, {-110, -45, -35}, {25, 45, 35}},
    [L_SHIN] = {0.033f, PP_RAGDOLL_JOINT_HINGE, {-2, 0, 0}, {150, 0, 0}},
    [L_FOOT] = {0.025f, PP_RAGDOLL_JOINT_BALL, {-35, -20, -10}, {35, 20, 10}},
    [L_TOE] = {0.02f, PP_RAGDOLL_JOINT_BALL, {-30, -5, -5}, {30, 5, 5}},
    [L_FINGER] = {0.01f, PP_RAGDOLL_JOINT_BALL, {-60, -15, -10}, {60, 15, 10}},
};

/* The limb of a joint's role (pp_roles.h: the first roles are the limbs, same order). */
static limb limb_of(uint8_t role) { return role < (uint8_t)L_COUNT_ ? (limb)role : L_OTHER; }

/* ---- definition ------------------------------------------------------------------- */

typedef struct body_def {
    int32_t joint, parent_body;
    pp_ragdoll_joint_kind kind;
    float radius, length, mass, half_extent;
    float lo[3], hi[3];
    pp_quat off_q;                 /* capsule frame in the joint frame */
    pp_vec3 off_t;
    pp_quat build_q;               /* capsule frame at the build pose (model space) */
    pp_vec3 build_p;
    pp_vec3 anchor;                /* joint origin at the build pose */
    pp_vec3 twist_axis, flex_axis; /* model space at the build pose */
    uint32_t depth;
    bool leaf;                     /* no child joint: the bone length was guessed */
} body_def;

/* Capsule frames of a body moving joint frame m whose bone (joint -> capsule end, model
 * space, metres) is bone; radius must be set. */
static void shape_body(body_def *b, const frame *m, pp_vec3 bone, pp_vec3 forward, float density) {
    const float len = pp_v3_len(bone);
    const pp_vec3 dir = pp_v3_scale(bone, 1.0f / len);
    const float r = b->radius;
    b->length = len;
    b->half_extent = 0.5f * len + r;
    b->mass = density * (PP_PI * r * r * len + 4.0f / 3.0f * PP_PI * r * r * r);
    b->build_q = quat_from_z(dir);
    b->build_p = pp_v3_add(m->t, pp_v3_scale(bone, 0.5f));
    pp_quat inv = pp_quat_conjugate(m->q);
    b->off_q = pp_quat_normalize(pp_quat_mul(inv, b->build_q));
    b->off_t = pp_quat_rotate(inv, pp_v3_sub(b->build_p, m->t));
    b->anchor = m->t;
    b->twist_axis = dir;
    pp_vec3 flex = pp_v3_cross(forward, dir);
    if (pp_v3_len(flex) < 0.2f) flex = pp_v3_cross(pp_v3(0.0f, 1.0f, 0.0f), forward); /* bone along forward: lateral */
    flex = pp_v3_sub(flex, pp_v3_scale(dir, pp_v3_dot(flex, dir)));
    if (pp_v3_len(flex) < 1e-4f) flex = pp_v3_cross(dir, fabsf(dir.x) < 0.9f ? pp_v3(1, 0, 0) : pp_v3(0, 1, 0));
    b->flex_axis = pp_v3_normalize(flex);
}

/* true when body i's parent chain reaches body root (bounded: the chain is a tree). */
static bool in_tree(const body_def *bodies, uint32_t nb, int32_t i, int32_t root) {
    for (uint32_t k = 0; k <= nb && i >= 0; ++k) {
        if (i == root) return true;
        i = bodies[i].parent_body;
    }
    return false;
}

struct pp_ragdoll_def {
    pp_allocator allocator;
    uint32_t joint_count, body_count;
    int16_t *parents;              /* [joint_count] */
    int32_t *joint_body;           /* [joint_count] */
    pp_vec3 *build_scale;          /* [joint_count] local scales of the build pose */
    body_def bodies[PP_RAGDOLL_MAX_BODIES];
    uint64_t collide[PP_RAGDOLL_MAX_BODIES]; /* bit b set: self collision with body b */
    int32_t root_body;             /* the pelvis: the free body with the most descendants */
    int32_t chest_body;
    pp_vec3 forward_local[2];      /* character forward in the root / chest capsule frames */
    float total_mass;
    uint32_t nonuniform_count;     /* joints whose world scale at the build pose is not uniform */
};


pp_result pp_ragdoll_def_create(const pp_ragdoll_def_desc *desc, pp_ragdoll_def **out_def,
                                pp_diag *diag) {
    if (!desc || !out_def || !desc->skeleton)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll def: desc, skeleton and out_def are required");
    *out_def = NULL;
    const pp_skeleton *sk = desc->skeleton;
    pp_result rr = pp_skeleton_validate(sk, diag);
    if (rr != PP_OK) return rr;
    const uint32_t n = sk->joint_count;
    if (n == 0) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll def: the skeleton has no joints");
    if (desc->override_count && !desc->overrides)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll def: overrides is NULL with override_count %u", desc->override_count);
    const float density = desc->density == 0.0f ? 1000.0f : desc->density;
    const float min_len = desc->min_bone_length == 0.0f ? 0.06f : desc->min_bone_length;
    pp_vec3 forward = desc->forward;
    if (forward.x == 0.0f && forward.y == 0.0f && forward.z == 0.0f) forward = pp_v3(0.0f, 0.0f, 1.0f);
    if (!(isfinite(density) && density > 0.0f) || !(isfinite(min_len) && min_len > 0.0f) ||
        !(isfinite(desc->total_mass) && desc->total_mass >= 0.0f) || !v3_finite(forward))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "ragdoll def: density, min_bone_length must be finite and > 0, total_mass finite and >= 0, forward finite");
    forward = pp_v3_normalize(forward);
    const pp_transform *pose = desc->build_pose_or_null ? desc->build_pose_or_null : sk->rest;
    for (uint32_t j = 0; j < n; ++j) {
        if (!transform_ok(&pose[j]))
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll def: build pose of joint '%s' is not finite", sk->joint_names[j]);
        if (desc->radii_or_null && !isfinite(desc->radii_or_null[j]))
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll def: radius of joint '%s' is not finite", sk->joint_names[j]);
    }

    size_t off = pp_align_up(sizeof(pp_ragdoll_def), 64);
    const size_t off_parents = off;
    off = pp_align_up(off + n * sizeof(int16_t), 16);
    const size_t off_jb = off;
    off = pp_align_up(off + n * sizeof(int32_t), 16);
    const size_t off_scale = off;
    off = pp_align_up(off + n * sizeof(pp_vec3), 16);
    const size_t off_model = off;
    off = pp_align_up(off + n * sizeof(frame), 16);
    const size_t off_tmp = off;           /* per joint: override index (int32) */
    off += n * sizeof(int32_t);
    const size_t off_roles = off;         /* per joint: pp_joint_role */
    off += n;
    pp_allocator alloc = pp_allocator_resolve(&desc->allocator);
    unsigned char *mem = pp_alloc(&alloc, off, 64);
    if (!mem) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "ragdoll def: out of memory (%zu bytes)", off);
    memset(mem, 0, off);
    pp_ragdoll_def *def = (pp_ragdoll_def *)(void *)mem;
    def->allocator = alloc;
    def->joint_count = n;
    def->parents = (int16_t *)(void *)(mem + off_parents);
    def->joint_body = (int32_t *)(void *)(mem + off_jb);
    def->build_scale = (pp_vec3 *)(void *)(mem + off_scale);
    for (uint32_t j = 0; j < n; ++j) def->build_scale[j] = pose[j].scale;
    frame *model = (frame *)(void *)(mem + off_model);
    int32_t *ovr = (int32_t *)(void *)(mem + off_tmp);
    uint8_t *roles = mem + off_roles;
    if (desc->roles_or_null) memcpy(roles, desc->roles_or_null, n);
    else pp_roles_guess(sk, roles);   /* a pack without roles: from the names */
    memcpy(def->parents, sk->parents, n * sizeof(int16_t));

    pp_result res = PP_OK;
    for (uint32_t j = 0; j < n; ++j) ovr[j] = -1;
    for (uint32_t i = 0; i < desc->override_count; ++i) {
        const pp_ragdoll_joint_override *o = &desc->overrides[i];
        int32_t j = o->joint ? pp_skeleton_find_joint(sk, o->joint) : -1;
        if (j < 0) {
            res = pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0, "ragdoll def: override %u names joint '%s', which the skeleton does not have",
                              i, o->joint ? o->joint : "(null)");
            goto fail;
        }
        if ((unsigned)o->kind > (unsigned)PP_RAGDOLL_JOINT_NONE || !isfinite(o->radius)) {
            res = pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll def: override of '%s': bad kind or radius", o->joint);
            goto fail;
        }
        if (o->set_limits) {
            for (int a = 0; a < 3; ++a)
                if (!isfinite(o->lo[a]) || !isfinite(o->hi[a]) || o->lo[a] > o->hi[a] || o->lo[a] < -PP_PI || o->hi[a] > PP_PI ||
                    (a == PP_RAGDOLL_ABDUCT && (o->lo[a] <= -1.5f || o->hi[a] >= 1.5f))) {
                    res = pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                                      "ragdoll def: override of '%s': limits must be finite, lo <= hi, within [-pi, pi], abduction within (-1.5, 1.5)", o->joint);
                    goto fail;
                }
        }
        ovr[j] = (int32_t)i;
    }

    /* build pose in model space with every scale applied (true positions, metres), and
     * the skeleton's size */
    pp_vec3 lo = pp_v3(INFINITY, INFINITY, INFINITY), hi = pp_v3(-INFINITY, -INFINITY, -INFINITY);
    const frame identity = frame_of(NULL);
    def->nonuniform_count = 0;
    for (uint32_t j = 0; j < n; ++j) {
        model[j] = frame_mul(sk->parents[j] < 0 ? &identity : &model[sk->parents[j]], &pose[j]);
        if (!m3_similar(model[j].b)) ++def->nonuniform_count;
        pp_vec3 p = model[j].t;
        if (!v3_finite(p)) {
            res = pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "ragdoll def: joint '%s' is not finite in model space (scales too large?)", sk->joint_names[j]);
            goto fail;
        }
        lo = pp_v3(fminf(lo.x, p.x), fminf(lo.y, p.y), fminf(lo.z, p.z));
        hi = pp_v3(fmaxf(hi.x, p.x), fmaxf(hi.y, p.y), fmaxf(hi.z, p.z));
    }
    const float size = fmaxf(fmaxf(hi.x - lo.x, hi.y - lo.y), hi.z - lo.z);
    if (!(size > 4.0f * min_len)) {
        res = pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                          "ragdoll def: the skeleton spans %.3g m, too small for bodies (min_bone_length %.3g m): metres expected", size, min_len);
        goto fail;
    }

    uint32_t nb = 0;
    for (uint32_t j = 0; j < n; ++j) {
        def->joint_body[j] = -1;
        const int32_t parent = sk->parents[j];
        const pp_ragdoll_joint_override *o = ovr[j] >= 0 ? &desc->overrides[ovr[j]] : NULL;
        const char *name = sk->joint_names[j];
        float parent_len = parent >= 0 ? pp_v3_len(pp_v3_sub(model[j].t, model[parent].t)) : 0.0f;
        const limb lb = limb_of(roles[j]);
        bool body = true;
        /* motion roots: by role, or a root that is no body part lying on the floor (a rig
         * root such as Blender's "Bone" carrying the hierarchy and the IK controls) */
        if (parent < 0 && (roles[j] == PP_ROLE_MOTION_ROOT || (lb == L_OTHER && model[j].t.y - lo.y < 0.1f * size)))
            body = false;
        if (parent >= 0 && parent_len < min_len) body = false;
        if (lb == L_FINGER) body = false; /* too light to simulate stably */
        if (roles[j] == PP_ROLE_HELPER) body = false;
        /* a sibling at the same place (within a tenth of min_bone_length) already has a
         * body (three palms on one wrist) */
        for (uint32_t c = 0; body && parent >= 0 && c < j; ++c)
            if (sk->parents[c] == parent && def->joint_body[c] >= 0 && pp_v3_len(pp_v3_sub(model[c].t, model[j].t)) < 0.1f * min_len)
                body = false;
        if (o && o->kind == PP_RAGDOLL_JOINT_NONE) body = false;
        if (o && o->kind != PP_RAGDOLL_JOINT_NONE && o->kind != PP_RAGDOLL_JOINT_AUTO) body = true;
        if (!body) continue;
        if (nb >= PP_RAGDOLL_MAX_BODIES) {
            res = pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0,
                              "ragdoll def: more than %d bodies (at joint '%s'): raise min_bone_length or mark joints PP_RAGDOLL_JOINT_NONE",
                              PP_RAGDOLL_MAX_BODIES, name);
            goto fail;
        }
        /* the incoming bone direction (up for roots) and the primary child */
        pp_vec3 in_dir = pp_v3(0.0f, 1.0f, 0.0f);
        if (parent >= 0 && parent_len > 1e-6f) in_dir = pp_v3_scale(pp_v3_sub(model[j].t, model[parent].t), 1.0f / parent_len);
        int32_t child = -1;
        float best = -INFINITY;
        for (uint32_t c = j + 1; c < n; ++c) {
            if (sk->parents[c] != (int16_t)j || roles[c] == PP_ROLE_HELPER) continue;
            pp_vec3 d = pp_v3_sub(model[c].t, model[j].t);
            float len = pp_v3_len(d);
            if (len < min_len) continue;
            float al = pp_v3_dot(pp_v3_scale(d, 1.0f / len), in_dir);
            if (al > best) { best = al; child = (int32_t)c; }
        }
        pp_vec3 bone;
        if (child >= 0) bone = pp_v3_sub(model[child].t, model[j].t);
        else if (lb == L_FOOT) bone = pp_v3_scale(forward, fmaxf(0.3f * parent_len, min_len)); /* toeless foot points forward */
        else bone = pp_v3_scale(in_dir, fmaxf(0.5f * parent_len, min_len));
        const float len = pp_v3_len(bone);
        const limb_info *li = &limb_table[lb];

        body_def *b = &def->bodies[nb];
        b->joint = (int32_t)j;
        b->leaf = child < 0;
        float r = li->radius_frac > 0.0f ? li->radius_frac * size : pp_clampf(0.25f * len, 0.005f, 0.1f * size);
        if (desc->radii_or_null && desc->radii_or_null[j] > 0.0f) r = desc->radii_or_null[j];
        if (o && o->radius > 0.0f) r = o->radius;
        b->radius = r;
        if (!(r >= 1e-3f && r <= 10.0f)) {
            res = pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "ragdoll def: joint '%s': capsule radius %g m outside [0.001, 10]", name, (double)r);
            goto fail;
        }
        shape_body(b, &model[j], bone, forward, density);
        /* parent body: the nearest ancestor that has one */
        int32_t a = parent;
        while (a >= 0 && def->joint_body[a] < 0) a = sk->parents[a];
        b->parent_body = a >= 0 ? def->joint_body[a] : -1;
        b->depth = b->parent_body >= 0 ? def->bodies[b->parent_body].depth + 1u : 0u;
        pp_ragdoll_joint_kind kind = li->kind;
        if (o && o->kind != PP_RAGDOLL_JOINT_AUTO) kind = o->kind;
        b->kind = b->parent_body >= 0 ? kind : PP_RAGDOLL_JOINT_NONE;
        for (int k = 0; k < 3; ++k) {
            b->lo[k] = o && o->set_limits ? o->lo[k] : li->lo[k] * RD_DEG;
            b->hi[k] = o && o->set_limits ? o->hi[k] : li->hi[k] * RD_DEG;
        }
        def->joint_body[j] = (int32_t)nb;
        ++nb;
    }
    if (nb == 0) {
        res = pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0, "ragdoll def: no joint qualifies for a body (every bone shorter than %.3g m?)", min_len);
        goto fail;
    }
    def->body_count = nb;

    /* The root body: the free body (no ancestor body) with the most descendant bodies.
     * Other free bodies hang off a rig root (Blender IK rigs parent the feet to it): each
     * is joined, at its joint, to the nearest body of the root's tree; when that body is
     * a leaf whose guessed bone points at it (a shin with the foot elsewhere), the leaf's
     * capsule is stretched to reach it. */
    {
        uint32_t below[PP_RAGDOLL_MAX_BODIES] = {0};
        for (uint32_t i = nb; i-- > 0;)
            if (def->bodies[i].parent_body >= 0) below[def->bodies[i].parent_body] += below[i] + 1u;
        def->root_body = -1;
        for (uint32_t i = 0; i < nb; ++i)
            if (def->bodies[i].parent_body < 0 && (def->root_body < 0 || below[i] > below[def->root_body])) def->root_body = (int32_t)i;
        for (uint32_t i = 0; i < nb; ++i) {
            body_def *b = &def->bodies[i];
            if (b->parent_body >= 0 || (int32_t)i == def->root_body) continue;
            int32_t near = -1;
            float best = 0.25f * size;
            for (uint32_t k = 0; k < nb; ++k) {
                const body_def *c = &def->bodies[k];
                if (k == i || !in_tree(def->bodies, nb, (int32_t)k, def->root_body)) continue;
                float d = point_segment_distance(b->anchor, c->anchor, pp_v3_add(c->anchor, pp_v3_scale(c->twist_axis, c->length)));
                if (d < best) { best = d; near = (int32_t)k; }
            }
            if (near < 0) continue; /* far from everything: stays a free body */
            body_def *c = &def->bodies[near];
            pp_vec3 reach = pp_v3_sub(b->anchor, c->anchor);
            if (c->leaf && pp_v3_dot(reach, c->twist_axis) > c->length && pp_v3_dot(pp_v3_normalize(reach), c->twist_axis) > 0.7f) {
                const frame *cm = &model[c->joint];
                shape_body(c, cm, reach, forward, density);
                c->leaf = false;
            }
            const int32_t bj = b->joint;
            const pp_ragdoll_joint_override *o = ovr[bj] >= 0 ? &desc->overrides[ovr[bj]] : NULL;
            b->parent_body = near;
            b->kind = o && o->kind != PP_RAGDOLL_JOINT_AUTO ? o->kind : limb_table[limb_of(roles[bj])].kind;
        }
        for (uint32_t pass = 0; pass < nb; ++pass) /* depths after the re-parenting */
            for (uint32_t i = 0; i < nb; ++i)
                def->bodies[i].depth = def->bodies[i].parent_body >= 0 ? def->bodies[def->bodies[i].parent_body].depth + 1u : 0u;
    }

    /* Mass ratio sanity: a light link between heavy bodies (a thin neck capsule between a
     * chest and a head) makes the iterative solver ring; each body's mass is clamped to
     * within RD_MASS_RATIO of its parent body's, top-down (depth order). */
    {
        uint32_t max_depth = 0;
        for (uint32_t i = 0; i < nb; ++i) max_depth = def->bodies[i].depth > max_depth ? def->bodies[i].depth : max_depth;
        for (uint32_t d = 1; d <= max_depth; ++d)
            for (uint32_t i = 0; i < nb; ++i) {
                body_def *b = &def->bodies[i];
                if (b->depth != d || b->parent_body < 0) continue;
                const float pm = def->bodies[b->parent_body].mass;
                b->mass = pp_clampf(b->mass, pm / RD_MASS_RATIO, pm * RD_MASS_RATIO);
            }
    }
    float total = 0.0f;
    for (uint32_t i = 0; i < nb; ++i) total += def->bodies[i].mass;
    if (desc->total_mass > 0.0f) {
        float s = desc->total_mass / total;
        for (uint32_t i = 0; i < nb; ++i) def->bodies[i].mass *= s;
        total = desc->total_mass;
    }
    def->total_mass = total;

    /* self collision: more than two links apart and apart at the build pose */
    for (uint32_t i = 0; i < nb; ++i) {
        for (uint32_t k = i + 1; k < nb; ++k) {
            const body_def *bi = &def->bodies[i], *bk = &def->bodies[k];
            /* link distance through the lowest common ancestor */
            int32_t x = (int32_t)i, y = (int32_t)k;
            uint32_t hops = 0;
            while (x != y && hops <= 2) {
                if (x < 0 || y < 0) { hops = 99; break; }
                if (def->bodies[x].depth >= def->bodies[y].depth) x = def->bodies[x].parent_body;
                else y = def->bodies[y].parent_body;
                ++hops;
            }
            if (hops <= 2) continue;
            pp_vec3 ai = bi->anchor, ai1 = pp_v3_add(ai, pp_v3_scale(bi->twist_axis, bi->length));
            pp_vec3 ak = bk->anchor, ak1 = pp_v3_add(ak, pp_v3_scale(bk->twist_axis, bk->length));
            if (segment_distance(ai, ai1, ak, ak1) <= bi->radius + bk->radius) continue;
            def->collide[i] |= 1ull << k;
            def->collide[k] |= 1ull << i;
        }
    }

    /* torso bodies for facing: the root body and the deepest torso body named chest-like */
    def->chest_body = def->root_body;
    {
        int32_t best = -1;
        uint32_t best_depth = 0;
        for (uint32_t i = 0; i < nb; ++i) {
            if (limb_of(roles[def->bodies[i].joint]) != L_TORSO) continue;
            if (best < 0 || def->bodies[i].depth > best_depth) { best = (int32_t)i; best_depth = def->bodies[i].depth; }
        }
        if (best >= 0) def->chest_body = best;
    }
    def->forward_local[0] = pp_quat_rotate(pp_quat_conjugate(def->bodies[def->root_body].build_q), forward);
    def->forward_local[1] = pp_quat_rotate(pp_quat_conjugate(def->bodies[def->chest_body].build_q), forward);
    *out_def = def;
    return PP_OK;
fail:
    pp_free(&alloc, mem);
    return res;
}

void pp_ragdoll_def_destroy(pp_ragdoll_def *def) {
    if (!def) return;
    pp_allocator a = def->allocator;
    pp_free(&a, def);
}

uint32_t pp_ragdoll_def_body_count(const pp_ragdoll_def *def) { return def ? def->body_count : 0u; }
uint32_t pp_ragdoll_def_joint_count(const pp_ragdoll_def *def) { return def ? def->joint_count : 0u; }
float pp_ragdoll_def_total_mass(const pp_ragdoll_def *def) { return def ? def->total_mass : 0.0f; }
int32_t pp_ragdoll_def_root_body(const pp_ragdoll_def *def) { return def ? def->root_body : -1; }
int32_t pp_ragdoll_def_chest_body(const pp_ragdoll_def *def) { return def ? def->chest_body : -1; }
uint32_t pp_ragdoll_def_nonuniform_count(const pp_ragdoll_def *def) { return def ? def->nonuniform_count : 0u; }

int32_t pp_ragdoll_def_joint_body(const pp_ragdoll_def *def, uint32_t joint) {
    return def && joint < def->joint_count ? def->joint_body[joint] : -1;
}

bool pp_ragdoll_def_body(const pp_ragdoll_def *def, uint32_t body, pp_ragdoll_body_info *out) {
    if (!def || !out || body >= def->body_count) return false;
    const body_def *b = &def->bodies[body];
    out->joint = b->joint;
    out->parent_body = b->parent_body;
    out->kind = b->kind;
    out->radius = b->radius;
    out->length = b->length;
    out->mass = b->mass;
    for (int k = 0; k < 3; ++k) { out->lo[k] = b->lo[k]; out->hi[k] = b->hi[k]; }
    return true;
}

/* ---- instance --------------------------------------------------------------------- */

struct pp_ragdoll {
    pp_allocator allocator;
    const pp_ragdoll_def *def;
    dWorldID world;
    dSpaceID space;
    dJointGroupID contacts;
    dBodyID body[PP_RAGDOLL_MAX_BODIES];
    dGeomID geom[PP_RAGDOLL_MAX_BODIES];
    dJointID joint[PP_RAGDOLL_MAX_BODIES];
    dJointID motor[PP_RAGDOLL_MAX_BODIES];
    dGeomID ground;
    dGeomID *boxes;
    uint32_t box_count;
    dBodyID kin;
    dJointID grab;
    double h;
    uint32_t max_steps;
    float friction, settle_speed, settle_time, facing_threshold, ground_y;
    double accum, time;
    float still_time, max_speed, filtered_speed;
    bool entered, active, held;
    int32_t grabbed;
    pp_vec3 target_from, target_goal;
    unsigned long seed;
    uint32_t contact_count;
    float joint_fric[PP_RAGDOLL_MAX_BODIES];  /* N m: dry friction of body b's joint */
    float joint_visc[PP_RAGDOLL_MAX_BODIES];  /* N m s: viscous damping of body b's joint */
    pp_transform entry_world;      /* placement given at enter (identity when none) */
    pp_transform *entry_local;     /* [joint_count] */
    frame *scratch;                /* [2 * joint_count] */
};

static void near_callback(void *data, dGeomID g1, dGeomID g2) {
    pp_ragdoll *r = (pp_ragdoll *)data;
    uintptr_t a = (uintptr_t)dGeomGetData(g1), b = (uintptr_t)dGeomGetData(g2);
    if (a == 0 && b == 0) return;                        /* scene vs scene */
    if (a && b && !((r->def->collide[a - 1] >> (b - 1)) & 1u)) return;
    dContactGeom cg[RD_CONTACTS_PER_PAIR];
    int count = dCollide(g1, g2, RD_CONTACTS_PER_PAIR, cg, (int)sizeof(dContactGeom));
    for (int i = 0; i < count && r->contact_count < RD_MAX_CONTACTS; ++i) {
        dContact c;
        memset(&c, 0, sizeof c);
        c.surface.mode = dContactApprox1 | dContactSoftCFM | dContactSoftERP | dContactRolling;
        c.surface.mu = (a && b) ? 0.3 : (dReal)r->friction;
        c.surface.soft_cfm = 1e-5;
        c.surface.soft_erp = 0.3;
        c.surface.rho = 0.02;
        c.geom = cg[i];
        dJointID j = dJointCreateContact(r->world, r->contacts, &c);
        dJointAttach(j, dGeomGetBody(cg[i].g1), dGeomGetBody(cg[i].g2));
        ++r->contact_count;
    }
}

static void set_body(dBodyID b, pp_vec3 p, pp_quat q) {
    dBodySetPosition(b, p.x, p.y, p.z);
    dQuaternion dq = {q.w, q.x, q.y, q.z};
    dBodySetQuaternion(b, dq);
}

static pp_vec3 body_position(dBodyID b) {
    const dReal *p = dBodyGetPosition(b);
    return pp_v3((float)p[0], (float)p[1], (float)p[2]);
}

static pp_quat body_rotation(dBodyID b) {
    const dReal *q = dBodyGetQuaternion(b);
    pp_quat r = {(float)q[1], (float)q[2], (float)q[3], (float)q[0]};
    return pp_quat_normalize(r);
}

void pp_ragdoll_destroy(pp_ragdoll *r) {
    if (!r) return;
    if (r->contacts) dJointGroupDestroy(r->contacts);
    if (r->space) dSpaceDestroy(r->space);               /* destroys the geoms it holds */
    if (r->world) dWorldDestroy(r->world);               /* destroys bodies and joints */
    ode_release();
    pp_allocator a = r->allocator;
    pp_free(&a, r);
}

pp_result pp_ragdoll_create(const pp_ragdoll_desc *desc, pp_ragdoll **out, pp_diag *diag) {
    if (!desc || !out || !desc->def)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll: desc, desc->def and out are required");
    *out = NULL;
    const pp_ragdoll_def *def = desc->def;
    const double h = desc->timestep == 0.0f ? 1.0 / 120.0 : (double)desc->timestep;
    const uint32_t iterations = desc->iterations == 0 ? 40u : desc->iterations;
    const uint32_t max_steps = desc->max_steps_per_advance == 0 ? 30u : desc->max_steps_per_advance;
    const float g = desc->no_gravity ? 0.0f : (desc->gravity == 0.0f ? 9.81f : desc->gravity);
    const float friction = desc->friction == 0.0f ? 0.9f : desc->friction;
    const float jf = desc->joint_friction == 0.0f ? 2.0f : (desc->joint_friction < 0.0f ? 0.0f : desc->joint_friction);
    const float settle_speed = desc->settle_speed == 0.0f ? 0.1f : desc->settle_speed;
    const float settle_time = desc->settle_time == 0.0f ? 0.5f : desc->settle_time;
    const float facing = desc->facing_threshold == 0.0f ? 0.5f : desc->facing_threshold;
    if (!(isfinite(h) && h > 0.0 && h <= 0.1) || iterations > 10000u || !isfinite(g) || !isfinite(desc->ground_y) ||
        !(isfinite(friction) && friction >= 0.0f) || !isfinite(jf) || !(isfinite(settle_speed) && settle_speed > 0.0f) ||
        !(isfinite(settle_time) && settle_time >= 0.0f) || !(isfinite(facing) && facing > 0.0f && facing < 1.0f))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "ragdoll: bad desc value (timestep in (0, 0.1], finite gravity/ground_y, friction >= 0, settle_speed > 0, facing_threshold in (0, 1))");
    if (desc->box_count && !desc->boxes)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll: boxes is NULL with box_count %u", desc->box_count);
    for (uint32_t i = 0; i < desc->box_count; ++i) {
        const pp_aabb *b = &desc->boxes[i];
        if (!v3_finite(b->min) || !v3_finite(b->max) || b->min.x > b->max.x || b->min.y > b->max.y || b->min.z > b->max.z)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll: box %u is not finite or has min > max", i);
    }
    const uint32_t n = def->joint_count;
    size_t off = pp_align_up(sizeof(pp_ragdoll), 64);
    const size_t off_local = off;
    off = pp_align_up(off + n * sizeof(pp_transform), 16);
    const size_t off_scratch = off;
    off = pp_align_up(off + 2u * n * sizeof(frame), 16);
    const size_t off_boxes = off;
    off += desc->box_count * sizeof(dGeomID);
    pp_allocator alloc = pp_allocator_resolve(&desc->allocator);
    unsigned char *mem = pp_alloc(&alloc, off, 64);
    if (!mem) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "ragdoll: out of memory (%zu bytes)", off);
    memset(mem, 0, off);
    if (!ode_acquire()) {
        pp_free(&alloc, mem);
        return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "ragdoll: ODE initialisation failed");
    }
    pp_ragdoll *r = (pp_ragdoll *)(void *)mem;
    r->allocator = alloc;
    r->def = def;
    r->entry_local = (pp_transform *)(void *)(mem + off_local);
    r->scratch = (frame *)(void *)(mem + off_scratch);
    r->boxes = (dGeomID *)(void *)(mem + off_boxes);
    r->box_count = desc->box_count;
    r->h = h;
    r->max_steps = max_steps;
    r->friction = friction;
    r->settle_speed = settle_speed;
    r->settle_time = settle_time;
    r->facing_threshold = facing;
    r->ground_y = desc->ground_y;
    r->grabbed = -1;
    r->entry_world = pp_transform_identity();

    r->world = dWorldCreate();
    r->space = dSimpleSpaceCreate(0);
    r->contacts = dJointGroupCreate(0);
    if (!r->world || !r->space || !r->contacts) {
        pp_ragdoll_destroy(r);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "ragdoll: ODE world creation failed");
    }
    dWorldSetGravity(r->world, 0.0, -(dReal)g, 0.0);
    dWorldSetERP(r->world, 0.2);
    dWorldSetCFM(r->world, 1e-5);
    dWorldSetQuickStepNumIterations(r->world, (int)iterations);
    dWorldSetContactSurfaceLayer(r->world, 0.002);
    dWorldSetContactMaxCorrectingVel(r->world, 2.0);
    dWorldSetAutoDisableFlag(r->world, 0);

    /* bodies at the build pose, then the joints (ODE measures angles from here) */
    /* Inertia sanity: a short stubby body (a clavicle ball) between a chest and a long arm
     * has a moment of inertia hundreds of times smaller than its neighbours', which the
     * iterative solver cannot converge (it jitters forever). Each principal moment is
     * raised to at least 1/RD_INERTIA_RATIO of the largest principal moment of its parent
     * and child bodies. */
    dReal big[PP_RAGDOLL_MAX_BODIES], floor_i[PP_RAGDOLL_MAX_BODIES];
    for (uint32_t i = 0; i < def->body_count; ++i) {
        const body_def *b = &def->bodies[i];
        dMass m;
        dMassSetCapsuleTotal(&m, (dReal)b->mass, 3, (dReal)b->radius, (dReal)b->length);
        big[i] = fmax(m.I[0], fmax(m.I[5], m.I[10]));
        floor_i[i] = 0.0;
    }
    const double iratio = RD_INERTIA_RATIO;
    for (uint32_t i = 0; i < def->body_count; ++i) {
        const int32_t p = def->bodies[i].parent_body;
        if (p < 0) continue;
        floor_i[i] = fmax(floor_i[i], big[p] / iratio);
        floor_i[p] = fmax(floor_i[p], big[i] / iratio);
    }
    for (uint32_t i = 0; i < def->body_count; ++i) {
        const body_def *b = &def->bodies[i];
        dBodyID body = dBodyCreate(r->world);
        dMass m;
        dMassSetCapsuleTotal(&m, (dReal)b->mass, 3, (dReal)b->radius, (dReal)b->length);
        for (int k = 0; k < 3; ++k) m.I[5 * k] = fmax(m.I[5 * k], floor_i[i]);
        dBodySetMass(body, &m);
        set_body(body, b->build_p, b->build_q);
        dGeomID geom = dCreateCapsule(r->space, (dReal)b->radius, (dReal)b->length);
        dGeomSetBody(geom, body);
        dGeomSetData(geom, (void *)(uintptr_t)(i + 1u));
        r->body[i] = body;
        r->geom[i] = geom;
    }
    for (uint32_t i = 0; i < def->body_count; ++i) {
        const body_def *b = &def->bodies[i];
        if (b->parent_body < 0) continue;
        dBodyID child = r->body[i], parent = r->body[b->parent_body];
        /* viscous damping: the lighter body's moment of inertia about the joint (a rod
         * about its end, m l^2 / 3) times RD_JOINT_DAMPING */
        const body_def *pb = &def->bodies[b->parent_body];
        const float inertia = fminf(b->mass * b->length * b->length, pb->mass * pb->length * pb->length) / 3.0f;
        r->joint_fric[i] = jf;
        r->joint_visc[i] = RD_JOINT_DAMPING * inertia;
        const pp_vec3 an = b->anchor, tw = b->twist_axis, fx = b->flex_axis;
        dJointID j = NULL, m = NULL;
        switch (b->kind) {
        case PP_RAGDOLL_JOINT_HINGE:
            j = dJointCreateHinge(r->world, 0);
            dJointAttach(j, child, parent);
            dJointSetHingeAnchor(j, an.x, an.y, an.z);
            dJointSetHingeAxis(j, fx.x, fx.y, fx.z);
            dJointSetHingeParam(j, dParamLoStop, b->lo[PP_RAGDOLL_FLEX]);
            dJointSetHingeParam(j, dParamHiStop, b->hi[PP_RAGDOLL_FLEX]);
            dJointSetHingeParam(j, dParamVel, 0.0);
            dJointSetHingeParam(j, dParamFMax, jf);
            dJointSetHingeParam(j, dParamStopERP, 0.8);
            dJointSetHingeParam(j, dParamStopCFM, 1e-7);
            break;
        case PP_RAGDOLL_JOINT_FIXED:
            j = dJointCreateFixed(r->world, 0);
            dJointAttach(j, child, parent);
            dJointSetFixed(j);
            break;
        default: {
            j = dJointCreateBall(r->world, 0);
            dJointAttach(j, child, parent);
            dJointSetBallAnchor(j, an.x, an.y, an.z);
            m = dJointCreateAMotor(r->world, 0);
            dJointAttach(m, child, parent);
            dJointSetAMotorMode(m, dAMotorEuler);
            dJointSetAMotorAxis(m, 0, 1, tw.x, tw.y, tw.z);
            dJointSetAMotorAxis(m, 2, 2, fx.x, fx.y, fx.z);
            dJointSetAMotorParam(m, dParamLoStop, b->lo[PP_RAGDOLL_TWIST]);
            dJointSetAMotorParam(m, dParamHiStop, b->hi[PP_RAGDOLL_TWIST]);
            dJointSetAMotorParam(m, dParamLoStop2, b->lo[PP_RAGDOLL_ABDUCT]);
            dJointSetAMotorParam(m, dParamHiStop2, b->hi[PP_RAGDOLL_ABDUCT]);
            dJointSetAMotorParam(m, dParamLoStop3, b->lo[PP_RAGDOLL_FLEX]);
            dJointSetAMotorParam(m, dParamHiStop3, b->hi[PP_RAGDOLL_FLEX]);
            dJointSetAMotorParam(m, dParamVel, 0.0);
            dJointSetAMotorParam(m, dParamVel2, 0.0);
            dJointSetAMotorParam(m, dParamVel3, 0.0);
            dJointSetAMotorParam(m, dParamFMax, jf);
            dJointSetAMotorParam(m, dParamFMax2, jf);
            dJointSetAMotorParam(m, dParamFMax3, jf);
            dJointSetAMotorParam(m, dParamStopERP, 0.2);
            dJointSetAMotorParam(m, dParamStopERP2, 0.2);
            dJointSetAMotorParam(m, dParamStopERP3, 0.2);
            break;
        }
        }
        r->joint[i] = j;
        r->motor[i] = m;
    }
    if (!desc->no_ground) {
        r->ground = dCreatePlane(r->space, 0.0, 1.0, 0.0, (dReal)desc->ground_y);
        dGeomSetData(r->ground, NULL);
    }
    for (uint32_t i = 0; i < desc->box_count; ++i) {
        const pp_aabb *b = &desc->boxes[i];
        pp_vec3 e = pp_v3_sub(b->max, b->min);
        dGeomID g2 = dCreateBox(r->space, fmax(e.x, 1e-4), fmax(e.y, 1e-4), fmax(e.z, 1e-4));
        dGeomSetPosition(g2, 0.5 * ((dReal)b->min.x + b->max.x), 0.5 * ((dReal)b->min.y + b->max.y),
                         0.5 * ((dReal)b->min.z + b->max.z));
        dGeomSetData(g2, NULL);
        r->boxes[i] = g2;
    }
    r->kin = dBodyCreate(r->world);
    dBodySetKinematic(r->kin);
    r->grab = dJointCreateBall(r->world, 0);
    dJointAttach(r->grab, r->body[0], r->kin);
    dJointSetBallParam(r->grab, dParamERP, 0.6);
    dJointSetBallParam(r->grab, dParamCFM, 1e-7);
    dJointDisable(r->grab);
    *out = r;
    return PP_OK;
}

static bool pose_ok(const pp_transform *p, uint32_t n, uint32_t *bad) {
    for (uint32_t j = 0; j < n; ++j)
        if (!transform_ok(&p[j])) { *bad = j; return false; }
    return true;
}

/* World frames of a local pose under a placement, with the build pose's scales (the
 * rig's own, e.g. a 0.01 root: true positions in metres); see pp_ragdoll.h, "Scale". */
static frame chain_mul(const pp_ragdoll_def *def, const frame *parent, const pp_transform *local, uint32_t j) {
    pp_transform l = *local;
    l.scale = def->build_scale[j];
    return frame_mul(parent, &l);
}

static void world_chain(const pp_ragdoll_def *def, const pp_transform *local, const frame *world, frame *out) {
    for (uint32_t j = 0; j < def->joint_count; ++j) {
        int32_t p = def->parents[j];
        out[j] = chain_mul(def, p >= 0 ? &out[p] : world, &local[j], j);
    }
}

pp_result pp_ragdoll_enter(pp_ragdoll *r, const pp_ragdoll_enter_desc *e, pp_diag *diag) {
    if (!r || !e) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll enter: ragdoll and enter desc are required");
    const pp_ragdoll_def *def = r->def;
    const uint32_t n = def->joint_count;
    if (e->joint_count != n || !e->local)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll enter: pose has %u joints, the ragdoll %u (or local is NULL)", e->joint_count, n);
    uint32_t bad = 0;
    if (!pose_ok(e->local, n, &bad))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll enter: joint %u of the pose is not finite (or has a zero rotation)", bad);
    if (e->local_prev_or_null && !pose_ok(e->local_prev_or_null, n, &bad))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll enter: joint %u of the previous pose is not finite (or has a zero rotation)", bad);
    if ((e->world_or_null && !transform_ok(e->world_or_null)) || (e->world_prev_or_null && !transform_ok(e->world_prev_or_null)))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll enter: world placement is not finite");
    const bool moving = e->local_prev_or_null || e->world_prev_or_null;
    if (moving && !(isfinite(e->dt) && e->dt > 0.0f))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll enter: dt = %g, must be finite and > 0 with a previous pose", (double)e->dt);

    const frame w_now = frame_of(e->world_or_null);
    const frame w_prev = e->world_prev_or_null ? frame_of(e->world_prev_or_null) : w_now;
    frame *now = r->scratch, *prev = r->scratch + n;
    world_chain(def, e->local, &w_now, now);
    world_chain(def, e->local_prev_or_null ? e->local_prev_or_null : e->local, &w_prev, prev);

    pp_ragdoll_release(r);
    for (uint32_t i = 0; i < def->body_count; ++i) {
        const body_def *b = &def->bodies[i];
        rigid off = {b->off_q, b->off_t};
        rigid bn = rigid_mul(rigid_of_frame(&now[b->joint]), off);
        set_body(r->body[i], bn.t, bn.q);
        dBodySetForce(r->body[i], 0, 0, 0);
        dBodySetTorque(r->body[i], 0, 0, 0);
        pp_vec3 v = pp_v3(0, 0, 0), w = pp_v3(0, 0, 0);
        if (moving) {
            rigid bp = rigid_mul(rigid_of_frame(&prev[b->joint]), off);
            float inv_dt = 1.0f / e->dt;
            v = pp_v3_scale(pp_v3_sub(bn.t, bp.t), inv_dt);
            pp_quat dq = pp_quat_mul(bn.q, pp_quat_conjugate(bp.q));
            if (dq.w < 0.0f) { dq.x = -dq.x; dq.y = -dq.y; dq.z = -dq.z; dq.w = -dq.w; }
            pp_vec3 axis = pp_v3(dq.x, dq.y, dq.z);
            float s = pp_v3_len(axis);
            if (s > 1e-7f) w = pp_v3_scale(axis, 2.0f * atan2f(s, dq.w) / s * inv_dt);
            else w = pp_v3_scale(axis, 2.0f * inv_dt);
        }
        dBodySetLinearVel(r->body[i], v.x, v.y, v.z);
        dBodySetAngularVel(r->body[i], w.x, w.y, w.z);
        dBodyEnable(r->body[i]);
    }
    memcpy(r->entry_local, e->local, n * sizeof(pp_transform));
    r->entry_world = e->world_or_null ? *e->world_or_null : pp_transform_identity();
    dJointGroupEmpty(r->contacts);
    r->accum = 0.0;
    r->time = 0.0;
    r->still_time = 0.0f;
    r->max_speed = 0.0f;
    r->filtered_speed = 0.0f;
    r->seed = 0;
    r->entered = true;
    r->active = true;
    return PP_OK;
}

static float body_speed(const pp_ragdoll *r, uint32_t i) {
    const dReal *v = dBodyGetLinearVel(r->body[i]), *w = dBodyGetAngularVel(r->body[i]);
    double lv = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    double av = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    return (float)(lv + av * r->def->bodies[i].half_extent);
}

/* Joint friction, dry plus viscous: each joint's motor (velocity 0) may apply up to
 * fric + visc * |relative angular velocity| of torque, recomputed every step. The solver
 * applies only what stops the relative motion, so this damps without overshoot. Within
 * RD_LIMIT_MARGIN plus two steps of travel of a stop an axis keeps the dry friction only: ODE adds a powered
 * motor's force limit to an active stop as an explicit torque, which would push the joint
 * through it. */
#define RD_LIMIT_MARGIN (3.0 * RD_DEG)
static dReal axis_fmax(double angle, double lo, double hi, double margin, dReal dry, dReal wet) {
    return angle > lo + margin && angle < hi - margin ? wet : dry;
}

static void set_joint_friction(pp_ragdoll *r) {
    for (uint32_t i = 0; i < r->def->body_count; ++i) {
        if (r->joint_visc[i] <= 0.0f) continue;
        const body_def *b = &r->def->bodies[i];
        if (b->parent_body < 0) continue;
        const dReal *w = dBodyGetAngularVel(r->body[i]), *wp = dBodyGetAngularVel(r->body[b->parent_body]);
        const double dx = w[0] - wp[0], dy = w[1] - wp[1], dz = w[2] - wp[2];
        const dReal dry = r->joint_fric[i];
        const double wrel = sqrt(dx * dx + dy * dy + dz * dz);
        const dReal wet = dry + r->joint_visc[i] * wrel;
        const double margin = RD_LIMIT_MARGIN + 2.0 * wrel * r->h;
        if (r->motor[i] && r->time <= 0.0) {
            /* ODE updates an Euler motor's angles while stepping: right after enter they
             * are stale (of the previous run), so the first step uses dry friction only */
            dJointSetAMotorParam(r->motor[i], dParamFMax, dry);
            dJointSetAMotorParam(r->motor[i], dParamFMax2, dry);
            dJointSetAMotorParam(r->motor[i], dParamFMax3, dry);
        } else if (r->motor[i]) {
            /* Euler axes: 0 twist, 1 abduction, 2 flexion (angles of the last step) */
            dJointSetAMotorParam(r->motor[i], dParamFMax,
                                 axis_fmax(dJointGetAMotorAngle(r->motor[i], 0), b->lo[PP_RAGDOLL_TWIST], b->hi[PP_RAGDOLL_TWIST], margin, dry, wet));
            dJointSetAMotorParam(r->motor[i], dParamFMax2,
                                 axis_fmax(dJointGetAMotorAngle(r->motor[i], 1), b->lo[PP_RAGDOLL_ABDUCT], b->hi[PP_RAGDOLL_ABDUCT], margin, dry, wet));
            dJointSetAMotorParam(r->motor[i], dParamFMax3,
                                 axis_fmax(dJointGetAMotorAngle(r->motor[i], 2), b->lo[PP_RAGDOLL_FLEX], b->hi[PP_RAGDOLL_FLEX], margin, dry, wet));
        } else if (r->joint[i] && b->kind == PP_RAGDOLL_JOINT_HINGE) {
            dJointSetHingeParam(r->joint[i], dParamFMax,
                                axis_fmax(dJointGetHingeAngle(r->joint[i]), b->lo[PP_RAGDOLL_FLEX], b->hi[PP_RAGDOLL_FLEX], margin, dry, wet));
        }
    }
}

static pp_result one_step(pp_ragdoll *r, pp_vec3 kin_target, pp_diag *diag) {
    if (r->held) {
        pp_vec3 p = body_position(r->kin);
        pp_vec3 v = pp_v3_scale(pp_v3_sub(kin_target, p), (float)(1.0 / r->h));
        dBodySetLinearVel(r->kin, v.x, v.y, v.z);
    }
    set_joint_friction(r);
    r->contact_count = 0;
    dSpaceCollide(r->space, r, near_callback);
    dRandSetSeed(r->seed);
    dWorldQuickStep(r->world, r->h);
    r->seed = dRandGetSeed();
    dJointGroupEmpty(r->contacts);
    if (r->held) dBodySetPosition(r->kin, kin_target.x, kin_target.y, kin_target.z);
    r->time += r->h;
    float max_speed = 0.0f;
    for (uint32_t i = 0; i < r->def->body_count; ++i) {
        const dReal *p = dBodyGetPosition(r->body[i]);
        float s = body_speed(r, i);
        if (!(isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]) && fabs(p[0]) + fabs(p[1]) + fabs(p[2]) < 1e5) || !isfinite(s)) {
            r->active = false;
            return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0,
                               "ragdoll: the simulation diverged at t = %.3f s (body %u): enter again", r->time, i);
        }
        if (s > max_speed) max_speed = s;
    }
    r->max_speed = max_speed;
    /* Contact jitter makes single-step speeds spiky: settle on a low-pass (tau 0.15 s). */
    r->filtered_speed += (max_speed - r->filtered_speed) * (float)(r->h / (r->h + RD_SETTLE_TAU));
    r->still_time = r->filtered_speed < r->settle_speed ? r->still_time + (float)r->h : 0.0f;
    return PP_OK;
}

pp_result pp_ragdoll_step(pp_ragdoll *r, pp_diag *diag) {
    if (!r || !r->active)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll step: not entered (call pp_ragdoll_enter first)");
    pp_result res = one_step(r, r->target_goal, diag);
    r->target_from = r->target_goal;
    return res;
}

pp_result pp_ragdoll_advance(pp_ragdoll *r, float dt, uint32_t *out_steps, pp_diag *diag) {
    if (out_steps) *out_steps = 0;
    if (!r || !r->active)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll advance: not entered (call pp_ragdoll_enter first)");
    if (!(isfinite(dt) && dt >= 0.0f))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll advance: dt = %g, must be finite and >= 0", (double)dt);
    r->accum += (double)dt;
    /* a step counts when accum reaches it within 1e-4 of a step (float dt vs double h) */
    uint32_t steps = (uint32_t)fmin(floor(r->accum / r->h + 1e-4), (double)r->max_steps);
    if (steps == 0) return PP_OK;
    r->accum -= steps * r->h;
    if (r->accum < 0.0 || r->accum >= r->h) r->accum = 0.0; /* rounding, or time dropped beyond max_steps */
    for (uint32_t k = 1; k <= steps; ++k) {
        pp_vec3 t = pp_v3_lerp(r->target_from, r->target_goal, (float)k / (float)steps);
        pp_result res = one_step(r, t, diag);
        if (res != PP_OK) return res;
        if (out_steps) *out_steps = k;
    }
    r->target_from = r->target_goal;
    return PP_OK;
}

pp_result pp_ragdoll_grab(pp_ragdoll *r, pp_vec3 point, int32_t joint, pp_diag *diag) {
    if (!r || !r->active)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll grab: not entered (call pp_ragdoll_enter first)");
    if (!v3_finite(point))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll grab: point is not finite");
    const pp_ragdoll_def *def = r->def;
    int32_t body = -1;
    if (joint >= 0) {
        if ((uint32_t)joint >= def->joint_count)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll grab: joint %d out of range", joint);
        int32_t a = joint;
        while (a >= 0 && def->joint_body[a] < 0) a = def->parents[a];
        if (a < 0) return pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0, "ragdoll grab: joint %d has no body on its way to the root", joint);
        body = def->joint_body[a];
    } else {
        float best = INFINITY;
        for (uint32_t i = 0; i < def->body_count; ++i) {
            const body_def *b = &def->bodies[i];
            pp_vec3 a0 = pp_ragdoll_body_point(r, i, pp_v3(0, 0, -0.5f * b->length));
            pp_vec3 a1 = pp_ragdoll_body_point(r, i, pp_v3(0, 0, 0.5f * b->length));
            float d = point_segment_distance(point, a0, a1) - b->radius;
            if (d < best) { best = d; body = (int32_t)i; }
        }
    }
    dJointDisable(r->grab);
    dBodySetPosition(r->kin, point.x, point.y, point.z);
    dBodySetLinearVel(r->kin, 0, 0, 0);
    dJointAttach(r->grab, r->body[body], r->kin);
    dJointSetBallAnchor(r->grab, point.x, point.y, point.z);
    dJointEnable(r->grab);
    r->held = true;
    r->grabbed = body;
    r->target_from = r->target_goal = point;
    r->still_time = 0.0f;
    return PP_OK;
}

pp_result pp_ragdoll_set_target(pp_ragdoll *r, pp_vec3 target, pp_diag *diag) {
    if (!r) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll set_target: ragdoll is NULL");
    if (!v3_finite(target))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll set_target: target (%g, %g, %g) is not finite",
                           (double)target.x, (double)target.y, (double)target.z);
    if (!r->held) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll set_target: nothing is grabbed (call pp_ragdoll_grab)");
    r->target_goal = target;
    return PP_OK;
}

void pp_ragdoll_release(pp_ragdoll *r) {
    if (!r) return;
    if (r->grab) dJointDisable(r->grab);
    if (r->kin) dBodySetLinearVel(r->kin, 0, 0, 0);
    r->held = false;
    r->grabbed = -1;
}

pp_vec3 pp_ragdoll_body_point(const pp_ragdoll *r, uint32_t body, pp_vec3 local) {
    if (!r || body >= r->def->body_count) return pp_v3(NAN, NAN, NAN);
    dVector3 w;
    dBodyGetRelPointPos(r->body[body], local.x, local.y, local.z, w);
    return pp_v3((float)w[0], (float)w[1], (float)w[2]);
}

bool pp_ragdoll_body_pose(const pp_ragdoll *r, uint32_t body, pp_vec3 *p, pp_quat *q, pp_vec3 *v, pp_vec3 *w) {
    if (!r || !r->entered || body >= r->def->body_count) return false;
    if (p) *p = body_position(r->body[body]);
    if (q) *q = body_rotation(r->body[body]);
    if (v) { const dReal *x = dBodyGetLinearVel(r->body[body]); *v = pp_v3((float)x[0], (float)x[1], (float)x[2]); }
    if (w) { const dReal *x = dBodyGetAngularVel(r->body[body]); *w = pp_v3((float)x[0], (float)x[1], (float)x[2]); }
    return true;
}

void pp_ragdoll_get_state(const pp_ragdoll *r, pp_ragdoll_state *out) {
    memset(out, 0, sizeof *out);
    out->grabbed_body = -1;
    if (!r || !r->entered) return;
    const pp_ragdoll_def *def = r->def;
    out->active = r->active;
    out->held = r->held;
    out->grabbed_body = r->grabbed;
    out->time = r->time;
    out->still_time = r->still_time;
    out->max_speed = r->max_speed;
    out->filtered_speed = r->filtered_speed;
    out->settled = !r->held && r->time > 0.0 && r->still_time >= r->settle_time;
    double m = 0.0, c[3] = {0, 0, 0}, cv[3] = {0, 0, 0};
    float lowest = INFINITY;
    for (uint32_t i = 0; i < def->body_count; ++i) {
        const body_def *b = &def->bodies[i];
        const dReal *p = dBodyGetPosition(r->body[i]), *v = dBodyGetLinearVel(r->body[i]);
        for (int k = 0; k < 3; ++k) { c[k] += b->mass * p[k]; cv[k] += b->mass * v[k]; }
        m += b->mass;
        pp_vec3 a0 = pp_ragdoll_body_point(r, i, pp_v3(0, 0, -0.5f * b->length));
        pp_vec3 a1 = pp_ragdoll_body_point(r, i, pp_v3(0, 0, 0.5f * b->length));
        lowest = fminf(lowest, fminf(a0.y, a1.y) - b->radius);
    }
    out->com = pp_v3((float)(c[0] / m), (float)(c[1] / m), (float)(c[2] / m));
    out->com_velocity = pp_v3((float)(cv[0] / m), (float)(cv[1] / m), (float)(cv[2] / m));
    out->lowest_point = lowest;
    pp_vec3 f0 = pp_quat_rotate(body_rotation(r->body[def->root_body]), def->forward_local[0]);
    pp_vec3 f1 = pp_quat_rotate(body_rotation(r->body[def->chest_body]), def->forward_local[1]);
    out->facing_dot = pp_clampf(0.5f * (f0.y + f1.y), -1.0f, 1.0f);
    out->facing = out->facing_dot > r->facing_threshold ? PP_RAGDOLL_FACING_UP
                : out->facing_dot < -r->facing_threshold ? PP_RAGDOLL_FACING_DOWN : PP_RAGDOLL_FACING_SIDE;
}

pp_result pp_ragdoll_read_pose(const pp_ragdoll *r, const pp_transform *world_or_null, pp_transform *out,
                               uint32_t joint_count, pp_diag *diag) {
    if (!r || !out || !r->entered)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll read_pose: ragdoll not entered or out is NULL");
    const pp_ragdoll_def *def = r->def;
    const uint32_t n = def->joint_count;
    if (joint_count < n)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll read_pose: room for %u joints, %u needed", joint_count, n);
    if (world_or_null && !transform_ok(world_or_null))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "ragdoll read_pose: world placement is not finite");
    const frame world = frame_of(world_or_null ? world_or_null : &r->entry_world);
    frame *w = r->scratch; /* scratch is instance memory; reading is not reentrant per instance */
    for (uint32_t j = 0; j < n; ++j) {
        const int32_t p = def->parents[j];
        const frame *parent = p >= 0 ? &w[p] : &world;
        pp_transform l = r->entry_local[j];
        const int32_t bi = def->joint_body[j];
        if (bi >= 0) {
            const body_def *b = &def->bodies[bi];
            pp_quat bq = body_rotation(r->body[bi]);
            pp_quat jq = pp_quat_normalize(pp_quat_mul(bq, pp_quat_conjugate(b->off_q)));
            l.rotation = pp_quat_normalize(pp_quat_mul(pp_quat_conjugate(parent->q), jq));
            if (p < 0 || def->joint_body[p] < 0) {
                /* the body places the joint (metres, world); the local translation is in the
                 * parent's scaled units: solve through its linear part (a singular parent
                 * keeps the entered translation) */
                pp_vec3 jt = pp_v3_sub(body_position(r->body[bi]), pp_quat_rotate(jq, b->off_t));
                pp_vec3 lt;
                if (parent->similar && parent->s > 0.0f)
                    l.translation = pp_v3_scale(pp_quat_rotate(pp_quat_conjugate(parent->q), pp_v3_sub(jt, parent->t)), 1.0f / parent->s);
                else if (m3_solve(parent->b, pp_v3_sub(jt, parent->t), &lt))
                    l.translation = lt;
            }
        }
        out[j] = l;
        w[j] = chain_mul(def, parent, &l, j);
    }
    return PP_OK;
}

void pp_ragdoll_ground_frame(const pp_ragdoll *r, pp_transform *out) {
    *out = pp_transform_identity();
    if (!r || !r->entered) return;
    const pp_ragdoll_def *def = r->def;
    pp_vec3 root = body_position(r->body[def->root_body]);
    pp_vec3 d = pp_v3_sub(body_position(r->body[def->chest_body]), root);
    if (def->chest_body == def->root_body || d.x * d.x + d.z * d.z < 1e-6f)
        d = pp_quat_rotate(body_rotation(r->body[def->root_body]), pp_v3(0, 0, 1));
    float yaw = d.x * d.x + d.z * d.z > 1e-12f ? atan2f(d.x, d.z) : 0.0f;
    out->rotation = pp_quat_axis_angle(pp_v3(0, 1, 0), yaw);
    out->translation = pp_v3(root.x, r->ground_y, root.z);
}
