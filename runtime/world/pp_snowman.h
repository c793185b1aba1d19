/* pp_snowman.h: a snowman's rig fitted to its snowballs (paper section 4, eq. 4).
 *
 * The snowman pack (content/snowman/snowman.bake.yaml) is the puppet's rig and clips on
 * the reference snowman (bottom / middle / head radii PP_SNOWMAN_REFERENCE_*, legs
 * PP_SNOWMAN_LEG_PER_RADIUS x the bottom radius, relative to the puppet's). A snowman
 * built from other balls plays that pack:
 *   - scaled as a whole by scale = bottom radius / PP_SNOWMAN_REFERENCE_BOTTOM (the legs
 *     follow the bottom ball, so its speeds come from its own leg length: the character
 *     runs with pp_character_desc.scale = fit.scale, which scales the lookup's speeds);
 *   - with specific bones extended to the balls (pp_snowman_fit): the spine (pelvis ->
 *     spine -> chest, two equal bones) to the body, so the chest sits at the centre of
 *     the top body ball; the neck to the top of that ball and on to the head ball's
 *     centre (the neck to the head size); the twig arms from the top body ball's side.
 *     Neighbouring balls settle into each other by PP_SNOWMAN_SINK of the smaller radius;
 *   - with its body balls placed, every frame, on the quadratic Bezier of eq. (4) between
 *     the posed pelvis (t = 0, the bottom ball) and chest (t = 1, the top body ball):
 *         p1 = (p_pelvis + (1 - b) p_chest + b p_up) / 2
 *     p_up = the chest of the snowman standing upright (the pelvis + the rest spine
 *     length along up), b the bend factor (0.3 in the paper). A ball in between sits at
 *     the t of its rest height (at rest the curve is the straight spine, B(t) linear in t).
 *     An elongated spine bone then bends smoothly instead of moving like a stick; the
 *     head ball follows the head joint.
 *
 * Data and ownership. pp_snowman_fit is a plain value computed once per snowman (no
 * allocation anywhere in this module); pp_snowman_binding holds joint indices resolved
 * once against the pack's skeleton. Per frame: pp_snowman_pose_run (the fitted local
 * pose, to run through pp_local_to_model with the character's root) and
 * pp_snowman_place_balls (ball centres from the posed joints). Reentrant, no globals.
 *
 * Errors. Bad radii (<= 0, NaN/Inf, larger than PP_SNOWMAN_MAX_RADIUS, a ball more than
 * twice the one below it), fewer than 2 or more than PP_SNOWMAN_MAX_BODY_BALLS body balls,
 * a bend outside [0, 1]: PP_ERR_INVALID_ARGUMENT, the diag names the ball and the value,
 * *out untouched. A skeleton without a snowman joint: PP_ERR_NOT_FOUND naming it.
 *
 * Usage
 *   float radii[3] = {0.5f, 0.35f, 0.25f};          // bottom, middle, head
 *   pp_snowman_desc d; pp_snowman_desc_init(&d);
 *   d.radii = radii; d.ball_count = 3; d.has_head = true;
 *   pp_snowman_fit fit; pp_snowman_binding bind;
 *   if (pp_snowman_fit_compute(&d, &fit, &diag) != PP_OK ||
 *       pp_snowman_bind(&fit, pp_pack_skeleton(pack), &bind, &diag) != PP_OK) ...
 *   character desc: .scale = fit.scale
 *   (or from the world's stacked balls: pp_snowman_from_stack -> fit + where it stands)
 *   per frame: pp_snowman_pose_job j = {&bind, frame.local, fitted_local, n}; pp_snowman_pose_run(&j);
 *              pp_local_to_model(fitted_local, root T*R*S) -> world;
 *              pp_snowman_place_balls(&bind, world, n, centres, PP_SNOWMAN_MAX_BALLS);
 */
#ifndef PP_SNOWMAN_H
#define PP_SNOWMAN_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The reference snowman the pack is baked at (metres). */
#define PP_SNOWMAN_REFERENCE_BOTTOM 0.35f
#define PP_SNOWMAN_REFERENCE_MIDDLE 0.25f
#define PP_SNOWMAN_REFERENCE_HEAD 0.175f
/* The legs relative to the puppet's, per metre of bottom radius (1.4 at the reference:
 * the bottom ball clears the floor in the puppet's deepest crouch). */
#define PP_SNOWMAN_LEG_PER_RADIUS 4.0f
/* Balls settle into the one below by this fraction of the smaller radius. */
#define PP_SNOWMAN_SINK 0.15f
/* The paper's bend factor b of eq. (4). */
#define PP_SNOWMAN_BEND 0.3f
#define PP_SNOWMAN_MAX_BODY_BALLS 3u
#define PP_SNOWMAN_MAX_BALLS (PP_SNOWMAN_MAX_BODY_BALLS + 1u)
#define PP_SNOWMAN_MAX_RADIUS 5.0f

/* The joints the fit moves (the puppet's names), each an offset from its parent. */
typedef enum pp_snowman_joint {
    PP_SNOWMAN_SPINE = 0, PP_SNOWMAN_CHEST, PP_SNOWMAN_NECK, PP_SNOWMAN_HEAD,
    PP_SNOWMAN_SHOULDER_L, PP_SNOWMAN_UPPER_ARM_L, PP_SNOWMAN_FOREARM_L, PP_SNOWMAN_HAND_L,
    PP_SNOWMAN_SHOULDER_R, PP_SNOWMAN_UPPER_ARM_R, PP_SNOWMAN_FOREARM_R, PP_SNOWMAN_HAND_R,
    PP_SNOWMAN_JOINT_COUNT
} pp_snowman_joint;
/* "spine", "chest", "neck", "head", "shoulder_l", ... ; NULL out of range. */
const char *pp_snowman_joint_name(pp_snowman_joint j);

typedef struct pp_snowman_desc {
    const float *radii;        /* [ball_count], bottom first, metres */
    uint32_t ball_count;       /* body balls (2..PP_SNOWMAN_MAX_BODY_BALLS) + the head if has_head */
    bool has_head;             /* the top ball is the head (else it is the top body ball) */
    float bend;                /* eq. (4)'s b in [0, 1]; pp_snowman_desc_init: PP_SNOWMAN_BEND */
} pp_snowman_desc;

/* Zeroes d and sets bend = PP_SNOWMAN_BEND. */
void pp_snowman_desc_init(pp_snowman_desc *d);

typedef struct pp_snowman_fit {
    float scale;               /* the character's scale: bottom radius / PP_SNOWMAN_REFERENCE_BOTTOM */
    float leg_scale;           /* legs relative to the puppet's: PP_SNOWMAN_LEG_PER_RADIUS * bottom radius */
    float bend;
    uint32_t ball_count, body_count;
    bool has_head;
    float radius[PP_SNOWMAN_MAX_BALLS];      /* bottom first */
    float rest_height[PP_SNOWMAN_MAX_BALLS]; /* ball centre above the pelvis at rest, m */
    float t[PP_SNOWMAN_MAX_BALLS];           /* body balls: Bezier parameter (0 bottom, 1 top body
                                                ball); the head: -1 (it follows the head joint) */
    float spine_length;        /* pelvis -> chest at rest, m (|p_up - p_pelvis|) */
    float top_height;          /* top of the top ball above the pelvis at rest, m */
    pp_vec3 offset[PP_SNOWMAN_JOINT_COUNT];       /* rest offset from the parent, world metres */
    pp_vec3 model_offset[PP_SNOWMAN_JOINT_COUNT]; /* offset / scale: the local translation in the
                                                     reference pack's units */
} pp_snowman_fit;

pp_result pp_snowman_fit_compute(const pp_snowman_desc *desc, pp_snowman_fit *out, pp_diag *diag);

/* Eq. (4): the middle control point p1 = (pelvis + (1 - b) chest + b up) / 2. */
pp_vec3 pp_snowman_control_point(pp_vec3 pelvis, pp_vec3 chest, pp_vec3 chest_upright, float b);
/* The quadratic Bezier (1 - t)^2 p0 + 2 t (1 - t) p1 + t^2 p2. */
pp_vec3 pp_snowman_bezier(pp_vec3 p0, pp_vec3 p1, pp_vec3 p2, float t);

/* A fit bound to a skeleton (the snowman pack's): joint indices resolved once. */
typedef struct pp_snowman_binding {
    pp_snowman_fit fit;
    uint32_t joint_count;
    uint16_t joint[PP_SNOWMAN_JOINT_COUNT];
    uint16_t pelvis;
} pp_snowman_binding;

pp_result pp_snowman_bind(const pp_snowman_fit *fit, const pp_skeleton *skeleton, pp_snowman_binding *out,
                          pp_diag *diag);

/* The fitted local pose: input copied to output (may alias) with the fitted joints'
 * translations replaced by fit.model_offset. count >= binding->joint_count. */
typedef struct pp_snowman_pose_job {
    const pp_snowman_binding *binding;
    const pp_transform *input;
    pp_transform *output;
    uint32_t count;
} pp_snowman_pose_job;
bool pp_snowman_pose_validate(const pp_snowman_pose_job *job);
pp_result pp_snowman_pose_run(const pp_snowman_pose_job *job);

/* Ball centres (world) of the posed snowman: body balls on eq. (4)'s curve between the
 * pelvis and chest of world[] (world matrices of the fitted pose, e.g. from
 * pp_snowman_pose_run + pp_local_to_model), p_up = pelvis + up * spine_length with up =
 * +Y; the head ball at the head joint. Writes fit.ball_count centres.
 * PP_ERR_INVALID_ARGUMENT (nothing written) for a short world[] or out_centres. */
pp_result pp_snowman_place_balls(const pp_snowman_binding *binding, const pp_mat4 *world, uint32_t joint_count,
                                 pp_vec3 *out_centres, uint32_t out_capacity);

/* ---- a living snowman from a stack of snowballs ------------------------------------
 * The world's balls, bottom first (world centres and radii), become a snowman: each ball
 * must rest on the one below (centre higher, horizontal offset at most half the smaller
 * radius, centres no farther apart than the two radii + PP_SNOWMAN_STACK_GAP of the
 * smaller, no closer than half their sum); two balls are a body without a head, three
 * or four end with the head (so 2 or 3 body balls: more is "too many balls"). It stands
 * where its bottom ball was, on the floor, at its own scale: for pp_character_create on
 * the snowman pack, desc.position = out_placement->position, desc.scale =
 * out_placement->scale (desc.yaw the host's choice, e.g. facing the player). The balls
 * rise by the legs as it comes alive (the bottom ball's centre at the pelvis: 0.78 x its
 * radius higher at rest). Errors: PP_ERR_INVALID_ARGUMENT naming the ball, outputs
 * untouched. */
#define PP_SNOWMAN_STACK_GAP 0.1f
typedef struct pp_snowman_placement {
    pp_vec3 position;          /* the root: under the bottom ball's centre, on the floor */
    float scale;               /* = fit.scale */
} pp_snowman_placement;
pp_result pp_snowman_from_stack(const pp_vec3 *centres, const float *radii, uint32_t count, float floor_y,
                                pp_snowman_fit *out_fit, pp_snowman_placement *out_placement, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
