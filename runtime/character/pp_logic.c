/* pp_logic.c: the helpers every logic shares (see pp_logic.h). */
#include "pp_logic.h"

#include <assert.h>
#include <ctype.h>
#include <string.h>

#include "pp_ik.h"
#include "pp_pose.h"

static bool has_hand(const char *name) {
    for (const char *p = name; *p; ++p)
        if (tolower((unsigned char)p[0]) == 'h' && tolower((unsigned char)p[1]) == 'a' &&
            tolower((unsigned char)p[2]) == 'n' && tolower((unsigned char)p[3]) == 'd')
            return true;
    return false;
}

/* Rest model-space x of joint j (sum of rest translations rotated up the chain). */
static pp_vec3 rest_model(const pp_skeleton *sk, int32_t j) {
    pp_vec3 p = pp_v3(0, 0, 0);
    for (int32_t i = j; i >= 0; i = sk->parents[i]) {
        const pp_transform *t = &sk->rest[i];
        p = pp_v3_add(t->translation, pp_quat_rotate(t->rotation, pp_v3_mul(t->scale, p)));
    }
    return p;
}

pp_result pp_logic_find_arm(const pp_skeleton *sk, bool left, pp_arm *out) {
    assert(sk && out);
    out->upper = out->fore = out->hand = -1;
    for (uint32_t i = 0; i < sk->joint_count; ++i) {
        if (!sk->joint_names || !sk->joint_names[i] || !has_hand(sk->joint_names[i])) continue;
        const int32_t fore = sk->parents[i], upper = fore >= 0 ? sk->parents[fore] : -1;
        if (upper < 0) continue;
        /* the first joint named *hand* of a chain: skip fingers ("hand_index") whose parent is a hand too */
        if (has_hand(sk->joint_names[fore])) continue;
        const float x = rest_model(sk, (int32_t)i).x;
        if ((left && x > 0.0f) || (!left && x < 0.0f)) {
            out->upper = upper;
            out->fore = fore;
            out->hand = (int32_t)i;
            return PP_OK;
        }
    }
    return PP_ERR_NOT_FOUND;
}

pp_result pp_logic_leg_of(const pp_skeleton *sk, int32_t foot, pp_leg *out) {
    assert(sk && out);
    out->thigh = out->shin = out->foot = -1;
    if (foot < 0 || (uint32_t)foot >= sk->joint_count) return PP_ERR_NOT_FOUND;
    const int32_t shin = sk->parents[foot], thigh = shin >= 0 ? sk->parents[shin] : -1;
    if (thigh < 0) return PP_ERR_NOT_FOUND;
    out->thigh = thigh;
    out->shin = shin;
    out->foot = foot;
    return PP_OK;
}

pp_mat4 pp_logic_root_matrix(pp_vec3 root, float yaw, float scale) {
    pp_transform t = pp_transform_identity();
    t.translation = root;
    t.rotation = pp_quat_axis_angle(pp_v3(0, 1, 0), yaw);
    if (scale > 0.0f) t.scale = pp_v3(scale, scale, scale);
    return pp_mat4_from_transform(&t);
}

pp_result pp_logic_pose_to_world(pp_logic_frame *f) {
    const pp_mat4 root = pp_logic_root_matrix(f->root, f->yaw, f->scale);
    pp_local_to_model_job job = {f->skeleton, f->local, f->model, f->skeleton->joint_count, &root};
    return pp_local_to_model_run(&job);
}

pp_quat pp_logic_world_rotation(const pp_logic_frame *f, int32_t joint) {
    pp_quat q = pp_quat_identity();
    for (int32_t i = joint; i >= 0; i = f->skeleton->parents[i]) q = pp_quat_mul(f->local[i].rotation, q);
    return pp_quat_normalize(pp_quat_mul(pp_quat_axis_angle(pp_v3(0, 1, 0), f->yaw), q));
}

pp_result pp_logic_two_bone(pp_logic_frame *f, int32_t a, int32_t b, int32_t c, pp_vec3 target, pp_vec3 pole,
                          bool keep_end, pp_quat end_rot) {
    const int32_t pa = f->skeleton->parents[a];
    pp_ik_two_bone_job job;
    memset(&job, 0, sizeof job);
    job.a = pp_mat4_translation(&f->model[a]);
    job.b = pp_mat4_translation(&f->model[b]);
    job.c = pp_mat4_translation(&f->model[c]);
    job.a_rot = pp_logic_world_rotation(f, a);
    job.b_rot = pp_logic_world_rotation(f, b);
    job.c_rot = keep_end ? end_rot : pp_logic_world_rotation(f, c);
    job.parent_rot = pa >= 0 ? pp_logic_world_rotation(f, pa) : pp_quat_axis_angle(pp_v3(0, 1, 0), f->yaw);
    job.target = target;
    job.pole = pole;
    job.max_extension = 0.999f;
    job.keep_end_rotation = keep_end;
    job.a_local = &f->local[a].rotation;
    job.b_local = &f->local[b].rotation;
    job.c_local = &f->local[c].rotation;
    return pp_ik_two_bone(&job, NULL);
}
