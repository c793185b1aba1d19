/* pp_character_internal.h: the character's data and instance structs, shared by
 * pp_character.c (binding, orchestration: stick, context, state machine, transitions,
 * local-to-model, foot IK, measures) and the character's own state logics
 * (logic_locomotion.c, logic_clip.c, logic_jump.c, logic_ragdoll.c, logic_get_up.c),
 * which reach it through pp_logic_frame.character. Not a public header: nothing outside
 * runtime/character includes it.
 *
 * Each logic owns its block of the instance (pp_character.logic_*: what it keeps between
 * frames, reset by its enter) and writes its outputs to the character: the pose of its
 * state (pose), the placement (frame->root / frame->yaw) and the signals the machine
 * reads on the next frame (clip_finished, fault, jump_landed, settled, face_up,
 * face_down). A logic that switches clips inside its state asks for a transition blend
 * with frame->start_blend (the character starts it after the update, from the last
 * output pose).
 *
 * The world's logics (pick_up, carry: logic_pick_up.h, logic_carry.h) are overlays: a
 * pick_up state plays its pose like a clip state (logic_clip.c) and a carry state walks
 * like a locomotion state (logic_locomotion.c, the same bindings); the overlay then runs
 * on the output pose, after the transition blend (IK on it, the object following the
 * hand), so a transition never offsets the IK'd hand.
 */
#ifndef PP_CHARACTER_INTERNAL_H
#define PP_CHARACTER_INTERNAL_H

#include "pp_character.h"
#include "pp_input.h"
#include "pp_logic.h"
#include "logic_carry.h"
#include "logic_pick_up.h"
#include "logic_roll.h"

#ifdef PP_HAVE_PHYSICS
#include "pp_ragdoll.h"
#endif

#define FOOT_CHAIN_MAX 32u   /* joints from a foot up to its root */
#define MAX_BS_POINTS PP_BLENDSPACE_MAX_POINTS

typedef struct loco_bind {
    uint32_t bs_index;
    const pp_blendspace *bs;
    const pp_lookup_table *table;
    const pp_lookup_border *border;      /* NULL: everything counts as inside */
    int32_t speed_axis, height_axis;     /* table axes, -1 = none */
    uint8_t inputs[PP_INPUT_MAX_AXES];   /* pp_input of each axis (pack META, or today's rule) */
    float linear_u_max;                  /* baseline: fastest probe speed */
    float clip_speed_max;                /* thresholds: fastest clip's own speed */
    pp_blendspace thresholds;            /* clips at their own measured speed */
    float thr_points[MAX_BS_POINTS * PP_BLENDSPACE_MAX_DIM];
    const pp_clip *clips[MAX_BS_POINTS];
    pp_sync_markers markers[MAX_BS_POINTS]; /* each clip's, for PP_SYNC_CONTACTS */
    float turn_rate, facing_min_speed;
    float stride_match;                  /* 0 off, else the play-rate bound r >= 1 */
    bool foot_ik;                        /* lock planted feet with two-bone IK */
} loco_bind;

typedef struct state_bind {
    pp_sm_logic logic;
    int32_t loco;                        /* index into def->locos */
    const pp_clip *clip, *clip2;         /* clip / jump (mid, landing) / get_up (up, down) / pick_up (pose) */
    pp_pick_up_params pick;              /* pick_up: the sm params and the skeleton's arms, legs, spine */
    pp_carry_params carry;               /* carry */
    pp_roll_params roll;                 /* roll: the arms */
} state_bind;

struct pp_character_def {
    pp_allocator allocator;
    const pp_pack *pack;
    const pp_sm_def *sm;
    const pp_skeleton *skeleton;
    uint32_t state_count;
    state_bind states[PP_SM_MAX_STATES];
    uint32_t loco_count;
    loco_bind locos[PP_SM_MAX_STATES];
    uint32_t table_count, border_count;
    pp_lookup_table tables[PP_LOOKUP_MAX_TABLES];
    pp_lookup_border borders[PP_LOOKUP_MAX_TABLES];
    float standing_height;
    uint32_t foot_count;
    uint32_t feet[PP_CHARACTER_MAX_FEET];
    /* each foot's chain, root first (stride matching blends only these joints) */
    uint16_t foot_chain[PP_CHARACTER_MAX_FEET][FOOT_CHAIN_MAX];
    uint32_t foot_chain_len[PP_CHARACTER_MAX_FEET];
    /* foot IK: the leg's hip (thigh) and knee (shin) joints, bones of non-zero length.
     * Usually the foot's grandparent and parent; for rigs whose feet are IK targets
     * parented elsewhere (Quaternius: Foot.L under Root, UpperLeg.L > LowerLeg.L under
     * the body) the leg is the thigh > shin pair whose knee stands over the foot in the
     * rest pose, foot_detached set: the IK bends that leg and moves the foot itself. */
    bool leg_ok[PP_CHARACTER_MAX_FEET];
    bool foot_detached[PP_CHARACTER_MAX_FEET];
    uint16_t leg_hip[PP_CHARACTER_MAX_FEET], leg_knee[PP_CHARACTER_MAX_FEET];
    float leg_length[PP_CHARACTER_MAX_FEET];
    pp_aabb local_bounds;                /* around the root, rest pose, symmetric in x/z */
    int32_t ragdoll_state;               /* first ragdoll state (its params configure the physics), -1 */
    char warning[512];
#ifdef PP_HAVE_PHYSICS
    pp_ragdoll_def *ragdoll;             /* owned; NULL when the machine has no ragdoll state */
#endif
};

/* locomotion's block (logic_locomotion.c) */
typedef struct pp_locomotion_logic_state {
    float phase;
    pp_input_state input_state;  /* stick_heading_rate's last direction of travel */
    float p_smoothed[PP_BLENDSPACE_MAX_DIM];
    bool has_p;
} pp_locomotion_logic_state;

/* clip's and get_up's (logic_clip.c, logic_get_up.c) */
typedef struct pp_clip_logic_state {
    float clip_time;
} pp_clip_logic_state;

/* jump's (logic_jump.c) */
typedef struct pp_jump_logic_state {
    float clip_time;
    int stage;
    pp_jump jump;
    pp_jump_desc desc;
    pp_vec3 takeoff_root;
    float air_time, takeoff_y;
    float ratio;                 /* mid_jump's ratio: monotonic, rate-limited */
    float stage_blend_pending;   /* > 0: switched clips; blend from the next frame */
} pp_jump_logic_state;

/* ragdoll's (logic_ragdoll.c) */
typedef struct pp_ragdoll_logic_state {
    float released_time;
    bool grabbed;
} pp_ragdoll_logic_state;

struct pp_character {
    const pp_character_def *def;
    pp_allocator allocator;
    pp_mapping mapping;
    pp_stick stick;
    pp_stick_output so;
    pp_sm_instance sm;
    pp_vec3 root;
    float yaw;
    /* this frame's locomotion layers (none in the other logics): the feet's contacts */
    pp_sync_clip layers[PP_SYNC_MAX_LAYERS];
    uint32_t layer_count;
    pp_sync_mode layers_sync;    /* how this frame's layers are put in step (their table's) */
    float ratios[PP_SYNC_MAX_LAYERS]; /* this frame's layers' clip ratios at phase */
    pp_sync_markers markers[PP_SYNC_MAX_LAYERS]; /* this frame's layers' markers */
    float p_smoothing;
    pp_character_profile *profile;   /* this update's, or NULL */
    /* the logics' blocks */
    pp_locomotion_logic_state logic_locomotion;
    pp_clip_logic_state logic_clip;
    pp_jump_logic_state logic_jump;
    pp_ragdoll_logic_state logic_ragdoll;
    pp_clip_logic_state logic_get_up;
    pp_pick_up_state logic_pick_up;      /* the world's logics, over the output pose */
    pp_carry_state logic_carry;
    pp_roll_state logic_roll;
    /* after a pick_up moved the root off the stick, the stick-following logics' root
     * returns onto the stick over ROOT_RETURN_TIME (the offset decays like a transition) */
    bool overlay_ok;                     /* the world's logic of this state entered */
    bool root_return_pending, root_return_active;
    pp_vec3 root_return_offset;
    float root_return_t;
    /* the logics' signals to the machine (context variables of the next frame) */
    pp_jump_fault fault;
    bool jump_landed;
    bool settled, face_up, face_down;
    bool ragdoll_failed;
    bool clip_finished;
#ifdef PP_HAVE_PHYSICS
    pp_ragdoll *ragdoll;
#endif
    /* entry velocities (ragdoll, inertialization): at the start of an update `local` and
     * last_root are the previous frame's output, prev_local and prev_root the one before */
    pp_transform prev_root, last_root;
    bool has_prev_pose, has_last;
    pp_transform *prev_local;
    /* inertialization (pp_sm_blend): per joint, fade_from holds the rotation offset
     * (quaternion), translation and scale offsets once inert_ready; fade_prev the source
     * pose of the frame before the switch; fade_v the offsets' initial speeds (rotation,
     * translation) */
    pp_transform *fade_prev;
    float *fade_v;
    bool inert_ready;
    float fade_dt;
    float blend_t, blend_T;      /* elapsed / length of the running transition blend */
    bool fading;
    uint32_t joint_count;
    pp_transform *pose, *local, *fade_from, *aux;
    pp_mat4 *world;
    /* foot IK: lock position while planted, offset decaying after release */
    bool foot_locked[PP_CHARACTER_MAX_FEET];
    pp_vec3 foot_lock[PP_CHARACTER_MAX_FEET], foot_release_offset[PP_CHARACTER_MAX_FEET];
    float foot_release_t[PP_CHARACTER_MAX_FEET], foot_release_v[PP_CHARACTER_MAX_FEET];
    bool foot_released_early[PP_CHARACTER_MAX_FEET];     /* let go at toe-off, label still on */
    bool foot_had_prev;                                  /* prev_foot_* hold last frame's feet */
    pp_vec3 prev_foot_final[PP_CHARACTER_MAX_FEET], prev_foot_anim[PP_CHARACTER_MAX_FEET];
    pp_vec3 prev_foot_model[PP_CHARACTER_MAX_FEET];
    bool prev_foot_contact[PP_CHARACTER_MAX_FEET];
    bool has_prev_feet;
    pp_character_frame frame;
    pp_world *world_ref;         /* borrowed, may be NULL (pp_character_desc.world) */
    uint32_t world_slot;
    float scale;                 /* pp_character_desc.scale (1 = the pack's size) */
    float standing_height;       /* the def's, times scale */
};

/* Shared helpers (pp_character.c). */
float pp_character_wrap_angle(float a);
float pp_character_smoothstep01(float x);
void pp_character_sample_clip(const pp_clip *clip, float ratio, pp_transform *out, uint32_t n);
/* out = a blended into b by wb (out may be b) */
void pp_character_blend2(const pp_character *ch, const pp_transform *a, const pp_transform *b, float wb,
                         pp_transform *out);
pp_transform pp_character_root_transform(const pp_character *ch);
double pp_character_now(const pp_character_profile *p);
/* Weighted contact vote of foot joint j at the layers' ratios, 0 without labels; in
 * contact above pp_sync_contact_threshold (the frame's contacts and stride matching). */
float pp_character_contact_vote(const pp_sync_clip *layers, uint32_t nl, const float *ratios, uint32_t j);

#endif /* PP_CHARACTER_INTERNAL_H */
