/* pp_input.h: the inputs that drive blend-space axes (what each axis of a lookup table
 * is fed at run time), declared per axis in the bake manifest (`input:`) and stored in
 * the pack's META text (`inputs.N: stick_speed, stick_height` for blend space N).
 *
 * Inputs (the paper's: the phone's position, velocity and orientation, through the stick)
 *   stick_speed         |v| of the stick's end in the ground plane, m/s (measured axes:
 *                       the blend's ground speed)
 *   stick_forward       v along the character's facing, signed m/s (measured: the blend's
 *                       ground velocity along +Z of the model; a backwards walk is < 0)
 *   stick_lateral       v to the character's right, signed m/s (measured: along -X of the
 *                       model, the right of a character facing +Z with +Y up)
 *   stick_height        height of the stick's end above the floor, m (linear axes)
 *   stick_heading_rate  turn rate of the stick's direction of travel, rad/s, + = to the
 *                       left (counter-clockwise seen from above; linear axes only: the
 *                       bake cannot measure a blend's turn rate yet)
 *   phone_tilt          the phone's pointing ray above the horizon, rad (linear axes)
 * A measured axis must name a velocity input (stick_speed, stick_forward, stick_lateral):
 * the bake measures that quantity on each probe. A linear axis may name any input.
 * Packs without `inputs.N` (baked before inputs were declared) get today's rule:
 * the first measured axis stick_speed, the first linear axis stick_height, any other 0
 * (pp_input_legacy), and the runtime says so in a warning.
 *
 * Ownership and threading: plain values and pure functions; no state, no allocation.
 *
 * Usage (per frame, one call site: the locomotion logic)
 *   pp_input_frame in;
 *   pp_input_frame_compute(&(pp_input_source){held, stick->velocity, yaw, height, ...}, &state, dt, &in);
 *   pp_input_axes_u(inputs, dim, &in, u);                 // u[j] = in.value[inputs[j]]
 *   factor = pp_input_speed_factor(inputs, dim, u, proj.u, proj.speed_factor);
 */
#ifndef PP_INPUT_H
#define PP_INPUT_H

#include "pp_base.h"
#include "pp_math.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pp_input {
    PP_INPUT_NONE = 0,            /* not declared: fed 0 */
    PP_INPUT_STICK_SPEED = 1,
    PP_INPUT_STICK_FORWARD = 2,
    PP_INPUT_STICK_LATERAL = 3,
    PP_INPUT_STICK_HEIGHT = 4,
    PP_INPUT_STICK_HEADING_RATE = 5,
    PP_INPUT_PHONE_TILT = 6,
    PP_INPUT_COUNT_
} pp_input;

#define PP_INPUT_MAX_AXES 3        /* = PP_LOOKUP_MAX_DIM */

/* "stick_speed", ...; "none" for PP_INPUT_NONE, "?" out of range. */
const char *pp_input_name(pp_input in);
/* The input named name (exact), or PP_INPUT_NONE. The NULL-terminated list of names
 * (without "none"), for "did you mean" and messages. */
pp_input pp_input_from_name(const char *name);
const char *const *pp_input_names(void);
/* 1 when a blend's probe measures this input (the velocity inputs). */
int pp_input_measurable(pp_input in);
/* 1 for the signed velocity components (stick_forward, stick_lateral). */
int pp_input_is_velocity_component(pp_input in);

/* What the inputs are computed from, this frame. */
typedef struct pp_input_source {
    bool held;                    /* not held: every stick input is at rest */
    pp_vec3 velocity;             /* the stick end's velocity, world, m/s */
    float yaw;                    /* the character's facing about +Y (0 = +Z), rad */
    float height;                 /* the stick end above the floor, m */
    float rest_height;            /* stick_height when not held (the standing height) */
    pp_vec3 ray_direction;        /* the phone's pointing ray, world (unit) */
} pp_input_source;

/* The little state stick_heading_rate needs (the last direction of travel). Zero it. */
typedef struct pp_input_state {
    float heading;
    bool has_heading;
} pp_input_state;

typedef struct pp_input_frame {
    float value[PP_INPUT_COUNT_]; /* by pp_input; value[PP_INPUT_NONE] = 0 */
} pp_input_frame;

/* Every input's value for this frame. dt > 0. The heading rate counts only while the
 * stick travels faster than 0.05 m/s (the direction of a standing stick is noise). */
void pp_input_frame_compute(const pp_input_source *src, pp_input_state *state, float dt, pp_input_frame *out);

/* u[j] = the value of axis j's input, j < dim. */
void pp_input_axes_u(const uint8_t *inputs, uint32_t dim, const pp_input_frame *in, float *out_u);

/* The play-rate factor for input u projected to u' on the border. A space whose speed is
 * one axis (stick_speed) keeps the border's factor; a directional space (velocity
 * components on several axes) takes |v| / |v'| over those axes, clamped to
 * [1, PP_LOOKUP_MAX_SPEED_FACTOR = 16], 1 when |v'| < 1e-4 m/s. */
float pp_input_speed_factor(const uint8_t *inputs, uint32_t dim, const float *u, const float *u_projected,
                            float border_factor);

/* Today's rule for packs without declared inputs: kinds[j] is the lookup axis kind
 * (pp_lookup_axis_kind: 0 speed, 1 linear, 2 turn rate). */
void pp_input_legacy(const uint32_t *kinds, uint32_t dim, uint8_t *out_inputs);

/* Reads `inputs.<blendspace>: a, b` from META text (size bytes, need not end in NUL)
 * into out_inputs[dim]. PP_ERR_NOT_FOUND when the line is absent (an old pack),
 * PP_ERR_CORRUPT (message names the line) for an unknown input name or a count other
 * than dim. */
pp_result pp_input_from_meta(const char *meta, size_t size, uint32_t blendspace, uint32_t dim, uint8_t *out_inputs,
                             pp_diag *diag);

/* Writes "inputs.<blendspace>: a, b\n" into out (cap bytes). Returns the length, or 0
 * when it does not fit. */
size_t pp_input_meta_line(uint32_t blendspace, const uint8_t *inputs, uint32_t dim, char *out, size_t cap);

#ifdef __cplusplus
}
#endif
#endif
