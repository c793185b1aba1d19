/* pp_motion.h: is the character's output motion continuous? Pops and spins measured.
 *
 * A pop is a position that jumps between two frames (a stage switch that lands the root
 * 20 cm higher, a lying body turned round on the floor): it shows as a speed and, above
 * all, an acceleration far beyond anything the animation itself contains. This module
 * measures both on the output (world joint positions and the root, finite differences at
 * the replay's fixed dt) and compares them with the clips' own:
 *
 *   reference  pp_motion_reference_of_pack: every clip of the pack sampled at dt over its
 *              duration (looping clips across their seam), model-space joint positions
 *              (clips are in place), the largest joint speed |dx/dt| and acceleration
 *              |d2x/dt2| over all clips, joints and frames, and which clip has it; the
 *              largest angular speed of the body joint (the pelvis: the first joint that
 *              is not a ground-level root).
 *   check      pp_motion_check_add per output frame: the largest joint (and root) speed
 *              and acceleration of that frame, kept as the worst of
 *                - animated frames (every state whose logic is not ragdoll),
 *                - ragdoll frames (physics: impacts are real decelerations; reported, and
 *                  a caller may hold them to another bound),
 *                - each state change: the frames from the switch to PP_MOTION_WINDOW
 *                  frames after it (an acceleration needs three positions, so a pop at the
 *                  switch shows in the two frames after it).
 *   The first two frames of a run and frames after a gap (dt changes) measure nothing.
 *   The root is not measured across a change out of a ragdoll state: a ragdoll has no
 *   root (it stays where the body went limp); getting up places the character where
 *   the body lies, and the joints, re-expressed in that placement, must not move.
 *
 * Units: m/s and m/s^2, world space. Figures compare at the same dt as the reference
 * (the same finite differences see the same interpolation kinks).
 *
 * Ownership: a pp_motion_check allocates two position buffers at init (tool-side, like
 * pp_metrics; nothing per frame) and borrows the character def, which must outlive it.
 *
 * Usage
 *   pp_motion_reference ref;
 *   pp_motion_reference_of_pack(pack, dt, NULL, &ref, &diag);
 *   pp_motion_check mc;
 *   pp_motion_check_init(&mc, def, NULL);
 *   for each frame: pp_motion_check_add(&mc, &frame, dt);
 *   pp_motion_summary s;  pp_motion_check_finish(&mc, &s);
 *   if (s.animated.accel.value > 2 * ref.joint_accel) ... a pop
 *   pp_motion_check_free(&mc);
 */
#ifndef PP_MOTION_H
#define PP_MOTION_H

#include "pp_character.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_MOTION_WINDOW 3u          /* frames after a state change that belong to it */
#define PP_MOTION_MAX_CHANGES 64u    /* state changes kept one by one (more are counted) */
#define PP_MOTION_ROOT UINT32_MAX    /* pp_motion_peak.joint of the root */

typedef struct pp_motion_reference {
    float joint_speed, joint_accel;            /* largest over all clips, m/s and m/s^2 */
    float body_turn;                           /* the body joint's angular speed, rad/s */
    int32_t speed_clip, accel_clip, turn_clip; /* pack clip index that has it, -1 none */
    uint32_t speed_joint, accel_joint;
    uint32_t body_joint;                       /* the first joint that is not a ground-level root */
} pp_motion_reference;

/* PP_ERR_INVALID_ARGUMENT for dt outside (1e-5, 0.5]; PP_ERR_OUT_OF_MEMORY. */
pp_result pp_motion_reference_of_pack(const pp_pack *pack, float dt, const pp_allocator *allocator_or_null,
                                      pp_motion_reference *out, pp_diag *diag);

/* One worst value: where and when. */
typedef struct pp_motion_peak {
    float value;          /* 0 when nothing was measured */
    double time;          /* the frame's time */
    uint32_t state;       /* the frame's state */
    uint32_t joint;       /* joint index or PP_MOTION_ROOT */
} pp_motion_peak;

typedef struct pp_motion_peaks {
    pp_motion_peak speed, accel;              /* the joints: speed in the character's frame
                                                 (model space, like the clips'), acceleration
                                                 in the world */
    pp_motion_peak root_speed, root_accel;    /* the root: the character's placement and a
                                                 ground-level skeleton root joint */
    pp_motion_peak body_turn;                 /* the body joint's angular speed in the
                                                 character's frame, rad/s: a body that
                                                 spins round while the root stands */
    uint64_t frames;                          /* frames measured */
} pp_motion_peaks;

typedef struct pp_motion_change {
    uint32_t from, to;        /* states */
    double time;              /* of the switch */
    pp_motion_peaks peaks;    /* over the switch's window */
} pp_motion_change;

typedef struct pp_motion_summary {
    pp_motion_peaks animated, ragdoll;
    uint32_t change_count;    /* all state changes; the first PP_MOTION_MAX_CHANGES kept */
    pp_motion_change changes[PP_MOTION_MAX_CHANGES];
} pp_motion_summary;

typedef struct pp_motion_check {
    pp_allocator allocator_;
    const pp_character_def *def;
    uint32_t joint_count;
    pp_vec3 *p1, *p2;          /* joints of the previous two frames, then the root */
    pp_vec3 *m1;               /* joints of the previous frame in the character's frame */
    bool *placement;
    uint32_t body_joint;
    pp_vec3 body_axes[3];      /* the body joint's axes last frame, character's frame */           /* per joint: a ground-level skeleton root, measured as the root */
    uint32_t have, have_root;  /* frames of history in p1, p2 (0..2): joints, root */
    float last_dt;
    uint32_t last_state;
    uint32_t window_left;      /* frames of the current change's window still to come */
    pp_motion_summary summary;
} pp_motion_check;

/* PP_ERR_OUT_OF_MEMORY (m left freeable). */
pp_result pp_motion_check_init(pp_motion_check *m, const pp_character_def *def, const pp_allocator *allocator_or_null);
/* One output frame, dt after the previous one. PP_ERR_INVALID_ARGUMENT for dt <= 0 or a
 * frame of another joint count. */
pp_result pp_motion_check_add(pp_motion_check *m, const pp_character_frame *frame, float dt);
void pp_motion_check_finish(const pp_motion_check *m, pp_motion_summary *out);
void pp_motion_check_free(pp_motion_check *m);

#ifdef __cplusplus
}
#endif
#endif /* PP_MOTION_H */
