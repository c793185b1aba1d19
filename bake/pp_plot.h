/* pp_plot.h: the lookup plot of paper Fig. 4 as an image.
 *
 * 2D tables: the probes u*_k drawn in u-space (x = the speed axis, y = the other axis),
 * each coloured by its p_vel (red channel = p_vel, as in the paper; blue = 1 - p_vel),
 * the border polygon in black, the axes with ticks and labels in a tiny built-in 5x7
 * bitmap font, and a few example inputs outside the border (hollow squares) joined to
 * their projections u' on the border (filled squares), labelled with the speed factor.
 * 1D tables: p_vel against u with the border interval marked.
 *
 * Rendering is plain C into an RGB pp_image (deterministic); pp_plot_write_png writes it
 * atomically through OpenImageIO (pp_image_write).
 *
 * Ownership: pp_plot_render allocates out->pixels with malloc; free with pp_image_free.
 *
 * Usage
 *   pp_plot_desc pd = {.table = &t, .border = &b, .title = "locomotion"};
 *   pp_plot_write_png("plot.png", &pd, &diag);
 */
#ifndef PP_PLOT_H
#define PP_PLOT_H

#include "pp_base.h"
#include "pp_lookup.h"
#include "pp_image.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_PLOT_MAX_EXAMPLES 8

typedef struct pp_plot_desc {
    const pp_lookup_table *table;
    const pp_lookup_border *border;
    const char *title;                   /* NULL = none */
    const char *axis_names[PP_LOOKUP_MAX_DIM]; /* NULL = "speed (m/s)" / "u1" */
    uint32_t width, height;              /* 0 = 800 x 600 */
    /* Example inputs (raw u): 0 = a default set just outside the border. */
    uint32_t example_count;
    float examples[PP_PLOT_MAX_EXAMPLES][PP_LOOKUP_MAX_DIM];
} pp_plot_desc;

pp_result pp_plot_render(const pp_plot_desc *desc, pp_image *out, pp_diag *diag);
pp_result pp_plot_write_png(const char *path, const pp_plot_desc *desc, pp_diag *diag);

/* Pixel width of text at scale 1 in the built-in font (6 px per glyph incl. spacing). */
uint32_t pp_plot_text_width(const char *text);

#ifdef __cplusplus
}
#endif
#endif
