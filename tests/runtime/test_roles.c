/* test_roles.c: joint roles (pp_roles): guessed from names as the ragdoll used to (Mixamo
 * names, rig helpers, the motion root), refined by the bake's contact joints, written to
 * and read from META (and refused when the line does not fit the skeleton). */
#include "pp_roles.h"
#include "pp_test.h"

#include <string.h>

static void test_names(void) {
    PP_CHECK(pp_roles_guess_name("mixamorig:LeftLeg", false) == PP_ROLE_SHIN);
    PP_CHECK(pp_roles_guess_name("mixamorig:LeftUpLeg", false) == PP_ROLE_THIGH);
    PP_CHECK(pp_roles_guess_name("mixamorig:LeftArm", false) == PP_ROLE_UPPER_ARM);
    PP_CHECK(pp_roles_guess_name("LeftForeArm", false) == PP_ROLE_FOREARM);
    PP_CHECK(pp_roles_guess_name("foot.l", false) == PP_ROLE_FOOT);
    PP_CHECK(pp_roles_guess_name("Head", false) == PP_ROLE_HEAD);
    PP_CHECK(pp_roles_guess_name("spine_02", false) == PP_ROLE_TORSO);
    PP_CHECK(pp_roles_guess_name("ik_foot_l", false) == PP_ROLE_HELPER);   /* a helper before a foot */
    PP_CHECK(pp_roles_guess_name("kneeIK.l", false) == PP_ROLE_HELPER);
    PP_CHECK(pp_roles_guess_name("SPIKE", false) == PP_ROLE_OTHER);
    PP_CHECK(pp_roles_guess_name("Armature", true) == PP_ROLE_MOTION_ROOT);
    PP_CHECK(pp_roles_guess_name("root", false) == PP_ROLE_OTHER);          /* not a root joint */
    PP_CHECK(pp_roles_guess_name(NULL, true) == PP_ROLE_OTHER);
    PP_CHECK(strcmp(pp_joint_role_name(PP_ROLE_FOOT), "foot") == 0 && strcmp(pp_joint_role_name(PP_ROLE_COUNT_), "?") == 0);
}

static void test_refine_and_meta(void) {
    /* a rig with unnamed leg bones: Bone, Bone.001 (thigh), Bone.002 (shin), Bone.003 (the
     * bake's contact joint), Bone.004 (toe) */
    static const int16_t parents[6] = {-1, 0, 1, 2, 3, 0};
    static const char *const names[6] = {"Bone", "Bone.001", "Bone.002", "Bone.003", "Bone.004", "head"};
    const pp_skeleton sk = {6, parents, NULL, NULL, names};
    uint8_t roles[6], back[6];
    pp_roles_guess(&sk, roles);
    PP_CHECK(roles[3] == PP_ROLE_OTHER && roles[5] == PP_ROLE_HEAD);
    const int32_t feet[1] = {3};
    pp_roles_refine_feet(&sk, feet, 1, roles);
    PP_CHECK(roles[1] == PP_ROLE_THIGH && roles[2] == PP_ROLE_SHIN && roles[3] == PP_ROLE_FOOT &&
             roles[4] == PP_ROLE_TOE && roles[0] == PP_ROLE_OTHER && roles[5] == PP_ROLE_HEAD);
    /* a foot held by the root directly (RobotExpressive): the root is no shin */
    static const int16_t flat[3] = {-1, 0, 1};
    static const char *const flat_names[3] = {"Bone", "FootL", "ToeL"};
    const pp_skeleton fk = {3, flat, NULL, NULL, flat_names};
    uint8_t fr[3];
    pp_roles_guess(&fk, fr);
    const int32_t ff[1] = {1};
    pp_roles_refine_feet(&fk, ff, 1, fr);
    PP_CHECK(fr[0] == PP_ROLE_OTHER && fr[1] == PP_ROLE_FOOT && fr[2] == PP_ROLE_TOE);
    char line[64];
    size_t n = pp_roles_meta_line(roles, 6, line, sizeof line);
    PP_CHECK(n == 14 && strcmp(line, "roles: olspeh\n") == 0);
    PP_CHECK(pp_roles_meta_line(roles, 6, line, 10) == 0);
    char meta[128];
    snprintf(meta, sizeof meta, "tool: puppet-bake\n%sforward: +z\n", line);
    pp_diag d = {0};
    PP_CHECK(pp_roles_from_meta(meta, strlen(meta), 6, back, &d) == PP_OK && memcmp(back, roles, 6) == 0);
    PP_CHECK(pp_roles_from_meta(meta, strlen(meta), 7, back, &d) == PP_ERR_CORRUPT);
    PP_CHECK(strstr(d.message, "6 letters for 7 joints") != NULL);
    PP_CHECK(pp_roles_from_meta("roles: olsXeh\n", 14, 6, back, &d) == PP_ERR_CORRUPT);
    PP_CHECK(strstr(d.message, "unknown letter 'X' at joint 3") != NULL);
    PP_CHECK(pp_roles_from_meta("tool: x\n", 8, 6, back, &d) == PP_ERR_NOT_FOUND);
}

int main(void) {
    PP_RUN(test_names);
    PP_RUN(test_refine_and_meta);
    return pp_test_finish();
}
