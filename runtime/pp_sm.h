/* pp_sm.h: the declarative character state machine (paper 3.2, Fig. 5).
 *
 * Purpose
 *   A state machine authored in YAML (schema: schemas/state-machine.schema.json; the
 *   paper's machine: content/puppet/puppet.sm.yaml) is compiled once, at load, into
 *   tables and expression bytecode (pp_expr.h). Per frame an instance only evaluates
 *   precompiled conditions over a float context: no string lookups, no allocation.
 *
 * The text (version 1)
 *   version: 1                      # required
 *   name: puppet                    # optional
 *   initial: locomotion             # optional, default: the first state
 *   default: ragdoll                # required: the state for unexpected input
 *   constants: {flick_speed: 1.2}   # optional: named numbers/bools inlined in conditions
 *   states:                         # required, at least one; names are identifiers
 *     locomotion: {logic: locomotion, params: {blendspace: locomotion}}
 *     ragdoll:    {logic: ragdoll}
 *   transitions:                    # optional
 *     - {from: locomotion, to: ragdoll, when: "held && ground_distance > 0.2",
 *        priority: 10, crossfade: 0}
 *   `from` is a state, a list of states, or `any` (every state but the target).
 *   `priority` (integer, default 0): among the transitions whose condition holds, the
 *   lowest value wins; ties go to the one written first. `crossfade` (seconds, default
 *   0.2; 0 = cut). The top level, each state and each transition also take a
 *   `description` string. Quote conditions that start with a YAML indicator
 *   ('!', '&', '*', '[', '{', '|', '>', ...): "!held" unquoted is a YAML tag (error).
 *
 * Logics and their params (pp_sm_logic; defaults in brackets)
 *   locomotion  blendspace ["locomotion"], turn_rate rad/s [10], facing_min_speed m/s [0.1],
 *               stride_match [0 = off; r in [1, 8]: play rate within [1/r, r] x nominal],
 *               foot_ik [false: lock planted feet with two-bone IK (pp_ik.h)]
 *   clip        clip (required), loop [false], speed [1]
 *   jump        clip ["mid_jump"], anticipation s [0.1], landing_clip ["idle_crouched"],
 *               landing_time s [0.15], return_time s [0.2], max_turn_deg [45],
 *               turn_min_speed [0.3], stop_speed [0.15], stop_time [0.25], hysteresis [0.03],
 *               stage_blend s [0.08] (take-off and landing switch clips: blended like a
 *               transition over this time)
 *   ragdoll     settle_speed m/s [0.1], settle_time s [0.5], hang_from_grab [true]
 *   get_up      face_up_clip ["get_up"], face_down_clip ["get_up"], blend_in s [0.3]
 *   pick_up     clip ["idle_crouched"], loop [true], speed [1] (the pose under the reach),
 *               reach_time s [0.6], turn_time s [0.4], reach_forward m [0.3],
 *               max_bend_deg [85], max_drop m [0.3], grasp_tolerance m [0.01]: turns to
 *               the nearest free object, reaches it with arm IK, grasps (holding true)
 *   carry       the locomotion params (same defaults) and throw_speed m/s [1.5]: walks
 *               with the held object in the hand; leaving the state releases it (thrown
 *               with the hand's velocity above throw_speed, else put down)
 *   roll        the locomotion params (same defaults) and hand_time s [0.3]: walks
 *               pushing the snowball in front, both hands on it by IK; it rolls without
 *               slipping and grows (pp_world_roll)
 *   Clip and blend-space names are resolved against a pack by the logic's owner.
 *
 * Context (what conditions read). Standard variables (pp_sm_var, always present) plus
 * the host's extra variables (desc.extra_vars, slots after PP_SM_VAR_COUNT_). The host
 * writes them into instance.vars before pp_sm_update; time_in_state is written by the
 * machine. Bools are 0/1. A non-finite value is unexpected input: the update moves to
 * the default state (cause PP_SM_CAUSE_UNEXPECTED) instead of guessing. The world
 * variables (object_distance, object_bearing, object_height, object_size, object_kind,
 * holding, box_contact) are written by pp_world_context_write (runtime/world/pp_world.h).
 * Lengths and speeds (stick_speed, stick_height, vertical_velocity, ground_distance,
 * object_distance, object_height, object_size) are in the pack's units: a character
 * played at another scale (pp_character_desc.scale, a snowman's size) has them divided by
 * its scale, so one machine serves every size (the character's lookup does the same).
 *
 * Errors (compiler-grade: "file:line:col: error: ...", codes stable)
 *   PP_ERR_PARSE     YAML syntax, expression syntax
 *   PP_ERR_SCHEMA    unknown key (with its key path and "did you mean"), missing key,
 *                    wrong type, duplicate key/state, value out of range
 *   PP_ERR_VERSION   version is not 1
 *   PP_ERR_NOT_FOUND unknown state (from/to/initial/default), unknown variable
 *   PP_ERR_TYPE      a condition that is not a bool, operand type errors
 *   PP_ERR_LIMIT     more than PP_SM_MAX_STATES states, ..., PP_ERR_IO unreadable file
 *   Warnings go to desc.on_warning (never fail the load): PP_SM_WARN_UNREACHABLE (no
 *   path from the initial or default state), PP_SM_WARN_NEVER_FIRES (condition is
 *   literally false, or hidden behind an unconditional transition that always wins).
 *
 * Ownership and threading
 *   pp_sm_def is immutable after load: share it between characters and threads. It
 *   owns its memory (one allocation from desc.allocator; loading also borrows a scratch
 *   block from it, and libyaml's own parse buffers come from libc) and keeps no pointer
 *   to the text. An instance (plain struct, caller-owned, no allocation) borrows its def: the
 *   def must outlive it, or the instance must be rebound. Instances are not thread-safe
 *   individually; different instances may update in parallel.
 *
 * Requests (Godot style): pp_sm_request / pp_sm_request_default only queue; the next
 *   pp_sm_update consumes the queue in order, and that update evaluates neither
 *   conditions nor the non-finite check. At most one transition fires per update (no
 *   chains within a frame), so a condition that stays true cannot loop.
 *
 * Hot reload: load the new text into a new def; on success pp_sm_instance_rebind each
 *   instance (it keeps its state and time when a state of the same name exists, else
 *   goes to the new default), then destroy the old def. On failure keep the old one.
 *
 * Usage
 *   pp_sm_def *def; pp_diag diag = {0};
 *   if (pp_sm_def_load_file("content/puppet/puppet.sm.yaml", NULL, &def, &diag)) puts(diag.message);
 *   pp_sm_instance sm; pp_sm_instance_init(&sm, def);
 *   sm.vars[PP_SM_VAR_HELD] = 1.0f; sm.vars[PP_SM_VAR_VERTICAL_VELOCITY] = vy; ...
 *   pp_sm_step step; pp_sm_update(&sm, dt, &step);
 *   if (step.changed) start_logic(pp_sm_def_state(def, step.to), step.crossfade);
 */
#ifndef PP_SM_H
#define PP_SM_H

#include "pp_base.h"
#include "pp_expr.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_SM_FORMAT_VERSION 1
#define PP_SM_MAX_STATES 64
#define PP_SM_MAX_TRANSITIONS 256
#define PP_SM_MAX_CONSTANTS 64
#define PP_SM_MAX_VARS 64          /* standard + extra slots */
#define PP_SM_MAX_REQUESTS 4
#define PP_SM_MAX_TEXT (1u << 20)  /* bytes of YAML */

/* Standard context slots. */
typedef enum pp_sm_var {
    PP_SM_VAR_STICK_SPEED = 0,     /* number m/s: ground (horizontal) speed of the stick target */
    PP_SM_VAR_STICK_HEIGHT,        /* number m: stick target height above the ground */
    PP_SM_VAR_VERTICAL_VELOCITY,   /* number m/s: stick target vertical velocity, up positive */
    PP_SM_VAR_HELD,                /* bool: the MotionStick holds the character */
    PP_SM_VAR_TOUCH,               /* bool: the touch screen is pressed */
    PP_SM_VAR_GROUND_DISTANCE,     /* number m: how far the feet would be above the ground
                                      following the target (0 within standing reach) */
    PP_SM_VAR_TIME_IN_STATE,       /* number s: written by pp_sm_update */
    PP_SM_VAR_CLIP_FINISHED,       /* bool: the state's clip played to its end */
    PP_SM_VAR_JUMP_VALID,          /* bool: pp_jump reports no fault */
    PP_SM_VAR_JUMP_LANDED,         /* bool: the jump touched down and its landing crouch ended */
    PP_SM_VAR_RAGDOLL_SETTLED,     /* bool: the ragdoll rests (speed below settle_speed long enough) */
    PP_SM_VAR_FACING_UP,           /* bool: the settled ragdoll lies on its back */
    PP_SM_VAR_FACING_DOWN,         /* bool: the settled ragdoll lies on its front */
    /* the world (runtime/world/pp_world.h, pp_world_character_context); without a world:
       object_distance 1000 (PP_WORLD_FAR), object_kind 0, the others 0 / false */
    PP_SM_VAR_OBJECT_DISTANCE,     /* number m: horizontal, root to the nearest free object's surface */
    PP_SM_VAR_OBJECT_BEARING,      /* number deg (-180, 180]: its direction from the facing, + = left */
    PP_SM_VAR_OBJECT_HEIGHT,       /* number m: its grab point above the floor */
    PP_SM_VAR_OBJECT_SIZE,         /* number m: its radius (a box prop's bounding radius) */
    PP_SM_VAR_OBJECT_KIND,         /* number: 0 none, 1 snowball, 2 prop (pp_object_kind) */
    PP_SM_VAR_HOLDING,             /* bool: the character holds an object */
    PP_SM_VAR_BOX_CONTACT,         /* bool: the character's bounds touch a box (within 2 cm) */
    PP_SM_VAR_COUNT_
} pp_sm_var;

const char *pp_sm_var_name(pp_sm_var var);        /* "stick_speed", ...; NULL out of range */
pp_expr_type pp_sm_var_type(pp_sm_var var);

typedef enum pp_sm_logic {
    PP_SM_LOGIC_LOCOMOTION = 0,
    PP_SM_LOGIC_CLIP,
    PP_SM_LOGIC_JUMP,
    PP_SM_LOGIC_RAGDOLL,
    PP_SM_LOGIC_GET_UP,
    PP_SM_LOGIC_PICK_UP,           /* the world: crouch, reach and grasp the nearest object */
    PP_SM_LOGIC_CARRY,             /* the world: walk with the held object in the hands */
    PP_SM_LOGIC_ROLL,              /* the world: push a snowball with both hands, rolling it */
    PP_SM_LOGIC_COUNT_
} pp_sm_logic;

const char *pp_sm_logic_name(pp_sm_logic logic);  /* "locomotion", ...; NULL out of range */

typedef struct pp_sm_locomotion_params {
    const char *blendspace;
    float turn_rate, facing_min_speed, stride_match;
    bool foot_ik;
} pp_sm_locomotion_params;
typedef struct pp_sm_clip_params { const char *clip; bool loop; float speed; } pp_sm_clip_params;
typedef struct pp_sm_jump_params {
    const char *clip, *landing_clip;
    float anticipation, landing_time, return_time, stage_blend;
    float max_turn_deg, turn_min_speed, stop_speed, stop_time, hysteresis;  /* -> pp_jump_desc */
} pp_sm_jump_params;
typedef struct pp_sm_ragdoll_params { float settle_speed, settle_time; bool hang_from_grab; } pp_sm_ragdoll_params;
typedef struct pp_sm_get_up_params { const char *face_up_clip, *face_down_clip; float blend_in; } pp_sm_get_up_params;
/* pick_up (runtime/character/logic_pick_up.h): `pose` is the animation under the reach,
 * played like a clip state (clip idle_crouched, loop true, speed 1); the object is the
 * nearest free one when the state starts; reach_time 0.6 s [0.05, 5], turn_time 0.4 s
 * [0, 5], reach_forward 0.3 m [0, 2], max_bend_deg 85 [0, 120], max_drop 0.3 m [0, 1],
 * grasp_tolerance 0.01 m [0.0001, 0.2]. The grasp sets `holding`. */
typedef struct pp_sm_pick_up_params {
    pp_sm_clip_params pose;
    float reach_time, turn_time, reach_forward, max_bend_deg, max_drop, grasp_tolerance;
} pp_sm_pick_up_params;
/* carry (runtime/character/logic_carry.h): walks like a locomotion state (the same params
 * and defaults) with the held object attached to the hand that grasped it; leaving the
 * state releases it: thrown with the hand's velocity when that is faster than
 * throw_speed (1.5 m/s, [0, 100]), else put down (on the floor, a box, or the snowball
 * under it). */
typedef struct pp_sm_carry_params {
    pp_sm_locomotion_params locomotion;
    float throw_speed;
} pp_sm_carry_params;
/* roll (runtime/character/logic_roll.h): walks like a locomotion state (the same params;
 * the crouched walk when the stick is low) pushing the snowball in front with both hands
 * on it by IK, faded in over hand_time (0.3 s, [0, 5]); the ball rolls without slipping
 * and grows (pp_world_roll). */
typedef struct pp_sm_roll_params {
    pp_sm_locomotion_params locomotion;
    float hand_time;
} pp_sm_roll_params;

typedef struct pp_sm_state_info {
    const char *name;
    pp_sm_logic logic;
    int line, col;                 /* where the state is defined */
    union {
        pp_sm_locomotion_params locomotion;
        pp_sm_clip_params clip;
        pp_sm_jump_params jump;
        pp_sm_ragdoll_params ragdoll;
        pp_sm_get_up_params get_up;
        pp_sm_pick_up_params pick_up;
        pp_sm_carry_params carry;
        pp_sm_roll_params roll;
    } params;                      /* the member named by logic */
} pp_sm_state_info;

#define PP_SM_ANY (-1)
typedef struct pp_sm_transition_info {
    int32_t from;                  /* state index or PP_SM_ANY (one entry per listed source) */
    uint32_t to;
    int32_t priority;
    float crossfade;
    uint32_t order;                /* index of the transition in the file */
    int line, col;                 /* of its `when` */
    const char *when;              /* the condition's source text (for overlays and graphs) */
} pp_sm_transition_info;

typedef enum pp_sm_warning { PP_SM_WARN_UNREACHABLE = 1, PP_SM_WARN_NEVER_FIRES = 2 } pp_sm_warning;

typedef struct pp_sm_def pp_sm_def;

typedef struct pp_sm_desc {
    pp_allocator allocator;                     /* zero = libc */
    const pp_expr_var *extra_vars;              /* host variables; their slot field is ignored */
    uint32_t extra_var_count;                   /* slots PP_SM_VAR_COUNT_ + i */
    /* Called for each warning, positioned like errors ("file:l:c: warning: ..."). */
    void (*on_warning)(void *user, pp_sm_warning id, const pp_diag *warning);
    void *user;
} pp_sm_desc;

/* text need not be NUL-terminated; file names it in messages (NULL = "<memory>"). */
pp_result pp_sm_def_load_memory(const char *text, size_t size, const char *file,
                                const pp_sm_desc *desc_or_null, pp_sm_def **out_def, pp_diag *diag);
pp_result pp_sm_def_load_file(const char *path, const pp_sm_desc *desc_or_null, pp_sm_def **out_def,
                              pp_diag *diag);
void pp_sm_def_destroy(pp_sm_def *def);

uint32_t pp_sm_def_state_count(const pp_sm_def *def);
const pp_sm_state_info *pp_sm_def_state(const pp_sm_def *def, uint32_t index);   /* NULL out of range */
int32_t pp_sm_def_find_state(const pp_sm_def *def, const char *name);           /* -1 if absent */
uint32_t pp_sm_def_initial(const pp_sm_def *def);
uint32_t pp_sm_def_default(const pp_sm_def *def);
uint32_t pp_sm_def_transition_count(const pp_sm_def *def);
const pp_sm_transition_info *pp_sm_def_transition(const pp_sm_def *def, uint32_t index);
uint32_t pp_sm_def_var_count(const pp_sm_def *def);                            /* slots in use */
int32_t pp_sm_def_find_var(const pp_sm_def *def, const char *name);              /* slot or -1 */
uint32_t pp_sm_def_warning_count(const pp_sm_def *def);
const char *pp_sm_def_name(const pp_sm_def *def);                                /* "" if unnamed */
/* How the host blends a transition over its crossfade time (top-level key `blend`):
 * inertialize (default): the new state's pose plays at once and the offset from the last
 *   output pose (and its velocity) decays to zero (Bollo, GDC 2018): the old motion
 *   carries on instead of freezing; crossfade: the last output pose is frozen and
 *   blended into the new state's pose. */
typedef enum pp_sm_blend { PP_SM_BLEND_INERTIALIZE = 0, PP_SM_BLEND_CROSSFADE = 1 } pp_sm_blend;
pp_sm_blend pp_sm_def_blend(const pp_sm_def *def);
/* The file name given to the loader ("<memory>" when none): hosts that bind the machine
 * to a pack position their errors in it. */
const char *pp_sm_def_file(const pp_sm_def *def);
/* Where state's param (a key of its logic's params) is written: true and the value's
 * line and column; false when the param took its default (or is not one of the logic's),
 * and then the state's own line and column. false with the outputs untouched for a bad
 * state index. */
bool pp_sm_def_param_position(const pp_sm_def *def, uint32_t state, const char *param, int *out_line, int *out_col);

/* The machine as a Graphviz graph (states as boxes, the default double-bordered, the
 * initial bold; edges labelled "[priority] condition (crossfade ms)"; any-state edges
 * dashed from a point named "any"). Writes at most cap bytes including the NUL;
 * *out_len_or_null gets the full length. PP_ERR_LIMIT when it did not fit (buf then
 * holds a truncated, NUL-terminated prefix). Deterministic: same def, same bytes. */
pp_result pp_sm_def_write_dot(const pp_sm_def *def, char *buf, size_t cap, size_t *out_len_or_null);

/* ---- instances --------------------------------------------------------------------- */

typedef enum pp_sm_cause {
    PP_SM_CAUSE_NONE = 0,
    PP_SM_CAUSE_TRANSITION,        /* a condition held */
    PP_SM_CAUSE_REQUEST,           /* pp_sm_request */
    PP_SM_CAUSE_UNEXPECTED,        /* pp_sm_request_default, or a non-finite context value */
    PP_SM_CAUSE_RELOAD             /* rebind: the current state vanished */
} pp_sm_cause;

typedef struct pp_sm_step {
    bool changed;
    uint32_t from, to;             /* state before and after (equal when !changed); after a
                                      rebind whose state vanished, from is UINT32_MAX */
    int32_t transition;            /* index for pp_sm_def_transition, -1 when not a transition */
    float crossfade;               /* seconds of the fade that starts now */
    pp_sm_cause cause;
    int32_t bad_var;               /* slot of the non-finite value for CAUSE_UNEXPECTED, else -1 */
} pp_sm_step;

typedef struct pp_sm_request_entry { int32_t state; float crossfade; } pp_sm_request_entry;

typedef struct pp_sm_instance {
    const pp_sm_def *def;          /* borrowed */
    float vars[PP_SM_MAX_VARS];    /* the context; the host writes it */
    uint32_t state;
    uint32_t previous;             /* the state faded out of (== state when no fade) */
    float time_in_state;
    float fade_elapsed, fade_duration;
    uint32_t request_count;
    pp_sm_request_entry requests[PP_SM_MAX_REQUESTS];
} pp_sm_instance;

/* Starts in the initial state, context zeroed. */
void pp_sm_instance_init(pp_sm_instance *inst, const pp_sm_def *def);

/* Queues a move to state (an index of inst->def). crossfade < 0: the crossfade of the
 * best transition from the current state to it, or 0 when there is none.
 * PP_ERR_LIMIT when the queue is full, PP_ERR_INVALID_ARGUMENT for a bad index. */
pp_result pp_sm_request(pp_sm_instance *inst, uint32_t state, float crossfade);
/* Queues a move to the default state (the host's logic met input it cannot handle). */
pp_result pp_sm_request_default(pp_sm_instance *inst);

/* Advances time by dt (>= 0, finite; else PP_ERR_INVALID_ARGUMENT and nothing changes),
 * then: consumes queued requests, or moves to the default state on a non-finite context
 * value, or fires the winning transition. Never allocates. */
pp_result pp_sm_update(pp_sm_instance *inst, float dt, pp_sm_step *out_step_or_null);

/* Weight of the current state in its crossfade: 0 at the switch, 1 when done. */
float pp_sm_instance_fade(const pp_sm_instance *inst);

/* Hot reload: moves inst onto new_def by state name (see top). Extra variables keep
 * their values by name; queued requests are dropped. out_step reports a forced move. */
void pp_sm_instance_rebind(pp_sm_instance *inst, const pp_sm_def *new_def, pp_sm_step *out_step_or_null);

#ifdef __cplusplus
}
#endif
#endif /* PP_SM_H */
