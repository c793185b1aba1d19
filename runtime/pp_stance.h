/* pp_stance.h: the stance-foot speed rule, one definition for the bake's probe
 * measurement (bake/pp_probe.c) and the character's delivered speed
 * (runtime/character: frame.delivered_speed, the metrics), so bake and play cannot drift.
 *
 * Rule. Clips are in place (root travel moved to root motion), so the ground moves under
 * the planted foot: the stance foot is the LOWEST foot in contact (contact from the
 * clips' labels carried by phase; without labels, the lowest foot stands), and the
 * ground velocity is minus that foot's horizontal displacement in the character's
 * (model / root) frame over the time it took, taken only when the same foot stands at
 * both ends (across a touchdown or a lift-off the difference would straddle the swing).
 * The root joint (often bobbing hips) is never the reference.
 *
 * Pure functions, no state, no allocation.
 *
 * Usage
 *   uint8_t c[2] = {1, 1};                                  // both feet planted
 *   int32_t k = pp_stance_foot(feet_model, c, 2);           // the lower one
 *   pp_ground_velocity g = pp_stance_ground_velocity(prev[k], feet_model[k], dt);   // m/s
 */
#ifndef PP_STANCE_H
#define PP_STANCE_H

#include "pp_base.h"
#include "pp_math.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_STANCE_CONTACT_NO 0u
#define PP_STANCE_CONTACT_YES 1u
#define PP_STANCE_CONTACT_UNKNOWN 2u   /* no labels: the lowest foot counts as standing */

/* The stance foot among count feet (positions in the character's frame, y up): the lowest
 * of those in contact; with PP_STANCE_CONTACT_UNKNOWN a foot stands when no other foot is
 * lower. -1 when none stands. Ties: the first. */
int32_t pp_stance_foot(const pp_vec3 *feet, const uint8_t *contact, uint32_t count);

/* The ground velocity under a planted foot (m/s, horizontal, in double so that a median
 * of many is not rounded twice). */
typedef struct pp_ground_velocity { double x, z; } pp_ground_velocity;

/* The ground velocity under a planted foot that moved from `from` to `to` (character
 * frame) in dt seconds: -(to - from) / dt in x and z. dt > 0. */
pp_ground_velocity pp_stance_ground_velocity(pp_vec3 from, pp_vec3 to, double dt);
/* |g|, and g's component along a horizontal direction dir (need not be unit; +Z when it is
 * shorter than 1e-4): the character's delivered speed, signed, so a character that walks
 * backwards delivers a negative speed. */
double pp_stance_speed(pp_ground_velocity g);
float pp_stance_speed_along(pp_ground_velocity g, pp_vec3 dir);

#ifdef __cplusplus
}
#endif
#endif
