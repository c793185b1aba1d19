/* pp_clip.c: sampling clips, root motion, clip validation. */
#include "pp_clip.h"

#include <string.h>

/* x - floor(x) in [0,1) (guards the x = -tiny case where the difference rounds to 1). */
static float wrap01(float x) {
    float f = x - floorf(x);
    return f < 1.0f ? f : 0.0f;
}

static float clip_ratio(const pp_clip *clip, float ratio) {
    if (clip->flags & PP_CLIP_LOOP) return wrap01(ratio);
    return pp_clampf(ratio, 0.0f, 1.0f);
}

/* Frame bracket of ratio r in [0,1]: frames i0, i0 + 1 (or i0 twice for 1-frame clips) and alpha. */
static void frame_bracket(uint32_t frame_count, float r, uint32_t *out_i0, uint32_t *out_i1, float *out_alpha) {
    if (frame_count < 2) {
        *out_i0 = *out_i1 = 0;
        *out_alpha = 0.0f;
        return;
    }
    float t = r * (float)(frame_count - 1);
    uint32_t i0 = (uint32_t)t;
    if (i0 > frame_count - 2) i0 = frame_count - 2;
    *out_i0 = i0;
    *out_i1 = i0 + 1;
    *out_alpha = pp_clampf(t - (float)i0, 0.0f, 1.0f);
}

bool pp_sample_validate(const pp_sample_job *job) {
    if (!job || !job->clip || !job->output) return false;
    const pp_clip *c = job->clip;
    if (!c->frames || c->frame_count == 0) return false;
    if (job->output_count < c->joint_count) return false;
    if (!pp_isfinitef(job->ratio)) return false;
    return true;
}

pp_result pp_sample_run(const pp_sample_job *job) {
    if (!pp_sample_validate(job)) return PP_ERR_INVALID_ARGUMENT;
    const pp_clip *clip = job->clip;
    const uint32_t n = clip->joint_count;
    uint32_t i0, i1;
    float a;
    frame_bracket(clip->frame_count, clip_ratio(clip, job->ratio), &i0, &i1, &a);
    const pp_transform *restrict fa = clip->frames + (size_t)i0 * n;
    const pp_transform *restrict fb = clip->frames + (size_t)i1 * n;
    pp_transform *restrict out = job->output;
    const float b = 1.0f - a;
    for (uint32_t j = 0; j < n; ++j) {
        const pp_quat qa = fa[j].rotation, qb = fb[j].rotation;
        const float s = pp_quat_dot(qa, qb) < 0.0f ? -a : a;
        float x = qa.x * b + qb.x * s, y = qa.y * b + qb.y * s;
        float z = qa.z * b + qb.z * s, w = qa.w * b + qb.w * s;
        float inv = 1.0f / sqrtf(x * x + y * y + z * z + w * w);
        out[j].rotation.x = x * inv;
        out[j].rotation.y = y * inv;
        out[j].rotation.z = z * inv;
        out[j].rotation.w = w * inv;
        out[j].translation.x = fa[j].translation.x * b + fb[j].translation.x * a;
        out[j].translation.y = fa[j].translation.y * b + fb[j].translation.y * a;
        out[j].translation.z = fa[j].translation.z * b + fb[j].translation.z * a;
        out[j].scale.x = fa[j].scale.x * b + fb[j].scale.x * a;
        out[j].scale.y = fa[j].scale.y * b + fb[j].scale.y * a;
        out[j].scale.z = fa[j].scale.z * b + fb[j].scale.z * a;
    }
    return PP_OK;
}

/* Root sample within one cycle, r in [0,1]. */
static pp_root_sample root_in_cycle(const pp_clip *clip, float r) {
    uint32_t i0, i1;
    float a;
    frame_bracket(clip->frame_count, r, &i0, &i1, &a);
    const pp_root_sample *s0 = &clip->root_motion[i0], *s1 = &clip->root_motion[i1];
    pp_root_sample out;
    out.position = pp_v3_lerp(s0->position, s1->position, a);
    out.yaw = s0->yaw + (s1->yaw - s0->yaw) * a;
    return out;
}

/* Rotation about +Y by yaw applied to (x, z): as complex numbers c = z + i x, c' = c e^{i yaw}. */
static void rotate_y(double yaw, double *x, double *z) {
    double c = cos(yaw), s = sin(yaw);
    double nx = *x * c + *z * s, nz = -*x * s + *z * c;
    *x = nx;
    *z = nz;
}

pp_root_sample pp_clip_root_at(const pp_clip *clip, float ratio) {
    pp_root_sample zero = {{0.0f, 0.0f, 0.0f}, 0.0f};
    if (!clip || !(clip->flags & PP_CLIP_ROOT_MOTION) || !clip->root_motion || clip->frame_count == 0 ||
        !pp_isfinitef(ratio))
        return zero;
    if (!(clip->flags & PP_CLIP_LOOP)) return root_in_cycle(clip, pp_clampf(ratio, 0.0f, 1.0f));
    double k = floor((double)ratio);
    float r = (float)((double)ratio - k);
    if (r >= 1.0f) { r = 0.0f; k += 1.0; }
    pp_root_sample in = root_in_cycle(clip, r);
    if (k == 0.0) return in;
    const pp_root_sample *full = &clip->root_motion[clip->frame_count - 1];
    /* P(k + r) = sum_{j<k} R(j Y) D + R(k Y) p(r); the sum is geometric in e^{iY}. */
    double Y = (double)full->yaw;
    double dx = (double)full->position.x, dz = (double)full->position.z;
    double sx, sz;
    if (fabs(Y) < 1e-9) {
        sx = k * dx;
        sz = k * dz;
    } else {
        /* S = D (1 - e^{ikY}) / (1 - e^{iY}), complex with c = z + i x */
        double nr = 1.0 - cos(k * Y), ni = -sin(k * Y);
        double dr = 1.0 - cos(Y), di = -sin(Y);
        double den = dr * dr + di * di;
        double qr = (nr * dr + ni * di) / den, qi = (ni * dr - nr * di) / den;
        sz = dz * qr - dx * qi;
        sx = dz * qi + dx * qr;
    }
    double px = (double)in.position.x, pz = (double)in.position.z;
    rotate_y(k * Y, &px, &pz);
    pp_root_sample out;
    out.position.x = (float)(sx + px);
    out.position.y = (float)(k * (double)full->position.y + (double)in.position.y);
    out.position.z = (float)(sz + pz);
    out.yaw = (float)(k * Y + (double)in.yaw);
    return out;
}

bool pp_contact_active(const pp_contact *c, float r) {
    if (!c || !pp_isfinitef(r)) return false;
    if (r < 0.0f || r > 1.0f) r = wrap01(r);
    if (c->start <= c->end) return r >= c->start && (r < c->end || (c->end >= 1.0f && r <= 1.0f));
    return r >= c->start || r < c->end;
}

static const char *clip_label(const pp_clip *c) { return c->name && c->name[0] ? c->name : "(unnamed)"; }

pp_result pp_clip_validate(const pp_clip *c, uint32_t joint_count, pp_diag *diag) {
    if (!c) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "clip: NULL");
    const char *nm = clip_label(c);
    if (c->frame_count == 0)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "clip '%s': no frames", nm);
    if (c->joint_count != joint_count)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "clip '%s': animates %u joints, the skeleton has %u", nm, c->joint_count, joint_count);
    if (!c->frames)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "clip '%s': missing frame data", nm);
    if (!pp_isfinitef(c->duration) || c->duration < 0.0f || (c->frame_count > 1 && !(c->duration > 0.0f)))
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "clip '%s': duration %g s is invalid (must be finite and > 0)", nm, (double)c->duration);
    if (c->flags & ~(uint32_t)(PP_CLIP_LOOP | PP_CLIP_ROOT_MOTION))
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "clip '%s': unknown flags 0x%x", nm,
                           (unsigned)c->flags);
    if (joint_count > 0 && c->root_joint >= joint_count)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "clip '%s': root joint %u out of range (%u joints)",
                           nm, c->root_joint, joint_count);
    if (!pp_isfinitef(c->sync_phase) || c->sync_phase < 0.0f || c->sync_phase >= 1.0f)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "clip '%s': sync_phase %g outside [0,1)", nm,
                           (double)c->sync_phase);
    if (!pp_isfinitef(c->speed) || c->speed < 0.0f)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "clip '%s': speed %g is invalid", nm,
                           (double)c->speed);
    for (uint32_t f = 0; f < c->frame_count; ++f) {
        for (uint32_t j = 0; j < joint_count; ++j) {
            const pp_transform *t = &c->frames[(size_t)f * joint_count + j];
            const float v[10] = {t->rotation.x, t->rotation.y, t->rotation.z, t->rotation.w,
                                 t->translation.x, t->translation.y, t->translation.z,
                                 t->scale.x, t->scale.y, t->scale.z};
            for (int k = 0; k < 10; ++k)
                if (!pp_isfinitef(v[k]))
                    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                       "clip '%s': frame %u joint %u is not finite (NaN/Inf)", nm, f, j);
            float n = pp_quat_dot(t->rotation, t->rotation);
            if (fabsf(n - 1.0f) > 2e-3f)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "clip '%s': frame %u joint %u rotation is not unit length (|q|^2 = %g)", nm,
                                   f, j, (double)n);
        }
    }
    if ((c->flags & PP_CLIP_LOOP) && c->frame_count > 1) {
        const pp_transform *first = c->frames, *last = c->frames + (size_t)(c->frame_count - 1) * joint_count;
        for (uint32_t j = 0; j < joint_count; ++j) {
            float qd = fabsf(pp_quat_dot(first[j].rotation, last[j].rotation));
            pp_vec3 dt = pp_v3_sub(first[j].translation, last[j].translation);
            pp_vec3 ds = pp_v3_sub(first[j].scale, last[j].scale);
            if (qd < 1.0f - 1e-4f || pp_v3_dot(dt, dt) > 1e-6f || pp_v3_dot(ds, ds) > 1e-6f)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "clip '%s': looping clip's last frame differs from its first at joint %u "
                                   "(the loop contract needs them equal: re-bake)",
                                   nm, j);
        }
    }
    if (c->flags & PP_CLIP_ROOT_MOTION) {
        if (!c->root_motion)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "clip '%s': root-motion flag set but no track", nm);
        for (uint32_t f = 0; f < c->frame_count; ++f) {
            const pp_root_sample *s = &c->root_motion[f];
            if (!pp_isfinitef(s->position.x) || !pp_isfinitef(s->position.y) || !pp_isfinitef(s->position.z) ||
                !pp_isfinitef(s->yaw))
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "clip '%s': root motion frame %u is not finite", nm, f);
        }
        const pp_root_sample *s0 = &c->root_motion[0];
        if (pp_v3_dot(s0->position, s0->position) > 1e-8f || fabsf(s0->yaw) > 1e-4f)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "clip '%s': root motion must start at zero (frame 0 is the reference)", nm);
    }
    if (c->contact_count > 0 && !c->contacts)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "clip '%s': %u contacts but no contact array", nm,
                           c->contact_count);
    for (uint32_t i = 0; i < c->contact_count; ++i) {
        const pp_contact *ct = &c->contacts[i];
        if (ct->joint >= joint_count)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "clip '%s': contact %u names joint %u (%u joints)",
                               nm, i, ct->joint, joint_count);
        if (!pp_isfinitef(ct->start) || !pp_isfinitef(ct->end) || ct->start < 0.0f || ct->start > 1.0f ||
            ct->end < 0.0f || ct->end > 1.0f)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "clip '%s': contact %u interval [%g, %g] outside [0,1]", nm, i, (double)ct->start,
                               (double)ct->end);
    }
    return PP_OK;
}
