/* pp_clip_compact.c: decoding compact clips (see pp_clip_compact.h). */
#include "pp_clip_compact.h"

#include <math.h>
#include <string.h>

static uint32_t rd32(const uint8_t *p) { uint32_t v; memcpy(&v, p, 4); return v; }
static float rdf(const uint8_t *p) { float v; memcpy(&v, p, 4); return v; }

static const char *track_word(uint32_t c) { return c == 0 ? "rotation" : c == 1 ? "translation" : "scale"; }

/* Components a track stores: rotation 4 (3 with w rebuilt), translation and scale 3. */
static uint32_t stored_components(uint32_t c, uint8_t kind) {
    if (c == 0) return (kind & PP_CLIP_COMPACT_W_REBUILT) ? 3u : 4u;
    return 3u;
}

static bool value_in_range(uint32_t c, float lo, float hi) {
    if (c == 0) return lo >= -1.01f && hi <= 1.01f;
    return lo >= -1e6f && hi <= 1e6f;
}

static float *comp_ptr(pp_transform *t, uint32_t c, uint32_t k) {
    if (c == 0) return &t->rotation.x + k;
    if (c == 1) return &t->translation.x + k;
    return &t->scale.x + k;
}

static float comp_get(const pp_transform *t, uint32_t c, uint32_t k) {
    if (c == 0) return (&t->rotation.x)[k];
    if (c == 1) return (&t->translation.x)[k];
    return (&t->scale.x)[k];
}

typedef struct bit_reader { const uint8_t *p; uint64_t pos; } bit_reader;

static uint32_t read_bits(bit_reader *r, uint32_t bits) {
    uint32_t v = 0;
    for (uint32_t i = 0; i < bits; ++i, ++r->pos)
        v |= (uint32_t)((r->p[r->pos >> 3] >> (r->pos & 7u)) & 1u) << i;
    return v;
}

static pp_result corrupt(pp_diag *diag, const char *const *names, uint32_t j, uint32_t c, const char *what) {
    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "joint %u ('%s') %s: %s", j, names ? names[j] : "?",
                       track_word(c), what);
}

pp_result pp_clip_compact_decode(const uint8_t *blob, size_t size, uint32_t frame_count, uint32_t joint_count,
                                 const char *const *names, pp_transform *out, pp_diag *diag) {
    if (!blob || !out || frame_count == 0 || joint_count == 0 || joint_count > PP_MAX_JOINTS)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "compact clip: bad arguments");
    if (size < PP_CLIP_COMPACT_HEAD)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "compact clip: %zu bytes, the head alone is %u", size,
                           PP_CLIP_COMPACT_HEAD);
    const uint32_t stride = rd32(blob), keys = rd32(blob + 4), joints = rd32(blob + 8);
    if (rd32(blob + 12) != 0)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "compact clip: reserved field is not zero");
    if (joints != joint_count)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "compact clip: %u joints, the clip has %u", joints,
                           joint_count);
    if (stride == 0 || stride > frame_count || (frame_count - 1u) % stride != 0 ||
        keys != (frame_count - 1u) / stride + 1u)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "compact clip: stride %u and %u keys do not fit %u frames", stride, keys, frame_count);
    const size_t tracks = (size_t)joints * 3u;
    if (tracks > size - PP_CLIP_COMPACT_HEAD)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "compact clip: the track kinds run past %zu bytes",
                           size);
    const uint8_t *kind = blob + PP_CLIP_COMPACT_HEAD;
    uint64_t floats = 0, key_bits = 0;
    for (uint32_t t = 0; t < tracks; ++t) {
        const uint32_t c = t % 3u, bits = kind[t] & 0x1Fu;
        if ((kind[t] & 0xC0u) != 0 || bits > PP_CLIP_COMPACT_MAX_BITS ||
            ((kind[t] & PP_CLIP_COMPACT_W_REBUILT) && (c != 0 || bits == 0)))
            return corrupt(diag, names, t / 3u, c, "unknown track kind");
        const uint32_t m = stored_components(c, kind[t]);
        floats += bits ? 2u * m : (c == 0 ? 4u : 3u);
        key_bits += (uint64_t)bits * m;
    }
    const size_t P = pp_align_up(PP_CLIP_COMPACT_HEAD + tracks, 4);
    if (P > size || floats > (size - P) / 4u)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "compact clip: track values run past %zu bytes", size);
    for (size_t k = PP_CLIP_COMPACT_HEAD + tracks; k < P; ++k)
        if (blob[k] != 0) return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "compact clip: padding is not zero");
    const size_t B = P + (size_t)floats * 4u;
    /* key_bits <= 1024 * 3 * 4 * 16; keys <= frame_count */
    const uint64_t total_bits = key_bits * (uint64_t)keys;
    const uint64_t bytes = (total_bits + 7u) / 8u;
    if (bytes != (uint64_t)(size - B))
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "compact clip: %zu bytes, its tracks need %llu", size, (unsigned long long)(B + bytes));
    if (total_bits % 8u != 0) {
        const uint8_t last = blob[size - 1];
        if ((last >> (total_bits % 8u)) != 0)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "compact clip: bits past the last key are not zero");
    }
    /* values: constants straight into every frame; quantised keys at key frames */
    const uint8_t *fv = blob + P;
    bit_reader br = {blob + B, 0};
    for (uint32_t pass = 0; pass < 2; ++pass) {
        /* pass 0 checks the floats and writes constants; pass 1 reads the keys */
        size_t at = 0;
        for (uint32_t key = 0; key < (pass ? keys : 1u); ++key) {
            at = 0;
            for (uint32_t t = 0; t < tracks; ++t) {
                const uint32_t j = t / 3u, c = t % 3u, bits = kind[t] & 0x1Fu;
                const uint32_t m = stored_components(c, kind[t]);
                if (bits == 0) {
                    const uint32_t n = c == 0 ? 4u : 3u;
                    if (pass == 0) {
                        float v[4];
                        for (uint32_t q = 0; q < n; ++q) {
                            v[q] = rdf(fv + 4u * (at + q));
                            if (!isfinite(v[q]) || !value_in_range(c, v[q], v[q]))
                                return corrupt(diag, names, j, c, "constant value out of range");
                        }
                        if (c == 0) {
                            const float len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3];
                            if (!(len2 > 1e-12f)) return corrupt(diag, names, j, c, "zero-length rotation");
                            const float inv = 1.0f / sqrtf(len2);
                            for (uint32_t q = 0; q < 4; ++q) v[q] *= inv;
                        }
                        for (uint32_t f = 0; f < frame_count; ++f)
                            for (uint32_t q = 0; q < n; ++q) *comp_ptr(&out[(size_t)f * joints + j], c, q) = v[q];
                    }
                    at += n;
                    continue;
                }
                const float scale = 1.0f / (float)((1u << bits) - 1u);
                float v[4] = {0, 0, 0, 0};
                for (uint32_t q = 0; q < m; ++q) {
                    const float lo = rdf(fv + 4u * (at + q)), ext = rdf(fv + 4u * (at + m + q));
                    if (pass == 0) {
                        if (!isfinite(lo) || !isfinite(ext) || ext < 0.0f || !isfinite(lo + ext) ||
                            !value_in_range(c, lo, lo + ext))
                            return corrupt(diag, names, j, c, "quantisation range out of bounds");
                        continue;
                    }
                    v[q] = lo + ext * ((float)read_bits(&br, bits) * scale);
                }
                at += 2u * m;
                if (pass == 0) continue;
                pp_transform *o = &out[(size_t)key * stride * joints + j];
                if (c == 0) {
                    if (m == 3) {
                        const float w2 = 1.0f - (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                        v[3] = w2 > 0.0f ? sqrtf(w2) : 0.0f;
                    }
                    const float len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3];
                    if (!(len2 > 1e-12f)) return corrupt(diag, names, j, c, "zero-length rotation key");
                    const float inv = 1.0f / sqrtf(len2);
                    o->rotation = (pp_quat){v[0] * inv, v[1] * inv, v[2] * inv, v[3] * inv};
                } else {
                    for (uint32_t q = 0; q < 3; ++q) *comp_ptr(o, c, q) = v[q];
                }
            }
        }
    }
    /* the frames between keys: lerp / nlerp of the two keys, as pp_sample_run blends them */
    if (stride > 1) {
        for (uint32_t key = 0; key + 1 < keys; ++key) {
            const pp_transform *a = out + (size_t)key * stride * joints, *b = a + (size_t)stride * joints;
            for (uint32_t s = 1; s < stride; ++s) {
                const float u = (float)s / (float)stride, w = 1.0f - u;
                pp_transform *o = out + ((size_t)key * stride + s) * joints;
                for (uint32_t j = 0; j < joints; ++j) {
                    for (uint32_t t = 0; t < 3; ++t) {
                        if ((kind[3u * j + t] & 0x1Fu) == 0) continue; /* constant: already written */
                        if (t == 0) {
                            const pp_quat qa = a[j].rotation, qb = b[j].rotation;
                            const float sg = pp_quat_dot(qa, qb) < 0.0f ? -u : u;
                            float x = qa.x * w + qb.x * sg, y = qa.y * w + qb.y * sg;
                            float z = qa.z * w + qb.z * sg, ww = qa.w * w + qb.w * sg;
                            const float len2 = x * x + y * y + z * z + ww * ww;
                            const float inv = len2 > 1e-20f ? 1.0f / sqrtf(len2) : 0.0f;
                            o[j].rotation = len2 > 1e-20f ? (pp_quat){x * inv, y * inv, z * inv, ww * inv} : qa;
                        } else {
                            for (uint32_t q = 0; q < 3; ++q)
                                *comp_ptr(&o[j], t, q) = comp_get(&a[j], t, q) * w + comp_get(&b[j], t, q) * u;
                        }
                    }
                }
            }
        }
    }
    return PP_OK;
}
