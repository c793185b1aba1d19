/* pp_check.c: the bake's findings list (see pp_check.h). */
#include "pp_check.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *const pp_check_classes[] = {"foot-off-ground", "facing-disagree", "facing-mismatch", "facing-diagonal",
                                        "standing-clip", "speed-order", "facing-rest", "lookup-monotone",
                                        "turning", "speed-variation", "no-feet", "many-legs", "input-default", NULL};

int pp_check_class_known(const char *name) {
    for (size_t i = 0; name && pp_check_classes[i]; ++i)
        if (strcmp(pp_check_classes[i], name) == 0) return 1;
    return 0;
}

void pp_check_add(pp_check_list *list, const char *cls, int error, const char *fmt, ...) {
    if (!list) return;
    if (list->count >= PP_CHECK_MAX) {
        list->dropped++;
        return;
    }
    pp_check_item *it = &list->items[list->count++];
    memset(it, 0, sizeof *it);
    snprintf(it->cls, sizeof it->cls, "%s", cls);
    it->error = error;
    for (uint32_t i = 0; error && i < list->allowed_count; ++i)
        if (list->allowed[i] && strcmp(list->allowed[i], cls) == 0) it->allowed = 1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(it->message, sizeof it->message, fmt, ap);
    va_end(ap);
}

uint32_t pp_check_errors(const pp_check_list *list) {
    uint32_t n = 0;
    for (uint32_t i = 0; list && i < list->count; ++i) n += list->items[i].error && !list->items[i].allowed;
    return n;
}

const pp_check_item *pp_check_first_error(const pp_check_list *list) {
    for (uint32_t i = 0; list && i < list->count; ++i)
        if (list->items[i].error && !list->items[i].allowed) return &list->items[i];
    return NULL;
}

int pp_check_has(const pp_check_list *list, const char *cls) {
    for (uint32_t i = 0; list && i < list->count; ++i)
        if (strcmp(list->items[i].cls, cls) == 0) return 1;
    return 0;
}

/* ---- checks on the measured bake ---------------------------------------------------- */

#include <math.h>
#include <stdlib.h>

#include "pp_bake.h"
#include "pp_pose.h"
#include "pp_input.h"
#include "pp_stance.h"

static const char *clip_name(const pp_bake_result *r, uint32_t c) {
    return c < r->clip_count && r->clips[c].name ? r->clips[c].name : "?";
}

/* Per-stance ground speed of a clip: for each contact interval, the mean horizontal speed
 * over its middle half of the root (root motion) or of the planted foot relative to the
 * model frame (in place). Writes up to cap (speed, time) pairs; returns the count. */
static uint32_t stance_speeds(const pp_skeleton *sk, const pp_clip *c, float *speed, float *time, uint32_t cap) {
    const uint32_t jc = c->joint_count, fc = c->frame_count;
    if (fc < 4 || !(c->duration > 0.0f) || jc != sk->joint_count) return 0;
    const float dt = c->duration / (float)(fc - 1);
    pp_mat4 *m = (pp_mat4 *)malloc(sizeof(pp_mat4) * 2 * jc);
    if (!m) return 0;
    uint32_t n = 0;
    const int rm = (c->flags & PP_CLIP_ROOT_MOTION) && c->root_motion;
    for (uint32_t k = 0; k < c->contact_count && n < cap; ++k) {
        const pp_contact *ct = &c->contacts[k];
        if (ct->start > ct->end) continue; /* wraps the seam of a loop: skip */
        float a = ct->start + 0.25f * (ct->end - ct->start), b = ct->end - 0.25f * (ct->end - ct->start);
        uint32_t fa = (uint32_t)ceilf(a * (float)(fc - 1)), fb = (uint32_t)floorf(b * (float)(fc - 1));
        if (fb <= fa || fb >= fc) continue;
        const double span = (double)(fb - fa) * (double)dt;
        pp_ground_velocity g;
        if (rm) {
            /* the root travels forward where the ground under a planted foot moves back */
            g = pp_stance_ground_velocity(c->root_motion[fb].position, c->root_motion[fa].position, span);
        } else {
            pp_local_to_model_job j0 = {sk, c->frames + (size_t)fa * jc, m, jc, NULL};
            pp_local_to_model_job j1 = {sk, c->frames + (size_t)fb * jc, m + jc, jc, NULL};
            if (pp_local_to_model_run(&j0) != PP_OK || pp_local_to_model_run(&j1) != PP_OK) continue;
            g = pp_stance_ground_velocity(pp_mat4_translation(&m[ct->joint]), pp_mat4_translation(&m[jc + ct->joint]),
                                          span);
        }
        speed[n] = (float)pp_stance_speed(g);
        time[n] = 0.5f * (a + b) * c->duration;
        ++n;
    }
    free(m);
    return n;
}

void pp_check_bake(const pp_bake_desc *d, const pp_bake_result *r, pp_check_list *list) {
    if (!d || !r || !list) return;
    for (uint32_t s = 0; s < r->space_count && s < d->blend_space_count; ++s) {
        const pp_manifest_blend_space *ms = &d->blend_spaces[s];
        /* input-default: an old manifest's axis without `input` keeps today's rule */
        for (uint32_t a = 0; a < ms->dim; ++a) {
            const pp_manifest_axis *ax = &ms->axes[a];
            if (ax->input_declared || !ax->pos.line) continue;
            pp_check_add(list, "input-default", 0,
                         "%s:%d:%d: axis '%s' of blend space '%s' declares no input; it gets %s (the default%s): "
                         "write 'input: %s' (or another input, runtime/pp_input.h)",
                         d->manifest_path ? d->manifest_path : "manifest", ax->pos.line, ax->pos.col, ax->name,
                         ms->name, pp_input_name((pp_input)ax->input),
                         ax->input == PP_INPUT_STICK_SPEED    ? " of the first measured axis"
                         : ax->input == PP_INPUT_STICK_HEIGHT ? " of the first linear axis"
                                                              : " of any other axis: fed 0",
                         ax->input                                 ? pp_input_name((pp_input)ax->input)
                         : ax->kind == PP_MANIFEST_AXIS_MEASURED ? "stick_forward' or 'stick_lateral"
                                                                  : "phone_tilt");
        }
        for (uint32_t a = 0; a < ms->dim; ++a) {
            if (ms->axes[a].kind != PP_MANIFEST_AXIS_MEASURED || ms->axes[a].measure != PP_MANIFEST_MEASURE_SPEED)
                continue;
            /* a signed velocity component (stick_forward / stick_lateral) runs through 0 (a
             * backwards walk, a strafe left): the clip speeds' order and standing clips are
             * about magnitudes, so only the probes' monotonicity applies */
            const int component = pp_input_is_velocity_component((pp_input)ms->axes[a].input);
            float vmax = 0.0f;
            for (uint32_t i = 0; i < ms->point_count; ++i)
                if (ms->points[i].clip < r->clip_count) vmax = fmaxf(vmax, r->analyses[ms->points[i].clip].speed);
            const float still = fmaxf(0.02f, 0.02f * vmax);
            /* standing-clip: placed at speed > 0, does not move */
            for (uint32_t i = 0; !component && i < ms->point_count; ++i) {
                const uint32_t c = ms->points[i].clip;
                if (c >= r->clip_count || !(ms->points[i].at[a] > 1e-6f)) continue;
                const float v = r->analyses[c].speed;
                if (v < still)
                    pp_check_add(list, "standing-clip", 1,
                                 "clip '%s' is placed at %s = %.3g of blend space '%s' but does not move (measured "
                                 "%.3f m/s, method %s): place it at 0, or use a clip that walks (a standing clip "
                                 "gives the speed axis no length)",
                                 clip_name(r, c), ms->axes[a].name, (double)ms->points[i].at[a], ms->name, (double)v,
                                 r->analyses[c].method == 1 ? "root motion" : r->analyses[c].method == 2 ? "stance foot" : "none");
            }
            /* speed-order: along the axis, with the other coordinates equal, speeds increase */
            for (uint32_t i = 0; !component && i < ms->point_count; ++i)
                for (uint32_t k = 0; k < ms->point_count; ++k) {
                    if (i == k || !(ms->points[k].at[a] > ms->points[i].at[a])) continue;
                    int same = 1;
                    for (uint32_t o = 0; o < ms->dim; ++o)
                        if (o != a && fabsf(ms->points[k].at[o] - ms->points[i].at[o]) > 1e-4f) same = 0;
                    if (!same) continue;
                    /* adjacent pairs only: no point between them on the line */
                    int between = 0;
                    for (uint32_t q = 0; q < ms->point_count && !between; ++q) {
                        if (q == i || q == k) continue;
                        int line = 1;
                        for (uint32_t o = 0; o < ms->dim; ++o)
                            if (o != a && fabsf(ms->points[q].at[o] - ms->points[i].at[o]) > 1e-4f) line = 0;
                        if (line && ms->points[q].at[a] > ms->points[i].at[a] && ms->points[q].at[a] < ms->points[k].at[a])
                            between = 1;
                    }
                    if (between) continue;
                    const uint32_t ci = ms->points[i].clip, ck = ms->points[k].clip;
                    if (ci >= r->clip_count || ck >= r->clip_count) continue;
                    const float vi = r->analyses[ci].speed, vk = r->analyses[ck].speed;
                    if (vk > vi + 0.02f * fmaxf(vmax, 0.1f)) continue;
                    pp_check_add(list, "speed-order", 1,
                                 "blend space '%s', axis '%s': clip '%s' at %.3g measures %.3f m/s, but '%s' further "
                                 "along at %.3g measures %.3f m/s: speeds must increase along a measured axis (the "
                                 "lookup would fold back, one speed meaning two poses); swap them or place them by "
                                 "their speeds",
                                 ms->name, ms->axes[a].name, clip_name(r, ci), (double)ms->points[i].at[a], (double)vi,
                                 clip_name(r, ck), (double)ms->points[k].at[a], (double)vk);
                }
            /* lookup-monotone: the measured probes along the axis */
            const pp_bake_space *sp = &r->spaces[s];
            if (sp->has_probe && !pp_check_has(list, "speed-order")) {
                const pp_lookup_table *t = &sp->probe.table;
                size_t stride = 1;
                for (uint32_t j = 0; j < a; ++j) stride *= t->density[j];
                const float tol = 0.01f * (t->u_max[a] - t->u_min[a]);
                uint32_t bad = 0, pairs = 0;
                size_t first = 0;
                for (size_t k = 0; k < t->probe_count; ++k) {
                    size_t i = (k / stride) % t->density[a];
                    if (i + 1 >= t->density[a]) continue;
                    ++pairs;
                    float u0 = t->probe_u[k * t->dim + a], u1 = t->probe_u[(k + stride) * t->dim + a];
                    if (u1 < u0 - tol) {
                        if (!bad) first = k;
                        ++bad;
                    }
                }
                if (bad) {
                    char where[160];
                    size_t w = 0;
                    where[0] = '\0';
                    for (uint32_t j = 0; j < t->dim; ++j) {
                        int n = snprintf(where + w, sizeof where - w, "%s%.3f", j ? ", " : "", (double)t->probe_p[first * t->dim + j]);
                        if (n > 0 && (size_t)n < sizeof where - w) w += (size_t)n;
                    }
                    pp_check_add(list, "lookup-monotone", 0,
                                 "blend space '%s': the measured speed goes down along '%s' in %u of %u probe steps, "
                                 "first from p = (%s) (%.3f -> %.3f m/s): there one speed maps to several p (check "
                                 "the clips' sync and contacts: puppet-bake --plot shows it)",
                                 ms->name, ms->axes[a].name, bad, pairs, where, (double)t->probe_u[first * t->dim + a],
                                 (double)t->probe_u[(first + stride) * t->dim + a]);
                }
            }
            /* turning and speed variation, per moving clip of the space */
            for (uint32_t i = 0; i < ms->point_count; ++i) {
                const uint32_t c = ms->points[i].clip;
                if (c >= r->clip_count) continue;
                int seen = 0;
                for (uint32_t q = 0; q < i; ++q) seen |= ms->points[q].clip == c;
                if (seen) continue;
                const pp_clip *cl = &r->clips[c];
                if (r->analyses[c].speed < still) continue;
                if ((cl->flags & PP_CLIP_ROOT_MOTION) && cl->root_motion && cl->frame_count > 1) {
                    float turn = cl->root_motion[cl->frame_count - 1].yaw - cl->root_motion[0].yaw;
                    float deg = fabsf(turn) * 57.29578f;
                    if (deg > 30.0f)
                        pp_check_add(list, "turning", 0,
                                     "clip '%s' turns %.0f degrees over its %.2f s in blend space '%s' of straight "
                                     "locomotion: the character will curve where the phone goes straight (trim the "
                                     "clip with range: [a, b] to a straight part)",
                                     clip_name(r, c), (double)deg, (double)cl->duration, ms->name);
                }
                /* a loop is one steady cycle by construction; a take that is no loop can start,
                 * stop or change pace */
                if (cl->flags & PP_CLIP_LOOP) continue;
                /* root-motion takes: the importer warns already, over 1 s windows of the root
                 * (pp_import.c); here the in-place ones, stance by stance */
                if ((cl->flags & PP_CLIP_ROOT_MOTION) && cl->root_motion) continue;
                float sp_v[64], sp_t[64], sorted[64];
                uint32_t n = stance_speeds(d->skeleton, cl, sp_v, sp_t, 64);
                if (n < 3) continue;
                memcpy(sorted, sp_v, sizeof(float) * n);
                const float med = pp_median(sorted, n);   /* sorts */
                if (!(med > still)) continue;
                const float lo = sorted[0], hi = sorted[n - 1];
                if (lo >= 0.85f * med && hi <= 1.15f * med) continue;
                /* the steady part: the first and last stance within 15% of the median */
                float t0 = -1.0f, t1 = -1.0f;
                for (uint32_t k = 0; k < n; ++k)
                    if (sp_v[k] >= 0.85f * med && sp_v[k] <= 1.15f * med) {
                        if (t0 < 0.0f || sp_t[k] < t0) t0 = sp_t[k];
                        if (sp_t[k] > t1) t1 = sp_t[k];
                    }
                pp_check_add(list, "speed-variation", 0,
                             "clip '%s': its speed varies from %.3f to %.3f m/s over its %.2f s take (median %.3f, "
                             "%+.0f%% / %+.0f%%, over %u stances): a take that starts or stops is measured too slow; "
                             "trim it to the steady part, e.g. range: [%.2f, %.2f] (seconds into the clip)",
                             clip_name(r, c), (double)lo, (double)hi, (double)cl->duration, (double)med,
                             100.0 * (double)(lo / med - 1.0f), 100.0 * (double)(hi / med - 1.0f), n,
                             (double)(t0 > 0.0f ? t0 : 0.0f), (double)(t1 > 0.0f ? t1 : cl->duration));
            }
        }
    }
}
