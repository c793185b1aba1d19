/* pp_phone_record.h: the live phone session as a trace that puppet-run replays exactly.
 *
 * Purpose
 *   The viewer in phone mode steps the runtime at a fixed PP_PHONE_RECORD_DT = 1/64 s
 *   (exact in binary and in 6 decimals). Each step's phone sample goes through
 *   pp_phone_record_step: it is written as one trace line (schemas/trace.md; time k/64 with
 *   6 decimals, position 5, quaternion 6, never "-0") and parsed back by the runtime's own
 *   trace parser, and the sample handed to the runtime is the one that
 *   `puppet-run --trace T --dt 0.015625` computes at that step from the same text
 *   (pp_trace_sample_at: the first step takes the sample as parsed, later steps its
 *   nlerp with the next at weight 0). pp_phone_record_text closes the trace with one hold
 *   sample a step after the last, so every live step k is replayed as step k: the live
 *   frames equal the first sample_count frames of the replay bit for bit.
 *
 * Ownership: caller-owned struct; the text grows with realloc (libc) and is freed by
 *   pp_phone_record_free. Not the runtime: a tool may allocate per step.
 */
#ifndef PP_PHONE_RECORD_H
#define PP_PHONE_RECORD_H

#include "pp_base.h"
#include "pp_stick.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define PP_PHONE_RECORD_DT (1.0 / 64.0)

typedef struct pp_phone_record {
    char *text;                /* trace body lines (no header), NUL-terminated */
    size_t len, cap;
    uint64_t steps;            /* samples so far; the next one is at steps / 64 s */
    pp_phone_sample last;      /* the last quantised sample (as parsed) */
    bool oom;
} pp_phone_record;

void pp_phone_record_init(pp_phone_record *rec);
void pp_phone_record_free(pp_phone_record *rec);

/* Quantises sample (position, orientation, touch; its time is ignored) at the next step's
 * time and writes what the runtime must get into *out (time = steps / 64 s). PP_ERR_CORRUPT
 * when the sample does not make a valid trace line (non-finite: the caller must not feed
 * it), PP_ERR_OUT_OF_MEMORY when the text cannot grow (out is still valid). */
pp_result pp_phone_record_step(pp_phone_record *rec, const pp_phone_sample *sample, pp_phone_sample *out,
                               pp_diag *diag);

/* The trace body (the lines and the closing hold sample; write it with
 * pp_view_trace_write, which adds the header), malloc'd, caller frees; NULL with no step
 * or out of memory. */
char *pp_phone_record_text(const pp_phone_record *rec);

#ifdef __cplusplus
}
#endif
#endif
