/* pp_snowman.c: the snowman's fit to its balls and eq. (4)'s ball placement. */
#include "pp_snowman.h"

#include <math.h>
#include <string.h>

static const char *const k_joint_names[PP_SNOWMAN_JOINT_COUNT] = {
    "spine", "chest", "neck", "head",
    "shoulder_l", "upper_arm_l", "forearm_l", "hand_l",
    "shoulder_r", "upper_arm_r", "forearm_r", "hand_r",
};

const char *pp_snowman_joint_name(pp_snowman_joint j) {
    return (unsigned)j < PP_SNOWMAN_JOINT_COUNT ? k_joint_names[j] : NULL;
}

void pp_snowman_desc_init(pp_snowman_desc *d) {
    memset(d, 0, sizeof *d);
    d->bend = PP_SNOWMAN_BEND;
}

static const char *ball_name(uint32_t i, uint32_t body_count, bool has_head) {
    if (has_head && i == body_count) return "head";
    if (i == 0) return "bottom";
    return i + 1 == body_count ? "top body" : "middle";
}

pp_result pp_snowman_fit_compute(const pp_snowman_desc *desc, pp_snowman_fit *out, pp_diag *diag) {
    if (!desc || !out)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "snowman fit: no desc or output");
    const uint32_t n = desc->ball_count;
    const uint32_t body = desc->has_head ? (n > 0 ? n - 1 : 0) : n;
    if (body < 2 || body > PP_SNOWMAN_MAX_BODY_BALLS)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "snowman fit: %u ball%s%s: a snowman has 2 to %u body balls (bottom first)%s", n,
                           n == 1 ? "" : "s", desc->has_head ? " with the head" : "", PP_SNOWMAN_MAX_BODY_BALLS,
                           body > PP_SNOWMAN_MAX_BODY_BALLS ? ": too many balls" : ": too few balls");
    if (!desc->radii) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "snowman fit: radii is NULL");
    if (!(desc->bend >= 0.0f && desc->bend <= 1.0f))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "snowman fit: bend factor %g outside [0, 1] (the paper uses 0.3)", (double)desc->bend);
    for (uint32_t i = 0; i < n; ++i) {
        const float r = desc->radii[i];
        if (!pp_isfinitef(r) || !(r > 0.0f) || r > PP_SNOWMAN_MAX_RADIUS)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "snowman fit: ball %u (%s) has radius %g: radii must be finite, > 0 and at most %g m", i,
                               ball_name(i, body, desc->has_head), (double)r, (double)PP_SNOWMAN_MAX_RADIUS);
        if (i > 0 && r > 2.0f * desc->radii[i - 1])
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "snowman fit: ball %u (%s, radius %g) is more than twice the ball below it (%g): it would topple",
                               i, ball_name(i, body, desc->has_head), (double)r, (double)desc->radii[i - 1]);
    }
    pp_snowman_fit f;
    memset(&f, 0, sizeof f);
    f.ball_count = n;
    f.body_count = body;
    f.has_head = desc->has_head;
    f.bend = desc->bend;
    f.scale = desc->radii[0] / PP_SNOWMAN_REFERENCE_BOTTOM;
    f.leg_scale = PP_SNOWMAN_LEG_PER_RADIUS * desc->radii[0];
    float h = 0.0f;
    for (uint32_t i = 0; i < n; ++i) {
        f.radius[i] = desc->radii[i];
        if (i > 0) h += desc->radii[i - 1] + desc->radii[i] - 2.0f * PP_SNOWMAN_SINK * fminf(desc->radii[i - 1], desc->radii[i]);
        f.rest_height[i] = h;
    }
    f.spine_length = f.rest_height[body - 1];
    f.top_height = f.rest_height[n - 1] + f.radius[n - 1];
    for (uint32_t i = 0; i < n; ++i) f.t[i] = i < body ? f.rest_height[i] / f.spine_length : -1.0f;
    /* the spine extended to the body: two equal bones, the chest at the top body ball */
    const float rt = f.radius[body - 1];
    f.offset[PP_SNOWMAN_SPINE] = pp_v3(0, 0.5f * f.spine_length, 0);
    f.offset[PP_SNOWMAN_CHEST] = pp_v3(0, 0.5f * f.spine_length, 0);
    /* the neck to the head size: the neck at the top of the body (where the head sits),
     * the head joint at the head ball's centre; without a head both at the top */
    if (f.has_head) {
        const float sink = PP_SNOWMAN_SINK * fminf(rt, f.radius[n - 1]);
        f.offset[PP_SNOWMAN_NECK] = pp_v3(0, rt - sink, 0);
        f.offset[PP_SNOWMAN_HEAD] = pp_v3(0, f.radius[n - 1] - sink, 0);
    } else {
        f.offset[PP_SNOWMAN_NECK] = pp_v3(0, rt, 0);
        f.offset[PP_SNOWMAN_HEAD] = pp_v3(0, 0, 0);
    }
    /* twig arms from the top body ball's side, 45 degrees down */
    const float twig = 0.80f * rt * 0.70710678f;
    for (int s = 0; s < 2; ++s) {
        const float x = s == 0 ? 1.0f : -1.0f;
        const uint32_t b = s == 0 ? PP_SNOWMAN_SHOULDER_L : PP_SNOWMAN_SHOULDER_R;
        f.offset[b] = pp_v3(x * 0.45f * rt, 0.30f * rt, 0);
        f.offset[b + 1] = pp_v3(x * 0.40f * rt, -0.05f * rt, 0);
        f.offset[b + 2] = pp_v3(x * twig, -twig, 0);
        f.offset[b + 3] = pp_v3(x * twig, -twig, 0);
    }
    for (uint32_t j = 0; j < PP_SNOWMAN_JOINT_COUNT; ++j) f.model_offset[j] = pp_v3_scale(f.offset[j], 1.0f / f.scale);
    *out = f;
    return PP_OK;
}

pp_vec3 pp_snowman_control_point(pp_vec3 pelvis, pp_vec3 chest, pp_vec3 chest_upright, float b) {
    return pp_v3_scale(pp_v3_add(pelvis, pp_v3_add(pp_v3_scale(chest, 1.0f - b), pp_v3_scale(chest_upright, b))), 0.5f);
}

pp_vec3 pp_snowman_bezier(pp_vec3 p0, pp_vec3 p1, pp_vec3 p2, float t) {
    const float u = 1.0f - t;
    return pp_v3_add(pp_v3_add(pp_v3_scale(p0, u * u), pp_v3_scale(p1, 2.0f * t * u)), pp_v3_scale(p2, t * t));
}

pp_result pp_snowman_bind(const pp_snowman_fit *fit, const pp_skeleton *skeleton, pp_snowman_binding *out,
                          pp_diag *diag) {
    if (!fit || !skeleton || !out)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "snowman bind: no fit, skeleton or output");
    pp_snowman_binding b;
    memset(&b, 0, sizeof b);
    b.fit = *fit;
    b.joint_count = skeleton->joint_count;
    int32_t pelvis = pp_skeleton_find_joint(skeleton, "pelvis");
    if (pelvis < 0)
        return pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0,
                           "snowman bind: the skeleton has no joint 'pelvis' (bake content/snowman/snowman.bake.yaml)");
    b.pelvis = (uint16_t)pelvis;
    for (uint32_t j = 0; j < PP_SNOWMAN_JOINT_COUNT; ++j) {
        int32_t k = pp_skeleton_find_joint(skeleton, k_joint_names[j]);
        if (k < 0)
            return pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0,
                               "snowman bind: the skeleton has no joint '%s' (the snowman rig has the puppet's joints)",
                               k_joint_names[j]);
        b.joint[j] = (uint16_t)k;
    }
    *out = b;
    return PP_OK;
}

bool pp_snowman_pose_validate(const pp_snowman_pose_job *job) {
    return job && job->binding && job->input && job->output && job->binding->joint_count > 0 &&
           job->count >= job->binding->joint_count;
}

pp_result pp_snowman_pose_run(const pp_snowman_pose_job *job) {
    if (!pp_snowman_pose_validate(job)) return PP_ERR_INVALID_ARGUMENT;
    const pp_snowman_binding *b = job->binding;
    if (job->output != job->input) memmove(job->output, job->input, sizeof(pp_transform) * b->joint_count);
    for (uint32_t j = 0; j < PP_SNOWMAN_JOINT_COUNT; ++j) job->output[b->joint[j]].translation = b->fit.model_offset[j];
    return PP_OK;
}

pp_result pp_snowman_place_balls(const pp_snowman_binding *b, const pp_mat4 *world, uint32_t joint_count,
                                 pp_vec3 *out_centres, uint32_t out_capacity) {
    if (!b || !world || !out_centres || joint_count < b->joint_count || out_capacity < b->fit.ball_count)
        return PP_ERR_INVALID_ARGUMENT;
    const pp_snowman_fit *f = &b->fit;
    const pp_vec3 pelvis = pp_mat4_translation(&world[b->pelvis]);
    const pp_vec3 chest = pp_mat4_translation(&world[b->joint[PP_SNOWMAN_CHEST]]);
    /* the chest upright: the rest spine's length above the pelvis, in world units (the
     * fit's lengths are world metres) */
    const pp_vec3 up = pp_v3_add(pelvis, pp_v3(0, f->spine_length, 0));
    const pp_vec3 p1 = pp_snowman_control_point(pelvis, chest, up, f->bend);
    for (uint32_t i = 0; i < f->body_count; ++i) out_centres[i] = pp_snowman_bezier(pelvis, p1, chest, f->t[i]);
    if (f->has_head) out_centres[f->body_count] = pp_mat4_translation(&world[b->joint[PP_SNOWMAN_HEAD]]);
    return PP_OK;
}

pp_result pp_snowman_from_stack(const pp_vec3 *centres, const float *radii, uint32_t count, float floor_y,
                                pp_snowman_fit *out_fit, pp_snowman_placement *out_placement, pp_diag *diag) {
    if (!centres || !radii || !out_fit || !out_placement)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "snowman stack: no balls or outputs");
    if (!pp_isfinitef(floor_y))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "snowman stack: floor height not finite");
    pp_snowman_desc d;
    pp_snowman_desc_init(&d);
    d.radii = radii;
    d.ball_count = count;
    d.has_head = count >= 3;
    pp_snowman_fit fit;
    pp_result r = pp_snowman_fit_compute(&d, &fit, diag);   /* radii and count first */
    if (r != PP_OK) return r;
    for (uint32_t i = 0; i < count; ++i)
        if (!pp_isfinitef(centres[i].x) || !pp_isfinitef(centres[i].y) || !pp_isfinitef(centres[i].z))
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "snowman stack: ball %u's centre is not finite", i);
    for (uint32_t i = 1; i < count; ++i) {
        const pp_vec3 a = centres[i - 1], b = centres[i];
        const float lo = fminf(radii[i - 1], radii[i]), sum = radii[i - 1] + radii[i];
        const float dx = b.x - a.x, dz = b.z - a.z, side = sqrtf(dx * dx + dz * dz);
        const float dist = pp_v3_len(pp_v3_sub(b, a));
        if (!(b.y > a.y) || side > 0.5f * lo || dist > sum + PP_SNOWMAN_STACK_GAP * lo || dist < 0.5f * sum)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "snowman stack: ball %u does not rest on ball %u (centres %.3g m apart, %.3g m to the side, "
                               "%.3g m higher; radii %g and %g)",
                               i, i - 1, (double)dist, (double)side, (double)(b.y - a.y), (double)radii[i],
                               (double)radii[i - 1]);
    }
    *out_fit = fit;
    out_placement->position = pp_v3(centres[0].x, floor_y, centres[0].z);
    out_placement->scale = fit.scale;
    return PP_OK;
}
