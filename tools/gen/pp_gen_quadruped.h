/* pp_gen_quadruped.h: the quadruped, a fox-like animal about 0.6 m tall: rig, skinned
 * body and four gaits, built like the puppet (pose parameters + analytic leg IK).
 *
 * 25 joints, metres, +Y up, facing +Z, left = +X, rest rotations identity, legs
 * straight down in the bind pose:
 *   root, pelvis, spine, chest, neck, head, tail_1, tail_2, tail_3,
 *   front_upper_arm_l, front_forearm_l, front_wrist_l, front_paw_l   (same _r)
 *   hind_thigh_l, hind_shin_l, hind_hock_l, hind_paw_l               (same _r)
 * Each leg is a chain hip/shoulder -> knee/elbow -> hock/wrist -> paw. The paw joint is
 * the lowest joint and the one that touches the ground: PP_QUAD_PAW_Y above it while
 * planted, its pad's flat sole at the ground; the hock/wrist stays 10-13 cm up.
 *
 * Clips (keys at 30 Hz, loops end on their first key, in place: the root never moves).
 * Planted paws slide backward (-Z) at exactly the design speed over their stance, then
 * swing forward on a Hermite curve with matching end velocities:
 *   idle    2.00 s  all four paws planted; breathing, head and tail move
 *   walk    0.80 s  0.55 m/s, lateral sequence LH LF RH RF, duty 0.75 (three paws down)
 *   trot    0.533 s 1.20 m/s, diagonal pairs (LH+RF, RH+LF), duty 0.5
 *   gallop  0.533 s 2.40 m/s, rotary LH RH RF LF, duty 0.3125, a gathered flight phase
 * Contacts (normalized time) and design speeds are in each animation's extras and in
 * the character's design figures (pp_gen_design_json).
 */
#ifndef PP_GEN_QUADRUPED_H
#define PP_GEN_QUADRUPED_H

#include "pp_gen.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_QUAD_PAW_Y 0.018f     /* paw joint height while planted */
#define PP_QUAD_SOLE_Y 0.001f    /* the flattened pad sits this high */

pp_result pp_gen_quadruped_create(pp_gen_character **out, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
