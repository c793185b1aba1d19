/* pp_yaml.c: YAML limits checked on events, linear duplicate keys (see pp_yaml.h). */
#include "pp_yaml.h"

#include <string.h>

pp_result pp_yaml_check(const char *text, size_t size, const char *file, const pp_yaml_limits *limits,
                        pp_diag *diag) {
    const char *what = limits && limits->what ? limits->what : "YAML text";
    uint32_t max_depth = limits && limits->max_depth ? limits->max_depth : PP_YAML_MAX_DEPTH;
    if (max_depth > PP_YAML_MAX_DEPTH) max_depth = PP_YAML_MAX_DEPTH;
    const uint32_t max_entries = limits && limits->max_entries ? limits->max_entries : PP_YAML_MAX_ENTRIES;
    const uint32_t max_nodes = limits && limits->max_nodes ? limits->max_nodes : PP_YAML_MAX_NODES;
    if (limits && limits->max_bytes && size > limits->max_bytes)
        return pp_diag_set(diag, PP_ERR_LIMIT, file, 0, 0, "the %s is %zu bytes, more than the limit of %zu bytes",
                           what, size, limits->max_bytes);
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser))
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, file, 0, 0, "out of memory (YAML parser)");
    yaml_parser_set_input_string(&parser, (const unsigned char *)(text ? text : ""), size);
    /* entries[d]: items so far in the collection open at depth d (mapping keys and values
     * both count, so a mapping's limit is on 2 * pairs) */
    uint32_t entries[PP_YAML_MAX_DEPTH + 1];
    bool is_map[PP_YAML_MAX_DEPTH + 1];
    uint32_t depth = 0, nodes = 0;
    entries[0] = 0;
    is_map[0] = false;
    pp_result r = PP_OK;
    for (bool done = false; !done && r == PP_OK;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev)) break; /* syntax: the loader reports it */
        const int line = (int)ev.start_mark.line + 1, col = (int)ev.start_mark.column + 1;
        const bool node = ev.type == YAML_SCALAR_EVENT || ev.type == YAML_ALIAS_EVENT ||
                          ev.type == YAML_SEQUENCE_START_EVENT || ev.type == YAML_MAPPING_START_EVENT;
        if (node) {
            if (++nodes > max_nodes)
                r = pp_diag_set(diag, PP_ERR_LIMIT, file, line, col,
                                "the %s has more than %u YAML nodes (the limit)", what, max_nodes);
            else if (depth > 0 && ++entries[depth] > (is_map[depth] ? 2 * max_entries : max_entries))
                r = pp_diag_set(diag, PP_ERR_LIMIT, file, line, col, "a %s with more than %u %s (the limit)",
                                is_map[depth] ? "mapping" : "sequence", max_entries,
                                is_map[depth] ? "keys" : "items");
        }
        if (r == PP_OK) switch (ev.type) {
        case YAML_SEQUENCE_START_EVENT:
        case YAML_MAPPING_START_EVENT:
            if (depth >= max_depth) {
                r = pp_diag_set(diag, PP_ERR_LIMIT, file, line, col,
                                "nesting deeper than %u levels of mappings and sequences (the limit)", max_depth);
                break;
            }
            ++depth;
            entries[depth] = 0;
            is_map[depth] = ev.type == YAML_MAPPING_START_EVENT;
            break;
        case YAML_SEQUENCE_END_EVENT:
        case YAML_MAPPING_END_EVENT:
            if (depth > 0) --depth;
            break;
        case YAML_STREAM_END_EVENT: done = true; break;
        default: break;
        }
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&parser);
    return r;
}

static uint32_t hash_bytes(const unsigned char *s, size_t n) {
    uint32_t h = 2166136261u;
    for (size_t i = 0; i < n; ++i) h = (h ^ s[i]) * 16777619u;
    return h;
}

int pp_yaml_find_duplicate(yaml_document_t *doc, const yaml_node_t *mapping, int *out_first) {
    *out_first = -1;
    if (!mapping || mapping->type != YAML_MAPPING_NODE) return -1;
    const yaml_node_pair_t *pairs = mapping->data.mapping.pairs.start;
    const size_t n = (size_t)(mapping->data.mapping.pairs.top - pairs);
    if (n < 2) return -1;
    /* open addressing, at most half full; slots hold pair index + 1 */
    enum { CAP = 4 * PP_YAML_MAX_ENTRIES };
    uint16_t slots[CAP];
    size_t cap = 16;
    while (cap < 2 * n && cap < CAP) cap *= 2;
    if (2 * n > cap) { /* beyond the event limits: compare pairs (callers checked the size first) */
        for (size_t i = 1; i < n; ++i) {
            const yaml_node_t *k = yaml_document_get_node(doc, pairs[i].key);
            if (!k || k->type != YAML_SCALAR_NODE) continue;
            for (size_t j = 0; j < i; ++j) {
                const yaml_node_t *k2 = yaml_document_get_node(doc, pairs[j].key);
                if (k2 && k2->type == YAML_SCALAR_NODE && k2->data.scalar.length == k->data.scalar.length &&
                    memcmp(k2->data.scalar.value, k->data.scalar.value, k->data.scalar.length) == 0) {
                    *out_first = (int)j;
                    return (int)i;
                }
            }
        }
        return -1;
    }
    memset(slots, 0, cap * sizeof slots[0]);
    for (size_t i = 0; i < n; ++i) {
        const yaml_node_t *k = yaml_document_get_node(doc, pairs[i].key);
        if (!k || k->type != YAML_SCALAR_NODE) continue;
        const unsigned char *s = k->data.scalar.value;
        const size_t len = k->data.scalar.length;
        size_t at = hash_bytes(s, len) & (cap - 1);
        for (;; at = (at + 1) & (cap - 1)) {
            if (slots[at] == 0) {
                slots[at] = (uint16_t)(i + 1);
                break;
            }
            const yaml_node_t *k2 = yaml_document_get_node(doc, pairs[slots[at] - 1].key);
            if (k2->data.scalar.length == len && memcmp(k2->data.scalar.value, s, len) == 0) {
                *out_first = (int)slots[at] - 1;
                return (int)i;
            }
        }
    }
    return -1;
}
