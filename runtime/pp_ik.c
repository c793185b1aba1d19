/* pp_ik.c: analytic two-bone IK (see pp_ik.h). */
#include "pp_ik.h"

#include <math.h>

static bool v3_ok(pp_vec3 v) { return pp_isfinitef(v.x) && pp_isfinitef(v.y) && pp_isfinitef(v.z); }
static bool q_ok(pp_quat q) {
    return pp_isfinitef(q.x) && pp_isfinitef(q.y) && pp_isfinitef(q.z) && pp_isfinitef(q.w) &&
           pp_quat_dot(q, q) > 1e-12f;
}

/* atan2 form: accurate near 0 and pi, where acos of a dot product loses digits */
static float angle_between(pp_vec3 u, pp_vec3 v) {
    return atan2f(pp_v3_len(pp_v3_cross(u, v)), pp_v3_dot(u, v));
}

/* The local rotation that applies world rotation (axis, angle) to a joint whose world
 * rotation is g: axis_angle(conj(g) axis, angle). */
static pp_quat local_delta(pp_quat g, pp_vec3 axis, float angle) {
    return pp_quat_axis_angle(pp_quat_rotate(pp_quat_conjugate(g), axis), angle);
}

pp_result pp_ik_two_bone(const pp_ik_two_bone_job *j, float *reach_error_or_null) {
    if (reach_error_or_null) *reach_error_or_null = 0.0f;
    if (!j || !j->a_local || !j->b_local || !j->c_local) return PP_ERR_INVALID_ARGUMENT;
    if (!v3_ok(j->a) || !v3_ok(j->b) || !v3_ok(j->c) || !v3_ok(j->target) || !v3_ok(j->pole) ||
        !q_ok(j->a_rot) || !q_ok(j->b_rot) || !q_ok(j->c_rot) || !q_ok(j->parent_rot) || !q_ok(*j->a_local) ||
        !q_ok(*j->b_local) || !q_ok(*j->c_local) || !pp_isfinitef(j->max_extension) || j->max_extension < 0.0f)
        return PP_ERR_INVALID_ARGUMENT;
    const pp_quat ga = pp_quat_normalize(j->a_rot), gb = pp_quat_normalize(j->b_rot);
    const pp_vec3 ab = pp_v3_sub(j->b, j->a), bc = pp_v3_sub(j->c, j->b), ac = pp_v3_sub(j->c, j->a);
    const pp_vec3 at = pp_v3_sub(j->target, j->a);
    const float lab = pp_v3_len(ab), lcb = pp_v3_len(bc);
    if (!(lab > 1e-6f) || !(lcb > 1e-6f)) return PP_ERR_INVALID_ARGUMENT;
    const float ext = j->max_extension > 0.0f ? fminf(j->max_extension, 1.0f) : 0.999f;
    const float lat_raw = pp_v3_len(at);
    const float lo = fmaxf(fabsf(lab - lcb) * 1.001f, 0.01f * fminf(lab, lcb));
    const float hi = ext * (lab + lcb);
    const float lat = pp_clampf(lat_raw, lo, hi > lo ? hi : lo);
    if (reach_error_or_null) *reach_error_or_null = lat_raw > lat ? lat_raw - lat : 0.0f;
    if (!(pp_v3_len(ac) > 1e-7f)) return PP_OK; /* folded onto itself: nothing sensible to do */

    /* 1. the triangle: hip and knee angles by the law of cosines, in the chain's plane */
    const float ac_ab_0 = angle_between(ac, ab);
    const float ba_bc_0 = angle_between(pp_v3_scale(ab, -1.0f), bc);
    const float ac_ab_1 = acosf(pp_clampf((lcb * lcb - lab * lab - lat * lat) / (-2.0f * lab * lat), -1.0f, 1.0f));
    const float ba_bc_1 = acosf(pp_clampf((lat * lat - lab * lab - lcb * lcb) / (-2.0f * lab * lcb), -1.0f, 1.0f));
    pp_vec3 axis0 = pp_v3_cross(ac, ab);
    if (!(pp_v3_len(axis0) > 1e-6f * lab * pp_v3_len(ac))) axis0 = pp_v3_cross(ac, j->pole); /* straight chain */
    if (!(pp_v3_len(axis0) > 1e-9f)) return PP_OK;
    axis0 = pp_v3_normalize(axis0);
    /* 2. the swing: after 1 the end lies along the old a->c at distance lat; turn it onto
     * the target. In world terms a turns by swing * bend (bend first), in local terms
     * la * swing_l * bend_l with both taken in a's original frame; the knee's bend is
     * about the same axis as a's, so it commutes with it. */
    pp_quat swing = pp_quat_identity();
    pp_vec3 axis1 = pp_v3_cross(ac, at);
    if (pp_v3_len(axis1) > 1e-9f && lat_raw > 1e-7f)
        swing = local_delta(ga, pp_v3_normalize(axis1), angle_between(ac, at));
    pp_quat la = pp_quat_mul(pp_quat_mul(*j->a_local, swing), local_delta(ga, axis0, ac_ab_1 - ac_ab_0));
    pp_quat lb = pp_quat_mul(*j->b_local, local_delta(gb, axis0, ba_bc_1 - ba_bc_0));
    la = pp_quat_normalize(la);
    lb = pp_quat_normalize(lb);
    *j->a_local = la;
    *j->b_local = lb;
    if (j->keep_end_rotation) {
        const pp_quat ga_new = pp_quat_mul(pp_quat_normalize(j->parent_rot), la);
        const pp_quat gb_new = pp_quat_mul(ga_new, lb);
        *j->c_local = pp_quat_normalize(pp_quat_mul(pp_quat_conjugate(gb_new), pp_quat_normalize(j->c_rot)));
    }
    return PP_OK;
}
