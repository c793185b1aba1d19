/* test_view_logic.c: puppet-view's logic without a window: input -> phone pose -> trace. */
#define _POSIX_C_SOURCE 200809L
#include "pp_test.h"
#include "pp_view_logic.h"
#if defined(PP_VIEW_HAVE_CHARACTER)
#include "pp_trace.h"
#endif

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const float DT = 1.0f / 60.0f;

static pp_phone_sample step(pp_view_logic *l, const pp_view_input *in, int n) {
    pp_phone_sample s;
    memset(&s, 0, sizeof s);
    for (int i = 0; i < n; ++i) PP_CHECK(pp_view_logic_step(l, in, DT, &s) == PP_OK);
    return s;
}

static void test_defaults_look_along_plus_z(void) {
    pp_view_logic l;
    PP_CHECK(pp_view_logic_init(&l, NULL) == PP_OK);
    pp_vec3 f = pp_view_logic_forward(&l);
    PP_CHECK_NEAR(f.x, 0.0, 1e-5);
    PP_CHECK_NEAR(f.y, 0.0, 1e-5);
    PP_CHECK_NEAR(f.z, 1.0, 1e-5);
    /* The same orientation as the trace format's (0, 1, 0, 0), up to sign. */
    pp_quat q = pp_view_logic_orientation(&l);
    PP_CHECK_NEAR(fabs(q.y), 1.0, 1e-5);
    PP_CHECK_NEAR(l.position.y, 1.2, 1e-6);
    PP_CHECK_NEAR(l.position.z, -1.0, 1e-6);
    pp_view_logic_desc bad = {0};
    bad.yaw = NAN;
    PP_CHECK(pp_view_logic_init(&l, &bad) == PP_ERR_INVALID_ARGUMENT);
}

static void test_wasd_moves_in_heading_frame(void) {
    pp_view_logic l;
    pp_view_logic_init(&l, NULL);
    pp_view_input in = {0};
    in.keys_down = PP_VIEW_KEY_W;
    pp_phone_sample s = step(&l, &in, 60); /* 1 s at 1.5 m/s along +Z */
    PP_CHECK_NEAR(s.position.z, -1.0 + 1.5, 1e-3);
    PP_CHECK_NEAR(s.position.x, 0.0, 1e-4);
    PP_CHECK_NEAR(s.time, 1.0, 1e-4);
    /* Looking along +Z, right (D) is world -X. */
    in.keys_down = PP_VIEW_KEY_D;
    s = step(&l, &in, 30);
    PP_CHECK_NEAR(s.position.x, -0.75, 1e-3);
    /* Diagonals are not faster. */
    pp_vec3 p0 = l.position;
    in.keys_down = PP_VIEW_KEY_W | PP_VIEW_KEY_D;
    s = step(&l, &in, 60);
    PP_CHECK_NEAR(pp_v3_len(pp_v3_sub(s.position, p0)), 1.5, 1e-3);
    /* Q goes down but never below the floor margin. */
    in.keys_down = PP_VIEW_KEY_Q;
    s = step(&l, &in, 600);
    PP_CHECK_NEAR(s.position.y, PP_VIEW_MIN_HEIGHT, 1e-6);
    in.keys_down = PP_VIEW_KEY_E | PP_VIEW_KEY_SHIFT;
    s = step(&l, &in, 60);
    PP_CHECK_NEAR(s.position.y, PP_VIEW_MIN_HEIGHT + 4.5, 1e-3);
}

static void test_mouse_look(void) {
    pp_view_logic l;
    pp_view_logic_init(&l, NULL);
    pp_view_input in = {0};
    in.mouse_dx = 100.0f; /* right: 0.4 rad clockwise seen from above */
    step(&l, &in, 1);
    pp_vec3 f = pp_view_logic_forward(&l);
    PP_CHECK(f.x < -0.3f);
    PP_CHECK_NEAR(atan2(-f.x, f.z), 0.4, 1e-4);
    in.mouse_dx = 0.0f;
    in.mouse_dy = -100.0f; /* mouse up looks up */
    step(&l, &in, 1);
    PP_CHECK(pp_view_logic_forward(&l).y > 0.3f);
    in.mouse_dy = 1e5f;    /* pitch clamps */
    step(&l, &in, 1);
    PP_CHECK_NEAR(l.pitch, -PP_VIEW_MAX_PITCH, 1e-6);
    in.mouse_dy = NAN;
    pp_phone_sample s;
    float pitch = l.pitch;
    PP_CHECK(pp_view_logic_step(&l, &in, DT, &s) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(l.pitch == pitch);
    in.mouse_dy = 0;
    PP_CHECK(pp_view_logic_step(&l, &in, 0.0f, &s) == PP_ERR_INVALID_ARGUMENT);
}

static void test_touch_and_scroll(void) {
    pp_view_logic l;
    pp_view_logic_init(&l, NULL);
    pp_view_input in = {0};
    pp_phone_sample s = step(&l, &in, 1);
    PP_CHECK(!s.touch);
    in.left_button = true;
    in.scroll = 3.0f; /* 3 steps of 0.1 m: the phone sample moves 0.3 m along the view */
    s = step(&l, &in, 1);
    PP_CHECK(s.touch);
    PP_CHECK_NEAR(s.position.z - l.position.z, 0.3, 1e-5);
    in.scroll = 0.0f;
    s = step(&l, &in, 1);
    PP_CHECK_NEAR(s.position.z - l.position.z, 0.3, 1e-5);
    /* Scroll without touch does nothing, and the extension springs back on release. */
    in.left_button = false;
    in.scroll = 5.0f;
    s = step(&l, &in, 1);
    PP_CHECK(!s.touch);
    PP_CHECK_NEAR(s.position.z - l.position.z, 0.0, 1e-6);
    /* The camera itself never moved. */
    PP_CHECK_NEAR(l.position.z, -1.0, 1e-6);
}

static void test_help_toggle(void) {
    pp_view_logic l;
    pp_view_logic_init(&l, NULL);
    pp_view_input in = {0};
    in.toggle_help = true;
    step(&l, &in, 1);
    PP_CHECK(l.show_help);
    step(&l, &in, 1);
    PP_CHECK(!l.show_help);
    PP_CHECK(strstr(pp_view_help_text(), "RECORD") != NULL);
}

static void test_set_phone_round_trip(void) {
    pp_view_logic a, b;
    pp_view_logic_init(&a, NULL);
    pp_view_logic_init(&b, NULL);
    pp_view_input in = {0};
    in.mouse_dx = 230.0f;
    in.mouse_dy = 70.0f;
    in.keys_down = PP_VIEW_KEY_W | PP_VIEW_KEY_E;
    pp_phone_sample s = step(&a, &in, 7);
    pp_view_logic_set_phone(&b, &s);
    pp_quat qa = pp_view_logic_orientation(&a), qb = pp_view_logic_orientation(&b);
    PP_CHECK_NEAR(fabs(pp_quat_dot(qa, qb)), 1.0, 1e-5);
    PP_CHECK_NEAR(b.position.x, s.position.x, 1e-6);
    PP_CHECK_NEAR(b.time, s.time, 1e-9);
}

static void test_record_trace(void) {
    pp_view_logic l;
    pp_view_logic_init(&l, NULL);
    pp_view_input in = {0};
    step(&l, &in, 10); /* not recorded */
    in.toggle_record = true;
    pp_phone_sample first = step(&l, &in, 1);
    PP_CHECK(l.recording);
    in.toggle_record = false;
    in.keys_down = PP_VIEW_KEY_W;
    in.mouse_dx = 3.0f;
    pp_phone_sample samples[40];
    samples[0] = first;
    for (int i = 1; i < 20; ++i) samples[i] = step(&l, &in, 1);
    in.left_button = true;
    for (int i = 20; i < 40; ++i) samples[i] = step(&l, &in, 1);
    in.toggle_record = true;
    step(&l, &in, 1); /* stops: this step is not recorded */
    PP_CHECK(!l.recording);
    uint32_t n = 0;
    char *text = pp_view_logic_record_stop(&l, &n);
    PP_CHECK(text != NULL);
    PP_CHECK_EQ_INT(n, 40);
    if (!text) return;
    /* One line per sample, time relative to the start step. */
    uint32_t lines = 0;
    for (const char *p = text; *p; ++p) lines += *p == '\n';
    PP_CHECK_EQ_INT(lines, 40);
    char expect[256];
    pp_view_trace_line(expect, sizeof expect, 0.0, &samples[0]);
    PP_CHECK(strncmp(text, expect, strlen(expect)) == 0);

    char path[512];
    snprintf(path, sizeof path, "%s/logic_rec_%ld.trace", PP_VIEW_TMP, (long)getpid());
    pp_diag d = {0};
    PP_CHECK(pp_view_trace_write(path, text, &d) == PP_OK);
#if defined(PP_VIEW_HAVE_CHARACTER)
    /* The runtime's own trace reader accepts it and gets the same samples back. */
    pp_trace tr;
    PP_CHECK_MSG(pp_trace_load_file(path, NULL, &tr, &d) == PP_OK, "%s", d.message);
    PP_CHECK_EQ_INT(tr.sample_count, 40);
    if (tr.sample_count == 40) {
        for (int i = 0; i < 40; ++i) {
            PP_CHECK_NEAR(tr.samples[i].time, samples[i].time - samples[0].time, 2e-5);
            PP_CHECK_NEAR(tr.samples[i].position.z, samples[i].position.z, 2e-5);
            PP_CHECK_NEAR(fabs(pp_quat_dot(tr.samples[i].orientation, samples[i].orientation)), 1.0, 1e-5);
            PP_CHECK(tr.samples[i].touch == samples[i].touch);
        }
        PP_CHECK(!tr.samples[19].touch && tr.samples[20].touch);
    }
    pp_trace_free(&tr);
#endif
    remove(path);
    free(text);
    /* Nothing recorded -> NULL; an unwritable path -> PP_ERR_IO and no file. */
    pp_view_logic_record_start(&l);
    PP_CHECK(pp_view_logic_record_stop(&l, &n) == NULL);
    PP_CHECK_EQ_INT(n, 0);
    const char *bad = PP_VIEW_TMP "/no/such/dir/x.trace";
    PP_CHECK(pp_view_trace_write(bad, "0 0 0 0 0 0 0 1 0\n", &d) == PP_ERR_IO);
    PP_CHECK(strstr(d.message, "x.trace") != NULL);
    PP_CHECK(access(bad, F_OK) != 0);
    pp_view_logic_free(&l);
}

static void test_hud_text(void) {
    pp_view_hud h;
    memset(&h, 0, sizeof h);
    h.state_or_null = "locomotion";
    h.time_in_state = 1.25f;
    h.p_dim = 2;
    h.p[0] = 0.5f;
    h.p[1] = 1.0f;
    h.u[0] = 4.0f;
    h.u_projected[0] = 3.5f;
    h.inside = false;
    h.speed_factor = 1.143f;
    h.foot_skate_cm_s = 2.5f;
    h.frame_ms = 16.7f;
    char buf[512];
    size_t n = pp_view_hud_format(&h, buf, sizeof buf);
    PP_CHECK(n == strlen(buf));
    PP_CHECK(strstr(buf, "state locomotion  1.25 s") != NULL);
    PP_CHECK(strstr(buf, "OUTSIDE") != NULL);
    PP_CHECK(strstr(buf, "speed factor 1.14") != NULL);
    PP_CHECK(strstr(buf, "foot skate 2.5 cm/s") != NULL);
    h.inside = true;
    pp_view_hud_format(&h, buf, sizeof buf);
    PP_CHECK(strstr(buf, "OUTSIDE") == NULL);
    /* A tiny buffer is cut, never overrun. */
    char small[8];
    n = pp_view_hud_format(&h, small, sizeof small);
    PP_CHECK(n <= 7 && small[7 < n ? 7 : n] == '\0');
}

static void test_skate_meter(void) {
    pp_view_skate m;
    pp_view_skate_init(&m, 1.0f);
    PP_CHECK(pp_view_skate_mean_cm_s(&m) < 0.0f);
    pp_vec3 feet[2] = {{0, 0, 0}, {1, 0, 0}};
    bool contact[2] = {true, false};
    for (int i = 0; i < 120; ++i) {
        feet[0].z += 0.5f * DT;  /* a contact foot sliding at 0.5 m/s */
        feet[1].z += 3.0f * DT;  /* a swinging foot: not counted */
        pp_view_skate_add(&m, feet, contact, 2, DT);
    }
    PP_CHECK_NEAR(pp_view_skate_mean_cm_s(&m), 50.0, 0.05);
    /* Planted for 2 s: the old sliding samples leave the 1 s window. */
    for (int i = 0; i < 120; ++i) pp_view_skate_add(&m, feet, contact, 2, DT);
    PP_CHECK_NEAR(pp_view_skate_mean_cm_s(&m), 0.0, 1e-4);
    /* Lifted for longer than the window: no sample. */
    contact[0] = false;
    for (int i = 0; i < 70; ++i) pp_view_skate_add(&m, feet, contact, 2, DT);
    PP_CHECK(pp_view_skate_mean_cm_s(&m) < 0.0f);
}

int main(void) {
    PP_RUN(test_defaults_look_along_plus_z);
    PP_RUN(test_wasd_moves_in_heading_frame);
    PP_RUN(test_mouse_look);
    PP_RUN(test_touch_and_scroll);
    PP_RUN(test_help_toggle);
    PP_RUN(test_set_phone_round_trip);
    PP_RUN(test_record_trace);
    PP_RUN(test_hud_text);
    PP_RUN(test_skate_meter);
    return pp_test_finish();
}
