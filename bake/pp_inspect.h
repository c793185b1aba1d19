/* pp_inspect.h: what a character file holds, before a manifest is written
 * (puppet-bake --inspect FILE [--json]).
 *
 * Purpose. A user who brings a character needs its animation indices and names, its
 * joint names and the feet the bake would pick before writing clips: and character:.
 * pp_inspect_write imports the file the way the bake does (pp_import_character, the same
 * unit guess, the same limb detection) and prints:
 *   - the file, its kind, the unit scale applied and why, the rest height (metres);
 *   - animations: index (what `animation: 3` selects), name or "(unnamed)", duration,
 *     distinct key times (BVH: frames), channel count, and why one cannot be used;
 *   - the joint tree, parents first, indented, with each joint's rest offset from its
 *     parent and its rest height above the lowest joint;
 *   - the motion joint, the feet (found by name, else pp_analysis_guess_feet) and hands;
 *   - meshes (name, vertices, triangles, skinned or rigid on a joint, texture) and
 *     textures (size after the bake's resize, channels).
 * The JSON form has the same content as one object (keys: file, kind, unit_scale,
 * unit_reason, height, animations, joints, root, feet, hands, meshes, textures); it is
 * deterministic (no timestamps).
 *
 * Errors. What pp_import_character reports (PP_ERR_NOT_FOUND, PP_ERR_PARSE, ...), with
 * diag naming the file; nothing is written to out on failure.
 *
 * Threading. No global state.
 *
 * Usage
 *   pp_diag d = {0};
 *   if (pp_inspect_write("Knight.glb", 0, stdout, &d) != PP_OK) fprintf(stderr, "%s\n", d.message);
 */
#ifndef PP_INSPECT_H
#define PP_INSPECT_H

#include <stdio.h>

#include "pp_base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* json nonzero: one JSON object (and a newline); else text for people. */
pp_result pp_inspect_write(const char *path, int json, FILE *out, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
