/* pp_character.h: the runtime character that ties the pipeline together (paper 3.1-3.3, 4):
 * phone sample -> MotionStick -> context -> state machine -> the active state's logic ->
 * pose, root transform and measures.
 *
 * Data vs instance
 *   pp_character_def binds a loaded pack and a loaded pp_sm_def. Binding resolves, once,
 *   every name the machine's states use (blend spaces, clips) against the pack and finds
 *   each locomotion blend space's lookup table and border (pack sections LOOK / BORD):
 *     "state 'jump': clip 'mid_jump' not found in pack; clips are idle, walk, run"
 *   (PP_ERR_NOT_FOUND). The def is immutable: share it between characters and threads.
 *   It borrows the pack and the sm def: both must outlive it (and every instance). With
 *   physics it also owns the pp_ragdoll_def built from the skeleton when the machine has a
 *   ragdoll state (its first ragdoll state's params configure every instance's ragdoll).
 *   pp_character is one character: the stick, the sm instance, the logic state, phase,
 *   root transform, facing and its pose buffers, all allocated at create (one
 *   allocation, plus the ODE world of its ragdoll); pp_character_update never allocates
 *   (ODE may grow its step arena in the first ragdoll steps). It borrows its def.
 *   Threading: different characters may update on different threads; one character is
 *   single-threaded.
 *
 * Per frame (pp_character_update, fixed dt recommended; nothing depends on the frame rate
 * except the stick filter's sampling)
 *   1. stick: pp_stick_update with the character's bounds and anchor. The anchor is the
 *      point above the root at the blend space's standing height (upper end of its
 *      LINEAR height axis; the pelvis rest height when there is none), so holding the
 *      phone still keeps the character standing, lowering it crouches.
 *   2. context: stick_speed (ground speed of the target), stick_height (target height),
 *      vertical_velocity, held, touch, ground_distance = max(0, height - standing
 *      height), plus the logic's outputs of the previous frame (clip_finished, jump_*,
 *      ragdoll_*, facing_*), plus the world's (object_*, holding, box_contact; see
 *      pp_character_desc.world; "nothing near" without a world).
 *   3. pp_sm_update; on a change the new state's logic starts. With a crossfade time the
 *      switch is blended as the machine's `blend` says (pp_sm_blend): inertialize (the
 *      default): the new state's pose plays at once and, per joint, the offset from the
 *      last output pose (rotation, translation, scale) decays to zero over the crossfade
 *      time with Bollo's quintic, starting with the speed the old motion had (the last
 *      two output poses), so nothing freezes; crossfade: the last output pose is frozen
 *      and blended into the new state's pose (smoothstep). The old logic does not keep
 *      running. Logics that switch clips inside a state (the jump's take-off and
 *      landing) blend the same way over the jump's stage_blend.
 *   4. logic:
 *      locomotion  u = each axis's declared input (pp_input.h, the pack's META inputs.N:
 *                  stick_speed, stick_forward, stick_lateral, stick_height, ...; packs
 *                  without it: (stick ground speed, stick height)) -> pp_lookup_border_project ->
 *                  u', speed factor (|v| / |v'| over the velocity components of a
 *                  directional space) -> pp_lookup_query -> p -> pp_blendspace_weights ->
 *                  pp_sync_advance (dt * factor) [-> stride matching: with stride_match
 *                  r >= 1 the phase step is warped within [1/r, r] so the planted foot
 *                  travels the root's distance; two extra blends] -> pp_sync_blend_run.
 *                  The root follows
 *                  the target on the ground; the facing turns towards the direction of
 *                  motion at turn_rate when faster than facing_min_speed, else is kept.
 *                  desc.mapping selects the two baselines replayed for the metrics:
 *                  PP_MAPPING_LINEAR (p_speed = u / u_max) and PP_MAPPING_THRESHOLDS
 *                  (clips placed at their own measured speed pp_clip.speed).
 *      jump        anticipation squat (landing clip) for `anticipation` s, then take-off:
 *                  pp_jump_begin, pp_jump_update each frame; mid_jump's ratio follows the
 *                  height between take-off and the fitted apex (only forward, and through
 *                  the whole clip in no less than 0.3 s: the apex fitted from the first air
 *                  frames is noisy); take-off and landing blend over stage_blend; the root returns to the
 *                  stick over return_time; landed -> landing crouch for landing_time ->
 *                  jump_landed. A fault clears jump_valid (the machine goes ragdoll).
 *      clip        plays the clip (loop or once -> clip_finished).
 *      ragdoll     with pp_runtime_physics (PP_HAVE_PHYSICS, runtime/physics/pp_ragdoll.h,
 *                  ODE): entered from the last output pose with its velocities (finite
 *                  difference to the previous frame, pose and placement); while held it
 *                  hangs from the stick at the grabbed point (pp_ragdoll_grab at the
 *                  stick's grab point, target = the held point); released it falls;
 *                  ragdoll_settled / facing_up / facing_down come from the simulation.
 *                  Without physics (or if the simulation diverges): holds the last pose,
 *                  settles settle_time after release, facing up.
 *      pick_up     (the world) the state's pose clip plays (a crouch); on the output pose,
 *                  after the transition blend: the character turns to the nearest free
 *                  object and steps to it, bends and drops as little as the reach needs,
 *                  arm IK brings the hand onto the grab point, and the object is attached
 *                  to the hand (holding) - logic_pick_up.h. The root's step off the
 *                  stick decays over 1 s in the next stick-following state.
 *      carry       walks like locomotion (its params), the held object following the hand
 *                  that grasped it; leaving the state releases it: thrown with the hand's
 *                  velocity when faster than throw_speed, else put down on what is under
 *                  it (floor, box, another snowball: stacking) - logic_carry.h.
 *      roll        walks like locomotion (its params; crouched when the stick is low)
 *                  pushing the snowball in front: it keeps its place relative to the
 *                  character, rolled there without slipping and growing (pp_world_roll),
 *                  both hands on its surface by IK - logic_roll.h.
 *      get_up      the character is placed where the ragdoll lies (pp_ragdoll_ground_frame:
 *                  pelvis on the ground, facing pelvis -> head), the ragdoll pose is
 *                  re-expressed in that placement, and face_up_clip (face_down_clip when
 *                  it lies on its front) plays once, blending in from that pose over
 *                  blend_in; clip_finished at its end.
 *   5. local-to-model with the root transform: world-space joint matrices.
 *   6. foot IK (locomotion foot_ik): a foot that touches down is locked where it landed
 *      (its height follows the animation) and held there by two-bone IK (pp_ik.h) on
 *      foot-knee-hip, keeping the foot's animated orientation; it is let go at toe-off
 *      (heel 3% of the leg above the lock) or when the label ends, and the offset decays
 *      like an inertialized transition over 0.15 s. Out of reach (0.995 of the leg) the
 *      lock slides. Legs whose foot is not the child of a knee (IK-rig feet parented to
 *      the root, as in RobotExpressive) are left alone. frame.foot_world is the
 *      animation's foot (the metrics compare mappings on it), frame.foot_world_final and
 *      frame.world the output.
 *
 * Errors: bad input samples (NaN, time going back) are rejected by the stick: the update
 *   returns PP_ERR_CORRUPT with the stick's message and the character keeps its state.
 *
 * Usage
 *   pp_character_def *def; pp_character *ch; pp_diag d = {0};
 *   pp_character_def_create(pack, sm, NULL, &def, &d);
 *   pp_character_create(def, NULL, &ch, &d);
 *   for each step: pp_character_update(ch, &sample, dt, &frame, NULL, &d);
 *   pp_character_destroy(ch); pp_character_def_destroy(def);
 */
#ifndef PP_CHARACTER_H
#define PP_CHARACTER_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_pack.h"
#include "pp_sm.h"
#include "pp_stick.h"
#include "pp_jump.h"
#include "pp_lookup.h"
#include "pp_pose.h"
#include "pp_world.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_CHARACTER_MAX_FEET PP_MAX_FEET

typedef enum pp_mapping {
    PP_MAPPING_LOOKUP = 0,      /* ours: IDW lookup + border projection (paper 3.3) */
    PP_MAPPING_LINEAR = 1,      /* baseline: p_speed = u / u_max (the paper's naive map) */
    PP_MAPPING_THRESHOLDS = 2,  /* engines: each clip at its own measured speed */
    PP_MAPPING_COUNT_
} pp_mapping;

const char *pp_mapping_name(pp_mapping m);   /* "lookup", "baseline", "thresholds" */

typedef struct pp_character_def pp_character_def;
typedef struct pp_character pp_character;

typedef struct pp_character_def_desc {
    pp_allocator allocator;    /* zero = libc */
    const char *pack_name;     /* for messages; NULL = "pack" */
    /* Binding errors (a clip or blend space the pack lacks, a blend space without lookup
     * table), positioned in the machine's file like the loader's errors. NULL: the first
     * fails the create. Set: each is reported here, binding goes on through every state,
     * and the create then fails with the first (diag holds it): a checker lists them all. */
    void (*on_bind_error)(void *user, const pp_diag *error);
    void *user;
} pp_character_def_desc;

pp_result pp_character_def_create(const pp_pack *pack, const pp_sm_def *sm,
                                  const pp_character_def_desc *desc_or_null,
                                  pp_character_def **out_def, pp_diag *diag);
void pp_character_def_destroy(pp_character_def *def);
const pp_skeleton *pp_character_def_skeleton(const pp_character_def *def);
const pp_sm_def *pp_character_def_sm(const pp_character_def *def);
/* Standing height of the anchor above the root (see the top). */
float pp_character_def_standing_height(const pp_character_def *def);
/* "" or a note on something the def does without, e.g. no physics ragdoll for a skeleton
 * the ragdoll heuristics reject (the ragdoll state then holds the last pose). */
const char *pp_character_def_warning(const pp_character_def *def);
uint32_t pp_character_def_foot_count(const pp_character_def *def);
uint32_t pp_character_def_foot_joint(const pp_character_def *def, uint32_t foot);

typedef struct pp_character_desc {
    pp_allocator allocator;    /* zero = libc */
    pp_stick_desc stick;       /* zero = defaults (floor y = 0, no boxes) */
    pp_vec3 position;          /* initial root position (y is put on the floor) */
    float yaw;                 /* initial facing, radians about +Y (0 faces +Z) */
    pp_mapping mapping;        /* locomotion's u -> p map (PP_MAPPING_LOOKUP) */
    float p_smoothing;         /* s, time constant of a low-pass on p (0 = none), 0..10 */
    /* The world (runtime/world/pp_world.h), borrowed, optional: NULL = none (nothing near,
     * as before worlds existed). Each update reads it for the machine's world variables
     * (object_distance, object_bearing, object_height, object_size, object_kind, holding,
     * box_contact; pp_world_character_context at the root, facing and bounds of the
     * previous frame); world_slot is this character's slot in it (holding). It must
     * outlive the character or be replaced with pp_character_set_world. The stick's floor
     * and boxes stay desc.stick's: pp_world_fill_stick_desc copies the world's. The
     * character writes to it in the world's states: pick_up attaches the object it grasps
     * (pp_world_attach), carry moves it with the hand and releases it on exit
     * (pp_world_put_down or pp_world_throw); in locomotion on the floor its body (a circle of
     * a quarter of the leg's length around the root) pushes the free objects it walks into
     * (pp_world_push_out: a snowball rolls, a prop slides); the host steps it (pp_world_step). */
    pp_world *world;
    uint32_t world_slot;       /* < PP_WORLD_MAX_CHARACTERS */
    /* Uniform scale of the character against its pack (0 = 1; else in [PP_CHARACTER_MIN_SCALE,
     * PP_CHARACTER_MAX_SCALE]): a snowman of any size plays the reference snowman's pack
     * (runtime/world/pp_snowman.h). The root transform carries it, so the pose, the feet and
     * the delivered speed are in world metres; the standing height and the bounds scale
     * with it; the lookup, the baselines and stride matching read speeds and heights
     * divided by it (its speeds come from its leg length: measured against packs baked at
     * each size in tests/runtime/world/snowman_sweep_test.sh). The physics ragdoll is
     * built for the pack's size: at another scale the ragdoll state uses the fallback
     * (hold the pose, settle after settle_time). */
    float scale;
} pp_character_desc;
#define PP_CHARACTER_MIN_SCALE 0.05f
#define PP_CHARACTER_MAX_SCALE 20.0f

pp_result pp_character_create(const pp_character_def *def, const pp_character_desc *desc_or_null,
                              pp_character **out_character, pp_diag *diag);
void pp_character_destroy(pp_character *character);

/* What one update produced. Pointers are into the character and valid until its next
 * update. */
typedef struct pp_character_frame {
    double time;
    uint32_t state;            /* pp_sm_def state index */
    const char *state_name;
    bool state_changed;
    float fade;                /* 1 when no crossfade runs */
    bool held;
    /* locomotion (zero otherwise) */
    float u[2];                /* requested (speed m/s, height m) */
    float u_projected[2];      /* u' on or inside the border */
    float p[PP_BLENDSPACE_MAX_DIM];
    uint32_t p_dim;
    float speed_factor;
    bool inside;
    float requested_speed;     /* m/s (ground speed of the stick target) */
    float delivered_speed;     /* m/s: the ground speed under the lowest contact foot
                                  (the stance foot, as the probes measure it), signed
                                  along the requested direction: a character that walks
                                  backwards delivers a negative speed */
    pp_vec3 delivered_velocity;/* m/s, world, horizontal: the ground velocity under the stance
                                  foot (pp_stance.h), whose component along the request is
                                  delivered_speed; its direction against the stick's gives
                                  the heading error of a directional blend space */
    bool has_delivered_speed;  /* false: no stance foot on this and the last frame */
    /* root */
    pp_vec3 root_position;
    float yaw;
    pp_quat root_rotation;
    /* feet (contacts carried from the blended clips by phase; none outside locomotion) */
    uint32_t foot_count;
    pp_vec3 foot_world[PP_CHARACTER_MAX_FEET];        /* the animation's (before foot IK) */
    pp_vec3 foot_world_final[PP_CHARACTER_MAX_FEET];  /* the output pose's (after foot IK) */
    bool foot_contact[PP_CHARACTER_MAX_FEET];
    int32_t stance_foot;       /* the lowest foot in contact (index into foot_*), -1 none */
    /* jump */
    pp_jump_fault jump_fault;
    /* pose */
    uint32_t joint_count;
    const pp_mat4 *world;      /* [joint_count] world-space joint matrices */
    const pp_transform *local; /* [joint_count] */
} pp_character_frame;

/* Per-stage time, accumulated when a profile is passed (now() is the host's clock in
 * seconds: the runtime itself reads no clock). */
typedef enum pp_character_stage {
    PP_STAGE_STICK = 0, PP_STAGE_SM, PP_STAGE_LOOKUP, PP_STAGE_BLEND, PP_STAGE_LOCAL_TO_MODEL,
    PP_STAGE_PHYSICS,          /* the ragdoll state's logic (ODE steps + pose read-back) */
    PP_STAGE_FOOT_IK,          /* foot locking: two-bone IK and the legs' local-to-model */
    PP_STAGE_COUNT_
} pp_character_stage;
const char *pp_character_stage_name(pp_character_stage s);
typedef struct pp_character_profile {
    double (*now)(void *user);
    void *user;
    double seconds[PP_STAGE_COUNT_];
    uint64_t updates;
} pp_character_profile;

/* One step. dt > 0 and finite. sample->time must increase from call to call. */
pp_result pp_character_update(pp_character *ch, const pp_phone_sample *sample, float dt,
                              pp_character_frame *out_frame, pp_character_profile *profile_or_null,
                              pp_diag *diag);

/* Hot reload: moves the character onto new_def (a def of the same pack, e.g. bound to a
 * reloaded state machine; the old def may be destroyed afterwards). The character keeps
 * its state, time and pose when a state of the same name exists (pp_sm_instance_rebind),
 * else enters the new default. PP_ERR_INVALID_ARGUMENT (nothing changes) when new_def
 * has another skeleton. */
pp_result pp_character_rebind(pp_character *ch, const pp_character_def *new_def, pp_sm_step *out_step_or_null,
                              pp_diag *diag);

const pp_sm_instance *pp_character_sm(const pp_character *ch);
/* Replaces the borrowed world (NULL: none). PP_ERR_INVALID_ARGUMENT for a bad slot. */
pp_result pp_character_set_world(pp_character *ch, pp_world *world_or_null, uint32_t slot);
/* The character's bounds in the world now (what the stick's ray must hit; the host
 * reports them with pp_world_set_character_bounds). */
pp_aabb pp_character_bounds(const pp_character *ch);
const pp_stick_output *pp_character_stick(const pp_character *ch);

/* ---- metrics (definitions: ../shared/design/expectations.md) ----------------------
 * Foot skate: for each foot in contact on two consecutive frames, its horizontal
 * world-space speed; mean and p95 in cm/s; skating ratio = share of those samples faster
 * than 0.5 m/s. Stance skate: the same for the stance foot only (frame.stance_foot, when
 * it is the same foot on both frames). Speed error: |delivered - requested| / requested in % on frames with a
 * contact foot and requested >= 0.1 m/s, in locomotion; delivered is signed along the
 * requested direction, so a backwards walk at the requested pace is a 200% error. The accumulator allocates as it
 * grows (a tool-side object, not per-frame runtime work). */
typedef struct pp_metrics_summary {
    double foot_skate_mean_cm_s, foot_skate_p95_cm_s, skating_ratio;
    /* the same on the stance foot only (the lowest contact foot, the one the probes
     * measure): blends dominated by a standing clip label both feet in contact while the
     * other clips swing one of them, which the all-feet measure counts as skate */
    double stance_skate_mean_cm_s, stance_skate_p95_cm_s, stance_skating_ratio;
    double speed_error_mean_pct, speed_error_p95_pct;
    double speed_error_inside_pct, speed_error_outside_pct;  /* by border side */
    /* foot skate of the output pose (frame.foot_world_final, after foot IK; the same as
     * foot_skate_* when the machine does not lock feet). The figures above measure the
     * animation before IK: they compare the mappings. */
    double final_skate_mean_cm_s, final_skate_p95_cm_s;
    uint64_t skate_samples, speed_samples, speed_samples_outside;
} pp_metrics_summary;

typedef struct pp_metrics {
    pp_allocator allocator_;
    float *skate; size_t skate_count, skate_cap;
    float *speed; size_t speed_count, speed_cap;
    float *stance; size_t stance_count, stance_cap;
    float *final; size_t final_count, final_cap;
    pp_vec3 prev_final[PP_CHARACTER_MAX_FEET];
    int32_t prev_stance;
    pp_vec3 prev_stance_pos;
    double err_in_sum, err_out_sum; uint64_t err_in_n, err_out_n;
    bool has_prev;
    pp_vec3 prev_foot[PP_CHARACTER_MAX_FEET];
    bool prev_contact[PP_CHARACTER_MAX_FEET];
    bool oom;
} pp_metrics;

void pp_metrics_init(pp_metrics *m, const pp_allocator *allocator_or_null);
/* Adds one frame (dt seconds after the previous one). PP_ERR_OUT_OF_MEMORY sticks. */
pp_result pp_metrics_add(pp_metrics *m, const pp_character_frame *frame, float dt);
/* Sorts its samples (p95). */
pp_result pp_metrics_finish(pp_metrics *m, pp_metrics_summary *out);
void pp_metrics_free(pp_metrics *m);

#ifdef __cplusplus
}
#endif
#endif /* PP_CHARACTER_H */
