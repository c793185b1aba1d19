/* pp_trace.h: phone traces, the recorded input of puppet-run (format: schemas/trace.md).
 *
 * Purpose
 *   A trace is the phone's pose stream as text, one sample per line:
 *     puppet-trace 1                      # header, the first line that is not a comment
 *     # time   px    py    pz    qx qy qz qw  touch
 *     0.000    0.0   1.2  -1.0   0  1  0  0   0
 *   Fields are separated by blanks; '#' starts a comment (whole line or trailing).
 *   Checked like code: a bad line fails the whole parse with "file:line:col: error: ..."
 *   pointing at the offending field.
 *     PP_ERR_PARSE    missing header, wrong field count, a field that is not a number,
 *                     touch other than 0/1, a line longer than PP_TRACE_MAX_LINE
 *     PP_ERR_VERSION  header version other than 1
 *     PP_ERR_CORRUPT  NaN/Inf anywhere, time not strictly increasing, a quaternion whose
 *                     norm is off by more than PP_TRACE_QUAT_TOLERANCE (norms within it
 *                     are renormalised: recording round-off), no samples at all
 *     PP_ERR_LIMIT    more than PP_TRACE_MAX_SAMPLES samples, a time beyond
 *                     +-PP_TRACE_MAX_TIME s, a span (last - first time) over PP_TRACE_MAX_SPAN s
 *   Numbers are decimal: hexadecimal floats (0x1p-1, which strtod reads) are refused.
 *     PP_ERR_IO       the file cannot be read
 *
 * Ownership: pp_trace owns its sample array (allocated with the given allocator, stored
 *   in the trace); pp_trace_free releases it. No global state; reentrant.
 *
 * Fixed-step replay: pp_trace_sample_at interpolates the trace at any time (position
 *   linear, orientation nlerp, touch of the sample at or before t), so puppet-run steps
 *   at a fixed dt whatever the recording rate, and the output does not depend on it.
 *
 * Usage
 *   pp_trace tr; pp_diag d = {0};
 *   if (pp_trace_load_file("speed_sweep.trace", NULL, &tr, &d) != PP_OK) puts(d.message);
 *   for (double t = tr.samples[0].time; t <= pp_trace_end(&tr); t += dt)
 *       { pp_phone_sample s; pp_trace_sample_at(&tr, t, &s); ... }
 *   pp_trace_free(&tr);
 */
#ifndef PP_TRACE_H
#define PP_TRACE_H

#include "pp_base.h"
#include "pp_stick.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_TRACE_FORMAT_VERSION 1
#define PP_TRACE_MAX_LINE 4096
#define PP_TRACE_MAX_SAMPLES (1u << 24)
#define PP_TRACE_QUAT_TOLERANCE 0.01f   /* accepted | |q| - 1 | */
#define PP_TRACE_MAX_TIME 1e6           /* |time| in seconds */
#define PP_TRACE_MAX_SPAN 86400.0       /* last - first time: one day */
#define PP_TRACE_MAX_STEPS (1u << 24)   /* fixed steps a replay may take (pp_trace_step_count) */

typedef struct pp_trace {
    uint32_t sample_count;
    pp_phone_sample *samples;          /* [sample_count], time strictly increasing */
    pp_allocator allocator_;
} pp_trace;

/* text need not be NUL-terminated; file names it in messages (NULL = "<memory>").
 * On failure *out is zeroed and nothing stays allocated. */
pp_result pp_trace_parse(const char *text, size_t size, const char *file,
                         const pp_allocator *allocator_or_null, pp_trace *out, pp_diag *diag);
pp_result pp_trace_load_file(const char *path, const pp_allocator *allocator_or_null, pp_trace *out,
                             pp_diag *diag);
void pp_trace_free(pp_trace *trace);

double pp_trace_start(const pp_trace *trace);
double pp_trace_end(const pp_trace *trace);

/* The number of fixed steps of dt seconds that replay the trace: floor(span / dt) + 1,
 * computed without an unchecked float-to-integer cast. PP_ERR_INVALID_ARGUMENT when dt is
 * not a positive finite number, PP_ERR_LIMIT (the diag names the count and the limit)
 * beyond PP_TRACE_MAX_STEPS. */
pp_result pp_trace_step_count(const pp_trace *trace, double dt, uint32_t *out_steps, pp_diag *diag);

/* The phone sample at time t (clamped to the trace's span), with out->time = t. */
void pp_trace_sample_at(const pp_trace *trace, double t, pp_phone_sample *out);

#ifdef __cplusplus
}
#endif
#endif /* PP_TRACE_H */
