/* SPDX-License-Identifier: BSD-3-Clause */
/* Verification: footprint distance vs brute force, simulation vs a closed form and a
   much finer step, clearance verdicts beside and into an island (analytic and libccd
   swept checks), node defects, bounds, warm-start sample paths, argument errors. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "verify.h"
#include "vessel.h"

#define POOL_BYTES (32u << 20)
static unsigned char *pool;

static unsigned lcg(unsigned *s) { *s = *s * 1664525u + 1013904223u; return *s >> 8; }
static double urand(unsigned *s) { return (double)lcg(s) / 16777216.0; }

/* ---- a test map: square boundary [0, 4000]^2 and one square island ------------------ */
typedef struct tmap { skerry_point pts[8]; skerry_ring rings[2]; skerry_map_desc d; } tmap;
static void tmap_make(tmap *t)
{
    static const double P[8][2] = { {0, 0}, {4000, 0}, {4000, 4000}, {0, 4000},
                                    {1000, 1000}, {1400, 1000}, {1400, 1400}, {1000, 1400} };
    int i;
    for (i = 0; i < 8; i++) { t->pts[i].north_m = P[i][0]; t->pts[i].east_m = P[i][1]; }
    memset(t->rings, 0, sizeof t->rings);
    t->rings[0].kind = SKERRY_RING_BOUNDARY; t->rings[0].first = 0; t->rings[0].count = 4;
    t->rings[1].kind = SKERRY_RING_LAND; t->rings[1].first = 4; t->rings[1].count = 4;
    memset(&t->d, 0, sizeof t->d);
    t->d.pts = t->pts; t->d.npts = 8; t->d.rings = t->rings; t->d.nrings = 2; t->d.source = "test";
}

typedef struct env { sk_arena a; sk_map m; sk_edge_index ix; tmap t; skerry_vessel_params p; } env;
static env E;

static void env_init(void)
{
    skerry_error err;
    tmap_make(&E.t);
    sk_arena_init(&E.a, pool, POOL_BYTES);
    assert_int_equal(sk_map_build(&E.m, &E.a, &E.t.d, &err), SKERRY_OK);
    assert_int_equal(sk_edge_index_build(&E.ix, &E.m, &E.a), SKERRY_OK);
    skerry_vessel_telemetron(&E.p);
}

/* ---- brute-force footprint distance ------------------------------------------------ */
static double bf_seg_pt(sk_vec2 a, sk_vec2 b, sk_vec2 p)
{
    double dx = b.x - a.x, dy = b.y - a.y, L2 = dx * dx + dy * dy, t = 0.0, ex, ey;
    if (L2 > 0.0) t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / L2;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
    ex = a.x + t * dx - p.x; ey = a.y + t * dy - p.y;
    return sqrt(ex * ex + ey * ey);
}
static double cr(sk_vec2 o, sk_vec2 a, sk_vec2 b)
{ return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }
static int crosses(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    double d1 = cr(a, b, c), d2 = cr(a, b, d), d3 = cr(c, d, a), d4 = cr(c, d, b);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}
/* world-frame corners, then corner/edge distances */
static double bf_rect_seg(const skerry_vessel_params *p, double n, double e, double psi,
                          sk_vec2 a, sk_vec2 b)
{
    sk_vec2 c[4];
    double L = p->length_m / 2, B = p->beam_m / 2, m = 1e300;
    double cs = cos(psi), sn = sin(psi);
    int k, pos, neg, q;
    double bx[4] = { L, -L, -L, L }, by[4] = { B, B, -B, -B };
    for (k = 0; k < 4; k++) c[k] = sk_v2(n + cs * bx[k] - sn * by[k], e + sn * bx[k] + cs * by[k]);
    for (q = 0; q < 2; q++) {   /* endpoint inside the rectangle? */
        sk_vec2 z = q ? b : a;
        pos = neg = 0;
        for (k = 0; k < 4; k++) { double v = cr(c[k], c[(k + 1) % 4], z); pos += v > 0; neg += v < 0; }
        if (!(pos && neg)) return 0.0;
    }
    for (k = 0; k < 4; k++) {
        double d;
        if (crosses(c[k], c[(k + 1) % 4], a, b)) return 0.0;
        d = bf_seg_pt(a, b, c[k]); if (d < m) m = d;
        d = bf_seg_pt(c[k], c[(k + 1) % 4], a); if (d < m) m = d;
        d = bf_seg_pt(c[k], c[(k + 1) % 4], b); if (d < m) m = d;
    }
    return m;
}

static void footprint_distance_matches_brute_force(void **state)
{
    unsigned s = 77;
    int t, hits0 = 0;
    skerry_vessel_params p;
    (void)state;
    skerry_vessel_telemetron(&p);
    for (t = 0; t < 20000; t++) {
        double n = 100 * urand(&s), e = 100 * urand(&s), psi = 20 * (urand(&s) - 0.5);
        double scale = (t % 3 == 0) ? 5.0 : 60.0;
        sk_vec2 a = sk_v2(n + scale * (urand(&s) - 0.5), e + scale * (urand(&s) - 0.5));
        sk_vec2 b = sk_v2(a.x + scale * (urand(&s) - 0.5), a.y + scale * (urand(&s) - 0.5));
        double d1, d2;
        if (t % 100 == 0) b = a;   /* degenerate segment */
        d1 = sk_verify_footprint_seg_dist(&p, n, e, psi, a, b);
        d2 = bf_rect_seg(&p, n, e, psi, a, b);
        assert_true(fabs(d1 - d2) < 1e-9);
        hits0 += d1 == 0.0;
    }
    assert_true(hits0 > 100);   /* the touching case was exercised */
}

/* ---- simulation accuracy: surge only, closed form ------------------------------------
   m u' = X - 50 u - 135 u^2 from u(0) = 0: roots u1 > 0 > u2 of 135u^2 + 50u - X,
   (u - u1)/(u - u2) = (u1/u2) exp(-k (u1 - u2) t), k = 135/m; x(t) = int u dt with
   u = u2 + (u1 - u2) / (1 - C E): int = u1 t + (1/k) ln((1 - C E)/(1 - C)). */
static void surge_simulation_matches_closed_form(void **state)
{
    const double X = 6000.0, T = 80.0, m = 3980.0, k = 135.0 / m;
    double u1 = (-50.0 + sqrt(2500.0 + 540.0 * X)) / 270.0;
    double u2 = (-50.0 - sqrt(2500.0 + 540.0 * X)) / 270.0;
    double C = u1 / u2, Ef = exp(-k * (u1 - u2) * T);
    double u_T = (u1 - u2 * C * Ef) / (1.0 - C * Ef);
    double x_T = u1 * T + log((1.0 - C * Ef) / (1.0 - C)) / k;
    double x0[6] = { 500, 2000, 0, 0, 0, 0 }, in[8], goal[2];
    sk_verify_report rep;
    skerry_sample *smp;
    long ns;
    int i;
    (void)state;
    env_init();
    E.p.eps_abs_mps = 1e-9;   /* the closed form has the exact |u| */
    for (i = 0; i < 4; i++) { in[2 * i] = X; in[2 * i + 1] = 0.0; }
    goal[0] = 500 + x_T; goal[1] = 2000;
    ns = sk_verify_sample_count(4, T, 0.05);
    assert_int_equal(ns, 4 * 400 + 1);
    smp = SK_NEW(&E.a, skerry_sample, ns);
    assert_non_null(smp);
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 4, T, NULL, goal, 20.0, NULL, &E.a,
                                   &rep, smp), SKERRY_OK);
    assert_true(fabs(smp[ns - 1].north_m - (500 + x_T)) < 1e-6);
    assert_true(fabs(smp[ns - 1].u_mps - u_T) < 1e-9);
    assert_true(fabs(smp[ns - 1].t_s - T) < 1e-12);
    assert_true(fabs(smp[ns - 1].east_m - 2000) < 1e-12);
    assert_true(rep.goal_error_m < 1e-6);
    assert_true(fabs(rep.final_speed_mps - u_T) < 1e-9);
    assert_int_equal(rep.n_samples, ns);
    assert_true(rep.verified);       /* open water, at the goal, bounds fine */
    /* and sample i is at t = i * 0.05 */
    for (i = 0; i < ns; i += 97) assert_true(fabs(smp[i].t_s - 0.05 * i) < 1e-9);
}

static void turning_simulation_converges_with_step(void **state)
{
    double x0[6] = { 2500, 2500, 0.3, 4.0, 0.0, 0.0 }, in[12], goal[2] = { 0, 0 };
    double end[3][6];
    static const double dts[3] = { 0.1, 0.05, 0.005 };
    sk_verify_report rep;
    sk_verify_options o;
    int i, j;
    (void)state;
    env_init();
    /* a smooth |v| (the default eps = 0.01 m/s is a near-kink where v changes sign,
       which hides RK4's 4th order behind a low-order error) */
    E.p.eps_abs_mps = 0.5;
    for (i = 0; i < 6; i++) { in[2 * i] = 3000.0 + 500.0 * i; in[2 * i + 1] = (i % 2 ? -1 : 1) * 1500.0; }
    for (j = 0; j < 3; j++) {
        long ns = sk_verify_sample_count(6, 60.0, dts[j]);
        skerry_sample *smp = SK_NEW(&E.a, skerry_sample, ns);
        assert_non_null(smp);
        sk_verify_options_default(&o);
        o.dt_fine_s = dts[j];
        assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 6, 60.0, NULL, goal, 20.0, &o,
                                       &E.a, &rep, smp), SKERRY_OK);
        end[j][0] = smp[ns - 1].north_m; end[j][1] = smp[ns - 1].east_m;
        end[j][2] = smp[ns - 1].psi_rad; end[j][3] = smp[ns - 1].u_mps;
        end[j][4] = smp[ns - 1].v_mps; end[j][5] = smp[ns - 1].r_radps;
    }
    /* RK4 is 4th order: the 0.05 s error is ~16x smaller than the 0.1 s one and tiny */
    for (i = 0; i < 6; i++) {
        double e1 = fabs(end[0][i] - end[2][i]), e2 = fabs(end[1][i] - end[2][i]);
        assert_true(e2 < 1e-6);
        assert_true(e2 <= e1 / 8.0 + 1e-12);
    }
    assert_true(fabs(end[2][5]) > 1e-3);   /* it did turn */
    assert_false(rep.verified);           /* goal (0,0) is far away */
    assert_true(rep.goal_error_m > 1000.0);
}

/* straight north at 5 m/s with the steady surge force, at east = 1400 + D */
static void run_straight(double D, double clearance, sk_verify_report *rep)
{
    double x0[6], in[12], goal[2], Xs = 50.0 * 5 + 135.0 * 25;
    int i;
    x0[0] = 800; x0[1] = 1400 + D; x0[2] = 0; x0[3] = 5; x0[4] = 0; x0[5] = 0;
    for (i = 0; i < 6; i++) { in[2 * i] = Xs; in[2 * i + 1] = 0.0; }
    goal[0] = 800 + 5 * 60.0; goal[1] = 1400 + D;
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 6, 60.0, NULL, goal, clearance, NULL,
                                   &E.a, rep, NULL), SKERRY_OK);
}

static void clearance_beside_an_island_is_measured_exactly(void **state)
{
    sk_verify_report rep;
    double B2;
    (void)state;
    env_init();
    B2 = E.p.beam_m / 2;
    /* 20.2 m clear alongside the island's east shore */
    run_straight(20.2 + B2, 20.0, &rep);
    assert_true(fabs(rep.min_clearance_m - 20.2) < 1e-6);
    assert_true(rep.t_min_clearance_s > 35.0 && rep.t_min_clearance_s < 60.0);
    assert_true(rep.goal_error_m < 0.1);
    assert_int_equal(rep.swept_hits, 0);
    assert_true(rep.gjk_calls == 0);   /* 20.2 m > r + motion: no GJK test needed */
    assert_true(rep.in_water && rep.bounds_ok && rep.clearance_ok);
    assert_true(rep.verified);
    /* 19.7 m: within the 0.5 m tolerance by the analytic check, still verified */
    run_straight(19.7 + B2, 20.0, &rep);
    assert_true(fabs(rep.min_clearance_m - 19.7) < 1e-6);
    assert_true(rep.clearance_ok);
    assert_true(rep.gjk_calls > 100);
    assert_int_equal(rep.swept_hits, 0);
    assert_true(rep.verified);
    /* 19.0 m: too close: both the analytic and the swept GJK checks say so */
    run_straight(19.0 + B2, 20.0, &rep);
    assert_true(fabs(rep.min_clearance_m - 19.0) < 1e-6);
    assert_false(rep.clearance_ok);
    assert_true(rep.swept_hits > 0);
    assert_false(rep.verified);
    /* the same run with a 15 m requirement passes */
    run_straight(19.0 + B2, 15.0, &rep);
    assert_true(rep.verified);
    assert_int_equal(rep.swept_hits, 0);
}

static void driving_into_an_island_fails(void **state)
{
    sk_verify_report rep;
    (void)state;
    env_init();
    run_straight(-200.0, 20.0, &rep);   /* east = 1200: straight into the island */
    assert_false(rep.verified);
    assert_false(rep.in_water);
    assert_true(rep.min_clearance_m < -20.0);   /* centre deep on land at the end */
    assert_true(rep.swept_hits > 0);
    assert_true(rep.t_min_clearance_s > 40.0);
}

static void node_defects_and_bounds_are_reported(void **state)
{
    double x0[6] = { 2000, 2000, 0, 3, 0, 0 }, in[8], goal[2] = { 0, 0 };
    double nodes[30];
    sk_verify_options o;
    sk_verify_report rep;
    skerry_sample *smp;
    long ns, M;
    int i, k;
    (void)state;
    env_init();
    for (i = 0; i < 4; i++) { in[2 * i] = 2000.0; in[2 * i + 1] = 50.0 * i; }
    ns = sk_verify_sample_count(4, 40.0, 0.05);
    M = (ns - 1) / 4;
    smp = SK_NEW(&E.a, skerry_sample, ns);
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 4, 40.0, NULL, goal, 20.0, NULL,
                                   &E.a, &rep, smp), SKERRY_OK);
    for (k = 0; k <= 4; k++) {
        const skerry_sample *q = &smp[k * M];
        nodes[6 * k + 0] = q->north_m; nodes[6 * k + 1] = q->east_m; nodes[6 * k + 2] = q->psi_rad;
        nodes[6 * k + 3] = q->u_mps; nodes[6 * k + 4] = q->v_mps; nodes[6 * k + 5] = q->r_radps;
    }
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 4, 40.0, nodes, goal, 20.0, NULL,
                                   &E.a, &rep, NULL), SKERRY_OK);
    assert_int_equal(rep.mode, SK_VERIFY_PER_INTERVAL);
    assert_true(rep.max_defect < 1e-12);
    assert_true(rep.gaps_ok);
    assert_true(rep.bounds_ok);
    sk_verify_options_default(&o);
    o.mode = SK_VERIFY_OPEN_LOOP;
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 4, 40.0, nodes, goal, 20.0, &o,
                                   &E.a, &rep, NULL), SKERRY_OK);
    assert_true(rep.max_defect < 1e-12);
    nodes[6 * 2 + 4] += 0.25;
    /* open loop: the defect at node 2 is the perturbation, reported only */
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 4, 40.0, nodes, goal, 20.0, &o,
                                   &E.a, &rep, NULL), SKERRY_OK);
    assert_true(fabs(rep.max_defect - 0.25) < 1e-12);
    assert_true(rep.gaps_ok);
    /* per interval: a 0.25 m/s sway gap at node 2 is beyond the 0.05 m/s bound */
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 4, 40.0, nodes, goal, 20.0, NULL,
                                   &E.a, &rep, NULL), SKERRY_OK);
    assert_true(rep.max_defect >= 0.25 - 1e-12);
    assert_true(fabs(rep.gap_vel_mps - rep.max_defect) < 1e-12 || rep.gap_vel_mps >= 0.25);
    assert_false(rep.gaps_ok);
    assert_false(rep.verified);
    nodes[6 * 2 + 4] -= 0.25;
    /* a start state other than node 0 is a gap too (the plan must start where asked) */
    x0[5] = 0.01;
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 4, 40.0, nodes, goal, 20.0, NULL,
                                   &E.a, &rep, NULL), SKERRY_OK);
    assert_true(rep.gap_r_radps >= 0.01 - 1e-12);
    assert_false(rep.verified);
    x0[5] = 0.0;
    /* an input beyond the surge force bound */
    in[2] = E.p.X_max_N * 1.1;
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 4, 40.0, NULL, goal, 20.0, NULL,
                                   &E.a, &rep, NULL), SKERRY_OK);
    assert_false(rep.bounds_ok);
    assert_true(fabs(rep.max_bound_violation - 0.1 * E.p.X_max_N) < 1e-6);
    assert_false(rep.verified);
    /* a yaw moment that spins the vessel past its yaw-rate bound */
    for (i = 0; i < 4; i++) { in[2 * i] = 2000.0; in[2 * i + 1] = E.p.N_max_Nm; }
    E.p.r_max_radps = 0.01;
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 4, 40.0, NULL, goal, 20.0, NULL,
                                   &E.a, &rep, NULL), SKERRY_OK);
    assert_false(rep.bounds_ok);
}

/* The ferry is open-loop unstable in sway-yaw. A plan like the NLP's: 300 intervals
   of 1 s, the yaw moment of each chosen at its node by a heading hold (as an
   optimiser's inputs would keep the plan straight), the nodes from the NLP's coarse
   RK4 (4 substeps an interval, each interval from its own node). One open-loop fine
   simulation of those inputs amplifies the small integration differences into a
   course hundreds of metres off the plan; flown interval by interval from the nodes,
   the plan is consistent to far below the gap bounds and verifies. */
static void unstable_ferry_verifies_per_interval_not_open_loop(void **state)
{
    enum { NI = 300, SUB = 4 };
    static double in[2 * NI], nodes[6 * (NI + 1)];
    double x0[6] = { 1700, 2500, 0.0, 2.5, 0.0, 1e-4 }, goal[2], x[6];
    sk_verify_options o;
    sk_verify_report rep;
    int k;
    (void)state;
    env_init();
    skerry_vessel_ferry(&E.p);
    memcpy(x, x0, sizeof x);
    memcpy(nodes, x0, sizeof x);
    for (k = 0; k < NI; k++) {
        double N = -(8000.0 * x[5] + 2000.0 * x[2]);
        in[2 * k] = (80.0 + 190.0 * 2.5) * 2.5;   /* steady surge force at 2.5 m/s */
        in[2 * k + 1] = N > E.p.N_max_Nm ? E.p.N_max_Nm : N < E.p.N_min_Nm ? E.p.N_min_Nm : N;
        sk_vessel_rk4(&E.p, x, in + 2 * k, 1.0, SUB, x);
        memcpy(nodes + 6 * (k + 1), x, sizeof x);
    }
    goal[0] = x[0]; goal[1] = x[1];
    assert_true(x[0] > 2300.0);   /* the plan goes north, about straight */
    sk_verify_options_default(&o);
    o.mode = SK_VERIFY_OPEN_LOOP;
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, NI, 1.0 * NI, nodes, goal, 20.0, &o,
                                   &E.a, &rep, NULL), SKERRY_OK);
    assert_false(rep.verified);
    assert_true(rep.goal_error_m > 100.0);
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, NI, 1.0 * NI, nodes, goal, 20.0, NULL,
                                   &E.a, &rep, NULL), SKERRY_OK);
    assert_int_equal(rep.mode, SK_VERIFY_PER_INTERVAL);
    assert_true(rep.gaps_ok);
    assert_true(rep.gap_pos_m < 1e-3);
    assert_true(rep.goal_error_m < 1e-3);
    assert_true(rep.bounds_ok);
    assert_true(rep.verified);
}

static void sampled_path_cutting_a_corner_fails(void **state)
{
    skerry_sample s[3];
    sk_verify_report rep;
    double goal[2] = { 1500, 900 };
    int i;
    (void)state;
    env_init();
    memset(s, 0, sizeof s);
    /* around the island's north-west corner (1400, 1000): both legs clear, the
       sample points far from land; a straight chord would cut the corner */
    s[0].north_m = 1200; s[0].east_m = 900;  s[0].psi_rad = 0;
    s[1].north_m = 1460; s[1].east_m = 940;  s[1].psi_rad = 0.8;
    s[2].north_m = 1500; s[2].east_m = 1300; s[2].psi_rad = 1.5;
    for (i = 0; i < 3; i++) { s[i].t_s = 40.0 * i; s[i].u_mps = 4; s[i].X_N = 3000; }
    assert_int_equal(sk_verify_samples(&E.p, &E.ix, s, 3, NULL, 20.0, NULL, &E.a, &rep), SKERRY_OK);
    /* exact: the nearest the path comes is the corner to the first leg's chord */
    assert_true(rep.verified);
    assert_true(rep.min_clearance_m > 20.0);
    /* now the chord from (1200, 900) straight to (1500, 1300) crosses land */
    s[1] = s[2];
    assert_int_equal(sk_verify_samples(&E.p, &E.ix, s, 2, goal, 20.0, NULL, &E.a, &rep), SKERRY_OK);
    assert_false(rep.verified);
    assert_true(rep.min_clearance_m <= 0.0);
    assert_true(rep.swept_hits > 0);
    assert_true(rep.n_samples > 400);   /* 500 m at 1 m spacing */
}

static void random_poses_match_brute_force_clearance(void **state)
{
    /* a single-sample "path": the reported clearance is the brute-force minimum over
       all edges (capped at clearance + SK_VERIFY_SEARCH_M) */
    unsigned s = 31;
    int t, r, i, near = 0;
    (void)state;
    env_init();
    for (t = 0; t < 3000; t++) {
        skerry_sample q;
        sk_verify_report rep;
        double bf = 1e300, cap = 20.0 + SK_VERIFY_SEARCH_M;
        memset(&q, 0, sizeof q);
        q.north_m = 900 + 600 * urand(&s); q.east_m = 900 + 600 * urand(&s);
        q.psi_rad = 7 * urand(&s);
        for (r = 0; r < E.m.nring; r++)
            for (i = 0; i < E.m.ring[r].n; i++) {
                sk_vec2 a = E.m.v[E.m.ring[r].first + i];
                sk_vec2 b = E.m.v[E.m.ring[r].first + (i + 1) % E.m.ring[r].n];
                double d = bf_rect_seg(&E.p, q.north_m, q.east_m, q.psi_rad, a, b);
                if (d < bf) bf = d;
            }
        assert_int_equal(sk_verify_samples(&E.p, &E.ix, &q, 1, NULL, 20.0, NULL, &E.a, &rep), SKERRY_OK);
        if (q.north_m > 1000 && q.north_m < 1400 && q.east_m > 1000 && q.east_m < 1400) {
            assert_true(rep.min_clearance_m < 0.0 || bf == 0.0);  /* centre on land */
            assert_false(rep.verified);
            continue;
        }
        if (bf > cap) bf = cap;
        assert_true(fabs(rep.min_clearance_m - bf) < 1e-9);
        assert_int_equal(rep.verified, bf >= 19.5);
        near += bf < 20.0;
    }
    assert_true(near > 100);
}

static void bad_arguments_are_rejected(void **state)
{
    double x0[6] = { 2000, 2000, 0, 0, 0, 0 }, in[2] = { 0, 0 }, goal[2] = { 0, 0 };
    sk_verify_report rep;
    sk_verify_options o;
    skerry_sample q;
    (void)state;
    env_init();
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 0, 10, NULL, goal, 20, NULL, &E.a, &rep, NULL), SKERRY_E_ARG);
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 1, -1, NULL, goal, 20, NULL, &E.a, &rep, NULL), SKERRY_E_ARG);
    assert_int_equal(sk_verify_run(&E.p, NULL, x0, in, 1, 10, NULL, goal, 20, NULL, &E.a, &rep, NULL), SKERRY_E_ARG);
    in[0] = NAN;
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 1, 10, NULL, goal, 20, NULL, &E.a, &rep, NULL), SKERRY_E_ARG);
    in[0] = 0;
    sk_verify_options_default(&o);
    o.dt_fine_s = 1e-9;
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 1, 10, NULL, goal, 20, &o, &E.a, &rep, NULL), SKERRY_E_CAPACITY);
    o.dt_fine_s = 0;
    assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 1, 10, NULL, goal, 20, &o, &E.a, &rep, NULL), SKERRY_E_ARG);
    memset(&q, 0, sizeof q);
    assert_int_equal(sk_verify_samples(&E.p, &E.ix, &q, 0, NULL, 20, NULL, &E.a, &rep), SKERRY_E_ARG);
    q.psi_rad = NAN;
    assert_int_equal(sk_verify_samples(&E.p, &E.ix, &q, 1, NULL, 20, NULL, &E.a, &rep), SKERRY_E_ARG);
    /* a tiny pool */
    {
        sk_arena small;
        static unsigned char buf[24];
        sk_arena_init(&small, buf, sizeof buf);
        assert_int_equal(sk_verify_run(&E.p, &E.ix, x0, in, 1, 10, NULL, goal, 20, NULL, &small, &rep, NULL), SKERRY_E_NOMEM);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(footprint_distance_matches_brute_force),
        cmocka_unit_test(surge_simulation_matches_closed_form),
        cmocka_unit_test(turning_simulation_converges_with_step),
        cmocka_unit_test(clearance_beside_an_island_is_measured_exactly),
        cmocka_unit_test(driving_into_an_island_fails),
        cmocka_unit_test(node_defects_and_bounds_are_reported),
        cmocka_unit_test(unstable_ferry_verifies_per_interval_not_open_loop),
        cmocka_unit_test(sampled_path_cutting_a_corner_fails),
        cmocka_unit_test(random_poses_match_brute_force_clearance),
        cmocka_unit_test(bad_arguments_are_rejected),
    };
    int rc;
    pool = malloc(POOL_BYTES);
    if (!pool) return 1;
    rc = cmocka_run_group_tests(tests, NULL, NULL);
    free(pool);
    return rc;
}
