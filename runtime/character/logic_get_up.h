/* logic_get_up.h: the get_up state logic, behind pp_logic.h.
 *
 * Entered from the ragdoll: the character stands where the ragdoll lies (pelvis on the
 * ground, turned so the clip's first frame lies along the body) and the ragdoll's pose,
 * re-expressed in that placement, becomes the transition's source; face_up_clip (or
 * face_down_clip when it lies on its front) plays once, blending in from that pose
 * over blend_in; clip_finished at its end.
 *
 * One of the character's own logics: its params are the state's pp_sm params (pp_sm.h),
 * its bindings (clips, blend space) the character def's, reached through
 * pp_logic_frame.character (pp_character.c dispatches it; see pp_character_internal.h).
 */
#ifndef PP_LOGIC_GET_UP_H
#define PP_LOGIC_GET_UP_H

#include "pp_logic.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const pp_logic pp_logic_get_up;

#ifdef __cplusplus
}
#endif
#endif /* PP_LOGIC_GET_UP_H */
