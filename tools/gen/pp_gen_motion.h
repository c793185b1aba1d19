/* pp_gen_motion.h: the puppet's seven clips, posed from a handful of body parameters
 * with two-bone IK on the legs, and the puppet builder.
 *
 * Locomotion cycles (walk, run, walk_crouched) are in place: the root stays at the
 * origin and each foot follows a designed trajectory: planted flat, sliding backward at
 * exactly the design speed over its stance, then a swing (cubic Hermite forward motion
 * with matching end velocities, lifted so the sole clears the ground). The legs reach
 * those targets by analytic two-bone IK; a stance target out of reach is a build error,
 * so the stance speed is exact at every key. The left foot plants at phase 0.
 *
 * Clips (keys at 30 Hz, loops end on their first key):
 *   idle           2.0 s loop  breathing, weight shift, feet planted
 *   walk           0.8 s loop  0.70 m/s, stride 0.56 m (1.25 strides/s)
 *   run            0.6 s loop  1.50 m/s, flight phases of 0.1 s
 *   idle_crouched  2.4 s loop  pelvis at 0.27 m
 *   walk_crouched  1.2 s loop  0.30 m/s, pelvis at 0.30 m
 *   get_up         2.0 s       lying on the back -> sit up -> crouch -> stand (ends on idle's first pose)
 *   mid_jump       0.8 s loop  airborne, legs tucked, arms up
 */
#ifndef PP_GEN_MOTION_H
#define PP_GEN_MOTION_H

#include "pp_gen.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Builds the whole puppet: rig, body and the seven clips. */
pp_result pp_gen_puppet_create(pp_gen_character **out, pp_diag *diag);

/* Model-space joint matrices of a local pose (the generator's own FK; the tests use the
 * runtime's pp_local_to_model_run instead, on the file). */
void pp_gen_fk(const pp_gen_character *c, const pp_transform *local, pp_mat4 *model);

/* Posing helpers shared by the builders (the puppet, the quadruped). */
/* yaw (about +Y) * pitch (about +X) * roll (about +Z), radians. */
pp_quat pp_gen_quat_ypr(float yaw, float pitch, float roll);
/* Quaternion of the rotation with matrix columns x, y, z (orthonormal, right-handed). */
pp_quat pp_gen_quat_from_axes(pp_vec3 x, pp_vec3 y, pp_vec3 z);
/* Two-bone IK: root h, target a, bone lengths l1 l2, pole direction; returns the middle
 * joint's position; *clamped is set when the target is out of reach (the chain is then
 * straightened toward it) and *reach is the distance as a fraction of l1 + l2. */
pp_vec3 pp_gen_two_bone(pp_vec3 h, pp_vec3 a, float l1, float l2, pp_vec3 pole, int *clamped, float *reach);
/* World rotation of a bone whose rest direction is -Y, pointing along dir_down, with its
 * rest X as close as possible to side_hint (the hinge axis). */
pp_quat pp_gen_bone_rotation(pp_vec3 dir_down, pp_vec3 side_hint);
/* Cubic Hermite from p0 (tangent m0) to p1 (tangent m1), u in [0, 1]. */
float pp_gen_hermite(float p0, float m0, float p1, float m1, float u);

#ifdef __cplusplus
}
#endif
#endif
