/* pp_analysis.c: contacts, sync marker and measured speed of a clip. */
#include "pp_analysis.h"

#include <ctype.h>
#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pp_pose.h"
#include "pp_probe.h"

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

static int cmp_float_asc(const void *a, const void *b) {
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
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
    /* stance velocity: median over the lowest samples, the bottom fifth of the contact
     * band (at least a twentieth of the cycle). Over the whole band a foot that lifts high
     * and stands briefly (a run with a flight phase: the Quaternius run stands 0.08 s of
     * each 0.35 s step) counts its swing through the band as stance, and the contacts
     * come out around the plant instead of on it. */
    float hstance = hmin + 0.2f * d->contact_height * (hmax - hmin);
    uint32_t low = 0;
    for (uint32_t i = 0; i < n; ++i)
        if (h[i] <= hstance) ++low;
    const uint32_t least = n / 20u > 3u ? n / 20u : (n < 3u ? n : 3u);
    if (low < least) {
        for (uint32_t i = 0; i < n; ++i) tmp[i] = h[i];
        qsort(tmp, n, sizeof *tmp, cmp_float_asc);
        hstance = tmp[least - 1];
    }
    if (hstance > hthr) hstance = hthr;
    low = 0;
    for (uint32_t i = 0; i < n; ++i)
        if (h[i] <= hstance) tmp[low++] = vx[i];
    float svx = pp_median(tmp, low);
    low = 0;
    for (uint32_t i = 0; i < n; ++i)
        if (h[i] <= hstance) tmp[low++] = vz[i];
    float svz = pp_median(tmp, low);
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

/* The analysis looks at a clip on a fixed time grid, PP_ANALYSIS_RATE samples a second
 * (at least PP_ANALYSIS_MIN_SAMPLES a cycle), sampled as the runtime samples it, never at
 * its stored frames: thresholds taken over "the low frames", the shortest contact in
 * frames, and the contact interval ending at its last contact frame all depend on which
 * frames exist, so the same motion stored at 24, 30 or 48 Hz got different contacts and a
 * different measured speed (the Quaternius run: 2.49, 4.96 and 3.03 m/s). On the grid the
 * contacts and the speed depend on the motion only. Returns the grid's frame count, 0 to
 * analyse the clip as stored (fewer than 3 frames, no duration). */
static uint32_t analysis_grid_frames(const pp_clip *clip) {
    if (clip->frame_count < 3 || !(clip->duration > 0.0f) || !isfinite(clip->duration)) return 0;
    double n = ceil((double)clip->duration * PP_ANALYSIS_RATE - 1e-3); /* 0.8 s at 30 Hz: 24, not 25 */
    if (n < (double)PP_ANALYSIS_MIN_SAMPLES) n = (double)PP_ANALYSIS_MIN_SAMPLES;
    if (n > (double)PP_ANALYSIS_MAX_SAMPLES) n = (double)PP_ANALYSIS_MAX_SAMPLES;
    return (uint32_t)n + 1u;
}

/* The clip resampled on the analysis grid into caller-freed frames (and root motion). */
static pp_result analysis_grid(const pp_analysis_desc *d, const pp_clip *clip, uint32_t frames, pp_clip *out,
                               pp_transform **out_frames, pp_root_sample **out_root, pp_diag *diag) {
    const uint32_t jc = clip->joint_count;
    size_t fbytes;
    if (!pp_size_mul((size_t)frames * jc, sizeof(pp_transform), &fbytes))
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "clip '%s' too large to analyse",
                           clip->name ? clip->name : "?");
    pp_transform *f = (pp_transform *)pp_alloc(&d->allocator, fbytes, 16);
    pp_root_sample *root = NULL;
    if (f && clip->root_motion) root = (pp_root_sample *)pp_alloc(&d->allocator, sizeof *root * frames, 16);
    if (!f || (clip->root_motion && !root)) {
        pp_free(&d->allocator, f);
        pp_free(&d->allocator, root);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory analysing '%s'",
                           clip->name ? clip->name : "?");
    }
    for (uint32_t k = 0; k < frames; ++k) {
        /* the last sample is ratio 1: a loop's first pose again, a one-shot's last */
        const float ratio = k + 1 == frames ? 1.0f : (float)((double)k / (double)(frames - 1));
        pp_sample_job job = {clip, ratio, f + (size_t)k * jc, jc};
        if (pp_sample_run(&job) != PP_OK) {
            pp_free(&d->allocator, f);
            pp_free(&d->allocator, root);
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "clip '%s': sampling failed",
                               clip->name ? clip->name : "?");
        }
        if (root) root[k] = pp_clip_root_at(clip, ratio);
    }
    *out = *clip;
    out->frame_count = frames;
    out->frames = f;
    out->root_motion = root;
    *out_frames = f;
    *out_root = root;
    return PP_OK;
}

static pp_result analysis_run_stored(const pp_analysis_desc *desc, const pp_clip *clip, pp_clip_analysis *out,
                                     pp_diag *diag);

pp_result pp_analysis_run(const pp_analysis_desc *desc, const pp_clip *clip, pp_clip_analysis *out,
                          pp_diag *diag) {
    if (!desc || !desc->skeleton || !clip || !out)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "analysis: NULL argument");
    const uint32_t frames = clip->joint_count == desc->skeleton->joint_count && clip->frames
                                ? analysis_grid_frames(clip) : 0u;
    if (!frames) return analysis_run_stored(desc, clip, out, diag);
    pp_analysis_desc d = *desc;
    d.allocator = pp_allocator_resolve(&desc->allocator);
    pp_clip grid;
    pp_transform *gf = NULL;
    pp_root_sample *gr = NULL;
    pp_result r = analysis_grid(&d, clip, frames, &grid, &gf, &gr, diag);
    if (r != PP_OK) return r;
    r = analysis_run_stored(&d, &grid, out, diag);
    pp_free(&d.allocator, gf);
    pp_free(&d.allocator, gr);
    if (r != PP_OK) return r;
    /* the speed: measured on the clip as stored, the frames the runtime plays (the grid's
     * contacts are in the clip's normalized time, which the grid shares) */
    pp_clip tmp = *clip;
    pp_analysis_apply(out, &tmp);
    pp_measurement m;
    memset(&m, 0, sizeof m);
    pp_diag md = {0};
    r = pp_probe_measure_clip(desc->skeleton, &tmp, desc->feet, desc->foot_count, &m, &md);
    if (r != PP_OK)
        return pp_diag_set(diag, r, NULL, 0, 0, "clip '%s': speed measurement failed: %s",
                           clip->name ? clip->name : "?", md.message);
    out->speed = m.ground_speed;
    out->root_speed = m.root_speed;
    out->foot_speed = m.foot_speed;
    out->method = m.method;
    return PP_OK;
}

static pp_result analysis_run_stored(const pp_analysis_desc *desc, const pp_clip *clip, pp_clip_analysis *out,
                                     pp_diag *diag) {
    if (!desc || !desc->skeleton || !clip || !out)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "analysis: NULL argument");
    const pp_skeleton *sk = desc->skeleton;
    const char *cname = clip->name ? clip->name : "?";
    if (clip->joint_count != sk->joint_count || clip->frame_count == 0 || !clip->frames)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "clip '%s': %u joints, %u frames; skeleton has %u joints", cname,
                           clip->joint_count, clip->frame_count, sk->joint_count);
    if (desc->foot_count > PP_MAX_FEET)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "analysis: %u feet (limit %u)",
                           desc->foot_count, PP_MAX_FEET);
    for (uint32_t k = 0; k < desc->foot_count; ++k)
        if (desc->feet[k] < -1 || desc->feet[k] >= (int32_t)sk->joint_count)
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
    const uint32_t per_foot = d.foot_count ? PP_ANALYSIS_MAX_CONTACTS / d.foot_count : 0;
    pp_vec3 travel = pp_v3(0, 0, 0);
    uint32_t travel_n = 0;
    for (uint32_t side = 0; side < d.foot_count && r == PP_OK; ++side) {
        const int32_t *feet = d.feet;
        if (feet[side] < 0) continue;
        run runs[PP_ANALYSIS_MAX_CONTACTS];
        uint32_t rc = per_foot;
        foot_contacts(&d, clip, model, (uint32_t)feet[side], n, loop, dt, scratch, flags,
                      &out->feet[side], runs, &rc);
        /* direction of travel: the planted foot's velocity (scratch: vx at n, vz at 2n) */
        for (uint32_t i = 0; i < n; ++i)
            if (flags[i] && !out->feet[side].planted) {
                travel.x += scratch[n + i];
                travel.z += scratch[2 * (size_t)n + i];
                ++travel_n;
            }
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
    /* a clip that travels in its frames (root motion not extracted: the hips walk off)
     * moves the body's centroid; its planted feet stand still in the model frame */
    pp_vec3 body = pp_v3(0, 0, 0);
    if (r == PP_OK && n > 1 && dt > 0.0f && !(clip->root_motion && (clip->flags & PP_CLIP_ROOT_MOTION))) {
        for (uint32_t j = 0; j < jc; ++j)
            body = pp_v3_add(body, pp_v3_sub(pp_mat4_translation(&model[(size_t)(n - 1) * jc + j]),
                                             pp_mat4_translation(&model[j])));
        body = pp_v3_scale(pp_v3(body.x, 0.0f, body.z), 1.0f / ((float)jc * (float)(n - 1) * dt));
    }
    pp_free(&d.allocator, model);
    pp_free(&d.allocator, scratch);
    if (r != PP_OK) return r;
    const float body_speed = sqrtf(body.x * body.x + body.z * body.z);
    const float feet_speed = travel_n ? sqrtf(travel.x * travel.x + travel.z * travel.z) / (float)travel_n : 0.0f;
    if (body_speed > 0.05f && body_speed > 0.5f * feet_speed) {
        travel = body;
    } else if (clip->root_motion && (clip->flags & PP_CLIP_ROOT_MOTION) && clip->frame_count > 1 && clip->duration > 0.0f) {
        pp_vec3 disp = pp_v3_sub(clip->root_motion[clip->frame_count - 1].position, clip->root_motion[0].position);
        travel = pp_v3(disp.x / clip->duration, 0.0f, disp.z / clip->duration);
    } else if (travel_n) {
        /* the ground moves backwards under a planted foot of an in-place clip */
        travel = pp_v3(-travel.x / (float)travel_n, 0.0f, -travel.z / (float)travel_n);
    }
    out->travel_speed = sqrtf(travel.x * travel.x + travel.z * travel.z);
    out->travel_dir = out->travel_speed > 1e-6f ? pp_v3_scale(travel, 1.0f / out->travel_speed) : pp_v3(0, 0, 0);

    /* speed: measured like a probe, with the contacts just found */
    pp_clip tmp = *clip;
    pp_analysis_apply(out, &tmp);
    pp_measurement m;
    memset(&m, 0, sizeof m);
    if (clip->frame_count > 1 && clip->duration > 0.0f) {
        pp_diag md = {0};
        r = pp_probe_measure_clip(sk, &tmp, d.feet, d.foot_count, &m, &md);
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
    const int32_t *feet = desc->feet;
    const uint32_t nf = desc->foot_count < PP_MAX_FEET ? desc->foot_count : PP_MAX_FEET;
    for (uint32_t i = 1; i + 1 < fc; ++i) {
        float ratio = (float)i / (float)(fc - 1);
        int active[PP_MAX_FEET] = {0};
        for (uint32_t k = 0; k < a->contact_count; ++k)
            for (uint32_t s = 0; s < nf; ++s)
                if (feet[s] >= 0 && a->contacts[k].joint == (uint32_t)feet[s] &&
                    pp_contact_active(&a->contacts[k], ratio))
                    active[s] = 1;
        /* only the middle of each contact: heel strike and toe-off move the ankle */
        for (uint32_t k = 0; k < a->contact_count; ++k)
            for (uint32_t s = 0; s < nf; ++s)
                if (active[s] && a->contacts[k].joint == (uint32_t)feet[s] && pp_contact_active(&a->contacts[k], ratio)) {
                    float st = a->contacts[k].start, en = a->contacts[k].end;
                    float len = en >= st ? en - st : en + 1.0f - st;
                    float off = ratio - st;
                    if (off < 0.0f) off += 1.0f;
                    if (off < 0.25f * len || off > 0.75f * len) active[s] = 0;
                }
        int any = 0;
        for (uint32_t s = 0; s < nf; ++s) any |= active[s];
        if (!any) continue;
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
        for (uint32_t s = 0; s < nf; ++s) {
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

/* ---- feet from the clips -------------------------------------------------------- */

pp_result pp_analysis_joint_lows(const pp_skeleton *sk, const pp_clip *clips, uint32_t clip_count, pp_mat4 *scratch,
                                 float *out_low, float *out_ground, pp_diag *diag) {
    if (!sk || !scratch || !out_low || !out_ground || (clip_count && !clips))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "joint heights: NULL argument");
    const uint32_t jc = sk->joint_count;
    for (uint32_t j = 0; j < jc; ++j) out_low[j] = INFINITY;
    uint32_t frames_seen = 0;
    for (uint32_t c = 0; c < clip_count; ++c) {
        const pp_clip *cl = &clips[c];
        if (cl->joint_count != jc || !cl->frames) continue;
        for (uint32_t f = 0; f < cl->frame_count; ++f) {
            pp_local_to_model_job job = {sk, cl->frames + (size_t)f * jc, scratch, jc, NULL};
            if (pp_local_to_model_run(&job) != PP_OK) continue;
            float ry = cl->root_motion && (cl->flags & PP_CLIP_ROOT_MOTION) ? cl->root_motion[f].position.y : 0.0f;
            for (uint32_t j = 0; j < jc; ++j) {
                float y = pp_mat4_translation(&scratch[j]).y + ry;
                if (y < out_low[j]) out_low[j] = y;
            }
            ++frames_seen;
        }
    }
    if (!frames_seen) {
        pp_local_to_model_job rj = {sk, sk->rest, scratch, jc, NULL};
        if (pp_local_to_model_run(&rj) != PP_OK)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "joint heights: rest pose local-to-model failed");
        for (uint32_t j = 0; j < jc; ++j) out_low[j] = pp_mat4_translation(&scratch[j]).y;
    }
    float ground = INFINITY;
    for (uint32_t j = 0; j < jc; ++j) ground = fminf(ground, out_low[j]);
    *out_ground = ground;
    return PP_OK;
}


#define DETECT_MAX_FRAMES 4096u
#define DETECT_MAX_LEAVES 64u

/* Frames of a clip per 1/30 s (>= 1): clips stored at the source's own rate (24, 48, 60 Hz)
 * weigh by their time, not by how many frames they store. */
static uint32_t frames_per_30hz(const pp_clip *cl) {
    if (cl->frame_count < 2 || !(cl->duration > 0.0f)) return 1u;
    double k = floor((double)(cl->frame_count - 1) / ((double)cl->duration * 30.0) + 0.5);
    return k < 1.0 ? 1u : k > 64.0 ? 64u : (uint32_t)k;
}

pp_result pp_analysis_detect_feet(const pp_skeleton *sk, const pp_clip *clips, uint32_t clip_count,
                                  const uint8_t *deform_or_null, const int32_t *hint_or_null, uint32_t hint_count,
                                  pp_feet_report *out, pp_diag *diag) {
    if (!sk || !out || (clip_count && !clips) || sk->joint_count == 0)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "detect feet: NULL argument");
    memset(out, 0, sizeof *out);
    const uint32_t jc = sk->joint_count;
    /* frames to look at: every clip at about 30 Hz (frames_per_30hz), evenly thinned past DETECT_MAX_FRAMES */
    uint64_t total = 0;
    for (uint32_t c = 0; c < clip_count; ++c)
        if (clips[c].joint_count == jc && clips[c].frames) total += clips[c].frame_count / frames_per_30hz(&clips[c]) + 1;
    const uint32_t step = total > DETECT_MAX_FRAMES ? (uint32_t)((total + DETECT_MAX_FRAMES - 1) / DETECT_MAX_FRAMES) : 1u;
    const uint32_t cap = total ? (uint32_t)(total / step + clip_count + 1) : 1u;
    pp_allocator al = pp_allocator_resolve(NULL);
    size_t hbytes = 0;
    if (!pp_size_mul((size_t)cap, (size_t)jc * sizeof(float), &hbytes))
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "detect feet: too many frames");
    float *hts = (float *)pp_alloc(&al, hbytes, 64);          /* [frame][joint] heights */
    pp_mat4 *model = (pp_mat4 *)pp_alloc(&al, sizeof(pp_mat4) * jc, 64);
    float *tmp = (float *)pp_alloc(&al, sizeof(float) * (cap > jc ? cap : jc) * 2u, 64);
    float *rest_y = (float *)pp_alloc(&al, sizeof(float) * jc, 64);
    uint32_t *children = (uint32_t *)pp_alloc(&al, sizeof(uint32_t) * jc, 64);
    if (!hts || !model || !tmp || !rest_y || !children) {
        pp_free(&al, hts); pp_free(&al, model); pp_free(&al, tmp); pp_free(&al, rest_y); pp_free(&al, children);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "detect feet: out of memory");
    }
    pp_result r = PP_OK;
    pp_local_to_model_job rj = {sk, sk->rest, model, jc, NULL};
    if (pp_local_to_model_run(&rj) != PP_OK)
        r = pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "detect feet: rest pose local-to-model failed");
    float rmin = INFINITY, rmax = -INFINITY;
    for (uint32_t j = 0; r == PP_OK && j < jc; ++j) {
        rest_y[j] = pp_mat4_translation(&model[j]).y;
        children[j] = 0;
        rmin = fminf(rmin, rest_y[j]);
        rmax = fmaxf(rmax, rest_y[j]);
    }
    /* children that deform the mesh (control and IK bones of a rig are not feet) */
    for (uint32_t j = 0; r == PP_OK && j < jc; ++j)
        if (sk->parents[j] >= 0 && (!deform_or_null || deform_or_null[j])) children[sk->parents[j]]++;
    uint32_t nfr = 0;
    for (uint32_t c = 0; r == PP_OK && c < clip_count; ++c) {
        const pp_clip *cl = &clips[c];
        if (cl->joint_count != jc || !cl->frames) continue;
        const uint32_t stride = step * frames_per_30hz(cl);
        for (uint32_t f = 0; f < cl->frame_count && nfr < cap; f += stride) {
            pp_local_to_model_job job = {sk, cl->frames + (size_t)f * jc, model, jc, NULL};
            if (pp_local_to_model_run(&job) != PP_OK) continue;
            float ry = cl->root_motion && (cl->flags & PP_CLIP_ROOT_MOTION) ? cl->root_motion[f].position.y : 0.0f;
            for (uint32_t j = 0; j < jc; ++j) hts[(size_t)nfr * jc + j] = pp_mat4_translation(&model[j]).y + ry;
            ++nfr;
        }
    }
    if (r == PP_OK && nfr == 0) { /* no clip: the rest pose */
        memcpy(hts, rest_y, sizeof(float) * jc);
        nfr = 1;
    }
    pp_local_to_model_run(&rj);
    /* the ground: the lowest point of a typical frame (the 25th percentile of the per-frame
     * minima), so that a hand swinging through the floor in a few frames does not set it */
    float ground = 0.0f;
    if (r == PP_OK) {
        for (uint32_t f = 0; f < nfr; ++f) {
            float mn = INFINITY;
            for (uint32_t j = 0; j < jc; ++j) mn = fminf(mn, hts[(size_t)f * jc + j]);
            tmp[f] = mn;
        }
        qsort(tmp, nfr, sizeof(float), cmp_float_asc);
        ground = tmp[nfr / 4];
    }
    const float height = rmax - fminf(rmin, ground);
    out->ground = ground;
    out->height = height;
    const float ground_band = fmaxf(0.01f, 0.04f * height);
    /* leg ends: leaves on the ground (within the band) in at least 15% of the frames */
    uint32_t leaves[DETECT_MAX_LEAVES], nl = 0;
    for (uint32_t j = 0; r == PP_OK && j < jc && nl < DETECT_MAX_LEAVES; ++j) {
        if (children[j] != 0 || (deform_or_null && !deform_or_null[j])) continue;
        uint32_t down = 0;
        for (uint32_t f = 0; f < nfr; ++f) down += hts[(size_t)f * jc + j] <= ground + ground_band;
        if ((float)down >= 0.15f * (float)nfr && down > 0) leaves[nl++] = j;
    }
    /* contact joint of each leaf: climb while the joint stays within the foot band of the
     * leaf (its median height over the leaf's ground frames) and while it is no ancestor of
     * another leg's leaf (one that is on the ground at other times: a different leg) */
    int32_t feet[DETECT_MAX_LEAVES];
    uint32_t nf = 0;
    for (uint32_t li = 0; li < nl; ++li) {
        const uint32_t j = leaves[li];
        float top = rest_y[j];
        for (int32_t a = sk->parents[j]; a >= 0; a = sk->parents[a]) {
            top = fmaxf(top, rest_y[a]);
            if (children[a] > 1 && rest_y[a] - rest_y[j] > 0.25f * height) break;
        }
        const float leg = fmaxf(top - rest_y[j], 0.25f * height);
        /* a foot is flat: a joint up to 12% of the leg above the leaf always counts, one up
         * to 30% only when it lies at least half as far from the leaf horizontally as it rises (a
         * human's or KayKit's ankle over the toes; not a quadruped's hock over the paw) */
        const float foot_band = fmaxf(0.01f, 0.12f * leg), flat_band = fmaxf(0.01f, 0.3f * leg);
        const pp_vec3 leaf_rest = pp_mat4_translation(&model[j]);
        int32_t best = (int32_t)j;
        for (int32_t b = sk->parents[j]; b >= 0 && sk->parents[b] >= 0; b = sk->parents[b]) { /* never a root */
            uint32_t n = 0;
            for (uint32_t f = 0; f < nfr; ++f)
                if (hts[(size_t)f * jc + j] <= ground + ground_band)
                    tmp[n++] = hts[(size_t)f * jc + (uint32_t)b] - hts[(size_t)f * jc + j];
            if (!n) break;
            const float rise = pp_median(tmp, n);
            const pp_vec3 br = pp_mat4_translation(&model[b]);
            const float horiz = sqrtf((br.x - leaf_rest.x) * (br.x - leaf_rest.x) + (br.z - leaf_rest.z) * (br.z - leaf_rest.z));
            const int on_foot = rise <= foot_band || (rise <= flat_band && horiz >= 0.5f * rise);
            if (!on_foot || (deform_or_null && !deform_or_null[b])) break;
            int other_leg = 0;
            for (uint32_t lk = 0; lk < nl && !other_leg; ++lk) {
                const uint32_t k = leaves[lk];
                if (k == j) continue;
                int under = 0;
                for (int32_t a = sk->parents[k]; a >= 0 && !under; a = sk->parents[a]) under = a == b;
                if (!under) continue;
                /* each leaf low in its own height range (a quarter of it, as the contacts) */
                float lo_j = INFINITY, hi_j = -INFINITY, lo_k = INFINITY, hi_k = -INFINITY;
                for (uint32_t f = 0; f < nfr; ++f) {
                    float yj = hts[(size_t)f * jc + j], yk = hts[(size_t)f * jc + k];
                    lo_j = fminf(lo_j, yj); hi_j = fmaxf(hi_j, yj);
                    lo_k = fminf(lo_k, yk); hi_k = fmaxf(hi_k, yk);
                }
                uint32_t either = 0, one = 0;
                for (uint32_t f = 0; f < nfr; ++f) {
                    int dj = hts[(size_t)f * jc + j] <= lo_j + 0.25f * (hi_j - lo_j);
                    int dk = hts[(size_t)f * jc + k] <= lo_k + 0.25f * (hi_k - lo_k);
                    either += dj || dk;
                    one += dj != dk;
                }
                other_leg = either && (float)one > 0.5f * (float)either;
            }
            if (other_leg) break;
            best = b;
        }
        int dup = 0;
        for (uint32_t k = 0; k < nf && !dup; ++k) {
            if (feet[k] == best) dup = 1;
            for (int32_t a = sk->parents[best]; a >= 0 && !dup; a = sk->parents[a])
                if (a == feet[k]) dup = 1;                       /* below a foot already found */
            for (int32_t a = sk->parents[feet[k]]; a >= 0 && !dup; a = sk->parents[a])
                if (a == best) { feet[k] = best; dup = 1; }       /* above one: keep the higher */
        }
        if (!dup) feet[nf++] = best;
    }
    out->legs_found = nf;
    /* order: hints first in their order, then front (+Z) to back, left (+X) to right */
    uint32_t order[DETECT_MAX_LEAVES];
    for (uint32_t k = 0; k < nf; ++k) order[k] = k;
    for (uint32_t x = 1; x < nf; ++x)
        for (uint32_t y = x; y > 0; --y) {
            int32_t fa = feet[order[y - 1]], fb = feet[order[y]];
            int ha = -1, hb = -1;
            for (uint32_t h = 0; hint_or_null && h < hint_count; ++h) {
                if (hint_or_null[h] == fa && ha < 0) ha = (int)h;
                if (hint_or_null[h] == fb && hb < 0) hb = (int)h;
            }
            pp_vec3 pa = pp_mat4_translation(&model[fa]), pb = pp_mat4_translation(&model[fb]);
            int swap;
            if (ha >= 0 || hb >= 0) swap = hb >= 0 && (ha < 0 || hb < ha);
            else if (fabsf(pa.z - pb.z) > 0.05f * height) swap = pb.z > pa.z;
            else swap = pb.x > pa.x;
            if (!swap) break;
            uint32_t t = order[y - 1];
            order[y - 1] = order[y];
            order[y] = t;
        }
    for (uint32_t k = 0; k < nf && out->count < PP_MAX_FEET; ++k) {
        int32_t j = feet[order[k]];
        float lowest = INFINITY;
        for (uint32_t f = 0; f < nfr; ++f) lowest = fminf(lowest, hts[(size_t)f * jc + (uint32_t)j]);
        out->joints[out->count] = j;
        out->lowest[out->count] = lowest - ground;
        out->count++;
    }
    pp_free(&al, hts); pp_free(&al, model); pp_free(&al, tmp); pp_free(&al, rest_y); pp_free(&al, children);
    return r;
}
