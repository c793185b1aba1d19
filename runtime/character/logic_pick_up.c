/* logic_pick_up.c: turn to the object, bend and drop as little as the reach needs, arm IK
 * onto the grab point, attach (see logic_pick_up.h). */
#include "logic_pick_up.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include "pp_ik.h"

#define BISECTIONS 24
#define REACH_FRACTION 0.9f
#define IK_PASSES 4

/* The character's scale against its pack (pp_logic_frame.scale; 0 read as 1). */
static float scale_of(const pp_logic_frame *f) { return f->scale > 0.0f ? f->scale : 1.0f; }

static float smooth01(float x) {
    x = pp_clampf(x, 0.0f, 1.0f);
    return x * x * (3.0f - 2.0f * x);
}
static float wrap(float a) {
    while (a > PP_PI) a -= 2.0f * PP_PI;
    while (a < -PP_PI) a += 2.0f * PP_PI;
    return a;
}
static pp_vec3 forward_of(float yaw) { return pp_v3(sinf(yaw), 0.0f, cosf(yaw)); }
static pp_vec3 left_of(float yaw) { return pp_v3(cosf(yaw), 0.0f, -sinf(yaw)); }
static pp_vec3 joint_pos(const pp_logic_frame *f, int32_t j) { return pp_mat4_translation(&f->model[j]); }

pp_result pp_pick_up_params_default(const pp_skeleton *sk, const uint32_t *feet, uint32_t foot_count,
                                    pp_pick_up_params *out) {
    assert(sk && out);
    memset(out, 0, sizeof *out);
    out->legs[0].foot = out->legs[1].foot = -1;
    out->pelvis = out->bend = -1;
    out->hand = PP_HAND_NEAREST;
    out->reach_time = 0.6f;
    out->turn_time = 0.4f;
    out->reach_forward = 0.3f;
    out->max_bend_deg = 85.0f;
    out->max_drop = 0.3f;
    out->grasp_tolerance = 0.01f;
    if (pp_logic_find_arm(sk, true, &out->arms[0]) != PP_OK || pp_logic_find_arm(sk, false, &out->arms[1]) != PP_OK)
        return PP_ERR_NOT_FOUND;
    const int32_t shoulder = sk->parents[out->arms[0].upper];
    const int32_t chest = shoulder >= 0 ? sk->parents[shoulder] : -1;
    out->bend = chest >= 0 && sk->parents[chest] >= 0 ? sk->parents[chest] : chest;
    if (out->bend < 0) return PP_ERR_NOT_FOUND;
    for (uint32_t i = 0; i < foot_count && i < 2; ++i)
        if (pp_logic_leg_of(sk, (int32_t)feet[i], &out->legs[i]) == PP_OK && out->pelvis < 0)
            out->pelvis = sk->parents[out->legs[i].thigh];
    return PP_OK;
}

/* Where the hand must go: the prop's grab point, or the snowball's side facing `from`. */
static pp_vec3 grab_point(const pp_world_object *o, pp_vec3 from) {
    if (o->kind != PP_OBJECT_SNOWBALL) return pp_world_object_grab_point(o);
    pp_vec3 d = pp_v3_sub(from, o->position);
    d.y = 0.0f;
    const float l = pp_v3_len(d);
    return l > 1e-6f ? pp_v3_add(o->position, pp_v3_scale(d, o->radius / l)) : o->position;
}

static pp_result enter(void *vs, const void *vp, pp_logic_frame *f) {
    pp_pick_up_state *s = (pp_pick_up_state *)vs;
    const pp_pick_up_params *p = (const pp_pick_up_params *)vp;
    const uint32_t object = s->object;
    memset(s, 0, sizeof *s);
    s->object = object;
    if (!f->world || object >= f->world->object_count || f->world->objects[object].kind == PP_OBJECT_NONE)
        return PP_ERR_INVALID_ARGUMENT;
    const pp_world_object *o = &f->world->objects[object];
    if (o->held_by >= 0 && o->held_by != (int32_t)f->world_slot) return PP_ERR_INVALID_ARGUMENT;
    s->start_root = f->root;
    s->start_yaw = f->yaw;
    /* the hand: the object's side now, or the one asked for */
    const pp_vec3 to = pp_v3_sub(o->position, f->root);
    s->side = p->hand == PP_HAND_LEFT ? 0 : p->hand == PP_HAND_RIGHT ? 1 : (pp_v3_dot(to, left_of(f->yaw)) >= 0.0f ? 0 : 1);
    /* the goal placement: facing the object, the shoulder reach_forward behind the grab point */
    pp_result r = pp_logic_pose_to_world(f);
    if (r != PP_OK) return r;
    const pp_vec3 sh = joint_pos(f, p->arms[s->side].upper);
    const float lateral = pp_v3_dot(pp_v3_sub(sh, f->root), left_of(f->yaw));
    s->goal_yaw = (fabsf(to.x) + fabsf(to.z) > 1e-6f) ? atan2f(to.x, to.z) : f->yaw;
    const pp_vec3 fw = forward_of(s->goal_yaw), lf = left_of(s->goal_yaw);
    const pp_vec3 g = grab_point(o, pp_v3_sub(o->position, pp_v3_scale(fw, 1.0f)));
    /* the params' lengths are the pack's: a character at another size scales them */
    s->goal_root = pp_v3_sub(pp_v3_sub(g, pp_v3_scale(fw, p->reach_forward * scale_of(f))), pp_v3_scale(lf, lateral));
    s->goal_root.y = f->root.y;
    s->grab_point = g;
    s->error = pp_v3_len(pp_v3_sub(joint_pos(f, p->arms[s->side].hand), g));
    return PP_OK;
}

/* The least posture that brings the shoulder within reach of g, on the current pose: the
 * spine bends first (up to max_bend), then the pelvis drops (up to max_drop), each the
 * least amount found by bisection. The answer is a continuous function of the pose and
 * the placement (a search in fixed steps jumps a step at a time as the character turns,
 * and the body pops by it). */
static float shoulder_distance(pp_vec3 b, pp_vec3 sh, pp_vec3 axis, pp_vec3 g, float bend, float drop) {
    const pp_vec3 s2 = pp_v3_add(b, pp_quat_rotate(pp_quat_axis_angle(axis, bend), pp_v3_sub(sh, b)));
    return pp_v3_len(pp_v3_sub(pp_v3(s2.x, s2.y - drop, s2.z), g));
}
static bool within_reach(pp_vec3 b, pp_vec3 sh, pp_vec3 axis, pp_vec3 g, float reach, float bend, float drop) {
    return shoulder_distance(b, sh, axis, g, bend, drop) <= reach;
}

static void find_posture(const pp_pick_up_params *p, const pp_logic_frame *f, const pp_arm *arm, pp_vec3 g,
                         float *out_bend, float *out_drop) {
    const pp_vec3 b = joint_pos(f, p->bend), sh = joint_pos(f, arm->upper);
    const float reach = REACH_FRACTION * (pp_v3_len(pp_v3_sub(joint_pos(f, arm->fore), sh)) +
                                          pp_v3_len(pp_v3_sub(joint_pos(f, arm->hand), joint_pos(f, arm->fore))));
    const pp_vec3 axis = pp_v3_normalize(pp_v3_cross(pp_v3(0, 1, 0), forward_of(f->yaw)));
    const float max_drop = p->pelvis >= 0 ? p->max_drop * scale_of(f) : 0.0f;
    const float max_bend = p->max_bend_deg * (PP_PI / 180.0f);
    *out_bend = 0.0f;
    *out_drop = 0.0f;
    if (within_reach(b, sh, axis, g, reach, 0.0f, 0.0f)) return;
    float lo = 0.0f, hi = 1.0f;
    if (within_reach(b, sh, axis, g, reach, max_bend, 0.0f)) {
        for (int i = 0; i < BISECTIONS; ++i) {
            const float m = 0.5f * (lo + hi);
            if (within_reach(b, sh, axis, g, reach, m * max_bend, 0.0f)) hi = m;
            else lo = m;
        }
        *out_bend = hi * max_bend;
        return;
    }
    if (!within_reach(b, sh, axis, g, reach, max_bend, max_drop)) {
        /* out of reach either way: the posture that brings the shoulder nearer (none for
         * a grab point above the shoulder, which bending only takes away from) */
        if (shoulder_distance(b, sh, axis, g, max_bend, max_drop) < shoulder_distance(b, sh, axis, g, 0.0f, 0.0f)) {
            *out_bend = max_bend;
            *out_drop = max_drop;
        }
        return;
    }
    *out_bend = max_bend;
    for (int i = 0; i < BISECTIONS; ++i) {
        const float m = 0.5f * (lo + hi);
        if (within_reach(b, sh, axis, g, reach, max_bend, m * max_drop)) hi = m;
        else lo = m;
    }
    *out_drop = hi * max_drop;
}


static pp_result update(void *vs, const void *vp, pp_logic_frame *f) {
    pp_pick_up_state *s = (pp_pick_up_state *)vs;
    const pp_pick_up_params *p = (const pp_pick_up_params *)vp;
    if (!f->world || s->object >= f->world->object_count) return PP_ERR_INVALID_ARGUMENT;
    pp_world_object *o = &f->world->objects[s->object];
    if (!(f->dt >= 0.0f) || !isfinite(f->dt)) return PP_ERR_INVALID_ARGUMENT;
    s->t += f->dt;
    const float w = smooth01(p->reach_time > 0.0f ? s->t / p->reach_time : 1.0f);
    const float wt = smooth01(p->turn_time > 0.0f ? s->t / p->turn_time : 1.0f);
    const pp_arm *arm = &p->arms[s->side];
    /* 1. placement */
    f->yaw = s->start_yaw + wrap(s->goal_yaw - s->start_yaw) * wt;
    f->root = pp_v3_lerp(s->start_root, s->goal_root, wt);
    pp_result r = pp_logic_pose_to_world(f);
    if (r != PP_OK) return r;
    const pp_vec3 g = s->grasped ? s->grab_point : grab_point(o, joint_pos(f, arm->upper));
    s->grab_point = g;
    const pp_vec3 hand_anim = joint_pos(f, arm->hand);
    /* 2. posture: found at full weight for the goal placement (while the character turns
     * its shoulder swings round; the posture it needs where it ends up changes only with
     * the animation), applied at w */
    {
        const pp_vec3 root_now = f->root;
        const float yaw_now = f->yaw;
        f->root = s->goal_root;
        f->yaw = s->goal_yaw;
        if ((r = pp_logic_pose_to_world(f)) != PP_OK) return r;
        const pp_vec3 gg = s->grasped ? s->grab_point : grab_point(o, joint_pos(f, arm->upper));
        find_posture(p, f, arm, gg, &s->bend, &s->drop);
        f->root = root_now;
        f->yaw = yaw_now;
        if ((r = pp_logic_pose_to_world(f)) != PP_OK) return r;
    }
    const pp_vec3 fw = forward_of(f->yaw), up = pp_v3(0, 1, 0);
    pp_vec3 feet[2];
    pp_quat feet_rot[2];
    for (int i = 0; i < 2; ++i)
        if (p->legs[i].foot >= 0) {
            feet[i] = joint_pos(f, p->legs[i].foot);
            feet_rot[i] = pp_logic_world_rotation(f, p->legs[i].foot);
        }
    if (p->pelvis >= 0 && s->drop > 0.0f) {
        const int32_t pp_ = f->skeleton->parents[p->pelvis];
        const pp_quat pr = pp_ >= 0 ? pp_logic_world_rotation(f, pp_) : pp_quat_axis_angle(up, f->yaw);
        /* world metres to the pack's units of the local translation */
        const pp_vec3 d = pp_quat_rotate(pp_quat_conjugate(pr), pp_v3(0.0f, -w * s->drop / scale_of(f), 0.0f));
        f->local[p->pelvis].translation = pp_v3_add(f->local[p->pelvis].translation, d);
    }
    if (s->bend > 0.0f) {
        const pp_quat gq = pp_logic_world_rotation(f, p->bend);
        const pp_quat rq = pp_quat_axis_angle(pp_v3_cross(up, fw), w * s->bend);
        f->local[p->bend].rotation =
            pp_quat_normalize(pp_quat_mul(f->local[p->bend].rotation, pp_quat_mul(pp_quat_conjugate(gq), pp_quat_mul(rq, gq))));
    }
    if ((r = pp_logic_pose_to_world(f)) != PP_OK) return r;
    if (p->pelvis >= 0 && s->drop > 0.0f) {
        for (int i = 0; i < 2; ++i) {
            const pp_leg *l = &p->legs[i];
            if (l->foot < 0) continue;
            if ((r = pp_logic_two_bone(f, l->thigh, l->shin, l->foot, feet[i], fw, true, feet_rot[i])) != PP_OK) return r;
        }
        if ((r = pp_logic_pose_to_world(f)) != PP_OK) return r;
    }
    /* 3. reach */
    const pp_vec3 target = pp_v3_lerp(hand_anim, g, w);
    const pp_vec3 pole = pp_v3_normalize(pp_v3_add(pp_v3_scale(fw, -1.0f), pp_v3_scale(up, -1.0f)));
    /* rotations compose as quaternions: under a non-uniformly scaled parent (a breathing
     * chest) one solve lands a few mm off; solving again from there converges */
    for (int pass = 0; pass < IK_PASSES; ++pass) {
        if ((r = pp_logic_two_bone(f, arm->upper, arm->fore, arm->hand, target, pole, false, pp_quat_identity())) != PP_OK)
            return r;
        if ((r = pp_logic_pose_to_world(f)) != PP_OK) return r;
        if (pp_v3_len(pp_v3_sub(joint_pos(f, arm->hand), target)) < 1e-5f) break;
    }
    const pp_vec3 hand = joint_pos(f, arm->hand);
    s->error = pp_v3_len(pp_v3_sub(hand, g));
    /* 4. grasp, then the object goes with the hand */
    const pp_quat hand_rot = pp_logic_world_rotation(f, arm->hand);
    if (!s->grasped && w >= 1.0f && s->error <= p->grasp_tolerance * scale_of(f) &&
        pp_world_attach(f->world, s->object, (int32_t)f->world_slot, arm->hand, hand, hand_rot) == PP_OK)
        s->grasped = true;
    if (s->grasped) pp_world_follow(f->world, s->object, hand, hand_rot);
    return PP_OK;
}

static void leave(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vs;
    (void)vp;
    (void)f;   /* a grasped object stays attached: carry takes it over */
}

const pp_logic pp_logic_pick_up = {"pick_up", sizeof(pp_pick_up_state), enter, update, leave};
