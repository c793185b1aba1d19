/* pp_gen_body.c: the puppet's joints and its skinned, vertex-coloured body. */
#include "pp_gen_body.h"
#include "pp_gen_shape.h"

#include <math.h>
#include <stdio.h>

enum part_kind { PART_TORSO, PART_SKIN, PART_ARM, PART_LEG, PART_SHOE, PART_WHITE, PART_BLACK, PART_NOSE, PART_MOUTH };
typedef struct part_paint { int kind; int left; } part_paint;

#define COL_SHIRT 0xf2c230u
#define COL_SHORTS 0x4a5368u
#define COL_SKIN 0xf1c7a0u
#define COL_HAIR 0x6b3e1fu
#define COL_LEFT 0x2f6fd6u
#define COL_LEFT_DARK 0x1c3f80u
#define COL_RIGHT 0xd9412bu
#define COL_RIGHT_DARK 0x7f2216u
#define COL_BADGE 0xfaf6e8u

static void paint(pp_vec3 p, pp_vec3 n, void *user, uint8_t rgba[4]) {
    const part_paint *pp = (const part_paint *)user;
    switch (pp->kind) {
    case PART_TORSO:
        if (p.y < 0.50f) {
            pp_gen_rgb(rgba, COL_SHORTS);
        } else {
            /* a round badge on the chest: the front reads at a glance */
            float dx = p.x, dy = p.y - 0.62f;
            if (n.z > 0.3f && dx * dx + dy * dy < 0.045f * 0.045f)
                pp_gen_rgb(rgba, COL_BADGE);
            else
                pp_gen_rgb(rgba, COL_SHIRT);
            if (p.y > 0.755f) pp_gen_rgb(rgba, COL_SKIN); /* neck */
        }
        break;
    case PART_SKIN:
        pp_gen_rgb(rgba, COL_SKIN);
        /* hair: the top and back of the head */
        if (p.y > 0.80f && (p.y > 0.975f || (n.z < -0.2f && p.y > 0.86f) || (n.y > 0.35f && n.z < 0.55f)))
            pp_gen_rgb(rgba, COL_HAIR);
        break;
    case PART_ARM:
        if (p.y > 0.64f)
            pp_gen_rgb(rgba, COL_SHIRT); /* short sleeves */
        else
            pp_gen_rgb(rgba, pp->left ? COL_LEFT : COL_RIGHT);
        break;
    case PART_LEG:
        if (p.y > 0.33f)
            pp_gen_rgb(rgba, COL_SHORTS);
        else
            pp_gen_rgb(rgba, pp->left ? COL_LEFT : COL_RIGHT);
        break;
    case PART_SHOE: pp_gen_rgb(rgba, pp->left ? COL_LEFT_DARK : COL_RIGHT_DARK); break;
    case PART_WHITE: pp_gen_rgb(rgba, 0xffffffu); break;
    case PART_BLACK: pp_gen_rgb(rgba, 0x141414u); break;
    case PART_NOSE: pp_gen_rgb(rgba, 0xe0705au); break;
    default: pp_gen_rgb(rgba, 0x8a2a2au); break;
    }
}

typedef struct foot_infl { uint16_t foot, toe; } foot_infl;
static void foot_influence(float t, void *user, uint16_t *j0, uint16_t *j1, float *w1) {
    const foot_infl *f = (const foot_infl *)user;
    /* t in [-1, 1] heel..tip over z in [-0.045, 0.125]; the toe joint is at z 0.085 */
    float z = 0.04f + 0.085f * t;
    *j0 = f->foot;
    *j1 = f->toe;
    *w1 = pp_gen_smoothstep(0.065f, 0.10f, z);
}

static void add_sphere(pp_gen_shape *sh, pp_vec3 c, float rx, float ry, float rz, uint16_t joint, uint32_t rings,
                       uint32_t segs, part_paint *paint_user) {
    pp_gen_ellipsoid e = {0};
    e.centre = c;
    e.u = pp_v3(0, 1, 0);
    e.a = pp_v3(0, 0, 1);
    e.b = pp_v3(1, 0, 0); /* z x x = y */
    e.ru = ry;
    e.ra = rz;
    e.rb = rx;
    e.rings = rings;
    e.segments = segs;
    e.joint0 = joint;
    e.floor_y = -INFINITY;
    e.color = paint;
    e.user = paint_user;
    pp_gen_shape_ellipsoid(sh, &e);
}

pp_result pp_gen_puppet_body(pp_gen_character *c, pp_diag *diag) {
    const int32_t root = pp_gen_add_joint(c, "root", -1, pp_v3(0, 0, 0));
    const int32_t pelvis = pp_gen_add_joint(c, "pelvis", root, pp_v3(0, PP_PUPPET_PELVIS_Y, 0));
    const int32_t spine = pp_gen_add_joint(c, "spine", pelvis, pp_v3(0, 0.08f, 0));
    const int32_t chest = pp_gen_add_joint(c, "chest", spine, pp_v3(0, 0.11f, 0));
    const int32_t neck = pp_gen_add_joint(c, "neck", chest, pp_v3(0, 0.12f, 0));
    const int32_t head = pp_gen_add_joint(c, "head", neck, pp_v3(0, 0.05f, 0));
    int32_t arm[2][4], leg[2][4];
    for (int s = 0; s < 2; ++s) {
        const float x = s == 0 ? 1.0f : -1.0f;
        const char *suf = s == 0 ? "_l" : "_r";
        char name[PP_GEN_NAME_MAX];
        snprintf(name, sizeof name, "shoulder%s", suf);
        arm[s][0] = pp_gen_add_joint(c, name, chest, pp_v3(0.045f * x, 0.085f, 0));
        snprintf(name, sizeof name, "upper_arm%s", suf);
        arm[s][1] = pp_gen_add_joint(c, name, arm[s][0], pp_v3(0.075f * x, -0.005f, 0));
        snprintf(name, sizeof name, "forearm%s", suf);
        arm[s][2] = pp_gen_add_joint(c, name, arm[s][1], pp_v3(0.035f * x, -0.135f, 0));
        snprintf(name, sizeof name, "hand%s", suf);
        arm[s][3] = pp_gen_add_joint(c, name, arm[s][2], pp_v3(0.02f * x, -0.125f, 0));
    }
    for (int s = 0; s < 2; ++s) {
        const float x = s == 0 ? 1.0f : -1.0f;
        const char *suf = s == 0 ? "_l" : "_r";
        char name[PP_GEN_NAME_MAX];
        snprintf(name, sizeof name, "thigh%s", suf);
        leg[s][0] = pp_gen_add_joint(c, name, pelvis, pp_v3(PP_PUPPET_HIP_X * x, PP_PUPPET_HIP_Y - PP_PUPPET_PELVIS_Y, 0));
        snprintf(name, sizeof name, "shin%s", suf);
        leg[s][1] = pp_gen_add_joint(c, name, leg[s][0], pp_v3(0, -PP_PUPPET_THIGH, 0));
        snprintf(name, sizeof name, "foot%s", suf);
        leg[s][2] = pp_gen_add_joint(c, name, leg[s][1], pp_v3(0, -PP_PUPPET_SHIN, 0));
        snprintf(name, sizeof name, "toe%s", suf);
        leg[s][3] = pp_gen_add_joint(c, name, leg[s][2], pp_v3(0, 0.02f - PP_PUPPET_ANKLE_Y, 0.085f));
    }
    if (leg[1][3] < 0 || head < 0)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "puppet: too many joints");

    pp_gen_shape sh;
    pp_gen_shape_init(&sh);
    part_paint torso_p = {PART_TORSO, 0}, skin_p = {PART_SKIN, 0}, white_p = {PART_WHITE, 0},
               black_p = {PART_BLACK, 0}, nose_p = {PART_NOSE, 0}, mouth_p = {PART_MOUTH, 0};
    part_paint arm_p[2] = {{PART_ARM, 1}, {PART_ARM, 0}}, leg_p[2] = {{PART_LEG, 1}, {PART_LEG, 0}},
               shoe_p[2] = {{PART_SHOE, 1}, {PART_SHOE, 0}}, hand_p = {PART_SKIN, 0};

    /* torso: hips to neck, wider than deep; blends at the spine, chest and neck joints */
    {
        const pp_vec3 pts[6] = {pp_v3(0, 0.37f, 0), pp_v3(0, 0.46f, 0), pp_v3(0, 0.54f, 0),
                                pp_v3(0, 0.65f, 0), pp_v3(0, 0.77f, 0), pp_v3(0, 0.80f, 0)};
        const float radii[6] = {0.104f, 0.113f, 0.106f, 0.112f, 0.058f, 0.046f};
        const uint16_t joints[5] = {(uint16_t)pelvis, (uint16_t)pelvis, (uint16_t)spine, (uint16_t)chest, (uint16_t)neck};
        pp_gen_chain ch = {pts, radii, joints, 6, 0.74f, 0.035f, pp_v3(1, 0, 0), 32, 0.012f, paint, &torso_p};
        pp_gen_shape_capsule_chain(&sh, &ch);
    }
    /* head with a face */
    add_sphere(&sh, pp_v3(0, 0.905f, 0.0f), 0.105f, 0.11f, 0.10f, (uint16_t)head, 26, 36, &skin_p);
    for (int s = 0; s < 2; ++s) {
        const float x = s == 0 ? 0.04f : -0.04f;
        add_sphere(&sh, pp_v3(x, 0.925f, 0.078f), 0.024f, 0.027f, 0.018f, (uint16_t)head, 10, 14, &white_p);
        add_sphere(&sh, pp_v3(x, 0.925f, 0.094f), 0.011f, 0.013f, 0.006f, (uint16_t)head, 8, 10, &black_p);
    }
    add_sphere(&sh, pp_v3(0, 0.893f, 0.098f), 0.017f, 0.015f, 0.016f, (uint16_t)head, 8, 12, &nose_p);
    add_sphere(&sh, pp_v3(0, 0.858f, 0.088f), 0.030f, 0.008f, 0.010f, (uint16_t)head, 8, 14, &mouth_p);
    /* arms and mitten hands */
    for (int s = 0; s < 2; ++s) {
        const pp_vec3 ua = pp_gen_joint_bind_position(c, arm[s][1]);
        const pp_vec3 fa = pp_gen_joint_bind_position(c, arm[s][2]);
        const pp_vec3 ha = pp_gen_joint_bind_position(c, arm[s][3]);
        const pp_vec3 pts[3] = {ua, fa, ha};
        const float radii[3] = {0.036f, 0.030f, 0.025f};
        const uint16_t joints[2] = {(uint16_t)arm[s][1], (uint16_t)arm[s][2]};
        pp_gen_chain ch = {pts, radii, joints, 3, 1.0f, 0.03f, pp_v3(0, 0, 1), 24, 0.012f, paint, &arm_p[s]};
        pp_gen_shape_capsule_chain(&sh, &ch);
        pp_vec3 dir = pp_v3_normalize(pp_v3_sub(ha, fa));
        pp_gen_ellipsoid e = {0};
        e.centre = pp_v3_add(ha, pp_v3_scale(dir, 0.045f));
        e.u = pp_v3_scale(dir, -1.0f);
        e.a = pp_v3(0, 0, 1);
        e.b = pp_v3_cross(e.u, e.a); /* a x b = u requires b = u x a */
        e.ru = 0.05f;
        e.ra = 0.032f;
        e.rb = 0.038f;
        e.rings = 14;
        e.segments = 20;
        e.joint0 = (uint16_t)arm[s][3];
        e.floor_y = -INFINITY;
        e.color = paint;
        e.user = &hand_p;
        pp_gen_shape_ellipsoid(&sh, &e);
    }
    /* legs and shoes */
    for (int s = 0; s < 2; ++s) {
        const pp_vec3 hip = pp_gen_joint_bind_position(c, leg[s][0]);
        const pp_vec3 knee = pp_gen_joint_bind_position(c, leg[s][1]);
        const pp_vec3 ankle = pp_gen_joint_bind_position(c, leg[s][2]);
        const pp_vec3 pts[3] = {pp_v3_add(hip, pp_v3(0, 0.02f, 0)), knee, ankle};
        const float radii[3] = {0.056f, 0.042f, 0.033f};
        const uint16_t joints[2] = {(uint16_t)leg[s][0], (uint16_t)leg[s][1]};
        pp_gen_chain ch = {pts, radii, joints, 3, 1.0f, 0.035f, pp_v3(1, 0, 0), 24, 0.012f, paint, &leg_p[s]};
        pp_gen_shape_capsule_chain(&sh, &ch);
        foot_infl fi = {(uint16_t)leg[s][2], (uint16_t)leg[s][3]};
        pp_gen_ellipsoid e = {0};
        e.centre = pp_v3(ankle.x, 0.038f, 0.04f);
        e.u = pp_v3(0, 0, 1);
        e.a = pp_v3(1, 0, 0);
        e.b = pp_v3(0, 1, 0); /* x x y = z */
        e.ru = 0.085f;
        e.ra = 0.046f;
        e.rb = 0.040f;
        e.rings = 22;
        e.segments = 24;
        e.joint0 = (uint16_t)leg[s][2];
        e.influence = foot_influence;
        e.influence_user = &fi;
        e.floor_y = PP_PUPPET_SOLE_Y;
        e.color = paint;
        e.user = &shoe_p[s];
        pp_gen_shape_ellipsoid(&sh, &e);
    }
    (void)root;
    return pp_gen_shape_finish(&sh, c, diag);
}
