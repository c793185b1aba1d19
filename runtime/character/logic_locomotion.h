/* logic_locomotion.h: the locomotion state logic (paper 3.3), behind pp_logic.h.
 *
 * The stick's ground speed and height -> the mapping (desc.mapping: lookup with border
 * projection, or a baseline) -> blend-space point p (optionally low-passed) -> weights
 * -> synchronised blend of the clips at the locomotion phase, stride matching when the
 * state asks for it; the root follows the stick on the ground and the facing turns
 * towards the motion (pp_character.h, "locomotion", says it in full). Its block keeps
 * the phase across visits (so a return to locomotion continues the gait); enter resets
 * only the p filter. It leaves this frame's layers in the character for the feet's
 * contacts and foot IK.
 *
 * One of the character's own logics: its params are the state's pp_sm params (pp_sm.h),
 * its bindings (clips, blend space) the character def's, reached through
 * pp_logic_frame.character (pp_character.c dispatches it; see pp_character_internal.h).
 */
#ifndef PP_LOGIC_LOCOMOTION_H
#define PP_LOGIC_LOCOMOTION_H

#include "pp_logic.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const pp_logic pp_logic_locomotion;

#ifdef __cplusplus
}
#endif
#endif /* PP_LOGIC_LOCOMOTION_H */
