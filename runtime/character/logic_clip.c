/* logic_clip.c: one clip, looped or once (see logic_clip.h). */
#include "logic_clip.h"

#include <math.h>
#include <string.h>

#include "pp_character_internal.h"

static pp_result enter(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vp;
    (void)f;
    ((pp_clip_logic_state *)vs)->clip_time = 0.0f;
    return PP_OK;
}

static pp_result update(void *vs, const void *vp, pp_logic_frame *f) {
    pp_clip_logic_state *s = (pp_clip_logic_state *)vs;
    const pp_sm_clip_params *cp = (const pp_sm_clip_params *)vp;
    pp_character *ch = f->character;
    const state_bind *b = &ch->def->states[f->state];
    const float dt = f->dt;
    s->clip_time += dt * cp->speed;
    float ratio = b->clip->duration > 0.0f ? s->clip_time / b->clip->duration : 1.0f;
    if (!cp->loop && ratio >= 1.0f) { ratio = 1.0f; ch->clip_finished = true; }
    pp_character_sample_clip(b->clip, ratio, ch->pose, ch->joint_count);
    return PP_OK;
}

static void leave(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vs;
    (void)vp;
    (void)f;
}

const pp_logic pp_logic_clip = {"clip", sizeof(pp_clip_logic_state), enter, update, leave};
