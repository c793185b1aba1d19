/* test_world.c: the world instance and its queries (runtime/world/pp_world.h): nearest
 * object, ray cast (what the phone points at), segment shortening (the stick's rule), the
 * state machine's world context; figures computed by hand in the comments. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pp_sm.h"
#include "pp_test.h"
#include "pp_world.h"

/* A table (x 1..2, top at 0.75), a snowball r 0.2 at (-1, 0.2, 0), a box prop 0.4 x 0.2 x
 * 0.2 turned 90 degrees at (0, 0.1, 2) (its long side along z once turned), grabbed 0.1
 * above its centre, a sphere prop r 0.1 on the table at (1.5, 0.85, 0). */
static const char scene_text[] =
    "version: 1\n"
    "boxes:\n"
    "  table: {min: [1, 0, -0.5], max: [2, 0.75, 0.5]}\n"
    "objects:\n"
    "  ball: {kind: snowball, position: [-1, 0.2, 0], radius: 0.2}\n"
    "  brick: {kind: prop, shape: box, size: [0.4, 0.2, 0.2], position: [0, 0.1, 2], yaw: 90, grab: [0, 0.1, 0]}\n"
    "  cup: {kind: prop, shape: sphere, radius: 0.1, position: [1.5, 0.85, 0]}\n"
    "characters:\n"
    "  puppet: {pack: p.pack, state_machine: p.sm.yaml, position: [0, 0]}\n";

static pp_scene *load(void) {
    pp_scene *s = NULL;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_scene_load_memory(scene_text, sizeof scene_text - 1, "w.yaml", NULL, &s, &d) == PP_OK, "%s",
                 d.message);
    return s;
}

static void test_init(void) {
    pp_scene *s = load();
    if (!s) return;
    pp_world w;
    pp_world_init(&w, s);
    PP_CHECK_EQ_INT(w.object_count, 3);
    PP_CHECK_EQ_INT(w.box_count, 1);
    PP_CHECK(w.boxes == s->boxes);
    PP_CHECK_EQ_INT(w.character_count, 1);
    PP_CHECK(!w.character_present[0]);
    for (uint32_t i = 0; i < w.object_count; ++i) PP_CHECK_EQ_INT(w.objects[i].held_by, -1);
    /* the brick's grab point: 0.1 above its centre, whatever its yaw */
    pp_vec3 g = pp_world_object_grab_point(&w.objects[1]);
    PP_CHECK_NEAR(g.x, 0.0, 1e-6);
    PP_CHECK_NEAR(g.y, 0.2, 1e-6);
    PP_CHECK_NEAR(g.z, 2.0, 1e-6);
    pp_world empty;
    pp_world_init(&empty, NULL);
    PP_CHECK_EQ_INT(empty.object_count + empty.box_count + empty.character_count, 0);
    pp_world_nearest n;
    PP_CHECK(pp_world_nearest_object(&empty, pp_v3(0, 0, 0), &n) == PP_OK);
    PP_CHECK_EQ_INT(n.object, -1);
    PP_CHECK_NEAR(n.distance, PP_WORLD_FAR, 0.0);
    pp_scene_destroy(s);
}

static void test_nearest(void) {
    pp_scene *s = load();
    if (!s) return;
    pp_world w;
    pp_world_init(&w, s);
    pp_world_nearest n;
    /* from the origin: ball 1 - 0.2 = 0.8; brick turned: its half extent along z is 0.2,
     * 2 - 0.2 = 1.8; cup 1.5 - 0.1 = 1.4 */
    PP_CHECK(pp_world_nearest_object(&w, pp_v3(0, 0, 0), &n) == PP_OK);
    PP_CHECK_EQ_INT(n.object, 0);
    PP_CHECK_EQ_INT(n.kind, PP_OBJECT_SNOWBALL);
    PP_CHECK_NEAR(n.distance, 0.8, 1e-6);
    PP_CHECK_NEAR(n.direction.x, -1.0, 1e-6);
    PP_CHECK_NEAR(n.direction.z, 0.0, 1e-6);
    PP_CHECK_NEAR(n.size, 0.2, 1e-6);
    PP_CHECK_NEAR(n.height, 0.2, 1e-6);   /* a snowball's grab point is its centre */
    /* held objects are not candidates */
    PP_CHECK(pp_world_hold(&w, 0, 0) == PP_OK);
    PP_CHECK(pp_world_nearest_object(&w, pp_v3(0, 0, 0), &n) == PP_OK);
    PP_CHECK_EQ_INT(n.object, 2);
    PP_CHECK_NEAR(n.distance, 1.4, 1e-6);
    PP_CHECK_NEAR(n.height, 0.85, 1e-6);
    PP_CHECK(pp_world_hold(&w, 0, 1) == PP_ERR_INVALID_ARGUMENT);   /* slot 0 holds it */
    PP_CHECK(pp_world_hold(&w, 0, -1) == PP_OK);
    /* the brick's footprint, turned 90 degrees: 0.2 wide along x, 0.4 long along z.
     * From (0.5, 0, 2): 0.5 - 0.1 = 0.4; from (0, 0, 2.5): 0.5 - 0.2 = 0.3 */
    const pp_vec3 side = pp_v3(0.5f, 0, 2), end = pp_v3(0, 0, 2.5f);
    PP_CHECK(pp_world_nearest_object(&w, side, &n) == PP_OK);
    PP_CHECK_EQ_INT(n.object, 1);
    PP_CHECK_NEAR(n.distance, 0.4, 1e-5);
    PP_CHECK_NEAR(n.size, sqrt(0.2 * 0.2 + 0.1 * 0.1 + 0.1 * 0.1), 1e-6);
    PP_CHECK(pp_world_nearest_object(&w, end, &n) == PP_OK);
    PP_CHECK_NEAR(n.distance, 0.3, 1e-5);
    /* inside the footprint */
    PP_CHECK(pp_world_nearest_object(&w, pp_v3(-1.05f, 3, 0), &n) == PP_OK);
    PP_CHECK_EQ_INT(n.object, 0);
    PP_CHECK_NEAR(n.distance, 0.0, 0.0);
    PP_CHECK(pp_world_nearest_object(&w, pp_v3(NAN, 0, 0), &n) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(n.object, -1);
    pp_scene_destroy(s);
}

static void test_ray_cast(void) {
    pp_scene *s = load();
    if (!s) return;
    pp_world w;
    pp_world_init(&w, s);
    pp_world_hit h;
    /* along +x at the ball's centre height from x = -3: the ball's surface at x = -1.2 */
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(-3, 0.2f, 0), pp_v3(2, 0, 0), 20, &h) == PP_OK);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_OBJECT);
    PP_CHECK_EQ_INT(h.index, 0);
    PP_CHECK_NEAR(h.distance, 1.8, 1e-5);
    PP_CHECK_NEAR(h.point.x, -1.2, 1e-5);
    /* above the ball (y = 0.5) the same ray meets the table's side at x = 1 */
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(-3, 0.5f, 0), pp_v3(1, 0, 0), 20, &h) == PP_OK);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_BOX);
    PP_CHECK_EQ_INT(h.index, 0);
    PP_CHECK_NEAR(h.distance, 4.0, 1e-5);
    /* at y = 0.85 it meets the cup on the table, 1.5 - 0.1 = 1.4 from x = 0 */
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(0, 0.85f, 0), pp_v3(1, 0, 0), 20, &h) == PP_OK);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_OBJECT);
    PP_CHECK_EQ_INT(h.index, 2);
    PP_CHECK_NEAR(h.distance, 1.4, 1e-5);
    /* the phone looking down 45 degrees from (0, 1, -2) towards -z: the floor at 1 / cos 45 */
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(0, 1, -2), pp_v3(0, -1, -1), 20, &h) == PP_OK);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_FLOOR);
    PP_CHECK_EQ_INT(h.index, -1);
    PP_CHECK_NEAR(h.distance, sqrt(2.0), 1e-5);
    PP_CHECK_NEAR(h.point.y, 0.0, 1e-5);
    /* the brick turned 90 degrees: unturned it would span x in [-0.2, 0.2]; turned, x in
     * [-0.1, 0.1]. A ray down z at x = 0.15 misses it (and ends on nothing) */
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(0.15f, 0.1f, 0.5f), pp_v3(0, 0, 1), 5, &h) == PP_OK);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_NONE);
    PP_CHECK_NEAR(h.distance, 5.0, 0.0);
    /* ... and at x = 0.05 hits its end face at z = 2 - 0.2 */
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(0.05f, 0.1f, 0.5f), pp_v3(0, 0, 1), 5, &h) == PP_OK);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_OBJECT);
    PP_CHECK_EQ_INT(h.index, 1);
    PP_CHECK_NEAR(h.distance, 1.3, 1e-5);
    /* a character's bounds, nearer than the table */
    const pp_aabb body = {{0.3f, 0, -0.3f}, {0.7f, 1.8f, 0.3f}};
    PP_CHECK(pp_world_set_character_bounds(&w, 0, &body) == PP_OK);
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(-3, 0.5f, 0), pp_v3(1, 0, 0), 20, &h) == PP_OK);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_CHARACTER);
    PP_CHECK_EQ_INT(h.index, 0);
    PP_CHECK_NEAR(h.distance, 3.3, 1e-5);
    /* from inside the character, it is ignored (the phone is inside it), like the stick's boxes */
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(0.5f, 0.5f, 0), pp_v3(1, 0, 0), 20, &h) == PP_OK);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_BOX);
    PP_CHECK_NEAR(h.distance, 0.5, 1e-5);
    PP_CHECK(pp_world_set_character_bounds(&w, 0, NULL) == PP_OK);
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(-3, 0.5f, 0), pp_v3(1, 0, 0), 20, &h) == PP_OK);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_BOX);
    /* from inside the table: the table is ignored, the cup above is not */
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(1.5f, 0.5f, 0), pp_v3(0, 1, 0), 20, &h) == PP_OK);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_OBJECT);
    PP_CHECK_NEAR(h.distance, 0.25, 1e-5);
    /* bad inputs */
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(0, 1, 0), pp_v3(0, 0, 0), 20, &h) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(h.kind, PP_WORLD_HIT_NONE);
    PP_CHECK(pp_world_ray_cast(&w, pp_v3(0, INFINITY, 0), pp_v3(0, 1, 0), 20, &h) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_world_set_character_bounds(&w, PP_WORLD_MAX_CHARACTERS, &body) == PP_ERR_INVALID_ARGUMENT);
    pp_scene_destroy(s);
}

/* The world's segment rule is the stick's: a held stick pointing at the table stops where
 * pp_world_shorten_segment stops. */
static void test_shorten(void) {
    pp_scene *s = load();
    if (!s) return;
    pp_world w;
    pp_world_init(&w, s);
    pp_world_segment seg;
    /* from (0, 0.5, 0) to (3, 0.5, 0): the table's side at x = 1, 5 cm clearance */
    PP_CHECK(pp_world_shorten_segment(&w, pp_v3(0, 0.5f, 0), pp_v3(3, 0.5f, 0), 0.05f, 0.05f, &seg) == PP_OK);
    PP_CHECK(seg.shortened);
    PP_CHECK_EQ_INT(seg.contact, PP_WORLD_HIT_BOX);
    PP_CHECK_EQ_INT(seg.box, 0);
    PP_CHECK_NEAR(seg.end.x, 0.95, 1e-5);
    /* into the floor: from (0, 1, 0) to (0, -1, 2) meets y = 0 at z = 1 */
    PP_CHECK(pp_world_shorten_segment(&w, pp_v3(0, 1, 0), pp_v3(0, -1, 2), 0.0f, 0.05f, &seg) == PP_OK);
    PP_CHECK(seg.shortened);
    PP_CHECK_EQ_INT(seg.contact, PP_WORLD_HIT_FLOOR);
    PP_CHECK_NEAR(seg.end.z, 1.0, 1e-5);
    PP_CHECK_NEAR(seg.end.y, 0.0, 1e-5);
    /* nothing in the way */
    PP_CHECK(pp_world_shorten_segment(&w, pp_v3(0, 1, 0), pp_v3(0, 1.5f, -2), 0.05f, 0.05f, &seg) == PP_OK);
    PP_CHECK(!seg.shortened);
    PP_CHECK_EQ_INT(seg.contact, PP_WORLD_HIT_NONE);
    PP_CHECK_NEAR(seg.end.z, -2.0, 0.0);
    /* never nearer than min_length */
    PP_CHECK(pp_world_shorten_segment(&w, pp_v3(0.98f, 0.5f, 0), pp_v3(3, 0.5f, 0), 0.05f, 0.1f, &seg) == PP_OK);
    PP_CHECK_NEAR(seg.end.x, 1.08, 1e-5);
    PP_CHECK(pp_world_shorten_segment(&w, pp_v3(0, 0.5f, 0), pp_v3(3, 0.5f, 0), -1.0f, 0.1f, &seg) ==
             PP_ERR_INVALID_ARGUMENT);

    /* the stick, holding a character and carried towards the table, ends where the world says */
    pp_stick st;
    pp_stick_desc d;
    memset(&d, 0, sizeof d);
    d.floor_y = w.floor_y;
    d.boxes = w.boxes;
    d.box_count = w.box_count;
    d.clearance = 0.05f;
    d.filter.disabled = true;   /* raw samples; the other filter values take their defaults */
    PP_CHECK(pp_stick_init(&st, &d) == PP_OK);
    /* phone at (0, 0.5, 0) looking down +x (phone forward -z turned -90 degrees about y) */
    const pp_quat look_x = pp_quat_axis_angle(pp_v3(0, 1, 0), -PP_PI / 2.0f);
    const pp_stick_character ch = {{{0.4f, 0.0f, -0.2f}, {0.8f, 1.0f, 0.2f}}, {0.6f, 0.5f, 0.0f}, pp_quat_identity()};
    pp_stick_output o;
    PP_CHECK(pp_stick_update(&st, &(pp_phone_sample){0.0, {0, 0.5f, 0}, look_x, true}, &ch, &o, NULL) == PP_OK);
    PP_CHECK(o.grabbed);
    /* 0.2 m forward: the anchor at x = 0.8, nothing in the way */
    PP_CHECK(pp_stick_update(&st, &(pp_phone_sample){0.1, {0.2f, 0.5f, 0}, look_x, true}, &ch, &o, NULL) == PP_OK);
    PP_CHECK(pp_world_shorten_segment(&w, pp_v3(0.2f, 0.5f, 0), pp_v3(0.8f, 0.5f, 0), 0.05f, st.desc.min_length, &seg) ==
             PP_OK);
    PP_CHECK(!o.shortened && !seg.shortened);
    PP_CHECK(pp_stick_update(&st, &(pp_phone_sample){0.2, {0.7f, 0.5f, 0}, look_x, true}, &ch, &o, NULL) == PP_OK);
    PP_CHECK(pp_world_shorten_segment(&w, pp_v3(0.7f, 0.5f, 0), pp_v3(1.3f, 0.5f, 0), 0.05f, st.desc.min_length, &seg) ==
             PP_OK);
    /* 0.7 m forward: the anchor would be at x = 1.3, inside the table */
    PP_CHECK(o.shortened && seg.shortened);
    PP_CHECK_NEAR(o.target.x, seg.end.x, 1e-6);
    PP_CHECK_NEAR(o.target.x, 0.95, 1e-5);
    pp_scene_destroy(s);
}

static void test_context(void) {
    pp_scene *s = load();
    if (!s) return;
    pp_world w;
    pp_world_init(&w, s);
    pp_world_context c;
    /* no world: nothing near, finite values (a non-finite one would send the machine to its default) */
    pp_world_character_context(NULL, 0, pp_v3(0, 0, 0), 0.0f, NULL, &c);
    PP_CHECK_NEAR(c.object_distance, PP_WORLD_FAR, 0.0);
    PP_CHECK_EQ_INT(c.object_kind, PP_OBJECT_NONE);
    PP_CHECK(!c.holding && !c.box_contact);
    /* the ball at (-1, 0, 0) from the origin: facing +z (yaw 0), -x is on the right: -90 */
    pp_world_character_context(&w, 0, pp_v3(0, 0, 0), 0.0f, NULL, &c);
    PP_CHECK_NEAR(c.object_distance, 0.8, 1e-6);
    PP_CHECK_NEAR(c.object_bearing, -90.0, 1e-4);
    PP_CHECK_EQ_INT(c.object_kind, PP_OBJECT_SNOWBALL);
    PP_CHECK_NEAR(c.object_size, 0.2, 1e-6);
    PP_CHECK_NEAR(c.object_height, 0.2, 1e-6);
    /* facing -x (yaw -90 deg): straight ahead; facing +x: behind (180) */
    pp_world_character_context(&w, 0, pp_v3(0, 0, 0), -PP_PI / 2.0f, NULL, &c);
    PP_CHECK_NEAR(c.object_bearing, 0.0, 1e-4);
    pp_world_character_context(&w, 0, pp_v3(0, 0, 0), PP_PI / 2.0f, NULL, &c);
    PP_CHECK_NEAR(fabs(c.object_bearing), 180.0, 1e-4);
    /* facing +z from (-1, 0, -1): the ball straight ahead */
    pp_world_character_context(&w, 0, pp_v3(-1, 0, -1), 0.0f, NULL, &c);
    PP_CHECK_NEAR(c.object_bearing, 0.0, 1e-4);
    /* from (-2, 0, 0) facing +z, the ball at +x: on the left, +90 */
    pp_world_character_context(&w, 0, pp_v3(-2, 0, 0), 0.0f, NULL, &c);
    PP_CHECK_NEAR(c.object_bearing, 90.0, 1e-4);
    /* holding */
    PP_CHECK(pp_world_hold(&w, 2, 0) == PP_OK);
    pp_world_character_context(&w, 0, pp_v3(0, 0, 0), 0.0f, NULL, &c);
    PP_CHECK(c.holding);
    pp_world_character_context(&w, 1, pp_v3(0, 0, 0), 0.0f, NULL, &c);
    PP_CHECK(!c.holding);
    pp_world_character_context(&w, -1, pp_v3(0, 0, 0), 0.0f, NULL, &c);
    PP_CHECK(!c.holding);
    /* box contact: bounds 1 cm from the table's side touch it, 5 cm do not */
    const pp_aabb touching = {{0.59f, 0, -0.2f}, {0.99f, 1.8f, 0.2f}}, apart = {{0.55f, 0, -0.2f}, {0.95f, 1.8f, 0.2f}};
    pp_world_character_context(&w, 0, pp_v3(0.8f, 0, 0), 0.0f, &touching, &c);
    PP_CHECK(c.box_contact);
    pp_world_character_context(&w, 0, pp_v3(0.8f, 0, 0), 0.0f, &apart, &c);
    PP_CHECK(!c.box_contact);
    /* into the machine's context */
    float vars[PP_SM_MAX_VARS];
    memset(vars, 0, sizeof vars);
    pp_world_character_context(&w, 0, pp_v3(0.8f, 0, 0), 0.0f, &touching, &c);
    pp_world_context_write(&c, vars);
    PP_CHECK_NEAR(vars[PP_SM_VAR_OBJECT_DISTANCE], c.object_distance, 0.0);
    PP_CHECK_NEAR(vars[PP_SM_VAR_OBJECT_BEARING], c.object_bearing, 0.0);
    PP_CHECK_NEAR(vars[PP_SM_VAR_OBJECT_HEIGHT], c.object_height, 0.0);
    PP_CHECK_NEAR(vars[PP_SM_VAR_OBJECT_SIZE], c.object_size, 0.0);
    PP_CHECK_NEAR(vars[PP_SM_VAR_OBJECT_KIND], (float)c.object_kind, 0.0);
    PP_CHECK_NEAR(vars[PP_SM_VAR_HOLDING], 1.0, 0.0);
    PP_CHECK_NEAR(vars[PP_SM_VAR_BOX_CONTACT], 1.0, 0.0);
    pp_scene_destroy(s);
}

/* The machine reads the world: a condition over the new variables compiles and fires. */
static void test_machine_reads_world(void) {
    static const char text[] =
        "version: 1\n"
        "default: walk\n"
        "states:\n"
        "  walk: {logic: locomotion}\n"
        "  pick: {logic: clip, params: {clip: pick_up}}\n"
        "transitions:\n"
        "  - {from: walk, to: pick, when: \"!holding && object_kind == 2 && object_distance < 0.3 && abs(object_bearing) < 60 && object_size < 0.3\"}\n"
        "  - {from: pick, to: walk, when: holding || box_contact || object_height > 1}\n";
    pp_sm_def *def = NULL;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_sm_def_load_memory(text, sizeof text - 1, "w.sm.yaml", NULL, &def, &d) == PP_OK, "%s", d.message);
    if (!def) return;
    for (int v = PP_SM_VAR_OBJECT_DISTANCE; v <= PP_SM_VAR_BOX_CONTACT; ++v)
        PP_CHECK_EQ_INT(pp_sm_def_find_var(def, pp_sm_var_name((pp_sm_var)v)), v);
    PP_CHECK(pp_sm_var_type(PP_SM_VAR_HOLDING) == PP_EXPR_BOOL && pp_sm_var_type(PP_SM_VAR_OBJECT_KIND) == PP_EXPR_NUMBER);
    pp_scene *s = load();
    if (s) {
        pp_world w;
        pp_world_init(&w, s);
        pp_sm_instance sm;
        pp_sm_instance_init(&sm, def);
        pp_sm_step st;
        pp_world_context c;
        /* 1 m in front of the cup (facing +x): too far */
        pp_world_character_context(&w, 0, pp_v3(0.4f, 0.75f, 0), PP_PI / 2.0f, NULL, &c);
        pp_world_context_write(&c, sm.vars);
        pp_sm_update(&sm, 0.1f, &st);
        PP_CHECK(!st.changed);
        /* 0.2 m from its surface */
        pp_world_character_context(&w, 0, pp_v3(1.2f, 0.75f, 0), PP_PI / 2.0f, NULL, &c);
        pp_world_context_write(&c, sm.vars);
        pp_sm_update(&sm, 0.1f, &st);
        PP_CHECK(st.changed && st.to == (uint32_t)pp_sm_def_find_state(def, "pick"));
        pp_world_hold(&w, 2, 0);
        pp_world_character_context(&w, 0, pp_v3(1.2f, 0.75f, 0), PP_PI / 2.0f, NULL, &c);
        pp_world_context_write(&c, sm.vars);
        pp_sm_update(&sm, 0.1f, &st);
        PP_CHECK(st.changed && st.to == (uint32_t)pp_sm_def_find_state(def, "walk"));
        pp_scene_destroy(s);
    }
    pp_sm_def_destroy(def);
}

static void test_add_object(void) {
    pp_world w;
    pp_world_init(&w, NULL);
    pp_world_object o;
    memset(&o, 0, sizeof o);
    o.kind = PP_OBJECT_SNOWBALL;
    o.shape = PP_SHAPE_SPHERE;
    o.position = pp_v3(0, 0.3f, 0);
    o.rotation = pp_quat_identity();
    o.radius = o.max_radius = 0.3f;
    o.half_extents = pp_v3(0.3f, 0.3f, 0.3f);
    o.held_by = -1;
    uint32_t idx = 99;
    PP_CHECK(pp_world_add_object(&w, &o, &idx) == PP_OK && idx == 0);
    o.radius = NAN;
    PP_CHECK(pp_world_add_object(&w, &o, &idx) == PP_ERR_INVALID_ARGUMENT);
    o.radius = 0.3f;
    o.max_radius = 0.2f;   /* below the radius */
    PP_CHECK(pp_world_add_object(&w, &o, &idx) == PP_ERR_INVALID_ARGUMENT);
    o.max_radius = 0.3f;
    for (uint32_t i = 1; i < PP_WORLD_MAX_OBJECTS; ++i) PP_CHECK(pp_world_add_object(&w, &o, NULL) == PP_OK);
    PP_CHECK(pp_world_add_object(&w, &o, NULL) == PP_ERR_LIMIT);
    PP_CHECK(pp_world_hold(&w, PP_WORLD_MAX_OBJECTS, 0) == PP_ERR_INVALID_ARGUMENT);
}

/* Rolling (pp_world_roll): r^2 grows linearly with the distance up to max_radius, the
 * rotation is the integral of ds / r (no slipping), the ball stays on the floor. */
static void test_roll(void) {
    pp_world w;
    pp_world_init(&w, NULL);
    w.floor_y = 0.1f;
    pp_world_object o;
    memset(&o, 0, sizeof o);
    o.kind = PP_OBJECT_SNOWBALL;
    o.shape = PP_SHAPE_SPHERE;
    o.position = pp_v3(0, 0.3f, 0);
    o.rotation = pp_quat_identity();
    o.radius = 0.2f;
    o.max_radius = 0.5f;
    o.growth = PP_SNOWBALL_DEFAULT_GROWTH;
    o.half_extents = pp_v3(0.2f, 0.2f, 0.2f);
    o.held_by = -1;
    uint32_t b = 0;
    PP_CHECK(pp_world_add_object(&w, &o, &b) == PP_OK);
    /* 0.2 -> 0.5 m: r^2 from 0.04 to 0.25 at 0.03 m^2/m is 7 m; roll it in 700 steps of 1 cm along +z */
    for (int i = 0; i < 700; ++i) PP_CHECK(pp_world_roll(&w, b, pp_v3(0, 5.0f, 0.01f)) == PP_OK);
    const pp_world_object *r = &w.objects[b];
    PP_CHECK_NEAR(r->radius, 0.5, 2e-4);
    PP_CHECK_NEAR(r->rolled, 7.0, 1e-3);
    PP_CHECK_NEAR(r->position.z, 7.0, 1e-3);
    PP_CHECK_NEAR(r->position.y, 0.1 + r->radius, 1e-6);   /* on the floor, y of the displacement ignored */
    PP_CHECK_NEAR(r->half_extents.x, r->radius, 0.0);
    /* no slipping: the angle about +x is the integral of ds / r(s), midpoint rule, 70000 steps */
    double expect = 0.0;
    for (int i = 0; i < 70000; ++i) {
        const double s = (i + 0.5) * 1e-4;
        expect += 1e-4 / sqrt(0.04 + 0.03 * s);
    }
    const pp_quat q = pp_quat_axis_angle(pp_v3(1, 0, 0), (float)fmod(expect, 2.0 * 3.14159265358979));
    PP_CHECK_MSG(fabsf(pp_quat_dot(q, r->rotation)) > 1.0f - 1e-5f, "rotation off: expected %.4f rad about +x", expect);
    printf("roll 0.2 -> %.4f m over %.3f m in 1 cm steps: rotation matches the integral of ds/r, %.3f rad\n",
           (double)r->radius, (double)r->rolled, expect);
    /* capped: 3 m more at 0.5 m turns by 3 / 0.5 = 6 rad, the radius stays */
    const pp_quat before = r->rotation;
    PP_CHECK(pp_world_roll(&w, b, pp_v3(0, 0, 3.0f)) == PP_OK);
    PP_CHECK_NEAR(r->radius, 0.5, 2e-4);
    const pp_quat turn = pp_quat_mul(r->rotation, pp_quat_conjugate(before));
    PP_CHECK(fabsf(pp_quat_dot(turn, pp_quat_axis_angle(pp_v3(1, 0, 0), 6.0f))) > 1.0f - 1e-5f);
    /* one long step equals many short ones (the closed form is exact) */
    pp_world w2;
    pp_world_init(&w2, NULL);
    o.position = pp_v3(0, 0.2f, 0);
    o.radius = 0.2f;
    PP_CHECK(pp_world_add_object(&w2, &o, &b) == PP_OK);
    PP_CHECK(pp_world_roll(&w2, b, pp_v3(0.0f, 0.0f, 10.0f)) == PP_OK);
    PP_CHECK_NEAR(w2.objects[b].radius, 0.5, 1e-6);
    PP_CHECK(fabsf(pp_quat_dot(w2.objects[b].rotation, r->rotation)) > 1.0f - 1e-4f);
    /* sideways: the axis turns with the direction (rolling along +x turns about -z) */
    pp_world_init(&w2, NULL);
    o.growth = 0.0f;
    PP_CHECK(pp_world_add_object(&w2, &o, &b) == PP_OK);
    PP_CHECK(pp_world_roll(&w2, b, pp_v3(0.2f * 1.5f, 0.0f, 0.0f)) == PP_OK);
    PP_CHECK(w2.objects[b].radius == 0.2f);   /* no growth */
    PP_CHECK(fabsf(pp_quat_dot(w2.objects[b].rotation, pp_quat_axis_angle(pp_v3(0, 0, -1), 1.5f))) > 1.0f - 1e-5f);
    /* refused: a held ball, a prop, NaN */
    PP_CHECK(pp_world_hold(&w2, b, 0) == PP_OK);
    PP_CHECK(pp_world_roll(&w2, b, pp_v3(0, 0, 1)) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_world_hold(&w2, b, -1) == PP_OK);
    PP_CHECK(pp_world_roll(&w2, b, pp_v3(NAN, 0, 1)) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_world_roll(&w2, 7, pp_v3(0, 0, 1)) == PP_ERR_INVALID_ARGUMENT);
}

/* The phone's own grab: the ball it points at follows it at the same distance and
 * relative rotation; pushed into the floor or the table it stops before them; let go over
 * the table it rests on the table top. Then thrown: it flies and lands on the floor where
 * the parabola meets it (computed by hand). */
static void test_grab(void) {
    pp_scene *s = load();
    if (!s) return;
    pp_world w;
    pp_world_init(&w, s);
    /* the phone 1 m behind the ball, 0.8 m above its centre, pointing at it: -Z turned about
     * +X onto (0, -0.8, 1) / |.| */
    const pp_vec3 p0 = pp_v3(-1.0f, 1.0f, -1.0f);
    const pp_quat q0 = pp_quat_axis_angle(pp_v3(1, 0, 0), atan2f(-0.8f, -1.0f));
    PP_CHECK(pp_v3_len(pp_v3_sub(pp_quat_rotate(q0, pp_v3(0, 0, -1)), pp_v3_normalize(pp_v3(0, -0.8f, 1)))) < 1e-5f);
    pp_world_grab g;
    PP_CHECK_EQ_INT(pp_world_grab_begin(&w, p0, q0, pp_v3(0, 0, -1), 10.0f, &g), PP_OK);
    PP_CHECK_EQ_INT(g.object, 0);
    PP_CHECK_EQ_INT(w.objects[0].held_by, PP_WORLD_PHONE);
    const float d0 = pp_v3_len(pp_v3_sub(w.objects[0].position, p0));   /* sqrt(0.64 + 1) = 1.2806 */
    PP_CHECK(fabsf(d0 - 1.2806248f) < 1e-5f);
    /* held: the free-object queries skip it */
    pp_world_nearest n;
    pp_world_nearest_object(&w, pp_v3(-1, 0, 0), &n);
    PP_CHECK(n.object != 0);
    /* turned 0.3 rad about +Y and moved: same distance, the same rotation relative to the phone */
    const pp_quat q1 = pp_quat_mul(pp_quat_axis_angle(pp_v3(0, 1, 0), 0.3f), q0);
    const pp_vec3 p1 = pp_v3(-0.5f, 1.1f, -1.0f);
    pp_world_grab_move(&w, &g, p1, q1);
    PP_CHECK(fabsf(pp_v3_len(pp_v3_sub(w.objects[0].position, p1)) - d0) < 1e-5f);
    const pp_quat rel = pp_quat_mul(pp_quat_conjugate(q1), w.objects[0].rotation);
    PP_CHECK(fabsf(pp_quat_dot(rel, g.rotation)) > 1.0f - 1e-6f);
    PP_CHECK(!g.shortened);
    /* lowered until the ball would go through the floor: it stays on it */
    pp_world_grab_move(&w, &g, pp_v3(-1.0f, 0.3f, -1.0f), q0);
    PP_CHECK(w.objects[0].position.y >= 0.2f - 1e-6f);
    PP_CHECK(g.shortened);
    /* pointed into the table's side (x = 1): it stops r before it */
    const pp_quat qx = pp_quat_axis_angle(pp_v3(0, 1, 0), -PP_PI / 2.0f);   /* -Z onto +X */
    pp_world_grab g2;
    pp_world_init(&w, s);
    PP_CHECK_EQ_INT(pp_world_grab_begin(&w, pp_v3(-2.0f, 0.2f, 0.0f), qx, pp_v3(0, 0, -1), 10.0f, &g2), PP_OK);
    PP_CHECK_EQ_INT(g2.object, 0);   /* the ball, 1 m along +X */
    pp_world_grab_move(&w, &g2, pp_v3(0.5f, 0.4f, 0.0f), qx);   /* would put its centre at x 1.5, in the table */
    printf("  pushed into the table: centre x %.4f (the side at 1, r 0.2), shortened %d\n",
           (double)w.objects[0].position.x, g2.shortened);
    PP_CHECK(g2.shortened && w.objects[0].position.x <= 0.8f + 1e-4f);
    /* lifted over the table top and let go: it rests on it (over the cup it would rest on the cup) */
    pp_world_grab_move(&w, &g2, pp_v3(0.5f, 1.3f, 0.3f), qx);   /* centre (1.5, 1.3, 0.3): over the top, beside the cup */
    PP_CHECK(!g2.shortened && fabsf(w.objects[0].position.x - 1.5f) < 1e-5f);
    pp_world_grab_end(&w, &g2);
    PP_CHECK_EQ_INT(w.objects[0].held_by, -1);
    PP_CHECK(fabsf(w.objects[0].position.y - 0.95f) < 1e-6f);   /* 0.75 + 0.2 */
    /* pointing at the floor grabs nothing */
    PP_CHECK_EQ_INT(pp_world_grab_begin(&w, pp_v3(-3.0f, 1.0f, -3.0f), pp_quat_axis_angle(pp_v3(1, 0, 0), -PP_PI / 2.0f),
                                        pp_v3(0, 0, -1), 10.0f, &g2),
                    PP_ERR_NOT_FOUND);
    PP_CHECK_EQ_INT(g2.object, -1);
    /* thrown from the table top at (1.5, 0.95, 0.3) with (2, 2, 0) m/s: over the table's edge
     * (x 2) and down to the floor: y(t) = 0.95 + 2 t - 4.905 t^2 = 0.2 at
     * t = (2 + sqrt(4 + 4 * 4.905 * 0.75)) / 9.81 = 0.6449 s, x = 1.5 + 2 t = 2.790
     * (semi-implicit Euler steps at 1/600 s land within a step: 1.7 ms, 3.3 mm) */
    PP_CHECK_EQ_INT(pp_world_throw(&w, 0, pp_v3(2.0f, 2.0f, 0.0f)), PP_OK);
    int steps = 0;
    while (w.objects[0].flying && steps < 6000) {
        pp_world_step(&w, 1.0f / 600.0f);
        ++steps;
    }
    printf("  thrown: landed after %.4f s at x %.4f (by hand: 0.6449 s, 2.790)\n", steps / 600.0,
           (double)w.objects[0].position.x);
    PP_CHECK(!w.objects[0].flying && fabsf(w.objects[0].position.y - 0.2f) < 1e-6f);
    PP_CHECK(fabs(steps / 600.0 - 0.6449) < 0.004 && fabsf(w.objects[0].position.x - 2.790f) < 0.01f);
    PP_CHECK_EQ_INT(pp_world_throw(&w, 9, pp_v3(0, 0, 0)), PP_ERR_INVALID_ARGUMENT);
    pp_scene_destroy(s);
}

/* Thrown at the table's side (x = 1, top 0.75) from (0, 0.3, 0) with (4, 1, 0) m/s: the ball
 * (r 0.2) reaches x 0.8 at t = 0.2 s, at height 0.3 + 0.2 - 0.196 = 0.304 (under the top):
 * it bounces back with 0.3 of its speed (1.2 m/s) and lands on the floor in front of the
 * table, never inside it; rolled into the side it stops there. */
static void test_walls(void) {
    pp_scene *s = load();
    if (!s) return;
    pp_world w;
    pp_world_init(&w, s);
    w.objects[0].position = pp_v3(0.0f, 0.3f, 0.0f);
    PP_CHECK_EQ_INT(pp_world_throw(&w, 0, pp_v3(4.0f, 1.0f, 0.0f)), PP_OK);
    float max_x = -1e9f;
    int steps = 0;
    while (w.objects[0].flying && steps < 6000) {
        pp_world_step(&w, 1.0f / 600.0f);
        if (w.objects[0].position.x > max_x) max_x = w.objects[0].position.x;
        ++steps;
    }
    printf("  thrown at the table's side: farthest centre x %.4f (the side at 1, r 0.2), landed at x %.4f y %.4f, "
           "vx after %.3f\n", (double)max_x, (double)w.objects[0].position.x, (double)w.objects[0].position.y,
           (double)w.objects[0].velocity.x);
    PP_CHECK(max_x <= 0.8f + 1e-4f);
    PP_CHECK(!w.objects[0].flying && fabsf(w.objects[0].position.y - 0.2f) < 1e-6f && w.objects[0].position.x < 0.8f);
    /* rolled 1 m towards the table from x 0: it stops with its surface on the side */
    w.objects[0].position = pp_v3(0.0f, 0.2f, 0.0f);
    PP_CHECK_EQ_INT(pp_world_roll(&w, 0, pp_v3(1.0f, 0.0f, 0.0f)), PP_OK);
    PP_CHECK(w.objects[0].position.x + w.objects[0].radius <= 1.0f + 1e-5f);
    pp_scene_destroy(s);
}

int main(void) {
    PP_RUN(test_init);
    PP_RUN(test_nearest);
    PP_RUN(test_ray_cast);
    PP_RUN(test_shorten);
    PP_RUN(test_context);
    PP_RUN(test_machine_reads_world);
    PP_RUN(test_add_object);
    PP_RUN(test_roll);
    PP_RUN(test_grab);
    PP_RUN(test_walls);
    return pp_test_finish();
}
