/* pp_view_logic.h: the viewer's logic without a window or GL: being the phone.
 *
 * Purpose
 *   Turns desktop input (mouse look, WASD/QE, left button, scroll wheel, R, H) into the
 *   phone's pose stream that drives the character (pp_phone_sample, runtime/pp_stick.h),
 *   records that stream as a trace (schemas/trace.md, the puppet-run format) and formats
 *   the HUD text. puppet-view's desktop and headless paths both go through it, and
 *   tests/tools/view/test_view_logic.c drives it with synthetic input.
 *
 * The phone
 *   The camera is the phone: position + yaw (about +Y) + pitch (about the phone's +X).
 *   orientation = Ry(yaw) * Rx(pitch); the phone looks along its local -Z, so yaw = pi,
 *   pitch = 0 looks along world +Z (the trace format's (0, 1, 0, 0)). Pitch is clamped to
 *   +-85 degrees. WASD moves in the horizontal plane relative to the heading, Q/E down/up
 *   (never below PP_VIEW_MIN_HEIGHT), at move_speed m/s.
 *   The left button is the touch. The scroll wheel changes the stick length while the
 *   touch is held: the phone sample sent to the character (and recorded) is the camera
 *   pose pushed along the view direction by `extension` (clamped so that the stick never
 *   gets shorter than 0.1 m in front of the camera); it springs back to 0 on release. The
 *   picture is still rendered from the camera itself.
 *
 * Recording
 *   R toggles recording. While recording every step appends one trace line of the
 *   phone sample. When R stops it, logic->recording turns false with the text still
 *   buffered: the host calls pp_view_logic_record_stop for it and writes it atomically
 *   (pp_view_trace_write). Times are relative to the step R started on.
 *
 * Ownership: pp_view_logic is a caller-owned struct; the record buffer is allocated with
 *   the libc allocator as it grows and freed by pp_view_logic_free. No global state.
 */
#ifndef PP_VIEW_LOGIC_H
#define PP_VIEW_LOGIC_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_stick.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_VIEW_MIN_HEIGHT 0.05f
#define PP_VIEW_MAX_PITCH 1.4835298f /* 85 degrees */

enum {
    PP_VIEW_KEY_W = 1u << 0,
    PP_VIEW_KEY_A = 1u << 1,
    PP_VIEW_KEY_S = 1u << 2,
    PP_VIEW_KEY_D = 1u << 3,
    PP_VIEW_KEY_Q = 1u << 4,   /* down */
    PP_VIEW_KEY_E = 1u << 5,   /* up */
    PP_VIEW_KEY_SHIFT = 1u << 6 /* faster (x3) */
};

/* One frame of input, as the window system reported it. */
typedef struct pp_view_input {
    uint32_t keys_down;        /* PP_VIEW_KEY_* held this frame */
    float mouse_dx, mouse_dy;  /* pixels moved since the last frame (mouse look) */
    bool left_button;          /* touch */
    float scroll;              /* wheel steps since the last frame (+ = longer stick) */
    bool toggle_record;        /* R pressed this frame */
    bool toggle_help;          /* H pressed this frame */
} pp_view_input;

typedef struct pp_view_logic_desc {
    pp_vec3 position;          /* initial phone position; all zero = (0, 1.2, -1) */
    float yaw, pitch;          /* initial heading (with position zero: pi, 0) */
    float move_speed;          /* m/s; <= 0: 1.5 */
    float look_speed;          /* rad per pixel; <= 0: 0.004 */
    float scroll_step;         /* m per wheel step; <= 0: 0.1 */
} pp_view_logic_desc;

typedef struct pp_view_logic {
    pp_view_logic_desc desc;   /* resolved */
    pp_vec3 position;
    float yaw, pitch;
    float extension;           /* stick length change while touching (m) */
    bool touch, show_help;
    double time;               /* s since start */
    bool recording;
    double record_t0;
    char *record;              /* trace text while recording (NUL-terminated) */
    size_t record_len, record_cap;
    uint32_t record_samples;
    bool record_oom;
} pp_view_logic;

/* PP_ERR_INVALID_ARGUMENT for non-finite desc values (the logic is then zeroed). */
pp_result pp_view_logic_init(pp_view_logic *logic, const pp_view_logic_desc *desc_or_null);
void pp_view_logic_free(pp_view_logic *logic);

/* The camera (view) orientation and direction. */
pp_quat pp_view_logic_orientation(const pp_view_logic *logic);
pp_vec3 pp_view_logic_forward(const pp_view_logic *logic);

/* Advances by dt (> 0, finite; else PP_ERR_INVALID_ARGUMENT and nothing changes): look,
 * move, touch, scroll, toggles; writes the phone sample for this step (time = logic time
 * after the step) and, while recording, appends it to the trace text.
 * PP_ERR_OUT_OF_MEMORY when the record buffer cannot grow (the sample is still valid;
 * recording stops). */
pp_result pp_view_logic_step(pp_view_logic *logic, const pp_view_input *input, float dt,
                             pp_phone_sample *out_sample);

/* Sets the camera from a phone sample (trace replay: the camera is the recorded phone).
 * yaw and pitch are recovered from the sample's view direction. */
void pp_view_logic_set_phone(pp_view_logic *logic, const pp_phone_sample *sample);

/* Recording: start (clears the buffer) / stop. Stop hands over the text (malloc'd,
 * NUL-terminated, free with free(); NULL with nothing recorded) and its sample count. */
void pp_view_logic_record_start(pp_view_logic *logic);
char *pp_view_logic_record_stop(pp_view_logic *logic, uint32_t *out_sample_count);

/* One trace line for a sample: "time px py pz qx qy qz qw touch\n" (schemas/trace.md),
 * fixed precision (time 5 decimals, position 5, quaternion 6). Returns the length, or
 * 0 when cap is too small (nothing useful written). */
size_t pp_view_trace_line(char *buf, size_t cap, double time, const pp_phone_sample *s);
/* The header lines of a trace file ("puppet-trace 1" + a comment). */
const char *pp_view_trace_header(void);
/* Writes header + body to path atomically (temporary file next to it, then rename).
 * PP_ERR_IO with the path and the reason; on failure no file is left behind. */
pp_result pp_view_trace_write(const char *path, const char *body, pp_diag *diag);

/* Short help text shown with H (and printed by --help). */
const char *pp_view_help_text(void);

/* Values the HUD shows; the host fills what it knows (state NULL = no character). */
typedef struct pp_view_hud {
    const char *state_or_null;
    float time_in_state;
    uint32_t p_dim;
    float p[3];
    float u[2], u_projected[2];
    bool inside;
    float speed_factor;
    float foot_skate_cm_s;     /* mean over the last second; < 0 unknown */
    float frame_ms;            /* last frame time; < 0: not shown (headless files) */
    float update_ms;           /* of which runtime update */
    bool held, pointing, recording;
    const char *message_or_null; /* e.g. a state machine reload error */
    const char *clip_or_null;  /* clip playback mode */
} pp_view_hud;

/* Formats the HUD as lines of text into buf (always NUL-terminated). Returns the number
 * of characters written (excluding the NUL). */
size_t pp_view_hud_format(const pp_view_hud *hud, char *buf, size_t cap);

/* Rolling foot-skate meter: mean horizontal speed of contact feet over the last window
 * seconds (the HUD's "foot skate of the last second"). Fixed capacity, no allocation. */
#define PP_VIEW_SKATE_CAP 512
typedef struct pp_view_skate {
    float window;
    double now;                /* s, summed dt */
    float speed[PP_VIEW_SKATE_CAP];
    double time[PP_VIEW_SKATE_CAP];
    uint32_t head, count;
    bool has_prev;
    pp_vec3 prev[4];
    bool prev_contact[4];
} pp_view_skate;
void pp_view_skate_init(pp_view_skate *m, float window_seconds);
/* feet: world positions and contact flags of foot_count (<= 4) feet this frame. */
void pp_view_skate_add(pp_view_skate *m, const pp_vec3 *feet, const bool *contact, uint32_t foot_count,
                       float dt);
/* Mean cm/s over the window, -1 when no sample. */
float pp_view_skate_mean_cm_s(const pp_view_skate *m);

#ifdef __cplusplus
}
#endif
#endif
