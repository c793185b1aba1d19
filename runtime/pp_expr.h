/* pp_expr.h: a small typed expression language for state-machine conditions.
 *
 * Purpose
 *   Transition conditions ("vertical_velocity > jump_speed && ground_distance < 0.05")
 *   are compiled once, at load, into bytecode over variable *slots*: evaluation is a
 *   tight loop over a float array, with no string lookups, no allocation and no failure.
 *
 * Language
 *   literals      1, 0.25, 1e-3, true, false
 *   variables     names from the caller's table (letters, digits, '_'; not starting
 *                 with a digit). A table entry is a slot (read from the context array
 *                 at evaluation) or a named constant (inlined at compile time).
 *   operators     by increasing precedence, all left-associative except unary:
 *                   ||   &&   == !=   < <= > >=   + -   * / %   unary ! -
 *   built-ins     abs(x) min(x,y) max(x,y) clamp(x,lo,hi) sqrt(x) sign(x) floor(x)
 *   parentheses   ( ... )
 *   Types are checked at compile time: arithmetic and ordering take numbers; && || !
 *   take bools; == != take two operands of the same type. There is no implicit
 *   number <-> bool conversion ("held && 1" is a type error).
 *
 * Evaluation semantics
 *   Numbers are IEEE floats. Bools are stored in slots as 0.0f / 1.0f (any non-zero
 *   reads as true). x / 0 and x % 0 give +-Inf or NaN as IEEE says; every ordering or
 *   equality comparison with a NaN operand is false (so a NaN in the context cannot
 *   satisfy "speed > 1" nor "speed <= 1"). && and || evaluate both sides (there are no
 *   side effects, and branch-free code is faster at this size).
 *
 * Errors
 *   pp_expr_compile returns PP_ERR_PARSE (syntax), PP_ERR_NOT_FOUND (unknown name or
 *   function, with a "did you mean" suggestion), PP_ERR_TYPE (type error) or
 *   PP_ERR_LIMIT (expression too long / too deep). The diag carries file:line:col of the
 *   offending token *in the host file*: desc.line/desc.col give the position of the
 *   expression's first character there; a newline inside the text moves to the next
 *   line, column desc.newline_col (exact for one-line plain and quoted YAML scalars and
 *   for literal block scalars; folded and multi-line flow scalars lose their newlines,
 *   so positions after the first line are approximate).
 *
 * Ownership and threading
 *   Bytecode is plain data written into a caller-owned array; it borrows nothing (names
 *   are resolved to slots, constants inlined). Compiling and evaluating are reentrant.
 *
 * Usage
 *   pp_expr_var vars[] = {{"speed", PP_EXPR_NUMBER, 0, 0}, {"held", PP_EXPR_BOOL, 1, 0},
 *                         {"run_speed", PP_EXPR_NUMBER, -1, 2.5f}};   // a constant
 *   pp_expr_op code[64]; uint32_t n; pp_expr_type type; pp_diag diag = {0};
 *   pp_expr_compile_desc d = {.text = "!held && speed > run_speed", .vars = vars,
 *                             .var_count = 3, .expect = PP_EXPR_BOOL, .file = "x.yaml",
 *                             .line = 12, .col = 11};
 *   if (pp_expr_compile(&d, code, 64, &n, &type, &diag) != PP_OK) puts(diag.message);
 *   float ctx[2] = {3.0f, 0.0f};
 *   bool go = pp_expr_eval_bool(code, n, ctx);                          // true
 */
#ifndef PP_EXPR_H
#define PP_EXPR_H

#include "pp_base.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_EXPR_MAX_STACK 16     /* evaluation stack depth; deeper nesting is PP_ERR_LIMIT */
#define PP_EXPR_MAX_TEXT 4096    /* bytes of expression text */

typedef enum pp_expr_type {
    PP_EXPR_ANY = 0,             /* only as desc.expect: accept either type */
    PP_EXPR_NUMBER = 1,
    PP_EXPR_BOOL = 2
} pp_expr_type;

/* One name the expression may use. slot >= 0: read ctx[slot] at evaluation.
 * slot < 0: a constant, its value inlined at compile time. */
typedef struct pp_expr_var {
    const char *name;
    pp_expr_type type;           /* PP_EXPR_NUMBER or PP_EXPR_BOOL */
    int32_t slot;
    float constant;              /* used when slot < 0 (bools: 0 or 1) */
} pp_expr_var;

/* One bytecode instruction (8 bytes). The opcodes are private to pp_expr.c. */
typedef struct pp_expr_op {
    uint8_t code;
    uint8_t pad_;
    uint16_t slot;
    float value;
} pp_expr_op;

typedef struct pp_expr_compile_desc {
    const char *text;            /* expression source (not necessarily NUL-terminated) */
    size_t length;               /* 0 = strlen(text) */
    const pp_expr_var *vars;     /* name table, may be NULL when var_count is 0 */
    uint32_t var_count;
    uint32_t slot_count;         /* slots must be < slot_count; 0 = no check */
    pp_expr_type expect;         /* required result type; PP_EXPR_ANY = either */
    const char *file;            /* host file for messages; NULL = "<expr>" */
    int line, col;               /* position of text[0] in the host file; 0 = 1 */
    int newline_col;             /* column of the character after a newline; 0 = 1 (a YAML
                                    block scalar's indentation + 1) */
} pp_expr_compile_desc;

/* Compiles desc->text into code[0..*out_count). Writes nothing to code beyond capacity
 * (PP_ERR_LIMIT when it does not fit). out_type_or_null receives the result type.
 * On failure *out_count is 0 and diag names the problem with its position. */
pp_result pp_expr_compile(const pp_expr_compile_desc *desc, pp_expr_op *code, uint32_t capacity,
                          uint32_t *out_count, pp_expr_type *out_type_or_null, pp_diag *diag);

/* Evaluates compiled code over ctx (indexed by slot). Never fails, never allocates.
 * code must come from pp_expr_compile (an empty program evaluates to 0). */
float pp_expr_eval(const pp_expr_op *code, uint32_t count, const float *ctx);
static inline bool pp_expr_eval_bool(const pp_expr_op *code, uint32_t count, const float *ctx) {
    return pp_expr_eval(code, count, ctx) != 0.0f;
}

/* True when the program is a single literal (e.g. "true"); *out_value its value. Lets a
 * loader warn about conditions that can never change. */
bool pp_expr_is_constant(const pp_expr_op *code, uint32_t count, float *out_value);

/* Levenshtein distance between a[0..a_len) and the NUL-terminated b, capped at 64.
 * Shared by loaders for "did you mean" suggestions. */
uint32_t pp_expr_edit_distance(const char *a, size_t a_len, const char *b);

/* Locale-independent decimal number parse of s[0..len): the whole range must be
 * [+-]digits[.digits][(e|E)[+-]digits] (".5" and "5." allowed). Returns false for
 * anything else, including "inf"/"nan" and values that overflow a float. */
bool pp_expr_parse_number(const char *s, size_t len, double *out);
/* The same parse, saying why it failed: a number beyond float range (1e39) is
 * PP_EXPR_NUMBER_RANGE, so that messages can say "out of range for a 32-bit float". */
typedef enum pp_expr_number { PP_EXPR_NUMBER_OK = 0, PP_EXPR_NUMBER_SYNTAX = 1, PP_EXPR_NUMBER_RANGE = 2 } pp_expr_number;
pp_expr_number pp_expr_scan_number(const char *s, size_t len, double *out);

/* Stable name of a type ("number", "bool", "any"). */
const char *pp_expr_type_name(pp_expr_type type);

#ifdef __cplusplus
}
#endif
#endif /* PP_EXPR_H */
