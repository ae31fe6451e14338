/* SPDX-License-Identifier: BSD-3-Clause */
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
#include "skerry.h"
#include "skerry_port.h"
#include "planner_int.h"
#include "support/tplanner.h"
#include "trajcheck.h"

/* every returned trajectory: within the vessel's bounds, from the requested start */
static void traj_ok(const skerry_result *r, const skerry_pose *start)
{
    char why[200];
    if (trajcheck(r, start, NULL, why, sizeof why)) fail_msg("%s", why);
}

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
    /* from the state on the solution at ts: the nodes lie on the solution */
    {
        double E0;
        fine(w, N, S, T, ts, xs, &E0);
    }
    sk_prev_tail(&pp, &VP, ts, N2, xs, xg, ug);
    for (i = 0; i < 6; i++) assert_true(xg[i] == xs[i]);
    for (k = 1; k <= N2; k++) {
        double Eo;
        fine(w, N, S, T, k == N2 ? T : ts + k * (T - ts) / N2, x, &Eo);
        if (k == N2) memcpy(x, w + 8 * N, sizeof x);
        for (i = 0; i < 6; i++) assert_true(fabs(xg[6 * k + i] - x[i]) < 2e-2 * (0.05 + fabs(x[i])));
    }
    /* from a state off it (offset d): node k carries d faded by a smoothstep over
       min(SK_PREV_MERGE_S, half the tail), and the last node is the solution's */
    {
        double d[6] = { 12.0, -7.0, 0.3, 0.5, -0.1, 0.02 }, xo[6], E0;
        double Tm = SK_PREV_MERGE_S < 0.5 * (T - ts) ? SK_PREV_MERGE_S : 0.5 * (T - ts);
        fine(w, N, S, T, ts, xo, &E0);
        for (i = 0; i < 6; i++) xo[i] += d[i];
        sk_prev_tail(&pp, &VP, ts, N2, xo, xg, ug);
        for (i = 0; i < 6; i++) assert_true(xg[i] == xo[i]);
        for (k = 1; k <= N2; k++) {
            double Eo, tk = ts + k * (T - ts) / N2, sm = (tk - ts) / Tm, wgt;
            wgt = k < N2 && sm < 1.0 ? 1.0 - sm * sm * (3.0 - 2.0 * sm) : 0.0;
            fine(w, N, S, T, k == N2 ? T : tk, x, &Eo);
            if (k == N2) memcpy(x, w + 8 * N, sizeof x);
            for (i = 0; i < 6; i++)
                assert_true(fabs(xg[6 * k + i] - (x[i] + wgt * d[i])) < 2e-2 * (0.05 + fabs(x[i])));
        }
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

/* ---- skerry_replan through the public API ------------------------------------------ */
static void tp_open(tplanner *t)
{
    skerry_limits lim;
    skerry_limits_default(&lim);
    lim.max_map_vertices = 64; lim.max_map_rings = 8; lim.max_generators = 4096;
    lim.max_nodes = 8192; lim.max_path = 512; lim.max_intervals = 512;
    tp_open_map(t, &lim, sk_test_island_map);
}

static skerry_pose pz(double n, double e, double psi)
{
    skerry_pose q;
    memset(&q, 0, sizeof q);
    q.north_m = n; q.east_m = e; q.psi_rad = psi;
    return q;
}

static void same_pose(const skerry_pose *a, const skerry_pose *b)
{
    assert_memory_equal(a, b, sizeof *a);
}

/* the first plan: round the island's south-west corner, about 2.3 km */
static void first_plan(tplanner *t, skerry_settings *s, skerry_info *in)
{
    skerry_pose a = pz(200, 200, 0.0), g = pz(1700, 1400, 0.0);
    skerry_result r;
    skerry_settings_default(s);
    s->budget_s = 0.0;
    assert_int_equal(skerry_plan(t->p, &a, &g, s, &r, in), SKERRY_OK);
    traj_ok(&r, &a);
    assert_int_equal(in->verified, 1);
}

static void warm_replan_from_the_exact_state(void **st)
{
    tplanner t;
    skerry_settings s;
    skerry_info in, ri;
    skerry_result r;
    skerry_pose cur, g = pz(1700, 1400, 0.0), before, after;
    double T_end, ts = 100.0;
    (void)st;
    tp_open(&t);
    first_plan(&t, &s, &in);
    T_end = in.t_max_s;
    assert_int_equal(skerry_plan_state_at(t.p, ts, &cur, NULL, NULL), SKERRY_OK);
    assert_int_equal(skerry_plan_state_at(t.p, ts + 60.0, &before, NULL, NULL), SKERRY_OK);
    assert_int_equal(skerry_replan(t.p, ts, &cur, &g, &s, &r, &ri), SKERRY_OK);
    traj_ok(&r, &cur);
    fprintf(stderr, "warm replan at %.0f s: %d iterations (first plan %d), step 3 %.1f ms (%.1f), "
            "energy %.6g J vs previous tail %.6g J\n", ts, ri.iterations, in.iterations,
            ri.ocp_ms, in.ocp_ms, ri.energy_J, ri.previous_tail_energy_J);
    assert_int_equal(ri.replan, SKERRY_REPLAN_WARM);
    assert_int_equal(ri.verified, 1);
    assert_true(ri.iterations <= 8);
    /* on the previous plan's clock, from the requested state, to the same end */
    assert_true(fabs(r.trajectory[0].t_s - ts) < 1e-9);
    assert_true(r.trajectory[0].north_m == cur.north_m && r.trajectory[0].east_m == cur.east_m);
    assert_true(r.trajectory[0].psi_rad == cur.psi_rad && r.trajectory[0].u_mps == cur.u_mps);
    assert_true(r.trajectory[0].v_mps == cur.v_mps && r.trajectory[0].r_radps == cur.r_radps);
    assert_true(fabs(r.trajectory[r.n_trajectory - 1].t_s - T_end) < 1e-6);
    assert_true(hypot(r.trajectory[r.n_trajectory - 1].north_m - g.north_m,
                      r.trajectory[r.n_trajectory - 1].east_m - g.east_m) < 1e-6);
    /* the tail of an optimum is optimal: the same energy and nearly the same path */
    assert_true(ri.previous_tail_energy_J > 0.0);
    assert_true(fabs(ri.energy_J / ri.previous_tail_energy_J - 1.0) < 5e-3);
    assert_int_equal(skerry_plan_state_at(t.p, ts + 60.0, &after, NULL, NULL), SKERRY_OK);
    assert_true(hypot(after.north_m - before.north_m, after.east_m - before.east_m) < 1.0);
    /* and a replan of the replan, on the same clock */
    assert_int_equal(skerry_plan_state_at(t.p, ts + 60.0, &cur, NULL, NULL), SKERRY_OK);
    assert_int_equal(skerry_replan(t.p, ts + 60.0, &cur, &g, &s, &r, &ri), SKERRY_OK);
    traj_ok(&r, &cur);
    assert_int_equal(ri.replan, SKERRY_REPLAN_WARM);
    assert_true(fabs(r.trajectory[0].t_s - (ts + 60.0)) < 1e-9);
    assert_true(fabs(r.trajectory[r.n_trajectory - 1].t_s - T_end) < 1e-6);
    free(t.buf);
}

/* distance from p to the test map's island [800, 1200]^2 and its boundary [0, 2000]^2
   (an independent oracle of the planner's edge index) */
static double island_dist(double n, double e)
{
    double dx = n < 800 ? 800 - n : n > 1200 ? n - 1200 : 0.0;
    double dy = e < 800 ? 800 - e : e > 1200 ? e - 1200 : 0.0;
    double d = hypot(dx, dy), db = n;
    if (e < db) db = e;
    if (2000 - n < db) db = 2000 - n;
    if (2000 - e < db) db = 2000 - e;
    return d < db ? d : db;
}

/* A vessel pushed inside the clearance band (in water): the warm replan plans out of
   it, with the start's own clearance until relaxed_until_s and the full one after,
   and says so; pushed to within a metre of touching land it is SKERRY_E_START with
   the distances in the detail, and the previous plan stays as it was. */
static void replan_from_inside_the_clearance_band(void **st)
{
    tplanner t;
    skerry_settings s;
    skerry_info in, ri;
    skerry_result r;
    skerry_pose cur, g = pz(1700, 1400, 0.0), kept, again;
    double T_end, ts, best = 1e300, t_best = 0.0, d, dn, de, want, r_hull, tt;
    int i;
    (void)st;
    r_hull = 0.5 * hypot(VP.length_m, VP.beam_m);
    tp_open(&t);
    first_plan(&t, &s, &in);
    T_end = in.t_max_s;
    /* the previous plan's closest approach to the island */
    for (tt = 30.0; tt < T_end - 120.0; tt += 5.0) {
        assert_int_equal(skerry_plan_state_at(t.p, tt, &cur, NULL, NULL), SKERRY_OK);
        d = island_dist(cur.north_m, cur.east_m);
        if (d < best) { best = d; t_best = tt; }
    }
    ts = t_best;
    assert_int_equal(skerry_plan_state_at(t.p, ts, &cur, NULL, NULL), SKERRY_OK);
    assert_true(best >= s.clearance_m + r_hull - 0.5);
    /* push it towards the island until its reference point is 6 m inside the band */
    dn = cur.north_m < 800 ? 800 - cur.north_m : cur.north_m > 1200 ? 1200 - cur.north_m : 0.0;
    de = cur.east_m < 800 ? 800 - cur.east_m : cur.east_m > 1200 ? 1200 - cur.east_m : 0.0;
    want = s.clearance_m + r_hull - 6.0;
    cur.north_m += dn / best * (best - want);
    cur.east_m += de / best * (best - want);
    assert_true(fabs(island_dist(cur.north_m, cur.east_m) - want) < 1e-6);
    assert_int_equal(skerry_replan(t.p, ts, &cur, &g, &s, &r, &ri), SKERRY_OK);
    fprintf(stderr, "replan from %.1f m inside the band at %.0f s: %s, %d iterations, start "
            "clearance %.2f m until %.0f s\n", 6.0, ts, ri.replan == SKERRY_REPLAN_WARM ? "warm"
            : "full", ri.iterations, ri.start_clearance_m, ri.relaxed_until_s);
    assert_int_equal(ri.replan, SKERRY_REPLAN_WARM);
    assert_int_equal(ri.verified, 1);
    assert_true(fabs(ri.start_clearance_m - (want - r_hull)) < 1e-6);
    assert_true(ri.relaxed_until_s > ts && ri.relaxed_until_s < T_end);
    assert_true(r.trajectory[0].north_m == cur.north_m && r.trajectory[0].east_m == cur.east_m);
    assert_true(r.trajectory[0].psi_rad == cur.psi_rad && r.trajectory[0].u_mps == cur.u_mps);
    /* never closer than the start's own clearance; the full one after the window (the
       verification's 0.5 m tolerance; the footprint lies within r_hull of the point) */
    for (i = 0; i < r.n_trajectory; i++) {
        const skerry_sample *q = &r.trajectory[i];
        double need = q->t_s < ri.relaxed_until_s + 5.0 ? want : s.clearance_m;
        assert_true(island_dist(q->north_m, q->east_m) >= need - r_hull - 0.5);
        if (q->t_s >= ri.relaxed_until_s + 5.0)
            assert_true(island_dist(q->north_m, q->east_m) >= s.clearance_m - 0.5);
    }
    /* now pushed to 0.5 m from touching land: no way out that the planner accepts */
    assert_int_equal(skerry_plan_state_at(t.p, ts + 60.0, &kept, NULL, NULL), SKERRY_OK);
    cur.north_m += dn / best * (want - r_hull - 0.5);
    cur.east_m += de / best * (want - r_hull - 0.5);
    assert_int_equal(skerry_replan(t.p, ts, &cur, &g, &s, &r, &ri), SKERRY_E_START);
    assert_true(strstr(ri.detail, "m from land") != NULL);
    assert_int_equal(skerry_plan_state_at(t.p, ts + 60.0, &again, NULL, NULL), SKERRY_OK);
    same_pose(&kept, &again);
    free(t.buf);
}

static void replans_that_must_fall_back_do(void **st)
{
    tplanner t;
    skerry_settings s;
    skerry_info in, ri;
    skerry_result r;
    skerry_pose cur, g = pz(1700, 1400, 0.0), g2 = pz(1700, 300, 0.0);
    (void)st;
    tp_open(&t);
    first_plan(&t, &s, &in);
    /* a new goal */
    assert_int_equal(skerry_plan_state_at(t.p, 100.0, &cur, NULL, NULL), SKERRY_OK);
    assert_int_equal(skerry_replan(t.p, 100.0, &cur, &g2, &s, &r, &ri), SKERRY_OK);
    traj_ok(&r, &cur);
    assert_int_equal(ri.replan, SKERRY_REPLAN_FULL);
    assert_string_equal(ri.replan_reason, "a new goal");
    assert_int_equal(ri.verified, 1);
    assert_true(fabs(r.trajectory[0].t_s - 100.0) < 1e-9);
    /* that plan is now the previous one: a state 300 m off it */
    assert_int_equal(skerry_plan_state_at(t.p, 150.0, &cur, NULL, NULL), SKERRY_OK);
    cur.east_m += cur.east_m < 1000.0 ? 300.0 : -300.0;
    if (!skerry_point_is_free(t.p, (skerry_point){ cur.north_m, cur.east_m }, 40.0))
        cur.north_m = 300.0;
    assert_int_equal(skerry_replan(t.p, 150.0, &cur, &g2, &s, &r, &ri), SKERRY_OK);
    traj_ok(&r, &cur);
    assert_int_equal(ri.replan, SKERRY_REPLAN_FULL);
    assert_non_null(strstr(ri.replan_reason, "far off the previous plan"));
    /* outside the previous plan's time */
    assert_int_equal(skerry_plan_state_at(t.p, 160.0, &cur, NULL, NULL), SKERRY_OK);
    assert_int_equal(skerry_replan(t.p, 1e5, &cur, &g2, &s, &r, &ri), SKERRY_OK);
    traj_ok(&r, &cur);
    assert_int_equal(ri.replan, SKERRY_REPLAN_FULL);
    assert_non_null(strstr(ri.replan_reason, "outside the previous plan"));
    /* another clearance */
    assert_int_equal(skerry_plan_state_at(t.p, 1e5 + 10.0, &cur, NULL, NULL), SKERRY_OK);
    s.clearance_m = 25.0;
    assert_int_equal(skerry_replan(t.p, 1e5 + 10.0, &cur, &g2, &s, &r, &ri), SKERRY_OK);
    traj_ok(&r, &cur);
    assert_int_equal(ri.replan, SKERRY_REPLAN_FULL);
    (void)g;
    /* a new map: no previous plan */
    {
        skerry_error err;
        assert_int_equal(skerry_load_map_text(t.p, sk_test_island_map, strlen(sk_test_island_map), "island", &err),
                         SKERRY_OK);
        assert_int_equal(skerry_plan_state_at(t.p, 0.0, &cur, NULL, NULL), SKERRY_E_ARG);
        cur = pz(200, 200, 0.0);
        assert_int_equal(skerry_replan(t.p, 0.0, &cur, &g2, &s, &r, &ri), SKERRY_OK);
        traj_ok(&r, &cur);
        assert_int_equal(ri.replan, SKERRY_REPLAN_FULL);
        assert_string_equal(ri.replan_reason, "no previous plan");
    }
    free(t.buf);
}

static void bad_input_and_failures_leave_the_previous_plan(void **st)
{
    tplanner t;
    skerry_settings s;
    skerry_info in, ri;
    skerry_result r;
    skerry_pose cur, g = pz(1700, 1400, 0.0), x0, x1;
    long k, nomem = 0;
    skerry_status rs;
    (void)st;
    tp_open(&t);
    first_plan(&t, &s, &in);
    assert_int_equal(skerry_plan_state_at(t.p, 100.0, &cur, NULL, NULL), SKERRY_OK);
    assert_int_equal(skerry_plan_state_at(t.p, 150.0, &x0, NULL, NULL), SKERRY_OK);
    assert_int_equal(skerry_replan(t.p, NAN, &cur, &g, &s, &r, &ri), SKERRY_E_ARG);
    assert_int_equal(skerry_replan(t.p, 100.0, NULL, &g, &s, &r, &ri), SKERRY_E_ARG);
    cur.psi_rad = INFINITY;
    assert_int_equal(skerry_replan(t.p, 100.0, &cur, &g, &s, &r, &ri), SKERRY_E_ARG);
    assert_int_equal(r.n_trajectory, 0);
    /* a current state on the island */
    cur = pz(1000, 1000, 0.0);
    assert_int_equal(skerry_replan(t.p, 100.0, &cur, &g, &s, &r, &ri), SKERRY_E_START);
    assert_int_equal(skerry_plan_state_at(t.p, 150.0, &x1, NULL, NULL), SKERRY_OK);
    same_pose(&x0, &x1);
    /* fail the k-th allocation of a warm replan for every k until it completes: each
       failure is SKERRY_E_NOMEM without a trajectory and leaves the previous plan */
    assert_int_equal(skerry_plan_state_at(t.p, 100.0, &cur, NULL, NULL), SKERRY_OK);
    for (k = 1; k < 100000; k++) {
        t.p->arena.fail_at = k;
        rs = skerry_replan(t.p, 100.0, &cur, &g, &s, &r, &ri);
        if (rs == SKERRY_OK) break;
        if (rs != SKERRY_E_NOMEM) print_error("allocation %ld: status %d\n", k, (int)rs);
        assert_int_equal(rs, SKERRY_E_NOMEM);
        assert_int_equal(r.n_trajectory, 0);
        assert_int_equal(skerry_plan_state_at(t.p, 150.0, &x1, NULL, NULL), SKERRY_OK);
        same_pose(&x0, &x1);
        nomem++;
    }
    t.p->arena.fail_at = 0;
    assert_int_equal(rs, SKERRY_OK);
    assert_int_equal(ri.replan, SKERRY_REPLAN_WARM);
    assert_true(nomem > 20);
    fprintf(stderr, "replan allocation loop: %ld allocations failed one by one\n", nomem);
    free(t.buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(states_tail_and_energy_match_a_fine_simulation),
        cmocka_unit_test(tail_nodes_lie_on_the_solution_and_keep_the_impulse),
        cmocka_unit_test(storage_limits_and_vessel_identity),
        cmocka_unit_test(warm_replan_from_the_exact_state),
        cmocka_unit_test(replans_that_must_fall_back_do),
        cmocka_unit_test(replan_from_inside_the_clearance_band),
        cmocka_unit_test(bad_input_and_failures_leave_the_previous_plan),
    };
    skerry_vessel_telemetron(&VP);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
