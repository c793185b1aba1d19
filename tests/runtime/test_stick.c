/* test_stick.c: the MotionStick: grab by pointing, rigid attachment (length and relative
 * rotation kept), release, shortening against the floor and boxes, bad samples, and the
 * One Euro filter's jitter reduction and lag (measured and printed). */
#include "pp_stick.h"
#include "pp_test.h"

#include <math.h>
#include <string.h>

static const pp_stick_character puppet = {{{-0.3f, 0.0f, -0.3f}, {0.3f, 1.8f, 0.3f}}, {0.0f, 0.0f, 0.0f},
                                          {0.0f, 0.0f, 0.0f, 1.0f}};

static void check_vec(pp_vec3 a, pp_vec3 b, double tol, int line) {
    if (fabs(a.x - b.x) > tol || fabs(a.y - b.y) > tol || fabs(a.z - b.z) > tol)
        pp_test_fail_(__FILE__, line, "(%g %g %g) != (%g %g %g)", (double)a.x, (double)a.y, (double)a.z, (double)b.x,
                      (double)b.y, (double)b.z);
}
#define CHECK_VEC(a, b, tol) check_vec((a), (b), (tol), __LINE__)

static pp_stick raw_stick(const pp_aabb *boxes, uint32_t count, float clearance) {
    pp_stick s;
    pp_stick_desc d;
    memset(&d, 0, sizeof d);
    d.boxes = boxes;
    d.box_count = count;
    d.clearance = clearance;
    d.filter.disabled = true;
    PP_CHECK(pp_stick_init(&s, &d) == PP_OK);
    return s;
}

static void test_grab_hold_release(void) {
    pp_stick s = raw_stick(NULL, 0, 0.0f);
    pp_stick_output o;
    const pp_quat id = pp_quat_identity();
    double t = 0.0;
    /* Pointing at the puppet without touching: the outline, no grab. */
    PP_CHECK(pp_stick_update(&s, &(pp_phone_sample){t, {0, 1.5f, 2}, id, false}, &puppet, &o, NULL) == PP_OK);
    PP_CHECK(o.pointing && !o.held && !o.grabbed);
    CHECK_VEC(o.target, puppet.anchor, 0);
    /* Touch: grabbed at the hit point, 1.7 m away. */
    t += 1.0 / 60;
    pp_stick_update(&s, &(pp_phone_sample){t, {0, 1.5f, 2}, id, true}, &puppet, &o, NULL);
    PP_CHECK(o.held && o.grabbed);
    PP_CHECK_NEAR(o.nominal_length, 1.7, 1e-6);
    PP_CHECK_NEAR(o.length, 1.7, 1e-6);
    CHECK_VEC(o.grab_point, pp_v3(0, 1.5f, 0.3f), 1e-6);
    CHECK_VEC(o.target, puppet.anchor, 1e-6);
    PP_CHECK_NEAR(o.velocity.x, 0.0, 0);
    /* Move the phone: the target follows rigidly; velocity from consecutive samples. */
    t += 1.0 / 60;
    pp_stick_update(&s, &(pp_phone_sample){t, {0.02f, 1.5f, 2}, id, true}, &puppet, &o, NULL);
    PP_CHECK(o.held && !o.grabbed);
    CHECK_VEC(o.target, pp_v3(0.02f, 0, 0), 1e-6);
    CHECK_VEC(o.velocity, pp_v3(1.2f, 0, 0), 1e-3);
    /* Turn the phone 90 degrees left about its own position: the stick swings, its
     * length and the relative rotation stay. */
    const pp_quat yaw = pp_quat_axis_angle(pp_v3(0, 1, 0), 0.5f * PP_PI);
    t += 1.0 / 60;
    pp_stick_update(&s, &(pp_phone_sample){t, {0.02f, 1.5f, 2}, yaw, true}, &puppet, &o, NULL);
    CHECK_VEC(o.target, pp_v3(0.02f - 2.0f, 0.0f, 2.0f), 1e-5);
    CHECK_VEC(o.grab_point, pp_v3(0.02f - 1.7f, 1.5f, 2.0f), 1e-5);
    PP_CHECK_NEAR(o.length, 1.7, 1e-5);
    PP_CHECK_NEAR(fabsf(pp_quat_dot(o.target_orientation, yaw)), 1.0, 1e-6);
    /* Release. */
    t += 1.0 / 60;
    pp_stick_update(&s, &(pp_phone_sample){t, {0.02f, 1.5f, 2}, yaw, false}, &puppet, &o, NULL);
    PP_CHECK(!o.held && o.released);
    CHECK_VEC(o.target, puppet.anchor, 0);
    PP_CHECK_NEAR(pp_v3_len(o.velocity), 0.0, 0);
}

static void test_touch_elsewhere(void) {
    pp_stick s = raw_stick(NULL, 0, 0.0f);
    pp_stick_output o;
    const pp_quat away = pp_quat_axis_angle(pp_v3(0, 1, 0), PP_PI);   /* looking at +z */
    pp_stick_update(&s, &(pp_phone_sample){0.0, {0, 1.5f, 2}, away, true}, &puppet, &o, NULL);
    PP_CHECK(!o.pointing && !o.held);
    /* Sweeping onto the puppet with the finger still down does not grab. */
    pp_stick_update(&s, &(pp_phone_sample){0.1, {0, 1.5f, 2}, pp_quat_identity(), true}, &puppet, &o, NULL);
    PP_CHECK(o.pointing && !o.held);
    pp_stick_update(&s, &(pp_phone_sample){0.2, {0, 1.5f, 2}, pp_quat_identity(), false}, &puppet, &o, NULL);
    pp_stick_update(&s, &(pp_phone_sample){0.3, {0, 1.5f, 2}, pp_quat_identity(), true}, &puppet, &o, NULL);
    PP_CHECK(o.held && o.grabbed);
    /* Too far away to grab. */
    pp_stick far = raw_stick(NULL, 0, 0.0f);
    pp_stick_update(&far, &(pp_phone_sample){0.0, {0, 1.5f, 30}, pp_quat_identity(), true}, &puppet, &o, NULL);
    PP_CHECK(!o.pointing && !o.held);
    pp_stick_release(&s);
    pp_stick_update(&s, &(pp_phone_sample){0.4, {0, 1.5f, 2}, pp_quat_identity(), true}, &puppet, &o, NULL);
    PP_CHECK(!o.held);   /* released by the host: needs a new press */
}

static void test_floor(void) {
    pp_stick s = raw_stick(NULL, 0, 0.0f);
    pp_stick_output o;
    const pp_quat id = pp_quat_identity();
    pp_stick_update(&s, &(pp_phone_sample){0.0, {0, 1.5f, 2}, id, true}, &puppet, &o, NULL);
    PP_CHECK(o.held);
    /* Lower the phone by 0.5 m: the anchor would be 0.5 m under the floor. */
    pp_stick_update(&s, &(pp_phone_sample){0.1, {0, 1.0f, 2}, id, true}, &puppet, &o, NULL);
    PP_CHECK(o.shortened);
    PP_CHECK_NEAR(o.target.y, 0.0, 1e-5);
    /* On the stick's line: phone (0,1,2) towards (0,-0.5,0), cut at y = 0. */
    CHECK_VEC(o.target, pp_v3(0.0f, 0.0f, 2.0f - 2.0f / 1.5f), 1e-5);
    PP_CHECK(o.length < o.nominal_length);
    /* Back up: full length again. */
    pp_stick_update(&s, &(pp_phone_sample){0.2, {0, 1.6f, 2}, id, true}, &puppet, &o, NULL);
    PP_CHECK(!o.shortened);
    CHECK_VEC(o.target, pp_v3(0, 0.1f, 0), 1e-5);
    PP_CHECK_NEAR(o.length, o.nominal_length, 1e-5);
    /* Tilting the phone down far enough points the stick into the floor. */
    const pp_quat pitch = pp_quat_axis_angle(pp_v3(1, 0, 0), -0.6f);
    pp_stick_update(&s, &(pp_phone_sample){0.3, {0, 1.6f, 2}, pitch, true}, &puppet, &o, NULL);
    PP_CHECK(o.shortened && o.target.y >= -1e-6f);
}

static void test_boxes(void) {
    /* A crate between the phone and the puppet, and a box around the phone. */
    const pp_aabb boxes[2] = {{{-1, 0, 1.8f}, {1, 0.5f, 2.2f}}, {{-0.5f, 1.0f, 4.5f}, {0.5f, 2.0f, 5.5f}}};
    pp_stick s = raw_stick(boxes, 2, 0.01f);
    pp_stick_output o;
    const pp_quat id = pp_quat_identity();
    pp_stick_update(&s, &(pp_phone_sample){0.0, {0, 1.5f, 2}, id, true}, &puppet, &o, NULL);
    PP_CHECK(o.held && !o.shortened);   /* the stick (0,1.5,2)->(0,0,0) passes over the crate */
    /* Move the phone down and back: the stick (phone -> anchor) now enters the crate's top. */
    pp_stick_update(&s, &(pp_phone_sample){0.1, {0, 0.9f, 2.6f}, id, true}, &puppet, &o, NULL);
    /* unshortened anchor target (0, -0.6, 0.6): the crate comes before the floor */
    PP_CHECK(o.shortened);
    bool inside = o.target.x > -1 && o.target.x < 1 && o.target.y > 0 && o.target.y < 0.5f && o.target.z > 1.8f &&
                  o.target.z < 2.2f;
    PP_CHECK(!inside);
    PP_CHECK(o.target.y >= 0.0f);
    /* The stick hits the crate's top face (y = 0.5) at z = 2.6 - 2 * 0.4 / 1.5. */
    const float t_top = 0.4f / 1.5f;                       /* fraction of the stick */
    const pp_vec3 on_top = pp_v3(0, 0.9f - 1.5f * t_top, 2.6f - 2.0f * t_top);
    PP_CHECK_NEAR(on_top.y, 0.5, 1e-6);
    CHECK_VEC(o.target, pp_v3_sub(on_top, pp_v3_scale(pp_v3(0, -0.6f, -0.8f), 0.01f)), 1e-4);
    /* A phone inside a box is not blocked by it. */
    pp_stick s2 = raw_stick(boxes, 2, 0.0f);
    pp_stick_update(&s2, &(pp_phone_sample){0.0, {0, 1.5f, 5}, id, true}, &puppet, &o, NULL);
    PP_CHECK(o.held && !o.shortened);
    CHECK_VEC(o.target, puppet.anchor, 1e-5);
}

static void test_bad_samples(void) {
    pp_stick s = raw_stick(NULL, 0, 0.0f);
    pp_stick_output o, prev;
    pp_diag diag = {0};
    const pp_quat id = pp_quat_identity();
    PP_CHECK(pp_stick_update(&s, &(pp_phone_sample){1.0, {0, 1.5f, 2}, id, true}, &puppet, &prev, &diag) == PP_OK);
    pp_stick before = s;
    const pp_phone_sample bad[] = {
        {NAN, {0, 1.5f, 2}, {0, 0, 0, 1}, true},
        {0.5, {0, 1.5f, 2}, {0, 0, 0, 1}, true},              /* back in time */
        {1.0, {0, 1.5f, 2}, {0, 0, 0, 1}, true},              /* repeated time */
        {1.1, {INFINITY, 1.5f, 2}, {0, 0, 0, 1}, true},
        {1.1, {0, 1.5f, 2}, {0, NAN, 0, 1}, true},
        {1.1, {0, 1.5f, 2}, {0, 0, 0, 0.5f}, false},          /* not a rotation */
        {1.1, {0, 1.5f, 2}, {0, 0, 0, 0}, false},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        memset(&o, 0x55, sizeof o);
        pp_result r = pp_stick_update(&s, &bad[i], &puppet, &o, &diag);
        PP_CHECK_MSG(r == PP_ERR_CORRUPT, "bad sample %zu: %s", i, pp_result_name(r));
        PP_CHECK(o.rejected && o.held == prev.held);
        CHECK_VEC(o.target, prev.target, 0);
        PP_CHECK(memcmp(&before, &s, sizeof s) == 0);
        PP_CHECK(strstr(diag.message, "rejected") != NULL);
    }
    /* Slightly unnormalised (tracking drift): renormalised and used. */
    PP_CHECK(pp_stick_update(&s, &(pp_phone_sample){1.1, {0, 1.5f, 2}, {0, 0, 0, 1.05f}, true}, &puppet, &o, &diag) ==
             PP_OK);
    PP_CHECK(!o.rejected);
    PP_CHECK_NEAR(pp_quat_dot(o.phone_orientation, o.phone_orientation), 1.0, 1e-6);
    /* Bad character data is a caller bug, bad desc too. */
    pp_stick_character broken = puppet;
    broken.anchor.x = NAN;
    PP_CHECK(pp_stick_update(&s, &(pp_phone_sample){1.2, {0, 1.5f, 2}, id, true}, &broken, &o, &diag) ==
             PP_ERR_INVALID_ARGUMENT);
    pp_stick_desc d = {0};
    d.box_count = 1;
    PP_CHECK(pp_stick_init(&s, &d) == PP_ERR_INVALID_ARGUMENT);
    const pp_aabb inverted = {{1, 1, 1}, {0, 0, 0}};
    d.boxes = &inverted;
    PP_CHECK(pp_stick_init(&s, &d) == PP_ERR_INVALID_ARGUMENT);
    d.box_count = 0;
    d.floor_y = NAN;
    PP_CHECK(pp_stick_init(&s, &d) == PP_ERR_INVALID_ARGUMENT);
}

/* The filter: jitter at rest and lag on a ramp, at 60 Hz with the default filter. */
static double ramp_lag(float speed) {
    pp_stick s;
    PP_CHECK(pp_stick_init(&s, NULL) == PP_OK);
    pp_stick_output o;
    const double dt = 1.0 / 60.0;
    float x = 0.0f;
    for (int i = 0; i < 240; ++i) {
        x = speed * (float)(i * dt);
        pp_stick_update(&s, &(pp_phone_sample){i * dt, {x, 1.5f, 2}, pp_quat_identity(), false}, &puppet, &o, NULL);
    }
    return (x - o.phone_position.x) / speed;
}

static void test_filter(void) {
    pp_stick s;
    PP_CHECK(pp_stick_init(&s, NULL) == PP_OK);
    pp_stick_output o;
    uint32_t r = 1u;
    double raw2 = 0.0, filt2 = 0.0;
    int n = 0;
    for (int i = 0; i < 600; ++i) {
        r = r * 1664525u + 1013904223u;
        float noise = ((float)(r >> 8) / 16777216.0f - 0.5f) * 0.004f;   /* +-2 mm */
        pp_stick_update(&s, &(pp_phone_sample){i / 60.0, {noise, 1.5f, 2}, pp_quat_identity(), false}, &puppet, &o,
                        NULL);
        if (i >= 60) {
            raw2 += (double)noise * noise;
            filt2 += (double)o.phone_position.x * o.phone_position.x;
            ++n;
        }
    }
    const double ratio = sqrt(filt2 / n) / sqrt(raw2 / n);
    const double lag_fast = ramp_lag(1.0f), lag_slow = ramp_lag(0.1f), lag_flick = ramp_lag(1.5f);
    printf("One Euro defaults at 60 Hz: jitter kept %.0f%% (rms), lag %.1f ms at 0.1 m/s, %.1f ms at 1 m/s, %.1f ms at "
           "1.5 m/s\n", 100.0 * ratio, 1e3 * lag_slow, 1e3 * lag_fast, 1e3 * lag_flick);
    PP_CHECK(ratio < 0.5);
    PP_CHECK(lag_fast > 0.0 && lag_fast < 0.035);
    PP_CHECK(lag_flick < lag_fast);
    PP_CHECK(lag_slow < 0.15);
    /* A long gap restarts the filter at the new sample. */
    pp_stick_update(&s, &(pp_phone_sample){100.0, {3, 1.5f, 2}, pp_quat_identity(), false}, &puppet, &o, NULL);
    CHECK_VEC(o.phone_position, pp_v3(3, 1.5f, 2), 0);
}

int main(void) {
    PP_RUN(test_grab_hold_release);
    PP_RUN(test_touch_elsewhere);
    PP_RUN(test_floor);
    PP_RUN(test_boxes);
    PP_RUN(test_bad_samples);
    PP_RUN(test_filter);
    return pp_test_finish();
}
