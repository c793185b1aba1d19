/* logic_ragdoll.h: the ragdoll state logic (paper 3.5), behind pp_logic.h.
 *
 * With physics (PP_HAVE_PHYSICS, runtime/physics/pp_ragdoll.h): entered from the last
 * output pose with its velocities (the finite difference to the frame before); while
 * held it hangs from the stick at the grabbed point; released it falls; ragdoll_settled,
 * facing_up and facing_down come from the simulation. Without physics (or when the
 * simulation diverges): the last pose holds, the root hangs under the stick, and it
 * settles settle_time after the release, facing up.
 *
 * One of the character's own logics: its params are the state's pp_sm params (pp_sm.h),
 * its bindings (clips, blend space) the character def's, reached through
 * pp_logic_frame.character (pp_character.c dispatches it; see pp_character_internal.h).
 */
#ifndef PP_LOGIC_RAGDOLL_H
#define PP_LOGIC_RAGDOLL_H

#include "pp_logic.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const pp_logic pp_logic_ragdoll;

#ifdef __cplusplus
}
#endif
#endif /* PP_LOGIC_RAGDOLL_H */
