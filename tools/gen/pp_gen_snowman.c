/* pp_gen_snowman.c: the snowball cage and the snowman rig (derived from the puppet). */
#include "pp_gen_snowman.h"
#include "pp_gen_body.h"
#include "pp_gen_motion.h"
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

static void ellipsoid(pp_gen_shape *sh, pp_vec3 c, float r_side, float r_up, uint16_t joint, uint32_t rings,
                      uint32_t segs, paint_col *col) {
    pp_gen_ellipsoid e = {0};
    e.centre = c;
    e.u = pp_v3(0, 1, 0);
    e.a = pp_v3(0, 0, 1);
    e.b = pp_v3(1, 0, 0);
    e.ru = r_up;
    e.ra = e.rb = r_side;
    e.rings = rings;
    e.segments = segs;
    e.joint0 = joint;
    e.floor_y = -INFINITY;
    e.color = paint_flat;
    e.user = col;
    pp_gen_shape_ellipsoid(sh, &e);
}
static void ball(pp_gen_shape *sh, pp_vec3 c, float r, uint16_t joint, uint32_t rings, uint32_t segs, paint_col *col) {
    ellipsoid(sh, c, r, r, joint, rings, segs, col);
}

/* the boot: the puppet's shoe scaled by the leg scale, toe part on the toe joint */
typedef struct boot_infl { uint16_t foot, toe; float k; } boot_infl;
static void boot_influence(float t, void *user, uint16_t *j0, uint16_t *j1, float *w1) {
    const boot_infl *b = (const boot_infl *)user;
    const float z = b->k * (0.04f + 0.085f * t);
    *j0 = b->foot;
    *j1 = b->toe;
    *w1 = pp_gen_smoothstep(0.065f * b->k, 0.10f * b->k, z);
}

static int radius_ok(float r) { return isfinite(r) && r >= 0.02f && r <= 5.0f; }

static int starts(const char *s, const char *prefix) { return strncmp(s, prefix, strlen(prefix)) == 0; }

/* The snowman's rest offset of the puppet joint `name` (puppet offset po): the legs
 * scaled, the spine, neck, head and twig arms from the runtime's fit (one rule for the
 * rig and for the runtime: runtime/world/pp_snowman.h). */
static int snow_offset(const pp_snowman_fit *fit, const char *name, pp_vec3 po, pp_vec3 *out) {
    if (!strcmp(name, "root")) {
        *out = po;
        return 1;
    }
    if (!strcmp(name, "pelvis") || starts(name, "thigh_") || starts(name, "shin_") || starts(name, "foot_") ||
        starts(name, "toe_")) {
        *out = pp_v3_scale(po, fit->leg_scale);
        return 1;
    }
    for (uint32_t j = 0; j < PP_SNOWMAN_JOINT_COUNT; ++j)
        if (!strcmp(name, pp_snowman_joint_name((pp_snowman_joint)j))) {
            *out = fit->offset[j];
            return 1;
        }
    return 0;
}

/* Copies the puppet's clips onto the snowman (see the header). */
static pp_result retarget_clips(const pp_gen_character *pup, pp_gen_character *c, float k, int32_t pelvis,
                                pp_diag *diag) {
    for (uint32_t i = 0; i < pup->clip_count; ++i) {
        const pp_gen_clip *src = &pup->clips[i];
        pp_gen_clip *dst = pp_gen_add_clip(c, src->name, src->key_count, src->loop, diag);
        if (!dst) return diag ? diag->code : PP_ERR_LIMIT;
        dst->locomotion = src->locomotion;
        dst->design_speed = src->design_speed * k;
        dst->contact_count = src->contact_count;
        memcpy(dst->contacts, src->contacts, sizeof dst->contacts);
        for (uint32_t f = 0; f < src->key_count; ++f) {
            const pp_transform *a = src->frames + (size_t)f * pup->joint_count;
            pp_transform *b = dst->frames + (size_t)f * c->joint_count;
            for (uint32_t j = 0; j < c->joint_count; ++j) {
                b[j].rotation = a[j].rotation;
                b[j].scale = a[j].scale;
                b[j].translation = (c->parents[j] < 0 || (int32_t)j == pelvis) ? pp_v3_scale(a[j].translation, k)
                                                                              : c->rest[j].translation;
            }
        }
    }
    return PP_OK;
}

/* Lowest mesh point of clip i at key f. */
static float clip_min_y(const pp_gen_character *c, const pp_gen_clip *g, uint32_t f) {
    pp_mat4 model[PP_GEN_MAX_JOINTS];
    pp_gen_fk(c, g->frames + (size_t)f * c->joint_count, model);
    return pp_gen_mesh_min_y(c, model);
}

/* The body out of the floor: locomotion clips must keep it there by design (a ball in
 * the floor is a build error naming the clip); the one-shot clips (get_up lies on its
 * back) are lifted by the pelvis where a ball would go through. */
static pp_result keep_above_floor(pp_gen_character *c, int32_t pelvis, float k, pp_diag *diag) {
    for (uint32_t i = 0; i < c->clip_count; ++i) {
        pp_gen_clip *g = &c->clips[i];
        for (uint32_t f = 0; f < g->key_count; ++f) {
            float lo = clip_min_y(c, g, f);
            if (g->locomotion || g->loop) {
                if (lo < -0.004f * k)
                    return pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0,
                                       "snowman clip '%s' key %u: the body is %.3f m in the floor (a ball too big for the legs)",
                                       g->name, f, (double)-lo);
                continue;
            }
            pp_transform *pv = &g->frames[(size_t)f * c->joint_count + (uint32_t)pelvis];
            for (int iter = 0; iter < 4 && lo < 0.0f; ++iter) {
                pv->translation.y += -lo + 0.0005f;
                lo = clip_min_y(c, g, f);
            }
        }
    }
    return PP_OK;
}

pp_result pp_gen_snowman_rig_create(const pp_gen_snowman_desc *desc, pp_gen_character **out, pp_diag *diag) {
    *out = NULL;
    const float rb = desc && desc->bottom_radius != 0.0f ? desc->bottom_radius : PP_SNOWMAN_REFERENCE_BOTTOM;
    const float rm = desc && desc->middle_radius != 0.0f ? desc->middle_radius : PP_SNOWMAN_REFERENCE_MIDDLE;
    const float rh = desc && desc->head_radius != 0.0f ? desc->head_radius : PP_SNOWMAN_REFERENCE_HEAD;
    if (!radius_ok(rb) || !radius_ok(rm) || !radius_ok(rh))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "snowman radii must be between 0.02 and 5 m (got bottom %g, middle %g, head %g)", (double)rb,
                           (double)rm, (double)rh);
    if (rm > 2.0f * rb || rh > 2.0f * rm)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "snowman would topple: a ball more than twice the one below it (bottom %g, middle %g, head %g)",
                           (double)rb, (double)rm, (double)rh);
    const float ball_radii[3] = {rb, rm, rh};
    pp_snowman_desc fd;
    pp_snowman_desc_init(&fd);
    fd.radii = ball_radii;
    fd.ball_count = 3;
    fd.has_head = true;
    pp_snowman_fit fit;
    pp_result r = pp_snowman_fit_compute(&fd, &fit, diag);
    if (r != PP_OK) return r;
    pp_gen_character *pup = NULL, *c = NULL;
    r = pp_gen_puppet_create(&pup, diag);
    if (r != PP_OK) return r;
    r = pp_gen_create_empty("snowman", &c, diag);
    if (r != PP_OK) {
        pp_gen_destroy(pup);
        return r;
    }
    const float sink_bm = PP_SNOWMAN_SINK * fminf(rb, rm);
    const float k = fit.leg_scale;
    /* the puppet's joints, in its order: same names, same parents */
    for (uint32_t j = 0; j < pup->joint_count && r == PP_OK; ++j) {
        pp_vec3 off;
        if (!snow_offset(&fit, pup->joint_names[j], pup->rest[j].translation, &off))
            r = pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "snowman: no rule for the puppet's joint '%s'",
                            pup->joint_names[j]);
        else if (pp_gen_add_joint(c, pup->joint_names[j], pup->parents[j], off) != (int32_t)j)
            r = pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "snowman: too many joints");
    }
    const int32_t pelvis = pp_gen_find_joint(c, "pelvis"), spine = pp_gen_find_joint(c, "spine"),
                  chest = pp_gen_find_joint(c, "chest"), neck = pp_gen_find_joint(c, "neck"),
                  head = pp_gen_find_joint(c, "head");
    if (r == PP_OK && (pelvis < 0 || spine < 0 || chest < 0 || neck < 0 || head < 0))
        r = pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "snowman: the puppet's spine chain is incomplete");
    if (r == PP_OK) {
        pp_gen_shape sh;
        pp_gen_shape_init(&sh);
        paint_col snow = {0xf4f8ffu}, coal = {0x1e1e22u}, carrot = {0xf07a1au}, twig = {0x6b4423u},
                  scarf = {0xc8323cu}, boot = {0x26262cu};
        const pp_vec3 pb = pp_gen_joint_bind_position(c, pelvis), pm = pp_gen_joint_bind_position(c, chest),
                      pn = pp_gen_joint_bind_position(c, neck), ph = pp_gen_joint_bind_position(c, head);
        ball(&sh, pb, rb, (uint16_t)pelvis, 24, 32, &snow);
        /* the snow filling the crease between bottom and middle ball bends with the spine */
        ellipsoid(&sh, pp_v3(0, pb.y + rb - sink_bm, 0), 0.56f * fminf(rb, rm), 0.30f * fminf(rb, rm), (uint16_t)spine,
                  10, 28, &snow);
        ball(&sh, pm, rm, (uint16_t)chest, 22, 30, &snow);
        ellipsoid(&sh, pn, 0.60f * fminf(rm, rh), 0.20f * fminf(rm, rh), (uint16_t)neck, 10, 24, &scarf);
        ball(&sh, ph, rh, (uint16_t)head, 20, 28, &snow);
        for (int s = 0; s < 2; ++s) {
            const float x = s == 0 ? 1.0f : -1.0f;
            ball(&sh, pp_v3(x * 0.35f * rh, ph.y + 0.25f * rh, 0.90f * rh), 0.10f * rh, (uint16_t)head, 8, 10, &coal);
        }
        for (int b = 0; b < 3; ++b) {
            const float a = (float)(b - 1) * 0.35f;
            ball(&sh, pp_v3(0, pm.y + rm * sinf(a), rm * cosf(a) * 0.98f), 0.07f * rm, (uint16_t)chest, 8, 10, &coal);
        }
        {
            const pp_vec3 pts[2] = {pp_v3(0, ph.y, 0.8f * rh), pp_v3(0, ph.y - 0.05f * rh, 1.6f * rh)};
            const float radii[2] = {0.12f * rh, 0.02f * rh};
            const uint16_t joints[1] = {(uint16_t)head};
            pp_gen_chain ch = {pts, radii, joints, 2, 1.0f, 0.0f, pp_v3(1, 0, 0), 12, 0.01f, paint_flat, &carrot};
            pp_gen_shape_capsule_chain(&sh, &ch);
        }
        for (int s = 0; s < 2 && r == PP_OK; ++s) {
            const char *suf = s == 0 ? "_l" : "_r";
            char n[PP_GEN_NAME_MAX];
            int32_t arm[3], leg[4];
            static const char *const arm_names[3] = {"upper_arm", "forearm", "hand"};
            static const char *const leg_names[4] = {"thigh", "shin", "foot", "toe"};
            for (int i = 0; i < 3; ++i) {
                snprintf(n, sizeof n, "%s%s", arm_names[i], suf);
                arm[i] = pp_gen_find_joint(c, n);
            }
            for (int i = 0; i < 4; ++i) {
                snprintf(n, sizeof n, "%s%s", leg_names[i], suf);
                leg[i] = pp_gen_find_joint(c, n);
            }
            if (arm[0] < 0 || arm[1] < 0 || arm[2] < 0 || leg[0] < 0 || leg[1] < 0 || leg[2] < 0 || leg[3] < 0) {
                r = pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "snowman: the puppet's limbs are incomplete");
                break;
            }
            /* twig arm with a two-pronged end on the hand */
            const pp_vec3 a0 = pp_gen_joint_bind_position(c, arm[0]), a1 = pp_gen_joint_bind_position(c, arm[1]),
                          a2 = pp_gen_joint_bind_position(c, arm[2]);
            {
                const pp_vec3 pts[3] = {a0, a1, a2};
                const float radii[3] = {0.025f * rm + 0.004f, 0.02f * rm + 0.003f, 0.015f * rm + 0.002f};
                const uint16_t joints[2] = {(uint16_t)arm[0], (uint16_t)arm[1]};
                pp_gen_chain ch = {pts, radii, joints, 3, 1.0f, 0.02f * rm, pp_v3(0, 0, 1), 10, 0.02f * rm, paint_flat, &twig};
                pp_gen_shape_capsule_chain(&sh, &ch);
            }
            const pp_vec3 dir = pp_v3_normalize(pp_v3_sub(a2, a1));
            for (int p = 0; p < 2; ++p) {
                const pp_vec3 side = pp_v3(0, 0, p == 0 ? 1.0f : -1.0f);
                const pp_vec3 tip = pp_v3_add(a2, pp_v3_add(pp_v3_scale(dir, 0.28f * rm), pp_v3_scale(side, 0.10f * rm)));
                const pp_vec3 pts[2] = {a2, tip};
                const float radii[2] = {0.015f * rm + 0.002f, 0.008f * rm + 0.001f};
                const uint16_t joints[1] = {(uint16_t)arm[2]};
                pp_gen_chain ch = {pts, radii, joints, 2, 1.0f, 0.0f, pp_v3(0, 1, 0), 8, 0.02f * rm, paint_flat, &twig};
                pp_gen_shape_capsule_chain(&sh, &ch);
            }
            /* stubby snow leg (mostly inside the bottom ball) and a boot */
            const pp_vec3 hip = pp_gen_joint_bind_position(c, leg[0]), knee = pp_gen_joint_bind_position(c, leg[1]),
                          ankle = pp_gen_joint_bind_position(c, leg[2]);
            {
                const pp_vec3 pts[3] = {hip, knee, ankle};
                const float radii[3] = {0.050f * k, 0.042f * k, 0.034f * k};
                const uint16_t joints[2] = {(uint16_t)leg[0], (uint16_t)leg[1]};
                pp_gen_chain ch = {pts, radii, joints, 3, 1.0f, 0.035f * k, pp_v3(1, 0, 0), 16, 0.012f * k,
                                   paint_flat, &snow};
                pp_gen_shape_capsule_chain(&sh, &ch);
            }
            boot_infl bi = {(uint16_t)leg[2], (uint16_t)leg[3], k};
            pp_gen_ellipsoid e = {0};
            e.centre = pp_v3(ankle.x, 0.038f * k, 0.04f * k);
            e.u = pp_v3(0, 0, 1);
            e.a = pp_v3(1, 0, 0);
            e.b = pp_v3(0, 1, 0);
            e.ru = 0.085f * k;
            e.ra = 0.048f * k;
            e.rb = 0.042f * k;
            e.rings = 18;
            e.segments = 20;
            e.joint0 = (uint16_t)leg[2];
            e.influence = boot_influence;
            e.influence_user = &bi;
            e.floor_y = PP_PUPPET_SOLE_Y * k;
            e.color = paint_flat;
            e.user = &boot;
            pp_gen_shape_ellipsoid(&sh, &e);
        }
        if (r == PP_OK)
            r = pp_gen_shape_finish(&sh, c, diag);
        else
            pp_gen_shape_free(&sh);
    }
    if (r == PP_OK) r = retarget_clips(pup, c, k, pelvis, diag);
    if (r == PP_OK) r = keep_above_floor(c, pelvis, k, diag);
    if (r == PP_OK) {
        const pp_vec3 ph = pp_gen_joint_bind_position(c, head);
        snprintf(c->extras_json, sizeof c->extras_json,
                 "{\"puppetphone\":{\"kind\":\"character\",\"derived_from\":\"puppet\",\"height\":%.6g,"
                 "\"bottom_radius\":%.6g,\"middle_radius\":%.6g,\"head_radius\":%.6g,\"leg_scale\":%.6g,"
                 "\"ball_sink\":%.6g,\"up\":\"+Y\",\"forward\":\"+Z\",\"left\":\"+X\",\"left_foot\":\"foot_l\","
                 "\"right_foot\":\"foot_r\",\"left_hand\":\"hand_l\",\"right_hand\":\"hand_r\",\"root\":\"root\"}}",
                 (double)(ph.y + rh), (double)rb, (double)rm, (double)rh, (double)fit.leg_scale, (double)PP_SNOWMAN_SINK);
        c->roughness = 0.9f;
        r = pp_gen_validate(c, diag);
    }
    pp_gen_destroy(pup);
    if (r != PP_OK) {
        pp_gen_destroy(c);
        return r;
    }
    *out = c;
    return PP_OK;
}
