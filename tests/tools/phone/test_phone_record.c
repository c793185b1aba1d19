/* test_phone_record.c: what the live viewer feeds the runtime is what puppet-run computes
 * from the recorded trace at the same step, bit for bit (tools/phone/pp_phone_record.h). */
#include "pp_phone_record.h"
#include "pp_test.h"
#include "pp_trace.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static bool same_bits(const pp_phone_sample *a, const pp_phone_sample *b) {
    return !memcmp(&a->position, &b->position, sizeof a->position) &&
           !memcmp(&a->orientation, &b->orientation, sizeof a->orientation) && a->touch == b->touch &&
           a->time == b->time;
}

static void test_live_equals_replay(void) {
    pp_phone_record rec;
    pp_phone_record_init(&rec);
    enum { N = 500 };
    static pp_phone_sample fed[N];
    for (int k = 0; k < N; ++k) {
        pp_phone_sample s;
        memset(&s, 0, sizeof s);
        const float a = 0.01f * (float)k;
        /* values that round to -0, irrational quaternions, touch toggling */
        s.position = pp_v3(-0.000001f * (float)(k % 3), 1.2f + 0.1f * sinf(a), -1.0f + 0.37f * a);
        s.orientation = pp_quat_normalize((pp_quat){0.05f * sinf(3 * a), 0.99f, -0.0000001f, 0.1f * cosf(a)});
        s.touch = (k / 50) % 2 == 1;
        PP_CHECK(pp_phone_record_step(&rec, &s, &fed[k], NULL) == PP_OK);
        PP_CHECK(fed[k].time == k / 64.0);
    }
    char *body = pp_phone_record_text(&rec);
    PP_CHECK(body != NULL);
    size_t n = strlen(body);
    char *doc = (char *)malloc(n + 32);
    memcpy(doc, "puppet-trace 1\n", 15);
    memcpy(doc + 15, body, n + 1);
    pp_trace tr;
    pp_diag d;
    memset(&d, 0, sizeof d);
    PP_CHECK(pp_trace_parse(doc, n + 15, "rec", NULL, &tr, &d) == PP_OK);
    PP_CHECK(tr.sample_count == N + 1);
    /* puppet-run --dt 0.015625: step k at t0 + k * dt */
    const double dt = 0.015625, t0 = pp_trace_start(&tr);
    int differ = 0;
    for (int k = 0; k < N; ++k) {
        pp_phone_sample r;
        pp_trace_sample_at(&tr, t0 + (double)k * dt, &r);
        if (!same_bits(&r, &fed[k])) ++differ;
    }
    PP_CHECK_MSG(differ == 0, "%d of %d steps differ from the replay", differ, N);
    PP_CHECK(floor((pp_trace_end(&tr) - t0) / dt) + 1 == N + 1);
    pp_trace_free(&tr);
    free(doc);
    free(body);
    /* a NaN sample is refused and not recorded */
    pp_phone_sample bad = fed[0], out;
    bad.position.x = NAN;
    PP_CHECK(pp_phone_record_step(&rec, &bad, &out, NULL) != PP_OK);
    PP_CHECK(rec.steps == N);
    pp_phone_record_free(&rec);
}

int main(void) {
    PP_RUN(test_live_equals_replay);
    return pp_test_finish();
}
