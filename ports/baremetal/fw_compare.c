/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * fw_compare (host tool of the Cortex-M example): plans the firmware's scenario on the
 * host exactly as ports/baremetal/firmware_example.c does on the target (steps 1-3,
 * native NLP back end, no projection, no budget, the limits map2c wrote) and compares
 * the trajectory the firmware printed (its "S" lines: IEEE-754 bits in hex) with the
 * host's, sample by sample and field by field: the largest |target - host| /
 * max(|host|, 1) must be at most 1e-6, and the sample counts equal.
 *
 * usage: fw_compare MAP.geojson SCENARIOS.json SCENARIO FIRMWARE.log
 */
#include "geojson.h"
#include "scenarios.h"
#include "skerry.h"
#include "skerry_stage.h"
#include "firmware_map.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define TOL 1e-6

static double from_hex(const char *h)
{
    unsigned long long u = strtoull(h, NULL, 16);
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

int main(int argc, char **argv)
{
    static const char *const names[9] = { "t", "north", "east", "psi", "u", "v", "r", "X", "N" };
    geojson_map gm;
    skerry_error err;
    scen_t sc;
    char msg[256], line[512];
    skerry_limits lim;
    skerry_settings set;
    skerry_pose start, goal;
    skerry_result res;
    skerry_info info;
    skerry_planner *pl;
    skerry_status st;
    void *buf;
    size_t need;
    FILE *f;
    double worst = 0.0;
    int nseen = 0, wk = -1, wf = -1, bad = 0;

    if (argc != 5) {
        fprintf(stderr, "usage: fw_compare MAP.geojson SCENARIOS.json SCENARIO FIRMWARE.log\n");
        return 2;
    }
    if (geojson_load_file(argv[1], NULL, &gm, &err) != SKERRY_OK) {
        fprintf(stderr, "fw_compare: %s\n", err.msg);
        return 2;
    }
    if (scen_find(argv[2], argv[1], argv[3], &sc, msg, sizeof msg) != 0) {
        fprintf(stderr, "fw_compare: %s\n", msg);
        return 2;
    }
    skerry_limits_default(&lim);
    fw_map_limits(&lim);
    need = skerry_memsize(&lim);
    buf = need ? malloc(need) : NULL;
    if (!buf || skerry_create(&lim, buf, need, NULL, &pl) != SKERRY_OK ||
        skerry_set_map(pl, &gm.desc, &err) != SKERRY_OK) {
        fprintf(stderr, "fw_compare: planner set-up failed\n");
        return 2;
    }
    memset(&start, 0, sizeof start);
    memset(&goal, 0, sizeof goal);
    skerry_settings_default(&set);
    set.backend = skerry_nlp_backend_native();
    set.project_warmstart = 0;
    set.budget_s = 0.0;
    set.clearance_m = 20.0;
    start.north_m = FW_START_N; start.east_m = FW_START_E; start.psi_rad = FW_START_PSI;
    goal.north_m = FW_GOAL_N; goal.east_m = FW_GOAL_E;
    st = skerry_plan(pl, &start, &goal, &set, &res, &info);
    printf("fw_compare: host plan: %s, %d native iterations, %d samples, verified %d\n",
           skerry_status_str(st), info.iterations, res.n_trajectory, info.verified);
    f = fopen(argv[4], "r");
    if (!f) { fprintf(stderr, "fw_compare: cannot read %s\n", argv[4]); return 2; }
    while (fgets(line, sizeof line, f)) {
        char h[9][24];
        int k, i;
        if (line[0] != 'S' || line[1] != ' ') continue;
        if (sscanf(line + 2, "%d %23s %23s %23s %23s %23s %23s %23s %23s %23s", &k, h[0], h[1],
                   h[2], h[3], h[4], h[5], h[6], h[7], h[8]) != 10) { bad = 1; continue; }
        if (k < 0 || k >= res.n_trajectory) { bad = 1; continue; }
        {
            const skerry_sample *s = &res.trajectory[k];
            const double host[9] = { s->t_s, s->north_m, s->east_m, s->psi_rad, s->u_mps,
                                     s->v_mps, s->r_radps, s->X_N, s->N_Nm };
            for (i = 0; i < 9; i++) {
                double tv = from_hex(h[i]);
                double e = fabs(tv - host[i]) / fmax(fabs(host[i]), 1.0);
                if (!(e <= worst)) { worst = e; wk = k; wf = i; }
            }
        }
        nseen++;
    }
    fclose(f);
    printf("fw_compare: %d target samples; largest relative difference %.3e (sample %d, %s); "
           "tolerance %.0e\n", nseen, worst, wk, wf >= 0 ? names[wf] : "-", TOL);
    free(buf);
    geojson_free(&gm);
    if (bad || nseen != res.n_trajectory || nseen == 0 || !(worst <= TOL) || st != SKERRY_OK) {
        printf("fw_compare: MISMATCH (samples %d of %d%s)\n", nseen, res.n_trajectory,
               bad ? ", unreadable lines" : "");
        return 1;
    }
    printf("fw_compare: the Cortex-M7 trajectory matches the x86-64 one\n");
    return 0;
}
