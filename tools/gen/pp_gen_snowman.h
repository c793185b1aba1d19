/* pp_gen_snowman.h: the snowman's parts for the snowman issue.
 *
 * - The snowball cage: a quad cube for Catmull-Clark refinement (OpenSubdiv). glTF has
 *   no quads, so the 6 quads are stored as 12 triangles, quad q = triangles 2q and
 *   2q+1, and asset.extras.puppetphone.quads lists each quad's 4 vertex indices
 *   (counter-clockwise seen from outside). 8 shared vertices, cube half-size chosen so
 *   the Catmull-Clark limit surface has radius ~0.5 (a 1 m snowball; scale to taste).
 * - The snowman rig template: root, pelvis (bottom ball centre), chest (middle ball
 *   centre), neck, head (top ball centre), and stick arms upper_arm/forearm/hand _l/_r.
 *   Bone lengths follow the three radii; asset.extras records them. A skinned mesh
 *   (three balls, coal eyes and buttons, carrot nose, twig arms) shows the template.
 */
#ifndef PP_GEN_SNOWMAN_H
#define PP_GEN_SNOWMAN_H

#include "pp_gen.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_gen_snowman_desc {
    float bottom_radius;   /* 0 = 0.25 m */
    float middle_radius;   /* 0 = 0.18 m */
    float head_radius;     /* 0 = 0.13 m */
} pp_gen_snowman_desc;

/* Radii must be finite, in [0.02, 5] m, and not grow upward by more than 2x. */
pp_result pp_gen_snowman_rig_create(const pp_gen_snowman_desc *desc, pp_gen_character **out, pp_diag *diag);
pp_result pp_gen_snowball_cage_create(pp_gen_character **out, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
