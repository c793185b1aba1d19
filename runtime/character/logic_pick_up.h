/* logic_pick_up.h: the pick_up state logic (issue 14, paper 3.2: "IK adapts the animation
 * to the situation"), behind pp_logic.h.
 *
 * What it does, from enter to grasp (reach_time seconds):
 *   1. placement: the root turns to face the object and slides to where the reaching
 *      shoulder stands `reach_forward` behind the grab point (smoothstep over
 *      turn_time), so an object beside or behind the character is reached too;
 *   2. posture: on top of the animated pose (a crouch, typically), the spine bends
 *      forward and the pelvis drops (legs kept on their feet by two-bone IK) by the
 *      least amounts that bring the shoulder within 0.9 of the arm's length of the grab
 *      point (the bend first, up to max_bend, then the drop, up to max_drop, each found
 *      by bisection: continuous in the pose, so the body does not step), faded in
 *      with the reach;
 *   3. reach: two-bone IK (pp_ik.h) on the arm (upper arm, forearm, hand), the target
 *      moving from the animated hand to the grab point (smoothstep over reach_time),
 *      the elbow bent back and down (pole); solved again (up to 4 passes) while the
 *      hand is more than 0.01 mm off, since a non-uniformly scaled parent makes one
 *      quaternion solve land a few mm away;
 *   4. grasp: once the reach is complete and the hand is within grasp_tolerance of the
 *      grab point, the object is attached to the hand (pp_world_attach: held by this
 *      character, carried by the hand joint) and state.grasped is set (the machine's
 *      cue to go to carry, e.g. via `holding`).
 *   The hand used is params.hand (PP_HAND_NEAREST: the side the object is on at enter).
 *   The grab point is the prop's grab point, or for a snowball the point of its surface
 *   facing the shoulder.
 *
 * Errors: enter fails (PP_ERR_INVALID_ARGUMENT) without a world, with a bad object index
 * or an object someone else holds; the state then does nothing.
 */
#ifndef PP_LOGIC_PICK_UP_H
#define PP_LOGIC_PICK_UP_H

#include "pp_logic.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pp_hand { PP_HAND_NEAREST = 0, PP_HAND_LEFT = 1, PP_HAND_RIGHT = 2 } pp_hand;

typedef struct pp_pick_up_params {
    pp_arm arms[2];            /* [0] left, [1] right (pp_logic_find_arm) */
    pp_leg legs[2];            /* kept planted when the pelvis drops; foot < 0: none */
    int32_t pelvis;            /* the joint that drops */
    int32_t bend;              /* the spine joint that bends forward */
    pp_hand hand;
    float reach_time;          /* s, 0.6 */
    float turn_time;           /* s, 0.4 */
    float reach_forward;       /* m from the shoulder's vertical to the grab point, 0.3 */
    float max_bend_deg;        /* 85 */
    float max_drop;            /* m, 0.3 */
    float grasp_tolerance;     /* m, 0.01 */
} pp_pick_up_params;

/* Fills the defaults above and the joints found in skeleton: arms by pp_logic_find_arm,
 * legs from the given feet (may be NULL / 0), pelvis = the thighs' parent, bend = the
 * joint two levels above the upper arm ("spine" in a spine-chest-shoulder rig).
 * PP_ERR_NOT_FOUND when an arm is missing. */
pp_result pp_pick_up_params_default(const pp_skeleton *skeleton, const uint32_t *feet, uint32_t foot_count,
                                    pp_pick_up_params *out);

typedef struct pp_pick_up_state {
    uint32_t object;           /* set by the caller before enter */
    int side;                  /* 0 left, 1 right */
    float t;
    pp_vec3 start_root, goal_root;
    float start_yaw, goal_yaw;
    float bend, drop;          /* the full posture found for the goal placement */
    bool grasped;
    float error;               /* m, hand to grab point after this update */
    pp_vec3 grab_point;        /* world, this update */
} pp_pick_up_state;

extern const pp_logic pp_logic_pick_up;

#ifdef __cplusplus
}
#endif
#endif /* PP_LOGIC_PICK_UP_H */
