/* pp_skeleton.c: joint lookup and structural validation of a skeleton view. */
#include "pp_skeleton.h"

#include <string.h>

int32_t pp_skeleton_find_joint(const pp_skeleton *skeleton, const char *name) {
    if (!skeleton || !name || !skeleton->joint_names) return -1;
    for (uint32_t i = 0; i < skeleton->joint_count; ++i) {
        const char *n = skeleton->joint_names[i];
        if (n && strcmp(n, name) == 0) return (int32_t)i;
    }
    return -1;
}

static const char *joint_label(const pp_skeleton *sk, uint32_t i) {
    if (sk->joint_names && sk->joint_names[i]) return sk->joint_names[i];
    return "(unnamed)";
}

static int finite_transform(const pp_transform *t) {
    const float v[10] = {t->rotation.x, t->rotation.y, t->rotation.z, t->rotation.w,
                         t->translation.x, t->translation.y, t->translation.z,
                         t->scale.x, t->scale.y, t->scale.z};
    for (int k = 0; k < 10; ++k)
        if (!pp_isfinitef(v[k])) return 0;
    return 1;
}

pp_result pp_skeleton_validate(const pp_skeleton *sk, pp_diag *diag) {
    if (!sk) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "skeleton: NULL");
    if (sk->joint_count == 0)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "skeleton: no joints");
    if (sk->joint_count > PP_MAX_JOINTS)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "skeleton: %u joints, the runtime supports at most %u", sk->joint_count,
                           (unsigned)PP_MAX_JOINTS);
    if (!sk->parents || !sk->rest)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "skeleton: missing %s array",
                           sk->parents ? "rest pose" : "parent");
    for (uint32_t i = 0; i < sk->joint_count; ++i) {
        int p = sk->parents[i];
        if (p < -1 || p >= (int)i)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "skeleton: joint %u '%s' has parent %d; parents must come before children "
                               "(parent < %u) or be -1",
                               i, joint_label(sk, i), p, i);
        const pp_transform *t = &sk->rest[i];
        if (!finite_transform(t))
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "skeleton: joint %u '%s': rest pose is not finite (NaN/Inf)", i,
                               joint_label(sk, i));
        float n = pp_quat_dot(t->rotation, t->rotation);
        if (fabsf(n - 1.0f) > 2e-3f)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "skeleton: joint %u '%s': rest rotation is not unit length (|q|^2 = %g)",
                               i, joint_label(sk, i), (double)n);
        if (sk->inverse_bind) {
            for (int k = 0; k < 16; ++k)
                if (!pp_isfinitef(sk->inverse_bind[i].m[k]))
                    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                       "skeleton: joint %u '%s': inverse bind matrix is not finite", i,
                                       joint_label(sk, i));
        }
        if (sk->joint_names) {
            const char *name = sk->joint_names[i];
            if (!name || !name[0])
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "skeleton: joint %u has no name", i);
            for (uint32_t k = 0; k < i; ++k)
                if (sk->joint_names[k] && strcmp(sk->joint_names[k], name) == 0)
                    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                       "skeleton: joints %u and %u are both named '%s'; names must be unique",
                                       k, i, name);
        }
    }
    return PP_OK;
}
