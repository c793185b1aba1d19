/* pp_motion.c: output continuity (pops, spins) against the clips' own speeds and
 * accelerations. */
#include "pp_motion.h"

#include "pp_clip.h"
#include "pp_pose.h"
#include "pp_sm.h"

#include <math.h>
#include <string.h>

static float len3(pp_vec3 v) { return sqrtf(v.x * v.x + v.y * v.y + v.z * v.z); }

/* The orthonormalised axes of m's linear part, rotated by q (identity: q = 0,0,0,1). */
static void axes_of(const pp_mat4 *m, pp_quat q, pp_vec3 out[3]) {
    for (int c = 0; c < 3; ++c) {
        pp_vec3 a = pp_v3(m->m[4 * c], m->m[4 * c + 1], m->m[4 * c + 2]);
        const float l = len3(a);
        out[c] = pp_quat_rotate(q, l > 1e-12f ? pp_v3_scale(a, 1.0f / l) : a);
    }
}

/* The angle between two sets of axes (radians). */
static float axes_angle(const pp_vec3 a[3], const pp_vec3 b[3]) {
    const float tr = pp_v3_dot(a[0], b[0]) + pp_v3_dot(a[1], b[1]) + pp_v3_dot(a[2], b[2]);
    const float c = (tr - 1.0f) * 0.5f;
    return acosf(c > 1.0f ? 1.0f : (c < -1.0f ? -1.0f : c));
}

/* The body joint whose turning the check measures: the first joint that is not a
 * ground-level root (the pelvis of a rig with a ground root, else the root itself). */
static uint32_t body_joint_of(const pp_skeleton *sk, const pp_mat4 *rest_model) {
    float top = 0.0f;
    for (uint32_t j = 0; j < sk->joint_count; ++j) top = fmaxf(top, pp_mat4_translation(&rest_model[j]).y);
    for (uint32_t j = 0; j < sk->joint_count; ++j)
        if (!(sk->parents[j] < 0 && fabsf(pp_mat4_translation(&rest_model[j]).y) < 0.1f * top)) return j;
    return 0;
}

pp_result pp_motion_reference_of_pack(const pp_pack *pack, float dt, const pp_allocator *allocator_or_null,
                                      pp_motion_reference *out, pp_diag *diag) {
    if (!(dt > 1e-5f && dt <= 0.5f))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "motion reference: dt %g outside (1e-5, 0.5]",
                           (double)dt);
    const pp_skeleton *sk = pp_pack_skeleton(pack);
    const uint32_t n = sk->joint_count;
    const pp_allocator a = pp_allocator_resolve(allocator_or_null);
    pp_transform *local = (pp_transform *)pp_alloc(&a, sizeof(pp_transform) * n, 16);
    pp_mat4 *model = (pp_mat4 *)pp_alloc(&a, sizeof(pp_mat4) * n, 16);
    pp_vec3 *hist = (pp_vec3 *)pp_alloc(&a, sizeof(pp_vec3) * n * 3, 16);
    pp_vec3 axes[2][3];
    if (!local || !model || !hist) {
        pp_free(&a, local);
        pp_free(&a, model);
        pp_free(&a, hist);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "motion reference: out of memory");
    }
    pp_motion_reference r;
    memset(&r, 0, sizeof r);
    r.speed_clip = r.accel_clip = r.turn_clip = -1;
    {
        pp_local_to_model_job lj = {sk, sk->rest, model, n, NULL};
        r.body_joint = pp_local_to_model_run(&lj) == PP_OK ? body_joint_of(sk, model) : 0;
    }
    for (uint32_t c = 0; c < pp_pack_clip_count(pack); ++c) {
        const pp_clip *clip = pp_pack_clip(pack, c);
        if (!clip || clip->frame_count < 2 || !(clip->duration > 0.0f)) continue;
        const bool loop = (clip->flags & PP_CLIP_LOOP) != 0;
        /* a loop is sampled two frames past its seam so the seam is measured too */
        const uint32_t steps = (uint32_t)floorf(clip->duration / dt) + 1u + (loop ? 2u : 0u);
        for (uint32_t k = 0; k < steps; ++k) {
            float t = (float)k * dt;
            if (!loop && t > clip->duration) t = clip->duration;
            pp_sample_job sj = {clip, t / clip->duration, local, n};
            pp_local_to_model_job lj = {sk, local, model, n, NULL};
            if (pp_sample_run(&sj) != PP_OK || pp_local_to_model_run(&lj) != PP_OK) break;
            axes_of(&model[r.body_joint], pp_quat_identity(), axes[k & 1u]);
            if (k >= 1) {
                float w = axes_angle(axes[0], axes[1]) / dt;
                if (w > r.body_turn) { r.body_turn = w; r.turn_clip = (int32_t)c; }
            }
            pp_vec3 *p0 = hist + (size_t)(k % 3u) * n, *p1 = hist + (size_t)((k + 2u) % 3u) * n,
                    *p2 = hist + (size_t)((k + 1u) % 3u) * n;
            for (uint32_t j = 0; j < n; ++j) {
                p0[j] = pp_mat4_translation(&model[j]);
                if (k >= 1) {
                    float s = len3(pp_v3_sub(p0[j], p1[j])) / dt;
                    if (s > r.joint_speed) { r.joint_speed = s; r.speed_clip = (int32_t)c; r.speed_joint = j; }
                }
                if (k >= 2) {
                    pp_vec3 d = pp_v3_add(pp_v3_sub(p0[j], pp_v3_scale(p1[j], 2.0f)), p2[j]);
                    float acc = len3(d) / (dt * dt);
                    if (acc > r.joint_accel) { r.joint_accel = acc; r.accel_clip = (int32_t)c; r.accel_joint = j; }
                }
            }
        }
    }
    pp_free(&a, local);
    pp_free(&a, model);
    pp_free(&a, hist);
    *out = r;
    return PP_OK;
}

pp_result pp_motion_check_init(pp_motion_check *m, const pp_character_def *def, const pp_allocator *allocator_or_null) {
    memset(m, 0, sizeof *m);
    m->allocator_ = pp_allocator_resolve(allocator_or_null);
    m->def = def;
    m->joint_count = pp_character_def_skeleton(def)->joint_count;
    const size_t bytes = sizeof(pp_vec3) * ((size_t)m->joint_count + 1u);
    m->p1 = (pp_vec3 *)pp_alloc(&m->allocator_, bytes, 16);
    m->p2 = (pp_vec3 *)pp_alloc(&m->allocator_, bytes, 16);
    m->m1 = (pp_vec3 *)pp_alloc(&m->allocator_, bytes, 16);
    m->placement = (bool *)pp_alloc(&m->allocator_, (size_t)m->joint_count + 1u, 16);
    pp_mat4 *model = (pp_mat4 *)pp_alloc(&m->allocator_, sizeof(pp_mat4) * ((size_t)m->joint_count + 1u), 16);
    if (!m->p1 || !m->p2 || !m->m1 || !m->placement || !model) {
        pp_free(&m->allocator_, model);
        return PP_ERR_OUT_OF_MEMORY;
    }
    /* a skeleton root at ground level (far below the highest joint at rest) carries the
     * placement, not the body: it is measured with the root */
    const pp_skeleton *sk = pp_character_def_skeleton(def);
    pp_local_to_model_job lj = {sk, sk->rest, model, m->joint_count, NULL};
    float top = 0.0f;
    const bool ok = pp_local_to_model_run(&lj) == PP_OK;
    for (uint32_t j = 0; ok && j < m->joint_count; ++j) top = fmaxf(top, pp_mat4_translation(&model[j]).y);
    for (uint32_t j = 0; j < m->joint_count; ++j)
        m->placement[j] = ok && sk->parents[j] < 0 && fabsf(pp_mat4_translation(&model[j]).y) < 0.1f * top;
    m->body_joint = ok ? body_joint_of(sk, model) : 0;
    pp_free(&m->allocator_, model);
    return PP_OK;
}

static bool is_ragdoll(const pp_character_def *def, uint32_t state) {
    const pp_sm_state_info *st = pp_sm_def_state(pp_character_def_sm(def), state);
    return st && st->logic == PP_SM_LOGIC_RAGDOLL;
}

static void keep(pp_motion_peak *p, float v, const pp_character_frame *f, uint32_t joint) {
    if (v > p->value) {
        p->value = v;
        p->time = f->time;
        p->state = f->state;
        p->joint = joint;
    }
}

static void merge(pp_motion_peaks *into, const pp_motion_peaks *frame, const pp_character_frame *f) {
    keep(&into->speed, frame->speed.value, f, frame->speed.joint);
    keep(&into->accel, frame->accel.value, f, frame->accel.joint);
    keep(&into->root_speed, frame->root_speed.value, f, frame->root_speed.joint);
    keep(&into->root_accel, frame->root_accel.value, f, frame->root_accel.joint);
    keep(&into->body_turn, frame->body_turn.value, f, frame->body_turn.joint);
    into->frames++;
}

pp_result pp_motion_check_add(pp_motion_check *m, const pp_character_frame *f, float dt) {
    if (!(dt > 0.0f) || f->joint_count != m->joint_count || !m->p1 || !m->p2 || !m->m1 || !m->placement) return PP_ERR_INVALID_ARGUMENT;
    const uint32_t n = m->joint_count;
    pp_motion_summary *s = &m->summary;
    if (m->have > 0 && fabsf(dt - m->last_dt) > 1e-6f * dt) m->have = m->have_root = 0;   /* a gap: start again */
    if (m->have > 0 && f->state_changed && is_ragdoll(m->def, m->last_state)) m->have_root = 0;
    if (m->have > 0 && f->state_changed) {
        if (s->change_count < PP_MOTION_MAX_CHANGES) {
            pp_motion_change *c = &s->changes[s->change_count];
            memset(c, 0, sizeof *c);
            c->from = m->last_state;
            c->to = f->state;
            c->time = f->time;
        }
        s->change_count++;
        m->window_left = PP_MOTION_WINDOW;
    }
    /* this frame's peaks: joints, then the root (index n). A joint's speed is taken in
     * the character's frame (the root's position and heading: the body's own motion, as
     * in the clips; in locomotion the stick carries and turns the root), its
     * acceleration as it is in the world (a root that pops shows there too). */
    pp_motion_peaks fr;
    memset(&fr, 0, sizeof fr);
    const pp_quat to_model = pp_quat_conjugate(f->root_rotation);
    {
        pp_vec3 axes[3];
        axes_of(&f->world[m->body_joint], to_model, axes);
        if (m->have_root >= 1 && m->have >= 1) keep(&fr.body_turn, axes_angle(axes, m->body_axes) / dt, f, m->body_joint);
        memcpy(m->body_axes, axes, sizeof axes);
    }
    for (uint32_t j = 0; j <= n; ++j) {
        const bool root = j == n || m->placement[j];
        const pp_vec3 p = j == n ? f->root_position : pp_mat4_translation(&f->world[j]);
        const uint32_t have = root ? m->have_root : m->have;
        const uint32_t id = j < n ? j : PP_MOTION_ROOT;
        const pp_vec3 mp = root ? p : pp_quat_rotate(to_model, pp_v3_sub(p, f->root_position));
        /* the character's frame moves with the placement: after a ragdoll, from the
         * second frame on */
        if (m->have_root >= 1 && have >= 1) {
            const pp_vec3 d = root ? pp_v3_sub(p, m->p1[j]) : pp_v3_sub(mp, m->m1[j]);
            keep(root ? &fr.root_speed : &fr.speed, len3(d) / dt, f, id);
        }
        m->m1[j] = mp;
        if (have >= 2) {
            float acc = len3(pp_v3_add(pp_v3_sub(p, pp_v3_scale(m->p1[j], 2.0f)), m->p2[j])) / (dt * dt);
            keep(root ? &fr.root_accel : &fr.accel, acc, f, id);
        }
        m->p2[j] = m->p1[j];
        m->p1[j] = p;
    }
    if (m->have >= 2) {
        merge(is_ragdoll(m->def, f->state) ? &s->ragdoll : &s->animated, &fr, f);
        if (m->window_left > 0 && s->change_count > 0 && s->change_count <= PP_MOTION_MAX_CHANGES)
            merge(&s->changes[s->change_count - 1].peaks, &fr, f);
    }
    if (m->window_left > 0) m->window_left--;
    if (m->have < 2) m->have++;
    if (m->have_root < 2) m->have_root++;
    m->last_dt = dt;
    m->last_state = f->state;
    return PP_OK;
}

void pp_motion_check_finish(const pp_motion_check *m, pp_motion_summary *out) { *out = m->summary; }

void pp_motion_check_free(pp_motion_check *m) {
    pp_free(&m->allocator_, m->p1);
    pp_free(&m->allocator_, m->p2);
    pp_free(&m->allocator_, m->m1);
    pp_free(&m->allocator_, m->placement);
    m->p1 = m->p2 = m->m1 = NULL;
    m->placement = NULL;
}
