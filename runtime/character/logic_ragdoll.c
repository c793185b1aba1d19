/* logic_ragdoll.c: the physics ragdoll from the last pose, hanging from the stick while
 * held; without physics the pose held (see logic_ragdoll.h). */
#include "logic_ragdoll.h"

#include <math.h>
#include <string.h>

#include "pp_character_internal.h"

static pp_result enter(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vp;
    pp_ragdoll_logic_state *s = (pp_ragdoll_logic_state *)vs;
    pp_character *ch = f->character;
    s->released_time = 0.0f;
    ch->settled = ch->face_up = ch->face_down = false;
    s->grabbed = false;
    memcpy(ch->pose, ch->local, sizeof(pp_transform) * ch->joint_count);
#ifdef PP_HAVE_PHYSICS
    if (ch->ragdoll) {
        /* from this pose with its velocities: the finite difference to the last frame */
        pp_transform now_root = pp_character_root_transform(ch);
        pp_ragdoll_enter_desc e;
        memset(&e, 0, sizeof e);
        e.joint_count = ch->joint_count;
        e.local = ch->local;
        e.local_prev_or_null = ch->has_prev_pose ? ch->prev_local : NULL;
        e.world_or_null = &now_root;
        e.world_prev_or_null = ch->has_prev_pose ? &ch->prev_root : NULL;
        e.dt = f->dt;
        if (pp_ragdoll_enter(ch->ragdoll, &e, NULL) != PP_OK) ch->ragdoll_failed = true;
        else ch->ragdoll_failed = false;
    }
#endif
    return PP_OK;
}

static pp_result update(void *vs, const void *vp, pp_logic_frame *f) {
    pp_ragdoll_logic_state *s = (pp_ragdoll_logic_state *)vs;
    const pp_sm_ragdoll_params *rp = (const pp_sm_ragdoll_params *)vp;
    pp_character *ch = f->character;
    const pp_stick_output so = ch->so;
    const bool held = so.held;
    const float dt = f->dt;
#ifdef PP_HAVE_PHYSICS
    if (ch->ragdoll && !ch->ragdoll_failed) {
        pp_result pr = PP_OK;
        if (held && rp->hang_from_grab) {
            if (!s->grabbed) {
                pr = pp_ragdoll_grab(ch->ragdoll, so.grab_point, -1, NULL);
                s->grabbed = pr == PP_OK;
            }
            if (s->grabbed) pr = pp_ragdoll_set_target(ch->ragdoll, so.grab_point, NULL);
        } else if (s->grabbed) {
            pp_ragdoll_release(ch->ragdoll);
            s->grabbed = false;
        }
        if (pr == PP_OK) pr = pp_ragdoll_advance(ch->ragdoll, dt, NULL, NULL);
        if (pr == PP_OK) pr = pp_ragdoll_read_pose(ch->ragdoll, NULL, ch->pose, ch->joint_count, NULL);
        pp_ragdoll_state rs;
        pp_ragdoll_get_state(ch->ragdoll, &rs);
        ch->settled = pr == PP_OK && rs.settled;
        ch->face_up = rs.facing == PP_RAGDOLL_FACING_UP;
        ch->face_down = rs.facing == PP_RAGDOLL_FACING_DOWN;
        if (pr != PP_OK) ch->ragdoll_failed = true;   /* diverged: hold the last pose */
        return PP_OK;
    }
#endif
    /* no physics in this build (or it failed): hold the last pose, hang from the stick,
     * settle after settle_time released, lying face up */
    if (held && rp->hang_from_grab) {
        f->root.x = so.target.x;
        f->root.z = so.target.z;
        f->root.y = ch->stick.desc.floor_y;
        s->released_time = 0.0f;
    } else {
        s->released_time += dt;
    }
    ch->settled = s->released_time >= rp->settle_time;
    ch->face_up = ch->settled;
    ch->face_down = false;
    return PP_OK;
}

static void leave(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vs;
    (void)vp;
    (void)f;
}

const pp_logic pp_logic_ragdoll = {"ragdoll", sizeof(pp_ragdoll_logic_state), enter, update, leave};
