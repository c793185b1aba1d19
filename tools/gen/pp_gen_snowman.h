/* pp_gen_snowman.h: the snowman for the snowman issue (paper section 4).
 *
 * - The snowball cage: a quad cube for Catmull-Clark refinement (OpenSubdiv). glTF has
 *   no quads, so the 6 quads are stored as 12 triangles, quad q = triangles 2q and
 *   2q+1, and asset.extras.puppetphone.quads lists each quad's 4 vertex indices
 *   (counter-clockwise seen from outside). 8 shared vertices, cube half-size chosen so
 *   the Catmull-Clark limit surface has radius ~0.5 (a 1 m snowball; scale to taste).
 *   (puppet-bake's `snowball:` section builds the same cube itself.)
 * - The snowman rig, derived from the puppet (pp_gen_puppet_create): the puppet's 22
 *   joints with the same names, order and hierarchy, so it plays the puppet's clips and
 *   state machine. Proportions:
 *   (the upper body's offsets are the runtime's fit, pp_snowman_fit_compute: one rule)
 *     legs    the puppet's legs (hips, thighs, shins, feet, toes) scaled by
 *             leg_scale = PP_SNOWMAN_LEG_PER_RADIUS * bottom radius (1.4 at the reference
 *             0.35 m): the bottom ball stays clear of the floor in the deepest crouch
 *             (the crouched idle's pelvis at 0.266 of the puppet's scale: 0.372 m for a
 *             0.35 m ball), stubby legs and boots show under it;
 *     pelvis  the bottom ball's centre;
 *     spine, chest  the spine extended to the body: chest at the middle ball's centre
 *             (bottom + middle radius less the balls' settling), spine half-way;
 *     neck    the top of the middle ball; head: the neck extended to the head ball's
 *             centre (its radius less the settling);
 *     arms    twigs from the middle ball's side (shoulder, upper_arm, forearm, hand),
 *             pointing 45 degrees down in the rest pose.
 *   Mesh: bottom ball skinned to the pelvis, a snow waist to the spine, the middle ball
 *   (with coal buttons) to the chest, a scarf to the neck, the head ball (coal eyes,
 *   carrot nose) to the head, twig arms, white stubby legs and black boots.
 *   Clips: the puppet's seven, retargeted: every local rotation copied (both rigs have
 *   identity rest rotations), the pelvis translation scaled by leg_scale, every other
 *   joint at the snowman's rest offset. The feet therefore move exactly leg_scale times
 *   the puppet's (design speeds scaled alike); contacts are the puppet's. The get_up clip
 *   (lying on the back) is lifted where a ball would go through the floor.
 *   asset.extras records the radii, the leg scale and the settling.
 */
#ifndef PP_GEN_SNOWMAN_H
#define PP_GEN_SNOWMAN_H

#include "pp_gen.h"
#include "pp_snowman.h"   /* runtime/world: the fit, the reference radii, the leg rule */

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_gen_snowman_desc {
    float bottom_radius;   /* 0 = PP_SNOWMAN_REFERENCE_BOTTOM (0.35) */
    float middle_radius;   /* 0 = PP_SNOWMAN_REFERENCE_MIDDLE (0.25) */
    float head_radius;     /* 0 = PP_SNOWMAN_REFERENCE_HEAD (0.175) */
} pp_gen_snowman_desc;

/* Radii must be finite, in [0.02, 5] m, and not grow upward by more than 2x. */
pp_result pp_gen_snowman_rig_create(const pp_gen_snowman_desc *desc, pp_gen_character **out, pp_diag *diag);
pp_result pp_gen_snowball_cage_create(pp_gen_character **out, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
