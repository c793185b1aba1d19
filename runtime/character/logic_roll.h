/* logic_roll.h: the roll state logic (issue 14, paper 4: "the crouched walk of the blend
 * space with both hands placed on the ball's surface by IK"), behind pp_logic.h.
 *
 * An overlay on a walking pose (the character runs it over locomotion's output, like
 * carry): the snowball in front of the character when the state starts is pushed once
 * the character is close enough for both hands to be on it (its near surface no farther
 * than where both shoulders are within 0.8 of the arm's length of its surface, from the
 * current pose), keeping its side offset; it is never pulled back. Each update
 *   1. the ball goes to that place: pp_world_roll with the horizontal
 *      displacement, i.e. without slipping (rotation angle = distance / radius about
 *      up x direction) and growing by the world's law, r^2 = r0^2 + growth * distance,
 *      capped at max_radius (pp_world.h says why); a growing ball moves its centre out
 *      by the radius gained, so its near surface stays where the hands are;
 *   2. both hands go onto the ball's surface by two-bone IK (pp_logic_two_bone): each to
 *      the surface point facing its shoulder, the elbow out and down; the IK weight
 *      rises from the animated hand over hand_time (smoothstep) from the first push, so
 *      the hands do not jump onto the ball. state.error[side] is the hand-to-surface distance after it.
 * enter fails (PP_ERR_INVALID_ARGUMENT) without a world, when the nearest free object is
 * not a snowball, or is not in front (its centre behind the character's root plane).
 */
#ifndef PP_LOGIC_ROLL_H
#define PP_LOGIC_ROLL_H

#include "pp_logic.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_roll_params {
    pp_arm arms[2];            /* [0] left, [1] right (pp_logic_find_arm) */
    float hand_time;           /* s, 0.3 */
} pp_roll_params;

/* The arms of skeleton, hand_time 0.3 s. PP_ERR_NOT_FOUND without two arms. */
pp_result pp_roll_params_default(const pp_skeleton *skeleton, pp_roll_params *out);

typedef struct pp_roll_state {
    int32_t object;            /* the ball, -1 when enter failed */
    float side, near;          /* at enter: its centre's lateral offset and its near
                                  surface's forward distance from the root, m */
    float t;                   /* s since the first push */
    bool contact;              /* pushing (the hands go onto it from then on) */
    float rolled;              /* m rolled in this state */
    float error[2];            /* m, hand to its surface point after this update */
    pp_vec3 target[2];         /* the surface points, world */
} pp_roll_state;

extern const pp_logic pp_logic_roll;

#ifdef __cplusplus
}
#endif
#endif /* PP_LOGIC_ROLL_H */
