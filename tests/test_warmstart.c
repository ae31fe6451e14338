/* SPDX-License-Identifier: BSD-3-Clause */
/* Warm start: constant-speed timing and closed-form cost on a straight path, ramps
   meeting the boundary conditions, arc tangency and continuity, the sign of r, the
   steady-state inputs (nu_dot = 0 by the model), Heun cost against a fine independent
   integration, clearance of the whole curve by brute force on synthetic maps (after
   sk_refine), bad arguments and the out-of-memory loop; the memo of piece limits and
   steady states against the reference mode (bit for bit). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include <math.h>
#include <cmocka.h>
#include "warmstart.h"
#include "refine.h"
#include "vessel.h"
#include "roadmap.h"
#include "scenarios.h"
#include "support/oracle.h"
#include "support/maps.h"

#define PI 3.14159265358979323846
#define POOL (64u << 20)
static unsigned char *pool;
static skerry_vessel_params VP;

static void open_water(sk_map *m, double W)
{
    sk_vec2 pts[4];
    int cnt[1] = {4};
    pts[0] = sk_v2(-W, -W); pts[1] = sk_v2(W, -W); pts[2] = sk_v2(W, W); pts[3] = sk_v2(-W, W);
    assert_int_equal(sk_oracle_make_map(m, pts, cnt, 1), 0);
}

static void setup_index(sk_arena *a, sk_edge_index *ix, const sk_map *m)
{
    sk_arena_init(a, pool, POOL);
    assert_int_equal(sk_edge_index_build(ix, m, a), SKERRY_OK);
}

/* Steady surge force at r = 0 from the model data (independent of vessel.c):
   X = (d_lin + d_abs |u|_s + d_sq u^2) u. */
static double x_steady_straight(double u)
{
    double ua = sqrt(u * u + VP.eps_abs_mps * VP.eps_abs_mps);
    return (VP.D_lin[0] + VP.D_abs[0][0] * ua + VP.D_sq[0][0] * u * u) * u;
}

static void straight_constant_speed_closed_form(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[2];
    double L, U, dir, X, Jcf;
    int k;
    (void)st;
    open_water(&m, 5000.0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(-1000, -500); path[1] = sk_v2(1400, 1300);
    L = sk_v2_dist(path[0], path[1]);
    dir = atan2(1800.0, 2400.0);
    sk_ws_params_default(&prm, &VP, 20.0);
    prm.ramps = 0;
    prm.t_max_s = 700.0;
    prm.N = 140;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
    U = L / 700.0;
    assert_true(fabs(ws.L_m - L) < 1e-9 * L);
    assert_true(fabs(ws.U_mps - U) < 1e-12 * U);
    assert_int_equal(ws.N, 140);
    X = x_steady_straight(U);
    for (k = 0; k <= ws.N; k++) {
        const double *x = ws.x + 6 * k;
        double tk = 700.0 * k / 140.0;
        assert_true(fabs(ws.t[k] - tk) < 1e-9);
        assert_true(fabs(x[0] - (path[0].x + U * tk * cos(dir))) < 1e-7);
        assert_true(fabs(x[1] - (path[0].y + U * tk * sin(dir))) < 1e-7);
        assert_true(fabs(x[2] - dir) < 1e-12);
        assert_true(fabs(x[3] - U) < 1e-12);
        assert_true(fabs(x[4]) < 1e-9 && fabs(x[5]) < 1e-15);
        assert_true(fabs(ws.XN[2 * k] - X) < 1e-6 * X);
        assert_true(fabs(ws.XN[2 * k + 1]) < 1e-6);
    }
    /* cost: F = K_e X U constant (r = 0: no turn term) */
    Jcf = prm.K_e * X * U * 700.0;
    assert_true(fabs(ws.cost - Jcf) < 1e-6 * Jcf);
    assert_true(fabs(ws.J[70] - 0.5 * Jcf) < 1e-6 * Jcf);
    /* the heading branch follows psi0 */
    prm.psi0_set = 1; prm.psi0_rad = 2.0 * PI + 0.3;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_true(fabs(ws.x[2] - (dir + 2.0 * PI)) < 1e-12);
    /* t_max from the nominal speed, N from the nominal interval */
    prm.t_max_s = 0.0; prm.N = 0; prm.u_nom_mps = 4.0;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_true(fabs(ws.t_max_s - L / 4.0) < 1e-9);
    assert_int_equal(ws.N, (int)floor(L / 4.0 / 5.0 + 0.5));
    sk_oracle_map_free(&m);
}

static void ramps_meet_boundary_conditions(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[2], p;
    double L, dist = 0.0, umax = 0.0, h, u0v[3];
    int k, n = 200000, u0i;
    (void)st;
    open_water(&m, 5000.0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(0, 0); path[1] = sk_v2(3000, 0);
    L = 3000.0;
    u0v[0] = 0.0; u0v[1] = 2.0; u0v[2] = 6.0;
    for (u0i = 0; u0i < 3; u0i++) {
        sk_ws_params_default(&prm, &VP, 20.0);
        prm.t_max_s = 600.0; prm.N = 120; prm.u0_mps = u0v[u0i];
        assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
        assert_true(ws.ramps == 1 && ws.t_acc_s > 0.0 && ws.t_dec_s > 0.0);
        /* nu(0) = (u0, 0, 0), nu(t_max) = 0, end at the goal */
        assert_true(fabs(ws.x[3] - u0v[u0i]) < 1e-12);
        assert_true(fabs(ws.x[6 * 120 + 3]) < 1e-9);
        assert_true(fabs(ws.x[6 * 120 + 0] - 3000.0) < 1e-6 && fabs(ws.x[6 * 120 + 1]) < 1e-9);
        /* the distance integrated from u(t) (trapezoid, fine) is L; u continuous */
        h = 600.0 / n;
        dist = 0.0; umax = 0.0;
        {
            double up = 0.0, uc;
            sk_warmstart_s_of_t(&ws, 0.0, &up, NULL);
            umax = up;
            for (k = 1; k <= n; k++) {
                sk_warmstart_s_of_t(&ws, k * h, &uc, NULL);
                dist += 0.5 * h * (up + uc);
                assert_true(fabs(uc - up) <= 1.1 * 0.5 * VP.X_max_N / VP.M[0] * h + 1e-12);
                if (uc > umax) umax = uc;
                up = uc;
            }
        }
        assert_true(fabs(dist - L) < 1e-6 * L);
        assert_true(fabs(umax - (ws.U_mps > u0v[u0i] ? ws.U_mps : u0v[u0i])) < 1e-9);
        /* mean speed L / t_max; cruise above it */
        assert_true(ws.U_mps > L / 600.0 || u0v[u0i] > L / 600.0);
        /* ramp accelerations within accel_frac of the thrust limits */
        /* (the ramp times come from L/t_max, the cruise speed is a little higher) */
        assert_true(fabs(ws.U_mps - u0v[u0i]) <= 1.1 * 0.5 * VP.X_max_N / VP.M[0] * ws.t_acc_s + 1e-9);
        assert_true(ws.U_mps <= 1.1 * 0.5 * -VP.X_min_N / VP.M[0] * ws.t_dec_s);
        sk_warmstart_at_s(&ws, L, &p, NULL, NULL);
        assert_true(fabs(p.x - 3000.0) < 1e-9);
    }
    sk_oracle_map_free(&m);
}

/* Junction continuity and arc tangency on a zig-zag with left and right turns. */
static void arcs_are_tangent_and_continuous(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[5];
    double Lpoly, Lexp = 0.0, R;
    int i, k, narc = 0, turn_sign[3];
    (void)st;
    open_water(&m, 5000.0);
    setup_index(&a, &ix, &m);
    /* north, then east (starboard turn, r > 0), then north (port, r < 0), then west */
    path[0] = sk_v2(0, 0); path[1] = sk_v2(1000, 0); path[2] = sk_v2(1000, 800);
    path[3] = sk_v2(1600, 800); path[4] = sk_v2(1700, 30);
    turn_sign[0] = 1; turn_sign[1] = -1; turn_sign[2] = -1;
    Lpoly = sk_path_length(path, 5);
    sk_ws_params_default(&prm, &VP, 20.0);
    prm.ramps = 0; prm.t_max_s = Lpoly / 5.0; prm.N = 200;
    assert_int_equal(sk_warmstart_build(path, 5, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.n_arcs, 3);
    assert_int_equal(ws.n_sharp, 0);
    R = ws.radius_max_m;
    assert_true(R >= 1.02 * ws.U_mps / VP.r_max_radps * (1.0 - 1e-12));
    for (i = 0; i + 1 < ws.npieces; i++) {
        const sk_ws_piece *p = &ws.piece[i], *q = &ws.piece[i + 1];
        sk_vec2 e;
        double psi_e, kap;
        /* position and heading continuous at the junction */
        sk_warmstart_at_s(&ws, p->s0_m + p->len_m * (1.0 - 1e-15), &e, &psi_e, &kap);
        assert_true(sk_v2_dist(e, q->p0) < 1e-6);
        assert_true(fabs(p->psi0_rad + p->kappa * p->len_m - q->psi0_rad) < 1e-9);
        assert_true(fabs(p->s0_m + p->len_m - q->s0_m) < 1e-9);
    }
    for (i = 0; i < ws.npieces; i++) {
        const sk_ws_piece *p = &ws.piece[i];
        sk_vec2 A, B, C, Z, end;
        double Ra, d1, d2;
        if (p->kappa == 0.0) continue;
        /* the arc between legs narc and narc+1 of the polyline */
        A = path[narc]; B = path[narc + 1]; C = path[narc + 2];
        Ra = 1.0 / fabs(p->kappa);
        assert_true(fabs(Ra - R) < 1e-9 * R);           /* long legs: the full radius */
        assert_true((p->kappa > 0) == (turn_sign[narc] > 0));
        /* centre: left of the heading for kappa > 0 in the x-y plane */
        Z = sk_v2(p->p0.x - sin(p->psi0_rad) * (1.0 / p->kappa),
                  p->p0.y + cos(p->psi0_rad) * (1.0 / p->kappa));
        /* tangency: the centre is at distance R from both leg lines, and the arc
           ends lie on the legs */
        d1 = fabs(sk_v2_cross(sk_v2_sub(B, A), sk_v2_sub(Z, A))) / sk_v2_dist(A, B);
        d2 = fabs(sk_v2_cross(sk_v2_sub(C, B), sk_v2_sub(Z, B))) / sk_v2_dist(B, C);
        assert_true(fabs(d1 - Ra) < 1e-6 && fabs(d2 - Ra) < 1e-6);
        assert_true(sqrt(sk_seg_point_dist2(A, B, p->p0)) < 1e-6);
        sk_warmstart_at_s(&ws, p->s0_m + p->len_m, &end, NULL, NULL);
        assert_true(sqrt(sk_seg_point_dist2(B, C, end)) < 1e-6);
        assert_true(fabs(sk_v2_dist(end, Z) - Ra) < 1e-6);
        {   /* length saved: 2 T - R |beta| per corner */
            sk_vec2 d0 = sk_v2_sub(B, A), d1v = sk_v2_sub(C, B);
            double beta = atan2(sk_v2_cross(d0, d1v), sk_v2_dot(d0, d1v));
            Lexp += 2.0 * Ra * tan(0.5 * fabs(beta)) - Ra * fabs(beta);
            assert_true(fabs(p->len_m - Ra * fabs(beta)) < 1e-9);
        }
        narc++;
    }
    assert_int_equal(narc, 3);
    assert_true(fabs(ws.L_m - (Lpoly - Lexp)) < 1e-6);
    /* r = kappa U on the arcs, |r| <= r_max; heading changes at most r_max h */
    for (k = 0; k <= ws.N; k++) {
        const double *x = ws.x + 6 * k;
        assert_true(fabs(x[5]) <= VP.r_max_radps);
        if (k > 0)
            assert_true(fabs(x[2] - x[-6 + 2]) <= VP.r_max_radps * (ws.t[k] - ws.t[k - 1]) + 1e-12);
    }
    /* final heading: west-ish after the turns, unwrapped (no 2 pi jumps) */
    assert_true(fabs(ws.x[6 * ws.N + 2] - atan2(-770.0, 100.0)) < 1e-9);
    sk_oracle_map_free(&m);
}

/* Inputs from the steady-state inverse: nu_dot = 0 on steady pieces; in the ramps
   nu_dot = [du/dt, 0, kappa du/dt] (diagonal M). Checked with the model itself. */
static void steady_inputs_zero_the_dynamics(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[5];
    int k, on_arc = 0, in_ramp = 0;
    (void)st;
    open_water(&m, 5000.0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(0, 0); path[1] = sk_v2(1000, 0); path[2] = sk_v2(1000, 800);
    path[3] = sk_v2(1600, 800); path[4] = sk_v2(1700, 30);
    sk_ws_params_default(&prm, &VP, 20.0);
    prm.N = 2000;
    assert_int_equal(sk_warmstart_build(path, 5, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.steady_failures, 0);
    assert_int_equal(ws.input_violations, 0);
    for (k = 0; k <= ws.N; k++) {
        const double *x = ws.x + 6 * k, *u = ws.XN + 2 * k;
        double nd[3], uu, ud, s, psi, kap;
        s = sk_warmstart_s_of_t(&ws, ws.t[k], &uu, &ud);
        sk_warmstart_at_s(&ws, s, NULL, &psi, &kap);
        sk_vessel_nudot(&VP, x + 3, u, nd);
        assert_true(fabs(nd[0] - ud) < 1e-7);
        assert_true(fabs(nd[1]) < 1e-7);
        assert_true(fabs(nd[2] - kap * ud) < 1e-7);
        if (fabs(x[5]) > 0.1 && ud == 0.0) on_arc++;
        if (ud != 0.0) in_ramp++;
    }
    assert_true(on_arc > 10 && in_ramp > 10);   /* both cases were exercised */
    sk_oracle_map_free(&m);
}

/* Heun on node values against a fine composite Simpson integration of the same F on
   the densely sampled trajectory; with many nodes they must agree closely, and the
   default grid stays within a few percent. */
static void heun_cost_matches_fine_integration(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[5];
    int k, n = 100000, Nv[2] = {4000, 0}, j;
    double fine = 0.0, T, h;
    (void)st;
    open_water(&m, 5000.0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(0, 0); path[1] = sk_v2(1000, 0); path[2] = sk_v2(1000, 800);
    path[3] = sk_v2(1600, 800); path[4] = sk_v2(1700, 30);
    for (j = 0; j < 2; j++) {
        sk_ws_params_default(&prm, &VP, 20.0);
        prm.N = Nv[j];
        assert_int_equal(sk_warmstart_build(path, 5, &ix, &prm, &a, &ws), SKERRY_OK);
        if (j == 0) {
            T = ws.t_max_s; h = T / n; fine = 0.0;
            for (k = 0; k <= n; k++) {
                double x[6], u[2], w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0), F, r;
                sk_warmstart_sample(&ws, k * h, x, u);
                r = x[5];
                /* F written out independently of sk_warmstart_F */
                F = 1.0 * (fabs(u[0] * x[3]) + fabs(u[1] * r)) +
                    5000.0 * (1.0 - exp(-r * r / (2.0 * pow(1.5 * PI / 180.0, 2))));
                fine += w * F;
            }
            fine *= h / 3.0;
            fprintf(stderr, "cost: Heun N=%d %.6e, fine %.6e (rel %.2e)\n", ws.N, ws.cost, fine,
                    (ws.cost - fine) / fine);
            assert_true(fabs(ws.cost - fine) < 2e-3 * fine);
        } else {
            fprintf(stderr, "cost: Heun N=%d (default grid) %.6e (rel %.2e)\n", ws.N, ws.cost,
                    (ws.cost - fine) / fine);
            assert_true(fabs(ws.cost - fine) < 0.05 * fine);
        }
        /* J is the running sum of the trapezoids */
        for (k = 0; k < ws.N; k++) {
            double Fa = sk_warmstart_F(&ws, ws.x + 6 * k, ws.XN + 2 * k);
            double Fb = sk_warmstart_F(&ws, ws.x + 6 * (k + 1), ws.XN + 2 * (k + 1));
            assert_true(fabs(ws.J[k + 1] - ws.J[k] - 0.5 * (ws.t[k + 1] - ws.t[k]) * (Fa + Fb)) <
                        1e-9 * (1.0 + ws.J[k + 1]));
        }
    }
    sk_oracle_map_free(&m);
}

/* Densely sampled warm-start curve against every edge, brute force. */
static double curve_clearance(const sk_map *m, const sk_warmstart *ws, int *wet, double *ptmin)
{
    double best = 1e300, s, ds = 0.5;
    int k, nk = (int)ceil(ws->L_m / ds);
    sk_vec2 prev, p;
    *wet = 1;
    *ptmin = 1e300;
    sk_warmstart_at_s(ws, 0.0, &prev, NULL, NULL);
    for (k = 1; k <= nk; k++) {
        sk_vec2 seg[2];
        double d;
        s = ws->L_m * k / nk;
        sk_warmstart_at_s(ws, s, &p, NULL, NULL);
        seg[0] = prev; seg[1] = p;
        d = sk_oracle_point_clearance(m, p);
        if (d < *ptmin) *ptmin = d;
        /* the chord is within ds of its end point: only near land is it needed */
        if (d < best + ds) d = sk_oracle_polyline_clearance(m, seg, 2);
        /* (the curve bulges from a 0.5 m chord by ds^2 / (8 R): callers allow 0.05 m) */
        if (d < best) best = d;
        if (k % 50 == 0 && !sk_oracle_in_water(m, p)) *wet = 0;
        prev = p;
    }
    return best;
}

static void warm_start_keeps_clearance_on_random_maps(void **st)
{
    int seed, q, tested = 0, shrunk = 0;
    (void)st;
    for (seed = 1; seed <= 6; seed++) {
        sk_map m;
        sk_arena a;
        sk_edge_index ix;
        unsigned rs = (unsigned)seed * 104729u;
        double c = 20.0;
        assert_int_equal(sk_oracle_synth_map(&m, (unsigned)seed + 100u, 2000.0, 16, 1.5 * c + 5.0), 0);
        setup_index(&a, &ix, &m);
        for (q = 0; q < 3; q++) {
            sk_vec2 s, g, *gp = NULL;
            int ng, tries = 0, wet, k;
            sk_refine_params rp;
            sk_refine_result r;
            sk_ws_params prm;
            sk_warmstart ws;
            double cl, mind = 1e300, ptmin;
            do {
                s = sk_v2(2000.0 * sk_oracle_rand(&rs), 2000.0 * sk_oracle_rand(&rs));
                g = sk_v2(2000.0 * sk_oracle_rand(&rs), 2000.0 * sk_oracle_rand(&rs));
                tries++;
            } while (tries < 100 && (!sk_oracle_in_water(&m, s) || !sk_oracle_in_water(&m, g) ||
                                     sk_oracle_point_clearance(&m, s) < c + 5.0 ||
                                     sk_oracle_point_clearance(&m, g) < c + 5.0 ||
                                     sk_v2_dist(s, g) < 1000.0));
            ng = sk_oracle_grid_path(&m, s, g, c, 25.0, &gp);
            if (ng == 0) continue;
            sk_refine_params_default(&rp, c);
            assert_int_equal(sk_refine(gp, ng, &ix, &rp, &a, &r), SKERRY_OK);
            sk_ws_params_default(&prm, &VP, c);
            assert_int_equal(sk_warmstart_build(r.pt, r.n, &ix, &prm, &a, &ws), SKERRY_OK);
            cl = curve_clearance(&m, &ws, &wet, &ptmin);
            assert_true(ptmin >= c * (1.0 - 1e-9));
            assert_true(wet);
            /* the sampled chords of a curve with radius >= 1 m lie within 0.03 m */
            if (cl < c - 0.05) fprintf(stderr, "seed %d q %d: clearance %.4f\n", seed, q, cl);
            assert_true(cl >= c - 0.05);
            for (k = 0; k <= ws.N; k++) {
                double d = sk_oracle_point_clearance(&m, sk_v2(ws.x[6 * k], ws.x[6 * k + 1]));
                if (d < mind) mind = d;
            }
            assert_true(mind >= c * (1.0 - 1e-9));
            /* ends exactly at start and goal */
            assert_true(fabs(ws.x[0] - s.x) < 1e-9 && fabs(ws.x[1] - s.y) < 1e-9);
            assert_true(fabs(ws.x[6 * ws.N] - g.x) < 1e-6 && fabs(ws.x[6 * ws.N + 1] - g.y) < 1e-6);
            shrunk += ws.n_shrunk + ws.n_sharp;
            tested++;
            free(gp);
        }
        sk_oracle_map_free(&m);
    }
    fprintf(stderr, "warm start clearance: %d routes, %d arcs shrunk or left sharp\n", tested, shrunk);
    assert_true(tested >= 12);
    assert_true(shrunk > 0);   /* the refined paths hug the clearance: shrinking happened */
}

/* Exact arc check: an arc whose chord sagitta matters. Refined path around a square
   island touches the clearance circle; the arcs must stay >= c everywhere. */
static void arcs_shrink_at_tight_corners(void **st)
{
    sk_vec2 path[5];
    int wet;
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_refine_params rp;
    sk_refine_result r;
    sk_ws_params prm;
    sk_warmstart ws;
    double cl, ptmin;
    (void)st;
    assert_int_equal(sk_oracle_square_island(&m, 1000.0, 100.0), 0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(-300, 0); path[1] = sk_v2(-300, 400); path[2] = sk_v2(0, 500);
    path[3] = sk_v2(300, 400); path[4] = sk_v2(300, 0);
    sk_refine_params_default(&rp, 20.0);
    assert_int_equal(sk_refine(path, 5, &ix, &rp, &a, &r), SKERRY_OK);
    sk_ws_params_default(&prm, &VP, 20.0);
    prm.radius_max_m = 60.0;   /* a large radius: would cut into the clearance */
    assert_int_equal(sk_warmstart_build(r.pt, r.n, &ix, &prm, &a, &ws), SKERRY_OK);
    cl = curve_clearance(&m, &ws, &wet, &ptmin);
    assert_true(ptmin >= 20.0 * (1.0 - 1e-9));
    assert_true(wet);
    assert_true(cl >= 20.0 - 0.05);
    assert_true(ws.n_shrunk + ws.n_sharp > 0);
    sk_oracle_map_free(&m);
}

static void bad_arguments_and_out_of_memory(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[3];
    int k, ok = 0;
    (void)st;
    open_water(&m, 5000.0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(0, 0); path[1] = sk_v2(1000, 0); path[2] = sk_v2(1000, 800);
    sk_ws_params_default(&prm, &VP, 20.0);
    assert_int_equal(sk_warmstart_build(path, 1, &ix, &prm, &a, &ws), SKERRY_E_ARG);
    assert_int_equal(sk_warmstart_build(NULL, 3, &ix, &prm, &a, &ws), SKERRY_E_ARG);
    path[1] = path[0];
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_E_ARG); /* L = 0 */
    path[1] = sk_v2(1000, 0);
    prm.sigma_r_rad = 0.0;
    assert_int_equal(sk_warmstart_build(path, 3, &ix, &prm, &a, &ws), SKERRY_E_ARG);
    sk_ws_params_default(&prm, &VP, 20.0);
    prm.t_max_s = NAN;
    assert_int_equal(sk_warmstart_build(path, 3, &ix, &prm, &a, &ws), SKERRY_E_ARG);
    sk_ws_params_default(&prm, &VP, 20.0);
    prm.vessel = NULL;
    assert_int_equal(sk_warmstart_build(path, 3, &ix, &prm, &a, &ws), SKERRY_E_ARG);
    sk_ws_params_default(&prm, &VP, 20.0);
    prm.ramps = 2;
    assert_int_equal(sk_warmstart_build(path, 3, &ix, &prm, &a, &ws), SKERRY_E_ARG);
    sk_ws_params_default(&prm, &VP, 20.0);
    for (k = 1; k < 40 && !ok; k++) {
        size_t mark = sk_arena_mark(&a);
        skerry_status s;
        a.fail_at = a.allocs + k;
        s = sk_warmstart_build(path, 3, &ix, &prm, &a, &ws);
        if (s == SKERRY_OK) ok = 1;
        else assert_int_equal(s, SKERRY_E_NOMEM);
        a.fail_at = 0;
        sk_arena_reset(&a, mark);
    }
    assert_true(ok);
    sk_oracle_map_free(&m);
}

/* The real map: the headline scenario from the Voronoi A* path through refinement to
   the warm start; the whole curve keeps the clearance by brute force and stays wet. */
static void stavanger_paper_warm_start_keeps_clearance(void **st)
{
    sup_map sm;
    skerry_error err;
    scen_t sc;
    char msg[256];
    sk_roadmap rm;
    sk_roadmap_params rp;
    sk_refine_params rfp;
    sk_refine_result r;
    sk_ws_params prm;
    sk_warmstart ws;
    int *idx = NULL, np = 0, j, wet, k;
    double len, c, cl, ptmin, mind = 1e300;
    sk_vec2 *path;
    (void)st;
    assert_int_equal(sup_map_load(&sm, "../maps/stavanger_north_osm_clean.geojson", &err), 0);
    assert_int_equal(scen_find("../maps/scenarios.json", "stavanger_north", "paper", &sc, msg,
                               sizeof msg), 0);
    c = sc.clearance_m;
    memset(&rp, 0, sizeof rp);
    rp.dd_m = 100.0; rp.clearance_m = c;
    rp.start = sk_v2(sc.start_north_m, sc.start_east_m);
    rp.goal = sk_v2(sc.goal_north_m, sc.goal_east_m);
    rp.max_nodes = 200000; rp.max_generators = 200000;
    assert_int_equal(sk_roadmap_voronoi(&rm, &sm.ix, &rp, &sm.arena), SKERRY_OK);
    assert_int_equal(sk_astar(&rm, rm.start_node, rm.goal_node, &sm.arena, &idx, &np, &len),
                     SKERRY_OK);
    path = SK_NEW(&sm.arena, sk_vec2, np);
    assert_non_null(path);
    for (j = 0; j < np; j++) path[j] = rm.node[idx[j]];
    sk_refine_params_default(&rfp, c);
    assert_int_equal(sk_refine(path, np, &sm.ix, &rfp, &sm.arena, &r), SKERRY_OK);
    sk_ws_params_default(&prm, &VP, c);
    prm.psi0_set = 1; prm.psi0_rad = sc.start_heading_deg * PI / 180.0;
    assert_int_equal(sk_warmstart_build(r.pt, r.n, &sm.ix, &prm, &sm.arena, &ws), SKERRY_OK);
    cl = curve_clearance(&sm.map, &ws, &wet, &ptmin);
    fprintf(stderr, "stavanger paper: L %.1f m, t_max %.1f s, N %d, %d arcs (%d shrunk, %d sharp), "
            "clearance %.4f m (chords %.4f), cost %.4e\n", ws.L_m, ws.t_max_s, ws.N, ws.n_arcs,
            ws.n_shrunk, ws.n_sharp, ptmin, cl, ws.cost);
    assert_true(wet);
    assert_true(ptmin >= c * (1.0 - 1e-9));
    assert_true(cl >= c - 0.05);
    for (k = 0; k <= ws.N; k++) {
        double d = sk_oracle_point_clearance(&sm.map, sk_v2(ws.x[6 * k], ws.x[6 * k + 1]));
        if (d < mind) mind = d;
        assert_true(sk_oracle_in_water(&sm.map, sk_v2(ws.x[6 * k], ws.x[6 * k + 1])));
    }
    assert_true(mind >= c * (1.0 - 1e-9));
    assert_int_equal(ws.steady_failures, 0);
    assert_int_equal(ws.input_violations, 0);
    /* the heading starts on the branch of the start heading */
    assert_true(fabs(ws.x[2] - prm.psi0_rad) <= PI);
    /* the seed's scale: a warm-start cost of the order of 1e7 J for ~7 km at 5 m/s */
    assert_true(ws.cost > 1e6 && ws.cost < 1e8);
    sup_map_free(&sm);
}

/* ---- bounds of the warm start on the real maps ------------------------------------
   Every scenario of the three clean maps, through the planner's own steps 1-2 (Voronoi
   dd = 100 m, clearance = scenario clearance + half the hull diagonal, start heading,
   about 5 s per interval): the warm start sampled every 0.25 s (and at every node)
   keeps every state and input bound of the vessel, the speed integrates to the
   distance along the path, and the profile fits t_max without exceeding them. Before
   the speed profile, tight arcs (radius shrunk for clearance) drove at the cruise
   speed: |r| up to 4 r_max, X 1.26 X_max, N 1.9 N_max, |v| 3.2 m/s on 23 of the 61. */
typedef struct bound_stats {
    int routes, slowed, shrunk, sharp, samples;
    long memo_hits;
    long prof_fast, prof_bisect;    /* profiles evaluated by the U searches */
    double worst_dU;                /* |U - U_bisect| / U */
    double worst_r, worst_X, worst_N, worst_v, worst_u;  /* |value| / bound */
} bound_stats;

/* the layout counts of two warm starts of the same path agree */
static void same_layout_counts(const sk_warmstart *x, const sk_warmstart *y)
{
    assert_int_equal(x->n_arcs, y->n_arcs);
    assert_int_equal(x->n_shrunk, y->n_shrunk);
    assert_int_equal(x->n_sharp, y->n_sharp);
    assert_int_equal(x->n_slowed, y->n_slowed);
    assert_int_equal(x->limits_met, y->limits_met);
}

/* The memo of piece limits and steady states changes nothing: ws (built with prm)
   against a build in reference mode, field by field and bit for bit. Returns the
   memo hits of ws. */
static long same_as_reference(const sk_vec2 *path, int n, sk_edge_index *ix,
                              const sk_ws_params *prm, sk_arena *a, const sk_warmstart *ws)
{
    sk_ws_params rp = *prm;
    sk_warmstart ref;
    size_t mark = sk_arena_mark(a), N1;
    int k;
    assert_int_equal(prm->reference, 0);
    rp.reference = 1;
    assert_int_equal(sk_warmstart_build(path, n, ix, &rp, a, &ref), SKERRY_OK);
    assert_int_equal(ref.memo_hits, 0);
    assert_int_equal(ws->npieces, ref.npieces);
    assert_memory_equal(ws->piece, ref.piece, sizeof(sk_ws_piece) * (size_t)ref.npieces);
    assert_int_equal(ws->nseg, ref.nseg);
    for (k = 0; k < ref.nseg; k++) {   /* field by field: the struct has padding */
        const sk_ws_seg *p = &ws->seg[k], *q = &ref.seg[k];
        assert_memory_equal(&p->t0_s, &q->t0_s, sizeof(double));
        assert_memory_equal(&p->dur_s, &q->dur_s, sizeof(double));
        assert_memory_equal(&p->s0_m, &q->s0_m, sizeof(double));
        assert_memory_equal(&p->u0_mps, &q->u0_mps, sizeof(double));
        assert_memory_equal(&p->a_mps2, &q->a_mps2, sizeof(double));
        assert_int_equal(p->piece, q->piece);
    }
    assert_int_equal(ws->N, ref.N);
    N1 = (size_t)ref.N + 1;
    assert_memory_equal(ws->t, ref.t, sizeof(double) * N1);
    assert_memory_equal(ws->x, ref.x, 6 * sizeof(double) * N1);
    assert_memory_equal(ws->XN, ref.XN, 2 * sizeof(double) * N1);
    assert_memory_equal(ws->J, ref.J, sizeof(double) * N1);
    assert_memory_equal(&ws->U_mps, &ref.U_mps, sizeof(double));
    assert_memory_equal(&ws->tscale, &ref.tscale, sizeof(double));
    assert_memory_equal(&ws->u_line_mps, &ref.u_line_mps, sizeof(double));
    assert_memory_equal(&ws->radius_max_m, &ref.radius_max_m, sizeof(double));
    same_layout_counts(ws, &ref);
    assert_int_equal(ws->input_violations, ref.input_violations);
    assert_int_equal(ws->steady_failures, ref.steady_failures);
    sk_arena_reset(a, mark);
    return ws->memo_hits;
}

/* The cruise speed search (false position) against plain bisection (u_bisect = 1):
   both end in a bracket of relative width 1e-13 around the speed whose profile takes
   t_max, so U agrees to a few 1e-13 (the second layout round's radius cap follows U,
   so the geometry may differ in the last bits too), the time scale that absorbs the
   mismatch is 1 to 1e-12 in both, the cost agrees to 1e-9 and the counts of pieces,
   arcs, sharp corners and slowed pieces are the same. */
static void same_as_bisection(const sk_vec2 *path, int n, sk_edge_index *ix,
                              const sk_ws_params *prm, sk_arena *a, const sk_warmstart *ws,
                              bound_stats *bs)
{
    sk_ws_params bp = *prm;
    sk_warmstart b;
    size_t mark = sk_arena_mark(a);
    double dU;
    assert_int_equal(prm->u_bisect, 0);
    bp.u_bisect = 1;
    assert_int_equal(sk_warmstart_build(path, n, ix, &bp, a, &b), SKERRY_OK);
    dU = fabs(ws->U_mps - b.U_mps) / b.U_mps;
    assert_true(dU <= 1e-12);
    if (dU > bs->worst_dU) bs->worst_dU = dU;
    assert_true(fabs(ws->tscale - 1.0) <= 1e-12 && fabs(b.tscale - 1.0) <= 1e-12);
    assert_true(fabs(ws->cost - b.cost) <= 1e-9 * fabs(b.cost));
    assert_int_equal(ws->npieces, b.npieces);
    same_layout_counts(ws, &b);
    assert_int_equal(ws->N, b.N);
    assert_true(ws->u_profiles > 0 && b.u_profiles > 0);
    bs->prof_fast += ws->u_profiles;
    bs->prof_bisect += b.u_profiles;
    sk_arena_reset(a, mark);
}

static void check_sample_bounds(const double x[6], const double XN[2], bound_stats *bs)
{
    double fr = fabs(x[5]) / VP.r_max_radps, fv = fabs(x[4]) / VP.v_max_mps;
    double fu = x[3] / VP.u_max_mps;
    double fX = XN[0] >= 0.0 ? XN[0] / VP.X_max_N : XN[0] / VP.X_min_N;
    double fN = XN[1] >= 0.0 ? XN[1] / VP.N_max_Nm : XN[1] / VP.N_min_Nm;
    assert_true(x[3] >= VP.u_min_mps - 1e-12);
    if (fr > bs->worst_r) bs->worst_r = fr;
    if (fv > bs->worst_v) bs->worst_v = fv;
    if (fu > bs->worst_u) bs->worst_u = fu;
    if (fX > bs->worst_X) bs->worst_X = fX;
    if (fN > bs->worst_N) bs->worst_N = fN;
    bs->samples++;
}

static void warm_start_route(sup_map *sm, const scen_t *sc, bound_stats *bs)
{
    sk_roadmap rm;
    sk_roadmap_params rp;
    sk_refine_params rfp;
    sk_refine_result r;
    sk_ws_params prm;
    sk_warmstart ws;
    int *idx = NULL, np = 0, j, k, nk;
    double len, c, dist = 0.0, uprev, h;
    sk_vec2 *path, pprev;
    size_t mark = sk_arena_mark(&sm->arena);
    c = sc->clearance_m + 0.5 * hypot(VP.length_m, VP.beam_m);
    memset(&rp, 0, sizeof rp);
    rp.dd_m = 100.0; rp.clearance_m = c;
    rp.start = sk_v2(sc->start_north_m, sc->start_east_m);
    rp.goal = sk_v2(sc->goal_north_m, sc->goal_east_m);
    rp.max_nodes = 200000; rp.max_generators = 200000;
    assert_int_equal(sk_roadmap_voronoi(&rm, &sm->ix, &rp, &sm->arena), SKERRY_OK);
    assert_int_equal(sk_astar(&rm, rm.start_node, rm.goal_node, &sm->arena, &idx, &np, &len),
                     SKERRY_OK);
    path = SK_NEW(&sm->arena, sk_vec2, np);
    assert_non_null(path);
    for (j = 0; j < np; j++) path[j] = rm.node[idx[j]];
    sk_refine_params_default(&rfp, c);
    assert_int_equal(sk_refine(path, np, &sm->ix, &rfp, &sm->arena, &r), SKERRY_OK);
    sk_ws_params_default(&prm, &VP, c);
    /* the scenario's own start heading, from rest: a turn on the spot first */
    prm.psi0_set = 2; prm.psi0_rad = sc->start_heading_deg * PI / 180.0;
    assert_int_equal(sk_warmstart_build(r.pt, r.n, &sm->ix, &prm, &sm->arena, &ws), SKERRY_OK);
    assert_true(ws.x[2] == prm.psi0_rad);
    assert_int_equal(ws.limits_met, 1);
    assert_int_equal(ws.steady_failures, 0);
    assert_int_equal(ws.input_violations, 0);
    bs->memo_hits += same_as_reference(r.pt, r.n, &sm->ix, &prm, &sm->arena, &ws);
    same_as_bisection(r.pt, r.n, &sm->ix, &prm, &sm->arena, &ws, bs);
    for (k = 0; k <= ws.N; k++) check_sample_bounds(ws.x + 6 * k, ws.XN + 2 * k, bs);
    /* dense samples; the distance integrated from u (trapezoid) against the path
       length between the sample positions (chords: <= the arc length, and within
       a small fraction of it at 0.25 s steps) */
    nk = (int)ceil(ws.t_max_s / 0.25);
    h = ws.t_max_s / nk;
    {
        double x[6], XN[2];
        assert_int_equal(sk_warmstart_sample(&ws, 0.0, x, XN), 0);
        uprev = x[3]; pprev = sk_v2(x[0], x[1]);
        assert_true(fabs(x[3] - prm.u0_mps) < 1e-9);
    }
    {
        double chord = 0.0;
        for (k = 1; k <= nk; k++) {
            double x[6], XN[2];
            assert_int_equal(sk_warmstart_sample(&ws, k * h, x, XN), 0);
            check_sample_bounds(x, XN, bs);
            dist += 0.5 * h * (uprev + x[3]);
            chord += sk_v2_dist(pprev, sk_v2(x[0], x[1]));
            uprev = x[3]; pprev = sk_v2(x[0], x[1]);
        }
        assert_true(fabs(dist - ws.L_m) < 1e-3 * ws.L_m);
        assert_true(chord <= ws.L_m * (1.0 + 1e-9) && chord > ws.L_m * (1.0 - 1e-3));
        assert_true(uprev < 1e-9);   /* at rest at the end */
        assert_true(sk_v2_dist(pprev, rp.goal) < 1e-6);
    }
    bs->routes++;
    bs->slowed += ws.n_slowed;
    bs->shrunk += ws.n_shrunk;
    bs->sharp += ws.n_sharp;
    sk_arena_reset(&sm->arena, mark);
}

static void warm_start_keeps_every_bound_on_the_real_maps(void **st)
{
    static const char *maps[3] = {"stavanger_north", "stockholm_vaxholm", "froya_skerries"};
    bound_stats bs;
    int mi, i;
    (void)st;
    memset(&bs, 0, sizeof bs);
    for (mi = 0; mi < 3; mi++) {
        char file[128], msg[256], (*names)[64];
        sup_map sm;
        skerry_error err;
        int count = 0;
        snprintf(file, sizeof file, "../maps/%s_osm_clean.geojson", maps[mi]);
        assert_int_equal(sup_map_load(&sm, file, &err), 0);
        names = malloc(64 * sizeof *names);
        assert_non_null(names);
        assert_int_equal(scen_list("../maps/scenarios.json", file, names, 64, &count, msg,
                                   sizeof msg), 0);
        assert_true(count >= 20);
        for (i = 0; i < count && i < 64; i++) {
            scen_t sc;
            assert_int_equal(scen_find("../maps/scenarios.json", file, names[i], &sc, msg,
                                       sizeof msg), 0);
            warm_start_route(&sm, &sc, &bs);
        }
        free(names);
        sup_map_free(&sm);
    }
    fprintf(stderr, "real maps: %d routes, %d samples, %d arcs shrunk, %d sharp, %d slowed; "
            "worst |r|/r_max %.4f |v|/v_max %.4f u/u_max %.4f X %.4f N %.4f of the limits; "
            "identical to the reference mode (%ld memo hits); U search %ld profiles "
            "(bisection %ld), U within %.1e of the bisection's\n",
            bs.routes, bs.samples, bs.shrunk, bs.sharp, bs.slowed, bs.worst_r, bs.worst_v,
            bs.worst_u, bs.worst_X, bs.worst_N, bs.memo_hits, bs.prof_fast, bs.prof_bisect,
            bs.worst_dU);
    assert_true(bs.prof_fast * 3 < bs.prof_bisect);
    assert_true(bs.routes >= 61);
    assert_true(bs.memo_hits > 0);
    assert_true(bs.slowed > 0);    /* the case this is about occurred */
    assert_true(bs.worst_r <= 1.0 && bs.worst_v <= 1.0 && bs.worst_u <= 1.0 &&
                bs.worst_X <= 1.0 && bs.worst_N <= 1.0);
}

/* Square island [-100, 100]^2, clearance c. tight_corner: a right-angle turn around
   its corner C = (100, 100) with both legs at c (+1e-6) from its sides: every arc
   tangent to the legs with R <= c keeps c (its points nearest C are the legs'), a
   larger one cuts into the disc of radius c around C, so the largest clear radius is
   c (closed form), well below U / r_max for c = 10 m. blocked_corner: the vertex P at
   c + 1e-9 from C on the diagonal, the path bending around C by 2 alpha: every arc
   cuts towards C by R (1/cos(alpha) - 1), more than 1e-9 m down to 2^-24 of the
   radius cap, so no arc clears and the corner is left sharp (the legs pass within
   c cos(alpha) of C: such a corner never comes out of sk_refine, it is the fallback). */
static void square_island(sk_map *m, sk_arena *a, sk_edge_index *ix)
{
    assert_int_equal(sk_oracle_square_island(m, 3000.0, 100.0), 0);
    setup_index(a, ix, m);
}

/* Samples every dt: all bounds, distance = integral of u, the end at rest. */
static void profile_within_bounds(const sk_warmstart *ws, double dt, bound_stats *bs)
{
    int k, nk = (int)ceil(ws->t_max_s / dt);
    double h = ws->t_max_s / nk, dist = 0.0, up = 0.0;
    for (k = 0; k <= nk; k++) {
        double x[6], XN[2];
        assert_int_equal(sk_warmstart_sample(ws, k * h, x, XN), 0);
        check_sample_bounds(x, XN, bs);
        if (k > 0) dist += 0.5 * h * (up + x[3]);
        up = x[3];
    }
    assert_true(fabs(dist - ws->L_m) < 1e-3 * ws->L_m);
    assert_true(up < 1e-9);
    assert_true(bs->worst_r <= SK_WS_BOUND_FRAC * (1.0 + 1e-9) && bs->worst_v <= 1.0 &&
                bs->worst_u <= 1.0 && bs->worst_X <= 1.0 && bs->worst_N <= 1.0);
}

static void tight_arc_is_driven_slower_within_the_bounds(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws, ws0;
    sk_vec2 path[3];
    double c = 10.0, e = 1e-6, R = 0.0, Rc, umax_arc = 0.0, umax = 0.0;
    bound_stats bs;
    int i, k;
    (void)st;
    square_island(&m, &a, &ix);
    path[0] = sk_v2(-1500, 100 + c + e); path[1] = sk_v2(100 + c + e, 100 + c + e);
    path[2] = sk_v2(100 + c + e, -1500);
    assert_true(sk_oracle_polyline_clearance(&m, path, 3) >= c);
    sk_ws_params_default(&prm, &VP, c);
    assert_int_equal(sk_warmstart_build(path, 3, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.n_arcs, 1);
    assert_int_equal(ws.n_shrunk, 1);
    assert_int_equal(ws.n_slowed, 1);
    assert_int_equal(ws.limits_met, 1);
    assert_int_equal(ws.input_violations, 0);
    for (i = 0; i < ws.npieces; i++)
        if (ws.piece[i].kappa != 0.0) R = 1.0 / fabs(ws.piece[i].kappa);
    /* the largest clear radius: the arc itself clears for R <= c; the chord check
       keeps c + sag (sag <= chord_sag_m = 0.02 m) and the arc's ends on the legs are at
       sqrt((c - R)^2 + c^2) from C, so it passes for R <= c - sqrt((c + sag)^2 - c^2);
       bisected to within R / 64 */
    Rc = c - sqrt((c + 0.02) * (c + 0.02) - c * c);
    fprintf(stderr, "tight arc: R %.4f m (closed form %.4f m with the chord margin, %.4f m "
            "without; cap %.2f m)\n", R, Rc, c, ws.radius_max_m);
    assert_true(R <= c && R >= Rc - R / 64.0);
    assert_true(R < 0.6 * ws.radius_max_m);
    /* on the arc u <= 0.99 r_max R; elsewhere the cruise makes up for it */
    for (k = 0; k <= 4000; k++) {
        double t = ws.t_max_s * k / 4000.0, u, s, kap;
        s = sk_warmstart_s_of_t(&ws, t, &u, NULL);
        sk_warmstart_at_s(&ws, s, NULL, NULL, &kap);
        if (kap != 0.0 && u > umax_arc) umax_arc = u;
        if (u > umax) umax = u;
    }
    assert_true(umax_arc > 0.0);
    assert_true(umax_arc <= SK_WS_BOUND_FRAC * VP.r_max_radps * R * (1.0 + 1e-9));
    assert_true(umax > 1.5 * umax_arc);
    assert_true(ws.U_mps > ws.L_m / ws.t_max_s);
    memset(&bs, 0, sizeof bs);
    profile_within_bounds(&ws, 0.05, &bs);
    assert_true(bs.worst_r > 0.98);     /* the arc is turned at (nearly) r_max */
    /* the same corner at constant speed (ramps = 0, no profile) breaks the yaw-rate
       bound: the case the profile is for */
    prm.ramps = 0;
    assert_int_equal(sk_warmstart_build(path, 3, &ix, &prm, &a, &ws0), SKERRY_OK);
    assert_true(ws0.U_mps / R > VP.r_max_radps);
    sk_oracle_map_free(&m);
}

static void sharp_corner_turns_on_the_spot(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[3], C = sk_v2(100, 100), nrm = sk_v2(sqrt(0.5), sqrt(0.5));
    sk_vec2 t1 = sk_v2(sqrt(0.5), -sqrt(0.5)), e1, e2, P;
    double c = 20.0, al = 0.2, beta, rate = SK_WS_BOUND_FRAC * VP.r_max_radps;
    double t_stop = -1.0, t_go = -1.0, psi_in;
    bound_stats bs;
    int i, k, turn = -1, nk = 200000;
    (void)st;
    square_island(&m, &a, &ix);
    P = sk_v2_add(C, sk_v2_scale(nrm, c + 1e-9));
    e1 = sk_v2_sub(sk_v2_scale(t1, cos(al)), sk_v2_scale(nrm, sin(al)));
    e2 = sk_v2_sub(sk_v2_scale(t1, -cos(al)), sk_v2_scale(nrm, sin(al)));
    path[0] = sk_v2_add(P, sk_v2_scale(e1, 1500.0));
    path[1] = P;
    path[2] = sk_v2_add(P, sk_v2_scale(e2, 1500.0));
    beta = atan2(sk_v2_cross(sk_v2_scale(e1, -1.0), e2), sk_v2_dot(sk_v2_scale(e1, -1.0), e2));
    assert_true(fabs(fabs(beta) - 2.0 * al) < 1e-12);
    psi_in = atan2(-e1.y, -e1.x);
    sk_ws_params_default(&prm, &VP, c);
    prm.psi0_set = 1; prm.psi0_rad = psi_in;
    assert_int_equal(sk_warmstart_build(path, 3, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.n_sharp, 1);
    assert_int_equal(ws.n_arcs, 0);
    assert_int_equal(ws.limits_met, 1);
    assert_int_equal(ws.input_violations, 0);
    for (i = 0; i < ws.npieces; i++)
        if (ws.piece[i].turn_rad != 0.0) turn = i;
    assert_true(turn >= 0);
    assert_true(fabs(ws.piece[turn].turn_rad - beta) < 1e-9);
    /* at the corner: at rest, the heading turning at the rate, for |beta| / rate */
    for (k = 0; k <= nk; k++) {
        double t = ws.t_max_s * k / nk, x[6], XN[2];
        assert_int_equal(sk_warmstart_sample(&ws, t, x, XN), 0);
        if (sk_v2_dist(sk_v2(x[0], x[1]), P) < 1e-9 && x[3] == 0.0 && x[5] != 0.0) {
            if (t_stop < 0.0) t_stop = t;
            t_go = t;
            assert_true(fabs(fabs(x[5]) - rate) < 1e-9);
            assert_true((x[5] > 0.0) == (beta > 0.0));
            /* the moment that holds the turn (steady) */
            assert_true(fabs(XN[1]) < VP.N_max_Nm);
        }
    }
    assert_true(t_stop > 0.0);
    assert_true(fabs((t_go - t_stop) - fabs(beta) / rate) < 2.0 * ws.t_max_s / nk);
    {   /* heading before and after: the two leg directions */
        double x[6], XN[2];
        sk_warmstart_sample(&ws, t_stop - 1e-3, x, XN);
        assert_true(fabs(x[2] - psi_in) < 1e-6);
        sk_warmstart_sample(&ws, t_go + 2.0 * ws.t_max_s / nk, x, XN);
        assert_true(fabs(x[2] - (psi_in + beta)) < 1e-6);
    }
    memset(&bs, 0, sizeof bs);
    profile_within_bounds(&ws, 0.05, &bs);
    sk_oracle_map_free(&m);
}

/* Two sharp corners (the blocked-corner fallback at two corners of the square
   island: the legs pass within the clearance of its sides, so no arc clears): the
   turn rate comes from the memo at the second; the result is the reference mode's. */
static void memo_two_sharp_corners_as_reference(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[4];
    double c = 20.0, o = (c + 1e-9) * sqrt(0.5);
    long hits;
    (void)st;
    square_island(&m, &a, &ix);
    path[0] = sk_v2(-1500, 100 + o); path[1] = sk_v2(100 + o, 100 + o);
    path[2] = sk_v2(100 + o, -100 - o); path[3] = sk_v2(-1500, -100 - o);
    sk_ws_params_default(&prm, &VP, c);
    assert_int_equal(sk_warmstart_build(path, 4, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.n_sharp, 2);
    assert_int_equal(ws.n_arcs, 0);
    hits = same_as_reference(path, 4, &ix, &prm, &a, &ws);
    assert_true(hits >= 2);           /* the line limit (2nd round) and a turn rate */
    sk_oracle_map_free(&m);
}

/* A t_max too short for the limits: the profile is sped up, limits_met = 0, and the
   bounds it then breaks are counted, not clamped. */
static void too_short_t_max_is_reported(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[2];
    double x[6], XN[2];
    (void)st;
    open_water(&m, 5000.0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(0, 0); path[1] = sk_v2(3000, 0);
    sk_ws_params_default(&prm, &VP, 20.0);
    prm.t_max_s = 3000.0 / 12.0;    /* a mean of 12 m/s > u_max */
    prm.N = 100;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.limits_met, 0);
    assert_true(ws.input_violations > 0);
    assert_true(fabs(ws.tscale - 1.0) > 0.1);
    sk_warmstart_sample(&ws, ws.t_max_s, x, XN);
    assert_true(fabs(x[0] - 3000.0) < 1e-6 && fabs(x[3]) < 1e-9);
    /* the same route at 5 m/s mean fits */
    prm.t_max_s = 600.0;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.limits_met, 1);
    assert_int_equal(ws.input_violations, 0);
    assert_true(fabs(ws.tscale - 1.0) < 1e-9);
    sk_oracle_map_free(&m);
}


/* ---- the start and goal states (psi0_set = 2) --------------------------------------
   Node 0 is the requested start state bit for bit; the warm start flies from it
   without a jump: between samples 0.02 s apart the position moves at most u_max dt
   and the heading at most r_max dt (an instant turn at speed breaks both); every
   bound holds and t_max fits the limits; the manoeuvre is the one the state calls
   for (a turn on the spot from rest, an arc underway). */
static void fly_check(const sk_warmstart *ws, const sk_ws_params *prm, sk_vec2 start,
                      sk_vec2 goal)
{
    int k, nk = (int)ceil(ws->t_max_s / 0.02);
    double h = ws->t_max_s / nk, xp[6], x[6], XN[2];
    bound_stats bs;
    memset(&bs, 0, sizeof bs);
    assert_true(ws->x[0] == start.x && ws->x[1] == start.y);
    assert_true(ws->x[2] == prm->psi0_rad && ws->x[3] == prm->u0_mps);
    assert_true(ws->x[4] == prm->v0_mps && ws->x[5] == prm->r0_radps);
    assert_int_equal(ws->limits_met, 1);
    assert_int_equal(ws->input_violations, 0);
    assert_int_equal(ws->steady_failures, 0);
    assert_int_equal(sk_warmstart_sample(ws, 0.0, xp, XN), 0);
    assert_true(fabs(xp[0] - start.x) < 1e-9 && fabs(xp[1] - start.y) < 1e-9);
    assert_true(fabs(xp[2] - prm->psi0_rad) < 1e-12);
    assert_true(fabs(xp[3] - prm->u0_mps) < 1e-6 * (1.0 + prm->u0_mps));
    for (k = 1; k <= nk; k++) {
        assert_int_equal(sk_warmstart_sample(ws, k * h, x, XN), 0);
        check_sample_bounds(x, XN, &bs);
        assert_true(sk_v2_dist(sk_v2(x[0], x[1]), sk_v2(xp[0], xp[1])) <=
                    VP.u_max_mps * h * (1.0 + 1e-9) + 1e-9);
        assert_true(fabs(x[2] - xp[2]) <= VP.r_max_radps * h * (1.0 + 1e-9) + 1e-12);
        memcpy(xp, x, sizeof x);
    }
    assert_true(bs.worst_r <= 1.0 && bs.worst_v <= 1.0 && bs.worst_u <= 1.0 &&
                bs.worst_X <= 1.0 && bs.worst_N <= 1.0);
    assert_true(fabs(x[0] - goal.x) < 1e-6 && fabs(x[1] - goal.y) < 1e-6);
    assert_true(fabs(x[3] - prm->u_end_mps) < 1e-9);
}

static void start_state_is_node_zero_and_flown_onto_the_route(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[3];
    unsigned rs = 12345u;
    const double u0v[5] = { 0.0, 0.3, 2.0, 4.0, 6.0 };
    int trial, kinds[4] = { 0, 0, 0, 0 };
    (void)st;
    open_water(&m, 8000.0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(0, 0); path[1] = sk_v2(2000, 1000); path[2] = sk_v2(2500, -1500);
    for (trial = 0; trial < 60; trial++) {
        size_t mark = sk_arena_mark(&a);
        double u0 = u0v[trial % 5];
        sk_ws_params_default(&prm, &VP, 30.0);
        prm.psi0_set = 2;
        prm.psi0_rad = -20.0 + 40.0 * sk_oracle_rand(&rs);
        prm.u0_mps = u0;
        prm.v0_mps = u0 > 0.0 ? 0.4 * (sk_oracle_rand(&rs) - 0.5) : 0.0;
        prm.r0_radps = u0 > 0.0 ? 0.1 * (sk_oracle_rand(&rs) - 0.5) : 0.0;
        assert_int_equal(sk_warmstart_build(path, 3, &ix, &prm, &a, &ws), SKERRY_OK);
        fly_check(&ws, &prm, path[0], path[2]);
        kinds[ws.lead_kind]++;
        if (u0 >= SK_WS_SLOW_MPS) {
            assert_int_equal(ws.lead_kind, SK_WS_LEAD_ARC);
            assert_true(ws.lead_radius_m >= u0 / VP.r_max_radps);
            assert_true(ws.piece[0].kappa != 0.0 && ws.piece[0].psi0_rad == prm.psi0_rad);
        } else {
            assert_int_equal(ws.lead_kind, u0 > 0.0 ? SK_WS_LEAD_BRAKE : SK_WS_LEAD_TURN);
        }
        /* the heading of the route's first leg after the manoeuvre, up to 2 pi */
        {
            const sk_ws_piece *q = &ws.piece[ws.lead_pieces];
            sk_vec2 e = sk_v2_sub(path[1], q->p0);
            double want = atan2(e.y, e.x), dpsi = q->psi0_rad - want;
            dpsi -= 2.0 * PI * floor(dpsi / (2.0 * PI) + 0.5);
            assert_true(fabs(dpsi) < 1e-9);
            /* the manoeuvre turns by less than a full revolution */
            assert_true(fabs(q->psi0_rad - prm.psi0_rad) < 2.0 * PI);
        }
        sk_arena_reset(&a, mark);
    }
    assert_true(kinds[SK_WS_LEAD_ARC] > 0 && kinds[SK_WS_LEAD_TURN] > 0 &&
                kinds[SK_WS_LEAD_BRAKE] > 0);
    sk_oracle_map_free(&m);
}

/* Next to the square island (land |x|, |y| <= 100 m), 5 m outside the clearance band
   of c = 20 m, heading straight at it: at 5 m/s the vessel needs 15.2 m to stop and
   every arc (radius 19.5 m) advances more than 5 m, so SKERRY_E_START says so in
   numbers; at 2 m/s it brakes (2.4 m) and turns; heading away at 5 m/s it turns on an
   arc. Brute-force clearance of the manoeuvres. */
static void start_at_a_quay_brakes_turns_or_fails(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[2];
    double c = 20.0, cl, ptmin;
    int wet;
    (void)st;
    square_island(&m, &a, &ix);
    path[0] = sk_v2(-125.0, 0.0); path[1] = sk_v2(-125.0, -1500.0);
    sk_ws_params_default(&prm, &VP, c);
    prm.psi0_set = 2; prm.psi0_rad = 0.0; prm.u0_mps = 5.0;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_E_START);
    fprintf(stderr, "quay at 5 m/s: %s\n", ws.reason);
    assert_non_null(strstr(ws.reason, "5.0 m ahead (1.0 s)"));
    assert_non_null(strstr(ws.reason, "stopping needs 15.2 m"));
    assert_non_null(strstr(ws.reason, "no turn of radius 19.5 m"));
    prm.u0_mps = 2.0;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.lead_kind, SK_WS_LEAD_BRAKE);
    fly_check(&ws, &prm, path[0], path[1]);
    cl = curve_clearance(&m, &ws, &wet, &ptmin);
    assert_true(wet && ptmin >= c * (1.0 - 1e-9) && cl >= c - 0.05);
    prm.u0_mps = 5.0; prm.psi0_rad = PI + 4.0 * PI;   /* heading away (any branch) */
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.lead_kind, SK_WS_LEAD_ARC);
    fly_check(&ws, &prm, path[0], path[1]);
    cl = curve_clearance(&m, &ws, &wet, &ptmin);
    assert_true(wet && ptmin >= c * (1.0 - 1e-9) && cl >= c - 0.05);
    /* outside the vessel's limits */
    prm.u0_mps = VP.u_max_mps + 1.0;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_E_START);
    assert_non_null(strstr(ws.reason, "outside the vessel's limits"));
    sk_oracle_map_free(&m);
}

/* Goal headings are angles: 450, -270 and 90 deg give the same warm start up to the
   2 pi branch of psi, which is the one nearest the arrival heading (a quarter turn
   on the spot at the goal, not a turn and a quarter); with an arrival speed the
   route ends along the goal heading at that speed. */
static void goal_heading_is_an_angle_and_arrival_speed_is_met(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[2];
    const double gdeg[3] = { 450.0, -270.0, 90.0 };
    double cost0 = 0.0, end0 = 0.0, x[6], XN[2];
    int i;
    (void)st;
    open_water(&m, 5000.0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(0, 0); path[1] = sk_v2(3000, 0);
    for (i = 0; i < 3; i++) {
        sk_ws_params_default(&prm, &VP, 20.0);
        prm.psi0_set = 2; prm.psi0_rad = 0.0;
        prm.goal_psi_set = 1; prm.goal_psi_rad = gdeg[i] * PI / 180.0;
        assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
        fly_check(&ws, &prm, path[0], path[1]);
        assert_true(fabs(ws.psi_end_rad - 0.5 * PI) < 1e-12);
        assert_true(fabs(ws.x[6 * ws.N + 2] - 0.5 * PI) < 1e-9);
        assert_true(ws.piece[ws.npieces - 1].turn_rad != 0.0);
        if (i == 0) { cost0 = ws.cost; end0 = ws.t_max_s; }
        assert_true(ws.cost == cost0 && ws.t_max_s == end0);
    }
    /* arrival at 3 m/s heading east, i.e. after a bend onto a 50 m approach */
    prm.u_end_mps = 3.0;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
    fly_check(&ws, &prm, path[0], path[1]);
    assert_int_equal(sk_warmstart_sample(&ws, ws.t_max_s, x, XN), 0);
    assert_true(fabs(x[3] - 3.0) < 1e-9);
    {
        const sk_ws_piece *q = &ws.piece[ws.npieces - 1];
        double e = ws.psi_end_rad - 0.5 * PI;
        e -= 2.0 * PI * floor(e / (2.0 * PI) + 0.5);
        assert_true(fabs(e) < 1e-9);
        assert_true(q->kappa == 0.0 && q->turn_rad == 0.0 && q->len_m > 1.0);
    }
    sk_oracle_map_free(&m);
}

/* t_max from the nominal speed too short for the vessel (a 30 m route from rest
   facing away, a turn on the spot first): raised to a feasible one, the shortest
   reported; a t_max set that short is kept and reported as not met. */
static void short_route_gets_a_feasible_t_max(void **st)
{
    sk_map m;
    sk_arena a;
    sk_edge_index ix;
    sk_ws_params prm;
    sk_warmstart ws;
    sk_vec2 path[2];
    (void)st;
    open_water(&m, 5000.0);
    setup_index(&a, &ix, &m);
    path[0] = sk_v2(0, 0); path[1] = sk_v2(30, 0);
    sk_ws_params_default(&prm, &VP, 20.0);
    prm.psi0_set = 2; prm.psi0_rad = PI;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.t_max_raised, 1);
    assert_true(ws.t_min_s > 30.0 / 5.0);
    assert_true(fabs(ws.t_max_s - SK_WS_TMIN_MARGIN * ws.t_min_s) < 1e-9);
    fly_check(&ws, &prm, path[0], path[1]);
    prm.t_max_s = 6.0; prm.N = 2;
    assert_int_equal(sk_warmstart_build(path, 2, &ix, &prm, &a, &ws), SKERRY_OK);
    assert_int_equal(ws.t_max_raised, 0);
    assert_int_equal(ws.limits_met, 0);
    assert_true(ws.t_min_s > 6.0);
    sk_oracle_map_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(straight_constant_speed_closed_form),
        cmocka_unit_test(ramps_meet_boundary_conditions),
        cmocka_unit_test(arcs_are_tangent_and_continuous),
        cmocka_unit_test(steady_inputs_zero_the_dynamics),
        cmocka_unit_test(heun_cost_matches_fine_integration),
        cmocka_unit_test(warm_start_keeps_clearance_on_random_maps),
        cmocka_unit_test(arcs_shrink_at_tight_corners),
        cmocka_unit_test(bad_arguments_and_out_of_memory),
        cmocka_unit_test(stavanger_paper_warm_start_keeps_clearance),
        cmocka_unit_test(warm_start_keeps_every_bound_on_the_real_maps),
        cmocka_unit_test(tight_arc_is_driven_slower_within_the_bounds),
        cmocka_unit_test(sharp_corner_turns_on_the_spot),
        cmocka_unit_test(too_short_t_max_is_reported),
        cmocka_unit_test(memo_two_sharp_corners_as_reference),
        cmocka_unit_test(start_state_is_node_zero_and_flown_onto_the_route),
        cmocka_unit_test(start_at_a_quay_brakes_turns_or_fails),
        cmocka_unit_test(goal_heading_is_an_angle_and_arrival_speed_is_met),
        cmocka_unit_test(short_route_gets_a_feasible_t_max),
    };
    int rc;
    skerry_vessel_telemetron(&VP);
    pool = (unsigned char *)malloc(POOL);
    if (!pool) return 1;
    rc = cmocka_run_group_tests(tests, NULL, NULL);
    free(pool);
    return rc;
}
