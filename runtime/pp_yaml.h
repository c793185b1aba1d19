/* pp_yaml.h: limits on a YAML text, checked while it is parsed, before a document is built.
 *
 * Purpose
 *   libyaml builds a whole document tree before the project's loaders (the state machine,
 *   the bake manifest) look at it, and its scanner is quadratic in the nesting depth of
 *   flow collections ("[[[[..."): 40,000 levels took 5 s, 500,000 more than 15 minutes.
 *   pp_yaml_check runs libyaml's event parser over the text and stops at the first event
 *   past a limit, so any text up to max_bytes is refused or accepted in linear time; the
 *   loader then builds the document knowing its size is bounded. pp_yaml_find_duplicate
 *   finds a repeated mapping key in linear time (hashing), where comparing every pair was
 *   quadratic (85,000 keys: 103 s).
 *
 * Errors: PP_ERR_LIMIT with file:line:col of the event past the limit; the message names the
 *   limit and the value ("nesting deeper than 64 levels"). A YAML syntax error is not reported
 *   here (PP_OK): the loader reports it in its own words when it parses the same text,
 *   at the same place, after the same bounded amount of work.
 *
 * Threading: no state; reentrant. */
#ifndef PP_YAML_H
#define PP_YAML_H

#include "pp_base.h"

#include <yaml.h>

#ifdef __cplusplus
extern "C" {
#endif

#define PP_YAML_MAX_DEPTH 64          /* nested mappings and sequences */
#define PP_YAML_MAX_ENTRIES 4096      /* items of one sequence, pairs of one mapping */
#define PP_YAML_MAX_NODES (1u << 18)  /* scalars, collections and aliases in the document */

typedef struct pp_yaml_limits {
    size_t max_bytes;       /* 0 = no size limit */
    uint32_t max_depth;     /* 0 = PP_YAML_MAX_DEPTH (at most PP_YAML_MAX_DEPTH) */
    uint32_t max_entries;   /* 0 = PP_YAML_MAX_ENTRIES */
    uint32_t max_nodes;     /* 0 = PP_YAML_MAX_NODES */
    const char *what;       /* "state machine", "manifest": for the messages */
} pp_yaml_limits;

pp_result pp_yaml_check(const char *text, size_t size, const char *file, const pp_yaml_limits *limits,
                        pp_diag *diag);

/* The pair index of the first key of a mapping node that repeats an earlier scalar key, or
 * -1; *out_first is the index of that earlier pair. Keys that are not scalars are skipped. */
int pp_yaml_find_duplicate(yaml_document_t *doc, const yaml_node_t *mapping, int *out_first);

#ifdef __cplusplus
}
#endif
#endif /* PP_YAML_H */
