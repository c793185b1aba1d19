/* logic_locomotion.c: the stick's ground speed and height through the lookup onto the
 * blend space, synchronised blend, stride matching, root and facing (see
 * logic_locomotion.h and pp_character.h, "locomotion"). */
#include "logic_locomotion.h"

#include <math.h>
#include <string.h>

#include "pp_character_internal.h"

/* Model-space position of foot k in the blend at phase (ch->aux as scratch): only the
 * foot's chain is blended, and the foot's origin is carried up it (scale, rotate,
 * translate). */
static pp_vec3 blend_joint_model(pp_character *ch, const pp_sync_clip *layers, uint32_t nl, float phase,
                                 const float *ratios, uint32_t k) {
    const pp_skeleton *sk = ch->def->skeleton;
    const uint32_t j = ch->def->feet[k];
    pp_sync_blend_job job = {sk, layers, nl, phase, ch->aux, ch->joint_count, ch->layers_sync, ratios};
    if (pp_sync_blend_joints_run(&job, ch->def->foot_chain[k], ch->def->foot_chain_len[k]) != PP_OK)
        return pp_v3(0, 0, 0);
    pp_vec3 p = ch->aux[j].translation;
    for (int32_t a = sk->parents[j]; a >= 0; a = sk->parents[a]) {
        const pp_transform *t = &ch->aux[a];
        p = pp_v3_add(pp_quat_rotate(t->rotation, pp_v3(p.x * t->scale.x, p.y * t->scale.y, p.z * t->scale.z)),
                      t->translation);
    }
    return p;
}

/* Stride matching (distance matching within the stance): in-place clips seldom move
 * the planted foot at a constant speed (real clips roll heel to toe; the root moves at
 * the stick's constant speed), so the phase step is warped to make the planted foot
 * travel, in model space, exactly the root's distance this frame. The foot moves for two
 * reasons: the phase step (scaled by the rate) and the change of the blend weights since
 * the last frame (while the speed changes, the same phase of another blend puts the foot
 * elsewhere); the rate solves |weight drift + rate * step| = travel. It stays within
 * [1/r, r] x the nominal step (r = lb->stride_match); without a planted foot (flight,
 * swing of both) the nominal step is kept. Averaged over a cycle the rate is the nominal
 * one when the mapping is speed-true. Two extra blends of the foot's chain per frame. */
static float stride_match(pp_character *ch, pp_locomotion_logic_state *s, const loco_bind *lb, const pp_sync_clip *layers, uint32_t nl,
                          float next, float travel) {
    float step = next - s->phase;
    if (step < 0.0f) step += 1.0f;
    if (!(step > 0.0f) || !(travel > 1e-6f)) return next;
    int best = -1;
    float best_vote = pp_sync_contact_threshold(ch->layers_sync);
    float rc[PP_SYNC_MAX_LAYERS], rn[PP_SYNC_MAX_LAYERS];
    pp_sync_ratios_markers(layers, ch->markers, nl, s->phase, ch->layers_sync, rc, NULL);
    for (uint32_t k = 0; k < ch->def->foot_count; ++k) {
        float v = pp_character_contact_vote(layers, nl, rc, ch->def->feet[k]);
        if (v > best_vote) { best_vote = v; best = (int)k; }
    }
    if (best < 0) return next;
    if (ch->def->foot_chain_len[best] >= FOOT_CHAIN_MAX) return next;   /* chain too deep: no matching */
    pp_sync_ratios_markers(layers, ch->markers, nl, next, ch->layers_sync, rn, NULL);
    pp_vec3 a = blend_joint_model(ch, layers, nl, s->phase, rc, (uint32_t)best);
    pp_vec3 b = blend_joint_model(ch, layers, nl, next, rn, (uint32_t)best);
    /* the foot moves by the phase step (b - a, scaled by the rate) and by the change of
     * the blend weights since the last frame (a - where it was): solve
     * |w + rate * s| = travel for the rate, w the weight term, s the step term */
    const float sx = b.x - a.x, sz = b.z - a.z;
    const float A = sx * sx + sz * sz;
    if (!(A > 1e-14f)) return next;
    float wx = 0.0f, wz = 0.0f;
    if (ch->has_prev_feet && ch->prev_foot_contact[best] && !ch->fading) {
        /* prev_foot_model is in world units (root frame): back to the pack's */
        wx = a.x - ch->prev_foot_model[best].x / ch->scale;
        wz = a.z - ch->prev_foot_model[best].z / ch->scale;
    }
    const float B = 2.0f * (wx * sx + wz * sz), C = wx * wx + wz * wz - travel * travel;
    const float disc = B * B - 4.0f * A * C;
    float rate = disc >= 0.0f ? (-B + sqrtf(disc)) / (2.0f * A) : -B / (2.0f * A);
    const float r = lb->stride_match;
    rate = pp_clampf(rate, 1.0f / r, r);
    float ph = s->phase + step * rate;
    return ph - floorf(ph);
}

/* Locomotion: u -> p -> weights -> synchronised blend. Fills frame fields and the layers. */
static pp_result update(void *vs, const void *vp, pp_logic_frame *lf) {
    (void)vp;
    pp_locomotion_logic_state *s = (pp_locomotion_logic_state *)vs;
    pp_character *ch = lf->character;
    const loco_bind *lb = &ch->def->locos[ch->def->states[lf->state].loco];
    const float dt = lf->dt;
    pp_character_frame *f = &ch->frame;
    pp_sync_clip *layers = ch->layers;
    pp_character_profile *prof = ch->profile;
    const bool held = ch->so.held;
    const float speed = held ? ch->so.ground_speed : 0.0f;
    const float height = held ? ch->so.height : ch->standing_height;
    const pp_lookup_table *t = lb->table;
    const uint32_t dim = lb->bs->dim;
    double t0 = pp_character_now(prof);
    float u[PP_LOOKUP_MAX_DIM] = {0}, p[PP_BLENDSPACE_MAX_DIM] = {0};
    /* the lookup, the baselines and stride matching work in the pack's units: a character
     * scaled by s moves s times as far for the same pose (pp_character_desc.scale) */
    const float inv_scale = 1.0f / ch->scale, speed_u = speed * inv_scale, height_u = height * inv_scale;
    /* every axis from its declared input (pp_input.h), in the pack's units */
    pp_input_frame in;
    const pp_input_source src = {held, pp_v3_scale(ch->so.velocity, inv_scale), ch->yaw, height_u,
                                 ch->def->standing_height, ch->so.ray_direction};
    pp_input_frame_compute(&src, &s->input_state, dt, &in);
    pp_input_axes_u(lb->inputs, dim, &in, u);
    float factor = 1.0f;
    bool inside = true;
    float up[PP_LOOKUP_MAX_DIM];
    memcpy(up, u, sizeof up);
    float weights[MAX_BS_POINTS];
    if (ch->mapping == PP_MAPPING_LOOKUP) {
        if (lb->border) {
            pp_border_projection proj;
            /* on the border within 1e-4 (normalised; e.g. standing still at a corner of
             * the region) counts as inside: no projection, no speed-up */
            if (pp_lookup_border_project(lb->border, u, &proj) == PP_OK && !proj.inside && proj.distance > 1e-4f) {
                memcpy(up, proj.u, sizeof up);
                factor = pp_input_speed_factor(lb->inputs, dim, u, proj.u, proj.speed_factor);
                inside = false;
            }
        }
        if (pp_lookup_query(t, up, p) != PP_OK) memset(p, 0, sizeof p);
        pp_blendspace_weights(lb->bs, p, weights, NULL);
    } else {
        for (uint32_t j = 0; j < dim; ++j) {
            if (t->axes[j].kind == PP_LOOKUP_AXIS_LINEAR) p[j] = pp_lookup_axis_linear_p(&t->axes[j], u[j]);
            else if ((int32_t)j != lb->speed_axis && t->u_max[j] > t->u_min[j]) /* a velocity component */
                p[j] = pp_clampf((u[j] - t->u_min[j]) / (t->u_max[j] - t->u_min[j]), 0.0f, 1.0f);
        }
        if (ch->mapping == PP_MAPPING_LINEAR) {
            if (lb->speed_axis >= 0 && lb->linear_u_max > 0.0f) {
                float ps = speed_u / lb->linear_u_max;
                if (ps > 1.0f) { factor = ps; inside = false; up[lb->speed_axis] = lb->linear_u_max; ps = 1.0f; }
                p[lb->speed_axis] = ps;
            }
            pp_blendspace_weights(lb->bs, p, weights, NULL);
        } else {
            float q[PP_BLENDSPACE_MAX_DIM], qp[PP_BLENDSPACE_MAX_DIM];
            memcpy(q, p, sizeof q);
            if (lb->speed_axis >= 0 && lb->clip_speed_max > 0.0f) q[lb->speed_axis] = speed_u / lb->clip_speed_max;
            pp_blendspace_weights(&lb->thresholds, q, weights, qp);
            if (lb->speed_axis >= 0 && lb->clip_speed_max > 0.0f) {
                float ps = qp[lb->speed_axis] * lb->clip_speed_max;
                if (speed_u > ps * 1.0001f && ps > 1e-4f) {
                    factor = pp_clampf(speed_u / ps, 1.0f, PP_LOOKUP_MAX_SPEED_FACTOR);
                    inside = false;
                    up[lb->speed_axis] = ps;
                }
            }
            memcpy(p, qp, sizeof p);
        }
    }
    if (ch->p_smoothing > 0.0f) {
        /* first-order low-pass on p (all mappings alike): the IDW with q = 7 is close to
         * piecewise constant, and a step in p is a step in the pose */
        if (!s->has_p) memcpy(s->p_smoothed, p, sizeof s->p_smoothed);
        const float a = 1.0f - expf(-dt / ch->p_smoothing);
        for (uint32_t j = 0; j < dim; ++j) s->p_smoothed[j] += (p[j] - s->p_smoothed[j]) * a;
        memcpy(p, s->p_smoothed, sizeof p);
        const pp_blendspace *wbs = lb->bs;
        float wp[PP_BLENDSPACE_MAX_DIM];
        memcpy(wp, p, sizeof wp);
        if (ch->mapping == PP_MAPPING_THRESHOLDS) wbs = &lb->thresholds;
        if (ch->mapping == PP_MAPPING_THRESHOLDS && lb->speed_axis >= 0 && lb->clip_speed_max > 0.0f)
            wp[lb->speed_axis] = p[lb->speed_axis];
        pp_blendspace_weights(wbs, wp, weights, NULL);
    }
    s->has_p = true;
    uint32_t nl = 0;
    for (uint32_t i = 0; i < lb->bs->point_count && nl < PP_SYNC_MAX_LAYERS; ++i)
        if (weights[i] > 1e-6f) {
            ch->markers[nl] = lb->markers[i];
            layers[nl++] = (pp_sync_clip){lb->clips[i], weights[i]};
        }
    ch->layer_count = nl;
    ch->layers_sync = (pp_sync_mode)t->sync;
    double t1 = pp_character_now(prof);
    if (prof) prof->seconds[PP_STAGE_LOOKUP] += t1 - t0;
    float next = pp_sync_advance(layers, nl, s->phase, dt, factor);
    if (lb->stride_match >= 1.0f && held && nl > 0) next = stride_match(ch, s, lb, layers, nl, next, speed_u * dt);
    s->phase = next;
    pp_sync_ratios_markers(layers, ch->markers, nl, s->phase, ch->layers_sync, ch->ratios, NULL);
    pp_sync_blend_job job = {ch->def->skeleton, layers, nl, s->phase, ch->pose, ch->joint_count, ch->layers_sync,
                             ch->ratios};
    if (nl == 0 || pp_sync_blend_run(&job) != PP_OK)
        memcpy(ch->pose, ch->def->skeleton->rest, sizeof(pp_transform) * ch->joint_count);
    if (prof) prof->seconds[PP_STAGE_BLEND] += pp_character_now(prof) - t1;
    /* root and facing */
    if (held) {
        lf->root.x = ch->so.target.x;
        lf->root.z = ch->so.target.z;
        if (speed > lb->facing_min_speed) {
            float want = atan2f(ch->so.velocity.x, ch->so.velocity.z);
            float d = pp_character_wrap_angle(want - lf->yaw);
            float step = lb->turn_rate * dt;
            lf->yaw = pp_character_wrap_angle(lf->yaw + pp_clampf(d, -step, step));
        }
    }
    lf->root.y = ch->stick.desc.floor_y;
    f->u[0] = speed;
    f->u[1] = height;
    f->u_projected[0] = lb->speed_axis >= 0 ? up[lb->speed_axis] * ch->scale : speed;
    f->u_projected[1] = lb->height_axis >= 0 ? up[lb->height_axis] * ch->scale : height;
    memcpy(f->p, p, sizeof f->p);
    f->p_dim = dim;
    f->speed_factor = factor;
    f->inside = inside;
    f->requested_speed = speed;
    return PP_OK;
}

static pp_result enter(void *vs, const void *vp, pp_logic_frame *lf) {
    (void)vp;
    (void)lf;
    ((pp_locomotion_logic_state *)vs)->has_p = false;   /* the phase carries over from the last visit */
    return PP_OK;
}

static void leave(void *vs, const void *vp, pp_logic_frame *lf) {
    (void)vs;
    (void)vp;
    (void)lf;
}

const pp_logic pp_logic_locomotion = {"locomotion", sizeof(pp_locomotion_logic_state), enter, update, leave};
