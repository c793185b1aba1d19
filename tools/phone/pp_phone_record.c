/* pp_phone_record.c: see pp_phone_record.h. */
#include "pp_phone_record.h"

#include "pp_math.h"
#include "pp_trace.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void pp_phone_record_init(pp_phone_record *rec) { memset(rec, 0, sizeof *rec); }

void pp_phone_record_free(pp_phone_record *rec) {
    free(rec->text);
    memset(rec, 0, sizeof *rec);
}

/* one number with a fixed number of decimals; a value that rounds to zero is "0.000..." */
static int put(char *b, size_t cap, int decimals, double v) {
    int n = snprintf(b, cap, "%.*f", decimals, v);
    if (n > 0 && b[0] == '-') {
        bool zero = true;
        for (int i = 1; i < n; ++i)
            if (b[i] != '0' && b[i] != '.') zero = false;
        if (zero) n = snprintf(b, cap, "%.*f", decimals, 0.0);
    }
    return n;
}

static size_t line_for(char *b, size_t cap, double t, const pp_phone_sample *s) {
    const double v[8] = {t,
                         (double)s->position.x,
                         (double)s->position.y,
                         (double)s->position.z,
                         (double)s->orientation.x,
                         (double)s->orientation.y,
                         (double)s->orientation.z,
                         (double)s->orientation.w};
    static const int dec[8] = {6, 5, 5, 5, 6, 6, 6, 6};
    size_t used = 0;
    for (int i = 0; i < 8; ++i) {
        int n = put(b + used, cap - used, dec[i], v[i]);
        if (n <= 0 || (size_t)n + 2 >= cap - used) return 0;
        used += (size_t)n;
        b[used++] = ' ';
    }
    int n = snprintf(b + used, cap - used, "%d\n", s->touch ? 1 : 0);
    if (n <= 0 || (size_t)n >= cap - used) return 0;
    return used + (size_t)n;
}

static bool append(pp_phone_record *rec, const char *line, size_t n) {
    if (rec->len + n + 1 > rec->cap) {
        size_t cap = rec->cap ? rec->cap * 2 : 65536;
        while (cap < rec->len + n + 1) cap *= 2;
        char *t = (char *)realloc(rec->text, cap);
        if (!t) return false;
        rec->text = t;
        rec->cap = cap;
    }
    memcpy(rec->text + rec->len, line, n);
    rec->len += n;
    rec->text[rec->len] = '\0';
    return true;
}

pp_result pp_phone_record_step(pp_phone_record *rec, const pp_phone_sample *sample, pp_phone_sample *out,
                               pp_diag *diag) {
    const double t = (double)rec->steps * PP_PHONE_RECORD_DT;
    char line[256];
    char doc[300];
    size_t n = line_for(line, sizeof line, t, sample);
    if (n == 0) return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "phone sample does not fit a trace line");
    int dn = snprintf(doc, sizeof doc, "puppet-trace 1\n%s", line);
    pp_trace one;
    memset(&one, 0, sizeof one);
    pp_result r = pp_trace_parse(doc, (size_t)dn, "phone", NULL, &one, diag);
    if (r != PP_OK) return r;
    const pp_phone_sample a = one.samples[0];
    pp_trace_free(&one);
    /* what pp_trace_sample_at gives at t = a.time: step 0 clamps to the first sample,
     * later steps interpolate a with the next sample at weight 0 */
    *out = a;
    out->time = t;
    if (rec->steps > 0) {
        out->position = pp_v3_lerp(a.position, a.position, 0.0f);
        out->orientation = pp_quat_nlerp(a.orientation, a.orientation, 0.0f);
    }
    rec->last = a;
    rec->steps++;
    if (!rec->oom && !append(rec, line, n)) {
        rec->oom = true;
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "recording stopped: out of memory");
    }
    return PP_OK;
}

char *pp_phone_record_text(const pp_phone_record *rec) {
    if (!rec->steps || rec->oom || !rec->text) return NULL;
    char hold[256];
    size_t hn = line_for(hold, sizeof hold, (double)rec->steps * PP_PHONE_RECORD_DT, &rec->last);
    char *t = (char *)malloc(rec->len + hn + 1);
    if (!t) return NULL;
    memcpy(t, rec->text, rec->len);
    memcpy(t + rec->len, hold, hn);
    t[rec->len + hn] = '\0';
    return t;
}
