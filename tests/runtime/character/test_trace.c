/* test_trace.c: the trace parser (schemas/trace.md): good traces, every kind of bad line
 * with its line:col, renormalisation, interpolation, the committed scenario traces. */
#include "pp_test.h"
#include "pp_trace.h"

#include <string.h>

static pp_result parse(const char *text, pp_trace *tr, pp_diag *d) {
    memset(d, 0, sizeof *d);
    return pp_trace_parse(text, strlen(text), "t.trace", NULL, tr, d);
}

static void test_good(void) {
    const char *text =
        "# a comment\n"
        "\n"
        "puppet-trace 1   # header\n"
        "0.0  0 1.2 -1   0 1 0 0   0\n"
        "  0.5\t0.1 1.2 -1   0 1 0 0   1   # trailing comment\r\n"
        "1.0 0.2 1.3 -0.9 0 0.99800 0 0 1\n";
    pp_trace tr;
    pp_diag d;
    PP_CHECK_EQ_INT(parse(text, &tr, &d), PP_OK);
    PP_CHECK_EQ_INT(tr.sample_count, 3);
    if (tr.sample_count != 3) return;
    PP_CHECK(!tr.samples[0].touch && tr.samples[1].touch);
    PP_CHECK_NEAR(tr.samples[1].position.x, 0.1, 1e-6);
    /* norm 0.998 is within tolerance: renormalised */
    PP_CHECK_NEAR(tr.samples[2].orientation.y, 1.0, 1e-6);
    PP_CHECK_NEAR(pp_trace_start(&tr), 0.0, 0);
    PP_CHECK_NEAR(pp_trace_end(&tr), 1.0, 0);
    pp_phone_sample s;
    pp_trace_sample_at(&tr, 0.25, &s);
    PP_CHECK_NEAR(s.position.x, 0.05, 1e-6);
    PP_CHECK(!s.touch);   /* touch of the sample at or before t */
    PP_CHECK_NEAR(s.time, 0.25, 0);
    pp_trace_sample_at(&tr, 0.75, &s);
    PP_CHECK_NEAR(s.position.y, 1.25, 1e-6);
    PP_CHECK(s.touch);
    pp_trace_sample_at(&tr, 5.0, &s);    /* clamped */
    PP_CHECK_NEAR(s.position.z, -0.9, 1e-6);
    pp_trace_free(&tr);
    PP_CHECK(tr.samples == NULL && tr.sample_count == 0);
}

typedef struct bad_case { const char *text; pp_result code; int line, col; const char *needle; } bad_case;

static void test_bad_lines(void) {
    static const bad_case cases[] = {
        {"", PP_ERR_PARSE, 1, 1, "header"},
        {"# only comments\n", PP_ERR_PARSE, 1, 1, "header"},
        {"0 0 0 0 0 0 0 1 0\n", PP_ERR_PARSE, 1, 1, "header"},
        {"puppet-trace 2\n", PP_ERR_VERSION, 1, 14, "format 2"},
        {"puppet-trace x\n", PP_ERR_PARSE, 1, 14, "integer"},
        {"puppet-trace 1\n", PP_ERR_CORRUPT, 1, 1, "no samples"},
        {"puppet-trace 1\n0 0 0 0 0 0 0 1\n", PP_ERR_PARSE, 2, 16, "8 fields"},
        {"puppet-trace 1\n0 0 0 0 0 0 0 1 0 7\n", PP_ERR_PARSE, 2, 19, "10 fields"},
        {"puppet-trace 1\n0 0 1.2.3 0 0 0 0 1 0\n", PP_ERR_PARSE, 2, 5, "'py'"},
        {"puppet-trace 1\n0 0 0 0 0 0 0 1 2\n", PP_ERR_PARSE, 2, 17, "touch"},
        {"puppet-trace 1\n0 0 0 0 0 0 0 1 0.5\n", PP_ERR_PARSE, 2, 17, "touch"},
        {"puppet-trace 1\n0 nan 0 0 0 0 0 1 0\n", PP_ERR_CORRUPT, 2, 3, "not finite"},
        {"puppet-trace 1\n0 0 0 0 0 0 0 1 0\n1 0 inf 0 0 0 0 1 0\n", PP_ERR_CORRUPT, 3, 5, "not finite"},
        {"puppet-trace 1\n0 0 0 1e9 0 0 0 1 0\n", PP_ERR_CORRUPT, 2, 7, "out of range"},
        {"puppet-trace 1\n0 0 0 0 0 0 0 1 0\n# c\n0 0 0 0 0 0 0 1 0\n", PP_ERR_CORRUPT, 4, 1, "does not increase"},
        {"puppet-trace 1\n1 0 0 0 0 0 0 1 0\n0.5 0 0 0 0 0 0 1 0\n", PP_ERR_CORRUPT, 3, 1, "does not increase"},
        {"puppet-trace 1\n0 0 0 0 0 0 0 0.5 0\n", PP_ERR_CORRUPT, 2, 9, "norm"},
        {"puppet-trace 1\n0 0 0 0 0 0 0 0 0\n", PP_ERR_CORRUPT, 2, 9, "norm"},
        /* issue 17: hexadecimal floats refused; times and spans bounded, with their position */
        {"puppet-trace 1\n0x1p-1 0 0 0 0 0 0 1 0\n", PP_ERR_PARSE, 2, 1, "not a decimal number: '0x1p-1'"},
        {"puppet-trace 1\n0 0 0 0 0 0 0 1 0\n1e15 0 0 0 0 0 0 1 0\n", PP_ERR_LIMIT, 3, 1,
         "time 1e+15 s is beyond the limit of +-1e+06 s"},
        {"puppet-trace 1\n0 0 0 0 0 0 0 1 0\n 86400.5 0 0 0 0 0 0 1 0\n", PP_ERR_LIMIT, 3, 2,
         "more than the limit of 86400 s per trace"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        pp_trace tr;
        pp_diag d;
        pp_result r = parse(cases[i].text, &tr, &d);
        PP_CHECK_MSG(r == cases[i].code, "case %zu: %s, expected %s (%s)", i, pp_result_name(r),
                     pp_result_name(cases[i].code), d.message);
        PP_CHECK_MSG(d.line == cases[i].line && d.col == cases[i].col, "case %zu: at %d:%d, expected %d:%d (%s)", i,
                     d.line, d.col, cases[i].line, cases[i].col, d.message);
        PP_CHECK_MSG(strstr(d.message, cases[i].needle) != NULL, "case %zu: message '%s' lacks '%s'", i, d.message,
                     cases[i].needle);
        PP_CHECK_MSG(strncmp(d.message, "t.trace:", 8) == 0, "case %zu: message not positioned: %s", i, d.message);
        PP_CHECK(tr.samples == NULL && tr.sample_count == 0);
    }
    /* an embedded NUL byte */
    const char nul[] = "puppet-trace 1\n0 0 0\0 0 0 0 0 1 0\n";
    pp_trace tr;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_trace_parse(nul, sizeof nul - 1, "t.trace", NULL, &tr, &d), PP_ERR_PARSE);
    PP_CHECK_EQ_INT(d.line, 2);
    /* too long a line */
    static char longline[PP_TRACE_MAX_LINE + 64];
    memset(longline, ' ', sizeof longline);
    memcpy(longline, "puppet-trace 1\n", 15);
    longline[sizeof longline - 1] = '\n';
    PP_CHECK_EQ_INT(pp_trace_parse(longline, sizeof longline, "t.trace", NULL, &tr, &d), PP_ERR_PARSE);
    PP_CHECK_EQ_INT(d.line, 2);
}

/* The findings of issue 17 (tests/runtime/character/data/): a two-sample trace spanning
 * 1e12 s (6e13 replay steps, never ended) and times of -1e300 (a float-to-integer overflow
 * when counting steps) are refused at the offending time; the step count is checked. */
static void test_fuzz_findings(void) {
    static const struct { const char *file; int line; const char *says; } cases[] = {
        {"trace_long_span_hang.trace", 3, "time 1e+12 s is beyond the limit"},
        {"trace_span_cast_ub.trace", 2, "time -1e+300 s is beyond the limit"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char path[512];
        snprintf(path, sizeof path, "%s/tests/fuzz/corpus/trace/%s", PP_SOURCE_DIR, cases[i].file);
        pp_trace tr;
        pp_diag d = {0};
        PP_CHECK_EQ_INT(pp_trace_load_file(path, NULL, &tr, &d), PP_ERR_LIMIT);
        PP_CHECK_MSG(d.line == cases[i].line && d.col == 1, "%s: at %d:%d (%s)", cases[i].file, d.line, d.col, d.message);
        PP_CHECK_MSG(strstr(d.message, cases[i].says) != NULL, "%s", d.message);
    }
    /* the longest trace accepted still replays in a bounded number of steps */
    pp_trace tr;
    pp_diag d;
    PP_CHECK_EQ_INT(parse("puppet-trace 1\n-1e6 0 0 0 0 0 0 1 0\n-913600 0 0 0 0 0 0 1 0\n", &tr, &d), PP_OK);
    uint32_t steps = 0;
    PP_CHECK_EQ_INT(pp_trace_step_count(&tr, 0.5, &steps, &d), PP_OK);
    PP_CHECK_EQ_INT(steps, 86400u * 2u + 1u);
    PP_CHECK_EQ_INT(pp_trace_step_count(&tr, 1e-3, &steps, &d), PP_ERR_LIMIT);
    PP_CHECK_MSG(strstr(d.message, "more than the limit of 16777216") != NULL, "%s", d.message);
    PP_CHECK_EQ_INT(steps, 0);
    PP_CHECK_EQ_INT(pp_trace_step_count(&tr, 0.0, &steps, &d), PP_ERR_INVALID_ARGUMENT);
    pp_trace_free(&tr);
}

static void test_missing_file(void) {
    pp_trace tr;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_trace_load_file("/nonexistent/x.trace", NULL, &tr, &d), PP_ERR_IO);
    PP_CHECK(strstr(d.message, "/nonexistent/x.trace") != NULL);
}

static void test_committed_traces(void) {
    static const char *const names[] = {"speed_sweep", "crouched_walk", "beyond_run", "jump_valid", "jump_turn",
                                        "jump_rise_twice", "jump_stop", "lift_hold", "drop_get_up"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        char path[512];
        snprintf(path, sizeof path, "%s/content/puppet/traces/%s.trace", PP_SOURCE_DIR, names[i]);
        pp_trace tr;
        pp_diag d = {0};
        pp_result r = pp_trace_load_file(path, NULL, &tr, &d);
        PP_CHECK_MSG(r == PP_OK, "%s: %s", names[i], d.message);
        if (r != PP_OK) continue;
        PP_CHECK(tr.sample_count > 60);
        PP_CHECK(pp_trace_end(&tr) - pp_trace_start(&tr) > 5.0);
        pp_trace_free(&tr);
    }
}

int main(void) {
    PP_RUN(test_good);
    PP_RUN(test_bad_lines);
    PP_RUN(test_missing_file);
    PP_RUN(test_fuzz_findings);
    PP_RUN(test_committed_traces);
    return pp_test_finish();
}
