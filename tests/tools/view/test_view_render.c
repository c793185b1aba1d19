/* test_view_render.c: headless rendering (EGL surfaceless): the character is drawn where
 * the runtime says it is, and the same input renders the same image. Skips (77) when no
 * EGL device can be made. Uses the fixture pack written by pp-fixture-pack (ctest fixture
 * tools/view/fixture-pack) and small images, so it stays fast on llvmpipe. */
#include "pp_test.h"
#include "pp_view_render.h"
#include "pp_view_scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#if defined(PP_VIEW_HAVE_CHARACTER)
#include "pp_trace.h"
#endif

#define W 160
#define H 120

static pp_view_egl *g_egl;

static int pixel_diff(const uint8_t *a, const uint8_t *b, int x, int y) {
    if (x < 0 || y < 0 || x >= W || y >= H) return -1;
    const uint8_t *p = a + ((size_t)y * W + (size_t)x) * 4, *q = b + ((size_t)y * W + (size_t)x) * 4;
    int m = 0;
    for (int c = 0; c < 3; ++c) {
        int d = abs((int)p[c] - (int)q[c]);
        if (d > m) m = d;
    }
    return m;
}

/* Renders the scene after `steps` updates, with and without the character. */
typedef struct shot {
    uint8_t with[W * H * 4], without[W * H * 4];
    pp_view_scene_frame frame;
    pp_mat4 vp;
} shot;

static pp_view_camera test_camera(void) {
    return pp_view_camera_look_at(pp_v3(2.4f, 1.7f, -2.6f), pp_v3(0.0f, 0.7f, 0.0f), PP_PI / 3.0f);
}

static bool render_shot(const pp_view_scene_desc *sd, int steps, shot *out) {
    pp_diag d = {0};
    pp_view_scene *scene = NULL;
    if (pp_view_scene_create(sd, &scene, &d) != PP_OK) {
        PP_CHECK_MSG(0, "scene: %s", d.message);
        return false;
    }
    pp_view_renderer *r = NULL;
    if (pp_view_renderer_create(W, H, scene, &r, &d) != PP_OK) {
        PP_CHECK_MSG(0, "renderer: %s", d.message);
        pp_view_scene_destroy(scene);
        return false;
    }
    pp_phone_sample s;
    memset(&s, 0, sizeof s);
    s.orientation = pp_quat_identity();
    for (int k = 0; k < steps; ++k) {
        s.time = k / 30.0;
        PP_CHECK(pp_view_scene_update(scene, &s, 1.0f / 30.0f, &out->frame, &d) == PP_OK);
    }
    pp_view_camera cam = test_camera();
    pp_view_draw draw;
    memset(&draw, 0, sizeof draw);
    draw.hide_hud = true;
    pp_view_render_frame(r, &cam, &out->frame, &draw);
    pp_view_render_read(r, out->with);
    draw.hide_character = true;
    pp_view_render_frame(r, &cam, &out->frame, &draw);
    pp_view_render_read(r, out->without);
    out->vp = pp_view_camera_view_proj(&cam, (float)W / (float)H);
    /* frame pointers die with the scene: keep only the values */
    out->frame.world = out->frame.skin = NULL;
    pp_view_renderer_destroy(r);
    pp_view_scene_destroy(scene);
    return true;
}

static pp_view_scene_desc walk_desc(void) {
    pp_view_scene_desc sd;
    memset(&sd, 0, sizeof sd);
    sd.pack_path = PP_VIEW_PACK;
    sd.clip = "walk";
    sd.position = pp_v3(0.6f, 0.0f, 0.4f);
    sd.yaw = 0.7f;
    return sd;
}

static void test_projection_math(void) {
    pp_view_camera cam = test_camera();
    pp_mat4 vp = pp_view_camera_view_proj(&cam, (float)W / (float)H);
    float x = 0, y = 0;
    PP_CHECK(pp_view_project(&vp, pp_v3(0.0f, 0.7f, 0.0f), W, H, &x, &y));
    PP_CHECK_NEAR(x, W / 2.0, 1e-3);
    PP_CHECK_NEAR(y, H / 2.0, 1e-3);
    /* above the target projects higher on the screen (smaller y) */
    float x2, y2;
    PP_CHECK(pp_view_project(&vp, pp_v3(0.0f, 1.2f, 0.0f), W, H, &x2, &y2));
    PP_CHECK(y2 < y - 5.0f);
    /* behind the camera */
    PP_CHECK(!pp_view_project(&vp, pp_v3(5.0f, 2.0f, -6.0f), W, H, &x, &y));
}

static void test_character_where_runtime_says(void) {
    static shot s;
    pp_view_scene_desc sd = walk_desc();
    if (!render_shot(&sd, 10, &s)) return;
    /* The runtime put the root at the requested placement (in-place walk cycle). */
    PP_CHECK_NEAR(s.frame.root.x, 0.6, 1e-4);
    PP_CHECK_NEAR(s.frame.root.z, 0.4, 1e-4);
    PP_CHECK(s.frame.head.y > 1.2f);
    pp_vec3 pts[2] = {s.frame.root, s.frame.head};
    for (int i = 0; i < 2; ++i) {
        float fx, fy;
        PP_CHECK(pp_view_project(&s.vp, pts[i], W, H, &fx, &fy));
        int d = pixel_diff(s.with, s.without, (int)fx, (int)fy);
        PP_CHECK_MSG(d > 12, "%s joint at pixel (%d, %d): differs by %d from the background", i ? "head" : "root",
                     (int)fx, (int)fy, d);
    }
    /* Far from the character: exactly the background (sky corner, ground 1.5 m away). */
    PP_CHECK_EQ_INT(pixel_diff(s.with, s.without, 3, 3), 0);
    float fx, fy;
    PP_CHECK(pp_view_project(&s.vp, pp_v3(-0.9f, 0.0f, -0.6f), W, H, &fx, &fy));
    PP_CHECK_EQ_INT(pixel_diff(s.with, s.without, (int)fx, (int)fy), 0);
    /* And the character is drawn at all: a real share of pixels changed. */
    int changed = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) changed += pixel_diff(s.with, s.without, x, y) > 8;
    PP_CHECK(changed > 200);
    PP_CHECK(changed < W * H / 2);
}

static void test_repeatable(void) {
    static shot a, b;
    pp_view_scene_desc sd = walk_desc();
    if (!render_shot(&sd, 17, &a) || !render_shot(&sd, 17, &b)) return;
    int worst = 0, off = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            int d = pixel_diff(a.with, b.with, x, y);
            if (d > worst) worst = d;
            off += d > 2;
        }
    PP_CHECK_MSG(worst <= 2 || off <= W * H / 1000, "renders differ: worst %d, %d pixels off by > 2", worst, off);
    /* A different time renders a different image (the test can fail). */
    static shot c;
    if (!render_shot(&sd, 25, &c)) return;
    int moved = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) moved += pixel_diff(a.with, c.with, x, y) > 8;
    PP_CHECK(moved > 20);
}

static void test_bad_inputs(void) {
    pp_diag d = {0};
    pp_view_scene *scene = NULL;
    pp_view_scene_desc sd = walk_desc();
    sd.clip = "wlak";
    PP_CHECK(pp_view_scene_create(&sd, &scene, &d) == PP_ERR_NOT_FOUND);
    PP_CHECK(scene == NULL);
    PP_CHECK(strstr(d.message, "wlak") != NULL && strstr(d.message, "walk") != NULL);
    sd = walk_desc();
    sd.pack_path = "/nonexistent/x.pack";
    PP_CHECK(pp_view_scene_create(&sd, &scene, &d) == PP_ERR_IO);
    PP_CHECK(scene == NULL);
    sd = walk_desc();
    sd.yaw = NAN;
    PP_CHECK(pp_view_scene_create(&sd, &scene, &d) == PP_ERR_INVALID_ARGUMENT);
    sd = walk_desc();
    sd.clip = NULL;
    sd.blend = "nope";
    PP_CHECK(pp_view_scene_create(&sd, &scene, &d) == PP_ERR_NOT_FOUND);
    /* renderer: absurd sizes */
    sd = walk_desc();
    PP_CHECK(pp_view_scene_create(&sd, &scene, &d) == PP_OK);
    pp_view_renderer *r = NULL;
    PP_CHECK(pp_view_renderer_create(4, 4, scene, &r, &d) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(r == NULL);
    pp_view_scene_frame f;
    pp_phone_sample s;
    memset(&s, 0, sizeof s);
    PP_CHECK(pp_view_scene_update(scene, &s, 0.0f, &f, &d) == PP_ERR_INVALID_ARGUMENT);
    pp_view_scene_destroy(scene);
}

static void test_bone_mesh(void) {
    /* Every bone gets a box skinned to a valid joint; the mesh passes the runtime's check. */
    pp_diag d = {0};
    pp_view_scene *scene = NULL;
    pp_view_scene_desc sd = walk_desc();
    PP_CHECK(pp_view_scene_create(&sd, &scene, &d) == PP_OK);
    if (!scene) return;
    const pp_skeleton *sk = pp_pack_skeleton(pp_view_scene_pack(scene));
    pp_mesh m;
    PP_CHECK(pp_view_bone_mesh_build(sk, &m, &d) == PP_OK);
    PP_CHECK(m.vertex_count >= 24 * (sk->joint_count - 1));
    PP_CHECK_EQ_INT(m.index_count % 3, 0);
    PP_CHECK_MSG(pp_mesh_validate(&m, sk->joint_count, 1e-5f, &d) == PP_OK, "%s", d.message);
    pp_view_bone_mesh_free(&m);
    pp_view_scene_destroy(scene);
}

#if defined(PP_VIEW_HAVE_CHARACTER)
static const char *g_baked_pack;

static bool write_text(const char *path, const char *text) {
    FILE *f = fopen(path, "wb");
    if (!f) return false;
    bool ok = fputs(text, f) >= 0;
    return (fclose(f) == 0) && ok;
}

static char *read_text(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return buf;
}

/* A runtime character on the baked puppet (Draco meshes, GPU skinning): drawn where its
 * joints are; the state machine file hot-reloads, and a broken edit keeps the old one. */
static void test_character_and_reload(void) {
    char sm_path[512], trace_path[512];
    snprintf(sm_path, sizeof sm_path, "%s/view_render_%ld.sm.yaml", PP_VIEW_TMP, (long)getpid());
    snprintf(trace_path, sizeof trace_path, "%s/content/puppet/traces/crouched_walk.trace", PP_SOURCE_DIR);
    char src[512];
    snprintf(src, sizeof src, "%s/content/puppet/traces/locomotion_only.sm.yaml", PP_SOURCE_DIR);
    char *good = read_text(src);
    PP_CHECK(good != NULL);
    if (!good) return;
    static char good_copy[1 << 16];
    snprintf(good_copy, sizeof good_copy, "%s", good);
    PP_CHECK(write_text(sm_path, good_copy));
    pp_diag d = {0};
    pp_trace tr;
    if (pp_trace_load_file(trace_path, NULL, &tr, &d) != PP_OK) {
        PP_CHECK_MSG(0, "%s", d.message);
        return;
    }
    pp_view_scene_desc sd;
    memset(&sd, 0, sizeof sd);
    sd.pack_path = g_baked_pack;
    sd.sm_path = sm_path;
    pp_view_scene *scene = NULL;
    pp_view_renderer *r = NULL;
    if (pp_view_scene_create(&sd, &scene, &d) != PP_OK) {
        PP_CHECK_MSG(0, "%s", d.message);
        pp_trace_free(&tr);
        return;
    }
    PP_CHECK(pp_view_scene_has_character(scene));
    PP_CHECK(pp_view_scene_has_pack_meshes(scene));
    PP_CHECK(pp_view_renderer_create(W, H, scene, &r, &d) == PP_OK);
    pp_view_scene_frame f;
    memset(&f, 0, sizeof f);
    const double t0 = pp_trace_start(&tr);
    int k = 0;
    for (; k < 90; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, t0 + k / 30.0, &s);
        PP_CHECK(pp_view_scene_update(scene, &s, 1.0f / 30.0f, &f, &d) == PP_OK);
    }
    PP_CHECK(f.state && strcmp(f.state, "locomotion") == 0);
    if (r) {
        pp_view_camera cam = pp_view_camera_look_at(pp_v3_add(f.root, pp_v3(1.5f, 1.0f, -1.5f)),
                                                    pp_v3_add(f.root, pp_v3(0, 0.45f, 0)), PP_PI / 3.0f);
        static uint8_t with[W * H * 4], without[W * H * 4];
        pp_view_draw draw;
        memset(&draw, 0, sizeof draw);
        draw.hide_hud = true;
        pp_view_render_frame(r, &cam, &f, &draw);
        pp_view_render_read(r, with);
        draw.hide_character = true;
        pp_view_render_frame(r, &cam, &f, &draw);
        pp_view_render_read(r, without);
        pp_mat4 vp = pp_view_camera_view_proj(&cam, (float)W / (float)H);
        pp_vec3 pts[2] = {f.root, f.head};
        for (int i = 0; i < 2; ++i) {
            float fx, fy;
            PP_CHECK(pp_view_project(&vp, pts[i], W, H, &fx, &fy));
            int dd = pixel_diff(with, without, (int)fx, (int)fy);
            PP_CHECK_MSG(dd > 6, "%s at (%d, %d) differs by %d", i ? "head" : "root", (int)fx, (int)fy, dd);
        }
        PP_CHECK_EQ_INT(pixel_diff(with, without, 3, 3), 0);
        PP_CHECK_EQ_INT(pixel_diff(with, without, W - 4, H - 4), 0);
    }
    /* A broken edit: reported, the previous machine keeps running. */
    const char *err = NULL;
    PP_CHECK(!pp_view_scene_poll_reload(scene, &err));
    PP_CHECK(write_text(sm_path, "version: 1\ndefualt: locomotion\nstates:\n  locomotion: {logic: locomotion}\n"));
    PP_CHECK(pp_view_scene_poll_reload(scene, &err));
    PP_CHECK(err && strstr(err, "defualt") != NULL);
    for (int i = 0; i < 5; ++i, ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, t0 + k / 30.0, &s);
        PP_CHECK(pp_view_scene_update(scene, &s, 1.0f / 30.0f, &f, &d) == PP_OK);
    }
    PP_CHECK(f.state && strcmp(f.state, "locomotion") == 0);
    /* Fixed: picked up, error cleared, the character continues from where it was. */
    pp_vec3 before = f.root;
    snprintf(good_copy + strlen(good_copy), sizeof good_copy - strlen(good_copy), "# edited\n");
    PP_CHECK(write_text(sm_path, good_copy));
    PP_CHECK(pp_view_scene_poll_reload(scene, &err));
    PP_CHECK(err && err[0] == '\0');
    pp_phone_sample s;
    pp_trace_sample_at(&tr, t0 + k / 30.0, &s);
    PP_CHECK(pp_view_scene_update(scene, &s, 1.0f / 30.0f, &f, &d) == PP_OK);
    PP_CHECK(pp_v3_len(pp_v3_sub(f.root, before)) < 0.2f);
    pp_view_renderer_destroy(r);
    pp_view_scene_destroy(scene);
    pp_trace_free(&tr);
    remove(sm_path);
}
#endif

int main(int argc, char **argv) {
    pp_diag d = {0};
    if (argc > 1) {
        /* character mode: test_view_render BAKED.pack */
#if defined(PP_VIEW_HAVE_CHARACTER)
        g_baked_pack = argv[1];
        if (access(g_baked_pack, R_OK) != 0) pp_test_skip("no baked pack");
        if (pp_view_egl_create(&g_egl, &d) != PP_OK) pp_test_skip("no EGL");
        PP_RUN(test_character_and_reload);
        pp_view_egl_destroy(g_egl);
        return pp_test_finish();
#else
        pp_test_skip("built without the runtime character");
#endif
    }
    PP_RUN(test_projection_math);
    PP_RUN(test_bone_mesh);
    if (pp_view_egl_create(&g_egl, &d) != PP_OK) {
        printf("no EGL device: %s\n", d.message);
        pp_test_skip("no EGL");
    }
    char gl[256];
    printf("GL: %s\n", pp_view_gl_description(gl, sizeof gl));
    PP_RUN(test_character_where_runtime_says);
    PP_RUN(test_repeatable);
    PP_RUN(test_bad_inputs);
    pp_view_egl_destroy(g_egl);
    return pp_test_finish();
}
