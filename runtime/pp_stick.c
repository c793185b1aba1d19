/* pp_stick.c: One Euro filtered phone pose, grab by ray vs AABB, rigid attachment,
 * stick shortening by ray casts against the floor and boxes. */
#include "pp_stick.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#define MAX_GAP_S 0.25

static bool finite3(pp_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
static bool finite4(pp_quat q) { return isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w); }

float pp_ray_aabb(pp_vec3 o, pp_vec3 d, const pp_aabb *b, float max_t) {
    float t0 = 0.0f, t1 = max_t;
    const float *oo = &o.x, *dd = &d.x, *lo = &b->min.x, *hi = &b->max.x;
    for (int i = 0; i < 3; ++i) {
        if (fabsf(dd[i]) < 1e-12f) {
            if (oo[i] < lo[i] || oo[i] > hi[i]) return -1.0f;
            continue;
        }
        float inv = 1.0f / dd[i];
        float ta = (lo[i] - oo[i]) * inv, tb = (hi[i] - oo[i]) * inv;
        if (ta > tb) {
            float s = ta;
            ta = tb;
            tb = s;
        }
        if (ta > t0) t0 = ta;
        if (tb < t1) t1 = tb;
        if (t0 > t1) return -1.0f;
    }
    return t0;
}

static bool point_in_box(pp_vec3 p, const pp_aabb *b) {
    return p.x >= b->min.x && p.x <= b->max.x && p.y >= b->min.y && p.y <= b->max.y && p.z >= b->min.z &&
           p.z <= b->max.z;
}

bool pp_aabb_contains(const pp_aabb *b, pp_vec3 p) { return point_in_box(p, b); }

float pp_stick_cast(pp_vec3 from, pp_vec3 dir, float len, float floor_y, const pp_aabb *boxes, uint32_t box_count,
                    int32_t *out_box_or_null) {
    float t_hit = len;
    int32_t box = -1;
    if (dir.y < -1e-6f && from.y >= floor_y) {
        float t = (floor_y - from.y) / dir.y;
        if (t < t_hit) t_hit = t;
    }
    for (uint32_t i = 0; i < box_count; ++i) {
        if (point_in_box(from, &boxes[i])) continue;
        float t = pp_ray_aabb(from, dir, &boxes[i], len);
        if (t >= 0.0f && t < t_hit) t_hit = t, box = (int32_t)i;
    }
    if (out_box_or_null) *out_box_or_null = box;
    return t_hit;
}

bool pp_stick_shorten(pp_vec3 from, pp_vec3 to, float floor_y, const pp_aabb *boxes, uint32_t box_count,
                      float clearance, float min_length, pp_vec3 *out_end, int32_t *out_box_or_null) {
    *out_end = to;
    if (out_box_or_null) *out_box_or_null = -1;
    pp_vec3 seg = pp_v3_sub(to, from);
    float len = pp_v3_len(seg);
    if (!(len > 1e-6f)) return false;
    pp_vec3 dir = pp_v3_scale(seg, 1.0f / len);
    float t_hit = pp_stick_cast(from, dir, len, floor_y, boxes, box_count, out_box_or_null);
    if (!(t_hit < len - 1e-5f)) {
        if (out_box_or_null) *out_box_or_null = -1;
        return false;
    }
    float t = t_hit - clearance;
    if (t < min_length) t = min_length < len ? min_length : len;
    *out_end = pp_v3_add(from, pp_v3_scale(dir, t));
    return true;
}

static bool box_ok(const pp_aabb *b) {
    return finite3(b->min) && finite3(b->max) && b->min.x <= b->max.x && b->min.y <= b->max.y && b->min.z <= b->max.z;
}

pp_result pp_stick_init(pp_stick *stick, const pp_stick_desc *desc_or_null) {
    assert(stick);
    memset(stick, 0, sizeof *stick);
    pp_stick_desc d;
    memset(&d, 0, sizeof d);
    if (desc_or_null) d = *desc_or_null;
    if (!finite3(d.forward) || !isfinite(d.floor_y) || !isfinite(d.clearance) || d.clearance < 0.0f ||
        !isfinite(d.min_length) || !isfinite(d.max_grab_distance) || (d.box_count && !d.boxes))
        return PP_ERR_INVALID_ARGUMENT;
    for (uint32_t i = 0; i < d.box_count; ++i)
        if (!box_ok(&d.boxes[i])) return PP_ERR_INVALID_ARGUMENT;
    if (pp_v3_len(d.forward) < 1e-6f) d.forward = pp_v3(0.0f, 0.0f, -1.0f);
    d.forward = pp_v3_normalize(d.forward);
    if (d.min_length <= 0.0f) d.min_length = 0.05f;
    if (d.max_grab_distance <= 0.0f) d.max_grab_distance = 20.0f;
    pp_stick_filter *f = &d.filter;
    if (!(f->min_cutoff_hz > 0.0f)) {
        bool disabled = f->disabled;
        f->min_cutoff_hz = 1.5f;
        f->beta = 6.0f;
        f->rot_min_cutoff_hz = 1.5f;
        f->rot_beta = 3.0f;
        f->d_cutoff_hz = 1.0f;
        f->disabled = disabled;
    }
    if (!isfinite(f->beta) || f->beta < 0.0f || !isfinite(f->rot_beta) || f->rot_beta < 0.0f ||
        !(f->rot_min_cutoff_hz > 0.0f) || !(f->d_cutoff_hz > 0.0f) || !isfinite(f->min_cutoff_hz) ||
        !isfinite(f->rot_min_cutoff_hz) || !isfinite(f->d_cutoff_hz))
        return PP_ERR_INVALID_ARGUMENT;
    stick->desc = d;
    stick->last.phone_orientation = pp_quat_identity();
    stick->last.target_orientation = pp_quat_identity();
    return PP_OK;
}

void pp_stick_release(pp_stick *stick) {
    stick->held = false;
    stick->last.held = false;
}

static float alpha(float cutoff_hz, float dt) {
    const float tau = 1.0f / (2.0f * PP_PI * cutoff_hz);
    return 1.0f / (1.0f + tau / dt);
}

static void filter(pp_stick *s, pp_vec3 p, pp_quat q, float dt, bool restart) {
    const pp_stick_filter *f = &s->desc.filter;
    if (restart || f->disabled) {
        s->pos_f = p;
        s->rot_f = q;
        s->vel_f = pp_v3(0, 0, 0);
        s->ang_vel_f = 0.0f;
        return;
    }
    /* position */
    pp_vec3 v = pp_v3_scale(pp_v3_sub(p, s->pos_f), 1.0f / dt);
    s->vel_f = pp_v3_lerp(s->vel_f, v, alpha(f->d_cutoff_hz, dt));
    float cutoff = f->min_cutoff_hz + f->beta * pp_v3_len(s->vel_f);
    s->pos_f = pp_v3_lerp(s->pos_f, p, alpha(cutoff, dt));
    /* orientation: angle between filtered and new */
    if (pp_quat_dot(s->rot_f, q) < 0.0f) q = (pp_quat){-q.x, -q.y, -q.z, -q.w};
    float c = pp_clampf(pp_quat_dot(s->rot_f, q), -1.0f, 1.0f);
    float w = 2.0f * acosf(c) / dt;
    s->ang_vel_f += (w - s->ang_vel_f) * alpha(f->d_cutoff_hz, dt);
    float rc = f->rot_min_cutoff_hz + f->rot_beta * s->ang_vel_f;
    s->rot_f = pp_quat_nlerp(s->rot_f, q, alpha(rc, dt));
}

static pp_result reject(pp_stick *s, pp_stick_output *out, pp_diag *diag, const char *what, double t) {
    *out = s->last;
    out->rejected = true;
    out->grabbed = out->released = false;
    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "phone sample at t=%.6f rejected: %s", t, what);
}

pp_result pp_stick_update(pp_stick *stick, const pp_phone_sample *sample, const pp_stick_character *character,
                          pp_stick_output *out, pp_diag *diag) {
    assert(stick && sample && character && out);
    pp_stick *s = stick;
    const pp_stick_desc *d = &s->desc;
    if (!box_ok(&character->bounds) || !finite3(character->anchor) || !finite4(character->orientation) ||
        pp_quat_dot(character->orientation, character->orientation) < 0.25f)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "pp_stick_update: character bounds, anchor or orientation invalid");
    /* Validate the sample. */
    if (!isfinite(sample->time)) return reject(s, out, diag, "time is not finite", sample->time);
    if (s->has_sample && !(sample->time > s->last_time))
        return reject(s, out, diag, "time does not increase", sample->time);
    if (!finite3(sample->position)) return reject(s, out, diag, "position is not finite", sample->time);
    if (!finite4(sample->orientation)) return reject(s, out, diag, "orientation is not finite", sample->time);
    const float n2 = pp_quat_dot(sample->orientation, sample->orientation);
    if (n2 < 0.81f || n2 > 1.21f)
        return reject(s, out, diag, "orientation is not a unit quaternion (norm outside [0.9, 1.1])", sample->time);
    const pp_quat q_in = pp_quat_normalize(sample->orientation);

    const double gap = s->has_sample ? sample->time - s->last_time : 0.0;
    const bool restart = !s->has_sample || gap > MAX_GAP_S;
    const float dt = restart ? 0.0f : (float)gap;
    filter(s, sample->position, q_in, dt, restart);
    s->has_sample = true;
    s->last_time = sample->time;

    pp_stick_output o;
    memset(&o, 0, sizeof o);
    const pp_vec3 p = s->pos_f;
    const pp_quat q = s->rot_f;
    o.phone_position = p;
    o.phone_orientation = q;
    o.ray_direction = pp_quat_rotate(q, d->forward);
    const float hit = pp_ray_aabb(p, o.ray_direction, &character->bounds, d->max_grab_distance);
    o.pointing = hit >= 0.0f;

    /* Touch edges. */
    const bool down = sample->touch && !s->touch_prev;
    if (!sample->touch) {
        if (s->held) o.released = true;
        s->held = false;
        s->touch_ignored = false;
    } else if (down && !s->held) {
        if (o.pointing) {
            const pp_quat qc = pp_quat_conjugate(q);
            const pp_vec3 grab = pp_v3_add(p, pp_v3_scale(o.ray_direction, hit));
            s->local_grab = pp_quat_rotate(qc, pp_v3_sub(grab, p));
            s->local_anchor = pp_quat_rotate(qc, pp_v3_sub(character->anchor, p));
            s->relative_rotation = pp_quat_normalize(pp_quat_mul(qc, pp_quat_normalize(character->orientation)));
            s->nominal_length = hit;
            s->held = true;
            o.grabbed = true;
        } else {
            s->touch_ignored = true;
        }
    }
    s->touch_prev = sample->touch;

    if (s->held) {
        pp_vec3 target = pp_v3_add(p, pp_quat_rotate(q, s->local_anchor));
        pp_vec3 grab = pp_v3_add(p, pp_quat_rotate(q, s->local_grab));
        /* Cast along the stick (phone -> target) against the floor and the boxes. */
        pp_vec3 shortened;
        if (pp_stick_shorten(p, target, d->floor_y, d->boxes, d->box_count, d->clearance, d->min_length, &shortened,
                             NULL)) {
            grab = pp_v3_add(grab, pp_v3_sub(shortened, target));
            target = shortened;
            o.shortened = true;
        }
        if (target.y < d->floor_y) {
            grab.y += d->floor_y - target.y;
            target.y = d->floor_y;
            o.shortened = true;
        }
        o.held = true;
        o.target = target;
        o.target_orientation = pp_quat_normalize(pp_quat_mul(q, s->relative_rotation));
        o.grab_point = grab;
        o.length = pp_v3_len(pp_v3_sub(grab, p));
        o.nominal_length = s->nominal_length;
        if (!o.grabbed && s->last.held && dt > 0.0f)
            o.velocity = pp_v3_scale(pp_v3_sub(target, s->last.target), 1.0f / dt);
    } else {
        o.target = character->anchor;
        o.target_orientation = pp_quat_normalize(character->orientation);
        o.grab_point = character->anchor;
    }
    o.ground_speed = hypotf(o.velocity.x, o.velocity.z);
    o.height = o.target.y - d->floor_y;
    s->last = o;
    *out = o;
    return PP_OK;
}
