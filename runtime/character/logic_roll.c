/* logic_roll.c: push a snowball with both hands on it (see logic_roll.h). */
#include "logic_roll.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#define IK_PASSES 4

static float smooth01(float x) {
    x = pp_clampf(x, 0.0f, 1.0f);
    return x * x * (3.0f - 2.0f * x);
}
static pp_vec3 forward_of(float yaw) { return pp_v3(sinf(yaw), 0.0f, cosf(yaw)); }
static pp_vec3 left_of(float yaw) { return pp_v3(cosf(yaw), 0.0f, -sinf(yaw)); }
static pp_vec3 joint_pos(const pp_logic_frame *f, int32_t j) { return pp_mat4_translation(&f->model[j]); }

pp_result pp_roll_params_default(const pp_skeleton *sk, pp_roll_params *out) {
    assert(sk && out);
    memset(out, 0, sizeof *out);
    out->hand_time = 0.3f;
    if (pp_logic_find_arm(sk, true, &out->arms[0]) != PP_OK || pp_logic_find_arm(sk, false, &out->arms[1]) != PP_OK)
        return PP_ERR_NOT_FOUND;
    return PP_OK;
}

/* How far in front of the root a ball of radius r may have its near surface for both
 * shoulders to be within REACH of the arm's length of it (its centre at side to the left),
 * from the current pose (frame->model). */
#define REACH 0.8f
static float reach_distance(const pp_roll_params *p, const pp_logic_frame *f, float r, float side) {
    const pp_vec3 fw = forward_of(f->yaw), lf = left_of(f->yaw);
    float near = 1e9f;
    for (int k = 0; k < 2; ++k) {
        const pp_arm *arm = &p->arms[k];
        const pp_vec3 sh = joint_pos(f, arm->upper);
        const float len = pp_v3_len(pp_v3_sub(joint_pos(f, arm->fore), sh)) +
                          pp_v3_len(pp_v3_sub(joint_pos(f, arm->hand), joint_pos(f, arm->fore)));
        const pp_vec3 d = pp_v3_sub(sh, f->root);
        const float fs = pp_v3_dot(d, fw), ls = pp_v3_dot(d, lf) - side, hs = sh.y - (f->root.y + r);
        const float q = (r + REACH * len) * (r + REACH * len) - hs * hs - ls * ls;
        const float n = q > 0.0f ? fs - r + sqrtf(q) : 0.0f;
        near = fminf(near, n);
    }
    return fmaxf(near, 0.0f);
}

static pp_result enter(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vp;
    pp_roll_state *s = (pp_roll_state *)vs;
    memset(s, 0, sizeof *s);
    s->object = -1;
    if (!f->world) return PP_ERR_INVALID_ARGUMENT;
    pp_world_nearest near;
    if (pp_world_nearest_object(f->world, f->root, &near) != PP_OK || near.object < 0 ||
        near.kind != PP_OBJECT_SNOWBALL)
        return PP_ERR_INVALID_ARGUMENT;
    const pp_world_object *o = &f->world->objects[near.object];
    const pp_vec3 d = pp_v3_sub(o->position, f->root);
    const float fwd = pp_v3_dot(d, forward_of(f->yaw));
    if (!(fwd > 0.0f)) return PP_ERR_INVALID_ARGUMENT;
    s->object = near.object;
    s->side = pp_v3_dot(d, left_of(f->yaw));
    s->near = fwd - o->radius;
    return PP_OK;
}

static pp_result update(void *vs, const void *vp, pp_logic_frame *f) {
    pp_roll_state *s = (pp_roll_state *)vs;
    const pp_roll_params *p = (const pp_roll_params *)vp;
    if (!f->world || s->object < 0 || (uint32_t)s->object >= f->world->object_count) return PP_ERR_INVALID_ARGUMENT;
    if (!(f->dt >= 0.0f) || !isfinite(f->dt)) return PP_ERR_INVALID_ARGUMENT;
    s->t += f->dt;
    pp_world_object *o = &f->world->objects[s->object];
    /* 1. the ball: pushed once the character is close enough for both hands to be on it
     * (its near surface at reach_near), never pulled back; rolled there (the radius it
     * grows to moves the centre out: two passes) */
    pp_result r = pp_logic_pose_to_world(f);
    if (r != PP_OK) return r;
    const pp_vec3 fw = forward_of(f->yaw), lf = left_of(f->yaw);
    for (int pass = 0; pass < 2; ++pass) {
        const float reach_near = reach_distance(p, f, o->radius, s->side);
        const pp_vec3 want =
            pp_v3_add(f->root, pp_v3_add(pp_v3_scale(fw, reach_near + o->radius), pp_v3_scale(lf, s->side)));
        const pp_vec3 disp = pp_v3(want.x - o->position.x, 0.0f, want.z - o->position.z);
        const float dist = pp_v3_len(disp);
        if (!(dist > 1e-7f) || !(pp_v3_dot(disp, fw) > 0.0f)) break;
        if (!s->contact) {
            s->contact = true;
            s->t = 0.0f;
        }
        if ((r = pp_world_roll(f->world, (uint32_t)s->object, disp)) != PP_OK) return r;
        s->rolled += dist;
    }
    /* 2. both hands onto the surface, from the first push on */
    const float w = s->contact ? smooth01(p->hand_time > 0.0f ? s->t / p->hand_time : 1.0f) : 0.0f;
    const pp_vec3 up = pp_v3(0, 1, 0);
    for (int side = 0; side < 2; ++side) {
        const pp_arm *arm = &p->arms[side];
        const pp_vec3 sh = joint_pos(f, arm->upper);
        pp_vec3 d = pp_v3_sub(sh, o->position);
        const float l = pp_v3_len(d);
        s->target[side] = l > 1e-6f ? pp_v3_add(o->position, pp_v3_scale(d, o->radius / l)) : o->position;
        const pp_vec3 target = pp_v3_lerp(joint_pos(f, arm->hand), s->target[side], w);
        const pp_vec3 out = pp_v3_scale(left_of(f->yaw), side == 0 ? 1.0f : -1.0f);
        const pp_vec3 pole = pp_v3_normalize(pp_v3_add(pp_v3_add(out, pp_v3_scale(up, -1.0f)), pp_v3_scale(fw, -0.5f)));
        for (int pass = 0; pass < IK_PASSES; ++pass) {
            if ((r = pp_logic_two_bone(f, arm->upper, arm->fore, arm->hand, target, pole, false, pp_quat_identity())) !=
                PP_OK)
                return r;
            if ((r = pp_logic_pose_to_world(f)) != PP_OK) return r;
            if (pp_v3_len(pp_v3_sub(joint_pos(f, arm->hand), target)) < 1e-5f) break;
        }
        s->error[side] = pp_v3_len(pp_v3_sub(joint_pos(f, arm->hand), s->target[side]));
    }
    return PP_OK;
}

static void leave(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vp;
    (void)f;
    ((pp_roll_state *)vs)->object = -1;   /* the ball stays where it was rolled */
}

const pp_logic pp_logic_roll = {"roll", sizeof(pp_roll_state), enter, update, leave};
