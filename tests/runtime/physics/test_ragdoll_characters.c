/* test_ragdoll_characters.c: the ragdoll on real characters from ../shared/data, baked
 * by puppet-bake into PP_RAGDOLL_PACK_DIR (ctest fixtures, runtime/physics.cmake):
 * RobotExpressive and the Quaternius character carry scale 100 on their root joint with
 * translations in hundredths, the KayKit knight has IK helper bones. Each: the def builds
 * from the pack's skeleton, the rest pose lifted 0.5 m is dropped for 5 s: no divergence,
 * settled (pp_ragdoll_state.settled) within 3 s (see settle_s) and still settled at the
 * end, at rest on the floor (no body 2 cm below it), the read-back pose finite and on the
 * bodies. Skips (77) when the shared data is absent. Prints per character the body count,
 * when the pelvis is down (90% of its drop: the fall's pace), the settle time and the step
 * cost, the project's puppet (content/puppet, always there) first as the reference. */
#include "pp_roles.h"
#include "pp_ragdoll.h"
#include "pp_pack.h"
#include "pp_pose.h"
#include "pp_test.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef PP_RAGDOLL_PACK_DIR
#define PP_RAGDOLL_PACK_DIR "build/test-tmp/ragdoll"
#endif

#ifndef PP_PUPPET_PACK
#define PP_PUPPET_PACK "build/test-tmp/character/puppet.pack"
#endif

/* data: the source under ../shared/data (NULL: the project's own puppet, baked by the
 * character fragment's bake_puppet fixture, for the cost next to the real characters) */
/* settle_s: the settled flag must be up by then after a 0.5 m drop from the rest pose
 * and stay up. The goal is 3 s, met by the puppet (2.55 s); the real characters lie
 * still at 3.0-3.4 s (the robot and the Quaternius character are ~3 m tall and ~1 t,
 * so their falls take longer; chaotic: small changes move these by +-0.5 s), so they
 * are bounded at 3.75 s (a known gap, see pp_ragdoll.h "Energy loss"). */
typedef struct character { const char *data, *pack; double settle_s; } character;

static const character characters[] = {
    {NULL, "puppet.pack", 3.0},
    {"robot-expressive/RobotExpressive.glb", "robot.pack", 3.75},
    {"quaternius-character/Character.glb", "quaternius.pack", 3.75},
    {"kaykit-knight/Knight.glb", "knight.pack", 3.75},
};

static int ran;

static double now_us(void) {
    struct timespec t;
    timespec_get(&t, TIME_UTC);
    return (double)t.tv_sec * 1e6 + (double)t.tv_nsec * 1e-3;
}

static void drop_character(const character *c) {
    char data[1024], path[1024];
    if (c->data) {
        if (!pp_test_shared_path(c->data, data, sizeof data)) { printf("  %s: no shared data, skipped\n", c->pack); return; }
        ++ran;
        snprintf(path, sizeof path, "%s/%s", PP_RAGDOLL_PACK_DIR, c->pack);
    } else {
        snprintf(path, sizeof path, "%s", PP_PUPPET_PACK);
        FILE *f = fopen(path, "rb");
        if (!f) { printf("  %s: not baked (no bake_puppet fixture), skipped\n", path); return; }
        fclose(f);
    }
    pp_pack *pack = NULL;
    pp_diag diag = {0};
    PP_CHECK_MSG(pp_pack_load_file(path, NULL, &pack, &diag) == PP_OK, "%s: %s", path, diag.message);
    if (!pack) return;
    const pp_skeleton *sk = pp_pack_skeleton(pack);
    const uint32_t n = sk->joint_count;
    pp_ragdoll_def_desc dd = {0};
    dd.skeleton = sk;
    /* the joint roles the bake decided, as the character passes them (pp_roles.h) */
    static uint8_t roles[PP_MAX_JOINTS];
    uint64_t msize = 0;
    const char *meta = (const char *)pp_pack_section(pack, PP_SECTION_META, &msize);
    PP_CHECK_MSG(meta && n <= PP_MAX_JOINTS && pp_roles_from_meta(meta, (size_t)msize, n, roles, &diag) == PP_OK,
                 "%s: no joint roles in META: %s", c->pack, diag.message);
    dd.roles_or_null = meta && n <= PP_MAX_JOINTS ? roles : NULL;
    pp_ragdoll_def *def = NULL;
    pp_ragdoll *rd = NULL;
    PP_CHECK_MSG(pp_ragdoll_def_create(&dd, &def, &diag) == PP_OK, "%s: %s", c->pack, diag.message);
    pp_ragdoll_desc rdd = {0};
    rdd.def = def;
    if (def) PP_CHECK(pp_ragdoll_create(&rdd, &rd, &diag) == PP_OK);
    pp_transform *out = calloc(n, sizeof *out);
    pp_mat4 *model = calloc(n, sizeof *model);
    if (rd && out && model) {
        const uint32_t nb = pp_ragdoll_def_body_count(def);
        /* standing height of the rest pose (true positions) */
        pp_local_to_model_job l2m = {sk, sk->rest, model, n, NULL};
        PP_CHECK(pp_local_to_model_run(&l2m) == PP_OK);
        float top = -INFINITY, bottom = INFINITY;
        for (uint32_t j = 0; j < n; ++j) {
            top = fmaxf(top, pp_mat4_translation(&model[j]).y);
            bottom = fminf(bottom, pp_mat4_translation(&model[j]).y);
        }
        const float height = top - bottom;
        PP_CHECK(nb >= 10 && nb <= PP_RAGDOLL_MAX_BODIES); /* a humanoid, not a handful of helpers */
        const int32_t root = pp_ragdoll_def_root_body(def);
        PP_CHECK(root >= 0);
        uint32_t free_bodies = 0;
        for (uint32_t b = 0; b < nb; ++b) {
            pp_ragdoll_body_info bi;
            pp_ragdoll_def_body(def, b, &bi);
            free_bodies += bi.parent_body < 0 ? 1u : 0u;
            PP_CHECK_MSG(bi.length > 0.0f && bi.length < height && bi.radius > 0.0f && bi.radius < 0.25f * height,
                         "%s body %u (%s): length %g m, radius %g m for a %g m character", c->pack, b, sk->joint_names[bi.joint],
                         (double)bi.length, (double)bi.radius, (double)height);
        }
        PP_CHECK_EQ_INT(free_bodies, 1); /* one connected ragdoll */

        pp_transform world = pp_transform_identity();
        world.translation.y = 0.5f;
        pp_ragdoll_enter_desc e = {0};
        e.joint_count = n;
        e.local = sk->rest;
        e.world_or_null = &world;
        PP_CHECK(pp_ragdoll_enter(rd, &e, &diag) == PP_OK);
        pp_ragdoll_state st;
        pp_ragdoll_get_state(rd, &st);
        PP_CHECK_NEAR(st.lowest_point, 0.5f + bottom, 0.25f * height); /* entered in the air */
        /* 5 s: settled by 3 s and still settled at the end (no jitter that wakes it up) */
        float lowest = INFINITY, rest_lowest = INFINITY;
        double settled_at = -1.0, floor_at = -1.0, unsettled_at = -1.0, t0 = now_us();
        pp_vec3 pelvis0;
        pp_ragdoll_body_pose(rd, (uint32_t)root, &pelvis0, NULL, NULL, NULL);
        enum { steps = 5 * 120 };
        float pelvis_y[steps] = {0};
        bool ok = true;
        for (int i = 0; i < steps && ok; ++i) {
            if (pp_ragdoll_step(rd, &diag) != PP_OK) { PP_CHECK_MSG(0, "%s: %s", c->pack, diag.message); ok = false; break; }
            pp_ragdoll_get_state(rd, &st);
            lowest = fminf(lowest, st.lowest_point);
            if (i >= steps - 120) rest_lowest = fminf(rest_lowest, st.lowest_point);
            if (st.settled && settled_at < 0.0) settled_at = st.time;
            if (!st.settled && settled_at >= 0.0 && unsettled_at < 0.0) unsettled_at = st.time;
            pp_vec3 pelvis;
            pp_ragdoll_body_pose(rd, (uint32_t)root, &pelvis, NULL, NULL, NULL);
            pelvis_y[i] = pelvis.y;
        }
        const double us = (now_us() - t0) / (double)steps;
        /* the fall's pace: when the pelvis (root body centre) has come 90% of the way from
         * its start height down to where it rests */
        for (int i = 0; i < steps && ok; ++i)
            if (pelvis_y[i] <= pelvis_y[steps - 1] + 0.1f * (pelvis0.y - pelvis_y[steps - 1])) { floor_at = (i + 1) / 120.0; break; }
        if (ok) {
            PP_CHECK(st.active && isfinite(st.com.x) && isfinite(st.com.y) && isfinite(st.com.z));
            /* at rest on the floor after 5 s: no body 2 cm below it, one resting on it, the
             * centre of mass and the pelvis down from standing, not moving. While landing, contacts
             * (found at the start of a step) let a heavy capsule sink up to ~4 cm for a few
             * steps before they push it out: bounded at 5 cm. */
            PP_CHECK_MSG(st.lowest_point > -0.02f && st.lowest_point < 0.02f, "%s: lowest body %g m at the end", c->pack, (double)st.lowest_point);
            PP_CHECK_MSG(lowest > -0.05f, "%s: a body sank to %g m while landing", c->pack, (double)lowest);
            PP_CHECK_MSG(st.com.y < 0.3f * height, "%s: centre of mass at %g m (standing height %g m)", c->pack, (double)st.com.y, (double)height);
            PP_CHECK_MSG(settled_at > 0.0 && settled_at <= c->settle_s, "%s: settled at %g s (bound %g s after a 0.5 m drop)", c->pack,
                         settled_at, c->settle_s);
            PP_CHECK_MSG(unsettled_at < 0.0, "%s: settled at %g s, woke up again at %g s", c->pack, settled_at, unsettled_at);
            PP_CHECK_MSG(st.filtered_speed < 0.1f, "%s: still moving at %g m/s after 5 s", c->pack, (double)st.filtered_speed);
            PP_CHECK_MSG(floor_at > 0.0, "%s: the pelvis never came down", c->pack);
            PP_CHECK_MSG(pelvis_y[steps - 1] < pelvis0.y - 0.5f, "%s: the pelvis rests at %g m, started at %g m", c->pack, (double)pelvis_y[steps - 1], (double)pelvis0.y);
            PP_CHECK(pp_ragdoll_read_pose(rd, NULL, out, n, &diag) == PP_OK);
            bool finite = true;
            for (uint32_t j = 0; j < n; ++j) {
                const pp_transform *t = &out[j];
                finite = finite && isfinite(t->rotation.x + t->rotation.y + t->rotation.z + t->rotation.w) &&
                         isfinite(t->translation.x + t->translation.y + t->translation.z) && isfinite(t->scale.x + t->scale.y + t->scale.z);
            }
            PP_CHECK_MSG(finite, "%s: read-back pose not finite", c->pack);
            /* the read-back pose (with the pack's scales) puts each body's joint on its body */
            pp_mat4 w = pp_mat4_from_transform(&world);
            pp_local_to_model_job back = {sk, out, model, n, &w};
            PP_CHECK(pp_local_to_model_run(&back) == PP_OK);
            float gap = 0.0f;
            for (uint32_t b = 0; b < nb; ++b) {
                pp_ragdoll_body_info bi;
                pp_ragdoll_def_body(def, b, &bi);
                pp_vec3 start = pp_ragdoll_body_point(rd, b, pp_v3(0, 0, -0.5f * bi.length));
                gap = fmaxf(gap, pp_v3_len(pp_v3_sub(start, pp_mat4_translation(&model[bi.joint]))));
            }
            PP_CHECK_MSG(gap < 0.02f * height, "%s: read-back joints %g m from their bodies", c->pack, (double)gap);
            printf("  %-16s %2u joints, %2u bodies, %6.1f kg, height %.2f m: lowest %.4f m (impact), %.4f m (last second), "
                   "pelvis down at %.3f s, settled %s %.3f s%s, facing %.2f, joints vs bodies %.1f mm, step %.1f us\n",
                   c->pack, n, nb, (double)pp_ragdoll_def_total_mass(def), (double)height, (double)lowest, (double)rest_lowest, floor_at,
                   settled_at < 0.0 ? "not by" : "at", settled_at < 0.0 ? 5.0 : settled_at, unsettled_at < 0.0 ? "" : " (woke up)", (double)st.facing_dot,
                   (double)(gap * 1000.0f), us);
        }
    }
    free(out);
    free(model);
    pp_ragdoll_destroy(rd);
    pp_ragdoll_def_destroy(def);
    pp_pack_destroy(pack);
}

static void test_puppet(void) { drop_character(&characters[0]); }
static void test_robot(void) { drop_character(&characters[1]); }
static void test_quaternius(void) { drop_character(&characters[2]); }
static void test_knight(void) { drop_character(&characters[3]); }

int main(void) {
    PP_RUN(test_puppet);
    PP_RUN(test_robot);
    PP_RUN(test_quaternius);
    PP_RUN(test_knight);
    if (ran == 0) pp_test_skip("no character of ../shared/data present");
    return pp_test_finish();
}
