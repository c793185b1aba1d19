/* test_view_render.c: headless rendering (EGL surfaceless): the character is drawn where
 * the runtime says it is, and the same input renders the same image. Skips (77) when no
 * EGL device can be made. Uses the fixture pack written by pp-fixture-pack (ctest fixture
 * tools/view/fixture-pack) and small images, so it stays fast on llvmpipe. */
#include "pp_test.h"
#include "pp_view_render.h"
#include "pp_view_scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#if defined(PP_VIEW_HAVE_CHARACTER)
#include "pp_trace.h"
#endif

#define W 160
#define H 120

/* stb_image_write makes the PNGs of the texture-section tests (file-local symbols). */
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-prototypes"
#pragma GCC diagnostic ignored "-Wcast-align"
#pragma GCC diagnostic ignored "-Wfloat-conversion"
#pragma GCC diagnostic ignored "-Wmissing-declarations"
#endif
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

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
    PP_CHECK(pp_view_bone_mesh_build(sk, NULL, &m, &d) == PP_OK);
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
    PP_CHECK(pp_view_scene_sm_warnings(scene)[0] == '\0');
    /* A machine with a warning: it loads, the character keeps its state, the warning is
     * there for the HUD and the terminal, positioned like the loader's errors. */
    PP_CHECK(write_text(sm_path, "version: 1\ndefault: locomotion\nstates:\n  locomotion: {logic: locomotion}\n"
                                 "  lonely: {logic: ragdoll}\n"));
    PP_CHECK(pp_view_scene_poll_reload(scene, &err));
    PP_CHECK_MSG(err && err[0] == '\0', "%s", err ? err : "");
    const char *w = pp_view_scene_sm_warnings(scene);
    PP_CHECK_MSG(strstr(w, ":5:3: warning: state 'lonely' is unreachable") != NULL, "%s", w);
    pp_trace_sample_at(&tr, t0 + (k + 1) / 30.0, &s);
    PP_CHECK(pp_view_scene_update(scene, &s, 1.0f / 30.0f, &f, &d) == PP_OK);
    PP_CHECK(f.state && strcmp(f.state, "locomotion") == 0);
    pp_view_renderer_destroy(r);
    pp_view_scene_destroy(scene);
    pp_trace_free(&tr);
    remove(sm_path);
}
#endif

/* ---- textures: the TEXR section is untrusted ------------------------------------- */

typedef struct byte_buf { uint8_t data[4096]; size_t size; } byte_buf;

static void buf_write(void *ctx, void *data, int size) {
    byte_buf *b = (byte_buf *)ctx;
    if (size <= 0 || (size_t)size > sizeof b->data - b->size) return;
    memcpy(b->data + b->size, data, (size_t)size);
    b->size += (size_t)size;
}

static void put_le32(uint8_t *p, uint32_t v) {
    p[0] = (uint8_t)v, p[1] = (uint8_t)(v >> 8), p[2] = (uint8_t)(v >> 16), p[3] = (uint8_t)(v >> 24);
}

/* One section: version, count, then {w, h, channels, png_size, png padded to 4} each. */
static size_t make_section(uint8_t *out, size_t cap, uint32_t version, uint32_t count, const uint32_t *hdr,
                           const byte_buf *const *pngs) {
    size_t off = 8;
    put_le32(out, version);
    put_le32(out + 4, count);
    for (uint32_t i = 0; i < count; ++i) {
        if (off + 16 + pngs[i]->size + 3 > cap) return 0;
        for (int k = 0; k < 4; ++k) put_le32(out + off + 4 * (size_t)k, hdr[i * 4 + (uint32_t)k]);
        memcpy(out + off + 16, pngs[i]->data, pngs[i]->size);
        off += 16 + ((pngs[i]->size + 3) & ~(size_t)3);
    }
    return off;
}

static void test_texture_section(void) {
    /* a 4x2 RGB image: every pixel a different colour */
    uint8_t rgb[4 * 2 * 3];
    for (int i = 0; i < 8; ++i) {
        rgb[i * 3] = (uint8_t)(i * 30), rgb[i * 3 + 1] = (uint8_t)(255 - i * 20), rgb[i * 3 + 2] = (uint8_t)(i * 7);
    }
    static byte_buf png, junk;
    png.size = junk.size = 0;
    PP_CHECK(stbi_write_png_to_func(buf_write, &png, 4, 2, 3, rgb, 4 * 3) != 0);
    PP_CHECK(png.size > 8);
    memcpy(junk.data, png.data, png.size);
    junk.size = png.size;
    for (size_t i = 40; i < junk.size; ++i) junk.data[i] ^= 0x5a; /* header intact, data scrambled */
    static uint8_t sec[16384];
    pp_view_texture tex[4];
    char warn[1024];
    uint32_t count = 0;

    /* good: decoded to RGBA, same pixels, no warning */
    const byte_buf *one[1] = {&png};
    const uint32_t good_hdr[4] = {4, 2, 3, (uint32_t)png.size};
    size_t n = make_section(sec, sizeof sec, 1, 1, good_hdr, one);
    warn[0] = '\0';
    PP_CHECK_EQ_INT(pp_view_textures_decode(sec, n, tex, 4, &count, warn, sizeof warn), 1);
    PP_CHECK_EQ_INT(count, 1);
    PP_CHECK_MSG(warn[0] == '\0', "%s", warn);
    PP_CHECK(tex[0].rgba && tex[0].width == 4 && tex[0].height == 2);
    if (tex[0].rgba) {
        int same = 1;
        for (int i = 0; i < 8; ++i)
            for (int c = 0; c < 3; ++c) same &= tex[0].rgba[i * 4 + c] == rgb[i * 3 + c];
        PP_CHECK(same && tex[0].rgba[3] == 255);
    }
    free(tex[0].rgba);

    /* every way the bytes can be wrong: a warning naming it, no pixels, no crash */
    static const struct { uint32_t version, w, h, ch; int junk; int64_t size_delta; size_t cut; const char *needle; } bad[] = {
        {2, 4, 2, 3, 0, 0, 0, "version 2"},
        {1, 5, 2, 3, 0, 0, 0, "PNG is 4x2, its header says 5x2"},
        {1, 0, 2, 3, 0, 0, 0, "header says 0x2"},
        {1, 4, 2, 7, 0, 0, 0, "7 channels"},
        {1, 99999, 2, 3, 0, 0, 0, "header says 99999x2"},
        {1, 4, 2, 3, 1, 0, 0, "PNG does not decode"},
        {1, 4, 2, 3, 0, 100000, 0, "runs past the end"},
        {1, 4, 2, 3, 0, -20, 0, "texture 0: "},     /* a PNG cut short */
        {1, 4, 2, 3, 0, 0, 30, "runs past the end"}, /* the section cut short */
        {1, 4, 2, 3, 0, 0, 1000, "record header past the end"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        const byte_buf *which[1] = {bad[i].junk ? &junk : &png};
        uint32_t hdr[4] = {bad[i].w, bad[i].h, bad[i].ch, (uint32_t)((int64_t)png.size + bad[i].size_delta)};
        n = make_section(sec, sizeof sec, bad[i].version, 1, hdr, which);
        size_t size = bad[i].cut == 1000 ? 12 : n - bad[i].cut;
        warn[0] = '\0';
        memset(tex, 0, sizeof tex);
        uint32_t got = pp_view_textures_decode(sec, size, tex, 4, &count, warn, sizeof warn);
        PP_CHECK_MSG(got == 0, "case %zu: decoded %u", i, got);
        PP_CHECK_MSG(strstr(warn, bad[i].needle) != NULL, "case %zu: want '%s' in '%s'", i, bad[i].needle, warn);
        PP_CHECK_MSG(strstr(warn, "flat colour") || strstr(warn, "keeps the first"), "case %zu: %s", i, warn);
        for (uint32_t k = 0; k < count; ++k) {
            PP_CHECK(tex[k].rgba == NULL);
            free(tex[k].rgba);
        }
    }
    /* a short section, NULL bytes */
    warn[0] = '\0';
    PP_CHECK_EQ_INT(pp_view_textures_decode(sec, 5, tex, 4, &count, warn, sizeof warn), 0);
    PP_CHECK(count == 0 && strstr(warn, "shorter than its 8-byte header"));
    PP_CHECK_EQ_INT(pp_view_textures_decode(NULL, 0, tex, 4, &count, NULL, 0), 0);
    /* more textures than the viewer keeps: the first cap are used */
    const byte_buf *three[3] = {&png, &junk, &png};
    const uint32_t hdr3[12] = {4, 2, 3, (uint32_t)png.size, 4, 2, 3, (uint32_t)junk.size, 4, 2, 3, (uint32_t)png.size};
    n = make_section(sec, sizeof sec, 1, 3, hdr3, three);
    warn[0] = '\0';
    PP_CHECK_EQ_INT(pp_view_textures_decode(sec, n, tex, 2, &count, warn, sizeof warn), 1);
    PP_CHECK_EQ_INT(count, 2);
    PP_CHECK(tex[0].rgba != NULL && tex[1].rgba == NULL);
    PP_CHECK(strstr(warn, "keeps the first 2") && strstr(warn, "texture 1: PNG does not decode"));
    for (uint32_t k = 0; k < count; ++k) free(tex[k].rgba);
    /* every prefix of a good two-texture section: never a crash, only whole textures */
    const byte_buf *two[2] = {&png, &png};
    const uint32_t hdr2[8] = {4, 2, 3, (uint32_t)png.size, 4, 2, 3, (uint32_t)png.size};
    n = make_section(sec, sizeof sec, 1, 2, hdr2, two);
    for (size_t cut = 0; cut <= n; ++cut) {
        uint32_t got = pp_view_textures_decode(sec, cut, tex, 4, &count, NULL, 0);
        PP_CHECK(got <= count && count <= 2);
        for (uint32_t k = 0; k < count; ++k) {
            if (tex[k].rgba) PP_CHECK(tex[k].width == 4 && tex[k].height == 2);
            free(tex[k].rgba);
        }
        if (cut == n) PP_CHECK_EQ_INT(got, 2);
    }
    /* random byte flips (deterministic): warnings or textures, never a crash (run under ASan) */
    static uint8_t mut[16384];
    uint32_t seed = 12345u, decoded_any = 0, dropped_any = 0;
    for (int iter = 0; iter < 3000; ++iter) {
        memcpy(mut, sec, n);
        int flips = 1 + iter % 4;
        for (int k = 0; k < flips; ++k) {
            seed = seed * 1664525u + 1013904223u;
            size_t at = (seed >> 8) % n;
            seed = seed * 1664525u + 1013904223u;
            mut[at] ^= (uint8_t)(1u << ((seed >> 16) % 8));
        }
        char w2[512] = "";
        uint32_t got = pp_view_textures_decode(mut, n, tex, 4, &count, w2, sizeof w2);
        PP_CHECK(got <= count && count <= 4);
        decoded_any += got;
        dropped_any += count - got;
        for (uint32_t k = 0; k < count; ++k) {
            if (tex[k].rgba) PP_CHECK(tex[k].width > 0 && tex[k].height > 0 && tex[k].width <= PP_VIEW_MAX_TEXTURE_SIDE);
            free(tex[k].rgba);
        }
    }
    printf("  3000 mutated sections: %u textures decoded, %u dropped with a warning\n", decoded_any, dropped_any);
    PP_CHECK(decoded_any > 0 && dropped_any > 0);
}

/* ---- framing ----------------------------------------------------------------------- */

/* The follow camera keeps a character's feet and head in the picture whatever its size,
 * and is unchanged for the default puppet (scale 1). */
static void test_framing_math(void) {
    const float heights[] = {0.6f, 1.015f, 2.3f, 5.0f};
    for (size_t i = 0; i < sizeof heights / sizeof heights[0]; ++i) {
        pp_view_framing fr = pp_view_framing_from_bounds(pp_v3(-0.3f, 0.0f, -0.2f), pp_v3(0.3f, heights[i], 0.2f));
        PP_CHECK_NEAR(fr.height, heights[i], 1e-6);
        pp_vec3 smooth;
        pp_vec3 root = pp_v3(3.0f, 0.0f, -2.0f);
        pp_view_camera cam = pp_view_follow_camera(root, &fr, &smooth, true);
        pp_mat4 vp = pp_view_camera_view_proj(&cam, 16.0f / 9.0f);
        float xh, yh, xf, yf;
        PP_CHECK(pp_view_project(&vp, pp_v3_add(root, pp_v3(0, heights[i], 0)), 800, 450, &xh, &yh));
        PP_CHECK(pp_view_project(&vp, root, 800, 450, &xf, &yf));
        printf("  height %.3f m: scale %.3f, head at row %.0f, feet at row %.0f of 450\n", (double)heights[i],
               (double)fr.scale, (double)yh, (double)yf);
        PP_CHECK_MSG(yh > 20.0f && yf < 430.0f, "height %.2f: head row %.1f, feet row %.1f", (double)heights[i],
                     (double)yh, (double)yf);
        /* the same share of the picture at every size */
        PP_CHECK_MSG((yf - yh) > 0.25f * 450.0f && (yf - yh) < 0.6f * 450.0f, "height %.2f: %.1f rows",
                     (double)heights[i], (double)(yf - yh));
        /* the puppet's camera is the one the screenshots were taken with */
        if (i == 1) {
            PP_CHECK_NEAR(fr.scale, 1.0, 1e-6);
            PP_CHECK_NEAR(cam.eye.x, root.x + 1.9, 1e-5);
            PP_CHECK_NEAR(cam.eye.y, 0.6 + 0.9, 1e-5);
            PP_CHECK_NEAR(cam.eye.z, root.z - 1.8, 1e-5);
        }
    }
    /* the fixed camera of before cuts a 2.3 m character's head off: the check above can fail */
    pp_view_framing one = pp_view_framing_from_bounds(pp_v3(0, 0, 0), pp_v3(0, 1.015f, 0));
    pp_vec3 smooth;
    pp_view_camera cam = pp_view_follow_camera(pp_v3(0, 0, 0), &one, &smooth, true);
    pp_mat4 vp = pp_view_camera_view_proj(&cam, 16.0f / 9.0f);
    float x, y;
    PP_CHECK(pp_view_project(&vp, pp_v3(0, 2.3f, 0), 800, 450, &x, &y) && y < 20.0f);
    /* phone camera: the puppet sees through the phone; a big character from behind it */
    pp_quat q = pp_quat_axis_angle(pp_v3(0, 1, 0), 0.7f);
    pp_view_camera pc = pp_view_phone_camera(pp_v3(1, 1.3f, 2), q, &one);
    PP_CHECK_NEAR(pp_v3_len(pp_v3_sub(pc.eye, pp_v3(1, 1.3f, 2))), 0.0, 1e-6);
    pp_view_framing big = pp_view_framing_from_bounds(pp_v3(0, 0, 0), pp_v3(0, 2.03f, 0));
    pc = pp_view_phone_camera(pp_v3(1, 1.3f, 2), q, &big);
    pp_vec3 back = pp_v3_sub(pc.eye, pp_v3(1, 1.3f, 2));
    PP_CHECK_NEAR(pp_v3_len(back), 2.0 * 1.015, 1e-4);
    PP_CHECK(pp_v3_dot(back, pp_quat_rotate(q, pp_v3(0, 0, -1))) < 0.0f); /* behind: the view looks along -Z */
    /* degenerate bounds: a sane height */
    pp_view_framing z = pp_view_framing_from_bounds(pp_v3(0, 0, 0), pp_v3(0, 0, 0));
    PP_CHECK(z.height >= 0.1f && z.scale > 0.0f);
    z = pp_view_framing_from_bounds(pp_v3(0, 0, 0), pp_v3(0, NAN, 0));
    PP_CHECK(isfinite(z.scale) && z.scale > 0.0f);
}

/* Character pixels (with != without) of a picture: rows spanned, hue bins, count. */
typedef struct char_stats { int top, bottom, pixels, hue_bins; } char_stats;

static char_stats character_stats(const uint8_t *with, const uint8_t *without, int w, int h) {
    char_stats st = {h, -1, 0, 0};
    int bins[36] = {0};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const uint8_t *p = with + ((size_t)y * (size_t)w + (size_t)x) * 4, *q = without + ((size_t)y * (size_t)w + (size_t)x) * 4;
            int d = abs(p[0] - q[0]) + abs(p[1] - q[1]) + abs(p[2] - q[2]);
            if (d < 24) continue;
            ++st.pixels;
            if (y < st.top) st.top = y;
            if (y > st.bottom) st.bottom = y;
            int mx = p[0] > p[1] ? (p[0] > p[2] ? p[0] : p[2]) : (p[1] > p[2] ? p[1] : p[2]);
            int mn = p[0] < p[1] ? (p[0] < p[2] ? p[0] : p[2]) : (p[1] < p[2] ? p[1] : p[2]);
            if (mx < 40 || mx - mn < 0.2 * mx) continue; /* grey: no hue */
            float r = p[0], g = p[1], b = p[2], c = (float)(mx - mn), hue;
            if (mx == p[0]) hue = fmodf((g - b) / c + 6.0f, 6.0f);
            else if (mx == p[1]) hue = (b - r) / c + 2.0f;
            else hue = (r - g) / c + 4.0f;
            int bin = (int)(hue * 6.0f);
            bins[bin < 0 ? 0 : bin > 35 ? 35 : bin]++;
        }
    for (int i = 0; i < 36; ++i)
        if (bins[i] >= 8) ++st.hue_bins;
    return st;
}

#define BW 400
#define BH 225

/* Renders a pack with the follow camera framed from its bounds (clip playback of clip). */
static bool render_framed(const char *pack, const char *clip, bool no_textures, uint8_t *with, uint8_t *without,
                          pp_view_framing *out_fr, uint32_t *out_textures) {
    pp_diag d = {0};
    pp_view_scene_desc sd;
    memset(&sd, 0, sizeof sd);
    sd.pack_path = pack;
    sd.clip = clip;
    sd.no_textures = no_textures;
    pp_view_scene *scene = NULL;
    if (pp_view_scene_create(&sd, &scene, &d) != PP_OK) {
        PP_CHECK_MSG(0, "%s: %s", pack, d.message);
        return false;
    }
    const char *warn = pp_view_scene_warnings(scene);
    PP_CHECK_MSG(warn[0] == '\0', "%s: %s", pack, warn);
    *out_textures = 0;
    for (uint32_t i = 0; i < pp_view_scene_texture_count(scene); ++i)
        if (pp_view_scene_texture(scene, i)->rgba) ++*out_textures;
    pp_vec3 lo, hi;
    pp_view_scene_bounds(scene, &lo, &hi);
    *out_fr = pp_view_framing_from_bounds(lo, hi);
    pp_view_renderer *r = NULL;
    if (pp_view_renderer_create(BW, BH, scene, &r, &d) != PP_OK) {
        PP_CHECK_MSG(0, "renderer: %s", d.message);
        pp_view_scene_destroy(scene);
        return false;
    }
    pp_phone_sample s;
    memset(&s, 0, sizeof s);
    s.orientation = pp_quat_identity();
    pp_view_scene_frame f;
    for (int k = 0; k < 8; ++k) {
        s.time = k / 30.0;
        PP_CHECK(pp_view_scene_update(scene, &s, 1.0f / 30.0f, &f, &d) == PP_OK);
    }
    pp_vec3 smooth;
    pp_view_camera cam = pp_view_follow_camera(f.root, out_fr, &smooth, true);
    pp_view_draw draw;
    memset(&draw, 0, sizeof draw);
    draw.hide_hud = true;
    pp_view_render_frame(r, &cam, &f, &draw);
    pp_view_render_read(r, with);
    draw.hide_character = true;
    pp_view_render_frame(r, &cam, &f, &draw);
    pp_view_render_read(r, without);
    pp_view_renderer_destroy(r);
    pp_view_scene_destroy(scene);
    return true;
}

/* A baked character from a real file: framed whole (head and feet inside the picture, a
 * fair share of it); when the pack has textures they are drawn (more hues than the flat
 * colours, and a different picture). */
static void check_real_pack(const char *pack, const char *clip) {
    static uint8_t with[BW * BH * 4], without[BW * BH * 4], flat[BW * BH * 4], flat_bg[BW * BH * 4];
    pp_view_framing fr;
    uint32_t textures = 0, none = 0;
    if (!render_framed(pack, clip, false, with, without, &fr, &textures)) return;
    char_stats st = character_stats(with, without, BW, BH);
    printf("  %s: height %.3f m (scale %.3f), %u textures, character rows %d..%d of %d, %d px, %d hue bins\n", pack,
           (double)fr.height, (double)fr.scale, textures, st.top, st.bottom, BH, st.pixels, st.hue_bins);
    PP_CHECK_MSG(st.top > 2 && st.bottom < BH - 3, "%s: character rows %d..%d touch the frame", pack, st.top, st.bottom);
    PP_CHECK_MSG(st.bottom - st.top > BH / 5, "%s: character only %d rows tall", pack, st.bottom - st.top);
    if (textures == 0) return;
    if (!render_framed(pack, clip, true, flat, flat_bg, &fr, &none)) return;
    PP_CHECK_EQ_INT(none, 0);
    char_stats fs = character_stats(flat, flat_bg, BW, BH);
    long diff = 0, n = 0;
    for (size_t i = 0; i < (size_t)BW * BH; ++i) {
        int d = abs(with[i * 4] - without[i * 4]) + abs(with[i * 4 + 1] - without[i * 4 + 1]);
        if (d < 24) continue;
        ++n;
        diff += abs(with[i * 4] - flat[i * 4]) + abs(with[i * 4 + 1] - flat[i * 4 + 1]) + abs(with[i * 4 + 2] - flat[i * 4 + 2]);
    }
    printf("  textured: %d hue bins, flat: %d; mean |textured - flat| %.1f over %ld px\n", st.hue_bins, fs.hue_bins,
           n ? (double)diff / (double)n : 0.0, n);
    PP_CHECK_MSG(st.hue_bins > fs.hue_bins, "textured %d hue bins, flat %d", st.hue_bins, fs.hue_bins);
    PP_CHECK_MSG(n > 0 && diff / n > 20, "textured and flat differ by %ld per pixel", n ? diff / n : 0);
}

static const char *g_real_pack, *g_real_clip;
static void test_real_pack(void) { check_real_pack(g_real_pack, g_real_clip); }


/* The pairing QR code in the HUD: a module pattern drawn black on white in the bottom-right
 * corner, one square per module, read back from the pixels exactly. */
static void test_qr_hud(void) {
    pp_view_scene_desc sd = walk_desc();
    pp_diag d = {0};
    pp_view_scene *scene = NULL;
    pp_view_renderer *r = NULL;
    if (pp_view_scene_create(&sd, &scene, &d) != PP_OK || pp_view_renderer_create(W, H, scene, &r, &d) != PP_OK) {
        PP_CHECK_MSG(0, "%s", d.message);
        pp_view_scene_destroy(scene);
        return;
    }
    enum { N = 21 };
    uint8_t qr[N * N];
    for (uint32_t i = 0; i < N * N; ++i) qr[i] = (uint8_t)((i * 7u + i / N) % 3u == 0u);
    pp_phone_sample s;
    memset(&s, 0, sizeof s);
    s.orientation = pp_quat_identity();
    pp_view_scene_frame f;
    PP_CHECK(pp_view_scene_update(scene, &s, 1.0f / 30.0f, &f, &d) == PP_OK);
    pp_view_camera cam = test_camera();
    pp_view_draw draw;
    memset(&draw, 0, sizeof draw);
    draw.qr = qr;
    draw.qr_width = N;
    pp_view_render_frame(r, &cam, &f, &draw);
    static uint8_t px[W * H * 4];
    pp_view_render_read(r, px);
    /* the same geometry the renderer uses: integer pixels per module, 4-module quiet zone */
    const uint32_t total = N + 8, m = (uint32_t)((float)H * 0.34f) / total < 2 ? 2 : (uint32_t)((float)H * 0.34f) / total;
    const uint32_t side = m * total, x0 = W - side - 14, y0 = H - side - 14;
    uint32_t wrong = 0;
    for (uint32_t y = 0; y < N; ++y)
        for (uint32_t x = 0; x < N; ++x) {
            const uint32_t cx = x0 + (x + 4) * m + m / 2, cy = y0 + (y + 4) * m + m / 2;
            const uint8_t v = px[(cy * W + cx) * 4];
            if ((qr[y * N + x] && v > 40) || (!qr[y * N + x] && v < 215)) ++wrong;
        }
    const uint8_t quiet = px[((y0 + m) * W + x0 + m) * 4];
    printf("  QR %ux%u modules at %u px each: %u of %u modules read back wrong; quiet zone %u\n", N, N, m, wrong, N * N, quiet);
    PP_CHECK_EQ_INT(wrong, 0);
    PP_CHECK(quiet > 215);
    pp_view_renderer_destroy(r);
    pp_view_scene_destroy(scene);
}

int main(int argc, char **argv) {
    pp_diag d = {0};
    if (argc > 2 && strcmp(argv[1], "--real") == 0) {
        /* test_view_render --real PACK CLIP: a character baked from ../shared (skips when absent) */
        if (access(argv[2], R_OK) != 0) pp_test_skip("no pack baked from ../shared");
        if (pp_view_egl_create(&g_egl, &d) != PP_OK) pp_test_skip("no EGL");
        g_real_pack = argv[2];
        g_real_clip = argc > 3 ? argv[3] : NULL;
        PP_RUN(test_real_pack);
        pp_view_egl_destroy(g_egl);
        return pp_test_finish();
    }
    if (argc > 1) {
        /* character mode: test_view_render BAKED.pack */
#if defined(PP_VIEW_HAVE_CHARACTER)
        g_baked_pack = argv[1];
        if (access(g_baked_pack, R_OK) != 0) pp_test_skip("no baked pack");
        if (pp_view_egl_create(&g_egl, &d) != PP_OK) pp_test_skip("no EGL");
        PP_RUN(test_character_and_reload);
        g_real_pack = g_baked_pack;
        g_real_clip = "walk";
        PP_RUN(test_real_pack);
        pp_view_egl_destroy(g_egl);
        return pp_test_finish();
#else
        pp_test_skip("built without the runtime character");
#endif
    }
    PP_RUN(test_projection_math);
    PP_RUN(test_bone_mesh);
    PP_RUN(test_texture_section);
    PP_RUN(test_framing_math);
    if (pp_view_egl_create(&g_egl, &d) != PP_OK) {
        printf("no EGL device: %s\n", d.message);
        pp_test_skip("no EGL");
    }
    char gl[256];
    printf("GL: %s\n", pp_view_gl_description(gl, sizeof gl));
    PP_RUN(test_character_where_runtime_says);
    PP_RUN(test_repeatable);
    PP_RUN(test_bad_inputs);
    PP_RUN(test_qr_hud);
    pp_view_egl_destroy(g_egl);
    return pp_test_finish();
}
