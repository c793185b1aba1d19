/* test_jump.c: the jump parabola (errata form of eq. 3) and the jump validity checks on
 * synthetic stick trajectories. */
#include "pp_jump.h"
#include "pp_test.h"

#include <math.h>
#include <string.h>

/* The errata check: y = -x^2 + 2x, x0 = 0, xt = 0.5, yt = 0.75, y't = 1. */
static void test_errata_example(void) {
    pp_parabola p;
    PP_CHECK(pp_parabola_fit(0.0f, 0.0f, 0.5f, 0.75f, 1.0f, &p) == PP_OK);
    PP_CHECK_NEAR(p.a, -1.0, 1e-6);
    PP_CHECK_NEAR(p.b, 2.0, 1e-6);
    PP_CHECK_NEAR(p.c, 0.0, 1e-6);
    float ax = 0, ay = 0;
    PP_CHECK(pp_parabola_apex(&p, &ax, &ay));
    PP_CHECK_NEAR(ax, 1.0, 1e-6);
    PP_CHECK_NEAR(ay, 1.0, 1e-6);
    /* The printed b, (y't (x0^2 - xt^2) - 2 xt (yt - y0)) / (xt - x0)^2, gives -4 here: the
     * fit must not follow it. */
    double printed_b = (1.0 * (0.0 - 0.25) - 2.0 * 0.5 * 0.75) / 0.25;
    PP_CHECK_NEAR(printed_b, -4.0, 1e-12);
    PP_CHECK(fabs(p.b - printed_b) > 1.0);
}

/* Random fits meet all three conditions and match the errata's closed forms of b and c. */
static void test_fit_conditions(void) {
    uint32_t s = 99u;
    int checked = 0;
    for (int i = 0; i < 2000; ++i) {
        float v[5];
        for (int k = 0; k < 5; ++k) {
            s = s * 1664525u + 1013904223u;
            v[k] = ((float)(s >> 8) / 16777216.0f) * 6.0f - 3.0f;
        }
        float x0 = v[0], y0 = v[1], xt = v[2], yt = v[3], st = v[4];
        if (fabsf(xt - x0) < 0.05f) continue;
        pp_parabola p;
        PP_CHECK(pp_parabola_fit(x0, y0, xt, yt, st, &p) == PP_OK);
        double scale = 1.0 + fabs(p.a) * 9.0 + fabs(p.b) * 3.0 + fabs(p.c);
        PP_CHECK_NEAR(pp_parabola_eval(&p, x0), y0, 1e-5 * scale);
        PP_CHECK_NEAR(pp_parabola_eval(&p, xt), yt, 1e-5 * scale);
        PP_CHECK_NEAR(pp_parabola_slope(&p, xt), st, 1e-5 * scale);
        double dx2 = ((double)xt - x0) * ((double)xt - x0);
        double a = (st * ((double)xt - x0) - ((double)yt - y0)) / dx2;
        double b = (st * ((double)x0 * x0 - (double)xt * xt) + 2.0 * xt * ((double)yt - y0)) / dx2;
        double c = ((double)xt * xt * (y0 + (double)st * x0) - (double)xt * x0 * ((double)st * x0 + 2.0 * yt) +
                    (double)yt * x0 * x0) / dx2;
        PP_CHECK_NEAR(p.a, a, 1e-5 * (1 + fabs(a)));
        PP_CHECK_NEAR(p.b, b, 1e-5 * (1 + fabs(b)));
        PP_CHECK_NEAR(p.c, c, 1e-5 * (1 + fabs(c)));
        ++checked;
    }
    PP_CHECK(checked > 1800);
    /* Large world coordinates: fitting in a frame shifted to x0 keeps the conditions. */
    pp_parabola p;
    PP_CHECK(pp_parabola_fit(1000.0f, 2.0f, 1000.5f, 2.75f, 1.0f, &p) == PP_OK);
    PP_CHECK_NEAR(pp_parabola_eval(&p, 1000.5f), 2.75, 0.05);
    float ax, ay;
    PP_CHECK(pp_parabola_apex(&p, &ax, &ay));
    PP_CHECK_NEAR(ax, 1001.0, 1e-3);
    PP_CHECK_NEAR(ay, 3.0, 1e-3);
}

static void test_fit_rejects(void) {
    pp_parabola p = {7.0f, 7.0f, 7.0f};
    PP_CHECK(pp_parabola_fit(1.0f, 0.0f, 1.0f, 1.0f, 0.5f, &p) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_parabola_fit(0.0f, NAN, 1.0f, 1.0f, 0.5f, &p) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_parabola_fit(0.0f, 0.0f, 1.0f, 1.0f, INFINITY, &p) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(p.a == 7.0f && p.b == 7.0f && p.c == 7.0f);
    pp_parabola up = {1.0f, 0.0f, 0.0f};
    float ax = 5, ay = 5;
    PP_CHECK(!pp_parabola_apex(&up, &ax, &ay));
    PP_CHECK(ax == 5 && ay == 5);
}

/* ---- the tracker on synthetic stick paths ---------------------------------------- */

typedef enum shape { BALLISTIC, RISE_TWICE, TURN, STOP, IN_PLACE } shape;

/* Samples a stick path at 60 Hz; returns the first fault, *landed, and the apex seen
 * one third into the flight. */
static pp_jump_fault run(shape sh, bool *out_landed, pp_vec3 *out_apex, pp_vec3 *out_true_apex) {
    const float dt = 1.0f / 60.0f, g = 9.81f;
    const float vx = sh == IN_PLACE ? 0.0f : 1.5f, vy0 = 3.0f;
    pp_vec3 start = pp_v3(2.0f, 0.0f, -1.0f);
    pp_jump j;
    PP_CHECK(pp_jump_begin(&j, NULL, start, pp_v3(vx, vy0, 0.0f)) == PP_OK);
    const float flight = 2.0f * vy0 / g;
    *out_true_apex = pp_v3(start.x + vx * vy0 / g, vy0 * vy0 / (2.0f * g), start.z);
    pp_jump_frame f;
    memset(&f, 0, sizeof f);
    bool apex_taken = false;
    pp_vec3 pos = start, vel = pp_v3(vx, vy0, 0.0f);
    float t = 0.0f;
    for (int i = 1; i < 400 && !f.landed && f.fault == PP_JUMP_OK; ++i) {
        t = (float)i * dt;
        pos = pp_v3(start.x + vx * t, vy0 * t - 0.5f * g * t * t, start.z);
        vel = pp_v3(vx, vy0 - g * t, 0.0f);
        if (sh == RISE_TWICE && t > 0.7f * flight) {
            /* After the apex the hand lifts again: a second rise of 0.3 m. */
            float u = t - 0.7f * flight;
            float base = vy0 * (0.7f * flight) - 0.5f * g * (0.7f * flight) * (0.7f * flight);
            pos.y = base + 1.5f * u;
            vel.y = 1.5f;
            if (u > 0.4f) break;
        }
        if (sh == TURN && t > 0.3f * flight) {
            /* Swings sideways: the horizontal velocity turns by 90 degrees. */
            vel = pp_v3(0.0f, vel.y, 1.5f);
            pos.z += 1.5f * (t - 0.3f * flight);
            pos.x = start.x + vx * 0.3f * flight;
        }
        if (sh == STOP && t > 0.5f * flight) {
            pos = pp_v3(start.x + vx * 0.5f * flight, vy0 * 0.5f * flight - 0.5f * g * 0.25f * flight * flight, start.z);
            vel = pp_v3(0.01f, 0.0f, 0.0f);
            if (t > 0.5f * flight + 1.0f) break;
        }
        if (pos.y < 0.0f) pos.y = 0.0f;
        PP_CHECK(pp_jump_update(&j, pos, vel, 0.0f, dt, &f) == PP_OK);
        if (!apex_taken && t >= flight / 3.0f) {
            *out_apex = f.apex;
            apex_taken = true;
        }
    }
    *out_landed = f.landed;
    return f.fault;
}

static void test_valid_jump(void) {
    bool landed = false;
    pp_vec3 apex = {0}, truth = {0};
    PP_CHECK(run(BALLISTIC, &landed, &apex, &truth) == PP_JUMP_OK);
    PP_CHECK(landed);
    /* The parabola through start, current point and slope of a ballistic path is the path. */
    PP_CHECK_NEAR(apex.x, truth.x, 1e-3);
    PP_CHECK_NEAR(apex.y, truth.y, 1e-3);
    PP_CHECK_NEAR(apex.z, truth.z, 1e-3);
    /* Straight up: no plane of motion, the apex is extrapolated ballistically. */
    PP_CHECK(run(IN_PLACE, &landed, &apex, &truth) == PP_JUMP_OK);
    PP_CHECK(landed);
    PP_CHECK_NEAR(apex.y, truth.y, 1e-3);
}

static void test_invalid_jumps(void) {
    bool landed;
    pp_vec3 apex, truth;
    PP_CHECK_EQ_INT(run(RISE_TWICE, &landed, &apex, &truth), PP_JUMP_ROSE_AGAIN);
    PP_CHECK_EQ_INT(run(TURN, &landed, &apex, &truth), PP_JUMP_TURNED);
    PP_CHECK_EQ_INT(run(STOP, &landed, &apex, &truth), PP_JUMP_STOPPED);
    PP_CHECK(strcmp(pp_jump_fault_name(PP_JUMP_TURNED), "turned") == 0);
}

/* A turn below the threshold and tracking noise within the hysteresis stay valid. */
static void test_tolerances(void) {
    pp_jump j;
    pp_jump_desc d = {0};
    d.max_turn_deg = 30.0f;
    PP_CHECK(pp_jump_begin(&j, &d, pp_v3(0, 0, 0), pp_v3(1.0f, 3.0f, 0.0f)) == PP_OK);
    pp_jump_frame f;
    const float dt = 1.0f / 60.0f;
    float ang = 20.0f * PP_PI / 180.0f;
    for (int i = 1; i < 36; ++i) {
        float t = (float)i * dt;
        float noise = (i % 2 ? 1.0f : -1.0f) * 0.01f;  /* +-1 cm jitter < 3 cm hysteresis */
        pp_vec3 pos = pp_v3(t, 3.0f * t - 4.905f * t * t + noise, 0.0f);
        pp_vec3 vel = pp_v3(cosf(ang), 3.0f - 9.81f * t, sinf(ang));
        PP_CHECK(pp_jump_update(&j, pos, vel, 0.0f, dt, &f) == PP_OK);
    }
    PP_CHECK_EQ_INT(f.fault, PP_JUMP_OK);
    /* Bad inputs change nothing. */
    pp_jump before = j;
    PP_CHECK(pp_jump_update(&j, pp_v3(NAN, 0, 0), pp_v3(0, 0, 0), 0.0f, dt, &f) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_jump_update(&j, pp_v3(0, 0, 0), pp_v3(0, 0, 0), 0.0f, -dt, &f) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(memcmp(&before, &j, sizeof j) == 0);
    PP_CHECK(pp_jump_begin(&j, NULL, pp_v3(0, INFINITY, 0), pp_v3(0, 1, 0)) == PP_ERR_INVALID_ARGUMENT);
}

int main(void) {
    PP_RUN(test_errata_example);
    PP_RUN(test_fit_conditions);
    PP_RUN(test_fit_rejects);
    PP_RUN(test_valid_jump);
    PP_RUN(test_invalid_jumps);
    PP_RUN(test_tolerances);
    return pp_test_finish();
}
