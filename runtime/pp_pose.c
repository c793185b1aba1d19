/* pp_pose.c: blending, synchronised sample+blend, local-to-model, skinning.
 *
 * Performance notes (the hot path is pp_sync_blend_run + pp_local_to_model_run):
 * - frame-major clips: a layer reads two contiguous rows (the bracketing frames);
 * - per-layer constants (row pointers, pre-normalised weights w*(1-a) and w*a) are
 *   computed once, so the per-joint loop is straight-line arithmetic whose only
 *   conditionals are the two (well predicted) hemisphere selects;
 * - the only libm work is one sqrt per joint rotation;
 * - local-to-model builds each joint's 3x3 rotation*scale once and combines the
 *   parent's columns 4 floats at a time (f4: plain C that gcc/clang SLP-vectorise).
 * Measured with tools/bench (puppet-bench): 41 joints x 3 clips, sample + blend +
 * local-to-model = ~16.4k instructions per update (callgrind, gcc 12 -O2). */
#include "pp_pose.h"

#include <math.h>
#include <string.h>

static float wrap01(float x) {
    float f = x - floorf(x);
    return f < 1.0f ? f : 0.0f;
}

static int weight_ok(float w) { return pp_isfinitef(w) && w >= 0.0f; }

/* ---- N-way blend ----------------------------------------------------------------- */

bool pp_blend_validate(const pp_blend_job *job) {
    if (!job || !job->output || (job->joint_count > 0 && !job->rest)) return false;
    if (job->layer_count > 0 && !job->layers) return false;
    float total = 0.0f;
    for (uint32_t i = 0; i < job->layer_count; ++i) {
        if (!weight_ok(job->layers[i].weight)) return false;
        if (job->layers[i].weight > 0.0f && !job->layers[i].pose) return false;
        total += job->layers[i].weight;
    }
    return pp_isfinitef(total) != 0; /* the sum must not overflow */
}

pp_result pp_blend_run(const pp_blend_job *job) {
    if (!pp_blend_validate(job)) return PP_ERR_INVALID_ARGUMENT;
    const uint32_t n = job->joint_count;
    float total = 0.0f;
    for (uint32_t i = 0; i < job->layer_count; ++i) total += job->layers[i].weight;
    if (!(total > 0.0f)) {
        if (job->output != job->rest) memmove(job->output, job->rest, (size_t)n * sizeof(pp_transform));
        return PP_OK;
    }
    const float inv_total = 1.0f / total;
    pp_transform *out = job->output;
    for (uint32_t j = 0; j < n; ++j) {
        float qx = 0, qy = 0, qz = 0, qw = 0, tx = 0, ty = 0, tz = 0, sx = 0, sy = 0, sz = 0;
        for (uint32_t i = 0; i < job->layer_count; ++i) {
            const float w = job->layers[i].weight * inv_total;
            if (!(w > 0.0f)) continue;
            const pp_transform *t = &job->layers[i].pose[j];
            /* sign fix against the running sum (== the first contributing layer at first) */
            const float dot = qx * t->rotation.x + qy * t->rotation.y + qz * t->rotation.z + qw * t->rotation.w;
            const float ws = dot < 0.0f ? -w : w;
            qx += t->rotation.x * ws;
            qy += t->rotation.y * ws;
            qz += t->rotation.z * ws;
            qw += t->rotation.w * ws;
            tx += t->translation.x * w;
            ty += t->translation.y * w;
            tz += t->translation.z * w;
            sx += t->scale.x * w;
            sy += t->scale.y * w;
            sz += t->scale.z * w;
        }
        const float len2 = qx * qx + qy * qy + qz * qz + qw * qw;
        pp_transform r;
        if (len2 > 1e-20f) {
            const float inv = 1.0f / sqrtf(len2);
            r.rotation = (pp_quat){qx * inv, qy * inv, qz * inv, qw * inv};
        } else {
            r.rotation = job->rest[j].rotation; /* opposite rotations cancelled exactly */
        }
        r.translation = (pp_vec3){tx, ty, tz};
        r.scale = (pp_vec3){sx, sy, sz};
        out[j] = r; /* after all reads: output may alias a layer's pose */
    }
    return PP_OK;
}

/* ---- Synchronised cycles --------------------------------------------------------- */

float pp_sync_clip_ratio(const pp_clip *clip, float phase) {
    if (!clip || !pp_isfinitef(phase)) return 0.0f;
    return wrap01(phase + clip->sync_phase);
}

/* ---- Registration by contact events (PP_SYNC_CONTACTS) ---- */

#define SYNC_MAX_FEET (PP_SYNC_MAX_MARKERS / 2)
#define SYNC_MIN_GAP 1e-3f

static float contact_length(const pp_contact *c) {
    float l = c->end - c->start;
    return l < 0.0f ? l + 1.0f : l;
}

static bool contact_full(const pp_contact *c) { return contact_length(c) >= 0.999f; }

/* Per foot (the first SYNC_MAX_FEET contact joints) its longest contact's touchdown and
 * lift-off; a foot planted throughout has none. count 0 when the markers are unusable
 * (none at the sync marker, or closer than SYNC_MIN_GAP). */
void pp_sync_markers_of(const pp_clip *c, pp_sync_markers *out) {
    if (!out) return;
    out->count = 0;
    if (!c || !c->contacts || c->contact_count == 0) return;
    uint32_t joints[SYNC_MAX_FEET], nj = 0;
    for (uint32_t q = 0; q < c->contact_count; ++q) {
        uint32_t j = c->contacts[q].joint, k = 0;
        while (k < nj && joints[k] != j) ++k;
        if (k == nj && nj < SYNC_MAX_FEET) joints[nj++] = j;
    }
    pp_sync_markers e;
    memset(&e, 0, sizeof e);
    for (uint32_t k = 0; k < nj; ++k) {
        int best = -1;
        bool full = false;
        for (uint32_t q = 0; q < c->contact_count; ++q) {
            const pp_contact *ct = &c->contacts[q];
            if (ct->joint != joints[k]) continue;
            if (!pp_isfinitef(ct->start) || !pp_isfinitef(ct->end)) return;
            if (contact_full(ct)) full = true;
            else if (best < 0 || contact_length(ct) > contact_length(&c->contacts[best])) best = (int)q;
        }
        if (full || best < 0 || joints[k] > UINT32_MAX / 2u - 1u) continue;
        const float ends[2] = {c->contacts[best].start, c->contacts[best].end};
        for (uint32_t u = 0; u < 2; ++u) {
            float at = wrap01(ends[u] - c->sync_phase);
            if (at > 1.0f - 1e-4f) at = 0.0f;
            e.key[e.count] = joints[k] * 2u + u;
            e.at[e.count] = at;
            e.count++;
        }
    }
    /* insertion sort by phase */
    for (uint32_t a = 1; a < e.count; ++a)
        for (uint32_t b = a; b > 0 && e.at[b] < e.at[b - 1]; --b) {
            float t = e.at[b]; e.at[b] = e.at[b - 1]; e.at[b - 1] = t;
            uint32_t x = e.key[b]; e.key[b] = e.key[b - 1]; e.key[b - 1] = x;
        }
    if (e.count == 0 || e.at[0] > 1e-4f) return;
    e.at[0] = 0.0f;
    /* events closer than SYNC_MIN_GAP happen together (a trot's diagonal pair): one phase */
    for (uint32_t a = 1; a < e.count; ++a)
        if (e.at[a] - e.at[a - 1] < SYNC_MIN_GAP) e.at[a] = e.at[a - 1];
    if (e.count > 1 && e.at[e.count - 1] > 1.0f - SYNC_MIN_GAP) return;
    *out = e;
}

/* Keeps in seq[0..*n) (keys, with the lead layer's phases at[]) the longest subsequence
 * it shares, in order, with m's touchdowns (LCS over at most PP_SYNC_MAX_MARKERS keys).
 * Matching only touchdowns within a quarter cycle of each other was tried on the
 * quadruped's walk/trot/gallop: it left most blends phase-synced and doubled the sweep's
 * foot skate (5.7 against 3.0 cm/s). */
static void common_touchdowns(uint32_t *seq, float *at, uint32_t *n, const pp_sync_markers *m) {
    uint32_t other[PP_SYNC_MAX_MARKERS], no = 0;
    for (uint32_t a = 0; a < m->count && a < PP_SYNC_MAX_MARKERS; ++a)
        if (!(m->key[a] & 1u)) other[no++] = m->key[a];
    uint8_t L[PP_SYNC_MAX_MARKERS + 1][PP_SYNC_MAX_MARKERS + 1];
    memset(L, 0, sizeof L);
#define SYNC_MATCH(i, j) (seq[i] == other[j])
    for (uint32_t i = *n; i-- > 0;)
        for (uint32_t j = no; j-- > 0;)
            L[i][j] = SYNC_MATCH(i, j) ? (uint8_t)(L[i + 1][j + 1] + 1u)
                                       : (L[i + 1][j] > L[i][j + 1] ? L[i + 1][j] : L[i][j + 1]);
    uint32_t out[PP_SYNC_MAX_MARKERS], k = 0, i = 0, j = 0;
    float oa[PP_SYNC_MAX_MARKERS];
    while (i < *n && j < no) {
        if (SYNC_MATCH(i, j) && L[i][j] == L[i + 1][j + 1] + 1u) { oa[k] = at[i]; out[k++] = seq[i]; ++i; ++j; }
        else if (L[i + 1][j] >= L[i][j + 1]) ++i;
        else ++j;
    }
#undef SYNC_MATCH
    memcpy(seq, out, sizeof(uint32_t) * k);
    memcpy(at, oa, sizeof(float) * k);
    *n = k;
}

/* m's markers whose keys are in keys[0..n) (in m's order). */
static void keep_keys(const pp_sync_markers *in, const uint32_t *keys, uint32_t n, pp_sync_markers *out) {
    out->count = 0;
    for (uint32_t a = 0; a < in->count && a < PP_SYNC_MAX_MARKERS; ++a)
        for (uint32_t k = 0; k < n; ++k)
            if (in->key[a] == keys[k]) {
                out->key[out->count] = in->key[a];
                out->at[out->count] = in->at[a];
                out->count++;
                break;
            }
}

/* m with only its touchdowns (downs_only) or as is. */
static void filter_markers(const pp_sync_markers *in, bool downs_only, pp_sync_markers *out) {
    out->count = 0;
    for (uint32_t a = 0; a < in->count && a < PP_SYNC_MAX_MARKERS; ++a) {
        if (downs_only && (in->key[a] & 1u)) continue;
        out->key[out->count] = in->key[a];
        out->at[out->count] = in->at[a];
        out->count++;
    }
}

void pp_sync_ratios(const pp_sync_clip *layers, uint32_t count, float phase, pp_sync_mode mode,
                    float *out_ratio, float *out_slope_or_null) {
    if (!layers || !out_ratio) return;
    if (count > PP_SYNC_MAX_LAYERS) count = PP_SYNC_MAX_LAYERS;
    pp_sync_markers m[PP_SYNC_MAX_LAYERS];
    for (uint32_t i = 0; i < count; ++i) {
        m[i].count = 0;
        if (mode == PP_SYNC_CONTACTS && count > 1 && weight_ok(layers[i].weight) && layers[i].weight > 0.0f)
            pp_sync_markers_of(layers[i].clip, &m[i]);
    }
    pp_sync_ratios_markers(layers, m, count, phase, mode, out_ratio, out_slope_or_null);
}

void pp_sync_ratios_markers(const pp_sync_clip *layers, const pp_sync_markers *markers, uint32_t count,
                            float phase, pp_sync_mode mode, float *out_ratio, float *out_slope_or_null) {
    if (!layers || !out_ratio) return;
    if (count > PP_SYNC_MAX_LAYERS) count = PP_SYNC_MAX_LAYERS;
    const float ph = pp_isfinitef(phase) ? wrap01(phase) : 0.0f;
    for (uint32_t i = 0; i < count; ++i) {
        out_ratio[i] = layers[i].clip ? wrap01(ph + layers[i].clip->sync_phase) : 0.0f;
        if (out_slope_or_null) out_slope_or_null[i] = 1.0f;
    }
    if (mode != PP_SYNC_CONTACTS || count < 2 || !markers) return;
    pp_sync_markers ev[PP_SYNC_MAX_LAYERS];
    bool has[PP_SYNC_MAX_LAYERS];
    int lead = -1;
    uint32_t with = 0;
    for (uint32_t i = 0; i < count; ++i) {
        has[i] = layers[i].clip && weight_ok(layers[i].weight) && layers[i].weight > 0.0f &&
                 markers[i].count >= 2 && markers[i].count <= PP_SYNC_MAX_MARKERS;
        if (!has[i]) continue;
        ++with;
        if (lead < 0 || layers[i].weight > layers[lead].weight) lead = (int)i;
    }
    if (with < 2) return;   /* one stepping layer: its own timing is the shared one */
    bool ok = false;
    for (int pass = 0; pass < 2 && !ok; ++pass) {
        filter_markers(&markers[lead], pass == 1, &ev[lead]);
        ok = ev[lead].count >= 2;
        for (uint32_t i = 0; i < count && ok; ++i) {
            if (!has[i] || (int)i == lead) continue;
            filter_markers(&markers[i], pass == 1, &ev[i]);
            if (ev[i].count != ev[lead].count) ok = false;
            for (uint32_t a = 0; a < ev[i].count && ok; ++a)
                if (ev[i].key[a] != ev[lead].key[a]) ok = false;
        }
    }
    if (!ok) {
        /* the touchdowns every layer has in the same order, starting at the sync marker */
        uint32_t seq[PP_SYNC_MAX_MARKERS], n = 0;
        float seq_at[PP_SYNC_MAX_MARKERS];
        for (uint32_t a = 0; a < markers[lead].count && a < PP_SYNC_MAX_MARKERS; ++a)
            if (!(markers[lead].key[a] & 1u)) {
                seq_at[n] = markers[lead].at[a];
                seq[n++] = markers[lead].key[a];
            }
        for (uint32_t i = 0; i < count; ++i)
            if (has[i] && (int)i != lead) common_touchdowns(seq, seq_at, &n, &markers[i]);
        if (n < 2) return;
        ok = true;
        for (uint32_t i = 0; i < count && ok; ++i) {
            if (!has[i]) continue;
            keep_keys(&markers[i], seq, n, &ev[i]);
            /* the shared sequence must be each layer's own order and start at its phase 0 */
            if (ev[i].count != n || ev[i].at[0] != 0.0f) ok = false;
            for (uint32_t a = 0; a < n && ok; ++a)
                if (ev[i].key[a] != seq[a]) ok = false;
        }
        if (!ok) return;
    }
    const uint32_t K = ev[lead].count;
    double E[PP_SYNC_MAX_MARKERS + 1] = {0}, wsum = 0.0;
    for (uint32_t i = 0; i < count; ++i) {
        if (!has[i]) continue;
        const double w = (double)layers[i].weight;
        wsum += w;
        for (uint32_t a = 0; a < K; ++a) E[a] += w * (double)ev[i].at[a];
    }
    for (uint32_t a = 0; a < K; ++a) E[a] /= wsum;
    E[0] = 0.0;
    E[K] = 1.0;
    uint32_t k = 0;
    while (k + 1 < K && (double)ph >= E[k + 1]) ++k;
    for (uint32_t i = 0; i < count; ++i) {
        if (!has[i]) continue;
        const double a0 = (double)ev[i].at[k], a1 = k + 1 < K ? (double)ev[i].at[k + 1] : 1.0;
        const double span = E[k + 1] - E[k];
        const double slope = span > 1e-9 ? (a1 - a0) / span : 1.0;
        const double local = a0 + ((double)ph - E[k]) * slope;
        out_ratio[i] = wrap01((float)(local + (double)layers[i].clip->sync_phase));
        if (out_slope_or_null) out_slope_or_null[i] = (float)slope;
    }
}

float pp_sync_contact_threshold(pp_sync_mode mode) {
    return mode == PP_SYNC_CONTACTS ? 1.0f - PP_SYNC_LIFT_SHARE : 0.5f;
}

float pp_sync_contact_share(const pp_sync_clip *layers, uint32_t count, float phase, pp_sync_mode mode,
                            uint32_t joint) {
    if (!layers) return -1.0f;
    if (count > PP_SYNC_MAX_LAYERS) count = PP_SYNC_MAX_LAYERS;
    float ratio[PP_SYNC_MAX_LAYERS];
    pp_sync_ratios(layers, count, phase, mode, ratio, NULL);
    return pp_sync_contact_share_ratios(layers, count, ratio, joint);
}

float pp_sync_contact_share_ratios(const pp_sync_clip *layers, uint32_t count, const float *ratio,
                                   uint32_t joint) {
    if (!layers || !ratio) return -1.0f;
    if (count > PP_SYNC_MAX_LAYERS) count = PP_SYNC_MAX_LAYERS;
    double in = 0.0, known = 0.0;
    for (uint32_t i = 0; i < count; ++i) {
        const pp_clip *c = layers[i].clip;
        if (!c || !c->contacts || !weight_ok(layers[i].weight) || !(layers[i].weight > 0.0f)) continue;
        bool labelled = false, active = false;
        for (uint32_t q = 0; q < c->contact_count; ++q) {
            if (c->contacts[q].joint != joint) continue;
            labelled = true;
            if (pp_contact_active(&c->contacts[q], ratio[i])) active = true;
        }
        if (!labelled) continue;
        known += (double)layers[i].weight;
        if (active) in += (double)layers[i].weight;
    }
    return known > 0.0 ? (float)(in / known) : -1.0f;
}

float pp_sync_duration(const pp_sync_clip *layers, uint32_t count) {
    if (!layers) return 0.0f;
    double wd = 0.0, w = 0.0;
    for (uint32_t i = 0; i < count; ++i) {
        if (!layers[i].clip || !weight_ok(layers[i].weight) || !(layers[i].weight > 0.0f)) continue;
        wd += (double)layers[i].weight * (double)layers[i].clip->duration;
        w += (double)layers[i].weight;
    }
    return w > 0.0 ? (float)(wd / w) : 0.0f;
}

float pp_sync_advance(const pp_sync_clip *layers, uint32_t count, float phase, float dt, float speed_factor) {
    float p = pp_isfinitef(phase) ? wrap01(phase) : 0.0f;
    float d = pp_sync_duration(layers, count);
    if (!(d > 0.0f) || !pp_isfinitef(dt) || !pp_isfinitef(speed_factor)) return p;
    double np = (double)p + (double)dt * (double)speed_factor / (double)d;
    np -= floor(np);
    float r = (float)np;
    return r < 1.0f ? r : 0.0f;
}

bool pp_sync_blend_validate(const pp_sync_blend_job *job) {
    if (!job || !job->skeleton || !job->output) return false;
    const pp_skeleton *sk = job->skeleton;
    if (sk->joint_count > 0 && !sk->rest) return false;
    if (job->output_count < sk->joint_count) return false;
    if (!pp_isfinitef(job->phase)) return false;
    if (job->layer_count > PP_SYNC_MAX_LAYERS) return false;
    if (job->layer_count > 0 && !job->layers) return false;
    if ((unsigned)job->mode >= PP_SYNC_MODE_COUNT_) return false;
    for (uint32_t i = 0; job->ratios && i < job->layer_count; ++i)
        if (!(job->ratios[i] >= 0.0f && job->ratios[i] <= 1.0f)) return false;
    float total = 0.0f;
    for (uint32_t i = 0; i < job->layer_count; ++i) {
        const pp_sync_clip *l = &job->layers[i];
        if (!weight_ok(l->weight)) return false;
        if (!l->clip) return false;
        if (!l->clip->frames || l->clip->frame_count == 0 || l->clip->joint_count < sk->joint_count) return false;
        total += l->weight;
    }
    return pp_isfinitef(total) != 0; /* the sum must not overflow */
}

typedef struct layer_rows {
    const pp_transform *a, *b; /* bracketing frames */
    float wa, wb;              /* normalised weight * (1 - alpha), * alpha */
    float c, k;                /* |(1 - alpha) qa + alpha qb|^2 = c + k |qa . qb| for unit keys */
} layer_rows;

/* Per-joint accumulation of one layer into the running sums (the inner kernel).
 * The layer's rotation is its nlerp between the bracketing frames, normalised as
 * pp_sample_run normalises it, so that the blend weighs every layer by its weight alone
 * (an un-normalised lerp is shorter by cos of half the angle between the frames, and a
 * joint that turns a lot between two frames would lose weight). The length comes from
 * the dot product already needed for the sign fix: |(1-a) qa + a qb|^2 = c + k |qa.qb|
 * with c = (1-a)^2 + a^2 and k = 2 a (1-a), for unit keys (the loader accepts keys of
 * unit length to 1e-3; the bake writes them unit to float rounding). */
#define PP_ACCUMULATE_LAYER(L, j)                                                                     \
    do {                                                                                              \
        const pp_transform *restrict ta_ = &(L).a[j], *restrict tb_ = &(L).b[j];                      \
        const float wa_ = (L).wa;                                                                     \
        const float d_ = (ta_->rotation.x * tb_->rotation.x + ta_->rotation.z * tb_->rotation.z) +    \
                         (ta_->rotation.y * tb_->rotation.y + ta_->rotation.w * tb_->rotation.w);     \
        const float wb_ = d_ < 0.0f ? -(L).wb : (L).wb;                                               \
        const float f_ = 1.0f / sqrtf((L).c + (L).k * fabsf(d_));                                     \
        const float x_ = ta_->rotation.x * wa_ + tb_->rotation.x * wb_;                               \
        const float y_ = ta_->rotation.y * wa_ + tb_->rotation.y * wb_;                               \
        const float z_ = ta_->rotation.z * wa_ + tb_->rotation.z * wb_;                               \
        const float w_ = ta_->rotation.w * wa_ + tb_->rotation.w * wb_;                               \
        const float s_ = ((qx * x_ + qz * z_) + (qy * y_ + qw * w_)) < 0.0f ? -f_ : f_;               \
        qx += x_ * s_;                                                                                \
        qy += y_ * s_;                                                                                \
        qz += z_ * s_;                                                                                \
        qw += w_ * s_;                                                                                \
        const float wbt_ = (L).wb;                                                                    \
        tx += ta_->translation.x * wa_ + tb_->translation.x * wbt_;                                   \
        ty += ta_->translation.y * wa_ + tb_->translation.y * wbt_;                                   \
        tz += ta_->translation.z * wa_ + tb_->translation.z * wbt_;                                   \
        sx += ta_->scale.x * wa_ + tb_->scale.x * wbt_;                                               \
        sy += ta_->scale.y * wa_ + tb_->scale.y * wbt_;                                               \
        sz += ta_->scale.z * wa_ + tb_->scale.z * wbt_;                                               \
    } while (0)

static inline void store_joint(pp_transform *restrict o, float qx, float qy, float qz, float qw, float tx,
                               float ty, float tz, float sx, float sy, float sz, const pp_transform *rest) {
    const float len2 = qx * qx + qy * qy + qz * qz + qw * qw;
    if (len2 > 1e-20f) {
        const float inv = 1.0f / sqrtf(len2);
        o->rotation.x = qx * inv;
        o->rotation.y = qy * inv;
        o->rotation.z = qz * inv;
        o->rotation.w = qw * inv;
    } else {
        o->rotation = rest->rotation;
    }
    o->translation.x = tx;
    o->translation.y = ty;
    o->translation.z = tz;
    o->scale.x = sx;
    o->scale.y = sy;
    o->scale.z = sz;
}

/* The per-layer rows of the bracketing frames; returns the row count (0: all weights 0). */
static uint32_t sync_rows(const pp_sync_blend_job *job, layer_rows *rows) {
    uint32_t count = 0;
    float total = 0.0f;
    for (uint32_t i = 0; i < job->layer_count; ++i) total += job->layers[i].weight;
    if (!(total > 0.0f)) return 0;
    const float inv_total = 1.0f / total;
    float own[PP_SYNC_MAX_LAYERS];
    const float *ratio = job->ratios;
    if (!ratio) {
        pp_sync_ratios(job->layers, job->layer_count, job->phase, job->mode, own, NULL);
        ratio = own;
    }
    for (uint32_t i = 0; i < job->layer_count; ++i) {
        const pp_sync_clip *l = &job->layers[i];
        if (!(l->weight > 0.0f)) continue;
        const pp_clip *c = l->clip;
        const float w = l->weight * inv_total;
        uint32_t i0 = 0, i1 = 0;
        float a = 0.0f;
        if (c->frame_count > 1) {
            float t = ratio[i] * (float)(c->frame_count - 1);
            i0 = (uint32_t)t;
            if (i0 > c->frame_count - 2) i0 = c->frame_count - 2;
            i1 = i0 + 1;
            a = pp_clampf(t - (float)i0, 0.0f, 1.0f);
        }
        rows[count].a = c->frames + (size_t)i0 * c->joint_count;
        rows[count].b = c->frames + (size_t)i1 * c->joint_count;
        rows[count].wa = w * (1.0f - a);
        rows[count].wb = w * a;
        rows[count].c = (1.0f - a) * (1.0f - a) + a * a;
        rows[count].k = 2.0f * a * (1.0f - a);
        ++count;
    }
    return count;
}

pp_result pp_sync_blend_run(const pp_sync_blend_job *job) {
    if (!pp_sync_blend_validate(job)) return PP_ERR_INVALID_ARGUMENT;
    const pp_skeleton *sk = job->skeleton;
    const uint32_t n = sk->joint_count;
    layer_rows rows[PP_SYNC_MAX_LAYERS];
    const uint32_t count = sync_rows(job, rows);
    if (!count) {
        memcpy(job->output, sk->rest, (size_t)n * sizeof(pp_transform));
        return PP_OK;
    }
    pp_transform *restrict out = job->output;
    const pp_transform *rest = sk->rest;
    for (uint32_t j = 0; j < n; ++j) {
        float qx = 0, qy = 0, qz = 0, qw = 0, tx = 0, ty = 0, tz = 0, sx = 0, sy = 0, sz = 0;
        for (uint32_t k = 0; k < count; ++k) PP_ACCUMULATE_LAYER(rows[k], j);
        store_joint(&out[j], qx, qy, qz, qw, tx, ty, tz, sx, sy, sz, &rest[j]);
    }
    return PP_OK;
}

pp_result pp_sync_blend_joints_run(const pp_sync_blend_job *job, const uint16_t *joints, uint32_t joint_count) {
    if (!pp_sync_blend_validate(job) || (joint_count && !joints)) return PP_ERR_INVALID_ARGUMENT;
    const pp_skeleton *sk = job->skeleton;
    for (uint32_t i = 0; i < joint_count; ++i)
        if (joints[i] >= sk->joint_count) return PP_ERR_INVALID_ARGUMENT;
    layer_rows rows[PP_SYNC_MAX_LAYERS];
    const uint32_t count = sync_rows(job, rows);
    pp_transform *restrict out = job->output;
    const pp_transform *rest = sk->rest;
    for (uint32_t i = 0; i < joint_count; ++i) {
        const uint32_t j = joints[i];
        if (!count) {
            out[j] = rest[j];
            continue;
        }
        float qx = 0, qy = 0, qz = 0, qw = 0, tx = 0, ty = 0, tz = 0, sx = 0, sy = 0, sz = 0;
        for (uint32_t k = 0; k < count; ++k) PP_ACCUMULATE_LAYER(rows[k], j);
        store_joint(&out[j], qx, qy, qz, qw, tx, ty, tz, sx, sy, sz, &rest[j]);
    }
    return PP_OK;
}

pp_root_velocity pp_sync_root_velocity(const pp_sync_clip *layers, uint32_t count, float phase) {
    return pp_sync_root_velocity_mode(layers, count, phase, PP_SYNC_PHASE);
}

pp_root_velocity pp_sync_root_velocity_mode(const pp_sync_clip *layers, uint32_t count, float phase,
                                            pp_sync_mode mode) {
    pp_root_velocity v = {{0.0f, 0.0f, 0.0f}, 0.0f};
    float d = pp_sync_duration(layers, count);
    if (!(d > 0.0f) || !pp_isfinitef(phase) || count > PP_SYNC_MAX_LAYERS) return v;
    float ratio[PP_SYNC_MAX_LAYERS], slope[PP_SYNC_MAX_LAYERS];
    pp_sync_ratios(layers, count, phase, mode, ratio, slope);
    double total = 0.0, vx = 0.0, vy = 0.0, vz = 0.0, vyaw = 0.0;
    for (uint32_t i = 0; i < count; ++i) {
        const pp_sync_clip *l = &layers[i];
        if (!l->clip || !weight_ok(l->weight) || !(l->weight > 0.0f)) continue;
        total += (double)l->weight;
        const pp_clip *c = l->clip;
        if (!(c->flags & PP_CLIP_ROOT_MOTION) || !c->root_motion || c->frame_count < 2) continue;
        float t = ratio[i] * (float)(c->frame_count - 1);
        uint32_t i0 = (uint32_t)t;
        if (i0 > c->frame_count - 2) i0 = c->frame_count - 2;
        float a = pp_clampf(t - (float)i0, 0.0f, 1.0f);
        const pp_root_sample *s0 = &c->root_motion[i0], *s1 = &c->root_motion[i0 + 1];
        /* displacement per unit of ratio, expressed in the root's current heading */
        double per = (double)(c->frame_count - 1);
        double dx = ((double)s1->position.x - (double)s0->position.x) * per;
        double dy = ((double)s1->position.y - (double)s0->position.y) * per;
        double dz = ((double)s1->position.z - (double)s0->position.z) * per;
        double yaw = (double)s0->yaw + ((double)s1->yaw - (double)s0->yaw) * (double)a;
        double cy = cos(yaw), sy = sin(yaw);
        double lx = dx * cy - dz * sy, lz = dx * sy + dz * cy; /* R(-yaw) */
        double w = (double)l->weight * (double)slope[i];
        vx += w * lx;
        vy += w * dy;
        vz += w * lz;
        vyaw += w * ((double)s1->yaw - (double)s0->yaw) * per;
    }
    if (!(total > 0.0)) return v;
    /* ratio advances at 1/D per second in the blend */
    double k = 1.0 / (total * (double)d);
    v.linear = pp_v3((float)(vx * k), (float)(vy * k), (float)(vz * k));
    v.yaw_rate = (float)(vyaw * k);
    return v;
}

/* ---- Local to model -------------------------------------------------------------- */

bool pp_local_to_model_validate(const pp_local_to_model_job *job) {
    if (!job || !job->skeleton || !job->input || !job->output) return false;
    if (job->skeleton->joint_count > 0 && !job->skeleton->parents) return false;
    if (job->output_count < job->skeleton->joint_count) return false;
    return true;
}

/* Four floats handled lane by lane in straight-line code: gcc/clang turn these into
 * SIMD (SSE, NEON, wasm simd128) by SLP vectorisation, with no intrinsics. */
typedef struct f4 { float v[4]; } f4;

_Static_assert(sizeof(pp_mat4) == 64, "pp_mat4 must be 16 packed floats");

static inline f4 f4_load(const float *p) { f4 r; memcpy(&r, p, sizeof r); return r; }
static inline void f4_store(float *p, f4 a) { memcpy(p, &a, sizeof a); }
/* a*x + b*y + c*z (+ d) */
static inline f4 f4_comb3(f4 a, float x, f4 b, float y, f4 c, float z) {
    f4 r;
    for (int k = 0; k < 4; ++k) r.v[k] = a.v[k] * x + b.v[k] * y + c.v[k] * z;
    return r;
}
static inline f4 f4_comb3_add(f4 a, float x, f4 b, float y, f4 c, float z, f4 d) {
    f4 r;
    for (int k = 0; k < 4; ++k) r.v[k] = a.v[k] * x + b.v[k] * y + c.v[k] * z + d.v[k];
    return r;
}

/* The 3x3 rotation*scale block of a TRS, column-major: m[col*3 + row]. */
static inline void rs_from_trs(float m[9], const pp_transform *t) {
    const float x = t->rotation.x, y = t->rotation.y, z = t->rotation.z, w = t->rotation.w;
    const float x2 = x + x, y2 = y + y, z2 = z + z;
    const float xx = x * x2, yy = y * y2, zz = z * z2;
    const float xy = x * y2, xz = x * z2, yz = y * z2;
    const float wx = w * x2, wy = w * y2, wz = w * z2;
    const float sx = t->scale.x, sy = t->scale.y, sz = t->scale.z;
    m[0] = (1.0f - (yy + zz)) * sx;
    m[1] = (xy + wz) * sx;
    m[2] = (xz - wy) * sx;
    m[3] = (xy - wz) * sy;
    m[4] = (1.0f - (xx + zz)) * sy;
    m[5] = (yz + wx) * sy;
    m[6] = (xz + wy) * sz;
    m[7] = (yz - wx) * sz;
    m[8] = (1.0f - (xx + yy)) * sz;
}

/* out = P * TRS(t) for an affine P (columns loaded once; the w row rides along free) */
static inline void mul_parent_trs(float *restrict out, const float *p, const pp_transform *t) {
    float m[9];
    rs_from_trs(m, t);
    const f4 c0 = f4_load(p), c1 = f4_load(p + 4), c2 = f4_load(p + 8), c3 = f4_load(p + 12);
    f4_store(out, f4_comb3(c0, m[0], c1, m[1], c2, m[2]));
    f4_store(out + 4, f4_comb3(c0, m[3], c1, m[4], c2, m[5]));
    f4_store(out + 8, f4_comb3(c0, m[6], c1, m[7], c2, m[8]));
    f4_store(out + 12, f4_comb3_add(c0, t->translation.x, c1, t->translation.y, c2, t->translation.z, c3));
}

pp_result pp_local_to_model_run(const pp_local_to_model_job *job) {
    if (!pp_local_to_model_validate(job)) return PP_ERR_INVALID_ARGUMENT;
    const uint32_t n = job->skeleton->joint_count;
    const int16_t *parents = job->skeleton->parents;
    const pp_transform *in = job->input;
    pp_mat4 *out = job->output;
    const pp_mat4 *root = job->root_or_null;
    /* one call site, so that the product is inlined: a root without root_or_null takes
     * the identity as its parent (1 * x + 0 * y is x exactly) */
    static const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const float *root_m = root ? root->m : identity;
    for (uint32_t i = 0; i < n; ++i) {
        const int p = parents[i];
        /* parent order is validated at load; stay in bounds anyway */
        const float *parent = (p >= 0 && p < (int)i) ? out[p].m : root_m;
        mul_parent_trs(out[i].m, parent, &in[i]);
    }
    return PP_OK;
}

/* ---- Skinning -------------------------------------------------------------------- */

bool pp_skinning_validate(const pp_skinning_job *job) {
    if (!job || !job->skeleton || !job->model || !job->output) return false;
    if (job->output_count < job->skeleton->joint_count) return false;
    return true;
}

pp_result pp_skinning_run(const pp_skinning_job *job) {
    if (!pp_skinning_validate(job)) return PP_ERR_INVALID_ARGUMENT;
    const uint32_t n = job->skeleton->joint_count;
    const pp_mat4 *ibm = job->skeleton->inverse_bind;
    if (!ibm) {
        if (job->output != job->model) memmove(job->output, job->model, (size_t)n * sizeof(pp_mat4));
        return PP_OK;
    }
    for (uint32_t i = 0; i < n; ++i) {
        /* general 4x4 product, column by column (output may alias model) */
        const float *a = job->model[i].m, *b = ibm[i].m;
        const f4 c0 = f4_load(a), c1 = f4_load(a + 4), c2 = f4_load(a + 8), c3 = f4_load(a + 12);
        f4 r[4];
        for (int c = 0; c < 4; ++c) {
            const f4 t = f4_comb3(c0, b[c * 4 + 0], c1, b[c * 4 + 1], c2, b[c * 4 + 2]);
            for (int k = 0; k < 4; ++k) r[c].v[k] = t.v[k] + c3.v[k] * b[c * 4 + 3];
        }
        float *o = job->output[i].m;
        for (int c = 0; c < 4; ++c) f4_store(o + c * 4, r[c]);
    }
    return PP_OK;
}
