/* fuzz_sm.c: libFuzzer harness of the state machine: compile the input (YAML limits,
 * schema, expressions, graph checks), run an instance for some steps over changing
 * contexts (NaN included) and requests, write the DOT graph, then bind the machine to the
 * character fixture pack (tests/runtime/character/character_fixture.h, built once) and
 * update a character for a few frames when the binding succeeds.
 * Run: scripts/fuzz.sh build-fuzz 60 (seeds: tests/fuzz/corpus/sm/). */
#include "character_fixture.h"
#include "pp_sm.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static volatile uint32_t sink;
static cf_pack g_pack;
static int g_pack_state; /* 0 not built, 1 ok, -1 failed */

static void run_instance(const pp_sm_def *def, const uint8_t *data, size_t size) {
    pp_sm_instance inst;
    pp_sm_instance_init(&inst, def);
    const uint32_t nv = pp_sm_def_var_count(def), ns = pp_sm_def_state_count(def);
    for (uint32_t step = 0; step < 48; ++step) {
        for (uint32_t v = 0; v < nv && v < PP_SM_MAX_VARS; ++v) {
            uint8_t b = size ? data[(step * 7u + v) % size] : 0;
            inst.vars[v] = b == 0xff ? NAN : (float)(b % 16) * 0.25f - 1.0f;
        }
        if (size && (data[step % size] & 0x11) == 0x11 && ns) (void)pp_sm_request(&inst, data[step % size] % ns, -1.0f);
        pp_sm_step s;
        if (pp_sm_update(&inst, 1.0f / 30.0f, &s) != PP_OK) abort();
        if (inst.state >= ns) abort();
        sink += s.changed;
    }
    char dot[8192];
    size_t len = 0;
    (void)pp_sm_def_write_dot(def, dot, sizeof dot, &len);
    sink += (uint32_t)len;
}

static void run_character(const pp_sm_def *sm) {
    if (g_pack_state == 0) {
        pp_diag d = {0};
        g_pack_state = cf_pack_create(&g_pack, 0, &d) == PP_OK ? 1 : -1;
    }
    if (g_pack_state != 1) return;
    pp_character_def *def = NULL;
    pp_character_def_desc dd;
    memset(&dd, 0, sizeof dd);
    pp_diag d = {0};
    if (pp_character_def_create(g_pack.pack, sm, &dd, &def, &d) != PP_OK) {
        if (d.message[0] == '\0') abort();
        return;
    }
    pp_character *ch = NULL;
    if (pp_character_create(def, NULL, &ch, &d) == PP_OK) {
        for (int f = 0; f < 30; ++f) {
            pp_phone_sample s;
            memset(&s, 0, sizeof s);
            s.time = f / 30.0;
            s.position = pp_v3(0.05f * (float)f, 1.2f, -1.0f);
            s.orientation = pp_quat_identity();
            s.touch = f > 10 && f < 20;
            pp_character_frame fr;
            if (pp_character_update(ch, &s, 1.0f / 30.0f, &fr, NULL, &d) != PP_OK) break;
            sink += fr.state_changed;
        }
        pp_character_destroy(ch);
    }
    pp_character_def_destroy(def);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    pp_result r = pp_sm_def_load_memory((const char *)data, size, "fuzz.sm.yaml", NULL, &def, &diag);
    if (r != PP_OK) {
        if (diag.message[0] == '\0' || diag.code != r || def) abort();
        return 0;
    }
    run_instance(def, data, size);
    run_character(def);
    pp_sm_def_destroy(def);
    return 0;
}
