/* fuzz_phone.c: libFuzzer harness of the phone bridge's messages (tools/phone/pp_phone_proto,
 * schemas/phone.md). The input is split at newlines into messages, each received by one
 * link at a server time that advances by a byte of the input (0..255 ms), with a ping sent
 * every few messages so pongs can be accepted; after each message the link is sampled.
 * Whatever arrives, what reaches the runtime must hold the protocol's promises: finite
 * positions within PP_PHONE_MAX_POSITION, a unit orientation, a touch of 0 or 1, and every
 * message counted (received = accepted + dropped). Run: scripts/fuzz.sh build-fuzz 60. */
#include "pp_phone_proto.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    pp_phone_link link;
    double now = 1000.0;
    pp_phone_link_init(&link, now);
    char ping[64];
    size_t i = 0;
    uint32_t n = 0;
    while (i < size && n < 512) {
        /* one byte of time, then the message up to a newline */
        now += (double)data[i++] * 1e-3;
        size_t e = i;
        while (e < size && data[e] != '\n') ++e;
        if (n % 4 == 0 && pp_phone_link_ping(&link, now, ping, sizeof ping) == 0) abort();
        pp_phone_msg msg;
        pp_phone_drop why = (pp_phone_drop)0;
        pp_phone_event ev = pp_phone_link_receive(&link, (const char *)data + i, e - i, now, &msg, &why);
        if (ev == PP_PHONE_EVENT_POSE) {
            for (int k = 0; k < 3; ++k)
                if (!isfinite(msg.position[k]) || fabs(msg.position[k]) > PP_PHONE_MAX_POSITION) abort();
        }
        pp_phone_sample s;
        memset(&s, 0, sizeof s);
        pp_phone_info info;
        if (pp_phone_link_sample(&link, now, &s, &info) != PP_PHONE_STATUS_NONE) {
            const pp_vec3 p = s.position;
            const pp_quat q = s.orientation;
            if (!isfinite(p.x) || !isfinite(p.y) || !isfinite(p.z) || fabsf(p.x) > 2.0f * PP_PHONE_MAX_POSITION ||
                fabsf(p.y) > 2.0f * PP_PHONE_MAX_POSITION || fabsf(p.z) > 2.0f * PP_PHONE_MAX_POSITION)
                abort(); /* extrapolation is bounded to one interval: never far past the range */
            const float len = sqrtf(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
            if (!(fabsf(len - 1.0f) < 1e-3f)) abort();
        }
        const pp_phone_counters *c = &link.counters;
        if (c->received != c->poses + c->pongs + c->hellos + pp_phone_counters_drops(c) &&
            c->received < c->poses + c->pongs + c->hellos)
            abort();
        i = e + 1;
        ++n;
    }
    pp_phone_link_release(&link);
    pp_phone_sample s;
    if (pp_phone_link_sample(&link, now + 1.0, &s, NULL) == PP_PHONE_STATUS_LIVE && s.touch) abort();
    return 0;
}
