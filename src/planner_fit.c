/* SPDX-License-Identifier: BSD-3-Clause */
/* skerry_memsize_for: limits and pool fitted to one map, request and settings, by
   running steps 1-2 of the request and reading what they needed (p->need, the arena's
   high-water); step 3 and the slots are then sized by skerry_memsize from the
   fitted limits (planner_mem.c). */
#include "planner_steps.h"
#include "nlp.h"

static int imin(int a, int b) { return a < b ? a : b; }
static int imax(int a, int b) { return a > b ? a : b; }

skerry_status skerry_memsize_for(skerry_planner *p, const skerry_pose *start,
                                 const skerry_pose *goal, const skerry_settings *s,
                                 skerry_limits *fitted, size_t *bytes)
{
    skerry_settings defs, s2;
    skerry_result res;
    skerry_info info;
    skerry_limits f;
    skerry_status st;
    if (bytes) *bytes = 0;
    if (!sk_planner_valid(p) || !fitted || !bytes) return SKERRY_E_ARG;
    if (!s) { skerry_settings_default(&defs); s = &defs; }
    s2 = *s;
    if (s2.steps > 2) s2.steps = 2;
    /* steps 1-2 as the plan runs them: they count what it needs (p->need) */
    st = skerry_plan(p, start, goal, &s2, &res, &info);
    if (st != SKERRY_OK) return st;
    f = p->lim;
    f.max_map_vertices = imin(f.max_map_vertices, imax(4, p->map_desc_npts));
    f.max_map_rings = imin(f.max_map_rings, imax(1, p->map_desc_nrings));
    if (!s->roadmap_builder) {   /* a plug-in gets max_nodes whatever it uses */
        f.max_generators = imin(f.max_generators, imax(3, p->need.generators));
        f.max_nodes = imin(f.max_nodes, imax(2, p->need.nodes));
    }
    /* max_path stays: the refinement's buffers and saturation follow it */
    if (f.max_intervals > 0) {
        int need = imax(1, p->need.intervals);
        if (s->steps == 3 && info.intervals > 0) {
            /* step 3's grid: N S <= SK_SUBSTEPS_PER_INTERVAL_BUDGET max_intervals */
            long NS = (long)info.intervals * sk_nlp_default_substeps(info.t_max_s, info.intervals);
            int q = (int)((NS + SK_SUBSTEPS_PER_INTERVAL_BUDGET - 1) / SK_SUBSTEPS_PER_INTERVAL_BUDGET);
            need = imax(need, q);
        }
        f.max_intervals = imin(f.max_intervals, need);
    }
    /* steps 1-2 of this request, measured: they allocate by the counts above and
       by max_path, so the fitted planner's steps 1-2 take the same */
    f.steps12_bytes = p->arena.high - p->work_mark;
    f.map_bytes = p->map_mark;   /* the map region: the same for the same map */
    f.steps12_seal = sk_limits_seal(&f);
    *fitted = f;
    *bytes = skerry_memsize(&f);
    return *bytes > 0 ? SKERRY_OK : SKERRY_E_ARG;
}
