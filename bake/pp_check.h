/* pp_check.h: what the bake refuses or warns about in a character and its clips, with the
 * clip, the figure and a hint ("clip 'idle' is placed at speed 0.5 of blend space
 * 'locomotion' but does not move (measured 0.000 m/s): place it at 0 or use a walking
 * clip").
 *
 * Every finding has a stable class name (tests and --allow use the class, never the
 * text) and a severity. An error stops the bake unless its class is allowed
 * (puppet-bake --allow CLASS: the user accepts it knowingly; it is then reported as an
 * allowed warning). Warnings never stop the bake; they go to stderr and the report.
 *
 * Classes (schemas/bake-manifest.schema.json lists them too):
 *   error    foot-off-ground   a foot that never comes near the ground in the clips
 *   error    facing-disagree   moving clips travel in different directions
 *   error    facing-mismatch   character.forward says one direction, the clips another
 *   error    facing-diagonal   a moving clip travels more than 30 degrees off every axis
 *   error    standing-clip     a clip placed at speed > 0 on a measured axis does not move
 *   error    speed-order       clip speeds do not increase along a measured axis
 *   warning  facing-rest       the rest pose's toes point another way than the clips walk
 *   warning  lookup-monotone   the measured probes fold back along the speed axis
 *   warning  turning           a clip turns more than 30 degrees per cycle in a space of
 *                              straight locomotion
 *   warning  speed-variation   an in-place take (not a loop) whose stance speeds vary more
 *                              than 15% (root-motion takes: the importer's warning)
 *   warning  no-feet           no feet: speeds come from root motion only
 *   warning  many-legs         more leg ends than PP_MAX_FEET reach the ground
 *   warning  input-default     a blend-space axis without `input` (a manifest written before
 *                              inputs were declared): it keeps today's rule, file:line:col
 *
 * Ownership: a pp_check_list is a plain value (fixed capacity, no allocation).
 */
#ifndef PP_CHECK_H
#define PP_CHECK_H

#include "pp_base.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_CHECK_MAX 64u
#define PP_CHECK_MAX_ALLOWED 16u

typedef struct pp_check_item {
    char cls[24];        /* stable class name */
    int error;           /* 1: stops the bake (unless allowed); 0: a warning */
    int allowed;         /* an error the user allowed (reported as a warning) */
    char message[640];
} pp_check_item;

typedef struct pp_check_list {
    pp_check_item items[PP_CHECK_MAX];
    uint32_t count;
    uint32_t dropped;    /* findings beyond PP_CHECK_MAX */
    const char *allowed[PP_CHECK_MAX_ALLOWED];
    uint32_t allowed_count;
} pp_check_list;

/* The known classes, NULL-terminated (for --allow's validation and its did-you-mean). */
extern const char *const pp_check_classes[];
/* 1 when name is a known class. */
int pp_check_class_known(const char *name);
/* Adds a finding; an error whose class is in list->allowed becomes an allowed warning. */
void pp_check_add(pp_check_list *list, const char *cls, int error, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* Number of errors that stop the bake. */
uint32_t pp_check_errors(const pp_check_list *list);
/* The first such error, or NULL. */
const pp_check_item *pp_check_first_error(const pp_check_list *list);
/* 1 when a finding of class cls was recorded. */
int pp_check_has(const pp_check_list *list, const char *cls);

/* The checks that need the measured bake (speeds, probes): standing-clip, speed-order,
 * lookup-monotone, turning, speed-variation. */
struct pp_bake_desc;
struct pp_bake_result;
void pp_check_bake(const struct pp_bake_desc *desc, const struct pp_bake_result *result, pp_check_list *list);

#ifdef __cplusplus
}
#endif
#endif
