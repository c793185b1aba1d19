/* pp_jump.h: the jump path of paper section 4: a 2D parabola in the plane of motion,
 * refitted every frame, its apex, and the three validity checks.
 *
 * The fit (errata of eq. 3)
 *   y(x) = a x^2 + b x + c through the start (x0, y0) and the current point (xt, yt) with
 *   slope y'(xt) = y't. Solving the three conditions gives
 *     a = ( y't (xt - x0) - (yt - y0) ) / (xt - x0)^2
 *     b = ( y't (x0^2 - xt^2) + 2 xt (yt - y0) ) / (xt - x0)^2      (the paper prints -2 xt)
 *     c = y0 - a x0^2 - b x0
 *   pp_parabola_fit computes these in double, in a frame shifted to x0 (no cancellation
 *   for large world coordinates), then expresses them in the caller's x.
 *
 * The jump tracker
 *   pp_jump_begin at take-off, pp_jump_update every frame with the MotionStick target
 *   (position, velocity). The plane of motion is vertical and contains the take-off's
 *   horizontal direction; x is the distance along it from the start, y the height. When
 *   the stick moves (almost) straight up, the direction is taken as soon as horizontal
 *   speed exceeds turn_min_speed; until then the apex is extrapolated ballistically
 *   (y + vy^2 / 2g while rising), because a parabola in x is undefined for x = x0.
 *   Invalid jumps (paper: the character goes ragdoll), first fault wins and sticks:
 *     PP_JUMP_ROSE_AGAIN  the path rises again after it started descending (two apexes);
 *                         "descending" and "rising" use a height hysteresis so that
 *                         tracking noise does not trigger it;
 *     PP_JUMP_TURNED      the horizontal direction of motion turned more than
 *                         max_turn_deg from the jump's direction (judged only while the
 *                         horizontal speed exceeds turn_min_speed);
 *     PP_JUMP_STOPPED     the stick stayed slower than stop_speed for stop_time while in
 *                         the air (a passing apex is much shorter than stop_time).
 *   Landing: descending and at most land_tolerance above the ground.
 *
 * Data and threading: pp_jump is a plain caller-owned struct (one per character); no
 * allocation, no global state.
 *
 * Usage
 *   pp_jump jump;
 *   pp_jump_begin(&jump, NULL, stick_pos, stick_vel);          // defaults
 *   pp_jump_frame f;
 *   pp_jump_update(&jump, stick_pos, stick_vel, ground_y, dt, &f);
 *   if (f.fault != PP_JUMP_OK) go_ragdoll(); else pose_from_apex(f.apex);
 */
#ifndef PP_JUMP_H
#define PP_JUMP_H

#include "pp_base.h"
#include "pp_math.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_parabola { float a, b, c; } pp_parabola;

/* Fits the parabola through (x0, y0) and (xt, yt) with slope y't at xt. Returns
 * PP_ERR_INVALID_ARGUMENT (and leaves out untouched) when an input is not finite or
 * |xt - x0| < 1e-6 (no parabola in x through two points above each other). */
pp_result pp_parabola_fit(float x0, float y0, float xt, float yt, float slope_t, pp_parabola *out);
static inline float pp_parabola_eval(const pp_parabola *p, float x) { return (p->a * x + p->b) * x + p->c; }
static inline float pp_parabola_slope(const pp_parabola *p, float x) { return 2.0f * p->a * x + p->b; }
/* Apex (-b / 2a, y(-b / 2a)). Returns false when a >= -1e-9 (opens upward or is a line:
 * no maximum), leaving the outputs untouched. */
bool pp_parabola_apex(const pp_parabola *p, float *out_x, float *out_y);

typedef enum pp_jump_fault {
    PP_JUMP_OK = 0,
    PP_JUMP_ROSE_AGAIN = 1,
    PP_JUMP_TURNED = 2,
    PP_JUMP_STOPPED = 3
} pp_jump_fault;

const char *pp_jump_fault_name(pp_jump_fault fault);   /* "ok", "rose_again", ... */

/* Thresholds. A field <= 0 takes its default (none of them is meaningful at 0). These
 * match the jump logic's parameters in the state machine YAML. */
typedef struct pp_jump_desc {
    float max_turn_deg;      /* 45 */
    float turn_min_speed;    /* 0.3 m/s */
    float stop_speed;        /* 0.15 m/s (3D speed of the stick target) */
    float stop_time;         /* 0.25 s */
    float hysteresis;        /* 0.03 m */
    float gravity;           /* 9.81 m/s^2, for the in-place apex only */
    float land_tolerance;    /* 0.02 m */
} pp_jump_desc;

typedef struct pp_jump {
    pp_jump_desc desc;       /* resolved */
    pp_vec3 start;
    pp_vec3 direction;       /* unit, horizontal; valid when has_direction */
    bool has_direction;
    bool descending;
    bool landed;
    pp_jump_fault fault;
    float max_y, min_y;      /* highest point so far; lowest since the descent began */
    float stopped_time, time;
} pp_jump;

/* Per-frame output. */
typedef struct pp_jump_frame {
    float x, y;              /* current point in the plane of motion (x from the start) */
    float slope;             /* dy/dx used for the fit (0 when not fitted) */
    pp_parabola parabola;    /* valid when fitted */
    bool fitted;             /* false: in-place jump (ballistic apex) or too close to start */
    pp_vec3 apex;            /* world-space apex estimate */
    float apex_x;            /* apex distance along the direction from the start */
    bool descending, landed;
    pp_jump_fault fault;
} pp_jump_frame;

/* Starts a jump at the stick target's position and velocity. PP_ERR_INVALID_ARGUMENT
 * for non-finite inputs (jump left unchanged). */
pp_result pp_jump_begin(pp_jump *jump, const pp_jump_desc *desc_or_null, pp_vec3 position,
                        pp_vec3 velocity);
/* One frame. ground_y is the height at which the tracked point counts as on the ground:
 * the floor when it tracks the feet, the floor plus the point's standing height when it
 * tracks e.g. the stick target at the pelvis. PP_ERR_INVALID_ARGUMENT for non-finite
 * inputs or dt < 0 (jump unchanged, out untouched). */
pp_result pp_jump_update(pp_jump *jump, pp_vec3 position, pp_vec3 velocity, float ground_y,
                         float dt, pp_jump_frame *out);

#ifdef __cplusplus
}
#endif
#endif /* PP_JUMP_H */
