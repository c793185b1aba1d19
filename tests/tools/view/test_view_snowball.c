/* test_view_snowball.c: the snowballs of puppet-view --scene drawn as the baked OpenSubdiv
 * LODs (issue 14): the LOD choice by projected radius (pure), the LODs decoded from a baked
 * pack, and a headless frame where a near ball is a shaded disc (lit top, darker bottom,
 * filled, unlike the wireframe), a far one gets a coarser LOD, and the focus one keeps its
 * yellow outline. test_view_snowball BAKED.pack (a pack with a `snowball:` bake section);
 * the render part skips (77) without EGL. */
#include "pp_test.h"
#include "pp_view_render.h"
#include "pp_view_scene.h"
#include "pp_view_snowball.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define W 320
#define H 240

static const char *g_pack;

static void test_lod_choice(void) {
    /* thresholds: LOD k from 64 / 2^k px */
    PP_CHECK_EQ_INT(pp_view_snowball_lod(200.0f, 3), 0);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(64.0f, 3), 0);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(63.9f, 3), 1);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(32.0f, 3), 1);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(31.9f, 3), 2);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(0.5f, 3), 2);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(0.0f, 3), 2);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(20.0f, 5), 2);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(16.0f, 5), 2);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(15.0f, 5), 3);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(1.0f, 5), 4);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(NAN, 3), 2);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(-4.0f, 3), 2);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(INFINITY, 3), 0);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(1.0f, 1), 0);
    PP_CHECK_EQ_INT(pp_view_snowball_lod(1.0f, 0), 0);
    /* never finer as the ball gets smaller, and always a valid level */
    uint32_t prev = 0;
    for (float px = 500.0f; px > 0.1f; px *= 0.97f) {
        const uint32_t l = pp_view_snowball_lod(px, 4);
        PP_CHECK(l >= prev && l < 4);
        prev = l;
    }
    PP_CHECK_EQ_INT(prev, 3);
}

static pp_view_scene *open_scene(void) {
    pp_diag d = {0};
    pp_view_scene_desc sd;
    memset(&sd, 0, sizeof sd);
    sd.pack_path = g_pack;
    pp_view_scene *scene = NULL;
    if (pp_view_scene_create(&sd, &scene, &d) != PP_OK) {
        PP_CHECK_MSG(0, "%s: %s", g_pack, d.message);
        return NULL;
    }
    return scene;
}

static void test_lods_decoded(void) {
    pp_view_scene *scene = open_scene();
    if (!scene) return;
    pp_diag d = {0};
    pp_view_snowball sb;
    PP_CHECK_MSG(pp_view_snowball_load(pp_view_scene_pack(scene), &sb, &d) == PP_OK, "%s", d.message);
    PP_CHECK_EQ_INT(sb.lod_count, 3);   /* content/puppet/puppet.bake.yaml: levels 3 */
    for (uint32_t k = 0; k < sb.lod_count; ++k) {
        const pp_mesh *m = &sb.lods[k];
        PP_CHECK(m->vertex_count > 0 && m->index_count % 3 == 0 && m->index_count > 0);
        if (k > 0) PP_CHECK_MSG(m->index_count < sb.lods[k - 1].index_count, "LOD %u not coarser", k);
        float rmin = 1e9f, rmax = 0.0f;
        for (uint32_t v = 0; v < m->vertex_count; ++v) {
            const float *p = &m->positions[v * 3];
            const float r = sqrtf(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
            rmin = fminf(rmin, r);
            rmax = fmaxf(rmax, r);
        }
        PP_CHECK_MSG(rmin > 0.85f && rmax < 1.05f, "LOD %u radius %.3f..%.3f", k, (double)rmin, (double)rmax);
        printf("LOD %u: %u vertices, %u triangles, radius %.3f..%.3f\n", k, m->vertex_count, m->index_count / 3,
               (double)rmin, (double)rmax);
    }
    /* a pack without the section's LODs: none (the fixture-like empty load) */
    pp_view_snowball none;
    PP_CHECK(pp_view_snowball_load(NULL, &none, &d) == PP_OK && none.lod_count == 0);
    pp_view_snowball_free(&sb);
    pp_view_scene_destroy(scene);
}

static pp_view_world_item ball(pp_vec3 c, float radius, float spin, bool focus) {
    pp_view_world_item it;
    memset(&it, 0, sizeof it);
    it.kind = PP_VIEW_ITEM_SPHERE;
    it.object = 0;
    it.object_kind = PP_OBJECT_SNOWBALL;
    it.half_extents = pp_v3(radius, radius, radius);
    pp_transform t = pp_transform_identity();
    t.translation = c;
    t.rotation = pp_quat_axis_angle(pp_v3(1, 0, 0), spin);   /* rolling */
    t.scale = it.half_extents;
    it.model = pp_mat4_from_transform(&t);
    it.focus = focus;
    return it;
}

typedef struct disc_stats {
    int pixels, changed;          /* inside the projected disc; differing from the background */
    double top_luma, bottom_luma; /* mean over the changed pixels of the upper / lower third */
    int yellow;                   /* focus-coloured pixels within 1.3 radii */
} disc_stats;

static disc_stats disc(const uint8_t *img, const uint8_t *bg, float cx, float cy, float rpx) {
    disc_stats s;
    memset(&s, 0, sizeof s);
    int nt = 0, nb = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float dx = (float)x + 0.5f - cx, dy = (float)y + 0.5f - cy, rr = sqrtf(dx * dx + dy * dy);
            const uint8_t *p = img + ((size_t)y * W + (size_t)x) * 4, *q = bg + ((size_t)y * W + (size_t)x) * 4;
            if (rr < 1.3f * rpx && p[0] > 200 && p[1] > 160 && p[2] < 110) ++s.yellow;
            if (rr > 0.9f * rpx) continue;
            ++s.pixels;
            const int diff = abs(p[0] - q[0]) + abs(p[1] - q[1]) + abs(p[2] - q[2]);
            if (diff < 24) continue;
            ++s.changed;
            const double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
            if (dy < -rpx / 3) { s.top_luma += l; ++nt; }
            if (dy > rpx / 3) { s.bottom_luma += l; ++nb; }
        }
    if (nt) s.top_luma /= nt;
    if (nb) s.bottom_luma /= nb;
    return s;
}

static void test_rendered_balls(void) {
    pp_diag d = {0};
    pp_view_egl *egl = NULL;
    if (pp_view_egl_create(&egl, &d) != PP_OK) {
        printf("no EGL: %s (render part skipped)\n", d.message);
        return;
    }
    pp_view_scene *scene = open_scene();
    pp_view_renderer *r = NULL;
    pp_view_snowball sb;
    memset(&sb, 0, sizeof sb);
    if (!scene || pp_view_renderer_create(W, H, scene, &r, &d) != PP_OK) {
        PP_CHECK_MSG(0, "renderer: %s", d.message);
        goto done;
    }
    PP_CHECK_MSG(pp_view_snowball_load(pp_view_scene_pack(scene), &sb, &d) == PP_OK, "%s", d.message);
    if (sb.lod_count < 2) { PP_CHECK_MSG(0, "need 2+ LODs, have %u", sb.lod_count); goto done; }
    {
        /* from below, so the sky is behind both balls: the near one ~79 px in radius (LOD 0),
         * the far one ~7 px (the coarsest) */
        const pp_vec3 near_c = pp_v3(0.0f, 1.1f, 1.4f), far_c = pp_v3(3.0f, 6.0f, -14.0f);
        const pp_view_camera cam = pp_view_camera_look_at(pp_v3(0, 0.3f, 2.6f), near_c, PP_PI / 3.0f);
        pp_view_world_item items[2] = {ball(near_c, 0.55f, 0.8f, false), ball(far_c, 0.55f, 2.1f, false)};
        uint32_t lods[2] = {123, 123};
        pp_view_draw draw;
        memset(&draw, 0, sizeof draw);
        draw.hide_hud = true;
        draw.hide_character = true;
        const size_t bytes = (size_t)W * H * 4;
        uint8_t *bg = (uint8_t *)malloc(bytes), *shaded = (uint8_t *)malloc(bytes), *wire = (uint8_t *)malloc(bytes),
                *focus = (uint8_t *)malloc(bytes);
        if (!bg || !shaded || !wire || !focus) { PP_CHECK(0); free(bg); free(shaded); free(wire); free(focus); goto done; }
        pp_view_render_frame(r, &cam, NULL, &draw);
        pp_view_render_read(r, bg);
        draw.world_items = items;
        draw.world_item_count = 2;
        draw.out_item_lods = lods;
        pp_view_render_frame(r, &cam, NULL, &draw);   /* wireframe: no LODs set */
        pp_view_render_read(r, wire);
        PP_CHECK(lods[0] == PP_VIEW_SNOWBALL_NONE && lods[1] == PP_VIEW_SNOWBALL_NONE);
        pp_view_renderer_set_snowball(r, &sb);
        pp_view_render_frame(r, &cam, NULL, &draw);
        pp_view_render_read(r, shaded);
        items[0].focus = true;
        pp_view_render_frame(r, &cam, NULL, &draw);
        pp_view_render_read(r, focus);

        /* projected centre and radius of the near ball */
        const pp_mat4 vp = pp_view_camera_view_proj(&cam, (float)W / (float)H);
        float cx = 0, cy = 0;
        PP_CHECK(pp_view_project(&vp, near_c, W, H, &cx, &cy));
        const pp_vec3 fwd = pp_quat_rotate(cam.orientation, pp_v3(0, 0, -1));
        const float px_at_1m = 0.5f * (float)H / tanf(PP_PI / 6.0f);
        const float rpx = 0.55f * px_at_1m / pp_v3_dot(pp_v3_sub(near_c, cam.eye), fwd);
        const float far_rpx = 0.55f * px_at_1m / pp_v3_dot(pp_v3_sub(far_c, cam.eye), fwd);
        float fx = 0, fy = 0;
        PP_CHECK(pp_view_project(&vp, far_c, W, H, &fx, &fy));
        const disc_stats s = disc(shaded, bg, cx, cy, rpx), w = disc(wire, bg, cx, cy, rpx),
                         f = disc(focus, bg, cx, cy, rpx), far = disc(shaded, bg, fx, fy, far_rpx);
        printf("near ball: r %.1f px, LOD %u; far ball: r %.1f px, LOD %u, %d/%d px changed; shaded %d/%d px changed (wire %d), luma top %.1f "
               "bottom %.1f; focus yellow %d px (unfocused %d)\n",
               (double)rpx, lods[0], (double)far_rpx, lods[1], far.changed, far.pixels, s.changed, s.pixels, w.changed, s.top_luma, s.bottom_luma, f.yellow,
               s.yellow);
        PP_CHECK(lods[0] < sb.lod_count && lods[1] < sb.lod_count);
        PP_CHECK_MSG(lods[0] < lods[1], "near LOD %u, far LOD %u", lods[0], lods[1]);
        PP_CHECK_EQ_INT(lods[0], pp_view_snowball_lod(rpx, sb.lod_count));
        PP_CHECK_EQ_INT(lods[1], pp_view_snowball_lod(far_rpx, sb.lod_count));
        PP_CHECK_MSG(far.changed > 0.8 * far.pixels, "far ball: %d of %d", far.changed, far.pixels);
        PP_CHECK_MSG(s.pixels > 500 && s.changed > 0.95 * s.pixels, "shaded: %d of %d", s.changed, s.pixels);
        PP_CHECK_MSG(w.changed < 0.5 * w.pixels, "wireframe fills %d of %d", w.changed, w.pixels);
        PP_CHECK_MSG(s.top_luma > s.bottom_luma + 25.0, "lit top %.1f, bottom %.1f", s.top_luma, s.bottom_luma);
        PP_CHECK_MSG(f.yellow > 40 && s.yellow < 5, "focus outline %d px (unfocused %d)", f.yellow, s.yellow);
        free(bg);
        free(shaded);
        free(wire);
        free(focus);
    }
done:
    pp_view_snowball_free(&sb);
    pp_view_renderer_destroy(r);
    pp_view_scene_destroy(scene);
    pp_view_egl_destroy(egl);
}

int main(int argc, char **argv) {
    PP_RUN(test_lod_choice);
    if (argc < 2 || access(argv[1], R_OK) != 0) {
        printf("no baked pack: LOD choice only\n");
        return pp_test_finish();
    }
    g_pack = argv[1];
    PP_RUN(test_lods_decoded);
    PP_RUN(test_rendered_balls);
    return pp_test_finish();
}
