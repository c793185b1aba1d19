/* logic_carry.h: the carry state logic (issue 14), behind pp_logic.h.
 *
 * The object the character holds (pp_world_attach, e.g. by pick_up) goes with the joint
 * that carries it, keeping the pose it had relative to it at the grasp, whatever the
 * animation does (walk, crouch). On exit it is released unless params.keep_on_exit:
 * thrown (pp_world_throw) with the velocity it had with the hand (the finite difference
 * of its last two positions) when that is faster than params.throw_speed (> 0; 0 never
 * throws), else put down where it is (pp_world_put_down: upright, resting on the floor,
 * a box or the object under it).
 * enter fails (PP_ERR_INVALID_ARGUMENT) when the character holds nothing attached.
 */
#ifndef PP_LOGIC_CARRY_H
#define PP_LOGIC_CARRY_H

#include "pp_logic.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_carry_params {
    bool keep_on_exit;         /* false: released on exit */
    float throw_speed;         /* m/s: faster at the release throws; 0 never */
} pp_carry_params;

typedef struct pp_carry_state {
    int32_t object;            /* found at enter: the object attached to this character */
    int32_t joint;
    pp_vec3 last;              /* the object's position after the last update */
    pp_vec3 velocity;          /* m/s, of the object with the hand (0 until two updates) */
    uint32_t updates;
} pp_carry_state;

extern const pp_logic pp_logic_carry;

#ifdef __cplusplus
}
#endif
#endif /* PP_LOGIC_CARRY_H */
