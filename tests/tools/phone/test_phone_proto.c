/* test_phone_proto.c: the phone protocol without sockets: parsing, limits, counters,
 * clock sync, the interpolating timeline and the safe release (tools/phone/pp_phone_proto.h). */
#include "pp_phone_proto.h"
#include "pp_test.h"

#include <stdio.h>
#include <string.h>

static pp_phone_drop parse_drop(const char *text) {
    pp_phone_msg m;
    pp_phone_drop why = PP_PHONE_DROP_COUNT;
    pp_result r = pp_phone_parse(text, strlen(text), &m, &why);
    return r == PP_OK ? PP_PHONE_DROP_COUNT : why;
}

static void test_parse_valid(void) {
    pp_phone_msg m;
    const char *pose = "pose 7 1234.5 0.1 1.2 -1 0 1 0 0 1";
    PP_CHECK(pp_phone_parse(pose, strlen(pose), &m, NULL) == PP_OK);
    PP_CHECK(m.kind == PP_PHONE_MSG_POSE);
    PP_CHECK(m.seq == 7);
    PP_CHECK_NEAR(m.t_ms, 1234.5, 1e-9);
    PP_CHECK_NEAR(m.position[2], -1.0, 1e-12);
    PP_CHECK_NEAR(m.orientation[1], 1.0, 1e-12);
    PP_CHECK(m.touch);
    const char *hello = "hello 1 3dof";
    PP_CHECK(pp_phone_parse(hello, strlen(hello), &m, NULL) == PP_OK);
    PP_CHECK(m.kind == PP_PHONE_MSG_HELLO && m.version == 1 && m.mode == PP_PHONE_MODE_3DOF);
    const char *pong = "pong 3 100.250 99.5";
    PP_CHECK(pp_phone_parse(pong, strlen(pong), &m, NULL) == PP_OK);
    PP_CHECK(m.kind == PP_PHONE_MSG_PONG && m.seq == 3);
    PP_CHECK_NEAR(m.ts_ms, 100.25, 1e-9);
    /* extra spaces between fields are fine */
    PP_CHECK(parse_drop("pose  1 1  0 1 0  0 0 0 1 0") == PP_PHONE_DROP_COUNT);
}

static void test_parse_rejects(void) {
    PP_CHECK(parse_drop("") == PP_PHONE_DROP_MALFORMED);
    PP_CHECK(parse_drop("   ") == PP_PHONE_DROP_MALFORMED);
    PP_CHECK(parse_drop("jump 1 2") == PP_PHONE_DROP_MALFORMED);
    PP_CHECK(parse_drop("pose 1 1 0 1 0 0 0 0 1") == PP_PHONE_DROP_MALFORMED);        /* 10 fields */
    PP_CHECK(parse_drop("pose 1 1 0 1 0 0 0 0 1 0 0") == PP_PHONE_DROP_MALFORMED);    /* 12 fields */
    PP_CHECK(parse_drop("pose 1 1 0 1 0 0 0 0 1 2") == PP_PHONE_DROP_MALFORMED);      /* touch 2 */
    PP_CHECK(parse_drop("pose -1 1 0 1 0 0 0 0 1 0") == PP_PHONE_DROP_MALFORMED);     /* seq < 0 */
    PP_CHECK(parse_drop("pose 99999999999 1 0 1 0 0 0 0 1 0") == PP_PHONE_DROP_MALFORMED);
    PP_CHECK(parse_drop("pose 1 1 0 1x 0 0 0 0 1 0") == PP_PHONE_DROP_MALFORMED);
    PP_CHECK(parse_drop("pose 1 1 0 1 0 0 0 0 1 0\n") == PP_PHONE_DROP_MALFORMED);    /* control byte */
    PP_CHECK(parse_drop("{\"pose\": 1}") == PP_PHONE_DROP_MALFORMED);
    PP_CHECK(parse_drop("hello one 6dof") == PP_PHONE_DROP_MALFORMED);
    PP_CHECK(parse_drop("hello 1 9dof") == PP_PHONE_DROP_MALFORMED);
    PP_CHECK(parse_drop("pose 1 1 NaN 1 0 0 0 0 1 0") == PP_PHONE_DROP_NONFINITE);
    PP_CHECK(parse_drop("pose 1 1 0 inf 0 0 0 0 1 0") == PP_PHONE_DROP_NONFINITE);
    PP_CHECK(parse_drop("pose 1 1 0 1 0 0 0 0 1e999 0") == PP_PHONE_DROP_NONFINITE);
    PP_CHECK(parse_drop("pong 1 nan 3") == PP_PHONE_DROP_NONFINITE);
    PP_CHECK(parse_drop("pose 1 1 0 1 1000 0 0 0 1 0") == PP_PHONE_DROP_RANGE);       /* 1 km */
    PP_CHECK(parse_drop("pose 1 1 0 1 0 0 0 0 0.5 0") == PP_PHONE_DROP_RANGE);        /* |q| = 0.5 */
    PP_CHECK(parse_drop("pose 1 -5 0 1 0 0 0 0 1 0") == PP_PHONE_DROP_RANGE);         /* t < 0 */
    char big[PP_PHONE_MAX_MESSAGE + 2];
    memset(big, '1', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    PP_CHECK(parse_drop(big) == PP_PHONE_DROP_OVERSIZE);
    pp_phone_msg m;
    pp_phone_drop why;
    PP_CHECK(pp_phone_parse("pose 1 1 0 1 0 0 0 0 1 0", 25, &m, &why) == PP_ERR_PARSE && why == PP_PHONE_DROP_MALFORMED);
    const char nul[] = "hello 1\0 6dof";
    PP_CHECK(pp_phone_parse(nul, sizeof nul - 1, &m, &why) == PP_ERR_PARSE && why == PP_PHONE_DROP_MALFORMED);
    PP_CHECK(!strcmp(pp_phone_drop_name(PP_PHONE_DROP_STALE), "stale"));
}

/* A simulated phone: its clock is the server's + offset. */
typedef struct phone {
    double offset;
    uint32_t seq;
} phone;

static pp_phone_event send_text(pp_phone_link *l, const char *text, double now) {
    return pp_phone_link_receive(l, text, strlen(text), now, NULL, NULL);
}

static pp_phone_event send_pose(pp_phone_link *l, phone *ph, double t_capture, double now, float x, bool touch) {
    char b[160];
    snprintf(b, sizeof b, "pose %u %.3f %.5f 1.2 -1 0 1 0 0 %d", ++ph->seq, (t_capture + ph->offset) * 1e3, (double)x,
             touch ? 1 : 0);
    return send_text(l, b, now);
}

/* hello + one ping answered after a symmetric trip of rtt */
static void sync(pp_phone_link *l, phone *ph, double now, double rtt) {
    PP_CHECK(send_text(l, "hello 1 6dof", now) == PP_PHONE_EVENT_HELLO);
    char ping[64];
    PP_CHECK(pp_phone_link_ping(l, now, ping, sizeof ping) > 0);
    uint32_t id = 0;
    double ts = 0;
    PP_CHECK(sscanf(ping, "ping %u %lf", &id, &ts) == 2);
    char pong[96];
    snprintf(pong, sizeof pong, "pong %u %.3f %.3f", id, ts, (now + rtt / 2 + ph->offset) * 1e3);
    PP_CHECK(send_text(l, pong, now + rtt) == PP_PHONE_EVENT_PONG);
}

static void test_clock_sync(void) {
    pp_phone_link l;
    pp_phone_link_init(&l, 10.0);
    phone ph = {1000.0, 0};
    /* a pose before hello and pong cannot be placed */
    PP_CHECK(send_pose(&l, &ph, 10.0, 10.0, 0, false) == PP_PHONE_EVENT_DROPPED);
    PP_CHECK(l.counters.drops[PP_PHONE_DROP_UNSYNCED] == 1);
    sync(&l, &ph, 10.0, 0.040);
    PP_CHECK(l.synced);
    PP_CHECK_NEAR(l.offset_s, 1000.0, 1e-4);
    PP_CHECK_NEAR(l.rtt_s, 0.040, 1e-9);
    /* an asymmetric slow trip (60 ms out, 20 back) is not chosen over the faster one */
    char ping[64], pong[96];
    uint32_t id;
    double ts;
    pp_phone_link_ping(&l, 11.0, ping, sizeof ping);
    sscanf(ping, "ping %u %lf", &id, &ts);
    snprintf(pong, sizeof pong, "pong %u %.3f %.3f", id, ts, (11.0 + 0.060 + ph.offset) * 1e3);
    PP_CHECK(send_text(&l, pong, 11.080) == PP_PHONE_EVENT_PONG);
    PP_CHECK_NEAR(l.offset_s, 1000.0, 1e-4);
    /* a faster symmetric trip is */
    pp_phone_link_ping(&l, 12.0, ping, sizeof ping);
    sscanf(ping, "ping %u %lf", &id, &ts);
    snprintf(pong, sizeof pong, "pong %u %.3f %.3f", id, ts, (12.0 + 0.005 + ph.offset) * 1e3);
    PP_CHECK(send_text(&l, pong, 12.010) == PP_PHONE_EVENT_PONG);
    PP_CHECK_NEAR(l.rtt_s, 0.010, 1e-9);
    PP_CHECK_NEAR(l.offset_s, 1000.0, 1e-4);
    /* the same pong twice, an unknown id, a wrong echo: malformed */
    PP_CHECK(send_text(&l, pong, 12.02) == PP_PHONE_EVENT_DROPPED);
    PP_CHECK(send_text(&l, "pong 999 1 1", 12.03) == PP_PHONE_EVENT_DROPPED);
    pp_phone_link_ping(&l, 13.0, ping, sizeof ping);
    sscanf(ping, "ping %u %lf", &id, &ts);
    snprintf(pong, sizeof pong, "pong %u %.3f 5", id, ts + 7.0);
    PP_CHECK(send_text(&l, pong, 13.01) == PP_PHONE_EVENT_DROPPED);
    PP_CHECK(l.counters.drops[PP_PHONE_DROP_MALFORMED] == 3);
    PP_CHECK(l.counters.pongs == 3);
    /* another protocol version */
    PP_CHECK(send_text(&l, "hello 2 6dof", 13.02) == PP_PHONE_EVENT_BAD_VERSION);
}

static void test_order_stale_future(void) {
    pp_phone_link l;
    pp_phone_link_init(&l, 0.0);
    phone ph = {50.0, 0};
    sync(&l, &ph, 1.0, 0.02);
    PP_CHECK(send_pose(&l, &ph, 1.02, 1.03, 0, false) == PP_PHONE_EVENT_POSE);
    /* same timestamp again, an older timestamp with a newer seq: order */
    ph.seq += 1;
    char b[128];
    snprintf(b, sizeof b, "pose %u %.3f 0 1 0 0 0 0 1 0", ph.seq, (1.02 + ph.offset) * 1e3);
    PP_CHECK(send_text(&l, b, 1.04) == PP_PHONE_EVENT_DROPPED);
    PP_CHECK(send_pose(&l, &ph, 1.01, 1.04, 0, false) == PP_PHONE_EVENT_DROPPED);
    /* an old seq with a new time: order */
    snprintf(b, sizeof b, "pose 1 %.3f 0 1 0 0 0 0 1 0", (1.05 + ph.offset) * 1e3);
    PP_CHECK(send_text(&l, b, 1.06) == PP_PHONE_EVENT_DROPPED);
    PP_CHECK(l.counters.drops[PP_PHONE_DROP_ORDER] == 3);
    /* captured 0.5 s before arrival: stale; 0.3 s in the future: stale */
    PP_CHECK(send_pose(&l, &ph, 1.6, 2.1, 0, false) == PP_PHONE_EVENT_DROPPED);
    PP_CHECK(send_pose(&l, &ph, 2.5, 2.2, 0, false) == PP_PHONE_EVENT_DROPPED);
    PP_CHECK(l.counters.drops[PP_PHONE_DROP_STALE] == 2);
    PP_CHECK(send_pose(&l, &ph, 2.19, 2.2, 0, false) == PP_PHONE_EVENT_POSE);
    PP_CHECK(l.counters.poses == 2);
    PP_CHECK(pp_phone_counters_drops(&l.counters) == 5);
}

static void test_rate_limit(void) {
    pp_phone_link l;
    pp_phone_link_init(&l, 0.0);
    phone ph = {3.0, 0};
    sync(&l, &ph, 0.0, 0.0);
    /* 1000 poses at one instant: only the rest of the burst gets through */
    uint64_t ok = 0;
    for (int i = 0; i < 1000; ++i)
        if (send_pose(&l, &ph, 0.9 + i * 1e-6, 1.0, 0, false) == PP_PHONE_EVENT_POSE) ++ok;
    PP_CHECK(ok <= (uint64_t)PP_PHONE_RATE_BURST);
    PP_CHECK(ok >= (uint64_t)PP_PHONE_RATE_BURST - 3);
    PP_CHECK(l.counters.drops[PP_PHONE_DROP_RATE] == 1000 - ok);
    /* then 1 s at 1000 Hz: the sustained rate */
    uint64_t before = l.counters.poses;
    for (int i = 1; i <= 1000; ++i) send_pose(&l, &ph, 1.0 + i * 1e-3, 1.0 + i * 1e-3, 0, false);
    uint64_t got = l.counters.poses - before;
    PP_CHECK_MSG(got >= 245 && got <= 255 + (uint64_t)PP_PHONE_RATE_BURST, "sustained %llu poses in 1 s",
                 (unsigned long long)got);
    /* and 60 Hz is never limited */
    before = l.counters.drops[PP_PHONE_DROP_RATE];
    for (int i = 1; i <= 120; ++i) send_pose(&l, &ph, 2.5 + i / 60.0, 2.5 + i / 60.0, 0, false);
    PP_CHECK(l.counters.drops[PP_PHONE_DROP_RATE] == before);
}

/* A phone moving at 1 m/s along x, 60 Hz, arrivals jittered by up to +-jitter: the
 * sampled stick is the smooth ramp, one delay behind. */
static void test_timeline_interpolates_jitter(void) {
    pp_phone_link l;
    pp_phone_link_init(&l, 0.0);
    phone ph = {7.0, 0};
    sync(&l, &ph, 0.0, 0.01);
    /* deterministic jitter */
    uint32_t rng = 12345u;
    const double jitter = 0.020;
    double arrive[240];
    for (int i = 0; i < 240; ++i) {
        rng = rng * 1664525u + 1013904223u;
        double j = ((double)(rng >> 8) / 16777216.0 * 2.0 - 1.0) * jitter;
        arrive[i] = 0.1 + i / 60.0 + 0.03 + j; /* 30 ms transit +- 20 ms */
    }
    double prev_x = -1e9, max_step_dev = 0.0, latency_sum = 0.0;
    int samples = 0, backwards = 0;
    pp_phone_sample s;
    for (double now = 0.5; now < 4.0; now += 1.0 / 64.0) {
        /* deliver in arrival order (a late packet may be overtaken: dropped as order) */
        for (int i = 0; i < 240; ++i)
            if (arrive[i] <= now && arrive[i] > now - 1.0 / 64.0) {
                double tc = 0.1 + i / 60.0;
                send_pose(&l, &ph, tc, arrive[i], (float)tc, false);
            }
        pp_phone_info info;
        if (pp_phone_link_sample(&l, now, &s, &info) != PP_PHONE_STATUS_LIVE) continue;
        if (now < 1.0 || now > 3.5) continue;
        if (s.position.x < prev_x - 1e-6) ++backwards;
        if (prev_x > -1e8) {
            double dev = fabs((s.position.x - prev_x) - 1.0 / 64.0);
            if (dev > max_step_dev) max_step_dev = dev;
        }
        prev_x = s.position.x;
        latency_sum += info.latency_s;
        ++samples;
        /* the pose shown is the phone's pose at now - latency */
        PP_CHECK_NEAR(s.position.x, now - info.latency_s, 2e-3);
    }
    PP_CHECK(samples > 100);
    PP_CHECK(backwards == 0);
    printf("  jitter +-20 ms: mean latency %.1f ms, largest step error %.2f mm per 1/64 s step, order drops %llu\n",
           latency_sum / samples * 1e3, max_step_dev * 1e3, (unsigned long long)l.counters.drops[PP_PHONE_DROP_ORDER]);
    PP_CHECK(latency_sum / samples < PP_PHONE_MAX_DELAY_S + 0.001);
    /* a 1 m/s ramp moves 15.6 mm per step; jitter must not show as steps of the stick */
    PP_CHECK_MSG(max_step_dev < 0.002, "largest step error %.2f mm", max_step_dev * 1e3);
}

static void test_silence_and_disconnect_release(void) {
    pp_phone_link l;
    pp_phone_link_init(&l, 0.0);
    phone ph = {0.5, 0};
    sync(&l, &ph, 0.0, 0.0);
    pp_phone_sample s;
    double t = 0.1;
    /* a new controller touching from the start does not grab: it must lift once */
    for (; t < 0.3; t += 1.0 / 60.0) {
        send_pose(&l, &ph, t, t, 0.0f, true);
        pp_phone_link_sample(&l, t, &s, NULL);
        PP_CHECK(!s.touch);
    }
    for (; t < 0.5; t += 1.0 / 60.0) send_pose(&l, &ph, t, t, 0.0f, false);
    for (; t < 1.0; t += 1.0 / 60.0) {
        send_pose(&l, &ph, t, t, (float)t, true);
        pp_phone_link_sample(&l, t, &s, NULL);
    }
    PP_CHECK(s.touch);
    const pp_vec3 held_at = s.position;
    /* silence: 0.2 s still live, past 0.25 s released at the same place */
    PP_CHECK(pp_phone_link_sample(&l, t + 0.2, &s, NULL) == PP_PHONE_STATUS_LIVE);
    PP_CHECK(s.touch);
    /* late packets: the stick goes on for one send interval at most, then holds */
    PP_CHECK(s.position.x > held_at.x && s.position.x < held_at.x + 0.06f);
    const pp_vec3 last_out = s.position;
    PP_CHECK(pp_phone_link_sample(&l, t + 0.3, &s, NULL) == PP_PHONE_STATUS_RELEASED);
    PP_CHECK(!s.touch);
    PP_CHECK(l.counters.releases_silence == 1);
    /* let go exactly where the stick was: no jump */
    PP_CHECK(s.position.x == last_out.x && s.position.y == last_out.y && s.position.z == last_out.z);
    /* the stream comes back with the finger still down: no re-grab until a lift */
    t += 0.4;
    for (int i = 0; i < 30; ++i, t += 1.0 / 60.0) {
        send_pose(&l, &ph, t, t, 1.0f, true);
        PP_CHECK(pp_phone_link_sample(&l, t, &s, NULL) == PP_PHONE_STATUS_LIVE);
        PP_CHECK(!s.touch);
    }
    PP_CHECK(l.counters.releases_silence == 1);
    for (int i = 0; i < 5; ++i, t += 1.0 / 60.0) send_pose(&l, &ph, t, t, 1.0f, false);
    for (int i = 0; i < 30; ++i, t += 1.0 / 60.0) {
        send_pose(&l, &ph, t, t, 1.0f, true);
        pp_phone_link_sample(&l, t, &s, NULL);
    }
    PP_CHECK(s.touch);
    /* the socket closes mid-grab */
    pp_phone_link_release(&l);
    PP_CHECK(pp_phone_link_sample(&l, t, &s, NULL) == PP_PHONE_STATUS_RELEASED);
    PP_CHECK(!s.touch);
    PP_CHECK(l.counters.releases_disconnect == 1);
    pp_phone_link_release(&l);
    PP_CHECK(l.counters.releases_disconnect == 1);
    PP_CHECK(isfinite(s.position.x) && isfinite(s.orientation.w));
}

static void test_no_sample_before_data(void) {
    pp_phone_link l;
    pp_phone_link_init(&l, 0.0);
    pp_phone_sample s;
    memset(&s, 0x5a, sizeof s);
    pp_phone_sample before = s;
    PP_CHECK(pp_phone_link_sample(&l, 1.0, &s, NULL) == PP_PHONE_STATUS_NONE);
    PP_CHECK(!memcmp(&s, &before, sizeof s));
    /* garbage only: nothing reaches the output */
    for (int i = 0; i < 10; ++i) send_text(&l, "pose 1 1 nan 1 0 0 0 0 1 1", 1.0 + i * 0.01);
    PP_CHECK(pp_phone_link_sample(&l, 1.2, &s, NULL) == PP_PHONE_STATUS_NONE);
    PP_CHECK(l.counters.drops[PP_PHONE_DROP_NONFINITE] == 10);
    PP_CHECK(l.counters.received == 10);
}

/* Random bytes and mutated valid messages: never a crash, never a non-finite sample, every
 * message counted once (accepted or dropped). */
static void test_mutations_never_reach_the_output(void) {
    pp_phone_link l;
    pp_phone_link_init(&l, 0.0);
    phone ph = {5.0, 0};
    sync(&l, &ph, 0.0, 0.0);
    uint32_t rng = 777u;
    const char *seeds[] = {"pose 5 5100.000 0.1 1.2 -1 0 1 0 0 1", "pong 2 0.000 5000.5", "hello 1 3dof",
                           "pose 9 5200.5 -0.25 1.1 -0.9 0.1 0.99 0 0.05 0"};
    const char alphabet[] = "0123456789 .-+eEnaifNAIF\x01pose";
    char buf[PP_PHONE_MAX_MESSAGE + 8];
    uint64_t messages = l.counters.received, bad_versions = 0;
    pp_phone_sample s;
    for (int it = 0; it < 20000; ++it) {
        rng = rng * 1664525u + 1013904223u;
        size_t n;
        const double now = 1.0 + it * 0.005;
        if (rng & 1u) { /* mutate a seed: a current pose (its own seq and time) or another message */
            char cur[128];
            const char *seed = seeds[(rng >> 1) % 4];
            if ((rng >> 3) & 1u) {
                snprintf(cur, sizeof cur, "pose %u %.3f %.4f 1.2 -1 0 1 0 0 %u", ++ph.seq, (now + ph.offset) * 1e3,
                         0.001 * it, (rng >> 5) & 1u);
                seed = cur;
            }
            n = strlen(seed);
            memcpy(buf, seed, n);
            const int edits = (int)((rng >> 6) % 3); /* 0: the seed as is */
            for (int k = 0; k < edits; ++k) {
                rng = rng * 1664525u + 1013904223u;
                buf[(rng >> 8) % n] = alphabet[(rng >> 20) % (sizeof alphabet - 1)];
            }
        } else { /* random bytes, any length up to past the limit */
            n = (rng >> 4) % (sizeof buf);
            for (size_t k = 0; k < n; ++k) {
                rng = rng * 1664525u + 1013904223u;
                buf[k] = (char)(rng >> 24);
            }
        }
        if (pp_phone_link_receive(&l, buf, n, now, NULL, NULL) == PP_PHONE_EVENT_BAD_VERSION) ++bad_versions;
        ++messages;
        if (pp_phone_link_sample(&l, now, &s, NULL) != PP_PHONE_STATUS_NONE) {
            PP_CHECK(isfinite(s.position.x) && isfinite(s.position.y) && isfinite(s.position.z));
            PP_CHECK(fabs(s.position.x) <= PP_PHONE_MAX_POSITION + 1.0 && fabs(s.position.y) <= PP_PHONE_MAX_POSITION + 1.0);
            PP_CHECK(fabsf(pp_quat_dot(s.orientation, s.orientation) - 1.0f) < 1e-3f);
        }
    }
    const pp_phone_counters *k = &l.counters;
    PP_CHECK(k->received == messages);
    PP_CHECK(k->poses + k->pongs + k->hellos + pp_phone_counters_drops(k) + bad_versions == k->received);
    printf("  20000 mutated messages: %llu poses accepted, %llu dropped\n", (unsigned long long)k->poses,
           (unsigned long long)pp_phone_counters_drops(k));
}

int main(void) {
    PP_RUN(test_mutations_never_reach_the_output);
    PP_RUN(test_parse_valid);
    PP_RUN(test_parse_rejects);
    PP_RUN(test_clock_sync);
    PP_RUN(test_order_stale_future);
    PP_RUN(test_rate_limit);
    PP_RUN(test_timeline_interpolates_jitter);
    PP_RUN(test_silence_and_disconnect_release);
    PP_RUN(test_no_sample_before_data);
    return pp_test_finish();
}
