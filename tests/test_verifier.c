/* SPDX-License-Identifier: BSD-3-Clause */
/* The verification stage: both implementations (the host's footprint verifier and
   the portable disc verifier of bare-metal builds) on the same runs beside, into and
   past an island, for solver points and for sampled poses; the disc bound is never
   less conservative than the footprint's exact clearance. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "verifier.h"
#include "planner_steps.h"
#include "nlp.h"
#include "vessel.h"

#define POOL_BYTES (32u << 20)
#define NI 6                       /* intervals of the test runs */
#define TMAX 60.0                  /* s */
static unsigned char *pool;

/* square boundary [0, 4000]^2 with one island [1000, 1400]^2 */
typedef struct env {
    skerry_point pts[8]; skerry_ring rings[2]; skerry_map_desc d;
    sk_arena a; sk_map m; sk_edge_index ix; skerry_vessel_params v;
} env;
static env E;

static void env_init(void)
{
    static const double P[8][2] = { {0, 0}, {4000, 0}, {4000, 4000}, {0, 4000},
                                    {1000, 1000}, {1400, 1000}, {1400, 1400}, {1000, 1400} };
    skerry_error err;
    int i;
    memset(&E, 0, sizeof E);
    for (i = 0; i < 8; i++) { E.pts[i].north_m = P[i][0]; E.pts[i].east_m = P[i][1]; }
    E.rings[0].kind = SKERRY_RING_BOUNDARY; E.rings[0].first = 0; E.rings[0].count = 4;
    E.rings[1].kind = SKERRY_RING_LAND; E.rings[1].first = 4; E.rings[1].count = 4;
    E.d.pts = E.pts; E.d.npts = 8; E.d.rings = E.rings; E.d.nrings = 2; E.d.source = "test";
    sk_arena_init(&E.a, pool, POOL_BYTES);
    assert_int_equal(sk_map_build(&E.m, &E.a, &E.d, &err), SKERRY_OK);
    assert_int_equal(sk_edge_index_build(&E.ix, &E.m, &E.a), SKERRY_OK);
    skerry_vessel_telemetron(&E.v);
}

/* Straight north at 5 m/s (steady surge force) from north 800, east `east`: the NLP
   point w (nodes simulated, so the shooting gaps are zero) and the job, goal at the
   simulated end shifted north by goal_shift_m. */
static void straight_run(double east, double goal_shift_m, double *w, sk_verify_job *j)
{
    double x[6] = { 800.0, 0.0, 0.0, 5.0, 0.0, 0.0 };
    double XN[2] = { 50.0 * 5 + 135.0 * 25, 0.0 };
    int k;
    x[1] = east;
    memset(j, 0, sizeof *j);
    memcpy(j->x0, x, sizeof x);
    for (k = 0; k <= NI; k++) {
        memcpy(w + SK_NLP_XI(k), x, sizeof x);
        if (k < NI) {
            w[SK_NLP_UI(k)] = XN[0]; w[SK_NLP_UI(k) + 1] = XN[1];
            sk_vessel_rk4(&E.v, x, XN, TMAX / NI, 200, x);
        }
    }
    j->vessel = &E.v;
    j->map = &E.m;
    j->ix = &E.ix;
    j->goal[0] = x[0] + goal_shift_m; j->goal[1] = x[1];
    j->clearance_m = 20.0;
    j->r_hull = 0.5 * sqrt(E.v.length_m * E.v.length_m + E.v.beam_m * E.v.beam_m);
}

static void check_solution(const sk_verifier *vf, double east, double shift, int want_ok,
                           sk_verify_out *vo)
{
    double w[SK_NLP_XI(NI) + 6];
    sk_verify_job j;
    size_t used;
    straight_run(east, shift, w, &j);
    used = E.a.used;
    memset(vo, 0, sizeof *vo);
    assert_int_equal(vf->solution(&j, w, NI, TMAX, &E.a, vo), SKERRY_OK);
    assert_int_equal(E.a.used, used);          /* scratch released */
    if (vo->ok != want_ok)
        fail_msg("%s verifier: east %.1f, goal shift %.1f: ok %d, want %d (clearance %.3f, "
                 "goal error %.3f)", vf->name, east, shift, vo->ok, want_ok,
                 vo->min_clearance_m, vo->goal_error_m);
}

static const sk_verifier *both[2];

static void solution_verdicts_agree_beside_into_and_past_the_island(void **state)
{
    int i;
    (void)state;
    env_init();
    for (i = 0; i < 2; i++) {
        sk_verify_out clear, into, far, off;
        /* 60 m east of the island's east shore: clear by far more than 20 m */
        check_solution(both[i], 1460.0, 0.0, 1, &clear);
        assert_true(clear.min_clearance_m > 20.0 && clear.min_clearance_m < 60.0);
        assert_true(clear.goal_error_m >= 0.0 && clear.goal_error_m < 0.5);
        /* straight into the island */
        check_solution(both[i], 1200.0, 0.0, 0, &into);
        assert_true(into.min_clearance_m < 0.0);
        /* open water, but the goal is 30 m beyond where the inputs lead */
        check_solution(both[i], 2500.0, 30.0, 0, &far);
        assert_true(fabs(far.goal_error_m - 30.0) < 0.5);
        /* 10 m off the shore: too close for 20 m */
        check_solution(both[i], 1410.0, 0.0, 0, &off);
        assert_true(off.min_clearance_m < 20.0);
    }
}

static void disc_bound_is_never_above_the_footprint_clearance(void **state)
{
    double east;
    (void)state;
    env_init();
    for (east = 1418.0; east <= 1500.0; east += 3.5) {
        sk_verify_out fp, dc;
        double w[SK_NLP_XI(NI) + 6];
        sk_verify_job j;
        straight_run(east, 0.0, w, &j);
        assert_int_equal(sk_verifier_footprint()->solution(&j, w, NI, TMAX, &E.a, &fp), SKERRY_OK);
        assert_int_equal(sk_verifier_disc()->solution(&j, w, NI, TMAX, &E.a, &dc), SKERRY_OK);
        assert_true(dc.min_clearance_m <= fp.min_clearance_m + 1e-9);
        /* the disc of radius r_hull costs at most r_hull - beam/2 against a straight
           shore, plus half a fine step (the disc verifier's distance queries stop
           10 m beyond the clearance: compared only below that) */
        if (dc.min_clearance_m < j.clearance_m + 9.0)
            assert_true(dc.min_clearance_m >= fp.min_clearance_m - (j.r_hull - 0.5 * E.v.beam_m) - 0.3);
        assert_true(!dc.ok || fp.ok);   /* what the disc passes, the footprint passes */
    }
}

/* poses every 5 m along north from 800 to 1800 at the given east */
static void sample_line(double east, skerry_sample *s, int n)
{
    int k;
    memset(s, 0, (size_t)n * sizeof *s);
    for (k = 0; k < n; k++) {
        s[k].t_s = (double)k;
        s[k].north_m = 800.0 + 1000.0 * k / (n - 1);
        s[k].east_m = east;
        s[k].u_mps = 5.0;
    }
}

static void sample_verdicts_agree(void **state)
{
    enum { NS = 201 };
    skerry_sample s[NS];
    int i;
    (void)state;
    env_init();
    for (i = 0; i < 2; i++) {
        double w[SK_NLP_XI(NI) + 6];
        sk_verify_job j;
        sk_verify_out vo;
        straight_run(1460.0, 0.0, w, &j);
        j.goal[0] = 1800.0; j.goal[1] = 1460.0;
        sample_line(1460.0, s, NS);
        memset(&vo, 0, sizeof vo);
        assert_int_equal(both[i]->samples(&j, s, NS, &E.a, &vo), SKERRY_OK);
        assert_int_equal(vo.ok, 1);
        assert_true(vo.goal_error_m < 1e-9);
        assert_true(vo.min_clearance_m > 20.0);
        j.goal[1] = 1200.0;
        sample_line(1200.0, s, NS);
        assert_int_equal(both[i]->samples(&j, s, NS, &E.a, &vo), SKERRY_OK);
        assert_int_equal(vo.ok, 0);
    }
}

static void host_build_plans_with_the_footprint_verifier(void **state)
{
    (void)state;
    assert_ptr_equal(sk_plan_verifier(), sk_verifier_footprint());
    assert_string_equal(sk_verifier_disc()->name, "disc");
    assert_string_equal(sk_verifier_footprint()->name, "footprint");
    assert_non_null(sk_plan_projector());
    assert_ptr_equal(sk_plan_projector()->run, sk_project_run);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(solution_verdicts_agree_beside_into_and_past_the_island),
        cmocka_unit_test(disc_bound_is_never_above_the_footprint_clearance),
        cmocka_unit_test(sample_verdicts_agree),
        cmocka_unit_test(host_build_plans_with_the_footprint_verifier),
    };
    int rc;
    pool = (unsigned char *)malloc(POOL_BYTES);
    if (!pool) return 1;
    both[0] = sk_verifier_footprint();
    both[1] = sk_verifier_disc();
    rc = cmocka_run_group_tests(tests, NULL, NULL);
    free(pool);
    return rc;
}
