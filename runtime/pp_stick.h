/* pp_stick.h: the MotionStick (paper 3.1): a phone pose stream turned into a held
 * target for the character.
 *
 * Model
 *   Each sample is the phone's pose (position, orientation: world from phone) and the
 *   touch state. The pointing ray leaves the phone along desc.forward (phone frame,
 *   default (0, 0, -1): the camera's view direction through the screen centre).
 *   - Touch down while the ray hits the character's bounds (an AABB, within
 *     max_grab_distance) grabs the character: the anchor (the character point the host
 *     drives, e.g. its root) and the hit point (where a ragdoll hangs) are frozen in the
 *     phone's frame, and so is the character's orientation relative to the phone. The
 *     stick length is the distance to the hit point. Touch down elsewhere grabs nothing
 *     until the finger lifts and presses again.
 *   - While held, the target is the frozen attachment carried by the current phone pose.
 *     The segment from the phone to the target is ray cast against the floor plane
 *     (y = floor_y) and the scene boxes: on a hit, the stick is shortened so that the
 *     target stops `clearance` before the surface (never shorter than min_length), and
 *     out.shortened is set. A box that contains the phone is ignored (the phone is
 *     already inside it). Finally target.y is clamped to floor_y.
 *   - Touch up releases.
 *
 * Filter (desc.filter; all zero = the defaults below)
 *   A One Euro filter (Casiez et al., CHI 2012) on the phone pose before anything else:
 *   a first-order low-pass whose cutoff rises with speed, so a still phone is steady and
 *   a fast flick is not delayed. Position: cutoff = min_cutoff + beta * |v| (one speed
 *   for the 3 axes), orientation likewise with angular speed. Lag of a first-order
 *   low-pass on a ramp is tau = 1 / (2 pi cutoff). Measured with the defaults (1.5 Hz,
 *   beta 6 Hz per m/s) on 60 Hz samples (tests/runtime/test_stick.c prints it): lag
 *   43 ms at 0.1 m/s (4 mm, where it only hides jitter), 13 ms at 1 m/s, 10 ms at a
 *   1.5 m/s flick; a still phone's rms jitter is cut to 28%. A gap of more than
 *   0.25 s between samples restarts the filter at the new sample.
 *
 * Bad samples (result PP_ERR_CORRUPT, diag names the problem; the stick state is
 *   unchanged and out receives the previous output with out->rejected set):
 *   non-finite time, position or orientation; time not strictly increasing;
 *   orientation norm outside [0.9, 1.1]. Norms inside that band are renormalised
 *   (tracking drift). Bad desc or character data are caller bugs:
 *   PP_ERR_INVALID_ARGUMENT, nothing changes.
 *
 * Ownership and threading: pp_stick is a caller-owned struct (one per phone); it
 *   borrows desc.boxes, which must outlive it. No allocation, no global state.
 *
 * Usage
 *   pp_stick stick; pp_stick_desc d = {0}; d.boxes = boxes; d.box_count = 2;
 *   pp_stick_init(&stick, &d);
 *   per sample: pp_stick_character ch = {bounds, root_position, root_rotation};
 *               pp_stick_output o; pp_stick_update(&stick, &sample, &ch, &o, &diag);
 *               if (o.held) drive_character(o.target, o.target_orientation, o.velocity);
 */
#ifndef PP_STICK_H
#define PP_STICK_H

#include "pp_base.h"
#include "pp_math.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_aabb { pp_vec3 min, max; } pp_aabb;

typedef struct pp_phone_sample {
    double time;               /* s, strictly increasing */
    pp_vec3 position;          /* world, m */
    pp_quat orientation;       /* world from phone, unit (see renormalisation above) */
    bool touch;
} pp_phone_sample;

typedef struct pp_stick_filter {
    float min_cutoff_hz;       /* 1.5 */
    float beta;                /* 6 (Hz per m/s) */
    float rot_min_cutoff_hz;   /* 1.5 */
    float rot_beta;            /* 3 (Hz per rad/s) */
    float d_cutoff_hz;         /* 1.0: low-pass on the speeds that set the cutoffs */
    bool disabled;             /* true: raw samples */
} pp_stick_filter;

typedef struct pp_stick_desc {
    pp_vec3 forward;           /* phone-frame pointing direction; zero = (0, 0, -1) */
    float floor_y;             /* floor plane height (0 is the usual floor) */
    const pp_aabb *boxes;      /* scene obstacles, borrowed; may be NULL when box_count is 0 */
    uint32_t box_count;
    float clearance;           /* m between a shortened target and the surface; 0 = touch */
    float min_length;          /* <= 0: 0.05 m */
    float max_grab_distance;   /* <= 0: 20 m */
    pp_stick_filter filter;    /* min_cutoff_hz <= 0: all five values take the defaults */
} pp_stick_desc;

/* The character as the stick sees it this sample (world space). */
typedef struct pp_stick_character {
    pp_aabb bounds;            /* what the pointing ray must hit to grab */
    pp_vec3 anchor;            /* the point the target drives (e.g. the root) */
    pp_quat orientation;       /* the character's rotation */
} pp_stick_character;

typedef struct pp_stick_output {
    bool held;
    bool grabbed, released;    /* edges, this sample only */
    bool pointing;             /* the ray hits the character (the Fig. 6 outline) */
    bool shortened;            /* the target was pulled back from the floor or a box */
    bool rejected;             /* this sample was rejected; the rest is the previous output */
    pp_vec3 phone_position;    /* filtered */
    pp_quat phone_orientation; /* filtered */
    pp_vec3 ray_direction;     /* world */
    pp_vec3 target;            /* where the anchor should be (the anchor itself when not held) */
    pp_quat target_orientation;
    pp_vec3 grab_point;        /* the held point on the character (world) */
    float length;              /* current stick length (phone to grab point) */
    float nominal_length;      /* length at grab time */
    pp_vec3 velocity;          /* of the target, m/s; zero when not held and on the grab sample */
    float ground_speed;        /* |velocity| in the horizontal plane (context stick_speed) */
    float height;              /* target.y - floor_y (context stick_height) */
} pp_stick_output;

typedef struct pp_stick {
    pp_stick_desc desc;        /* resolved */
    bool has_sample, touch_prev, held, touch_ignored;
    double last_time;
    pp_vec3 pos_f, vel_f;      /* filtered position and speed estimate */
    pp_quat rot_f;
    float ang_vel_f;
    pp_vec3 local_anchor, local_grab;   /* in the phone frame at grab */
    pp_quat relative_rotation;          /* conj(phone) * character */
    float nominal_length;
    pp_stick_output last;
} pp_stick;

/* PP_ERR_INVALID_ARGUMENT for a non-finite desc value, boxes NULL with a count, or a box
 * with min > max (the stick is then left zeroed and unusable). */
pp_result pp_stick_init(pp_stick *stick, const pp_stick_desc *desc_or_null);
pp_result pp_stick_update(pp_stick *stick, const pp_phone_sample *sample, const pp_stick_character *character,
                          pp_stick_output *out, pp_diag *diag);
/* Lets go without a touch-up (e.g. the character was removed). */
void pp_stick_release(pp_stick *stick);

/* ---- the geometry the stick uses, shared with the world (runtime/world/pp_world.h) ---- */

/* Slab test of the ray origin + t dir, t in [0, max_t] (dir need not be unit; t is in its
 * units): the entry t, 0 when origin is inside the box, -1 on a miss. */
float pp_ray_aabb(pp_vec3 origin, pp_vec3 dir, const pp_aabb *box, float max_t);
bool pp_aabb_contains(const pp_aabb *box, pp_vec3 p);   /* faces included */
/* First contact of the segment from + t dir, t in [0, len] (dir unit), with the floor plane
 * y = floor_y (only when from is on or above it and the segment descends) and the boxes (a
 * box that contains from is ignored): t of the contact, len when nothing is in the way.
 * *out_box_or_null: index of the box hit first, -1 for the floor or nothing. */
float pp_stick_cast(pp_vec3 from, pp_vec3 dir, float len, float floor_y, const pp_aabb *boxes, uint32_t box_count,
                    int32_t *out_box_or_null);
/* The stick's shortening rule (see Model): when the segment from -> to meets the floor or a
 * box, *out_end stops clearance before the contact (never nearer than min_length to from,
 * nor beyond to) and the call returns true; else *out_end = to and it returns false. The
 * floor clamp of the end (end.y >= floor_y) is the caller's. */
bool pp_stick_shorten(pp_vec3 from, pp_vec3 to, float floor_y, const pp_aabb *boxes, uint32_t box_count,
                      float clearance, float min_length, pp_vec3 *out_end, int32_t *out_box_or_null);

#ifdef __cplusplus
}
#endif
#endif /* PP_STICK_H */
