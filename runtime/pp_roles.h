/* pp_roles.h: joint roles (torso, neck, head, arms, legs, feet, ...), decided once by the
 * bake and stored in the pack's META as `roles: <one letter per joint>` (schemas/pack.md),
 * read by the runtime's ragdoll and the viewer instead of guessing from names at load.
 *
 * The bake starts from the names (pp_roles_guess: the rules the ragdoll used to apply at
 * load, Mixamo's "LeftLeg" is a shin, "ik"/"pole"/"ctrl" joints are rig helpers, a root
 * named root/armature/reference is the motion root) and refines them with what it
 * measured: its contact joints are feet, a foot's unnamed parent and grandparent the shin
 * and thigh (never a root joint), a foot's unnamed children toes (pp_roles_refine_feet). Packs baked before
 * roles were stored have no `roles:`; their readers guess from names and say so.
 *
 * Letters: o other, t torso, n neck, h head, c clavicle, u upper arm, f forearm, a hand,
 * l thigh, s shin, p foot, e toe, g finger, x helper, r motion root.
 *
 * Pure functions, no state; pp_roles_guess and the readers write caller-owned arrays.
 *
 * Usage (the runtime)
 *   uint8_t roles[n];
 *   if (pp_roles_from_meta(meta, size, n, roles, &diag) == PP_ERR_NOT_FOUND)
 *       pp_roles_guess(skeleton, roles);                 // an old pack: warn
 */
#ifndef PP_ROLES_H
#define PP_ROLES_H

#include "pp_base.h"
#include "pp_skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pp_joint_role {
    PP_ROLE_OTHER = 0, PP_ROLE_TORSO, PP_ROLE_NECK, PP_ROLE_HEAD, PP_ROLE_CLAVICLE, PP_ROLE_UPPER_ARM,
    PP_ROLE_FOREARM, PP_ROLE_HAND, PP_ROLE_THIGH, PP_ROLE_SHIN, PP_ROLE_FOOT, PP_ROLE_TOE, PP_ROLE_FINGER,
    PP_ROLE_HELPER,        /* IK target, pole, control, attachment slot: no body part */
    PP_ROLE_MOTION_ROOT,   /* a root joint that carries the hierarchy (root, Armature) */
    PP_ROLE_COUNT_
} pp_joint_role;

/* "foot", ...; "?" out of range. */
const char *pp_joint_role_name(pp_joint_role r);
/* The role a joint's name suggests (case-insensitive); is_root: the joint has no parent. */
pp_joint_role pp_roles_guess_name(const char *name, bool is_root);
/* Every joint's role from its name. */
void pp_roles_guess(const pp_skeleton *sk, uint8_t *out_roles);
/* The bake's refinement with its contact joints (feet[count], joint indices). */
void pp_roles_refine_feet(const pp_skeleton *sk, const int32_t *feet, uint32_t count, uint8_t *roles);

/* "roles: tlsp...\n" into out (cap bytes); returns the length, 0 when it does not fit. */
size_t pp_roles_meta_line(const uint8_t *roles, uint32_t joint_count, char *out, size_t cap);
/* Reads `roles:` from META text into out_roles[joint_count]. PP_ERR_NOT_FOUND when absent
 * (an old pack), PP_ERR_CORRUPT (message says why) for a length other than joint_count or
 * an unknown letter. */
pp_result pp_roles_from_meta(const char *meta, size_t size, uint32_t joint_count, uint8_t *out_roles, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
