/* test_expr.c: the condition language: values, types, error codes and positions, and a
 * randomized differential check of the compiler against a tree-walking reference. */
#include "pp_expr.h"
#include "pp_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { S_SPEED, S_HEIGHT, S_HELD, S_TOUCH, S_COUNT };
static const pp_expr_var vars[] = {
    {"speed", PP_EXPR_NUMBER, S_SPEED, 0.0f},
    {"height", PP_EXPR_NUMBER, S_HEIGHT, 0.0f},
    {"held", PP_EXPR_BOOL, S_HELD, 0.0f},
    {"touch", PP_EXPR_BOOL, S_TOUCH, 0.0f},
    {"run_speed", PP_EXPR_NUMBER, -1, 2.5f},
    {"enabled", PP_EXPR_BOOL, -1, 1.0f},
};
#define VAR_COUNT (uint32_t)(sizeof vars / sizeof vars[0])

static pp_result compile(const char *text, pp_expr_type expect, pp_expr_op *code, uint32_t cap, uint32_t *n,
                         pp_expr_type *type, pp_diag *diag) {
    pp_expr_compile_desc d;
    memset(&d, 0, sizeof d);
    d.text = text;
    d.vars = vars;
    d.var_count = VAR_COUNT;
    d.slot_count = S_COUNT;
    d.expect = expect;
    d.file = "machine.yaml";
    d.line = 7;
    d.col = 11;
    return pp_expr_compile(&d, code, cap, n, type, diag);
}

static float eval_text(const char *text, const float *ctx) {
    pp_expr_op code[128];
    uint32_t n = 0;
    pp_diag diag = {0};
    pp_result r = compile(text, PP_EXPR_ANY, code, 128, &n, NULL, &diag);
    PP_CHECK_MSG(r == PP_OK, "'%s' failed: %s", text, diag.message);
    return r == PP_OK ? pp_expr_eval(code, n, ctx) : NAN;
}

static void test_values(void) {
    float ctx[S_COUNT] = {3.0f, 0.5f, 1.0f, 0.0f};
    PP_CHECK_NEAR(eval_text("1 + 2 * 3", ctx), 7.0, 0);
    PP_CHECK_NEAR(eval_text("(1 + 2) * 3", ctx), 9.0, 0);
    PP_CHECK_NEAR(eval_text("10 - 4 - 3", ctx), 3.0, 0);      /* left-associative */
    PP_CHECK_NEAR(eval_text("12 / 3 / 2", ctx), 2.0, 0);
    PP_CHECK_NEAR(eval_text("-2 * 3", ctx), -6.0, 0);
    PP_CHECK_NEAR(eval_text("--2", ctx), 2.0, 0);
    PP_CHECK_NEAR(eval_text("10 % 4", ctx), 2.0, 0);
    PP_CHECK_NEAR(eval_text("speed * height + 1e-1", ctx), 1.6, 1e-6);
    PP_CHECK_NEAR(eval_text("min(speed, 2) + max(height, .25)", ctx), 2.5, 1e-6);
    PP_CHECK_NEAR(eval_text("clamp(speed, 0, 1.5) + abs(-height) + sqrt(16) + sign(-3) + floor(2.7)", ctx),
                  1.5 + 0.5 + 4 - 1 + 2, 1e-6);
    PP_CHECK_NEAR(eval_text("run_speed", ctx), 2.5, 0);
    PP_CHECK(eval_text("speed > run_speed", ctx) == 1.0f);
    PP_CHECK(eval_text("speed <= run_speed", ctx) == 0.0f);
    PP_CHECK(eval_text("held && !touch", ctx) == 1.0f);
    PP_CHECK(eval_text("touch || held && false", ctx) == 0.0f);   /* && binds tighter than || */
    PP_CHECK(eval_text("held == enabled", ctx) == 1.0f);
    PP_CHECK(eval_text("held != touch", ctx) == 1.0f);
    PP_CHECK(eval_text("speed == 3 && height != 3", ctx) == 1.0f);
    PP_CHECK(eval_text("1 < 2 == true", ctx) == 1.0f);
    /* A bool slot holding any non-zero value reads as true, also for ==. */
    float odd[S_COUNT] = {0.0f, 0.0f, 2.0f, 1.0f};
    PP_CHECK(eval_text("held == touch", odd) == 1.0f);
    PP_CHECK(eval_text("!held", odd) == 0.0f);
    /* NaN in the context satisfies no comparison. */
    float nan_ctx[S_COUNT] = {NAN, 0.0f, 0.0f, 0.0f};
    PP_CHECK(eval_text("speed > 1", nan_ctx) == 0.0f);
    PP_CHECK(eval_text("speed <= 1", nan_ctx) == 0.0f);
    PP_CHECK(eval_text("speed == speed", nan_ctx) == 0.0f);
}

static void test_types_and_constants(void) {
    pp_expr_op code[64];
    uint32_t n = 99;
    pp_expr_type type = PP_EXPR_ANY;
    PP_CHECK(compile("speed + 1", PP_EXPR_ANY, code, 64, &n, &type, NULL) == PP_OK);
    PP_CHECK(type == PP_EXPR_NUMBER);
    PP_CHECK(compile("speed > 1", PP_EXPR_ANY, code, 64, &n, &type, NULL) == PP_OK);
    PP_CHECK(type == PP_EXPR_BOOL);
    float value = 0.0f;
    PP_CHECK(compile("true", PP_EXPR_BOOL, code, 64, &n, &type, NULL) == PP_OK);
    PP_CHECK(pp_expr_is_constant(code, n, &value) && value == 1.0f);
    PP_CHECK(compile("run_speed", PP_EXPR_NUMBER, code, 64, &n, &type, NULL) == PP_OK);
    PP_CHECK(pp_expr_is_constant(code, n, &value) && value == 2.5f);   /* constants are inlined */
    PP_CHECK(compile("held", PP_EXPR_BOOL, code, 64, &n, &type, NULL) == PP_OK);
    PP_CHECK(!pp_expr_is_constant(code, n, &value));
    PP_CHECK(strcmp(pp_expr_type_name(PP_EXPR_BOOL), "bool") == 0);
}

typedef struct bad_case {
    const char *text;
    pp_expr_type expect;
    pp_result code;
    int col;                   /* in the host file: text starts at 7:11 */
    const char *needle;        /* part of the message */
} bad_case;

static void test_errors(void) {
    static const bad_case cases[] = {
        {"sped > 1", PP_EXPR_BOOL, PP_ERR_NOT_FOUND, 11, "did you mean 'speed'"},
        {"held and touch", PP_EXPR_BOOL, PP_ERR_PARSE, 16, "unexpected"},
        {"held && and", PP_EXPR_BOOL, PP_ERR_NOT_FOUND, 19, "did you mean '&&'"},
        {"speed && held", PP_EXPR_BOOL, PP_ERR_TYPE, 17, "needs bool operands"},
        {"held + 1", PP_EXPR_ANY, PP_ERR_TYPE, 16, "needs number operands"},
        {"held == 1", PP_EXPR_BOOL, PP_ERR_TYPE, 16, "compares a bool with a number"},
        {"!speed", PP_EXPR_BOOL, PP_ERR_TYPE, 11, "needs a bool operand"},
        {"-held", PP_EXPR_ANY, PP_ERR_TYPE, 11, "needs a number operand"},
        {"speed + 1", PP_EXPR_BOOL, PP_ERR_TYPE, 11, "a bool is expected"},
        {"speed = 1", PP_EXPR_BOOL, PP_ERR_PARSE, 17, "use '=='"},
        {"held & touch", PP_EXPR_BOOL, PP_ERR_PARSE, 16, "'&&' or '||'"},
        {"(speed > 1", PP_EXPR_BOOL, PP_ERR_PARSE, 11, "unclosed '('"},
        {"speed > 1)", PP_EXPR_BOOL, PP_ERR_PARSE, 20, "unexpected ')'"},
        {"speed >", PP_EXPR_BOOL, PP_ERR_PARSE, 18, "unexpected end"},
        {"", PP_EXPR_BOOL, PP_ERR_PARSE, 11, "empty"},
        {"   ", PP_EXPR_BOOL, PP_ERR_PARSE, 11, "empty"},
        {"speed > 1.2.3", PP_EXPR_BOOL, PP_ERR_PARSE, 19, "malformed number"},
        {"speed > 1x", PP_EXPR_BOOL, PP_ERR_PARSE, 19, "malformed number"},
        /* issue 17: beyond float range, said so at the number's own column */
        {"speed > 1e39", PP_EXPR_BOOL, PP_ERR_PARSE, 19, "number '1e39' is out of range for a 32-bit float"},
        {"held && 3.5e38 < speed", PP_EXPR_BOOL, PP_ERR_PARSE, 19, "out of range for a 32-bit float"},
        {"mx(speed, 1) > 0", PP_EXPR_BOOL, PP_ERR_NOT_FOUND, 11, "did you mean 'max'"},
        {"max(speed) > 0", PP_EXPR_BOOL, PP_ERR_TYPE, 11, "takes 2 arguments, got 1"},
        {"abs(held) > 0", PP_EXPR_BOOL, PP_ERR_TYPE, 15, "must be a number"},
        {"max(speed 1) > 0", PP_EXPR_BOOL, PP_ERR_PARSE, 21, "expected ',' or ')'"},
        {"speed > 1 $", PP_EXPR_BOOL, PP_ERR_PARSE, 21, "unexpected '$'"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const bad_case *c = &cases[i];
        pp_expr_op code[64];
        uint32_t n = 77;
        pp_diag diag = {0};
        pp_result r = compile(c->text, c->expect, code, 64, &n, NULL, &diag);
        PP_CHECK_MSG(r == c->code, "'%s': got %s, expected %s (%s)", c->text, pp_result_name(r), pp_result_name(c->code),
                     diag.message);
        PP_CHECK_MSG(diag.code == c->code && diag.line == 7 && diag.col == c->col, "'%s': at %d:%d, expected 7:%d (%s)",
                     c->text, diag.line, diag.col, c->col, diag.message);
        PP_CHECK_MSG(strstr(diag.message, c->needle) != NULL, "'%s': message '%s' lacks '%s'", c->text, diag.message,
                     c->needle);
        PP_CHECK_MSG(strncmp(diag.message, "machine.yaml:7:", 15) == 0, "'%s': message '%s' not positioned", c->text,
                     diag.message);
        PP_CHECK(n == 0);
    }
    /* Positions follow newlines inside the text. */
    pp_expr_op code[64];
    uint32_t n;
    pp_diag diag = {0};
    PP_CHECK(compile("held &&\n  spede > 1", PP_EXPR_BOOL, code, 64, &n, NULL, &diag) == PP_ERR_NOT_FOUND);
    PP_CHECK_EQ_INT(diag.line, 8);
    PP_CHECK_EQ_INT(diag.col, 3);
}

/* issue 17: a variable table entry with a NULL name (API misuse) is refused by the
 * validation, not dereferenced by the "did you mean" of an unknown name. */
static void test_null_name(void) {
    const pp_expr_var bad[] = {{"speed", PP_EXPR_NUMBER, 0, 0.0f}, {NULL, PP_EXPR_NUMBER, 1, 0.0f}};
    pp_expr_compile_desc d;
    memset(&d, 0, sizeof d);
    d.text = "sped > 1";
    d.vars = bad;
    d.var_count = 2;
    d.slot_count = 2;
    d.expect = PP_EXPR_BOOL;
    pp_expr_op code[16];
    uint32_t n = 5;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_expr_compile(&d, code, 16, &n, NULL, &diag), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_MSG(strstr(diag.message, "entry 1 has no name") != NULL, "%s", diag.message);
    PP_CHECK_EQ_INT(n, 0);
    d.vars = NULL;
    PP_CHECK_EQ_INT(pp_expr_compile(&d, code, 16, &n, NULL, &diag), PP_ERR_INVALID_ARGUMENT);
}

static void test_limits(void) {
    pp_expr_op code[256];
    uint32_t n;
    pp_diag diag = {0};
    /* Too small a buffer: LIMIT, nothing written past capacity. */
    pp_expr_op small[4];
    memset(small, 0xAB, sizeof small);
    PP_CHECK(compile("speed + 1 > height * 2", PP_EXPR_BOOL, small, 3, &n, NULL, &diag) == PP_ERR_LIMIT);
    PP_CHECK(small[3].code == 0xAB);
    /* Right-nested sums need one stack slot per level: beyond PP_EXPR_MAX_STACK, LIMIT. */
    char text[512] = "";
    for (int i = 0; i < PP_EXPR_MAX_STACK + 2; ++i) strcat(text, "1 + (");
    strcat(text, "1");
    for (int i = 0; i < PP_EXPR_MAX_STACK + 2; ++i) strcat(text, ")");
    PP_CHECK(compile(text, PP_EXPR_NUMBER, code, 256, &n, NULL, &diag) == PP_ERR_LIMIT);
    /* Deep parentheses alone do not use stack, but nesting is bounded (no recursion blow-up). */
    char deep[4096];
    size_t k = 0;
    for (int i = 0; i < 1000; ++i) deep[k++] = '(';
    deep[k++] = '1';
    for (int i = 0; i < 1000; ++i) deep[k++] = ')';
    deep[k] = '\0';
    PP_CHECK(compile(deep, PP_EXPR_NUMBER, code, 256, &n, NULL, &diag) == PP_ERR_LIMIT);
    /* Left-nested long chains stay shallow and compile. */
    char chain[2048] = "speed";
    for (int i = 0; i < 100; ++i) strcat(chain, " + 1");
    PP_CHECK(compile(chain, PP_EXPR_NUMBER, code, 256, &n, NULL, &diag) == PP_OK);
    float ctx[S_COUNT] = {1.0f, 0, 0, 0};
    PP_CHECK_NEAR(pp_expr_eval(code, n, ctx), 101.0, 0);
    /* Embedded NUL is rejected, not truncated. */
    pp_expr_compile_desc d = {0};
    d.text = "held\0 && touch";
    d.length = 14;
    d.vars = vars;
    d.var_count = VAR_COUNT;
    PP_CHECK(pp_expr_compile(&d, code, 256, &n, NULL, &diag) == PP_ERR_PARSE);
}

static void test_numbers_and_distance(void) {
    double v = 0;
    PP_CHECK(pp_expr_parse_number("1e3", 3, &v) && v == 1000.0);
    PP_CHECK(pp_expr_parse_number(".5", 2, &v) && v == 0.5);
    PP_CHECK(pp_expr_parse_number("5.", 2, &v) && v == 5.0);
    PP_CHECK(pp_expr_parse_number("-0.25", 5, &v) && v == -0.25);
    PP_CHECK(pp_expr_parse_number("2.5E-1", 6, &v) && fabs(v - 0.25) < 1e-15);
    PP_CHECK(!pp_expr_parse_number("1e", 2, &v));
    PP_CHECK(!pp_expr_parse_number("inf", 3, &v));
    PP_CHECK(!pp_expr_parse_number("nan", 3, &v));
    PP_CHECK(!pp_expr_parse_number("1.2.3", 5, &v));
    PP_CHECK(!pp_expr_parse_number("1e40", 4, &v));   /* overflows a float */
    PP_CHECK(!pp_expr_parse_number("", 0, &v));
    PP_CHECK(!pp_expr_parse_number("-", 1, &v));
    PP_CHECK_EQ_INT(pp_expr_edit_distance("crossfad", 8, "crossfade"), 1);
    PP_CHECK_EQ_INT(pp_expr_edit_distance("kitten", 6, "sitting"), 3);
    PP_CHECK_EQ_INT(pp_expr_edit_distance("", 0, "abc"), 3);
}

/* ---- differential test: random expression trees ------------------------------------ */

static uint32_t rng = 12345u;
static uint32_t next_rand(void) {
    rng = rng * 1664525u + 1013904223u;
    return rng >> 8;
}

/* Builds a random expression of the given type into buf, returns its reference value. */
static float gen(char *buf, size_t cap, int depth, pp_expr_type type, const float *ctx) {
    size_t used = strlen(buf);
    char *out = buf + used;
    size_t room = cap - used;
    if (depth == 0 || next_rand() % 4 == 0) {
        if (type == PP_EXPR_NUMBER) {
            uint32_t pick = next_rand() % 4;
            if (pick == 0) { snprintf(out, room, "speed"); return ctx[S_SPEED]; }
            if (pick == 1) { snprintf(out, room, "height"); return ctx[S_HEIGHT]; }
            if (pick == 2) { snprintf(out, room, "run_speed"); return 2.5f; }
            int k = (int)(next_rand() % 9);
            snprintf(out, room, "%d", k);
            return (float)k;
        }
        uint32_t pick = next_rand() % 3;
        if (pick == 0) { snprintf(out, room, "held"); return ctx[S_HELD] != 0.0f ? 1.0f : 0.0f; }
        if (pick == 1) { snprintf(out, room, "touch"); return ctx[S_TOUCH] != 0.0f ? 1.0f : 0.0f; }
        snprintf(out, room, "true");
        return 1.0f;
    }
    if (type == PP_EXPR_NUMBER) {
        static const char ops[] = "+-*";
        char op = ops[next_rand() % 3];
        uint32_t fn = next_rand() % 5;
        if (fn == 0) {
            strncat(buf, "max(", cap - strlen(buf) - 1);
            float a = gen(buf, cap, depth - 1, PP_EXPR_NUMBER, ctx);
            strncat(buf, ", ", cap - strlen(buf) - 1);
            float b = gen(buf, cap, depth - 1, PP_EXPR_NUMBER, ctx);
            strncat(buf, ")", cap - strlen(buf) - 1);
            return b > a ? b : a;
        }
        strncat(buf, "(", cap - strlen(buf) - 1);
        float a = gen(buf, cap, depth - 1, PP_EXPR_NUMBER, ctx);
        char o[4] = {' ', op, ' ', '\0'};
        strncat(buf, o, cap - strlen(buf) - 1);
        float b = gen(buf, cap, depth - 1, PP_EXPR_NUMBER, ctx);
        strncat(buf, ")", cap - strlen(buf) - 1);
        return op == '+' ? a + b : (op == '-' ? a - b : a * b);
    }
    uint32_t kind = next_rand() % 4;
    if (kind == 0) {
        strncat(buf, "!(", cap - strlen(buf) - 1);
        float a = gen(buf, cap, depth - 1, PP_EXPR_BOOL, ctx);
        strncat(buf, ")", cap - strlen(buf) - 1);
        return a == 0.0f ? 1.0f : 0.0f;
    }
    strncat(buf, "(", cap - strlen(buf) - 1);
    float r;
    if (kind == 1) {
        float a = gen(buf, cap, depth - 1, PP_EXPR_NUMBER, ctx);
        static const char *const cmps[] = {" < ", " <= ", " > ", " >= ", " == ", " != "};
        uint32_t c = next_rand() % 6;
        strncat(buf, cmps[c], cap - strlen(buf) - 1);
        float b = gen(buf, cap, depth - 1, PP_EXPR_NUMBER, ctx);
        bool v = c == 0 ? a < b : c == 1 ? a <= b : c == 2 ? a > b : c == 3 ? a >= b : c == 4 ? a == b : a != b;
        r = v ? 1.0f : 0.0f;
    } else {
        float a = gen(buf, cap, depth - 1, PP_EXPR_BOOL, ctx);
        strncat(buf, kind == 2 ? " && " : " || ", cap - strlen(buf) - 1);
        float b = gen(buf, cap, depth - 1, PP_EXPR_BOOL, ctx);
        r = kind == 2 ? ((a != 0.0f && b != 0.0f) ? 1.0f : 0.0f) : ((a != 0.0f || b != 0.0f) ? 1.0f : 0.0f);
    }
    strncat(buf, ")", cap - strlen(buf) - 1);
    return r;
}

static void test_differential(void) {
    int compiled = 0;
    for (int i = 0; i < 3000; ++i) {
        float ctx[S_COUNT] = {(float)(next_rand() % 7) - 2.0f, (float)(next_rand() % 5) * 0.5f,
                              (float)(next_rand() % 2), (float)(next_rand() % 2)};
        char text[2048] = "";
        pp_expr_type type = next_rand() % 2 ? PP_EXPR_BOOL : PP_EXPR_NUMBER;
        float expected = gen(text, sizeof text, 3, type, ctx);
        pp_expr_op code[256];
        uint32_t n;
        pp_diag diag = {0};
        pp_expr_type got_type;
        pp_result r = compile(text, type, code, 256, &n, &got_type, &diag);
        if (r == PP_ERR_LIMIT) continue; /* a rare tree deeper than the stack */
        ++compiled;
        PP_CHECK_MSG(r == PP_OK, "'%s': %s", text, diag.message);
        if (r != PP_OK) continue;
        PP_CHECK(got_type == type);
        float got = pp_expr_eval(code, n, ctx);
        PP_CHECK_MSG(got == expected, "'%s' = %g, reference %g", text, (double)got, (double)expected);
    }
    PP_CHECK(compiled > 2900);
}

/* Random bytes and token soup: every compile ends in PP_OK or a positioned error. */
static void test_garbage(void) {
    static const char *const pieces[] = {"speed", "held", "(", ")", "&&", "||", "!", "-", "+", "*", "/", "%",
                                         "<", ">=", "==", "!=", "1", "2.5", "max", "clamp", ",", " ", "=", "&",
                                         "true", "1e", ".", "\n", "#", "\"", "abs("};
    const size_t np = sizeof pieces / sizeof pieces[0];
    int ok = 0;
    for (int i = 0; i < 5000; ++i) {
        char text[256] = "";
        int count = 1 + (int)(next_rand() % 12);
        for (int k = 0; k < count; ++k) {
            if (next_rand() % 10 == 0) {
                char c[2] = {(char)(1 + next_rand() % 255), '\0'};
                strncat(text, c, sizeof text - strlen(text) - 1);
            } else {
                strncat(text, pieces[next_rand() % np], sizeof text - strlen(text) - 1);
            }
        }
        pp_expr_op code[64];
        uint32_t n = 123;
        pp_diag diag = {0};
        pp_result r = compile(text, PP_EXPR_ANY, code, 64, &n, NULL, &diag);
        if (r == PP_OK) {
            ++ok;
            float ctx[S_COUNT] = {1, 2, 1, 0};
            (void)pp_expr_eval(code, n, ctx);
        } else {
            PP_CHECK_MSG(n == 0 && diag.code == r && diag.line >= 7 && diag.col >= 1, "%s", diag.message);
            PP_CHECK(r == PP_ERR_PARSE || r == PP_ERR_TYPE || r == PP_ERR_NOT_FOUND || r == PP_ERR_LIMIT);
        }
    }
    PP_CHECK(ok > 50);
}

/* Informational (tests do not judge time): ns per evaluation of a typical condition. */
static void test_eval_cost(void) {
    pp_expr_op code[64];
    uint32_t n;
    pp_diag diag = {0};
    PP_CHECK(compile("held && speed > run_speed && height <= 0.9", PP_EXPR_BOOL, code, 64, &n, NULL, &diag) == PP_OK);
    float ctx[S_COUNT] = {3.0f, 0.5f, 1.0f, 0.0f};
    enum { N = 2000000 };
    struct timespec t0, t1;
    volatile float sink = 0.0f;
    timespec_get(&t0, TIME_UTC);
    for (int i = 0; i < N; ++i) {
        ctx[0] = (float)(i & 7);
        sink += pp_expr_eval(code, n, ctx);
    }
    timespec_get(&t1, TIME_UTC);
    double ns = ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / N;
    printf("pp_expr_eval '%s' (%u ops): %.1f ns\n", "held && speed > run_speed && height <= 0.9", n, ns);
    PP_CHECK(sink > 0.0f);
}

int main(void) {
    PP_RUN(test_values);
    PP_RUN(test_types_and_constants);
    PP_RUN(test_errors);
    PP_RUN(test_limits);
    PP_RUN(test_null_name);
    PP_RUN(test_numbers_and_distance);
    PP_RUN(test_differential);
    PP_RUN(test_garbage);
    PP_RUN(test_eval_cost);
    return pp_test_finish();
}
