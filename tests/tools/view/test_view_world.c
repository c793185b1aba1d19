/* test_view_world.c: puppet-view's world without a window (tools/view/pp_view_world.h):
 * the phone pointing at a ball puts it in focus, a touch grabs it, it follows the phone at
 * its distance, stops at the floor and at a box instead of passing through, and let go
 * over another ball it stays on top (stacking); the draw list carries the boxes and the
 * objects with the focus and held flags. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pp_test.h"
#include "pp_view_world.h"

static const char scene_text[] =
    "version: 1\n"
    "boxes:\n"
    "  wall: {min: [2, 0, -1], max: [2.3, 1, 1]}\n"
    "objects:\n"
    "  small: {kind: snowball, position: [0, 0.15, 0], radius: 0.15}\n"
    "  big: {kind: snowball, position: [1, 0.3, 0], radius: 0.3}\n";

static pp_phone_sample sample(pp_vec3 p, pp_quat q, bool touch) {
    static double t = 0.0;
    pp_phone_sample s;
    memset(&s, 0, sizeof s);
    s.time = (t += 1.0 / 60.0);
    s.position = p;
    s.orientation = q;
    s.touch = touch;
    return s;
}

static void test_focus_grab_stack(void) {
    pp_scene *scene = NULL;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_scene_load_memory(scene_text, sizeof scene_text - 1, "v.scene.yaml", NULL, &scene, &d) == PP_OK,
                 "%s", d.message);
    if (!scene) return;
    pp_view_world vw;
    pp_view_world_init(&vw, scene);
    const pp_vec3 fwd = pp_v3(0, 0, -1);
    /* 1 m behind the small ball (-z), level with it, looking along +z */
    const pp_quat look_z = pp_quat_axis_angle(pp_v3(0, 1, 0), PP_PI);
    pp_phone_sample s = sample(pp_v3(0, 0.15f, -1), look_z, false);
    pp_view_world_step(&vw, &s, fwd, false, 1.0f / 60.0f);
    PP_CHECK(vw.focus.kind == PP_WORLD_HIT_OBJECT && vw.focus.index == 0);
    PP_CHECK(fabsf(vw.focus.distance - 0.85f) < 1e-4f);   /* 1 - r */
    pp_view_world_item items[8];
    uint32_t n = pp_view_world_items(&vw, items, 8);
    PP_CHECK_EQ_INT(n, 3);
    PP_CHECK(items[0].kind == PP_VIEW_ITEM_BOX && items[1].focus && !items[2].focus);
    PP_CHECK(fabsf(items[0].half_extents.x - 0.15f) < 1e-6f);
    /* a character holding the stick takes the touch: no grab */
    s = sample(pp_v3(0, 0.15f, -1), look_z, true);
    pp_view_world_step(&vw, &s, fwd, true, 1.0f / 60.0f);
    PP_CHECK_EQ_INT(vw.grab.object, -1);
    s = sample(pp_v3(0, 0.15f, -1), look_z, false);
    pp_view_world_step(&vw, &s, fwd, false, 1.0f / 60.0f);
    /* touch: grabbed; moved up and right, it keeps its 1 m to the phone */
    s = sample(pp_v3(0, 0.15f, -1), look_z, true);
    pp_view_world_step(&vw, &s, fwd, false, 1.0f / 60.0f);
    PP_CHECK_EQ_INT(vw.grab.object, 0);
    s = sample(pp_v3(0.5f, 0.6f, -1), look_z, true);
    pp_view_world_step(&vw, &s, fwd, false, 1.0f / 60.0f);
    PP_CHECK(fabsf(pp_v3_len(pp_v3_sub(vw.world.objects[0].position, s.position)) - 1.0f) < 1e-5f);
    n = pp_view_world_items(&vw, items, 8);
    PP_CHECK(items[1].held && items[1].focus);
    /* down into the floor: it stays on it */
    s = sample(pp_v3(0.5f, 0.05f, -1), pp_quat_mul(look_z, pp_quat_axis_angle(pp_v3(1, 0, 0), -0.6f)), true);
    pp_view_world_step(&vw, &s, fwd, false, 1.0f / 60.0f);
    PP_CHECK(vw.world.objects[0].position.y >= 0.15f - 1e-6f);
    /* pushed into the wall (x = 2): stopped r before it */
    const pp_quat look_x = pp_quat_axis_angle(pp_v3(0, 1, 0), -PP_PI / 2.0f);
    s = sample(pp_v3(1.5f, 0.5f, 0), look_x, true);
    pp_view_world_step(&vw, &s, fwd, false, 1.0f / 60.0f);
    printf("  pushed into the wall: centre x %.4f (wall at 2, r 0.15)\n", (double)vw.world.objects[0].position.x);
    PP_CHECK(vw.world.objects[0].position.x <= 2.0f - 0.15f + 1e-4f);
    /* over the big ball and let go: it rests on its top, centred */
    s = sample(pp_v3(0.0f, 1.0f, 0.0f), look_x, true);   /* centre (1, 1, 0): above the big ball's top (0.6) */
    pp_view_world_step(&vw, &s, fwd, false, 1.0f / 60.0f);
    s = sample(pp_v3(0.0f, 1.0f, 0.0f), look_x, false);
    pp_view_world_step(&vw, &s, fwd, false, 1.0f / 60.0f);
    PP_CHECK_EQ_INT(vw.world.objects[0].rests_on, 1);
    PP_CHECK(fabsf(vw.world.objects[0].position.y - (0.6f + 0.15f)) < 1e-6f);
    pp_world_stack st;
    uint32_t count = 0;
    pp_world_find_stacks(&vw.world, &st, 1, &count);
    PP_CHECK(count == 1 && st.ball_count == 2 && st.snowman);
    pp_scene_destroy(scene);
}

int main(void) {
    PP_RUN(test_focus_grab_stack);
    return pp_test_finish();
}
