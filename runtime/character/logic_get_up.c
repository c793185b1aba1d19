/* logic_get_up.c: stand where the ragdoll lies and play the get-up clip of the side it
 * lies on, blending in from the ragdoll's pose (see logic_get_up.h). */
#include "logic_get_up.h"

#include <math.h>
#include <string.h>

#include "pp_character_internal.h"

#ifdef PP_HAVE_PHYSICS
/* World (or model, root_or_null NULL) position of joint j of local pose `local`, through
 * ch->world as scratch. */
static pp_vec3 joint_position(pp_character *ch, const pp_transform *local, uint32_t j) {
    pp_local_to_model_job job = {ch->def->skeleton, local, ch->world, ch->joint_count, NULL};
    if (pp_local_to_model_run(&job) != PP_OK) return pp_v3(0, 0, 0);
    return pp_mat4_translation(&ch->world[j]);
}

/* Where to stand the character to get up (false: nowhere, the ragdoll's placement is not
 * finite): the ragdoll's pelvis dropped to the floor, turned so that the get-up clip's
 * first frame lies along the body: its pelvis -> chest line (horizontal) onto the
 * ragdoll's, its pelvis onto the ragdoll's. A clip that starts upright, or a body that
 * lies along neither, keeps the ragdoll's ground frame (facing pelvis -> chest). Without
 * this a clip that lies head at -Z would sweep the body round on the floor while it
 * blends in. ch->pose and ch->world are scratch here (the frame overwrites both). */
static bool getup_placement(pp_character *ch, const pp_clip *gc, pp_transform *out) {
    pp_ragdoll_ground_frame(ch->ragdoll, out);
    if (!pp_isfinitef(out->translation.x) || !pp_isfinitef(out->translation.z)) return false;
    const pp_ragdoll_def *rd = ch->def->ragdoll;
    pp_ragdoll_body_info pelvis, chest;
    if (!gc || !pp_ragdoll_def_body(rd, (uint32_t)pp_ragdoll_def_root_body(rd), &pelvis) ||
        !pp_ragdoll_def_body(rd, (uint32_t)pp_ragdoll_def_chest_body(rd), &chest) || pelvis.joint == chest.joint ||
        pelvis.joint < 0 || chest.joint < 0)
        return true;
    const pp_transform id = pp_transform_identity();
    if (pp_ragdoll_read_pose(ch->ragdoll, &id, ch->pose, ch->joint_count, NULL) != PP_OK) return true;
    const pp_vec3 rp = joint_position(ch, ch->pose, (uint32_t)pelvis.joint);
    const pp_vec3 rc = joint_position(ch, ch->pose, (uint32_t)chest.joint);
    pp_character_sample_clip(gc, 0.0f, ch->pose, ch->joint_count);
    const pp_vec3 cp = joint_position(ch, ch->pose, (uint32_t)pelvis.joint);
    const pp_vec3 cc = joint_position(ch, ch->pose, (uint32_t)chest.joint);
    const pp_vec3 dr = pp_v3_sub(rc, rp), dc = pp_v3_sub(cc, cp);
    const float hr = hypotf(dr.x, dr.z), hc = hypotf(dc.x, dc.z);
    /* lying: the torso line is mostly horizontal, in the body and in the clip */
    if (!(hr > 0.5f * fabsf(dr.y)) || !(hc > 0.5f * fabsf(dc.y)) || hr < 1e-4f || hc < 1e-4f) return true;
    const float yaw = atan2f(dr.x, dr.z) - atan2f(dc.x, dc.z);
    const pp_quat q = pp_quat_axis_angle(pp_v3(0, 1, 0), yaw);
    const pp_vec3 off = pp_quat_rotate(q, pp_v3(cp.x, 0.0f, cp.z));
    if (!pp_isfinitef(yaw) || !pp_isfinitef(off.x) || !pp_isfinitef(off.z)) return true;
    out->rotation = q;
    out->translation = pp_v3(rp.x - off.x, out->translation.y, rp.z - off.z);
    return true;
}
#endif

static pp_result enter(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vp;
    pp_clip_logic_state *s = (pp_clip_logic_state *)vs;
    pp_character *ch = f->character;
    s->clip_time = 0.0f;
    const bool from_ragdoll = f->from_state < ch->def->state_count &&
                              ch->def->states[f->from_state].logic == PP_SM_LOGIC_RAGDOLL;
    (void)from_ragdoll;
    memcpy(ch->aux, ch->local, sizeof(pp_transform) * ch->joint_count);   /* the pose it blends in from */
#ifdef PP_HAVE_PHYSICS
    if (ch->ragdoll && from_ragdoll && !ch->ragdoll_failed) {
        /* stand the character where the ragdoll lies, turned so the get-up clip's first
         * frame lies along the body, and re-express the ragdoll's pose in that placement
         * so the blend does not pop */
        pp_transform g;
        if (getup_placement(ch, ch->face_down ? ch->def->states[f->state].clip2 : ch->def->states[f->state].clip, &g) &&
            pp_ragdoll_read_pose(ch->ragdoll, &g, ch->aux, ch->joint_count, NULL) == PP_OK) {
            f->root = pp_v3(g.translation.x, ch->stick.desc.floor_y, g.translation.z);
            f->yaw = 2.0f * atan2f(g.rotation.y, g.rotation.w);
            memcpy(ch->fade_from, ch->aux, sizeof(pp_transform) * ch->joint_count);
            memcpy(ch->fade_prev, ch->aux, sizeof(pp_transform) * ch->joint_count);
        }
    }
#endif
    return PP_OK;
}

static pp_result update(void *vs, const void *vp, pp_logic_frame *f) {
    pp_clip_logic_state *s = (pp_clip_logic_state *)vs;
    const pp_sm_get_up_params *gp = (const pp_sm_get_up_params *)vp;
    pp_character *ch = f->character;
    const state_bind *b = &ch->def->states[f->state];
    const float dt = f->dt;
    const pp_clip *gc = ch->face_down ? b->clip2 : b->clip;
    s->clip_time += dt;
    float ratio = gc->duration > 0.0f ? s->clip_time / gc->duration : 1.0f;
    if (ratio >= 1.0f) { ratio = 1.0f; ch->clip_finished = true; }
    pp_character_sample_clip(gc, ratio, ch->pose, ch->joint_count);
    if (gp->blend_in > 0.0f && s->clip_time < gp->blend_in)
        pp_character_blend2(ch, ch->aux, ch->pose, pp_character_smoothstep01(s->clip_time / gp->blend_in), ch->pose);
    return PP_OK;
}

static void leave(void *vs, const void *vp, pp_logic_frame *f) {
    (void)vs;
    (void)vp;
    (void)f;
}

const pp_logic pp_logic_get_up = {"get_up", sizeof(pp_clip_logic_state), enter, update, leave};
