/* SPDX-License-Identifier: BSD-3-Clause */
/* Planners in threads: two, then four planners planning at the same time in their
   own threads give the same bits (trajectory, warm start, info numbers) as the same
   plans run one at a time on one planner; and an exit() inside an Ipopt solve never
   ends the process with status 0 (the adapter's guard, src/host/nlp_ipopt.c). */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>
#include "skerry.h"
#include "skerry_stage.h"
#include "geojson.h"
#include "mtplan.h"

#define NCASES 4

static geojson_map gmap;
static mt_case cases[NCASES];
static mt_result ref[NCASES];
static skerry_settings sset;

static int setup(void **state)
{
    skerry_error e;
    char err[200];
    int n;
    (void)state;
    skerry_error_clear(&e);
    if (geojson_load_file("../maps/stavanger_north_osm_clean.geojson", NULL, &gmap, &e)
        != SKERRY_OK) {
        fprintf(stderr, "map: %s\n", e.msg);
        return -1;
    }
    skerry_settings_default(&sset);
    /* no wall-clock budget: the test compares bits, not speed. With the default 10 s a
       planner waiting for the one-at-a-time Ipopt solve under TSan on a loaded machine
       (CI, load average 16) ran out before its turn and returned the warm start. */
    sset.budget_s = 0.0;
    /* short routes (0.8-1.6 km) so the whole file stays a few seconds */
    n = mt_random_cases(&gmap.desc, sset.clearance_m, 40.0, 800.0, 1600.0, 16u, cases, NCASES);
    if (n != NCASES) { fprintf(stderr, "only %d cases\n", n); return -1; }
    if (mt_serial(&gmap.desc, NULL, &sset, cases, NCASES, ref, err, sizeof err) != 0) {
        fprintf(stderr, "serial: %s\n", err);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    geojson_free(&gmap);
    return 0;
}

static void serial_reference_is_full_plans(void **state)
{
    int i, ok = 0;
    (void)state;
    for (i = 0; i < NCASES; i++) {
        /* a plan that failed before step 3 would not exercise the solver */
        assert_true(ref[i].n_trajectory > 0);
        assert_true(ref[i].iterations > 0);
        ok += ref[i].status == SKERRY_OK;
    }
    assert_true(ok >= NCASES - 1);
}

static void same_bits_in_threads(int nthreads)
{
    mt_result out[NCASES];
    char err[200];
    int i, per = NCASES / nthreads;
    memset(out, 0, sizeof out);
    assert_int_equal(mt_run(&gmap.desc, NULL, &sset, cases, NCASES, nthreads, per, out,
                            err, sizeof err), 0);
    for (i = 0; i < NCASES; i++) {
        if (!mt_same(&out[i], &ref[i]))
            fprintf(stderr, "case %d: status %d/%d iterations %d/%d energy %.17g/%.17g\n", i,
                    out[i].status, ref[i].status, out[i].iterations, ref[i].iterations,
                    out[i].energy_J, ref[i].energy_J);
        assert_true(mt_same(&out[i], &ref[i]));
        assert_int_equal(out[i].outside, 0);   /* within bounds, from the start */
        assert_int_equal(ref[i].outside, 0);
    }
}

static void two_planners_in_two_threads_give_serial_bits(void **state)
{
    (void)state;
    same_bits_in_threads(2);
}

static void four_planners_in_four_threads_give_serial_bits(void **state)
{
    (void)state;
    same_bits_in_threads(4);
}

/* the native NLP back end (no heap, work memory from each planner's own pool): two
   planners in two threads give the bits of the same plans one at a time */
static void native_back_end_in_two_threads_gives_serial_bits(void **state)
{
    skerry_settings ns = sset;
    mt_result nref[NCASES], out[NCASES];
    char err[200];
    int i;
    (void)state;
    ns.backend = skerry_nlp_backend_native();
    memset(out, 0, sizeof out);
    assert_int_equal(mt_serial(&gmap.desc, NULL, &ns, cases, NCASES, nref, err, sizeof err), 0);
    for (i = 0; i < NCASES; i++) assert_true(nref[i].n_trajectory > 0 && nref[i].iterations > 0);
    assert_int_equal(mt_run(&gmap.desc, NULL, &ns, cases, NCASES, 2, NCASES / 2, out, err,
                            sizeof err), 0);
    for (i = 0; i < NCASES; i++) assert_true(mt_same(&out[i], &nref[i]));
}

/* ---- the exit guard: a tiny NLP whose objective callback calls exit(0) ---------- */
static int calls_before_exit;
static int q_f(void *c, const double *x, double *f)
{
    (void)c;
    if (calls_before_exit-- == 0) exit(0);
    *f = (x[0] - 1.0) * (x[0] - 1.0) + (x[1] + 2.0) * (x[1] + 2.0);
    return 0;
}
static int q_grad(void *c, const double *x, double *g)
{
    (void)c;
    g[0] = 2.0 * (x[0] - 1.0);
    g[1] = 2.0 * (x[1] + 2.0);
    return 0;
}
static int q_hs(void *c, int *ir, int *jc)
{
    (void)c;
    ir[0] = 0; jc[0] = 0; ir[1] = 1; jc[1] = 1;
    return 0;
}
static int q_hv(void *c, const double *x, double s, const double *l, double *v)
{
    (void)c; (void)x; (void)l;
    v[0] = 2.0 * s; v[1] = 2.0 * s;
    return 0;
}

/* In a child: one solve; the objective's call number `when` exits (-1: never), then
   the child exits 0 itself. Returns the child's wait status. */
static int child_solve(int when, skerry_status *st_out)
{
    pid_t pid;
    int ws = 0;
    fflush(NULL);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        const struct skerry_nlp_backend *be = skerry_nlp_backend_ipopt();
        double wl[2] = { -10, -10 }, wu[2] = { 10, 10 }, w0[2] = { 5, 5 };
        skerry_nlp_problem pr;
        skerry_nlp_options op;
        skerry_nlp_result rs;
        skerry_status st;
        memset(&pr, 0, sizeof pr);
        memset(&op, 0, sizeof op);
        pr.n = 2; pr.m = 0; pr.nnz_jac = 0; pr.nnz_hess = 2;
        pr.w_l = wl; pr.w_u = wu; pr.w0 = w0;
        pr.f = q_f; pr.grad_f = q_grad; pr.hess_structure = q_hs; pr.hess_values = q_hv;
        op.max_iter = 50; op.tol = 1e-8;
        calls_before_exit = when;
        st = be->solve(be->ctx, &pr, &op, &rs);
        /* reached only when the callback did not exit: report the status in the code */
        _exit(st == SKERRY_OK ? 0 : 1);
    }
    assert_int_equal(waitpid(pid, &ws, 0), pid);
    (void)st_out;
    return ws;
}

static void exit_during_a_solve_never_reports_success(void **state)
{
    int ws;
    (void)state;
    /* a normal solve, then a normal exit: status 0 (the guard stays out of the way) */
    ws = child_solve(-1, NULL);
    assert_true(WIFEXITED(ws));
    assert_int_equal(WEXITSTATUS(ws), 0);
    /* exit(0) from inside the solve, at the first and at a later evaluation */
    ws = child_solve(0, NULL);
    assert_true(WIFEXITED(ws));
    assert_int_equal(WEXITSTATUS(ws), SKERRY_IPOPT_EXIT_STATUS);
    ws = child_solve(3, NULL);
    assert_true(WIFEXITED(ws));
    assert_int_equal(WEXITSTATUS(ws), SKERRY_IPOPT_EXIT_STATUS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(serial_reference_is_full_plans),
        cmocka_unit_test(two_planners_in_two_threads_give_serial_bits),
        cmocka_unit_test(four_planners_in_four_threads_give_serial_bits),
        cmocka_unit_test(native_back_end_in_two_threads_gives_serial_bits),
        cmocka_unit_test(exit_during_a_solve_never_reports_success),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
