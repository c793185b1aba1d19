/* pp_roles.c: joint roles (see pp_roles.h). */
#include "pp_roles.h"
#include "pp_meta.h"

#include <ctype.h>
#include <string.h>

static const char k_letters[PP_ROLE_COUNT_ + 1] = "otnhcufalspegxr";
static const char *const k_names[PP_ROLE_COUNT_] = {
    "other", "torso", "neck", "head", "clavicle", "upper_arm", "forearm", "hand",
    "thigh", "shin", "foot", "toe", "finger", "helper", "motion_root"};

const char *pp_joint_role_name(pp_joint_role r) { return (unsigned)r < PP_ROLE_COUNT_ ? k_names[r] : "?"; }

static bool has_any(const char *s, const char *const *words) {
    for (; *words; ++words)
        if (strstr(s, *words)) return true;
    return false;
}

static void lower(const char *name, char *s, size_t cap) {
    size_t n = 0;
    for (; name && name[n] && n + 1 < cap; ++n) s[n] = (char)tolower((unsigned char)name[n]);
    s[n] = '\0';
}

static pp_joint_role classify(const char *s) {
    static const char *const finger[] = {"finger", "thumb", "index", "middle", "ring", "pinky", NULL};
    static const char *const forearm[] = {"forearm", "lowerarm", "lower_arm", "elbow", "ulna", NULL};
    static const char *const upper_arm[] = {"upperarm", "upper_arm", "uparm", "humerus", NULL};
    static const char *const hand[] = {"hand", "wrist", "palm", NULL};
    static const char *const toe[] = {"toe", NULL};
    static const char *const foot[] = {"foot", "ankle", NULL};
    static const char *const shin[] = {"shin", "calf", "knee", "lowerleg", "lower_leg", "tibia", NULL};
    static const char *const thigh[] = {"thigh", "upleg", "up_leg", "upperleg", "upper_leg", "femur", NULL};
    static const char *const leg[] = {"leg", NULL};
    static const char *const clavicle[] = {"clavicle", "collar", "shoulder", NULL};
    static const char *const arm[] = {"arm", NULL};
    static const char *const neck[] = {"neck", NULL};
    static const char *const head[] = {"head", NULL};
    static const char *const torso[] = {"spine", "chest", "torso", "pelvis", "hips", "abdomen", "waist", NULL};
    if (has_any(s, finger)) return PP_ROLE_FINGER;
    if (has_any(s, forearm)) return PP_ROLE_FOREARM;
    if (has_any(s, upper_arm)) return PP_ROLE_UPPER_ARM;
    if (has_any(s, hand)) return PP_ROLE_HAND;
    if (has_any(s, toe)) return PP_ROLE_TOE;
    if (has_any(s, foot)) return PP_ROLE_FOOT;
    if (has_any(s, shin)) return PP_ROLE_SHIN;
    if (has_any(s, thigh)) return PP_ROLE_THIGH;
    if (has_any(s, leg)) return PP_ROLE_SHIN;       /* Mixamo "LeftLeg" is the shin */
    if (has_any(s, clavicle)) return PP_ROLE_CLAVICLE;
    if (has_any(s, arm)) return PP_ROLE_UPPER_ARM;  /* Mixamo "LeftArm" */
    if (has_any(s, neck)) return PP_ROLE_NECK;
    if (has_any(s, head)) return PP_ROLE_HEAD;
    if (has_any(s, torso)) return PP_ROLE_TORSO;
    return PP_ROLE_OTHER;
}

/* "IK" counts as a word: "ik" between non-letters ("ik_foot", "foot.ik"), or capital "IK"
 * not inside a capitalised word ("kneeIK.l", "IK-foot"; not "SPIKE"). */
static bool is_helper(const char *name, const char *s) {
    static const char *const words[] = {"pole", "target", "control", "ctrl", "slot", "socket", NULL};
    if (has_any(s, words)) return true;
    const size_t n = strlen(s);
    for (size_t i = 0; i + 1 < n; ++i) {
        if (s[i] != 'i' || s[i + 1] != 'k') continue;
        const bool before = i == 0 || !isalpha((unsigned char)s[i - 1]);
        const bool after = !isalpha((unsigned char)s[i + 2]);
        const bool caps = name[i] == 'I' && name[i + 1] == 'K';
        const bool caps_before = i > 0 && isupper((unsigned char)name[i - 1]);
        const bool caps_after = isupper((unsigned char)name[i + 2]) != 0;
        if ((before && after) || (caps && !caps_before && !caps_after)) return true;
    }
    return false;
}

pp_joint_role pp_roles_guess_name(const char *name, bool is_root) {
    char s[96];
    lower(name, s, sizeof s);
    if (name && is_helper(name, s)) return PP_ROLE_HELPER;
    static const char *const root[] = {"root", "armature", "reference", NULL};
    if (is_root && has_any(s, root)) return PP_ROLE_MOTION_ROOT;
    return classify(s);
}

void pp_roles_guess(const pp_skeleton *sk, uint8_t *out) {
    for (uint32_t j = 0; j < sk->joint_count; ++j)
        out[j] = (uint8_t)pp_roles_guess_name(sk->joint_names ? sk->joint_names[j] : NULL, sk->parents[j] < 0);
}

void pp_roles_refine_feet(const pp_skeleton *sk, const int32_t *feet, uint32_t count, uint8_t *roles) {
    for (uint32_t k = 0; k < count; ++k) {
        const int32_t f = feet[k];
        if (f < 0 || (uint32_t)f >= sk->joint_count || roles[f] == PP_ROLE_HELPER) continue;
        roles[f] = PP_ROLE_FOOT;
        /* a root joint is never a leg bone (a rig's root that holds the feet directly, as
         * RobotExpressive's "Bone" does, stays what its name says) */
        const int32_t shin = sk->parents[f];
        const bool shin_ok = shin >= 0 && sk->parents[shin] >= 0;
        if (shin_ok && roles[shin] == PP_ROLE_OTHER) roles[shin] = PP_ROLE_SHIN;
        const int32_t thigh = shin_ok ? sk->parents[shin] : -1;
        if (thigh >= 0 && sk->parents[thigh] >= 0 && roles[thigh] == PP_ROLE_OTHER) roles[thigh] = PP_ROLE_THIGH;
        for (uint32_t c = 0; c < sk->joint_count; ++c)
            if (sk->parents[c] == f && roles[c] == PP_ROLE_OTHER) roles[c] = PP_ROLE_TOE;
    }
}

size_t pp_roles_meta_line(const uint8_t *roles, uint32_t joint_count, char *out, size_t cap) {
    static const char key[] = "roles: ";
    const size_t need = sizeof key - 1 + (size_t)joint_count + 2;
    if (cap < need) return 0;
    memcpy(out, key, sizeof key - 1);
    size_t n = sizeof key - 1;
    for (uint32_t j = 0; j < joint_count; ++j)
        out[n++] = roles[j] < PP_ROLE_COUNT_ ? k_letters[roles[j]] : 'o';
    out[n++] = '\n';
    out[n] = '\0';
    return n;
}

pp_result pp_roles_from_meta(const char *meta, size_t size, uint32_t joint_count, uint8_t *out, pp_diag *diag) {
    enum { CAP = PP_MAX_JOINTS + 2 };
    char v[CAP];
    int found = pp_meta_value(meta, size, "roles", v, CAP);
    pp_result r = PP_OK;
    if (!found) r = PP_ERR_NOT_FOUND;
    else if (found == 2 || strlen(v) != joint_count)
        r = pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "META roles: %zu letters for %u joints: re-bake",
                        found == 2 ? (size_t)CAP : strlen(v), joint_count);
    for (uint32_t j = 0; r == PP_OK && j < joint_count; ++j) {
        const char *p = strchr(k_letters, v[j]);
        if (!p || !*p) {
            r = pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "META roles: unknown letter '%c' at joint %u", v[j], j);
            break;
        }
        out[j] = (uint8_t)(p - k_letters);
    }
    return r;
}
