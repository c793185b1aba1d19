/* logic_jump.h: the jump state logic (paper 3.4), behind pp_logic.h.
 *
 * Anticipation squat (landing clip) for `anticipation` s, then take-off (pp_jump_begin)
 * and the air arc (pp_jump_update each frame; mid_jump's ratio follows the height
 * between take-off and the fitted apex, monotonic, through the whole clip in no less
 * than 0.3 s), the root returning onto the stick over return_time; landed -> the
 * landing crouch for landing_time -> jump_landed. A fault sets the character's fault
 * (jump_valid 0). Take-off and landing switch clips: the logic asks the character for a
 * transition blend (frame->start_blend) over stage_blend (or return_time / landing_time
 * when longer). exit clears fault and jump_landed.
 *
 * One of the character's own logics: its params are the state's pp_sm params (pp_sm.h),
 * its bindings (clips, blend space) the character def's, reached through
 * pp_logic_frame.character (pp_character.c dispatches it; see pp_character_internal.h).
 */
#ifndef PP_LOGIC_JUMP_H
#define PP_LOGIC_JUMP_H

#include "pp_logic.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const pp_logic pp_logic_jump;

#ifdef __cplusplus
}
#endif
#endif /* PP_LOGIC_JUMP_H */
