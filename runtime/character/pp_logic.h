/* pp_logic.h: the interface a state's logic implements (layout.md: "one logic, one
 * file"; the paper defines each state by "its internal logic, root position,
 * configuration of the character animation and the IK state").
 *
 * A logic is a table of three functions over its own state (a caller-owned block of
 * state_size bytes), its immutable params and one pp_logic_frame: the character's pose,
 * placement and world for this step. enter runs once when the state starts, update every
 * frame (after the animation wrote frame->local), exit when the machine leaves the state.
 * A logic never allocates; it reads and writes only what the frame points to (and the
 * world's objects it manipulates).
 *
 * Every logic is one file behind it: the character's own (logic_locomotion.h, logic_clip.h,
 * logic_jump.h, logic_ragdoll.h, logic_get_up.h: they produce the state's animated pose
 * and reach the character's bindings through frame->character) and the world's
 * (logic_pick_up.h, logic_carry.h: IK over the pose in frame->local, objects of the world).
 * pp_character.c only orchestrates: stick, context, state machine step, exit of the old
 * logic and enter of the new one, the logic's update, the transition blend,
 * local-to-model, foot IK.
 *
 * Ownership: the frame's arrays and world are borrowed for the call. Threading: one
 * character's logic on one thread.
 */
#ifndef PP_LOGIC_H
#define PP_LOGIC_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_skeleton.h"
#include "pp_world.h"

#ifdef __cplusplus
extern "C" {
#endif

struct pp_character;

typedef struct pp_logic_frame {
    struct pp_character *character; /* the character whose state runs (NULL outside one) */
    uint32_t state;            /* its pp_sm_def state index */
    uint32_t from_state;       /* enter: the state it comes from (UINT32_MAX: none) */
    float start_blend;         /* out: > 0 asks the character for a transition blend of this
                                  many seconds from the last output pose (a logic that
                                  switches clips inside its state); 0 on entry */
    const pp_skeleton *skeleton;
    pp_transform *local;       /* [joint_count] in: this frame's animated pose; out: the logic's */
    pp_mat4 *model;            /* [joint_count] out: world-space matrices of the output pose */
    pp_vec3 root;              /* in/out: the character's root on the ground */
    float yaw;                 /* in/out: radians about +Y, 0 faces +Z */
    float scale;               /* the character's uniform scale against its pack (1 = its size) */
    pp_world *world;           /* may be NULL (logics that need it fail with INVALID_ARGUMENT) */
    uint32_t world_slot;       /* this character's slot in world */
    float dt;                  /* s, > 0 (0 for enter) */
} pp_logic_frame;

typedef struct pp_logic {
    const char *name;
    size_t state_size;         /* bytes of the state block the caller provides (align 16) */
    pp_result (*enter)(void *state, const void *params, pp_logic_frame *frame);
    pp_result (*update)(void *state, const void *params, pp_logic_frame *frame);
    void (*exit)(void *state, const void *params, pp_logic_frame *frame);
} pp_logic;

/* An arm: upper arm -> forearm -> hand (each the parent of the next). */
typedef struct pp_arm { int32_t upper, fore, hand; } pp_arm;
/* A leg: thigh -> shin -> foot. */
typedef struct pp_leg { int32_t thigh, shin, foot; } pp_leg;

/* Structural helpers shared by the logics (load time, not per frame):
 * the arm whose hand is a joint named "*hand*" (any case) with two ancestors, on the
 * character's left (left = true: rest x > 0, the +X side of a character facing +Z) or
 * right; the leg of a foot joint (its parent and grandparent). PP_ERR_NOT_FOUND when
 * there is none. */
pp_result pp_logic_find_arm(const pp_skeleton *skeleton, bool left, pp_arm *out);
pp_result pp_logic_leg_of(const pp_skeleton *skeleton, int32_t foot, pp_leg *out);

/* Root transform of a placement (T(root) * R_y(yaw) * S(scale), scale <= 0 read as 1) and
 * the world-space matrices of frame->local under it (pp_local_to_model, frame->scale: the
 * same placement as the character's output pose, so IK targets in world metres hold for a
 * character played at another size than its pack). */
pp_mat4 pp_logic_root_matrix(pp_vec3 root, float yaw, float scale);
pp_result pp_logic_pose_to_world(pp_logic_frame *frame);
/* World rotation of joint j in frame->local under the placement (uniform scale). */
pp_quat pp_logic_world_rotation(const pp_logic_frame *frame, int32_t joint);
/* Two-bone IK (pp_ik.h) on the chain a -> b -> c of frame->local, whose world matrices
 * frame->model holds: c onto target, the middle joint bent towards pole, within 0.999 of
 * the chain's length; keep_end: c keeps the world rotation end_rot. Writes the three local
 * rotations (frame->model is stale afterwards: pp_logic_pose_to_world). */
pp_result pp_logic_two_bone(pp_logic_frame *frame, int32_t a, int32_t b, int32_t c, pp_vec3 target, pp_vec3 pole,
                            bool keep_end, pp_quat end_rot);

#ifdef __cplusplus
}
#endif
#endif /* PP_LOGIC_H */
