/* pp_scene.h: the scene content file (issue 14): floor, static boxes, manipulable objects,
 * characters. The immutable *data* a pp_world (pp_world.h) is made from.
 *
 * The text (version 1; schema: schemas/scene.schema.json; the default scene:
 * content/scenes/snow.scene.yaml). Units: metres, degrees for yaw (about +Y, 0 faces +Z,
 * counter-clockwise seen from above), +Y up.
 *   version: 1                          # required
 *   name: snow                          # optional identifier
 *   description: "..."                  # optional, anywhere a map is
 *   floor: {y: 0}                       # optional, default y = 0
 *   boxes:                              # optional: static obstacles, axis-aligned
 *     table: {min: [1, 0, -0.4], max: [2.2, 0.75, 0.4]}
 *   objects:                            # optional: what characters grab and pick up
 *     ball_a: {kind: snowball, position: [1, 0.2, 1], radius: 0.2, max_radius: 0.6}
 *     cup:    {kind: prop, shape: box, size: [0.1, 0.12, 0.1], position: [1.5, 0.81, 0],
 *              yaw: 30, grab: [0, 0.06, 0]}
 *     toy:    {kind: prop, shape: sphere, radius: 0.08, position: [0, 0.08, 2]}
 *   characters:                         # optional
 *     puppet: {pack: ../../build/demo/puppet.pack, state_machine: ../puppet/puppet.sm.yaml,
 *              position: [0, 0], yaw: 0}
 *   Names (the keys under boxes, objects, characters) are identifiers (letters, digits,
 *   '_', at most 63), unique within their map. Object keys:
 *     kind        snowball | prop (required)
 *     position    [x, y, z] centre (required); the object must not start below the floor
 *     radius      snowball and sphere prop (required for them), (0, 10] m
 *     max_radius  snowball only, the bound of its growth, [radius, 10] m, default
 *                 max(radius, 0.6)
 *     growth      snowball only, m^2 of r^2 per m rolled, [0, 1], default 0.03
 *                 (pp_world_roll: r = sqrt(r0^2 + growth * distance) up to max_radius)
 *     shape       prop only: box | sphere (required for props)
 *     size        box prop only: full extents [x, y, z], each (0, 20] m (required)
 *     yaw         props only, degrees, [-360, 360], default 0
 *     grab        props only: the grab point in the object's frame, default its centre
 *                 [0, 0, 0]; must lie in the object (1 mm tolerance). A snowball is
 *                 grabbed anywhere on its surface.
 *   Character keys: pack and state_machine (paths, required, resolved against the scene
 *   file's directory by pp_scene_resolve_path), position [x, z] on the floor (required),
 *   yaw (degrees, default 0).
 *   snowman:                            # optional: the character a stack of balls becomes
 *     pack: ../../build/demo/snowman.pack        # required, the snowman pack (path as above)
 *     state_machine: ../puppet/puppet.sm.yaml    # required
 *     objects: 3                        # the stack that comes alive: 2, 3 (default) or 4
 *                                       # objects (pp_world_find_stacks' snowman with at
 *                                       # least this many: two balls and a head by default)
 *     wake: 0.5                         # s the complete stack stands untouched, [0, 60]
 *   (runtime/character/pp_snowmen.h spawns it: pp_snowman_from_stack's scale and place.)
 *   Coordinates are within [-10000, 10000].
 *
 * Errors ("file:line:col: error: ...", codes stable, like pp_sm and the bake manifest)
 *   PP_ERR_PARSE     YAML syntax, a second document, YAML tags
 *   PP_ERR_SCHEMA    unknown key (with its key path and "did you mean"), missing key,
 *                    wrong type (a map where a list is expected, a quoted number, ...),
 *                    non-finite number (.nan, .inf), value out of range, a box with
 *                    min > max, an object below the floor, a grab point outside its prop,
 *                    a key of another kind or shape (size on a snowball)
 *   PP_ERR_VERSION   version is not 1
 *   PP_ERR_LIMIT     more than PP_SCENE_MAX_* boxes, objects or characters; a path longer
 *                    than PP_SCENE_PATH_MAX - 1; text larger than PP_SCENE_MAX_TEXT
 *   PP_ERR_IO        unreadable file;  PP_ERR_OUT_OF_MEMORY
 *
 * Ownership and threading
 *   A pp_scene is one allocation from desc.allocator (fixed-size tables, no pointers
 *   into the text), immutable after load: share it between worlds and threads. Loading
 *   also uses libyaml's parse buffers (libc). Destroy with pp_scene_destroy.
 *
 * Usage
 *   pp_scene *scene; pp_diag d = {0};
 *   if (pp_scene_load_file("content/scenes/snow.scene.yaml", NULL, &scene, &d)) puts(d.message);
 *   pp_world world; pp_world_init(&world, scene);     (pp_world.h)
 *   ...; pp_scene_destroy(scene);
 */
#ifndef PP_SCENE_H
#define PP_SCENE_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_stick.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_SCENE_FORMAT_VERSION 1
#define PP_SCENE_MAX_BOXES 64
#define PP_SCENE_MAX_OBJECTS 64
#define PP_SCENE_MAX_CHARACTERS 8
#define PP_SCENE_NAME_MAX 64           /* bytes including the NUL */
#define PP_SCENE_PATH_MAX 256          /* bytes including the NUL */
#define PP_SCENE_MAX_TEXT (1u << 20)
#define PP_SCENE_MAX_COORD 10000.0f
#define PP_SNOWBALL_DEFAULT_MAX_RADIUS 0.6f
#define PP_SNOWBALL_DEFAULT_GROWTH 0.03f     /* m^2 per m: 0.2 -> 0.5 m in 7 m rolled */

typedef enum pp_object_kind {
    PP_OBJECT_NONE = 0,        /* "no object" in queries */
    PP_OBJECT_SNOWBALL = 1,
    PP_OBJECT_PROP = 2,
    PP_OBJECT_KIND_COUNT_
} pp_object_kind;
const char *pp_object_kind_name(pp_object_kind kind);   /* "none", "snowball", "prop"; NULL out of range */

typedef enum pp_prop_shape { PP_SHAPE_SPHERE = 0, PP_SHAPE_BOX = 1 } pp_prop_shape;

typedef struct pp_scene_object {
    char name[PP_SCENE_NAME_MAX];
    pp_object_kind kind;
    pp_prop_shape shape;       /* a snowball is a sphere */
    pp_vec3 position;          /* centre, world */
    float yaw;                 /* radians (the file says degrees) */
    float radius;              /* sphere shapes */
    float max_radius;          /* snowball growth bound (= radius for props) */
    float growth;              /* snowball: m^2 of r^2 per m rolled (0 for props) */
    pp_vec3 half_extents;      /* box props (size / 2) */
    pp_vec3 grab;              /* grab point in the object's frame */
} pp_scene_object;

typedef struct pp_scene_character {
    char name[PP_SCENE_NAME_MAX];
    char pack[PP_SCENE_PATH_MAX];           /* as written (relative to the scene file) */
    char state_machine[PP_SCENE_PATH_MAX];
    pp_vec3 position;          /* y = the floor */
    float yaw;                 /* radians */
} pp_scene_character;

#define PP_SCENE_SNOWMAN_DEFAULT_OBJECTS 3u
#define PP_SCENE_SNOWMAN_DEFAULT_WAKE 0.5f
typedef struct pp_scene_snowman {
    bool present;              /* the scene has a snowman key */
    char pack[PP_SCENE_PATH_MAX];           /* as written (relative to the scene file) */
    char state_machine[PP_SCENE_PATH_MAX];
    uint32_t objects;          /* 2..4: the stack size that comes alive */
    float wake;                /* s */
} pp_scene_snowman;

typedef struct pp_scene {
    pp_allocator allocator;
    char name[PP_SCENE_NAME_MAX];
    char dir[PP_SCENE_PATH_MAX];            /* the scene file's directory ("" in memory) */
    float floor_y;
    uint32_t box_count, object_count, character_count;
    pp_aabb boxes[PP_SCENE_MAX_BOXES];      /* contiguous: usable as pp_stick_desc.boxes */
    char box_names[PP_SCENE_MAX_BOXES][PP_SCENE_NAME_MAX];
    pp_scene_object objects[PP_SCENE_MAX_OBJECTS];
    pp_scene_character characters[PP_SCENE_MAX_CHARACTERS];
    pp_scene_snowman snowman;
} pp_scene;

typedef struct pp_scene_desc {
    pp_allocator allocator;    /* zero = libc */
} pp_scene_desc;

/* file names the text in messages (NULL = "<memory>"); paths in it resolve against
 * file's directory. */
pp_result pp_scene_load_memory(const char *text, size_t size, const char *file, const pp_scene_desc *desc_or_null,
                               pp_scene **out_scene, pp_diag *diag);
pp_result pp_scene_load_file(const char *path, const pp_scene_desc *desc_or_null, pp_scene **out_scene,
                             pp_diag *diag);
void pp_scene_destroy(pp_scene *scene);

/* -1 when absent. */
int32_t pp_scene_find_object(const pp_scene *scene, const char *name);
int32_t pp_scene_find_box(const pp_scene *scene, const char *name);
int32_t pp_scene_find_character(const pp_scene *scene, const char *name);

/* A path of the scene (pack, state_machine, the snowman's) joined to the scene's directory unless it
 * is absolute. PP_ERR_LIMIT when it does not fit in cap (buf then holds ""). */
pp_result pp_scene_resolve_path(const pp_scene *scene, const char *path, char *buf, size_t cap);

#ifdef __cplusplus
}
#endif
#endif /* PP_SCENE_H */
