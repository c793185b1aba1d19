/* test_input.c: blend-space axis inputs (pp_input), the META reader (pp_meta) and the
 * stance-foot rule (pp_stance): names, the character-frame components and their signs,
 * the heading rate, the phone tilt, the directional speed factor, META lines written and
 * read back (and refused when wrong), today's rule for old packs, the median. */
#include "pp_input.h"
#include "pp_meta.h"
#include "pp_stance.h"
#include "pp_test.h"

#include <math.h>
#include <string.h>

static void test_names(void) {
    for (int i = 1; i < PP_INPUT_COUNT_; ++i) PP_CHECK(pp_input_from_name(pp_input_name((pp_input)i)) == (pp_input)i);
    PP_CHECK(pp_input_from_name("stick_sped") == PP_INPUT_NONE);
    PP_CHECK(pp_input_from_name(NULL) == PP_INPUT_NONE);
    PP_CHECK(strcmp(pp_input_names()[0], "stick_speed") == 0);
    PP_CHECK(pp_input_measurable(PP_INPUT_STICK_LATERAL) && !pp_input_measurable(PP_INPUT_STICK_HEIGHT) &&
             !pp_input_measurable(PP_INPUT_STICK_HEADING_RATE));
}

static void test_frame(void) {
    pp_input_state st = {0};
    pp_input_frame in;
    /* facing +Z, the stick moves +X (the character's left): lateral (to the right) < 0 */
    pp_input_source src = {true, {1.0f, 0.0f, 0.0f}, 0.0f, 0.9f, 1.2f, {0.0f, 0.5f, 0.8660254f}};
    pp_input_frame_compute(&src, &st, 1.0f / 60.0f, &in);
    PP_CHECK_NEAR(in.value[PP_INPUT_STICK_SPEED], 1.0, 1e-6);
    PP_CHECK_NEAR(in.value[PP_INPUT_STICK_FORWARD], 0.0, 1e-6);
    PP_CHECK_NEAR(in.value[PP_INPUT_STICK_LATERAL], -1.0, 1e-6);
    PP_CHECK_NEAR(in.value[PP_INPUT_STICK_HEIGHT], 0.9, 1e-6);
    PP_CHECK_NEAR(in.value[PP_INPUT_PHONE_TILT], 0.5235988, 1e-5);   /* 30 degrees up */
    PP_CHECK_NEAR(in.value[PP_INPUT_STICK_HEADING_RATE], 0.0, 1e-6); /* first sample: no rate */
    /* facing +X (yaw 90 deg), the stick moves backwards (-X) */
    src.yaw = 1.5707964f;
    src.velocity = pp_v3(-0.5f, 0.0f, 0.0f);
    pp_input_frame_compute(&src, &st, 1.0f / 60.0f, &in);
    PP_CHECK_NEAR(in.value[PP_INPUT_STICK_FORWARD], -0.5, 1e-6);
    PP_CHECK_NEAR(in.value[PP_INPUT_STICK_LATERAL], 0.0, 1e-6);
    /* the direction of travel turning left (counter-clockwise from above: +Z towards +X) at 1 rad/s */
    pp_input_state hs = {0};
    for (int i = 0; i < 3; ++i) {
        const float h = (float)i / 60.0f;
        src.velocity = pp_v3(sinf(h), 0.0f, cosf(h));
        pp_input_frame_compute(&src, &hs, 1.0f / 60.0f, &in);
    }
    PP_CHECK_NEAR(in.value[PP_INPUT_STICK_HEADING_RATE], 1.0, 1e-3);
    /* across +-pi: wrapped, not a 2 pi jump */
    pp_input_state ws = {0};
    src.velocity = pp_v3(sinf(3.13f), 0.0f, cosf(3.13f));
    pp_input_frame_compute(&src, &ws, 0.01f, &in);
    src.velocity = pp_v3(sinf(3.15f), 0.0f, cosf(3.15f));
    pp_input_frame_compute(&src, &ws, 0.01f, &in);
    PP_CHECK_NEAR(in.value[PP_INPUT_STICK_HEADING_RATE], 2.0, 1e-2);
    /* not held: the stick at rest, the standing height */
    src.held = false;
    pp_input_frame_compute(&src, &ws, 0.01f, &in);
    PP_CHECK(in.value[PP_INPUT_STICK_SPEED] == 0.0f && in.value[PP_INPUT_STICK_HEIGHT] == 1.2f &&
             in.value[PP_INPUT_STICK_HEADING_RATE] == 0.0f);
    /* axes take their inputs; none is 0 */
    const uint8_t axes[3] = {PP_INPUT_STICK_HEIGHT, PP_INPUT_NONE, PP_INPUT_STICK_SPEED};
    float u[3] = {9, 9, 9};
    src.held = true;
    src.velocity = pp_v3(0.0f, 0.0f, 2.0f);
    pp_input_frame_compute(&src, &ws, 0.01f, &in);
    pp_input_axes_u(axes, 3, &in, u);
    PP_CHECK(u[0] == 0.9f && u[1] == 0.0f && u[2] == 2.0f);
}

static void test_speed_factor(void) {
    const uint8_t dir[2] = {PP_INPUT_STICK_FORWARD, PP_INPUT_STICK_LATERAL};
    const uint8_t spd[2] = {PP_INPUT_STICK_SPEED, PP_INPUT_STICK_HEIGHT};
    const float u[2] = {3.0f, 4.0f}, up[2] = {1.5f, 2.0f};
    PP_CHECK_NEAR(pp_input_speed_factor(dir, 2, u, up, 7.0f), 2.0, 1e-6);     /* |v| / |v'| */
    PP_CHECK_NEAR(pp_input_speed_factor(spd, 2, u, up, 1.25f), 1.25, 1e-6);   /* the border's */
    const float zero[2] = {0.0f, 0.0f};
    PP_CHECK(pp_input_speed_factor(dir, 2, u, zero, 3.0f) == 1.0f);           /* a standing blend */
    const float far[2] = {300.0f, 400.0f};
    PP_CHECK(pp_input_speed_factor(dir, 2, far, up, 1.0f) == 16.0f);          /* capped */
    PP_CHECK(pp_input_speed_factor(dir, 2, up, u, 1.0f) == 1.0f);             /* never slower */
}

static void test_meta(void) {
    char text[256];
    const uint8_t in[2] = {PP_INPUT_STICK_FORWARD, PP_INPUT_STICK_LATERAL};
    size_t n = pp_input_meta_line(3, in, 2, text, sizeof text);
    PP_CHECK(n > 0 && strcmp(text, "inputs.3: stick_forward, stick_lateral\n") == 0);
    PP_CHECK(pp_input_meta_line(3, in, 2, text, 12) == 0);   /* does not fit */
    const char meta[] = "tool: puppet-bake\nfeet: foot_l, foot_r\ninputs.0: stick_speed, stick_height\n"
                        "inputs.1: stick_forward,stick_lateral\ninputs.2: stick_speed, warp_drive\ninputs.3: stick_speed";
    uint8_t out[3] = {0};
    pp_diag d = {0};
    PP_CHECK(pp_input_from_meta(meta, sizeof meta - 1, 0, 2, out, &d) == PP_OK);
    PP_CHECK(out[0] == PP_INPUT_STICK_SPEED && out[1] == PP_INPUT_STICK_HEIGHT);
    PP_CHECK(pp_input_from_meta(meta, sizeof meta - 1, 1, 2, out, &d) == PP_OK);
    PP_CHECK(out[0] == PP_INPUT_STICK_FORWARD && out[1] == PP_INPUT_STICK_LATERAL);
    PP_CHECK(pp_input_from_meta(meta, sizeof meta - 1, 2, 2, out, &d) == PP_ERR_CORRUPT);
    PP_CHECK(strstr(d.message, "unknown input 'warp_drive'") != NULL);
    PP_CHECK(pp_input_from_meta(meta, sizeof meta - 1, 0, 3, out, &d) == PP_ERR_CORRUPT);   /* 2 for 3 axes */
    PP_CHECK(pp_input_from_meta(meta, sizeof meta - 1, 3, 1, out, &d) == PP_OK);             /* no final newline */
    PP_CHECK(pp_input_from_meta(meta, sizeof meta - 1, 4, 1, out, &d) == PP_ERR_NOT_FOUND);  /* an old pack */
    /* the reader: bounded by size, values cut and said so */
    char v[8];
    PP_CHECK(pp_meta_value(meta, sizeof meta - 1, "feet", v, sizeof v) == 2 && strcmp(v, "foot_l,") == 0);
    PP_CHECK(pp_meta_value(meta, 10, "feet", v, sizeof v) == 0 && v[0] == '\0');
    PP_CHECK(pp_meta_value(meta, sizeof meta - 1, "tool", v, sizeof v) == 2);
    PP_CHECK(pp_meta_value(meta, sizeof meta - 1, "too", v, sizeof v) == 0);
    /* today's rule */
    const uint32_t kinds[3] = {1, 0, 1};
    pp_input_legacy(kinds, 3, out);
    PP_CHECK(out[0] == PP_INPUT_STICK_HEIGHT && out[1] == PP_INPUT_STICK_SPEED && out[2] == PP_INPUT_NONE);
}

static void test_stance(void) {
    pp_vec3 feet[3] = {{0, 0.05f, 0}, {0, 0.02f, 0}, {0, 0.01f, 0}};
    const uint8_t labels[3] = {PP_STANCE_CONTACT_YES, PP_STANCE_CONTACT_YES, PP_STANCE_CONTACT_NO};
    PP_CHECK_EQ_INT(pp_stance_foot(feet, labels, 3), 1);           /* the lowest in contact */
    const uint8_t none[3] = {PP_STANCE_CONTACT_NO, PP_STANCE_CONTACT_NO, PP_STANCE_CONTACT_NO};
    PP_CHECK_EQ_INT(pp_stance_foot(feet, none, 3), -1);
    const uint8_t unknown[3] = {PP_STANCE_CONTACT_UNKNOWN, PP_STANCE_CONTACT_UNKNOWN, PP_STANCE_CONTACT_UNKNOWN};
    PP_CHECK_EQ_INT(pp_stance_foot(feet, unknown, 3), 2);          /* no labels: the lowest */
    /* a planted foot sliding back 2 cm in 1/50 s: the ground moves forward at 1 m/s */
    pp_ground_velocity g = pp_stance_ground_velocity(pp_v3(0.1f, 0, 0.3f), pp_v3(0.1f, 0.5f, 0.28f), 0.02);
    PP_CHECK_NEAR(g.x, 0.0, 1e-6);
    PP_CHECK_NEAR(g.z, 1.0, 1e-5);
    PP_CHECK_NEAR(pp_stance_speed(g), 1.0, 1e-5);
    PP_CHECK_NEAR(pp_stance_speed_along(g, pp_v3(0, 0, 2)), 1.0, 1e-5);
    PP_CHECK_NEAR(pp_stance_speed_along(g, pp_v3(0, 0, -1)), -1.0, 1e-5);   /* asked to go back: -1 */
    PP_CHECK_NEAR(pp_stance_speed_along(g, pp_v3(0, 0, 0)), 1.0, 1e-5);     /* no request: along +Z */
}

static void test_median(void) {
    float a[5] = {5, 1, 4, 2, 3}, b[4] = {4, 1, 3, 2};
    PP_CHECK(pp_median(a, 5) == 3.0f && pp_median(b, 4) == 2.5f && pp_median(a, 0) == 0.0f);
}

int main(void) {
    PP_RUN(test_names);
    PP_RUN(test_frame);
    PP_RUN(test_speed_factor);
    PP_RUN(test_meta);
    PP_RUN(test_stance);
    PP_RUN(test_median);
    return pp_test_finish();
}
