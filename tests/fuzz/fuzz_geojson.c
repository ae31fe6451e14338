/* SPDX-License-Identifier: BSD-3-Clause */
/* libFuzzer target: bytes -> geojson_load (tools/geojson.h) -> skerry_set_map; when
   the map is accepted, a steps=2 plan with start, goal and settings derived from the
   bytes. Errors must name the source; geojson_free releases everything (LeakSanitizer
   checks). */
#include "fuzz_common.h"
#include "geojson.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    skerry_planner *p = fz_planner();
    geojson_map gm;
    skerry_error err;
    skerry_status st;
    st = geojson_load((const char *)data, size, "fuzz.geojson", NULL, &gm, &err);
    if (st != SKERRY_OK) {
        fz_check_error(&err, "fuzz.geojson");
        return 0;
    }
    st = skerry_set_map(p, &gm.desc, &err);
    if (st == SKERRY_OK) (void)fz_plan(p, fz_hash(data, size), NULL);
    else fz_check_error(&err, "fuzz.geojson");
    geojson_free(&gm);
    return 0;
}
