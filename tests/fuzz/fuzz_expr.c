/* fuzz_expr.c: libFuzzer harness of the condition language (pp_expr): compile the input
 * against a variable table (numbers, bools, constants), evaluate what compiles on a few
 * contexts (zeros, negatives, huge values, NaN). Every failure must explain itself.
 * Run: scripts/fuzz.sh build-fuzz 60 (seeds: tests/fuzz/corpus/expr/). */
#include "pp_expr.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static volatile float sink;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static const pp_expr_var vars[] = {
        {"stick_speed", PP_EXPR_NUMBER, 0, 0.0f}, {"stick_height", PP_EXPR_NUMBER, 1, 0.0f},
        {"held", PP_EXPR_BOOL, 2, 0.0f},          {"touch", PP_EXPR_BOOL, 3, 0.0f},
        {"run_speed", PP_EXPR_NUMBER, -1, 2.5f},  {"enabled", PP_EXPR_BOOL, -1, 1.0f},
    };
    pp_expr_compile_desc d;
    memset(&d, 0, sizeof d);
    d.text = (const char *)data;
    d.length = size;
    d.vars = vars;
    d.var_count = (uint32_t)(sizeof vars / sizeof vars[0]);
    d.slot_count = 4;
    d.expect = PP_EXPR_ANY;
    d.file = "fuzz.yaml";
    d.line = 3;
    d.col = 9;
    pp_expr_op code[256];
    uint32_t n = 0;
    pp_expr_type type = PP_EXPR_ANY;
    pp_diag diag = {0};
    if (size == 0) return 0; /* length 0 means "NUL-terminated" */
    pp_result r = pp_expr_compile(&d, code, 256, &n, &type, &diag);
    if (r == PP_OK) {
        if (n == 0 || n > 256) abort();
        static const float ctx[4][4] = {{0, 0, 0, 0}, {-1, -2, 1, 1}, {3e38f, -3e38f, 1, 0}, {NAN, INFINITY, 0, 1}};
        for (int k = 0; k < 4; ++k) sink += pp_expr_eval(code, n, ctx[k]);
    } else if (diag.message[0] == '\0' || diag.code != r) {
        abort(); /* every failure explains itself */
    }
    return 0;
}
