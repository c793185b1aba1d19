/* logic_carry.c: the held object follows its joint; put down on exit (see logic_carry.h). */
#include "logic_carry.h"

#include <string.h>

static pp_result enter(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vp;
    pp_carry_state *s = (pp_carry_state *)vs;
    s->object = -1;
    s->joint = -1;
    if (!f->world) return PP_ERR_INVALID_ARGUMENT;
    for (uint32_t i = 0; i < f->world->object_count; ++i) {
        const pp_world_object *o = &f->world->objects[i];
        if (o->kind != PP_OBJECT_NONE && o->held_by == (int32_t)f->world_slot && o->attach_joint >= 0 &&
            (uint32_t)o->attach_joint < f->skeleton->joint_count) {
            s->object = (int32_t)i;
            s->joint = o->attach_joint;
            s->last = o->position;
            s->velocity = pp_v3(0, 0, 0);
            s->updates = 0;
            return PP_OK;
        }
    }
    return PP_ERR_INVALID_ARGUMENT;
}

static pp_result update(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vp;
    pp_carry_state *s = (pp_carry_state *)vs;
    if (!f->world || s->object < 0) return PP_ERR_INVALID_ARGUMENT;
    pp_result r = pp_logic_pose_to_world(f);
    if (r != PP_OK) return r;
    pp_world_follow(f->world, (uint32_t)s->object, pp_mat4_translation(&f->model[s->joint]),
                    pp_logic_world_rotation(f, s->joint));
    const pp_vec3 now = f->world->objects[s->object].position;
    if (s->updates > 0 && f->dt > 0.0f) s->velocity = pp_v3_scale(pp_v3_sub(now, s->last), 1.0f / f->dt);
    s->last = now;
    ++s->updates;
    return PP_OK;
}

static void leave(void *vs, const void *vp, pp_logic_frame *f) {
    pp_carry_state *s = (pp_carry_state *)vs;
    const pp_carry_params *p = (const pp_carry_params *)vp;
    if (f->world && s->object >= 0 && (uint32_t)s->object < f->world->object_count && !(p && p->keep_on_exit)) {
        const bool thrown = p && p->throw_speed > 0.0f && pp_v3_len(s->velocity) > p->throw_speed;
        if (!thrown || pp_world_throw(f->world, (uint32_t)s->object, s->velocity) != PP_OK)
            pp_world_put_down(f->world, (uint32_t)s->object);
    }
    s->object = -1;
}

const pp_logic pp_logic_carry = {"carry", sizeof(pp_carry_state), enter, update, leave};
