/* character_fixture.h: packs and state machines for the character tests, built from
 * tests/support/fixtures.h (no third-party files). With PP_HAVE_PROBE the pack carries a
 * lookup table and border measured by bake/pp_probe.h (the bake's own measurement). */
#ifndef CHARACTER_FIXTURE_H
#define CHARACTER_FIXTURE_H

#include "fixtures.h"
#include "pp_character.h"
#include "pp_pack_write.h"

/* The fixture's clips are named idle, walk, run, crouch_idle, crouch_walk; blend space
 * "locomotion": speed (measured) x height (linear 0.4..1.2 m) like the puppet's. */
typedef struct cf_pack {
    pp_fixture *fixture;
    pp_pack_writer *writer;   /* owns the pack bytes */
    pp_pack *pack;
} cf_pack;

/* with_lookup = 0 makes a pack without LOOK/BORD sections. Returns PP_OK or the failure. */
pp_result cf_pack_create(cf_pack *out, int with_lookup, pp_diag *diag);
void cf_pack_destroy(cf_pack *p);
/* Writes the pack (atomically) to path; p->pack is reloaded (new pointer). */
pp_result cf_pack_write(cf_pack *p, const char *path, pp_diag *diag);

/* The test machine: locomotion, jump (clip run, landing crouch_idle), ragdoll (default),
 * get_up (clip idle) with the puppet's transitions. */
extern const char cf_sm_text[];

/* Replays a trace file through a new character with mapping m; fills the summary and
 * (optionally) the state sequence "a>b>c" and the first jump fault seen. */
pp_result cf_replay(const pp_character_def *def, const char *trace_path, pp_mapping m, pp_metrics_summary *out,
                    char *states_or_null, size_t states_cap, pp_jump_fault *fault_or_null, pp_diag *diag);

#endif
