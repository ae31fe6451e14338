/* SPDX-License-Identifier: BSD-3-Clause */
/* libFuzzer target: bytes -> skerry_load_map_text on a planner; when the map loads, a
   steps=2 plan with start, goal and settings derived from the bytes. An error must
   come with a message that names the source. */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    skerry_planner *p = fz_planner();
    skerry_error err;
    skerry_status st;
    st = skerry_load_map_text(p, (const char *)data, size, "fuzz.map", &err);
    if (st != SKERRY_OK) {
        if (st != SKERRY_E_PARSE && st != SKERRY_E_MAP && st != SKERRY_E_CAPACITY
            && st != SKERRY_E_NOMEM) abort();
        fz_check_error(&err, "fuzz.map");
        { skerry_map_info mi; if (skerry_get_map_info(p, &mi) != SKERRY_E_NOMAP) abort(); }
        return 0;
    }
    (void)fz_plan(p, fz_hash(data, size), NULL);
    return 0;
}
