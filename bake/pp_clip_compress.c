/* pp_clip_compress.c: encoding compact clips (see pp_clip_compress.h). */
#include "pp_clip_compress.h"

#include <math.h>
#include <string.h>

#include "pp_clip_compact.h"
#include "pp_pose.h"

#define MAX_STRIDE 8u
#define BUDGET_STEPS 12

static float comp_get(const pp_transform *t, uint32_t c, uint32_t k) {
    if (c == 0) return (&t->rotation.x)[k];
    if (c == 1) return (&t->translation.x)[k];
    return (&t->scale.x)[k];
}

double pp_clip_compress_error(const pp_skeleton *sk, const pp_transform *fa, const pp_transform *fb,
                              uint32_t frame_count, float vd, pp_allocator allocator) {
    const uint32_t n = sk->joint_count;
    pp_allocator al = pp_allocator_resolve(&allocator);
    pp_mat4 *ma = (pp_mat4 *)pp_alloc(&al, sizeof(pp_mat4) * 2u * n, 16);
    if (!ma) return -1.0;
    pp_mat4 *mb = ma + n;
    double worst = 0.0;
    for (uint32_t f = 0; f < frame_count; ++f) {
        pp_local_to_model_job ja = {sk, fa + (size_t)f * n, ma, n, NULL};
        pp_local_to_model_job jb = {sk, fb + (size_t)f * n, mb, n, NULL};
        if (pp_local_to_model_run(&ja) != PP_OK || pp_local_to_model_run(&jb) != PP_OK) {
            worst = -1.0;
            break;
        }
        for (uint32_t j = 0; j < n; ++j) {
            const float *a = ma[j].m, *b = mb[j].m;
            for (uint32_t p = 0; p < 4; ++p) {
                double d2 = 0.0;
                for (uint32_t k = 0; k < 3; ++k) {
                    double va = (double)a[12 + k], vb = (double)b[12 + k];
                    if (p < 3) {
                        va += (double)vd * (double)a[4 * p + k];
                        vb += (double)vd * (double)b[4 * p + k];
                    }
                    d2 += (va - vb) * (va - vb);
                }
                if (d2 > worst * worst) worst = sqrt(d2);
            }
        }
    }
    pp_free(&al, ma);
    return worst;
}

typedef struct plan {
    uint8_t kind;        /* bits | PP_CLIP_COMPACT_W_REBUILT */
    uint32_t m;          /* components stored */
    float v[8];          /* constant: value; quantised: mins then extents */
} plan;

typedef struct enc {
    const pp_skeleton *sk;
    const pp_clip *clip;
    uint32_t stride, keys, joints;
    const float *reach;  /* [joints] */
    pp_transform *keyv;  /* [keys * joints] the keys, rotations with w >= 0 */
    plan *plans;         /* [joints * 3] */
} enc;

static float dequant(float lo, float ext, uint32_t q, uint32_t bits) {
    const float scale = 1.0f / (float)((1u << bits) - 1u);
    return lo + ext * ((float)q * scale);
}

static uint32_t quant(float v, float lo, float ext, uint32_t bits) {
    const uint32_t top = (1u << bits) - 1u;
    if (!(ext > 0.0f)) return 0;
    double q = floor(((double)v - (double)lo) / (double)ext * (double)top + 0.5);
    return q < 0.0 ? 0u : q > (double)top ? top : (uint32_t)q;
}

static double quat_angle(pp_quat a, pp_quat b) {
    double d = fabs((double)a.x * b.x + (double)a.y * b.y + (double)a.z * b.z + (double)a.w * b.w);
    return d >= 1.0 ? 0.0 : 2.0 * acos(d);
}

/* The rotation of key k as the decoder rebuilds it with m components of `bits`. */
static pp_quat rot_decoded(const plan *pl, pp_quat q, uint32_t bits) {
    float v[4] = {q.x, q.y, q.z, q.w}, o[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (uint32_t c = 0; c < pl->m; ++c) o[c] = dequant(pl->v[c], pl->v[pl->m + c], quant(v[c], pl->v[c], pl->v[pl->m + c], bits), bits);
    if (pl->m == 3) {
        float w2 = 1.0f - (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
        o[3] = w2 > 0.0f ? sqrtf(w2) : 0.0f;
    }
    float len = sqrtf(o[0] * o[0] + o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
    if (!(len > 1e-6f)) return (pp_quat){0, 0, 0, 1};
    return (pp_quat){o[0] / len, o[1] / len, o[2] / len, o[3] / len};
}

static void set_range(plan *pl, const enc *e, uint32_t j, uint32_t c) {
    for (uint32_t q = 0; q < pl->m; ++q) {
        float lo = INFINITY, hi = -INFINITY;
        for (uint32_t k = 0; k < e->keys; ++k) {
            float v = comp_get(&e->keyv[(size_t)k * e->joints + j], c, q);
            if (v < lo) lo = v;
            if (v > hi) hi = v;
        }
        pl->v[q] = lo;
        pl->v[pl->m + q] = hi - lo;
    }
}

/* Max error (m, at the joint's reach) of the track quantised with bits. */
static double track_error(const enc *e, const plan *pl, uint32_t j, uint32_t c, uint32_t bits) {
    double worst = 0.0;
    for (uint32_t k = 0; k < e->keys; ++k) {
        const pp_transform *t = &e->keyv[(size_t)k * e->joints + j];
        double err;
        if (c == 0) {
            err = quat_angle(t->rotation, rot_decoded(pl, t->rotation, bits)) * (double)e->reach[j];
        } else {
            err = 0.0;
            for (uint32_t q = 0; q < 3; ++q) {
                float v = comp_get(t, c, q);
                float d = dequant(pl->v[q], pl->v[3 + q], quant(v, pl->v[q], pl->v[3 + q], bits), bits);
                double dd = fabs((double)d - (double)v) * (c == 2 ? (double)e->reach[j] : 1.0);
                if (dd > err) err = dd;
            }
        }
        if (err > worst) worst = err;
    }
    return worst;
}

static uint32_t fewest_bits(const enc *e, const plan *pl, uint32_t j, uint32_t c, double budget) {
    for (uint32_t b = 1; b <= PP_CLIP_COMPACT_MAX_BITS; ++b)
        if (track_error(e, pl, j, c, b) <= budget) return b;
    return 0; /* none */
}

static void plan_tracks(enc *e, double budget) {
    for (uint32_t j = 0; j < e->joints; ++j)
        for (uint32_t c = 0; c < 3; ++c) {
            plan *pl = &e->plans[3u * j + c];
            memset(pl, 0, sizeof *pl);
            const pp_transform *t0 = &e->keyv[j];
            /* constant? */
            double dev = 0.0;
            for (uint32_t k = 1; k < e->keys; ++k) {
                const pp_transform *t = &e->keyv[(size_t)k * e->joints + j];
                double d;
                if (c == 0) d = quat_angle(t->rotation, t0->rotation) * (double)e->reach[j];
                else {
                    d = 0.0;
                    for (uint32_t q = 0; q < 3; ++q) {
                        double dq = fabs((double)comp_get(t, c, q) - (double)comp_get(t0, c, q));
                        if (dq > d) d = dq;
                    }
                    if (c == 2) d *= (double)e->reach[j];
                }
                if (d > dev) dev = d;
            }
            if (dev <= budget) {
                pl->kind = 0;
                pl->m = c == 0 ? 4u : 3u;
                for (uint32_t q = 0; q < pl->m; ++q) pl->v[q] = comp_get(t0, c, q);
                continue;
            }
            if (c != 0) {
                pl->m = 3;
                set_range(pl, e, j, c);
                uint32_t b = fewest_bits(e, pl, j, c, budget);
                pl->kind = (uint8_t)(b ? b : PP_CLIP_COMPACT_MAX_BITS);
                continue;
            }
            /* rotation: 4 components, or 3 with w rebuilt when every key has w >= 0.05 */
            float wmin = 1.0f;
            for (uint32_t k = 0; k < e->keys; ++k) {
                float w = e->keyv[(size_t)k * e->joints + j].rotation.w;
                if (w < wmin) wmin = w;
            }
            plan p4, p3;
            memset(&p4, 0, sizeof p4);
            p4.m = 4;
            set_range(&p4, e, j, c);
            uint32_t b4 = fewest_bits(e, &p4, j, c, budget);
            uint32_t b3 = 0;
            if (wmin >= 0.05f) {
                memset(&p3, 0, sizeof p3);
                p3.m = 3;
                set_range(&p3, e, j, c);
                b3 = fewest_bits(e, &p3, j, c, budget);
            }
            if (b3 && (!b4 || 3u * b3 <= 4u * b4)) {
                *pl = p3;
                pl->kind = (uint8_t)(b3 | PP_CLIP_COMPACT_W_REBUILT);
            } else {
                *pl = p4;
                pl->kind = (uint8_t)(b4 ? b4 : PP_CLIP_COMPACT_MAX_BITS);
            }
        }
}

static size_t blob_size(const enc *e) {
    size_t floats = 0;
    uint64_t key_bits = 0;
    for (uint32_t t = 0; t < 3u * e->joints; ++t) {
        const plan *pl = &e->plans[t];
        const uint32_t bits = pl->kind & 0x1Fu;
        floats += bits ? 2u * pl->m : pl->m;
        key_bits += (uint64_t)bits * pl->m;
    }
    return pp_align_up(PP_CLIP_COMPACT_HEAD + 3u * (size_t)e->joints, 4) + floats * 4u +
           (size_t)((key_bits * e->keys + 7u) / 8u);
}

static void wr32(uint8_t *p, uint32_t v) { memcpy(p, &v, 4); }
static void wrf(uint8_t *p, float v) { memcpy(p, &v, 4); }

static void blob_write(const enc *e, uint8_t *b, size_t size) {
    memset(b, 0, size);
    wr32(b, e->stride);
    wr32(b + 4, e->keys);
    wr32(b + 8, e->joints);
    const uint32_t tracks = 3u * e->joints;
    for (uint32_t t = 0; t < tracks; ++t) b[PP_CLIP_COMPACT_HEAD + t] = e->plans[t].kind;
    size_t at = pp_align_up(PP_CLIP_COMPACT_HEAD + tracks, 4);
    for (uint32_t t = 0; t < tracks; ++t) {
        const plan *pl = &e->plans[t];
        const uint32_t n = (pl->kind & 0x1Fu) ? 2u * pl->m : pl->m;
        for (uint32_t q = 0; q < n; ++q, at += 4) wrf(b + at, pl->v[q]);
    }
    uint64_t pos = 0;
    for (uint32_t k = 0; k < e->keys; ++k)
        for (uint32_t t = 0; t < tracks; ++t) {
            const plan *pl = &e->plans[t];
            const uint32_t bits = pl->kind & 0x1Fu, j = t / 3u, c = t % 3u;
            if (!bits) continue;
            const pp_transform *tr = &e->keyv[(size_t)k * e->joints + j];
            for (uint32_t q = 0; q < pl->m; ++q) {
                uint32_t v = quant(comp_get(tr, c, q), pl->v[q], pl->v[pl->m + q], bits);
                for (uint32_t i = 0; i < bits; ++i, ++pos)
                    if ((v >> i) & 1u) b[at + (pos >> 3)] |= (uint8_t)(1u << (pos & 7u));
            }
        }
}

/* The keys of stride s, every frame between them as the decoder rebuilds it (floats). */
static void keys_only(const pp_clip *clip, uint32_t s, pp_transform *out) {
    const uint32_t n = clip->joint_count, f = clip->frame_count;
    for (uint32_t i = 0; i < f; ++i) {
        const uint32_t k = i / s, r = i % s;
        const pp_transform *a = clip->frames + (size_t)k * s * n;
        pp_transform *o = out + (size_t)i * n;
        if (r == 0) {
            memcpy(o, a, sizeof(pp_transform) * n);
            continue;
        }
        const pp_transform *b = a + (size_t)s * n;
        const float u = (float)r / (float)s, w = 1.0f - u;
        for (uint32_t j = 0; j < n; ++j) {
            const pp_quat qa = a[j].rotation, qb = b[j].rotation;
            const float sg = pp_quat_dot(qa, qb) < 0.0f ? -u : u;
            float x = qa.x * w + qb.x * sg, y = qa.y * w + qb.y * sg, z = qa.z * w + qb.z * sg,
                  ww = qa.w * w + qb.w * sg;
            float len = sqrtf(x * x + y * y + z * z + ww * ww);
            o[j].rotation = len > 1e-10f ? (pp_quat){x / len, y / len, z / len, ww / len} : qa;
            o[j].translation = pp_v3_lerp(a[j].translation, b[j].translation, u);
            o[j].scale = pp_v3_lerp(a[j].scale, b[j].scale, u);
        }
    }
}

void pp_clip_compress_free(const pp_clip_compress_desc *desc, uint8_t *blob) {
    if (!blob) return;
    pp_allocator al = pp_allocator_resolve(desc ? &desc->allocator : NULL);
    pp_free(&al, blob);
}

pp_result pp_clip_compress(const pp_clip_compress_desc *d, const pp_clip *clip, uint8_t **out_blob,
                           size_t *out_size, pp_clip_compress_stats *st, pp_diag *diag) {
    if (!d || !d->skeleton || !clip || !out_blob || !out_size || !clip->frames || clip->frame_count == 0 ||
        clip->joint_count != d->skeleton->joint_count)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "compact clip: bad arguments");
    *out_blob = NULL;
    *out_size = 0;
    const double tol = d->tolerance > 0.0f ? (double)d->tolerance : (double)PP_CLIP_COMPRESS_DEFAULT_TOLERANCE;
    const float vd = d->virtual_distance > 0.0f ? d->virtual_distance : PP_CLIP_COMPRESS_DEFAULT_VIRTUAL;
    pp_allocator al = pp_allocator_resolve(&d->allocator);
    const uint32_t n = clip->joint_count, f = clip->frame_count;
    size_t transforms;
    if (!pp_size_mul(f, n, &transforms))
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "compact clip '%s': too large", clip->name);
    float *reach = (float *)pp_alloc(&al, sizeof(float) * n, 16);
    pp_transform *scratch = (pp_transform *)pp_alloc(&al, sizeof(pp_transform) * transforms, 16);
    pp_transform *keyv = (pp_transform *)pp_alloc(&al, sizeof(pp_transform) * transforms, 16);
    plan *plans = (plan *)pp_alloc(&al, sizeof(plan) * 3u * n, 16);
    if (!reach || !scratch || !keyv || !plans) {
        pp_free(&al, reach);
        pp_free(&al, scratch);
        pp_free(&al, keyv);
        pp_free(&al, plans);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "compact clip '%s': out of memory", clip->name);
    }
    /* reach: the farthest descendant in the rest pose, plus the virtual distance */
    for (uint32_t j = 0; j < n; ++j) reach[j] = vd;
    for (uint32_t j = n; j-- > 1;) {
        const int32_t p = d->skeleton->parents[j];
        if (p < 0) continue;
        const pp_vec3 t = d->skeleton->rest[j].translation;
        const float r = sqrtf(t.x * t.x + t.y * t.y + t.z * t.z) + reach[j];
        if (r > reach[p]) reach[p] = r;
    }
    pp_result result = PP_ERR_LIMIT;
    uint8_t *best = NULL;
    size_t best_size = 0;
    double best_err = 0.0;
    enc e = {d->skeleton, clip, 1, f, n, reach, keyv, plans};
    for (uint32_t s = f > 1 ? (f - 1 < MAX_STRIDE ? f - 1 : MAX_STRIDE) : 1u; s >= 1 && !best; --s) {
        if (f > 1 && (f - 1) % s != 0) continue;
        if (s > 1) {
            keys_only(clip, s, scratch);
            double ke = pp_clip_compress_error(d->skeleton, clip->frames, scratch, f, vd, al);
            if (ke < 0.0 || ke > 0.5 * tol) continue;
        }
        e.stride = s;
        e.keys = f > 1 ? (f - 1) / s + 1 : 1;
        for (uint32_t k = 0; k < e.keys; ++k) {
            memcpy(keyv + (size_t)k * n, clip->frames + (size_t)k * s * n, sizeof(pp_transform) * n);
            for (uint32_t j = 0; j < n; ++j) {
                pp_quat *q = &keyv[(size_t)k * n + j].rotation;
                if (q->w < 0.0f) *q = (pp_quat){-q->x, -q->y, -q->z, -q->w};
            }
        }
        double budget = 0.5 * tol;
        for (int step = 0; step < BUDGET_STEPS && !best; ++step, budget *= 0.5) {
            plan_tracks(&e, budget);
            const size_t size = blob_size(&e);
            uint8_t *blob = (uint8_t *)pp_alloc(&al, size, 16);
            if (!blob) {
                result = PP_ERR_OUT_OF_MEMORY;
                break;
            }
            blob_write(&e, blob, size);
            pp_diag dd = {0};
            double err = -1.0;
            if (pp_clip_compact_decode(blob, size, f, n, NULL, scratch, &dd) == PP_OK)
                err = pp_clip_compress_error(d->skeleton, clip->frames, scratch, f, vd, al);
            if (err >= 0.0 && err <= tol) {
                best = blob;
                best_size = size;
                best_err = err;
            } else {
                pp_free(&al, blob);
            }
        }
        if (s == 1) break;
    }
    if (best) {
        result = PP_OK;
        *out_blob = best;
        *out_size = best_size;
        if (st) {
            memset(st, 0, sizeof *st);
            st->bytes = best_size;
            st->float_bytes = transforms * sizeof(pp_transform);
            st->max_error = (float)best_err;
            st->stride = e.stride;
            st->keys = e.keys;
            double bits = 0.0, comps = 0.0;
            for (uint32_t t = 0; t < 3u * n; ++t) {
                const uint32_t b = plans[t].kind & 0x1Fu;
                if (b) {
                    ++st->animated_tracks;
                    bits += (double)b * plans[t].m;
                    comps += plans[t].m;
                } else {
                    ++st->constant_tracks;
                }
            }
            st->mean_bits = comps > 0.0 ? (float)(bits / comps) : 0.0f;
        }
    } else if (result == PP_ERR_LIMIT) {
        pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "compact clip '%s': no encoding within %.3g mm", clip->name,
                    tol * 1e3);
    } else {
        pp_diag_set(diag, result, NULL, 0, 0, "compact clip '%s': out of memory", clip->name);
    }
    pp_free(&al, reach);
    pp_free(&al, scratch);
    pp_free(&al, keyv);
    pp_free(&al, plans);
    return result;
}
