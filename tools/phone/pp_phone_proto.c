/* pp_phone_proto.c: see pp_phone_proto.h and schemas/phone.md. */
#include "pp_phone_proto.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const DROP_NAMES[PP_PHONE_DROP_COUNT] = {"malformed", "oversize", "nonfinite", "range",
                                                            "stale",     "order",    "rate",      "unsynced"};

const char *pp_phone_drop_name(pp_phone_drop reason) {
    return (unsigned)reason < PP_PHONE_DROP_COUNT ? DROP_NAMES[reason] : "unknown";
}

const char *pp_phone_mode_name(pp_phone_mode mode) {
    switch (mode) {
    case PP_PHONE_MODE_6DOF: return "6dof";
    case PP_PHONE_MODE_3DOF: return "3dof";
    case PP_PHONE_MODE_NONE: return "none";
    default: return "unknown";
    }
}

uint64_t pp_phone_counters_drops(const pp_phone_counters *c) {
    uint64_t n = 0;
    for (int i = 0; i < PP_PHONE_DROP_COUNT; ++i) n += c->drops[i];
    return n;
}

void pp_phone_counters_add(pp_phone_counters *sum, const pp_phone_counters *c) {
    sum->received += c->received;
    sum->poses += c->poses;
    sum->pongs += c->pongs;
    sum->hellos += c->hellos;
    for (int i = 0; i < PP_PHONE_DROP_COUNT; ++i) sum->drops[i] += c->drops[i];
    sum->releases_silence += c->releases_silence;
    sum->releases_disconnect += c->releases_disconnect;
}

/* ---- parsing ------------------------------------------------------------------------ */

#define MAX_TOKENS 12

/* 0 ok, 1 malformed, 2 non-finite */
static int parse_number(const char *tok, double *out) {
    if (!*tok) return 1;
    char *end = NULL;
    errno = 0;
    double v = strtod(tok, &end);
    if (end == tok || *end) return 1;
    if (!isfinite(v)) return 2;
    *out = v;
    return 0;
}

static bool parse_uint(const char *tok, uint32_t *out) {
    size_t n = strlen(tok);
    if (n == 0 || n > 10) return false;
    uint64_t v = 0;
    for (size_t i = 0; i < n; ++i) {
        if (tok[i] < '0' || tok[i] > '9') return false;
        v = v * 10u + (uint64_t)(tok[i] - '0');
    }
    if (v > 0xffffffffu) return false;
    *out = (uint32_t)v;
    return true;
}

static pp_result drop(pp_phone_drop *out_reason, pp_phone_drop why) {
    *out_reason = why;
    switch (why) {
    case PP_PHONE_DROP_OVERSIZE: return PP_ERR_LIMIT;
    case PP_PHONE_DROP_NONFINITE:
    case PP_PHONE_DROP_RANGE: return PP_ERR_CORRUPT;
    default: return PP_ERR_PARSE;
    }
}

pp_result pp_phone_parse(const char *bytes, size_t len, pp_phone_msg *out, pp_phone_drop *out_reason) {
    pp_phone_drop dummy;
    if (!out_reason) out_reason = &dummy;
    memset(out, 0, sizeof *out);
    if (len > PP_PHONE_MAX_MESSAGE) return drop(out_reason, PP_PHONE_DROP_OVERSIZE);
    if (!bytes || len == 0) return drop(out_reason, PP_PHONE_DROP_MALFORMED);
    char buf[PP_PHONE_MAX_MESSAGE + 1];
    for (size_t i = 0; i < len; ++i) {
        unsigned char c = (unsigned char)bytes[i];
        if (c < 0x20 || c > 0x7e) return drop(out_reason, PP_PHONE_DROP_MALFORMED);
        buf[i] = (char)c;
    }
    buf[len] = '\0';
    char *tok[MAX_TOKENS];
    uint32_t n = 0;
    char *p = buf;
    while (*p) {
        while (*p == ' ') ++p;
        if (!*p) break;
        if (n == MAX_TOKENS) return drop(out_reason, PP_PHONE_DROP_MALFORMED);
        tok[n++] = p;
        while (*p && *p != ' ') ++p;
        if (*p) *p++ = '\0';
    }
    if (n == 0) return drop(out_reason, PP_PHONE_DROP_MALFORMED);
    if (!strcmp(tok[0], "hello")) {
        if (n != 3 || !parse_uint(tok[1], &out->version)) return drop(out_reason, PP_PHONE_DROP_MALFORMED);
        if (!strcmp(tok[2], "6dof")) out->mode = PP_PHONE_MODE_6DOF;
        else if (!strcmp(tok[2], "3dof")) out->mode = PP_PHONE_MODE_3DOF;
        else if (!strcmp(tok[2], "none")) out->mode = PP_PHONE_MODE_NONE;
        else return drop(out_reason, PP_PHONE_DROP_MALFORMED);
        out->kind = PP_PHONE_MSG_HELLO;
        return PP_OK;
    }
    if (!strcmp(tok[0], "pong")) {
        if (n != 4 || !parse_uint(tok[1], &out->seq)) return drop(out_reason, PP_PHONE_DROP_MALFORMED);
        int a = parse_number(tok[2], &out->ts_ms), b = parse_number(tok[3], &out->t_ms);
        if (a == 1 || b == 1) return drop(out_reason, PP_PHONE_DROP_MALFORMED);
        if (a == 2 || b == 2) return drop(out_reason, PP_PHONE_DROP_NONFINITE);
        out->kind = PP_PHONE_MSG_PONG;
        return PP_OK;
    }
    if (!strcmp(tok[0], "pose")) {
        if (n != 11 || !parse_uint(tok[1], &out->seq)) return drop(out_reason, PP_PHONE_DROP_MALFORMED);
        double v[8];
        bool nonfinite = false;
        for (int i = 0; i < 8; ++i) {
            int r = parse_number(tok[2 + i], &v[i]);
            if (r == 1) return drop(out_reason, PP_PHONE_DROP_MALFORMED);
            if (r == 2) nonfinite = true;
        }
        if (strcmp(tok[10], "0") && strcmp(tok[10], "1")) return drop(out_reason, PP_PHONE_DROP_MALFORMED);
        if (nonfinite) return drop(out_reason, PP_PHONE_DROP_NONFINITE);
        out->t_ms = v[0];
        double norm2 = 0.0;
        for (int i = 0; i < 3; ++i) {
            out->position[i] = v[1 + i];
            if (fabs(v[1 + i]) > PP_PHONE_MAX_POSITION) return drop(out_reason, PP_PHONE_DROP_RANGE);
        }
        for (int i = 0; i < 4; ++i) {
            out->orientation[i] = v[4 + i];
            norm2 += v[4 + i] * v[4 + i];
        }
        if (v[0] < 0.0 || fabs(sqrt(norm2) - 1.0) > PP_PHONE_QUAT_TOLERANCE) return drop(out_reason, PP_PHONE_DROP_RANGE);
        out->touch = tok[10][0] == '1';
        out->kind = PP_PHONE_MSG_POSE;
        return PP_OK;
    }
    return drop(out_reason, PP_PHONE_DROP_MALFORMED);
}

/* ---- link ---------------------------------------------------------------------------- */

void pp_phone_link_init(pp_phone_link *link, double now) {
    memset(link, 0, sizeof *link);
    link->tokens = PP_PHONE_RATE_BURST;
    link->tokens_time = now;
    link->last_arrival = -1.0;
    link->interval_s = 1.0 / 60.0;
    link->next_ping_id = 1;
    /* a new controller must lift its finger once before it can grab */
    link->latch = true;
}

size_t pp_phone_link_ping(pp_phone_link *link, double now, char *buf, size_t cap) {
    const uint32_t id = link->next_ping_id++;
    int n = snprintf(buf, cap, "ping %u %.3f", id, now * 1e3);
    if (n <= 0 || (size_t)n >= cap) {
        if (cap) buf[0] = '\0';
        return 0;
    }
    const uint32_t slot = id % PP_PHONE_PINGS;
    link->ping_id[slot] = id;
    link->ping_sent[slot] = now;
    return (size_t)n;
}

static pp_phone_event dropped(pp_phone_link *link, pp_phone_drop why, pp_phone_drop *out_reason) {
    link->counters.drops[why]++;
    if (out_reason) *out_reason = why;
    return PP_PHONE_EVENT_DROPPED;
}

static void clock_update(pp_phone_link *link) {
    uint32_t best = 0;
    for (uint32_t i = 1; i < link->clock_count; ++i)
        if (link->clock_rtt[i] < link->clock_rtt[best]) best = i;
    link->offset_s = link->clock_offset[best];
    link->rtt_s = link->clock_rtt[best];
    link->synced = true;
}

static const pp_phone_pose *pose_at(const pp_phone_link *link, uint32_t i) { /* 0 = oldest */
    return &link->poses[(link->pose_head + PP_PHONE_TIMELINE - link->pose_count + i) % PP_PHONE_TIMELINE];
}

pp_phone_event pp_phone_link_receive(pp_phone_link *link, const char *bytes, size_t len, double now,
                                     pp_phone_msg *out_msg_or_null, pp_phone_drop *out_reason_or_null) {
    pp_phone_msg local;
    pp_phone_msg *m = out_msg_or_null ? out_msg_or_null : &local;
    memset(m, 0, sizeof *m);
    link->counters.received++;
    /* token bucket: every message costs one, bad ones too (a flood of garbage is a flood) */
    if (now > link->tokens_time) {
        link->tokens += (now - link->tokens_time) * PP_PHONE_RATE_HZ;
        if (link->tokens > PP_PHONE_RATE_BURST) link->tokens = PP_PHONE_RATE_BURST;
        link->tokens_time = now;
    }
    if (link->tokens < 1.0) return dropped(link, PP_PHONE_DROP_RATE, out_reason_or_null);
    link->tokens -= 1.0;
    pp_phone_drop why = PP_PHONE_DROP_MALFORMED;
    if (pp_phone_parse(bytes, len, m, &why) != PP_OK) return dropped(link, why, out_reason_or_null);
    if (m->kind == PP_PHONE_MSG_HELLO) {
        if (m->version != PP_PHONE_PROTOCOL_VERSION) return PP_PHONE_EVENT_BAD_VERSION;
        link->hello = true;
        link->mode = m->mode;
        link->counters.hellos++;
        return PP_PHONE_EVENT_HELLO;
    }
    if (m->kind == PP_PHONE_MSG_PONG) {
        const uint32_t slot = m->seq % PP_PHONE_PINGS;
        if (m->seq == 0 || link->ping_id[slot] != m->seq) return dropped(link, PP_PHONE_DROP_MALFORMED, out_reason_or_null);
        const double sent = link->ping_sent[slot];
        const double rtt = now - sent;
        if (fabs(m->ts_ms - sent * 1e3) > 0.5 || rtt < 0.0 || rtt > 5.0)
            return dropped(link, PP_PHONE_DROP_MALFORMED, out_reason_or_null);
        link->ping_id[slot] = 0; /* a pong counts once */
        const uint32_t k = link->clock_head;
        link->clock_rtt[k] = rtt;
        link->clock_offset[k] = m->t_ms * 1e-3 - (sent + 0.5 * rtt);
        link->clock_head = (k + 1) % PP_PHONE_CLOCK_SAMPLES;
        if (link->clock_count < PP_PHONE_CLOCK_SAMPLES) link->clock_count++;
        clock_update(link);
        link->counters.pongs++;
        return PP_PHONE_EVENT_PONG;
    }
    /* pose */
    if (!link->hello || !link->synced) return dropped(link, PP_PHONE_DROP_UNSYNCED, out_reason_or_null);
    const double t_phone = m->t_ms * 1e-3;
    const double t_server = t_phone - link->offset_s;
    if (t_server < now - PP_PHONE_STALE_S || t_server > now + PP_PHONE_FUTURE_S)
        return dropped(link, PP_PHONE_DROP_STALE, out_reason_or_null);
    if (link->have_seq && (m->seq <= link->last_seq || !(t_phone > link->last_t_phone)))
        return dropped(link, PP_PHONE_DROP_ORDER, out_reason_or_null);
    const double prev_t = link->last_t_phone;
    const bool had = link->have_seq && link->pose_count > 0;
    link->have_seq = true;
    link->last_seq = m->seq;
    link->last_t_phone = t_phone;
    pp_phone_pose *p = &link->poses[link->pose_head];
    p->t_phone = t_phone;
    p->position = pp_v3((float)m->position[0], (float)m->position[1], (float)m->position[2]);
    p->orientation = pp_quat_normalize((pp_quat){(float)m->orientation[0], (float)m->orientation[1],
                                                 (float)m->orientation[2], (float)m->orientation[3]});
    p->touch = m->touch;
    link->pose_head = (link->pose_head + 1) % PP_PHONE_TIMELINE;
    if (link->pose_count < PP_PHONE_TIMELINE) link->pose_count++;
    /* arrival statistics: send interval (phone clock) and transit jitter */
    if (had) {
        double d = t_phone - prev_t;
        if (d > 0.1) d = 0.1;
        link->interval_s += 0.1 * (d - link->interval_s);
        link->rate_hz = link->interval_s > 0.0 ? 1.0 / link->interval_s : 0.0;
    }
    const double transit = now - t_server;
    if (!link->have_transit) {
        link->transit_mean_s = transit;
        link->jitter_s = 0.0;
        link->have_transit = true;
    } else {
        const double dev = fabs(transit - link->transit_mean_s);
        link->transit_mean_s += 0.05 * (transit - link->transit_mean_s);
        link->jitter_s += 0.1 * (dev - link->jitter_s);
    }
    link->last_arrival = now;
    link->released = false;
    if (!m->touch && link->latch) {
        link->latch = false;
        link->latch_t = t_phone;
    }
    link->counters.poses++;
    return PP_PHONE_EVENT_POSE;
}

static void force_release(pp_phone_link *link, uint64_t *counter) {
    if (!link->released && link->have_output && link->last_output.touch) (*counter)++;
    link->released = true;
    link->latch = true;
    link->last_output.touch = false;
}

void pp_phone_link_release(pp_phone_link *link) {
    force_release(link, &link->counters.releases_disconnect);
    link->last_arrival = -1.0;
}

static void write_out(const pp_phone_pose *p, pp_phone_sample *out) {
    out->position = p->position;
    out->orientation = p->orientation;
    out->touch = p->touch;
}

pp_phone_status pp_phone_link_sample(pp_phone_link *link, double now, pp_phone_sample *out,
                                     pp_phone_info *info_or_null) {
    pp_phone_info info;
    memset(&info, 0, sizeof info);
    const double jitter = link->jitter_s > PP_PHONE_MIN_JITTER_S ? link->jitter_s : PP_PHONE_MIN_JITTER_S;
    /* a quarter interval + one jitter (mean absolute deviation) of margin: under 20 +- 20 ms
     * Wi-Fi-like jitter this adds 13 ms (under a frame) at a jerk 15x below the newest
     * packet's; half an interval + 2 x jitter was smoother (jerk 212 against ~600 m/s^3) but
     * added 27 ms (1.6 frames): late packets are covered by the bounded extrapolation */
    double target = (link->transit_mean_s > 0.0 ? link->transit_mean_s : 0.0) + 0.25 * link->interval_s + jitter;
    if (target < PP_PHONE_MIN_DELAY_S) target = PP_PHONE_MIN_DELAY_S;
    if (target > PP_PHONE_MAX_DELAY_S) target = PP_PHONE_MAX_DELAY_S;
    /* the delay follows its target by at most PP_PHONE_DELAY_SLEW s per s, so the
     * timeline is read at a steady pace (a jumping delay would be a jumping stick) */
    double delay = target;
    if (link->have_delay && now > link->delay_time) {
        const double step = PP_PHONE_DELAY_SLEW * (now - link->delay_time);
        delay = link->delay_s;
        if (target > delay + step) delay += step;
        else if (target < delay - step) delay -= step;
        else delay = target;
    } else if (link->have_delay) {
        delay = link->delay_s;
    }
    link->delay_s = delay;
    link->delay_time = now;
    link->have_delay = true;
    info.delay_s = delay;
    if (link->pose_count == 0 && !link->have_output) {
        if (info_or_null) *info_or_null = info;
        return PP_PHONE_STATUS_NONE;
    }
    if (link->released || link->last_arrival < 0.0 || now - link->last_arrival > PP_PHONE_SILENCE_S) {
        if (!link->released) force_release(link, &link->counters.releases_silence);
        if (!link->have_output) {
            link->last_output = *pose_at(link, link->pose_count - 1);
            link->last_output.touch = false;
            link->have_output = true;
        }
        write_out(&link->last_output, out);
        info.latency_s = now - (link->last_output.t_phone - link->offset_s);
        info.extrapolated = true;
        if (info_or_null) *info_or_null = info;
        return PP_PHONE_STATUS_RELEASED;
    }
    const double t = now - delay + link->offset_s;
    const pp_phone_pose *newest = pose_at(link, link->pose_count - 1);
    pp_phone_pose r;
    if (t >= newest->t_phone) {
        /* a late packet: go on along the last velocity for at most one send interval (no
         * kink when it arrives a little late), then hold */
        r = *newest;
        info.extrapolated = true;
        if (link->pose_count >= 2) {
            const pp_phone_pose *prev = pose_at(link, link->pose_count - 2);
            const double span = newest->t_phone - prev->t_phone;
            double ahead = t - newest->t_phone;
            if (ahead > link->interval_s) ahead = link->interval_s;
            if (span > 1e-4 && span < 0.1 && prev->touch == newest->touch) {
                const float w = (float)(ahead / span);
                r.position = pp_v3_add(newest->position, pp_v3_scale(pp_v3_sub(newest->position, prev->position), w));
                r.t_phone = newest->t_phone + ahead;
            }
        }
    } else if (t <= pose_at(link, 0)->t_phone) {
        r = *pose_at(link, 0);
    } else {
        uint32_t i = link->pose_count - 1;
        while (i > 0 && pose_at(link, i - 1)->t_phone > t) --i;
        const pp_phone_pose *a = pose_at(link, i - 1), *b = pose_at(link, i);
        const float w = (float)((t - a->t_phone) / (b->t_phone - a->t_phone));
        r.t_phone = t;
        r.position = pp_v3_lerp(a->position, b->position, w);
        r.orientation = pp_quat_nlerp(a->orientation, b->orientation, w);
        r.touch = a->touch;
    }
    if (link->latch || r.t_phone < link->latch_t) r.touch = false;
    info.latency_s = now - (r.t_phone - link->offset_s);
    link->last_output = r;
    link->have_output = true;
    write_out(&r, out);
    if (info_or_null) *info_or_null = info;
    return PP_PHONE_STATUS_LIVE;
}
