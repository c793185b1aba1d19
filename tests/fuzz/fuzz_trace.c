/* fuzz_trace.c: libFuzzer harness of the phone trace parser (pp_trace): parse, then
 * the step count a replay would take (bounded by PP_TRACE_MAX_STEPS) and interpolation at
 * the ends, inside and outside the span. Run: scripts/fuzz.sh build-fuzz 60. */
#include "pp_trace.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static volatile float sink;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    pp_trace tr;
    pp_diag diag = {0};
    pp_result r = pp_trace_parse((const char *)data, size, "fuzz.trace", NULL, &tr, &diag);
    if (r != PP_OK) {
        if (diag.message[0] == '\0' || diag.code != r || tr.samples) abort();
        return 0;
    }
    const double t0 = pp_trace_start(&tr), t1 = pp_trace_end(&tr);
    if (!(t1 >= t0) || !isfinite(t0) || !isfinite(t1) || fabs(t0) > PP_TRACE_MAX_TIME || t1 - t0 > PP_TRACE_MAX_SPAN)
        abort(); /* the documented limits hold for whatever parses */
    uint32_t steps = 0;
    if (pp_trace_step_count(&tr, 1.0 / 60.0, &steps, &diag) == PP_OK && (steps == 0 || steps > PP_TRACE_MAX_STEPS))
        abort();
    const double probes[] = {t0 - 1.0, t0, (t0 + t1) * 0.5, t1, t1 + 1.0};
    for (size_t k = 0; k < sizeof probes / sizeof probes[0]; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, probes[k], &s);
        sink += s.position.x + s.orientation.w + (float)s.touch;
    }
    for (uint32_t i = 0; i < tr.sample_count && i < 64; ++i) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, tr.samples[i].time, &s);
        sink += s.position.y;
    }
    pp_trace_free(&tr);
    return 0;
}
