/* pp_analysis.c: contacts, sync marker and measured speed of a clip. */
#include "pp_analysis.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pp_pose.h"
#include "pp_probe.h"

static int cmp_float(const void *a, const void *b) {
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

static float median(float *v, uint32_t n) {
    if (n == 0) return 0.0f;
    qsort(v, n, sizeof(float), cmp_float);
    return n % 2 ? v[n / 2] : 0.5f * (v[n / 2 - 1] + v[n / 2]);
}

typedef struct run { uint32_t a, len; } run;

/* Runs of 1s in flags[0..n) (circular when loop). Returns the count written. */
static uint32_t find_runs(const uint8_t *flags, uint32_t n, int loop, run *out, uint32_t cap) {
    uint32_t count = 0, all = 1;
    for (uint32_t i = 0; i < n; ++i)
        if (!flags[i]) all = 0;
    if (all) {
        if (cap) out[0] = (run){0, n};
        return cap ? 1 : 0;
    }
    uint32_t start = 0;
    if (loop) /* begin scanning just after a 0 so no run is split at the seam */
        for (uint32_t i = 0; i < n; ++i)
            if (!flags[i]) { start = (i + 1) % n; break; }
    uint32_t i = 0;
    while (i < n) {
        uint32_t idx = (start + i) % n;
        if (!flags[idx]) { ++i; continue; }
        uint32_t len = 0;
        while (i < n && flags[(start + i) % n]) { ++len; ++i; }
        if (!loop && idx + len > n) len = n - idx;
        if (count < cap) out[count++] = (run){idx, len};
    }
    return count;
}

static void close_gaps(uint8_t *flags, uint32_t n, int loop, uint32_t min_len) {
    /* gaps (runs of 0) shorter than min_len between contacts become contact */
    uint8_t *inv = (uint8_t *)malloc(n);
    if (!inv) return;
    for (uint32_t i = 0; i < n; ++i) inv[i] = (uint8_t)!flags[i];
    run runs[256];
    uint32_t c = find_runs(inv, n, loop, runs, 256);
    for (uint32_t r = 0; r < c; ++r) {
        if (runs[r].len >= min_len || runs[r].len == n) continue;
        if (!loop && (runs[r].a == 0 || runs[r].a + runs[r].len >= n)) continue;
        for (uint32_t k = 0; k < runs[r].len; ++k) flags[(runs[r].a + k) % n] = 1;
    }
    free(inv);
}

void pp_analysis_guess_feet(const pp_skeleton *sk, int32_t *out_left, int32_t *out_right) {
    static const char *const lefts[] = {"foot_l", "l_foot", "leftfoot", "foot.l", "lfoot",
                                        "left_foot", "mixamorig:leftfoot", "leftankle", "ankle_l",
                                        "l_ankle", NULL};
    static const char *const rights[] = {"foot_r", "r_foot", "rightfoot", "foot.r", "rfoot",
                                         "right_foot", "mixamorig:rightfoot", "rightankle", "ankle_r",
                                         "r_ankle", NULL};
    *out_left = *out_right = -1;
    for (int side = 0; side < 2; ++side) {
        const char *const *names = side ? rights : lefts;
        for (uint32_t j = 0; j < sk->joint_count && (side ? *out_right : *out_left) < 0; ++j) {
            char low[64];
            const char *n = sk->joint_names[j];
            size_t len = strlen(n);
            if (len >= sizeof low) continue;
            for (size_t i = 0; i <= len; ++i) low[i] = (char)tolower((unsigned char)n[i]);
            for (size_t k = 0; names[k]; ++k)
                if (strcmp(low, names[k]) == 0) {
                    if (side) *out_right = (int32_t)j;
                    else *out_left = (int32_t)j;
                    break;
                }
        }
    }
}

/* Trajectory of one foot: positions (y) and horizontal velocity (x, z) per cycle sample. */
static pp_result foot_contacts(const pp_analysis_desc *d, const pp_clip *clip, const pp_mat4 *model_all,
                               uint32_t foot, uint32_t n, int loop, float dt, float *scratch,
                               uint8_t *flags, pp_foot_stats *st, run *runs, uint32_t *run_count) {
    const uint32_t jc = clip->joint_count;
    float *h = scratch, *vx = scratch + n, *vz = scratch + 2 * n, *s = scratch + 3 * n,
          *tmp = scratch + 4 * n;
    for (uint32_t i = 0; i < n; ++i) {
        pp_vec3 p = pp_mat4_translation(&model_all[(size_t)i * jc + foot]);
        float yaw = 0.0f;
        pp_vec3 rp = pp_v3(0, 0, 0);
        if (clip->root_motion) {
            rp = clip->root_motion[i].position;
            yaw = clip->root_motion[i].yaw;
        }
        h[i] = p.y + rp.y;
        /* model-space velocity (central difference; circular for loops) */
        uint32_t ip, inx;
        float span;
        if (loop) { ip = (i + n - 1) % n; inx = (i + 1) % n; span = 2.0f * dt; }
        else {
            ip = i ? i - 1 : i;
            inx = i + 1 < n ? i + 1 : i;
            span = (float)(inx - ip) * dt;
        }
        pp_vec3 a = pp_mat4_translation(&model_all[(size_t)ip * jc + foot]);
        pp_vec3 b = pp_mat4_translation(&model_all[(size_t)inx * jc + foot]);
        pp_vec3 v = span > 0.0f ? pp_v3_scale(pp_v3_sub(b, a), 1.0f / span) : pp_v3(0, 0, 0);
        pp_quat q = pp_quat_axis_angle(pp_v3(0, 1, 0), yaw);
        v = pp_quat_rotate(q, v);
        if (clip->root_motion && clip->frame_count > 1) {
            /* root velocity: mean of the segments either side of frame i */
            uint32_t last = clip->frame_count - 1;
            uint32_t s0 = i == 0 ? (loop ? last - 1 : 0) : i - 1;
            uint32_t s1 = i < last ? i : last - 1;
            pp_vec3 r0 = pp_v3_sub(clip->root_motion[s0 + 1].position, clip->root_motion[s0].position);
            pp_vec3 r1 = pp_v3_sub(clip->root_motion[s1 + 1].position, clip->root_motion[s1].position);
            v = pp_v3_add(v, pp_v3_scale(pp_v3_add(r0, r1), 0.5f / dt));
        }
        vx[i] = v.x;
        vz[i] = v.z;
    }
    float hmin = h[0], hmax = h[0];
    for (uint32_t i = 1; i < n; ++i) {
        if (h[i] < hmin) hmin = h[i];
        if (h[i] > hmax) hmax = h[i];
    }
    float hthr = hmin + d->contact_height * (hmax - hmin);
    /* stance velocity: median over the low frames */
    uint32_t low = 0;
    for (uint32_t i = 0; i < n; ++i)
        if (h[i] <= hthr) tmp[low++] = vx[i];
    float svx = median(tmp, low);
    low = 0;
    for (uint32_t i = 0; i < n; ++i)
        if (h[i] <= hthr) tmp[low++] = vz[i];
    float svz = median(tmp, low);
    float smin = INFINITY, smax = 0.0f, abs_max = 0.0f;
    for (uint32_t i = 0; i < n; ++i) {
        float dx = vx[i] - svx, dz = vz[i] - svz;
        s[i] = sqrtf(dx * dx + dz * dz);
        if (s[i] < smin) smin = s[i];
        if (s[i] > smax) smax = s[i];
        float a = sqrtf(vx[i] * vx[i] + vz[i] * vz[i]);
        if (a > abs_max) abs_max = a;
    }
    float sthr = smin + d->contact_speed * (smax - smin);
    st->height_min = hmin;
    st->height_max = hmax;
    st->speed_min = smin;
    st->speed_max = abs_max;
    st->planted = (hmax - hmin) < 0.01f && abs_max < 0.1f;
    for (uint32_t i = 0; i < n; ++i) flags[i] = (uint8_t)(st->planted || (h[i] <= hthr && s[i] <= sthr));
    uint32_t min_len = (uint32_t)ceilf(d->min_contact * (float)n);
    if (min_len < 1) min_len = 1;
    close_gaps(flags, n, loop, min_len);
    run raw[64];
    uint32_t c = find_runs(flags, n, loop, raw, 64);
    uint32_t kept = 0, in_contact = 0;
    for (uint32_t r = 0; r < c; ++r) {
        if (raw[r].len < min_len && raw[r].len != n) continue;
        if (kept < *run_count) runs[kept++] = raw[r];
        in_contact += raw[r].len;
    }
    *run_count = kept;
    st->contact_ratio = (float)in_contact / (float)n;
    return PP_OK;
}

pp_result pp_analysis_run(const pp_analysis_desc *desc, const pp_clip *clip, pp_clip_analysis *out,
                          pp_diag *diag) {
    if (!desc || !desc->skeleton || !clip || !out)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "analysis: NULL argument");
    const pp_skeleton *sk = desc->skeleton;
    const char *cname = clip->name ? clip->name : "?";
    if (clip->joint_count != sk->joint_count || clip->frame_count == 0 || !clip->frames)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "clip '%s': %u joints, %u frames; skeleton has %u joints", cname,
                           clip->joint_count, clip->frame_count, sk->joint_count);
    if (desc->left_foot >= (int32_t)sk->joint_count || desc->right_foot >= (int32_t)sk->joint_count)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "analysis: foot joint out of range");
    pp_analysis_desc d = *desc;
    if (!(d.contact_height > 0.0f)) d.contact_height = PP_ANALYSIS_DEFAULT_CONTACT_HEIGHT;
    if (!(d.contact_speed > 0.0f)) d.contact_speed = PP_ANALYSIS_DEFAULT_CONTACT_SPEED;
    if (!(d.min_contact > 0.0f)) d.min_contact = PP_ANALYSIS_DEFAULT_MIN_CONTACT;

    memset(out, 0, sizeof *out);
    int loop = (clip->flags & PP_CLIP_LOOP) && clip->frame_count >= 3;
    uint32_t n = loop ? clip->frame_count - 1 : clip->frame_count;
    float dt = clip->frame_count > 1 ? clip->duration / (float)(clip->frame_count - 1) : 0.0f;
    const uint32_t jc = clip->joint_count;

    size_t model_bytes, scratch_bytes;
    if (!pp_size_mul((size_t)n * jc, sizeof(pp_mat4), &model_bytes) ||
        !pp_size_mul((size_t)n, 5 * sizeof(float) + 1, &scratch_bytes))
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "clip '%s' too large to analyse", cname);
    pp_mat4 *model = (pp_mat4 *)pp_alloc(&d.allocator, model_bytes, 16);
    float *scratch = (float *)pp_alloc(&d.allocator, scratch_bytes, 16);
    if (!model || !scratch) {
        pp_free(&d.allocator, model);
        pp_free(&d.allocator, scratch);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory analysing '%s'", cname);
    }
    uint8_t *flags = (uint8_t *)(scratch + 5 * (size_t)n);
    pp_result r = PP_OK;
    for (uint32_t i = 0; i < n && r == PP_OK; ++i) {
        pp_local_to_model_job job = {sk, clip->frames + (size_t)i * jc, model + (size_t)i * jc, jc, NULL};
        if (pp_local_to_model_run(&job) != PP_OK)
            r = pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                            "clip '%s': local-to-model failed at frame %u", cname, i);
    }
    int32_t feet[2] = {d.left_foot, d.right_foot};
    for (int side = 0; side < 2 && r == PP_OK; ++side) {
        if (feet[side] < 0) continue;
        run runs[PP_ANALYSIS_MAX_CONTACTS];
        uint32_t rc = PP_ANALYSIS_MAX_CONTACTS - out->contact_count;
        if (rc > PP_ANALYSIS_MAX_CONTACTS / 2 && side == 0) rc = PP_ANALYSIS_MAX_CONTACTS / 2;
        foot_contacts(&d, clip, model, (uint32_t)feet[side], n, loop, dt, scratch, flags,
                      &out->feet[side], runs, &rc);
        uint32_t longest = 0, longest_len = 0;
        for (uint32_t k = 0; k < rc; ++k) {
            pp_contact *c = &out->contacts[out->contact_count++];
            c->joint = (uint32_t)feet[side];
            float denom = loop ? (float)n : (float)(n > 1 ? n - 1 : 1);
            if (runs[k].len >= n) {
                c->start = 0.0f;
                c->end = 1.0f;
            } else {
                /* [first, last] contact frames, both inclusive (the foot is down at both) */
                uint32_t last = (runs[k].a + runs[k].len - 1) % n;
                c->start = (float)runs[k].a / denom;
                c->end = (float)last / denom;
            }
            if (side == 0 && runs[k].len > longest_len) {
                longest_len = runs[k].len;
                longest = k;
            }
        }
        if (side == 0 && rc > 0 && longest_len < n)
            out->sync_phase = out->contacts[longest].start;
    }
    pp_free(&d.allocator, model);
    pp_free(&d.allocator, scratch);
    if (r != PP_OK) return r;

    /* speed: measured like a probe, with the contacts just found */
    pp_clip tmp = *clip;
    pp_analysis_apply(out, &tmp);
    pp_measurement m;
    memset(&m, 0, sizeof m);
    if (clip->frame_count > 1 && clip->duration > 0.0f) {
        pp_diag md = {0};
        r = pp_probe_measure_clip(sk, &tmp, d.left_foot, d.right_foot, &m, &md);
        if (r != PP_OK)
            return pp_diag_set(diag, r, NULL, 0, 0, "clip '%s': speed measurement failed: %s", cname,
                               md.message);
    }
    out->speed = m.ground_speed;
    out->root_speed = m.root_speed;
    out->foot_speed = m.foot_speed;
    out->method = m.method;
    return PP_OK;
}

void pp_analysis_apply(const pp_clip_analysis *a, pp_clip *clip) {
    clip->contacts = a->contact_count ? a->contacts : NULL;
    clip->contact_count = a->contact_count;
    clip->sync_phase = a->sync_phase;
    clip->speed = a->speed;
}

pp_result pp_analysis_contact_speeds(const pp_analysis_desc *desc, const pp_clip *clip,
                                     const pp_clip_analysis *a, float *out_root, float *out_foot,
                                     uint32_t *out_frames, pp_diag *diag) {
    *out_root = *out_foot = 0.0f;
    *out_frames = 0;
    if (!desc || !desc->skeleton || !clip || !a || clip->joint_count != desc->skeleton->joint_count ||
        clip->frame_count < 3 || !(clip->duration > 0.0f))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "contact speeds: bad clip");
    const pp_skeleton *sk = desc->skeleton;
    const uint32_t jc = clip->joint_count, fc = clip->frame_count;
    const float dt = clip->duration / (float)(fc - 1);
    pp_mat4 *m = (pp_mat4 *)pp_alloc(&desc->allocator, (size_t)3 * jc * sizeof(pp_mat4), 16);
    if (!m) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    double root_sum = 0.0, foot_sum = 0.0;
    uint32_t frames = 0;
    int32_t feet[2] = {desc->left_foot, desc->right_foot};
    for (uint32_t i = 1; i + 1 < fc; ++i) {
        float ratio = (float)i / (float)(fc - 1);
        int active[2] = {0, 0};
        for (uint32_t k = 0; k < a->contact_count; ++k)
            for (int s = 0; s < 2; ++s)
                if (feet[s] >= 0 && a->contacts[k].joint == (uint32_t)feet[s] &&
                    pp_contact_active(&a->contacts[k], ratio))
                    active[s] = 1;
        /* only the middle of each contact: heel strike and toe-off move the ankle */
        for (uint32_t k = 0; k < a->contact_count; ++k)
            for (int s = 0; s < 2; ++s)
                if (active[s] && a->contacts[k].joint == (uint32_t)feet[s] && pp_contact_active(&a->contacts[k], ratio)) {
                    float st = a->contacts[k].start, en = a->contacts[k].end;
                    float len = en >= st ? en - st : en + 1.0f - st;
                    float off = ratio - st;
                    if (off < 0.0f) off += 1.0f;
                    if (off < 0.25f * len || off > 0.75f * len) active[s] = 0;
                }
        if (!active[0] && !active[1]) continue;
        for (uint32_t q = 0; q < 3; q += 2) {
            pp_local_to_model_job job = {sk, clip->frames + (size_t)(i - 1 + q) * jc, m + (size_t)q * jc, jc, NULL};
            pp_local_to_model_run(&job);
        }
        /* the planted foot: of the feet in contact, the one that moves least in the world */
        float rvx = 0.0f, rvz = 0.0f;
        if (clip->root_motion) {
            pp_vec3 r0 = clip->root_motion[i - 1].position, r1 = clip->root_motion[i + 1].position;
            rvx = (r1.x - r0.x) / (2.0f * dt);
            rvz = (r1.z - r0.z) / (2.0f * dt);
        }
        float yaw = clip->root_motion ? clip->root_motion[i].yaw : 0.0f;
        pp_quat q = pp_quat_axis_angle(pp_v3(0, 1, 0), yaw);
        float best_world = INFINITY, best_rel = 0.0f;
        for (int s = 0; s < 2; ++s) {
            if (!active[s]) continue;
            /* the ankle rolls over heel and toe: the foot joint and its children (toes) are
             * candidate ground points; the one that moves least is the planted one */
            uint32_t cand[4] = {(uint32_t)feet[s]}, nc = 1;
            for (uint32_t j = (uint32_t)feet[s] + 1; j < jc && nc < 4; ++j)
                if (sk->parents[j] == feet[s]) cand[nc++] = j;
            for (uint32_t c = 0; c < nc; ++c) {
                pp_vec3 p0 = pp_mat4_translation(&m[cand[c]]);
                pp_vec3 p1 = pp_mat4_translation(&m[2 * (size_t)jc + cand[c]]);
                pp_vec3 v = pp_quat_rotate(q, pp_v3_scale(pp_v3_sub(p1, p0), 1.0f / (2.0f * dt)));
                float wx = v.x + rvx, wz = v.z + rvz;
                float world = sqrtf(wx * wx + wz * wz);
                if (world < best_world) {
                    best_world = world;
                    best_rel = sqrtf(v.x * v.x + v.z * v.z);
                }
            }
        }
        foot_sum += best_rel;
        root_sum += sqrtf(rvx * rvx + rvz * rvz);
        ++frames;
    }
    pp_free(&desc->allocator, m);
    if (frames) {
        *out_root = (float)(root_sum / frames);
        *out_foot = (float)(foot_sum / frames);
    }
    *out_frames = frames;
    return PP_OK;
}
