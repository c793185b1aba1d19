/* pp_ragdoll.h: the physics ragdoll (issue 5, "Ragdoll and get-up"), on ODE.
 *
 * Purpose
 *   The character's default state (paper 3.2): a physically simulated ragdoll that can be
 *   entered from ANY animated pose without a pop, hangs from the MotionStick while held,
 *   falls and settles when released, and reports whether it lies face up or face down so
 *   that the animation side can blend from its pose into the get-up clip.
 *
 * Data vs instance
 *   pp_ragdoll_def (immutable, shareable between characters and threads) is built once
 *   from a pp_skeleton and a build pose (the rest pose by default; it should be close to
 *   neutral: straight legs, T- or A-pose, because joint limits are angles from it):
 *   - Bodies: a capsule per bone, from a joint to its primary child (the child most in
 *     line with the incoming bone); a leaf joint gets a capsule along its incoming bone,
 *     half as long (a leaf foot: along forward, 0.3 of the shin). No body for: skeleton
 *     roots whose name contains "root", "armature" or "reference", or that are no body
 *     part by name and lie on the floor (within 10% of the skeleton's size of its lowest
 *     joint: rig roots such as Blender's "Bone"); rig helpers by name (IK as a word,
 *     "pole", "target", "control", "ctrl", "slot", "socket"); fingers; joints closer than
 *     min_bone_length to their parent (twist helpers), or within a tenth of it of a
 *     sibling that has a body (three palms on one wrist); and joints an override marks
 *     PP_RAGDOLL_JOINT_NONE. They keep their animated local transform. The root body is
 *     the free body with the most descendants (the pelvis); any other free body (a foot
 *     parented to the rig root, as Blender IK rigs do) is joined at its joint to the
 *     nearest body of the root's tree within a quarter of the skeleton's size, and a leaf
 *     whose guessed bone points at it is stretched to reach it (the shin to that foot).
 *     Radii from desc.radii_or_null (e.g. measured from the skinned mesh) or from a
 *     per-limb fraction of the skeleton's size; mass = density * capsule volume, clamped
 *     to within 1/8..8x of the parent body's mass (top-down: a thin neck between a chest
 *     and a head is raised to an eighth of the chest), then optionally rescaled to
 *     total_mass. All in metres, scales applied (see Scale).
 *   - Joints to the nearest ancestor body, chosen by name: knee/shin/calf/lowerleg/"leg"
 *     and elbow/forearm/lowerarm are hinges (axis = forward x bone at the build pose);
 *     everything else is a ball joint with an Euler angular motor limiting flexion (about
 *     forward x bone), abduction (the third axis) and twist (about the bone), with
 *     per-limb ranges (hip, shoulder, clavicle, spine, neck, wrist, ankle). Override any
 *     joint by name with pp_ragdoll_joint_override.
 *   - Self collision between bodies more than two links apart that do not overlap at the
 *     build pose; always with the ground plane and the scene boxes.
 *   pp_ragdoll (instance, one per character) owns an ODE world and space; it borrows the
 *   def, which must outlive it. Not thread-safe: create, step and read an instance on one
 *   thread (ODE keeps per-thread collision data, allocated for the creating thread).
 *   Instances on different threads run correctly, but ODE's solver seed is process-global,
 *   so bitwise reproducibility holds for instances stepped from one thread at a time.
 *
 * Scale
 *   Joints may carry scale (glTF rigs often put 0.01 or 100 on a root or armature joint
 *   with translations in the other unit). Everything physical is in metres: model-space
 *   joint positions go through the full chain of translation, rotation and scale (as
 *   pp_local_to_model does), so capsule lengths, radii, masses and min_bone_length are
 *   the same for a rig and its rescaled twin. Entering and reading back use the build
 *   pose's scales with the pose's rotations and translations: the bodies are rigid
 *   copies of the build pose, so scale animation (squash and stretch) cannot move them
 *   and is ignored for the bodies (kept in the read-back pose); a rig whose poses carry
 *   its rest scales (the usual case, and every glTF rig with a scaled root) round-trips
 *   exactly. A joint's orientation is the product of the rotations along its chain; that
 *   is its true world rotation whenever every ancestor's scale is uniform and positive.
 *   pp_ragdoll_read_pose keeps each joint's local translation and scale from the entered
 *   pose and writes rotations only, except the local translation of a body whose parent
 *   joint has no body (the pelvis), which is solved through the parent's world linear
 *   part (so it is in the parent's units: x100 under a 0.01 root; a singular parent keeps
 *   the entered value).
 *   Non-uniform (or mirroring) world scale: positions at the build pose and at enter stay
 *   exact (bodies are placed on the true joints of the build scales), but bodies are
 *   rigid: once the joints rotate, a bone under a non-uniformly scaled ancestor no longer
 *   has the length the pose would give it, so the read-back pose (which keeps the local
 *   translations) and the bodies drift apart by up to the anisotropy times the bone
 *   length. Such joints are counted by pp_ragdoll_def_nonuniform_count (0 for ordinary
 *   rigs); bake the scale away when that matters.
 *
 * Conventions: +Y up, metres, seconds; the character faces desc.forward (default +Z) in
 *   the build pose. ODE is double precision; poses in and out are float pp_transform.
 *
 * Entering (no pop)
 *   pp_ragdoll_enter takes the local pose of this frame and of the previous frame plus
 *   the character's world placement for both (rotation and translation; world frames are
 *   built inside with the build pose's scales, see Scale). Each body starts exactly at this
 *   frame's pose with the linear and angular velocity of the finite difference to the
 *   previous frame: momentum carries over. Entering resets the simulation (grab released,
 *   clocks zeroed, contacts dropped, random seed reset) so the same inputs give the same
 *   bits every time.
 *
 * Stepping
 *   Fixed step (desc.timestep, default 1/120 s), ODE quickstep with fixed iterations,
 *   single thread, a simple space (pairs visited in creation order) and the solver's
 *   random seed stored per instance: bitwise deterministic. pp_ragdoll_advance(dt)
 *   accumulates time and runs whole steps. Stepping allocates nothing in this module;
 *   ODE reuses its step arena and contact-joint group after the first steps (it may grow
 *   them when the number of contacts reaches a new high).
 *
 * Energy loss (so that a dropped ragdoll comes to rest like a body, on rigs of any size)
 *   - Every joint has dry friction (desc.joint_friction, N m) plus viscous damping:
 *     10/s times the smaller moment of inertia (m l^2 / 3) of the two bodies it joins,
 *     times their relative angular speed. Both go through the joint's motor (target
 *     velocity 0, force limit recomputed each step), so the solver never overshoots.
 *   - Each body's principal moments of inertia are raised to at least 1/15 of the largest
 *     principal moment of its parent and child bodies: a short stubby capsule (a clavicle
 *     between a chest and a long arm) otherwise has hundreds of times less inertia than
 *     its neighbours and makes the iterative solver jitter forever. Masses are unchanged.
 *   Within 3 degrees plus two steps of travel of a limit an axis keeps the dry friction
 *   only (ODE turns a powered motor's force limit at an active stop into an explicit
 *   torque). After a 0.5 m drop from the rest pose the puppet settles in 2.55 s; the ~3 m,
 *   ~1 t RobotExpressive and Quaternius characters and the KayKit knight in 3.0-3.4 s
 *   (tests/runtime/physics/test_ragdoll_characters.c prints the figures).
 *
 * Held
 *   pp_ragdoll_grab attaches the body nearest to a world point (or a given joint's body)
 *   with a ball joint at that point to a kinematic body; pp_ragdoll_set_target moves the
 *   kinematic body (interpolated over the sub-steps of the next advance), so the ragdoll
 *   hangs from the stick at the grabbed point. pp_ragdoll_release lets go.
 *
 * Settled and facing
 *   settled: not held, and the fastest body's speed (centre speed plus angular speed
 *   times its half extent), low-passed with a 0.15 s time constant so that solver/contact
 *   jitter does not reset it, below settle_speed for settle_time. Entering starts the
 *   filter at 0, so settle_time is also the least time before settled. facing: the mean
 *   of the pelvis (root body) and chest forward axes dotted with world up: above
 *   facing_threshold it lies on its back (PP_RAGDOLL_FACING_UP), below -facing_threshold
 *   on its front (FACING_DOWN).
 *
 * Errors: pp_result + pp_diag. Bad arguments (NaN/Inf anywhere, dt <= 0 with a previous
 *   pose, a grab while not entered) are PP_ERR_INVALID_ARGUMENT and change nothing; a
 *   skeleton the heuristics cannot use, an unknown override name, PP_ERR_NOT_FOUND /
 *   PP_ERR_LIMIT / PP_ERR_CORRUPT at build; a simulation that diverges (non-finite or
 *   runaway body) stops with PP_ERR_INTERNAL and needs a new enter.
 *
 * ODE lifetime: dInitODE2/dCloseODE are reference counted by the instances (first
 *   create initialises, last destroy closes; guarded by a mutex).
 *
 * Usage
 *   pp_ragdoll_def *def; pp_ragdoll_def_desc dd = {0}; dd.skeleton = sk;
 *   pp_ragdoll_def_create(&dd, &def, &diag);
 *   pp_ragdoll *rd; pp_ragdoll_desc rdd = {0}; rdd.def = def;
 *   pp_ragdoll_create(&rdd, &rd, &diag);
 *   pp_ragdoll_enter_desc e = {0};
 *   e.joint_count = n; e.local = pose_now; e.local_prev_or_null = pose_prev; e.dt = dt;
 *   e.world_or_null = &world_now; e.world_prev_or_null = &world_prev;
 *   pp_ragdoll_enter(rd, &e, &diag);
 *   per frame: if (held) pp_ragdoll_set_target(rd, stick_target, &diag);
 *              pp_ragdoll_advance(rd, dt, &diag);
 *              pp_ragdoll_read_pose(rd, NULL, local_out, n, &diag);
 *              pp_ragdoll_get_state(rd, &st); if (st.settled) get_up(st.facing);
 */
#ifndef PP_RAGDOLL_H
#define PP_RAGDOLL_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_skeleton.h"
#include "pp_stick.h" /* pp_aabb: the scene boxes the stick also ray casts */

#ifdef __cplusplus
extern "C" {
#endif

/* Most bodies one ragdoll has (a humanoid needs ~20). */
#define PP_RAGDOLL_MAX_BODIES 64

typedef enum pp_ragdoll_joint_kind {
    PP_RAGDOLL_JOINT_AUTO = 0,     /* by name heuristics (overrides only) */
    PP_RAGDOLL_JOINT_BALL,         /* ball + Euler angular motor with limits */
    PP_RAGDOLL_JOINT_HINGE,        /* one axis (forward x bone) with limits */
    PP_RAGDOLL_JOINT_FIXED,        /* welded to the parent body */
    PP_RAGDOLL_JOINT_NONE          /* no body: the joint keeps its animated local pose */
} pp_ragdoll_joint_kind;

/* Angle indices of limits (radians, from the build pose). Flexion is about forward x bone:
 * positive moves the bone backward (knee bending is positive, elbow bending negative, hip
 * flexion negative). A hinge uses FLEX only. */
enum { PP_RAGDOLL_FLEX = 0, PP_RAGDOLL_ABDUCT = 1, PP_RAGDOLL_TWIST = 2 };

typedef struct pp_ragdoll_joint_override {
    const char *joint;             /* skeleton joint name (PP_ERR_NOT_FOUND if absent) */
    pp_ragdoll_joint_kind kind;    /* AUTO keeps the heuristic kind */
    bool set_limits;               /* true: use lo/hi below instead of the heuristic ones */
    float lo[3], hi[3];            /* [FLEX, ABDUCT, TWIST]; |ABDUCT| < pi/2 (Euler) */
    float radius;                  /* > 0: capsule radius (m) */
} pp_ragdoll_joint_override;

typedef struct pp_ragdoll_def_desc {
    const pp_skeleton *skeleton;               /* required; borrowed only during create */
    const pp_transform *build_pose_or_null;    /* [joint_count] local; NULL = skeleton->rest */
    const float *radii_or_null;                /* [joint_count] capsule radius per joint, <= 0 = heuristic */
    /* [joint_count] pp_joint_role (pp_roles.h), the pack's META `roles:` as the bake decided
     * them; NULL = guessed from the joint names (pp_roles_guess: packs without roles) */
    const uint8_t *roles_or_null;
    const pp_ragdoll_joint_override *overrides;
    uint32_t override_count;
    pp_vec3 forward;               /* character forward at the build pose; zero = (0, 0, 1) */
    float density;                 /* kg/m^3; 0 = 1000 */
    float total_mass;              /* kg; 0 = keep density * volume */
    float min_bone_length;         /* m; 0 = 0.06 (shorter bones get no body) */
    pp_allocator allocator;        /* zero = libc; stored in the def */
} pp_ragdoll_def_desc;

typedef struct pp_ragdoll_def pp_ragdoll_def;

typedef struct pp_ragdoll_body_info {
    int32_t joint;                 /* skeleton joint the body moves */
    int32_t parent_body;           /* -1 for the root body (and a free body nothing is near) */
    pp_ragdoll_joint_kind kind;    /* joint to the parent body (NONE for the root body) */
    float radius, length, mass;    /* capsule radius, axis length joint->end (m), kg */
    float lo[3], hi[3];            /* limits in use */
} pp_ragdoll_body_info;

pp_result pp_ragdoll_def_create(const pp_ragdoll_def_desc *desc, pp_ragdoll_def **out_def,
                                pp_diag *diag);
void pp_ragdoll_def_destroy(pp_ragdoll_def *def);
uint32_t pp_ragdoll_def_body_count(const pp_ragdoll_def *def);
uint32_t pp_ragdoll_def_joint_count(const pp_ragdoll_def *def);
float pp_ragdoll_def_total_mass(const pp_ragdoll_def *def);
/* Joints whose world scale at the build pose is not a positive uniform scale (see "Scale"
 * above); 0 for ordinary rigs, including those with a uniformly scaled root. */
uint32_t pp_ragdoll_def_nonuniform_count(const pp_ragdoll_def *def);
/* The root body (the pelvis: facing and the ground frame use it). */
int32_t pp_ragdoll_def_root_body(const pp_ragdoll_def *def);
/* The torso body the facing and the ground frame aim at (the deepest chest-like torso
 * body; the root body when there is none). */
int32_t pp_ragdoll_def_chest_body(const pp_ragdoll_def *def);
/* Body index of a joint, or -1 (no body). */
int32_t pp_ragdoll_def_joint_body(const pp_ragdoll_def *def, uint32_t joint);
/* false when body is out of range. */
bool pp_ragdoll_def_body(const pp_ragdoll_def *def, uint32_t body, pp_ragdoll_body_info *out);

/* ---- Instance --------------------------------------------------------------------- */

typedef struct pp_ragdoll_desc {
    const pp_ragdoll_def *def;     /* required; must outlive the instance */
    float timestep;                /* s; 0 = 1/120 */
    uint32_t iterations;           /* quickstep iterations; 0 = 40 */
    uint32_t max_steps_per_advance;/* 0 = 30; time beyond is dropped (no spiral of death) */
    float gravity;                 /* m/s^2 downward; 0 = 9.81 (see no_gravity) */
    bool no_gravity;
    bool no_ground;                /* true: no ground plane */
    float ground_y;                /* ground plane height */
    const pp_aabb *boxes;          /* static scene boxes, copied at create */
    uint32_t box_count;
    float friction;                /* ground/box Coulomb friction; 0 = 0.9 */
    float joint_friction;          /* N m of dry friction in every joint; 0 = 2; < 0 = none (the
                                      viscous joint damping of "Energy loss" stays) */
    float settle_speed;            /* m/s; 0 = 0.1 (pp_sm ragdoll default) */
    float settle_time;             /* s; 0 = 0.5 */
    float facing_threshold;        /* 0 = 0.5 (cosine) */
    pp_allocator allocator;        /* zero = libc; stored in the instance */
} pp_ragdoll_desc;

typedef struct pp_ragdoll pp_ragdoll;

typedef struct pp_ragdoll_enter_desc {
    uint32_t joint_count;                 /* must equal the skeleton's */
    const pp_transform *local;            /* [joint_count] this frame's local pose */
    const pp_transform *local_prev_or_null; /* previous frame's; NULL = at rest (zero velocity) */
    const pp_transform *world_or_null;    /* character placement (rotation, translation); NULL = identity */
    const pp_transform *world_prev_or_null; /* previous placement; NULL = same as world */
    float dt;                             /* s between the two frames (> 0 when either prev is given) */
} pp_ragdoll_enter_desc;

typedef enum pp_ragdoll_facing {
    PP_RAGDOLL_FACING_SIDE = 0,    /* neither clearly up nor down */
    PP_RAGDOLL_FACING_UP,          /* lies on its back */
    PP_RAGDOLL_FACING_DOWN         /* lies on its front */
} pp_ragdoll_facing;

typedef struct pp_ragdoll_state {
    bool active;                   /* entered and not diverged */
    bool held;
    bool settled;
    int32_t grabbed_body;          /* -1 when not held */
    double time;                   /* simulated seconds since enter */
    float still_time;              /* s all bodies have been below settle_speed */
    float max_speed;               /* fastest body speed in the last step (m/s) */
    float filtered_speed;          /* max_speed low-passed (tau 0.15 s): what settling uses */
    pp_ragdoll_facing facing;
    float facing_dot;              /* torso forward . up, in [-1, 1] */
    pp_vec3 com, com_velocity;     /* centre of mass, world */
    float lowest_point;            /* lowest capsule surface point, world y */
} pp_ragdoll_state;

pp_result pp_ragdoll_create(const pp_ragdoll_desc *desc, pp_ragdoll **out_ragdoll, pp_diag *diag);
void pp_ragdoll_destroy(pp_ragdoll *ragdoll);

pp_result pp_ragdoll_enter(pp_ragdoll *ragdoll, const pp_ragdoll_enter_desc *enter, pp_diag *diag);
/* One fixed step. */
pp_result pp_ragdoll_step(pp_ragdoll *ragdoll, pp_diag *diag);
/* Accumulates dt (finite, >= 0) and runs the whole steps that fit; out_steps_or_null
 * receives how many ran. */
pp_result pp_ragdoll_advance(pp_ragdoll *ragdoll, float dt, uint32_t *out_steps_or_null,
                             pp_diag *diag);

/* Grabs at world point: the body of joint_or_negative (>= 0) or else the body nearest the
 * point. The target starts at the point (no jerk). Re-grabbing moves the grab. */
pp_result pp_ragdoll_grab(pp_ragdoll *ragdoll, pp_vec3 point, int32_t joint_or_negative,
                          pp_diag *diag);
pp_result pp_ragdoll_set_target(pp_ragdoll *ragdoll, pp_vec3 target, pp_diag *diag);
void pp_ragdoll_release(pp_ragdoll *ragdoll);

void pp_ragdoll_get_state(const pp_ragdoll *ragdoll, pp_ragdoll_state *out);

/* The ragdoll's pose as local transforms relative to the character placement world_or_null
 * (NULL = the placement given at enter). Joints with a body take its rotation; a body
 * whose parent joint has no body (the pelvis) also its position; other joints keep the
 * local transform given at enter (bone lengths, scales, fingers). */
pp_result pp_ragdoll_read_pose(const pp_ragdoll *ragdoll, const pp_transform *world_or_null,
                               pp_transform *out_local, uint32_t joint_count, pp_diag *diag);

/* A placement for getting up: the root body's position dropped onto ground_y, yaw turned
 * so that +Z (the character's forward) points from the pelvis toward the head projected
 * on the ground. Scale 1. */
void pp_ragdoll_ground_frame(const pp_ragdoll *ragdoll, pp_transform *out_world);

/* World pose and velocity of one body's capsule centre (axis = local +Z). false when body
 * is out of range or the ragdoll was never entered. */
bool pp_ragdoll_body_pose(const pp_ragdoll *ragdoll, uint32_t body, pp_vec3 *out_position,
                          pp_quat *out_rotation, pp_vec3 *out_velocity_or_null,
                          pp_vec3 *out_angular_velocity_or_null);
/* World position of a point given in a body's capsule frame. */
pp_vec3 pp_ragdoll_body_point(const pp_ragdoll *ragdoll, uint32_t body, pp_vec3 local_point);

#ifdef __cplusplus
}
#endif
#endif /* PP_RAGDOLL_H */
