/* pp_expr.c: tokenizer, precedence-climbing compiler to postfix bytecode, evaluator. */
#include "pp_expr.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

enum {
    OP_CONST, OP_LOAD, OP_NEG, OP_NOT, OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_MOD,
    OP_LT, OP_LE, OP_GT, OP_GE, OP_EQ, OP_NE, OP_BEQ, OP_BNE, OP_AND, OP_OR,
    OP_ABS, OP_MIN, OP_MAX, OP_CLAMP, OP_SQRT, OP_SIGN, OP_FLOOR
};

/* ---- shared helpers ---------------------------------------------------------------- */

const char *pp_expr_type_name(pp_expr_type type) {
    switch (type) {
    case PP_EXPR_NUMBER: return "number";
    case PP_EXPR_BOOL: return "bool";
    default: return "any";
    }
}

uint32_t pp_expr_edit_distance(const char *a, size_t a_len, const char *b) {
    enum { CAP = 64 };
    size_t b_len = strlen(b);
    if (a_len > CAP || b_len > CAP) return CAP;
    uint32_t row[CAP + 1];
    for (size_t j = 0; j <= b_len; ++j) row[j] = (uint32_t)j;
    for (size_t i = 1; i <= a_len; ++i) {
        uint32_t diag = row[0];
        row[0] = (uint32_t)i;
        for (size_t j = 1; j <= b_len; ++j) {
            uint32_t up = row[j];
            uint32_t cost = a[i - 1] == b[j - 1] ? 0u : 1u;
            uint32_t best = diag + cost;
            if (row[j] + 1 < best) best = row[j] + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[b_len];
}

pp_expr_number pp_expr_scan_number(const char *s, size_t len, double *out) {
    size_t i = 0;
    bool neg = false;
    if (i < len && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
    double mant = 0.0;
    int exp10 = 0, digits = 0;
    while (i < len && s[i] >= '0' && s[i] <= '9') {
        if (mant < 1e17) mant = mant * 10.0 + (s[i] - '0');
        else ++exp10;
        ++i, ++digits;
    }
    if (i < len && s[i] == '.') {
        ++i;
        while (i < len && s[i] >= '0' && s[i] <= '9') {
            if (mant < 1e17) {
                mant = mant * 10.0 + (s[i] - '0');
                --exp10;
            }
            ++i, ++digits;
        }
    }
    if (digits == 0) return PP_EXPR_NUMBER_SYNTAX;
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        bool eneg = false;
        if (i < len && (s[i] == '+' || s[i] == '-')) eneg = s[i++] == '-';
        int e = 0, edigits = 0;
        while (i < len && s[i] >= '0' && s[i] <= '9') {
            if (e < 10000) e = e * 10 + (s[i] - '0');
            ++i, ++edigits;
        }
        if (edigits == 0) return PP_EXPR_NUMBER_SYNTAX;
        exp10 += eneg ? -e : e;
    }
    if (i != len) return PP_EXPR_NUMBER_SYNTAX;
    double v = mant;
    if (mant != 0.0) {
        if (exp10 > 400) return PP_EXPR_NUMBER_RANGE;
        if (exp10 < -400) v = 0.0;
        else v = exp10 < 0 ? mant / pow(10.0, -exp10) : mant * pow(10.0, exp10);
    }
    if (!isfinite(v) || v > 3.4028234663852886e38) return PP_EXPR_NUMBER_RANGE;
    *out = neg ? -v : v;
    return PP_EXPR_NUMBER_OK;
}

bool pp_expr_parse_number(const char *s, size_t len, double *out) {
    return pp_expr_scan_number(s, len, out) == PP_EXPR_NUMBER_OK;
}

/* ---- compiler ---------------------------------------------------------------------- */

enum { T_END, T_NUM, T_IDENT, T_OP, T_LPAREN, T_RPAREN, T_COMMA, T_BAD };

typedef struct token {
    int kind;
    size_t start, len;
    double number;
} token;

typedef struct parser {
    const pp_expr_compile_desc *d;
    const char *s;
    size_t n, pos;
    token tok;
    pp_expr_op *code;
    uint32_t cap, count;
    int depth, max_depth, nest;
    pp_diag *diag;
    pp_result err;
} parser;

typedef struct builtin { const char *name; int argc; uint8_t op; } builtin;
static const builtin builtins[] = {
    {"abs", 1, OP_ABS}, {"min", 2, OP_MIN}, {"max", 2, OP_MAX}, {"clamp", 3, OP_CLAMP},
    {"sqrt", 1, OP_SQRT}, {"sign", 1, OP_SIGN}, {"floor", 1, OP_FLOOR},
};
#define BUILTIN_COUNT (sizeof builtins / sizeof builtins[0])

static void position(const parser *p, size_t at, int *line, int *col) {
    int l = p->d->line > 0 ? p->d->line : 1;
    int c = p->d->col > 0 ? p->d->col : 1;
    for (size_t i = 0; i < at && i < p->n; ++i) {
        if (p->s[i] == '\n') {
            ++l;
            c = p->d->newline_col > 0 ? p->d->newline_col : 1;
        } else {
            ++c;
        }
    }
    *line = l;
    *col = c;
}

static int fail(parser *p, pp_result code, size_t at, const char *what, size_t what_len,
                const char *msg, const char *extra) {
    if (p->err != PP_OK) return -1;
    int line, col;
    position(p, at, &line, &col);
    if (what_len > 64) what_len = 64;
    pp_diag_set(p->diag, code, p->d->file ? p->d->file : "<expr>", line, col, "%s%s%.*s%s%s",
                msg, what ? " '" : "", (int)what_len, what ? what : "", what ? "'" : "",
                extra ? extra : "");
    p->err = code;
    return -1;
}

static bool is_ident_start(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
static bool is_ident_char(char c) { return is_ident_start(c) || (c >= '0' && c <= '9'); }

static void next(parser *p) {
    const char *s = p->s;
    while (p->pos < p->n && (s[p->pos] == ' ' || s[p->pos] == '\t' || s[p->pos] == '\n' ||
                             s[p->pos] == '\r'))
        ++p->pos;
    token t = {T_END, p->pos, 0, 0.0};
    if (p->pos >= p->n) {
        p->tok = t;
        return;
    }
    char c = s[p->pos];
    size_t i = p->pos;
    if ((c >= '0' && c <= '9') || (c == '.' && i + 1 < p->n && s[i + 1] >= '0' && s[i + 1] <= '9')) {
        while (i < p->n && ((s[i] >= '0' && s[i] <= '9') || s[i] == '.')) ++i;
        if (i < p->n && (s[i] == 'e' || s[i] == 'E')) {
            ++i;
            if (i < p->n && (s[i] == '+' || s[i] == '-')) ++i;
            while (i < p->n && s[i] >= '0' && s[i] <= '9') ++i;
        }
        while (i < p->n && is_ident_char(s[i])) ++i; /* "1x" is one bad number */
        t.kind = pp_expr_parse_number(s + p->pos, i - p->pos, &t.number) ? T_NUM : T_BAD;
    } else if (is_ident_start(c)) {
        while (i < p->n && is_ident_char(s[i])) ++i;
        t.kind = T_IDENT;
    } else if (c == '(') {
        t.kind = T_LPAREN, ++i;
    } else if (c == ')') {
        t.kind = T_RPAREN, ++i;
    } else if (c == ',') {
        t.kind = T_COMMA, ++i;
    } else {
        char d = i + 1 < p->n ? s[i + 1] : '\0';
        t.kind = T_OP;
        if ((c == '&' && d == '&') || (c == '|' && d == '|') || (c == '=' && d == '=') ||
            (c == '!' && d == '=') || (c == '<' && d == '=') || (c == '>' && d == '='))
            i += 2;
        else if (strchr("+-*/%<>!", c) && c != '\0')
            i += 1;
        else
            t.kind = T_BAD, i += 1;
    }
    t.len = i - p->pos;
    p->pos = i;
    p->tok = t;
}

static bool tok_is(const parser *p, const char *op) {
    size_t l = strlen(op);
    return p->tok.kind == T_OP && p->tok.len == l && memcmp(p->s + p->tok.start, op, l) == 0;
}

static int emit(parser *p, uint8_t code, uint16_t slot, float value, int stack_delta, size_t at) {
    if (p->count >= p->cap) return fail(p, PP_ERR_LIMIT, at, NULL, 0, "expression too long for its code buffer", NULL);
    p->depth += stack_delta;
    if (p->depth > p->max_depth) p->max_depth = p->depth;
    if (p->depth > PP_EXPR_MAX_STACK)
        return fail(p, PP_ERR_LIMIT, at, NULL, 0, "expression nests too deeply (simplify it)", NULL);
    pp_expr_op op = {code, 0, slot, value};
    p->code[p->count++] = op;
    return 0;
}

static int parse_binary(parser *p, int level, pp_expr_type *out_type);

static int syntax_error_here(parser *p, const char *expected) {
    if (p->tok.kind == T_END)
        return fail(p, PP_ERR_PARSE, p->tok.start, NULL, 0, "unexpected end of expression, expected ", expected);
    if (p->tok.kind == T_BAD && p->s[p->tok.start] == '=')
        return fail(p, PP_ERR_PARSE, p->tok.start, NULL, 0, "'=' is not an operator: use '==' to compare", NULL);
    if (p->tok.kind == T_BAD && (p->s[p->tok.start] == '&' || p->s[p->tok.start] == '|'))
        return fail(p, PP_ERR_PARSE, p->tok.start, p->s + p->tok.start, p->tok.len,
                    "unknown operator", ": use '&&' or '||'");
    if (p->tok.kind == T_BAD && ((p->s[p->tok.start] >= '0' && p->s[p->tok.start] <= '9') || p->s[p->tok.start] == '.')) {
        double ignored;
        if (pp_expr_scan_number(p->s + p->tok.start, p->tok.len, &ignored) == PP_EXPR_NUMBER_RANGE)
            return fail(p, PP_ERR_PARSE, p->tok.start, p->s + p->tok.start, p->tok.len, "number",
                        " is out of range for a 32-bit float");
        return fail(p, PP_ERR_PARSE, p->tok.start, p->s + p->tok.start, p->tok.len, "malformed number", NULL);
    }
    char buf[96];
    buf[0] = '\0';
    size_t l = strlen(expected);
    if (l > 80) l = 80;
    memcpy(buf, ", expected ", 11);
    memcpy(buf + 11, expected, l);
    buf[11 + l] = '\0';
    return fail(p, PP_ERR_PARSE, p->tok.start, p->s + p->tok.start, p->tok.len, "unexpected", buf);
}

static int unknown_name(parser *p, size_t at, size_t len, bool call) {
    const char *name = p->s + at;
    const char *best = NULL;
    uint32_t best_d = 3;
    if (call) {
        for (size_t i = 0; i < BUILTIN_COUNT; ++i) {
            uint32_t dd = pp_expr_edit_distance(name, len, builtins[i].name);
            if (dd < best_d) best_d = dd, best = builtins[i].name;
        }
    } else {
        for (uint32_t i = 0; i < p->d->var_count; ++i) {
            uint32_t dd = pp_expr_edit_distance(name, len, p->d->vars[i].name);
            if (dd < best_d) best_d = dd, best = p->d->vars[i].name;
        }
    }
    if (!call && len == 3 && memcmp(name, "and", 3) == 0) best = "&&";
    if (!call && len == 2 && memcmp(name, "or", 2) == 0) best = "||";
    if (!call && len == 3 && memcmp(name, "not", 3) == 0) best = "!";
    char extra[128];
    if (best)
        snprintf(extra, sizeof extra, " (did you mean '%s'?)", best);
    else
        snprintf(extra, sizeof extra, "%s", call ? " (built-ins: abs min max clamp sqrt sign floor)" : "");
    return fail(p, PP_ERR_NOT_FOUND, at, name, len, call ? "unknown function" : "unknown variable", extra);
}

static int parse_primary(parser *p, pp_expr_type *out_type) {
    token t = p->tok;
    if (++p->nest > 64) return fail(p, PP_ERR_LIMIT, t.start, NULL, 0, "expression nests too deeply", NULL);
    int rc = 0;
    if (t.kind == T_NUM) {
        next(p);
        *out_type = PP_EXPR_NUMBER;
        rc = emit(p, OP_CONST, 0, (float)t.number, 1, t.start);
    } else if (t.kind == T_LPAREN) {
        next(p);
        if (parse_binary(p, 0, out_type) < 0) return -1;
        if (p->tok.kind != T_RPAREN) {
            if (p->tok.kind == T_END)
                return fail(p, PP_ERR_PARSE, t.start, NULL, 0, "unclosed '(' (missing ')')", NULL);
            return syntax_error_here(p, "')'");
        }
        next(p);
    } else if (t.kind == T_OP && (tok_is(p, "!") || tok_is(p, "-") || tok_is(p, "+"))) {
        char opc = p->s[t.start];
        next(p);
        pp_expr_type inner;
        if (parse_primary(p, &inner) < 0) return -1;
        if (opc == '!') {
            if (inner != PP_EXPR_BOOL)
                return fail(p, PP_ERR_TYPE, t.start, NULL, 0, "operator '!' needs a bool operand, got a number", " (compare it, e.g. 'x > 0')");
            *out_type = PP_EXPR_BOOL;
            rc = emit(p, OP_NOT, 0, 0.0f, 0, t.start);
        } else {
            if (inner != PP_EXPR_NUMBER)
                return fail(p, PP_ERR_TYPE, t.start, NULL, 0, "unary '-'/'+' needs a number operand, got a bool", NULL);
            *out_type = PP_EXPR_NUMBER;
            if (opc == '-') rc = emit(p, OP_NEG, 0, 0.0f, 0, t.start);
        }
    } else if (t.kind == T_IDENT) {
        const char *name = p->s + t.start;
        next(p);
        if (p->tok.kind == T_LPAREN) {
            const builtin *fn = NULL;
            for (size_t i = 0; i < BUILTIN_COUNT; ++i)
                if (strlen(builtins[i].name) == t.len && memcmp(builtins[i].name, name, t.len) == 0) fn = &builtins[i];
            if (!fn) return unknown_name(p, t.start, t.len, true);
            next(p);
            int argc = 0;
            if (p->tok.kind != T_RPAREN) {
                for (;;) {
                    size_t arg_at = p->tok.start;
                    pp_expr_type at;
                    if (parse_binary(p, 0, &at) < 0) return -1;
                    if (at != PP_EXPR_NUMBER)
                        return fail(p, PP_ERR_TYPE, arg_at, name, t.len, "argument of", " must be a number, got a bool");
                    ++argc;
                    if (p->tok.kind == T_COMMA) {
                        next(p);
                        continue;
                    }
                    break;
                }
            }
            if (p->tok.kind != T_RPAREN) return syntax_error_here(p, "',' or ')'");
            if (argc != fn->argc) {
                char extra[64];
                snprintf(extra, sizeof extra, " takes %d argument%s, got %d", fn->argc, fn->argc == 1 ? "" : "s", argc);
                return fail(p, PP_ERR_TYPE, t.start, name, t.len, "function", extra);
            }
            next(p);
            *out_type = PP_EXPR_NUMBER;
            rc = emit(p, fn->op, 0, 0.0f, 1 - argc, t.start);
        } else if (t.len == 4 && memcmp(name, "true", 4) == 0) {
            *out_type = PP_EXPR_BOOL;
            rc = emit(p, OP_CONST, 0, 1.0f, 1, t.start);
        } else if (t.len == 5 && memcmp(name, "false", 5) == 0) {
            *out_type = PP_EXPR_BOOL;
            rc = emit(p, OP_CONST, 0, 0.0f, 1, t.start);
        } else {
            const pp_expr_var *v = NULL;
            for (uint32_t i = 0; i < p->d->var_count; ++i) {
                const char *vn = p->d->vars[i].name;
                if (vn && strlen(vn) == t.len && memcmp(vn, name, t.len) == 0) {
                    v = &p->d->vars[i];
                    break;
                }
            }
            if (!v) return unknown_name(p, t.start, t.len, false);
            if (v->type != PP_EXPR_NUMBER && v->type != PP_EXPR_BOOL)
                return fail(p, PP_ERR_INVALID_ARGUMENT, t.start, name, t.len, "variable", " has no type in the table");
            *out_type = v->type;
            if (v->slot < 0) {
                float c = v->type == PP_EXPR_BOOL ? (v->constant != 0.0f ? 1.0f : 0.0f) : v->constant;
                rc = emit(p, OP_CONST, 0, c, 1, t.start);
            } else {
                if (v->slot > 0xFFFF || (p->d->slot_count && (uint32_t)v->slot >= p->d->slot_count))
                    return fail(p, PP_ERR_INVALID_ARGUMENT, t.start, name, t.len, "variable", " has a slot outside the context");
                rc = emit(p, OP_LOAD, (uint16_t)v->slot, 0.0f, 1, t.start);
            }
        }
    } else {
        rc = syntax_error_here(p, "a number, a name, '(' or a unary operator");
    }
    --p->nest;
    return rc;
}

typedef struct binop { const char *text; int level; uint8_t op; } binop;
static const binop binops[] = {
    {"||", 0, OP_OR}, {"&&", 1, OP_AND}, {"==", 2, OP_EQ}, {"!=", 2, OP_NE},
    {"<", 3, OP_LT}, {"<=", 3, OP_LE}, {">", 3, OP_GT}, {">=", 3, OP_GE},
    {"+", 4, OP_ADD}, {"-", 4, OP_SUB}, {"*", 5, OP_MUL}, {"/", 5, OP_DIV}, {"%", 5, OP_MOD},
};

static const binop *current_binop(const parser *p) {
    if (p->tok.kind != T_OP) return NULL;
    for (size_t i = 0; i < sizeof binops / sizeof binops[0]; ++i)
        if (tok_is(p, binops[i].text)) return &binops[i];
    return NULL;
}

static int parse_binary(parser *p, int level, pp_expr_type *out_type) {
    if (level > 5) return parse_primary(p, out_type);
    pp_expr_type lt;
    if (parse_binary(p, level + 1, &lt) < 0) return -1;
    for (;;) {
        const binop *b = current_binop(p);
        if (!b || b->level != level) break;
        size_t at = p->tok.start;
        next(p);
        pp_expr_type rt;
        if (parse_binary(p, level + 1, &rt) < 0) return -1;
        uint8_t op = b->op;
        char extra[96];
        if (level <= 1) {
            if (lt != PP_EXPR_BOOL || rt != PP_EXPR_BOOL) {
                snprintf(extra, sizeof extra, " needs bool operands, got %s and %s", pp_expr_type_name(lt), pp_expr_type_name(rt));
                return fail(p, PP_ERR_TYPE, at, b->text, strlen(b->text), "operator", extra);
            }
            lt = PP_EXPR_BOOL;
        } else if (level == 2) {
            if (lt != rt) {
                snprintf(extra, sizeof extra, " compares a %s with a %s", pp_expr_type_name(lt), pp_expr_type_name(rt));
                return fail(p, PP_ERR_TYPE, at, b->text, strlen(b->text), "operator", extra);
            }
            if (lt == PP_EXPR_BOOL) op = op == OP_EQ ? OP_BEQ : OP_BNE;
            lt = PP_EXPR_BOOL;
        } else {
            if (lt != PP_EXPR_NUMBER || rt != PP_EXPR_NUMBER) {
                snprintf(extra, sizeof extra, " needs number operands, got %s and %s", pp_expr_type_name(lt), pp_expr_type_name(rt));
                return fail(p, PP_ERR_TYPE, at, b->text, strlen(b->text), "operator", extra);
            }
            lt = level == 3 ? PP_EXPR_BOOL : PP_EXPR_NUMBER;
        }
        if (emit(p, op, 0, 0.0f, -1, at) < 0) return -1;
    }
    *out_type = lt;
    return 0;
}

pp_result pp_expr_compile(const pp_expr_compile_desc *desc, pp_expr_op *code, uint32_t capacity,
                          uint32_t *out_count, pp_expr_type *out_type_or_null, pp_diag *diag) {
    assert(desc && out_count && (code || capacity == 0));
    *out_count = 0;
    parser p;
    memset(&p, 0, sizeof p);
    p.d = desc;
    p.s = desc->text ? desc->text : "";
    p.n = desc->text ? (desc->length ? desc->length : strlen(desc->text)) : 0;
    p.code = code;
    p.cap = capacity;
    p.diag = diag;
    p.err = PP_OK;
    if (p.n > PP_EXPR_MAX_TEXT) {
        fail(&p, PP_ERR_LIMIT, 0, NULL, 0, "expression longer than 4096 bytes", NULL);
        return p.err;
    }
    if (desc->var_count && !desc->vars)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "variable table: %u entries and no array",
                           desc->var_count);
    for (uint32_t i = 0; i < desc->var_count; ++i)
        if (!desc->vars[i].name)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "variable table entry %u has no name (NULL)", i);
    for (size_t i = 0; i < p.n; ++i) {
        if (p.s[i] == '\0') {
            fail(&p, PP_ERR_PARSE, i, NULL, 0, "NUL byte inside the expression", NULL);
            return p.err;
        }
    }
    next(&p);
    if (p.tok.kind == T_END) {
        fail(&p, PP_ERR_PARSE, 0, NULL, 0, "empty expression", NULL);
        return p.err;
    }
    pp_expr_type type = PP_EXPR_ANY;
    if (parse_binary(&p, 0, &type) == 0 && p.tok.kind != T_END)
        syntax_error_here(&p, "an operator or the end of the expression");
    if (p.err == PP_OK && desc->expect != PP_EXPR_ANY && type != desc->expect) {
        char extra[96];
        snprintf(extra, sizeof extra, "expression is a %s, a %s is expected here%s", pp_expr_type_name(type),
                 pp_expr_type_name(desc->expect), desc->expect == PP_EXPR_BOOL ? " (compare it, e.g. 'x > 0')" : "");
        fail(&p, PP_ERR_TYPE, 0, NULL, 0, extra, NULL);
    }
    if (p.err != PP_OK) return p.err;
    *out_count = p.count;
    if (out_type_or_null) *out_type_or_null = type;
    return PP_OK;
}

/* ---- evaluation -------------------------------------------------------------------- */

float pp_expr_eval(const pp_expr_op *code, uint32_t count, const float *ctx) {
    float st[PP_EXPR_MAX_STACK + 1];
    int sp = 0; /* number of values on the stack */
    st[0] = 0.0f;
    for (uint32_t i = 0; i < count; ++i) {
        const pp_expr_op *o = &code[i];
        float a, b;
        switch (o->code) {
        case OP_CONST: st[sp++] = o->value; break;
        case OP_LOAD: st[sp++] = ctx[o->slot]; break;
        case OP_NEG: st[sp - 1] = -st[sp - 1]; break;
        case OP_NOT: st[sp - 1] = st[sp - 1] == 0.0f ? 1.0f : 0.0f; break;
        case OP_ABS: st[sp - 1] = fabsf(st[sp - 1]); break;
        case OP_SQRT: st[sp - 1] = sqrtf(st[sp - 1]); break;
        case OP_FLOOR: st[sp - 1] = floorf(st[sp - 1]); break;
        case OP_SIGN:
            a = st[sp - 1];
            st[sp - 1] = a > 0.0f ? 1.0f : (a < 0.0f ? -1.0f : a);
            break;
        case OP_CLAMP: {
            float hi = st[--sp], lo = st[--sp];
            a = st[sp - 1];
            st[sp - 1] = a < lo ? lo : (a > hi ? hi : a);
            break;
        }
        default:
            b = st[--sp];
            a = st[sp - 1];
            switch (o->code) {
            case OP_ADD: a = a + b; break;
            case OP_SUB: a = a - b; break;
            case OP_MUL: a = a * b; break;
            case OP_DIV: a = a / b; break;
            case OP_MOD: a = fmodf(a, b); break;
            case OP_LT: a = a < b ? 1.0f : 0.0f; break;
            case OP_LE: a = a <= b ? 1.0f : 0.0f; break;
            case OP_GT: a = a > b ? 1.0f : 0.0f; break;
            case OP_GE: a = a >= b ? 1.0f : 0.0f; break;
            case OP_EQ: a = a == b ? 1.0f : 0.0f; break;
            case OP_NE: a = a != b ? 1.0f : 0.0f; break;
            case OP_BEQ: a = (a != 0.0f) == (b != 0.0f) ? 1.0f : 0.0f; break;
            case OP_BNE: a = (a != 0.0f) != (b != 0.0f) ? 1.0f : 0.0f; break;
            case OP_AND: a = (a != 0.0f && b != 0.0f) ? 1.0f : 0.0f; break;
            case OP_OR: a = (a != 0.0f || b != 0.0f) ? 1.0f : 0.0f; break;
            case OP_MIN: a = b < a ? b : a; break;
            case OP_MAX: a = b > a ? b : a; break;
            default: break;
            }
            st[sp - 1] = a;
            break;
        }
    }
    return sp > 0 ? st[sp - 1] : 0.0f;
}

bool pp_expr_is_constant(const pp_expr_op *code, uint32_t count, float *out_value) {
    if (count != 1 || code[0].code != OP_CONST) return false;
    if (out_value) *out_value = code[0].value;
    return true;
}
