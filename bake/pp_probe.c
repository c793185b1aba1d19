/* pp_probe.c: measuring blends over a probe grid for the lookup table (see pp_probe.h). */
#define _POSIX_C_SOURCE 200809L
#include "pp_probe.h"

#include "pp_cgal.h"
#include "pp_math.h"
#include "pp_input.h"
#include "pp_stance.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Check samples for the grid-vs-exact statistic (fewer in 3D where each exact IDW
 * visits tens of thousands of probes). */
#define CHECK_SAMPLES_2D 4096u
#define CHECK_SAMPLES_3D 2048u
#define PROBE_CHUNK 4u

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---------------------------------------------------------------------------------- */
/* measurement of one blend                                                            */

typedef struct scratch {
    pp_allocator alloc;
    uint32_t joints, samples;
    pp_transform *local;   /* [joints] */
    pp_mat4 *model;        /* [joints] */
    pp_vec3 *feet;         /* [samples * PP_MAX_FEET] foot positions in the root frame */
    uint8_t *contact;      /* [samples * PP_MAX_FEET] 1 = stance by labels, 0 = not, 2 = unknown */
    float *speeds;         /* [samples] */
    float *forward;        /* [samples] ground velocity along +Z (the facing) */
    float *lateral;        /* [samples] ground velocity along -X (the character's right) */
    int8_t *stance;        /* [samples] the stance foot (index into the desc's feet) or -1 */
    void *block;
} scratch;

static void scratch_free(scratch *s) {
    if (s->block) pp_free(&s->alloc, s->block);
    memset(s, 0, sizeof *s);
}

static size_t up64(size_t v) { return (v + 63u) & ~(size_t)63u; }

static pp_result scratch_init(scratch *s, const pp_allocator *a, uint32_t joints, uint32_t samples,
                              pp_diag *diag) {
    memset(s, 0, sizeof *s);
    s->alloc = pp_allocator_resolve(a);
    s->joints = joints;
    s->samples = samples;
    size_t o_local = 0;
    size_t o_model = up64(o_local + sizeof(pp_transform) * joints);
    size_t o_feet = up64(o_model + sizeof(pp_mat4) * joints);
    size_t o_contact = up64(o_feet + sizeof(pp_vec3) * PP_MAX_FEET * samples);
    size_t o_speeds = up64(o_contact + (size_t)PP_MAX_FEET * samples);
    size_t o_forward = up64(o_speeds + sizeof(float) * samples);
    size_t o_lateral = up64(o_forward + sizeof(float) * samples);
    size_t o_stance = up64(o_lateral + sizeof(float) * samples);
    size_t total = up64(o_stance + (size_t)samples);
    unsigned char *b = pp_alloc(&s->alloc, total, 64);
    if (!b) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "probe measurement: out of memory");
    s->block = b;
    s->local = (pp_transform *)(void *)(b + o_local);
    s->model = (pp_mat4 *)(void *)(b + o_model);
    s->feet = (pp_vec3 *)(void *)(b + o_feet);
    s->contact = b + o_contact;
    s->speeds = (float *)(void *)(b + o_speeds);
    s->forward = (float *)(void *)(b + o_forward);
    s->lateral = (float *)(void *)(b + o_lateral);
    s->stance = (int8_t *)(void *)(b + o_stance);
    return PP_OK;
}

/* Stance vote of one foot at a shared phase: 1 in contact, 0 not, 2 no labels
 * (pp_sync_contact_share above pp_sync_contact_threshold, the runtime's definition). */
static uint8_t contact_vote(const pp_sync_clip *layers, uint32_t count, pp_sync_mode mode, int32_t foot,
                            float phase) {
    float share = pp_sync_contact_share(layers, count, phase, mode, (uint32_t)foot);
    if (share < 0.0f) return 2;
    return share > pp_sync_contact_threshold(mode) ? 1 : 0;
}

static pp_result measure_impl(const pp_measure_desc *d, scratch *s, pp_measurement *out, pp_diag *diag) {
    const pp_skeleton *sk = d->skeleton;
    const uint32_t S = s->samples;
    pp_measurement m;
    memset(&m, 0, sizeof m);
    m.cycle_duration = pp_sync_duration(d->layers, d->layer_count);
    if (!(m.cycle_duration > 0.0f) || !isfinite(m.cycle_duration))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "probe measurement: blended cycle has no duration (all weights zero or "
                           "single-frame clips)");
    bool root_motion = false;
    for (uint32_t i = 0; i < d->layer_count; ++i) {
        const pp_clip *c = d->layers[i].clip;
        if (!(d->layers[i].weight > 0.0f)) continue;
        if ((c->flags & PP_CLIP_ROOT_MOTION) && c->root_motion) root_motion = true;
    }
    const uint32_t F = d->foot_count;   /* validated: every joint in range */
    const bool feet = F > 0;
    const double dt = (double)m.cycle_duration / (double)S;
    double vx = 0.0, vz = 0.0, yaw = 0.0;
    for (uint32_t i = 0; i < S; ++i) {
        float phase = (float)((double)i / (double)S);
        if (root_motion) {
            pp_root_velocity rv = pp_sync_root_velocity_mode(d->layers, d->layer_count, phase, d->sync);
            vx += (double)rv.linear.x;
            vz += (double)rv.linear.z;
            yaw += (double)rv.yaw_rate;
        }
        if (!feet) continue;
        pp_sync_blend_job bj = {sk, d->layers, d->layer_count, phase, s->local, s->joints, d->sync, NULL};
        if (pp_sync_blend_run(&bj) != PP_OK)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "probe measurement: the runtime's blend job refused the layers (clip joint "
                               "counts or weights)");
        pp_local_to_model_job lj = {sk, s->local, s->model, s->joints, NULL};
        if (pp_local_to_model_run(&lj) != PP_OK)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "probe measurement: local-to-model job failed");
        /* feet in model space: clips are in place (root travel and heading moved out to
         * root_motion), so the model frame is the character's ground frame. The root
         * joint itself (often the hips) bobs and sways and is deliberately not used. */
        for (uint32_t f = 0; f < F; ++f) {
            int32_t j = d->feet[f];
            s->feet[PP_MAX_FEET * i + f] = pp_mat4_translation(&s->model[j]);
            s->contact[PP_MAX_FEET * i + f] = contact_vote(d->layers, d->layer_count, d->sync, j, phase);
        }
    }
    if (root_motion) {
        vx /= (double)S;
        vz /= (double)S;
        m.root_speed = (float)sqrt(vx * vx + vz * vz);
        m.root_forward = (float)vz;
        m.root_lateral = (float)-vx;
        m.turn_rate = (float)(yaw / (double)S);
    }
    if (feet) {
        uint32_t n = 0;
        /* the stance foot: the runtime's one rule (pp_stance.h), as the character's
         * delivered speed uses it */
        for (uint32_t i = 0; i < S; ++i)
            s->stance[i] = (int8_t)pp_stance_foot(s->feet + (size_t)PP_MAX_FEET * i,
                                                  s->contact + (size_t)PP_MAX_FEET * i, F);
        /* central differences only where the same foot stands at both neighbours: at a
         * touchdown or a lift-off the difference would straddle the swing */
        for (uint32_t i = 0; i < S; ++i) {
            uint32_t ip = (i + S - 1) % S, in = (i + 1) % S;
            int best = s->stance[i];
            if (best < 0 || s->stance[ip] != best || s->stance[in] != best) continue;
            pp_vec3 a = s->feet[PP_MAX_FEET * ip + (uint32_t)best], b = s->feet[PP_MAX_FEET * in + (uint32_t)best];
            pp_ground_velocity g = pp_stance_ground_velocity(a, b, 2.0 * dt);
            s->speeds[n] = (float)pp_stance_speed(g);
            s->forward[n] = (float)g.z;
            s->lateral[n] = (float)-g.x;
            ++n;
        }
        m.contact_samples = n;
        m.foot_speed = pp_median(s->speeds, n);
        m.foot_forward = pp_median(s->forward, n);
        m.foot_lateral = pp_median(s->lateral, n);
    }
    if (root_motion) {
        m.method = PP_MEASURE_ROOT_MOTION;
        m.ground_speed = m.root_speed;
        m.ground_forward = m.root_forward;
        m.ground_lateral = m.root_lateral;
    } else if (feet && m.contact_samples > 0) {
        m.method = PP_MEASURE_STANCE_FOOT;
        m.ground_speed = m.foot_speed;
        m.ground_forward = m.foot_forward;
        m.ground_lateral = m.foot_lateral;
    } else {
        m.method = PP_MEASURE_NONE;
        m.ground_speed = 0.0f;
    }
    if (!isfinite(m.ground_speed) || !isfinite(m.turn_rate) || !isfinite(m.ground_forward) ||
        !isfinite(m.ground_lateral))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "probe measurement: measured speed is not finite (clip data)");
    *out = m;
    return PP_OK;
}

static pp_result check_measure_desc(const pp_measure_desc *d, uint32_t *out_samples, pp_diag *diag) {
    if (!d || !d->skeleton || (!d->layers && d->layer_count))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe measurement: NULL skeleton or layers");
    if (d->layer_count == 0 || d->layer_count > PP_SYNC_MAX_LAYERS)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "probe measurement: %u layers, expected 1..%u", d->layer_count, PP_SYNC_MAX_LAYERS);
    for (uint32_t i = 0; i < d->layer_count; ++i) {
        const pp_sync_clip *l = &d->layers[i];
        if (!l->clip || !isfinite(l->weight) || l->weight < 0.0f)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "probe measurement: layer %u: missing clip or bad weight", i);
        if (l->clip->joint_count < d->skeleton->joint_count || !l->clip->frames)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "probe measurement: clip '%s' has %u joints, skeleton %u",
                               l->clip->name ? l->clip->name : "?", l->clip->joint_count,
                               d->skeleton->joint_count);
    }
    uint32_t S = d->samples ? d->samples : PP_PROBE_DEFAULT_SAMPLES;
    if (S < PP_PROBE_MIN_SAMPLES || S > 100000u)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "probe measurement: %u samples per cycle, expected %u..100000", S,
                           PP_PROBE_MIN_SAMPLES);
    int32_t n = (int32_t)d->skeleton->joint_count;
    if (d->foot_count > PP_MAX_FEET)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe measurement: %u feet (limit %u)",
                           d->foot_count, PP_MAX_FEET);
    for (uint32_t k = 0; k < d->foot_count; ++k)
        if (d->feet[k] < 0 || d->feet[k] >= n)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "probe measurement: foot %u is joint %d, outside the skeleton (%d joints)", k,
                               (int)d->feet[k], (int)n);
    *out_samples = S;
    return PP_OK;
}

pp_result pp_probe_measure(const pp_measure_desc *desc, pp_measurement *out, pp_diag *diag) {
    uint32_t S = 0;
    pp_result r = check_measure_desc(desc, &S, diag);
    if (r != PP_OK) return r;
    if (!out) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe measurement: NULL output");
    scratch s;
    r = scratch_init(&s, &desc->allocator, desc->skeleton->joint_count, S, diag);
    if (r != PP_OK) return r;
    r = measure_impl(desc, &s, out, diag);
    scratch_free(&s);
    return r;
}

pp_result pp_probe_measure_clip(const pp_skeleton *skeleton, const pp_clip *clip, const int32_t *feet,
                                uint32_t foot_count, pp_measurement *out, pp_diag *diag) {
    pp_sync_clip layer = {clip, 1.0f};
    pp_measure_desc d;
    memset(&d, 0, sizeof d);
    d.skeleton = skeleton;
    d.layers = &layer;
    d.layer_count = 1;
    /* feet given as -1 (unknown) are left out */
    for (uint32_t k = 0; feet && k < foot_count && k < PP_MAX_FEET; ++k)
        if (feet[k] >= 0) d.feet[d.foot_count++] = feet[k];
    if (foot_count > PP_MAX_FEET)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe measurement: %u feet (limit %u)",
                           foot_count, PP_MAX_FEET);
    return pp_probe_measure(&d, out, diag);
}

/* ---------------------------------------------------------------------------------- */
/* probe grid                                                                          */

uint32_t pp_probe_count(const pp_probe_desc *desc) {
    if (!desc || !desc->blendspace) return 0;
    uint32_t dim = desc->blendspace->dim;
    if (dim < 1 || dim > PP_LOOKUP_MAX_DIM) return 0;
    uint64_t n = 1;
    for (uint32_t j = 0; j < dim; ++j) {
        uint32_t d = desc->density[j] ? desc->density[j] : PP_LOOKUP_DEFAULT_DENSITY;
        if (d < 2 || d > PP_LOOKUP_MAX_DENSITY) return 0;
        n *= d;
    }
    return n > PP_LOOKUP_MAX_PROBES ? 0 : (uint32_t)n;
}

static pp_result check_probe_desc(const pp_probe_desc *d, pp_diag *diag) {
    if (!d || !d->skeleton || !d->clips || !d->blendspace)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: NULL skeleton, clips or blend space");
    pp_diag sub = {0};
    if (pp_blendspace_validate(d->blendspace, d->clip_count, &sub) != PP_OK)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: %s", sub.message);
    uint32_t dim = d->blendspace->dim;
    for (uint32_t j = 0; j < dim; ++j) {
        const pp_lookup_axis *a = &d->axes[j];
        if (a->kind >= PP_LOOKUP_AXIS_KIND_COUNT_)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: axis %u: unknown kind %u", j,
                               a->kind);
        if (a->kind == PP_LOOKUP_AXIS_LINEAR && (!isfinite(a->a) || !isfinite(a->b) || a->a == a->b))
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "probe grid: linear axis %u: input range [%g, %g] needs finite a != b", j,
                               (double)a->a, (double)a->b);
        uint32_t den = d->density[j] ? d->density[j] : PP_LOOKUP_DEFAULT_DENSITY;
        if (den < 2 || den > PP_LOOKUP_MAX_DENSITY)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "probe grid: axis %u: %u probes, expected 2..%u", j, den, PP_LOOKUP_MAX_DENSITY);
    }
    if (!pp_probe_count(d))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: more than %u probes",
                           PP_LOOKUP_MAX_PROBES);
    float power = d->power > 0.0f ? d->power : PP_LOOKUP_DEFAULT_POWER;
    if (!isfinite(power) || power > 64.0f || d->power < 0.0f)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: IDW power %g, expected 0 < q <= 64",
                           (double)d->power);
    if (d->grid_encoding >= PP_LOOKUP_GRID_ENCODING_COUNT_)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: unknown grid encoding %u",
                           d->grid_encoding);
    if (d->nodal >= PP_LOOKUP_NODAL_COUNT_)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: unknown nodal kind %u", d->nodal);
    if (d->sync >= PP_SYNC_MODE_COUNT_)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: unknown sync mode %u", d->sync);
    if (d->border_kind >= PP_BORDER_KIND_COUNT_)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: unknown border kind %u",
                           d->border_kind);
    if (d->border_kind != PP_BORDER_CONVEX_HULL && dim != 2)
        return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0,
                           "probe grid: a concave border needs a 2D blend space (this one has %u axes)", dim);
    if (d->speed_axis < -1 || d->speed_axis >= (int32_t)dim)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: speed axis %d out of range",
                           (int)d->speed_axis);
    if (d->threads > PP_PROBE_MAX_THREADS)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: %u threads, at most %u",
                           d->threads, PP_PROBE_MAX_THREADS);
    return PP_OK;
}

typedef struct grid_shared {
    const pp_probe_desc *d;
    uint32_t dim, count, samples;
    const float *p;          /* [count * dim] */
    float *u;                /* [count * dim] */
    pp_measurement *m;       /* [count] or NULL */
    pthread_mutex_t lock;
    uint32_t next, done;
    pp_result failed;        /* first failure, by lowest probe index */
    uint32_t failed_probe;
    pp_diag failed_diag;
} grid_shared;

/* The u* of the probe at p: blend-space weights, the clips blended with the runtime's jobs
 * over one cycle, each axis's value. The one definition used by the grid and by
 * pp_probe_measure_point (puppet-info --check), so a check re-measures what was baked. */
static pp_result probe_point(const pp_probe_desc *d, uint32_t samples, scratch *s, const float *p_in,
                             float *out_u, pp_measurement *out_m_or_null, pp_diag *diag) {
    const pp_blendspace *bs = d->blendspace;
    const uint32_t dim = bs->dim;
    float w[PP_BLENDSPACE_MAX_POINTS];
    float p[PP_LOOKUP_MAX_DIM] = {0.0f, 0.0f, 0.0f};
    for (uint32_t j = 0; j < dim; ++j) p[j] = p_in[j];
    if (pp_blendspace_weights(bs, p, w, NULL) != PP_OK)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "blend space weights failed");
    pp_sync_clip layers[PP_SYNC_MAX_LAYERS];
    uint32_t n = 0;
    for (uint32_t i = 0; i < bs->point_count; ++i) {
        if (!(w[i] > 0.0f)) continue;
        if (n == PP_SYNC_MAX_LAYERS)
            return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "more than %u clips weigh in", PP_SYNC_MAX_LAYERS);
        layers[n].clip = &d->clips[bs->clips[i]];
        layers[n].weight = w[i];
        ++n;
    }
    pp_measure_desc md;
    memset(&md, 0, sizeof md);
    md.skeleton = d->skeleton;
    md.layers = layers;
    md.layer_count = n;
    md.samples = samples;
    md.foot_count = 0;
    for (uint32_t k = 0; k < d->foot_count && k < PP_MAX_FEET; ++k)
        if (d->feet[k] >= 0) md.feet[md.foot_count++] = d->feet[k];
    md.sync = d->sync;
    uint32_t S = 0;
    pp_result r = check_measure_desc(&md, &S, diag);
    if (r != PP_OK) return r;
    pp_measurement m;
    r = measure_impl(&md, s, &m, diag);
    if (r != PP_OK) return r;
    for (uint32_t j = 0; j < dim; ++j) {
        const pp_lookup_axis *a = &d->axes[j];
        const pp_input in = (pp_input)d->inputs[j];
        out_u[j] = a->kind == PP_LOOKUP_AXIS_LINEAR      ? pp_lookup_axis_linear_u(a, p[j])
                   : a->kind == PP_LOOKUP_AXIS_TURN_RATE ? m.turn_rate
                   : in == PP_INPUT_STICK_FORWARD        ? m.ground_forward
                   : in == PP_INPUT_STICK_LATERAL        ? m.ground_lateral
                                                          : m.ground_speed;
    }
    if (out_m_or_null) *out_m_or_null = m;
    return PP_OK;
}

static pp_result measure_probe(grid_shared *g, scratch *s, uint32_t k, pp_diag *diag) {
    return probe_point(g->d, g->samples, s, g->p + (size_t)k * g->dim, g->u + (size_t)k * g->dim,
                       g->m ? &g->m[k] : NULL, diag);
}

pp_result pp_probe_measure_point(const pp_probe_desc *desc, const float *p, float *out_u,
                                 pp_measurement *out_m_or_null, pp_diag *diag) {
    pp_result r = check_probe_desc(desc, diag);
    if (r != PP_OK) return r;
    if (!p || !out_u) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe point: NULL p or output");
    uint32_t S = desc->samples ? desc->samples : PP_PROBE_DEFAULT_SAMPLES;
    if (S < PP_PROBE_MIN_SAMPLES || S > 100000u)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "probe point: %u samples per cycle, expected %u..100000", S, PP_PROBE_MIN_SAMPLES);
    scratch s;
    r = scratch_init(&s, &desc->allocator, desc->skeleton->joint_count, S, diag);
    if (r != PP_OK) return r;
    r = probe_point(desc, S, &s, p, out_u, out_m_or_null, diag);
    scratch_free(&s);
    return r;
}

static void *grid_worker(void *arg) {
    grid_shared *g = arg;
    scratch s;
    pp_diag diag = {0};
    if (scratch_init(&s, &g->d->allocator, g->d->skeleton->joint_count, g->samples, &diag) != PP_OK) {
        pthread_mutex_lock(&g->lock);
        if (g->failed == PP_OK) {
            g->failed = PP_ERR_OUT_OF_MEMORY;
            g->failed_probe = 0;
            g->failed_diag = diag;
        }
        pthread_mutex_unlock(&g->lock);
        return NULL;
    }
    for (;;) {
        pthread_mutex_lock(&g->lock);
        uint32_t first = g->next;
        bool stop = first >= g->count || g->failed != PP_OK;
        if (!stop) g->next = first + PROBE_CHUNK < g->count ? first + PROBE_CHUNK : g->count;
        uint32_t last = g->next;
        pthread_mutex_unlock(&g->lock);
        if (stop) break;
        for (uint32_t k = first; k < last; ++k) {
            pp_result r = g->d->cancel_or_null && *g->d->cancel_or_null
                              ? pp_diag_set(&diag, PP_ERR_IO, NULL, 0, 0, "interrupted")
                              : measure_probe(g, &s, k, &diag);
            if (r != PP_OK) {
                pthread_mutex_lock(&g->lock);
                if (g->failed == PP_OK || k < g->failed_probe) {
                    g->failed = r;
                    g->failed_probe = k;
                    g->failed_diag = diag;
                }
                pthread_mutex_unlock(&g->lock);
                break;
            }
        }
        pthread_mutex_lock(&g->lock);
        g->done += last - first;
        if (g->d->progress) g->d->progress(g->d->progress_user, g->done, g->count);
        pthread_mutex_unlock(&g->lock);
    }
    scratch_free(&s);
    return NULL;
}

/* Runs fn(arg_i) on `threads` threads (the calling thread takes the first share). */
static void run_threads(uint32_t threads, void *(*fn)(void *), void *args, size_t arg_size) {
    pthread_t tids[PP_PROBE_MAX_THREADS];
    bool started[PP_PROBE_MAX_THREADS];
    for (uint32_t t = 1; t < threads; ++t)
        started[t] = pthread_create(&tids[t], NULL, fn, (char *)args + arg_size * t) == 0;
    fn(args);
    for (uint32_t t = 1; t < threads; ++t) {
        if (started[t]) pthread_join(tids[t], NULL);
        else fn((char *)args + arg_size * t); /* could not start: do its share here */
    }
}

typedef struct grid_arg { grid_shared *g; } grid_arg;
static void *grid_worker_arg(void *arg) { return grid_worker(((grid_arg *)arg)->g); }

pp_result pp_probe_measure_grid(const pp_probe_desc *desc, float *out_p, float *out_u,
                                pp_measurement *out_measurements_or_null, pp_diag *diag) {
    pp_result r = check_probe_desc(desc, diag);
    if (r != PP_OK) return r;
    if (!out_p || !out_u) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe grid: NULL output");
    uint32_t dim = desc->blendspace->dim, density[PP_LOOKUP_MAX_DIM] = {1, 1, 1};
    for (uint32_t j = 0; j < dim; ++j) density[j] = desc->density[j] ? desc->density[j] : PP_LOOKUP_DEFAULT_DENSITY;
    uint32_t count = pp_lookup_grid_points(dim, density, out_p);
    uint32_t S = desc->samples ? desc->samples : PP_PROBE_DEFAULT_SAMPLES;
    if (S < PP_PROBE_MIN_SAMPLES || S > 100000u)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "probe grid: %u samples per cycle, expected %u..100000", S, PP_PROBE_MIN_SAMPLES);
    grid_shared g;
    memset(&g, 0, sizeof g);
    g.d = desc;
    g.dim = dim;
    g.count = count;
    g.samples = S;
    g.p = out_p;
    g.u = out_u;
    g.m = out_measurements_or_null;
    if (pthread_mutex_init(&g.lock, NULL) != 0)
        return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "probe grid: mutex init failed");
    uint32_t threads = desc->threads ? desc->threads : 1;
    if (threads > count) threads = count;
    grid_arg args[PP_PROBE_MAX_THREADS];
    for (uint32_t t = 0; t < threads; ++t) args[t].g = &g;
    run_threads(threads, grid_worker_arg, args, sizeof args[0]);
    pthread_mutex_destroy(&g.lock);
    if (g.failed != PP_OK) {
        char where[64];
        uint32_t k = g.failed_probe;
        int n = 0;
        for (uint32_t j = 0; j < dim && n >= 0 && (size_t)n < sizeof where; ++j)
            n += snprintf(where + n, sizeof where - (size_t)n, "%s%.3f", j ? ", " : "", (double)out_p[(size_t)k * dim + j]);
        return pp_diag_set(diag, g.failed, NULL, 0, 0, "probe %u at p = (%s): %s", k, where, g.failed_diag.message);
    }
    return PP_OK;
}

/* ---------------------------------------------------------------------------------- */
/* the whole table                                                                     */

typedef struct resample_arg {
    const pp_lookup_table *t;
    size_t first, count;
    float *out;
    pp_result r;
    const volatile sig_atomic_t *cancel;
} resample_arg;

/* cells per resampling call between two reads of the stop flag */
#define RESAMPLE_CHUNK 2048u

static void *resample_worker(void *arg) {
    resample_arg *a = arg;
    if (!a->count) {
        a->r = PP_OK;
        return NULL;
    }
    size_t ss = pp_lookup_resample_scratch_size(a->t);
    void *buf = malloc(ss ? ss : 1);
    if (!buf) {
        a->r = PP_ERR_OUT_OF_MEMORY;
        return NULL;
    }
    /* in chunks (the result does not depend on the split) so that a stop flag is read often */
    a->r = PP_OK;
    for (size_t k = a->first; k < a->first + a->count && a->r == PP_OK; k += RESAMPLE_CHUNK) {
        if (a->cancel && *a->cancel) {
            a->r = PP_ERR_IO;
            break;
        }
        size_t n = a->first + a->count - k < RESAMPLE_CHUNK ? a->first + a->count - k : RESAMPLE_CHUNK;
        a->r = pp_lookup_resample_binned(a->t, k, n, a->out + k * a->t->dim, buf, ss);
    }
    free(buf);
    return NULL;
}

typedef struct check_arg {
    const pp_lookup_table *t;
    const pp_lookup_border *b;
    uint32_t first, count;
    float *err;              /* [total] max component error per sample, -1 = skipped */
    const volatile sig_atomic_t *cancel;
} check_arg;

/* Radical inverse in base b (Halton sequence). */
static double halton(uint32_t i, uint32_t b) {
    double f = 1.0, r = 0.0;
    while (i > 0) {
        f /= (double)b;
        r += f * (double)(i % b);
        i /= b;
    }
    return r;
}

/* u of a p-space point: multilinear interpolation of the probes' u* over its grid cell
 * (a stand-in for the blend at p, good enough to pick check points inside the set). */
static void u_of_p(const pp_lookup_table *t, const double *p, float *out_u) {
    uint32_t dim = t->dim;
    size_t base = 0, stride[PP_LOOKUP_MAX_DIM] = {0, 0, 0}, s = 1;
    double fr[PP_LOOKUP_MAX_DIM] = {0, 0, 0};
    for (uint32_t j = 0; j < dim; ++j) {
        uint32_t n = t->density[j];
        double pos = p[j] * (double)(n - 1);
        size_t i0 = (size_t)pos;
        if (i0 > n - 2) i0 = n - 2;
        fr[j] = pos - (double)i0;
        base += i0 * s;
        stride[j] = s;
        s *= n;
    }
    double acc[PP_LOOKUP_MAX_DIM] = {0, 0, 0};
    for (uint32_t c = 0; c < (1u << dim); ++c) {
        size_t idx = base;
        double w = 1.0;
        for (uint32_t j = 0; j < dim; ++j) {
            if (c & (1u << j)) {
                idx += stride[j];
                w *= fr[j];
            } else {
                w *= 1.0 - fr[j];
            }
        }
        for (uint32_t j = 0; j < dim; ++j) acc[j] += w * (double)t->probe_u[idx * dim + j];
    }
    for (uint32_t j = 0; j < dim; ++j) out_u[j] = (float)acc[j];
}

static void *check_worker(void *arg) {
    check_arg *a = arg;
    static const uint32_t bases[3] = {2, 3, 5};
    for (uint32_t i = a->first; i < a->first + a->count; ++i) {
        if ((i & 255u) == 0 && a->cancel && *a->cancel) { /* the figures are dropped anyway */
            for (uint32_t k = i; k < a->first + a->count; ++k) a->err[k] = -1.0f;
            break;
        }
        double p[PP_LOOKUP_MAX_DIM] = {0, 0, 0};
        for (uint32_t j = 0; j < a->t->dim; ++j) p[j] = halton(i + 1, bases[j]);
        float u[PP_LOOKUP_MAX_DIM], pe[PP_LOOKUP_MAX_DIM], pg[PP_LOOKUP_MAX_DIM];
        a->err[i] = -1.0f;
        u_of_p(a->t, p, u);
        if (a->b && !pp_lookup_border_contains(a->b, u)) continue;
        if (pp_lookup_idw(a->t, u, pe) != PP_OK || pp_lookup_grid(a->t, u, pg) != PP_OK) continue;
        float e = 0.0f;
        for (uint32_t j = 0; j < a->t->dim; ++j) {
            float ej = fabsf(pe[j] - pg[j]);
            if (ej > e) e = ej;
        }
        a->err[i] = e;
    }
    return NULL;
}

void pp_probe_result_free(pp_probe_result *result) {
    if (!result) return;
    pp_allocator a = result->allocator_;
    for (int i = 0; i < 6; ++i)
        if (result->storage_[i]) pp_free(&a, result->storage_[i]);
    memset(result, 0, sizeof *result);
}

static void *alloc_or_null(pp_probe_result *res, int slot, size_t n_elems, size_t elem) {
    size_t bytes;
    if (!pp_size_mul(n_elems ? n_elems : 1, elem, &bytes)) return NULL;
    void *p = pp_alloc(&res->allocator_, bytes, 64);
    if (p) memset(p, 0, bytes);
    res->storage_[slot] = p;
    return p;
}

static pp_result build_border(const pp_probe_desc *d, pp_probe_result *res, pp_diag *diag) {
    pp_lookup_table *t = &res->table;
    pp_lookup_border *b = &res->border;
    const uint32_t dim = t->dim, n = t->probe_count;
    memset(b, 0, sizeof *b);
    b->blendspace = t->blendspace;
    b->dim = dim;
    b->kind = d->border_kind;
    b->speed_axis = d->speed_axis;
    if (b->speed_axis < 0) {
        b->speed_axis = -1;
        for (uint32_t j = 0; j < dim; ++j)
            if (t->axes[j].kind == PP_LOOKUP_AXIS_SPEED) {
                b->speed_axis = (int32_t)j;
                break;
            }
    }
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) {
        b->u_min[j] = t->u_min[j];
        b->u_max[j] = t->u_max[j];
    }
    pp_diag sub = {0};
    if (dim == 1) {
        float *v = alloc_or_null(res, 4, 2, sizeof(float));
        if (!v) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "border: out of memory");
        v[0] = t->u_min[0];
        v[1] = t->u_max[0];
        b->vertex_count = 2;
        b->vertices = v;
        return PP_OK;
    }
    /* normalised probe coordinates: hulls are the same, alpha and areas become unit-free */
    float *un = malloc(sizeof(float) * (size_t)n * dim);
    if (!un) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "border: out of memory");
    for (uint32_t k = 0; k < n; ++k) pp_lookup_normalize(t, t->probe_u + (size_t)k * dim, un + (size_t)k * dim);
    uint32_t *idx = NULL, count = 0;
    pp_result r;
    if (dim == 2) {
        if (d->border_kind == PP_BORDER_ALPHA_SHAPE)
            r = pp_cgal_alpha_shape_2d(un, n, d->alpha, NULL, &idx, &count, &sub);
        else if (d->border_kind == PP_BORDER_PROBE_BOUNDARY)
            r = pp_cgal_grid_boundary_2d(t->density[0], t->density[1], NULL, &idx, &count, &sub);
        else
            r = pp_cgal_convex_hull_2d(un, n, NULL, &idx, &count, &sub);
        if (r == PP_OK && d->border_kind == PP_BORDER_PROBE_BOUNDARY && pp_cgal_polygon_area(un, idx, count) < 0.0)
            for (uint32_t i = 0; i < count / 2; ++i) {
                uint32_t tmp = idx[i];
                idx[i] = idx[count - 1 - i];
                idx[count - 1 - i] = tmp;
            }
        if (r == PP_OK) {
            pp_cgal_area_stats st;
            if (pp_cgal_hull_excess_2d(un, t->density[0], t->density[1], 0, &st, NULL) == PP_OK) {
                res->stats.hull_area = st.hull_area;
                res->stats.region_area = st.region_area;
                res->stats.hull_excess_area = st.excess_area;
                res->stats.hull_excess_ratio = st.excess_ratio;
            }
            float *v = alloc_or_null(res, 4, (size_t)count * 2, sizeof(float));
            if (!v) r = pp_diag_set(&sub, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
            else {
                for (uint32_t i = 0; i < count; ++i) {
                    v[2 * i] = t->probe_u[(size_t)idx[i] * 2];
                    v[2 * i + 1] = t->probe_u[(size_t)idx[i] * 2 + 1];
                }
                b->vertex_count = count;
                b->vertices = v;
            }
        }
    } else {
        r = pp_cgal_convex_hull_3d(t->probe_u, n, NULL, &idx, &count, &sub);
        if (r == PP_OK) {
            /* compact: only the probes the hull uses, in first-use order */
            uint32_t *remap = malloc(sizeof(uint32_t) * n);
            float *v = alloc_or_null(res, 4, (size_t)count * 3 * 3, sizeof(float));
            uint32_t *tri = alloc_or_null(res, 5, (size_t)count * 3, sizeof(uint32_t));
            if (!remap || !v || !tri) r = pp_diag_set(&sub, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
            else {
                uint32_t used = 0;
                for (uint32_t k = 0; k < n; ++k) remap[k] = UINT32_MAX;
                for (uint32_t i = 0; i < count * 3; ++i) {
                    uint32_t k = idx[i];
                    if (remap[k] == UINT32_MAX) {
                        remap[k] = used;
                        memcpy(v + (size_t)used * 3, t->probe_u + (size_t)k * 3, sizeof(float) * 3);
                        ++used;
                    }
                    tri[i] = remap[k];
                }
                b->vertex_count = used;
                b->vertices = v;
                b->triangle_count = count;
                b->triangles = tri;
            }
            free(remap);
        }
    }
    free(un);
    if (idx) pp_free(NULL, idx);
    if (r != PP_OK) return pp_diag_set(diag, r, NULL, 0, 0, "border: %s", sub.message);
    r = pp_lookup_border_validate(b, &sub);
    if (r != PP_OK) return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "border: %s", sub.message);
    return PP_OK;
}

static pp_result probe_bake_once(const pp_probe_desc *desc, pp_probe_result *out, pp_diag *diag) {
    if (!out) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe bake: NULL output");
    memset(out, 0, sizeof *out);
    pp_result r = check_probe_desc(desc, diag);
    if (r != PP_OK) return r;
    pp_probe_result res;
    memset(&res, 0, sizeof res);
    res.allocator_ = pp_allocator_resolve(&desc->allocator);
    const uint32_t dim = desc->blendspace->dim, n = pp_probe_count(desc);
    uint32_t threads = desc->threads ? desc->threads : 1;
    pp_lookup_table *t = &res.table;
    t->blendspace = desc->blendspace_index;
    t->dim = dim;
    t->power = desc->power > 0.0f ? desc->power : PP_LOOKUP_DEFAULT_POWER;
    t->nodal = desc->nodal;
    t->grid_encoding = desc->grid_encoding;
    t->sync = desc->sync;
    for (uint32_t j = 0; j < dim; ++j) {
        t->axes[j] = desc->axes[j];
        if (t->axes[j].kind != PP_LOOKUP_AXIS_LINEAR) t->axes[j].a = t->axes[j].b = 0.0f;
        t->density[j] = desc->density[j] ? desc->density[j] : PP_LOOKUP_DEFAULT_DENSITY;
    }
    for (uint32_t j = dim; j < PP_LOOKUP_MAX_DIM; ++j) t->density[j] = 1;
    t->probe_count = n;
    float *pu = alloc_or_null(&res, 0, (size_t)n * dim * 2, sizeof(float));
    pp_measurement *m = alloc_or_null(&res, 3, n, sizeof(pp_measurement));
    if (!pu || !m) {
        pp_probe_result_free(&res);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "probe bake: out of memory (%u probes)", n);
    }
    res.measurements = m;
    t->probe_p = pu;
    t->probe_u = pu + (size_t)n * dim;

    double t0 = now_seconds();
    r = pp_probe_measure_grid(desc, pu, pu + (size_t)n * dim, m, diag);
    if (r != PP_OK) {
        pp_probe_result_free(&res);
        return r;
    }
    double t1 = now_seconds();
    res.stats.measure_seconds = t1 - t0;
    pp_lookup_compute_range(t);
    res.stats.probe_count = n;
    for (uint32_t k = 0; k < n; ++k)
        if (m[k].method < 3) ++res.stats.method_counts[m[k].method];
    for (uint32_t j = 0; j < PP_LOOKUP_MAX_DIM; ++j) {
        res.stats.u_min[j] = t->u_min[j];
        res.stats.u_max[j] = t->u_max[j];
    }

    /* monotonicity along the speed axis: p_vel up => measured speed not down */
    int32_t sa = desc->speed_axis;
    if (sa < 0)
        for (uint32_t j = 0; j < dim; ++j)
            if (t->axes[j].kind == PP_LOOKUP_AXIS_SPEED) {
                sa = (int32_t)j;
                break;
            }
    if (sa >= 0) {
        size_t stride = 1;
        for (int32_t j = 0; j < sa; ++j) stride *= t->density[j];
        uint32_t pairs = 0, good = 0;
        for (size_t k = 0; k < n; ++k) {
            size_t i = (k / stride) % t->density[sa];
            if (i + 1 >= t->density[sa]) continue;
            float a = t->probe_u[k * dim + (uint32_t)sa], b = t->probe_u[(k + stride) * dim + (uint32_t)sa];
            ++pairs;
            if (b >= a - 1e-6f * (1.0f + fabsf(a))) ++good;
        }
        res.stats.speed_monotone_ratio = pairs ? (float)good / (float)pairs : 1.0f;
    } else {
        res.stats.speed_monotone_ratio = 1.0f;
    }

    /* dense grid (warped), resampled from the exact IDW in parallel slices */
    if (!desc->no_grid) {
        for (uint32_t j = 0; j < dim; ++j)
            t->grid_size[j] = desc->grid_size[j]                                           ? desc->grid_size[j]
                              : (desc->grid_encoding == PP_LOOKUP_GRID_U16 && dim == 2) ? PP_LOOKUP_U16_GRID_SIZE_2D
                                                                                         : pp_lookup_default_grid_size(dim);
        size_t cells = pp_lookup_grid_cell_count(t);
        if (!cells || cells > PP_LOOKUP_MAX_GRID_CELLS) {
            pp_probe_result_free(&res);
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "probe bake: dense grid of %zu samples (2..%u per table)", cells,
                               PP_LOOKUP_MAX_GRID_CELLS);
        }
        /* warp and shear share one block: [dim * knots] then [2 * max grid size] */
        uint32_t gmax = 0;
        for (uint32_t j = 0; j < dim; ++j) gmax = t->grid_size[j] > gmax ? t->grid_size[j] : gmax;
        float *warp = alloc_or_null(&res, 2, (size_t)PP_LOOKUP_DEFAULT_WARP_KNOTS * dim + 2u * gmax, sizeof(float));
        float *grid = alloc_or_null(&res, 1, cells * dim, sizeof(float));
        if (!warp || !grid) {
            pp_probe_result_free(&res);
            return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "probe bake: out of memory (dense grid)");
        }
        if (pp_lookup_build_grid_map(t, PP_LOOKUP_DEFAULT_WARP_KNOTS, warp,
                                     dim == 2 ? warp + (size_t)PP_LOOKUP_DEFAULT_WARP_KNOTS * dim : NULL) != PP_OK) {
            pp_probe_result_free(&res);
            return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "probe bake: dense grid map failed");
        }
        resample_arg ra[PP_PROBE_MAX_THREADS];
        uint32_t nt = threads;
        if (nt > cells) nt = (uint32_t)cells;
        for (uint32_t i = 0; i < nt; ++i) {
            ra[i].t = t;
            ra[i].first = cells * i / nt;
            ra[i].count = cells * (i + 1) / nt - ra[i].first;
            ra[i].out = grid;
            ra[i].r = PP_OK;
            ra[i].cancel = desc->cancel_or_null;
        }
        run_threads(nt, resample_worker, ra, sizeof ra[0]);
        for (uint32_t i = 0; i < nt; ++i)
            if (ra[i].r != PP_OK) {
                pp_probe_result_free(&res);
                if (desc->cancel_or_null && *desc->cancel_or_null)
                    return pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "interrupted");
                return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "probe bake: dense grid resampling failed");
            }
        if (t->grid_encoding == PP_LOOKUP_GRID_U16) pp_lookup_grid_quantize(t, grid);
        t->grid_p = grid;
    }
    double t2 = now_seconds();
    res.stats.grid_seconds = t2 - t1;
    pp_diag sub = {0};
    if (pp_lookup_validate(t, &sub) != PP_OK) {
        pp_probe_result_free(&res);
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "probe bake: %s", sub.message);
    }

    r = build_border(desc, &res, diag);
    if (r != PP_OK) {
        pp_probe_result_free(&res);
        return r;
    }
    res.stats.border_vertex_count = res.border.vertex_count;
    res.stats.border_triangle_count = res.border.triangle_count;
    for (uint32_t k = 0; k < n; ++k)
        if (!pp_lookup_border_contains(&res.border, t->probe_u + (size_t)k * dim)) ++res.stats.probes_outside_border;
    double t3 = now_seconds();
    res.stats.border_seconds = t3 - t2;

    /* grid vs exact on points inside the border */
    if (t->grid_p) {
        uint32_t total = dim == 3 ? CHECK_SAMPLES_3D : CHECK_SAMPLES_2D;
        float *err = malloc(sizeof(float) * total);
        if (err) {
            check_arg ca[PP_PROBE_MAX_THREADS];
            uint32_t nt = threads;
            for (uint32_t i = 0; i < nt; ++i) {
                memset(&ca[i], 0, sizeof ca[i]);
                ca[i].t = t;
                ca[i].b = &res.border;
                ca[i].first = (uint32_t)((uint64_t)total * i / nt);
                ca[i].count = (uint32_t)((uint64_t)total * (i + 1) / nt) - ca[i].first;
                ca[i].err = err;
                ca[i].cancel = desc->cancel_or_null;
            }
            run_threads(nt, check_worker, ca, sizeof ca[0]);
            double mx = 0.0, sum = 0.0;
            uint32_t cnt = 0;
            for (uint32_t i = 0; i < total; ++i) { /* sequential: same figures for any -j */
                if (err[i] < 0.0f) continue;
                if (err[i] > mx) mx = err[i];
                sum += err[i];
                ++cnt;
            }
            free(err);
            res.stats.grid_max_error = (float)mx;
            res.stats.grid_mean_error = cnt ? (float)(sum / (double)cnt) : 0.0f;
            res.stats.grid_error_samples = cnt;
        }
    }
    res.stats.check_seconds = now_seconds() - t3;
    if (desc->cancel_or_null && *desc->cancel_or_null) {
        pp_probe_result_free(&res);
        return pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "interrupted");
    }
    *out = res;
    return PP_OK;
}

/* A 2D 16-bit grid at its default size (PP_LOOKUP_U16_GRID_SIZE_2D) whose error against the
 * exact IDW exceeds PP_LOOKUP_U16_MAX_GRID_ERROR is baked again at the f32 default size
 * (384): the compact size where it is accurate, the fine one where the map needs it. */
pp_result pp_probe_bake(const pp_probe_desc *desc, pp_probe_result *out, pp_diag *diag) {
    pp_result r = probe_bake_once(desc, out, diag);
    if (r != PP_OK || !desc || desc->grid_encoding != PP_LOOKUP_GRID_U16 || desc->no_grid || out->table.dim != 2 ||
        desc->grid_size[0] || desc->grid_size[1] || !(out->stats.grid_max_error > PP_LOOKUP_U16_MAX_GRID_ERROR))
        return r;
    pp_probe_desc fine = *desc;
    fine.grid_size[0] = fine.grid_size[1] = pp_lookup_default_grid_size(2);
    pp_probe_result_free(out);
    return probe_bake_once(&fine, out, diag);
}
