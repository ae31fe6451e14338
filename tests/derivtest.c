/* make derivative-test: Ipopt's derivative checker (second order: gradient, Jacobian
 * and Hessian of the Lagrangian against Ipopt's own finite differences) on the NLP of
 * a scenario planned through the public API.
 *
 * usage: derivtest MAP.geojson SCENARIOS.json SCENARIO LOGFILE [INTERVALS]
 *
 * INTERVALS (default 0: the planner's default, about 5 s each) sets the number of
 * shooting intervals: Ipopt 3.11's checker itself is super-linear in the NLP size.
 *
 * The planner runs steps 1-3 with a plug-in NLP back end that wraps the built-in Ipopt
 * back end and switches derivative_test second-order on, with Ipopt's output going to
 * LOGFILE (the terminal stays quiet). The checker runs at Ipopt's starting point (the
 * projected warm start) and the solve then continues normally. Exit status 0 iff the
 * log says "No errors detected by derivative checker". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "skerry.h"
#include "skerry_stage.h"
#include "skerry_port.h"
#include "geojson.h"
#include "scenarios.h"

typedef struct dt_ctx { const char *log; int calls; } dt_ctx;

static skerry_status dt_solve(void *ctx, skerry_nlp_problem *prob,
                              const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    dt_ctx *c = ctx;
    const struct skerry_nlp_backend *ip = skerry_nlp_backend_ipopt();
    skerry_nlp_options o = *opt;
    static char extra[512];
    snprintf(extra, sizeof extra,
             "output_file %s\nfile_print_level 5\nderivative_test_tol 1e-4\n"
             "derivative_test_perturbation 1e-8\npoint_perturbation_radius 0\n", c->log);
    o.derivative_test = 2;
    o.print_level = 0;
    o.budget_s = 0.0;                 /* the checker itself takes a while */
    o.extra_options = extra;
    c->calls++;
    return ip->solve(ip->ctx, prob, &o, res);
}

int main(int argc, char **argv)
{
    geojson_map g;
    skerry_error e;
    scen_t sc;
    char err[256];
    skerry_limits lim;
    skerry_settings st;
    skerry_port port;
    skerry_planner *pl;
    skerry_pose start, goal;
    skerry_result res;
    skerry_info info;
    struct skerry_nlp_backend be;
    dt_ctx c;
    void *pool;
    size_t sz;
    skerry_status s;
    FILE *f;
    char line[1024];
    int ok = 0, errors = 0, checker_lines = 0;

    if (argc != 5 && argc != 6) {
        fprintf(stderr, "usage: %s MAP.geojson SCENARIOS.json SCENARIO LOGFILE [INTERVALS]\n",
                argv[0]);
        return 2;
    }
    if (geojson_load_file(argv[1], NULL, &g, &e) != SKERRY_OK) {
        fprintf(stderr, "derivtest: %s\n", e.msg);
        return 2;
    }
    if (scen_find(argv[2], argv[1], argv[3], &sc, err, sizeof err) != 0) {
        fprintf(stderr, "derivtest: %s\n", err);
        return 2;
    }
    skerry_limits_default(&lim);
    lim.max_map_vertices = g.desc.npts + 16;
    lim.max_map_rings = g.desc.nrings + 4;
    lim.max_generators = 40000;
    lim.max_nodes = 100000;
    lim.max_path = 4096;
    lim.max_intervals = 4000;
    sz = skerry_memsize(&lim);
    pool = sz ? malloc(sz) : NULL;
    if (!pool) { fprintf(stderr, "derivtest: no memory for the pool\n"); return 2; }
    skerry_port_posix(&port, SKERRY_LOG_WARN);
    s = skerry_create(&lim, pool, sz, &port, &pl);
    if (s == SKERRY_OK) s = skerry_set_map(pl, &g.desc, &e);
    if (s != SKERRY_OK) {
        fprintf(stderr, "derivtest: %s (%s)\n", skerry_status_str(s), e.msg);
        return 2;
    }
    memset(&start, 0, sizeof start);
    memset(&goal, 0, sizeof goal);
    start.north_m = sc.start_north_m;
    start.east_m = sc.start_east_m;
    start.psi_rad = sc.start_heading_deg * 3.14159265358979323846 / 180.0;
    goal.north_m = sc.goal_north_m;
    goal.east_m = sc.goal_east_m;
    skerry_settings_default(&st);
    if (sc.clearance_m > 0) st.clearance_m = sc.clearance_m;
    st.budget_s = 0.0;
    if (argc == 6) st.intervals = atoi(argv[5]);
    c.log = argv[4];
    c.calls = 0;
    be.solve = dt_solve;
    be.ctx = &c;
    st.backend = &be;
    remove(argv[4]);
    s = skerry_plan(pl, &start, &goal, &st, &res, &info);
    printf("derivtest: %s / %s: plan status '%s', %d intervals, %d Ipopt iterations (%s)\n",
           argv[1], argv[3], skerry_status_str(s), info.intervals, info.iterations,
           info.solver_status_text ? info.solver_status_text : "");
    if (c.calls != 1) {
        fprintf(stderr, "derivtest: the NLP back end was called %d times, expected once\n",
                c.calls);
        return 1;
    }
    f = fopen(argv[4], "r");
    if (!f) { fprintf(stderr, "derivtest: no Ipopt log %s\n", argv[4]); return 1; }
    while (fgets(line, sizeof line, f)) {
        if (strstr(line, "No errors detected by derivative checker")) ok = 1;
        if (strstr(line, "Derivative checker detected")) { errors = 1; fputs(line, stdout); }
        if (line[0] == '*') {   /* the checker marks each suspicious entry with '*' */
            if (checker_lines < 20) fputs(line, stdout);
            checker_lines++;
        }
    }
    fclose(f);
    geojson_free(&g);
    free(pool);
    printf("derivtest: derivative checker (second order): %s; %d flagged entries (log: %s)\n",
           ok && !errors ? "no errors" : "ERRORS", checker_lines, argv[4]);
    return ok && !errors ? 0 : 1;
}
