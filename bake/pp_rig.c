/* pp_rig.c: feet and facing of a character the user brings (see pp_rig.h). */
#include "pp_rig.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pp_bake.h"
#include "pp_import.h"
#include "pp_input.h"
#include "pp_pose.h"

static const float PI_F = 3.14159265358979f;

const char *pp_facing_name(pp_facing f) {
    switch (f) {
    case PP_FACING_NONE: return "none";
    case PP_FACING_PZ: return "+z";
    case PP_FACING_NZ: return "-z";
    case PP_FACING_PX: return "+x";
    case PP_FACING_NX: return "-x";
    default: return "diagonal";
    }
}

pp_facing pp_facing_of(pp_vec3 d) {
    float len = sqrtf(d.x * d.x + d.z * d.z);
    if (!(len > 1e-9f)) return PP_FACING_NONE;
    const float c30 = 0.8660254f;
    float x = d.x / len, z = d.z / len;
    if (z >= c30) return PP_FACING_PZ;
    if (z <= -c30) return PP_FACING_NZ;
    if (x >= c30) return PP_FACING_PX;
    if (x <= -c30) return PP_FACING_NX;
    return PP_FACING_OTHER;
}

float pp_facing_yaw(pp_facing f) {
    /* Ry(t) maps (x, z) to (x cos t + z sin t, -x sin t + z cos t) */
    switch (f) {
    case PP_FACING_NZ: return PI_F;
    case PP_FACING_PX: return -0.5f * PI_F;
    case PP_FACING_NX: return 0.5f * PI_F;
    default: return 0.0f;
    }
}

void pp_rig_info_free(pp_rig_info *info) {
    if (!info) return;
    free(info->clips);
    memset(info, 0, sizeof *info);
}

/* ---- the turn ----------------------------------------------------------------------- */

static void turn_transform(pp_transform *t, pp_quat q) {
    t->rotation = pp_quat_normalize(pp_quat_mul(q, t->rotation));
    t->translation = pp_quat_rotate(q, t->translation);
}

void pp_rig_turn(pp_imported *imp, float yaw) {
    if (!imp || yaw == 0.0f) return;
    const pp_quat q = pp_quat_axis_angle(pp_v3(0, 1, 0), yaw);
    pp_skeleton *sk = &imp->skeleton;
    const uint32_t jc = sk->joint_count;
    /* the importer owns every array it points to: the views are const for the runtime */
    pp_transform *rest = (pp_transform *)(uintptr_t)sk->rest;
    for (uint32_t j = 0; j < jc; ++j)
        if (sk->parents[j] < 0) turn_transform(&rest[j], q);
    if (sk->inverse_bind) {
        /* model' = R model: IBM' = IBM R^-1 keeps every skinning matrix J' IBM' = R J IBM R^-1 */
        pp_transform inv_t = pp_transform_identity();
        inv_t.rotation = pp_quat_conjugate(q);
        pp_mat4 rinv = pp_mat4_from_transform(&inv_t);
        pp_mat4 *ibm = (pp_mat4 *)(uintptr_t)sk->inverse_bind;
        for (uint32_t j = 0; j < jc; ++j) {
            pp_mat4 o;
            pp_mat4_mul(&o, &ibm[j], &rinv);
            ibm[j] = o;
        }
    }
    for (uint32_t c = 0; c < imp->clip_count; ++c) {
        pp_clip *cl = &imp->clips[c];
        if (cl->joint_count != jc || !cl->frames) continue;
        pp_transform *fr = (pp_transform *)(uintptr_t)cl->frames;
        for (uint32_t f = 0; f < cl->frame_count; ++f)
            for (uint32_t j = 0; j < jc; ++j)
                if (sk->parents[j] < 0) turn_transform(&fr[(size_t)f * jc + j], q);
        if (cl->root_motion) {
            pp_root_sample *rm = (pp_root_sample *)(uintptr_t)cl->root_motion;
            for (uint32_t f = 0; f < cl->frame_count; ++f) rm[f].position = pp_quat_rotate(q, rm[f].position);
        }
    }
    for (uint32_t i = 0; i < imp->mesh_count; ++i) {
        pp_mesh *me = &imp->meshes[i];
        for (uint32_t v = 0; v < me->vertex_count; ++v) {
            if (me->positions) {
                pp_vec3 p = pp_quat_rotate(q, pp_v3(me->positions[3 * v], me->positions[3 * v + 1], me->positions[3 * v + 2]));
                me->positions[3 * v] = p.x;
                me->positions[3 * v + 1] = p.y;
                me->positions[3 * v + 2] = p.z;
            }
            if (me->normals) {
                pp_vec3 n = pp_quat_rotate(q, pp_v3(me->normals[3 * v], me->normals[3 * v + 1], me->normals[3 * v + 2]));
                me->normals[3 * v] = n.x;
                me->normals[3 * v + 1] = n.y;
                me->normals[3 * v + 2] = n.z;
            }
        }
    }
}

/* ---- feet --------------------------------------------------------------------------- */

/* In a directional space (an axis fed stick_forward or stick_lateral) only the clips on
 * its forward line walk forwards: the points with the lateral coordinates of the point
 * furthest along stick_forward, except the rearmost of them (the backwards walk). 1 for
 * those, 0 for the strafes and the backwards walk (they show the feet, but are no
 * evidence of the facing). */
static int walks_forward(const pp_manifest_blend_space *bs, uint32_t p) {
    int fwd = -1, dir = 0;
    for (uint32_t a = 0; a < bs->dim; ++a) {
        if (bs->axes[a].input == PP_INPUT_STICK_FORWARD && fwd < 0) fwd = (int)a;
        dir |= pp_input_is_velocity_component((pp_input)bs->axes[a].input);
    }
    if (!dir) return 1;
    if (fwd < 0) return 0;
    uint32_t top = 0;
    for (uint32_t q = 1; q < bs->point_count; ++q)
        if (bs->points[q].at[fwd] > bs->points[top].at[fwd]) top = q;
    float rear = bs->points[top].at[fwd];
    int on_line_p = 1;
    for (uint32_t q = 0; q < bs->point_count; ++q) {
        int on = 1;
        for (uint32_t a = 0; a < bs->dim; ++a)
            if ((int)a != fwd && fabsf(bs->points[q].at[a] - bs->points[top].at[a]) > 1e-4f) on = 0;
        if (on && bs->points[q].at[fwd] < rear) rear = bs->points[q].at[fwd];
        if (q == p) on_line_p = on;
    }
    return on_line_p && bs->points[p].at[fwd] > rear + 1e-4f;
}

/* The clips that locomotion is made of: those placed in a blend space with a measured
 * axis (all clips when there is none). Writes a compact copy of their views. Flags: 1
 * locomotion (votes on the facing and is held to it), 2 no measured space (votes, not
 * held), 3 a directional space's strafe or backwards walk (feet only). */
static uint32_t locomotion_clips(const pp_manifest *m, const pp_imported *imp, pp_clip *out, int *flags) {
    uint32_t n = 0;
    for (uint32_t i = 0; i < imp->clip_count; ++i) flags[i] = 0;
    for (uint32_t s = 0; s < m->blend_space_count; ++s) {
        const pp_manifest_blend_space *bs = &m->blend_spaces[s];
        int measured = 0;
        for (uint32_t a = 0; a < bs->dim; ++a) measured |= bs->axes[a].kind == PP_MANIFEST_AXIS_MEASURED;
        if (!measured) continue;
        for (uint32_t p = 0; p < bs->point_count; ++p) {
            const uint32_t c = bs->points[p].clip;
            if (c >= imp->clip_count) continue;
            if (walks_forward(bs, p)) flags[c] = 1;
            else if (!flags[c]) flags[c] = 3;
        }
    }
    int any = 0;
    for (uint32_t i = 0; i < imp->clip_count; ++i) any |= flags[i];
    for (uint32_t i = 0; i < imp->clip_count; ++i) {
        /* no measured space: every clip shows the feet and votes on the facing (flag 2),
         * but none is held to the facing checks, which are about locomotion */
        if (!any) flags[i] = 2;
        if (flags[i]) out[n++] = imp->clips[i];
    }
    return n;
}

uint8_t *pp_rig_deform_mask(const pp_imported *imp) {
    const uint32_t jc = imp->skeleton.joint_count;
    if (!imp->mesh_count || !jc) return NULL;
    uint8_t *m = (uint8_t *)calloc(jc, 1);
    if (!m) return NULL;
    uint32_t any = 0;
    for (uint32_t i = 0; i < imp->mesh_count; ++i) {
        const pp_mesh *me = &imp->meshes[i];
        if (me->rigid_joint >= 0 && (uint32_t)me->rigid_joint < jc) { m[me->rigid_joint] = 1; ++any; }
        if (!me->joints || !me->weights) continue;
        for (uint32_t v = 0; v < me->vertex_count * 4u; ++v)
            if (me->weights[v] > 0.0f && me->joints[v] < jc) { m[me->joints[v]] = 1; ++any; }
    }
    if (!any) { free(m); return NULL; }
    return m;
}

static pp_result decide_feet(const pp_manifest *m, const pp_imported *imp, const pp_clip *loco, uint32_t loco_n,
                             pp_rig_info *out, pp_check_list *checks, pp_diag *diag) {
    const pp_skeleton *sk = &imp->skeleton;
    int32_t hints[2] = {imp->left_foot, imp->right_foot};
    if (hints[0] < 0 || hints[1] < 0) {
        int32_t gl, gr;
        pp_analysis_guess_feet(sk, &gl, &gr);
        if (hints[0] < 0) hints[0] = gl;
        if (hints[1] < 0) hints[1] = gr;
    }
    /* joints that move vertices (a rig's IK and control bones do not) */
    uint8_t *deform = pp_rig_deform_mask(imp);
    pp_result r = pp_analysis_detect_feet(sk, loco, loco_n, deform, hints, 2, &out->detected, diag);
    free(deform);
    if (r != PP_OK) return r;
    if (m->foot_count == 0) {
        out->foot_count = out->detected.count;
        memcpy(out->feet, out->detected.joints, sizeof out->feet);
        if (out->detected.legs_found > PP_MAX_FEET)
            pp_check_add(checks, "many-legs", 0,
                         "%u leg ends reach the ground; the bake uses %u of them (the runtime's limit): name the feet "
                         "with character.feet",
                         out->detected.legs_found, PP_MAX_FEET);
        if (out->foot_count == 0)
            pp_check_add(checks, "no-feet", 0,
                         "no foot found (no joint chain reaches the ground in the clips): name them with "
                         "character.feet; speeds then come from root motion only");
        return PP_OK;
    }
    out->feet_named = 1;
    for (uint32_t k = 0; k < m->foot_count; ++k) {
        int32_t j = -1;
        r = pp_bake_resolve_joint(m, sk, m->feet[k], m->feet_pos[k], "foot", &j, diag);
        if (r != PP_OK) return r;
        out->feet[out->foot_count++] = j;
    }
    /* a foot must come near the ground in the locomotion clips */
    pp_mat4 *scratch = (pp_mat4 *)malloc(sizeof(pp_mat4) * sk->joint_count);
    float *low = (float *)malloc(sizeof(float) * sk->joint_count);
    if (!scratch || !low) {
        free(scratch);
        free(low);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    }
    float ground = 0.0f;
    r = pp_analysis_joint_lows(sk, loco, loco_n, scratch, low, &ground, diag);
    const float limit = 0.15f * out->detected.height;
    for (uint32_t k = 0; r == PP_OK && k < out->foot_count; ++k) {
        const int32_t j = out->feet[k];
        const float above = low[j] - ground;
        if (!(above > limit)) continue;
        /* which detected foot lies on the same chain, if any */
        const char *hint = NULL;
        for (uint32_t d = 0; d < out->detected.count && !hint; ++d) {
            for (int32_t a = sk->parents[out->detected.joints[d]]; a >= 0; a = sk->parents[a])
                if (a == j) hint = sk->joint_names[out->detected.joints[d]];
        }
        char feet_found[400] = "";
        size_t used = 0;
        for (uint32_t d = 0; d < out->detected.count; ++d) {
            int w = snprintf(feet_found + used, sizeof feet_found - used, "%s'%.60s'", d ? ", " : "",
                             sk->joint_names[out->detected.joints[d]]);
            if (w > 0 && (size_t)w < sizeof feet_found - used) used += (size_t)w;
        }
        char where[240];
        if (m->feet_pos[k].line)
            snprintf(where, sizeof where, "%s:%d:%d: ", m->path, m->feet_pos[k].line, m->feet_pos[k].col);
        else
            where[0] = '\0';
        pp_check_add(checks, "foot-off-ground", 1,
                     "%sfoot '%s' never comes near the ground: its lowest point in the locomotion clips is %.3f m up "
                     "(%.0f%% of the character's %.2f m; a foot touches the ground); %s%s%s%s%s",
                     where, sk->joint_names[j], (double)above, 100.0 * (double)above / (double)out->detected.height,
                     (double)out->detected.height, hint ? "the joint below it that does is '" : "",
                     hint ? hint : "", hint ? "'; " : "", used ? "feet found in the clips: " : "no foot found in the clips",
                     used ? feet_found : "");
    }
    free(scratch);
    free(low);
    return r;
}

/* ---- facing ------------------------------------------------------------------------- */

static pp_facing rest_pose_facing(const pp_skeleton *sk, const int32_t *feet, uint32_t nf) {
    pp_mat4 *model = (pp_mat4 *)malloc(sizeof(pp_mat4) * sk->joint_count);
    if (!model) return PP_FACING_NONE;
    pp_local_to_model_job j = {sk, sk->rest, model, sk->joint_count, NULL};
    pp_facing f = PP_FACING_NONE;
    if (pp_local_to_model_run(&j) == PP_OK) {
        pp_vec3 sum = pp_v3(0, 0, 0);
        for (uint32_t k = 0; k < nf; ++k) {
            if (feet[k] < 0) continue;
            pp_vec3 a = pp_mat4_translation(&model[feet[k]]);
            for (uint32_t c = (uint32_t)feet[k] + 1; c < sk->joint_count; ++c) {
                if (sk->parents[c] != feet[k]) continue;
                pp_vec3 d = pp_v3_sub(pp_mat4_translation(&model[c]), a);
                float h = sqrtf(d.x * d.x + d.z * d.z);
                /* a toe points forward more than down */
                if (h > 0.5f * fabsf(d.y) && h > 1e-4f) sum = pp_v3_add(sum, pp_v3_scale(pp_v3(d.x, 0, d.z), 1.0f / h));
            }
        }
        f = pp_facing_of(sum);
    }
    free(model);
    return f;
}

static pp_result decide_facing(const pp_manifest *m, pp_imported *imp, const int *loco_flags, pp_rig_info *out,
                               pp_check_list *checks, pp_diag *diag) {
    const pp_skeleton *sk = &imp->skeleton;
    out->clip_count = imp->clip_count;
    out->clips = (pp_rig_clip *)calloc(imp->clip_count ? imp->clip_count : 1, sizeof(pp_rig_clip));
    if (!out->clips) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    pp_analysis_desc ad;
    memset(&ad, 0, sizeof ad);
    ad.skeleton = sk;
    ad.foot_count = out->foot_count;
    memcpy(ad.feet, out->feet, sizeof ad.feet);
    ad.contact_height = m->analysis.contact_height;
    ad.contact_speed = m->analysis.contact_speed;
    ad.min_contact = m->analysis.min_contact;
    const float moving = fmaxf(0.05f, 0.05f * out->detected.height);
    uint32_t votes[6] = {0};
    for (uint32_t i = 0; i < imp->clip_count; ++i) {
        pp_rig_clip *rc = &out->clips[i];
        rc->locomotion = loco_flags[i] == 1;
        pp_clip_analysis a;
        pp_diag ad_diag = {0};
        if (pp_analysis_run(&ad, &imp->clips[i], &a, &ad_diag) != PP_OK) continue;
        rc->travel_speed = a.travel_speed;
        rc->dir = a.travel_dir;
        rc->facing = a.travel_speed > moving ? pp_facing_of(a.travel_dir) : PP_FACING_NONE;
        if ((loco_flags[i] == 1 || loco_flags[i] == 2) && rc->facing != PP_FACING_NONE) votes[rc->facing]++;
    }
    out->rest_facing = rest_pose_facing(sk, out->feet, out->foot_count);
    /* the clips' verdict: the most common axis among moving locomotion clips */
    pp_facing found = PP_FACING_NONE;
    for (int f = PP_FACING_PZ; f <= PP_FACING_NX; ++f)
        if (votes[f] > (found == PP_FACING_NONE ? 0u : votes[found])) found = (pp_facing)f;
    out->forward_source = "clips";
    if (found == PP_FACING_NONE) {
        if (out->rest_facing >= PP_FACING_PZ && out->rest_facing <= PP_FACING_NX) {
            found = out->rest_facing;
            out->forward_source = "rest pose";
        } else {
            found = PP_FACING_PZ;
            out->forward_source = "default";
        }
    }
    pp_facing used = found;
    if (m->forward != PP_MANIFEST_FORWARD_AUTO) {
        used = (pp_facing)m->forward; /* the enums share their numbering */
        out->forward_source = "manifest";
    }
    /* every moving locomotion clip must walk that way */
    char loc[240] = "";
    if (m->forward_pos.line) snprintf(loc, sizeof loc, "%s:%d:%d: ", m->path, m->forward_pos.line, m->forward_pos.col);
    for (uint32_t i = 0; i < imp->clip_count; ++i) {
        const pp_rig_clip *rc = &out->clips[i];
        if (!rc->locomotion || rc->facing == PP_FACING_NONE || rc->facing == used) continue;
        const char *name = imp->clips[i].name ? imp->clips[i].name : "?";
        float deg = atan2f(rc->dir.x, rc->dir.z) * 180.0f / PI_F;
        if (rc->facing == PP_FACING_OTHER)
            pp_check_add(checks, "facing-diagonal", 1,
                         "clip '%s' travels at %.0f degrees from +Z (%.2f m/s), more than 30 degrees off every axis: "
                         "a straight locomotion clip walks along one axis (is it a strafe or a turn?)",
                         name, (double)deg, (double)rc->travel_speed);
        else if (m->forward != PP_MANIFEST_FORWARD_AUTO)
            pp_check_add(checks, "facing-mismatch", 1,
                         "%scharacter.forward is %s but clip '%s' walks %s (%.2f m/s, %.0f degrees from +Z): set "
                         "forward: %s or auto",
                         loc, pp_facing_name(used), name, pp_facing_name(rc->facing), (double)rc->travel_speed,
                         (double)deg, pp_facing_name(rc->facing));
        else
            pp_check_add(checks, "facing-disagree", 1,
                         "clip '%s' walks %s (%.2f m/s) but the other locomotion clips walk %s: the clips of one "
                         "character must face one way (a backwards clip? set character.forward to say which is right)",
                         name, pp_facing_name(rc->facing), (double)rc->travel_speed, pp_facing_name(used));
    }
    if (out->rest_facing != PP_FACING_NONE && out->rest_facing != PP_FACING_OTHER && found != PP_FACING_NONE &&
        strcmp(out->forward_source, "clips") == 0 && out->rest_facing != found)
        pp_check_add(checks, "facing-rest", 0,
                     "the rest pose's toes point %s but the clips walk %s: the clips decide (check the rig's toes)",
                     pp_facing_name(out->rest_facing), pp_facing_name(found));
    out->forward_found = used;
    out->yaw_applied = pp_facing_yaw(used);
    return PP_OK;
}

pp_result pp_rig_prepare(const pp_manifest *m, pp_imported *imp, pp_rig_info *out, pp_check_list *checks,
                         pp_diag *diag) {
    if (!m || !imp || !out) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "rig: NULL argument");
    memset(out, 0, sizeof *out);
    const uint32_t n = imp->clip_count;
    pp_clip *loco = (pp_clip *)malloc(sizeof(pp_clip) * (n ? n : 1));
    int *flags = (int *)malloc(sizeof(int) * (n ? n : 1));
    if (!loco || !flags) {
        free(loco);
        free(flags);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    }
    uint32_t loco_n = locomotion_clips(m, imp, loco, flags);
    pp_result r = decide_feet(m, imp, loco, loco_n, out, checks, diag);
    if (r == PP_OK) r = decide_facing(m, imp, flags, out, checks, diag);
    if (r == PP_OK && out->yaw_applied != 0.0f) {
        pp_rig_turn(imp, out->yaw_applied);
        if (!out->feet_named) {
            /* detected feet: order them again now that front is +Z and left is +X */
            loco_n = locomotion_clips(m, imp, loco, flags);
            int32_t hints[2] = {imp->left_foot, imp->right_foot};
            pp_feet_report again;
            uint8_t *deform = pp_rig_deform_mask(imp);
            pp_result rr = pp_analysis_detect_feet(&imp->skeleton, loco, loco_n, deform, hints, 2, &again, diag);
            free(deform);
            if (rr == PP_OK &&
                again.count == out->foot_count) {
                out->detected = again;
                memcpy(out->feet, again.joints, sizeof out->feet);
            }
        }
    }
    free(loco);
    free(flags);
    if (r != PP_OK) pp_rig_info_free(out);
    return r;
}
