/* The previous plan kept for replanning (src/replan.c): states on it against a fine
   independent simulation, the time-shifted tail (nodes on the solution, the inputs'
   impulse kept), the tail energy against a fine trapezoid, storage limits, the
   vessel comparison. The solution is synthetic: random piecewise-constant inputs
   and the nodes simulated by RK4 with S substeps (what a converged NLP point is). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include <math.h>
#include <cmocka.h>
#include "replan.h"
#include "vessel.h"
#include "nlp.h"

static skerry_vessel_params VP;
static unsigned char pool[1 << 20];

static double rnd(unsigned *s)
{
    *s = *s * 1664525u + 1013904223u;
    return (double)(*s >> 8) / 16777216.0;
}

/* w (8 N + 6): nodes simulated from x0 with random inputs, S substeps of dt / S */
static void synth(double *w, int N, int S, double t_max, unsigned seed)
{
    double dt = t_max / N, x[6] = { 100.0, -50.0, 0.7, 3.0, 0.1, 0.01 };
    unsigned s = seed;
    int k;
    memcpy(w, x, sizeof x);
    for (k = 0; k < N; k++) {
        double XN[2];
        XN[0] = 2000.0 + 6000.0 * rnd(&s);
        XN[1] = -1500.0 + 3000.0 * rnd(&s);
        w[8 * k + 6] = XN[0]; w[8 * k + 7] = XN[1];
        sk_vessel_rk4(&VP, w + 8 * k, XN, dt, S, w + 8 * (k + 1));
    }
}

/* fine oracle: state at t and the energy from t to the end by RK4 steps of
   about dt / (S * 64) and the trapezoid rule on the power */
static void fine(const double *w, int N, int S, double t_max, double t, double x[6],
                 double *E_tail)
{
    double dt = t_max / N, E = 0.0;
    int k0 = (int)floor(t / dt), k, j, m;
    if (k0 >= N) k0 = N - 1;
    for (k = k0; k < N; k++) {
        const double *XN = w + 8 * k + 6;
        double y[6], a = k == k0 ? t - k * dt : 0.0, h;
        memcpy(y, w + 8 * k, sizeof y);
        if (a > 0.0) {
            m = (int)ceil(a / (dt / (S * 64.0)));
            sk_vessel_rk4(&VP, y, XN, a, m, y);
        }
        if (k == k0) memcpy(x, y, sizeof y);
        m = (int)ceil((dt - a) / (dt / (S * 64.0)));
        h = (dt - a) / m;
        for (j = 0; j < m; j++) {
            double p0 = fabs(XN[0] * y[3]) + fabs(XN[1] * y[5]), p1;
            sk_vessel_rk4(&VP, y, XN, h, 1, y);
            p1 = fabs(XN[0] * y[3]) + fabs(XN[1] * y[5]);
            E += 0.5 * h * (p0 + p1);
        }
    }
    *E_tail = E;
}

static void states_tail_and_energy_match_a_fine_simulation(void **st)
{
    sk_arena a;
    sk_prev_plan pp;
    const int N = 40, S = 4;
    const double T = 200.0, t0 = 1000.0;
    double *w, x[6], xo[6], XN[2], E, Eo, ts;
    int i, q;
    (void)st;
    sk_arena_init(&a, pool, sizeof pool);
    w = SK_NEW(&a, double, 8 * N + 6);
    assert_non_null(w);
    synth(w, N, S, T, 7u);
    assert_int_equal(sk_prev_init(&pp, 64, &a), SKERRY_OK);
    assert_int_equal(sk_prev_store(&pp, w, N, S, t0, T), SKERRY_OK);
    assert_int_equal(pp.valid, 1);
    for (q = 0; q < 9; q++) {
        ts = q == 0 ? 0.0 : q == 1 ? 5.0 : q == 2 ? T : 3.3 + 23.77 * q;
        if (ts > T) ts = T;
        sk_prev_state(&pp, &VP, t0 + ts, x, XN);
        fine(w, N, S, T, ts, xo, &Eo);
        /* discretisation of the solution itself (RK4 substeps of 1.25 s): within
           2 cm and 1e-3 of the fine simulation */
        for (i = 0; i < 6; i++) assert_true(fabs(x[i] - xo[i]) < 2e-2 * (0.05 + fabs(xo[i])));
        E = sk_prev_tail_energy(&pp, &VP, t0 + ts);
        if (ts >= T) assert_true(E == 0.0);
        else assert_true(fabs(E - Eo) < 1e-3 * Eo);
    }
    /* at the substep boundaries: exactly the RK4 substeps from the node (what the
       returned trajectory holds) */
    for (q = 0; q < N * S; q += 7) {
        double h = T / (N * S), y[6];
        int k = q / S, j = q % S;
        sk_vessel_rk4(&VP, w + 8 * k, w + 8 * k + 6, j * h, j > 0 ? j : 1, y);
        if (j == 0) memcpy(y, w + 8 * k, sizeof y);
        sk_prev_state(&pp, &VP, t0 + q * h, x, XN);
        for (i = 0; i < 6; i++) assert_true(fabs(x[i] - y[i]) < 1e-9 * (1.0 + fabs(y[i])));
        assert_true(XN[0] == w[8 * k + 6] && XN[1] == w[8 * k + 7]);
    }
    /* the whole solution's energy against the NLP's own report of the same point */
    {
        sk_nlp_setup su;
        sk_nlp *nlp;
        skerry_nlp_problem prob;
        sk_nlp_report rep;
        sk_nlp_setup_default(&su);
        su.vessel = &VP;
        memcpy(su.x_start, w, 6 * sizeof(double));
        su.goal_north_m = w[8 * N]; su.goal_east_m = w[8 * N + 1];
        su.t_max_s = T; su.N = N; su.substeps = S;
        su.stage_cache = -1;
        assert_int_equal(sk_nlp_build(&su, &a, &nlp, &prob), SKERRY_OK);
        assert_int_equal(sk_nlp_evaluate(nlp, w, &rep), 0);
        E = sk_prev_tail_energy(&pp, &VP, t0);
        assert_true(fabs(E - rep.energy_J) < 1e-9 * rep.energy_J);
    }
    sk_arena_reset(&a, 0);
}

static void tail_nodes_lie_on_the_solution_and_keep_the_impulse(void **st)
{
    sk_arena a;
    sk_prev_plan pp;
    const int N = 30, S = 6;   /* h = 0.83 s: RK4 follows the fast sway (2 s) closely */
    const double T = 150.0;
    double *w, *xg, *ug, xs[6] = { 1, 2, 3, 4, 5, 6 }, x[6], ts = 37.3;
    int N2 = 23, k, i;
    (void)st;
    sk_arena_init(&a, pool, sizeof pool);
    w = SK_NEW(&a, double, 8 * N + 6);
    xg = SK_NEW(&a, double, 6 * (N2 + 1));
    ug = SK_NEW(&a, double, 2 * N2);
    assert_true(w && xg && ug);
    synth(w, N, S, T, 11u);
    assert_int_equal(sk_prev_init(&pp, N, &a), SKERRY_OK);
    assert_int_equal(sk_prev_store(&pp, w, N, S, 0.0, T), SKERRY_OK);
    sk_prev_tail(&pp, &VP, ts, N2, xs, xg, ug);
    for (i = 0; i < 6; i++) assert_true(xg[i] == xs[i]);
    for (k = 1; k <= N2; k++) {
        double Eo;
        fine(w, N, S, T, k == N2 ? T : ts + k * (T - ts) / N2, x, &Eo);
        if (k == N2) memcpy(x, w + 8 * N, sizeof x);
        for (i = 0; i < 6; i++) assert_true(fabs(xg[6 * k + i] - x[i]) < 2e-2 * (0.05 + fabs(x[i])));
    }
    /* impulse of X and N over [ts, T]: sum over the new intervals = the integral of the
       previous inputs */
    {
        double dt = T / N, D = (T - ts) / N2, IX = 0.0, IN = 0.0, JX = 0.0, JN = 0.0;
        for (k = 0; k < N2; k++) { IX += D * ug[2 * k]; IN += D * ug[2 * k + 1]; }
        for (k = 0; k < N; k++) {
            double lo = k * dt > ts ? k * dt : ts, hi = (k + 1) * dt, wgt = hi - lo;
            if (wgt <= 0.0) continue;
            JX += wgt * w[8 * k + 6]; JN += wgt * w[8 * k + 7];
        }
        assert_true(fabs(IX - JX) < 1e-9 * fabs(JX));
        assert_true(fabs(IN - JN) < 1e-9 * (fabs(JN) + 1e3));
    }
    sk_arena_reset(&a, 0);
}

static void storage_limits_and_vessel_identity(void **st)
{
    sk_arena a;
    sk_prev_plan pp;
    skerry_vessel_params f;
    double w[8 * 10 + 6];
    (void)st;
    sk_arena_init(&a, pool, sizeof pool);
    synth(w, 10, 2, 50.0, 3u);
    assert_int_equal(sk_prev_init(&pp, 8, &a), SKERRY_OK);
    assert_true(a.used <= sk_prev_slot_bytes(8));
    assert_int_equal(sk_prev_store(&pp, w, 10, 2, 0.0, 50.0), SKERRY_E_CAPACITY);
    assert_int_equal(pp.valid, 0);
    assert_int_equal(sk_prev_store(&pp, w, 8, 2, 0.0, 40.0), SKERRY_OK);
    assert_int_equal(pp.valid, 1);
    assert_int_equal(sk_prev_store(&pp, w, 8, 2, 0.0, 0.0), SKERRY_E_ARG);
    assert_int_equal(pp.valid, 0);
    a.fail_at = a.allocs + 1;
    assert_int_equal(sk_prev_init(&pp, 8, &a), SKERRY_E_NOMEM);
    a.fail_at = 0;
    assert_int_equal(sk_prev_same_vessel(&VP, &VP), 1);
    skerry_vessel_ferry(&f);
    assert_int_equal(sk_prev_same_vessel(&VP, &f), 0);
    f = VP; f.r_max_radps *= 1.0 + 1e-15;
    assert_int_equal(sk_prev_same_vessel(&VP, &f), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(states_tail_and_energy_match_a_fine_simulation),
        cmocka_unit_test(tail_nodes_lie_on_the_solution_and_keep_the_impulse),
        cmocka_unit_test(storage_limits_and_vessel_identity),
    };
    skerry_vessel_telemetron(&VP);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
