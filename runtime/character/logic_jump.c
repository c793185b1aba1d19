/* logic_jump.c: anticipation, take-off on the stick's motion, the air arc, landing (see
 * logic_jump.h and pp_character.h, "jump"). */
#include "logic_jump.h"

#include <math.h>
#include <string.h>

#include "pp_character_internal.h"

#define JUMP_MIN_ARC_TIME 0.3f  /* s: mid_jump's ratio runs 0 -> 1 no faster than this */

enum { JUMP_ANTICIPATION = 0, JUMP_AIR = 1, JUMP_LANDING = 2, JUMP_DONE = 3 };

static pp_result enter(void *vs, const void *vp, pp_logic_frame *f) {
    pp_jump_logic_state *s = (pp_jump_logic_state *)vs;
    const pp_sm_jump_params *jp = (const pp_sm_jump_params *)vp;
    pp_character *ch = f->character;
    s->clip_time = 0.0f;
    s->stage = JUMP_ANTICIPATION;
    s->stage_blend_pending = 0.0f;
    ch->fault = PP_JUMP_OK;
    ch->jump_landed = false;
    memset(&s->desc, 0, sizeof s->desc);
    s->desc.max_turn_deg = jp->max_turn_deg;
    s->desc.turn_min_speed = jp->turn_min_speed;
    s->desc.stop_speed = jp->stop_speed;
    s->desc.stop_time = jp->stop_time;
    s->desc.hysteresis = jp->hysteresis;
    return PP_OK;
}

static pp_result update(void *vs, const void *vp, pp_logic_frame *f) {
    pp_jump_logic_state *s = (pp_jump_logic_state *)vs;
    const pp_sm_jump_params *jp = (const pp_sm_jump_params *)vp;
    pp_character *ch = f->character;
    const uint32_t state = f->state;
    const float dt = f->dt;
    const state_bind *b = &ch->def->states[state];
    const float ground_y = ch->stick.desc.floor_y + ch->standing_height;
    const pp_vec3 tgt = ch->so.held ? ch->so.target : pp_v3_add(f->root, pp_v3(0, ch->standing_height, 0));
    const pp_vec3 vel = ch->so.held ? ch->so.velocity : pp_v3(0, 0, 0);
    s->clip_time += dt;
    if (s->stage_blend_pending > 0.0f) {
        f->start_blend = s->stage_blend_pending;   /* the character starts it after this update */
        s->stage_blend_pending = 0.0f;
    }
    switch (s->stage) {
    case JUMP_ANTICIPATION:
        pp_character_sample_clip(b->clip2, b->clip2->duration > 0 ? s->clip_time / b->clip2->duration : 0.0f, ch->pose,
                    ch->joint_count);
        if (s->clip_time >= jp->anticipation) {
            pp_jump_begin(&s->jump, &s->desc, tgt, vel);
            s->takeoff_root = f->root;
            s->takeoff_y = tgt.y;
            s->air_time = 0.0f;
            s->stage = JUMP_AIR;
            /* the next frame samples mid_jump: its pose blends in while the root rises
             * onto the stick (return_time), not faster: the squat's arms and legs swing
             * into the air pose, and in stage_blend alone that is a pop */
            s->stage_blend_pending = fmaxf(jp->stage_blend, jp->return_time);
        }
        break;
    case JUMP_AIR: {
        pp_jump_frame jf;
        s->air_time += dt;
        if (pp_jump_update(&s->jump, tgt, vel, ground_y, dt, &jf) != PP_OK) break;
        ch->fault = jf.fault;
        float apex = jf.apex.y > s->takeoff_y + 1e-3f ? jf.apex.y : s->takeoff_y + 1e-3f;
        float ratio;
        if (!jf.descending) ratio = 0.5f * pp_clampf((tgt.y - s->takeoff_y) / (apex - s->takeoff_y), 0.0f, 1.0f);
        else ratio = 0.5f + 0.5f * pp_clampf(1.0f - (tgt.y - ground_y) / fmaxf(s->jump.max_y - ground_y, 1e-3f), 0.0f, 1.0f);
        /* the arc only moves forward, and at most through the whole clip in JUMP_MIN_ARC_TIME:
         * the apex fitted from the first few air frames is noisy and would flick the pose */
        if (s->air_time <= dt) s->ratio = 0.0f;
        float step = dt / JUMP_MIN_ARC_TIME;
        s->ratio = pp_clampf(ratio, s->ratio, s->ratio + step);
        pp_character_sample_clip(b->clip, s->ratio, ch->pose, ch->joint_count);
        /* from where the squat left the root onto the stick in return_time, height too:
         * at take-off the stick is already well above the ground (it rose through the
         * anticipation), and following it at once would lift the body in one frame */
        float w = jp->return_time > 0.0f ? pp_character_smoothstep01(s->air_time / jp->return_time) : 1.0f;
        f->root.x = s->takeoff_root.x + (tgt.x - s->takeoff_root.x) * w;
        f->root.z = s->takeoff_root.z + (tgt.z - s->takeoff_root.z) * w;
        const float air_y = ch->stick.desc.floor_y + fmaxf(0.0f, tgt.y - ground_y);
        f->root.y = s->takeoff_root.y + (air_y - s->takeoff_root.y) * w;
        if (jf.landed && ch->fault == PP_JUMP_OK) {
            s->stage = JUMP_LANDING;
            /* the air pose (arms up) blends into the landing crouch over the landing, not
             * in stage_blend: that swings the arms down in a few frames */
            s->stage_blend_pending = fmaxf(jp->stage_blend, jp->landing_time);
            s->clip_time = 0.0f;
        }
        break;
    }
    case JUMP_LANDING:
    case JUMP_DONE:
        pp_character_sample_clip(b->clip2, b->clip2->duration > 0 ? s->clip_time / b->clip2->duration : 0.0f, ch->pose,
                    ch->joint_count);
        f->root.x = tgt.x;
        f->root.z = tgt.z;
        f->root.y = ch->stick.desc.floor_y;
        if (s->clip_time >= jp->landing_time) {
            s->stage = JUMP_DONE;
            ch->jump_landed = true;
        }
        break;
    default: break;
    }
    return PP_OK;
}

/* Leaving the jump clears its signals: the next state starts with a valid, unlanded jump. */
static void leave(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vs;
    (void)vp;
    f->character->fault = PP_JUMP_OK;
    f->character->jump_landed = false;
}

const pp_logic pp_logic_jump = {"jump", sizeof(pp_jump_logic_state), enter, update, leave};
