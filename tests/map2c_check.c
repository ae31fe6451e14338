/* SPDX-License-Identifier: BSD-3-Clause */
/* Host check of what ports/baremetal/map2c generated (tests/cli_test.sh compiles this
 * with the generated firmware_map.c and links it against the library):
 *
 * - the compiled-in map is the map file's, vertex for vertex and bit for bit: the
 *   skerry text map given (a plan_cli --export-map) is parsed here by the core's own
 *   reader and compared with fw_map_desc() (counts, ring kinds and extents, points,
 *   origin);
 * - FW_POOL_BYTES is skerry_memsize() of fw_map_limits(), skerry_create() fails one
 *   byte short of it and succeeds with it;
 * - in exactly FW_POOL_BYTES the firmware's plan runs as the firmware runs it
 *   (steps 1-3, the native NLP back end, no projection, no budget, clearance 20 m,
 *   FW_START / FW_GOAL) and succeeds within that pool.
 *
 * usage: map2c_check MAP.txt   (prints one line "map2c_check: ok ..." or says what differs)
 */
#include "firmware_map.h"
#include "skerry.h"
#include "skerry_stage.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(const char *what)
{
    fprintf(stderr, "map2c_check: %s\n", what);
    return 1;
}

int main(int argc, char **argv)
{
    skerry_limits lim, tl;
    skerry_map_desc fw, ref;
    skerry_planner *pl, *tp;
    skerry_settings set;
    skerry_pose start, goal;
    skerry_result res;
    skerry_info info;
    skerry_error e;
    skerry_status st;
    FILE *f;
    char *txt;
    void *tbuf, *pool;
    long n;
    size_t lines = 1, i, tsz;
    int k;

    if (argc != 2) return fail("usage: map2c_check MAP.txt");
    f = fopen(argv[1], "rb");
    if (!f) return fail("cannot open the map text");
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    txt = n > 0 ? malloc((size_t)n) : NULL;
    if (!txt || fread(txt, 1, (size_t)n, f) != (size_t)n) return fail("cannot read the map");
    fclose(f);
    for (i = 0; i < (size_t)n; i++) lines += txt[i] == '\n';

    /* the reference: the map text through the core's parser */
    memset(&tl, 0, sizeof tl);
    tl.max_map_vertices = (int)lines + 16;
    tl.max_map_rings = (int)lines + 4;
    tl.max_generators = 3;
    tl.max_nodes = 2;
    tl.max_path = 2;
    tsz = skerry_memsize(&tl);
    tbuf = malloc(tsz);
    skerry_error_clear(&e);
    if (!tbuf || skerry_create(&tl, tbuf, tsz, NULL, &tp) != SKERRY_OK ||
        skerry_load_map_text(tp, txt, (size_t)n, argv[1], &e) != SKERRY_OK ||
        skerry_get_map(tp, &ref) != SKERRY_OK)
        return fail(e.msg[0] ? e.msg : "the map text does not parse");

    fw_map_desc(&fw);
    if (fw.npts != ref.npts || fw.nrings != ref.nrings) {
        fprintf(stderr, "map2c_check: compiled-in map has %d vertices, %d rings; the map file "
                "%d, %d\n", fw.npts, fw.nrings, ref.npts, ref.nrings);
        return 1;
    }
    for (k = 0; k < fw.nrings; k++)
        if (fw.rings[k].kind != ref.rings[k].kind || fw.rings[k].first != ref.rings[k].first ||
            fw.rings[k].count != ref.rings[k].count) {
            fprintf(stderr, "map2c_check: ring %d differs\n", k);
            return 1;
        }
    for (k = 0; k < fw.npts; k++)
        if (memcmp(&fw.pts[k], &ref.pts[k], sizeof fw.pts[k]) != 0) {
            fprintf(stderr, "map2c_check: vertex %d differs: %.17g %.17g against %.17g %.17g\n",
                    k, fw.pts[k].north_m, fw.pts[k].east_m, ref.pts[k].north_m,
                    ref.pts[k].east_m);
            return 1;
        }
    if (!fw.has_origin || fw.lat0_deg != ref.lat0_deg || fw.lon0_deg != ref.lon0_deg)
        return fail("the origin differs");

    /* the pool: exactly what the limits need */
    fw_map_limits(&lim);
    if (skerry_memsize(&lim) != (size_t)FW_POOL_BYTES) {
        fprintf(stderr, "map2c_check: FW_POOL_BYTES %lu, skerry_memsize %lu\n",
                (unsigned long)FW_POOL_BYTES, (unsigned long)skerry_memsize(&lim));
        return 1;
    }
    pool = malloc(FW_POOL_BYTES);
    if (!pool) return fail("out of memory");
    if (skerry_create(&lim, pool, FW_POOL_BYTES - 1, NULL, &pl) == SKERRY_OK)
        return fail("skerry_create accepts a pool one byte short of FW_POOL_BYTES");
    if (skerry_create(&lim, pool, FW_POOL_BYTES, NULL, &pl) != SKERRY_OK)
        return fail("skerry_create refuses FW_POOL_BYTES");
    if (skerry_set_map(pl, &fw, &e) != SKERRY_OK) return fail(e.msg);

    /* the firmware's plan (ports/baremetal/firmware_example.c) in that pool */
    skerry_settings_default(&set);
    set.backend = skerry_nlp_backend_native();
    set.project_warmstart = 0;
    set.budget_s = 0.0;
    set.clearance_m = 20.0;
    memset(&start, 0, sizeof start);
    memset(&goal, 0, sizeof goal);
    start.north_m = FW_START_N; start.east_m = FW_START_E; start.psi_rad = FW_START_PSI;
    goal.north_m = FW_GOAL_N; goal.east_m = FW_GOAL_E;
    st = skerry_plan(pl, &start, &goal, &set, &res, &info);
    if (st != SKERRY_OK || res.n_trajectory < 2) {
        fprintf(stderr, "map2c_check: the firmware's plan in FW_POOL_BYTES: %s\n",
                info.status_text ? info.status_text : skerry_status_str(st));
        return 1;
    }
    printf("map2c_check: ok: %d vertices, %d rings as in %s; pool %lu bytes = "
           "skerry_memsize, high-water %lu; plan ok, %d samples\n", fw.npts, fw.nrings,
           argv[1], (unsigned long)FW_POOL_BYTES, (unsigned long)info.memory_bytes,
           res.n_trajectory);
    free(pool);
    free(tbuf);
    free(txt);
    return 0;
}
