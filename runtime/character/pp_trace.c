/* pp_trace.c: parsing phone traces (see pp_trace.h, schemas/trace.md). */
#include "pp_trace.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FIELD_COUNT 9

typedef struct parser {
    const char *file;
    pp_diag *diag;
    int line;
} parser;

static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/* Parses one field [s, e) as a double. Returns false when it is not a number. */
static bool parse_number(const char *s, const char *e, double *out) {
    char buf[64];
    size_t n = (size_t)(e - s);
    if (n == 0 || n >= sizeof buf) return false;
    memcpy(buf, s, n);
    buf[n] = '\0';
    /* decimal only: strtod also takes hexadecimal floats (0x1p-1) */
    if (strpbrk(buf, "xX")) return false;
    char *end = NULL;
    errno = 0;
    double v = strtod(buf, &end);
    if (end != buf + n) return false;
    *out = v;
    return true;
}

static pp_result grow(const pp_allocator *a, pp_phone_sample **samples, uint32_t *cap, uint32_t need) {
    if (need <= *cap) return PP_OK;
    uint32_t ncap = *cap ? *cap : 256u;
    while (ncap < need) ncap = ncap > PP_TRACE_MAX_SAMPLES / 2 ? PP_TRACE_MAX_SAMPLES : ncap * 2u;
    size_t bytes;
    if (!pp_size_mul(ncap, sizeof **samples, &bytes)) return PP_ERR_OUT_OF_MEMORY;
    pp_phone_sample *n = (pp_phone_sample *)pp_alloc(a, bytes, 8);
    if (!n) return PP_ERR_OUT_OF_MEMORY;
    if (*samples) {
        memcpy(n, *samples, (size_t)*cap * sizeof **samples);
        pp_free(a, *samples);
    }
    *samples = n;
    *cap = ncap;
    return PP_OK;
}

pp_result pp_trace_parse(const char *text, size_t size, const char *file,
                         const pp_allocator *allocator_or_null, pp_trace *out, pp_diag *diag) {
    static const char *const names[FIELD_COUNT] = {"time", "px", "py", "pz", "qx", "qy", "qz", "qw", "touch"};
    memset(out, 0, sizeof *out);
    pp_allocator a = pp_allocator_resolve(allocator_or_null);
    parser ps = {file ? file : "<memory>", diag, 0};
    pp_phone_sample *samples = NULL;
    uint32_t count = 0, cap = 0;
    bool header = false;
    pp_result r = PP_OK;
    size_t pos = 0;
    if (!text && size) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, ps.file, 0, 0, "no text");
    while (pos < size && r == PP_OK) {
        size_t eol = pos;
        while (eol < size && text[eol] != '\n') ++eol;
        ps.line++;
        const char *line = text + pos;
        size_t len = eol - pos;
        pos = eol < size ? eol + 1 : eol;
        if (len > PP_TRACE_MAX_LINE) {
            r = pp_diag_set(diag, PP_ERR_PARSE, ps.file, ps.line, PP_TRACE_MAX_LINE + 1,
                            "line longer than %d characters", PP_TRACE_MAX_LINE);
            break;
        }
        /* cut the comment */
        for (size_t i = 0; i < len; ++i)
            if (line[i] == '#') { len = i; break; }
        /* split into fields */
        const char *fs[FIELD_COUNT + 1], *fe[FIELD_COUNT + 1];
        int nf = 0;
        size_t i = 0;
        bool bad_char = false;
        size_t bad_at = 0;
        while (i < len) {
            while (i < len && is_blank(line[i])) ++i;
            if (i >= len) break;
            size_t s = i;
            while (i < len && !is_blank(line[i])) {
                if (line[i] == '\0' && !bad_char) { bad_char = true; bad_at = i; }
                ++i;
            }
            if (nf <= FIELD_COUNT) { fs[nf] = line + s; fe[nf] = line + i; }
            ++nf;
        }
        if (nf == 0) continue;
        if (bad_char) {
            r = pp_diag_set(diag, PP_ERR_PARSE, ps.file, ps.line, (int)bad_at + 1, "NUL byte in the trace");
            break;
        }
        if (!header) {
            int col = (int)(fs[0] - line) + 1;
            if (nf != 2 || (size_t)(fe[0] - fs[0]) != 12 || memcmp(fs[0], "puppet-trace", 12) != 0) {
                r = pp_diag_set(diag, PP_ERR_PARSE, ps.file, ps.line, col,
                                "expected the header 'puppet-trace %d' before the first sample",
                                PP_TRACE_FORMAT_VERSION);
                break;
            }
            double v;
            if (!parse_number(fs[1], fe[1], &v) || v != floor(v)) {
                r = pp_diag_set(diag, PP_ERR_PARSE, ps.file, ps.line, (int)(fs[1] - line) + 1,
                                "header version must be an integer");
                break;
            }
            if (v != PP_TRACE_FORMAT_VERSION) {
                r = pp_diag_set(diag, PP_ERR_VERSION, ps.file, ps.line, (int)(fs[1] - line) + 1,
                                "trace format %g, this build reads %d", v, PP_TRACE_FORMAT_VERSION);
                break;
            }
            header = true;
            continue;
        }
        if (nf != FIELD_COUNT) {
            int col = nf > FIELD_COUNT ? (int)(fs[FIELD_COUNT] - line) + 1 : (int)len + 1;
            r = pp_diag_set(diag, PP_ERR_PARSE, ps.file, ps.line, col,
                            "%d fields, a sample has %d: time px py pz qx qy qz qw touch", nf, FIELD_COUNT);
            break;
        }
        double v[FIELD_COUNT];
        for (int k = 0; k < FIELD_COUNT && r == PP_OK; ++k) {
            int col = (int)(fs[k] - line) + 1;
            if (!parse_number(fs[k], fe[k], &v[k]))
                r = pp_diag_set(diag, PP_ERR_PARSE, ps.file, ps.line, col, "field '%s' is not a decimal number: '%.*s'",
                                names[k], (int)(fe[k] - fs[k] > 40 ? 40 : fe[k] - fs[k]), fs[k]);
            else if (!isfinite(v[k]))
                r = pp_diag_set(diag, PP_ERR_CORRUPT, ps.file, ps.line, col, "field '%s' is not finite", names[k]);
            else if (k == 0 && fabs(v[k]) > PP_TRACE_MAX_TIME)
                r = pp_diag_set(diag, PP_ERR_LIMIT, ps.file, ps.line, col,
                                "time %.9g s is beyond the limit of +-%g s (PP_TRACE_MAX_TIME)", v[k],
                                PP_TRACE_MAX_TIME);
            else if (k > 0 && k < 8 && fabs(v[k]) > 1e6)
                r = pp_diag_set(diag, PP_ERR_CORRUPT, ps.file, ps.line, col, "field '%s' is %.9g, out of range (|x| > 1e6)",
                                names[k], v[k]);
            else if (k == 8 && v[k] != 0.0 && v[k] != 1.0)
                r = pp_diag_set(diag, PP_ERR_PARSE, ps.file, ps.line, col, "touch must be 0 or 1, got '%.*s'",
                                (int)(fe[k] - fs[k] > 40 ? 40 : fe[k] - fs[k]), fs[k]);
        }
        if (r != PP_OK) break;
        if (count > 0 && !(v[0] > samples[count - 1].time)) {
            r = pp_diag_set(diag, PP_ERR_CORRUPT, ps.file, ps.line, (int)(fs[0] - line) + 1,
                            "time %.9g does not increase (previous sample at %.9g)", v[0],
                            samples[count - 1].time);
            break;
        }
        if (count > 0 && v[0] - samples[0].time > PP_TRACE_MAX_SPAN) {
            r = pp_diag_set(diag, PP_ERR_LIMIT, ps.file, ps.line, (int)(fs[0] - line) + 1,
                            "time %.9g s is %.9g s after the first sample, more than the limit of %g s per trace "
                            "(PP_TRACE_MAX_SPAN)", v[0], v[0] - samples[0].time, PP_TRACE_MAX_SPAN);
            break;
        }
        double qn = sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
        if (fabs(qn - 1.0) > PP_TRACE_QUAT_TOLERANCE) {
            r = pp_diag_set(diag, PP_ERR_CORRUPT, ps.file, ps.line, (int)(fs[4] - line) + 1,
                            "orientation quaternion has norm %.6g, expected 1 (+-%.2g)", qn,
                            (double)PP_TRACE_QUAT_TOLERANCE);
            break;
        }
        if (count >= PP_TRACE_MAX_SAMPLES) {
            r = pp_diag_set(diag, PP_ERR_LIMIT, ps.file, ps.line, 1, "more than %u samples",
                            PP_TRACE_MAX_SAMPLES);
            break;
        }
        if (grow(&a, &samples, &cap, count + 1) != PP_OK) {
            r = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, ps.file, ps.line, 1, "out of memory");
            break;
        }
        pp_phone_sample *s = &samples[count++];
        s->time = v[0];
        s->position = pp_v3((float)v[1], (float)v[2], (float)v[3]);
        s->orientation.x = (float)(v[4] / qn);
        s->orientation.y = (float)(v[5] / qn);
        s->orientation.z = (float)(v[6] / qn);
        s->orientation.w = (float)(v[7] / qn);
        s->touch = v[8] != 0.0;
    }
    if (r == PP_OK && !header)
        r = pp_diag_set(diag, PP_ERR_PARSE, ps.file, ps.line > 0 ? ps.line : 1, 1,
                        "empty trace: expected the header 'puppet-trace %d'", PP_TRACE_FORMAT_VERSION);
    else if (r == PP_OK && count == 0)
        r = pp_diag_set(diag, PP_ERR_CORRUPT, ps.file, ps.line, 1, "the trace has no samples");
    if (r != PP_OK) {
        pp_free(&a, samples);
        return r;
    }
    out->samples = samples;
    out->sample_count = count;
    out->allocator_ = a;
    return PP_OK;
}

pp_result pp_trace_load_file(const char *path, const pp_allocator *allocator_or_null, pp_trace *out,
                             pp_diag *diag) {
    memset(out, 0, sizeof *out);
    pp_allocator a = pp_allocator_resolve(allocator_or_null);
    FILE *f = fopen(path, "rb");
    if (!f) return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "cannot open: %s", strerror(errno));
    size_t cap = 1u << 16, len = 0;
    char *buf = (char *)pp_alloc(&a, cap, 8);
    pp_result r = buf ? PP_OK : PP_ERR_OUT_OF_MEMORY;
    while (r == PP_OK) {
        if (len == cap) {
            if (cap >= ((size_t)1 << 31)) { r = PP_ERR_LIMIT; break; }
            char *n = (char *)pp_alloc(&a, cap * 2, 8);
            if (!n) { r = PP_ERR_OUT_OF_MEMORY; break; }
            memcpy(n, buf, len);
            pp_free(&a, buf);
            buf = n;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0) {
            if (ferror(f)) r = PP_ERR_IO;
            break;
        }
    }
    fclose(f);
    if (r != PP_OK) {
        pp_free(&a, buf);
        return pp_diag_set(diag, r, path, 0, 0, "%s", r == PP_ERR_IO ? "read failed" : "file too large for memory");
    }
    r = pp_trace_parse(buf, len, path, &a, out, diag);
    pp_free(&a, buf);
    return r;
}

void pp_trace_free(pp_trace *trace) {
    if (!trace) return;
    pp_free(&trace->allocator_, trace->samples);
    memset(trace, 0, sizeof *trace);
}

double pp_trace_start(const pp_trace *trace) { return trace->sample_count ? trace->samples[0].time : 0.0; }
double pp_trace_end(const pp_trace *trace) {
    return trace->sample_count ? trace->samples[trace->sample_count - 1].time : 0.0;
}

pp_result pp_trace_step_count(const pp_trace *trace, double dt, uint32_t *out_steps, pp_diag *diag) {
    *out_steps = 0;
    if (!(dt > 0.0) || !isfinite(dt))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "time step %g s must be positive and finite", dt);
    const double span = pp_trace_end(trace) - pp_trace_start(trace);
    const double n = floor(span / dt);  /* span >= 0 and finite for a parsed trace */
    if (!(n >= 0.0) || !(n < (double)PP_TRACE_MAX_STEPS))
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0,
                           "a %.9g s trace in steps of %g s takes %.6g steps, more than the limit of %u "
                           "(PP_TRACE_MAX_STEPS): use a larger step or a shorter trace",
                           span, dt, n + 1.0, PP_TRACE_MAX_STEPS);
    *out_steps = (uint32_t)n + 1u;
    return PP_OK;
}

void pp_trace_sample_at(const pp_trace *trace, double t, pp_phone_sample *out) {
    const uint32_t n = trace->sample_count;
    if (n == 0) {
        memset(out, 0, sizeof *out);
        out->orientation = pp_quat_identity();
        out->time = t;
        return;
    }
    const pp_phone_sample *s = trace->samples;
    if (!(t > s[0].time)) { *out = s[0]; out->time = t; return; }
    if (t >= s[n - 1].time) { *out = s[n - 1]; out->time = t; return; }
    /* binary search: last sample with time <= t */
    uint32_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (s[mid].time <= t) lo = mid; else hi = mid;
    }
    const pp_phone_sample *a = &s[lo], *b = &s[hi];
    float w = (float)((t - a->time) / (b->time - a->time));
    out->time = t;
    out->position = pp_v3_lerp(a->position, b->position, w);
    out->orientation = pp_quat_nlerp(a->orientation, b->orientation, w);
    out->touch = a->touch;
}
