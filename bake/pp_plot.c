/* pp_plot.c: the lookup plot (paper Fig. 4), rendered in plain C (see pp_plot.h). */
#include "pp_plot.h"

#include "pp_math.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 5x7 glyphs, one byte per row, bit 4 = leftmost column. */
typedef struct glyph { char c; uint8_t rows[7]; } glyph;
static const glyph font[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}}, {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}}, {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}}, {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}}, {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}}, {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}}, {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}}, {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}}, {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}}, {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}}, {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}}, {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}}, {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}}, {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}}, {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}}, {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'x', {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11}}, {'*', {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00}},
    {'\'', {0x04, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00}}, {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
    {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}},
};

static const uint8_t *find_glyph(char c) {
    if (c != 'x') c = (char)toupper((unsigned char)c);
    for (size_t i = 0; i < sizeof font / sizeof font[0]; ++i)
        if (font[i].c == c) return font[i].rows;
    return NULL;
}

uint32_t pp_plot_text_width(const char *text) { return (uint32_t)strlen(text) * 6u; }

typedef struct canvas { uint8_t *px; int w, h; } canvas;
typedef struct rgb { uint8_t r, g, b; } rgb;

static void set_px(canvas *c, int x, int y, rgb col) {
    if (x < 0 || y < 0 || x >= c->w || y >= c->h) return;
    uint8_t *p = c->px + ((size_t)y * (size_t)c->w + (size_t)x) * 3;
    p[0] = col.r;
    p[1] = col.g;
    p[2] = col.b;
}
static void fill_rect(canvas *c, int x0, int y0, int x1, int y1, rgb col) {
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) set_px(c, x, y, col);
}
static void line(canvas *c, int x0, int y0, int x1, int y1, int thick, rgb col) {
    int dx = abs(x1 - x0), dy = -abs(y1 - y0), sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    int err = dx + dy, guard = 0;
    for (;;) {
        fill_rect(c, x0 - thick / 2, y0 - thick / 2, x0 + (thick - 1) / 2, y0 + (thick - 1) / 2, col);
        if ((x0 == x1 && y0 == y1) || ++guard > 100000) break;
        int e2 = 2 * err;
        if (e2 >= dy) { err += dy; x0 += sx; }
        if (e2 <= dx) { err += dx; y0 += sy; }
    }
}
static void text(canvas *c, int x, int y, int scale, rgb col, const char *s) {
    for (; *s; ++s, x += 6 * scale) {
        const uint8_t *g = find_glyph(*s);
        if (!g) continue;
        for (int r = 0; r < 7; ++r)
            for (int k = 0; k < 5; ++k)
                if (g[r] & (0x10 >> k)) fill_rect(c, x + k * scale, y + r * scale, x + k * scale + scale - 1,
                                                  y + r * scale + scale - 1, col);
    }
}
/* text rotated 90 degrees counter-clockwise, reading bottom to top, starting at (x, y) */
static void text_up(canvas *c, int x, int y, int scale, rgb col, const char *s) {
    for (; *s; ++s, y -= 6 * scale) {
        const uint8_t *g = find_glyph(*s);
        if (!g) continue;
        for (int r = 0; r < 7; ++r)
            for (int k = 0; k < 5; ++k)
                if (g[r] & (0x10 >> k))
                    fill_rect(c, x + r * scale, y - k * scale - scale + 1, x + r * scale + scale - 1,
                              y - k * scale, col);
    }
}

typedef struct view { double x0, x1, y0, y1; int left, right, top, bottom; } view;
static int px_x(const view *v, double u) { return v->left + (int)lround((u - v->x0) / (v->x1 - v->x0) * (v->right - v->left)); }
static int px_y(const view *v, double u) { return v->bottom - (int)lround((u - v->y0) / (v->y1 - v->y0) * (v->bottom - v->top)); }

static double nice_step(double range) {
    double raw = range / 5.0, mag = pow(10.0, floor(log10(raw)));
    double n = raw / mag;
    return (n < 1.5 ? 1.0 : n < 3.5 ? 2.0 : n < 7.5 ? 5.0 : 10.0) * mag;
}

static void axis_ticks(canvas *c, const view *v, int vertical, rgb ink) {
    double lo = vertical ? v->y0 : v->x0, hi = vertical ? v->y1 : v->x1;
    double step = nice_step(hi - lo);
    for (double t = ceil(lo / step) * step; t <= hi + 1e-9; t += step) {
        char buf[32];
        snprintf(buf, sizeof buf, "%.3g", fabs(t) < 1e-9 ? 0.0 : t);
        if (vertical) {
            int y = px_y(v, t);
            line(c, v->left - 5, y, v->left, y, 1, ink);
            text(c, v->left - 8 - (int)pp_plot_text_width(buf) * 2, y - 7, 2, ink, buf);
        } else {
            int x = px_x(v, t);
            line(c, x, v->bottom, x, v->bottom + 5, 1, ink);
            text(c, x - (int)pp_plot_text_width(buf), v->bottom + 10, 2, ink, buf);
        }
    }
}

pp_result pp_plot_render(const pp_plot_desc *d, pp_image *out, pp_diag *diag) {
    if (!d || !d->table || !d->border || !out)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "plot: NULL argument");
    const pp_lookup_table *t = d->table;
    const pp_lookup_border *b = d->border;
    if (t->dim < 1 || t->dim > 2 || !t->probe_u || !t->probe_p)
        return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0,
                           "plot: only 1D and 2D lookup tables are drawn (this one has %u axes)", t->dim);
    int w = d->width ? (int)d->width : 800, h = d->height ? (int)d->height : 600;
    if (w < 200 || h < 150 || w > 8192 || h > 8192)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "plot: size %dx%d out of range", w, h);
    canvas c = {(uint8_t *)malloc((size_t)w * (size_t)h * 3), w, h};
    if (!c.px) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "plot: out of memory");
    memset(c.px, 255, (size_t)w * (size_t)h * 3);
    const rgb ink = {20, 20, 20}, grey = {200, 200, 200}, green = {0, 150, 60};

    int sa = 0;
    for (uint32_t j = 0; j < t->dim; ++j)
        if (t->axes[j].kind == PP_LOOKUP_AXIS_SPEED) { sa = (int)j; break; }
    int oa = t->dim == 2 ? 1 - sa : -1;

    /* examples: default = just outside the border */
    float ex[PP_PLOT_MAX_EXAMPLES][PP_LOOKUP_MAX_DIM];
    uint32_t exn = d->example_count > PP_PLOT_MAX_EXAMPLES ? PP_PLOT_MAX_EXAMPLES : d->example_count;
    memcpy(ex, d->examples, sizeof ex);
    float smin = t->u_min[sa], smax = t->u_max[sa];
    float srange = smax - smin > 0.0f ? smax - smin : 1.0f;
    if (exn == 0) {
        if (oa >= 0) {
            float omin = t->u_min[oa], omax = t->u_max[oa], orange = omax - omin;
            static const float fx[] = {1.25f, 1.15f, 1.2f, 0.5f}, fy[] = {0.5f, 0.15f, 0.9f, 1.12f};
            for (uint32_t i = 0; i < 4; ++i) {
                ex[i][sa] = smin + fx[i] * srange;
                ex[i][oa] = omin + fy[i] * orange;
            }
            exn = 4;
        } else {
            ex[0][0] = smin + 1.3f * srange;
            exn = 1;
        }
    }
    pp_border_projection proj[PP_PLOT_MAX_EXAMPLES];
    for (uint32_t i = 0; i < exn; ++i)
        if (pp_lookup_border_project(b, ex[i], &proj[i]) != PP_OK) {
            memset(&proj[i], 0, sizeof proj[i]);
            memcpy(proj[i].u, ex[i], sizeof proj[i].u);
            proj[i].speed_factor = 1.0f;
            proj[i].inside = true;
        }

    view v;
    v.left = 110;
    v.right = w - 110;
    v.top = 60;
    v.bottom = h - 80;
    double x0 = smin, x1 = smax, y0 = 0.0, y1 = 1.0;
    if (oa >= 0) { y0 = t->u_min[oa]; y1 = t->u_max[oa]; }
    for (uint32_t i = 0; i < exn; ++i) {
        if (ex[i][sa] < x0) x0 = ex[i][sa];
        if (ex[i][sa] > x1) x1 = ex[i][sa];
        if (oa >= 0 && ex[i][oa] < y0) y0 = ex[i][oa];
        if (oa >= 0 && ex[i][oa] > y1) y1 = ex[i][oa];
    }
    if (!(x1 > x0)) x1 = x0 + 1.0;
    if (!(y1 > y0)) y1 = y0 + 1.0;
    double mx = 0.05 * (x1 - x0), my = 0.05 * (y1 - y0);
    v.x0 = x0 - mx;
    v.x1 = x1 + mx;
    v.y0 = y0 - my;
    v.y1 = y1 + my;

    /* frame, grid and axes */
    line(&c, v.left, v.bottom, v.right, v.bottom, 2, ink);
    line(&c, v.left, v.bottom, v.left, v.top, 2, ink);
    axis_ticks(&c, &v, 0, ink);
    axis_ticks(&c, &v, 1, ink);
    const char *xname = d->axis_names[sa] ? d->axis_names[sa] : "speed (m/s)";
    text(&c, (v.left + v.right) / 2 - (int)pp_plot_text_width(xname), h - 40, 2, ink, xname);
    const char *yname = oa >= 0 ? (d->axis_names[oa] ? d->axis_names[oa] : "u1") : "p_vel";
    text_up(&c, 14, (v.top + v.bottom) / 2 + (int)pp_plot_text_width(yname), 2, ink, yname);
    if (d->title) text(&c, v.left, 12, 2, ink, d->title);
    const char *legend = "red = p_vel 1, blue = p_vel 0; squares: input -> projection x speed factor";
    text(&c, v.left, 34, 1, (rgb){200, 0, 40}, legend);

    if (oa >= 0) {
        /* border polygon */
        for (uint32_t i = 0; i < b->vertex_count && b->dim == 2; ++i) {
            uint32_t j = (i + 1) % b->vertex_count;
            line(&c, px_x(&v, b->vertices[i * 2 + sa]), px_y(&v, b->vertices[i * 2 + oa]),
                 px_x(&v, b->vertices[j * 2 + sa]), px_y(&v, b->vertices[j * 2 + oa]), 2, ink);
        }
        /* probes */
        for (uint32_t k = 0; k < t->probe_count; ++k) {
            float pv = pp_clampf(t->probe_p[k * 2 + sa], 0.0f, 1.0f);
            rgb col = {(uint8_t)lroundf(255.0f * pv), 30, (uint8_t)lroundf(255.0f * (1.0f - pv))};
            int x = px_x(&v, t->probe_u[k * 2 + sa]), y = px_y(&v, t->probe_u[k * 2 + oa]);
            fill_rect(&c, x - 2, y - 2, x + 2, y + 2, col);
        }
        /* examples and their projections */
        for (uint32_t i = 0; i < exn; ++i) {
            int xa = px_x(&v, ex[i][sa]), ya = px_y(&v, ex[i][oa]);
            int xb = px_x(&v, proj[i].u[sa]), yb = px_y(&v, proj[i].u[oa]);
            line(&c, xa, ya, xb, yb, 1, green);
            for (int e = -6; e <= 6; ++e) {
                set_px(&c, xa + e, ya - 6, green);
                set_px(&c, xa + e, ya + 6, green);
                set_px(&c, xa - 6, ya + e, green);
                set_px(&c, xa + 6, ya + e, green);
            }
            fill_rect(&c, xb - 4, yb - 4, xb + 4, yb + 4, green);
            char buf[32];
            snprintf(buf, sizeof buf, "x%.2f", (double)proj[i].speed_factor);
            text(&c, xa + 10, ya - 7, 2, green, buf);
        }
    } else {
        /* 1D: p_vel against u; border interval as vertical lines */
        for (uint32_t k = 0; k + 1 < t->probe_count; ++k)
            line(&c, px_x(&v, t->probe_u[k]), px_y(&v, t->probe_p[k]), px_x(&v, t->probe_u[k + 1]),
                 px_y(&v, t->probe_p[k + 1]), 2, (rgb){200, 0, 40});
        for (uint32_t i = 0; i < b->vertex_count && b->dim == 1; ++i)
            line(&c, px_x(&v, b->vertices[i]), v.top, px_x(&v, b->vertices[i]), v.bottom, 1, grey);
        for (uint32_t i = 0; i < exn; ++i) {
            int xa = px_x(&v, ex[i][0]), xb = px_x(&v, proj[i].u[0]), y = px_y(&v, 1.0);
            line(&c, xa, y, xb, y, 1, green);
            fill_rect(&c, xb - 4, y - 4, xb + 4, y + 4, green);
        }
    }
    out->width = (uint32_t)w;
    out->height = (uint32_t)h;
    out->channels = 3;
    out->pixels = c.px;
    return PP_OK;
}

pp_result pp_plot_write_png(const char *path, const pp_plot_desc *d, pp_diag *diag) {
    pp_image img = {0, 0, 0, NULL};
    pp_result r = pp_plot_render(d, &img, diag);
    if (r != PP_OK) return r;
    r = pp_image_write(path, &img, diag);
    free(img.pixels);
    return r;
}
