/* libFuzzer target: bytes -> skerry_vessel_parse (include/skerry_stage.h). An error
   must name the source; an accepted vessel must have the properties the parser
   promises (finite inverse inertia, valid ranges) and is then used for a steps=2
   plan on a small synthetic map (its hull sets the start/goal clearance and the warm
   start integrates its model). */
#include <math.h>
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char island_map[] =
    "skerry-map 1\n"
    "boundary 4\n0 0\n2000 0\n2000 2000\n0 2000\n"
    "land 4\n800 800\n1200 800\n1200 1200\n800 1200\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int loaded;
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
    if (!loaded) {
        if (skerry_load_map_text(p, island_map, sizeof island_map - 1, "island", &err)
            != SKERRY_OK) abort();
        loaded = 1;
    }
    {   /* fixed ends around the island; the hash still picks roadmap and spacing */
        skerry_settings s;
        skerry_vessel vs;
        skerry_pose a, g;
        skerry_result res;
        skerry_info info;
        uint64_t seed = fz_hash(data, size);
        skerry_settings_default(&s);
        s.steps = 2;
        s.roadmap = (fz_next(&seed) & 1) ? SKERRY_ROADMAP_GRID : SKERRY_ROADMAP_VORONOI;
        s.dd_m = 50.0 + 100.0 * fz_unit(&seed);
        s.budget_s = 0;
        vs.params = &v;
        s.vessel = &vs;
        memset(&a, 0, sizeof a);
        memset(&g, 0, sizeof g);
        a.north_m = 200; a.east_m = 200; a.psi_rad = 0.5;
        g.north_m = 1800; g.east_m = 1800;
        st = skerry_plan(p, &a, &g, &s, &res, &info);
        if (info.status != st) abort();
        if (st == SKERRY_OK && res.n_warmstart > 0) {
            for (i = 0; i < res.n_warmstart; i++)
                if (!isfinite(res.warmstart[i].t_s)) abort();
        }
    }
    return 0;
}
