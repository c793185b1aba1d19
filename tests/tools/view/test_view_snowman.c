/* test_view_snowman.c SNOWMAN_PACK SM: puppet-view --scene's snowman without a window
 * (tools/view/pp_view_world.h over runtime/character/pp_snowmen.h). Three balls stacked in
 * the scene (0.35 / 0.25 / 0.15 m) stand their wake (0.5 s) and come alive facing the
 * phone, their balls its body (no longer free objects); the draw list gains its bones, in
 * focus when the phone points at it; a touch on it drives it, not the puppet (slot 0 gets
 * no touch) and grabs no ball; pulled 1 m back the snowman walks after the phone, its
 * bottom ball on its body. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pp_test.h"
#include "pp_view_world.h"

static const char *g_pack, *g_sm;

static pp_phone_sample sample(double t, pp_vec3 p, pp_quat q, bool touch) {
    pp_phone_sample s;
    memset(&s, 0, sizeof s);
    s.time = t;
    s.position = p;
    s.orientation = q;
    s.touch = touch;
    return s;
}

static void test_alive(void) {
    char text[1024];
    snprintf(text, sizeof text,
             "version: 1\n"
             "objects:\n"
             "  base: {kind: snowball, position: [0, 0.35, 1.5], radius: 0.35}\n"
             "  body: {kind: snowball, position: [0, 0.95, 1.5], radius: 0.25}\n"
             "  head: {kind: snowball, position: [0, 1.35, 1.5], radius: 0.15}\n"
             "snowman: {pack: unused.pack, state_machine: '%s', wake: 0.5}\n", g_sm);
    pp_scene *scene = NULL;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_scene_load_memory(text, strlen(text), "s.scene.yaml", NULL, &scene, &d) == PP_OK, "%s", d.message);
    if (!scene) return;
    static pp_view_world vw;
    pp_view_world_init(&vw, scene);
    PP_CHECK_MSG(pp_view_world_load_snowman(&vw, g_pack, 1, &d) == PP_OK, "%s", d.message);
    const pp_vec3 fwd = pp_v3(0, 0, -1);
    const pp_quat look_z = pp_quat_axis_angle(pp_v3(0, 1, 0), PP_PI);   /* -Z of the phone along +Z */
    const float dt = 1.0f / 60.0f;
    double t = 0.0;
    pp_vec3 phone = pp_v3(0.0f, 1.68f, -0.5f);
    int frames = 0;
    for (; frames < 60 && vw.snowmen.count == 0; ++frames) {
        pp_phone_sample s = sample(t += dt, phone, look_z, false);
        (void)pp_view_world_route(&vw, &s, 0);
        pp_view_world_step(&vw, &s, fwd, false, dt);
    }
    printf("  alive after %d frames (%.3f s)\n", frames, (double)frames * (double)dt);
    PP_CHECK_EQ_INT(vw.snowmen.count, 1);
    if (vw.snowmen.count != 1) { pp_view_world_free(&vw); pp_scene_destroy(scene); return; }
    PP_CHECK(frames >= 30 && frames <= 32);   /* 0.5 s of wake */
    const pp_snowman_alive *a = &vw.snowmen.alive[0];
    PP_CHECK_EQ_INT(a->slot, 1);
    PP_CHECK_NEAR(a->placement.scale, 1.0, 1e-5);
    for (uint32_t i = 0; i < 3; ++i) PP_CHECK_EQ_INT(vw.world.objects[i].held_by, PP_WORLD_BODY);
    pp_world_nearest near;
    pp_world_nearest_object(&vw.world, pp_v3(0, 0, 0), &near);
    PP_CHECK_EQ_INT(near.object, -1);   /* its balls are no longer free objects */
    /* one more frame: updated, posed, in focus */
    pp_phone_sample s = sample(t += dt, phone, look_z, false);
    pp_view_world_step(&vw, &s, fwd, false, dt);
    static pp_view_world_item items[256];
    uint32_t n = pp_view_world_items(&vw, items, 256);
    uint32_t bones = 0, focus = 0;
    for (uint32_t i = 0; i < n && i < 256; ++i)
        if (items[i].object < 0) bones++, focus += items[i].focus;
    printf("  %u items: %u bones (%u in focus); focus kind %d index %d\n", n, bones, focus, (int)vw.focus.kind,
           (int)vw.focus.index);
    PP_CHECK(bones >= 15 && focus == bones);
    PP_CHECK(vw.focus.kind == PP_WORLD_HIT_CHARACTER && vw.focus.index == 1);
    /* the root faces the phone (-Z): yaw pi */
    PP_CHECK(fabsf(vw.snow_frames[0].yaw) > 3.1f);
    const pp_vec3 root0 = vw.snow_frames[0].root_position;
    /* touch: the snowman takes it, the puppet (slot 0) does not, no ball is grabbed */
    bool held = false;
    for (int k = 0; k < 150; ++k) {
        if (k >= 30) phone.z -= 1.0f / 120.0f;   /* pulled back 1 m over 2 s */
        s = sample(t += dt, phone, look_z, true);
        const pp_phone_sample ps = pp_view_world_route(&vw, &s, 0);
        PP_CHECK(!ps.touch);
        pp_view_world_step(&vw, &s, fwd, false, dt);
        held = held || pp_character_stick(a->character)->held;
    }
    PP_CHECK(held);
    PP_CHECK_EQ_INT(vw.grab.object, -1);
    PP_CHECK_EQ_INT(vw.driven, 1);
    const pp_vec3 root1 = vw.snow_frames[0].root_position;
    printf("  pulled 1 m: the snowman walked %.3f m along -z; bottom ball at (%.3f, %.3f, %.3f)\n",
           (double)(root0.z - root1.z), (double)vw.world.objects[0].position.x, (double)vw.world.objects[0].position.y,
           (double)vw.world.objects[0].position.z);
    PP_CHECK(root0.z - root1.z > 0.5f);
    PP_CHECK(hypotf(vw.world.objects[0].position.x - root1.x, vw.world.objects[0].position.z - root1.z) < 0.2f);
    PP_CHECK(vw.world.objects[0].position.y > 0.5f);   /* at the pelvis, clear of the floor */
    s = sample(t += dt, phone, look_z, false);
    (void)pp_view_world_route(&vw, &s, 0);
    pp_view_world_step(&vw, &s, fwd, false, dt);
    PP_CHECK_EQ_INT(vw.driven, -1);
    pp_view_world_free(&vw);
    pp_scene_destroy(scene);
}

int main(int argc, char **argv) {
    if (argc < 3) {
        printf("usage: test_view_snowman SNOWMAN_PACK SM\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "rb");
    if (!f) {
        printf("skip: %s not baked\n", argv[1]);
        return 77;
    }
    fclose(f);
    g_pack = argv[1];
    g_sm = argv[2];
    PP_RUN(test_alive);
    return pp_test_finish();
}
