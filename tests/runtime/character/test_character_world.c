/* test_character_world.c: the world's logics through the whole character (issue 14). First
 * picking up: the baked
 * puppet (runtime/character/bake_puppet) with its own machine (content/puppet/puppet.sm.yaml),
 * a world holding one small ball, a phone that grabs the puppet and lowers it (the
 * machine's locomotion -> pick_up -> carry). For 8 approach directions (the ball at 45
 * degree steps round the puppet, behind it included) and 3 heights (on the floor, knee,
 * table), at the frame of the grasp: the hand (the output pose's, after the transition
 * blend) within 1 cm of the ball's grab point, and over the whole run no joint
 * acceleration above the locomotion's own largest (the speed sweep through the same
 * machine, pp_motion). Then the release: let go while still (put down on the floor) and
 * while the phone swings (thrown, landing later), a ball put down on top of another
 * stays (stacked), and the rerun is bitwise identical. Then rolling (roll.scene.yaml,
 * roll_ball.trace): the ball grows from 0.2 to 0.5 m by r^2 = r0^2 + growth * distance
 * (bounded), turns by distance / radius every frame (no slipping), both hands on its
 * surface within 1 cm once they are there, no pop. Stacking three balls reports a
 * snowman (pp_world_find_stacks). Prints the figures. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pp_character.h"
#include "pp_motion.h"
#include "pp_pack.h"
#include "pp_test.h"
#include "pp_trace.h"
#include "pp_scene.h"
#include "pp_world.h"

#define DT (1.0f / 60.0f)
#define STAND 1.2f

static pp_pack *g_pack;
static pp_sm_def *g_sm;
static pp_character_def *g_def;
static float g_loco_accel;     /* the locomotion's own largest joint acceleration, m/s^2 */
static float g_scale = 1.0f;   /* the character's scale (pp_character_desc.scale); the phone's path scales with it */

static float ramp(float t, float t0, float t1, float a, float b) {
    if (t <= t0) return a;
    if (t >= t1) return b;
    const float s = 0.5f - 0.5f * cosf(PP_PI * (t - t0) / (t1 - t0));
    return a + (b - a) * s;
}

/* The phone 1 m behind the puppet (which faces +Z at the origin) at the standing height,
 * pointing at it; touch from 0.5 s until release_t; lowered 0.6 m between 1 and 2 s; from
 * swing_t on it swings sideways at 3 m/s (a throw). */
static pp_phone_sample phone_at(float t, float release_t, float swing_t) {
    pp_phone_sample s;
    memset(&s, 0, sizeof s);
    s.time = t;
    const float x = t > swing_t ? 3.0f * (t - swing_t) : 0.0f;
    s.position = pp_v3_scale(pp_v3(x, ramp(t, 1.0f, 2.0f, STAND, STAND - 0.6f), -1.0f), g_scale);
    s.orientation = (pp_quat){0.0f, 1.0f, 0.0f, 0.0f};
    s.touch = t >= 0.5f && t < release_t;
    return s;
}

static uint32_t add_ball(pp_world *w, pp_vec3 at, float r, pp_object_kind kind) {
    pp_world_object o;
    memset(&o, 0, sizeof o);
    o.kind = kind;
    o.shape = PP_SHAPE_SPHERE;
    o.position = at;
    o.rotation = pp_quat_identity();
    o.radius = o.max_radius = r;
    o.half_extents = pp_v3(r, r, r);
    o.held_by = -1;
    uint32_t i = 0;
    PP_CHECK(pp_world_add_object(w, &o, &i) == PP_OK);
    return i;
}

typedef struct run_out {
    bool grasped;
    float grasp_time, error;
    float accel;               /* the run's largest joint acceleration (animated frames) */
    float accel_time;          /* where */
    uint32_t accel_joint;
    char states[256];
    pp_vec3 end_position;      /* the ball at the end */
    int32_t end_held, end_rests_on;
    bool flew;
    uint64_t hash;             /* of every frame's joints (determinism) */
} run_out;

static uint64_t fnv(uint64_t h, const void *p, size_t n) {
    const unsigned char *b = (const unsigned char *)p;
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

/* One run: the ball `obj` of w, the phone as phone_at; duration s. */
static void run(pp_world *w, uint32_t obj, float duration, float release_t, float swing_t, run_out *out) {
    memset(out, 0, sizeof *out);
    out->hash = 1469598103934665603ull;
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    pp_world_fill_stick_desc(w, &cd.stick);
    cd.world = w;
    cd.world_slot = 0;
    cd.scale = g_scale == 1.0f ? 0.0f : g_scale;
    pp_character *ch = NULL;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_character_create(g_def, &cd, &ch, &d) == PP_OK, "%s", d.message);
    if (!ch) return;
    pp_motion_check mc;
    PP_CHECK(pp_motion_check_init(&mc, g_def, NULL) == PP_OK);
    const pp_vec3 grab = pp_world_object_grab_point(&w->objects[obj]);
    size_t sl = 0;
    const int steps = (int)(duration / DT);
    for (int k = 0; k < steps; ++k) {
        const pp_phone_sample s = phone_at((float)k * DT, release_t, swing_t);
        pp_character_frame f;
        pp_result r = pp_character_update(ch, &s, DT, &f, NULL, &d);
        PP_CHECK_MSG(r == PP_OK, "%s", d.message);
        if (r != PP_OK) break;
        const pp_aabb b = pp_character_bounds(ch);
        pp_world_set_character_bounds(w, 0, &b);
        pp_world_step(w, DT);
        out->flew = out->flew || w->objects[obj].flying;
        if (k == 0 || f.state_changed) {
            int n = snprintf(out->states + sl, sizeof out->states - sl, "%s%s", k ? ">" : "", f.state_name);
            if (n > 0 && (size_t)n < sizeof out->states - sl) sl += (size_t)n;
        }
        PP_CHECK(pp_motion_check_add(&mc, &f, DT) == PP_OK);
        out->hash = fnv(out->hash, f.world, sizeof(pp_mat4) * f.joint_count);
        const pp_world_object *o = &w->objects[obj];
        if (!out->grasped && o->held_by == 0 && o->attach_joint >= 0) {
            out->grasped = true;
            out->grasp_time = (float)k * DT;
            out->error = pp_v3_len(pp_v3_sub(pp_mat4_translation(&f.world[o->attach_joint]), grab));
        }
    }
    pp_motion_summary ms;
    pp_motion_check_finish(&mc, &ms);
    out->accel = ms.animated.accel.value;
    out->accel_time = (float)ms.animated.accel.time;
    out->accel_joint = ms.animated.accel.joint;
    pp_motion_check_free(&mc);
    out->end_position = w->objects[obj].position;
    out->end_held = w->objects[obj].held_by;
    out->end_rests_on = w->objects[obj].rests_on;
    pp_character_destroy(ch);
}

/* The locomotion's own: the speed sweep (walk, run, crouched walk) through the machine. */
static void test_locomotion_reference(void) {
    char path[512];
    snprintf(path, sizeof path, "%s/content/puppet/traces/speed_sweep.trace", PP_SOURCE_DIR);
    pp_trace tr;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_trace_load_file(path, NULL, &tr, &d) == PP_OK, "%s", d.message);
    pp_character *ch = NULL;
    PP_CHECK(pp_character_create(g_def, NULL, &ch, &d) == PP_OK);
    pp_motion_check mc;
    PP_CHECK(pp_motion_check_init(&mc, g_def, NULL) == PP_OK);
    uint32_t n = 0;
    PP_CHECK(pp_trace_step_count(&tr, DT, &n, &d) == PP_OK);
    for (uint32_t k = 0; k < n; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, pp_trace_start(&tr) + (double)k * DT, &s);
        pp_character_frame f;
        PP_CHECK(pp_character_update(ch, &s, DT, &f, NULL, &d) == PP_OK);
        PP_CHECK(strcmp(f.state_name, "locomotion") == 0);
        pp_motion_check_add(&mc, &f, DT);
    }
    pp_motion_summary ms;
    pp_motion_check_finish(&mc, &ms);
    g_loco_accel = ms.animated.accel.value;
    printf("  locomotion's own largest joint acceleration (speed sweep, %u frames): %.1f m/s^2\n", n,
           (double)g_loco_accel);
    PP_CHECK(g_loco_accel > 10.0f);
    pp_motion_check_free(&mc);
    pp_character_destroy(ch);
    pp_trace_free(&tr);
}

static void test_directions_and_heights(void) {
    static const float heights[3] = {0.06f, 0.40f, 0.70f};
    const float r = 0.06f, dist = 0.35f;
    float worst = 0.0f, worst_accel = 0.0f, slowest = 0.0f;
    int grasps = 0;
    printf("  %-9s %-7s %10s %9s %10s\n", "bearing", "height", "error mm", "grasp s", "accel m/s2");
    for (int hi = 0; hi < 3; ++hi)
        for (int k = 0; k < 8; ++k) {
            const float a = (float)k * PP_PI / 4.0f;   /* from the facing (+Z), + = left (+X) */
            pp_world w;
            pp_world_init(&w, NULL);
            const uint32_t obj = add_ball(&w, pp_v3(dist * sinf(a), heights[hi], dist * cosf(a)), r, PP_OBJECT_PROP);
            run_out o;
            run(&w, obj, 4.0f, 100.0f, 100.0f, &o);
            printf("  %-9.0f %-7.2f %10.4f %9.3f %10.1f  %s\n", (double)(k * 45), (double)heights[hi],
                   (double)(o.error * 1000.0f), (double)o.grasp_time, (double)o.accel, o.states);
            PP_CHECK_MSG(o.grasped, "bearing %d, height %.2f: no grasp (%s)", k * 45, (double)heights[hi], o.states);
            PP_CHECK_MSG(strcmp(o.states, "locomotion>pick_up>carry") == 0, "states %s", o.states);
            PP_CHECK_MSG(o.error < 0.01f, "bearing %d, height %.2f: hand %.4f m from the grab point", k * 45,
                         (double)heights[hi], (double)o.error);
            PP_CHECK_MSG(o.accel <= g_loco_accel, "bearing %d, height %.2f: joint acceleration %.1f > locomotion's %.1f",
                         k * 45, (double)heights[hi], (double)o.accel, (double)g_loco_accel);
            grasps += o.grasped;
            worst = fmaxf(worst, o.error);
            worst_accel = fmaxf(worst_accel, o.accel);
            slowest = fmaxf(slowest, o.grasp_time);
        }
    printf("  %d of 24 grasps; hand to grab point at the grasp: worst %.4f mm; largest joint acceleration %.1f m/s^2 "
           "(locomotion's own %.1f, ratio %.2f); slowest grasp %.2f s after the start\n",
           grasps, (double)(worst * 1000.0f), (double)worst_accel, (double)g_loco_accel,
           (double)(worst_accel / g_loco_accel), (double)slowest);
}

/* A character played at another size than its pack (pp_character_desc.scale: a snowman of
 * another size) picks things up too: the logics' world pose carries the scale
 * (pp_logic_root_matrix), so the hands reach the grab point, and the machine's lengths
 * are the pack's (pp_sm.h: a scaled character reads them divided by its scale). The puppet
 * at 0.5, 0.8, 1.4 and 2, the whole scene (phone path, ball, its distance and radius)
 * scaled with it, 8 bearings at the floor; the acceleration bound is the locomotion's own
 * at that size. (With the machine's lengths in metres, 2 failed: the phone lowered to
 * 1.2 m stays above crouch_height 0.9 m, so the puppet never crouched to pick up.) */
static void test_scaled_grasps(void) {
    static const float scales[4] = {0.5f, 0.8f, 1.4f, 2.0f};
    for (int si = 0; si < 4; ++si) {
        g_scale = scales[si];
        const float r = 0.06f * g_scale, dist = 0.35f * g_scale;
        float worst = 0.0f, worst_accel = 0.0f;
        int grasps = 0;
        for (int k = 0; k < 8; ++k) {
            const float a = (float)k * PP_PI / 4.0f;
            pp_world w;
            pp_world_init(&w, NULL);
            const uint32_t obj = add_ball(&w, pp_v3(dist * sinf(a), r, dist * cosf(a)), r, PP_OBJECT_PROP);
            run_out o;
            run(&w, obj, 4.0f, 100.0f, 100.0f, &o);
            PP_CHECK_MSG(o.grasped && strcmp(o.states, "locomotion>pick_up>carry") == 0,
                         "scale %.1f, bearing %d: %s", (double)g_scale, k * 45, o.states);
            PP_CHECK_MSG(o.error < 0.01f * g_scale, "scale %.1f, bearing %d: hand %.4f m from the grab point",
                         (double)g_scale, k * 45, (double)o.error);
            PP_CHECK_MSG(o.accel <= g_loco_accel * g_scale, "scale %.1f, bearing %d: joint acceleration %.1f > %.1f (joint %u at %.3f s, %s)",
                         (double)g_scale, k * 45, (double)o.accel, (double)(g_loco_accel * g_scale), o.accel_joint,
                         (double)o.accel_time, o.states);
            grasps += o.grasped;
            worst = fmaxf(worst, o.error);
            worst_accel = fmaxf(worst_accel, o.accel);
        }
        printf("  scale %.1f: %d of 8 grasps, hand to grab point worst %.4f mm, largest joint acceleration %.1f m/s^2 "
               "(the locomotion's own at this size %.1f)\n", (double)g_scale, grasps, (double)(worst * 1000.0f),
               (double)worst_accel, (double)(g_loco_accel * g_scale));
    }
    g_scale = 1.0f;
}

/* Let go still: put down on the floor where the hand is; swung: thrown (flies, lands on
 * the floor farther on); put down over another ball: it rests on its top. */
static void test_release(void) {
    pp_world w;
    pp_world_init(&w, NULL);
    uint32_t obj = add_ball(&w, pp_v3(0.0f, 0.06f, -0.35f), 0.06f, PP_OBJECT_PROP);
    run_out o;
    run(&w, obj, 5.0f, 3.5f, 100.0f, &o);
    printf("  let go still: %s, the ball at (%.3f, %.3f, %.3f), held %d\n", o.states, (double)o.end_position.x,
           (double)o.end_position.y, (double)o.end_position.z, o.end_held);
    PP_CHECK(strcmp(o.states, "locomotion>pick_up>carry>locomotion") == 0);
    PP_CHECK(o.end_held == -1 && !o.flew);
    PP_CHECK(fabsf(o.end_position.y - 0.06f) < 1e-5f);   /* on the floor */

    pp_world_init(&w, NULL);
    obj = add_ball(&w, pp_v3(0.0f, 0.06f, -0.35f), 0.06f, PP_OBJECT_PROP);
    run(&w, obj, 6.0f, 3.3f, 3.0f, &o);
    printf("  let go swinging: %s, thrown %s, the ball at (%.3f, %.3f, %.3f)\n", o.states, o.flew ? "yes" : "no",
           (double)o.end_position.x, (double)o.end_position.y, (double)o.end_position.z);
    PP_CHECK(o.flew);
    PP_CHECK(o.end_held == -1 && !w.objects[obj].flying && fabsf(o.end_position.y - 0.06f) < 1e-5f);

    /* stacking: a ball carried and let go over a bigger one stays on its top */
    pp_world_init(&w, NULL);
    obj = add_ball(&w, pp_v3(0.0f, 0.06f, -0.35f), 0.06f, PP_OBJECT_SNOWBALL);
    run_out first;
    run(&w, obj, 3.2f, 100.0f, 100.0f, &first);   /* carrying it, the puppet stands still */
    PP_CHECK(first.grasped);
    const pp_vec3 held = w.objects[obj].position;
    const uint32_t base = add_ball(&w, pp_v3(held.x + 0.05f, held.y - 0.06f - 0.15f, held.z), 0.15f, PP_OBJECT_SNOWBALL);
    pp_world_put_down(&w, obj);
    pp_world_step(&w, DT);
    printf("  put down over a ball: rests on %d at (%.3f, %.3f, %.3f)\n", w.objects[obj].rests_on,
           (double)w.objects[obj].position.x, (double)w.objects[obj].position.y, (double)w.objects[obj].position.z);
    PP_CHECK(w.objects[obj].rests_on == (int32_t)base);
    PP_CHECK(fabsf(w.objects[obj].position.y - (w.objects[base].position.y + 0.15f + 0.06f)) < 1e-5f);
}

/* Let go during the turn to the object: the machine lets the turn end (pick_turn_time),
 * then it gives up (back to locomotion, holding nothing), without a pop. */
static void test_give_up(void) {
    pp_world w;
    pp_world_init(&w, NULL);
    const uint32_t obj = add_ball(&w, pp_v3(0.2f, 0.06f, -0.3f), 0.06f, PP_OBJECT_PROP);
    run_out o;
    run(&w, obj, 4.0f, 1.8f, 100.0f, &o);   /* inside the turn (turn_time 0.4 s from 1.52 s): the machine lets it end */
    printf("  let go during the turn: %s, grasped %s, largest joint acceleration %.1f m/s^2 (joint %u at %.3f s)\n",
           o.states, o.grasped ? "yes" : "no", (double)o.accel, o.accel_joint, (double)o.accel_time);
    PP_CHECK(!o.grasped && strcmp(o.states, "locomotion>pick_up>locomotion") == 0);
    PP_CHECK(w.objects[obj].held_by == -1);
    PP_CHECK_MSG(o.accel <= g_loco_accel, "%.1f > %.1f", (double)o.accel, (double)g_loco_accel);
}

static void test_determinism(void) {
    run_out a, b;
    pp_world w;
    pp_world_init(&w, NULL);
    uint32_t obj = add_ball(&w, pp_v3(0.2f, 0.06f, -0.3f), 0.06f, PP_OBJECT_PROP);
    run(&w, obj, 5.0f, 3.3f, 3.0f, &a);
    pp_world_init(&w, NULL);
    obj = add_ball(&w, pp_v3(0.2f, 0.06f, -0.3f), 0.06f, PP_OBJECT_PROP);
    run(&w, obj, 5.0f, 3.3f, 3.0f, &b);
    PP_CHECK(a.hash == b.hash);
    PP_CHECK(memcmp(&a.end_position, &b.end_position, sizeof a.end_position) == 0);
}

static void test_roll(void) {
    char path[512];
    pp_diag d = {0};
    snprintf(path, sizeof path, "%s/content/scenes/roll.scene.yaml", PP_SOURCE_DIR);
    pp_scene *scene = NULL;
    PP_CHECK_MSG(pp_scene_load_file(path, NULL, &scene, &d) == PP_OK, "%s", d.message);
    snprintf(path, sizeof path, "%s/content/puppet/traces/roll_ball.trace", PP_SOURCE_DIR);
    pp_trace tr;
    PP_CHECK_MSG(pp_trace_load_file(path, NULL, &tr, &d) == PP_OK, "%s", d.message);
    if (!scene) return;
    static pp_world w;
    pp_world_init(&w, scene);
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    pp_world_fill_stick_desc(&w, &cd.stick);
    cd.world = &w;
    pp_character *ch = NULL;
    PP_CHECK(pp_character_create(g_def, &cd, &ch, &d) == PP_OK);
    pp_motion_check mc;
    PP_CHECK(pp_motion_check_init(&mc, g_def, NULL) == PP_OK);
    const pp_skeleton *sk = pp_character_def_skeleton(g_def);
    int32_t hands[2] = {-1, -1};
    for (uint32_t j = 0; j < sk->joint_count; ++j) {
        if (!strcmp(sk->joint_names[j], "hand_l")) hands[0] = (int32_t)j;
        if (!strcmp(sk->joint_names[j], "hand_r")) hands[1] = (int32_t)j;
    }
    PP_CHECK(hands[0] >= 0 && hands[1] >= 0);
    const pp_world_object *ball = &w.objects[0];
    const float r0 = ball->radius;
    uint32_t n = 0;
    PP_CHECK(pp_trace_step_count(&tr, DT, &n, &d) == PP_OK);
    float worst_hand = 0.0f, worst_law = 0.0f, worst_slip = 0.0f, roll_time = 0.0f, max_r = 0.0f, r_at_cap = 0.0f;
    double rolled_at_half = -1.0;
    float first_push = -1.0f;   /* the hands come onto the ball over hand_time (0.3 s) from the first push */
    pp_quat q_prev = ball->rotation;
    pp_vec3 c_prev = ball->position;
    float r_prev = ball->radius;
    char states[128] = "";
    size_t sl = 0;
    for (uint32_t k = 0; k < n; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, pp_trace_start(&tr) + (double)k * DT, &s);
        pp_character_frame f;
        PP_CHECK(pp_character_update(ch, &s, DT, &f, NULL, &d) == PP_OK);
        const pp_aabb b = pp_character_bounds(ch);
        pp_world_set_character_bounds(&w, 0, &b);
        pp_world_step(&w, DT);
        pp_motion_check_add(&mc, &f, DT);
        if (k == 0 || f.state_changed) {
            int m = snprintf(states + sl, sizeof states - sl, "%s%s", k ? ">" : "", f.state_name);
            if (m > 0 && (size_t)m < sizeof states - sl) sl += (size_t)m;
        }
        const bool rolling = strcmp(f.state_name, "roll") == 0;
        if (rolling) roll_time += DT;
        /* growth law on every frame (until the cap) */
        if (ball->radius < ball->max_radius - 1e-6f)
            worst_law = fmaxf(worst_law, fabsf(ball->radius * ball->radius - (r0 * r0 + ball->growth * ball->rolled)));
        else if (r_at_cap == 0.0f) r_at_cap = ball->rolled;
        if (rolled_at_half < 0.0 && ball->radius >= 0.35f) rolled_at_half = ball->rolled;
        max_r = fmaxf(max_r, ball->radius);
        /* no slipping: this frame's turn against its distance over the mean radius */
        const pp_vec3 dc = pp_v3_sub(ball->position, c_prev);
        const float dist = hypotf(dc.x, dc.z);
        const bool pushed = dist > 1e-4f;   /* the ball moved this frame */
        const bool crosses_cap = r_prev < ball->max_radius && ball->radius >= ball->max_radius;
        if (dist > 1e-4f && !crosses_cap) {
            const pp_quat rel = pp_quat_mul(ball->rotation, pp_quat_conjugate(q_prev));
            const float angle = 2.0f * asinf(fminf(1.0f, sqrtf(rel.x * rel.x + rel.y * rel.y + rel.z * rel.z)));
            /* the turn is the integral of ds / r: within the frame r goes r_prev -> r */
            const float expect = ball->growth > 0.0f && ball->radius > r_prev ? 2.0f * (ball->radius - r_prev) / ball->growth
                                                                              : dist / ball->radius;
            worst_slip = fmaxf(worst_slip, fabsf(angle - expect) / expect);
        }
        q_prev = ball->rotation;
        c_prev = ball->position;
        r_prev = ball->radius;
        /* the hands on the surface, once they are there (hand_time 0.3 s into the state) */
        if (first_push < 0.0f && ball->rolled > 0.0f) first_push = (float)k * DT;
        if (rolling && pushed && first_push >= 0.0f && (float)k * DT >= first_push + 0.3f)
            for (int h = 0; h < 2; ++h) {
                const float e = fabsf(pp_v3_len(pp_v3_sub(pp_mat4_translation(&f.world[hands[h]]), ball->position)) -
                                      ball->radius);
                worst_hand = fmaxf(worst_hand, e);
            }
    }
    pp_motion_summary ms;
    pp_motion_check_finish(&mc, &ms);
    printf("  roll: %s, %.2f s rolling, %.3f m rolled, radius %.3f -> %.3f m (0.35 after %.3f m, capped after %.3f m: "
           "(0.5^2 - 0.2^2) / 0.1 = 2.1), growth law off by %.2g m^2 at worst, turn vs distance / radius off by "
           "%.2g (relative) at worst, hands %.2f mm from the surface at worst (frames that push it, from %.2f s, the first push, + 0.3 s), largest joint acceleration %.1f m/s^2\n",
           states, (double)roll_time, (double)ball->rolled, (double)r0, (double)max_r, rolled_at_half, (double)r_at_cap,
           (double)worst_law, (double)worst_slip, (double)(worst_hand * 1000.0f), (double)first_push,
           (double)ms.animated.accel.value);
    PP_CHECK(strcmp(states, "locomotion>roll>locomotion") == 0);
    PP_CHECK(fabsf(max_r - 0.5f) < 1e-6f && ball->radius <= ball->max_radius);
    PP_CHECK(fabsf(r_at_cap - 2.1f) < 0.02f);
    PP_CHECK(worst_law < 1e-4f);
    PP_CHECK(worst_slip < 1e-3f);
    PP_CHECK(worst_hand < 0.01f);
    PP_CHECK(ms.animated.accel.value <= g_loco_accel);
    pp_motion_check_free(&mc);
    pp_character_destroy(ch);
    pp_trace_free(&tr);
    pp_scene_destroy(scene);
}

/* Three balls put down on each other (and a head): the world reports a snowman. */
static void test_stack(void) {
    pp_world w;
    pp_world_init(&w, NULL);
    const uint32_t a = add_ball(&w, pp_v3(1.0f, 0.5f, 1.0f), 0.5f, PP_OBJECT_SNOWBALL);
    const uint32_t b = add_ball(&w, pp_v3(1.1f, 1.6f, 0.95f), 0.35f, PP_OBJECT_SNOWBALL);
    const uint32_t c = add_ball(&w, pp_v3(0.9f, 2.5f, 1.0f), 0.2f, PP_OBJECT_SNOWBALL);
    pp_world_put_down(&w, b);   /* over a: lands on its top, centred */
    pp_world_put_down(&w, c);
    pp_world_stack st[2];
    uint32_t count = 0;
    pp_world_find_stacks(&w, st, 2, &count);
    PP_CHECK_EQ_INT((int)count, 1);
    if (count < 1) return;
    printf("  stack: %u balls, radii %.2f %.2f %.2f, base (%.2f, %.2f, %.2f), %.2f m high, snowman %s\n", st[0].ball_count,
           (double)st[0].radii[0], (double)st[0].radii[1], (double)st[0].radii[2], (double)st[0].base.x,
           (double)st[0].base.y, (double)st[0].base.z, (double)st[0].height, st[0].snowman ? "yes" : "no");
    PP_CHECK(st[0].snowman && st[0].ball_count == 3 && !st[0].has_head);
    PP_CHECK(st[0].objects[0] == a && st[0].objects[1] == b && st[0].objects[2] == c);
    PP_CHECK(fabsf(st[0].height - 2.0f * (0.5f + 0.35f + 0.2f)) < 1e-5f);
    PP_CHECK(fabsf(w.objects[c].position.x - 1.0f) < 1e-6f && fabsf(w.objects[c].position.z - 1.0f) < 1e-6f);
    /* the middle ball taken away: the top one falls onto the bottom one */
    PP_CHECK(pp_world_hold(&w, b, 0) == PP_OK);
    for (int i = 0; i < 120; ++i) pp_world_step(&w, DT);
    PP_CHECK(w.objects[c].rests_on == (int32_t)a);
    PP_CHECK(fabsf(w.objects[c].position.y - (1.0f + 0.2f)) < 1e-5f);
    pp_world_find_stacks(&w, st, 2, &count);
    PP_CHECK(count == 1 && st[0].ball_count == 2 && st[0].snowman);
}

/* Walking into things: the phone leads the puppet straight along +z through a snowball (r
 * 0.15) and, beside its path, past a box prop; the body (a circle of a quarter of the leg's
 * length around the root) pushes the ball ahead, rolling it, and never walks into it; the
 * prop 0.6 m to the side is left where it is. Before the body pushed, the root went
 * through the ball (closest 0.004 m from its centre). */
static void test_push(void) {
    pp_world w;
    pp_world_init(&w, NULL);
    const float r = 0.15f;
    const uint32_t ball = add_ball(&w, pp_v3(0.0f, r, 1.0f), r, PP_OBJECT_SNOWBALL);
    const uint32_t side = add_ball(&w, pp_v3(0.6f, 0.1f, 1.5f), 0.1f, PP_OBJECT_PROP);
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    pp_world_fill_stick_desc(&w, &cd.stick);
    cd.world = &w;
    pp_character *ch = NULL;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_character_create(g_def, &cd, &ch, &d) == PP_OK, "%s", d.message);
    if (!ch) return;
    float closest = 1e9f;
    char states[128] = "";
    for (int k = 0; k < (int)(5.0f / DT); ++k) {
        const float t = (float)k * DT;
        pp_phone_sample s;
        memset(&s, 0, sizeof s);
        s.time = t;
        s.position = pp_v3(0.0f, STAND, -1.0f + ramp(t, 1.0f, 4.0f, 0.0f, 3.0f));   /* 1 m/s at its fastest: 1.57 */
        s.orientation = (pp_quat){0.0f, 1.0f, 0.0f, 0.0f};
        s.touch = t >= 0.5f;
        pp_character_frame f;
        PP_CHECK_MSG(pp_character_update(ch, &s, DT, &f, NULL, &d) == PP_OK, "%s", d.message);
        if (k == 0 || f.state_changed) snprintf(states + strlen(states), sizeof states - strlen(states), "%s%s", k ? ">" : "", f.state_name);
        const pp_aabb b = pp_character_bounds(ch);
        pp_world_set_character_bounds(&w, 0, &b);
        pp_world_step(&w, DT);
        const pp_vec3 root = f.root_position;
        const float dist = hypotf(w.objects[ball].position.x - root.x, w.objects[ball].position.z - root.z);
        if (t > 1.0f && dist < closest) closest = dist;
    }
    const pp_world_object *o = &w.objects[ball];
    printf("  walked into a ball: states %s, the root came within %.3f m of its centre (r %.2f), the ball pushed to "
           "z %.3f, rolled %.3f m; the prop beside the path at (%.3f, %.3f)\n", states, (double)closest, (double)r,
           (double)o->position.z, (double)o->rolled, (double)w.objects[side].position.x, (double)w.objects[side].position.z);
    PP_CHECK(strcmp(states, "locomotion") == 0);
    PP_CHECK_MSG(closest > r, "the root came within %.3f m of the ball's centre (r %.2f)", (double)closest, (double)r);
    PP_CHECK(o->position.z > 1.5f && o->rolled > 0.5f && fabsf(o->rolled - (o->position.z - 1.0f)) < 0.2f);
    PP_CHECK(fabsf(w.objects[side].position.x - 0.6f) < 1e-6f && fabsf(w.objects[side].position.z - 1.5f) < 1e-6f);
    pp_character_destroy(ch);
}

int main(void) {
    char path[512];
    snprintf(path, sizeof path, "%s/test-tmp/character/puppet.pack", PP_BINARY_DIR);
    FILE *f = fopen(path, "rb");
    if (!f) pp_test_skip("no baked puppet (runtime/character/bake_puppet makes it with puppet-bake)");
    fclose(f);
    pp_diag d = {0};
    if (pp_pack_load_file(path, NULL, &g_pack, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    char sm[512];
    snprintf(sm, sizeof sm, "%s/content/puppet/puppet.sm.yaml", PP_SOURCE_DIR);
    if (pp_sm_def_load_file(sm, NULL, &g_sm, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    if (pp_character_def_create(g_pack, g_sm, NULL, &g_def, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    PP_RUN(test_locomotion_reference);
    PP_RUN(test_directions_and_heights);
    PP_RUN(test_scaled_grasps);
    PP_RUN(test_release);
    PP_RUN(test_give_up);
    PP_RUN(test_push);
    PP_RUN(test_determinism);
    PP_RUN(test_roll);
    PP_RUN(test_stack);
    pp_character_def_destroy(g_def);
    pp_sm_def_destroy(g_sm);
    pp_pack_destroy(g_pack);
    return pp_test_finish();
}
