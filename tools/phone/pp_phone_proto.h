/* pp_phone_proto.h: the phone bridge's protocol, without sockets (schemas/phone.md).
 *
 * Purpose
 *   A phone streams its pose over a WebSocket as short text messages. This module turns
 *   the bytes of one message into a checked pose, keeps one controller's link state
 *   (rate limit, sequence, clock offset and round-trip time from ping/pong, arrival
 *   jitter) and a timeline of accepted poses that is sampled on the viewer's clock and
 *   interpolated. Everything a phone can get wrong is dropped and counted here, so the
 *   runtime only ever sees finite, in-range, ordered samples. No socket, no clock: the
 *   caller passes `now` (seconds, monotonic), which makes it testable and deterministic
 *   (tests/tools/phone/test_phone_proto.c).
 *
 * Clock model
 *   The server sends `ping ID TS` (TS its clock in ms); the phone answers `pong ID TS TP`
 *   with TP its own clock (ms, performance.now()). For each pong rtt = now - sent(ID) and
 *   offset = TP - (sent + rtt / 2) (phone minus server). The estimate used is the sample
 *   with the smallest rtt among the last PP_PHONE_CLOCK_SAMPLES (the NTP idea: the
 *   fastest round trip is the least asymmetric). Until the first pong, poses are dropped
 *   as PP_PHONE_DROP_UNSYNCED: they cannot be placed on the timeline.
 *
 * Timeline
 *   Accepted poses are kept in phone time (strictly increasing). pp_phone_link_sample
 *   reads the timeline at phone time (now - delay) + offset, with delay = mean transit
 *   (arrival minus capture, on the server clock) + a quarter of the send interval + the
 *   transit jitter (its mean absolute deviation, at least PP_PHONE_MIN_JITTER_S), clamped to
 *   [PP_PHONE_MIN_DELAY_S, PP_PHONE_MAX_DELAY_S] and followed at most PP_PHONE_DELAY_SLEW
 *   s per s: position lerp, orientation nlerp, touch of the pose at or before. Past the
 *   newest pose (a packet later than the delay allows) the position goes on along the
 *   last velocity for at most one send interval, then holds (orientation and touch are
 *   the newest's). tools/phone/jitter_bench.mjs measures the result through the server.
 *
 * Letting go
 *   No accepted pose for more than PP_PHONE_SILENCE_S, or pp_phone_link_release (the
 *   socket closed), forces touch = 0 on the last pose handed out (the character lets go
 *   where it is; nothing jumps). After a forced release the touch stays 0 until the phone
 *   itself reports touch = 0 once: a stale finger cannot re-grab.
 *
 * Ownership and threading: pp_phone_link is a caller-owned plain struct (one per
 *   connection); no allocation, no global state. Single-threaded.
 *
 * Usage
 *   pp_phone_link l; pp_phone_link_init(&l, now);
 *   n = pp_phone_link_ping(&l, now, buf, sizeof buf);       // send buf to the phone
 *   ev = pp_phone_link_receive(&l, bytes, len, now, &msg);   // each message received
 *   st = pp_phone_link_sample(&l, now, &sample, &info);       // each runtime step
 */
#ifndef PP_PHONE_PROTO_H
#define PP_PHONE_PROTO_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_stick.h"

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define PP_PHONE_PROTOCOL_VERSION 1
#define PP_PHONE_MAX_MESSAGE 256        /* bytes per message; longer ones are dropped */
#define PP_PHONE_RATE_HZ 250.0          /* sustained messages per second per controller */
#define PP_PHONE_RATE_BURST 40.0        /* messages accepted back to back */
#define PP_PHONE_MAX_POSITION 100.0     /* m, |x|, |y|, |z| */
#define PP_PHONE_QUAT_TOLERANCE 0.1     /* |norm - 1| accepted (renormalised) */
#define PP_PHONE_STALE_S 0.3            /* a pose older than this on arrival is dropped */
#define PP_PHONE_FUTURE_S 0.1           /* a pose from further in the future is dropped */
#define PP_PHONE_SILENCE_S 0.25         /* no pose for this long releases the grab */
#define PP_PHONE_MIN_DELAY_S 0.004
#define PP_PHONE_MIN_JITTER_S 0.001     /* floor of the jitter term (timer granularity) */
#define PP_PHONE_MAX_DELAY_S 0.15
#define PP_PHONE_DELAY_SLEW 0.05       /* s of delay change per s */
#define PP_PHONE_TIMELINE 64            /* poses kept */
#define PP_PHONE_CLOCK_SAMPLES 16
#define PP_PHONE_PINGS 8                /* outstanding pings remembered */

typedef enum pp_phone_mode {
    PP_PHONE_MODE_UNKNOWN = 0, /* no hello yet */
    PP_PHONE_MODE_6DOF,        /* WebXR immersive-ar: position and orientation */
    PP_PHONE_MODE_3DOF,        /* DeviceOrientation: orientation, fixed position */
    PP_PHONE_MODE_NONE         /* no sensor: touch only */
} pp_phone_mode;

typedef enum pp_phone_drop {
    PP_PHONE_DROP_MALFORMED = 0, /* not a message of the schema (syntax, field count, touch not 0/1) */
    PP_PHONE_DROP_OVERSIZE,      /* longer than PP_PHONE_MAX_MESSAGE */
    PP_PHONE_DROP_NONFINITE,     /* NaN or Inf in a number */
    PP_PHONE_DROP_RANGE,         /* position beyond PP_PHONE_MAX_POSITION, quaternion norm off */
    PP_PHONE_DROP_STALE,         /* timestamp too old or too far in the future on arrival */
    PP_PHONE_DROP_ORDER,         /* sequence or timestamp not increasing */
    PP_PHONE_DROP_RATE,          /* beyond the rate limit */
    PP_PHONE_DROP_UNSYNCED,      /* a pose before hello and the first pong */
    PP_PHONE_DROP_COUNT
} pp_phone_drop;

/* Stable short names ("malformed", "oversize", ...) for counters and JSON. */
const char *pp_phone_drop_name(pp_phone_drop reason);
const char *pp_phone_mode_name(pp_phone_mode mode);

typedef enum pp_phone_msg_kind {
    PP_PHONE_MSG_HELLO = 1, /* hello VERSION MODE */
    PP_PHONE_MSG_POSE,      /* pose SEQ T PX PY PZ QX QY QZ QW TOUCH */
    PP_PHONE_MSG_PONG       /* pong ID TS TP */
} pp_phone_msg_kind;

typedef struct pp_phone_msg {
    pp_phone_msg_kind kind;
    uint32_t version;          /* hello */
    pp_phone_mode mode;        /* hello */
    uint32_t seq;              /* pose: sequence number; pong: ping id */
    double t_ms;               /* pose: phone time; pong: TP */
    double ts_ms;              /* pong: the server time echoed */
    double position[3];        /* pose, m */
    double orientation[4];     /* pose, x y z w */
    bool touch;                /* pose */
} pp_phone_msg;

/* Parses one message (len bytes, not NUL-terminated). PP_OK, or PP_ERR_PARSE /
 * PP_ERR_CORRUPT / PP_ERR_LIMIT with *out_reason set (MALFORMED, NONFINITE, RANGE,
 * OVERSIZE). Only syntax and per-field checks: order, time and rate are link checks. */
pp_result pp_phone_parse(const char *bytes, size_t len, pp_phone_msg *out, pp_phone_drop *out_reason);

typedef struct pp_phone_counters {
    uint64_t received;         /* messages */
    uint64_t poses;            /* accepted poses */
    uint64_t pongs, hellos;
    uint64_t drops[PP_PHONE_DROP_COUNT];
    uint64_t releases_silence, releases_disconnect;
} pp_phone_counters;
uint64_t pp_phone_counters_drops(const pp_phone_counters *c);
void pp_phone_counters_add(pp_phone_counters *sum, const pp_phone_counters *c);

typedef struct pp_phone_pose {
    double t_phone;            /* s, phone clock */
    pp_vec3 position;
    pp_quat orientation;       /* unit */
    bool touch;
} pp_phone_pose;

typedef struct pp_phone_link {
    pp_phone_mode mode;
    bool hello;
    /* rate limit: token bucket */
    double tokens, tokens_time;
    /* ordering */
    bool have_seq;
    uint32_t last_seq;
    double last_t_phone;
    /* clock */
    uint32_t next_ping_id;
    uint32_t ping_id[PP_PHONE_PINGS];
    double ping_sent[PP_PHONE_PINGS];
    double clock_rtt[PP_PHONE_CLOCK_SAMPLES], clock_offset[PP_PHONE_CLOCK_SAMPLES];
    uint32_t clock_count, clock_head;
    bool synced;
    double offset_s, rtt_s;    /* phone minus server; round trip */
    /* arrivals */
    double last_arrival;       /* server time of the last accepted pose (< 0: none) */
    double interval_s, jitter_s, transit_mean_s, rate_hz;
    bool have_delay;
    double delay_s, delay_time;   /* interpolation delay in use and when it was set */
    bool have_transit;
    /* timeline */
    pp_phone_pose poses[PP_PHONE_TIMELINE];
    uint32_t pose_head, pose_count;
    /* output */
    bool released;             /* a forced release is in effect */
    bool latch;                /* touch forced 0 until the phone reports touch = 0 */
    double latch_t;            /* phone time of that touch-0 pose: older poses stay released */
    bool have_output;
    pp_phone_pose last_output;
    pp_phone_counters counters;
} pp_phone_link;

void pp_phone_link_init(pp_phone_link *link, double now);

typedef enum pp_phone_event {
    PP_PHONE_EVENT_DROPPED = 0, /* see *out_reason */
    PP_PHONE_EVENT_HELLO,
    PP_PHONE_EVENT_BAD_VERSION, /* a hello of another protocol version: close the link */
    PP_PHONE_EVENT_POSE,
    PP_PHONE_EVENT_PONG
} pp_phone_event;

/* One message as received at server time now: counts it, applies the rate limit, parses,
 * validates order and time, feeds the clock estimate and the timeline. out_msg_or_null
 * receives the parsed message; out_reason_or_null the drop reason. */
pp_phone_event pp_phone_link_receive(pp_phone_link *link, const char *bytes, size_t len, double now,
                                     pp_phone_msg *out_msg_or_null, pp_phone_drop *out_reason_or_null);

/* Writes the next "ping ID TS" message into buf (NUL-terminated) and remembers its send
 * time. Returns the length, 0 when cap is too small. */
size_t pp_phone_link_ping(pp_phone_link *link, double now, char *buf, size_t cap);

typedef enum pp_phone_status {
    PP_PHONE_STATUS_NONE = 0,  /* nothing accepted yet: no sample */
    PP_PHONE_STATUS_LIVE,      /* interpolated from the stream */
    PP_PHONE_STATUS_RELEASED   /* silence or disconnect: the last pose with touch = 0 */
} pp_phone_status;

typedef struct pp_phone_info {
    double latency_s;          /* now minus the phone time of the pose handed out (server clock) */
    double delay_s;            /* interpolation delay in use */
    bool extrapolated;         /* past the newest pose (held) */
} pp_phone_info;

/* The pose at server time now (see Timeline and Letting go). out->time is left to the
 * caller (the runtime's clock); position, orientation, touch are set. With
 * PP_PHONE_STATUS_NONE *out is untouched. */
pp_phone_status pp_phone_link_sample(pp_phone_link *link, double now, pp_phone_sample *out,
                                     pp_phone_info *info_or_null);

/* The socket closed: release now (counted once if the touch was down). */
void pp_phone_link_release(pp_phone_link *link);

#ifdef __cplusplus
}
#endif
#endif
