/* pp_world.h: the world the characters live in (issue 14; paper 3.1, 3.2): the floor, the
 * static boxes, the manipulable objects and the characters' bounds, and the queries the
 * state machine's context and the MotionStick read. No GL, no allocation.
 *
 * Data vs instance
 *   A pp_scene (pp_scene.h) is the immutable data loaded from a scene file. A pp_world is
 *   one running instance of it: a plain caller-owned struct with fixed-size tables (no
 *   allocation at all) holding what moves: each object's pose, radius (snowballs grow)
 *   and holder, and each character's bounds as its host last reported them. It borrows
 *   the scene's boxes: the scene must outlive the world. pp_world_init without a scene
 *   gives an empty world (floor y = 0, nothing in it).
 *
 * Queries (all const, reentrant; a world is written by one thread at a time)
 *   pp_world_nearest_object  the free object nearest to a point: horizontal distance to
 *                            its surface, direction, kind, size, grab point
 *   pp_world_ray_cast        what a ray meets first: floor, box, object or character
 *                            (what the phone points at, paper Fig. 6)
 *   pp_world_shorten_segment a segment stopped before the floor and the boxes: the
 *                            MotionStick's own rule (pp_stick_shorten), not a copy
 *   pp_world_character_context / pp_world_context_write
 *                            the state machine's world variables for one character
 *
 * Bad inputs (non-finite points, a zero direction, a bad index) are caller bugs: the
 * queries return PP_ERR_INVALID_ARGUMENT and write the "nothing" answer.
 *
 * Usage
 *   pp_world world; pp_world_init(&world, scene);
 *   pp_stick_desc d = {0}; pp_world_fill_stick_desc(&world, &d);   (or a pp_character_desc's .stick)
 *   per frame: pp_world_set_character_bounds(&world, slot, &bounds);
 *              pp_world_context c; pp_world_character_context(&world, slot, root, yaw, &bounds, &c);
 *              pp_world_context_write(&c, sm.vars);
 */
#ifndef PP_WORLD_H
#define PP_WORLD_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_scene.h"
#include "pp_stick.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_WORLD_MAX_OBJECTS PP_SCENE_MAX_OBJECTS
#define PP_WORLD_MAX_CHARACTERS PP_SCENE_MAX_CHARACTERS
/* The distance a query reports when there is nothing: large but finite, because a
 * non-finite context value sends the state machine to its default state. */
#define PP_WORLD_FAR 1000.0f
/* Bounds closer to a box than this count as touching it (box_contact). */
#define PP_WORLD_CONTACT_GAP 0.02f

typedef struct pp_world_object {
    pp_object_kind kind;       /* PP_OBJECT_NONE: an empty slot */
    pp_prop_shape shape;
    pp_vec3 position;          /* centre, world */
    pp_quat rotation;
    float radius;              /* spheres; a box's bounding radius */
    float max_radius;          /* snowball growth bound */
    float growth;              /* snowball: m^2 of r^2 per m rolled (pp_world_roll) */
    float rolled;              /* m rolled so far */
    pp_vec3 half_extents;      /* boxes (spheres: radius on every axis) */
    pp_vec3 grab;              /* grab point in the object's frame */
    int32_t held_by;           /* character slot, -1 when free */
    /* carried by a joint of its holder (pp_world_attach): the object's pose in the
     * joint's frame; attach_joint -1 when held without one */
    int32_t attach_joint;
    pp_vec3 attach_offset;
    pp_quat attach_rotation;
    /* stacking: the object it rests on (centred on its top), -1 on the floor or a box */
    int32_t rests_on;
    /* thrown (pp_world_throw): falling with velocity until pp_world_step lands it */
    bool flying;
    pp_vec3 velocity;          /* m/s while flying */
} pp_world_object;

typedef struct pp_world {
    const pp_scene *scene;     /* borrowed, may be NULL */
    float floor_y;
    const pp_aabb *boxes;      /* the scene's (borrowed) */
    uint32_t box_count;
    uint32_t object_count;
    pp_world_object objects[PP_WORLD_MAX_OBJECTS];
    uint32_t character_count;  /* slots with bounds (the scene's characters first) */
    bool character_present[PP_WORLD_MAX_CHARACTERS];
    pp_aabb character_bounds[PP_WORLD_MAX_CHARACTERS];
} pp_world;

/* Objects at their scene pose, free; character slots for the scene's characters, absent
 * until their bounds are set. */
void pp_world_init(pp_world *world, const pp_scene *scene_or_null);

/* Adds an object (tools, tests, a snowball made at run time). PP_ERR_LIMIT when full,
 * PP_ERR_INVALID_ARGUMENT for a non-finite or non-positive size. */
pp_result pp_world_add_object(pp_world *world, const pp_world_object *object, uint32_t *out_index_or_null);
/* present = false removes the character from ray casts. */
pp_result pp_world_set_character_bounds(pp_world *world, uint32_t slot, const pp_aabb *bounds_or_null);
/* Grab / release: held_by = slot or -1. PP_ERR_INVALID_ARGUMENT for a bad index, or a
 * grab of an object another character holds. */
pp_result pp_world_hold(pp_world *world, uint32_t object, int32_t slot_or_minus_one);
/* Held by slot and carried by its joint, whose world pose is (joint_position,
 * joint_rotation) now: the object keeps its pose relative to it (pp_world_follow).
 * PP_ERR_INVALID_ARGUMENT like pp_world_hold. */
pp_result pp_world_attach(pp_world *world, uint32_t object, int32_t slot, int32_t joint, pp_vec3 joint_position,
                          pp_quat joint_rotation);
/* Moves an attached object with its joint's new world pose. */
void pp_world_follow(pp_world *world, uint32_t object, pp_vec3 joint_position, pp_quat joint_rotation);
/* Lets go and puts it down where it is: upright on its yaw, resting on its support: the
 * highest of the floor, the top of a box under its centre, or the top of a free object
 * it is over (its centre above that object's top, horizontally within that object's
 * radius): then it is centred on it (rests_on; a ball released on top of another stays
 * there, balanced). */
void pp_world_put_down(pp_world *world, uint32_t object);
/* Lets go with a velocity (a throw): it flies (gravity 9.81 m/s^2, no drag, no spin)
 * until pp_world_step lands it on its support (as pp_world_put_down); the sides and
 * undersides of boxes stop it (it bounces back with 0.3 of the speed into the side, and
 * never passes through). PP_ERR_INVALID_ARGUMENT for a bad index or a non-finite velocity. */
pp_result pp_world_throw(pp_world *world, uint32_t object, pp_vec3 velocity);
/* Advances what moves by itself: thrown objects fly and land; an object whose support
 * went away (held, thrown, rolled from under it) falls. dt > 0. The host calls it once per
 * frame, after the characters' updates. */
void pp_world_step(pp_world *world, float dt);

/* A stack of objects resting on each other (pp_world_find_stacks): the bottom one on the
 * floor (or a box), each next one resting on the one before. Two or three snowballs,
 * optionally with a head (a prop, or a smaller snowball as a fourth) on top, make a
 * snowman (pp_world_stack.snowman): the integrator spawns the snowman character from
 * the radii and the base. */
#define PP_WORLD_MAX_STACK 4
typedef struct pp_world_stack {
    uint32_t count;                          /* objects, bottom first */
    uint32_t objects[PP_WORLD_MAX_STACK];
    float radii[PP_WORLD_MAX_STACK];         /* m (a prop head: its bounding radius) */
    pp_vec3 centres[PP_WORLD_MAX_STACK];
    uint32_t ball_count;                     /* snowballs from the bottom up, before any prop */
    bool has_head;                           /* the top is a prop (or the 4th snowball) */
    bool snowman;                            /* ball_count 2 or 3 (and nothing but a head above) */
    pp_vec3 base;                            /* the support point under the bottom ball */
    float height;                            /* m, base to the top of the top object */
} pp_world_stack;
/* Every stack of at least two objects, bottom index order; at most cap written,
 * *out_count the number found (may exceed cap). */
void pp_world_find_stacks(const pp_world *world, pp_world_stack *out, uint32_t cap, uint32_t *out_count);

/* The phone's own grab (paper 3.1): the MotionStick pointing at an object grabs it; the
 * object keeps its distance and rotation to the phone, and the stick shortens on contact
 * with the floor and the boxes (pp_world_shorten_segment, the object's half height of
 * clearance), never passing through them; let go, it is put down (pp_world_put_down: on
 * the floor, a box, or the object under it - stacking). An object the phone holds has
 * held_by PP_WORLD_PHONE. The host calls begin on a touch down that the character's stick
 * did not take, move every frame while touching, end on the touch up. */
#define PP_WORLD_PHONE PP_WORLD_MAX_CHARACTERS
/* held_by of a ball that is a living snowman's body (runtime/character/pp_snowmen.h): not
 * free (no query, stack, grab or step sees it), held by no character's slot (no one's
 * `holding`); its host moves it with the snowman's pose. */
#define PP_WORLD_BODY (PP_WORLD_MAX_CHARACTERS + 1)
typedef struct pp_world_grab {
    int32_t object;            /* -1: holds nothing */
    pp_vec3 offset;            /* the object's centre in the phone's frame at the grab */
    pp_quat rotation;          /* its rotation in the phone's frame */
    bool shortened;            /* the last move met the floor or a box */
} pp_world_grab;
/* Casts the ray from the phone (forward: the pointing direction in the phone's frame,
 * e.g. (0, 0, -1)) up to max_distance; the first thing it meets being a free object, the
 * phone holds it (PP_OK, out->object its index). Anything else: PP_ERR_NOT_FOUND, out->object
 * -1. PP_ERR_INVALID_ARGUMENT for non-finite poses. */
pp_result pp_world_grab_begin(pp_world *world, pp_vec3 phone_position, pp_quat phone_orientation, pp_vec3 forward,
                              float max_distance, pp_world_grab *out);
void pp_world_grab_move(pp_world *world, pp_world_grab *grab, pp_vec3 phone_position, pp_quat phone_orientation);
void pp_world_grab_end(pp_world *world, pp_world_grab *grab);
/* Rolls a free snowball on the floor by the horizontal displacement (its y is ignored):
 * without slipping, growing with the distance rolled.
 *   Growth law: the ball picks up the snow under its contact strip, whose width grows with
 *   the ball (w ~ r), so dV/ds = 4 pi r^2 dr/ds ~ r: r dr/ds is constant and r^2 grows
 *   linearly with the distance, r(s)^2 = r0^2 + growth * s, capped at max_radius (a real
 *   ball gets too heavy to push; the cap keeps the radius bounded).
 *   No slipping: the rotation angle is the integral of ds / r(s), in closed form
 *   2 (r1 - r0) / growth while it grows, plus the distance / max_radius once capped; the
 *   axis is up x direction. The centre rises with the radius (resting on the floor).
 *   A box's side stops the ball (it is pushed out of the box: it never goes through).
 * PP_ERR_INVALID_ARGUMENT for a bad index, a prop, a held ball or a non-finite input. */
pp_result pp_world_roll(pp_world *world, uint32_t object, pp_vec3 displacement);
/* A body standing at centre (a circle of radius on the floor, a character's) pushes the
 * free objects it overlaps straight out of it: a snowball is rolled (pp_world_roll: it
 * turns and grows), a prop slides (and stops at box sides). Only objects on the floor
 * with nothing on them are moved (a box top, a stack, a held or flying one stays); slot:
 * the pushing character's objects (held_by == slot) are left alone, -1 for none.
 * PP_ERR_INVALID_ARGUMENT for a non-finite centre or radius <= 0. */
pp_result pp_world_push_out(pp_world *world, pp_vec3 centre, float radius, int32_t slot);
/* Sets the stick's floor_y, boxes and box_count to the world's (the rest untouched). */
void pp_world_fill_stick_desc(const pp_world *world, pp_stick_desc *desc);
/* World position of an object's grab point. */
pp_vec3 pp_world_object_grab_point(const pp_world_object *object);

typedef struct pp_world_nearest {
    int32_t object;            /* index, -1 when none */
    pp_object_kind kind;       /* PP_OBJECT_NONE when none */
    float distance;            /* m, horizontal, point to the object's surface (0 inside its
                                  footprint); PP_WORLD_FAR when none */
    pp_vec3 direction;         /* unit, horizontal, point -> object centre (0 when none or
                                  right above it) */
    float size;                /* m: sphere radius, box bounding radius */
    float height;              /* m: the grab point above the floor */
    pp_vec3 grab_point;        /* world */
} pp_world_nearest;

/* The nearest free object (held_by < 0) to point, by horizontal distance to its surface
 * (ties: the lower index). */
pp_result pp_world_nearest_object(const pp_world *world, pp_vec3 point, pp_world_nearest *out);

typedef enum pp_world_hit_kind {
    PP_WORLD_HIT_NONE = 0, PP_WORLD_HIT_FLOOR, PP_WORLD_HIT_BOX, PP_WORLD_HIT_OBJECT, PP_WORLD_HIT_CHARACTER
} pp_world_hit_kind;

typedef struct pp_world_hit {
    pp_world_hit_kind kind;
    int32_t index;             /* box, object or character slot; -1 for floor / none */
    float distance;            /* along the unit ray; max_distance when none */
    pp_vec3 point;
} pp_world_hit;

/* The first thing the ray origin + t dir (dir normalised here), t in [0, max_distance],
 * meets. Like the stick, a box, sphere or character bounds that contains origin is
 * ignored (the phone is inside it); the floor counts only from above. Objects are
 * tested in their own frame (box props rotate). */
pp_result pp_world_ray_cast(const pp_world *world, pp_vec3 origin, pp_vec3 dir, float max_distance,
                            pp_world_hit *out);

typedef struct pp_world_segment {
    pp_vec3 end;               /* to, or where the segment stops before a contact */
    bool shortened;
    pp_world_hit_kind contact; /* FLOOR or BOX when shortened, else NONE */
    int32_t box;               /* the box, -1 otherwise */
} pp_world_segment;

/* from -> to stopped clearance (>= 0) before the floor or a box, never nearer than
 * min_length (> 0) to from; end.y is then kept on or above the floor (pp_stick's rule). */
pp_result pp_world_shorten_segment(const pp_world *world, pp_vec3 from, pp_vec3 to, float clearance, float min_length,
                                   pp_world_segment *out);

/* What the state machine reads about the world (pp_sm.h PP_SM_VAR_OBJECT_* ...). */
typedef struct pp_world_context {
    float object_distance;     /* m, horizontal, root to the nearest free object's surface */
    float object_bearing;      /* degrees in (-180, 180]: the object's direction relative to
                                  the facing, counter-clockwise seen from above (+90: on the
                                  character's left, +X when it faces +Z); 0 when none */
    float object_height;       /* m, its grab point above the floor */
    float object_size;         /* m, radius (box: bounding radius) */
    pp_object_kind object_kind;
    bool holding;              /* an object has held_by == this character's slot */
    bool box_contact;          /* the character's bounds within PP_WORLD_CONTACT_GAP of a box */
} pp_world_context;

/* world_or_null NULL (no world): nothing near (distance PP_WORLD_FAR, kind none, the rest
 * 0, false). slot < 0: a character the world does not know (holds nothing). bounds_or_null
 * NULL: no box contact. */
void pp_world_character_context(const pp_world *world_or_null, int32_t slot, pp_vec3 root, float yaw,
                                const pp_aabb *bounds_or_null, pp_world_context *out);
/* Writes the context into a pp_sm_instance's vars (the PP_SM_VAR_* world slots). */
void pp_world_context_write(const pp_world_context *context, float *sm_vars);

#ifdef __cplusplus
}
#endif
#endif /* PP_WORLD_H */
