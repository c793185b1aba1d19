/* pp_ik.c: analytic two-bone IK (see pp_ik.h). */
#include "pp_ik.h"

#include <math.h>

static bool v3_ok(pp_vec3 v) { return pp_isfinitef(v.x) && pp_isfinitef(v.y) && pp_isfinitef(v.z); }
static bool q_ok(pp_quat q) {
    return pp_isfinitef(q.x) && pp_isfinitef(q.y) && pp_isfinitef(q.z) && pp_isfinitef(q.w) &&
           pp_quat_dot(q, q) > 1e-12f;
}

/* The shortest rotation taking unit vector u onto unit vector v (no trig). */
static pp_quat from_to(pp_vec3 u, pp_vec3 v) {
    const float d = pp_v3_dot(u, v);
    if (d < -0.99999f) {
        pp_vec3 axis = pp_v3_cross(pp_v3(1, 0, 0), u);
        if (pp_v3_dot(axis, axis) < 1e-6f) axis = pp_v3_cross(pp_v3(0, 1, 0), u);
        axis = pp_v3_normalize(axis);
        pp_quat q = {axis.x, axis.y, axis.z, 0.0f};
        return q;
    }
    const pp_vec3 c = pp_v3_cross(u, v);
    pp_quat q = {c.x, c.y, c.z, 1.0f + d};
    return pp_quat_normalize(q);
}

/* conj(g) r g: world rotation r expressed in the frame of a joint whose world rotation is g */
static pp_quat in_frame(pp_quat g, pp_quat r) { return pp_quat_mul(pp_quat_conjugate(g), pp_quat_mul(r, g)); }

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
    const float lab = pp_v3_len(ab), lcb = pp_v3_len(bc), lac = pp_v3_len(ac);
    if (!(lab > 1e-6f) || !(lcb > 1e-6f)) return PP_ERR_INVALID_ARGUMENT;
    const float ext = j->max_extension > 0.0f ? fminf(j->max_extension, 1.0f) : 0.999f;
    const float lat_raw = pp_v3_len(at);
    const float lo = fmaxf(fabsf(lab - lcb) * 1.001f, 0.01f * fminf(lab, lcb));
    const float hi = ext * (lab + lcb);
    const float lat = pp_clampf(lat_raw, lo, hi > lo ? hi : lo);
    if (reach_error_or_null) *reach_error_or_null = lat_raw > lat ? lat_raw - lat : 0.0f;
    if (!(lac > 1e-7f)) return PP_OK; /* folded onto itself: nothing sensible to do */

    /* 1. the triangle in the chain's plane (normal n): the knee where the law of cosines
     * puts it for an end at distance lat along the current a->c, on the side it bends to */
    const pp_vec3 ac_u = pp_v3_scale(ac, 1.0f / lac);
    pp_vec3 n = pp_v3_cross(ac, ab);
    if (!(pp_v3_len(n) > 1e-6f * lab * lac)) n = pp_v3_cross(ac, j->pole); /* straight chain */
    if (!(pp_v3_len(n) > 1e-9f)) return PP_OK;
    n = pp_v3_normalize(n);
    const pp_vec3 side = pp_v3_cross(n, ac_u);   /* in the plane, towards the knee */
    const float c1 = pp_clampf((lab * lab + lat * lat - lcb * lcb) / (2.0f * lab * lat), -1.0f, 1.0f);
    const float s1 = sqrtf(fmaxf(0.0f, 1.0f - c1 * c1));
    const pp_vec3 ab_new = pp_v3_add(pp_v3_scale(ac_u, c1 * lab), pp_v3_scale(side, s1 * lab));
    const pp_vec3 bc_new = pp_v3_sub(pp_v3_scale(ac_u, lat), ab_new);
    const pp_quat ra = from_to(pp_v3_scale(ab, 1.0f / lab), pp_v3_scale(ab_new, 1.0f / lab));
    const pp_quat rb = from_to(pp_v3_normalize(pp_quat_rotate(ra, bc)), pp_v3_scale(bc_new, 1.0f / pp_v3_len(bc_new)));
    /* 2. the swing of the whole chain from a->c onto a->target */
    pp_quat rs = pp_quat_identity();
    if (lat_raw > 1e-7f) rs = from_to(ac_u, pp_v3_scale(at, 1.0f / lat_raw));
    /* local rotations: a turns by rs * ra in the world; b, after a's ra, by rb */
    const pp_quat la = pp_quat_normalize(pp_quat_mul(*j->a_local, in_frame(ga, pp_quat_mul(rs, ra))));
    const pp_quat gb1 = pp_quat_mul(ra, gb);
    const pp_quat lb = pp_quat_normalize(pp_quat_mul(*j->b_local, in_frame(gb1, rb)));
    *j->a_local = la;
    *j->b_local = lb;
    if (j->keep_end_rotation) {
        const pp_quat ga_new = pp_quat_mul(pp_quat_normalize(j->parent_rot), la);
        const pp_quat gb_new = pp_quat_mul(ga_new, lb);
        *j->c_local = pp_quat_normalize(pp_quat_mul(pp_quat_conjugate(gb_new), pp_quat_normalize(j->c_rot)));
    }
    return PP_OK;
}
