/* pp_input.c: the blend-space axis inputs (see pp_input.h). */
#include "pp_input.h"
#include "pp_meta.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SPEED_FACTOR 16.0f   /* = PP_LOOKUP_MAX_SPEED_FACTOR */
#define HEADING_MIN_SPEED 0.05f  /* m/s: below it the stick's direction of travel is noise */

static const char *const k_names[PP_INPUT_COUNT_ + 1] = {
    "none", "stick_speed", "stick_forward", "stick_lateral", "stick_height", "stick_heading_rate", "phone_tilt",
    NULL};

const char *pp_input_name(pp_input in) { return (unsigned)in < PP_INPUT_COUNT_ ? k_names[in] : "?"; }

const char *const *pp_input_names(void) { return k_names + 1; }

pp_input pp_input_from_name(const char *name) {
    if (!name) return PP_INPUT_NONE;
    for (int i = 1; i < PP_INPUT_COUNT_; ++i)
        if (strcmp(k_names[i], name) == 0) return (pp_input)i;
    return PP_INPUT_NONE;
}

int pp_input_measurable(pp_input in) {
    return in == PP_INPUT_STICK_SPEED || in == PP_INPUT_STICK_FORWARD || in == PP_INPUT_STICK_LATERAL;
}

int pp_input_is_velocity_component(pp_input in) {
    return in == PP_INPUT_STICK_FORWARD || in == PP_INPUT_STICK_LATERAL;
}

static float wrap(float a) {
    while (a > PP_PI) a -= 2.0f * PP_PI;
    while (a < -PP_PI) a += 2.0f * PP_PI;
    return a;
}

void pp_input_frame_compute(const pp_input_source *src, pp_input_state *state, float dt, pp_input_frame *out) {
    memset(out, 0, sizeof *out);
    const float vx = src->held ? src->velocity.x : 0.0f, vz = src->held ? src->velocity.z : 0.0f;
    const float speed = sqrtf(vx * vx + vz * vz);
    /* the character's frame: forward (sin yaw, cos yaw), right = forward x up = (-cos, sin) */
    const float s = sinf(src->yaw), c = cosf(src->yaw);
    out->value[PP_INPUT_STICK_SPEED] = speed;
    out->value[PP_INPUT_STICK_FORWARD] = vx * s + vz * c;
    out->value[PP_INPUT_STICK_LATERAL] = -vx * c + vz * s;
    out->value[PP_INPUT_STICK_HEIGHT] = src->held ? src->height : src->rest_height;
    float rate = 0.0f;
    if (speed > HEADING_MIN_SPEED) {
        const float h = atan2f(vx, vz);
        if (state->has_heading && dt > 0.0f) rate = wrap(h - state->heading) / dt;
        state->heading = h;
        state->has_heading = true;
    } else {
        state->has_heading = false;
    }
    out->value[PP_INPUT_STICK_HEADING_RATE] = isfinite(rate) ? rate : 0.0f;
    const float ry = src->ray_direction.y;
    out->value[PP_INPUT_PHONE_TILT] = isfinite(ry) ? asinf(ry > 1.0f ? 1.0f : (ry < -1.0f ? -1.0f : ry)) : 0.0f;
}

void pp_input_axes_u(const uint8_t *inputs, uint32_t dim, const pp_input_frame *in, float *out_u) {
    for (uint32_t j = 0; j < dim && j < PP_INPUT_MAX_AXES; ++j)
        out_u[j] = inputs[j] < PP_INPUT_COUNT_ ? in->value[inputs[j]] : 0.0f;
}

float pp_input_speed_factor(const uint8_t *inputs, uint32_t dim, const float *u, const float *u_projected,
                            float border_factor) {
    double v2 = 0.0, p2 = 0.0;
    int components = 0;
    for (uint32_t j = 0; j < dim && j < PP_INPUT_MAX_AXES; ++j) {
        if (!pp_input_is_velocity_component((pp_input)inputs[j])) continue;
        ++components;
        v2 += (double)u[j] * (double)u[j];
        p2 += (double)u_projected[j] * (double)u_projected[j];
    }
    if (!components) return border_factor;
    const double v = sqrt(v2), p = sqrt(p2);
    if (!(p > 1e-4) || !(v > p)) return 1.0f;
    const double f = v / p;
    return (float)(f < MAX_SPEED_FACTOR ? f : MAX_SPEED_FACTOR);
}

void pp_input_legacy(const uint32_t *kinds, uint32_t dim, uint8_t *out_inputs) {
    int speed = 0, linear = 0;
    for (uint32_t j = 0; j < dim && j < PP_INPUT_MAX_AXES; ++j) {
        out_inputs[j] = PP_INPUT_NONE;
        if (kinds[j] == 0 && !speed) { out_inputs[j] = PP_INPUT_STICK_SPEED; speed = 1; }
        else if (kinds[j] == 1 && !linear) { out_inputs[j] = PP_INPUT_STICK_HEIGHT; linear = 1; }
    }
}

pp_result pp_input_from_meta(const char *meta, size_t size, uint32_t blendspace, uint32_t dim, uint8_t *out_inputs,
                             pp_diag *diag) {
    char key[32], value[256];
    snprintf(key, sizeof key, "inputs.%u", blendspace);
    int found = pp_meta_value(meta, size, key, value, sizeof value);
    if (!found) return PP_ERR_NOT_FOUND;
    if (found == 2) return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "META %s: line too long", key);
    uint32_t n = 0;
    char *p = value;
    while (*p) {
        char *e = strchr(p, ',');
        if (e) *e = '\0';
        while (*p == ' ') ++p;
        size_t len = strlen(p);
        while (len && p[len - 1] == ' ') p[--len] = '\0';
        pp_input in = pp_input_from_name(p);
        if (in == PP_INPUT_NONE && strcmp(p, "none") != 0)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "META %s: unknown input '%.64s' (this runtime drives stick_speed, stick_forward, "
                               "stick_lateral, stick_height, stick_heading_rate, phone_tilt): re-bake or update",
                               key, p);
        if (n >= dim || n >= PP_INPUT_MAX_AXES)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "META %s: more inputs than the blend space's %u axes",
                               key, dim);
        out_inputs[n++] = (uint8_t)in;
        if (!e) break;
        p = e + 1;
    }
    if (n != dim)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "META %s: %u inputs for the blend space's %u axes", key, n,
                           dim);
    return PP_OK;
}

size_t pp_input_meta_line(uint32_t blendspace, const uint8_t *inputs, uint32_t dim, char *out, size_t cap) {
    if (cap == 0) return 0;
    int n = snprintf(out, cap, "inputs.%u: ", blendspace);
    if (n < 0 || (size_t)n >= cap) return 0;
    size_t used = (size_t)n;
    for (uint32_t j = 0; j < dim && j < PP_INPUT_MAX_AXES; ++j) {
        n = snprintf(out + used, cap - used, "%s%s", j ? ", " : "", pp_input_name((pp_input)inputs[j]));
        if (n < 0 || (size_t)n >= cap - used) return 0;
        used += (size_t)n;
    }
    if (used + 1 >= cap) return 0;
    out[used++] = '\n';
    out[used] = '\0';
    return used;
}
