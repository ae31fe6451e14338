/* SPDX-License-Identifier: BSD-3-Clause */
/* libFuzzer target: bytes -> skerry_vessel_parse (include/skerry_stage.h). An error
   must name the source; an accepted vessel must have the properties the parser
   promises (finite inertia and inverse, valid ranges) and is then used for a steps=2
   plan on a small synthetic map (fz_plan_island). */
#include <math.h>
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    skerry_planner *p = fz_planner();
    skerry_vessel_params v;
    skerry_error err;
    skerry_status st;
    int i;
    st = skerry_vessel_parse(&v, (const char *)data, size, "fuzz.vessel", &err);
    if (st != SKERRY_OK) {
        if (st != SKERRY_E_PARSE) abort();
        fz_check_error(&err, "fuzz.vessel");
        return 0;
    }
    for (i = 0; i < 9; i++) if (!isfinite(v.M[i]) || !isfinite(v.Minv[i])) abort();
    if (!(v.X_min_N < v.X_max_N && v.u_min_mps < v.u_max_mps && v.length_m > 0
          && v.beam_m > 0 && v.r_max_radps > 0 && v.v_max_mps > 0)) abort();
    if (memchr(v.name, '\0', sizeof v.name) == NULL) abort();
    (void)fz_plan_island(p, fz_hash(data, size), &v);
    return 0;
}
