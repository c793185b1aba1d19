/* pp_gen_body.h: the puppet's rig and skinned body (no clips).
 *
 * 22 joints, metres, +Y up, facing +Z, left = +X, rest rotations identity:
 *   root, pelvis, spine, chest, neck, head,
 *   shoulder_l, upper_arm_l, forearm_l, hand_l, (same _r),
 *   thigh_l, shin_l, foot_l, toe_l, (same _r).
 * About 1.0 m tall; hips at 0.42 m, thigh and shin 0.18 m each, ankles 0.06 m above the
 * sole. The body is capsule chains and ellipsoids blended across joints; vertex colours:
 * yellow shirt, grey shorts, the left arm, leg and shoe blue, the right ones red, a
 * face with eyes, nose and mouth.
 */
#ifndef PP_GEN_BODY_H
#define PP_GEN_BODY_H

#include "pp_gen.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Puppet proportions the motion code relies on. */
#define PP_PUPPET_HIP_Y 0.42f
#define PP_PUPPET_HIP_X 0.07f
#define PP_PUPPET_PELVIS_Y 0.46f
#define PP_PUPPET_THIGH 0.18f
#define PP_PUPPET_SHIN 0.18f
#define PP_PUPPET_ANKLE_Y 0.06f
#define PP_PUPPET_SOLE_Y 0.002f   /* the flattened sole sits this high in the bind pose */

/* Adds the joints and the mesh to an empty character. */
pp_result pp_gen_puppet_body(pp_gen_character *c, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
