/* pp_bvh.c: the BVH reader (see pp_bvh.h). A bounded lexer with line/col tracking;
 * every read checks the end of the text; every number must be finite. */
#include "pp_bvh.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PP_MAX_JOINTS_BVH_ 1024u

typedef struct lexer {
    const char *text;
    size_t size, pos;
    int line, col;
    const char *name;
} lexer;

typedef struct token {
    const char *s;
    size_t len;
    int line, col;
} token;

static int is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

static void advance(lexer *lx) {
    if (lx->text[lx->pos] == '\n') {
        lx->line++;
        lx->col = 1;
    } else {
        lx->col++;
    }
    lx->pos++;
}

/* Skips whitespace; stop_at_newline: returns 1 when a newline was crossed. */
static int skip_space(lexer *lx, int stop_at_newline) {
    while (lx->pos < lx->size && is_space(lx->text[lx->pos])) {
        if (stop_at_newline && lx->text[lx->pos] == '\n') return 1;
        advance(lx);
    }
    return 0;
}

/* Next token ('{' and '}' are tokens of their own). Returns 0 at end of text. */
static int next_token(lexer *lx, token *t) {
    skip_space(lx, 0);
    t->line = lx->line;
    t->col = lx->col;
    t->s = lx->text + lx->pos;
    t->len = 0;
    if (lx->pos >= lx->size) return 0;
    char c = lx->text[lx->pos];
    if (c == '{' || c == '}') {
        advance(lx);
        t->len = 1;
        return 1;
    }
    while (lx->pos < lx->size && !is_space(lx->text[lx->pos]) && lx->text[lx->pos] != '{' &&
           lx->text[lx->pos] != '}') {
        if (lx->text[lx->pos] == '\0') break;
        advance(lx);
        t->len++;
    }
    if (t->len == 0) { /* NUL byte in text */
        advance(lx);
        t->len = 1;
    }
    return 1;
}

static int tok_is(const token *t, const char *s) {
    size_t n = strlen(s);
    return t->len == n && memcmp(t->s, s, n) == 0;
}

static pp_result err_at(const lexer *lx, pp_result code, int line, int col, const char *what, const token *t,
                        pp_diag *diag) {
    if (t && t->len > 0) {
        int n = t->len > 40 ? 40 : (int)t->len;
        char shown[48];
        for (int i = 0; i < n; ++i) {
            char ch = t->s[i];
            shown[i] = (ch >= 32 && ch < 127) ? ch : '?';
        }
        shown[n] = '\0';
        return pp_diag_set(diag, code, lx->name, line, col, "%s (found '%s')", what, shown);
    }
    return pp_diag_set(diag, code, lx->name, line, col, "%s (found end of file)", what);
}

static pp_result expect(lexer *lx, const char *word, pp_diag *diag) {
    token t;
    if (!next_token(lx, &t)) {
        char msg[96];
        snprintf(msg, sizeof msg, "expected '%s'", word);
        return err_at(lx, PP_ERR_TRUNCATED, t.line, t.col, msg, NULL, diag);
    }
    if (!tok_is(&t, word)) {
        char msg[96];
        snprintf(msg, sizeof msg, "expected '%s'", word);
        return err_at(lx, PP_ERR_PARSE, t.line, t.col, msg, &t, diag);
    }
    return PP_OK;
}

static int tok_float(const token *t, float *out) {
    char buf[64];
    if (t->len == 0 || t->len >= sizeof buf) return 0;
    memcpy(buf, t->s, t->len);
    buf[t->len] = '\0';
    char *end = NULL;
    errno = 0;
    double v = strtod(buf, &end);
    if (end != buf + t->len || !isfinite(v) || fabs(v) > 3.0e38) return 0;
    *out = (float)v;
    return 1;
}

static int tok_uint(const token *t, uint32_t *out) {
    if (t->len == 0 || t->len > 9) return 0;
    uint32_t v = 0;
    for (size_t i = 0; i < t->len; ++i) {
        if (t->s[i] < '0' || t->s[i] > '9') return 0;
        v = v * 10u + (uint32_t)(t->s[i] - '0');
    }
    *out = v;
    return 1;
}

static pp_result read_float(lexer *lx, float *out, const char *what, pp_diag *diag) {
    token t;
    if (!next_token(lx, &t)) return err_at(lx, PP_ERR_TRUNCATED, t.line, t.col, what, NULL, diag);
    if (!tok_float(&t, out)) return err_at(lx, PP_ERR_PARSE, t.line, t.col, what, &t, diag);
    return PP_OK;
}

typedef struct builder {
    pp_bvh_joint *joints;
    uint32_t count, cap;
    uint32_t channels;
} builder;

static pp_result parse_joint(lexer *lx, builder *b, int32_t parent, const token *name_tok, int depth,
                             pp_diag *diag) {
    if (depth > 256) return err_at(lx, PP_ERR_LIMIT, name_tok->line, name_tok->col, "hierarchy nested too deep", name_tok, diag);
    if (b->count >= PP_MAX_JOINTS_BVH_) return err_at(lx, PP_ERR_LIMIT, name_tok->line, name_tok->col, "too many joints", name_tok, diag);
    if (b->count == b->cap) {
        uint32_t nc = b->cap ? b->cap * 2 : 32;
        pp_bvh_joint *nj = (pp_bvh_joint *)realloc(b->joints, (size_t)nc * sizeof *nj);
        if (!nj) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, lx->name, 0, 0, "out of memory");
        b->joints = nj;
        b->cap = nc;
    }
    uint32_t self = b->count++;
    pp_bvh_joint *j = &b->joints[self];
    memset(j, 0, sizeof *j);
    j->parent = parent;
    if (name_tok->len >= PP_BVH_MAX_NAME)
        return err_at(lx, PP_ERR_LIMIT, name_tok->line, name_tok->col, "joint name too long", name_tok, diag);
    memcpy(j->name, name_tok->s, name_tok->len);
    j->name[name_tok->len] = '\0';
    for (uint32_t i = 0; i < self; ++i)
        if (strcmp(b->joints[i].name, j->name) == 0)
            return err_at(lx, PP_ERR_PARSE, name_tok->line, name_tok->col, "duplicate joint name", name_tok, diag);
    pp_result r = expect(lx, "{", diag);
    if (r) return r;
    int have_offset = 0;
    for (;;) {
        token t;
        if (!next_token(lx, &t)) return err_at(lx, PP_ERR_TRUNCATED, t.line, t.col, "expected '}' closing the joint", NULL, diag);
        if (tok_is(&t, "}")) break;
        if (tok_is(&t, "OFFSET")) {
            pp_vec3 o;
            if ((r = read_float(lx, &o.x, "expected an OFFSET number", diag)) ||
                (r = read_float(lx, &o.y, "expected an OFFSET number", diag)) ||
                (r = read_float(lx, &o.z, "expected an OFFSET number", diag)))
                return r;
            b->joints[self].offset = o;
            have_offset = 1;
        } else if (tok_is(&t, "CHANNELS")) {
            token nt;
            uint32_t n = 0;
            if (!next_token(lx, &nt)) return err_at(lx, PP_ERR_TRUNCATED, nt.line, nt.col, "expected a channel count", NULL, diag);
            if (!tok_uint(&nt, &n) || n > 6)
                return err_at(lx, PP_ERR_PARSE, nt.line, nt.col, "channel count must be 0..6", &nt, diag);
            b->joints[self].channel_count = n;
            b->joints[self].first_channel = b->channels;
            b->channels += n;
            for (uint32_t k = 0; k < n; ++k) {
                token ct;
                if (!next_token(lx, &ct)) return err_at(lx, PP_ERR_TRUNCATED, ct.line, ct.col, "expected a channel name", NULL, diag);
                static const char *names[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
                int found = -1;
                for (int c = 0; c < 6; ++c)
                    if (tok_is(&ct, names[c])) found = c;
                if (found < 0)
                    return err_at(lx, PP_ERR_PARSE, ct.line, ct.col,
                                  "unknown channel (expected X/Y/Z position/rotation)", &ct, diag);
                for (uint32_t q = 0; q < k; ++q)
                    if (b->joints[self].channels[q] == (uint8_t)found)
                        return err_at(lx, PP_ERR_PARSE, ct.line, ct.col, "channel repeated", &ct, diag);
                b->joints[self].channels[k] = (uint8_t)found;
            }
        } else if (tok_is(&t, "JOINT")) {
            token nt;
            if (!next_token(lx, &nt) || tok_is(&nt, "{"))
                return err_at(lx, PP_ERR_PARSE, nt.line, nt.col, "expected a joint name after JOINT", &nt, diag);
            if ((r = parse_joint(lx, b, (int32_t)self, &nt, depth + 1, diag))) return r;
        } else if (tok_is(&t, "End")) {
            if ((r = expect(lx, "Site", diag)) || (r = expect(lx, "{", diag)) || (r = expect(lx, "OFFSET", diag)))
                return r;
            pp_vec3 o;
            if ((r = read_float(lx, &o.x, "expected an OFFSET number", diag)) ||
                (r = read_float(lx, &o.y, "expected an OFFSET number", diag)) ||
                (r = read_float(lx, &o.z, "expected an OFFSET number", diag)) || (r = expect(lx, "}", diag)))
                return r;
            b->joints[self].end_offset = o;
            b->joints[self].has_end_site = 1;
        } else {
            return err_at(lx, PP_ERR_PARSE, t.line, t.col, "expected OFFSET, CHANNELS, JOINT, End Site or '}'", &t, diag);
        }
    }
    if (!have_offset)
        return err_at(lx, PP_ERR_PARSE, name_tok->line, name_tok->col, "joint has no OFFSET", name_tok, diag);
    return PP_OK;
}

pp_result pp_bvh_parse(const char *text, size_t size, const char *name, pp_bvh **out, pp_diag *diag) {
    *out = NULL;
    lexer lx = {text, size, 0, 1, 1, name ? name : "<bvh>"};
    builder b = {NULL, 0, 0, 0};
    float *motion = NULL;
    pp_result r = expect(&lx, "HIERARCHY", diag);
    if (r) goto fail;
    token t;
    for (;;) {
        if (!next_token(&lx, &t)) {
            r = err_at(&lx, PP_ERR_TRUNCATED, t.line, t.col, "expected ROOT or MOTION", NULL, diag);
            goto fail;
        }
        if (tok_is(&t, "MOTION")) break;
        if (!tok_is(&t, "ROOT")) {
            r = err_at(&lx, PP_ERR_PARSE, t.line, t.col, "expected ROOT or MOTION", &t, diag);
            goto fail;
        }
        token nt;
        if (!next_token(&lx, &nt) || tok_is(&nt, "{")) {
            r = err_at(&lx, PP_ERR_PARSE, nt.line, nt.col, "expected a joint name after ROOT", &nt, diag);
            goto fail;
        }
        if ((r = parse_joint(&lx, &b, -1, &nt, 0, diag))) goto fail;
    }
    if (b.count == 0) {
        r = err_at(&lx, PP_ERR_PARSE, t.line, t.col, "MOTION before any ROOT joint", &t, diag);
        goto fail;
    }
    /* "Frames: N" (the colon may be its own token) */
    if (!next_token(&lx, &t) || !(tok_is(&t, "Frames:") || tok_is(&t, "Frames"))) {
        r = err_at(&lx, t.len ? PP_ERR_PARSE : PP_ERR_TRUNCATED, t.line, t.col, "expected 'Frames:'", &t, diag);
        goto fail;
    }
    if (tok_is(&t, "Frames") && (r = expect(&lx, ":", diag))) goto fail;
    uint32_t frames = 0;
    if (!next_token(&lx, &t) || !tok_uint(&t, &frames) || frames == 0 || frames > PP_BVH_MAX_FRAMES) {
        r = err_at(&lx, t.len ? PP_ERR_PARSE : PP_ERR_TRUNCATED, t.line, t.col,
                   "expected a frame count between 1 and 1000000", &t, diag);
        goto fail;
    }
    if ((r = expect(&lx, "Frame", diag))) goto fail;
    if (!next_token(&lx, &t) || !(tok_is(&t, "Time:") || tok_is(&t, "Time"))) {
        r = err_at(&lx, t.len ? PP_ERR_PARSE : PP_ERR_TRUNCATED, t.line, t.col, "expected 'Time:'", &t, diag);
        goto fail;
    }
    if (tok_is(&t, "Time") && (r = expect(&lx, ":", diag))) goto fail;
    float ft = 0.0f;
    if (!next_token(&lx, &t) || !tok_float(&t, &ft) || !(ft > 0.0f) || ft > 10.0f) {
        r = err_at(&lx, t.len ? PP_ERR_PARSE : PP_ERR_TRUNCATED, t.line, t.col,
                   "expected a frame time in seconds (> 0)", &t, diag);
        goto fail;
    }
    size_t nvalues = 0;
    if (!pp_size_mul(frames, b.channels, &nvalues) || nvalues > PP_BVH_MAX_VALUES) {
        r = pp_diag_set(diag, PP_ERR_LIMIT, lx.name, t.line, t.col,
                        "%u frames x %u channels is more than the limit of %u motion values (PP_BVH_MAX_VALUES)",
                        frames, (unsigned)b.channels, PP_BVH_MAX_VALUES);
        goto fail;
    }
    /* every value takes at least two bytes ("0 "): a short file cannot hold the frames it
     * declares; refuse before allocating much for them (small motions report where the
     * values run out instead) */
    if (nvalues > 65536 && nvalues > (lx.size - lx.pos) / 2 + 1) {
        r = pp_diag_set(diag, PP_ERR_TRUNCATED, lx.name, t.line, t.col,
                        "%u frames x %u channels declared, the %zu bytes left can hold at most %zu values",
                        frames, (unsigned)b.channels, lx.size - lx.pos, (lx.size - lx.pos) / 2 + 1);
        goto fail;
    }
    motion = (float *)malloc((nvalues ? nvalues : 1) * sizeof(float));
    if (!motion) {
        r = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, lx.name, 0, 0, "out of memory");
        goto fail;
    }
    /* Rows: one per line, exactly b.channels numbers each. */
    skip_space(&lx, 0);
    for (uint32_t f = 0; f < frames; ++f) {
        skip_space(&lx, 0);
        if (lx.pos >= lx.size) {
            char msg[128];
            snprintf(msg, sizeof msg, "motion ends after %u of %u frames", f, frames);
            r = err_at(&lx, PP_ERR_TRUNCATED, lx.line, lx.col, msg, NULL, diag);
            goto fail;
        }
        int row_line = lx.line;
        uint32_t k = 0;
        for (;;) {
            if (skip_space(&lx, 1) || lx.pos >= lx.size) break;
            token nt;
            next_token(&lx, &nt);
            if (k >= b.channels) {
                char msg[128];
                snprintf(msg, sizeof msg, "frame %u has more than the %u declared channel values", f, b.channels);
                r = err_at(&lx, PP_ERR_PARSE, nt.line, nt.col, msg, &nt, diag);
                goto fail;
            }
            if (!tok_float(&nt, &motion[(size_t)f * b.channels + k])) {
                r = err_at(&lx, PP_ERR_PARSE, nt.line, nt.col, "expected a finite number", &nt, diag);
                goto fail;
            }
            ++k;
        }
        if (k != b.channels) {
            char msg[128];
            snprintf(msg, sizeof msg, "frame %u has %u values, the hierarchy declares %u channels", f, k, b.channels);
            r = err_at(&lx, lx.pos >= lx.size ? PP_ERR_TRUNCATED : PP_ERR_PARSE, row_line, 1, msg, NULL, diag);
            goto fail;
        }
    }
    pp_bvh *bvh = (pp_bvh *)calloc(1, sizeof *bvh);
    if (!bvh) {
        r = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, lx.name, 0, 0, "out of memory");
        goto fail;
    }
    bvh->joint_count = b.count;
    bvh->joints = b.joints;
    bvh->channel_count = b.channels;
    bvh->frame_count = frames;
    bvh->frame_time = ft;
    bvh->motion = motion;
    *out = bvh;
    return PP_OK;
fail:
    free(b.joints);
    free(motion);
    return r;
}

pp_result pp_bvh_load(const char *path, pp_bvh **out, pp_diag *diag) {
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) return pp_diag_set(diag, PP_ERR_NOT_FOUND, path, 0, 0, "cannot open file");
    char *buf = NULL;
    size_t size = 0, cap = 0;
    for (;;) {
        if (cap - size < 65536) {
            size_t nc = cap ? cap * 2 : 1 << 20;
            if (nc > ((size_t)1 << 31)) {
                fclose(f);
                free(buf);
                return pp_diag_set(diag, PP_ERR_LIMIT, path, 0, 0, "file larger than 2 GiB");
            }
            char *nb = (char *)realloc(buf, nc);
            if (!nb) {
                fclose(f);
                free(buf);
                return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, path, 0, 0, "out of memory");
            }
            buf = nb;
            cap = nc;
        }
        size_t got = fread(buf + size, 1, cap - size, f);
        size += got;
        if (got == 0) break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "read error");
    }
    pp_result r = pp_bvh_parse(buf, size, path, out, diag);
    free(buf);
    return r;
}

void pp_bvh_free(pp_bvh *bvh) {
    if (!bvh) return;
    free(bvh->joints);
    free(bvh->motion);
    free(bvh);
}

void pp_bvh_local(const pp_bvh *bvh, uint32_t frame, uint32_t joint, pp_transform *out) {
    const pp_bvh_joint *j = &bvh->joints[joint];
    const float *row = bvh->motion + (size_t)frame * bvh->channel_count + j->first_channel;
    pp_vec3 t = j->offset;
    pp_quat q = pp_quat_identity();
    for (uint32_t k = 0; k < j->channel_count; ++k) {
        float v = row[k];
        switch (j->channels[k]) {
        case PP_BVH_XPOSITION: t.x = v; break;
        case PP_BVH_YPOSITION: t.y = v; break;
        case PP_BVH_ZPOSITION: t.z = v; break;
        default: {
            pp_vec3 axis = j->channels[k] == PP_BVH_XROTATION   ? pp_v3(1, 0, 0)
                           : j->channels[k] == PP_BVH_YROTATION ? pp_v3(0, 1, 0)
                                                                : pp_v3(0, 0, 1);
            q = pp_quat_mul(q, pp_quat_axis_angle(axis, v * (PP_PI / 180.0f)));
        }
        }
    }
    out->rotation = pp_quat_normalize(q);
    out->translation = t;
    out->scale = pp_v3(1, 1, 1);
}

int32_t pp_bvh_find_joint(const pp_bvh *bvh, const char *name) {
    for (uint32_t i = 0; i < bvh->joint_count; ++i)
        if (strcmp(bvh->joints[i].name, name) == 0) return (int32_t)i;
    return -1;
}

float pp_bvh_rest_height(const pp_bvh *bvh) {
    float lo = INFINITY, hi = -INFINITY;
    pp_vec3 *pos = (pp_vec3 *)malloc((size_t)bvh->joint_count * sizeof *pos);
    if (!pos) return 0.0f;
    for (uint32_t i = 0; i < bvh->joint_count; ++i) {
        const pp_bvh_joint *j = &bvh->joints[i];
        pos[i] = j->parent >= 0 ? pp_v3_add(pos[j->parent], j->offset) : pp_v3(0, 0, 0);
        lo = fminf(lo, pos[i].y);
        hi = fmaxf(hi, pos[i].y);
        if (j->has_end_site) {
            float y = pos[i].y + j->end_offset.y;
            lo = fminf(lo, y);
            hi = fmaxf(hi, y);
        }
    }
    free(pos);
    return hi > lo ? hi - lo : 0.0f;
}

float pp_bvh_guess_unit_scale(const pp_bvh *bvh, const char **out_unit_name_or_null) {
    static const float scales[5] = {1.0f, 0.056444f, 0.0254f, 0.01f, 0.001f};
    static const char *names[5] = {"m", "CMU units", "inches", "cm", "mm"};
    float h = pp_bvh_rest_height(bvh);
    int best = 0;
    if (h > 0.0f) {
        float best_err = INFINITY;
        for (int i = 0; i < 5; ++i) {
            float e = fabsf(logf(h * scales[i] / 1.7f));
            if (e < best_err) {
                best_err = e;
                best = i;
            }
        }
    }
    if (out_unit_name_or_null) *out_unit_name_or_null = names[best];
    return scales[best];
}
