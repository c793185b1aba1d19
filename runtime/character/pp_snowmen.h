/* pp_snowmen.h: snowmen that come alive (issue 14, paper 4: "the snowman comes alive and
 * is controlled like the puppet"). The one place a host (puppet-run --scene, puppet-view
 * --scene) turns a stack of snowballs into a living character.
 *
 * Model
 *   The host watches its world once per frame, after pp_world_step (pp_snowmen_watch). A
 *   stack that pp_world_find_stacks calls a snowman, with at least desc.objects objects
 *   (the scene's snowman.objects: 3 = two body balls and a head by default, so that a
 *   snowman being built does not wake at its second ball), that stands untouched (the same
 *   objects, not held, not flying) for desc.wake seconds, comes alive:
 *   - pp_snowman_from_stack gives its fit (eq. 4) and where it stands: a character of
 *     desc.def (the snowman pack and its machine) is created there at the fit's scale
 *     (pp_character_desc.scale), facing the point the host gives (the phone), in world
 *     slot desc.first_slot + its index, reading the same world;
 *   - its balls leave the world's free objects: held_by = PP_WORLD_BODY (no query, stack,
 *     grab or step sees them, and no character holds them);
 *   - after each of its updates, pp_snowmen_follow poses it (pp_snowman_pose_run: the
 *     fitted local pose; pp_local_to_model with the root's T*R*S) and puts its balls at
 *     pp_snowman_place_balls' centres in the world: they are its body, drawn where the
 *     world says. It stands up as it comes alive: over its first PP_SNOWMEN_RISE_TIME the
 *     balls go from where they were stacked to their places on the body (a smooth step),
 *     instead of jumping up by the legs' length in one frame.
 *   Which character the phone drives: pp_snowmen_focus, the character whose bounds the
 *   phone's ray meets first at the touch down (hosts give the touch to that one only; a
 *   free object in front: to none, the phone grabs it; -1: nothing in focus, every
 *   character's own stick decides, as with one character).
 *
 * Ownership: pp_snowmen is caller-owned; it borrows desc.def and the world (both must
 *   outlive it). Each spawn allocates the character and its pose buffers (desc.character
 *   .allocator); pp_snowmen_follow and pp_snowmen_watch allocate nothing.
 *   pp_snowmen_free destroys the snowmen. Deterministic: same inputs, same snowmen.
 * Errors: a stack pp_snowman_from_stack rejects is not a snowman (it stays balls; the diag
 *   of the last rejection is kept in last_error); PP_ERR_LIMIT when PP_SNOWMEN_MAX are alive
 *   or the world has no slot left (the stack stays balls); PP_ERR_OUT_OF_MEMORY.
 *
 * Usage
 *   pp_snowmen sm; pp_snowmen_desc d = {0}; d.def = snowman_def; d.first_slot = 1;
 *   d.objects = scene->snowman.objects; d.wake = scene->snowman.wake;
 *   d.character.stick = puppet_desc.stick;  pp_snowmen_init(&sm, &d, &world);
 *   per frame: driven = touch down ? pp_snowmen_focus(&world, &s, fwd, 20) : driven;
 *              each character: its sample's touch only if driven is -1 or its slot;
 *              for k < sm.count: pp_character_update(sm.alive[k].character, ...); pp_snowmen_follow(&sm, k, &f);
 *              pp_world_step(&world, dt); pp_snowmen_watch(&sm, dt, time, phone_position, &born, &diag);
 */
#ifndef PP_SNOWMEN_H
#define PP_SNOWMEN_H

#include "pp_character.h"
#include "pp_snowman.h"
#include "pp_world.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_SNOWMEN_MAX 4
#define PP_SNOWMEN_RISE_TIME 0.5f   /* s from the stack to the body at birth */

typedef struct pp_snowmen_desc {
    const pp_character_def *def;     /* the snowman pack + machine (borrowed) */
    /* template for each snowman's character: allocator, stick (floor, boxes), mapping,
     * p_smoothing; position, yaw, scale, world and world_slot are set here */
    pp_character_desc character;
    uint32_t first_slot;             /* world slot of the first snowman, < PP_WORLD_MAX_CHARACTERS */
    uint32_t objects;                /* 2..4 (0 = PP_SCENE_SNOWMAN_DEFAULT_OBJECTS) */
    float wake;                      /* s, >= 0 */
} pp_snowmen_desc;

typedef struct pp_snowman_alive {
    pp_character *character;
    uint32_t slot;                   /* its world slot */
    pp_snowman_binding binding;
    pp_snowman_placement placement;
    uint32_t object_count;           /* its balls (and head), bottom first */
    uint32_t objects[PP_SNOWMAN_MAX_BALLS];
    double born;                     /* host time it came alive */
    pp_vec3 stacked[PP_SNOWMAN_MAX_BALLS];   /* the ball centres at birth */
    double first_time;               /* its first frame's time (the rise starts there) */
    bool followed;
    /* the last pp_snowmen_follow: fitted local pose, world matrices, ball centres */
    uint32_t joint_count;
    pp_transform *local;
    pp_mat4 *world;
    pp_vec3 centres[PP_SNOWMAN_MAX_BALLS];
} pp_snowman_alive;

typedef struct pp_snowmen {
    pp_snowmen_desc desc;
    pp_world *world;
    uint32_t count;
    pp_snowman_alive alive[PP_SNOWMEN_MAX];
    /* the complete stack waiting to wake: its objects and how long it stood */
    uint32_t pending_count;
    uint32_t pending[PP_WORLD_MAX_STACK];
    float pending_time;
    pp_diag last_error;              /* why the last complete stack did not come alive */
} pp_snowmen;

/* PP_ERR_INVALID_ARGUMENT for a NULL def or world, a bad slot, objects or wake. */
pp_result pp_snowmen_init(pp_snowmen *s, const pp_snowmen_desc *desc, pp_world *world, pp_diag *diag);
void pp_snowmen_free(pp_snowmen *s);

/* Once per frame after pp_world_step: the stacks; one that stood wake seconds comes alive
 * (at most one per call), facing face (world; its yaw turns the snowman's +Z to it).
 * *out_born: its index in alive[], -1 when none came alive. time: the host's clock (the
 * sample's), recorded in born. */
pp_result pp_snowmen_watch(pp_snowmen *s, float dt, double time, pp_vec3 face, int32_t *out_born, pp_diag *diag);

/* After alive[k]'s pp_character_update (f its frame): its fitted pose and its balls moved
 * in the world. PP_ERR_INVALID_ARGUMENT for a bad k or a frame of another skeleton. */
pp_result pp_snowmen_follow(pp_snowmen *s, uint32_t k, const pp_character_frame *f);

/* The world slot of the character whose bounds the phone's ray (forward in the phone's
 * frame) meets first within max_distance; PP_WORLD_PHONE when a free object is nearer
 * (the touch is the phone's own grab: no character gets it); -1 when the ray meets
 * neither (bounds containing the phone are ignored, like the stick's). */
int32_t pp_snowmen_focus(const pp_world *world, const pp_phone_sample *phone, pp_vec3 forward, float max_distance);

#ifdef __cplusplus
}
#endif
#endif /* PP_SNOWMEN_H */
