/* pp_jump.c: parabola fit (errata form of eq. 3), apex, jump validity tracking. */
#include "pp_jump.h"

#include <assert.h>
#include <math.h>

pp_result pp_parabola_fit(float x0, float y0, float xt, float yt, float slope_t, pp_parabola *out) {
    assert(out);
    if (!isfinite(x0) || !isfinite(y0) || !isfinite(xt) || !isfinite(yt) || !isfinite(slope_t))
        return PP_ERR_INVALID_ARGUMENT;
    const double dx = (double)xt - (double)x0;
    if (fabs(dx) < 1e-6) return PP_ERR_INVALID_ARGUMENT;
    const double dy = (double)yt - (double)y0;
    /* In X = x - x0: y = a X^2 + B X + y0 with y(dx) = yt and y'(dx) = y't. */
    const double a = ((double)slope_t * dx - dy) / (dx * dx);
    const double B = (double)slope_t - 2.0 * a * dx;
    /* Back to x: a x^2 + (B - 2 a x0) x + (a x0^2 - B x0 + y0), the errata's b and c. */
    const double b = B - 2.0 * a * (double)x0;
    const double c = a * (double)x0 * (double)x0 - B * (double)x0 + (double)y0;
    if (!isfinite(a) || !isfinite(b) || !isfinite(c) || fabs(a) > 3.4e38 || fabs(b) > 3.4e38 || fabs(c) > 3.4e38)
        return PP_ERR_INVALID_ARGUMENT;
    out->a = (float)a;
    out->b = (float)b;
    out->c = (float)c;
    return PP_OK;
}

bool pp_parabola_apex(const pp_parabola *p, float *out_x, float *out_y) {
    if (!(p->a < -1e-9f)) return false;
    const double x = -(double)p->b / (2.0 * (double)p->a);
    const double y = ((double)p->a * x + (double)p->b) * x + (double)p->c;
    if (!isfinite(x) || !isfinite(y)) return false;
    *out_x = (float)x;
    *out_y = (float)y;
    return true;
}

const char *pp_jump_fault_name(pp_jump_fault fault) {
    switch (fault) {
    case PP_JUMP_OK: return "ok";
    case PP_JUMP_ROSE_AGAIN: return "rose_again";
    case PP_JUMP_TURNED: return "turned";
    case PP_JUMP_STOPPED: return "stopped";
    default: return "unknown";
    }
}

static bool finite3(pp_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

static float pick(float v, float def) { return v > 0.0f && isfinite(v) ? v : def; }

pp_result pp_jump_begin(pp_jump *jump, const pp_jump_desc *desc_or_null, pp_vec3 position,
                        pp_vec3 velocity) {
    assert(jump);
    if (!finite3(position) || !finite3(velocity)) return PP_ERR_INVALID_ARGUMENT;
    pp_jump_desc d = {0};
    if (desc_or_null) d = *desc_or_null;
    d.max_turn_deg = pick(d.max_turn_deg, 45.0f);
    d.turn_min_speed = pick(d.turn_min_speed, 0.3f);
    d.stop_speed = pick(d.stop_speed, 0.15f);
    d.stop_time = pick(d.stop_time, 0.25f);
    d.hysteresis = pick(d.hysteresis, 0.03f);
    d.gravity = pick(d.gravity, 9.81f);
    d.land_tolerance = pick(d.land_tolerance, 0.02f);
    pp_jump j = {0};
    j.desc = d;
    j.start = position;
    j.max_y = position.y;
    j.min_y = position.y;
    float hs = hypotf(velocity.x, velocity.z);
    if (hs >= d.turn_min_speed) {
        j.direction = pp_v3(velocity.x / hs, 0.0f, velocity.z / hs);
        j.has_direction = true;
    }
    *jump = j;
    return PP_OK;
}

pp_result pp_jump_update(pp_jump *jump, pp_vec3 position, pp_vec3 velocity, float ground_y,
                         float dt, pp_jump_frame *out) {
    assert(jump && out);
    if (!finite3(position) || !finite3(velocity) || !isfinite(ground_y) || !isfinite(dt) || dt < 0.0f)
        return PP_ERR_INVALID_ARGUMENT;
    pp_jump *j = jump;
    const pp_jump_desc *d = &j->desc;
    j->time += dt;
    const float hs = hypotf(velocity.x, velocity.z);

    if (!j->has_direction && hs >= d->turn_min_speed) {
        j->direction = pp_v3(velocity.x / hs, 0.0f, velocity.z / hs);
        j->has_direction = true;
    }

    /* Rises again after the descent started (height hysteresis against noise). */
    if (position.y > j->max_y) j->max_y = position.y;
    if (!j->descending && position.y < j->max_y - d->hysteresis) {
        j->descending = true;
        j->min_y = position.y;
    }
    if (j->descending) {
        if (position.y < j->min_y) j->min_y = position.y;
        if (j->fault == PP_JUMP_OK && position.y > j->min_y + d->hysteresis) j->fault = PP_JUMP_ROSE_AGAIN;
    }

    /* Turns in the air. */
    if (j->fault == PP_JUMP_OK && j->has_direction && hs >= d->turn_min_speed) {
        float cosang = (velocity.x * j->direction.x + velocity.z * j->direction.z) / hs;
        if (cosang < cosf(d->max_turn_deg * (PP_PI / 180.0f))) j->fault = PP_JUMP_TURNED;
    }

    /* Landed, or stopped in the air. */
    const bool near_ground = position.y <= ground_y + d->land_tolerance;
    if (!j->landed && near_ground && (j->descending || (j->time > 0.0f && velocity.y <= 0.0f)))
        j->landed = true;
    const float speed = sqrtf(hs * hs + velocity.y * velocity.y);
    if (!near_ground && speed < d->stop_speed) j->stopped_time += dt;
    else j->stopped_time = 0.0f;
    if (j->fault == PP_JUMP_OK && !j->landed && j->stopped_time >= d->stop_time) j->fault = PP_JUMP_STOPPED;

    /* The path in the plane of motion. */
    pp_jump_frame f = {0};
    const pp_vec3 rel = pp_v3_sub(position, j->start);
    f.y = position.y;
    f.x = j->has_direction ? rel.x * j->direction.x + rel.z * j->direction.z : hypotf(rel.x, rel.z);
    const float vx = j->has_direction ? velocity.x * j->direction.x + velocity.z * j->direction.z : hs;
    f.apex_x = f.x;
    f.apex = position;
    bool have_apex = false;
    if (j->has_direction && fabsf(f.x) > 1e-3f && fabsf(vx) > 1e-3f) {
        f.slope = velocity.y / vx;
        if (pp_parabola_fit(0.0f, j->start.y, f.x, position.y, f.slope, &f.parabola) == PP_OK) {
            f.fitted = true;
            float ax, ay;
            if (pp_parabola_apex(&f.parabola, &ax, &ay)) {
                f.apex_x = ax;
                f.apex = pp_v3(j->start.x + j->direction.x * ax, ay, j->start.z + j->direction.z * ax);
                have_apex = true;
            }
        }
    }
    if (!have_apex) {
        /* In place (or the parabola opens upward): ballistic extrapolation while rising,
         * the highest point reached once falling. */
        if (velocity.y > 0.0f) f.apex.y = position.y + velocity.y * velocity.y / (2.0f * d->gravity);
        else f.apex.y = j->max_y;
    }
    f.descending = j->descending;
    f.landed = j->landed;
    f.fault = j->fault;
    *out = f;
    return PP_OK;
}
