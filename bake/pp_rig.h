/* pp_rig.h: the decisions the bake makes about a character a user brings, before it
 * measures anything: which joints are its feet, and which way it faces.
 *
 * Feet. The manifest's `character.feet` (or the left_foot/right_foot shorthand), checked:
 * a named foot that never comes near the ground in the locomotion clips (a head, a hand,
 * a hock 15 cm up) is an error (class foot-off-ground) that names the joint, its lowest
 * height and the foot detected on that leg. Without names, pp_analysis_detect_feet finds
 * them (any number up to PP_MAX_FEET), the importer's name guesses only ordering them.
 *
 * Facing. The runtime's convention is glTF's: the character walks +Z. Each clip's
 * direction of travel is measured (pp_analysis: root motion's displacement; in-place
 * clips, opposite to the planted feet's velocity) and snapped to +z, -z, +x or -x (within
 * 30 degrees; further off is facing-diagonal). Moving clips of the blend spaces must agree
 * (facing-disagree names the odd ones out); `character.forward` (not auto) must match
 * them (facing-mismatch). The rest pose's toes (foot -> toe joint) are a cross-check
 * (facing-rest, a warning). The character is then turned about +Y so it walks +Z: root
 * joints of the rest pose and of every clip frame, root motion, inverse bind matrices and
 * mesh positions and normals (pp_rig_turn). Speeds, contacts and sync are unchanged by
 * the turn; the pack records what was found (META forward:).
 *
 * Ownership. pp_rig_info holds fixed-size arrays plus clip_info (allocated; free with
 * pp_rig_info_free). pp_rig_prepare changes imp in place (the turn).
 */
#ifndef PP_RIG_H
#define PP_RIG_H

#include "pp_base.h"
#include "pp_analysis.h"
#include "pp_check.h"
#include "pp_manifest.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pp_facing {
    PP_FACING_NONE = 0,   /* does not travel */
    PP_FACING_PZ = 1, PP_FACING_NZ = 2, PP_FACING_PX = 3, PP_FACING_NX = 4,
    PP_FACING_OTHER = 5   /* travels, but more than 30 degrees off every axis */
} pp_facing;

const char *pp_facing_name(pp_facing f);          /* "none", "+z", "-z", "+x", "-x", "diagonal" */
pp_facing pp_facing_of(pp_vec3 dir);               /* snap a horizontal direction (0 length: NONE) */
float pp_facing_yaw(pp_facing f);                  /* the turn about +Y that brings f to +Z */

typedef struct pp_rig_clip {
    pp_facing facing;      /* its direction of travel, in the source */
    pp_vec3 dir;           /* unit horizontal (source frame), 0 when standing */
    float travel_speed;    /* m/s of that travel */
    int locomotion;        /* placed in a blend space with a measured axis */
} pp_rig_clip;

struct pp_rig_info {
    uint32_t foot_count;
    int32_t feet[PP_MAX_FEET];
    int feet_named;                 /* from the manifest */
    pp_feet_report detected;        /* what detection found (also when feet are named) */
    pp_facing forward_found;        /* where the locomotion clips walk in the source */
    pp_facing rest_facing;          /* where the rest pose's toes point (NONE: no toes) */
    const char *forward_source;     /* "clips", "rest pose", "manifest" or "default" */
    float yaw_applied;              /* radians about +Y applied to the character */
    uint32_t clip_count;
    pp_rig_clip *clips;             /* [clip_count], imp->clips order */
};
typedef struct pp_rig_info pp_rig_info;

typedef struct pp_imported pp_imported;
/* Decides feet and facing for imp under manifest m (see above) and turns imp. Findings go
 * to checks (errors there stop the bake: the caller looks at pp_check_errors). Returns
 * an error code only for what cannot be worked around (a foot name that is no joint:
 * PP_ERR_NOT_FOUND with the manifest position; out of memory). */
pp_result pp_rig_prepare(const pp_manifest *m, pp_imported *imp, pp_rig_info *out, pp_check_list *checks,
                         pp_diag *diag);
void pp_rig_info_free(pp_rig_info *info);

/* 1 for joints some mesh vertex is weighted to (or a rigid mesh hangs on); NULL when the
 * character has no mesh (then every joint may be a foot) or out of memory. Caller frees. */
uint8_t *pp_rig_deform_mask(const pp_imported *imp);

/* Turns the imported character by yaw radians about +Y (model space): see above. */
void pp_rig_turn(pp_imported *imp, float yaw);

#ifdef __cplusplus
}
#endif
#endif
