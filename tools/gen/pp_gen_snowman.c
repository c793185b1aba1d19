/* pp_gen_snowman.c: the snowball cage and the snowman rig template. */
#include "pp_gen_snowman.h"
#include "pp_gen_shape.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Catmull-Clark limit of the cube [-1,1]^3 lies at radius 0.840..0.866 (5 refinement
 * steps, computed once); half-size 0.586 gives a limit radius of about 0.5. */
#define CAGE_HALF 0.586f

pp_result pp_gen_snowball_cage_create(pp_gen_character **out, pp_diag *diag) {
    *out = NULL;
    pp_gen_character *c;
    pp_result r = pp_gen_create_empty("snowball_cage", &c, diag);
    if (r != PP_OK) return r;
    /* vertex i = (x, y, z) with bits (x: 4, y: 2, z: 1) set for +half */
    static const uint32_t quads[6][4] = {
        {0, 1, 3, 2}, /* -X */ {4, 6, 7, 5}, /* +X */ {0, 4, 5, 1}, /* -Y */
        {2, 3, 7, 6}, /* +Y */ {0, 2, 6, 4}, /* -Z */ {1, 5, 7, 3}, /* +Z */
    };
    r = pp_gen_mesh_alloc(c, 8, 36, diag);
    if (r != PP_OK) {
        pp_gen_destroy(c);
        return r;
    }
    for (uint32_t i = 0; i < 8; ++i) {
        float p[3] = {(i & 4) ? CAGE_HALF : -CAGE_HALF, (i & 2) ? CAGE_HALF : -CAGE_HALF, (i & 1) ? CAGE_HALF : -CAGE_HALF};
        float inv = 1.0f / sqrtf(3.0f * CAGE_HALF * CAGE_HALF);
        for (int k = 0; k < 3; ++k) {
            c->mesh.positions[i * 3 + k] = p[k];
            c->mesh.normals[i * 3 + k] = p[k] * inv;
        }
        /* spherical-ish UVs: longitude and latitude of the corner */
        c->mesh.uvs[i * 2] = 0.5f + atan2f(p[0], p[2]) / (2.0f * PP_PI);
        c->mesh.uvs[i * 2 + 1] = 0.5f - asinf(p[1] * inv) / PP_PI;
        pp_gen_rgb(c->mesh.colors + i * 4, 0xf4f8ffu);
    }
    for (uint32_t q = 0; q < 6; ++q) {
        const uint32_t *v = quads[q];
        uint32_t *t = c->mesh.indices + q * 6;
        t[0] = v[0], t[1] = v[1], t[2] = v[2];
        t[3] = v[0], t[4] = v[2], t[5] = v[3];
    }
    int n = snprintf(c->extras_json, sizeof c->extras_json,
                     "{\"puppetphone\":{\"kind\":\"subdivision_cage\",\"scheme\":\"catmull_clark\","
                     "\"limit_radius\":0.5,\"faces\":\"quads_as_triangle_pairs\",\"quads\":[");
    for (uint32_t q = 0; q < 6 && n > 0 && (size_t)n < sizeof c->extras_json; ++q)
        n += snprintf(c->extras_json + n, sizeof c->extras_json - (size_t)n, "%s[%u,%u,%u,%u]", q ? "," : "",
                      quads[q][0], quads[q][1], quads[q][2], quads[q][3]);
    if (n > 0 && (size_t)n < sizeof c->extras_json) snprintf(c->extras_json + n, sizeof c->extras_json - (size_t)n, "]}}");
    c->base_color[0] = c->base_color[1] = c->base_color[2] = 1.0f;
    c->roughness = 0.9f;
    r = pp_gen_validate(c, diag);
    if (r != PP_OK) {
        pp_gen_destroy(c);
        return r;
    }
    *out = c;
    return PP_OK;
}

typedef struct paint_col { uint32_t hex; } paint_col;
static void paint_flat(pp_vec3 p, pp_vec3 n, void *user, uint8_t rgba[4]) {
    (void)p;
    (void)n;
    pp_gen_rgb(rgba, ((const paint_col *)user)->hex);
}

static void ball(pp_gen_shape *sh, pp_vec3 c, float r, uint16_t joint, uint32_t rings, uint32_t segs, paint_col *col) {
    pp_gen_ellipsoid e = {0};
    e.centre = c;
    e.u = pp_v3(0, 1, 0);
    e.a = pp_v3(0, 0, 1);
    e.b = pp_v3(1, 0, 0);
    e.ru = e.ra = e.rb = r;
    e.rings = rings;
    e.segments = segs;
    e.joint0 = joint;
    e.floor_y = -INFINITY;
    e.color = paint_flat;
    e.user = col;
    pp_gen_shape_ellipsoid(sh, &e);
}

static int radius_ok(float r) { return isfinite(r) && r >= 0.02f && r <= 5.0f; }

pp_result pp_gen_snowman_rig_create(const pp_gen_snowman_desc *desc, pp_gen_character **out, pp_diag *diag) {
    *out = NULL;
    float rb = desc && desc->bottom_radius != 0.0f ? desc->bottom_radius : 0.25f;
    float rm = desc && desc->middle_radius != 0.0f ? desc->middle_radius : 0.18f;
    float rh = desc && desc->head_radius != 0.0f ? desc->head_radius : 0.13f;
    if (!radius_ok(rb) || !radius_ok(rm) || !radius_ok(rh))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "snowman radii must be between 0.02 and 5 m (got bottom %g, middle %g, head %g)", (double)rb,
                           (double)rm, (double)rh);
    if (rm > 2.0f * rb || rh > 2.0f * rm)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "snowman would topple: a ball more than twice the one below it (bottom %g, middle %g, head %g)",
                           (double)rb, (double)rm, (double)rh);
    pp_gen_character *c;
    pp_result r = pp_gen_create_empty("snowman", &c, diag);
    if (r != PP_OK) return r;
    /* balls settle into each other by 15% of the smaller radius */
    const float sink_bm = 0.15f * fminf(rb, rm), sink_mh = 0.15f * fminf(rm, rh);
    const float y_b = rb, y_m = y_b + rb + rm - 2.0f * sink_bm, y_h = y_m + rm + rh - 2.0f * sink_mh;
    const float y_neck = y_m + rm - sink_mh;
    const int32_t root = pp_gen_add_joint(c, "root", -1, pp_v3(0, 0, 0));
    const int32_t pelvis = pp_gen_add_joint(c, "pelvis", root, pp_v3(0, y_b, 0));
    const int32_t chest = pp_gen_add_joint(c, "chest", pelvis, pp_v3(0, y_m - y_b, 0));
    const int32_t neck = pp_gen_add_joint(c, "neck", chest, pp_v3(0, y_neck - y_m, 0));
    const int32_t head = pp_gen_add_joint(c, "head", neck, pp_v3(0, y_h - y_neck, 0));
    int32_t arm[2][3];
    const float arm_len = 1.4f * rm;
    for (int s = 0; s < 2; ++s) {
        const float x = s == 0 ? 1.0f : -1.0f;
        char name[PP_GEN_NAME_MAX];
        /* the stick enters the middle ball at 30 degrees above its equator, pointing out and down */
        snprintf(name, sizeof name, "upper_arm%s", s == 0 ? "_l" : "_r");
        arm[s][0] = pp_gen_add_joint(c, name, chest, pp_v3(x * rm * 0.80f, rm * 0.35f, 0));
        snprintf(name, sizeof name, "forearm%s", s == 0 ? "_l" : "_r");
        arm[s][1] = pp_gen_add_joint(c, name, arm[s][0], pp_v3(x * arm_len * 0.5f * 0.94f, -arm_len * 0.5f * 0.34f, 0));
        snprintf(name, sizeof name, "hand%s", s == 0 ? "_l" : "_r");
        arm[s][2] = pp_gen_add_joint(c, name, arm[s][1], pp_v3(x * arm_len * 0.5f * 0.94f, -arm_len * 0.5f * 0.34f + 0.0f, 0));
    }
    pp_gen_shape sh;
    pp_gen_shape_init(&sh);
    paint_col snow = {0xf4f8ffu}, coal = {0x1e1e22u}, carrot = {0xf07a1au}, twig = {0x6b4423u};
    ball(&sh, pp_v3(0, y_b, 0), rb, (uint16_t)pelvis, 24, 32, &snow);
    ball(&sh, pp_v3(0, y_m, 0), rm, (uint16_t)chest, 22, 30, &snow);
    ball(&sh, pp_v3(0, y_h, 0), rh, (uint16_t)head, 20, 28, &snow);
    for (int s = 0; s < 2; ++s) {
        const float x = s == 0 ? 1.0f : -1.0f;
        ball(&sh, pp_v3(x * 0.35f * rh, y_h + 0.25f * rh, 0.90f * rh), 0.10f * rh, (uint16_t)head, 8, 10, &coal);
    }
    for (int b = 0; b < 3; ++b) {
        float a = (float)(b - 1) * 0.35f;
        ball(&sh, pp_v3(0, y_m + rm * sinf(a), rm * cosf(a) * 0.98f), 0.07f * rm, (uint16_t)chest, 8, 10, &coal);
    }
    {
        const pp_vec3 pts[2] = {pp_v3(0, y_h, 0.8f * rh), pp_v3(0, y_h - 0.05f * rh, 1.6f * rh)};
        const float radii[2] = {0.12f * rh, 0.02f * rh};
        const uint16_t joints[1] = {(uint16_t)head};
        pp_gen_chain ch = {pts, radii, joints, 2, 1.0f, 0.0f, pp_v3(1, 0, 0), 12, 0.01f, paint_flat, &carrot};
        pp_gen_shape_capsule_chain(&sh, &ch);
    }
    for (int s = 0; s < 2; ++s) {
        const pp_vec3 pts[3] = {pp_gen_joint_bind_position(c, arm[s][0]), pp_gen_joint_bind_position(c, arm[s][1]),
                                pp_gen_joint_bind_position(c, arm[s][2])};
        const float radii[3] = {0.02f * rm + 0.004f, 0.016f * rm + 0.003f, 0.012f * rm + 0.002f};
        const uint16_t joints[2] = {(uint16_t)arm[s][0], (uint16_t)arm[s][1]};
        pp_gen_chain ch = {pts, radii, joints, 3, 1.0f, 0.02f * rm, pp_v3(0, 0, 1), 10, 0.02f * rm, paint_flat, &twig};
        pp_gen_shape_capsule_chain(&sh, &ch);
    }
    r = pp_gen_shape_finish(&sh, c, diag);
    if (r == PP_OK) {
        snprintf(c->extras_json, sizeof c->extras_json,
                 "{\"puppetphone\":{\"kind\":\"snowman_rig_template\",\"bottom_radius\":%.6g,\"middle_radius\":%.6g,"
                 "\"head_radius\":%.6g,\"ball_sink\":0.15,\"up\":\"+Y\",\"forward\":\"+Z\",\"left\":\"+X\"}}",
                 (double)rb, (double)rm, (double)rh);
        c->roughness = 0.9f;
        r = pp_gen_validate(c, diag);
    }
    if (r != PP_OK) {
        pp_gen_destroy(c);
        return r;
    }
    *out = c;
    return PP_OK;
}
