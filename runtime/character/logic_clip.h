/* logic_clip.h: the clip state logic, behind pp_logic.h.
 *
 * Plays the state's clip from its start at `speed`, looped or once; once, clip_finished
 * is set at its end (the pose holds the last frame).
 *
 * One of the character's own logics: its params are the state's pp_sm params (pp_sm.h),
 * its bindings (clips, blend space) the character def's, reached through
 * pp_logic_frame.character (pp_character.c dispatches it; see pp_character_internal.h).
 */
#ifndef PP_LOGIC_CLIP_H
#define PP_LOGIC_CLIP_H

#include "pp_logic.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const pp_logic pp_logic_clip;

#ifdef __cplusplus
}
#endif
#endif /* PP_LOGIC_CLIP_H */
