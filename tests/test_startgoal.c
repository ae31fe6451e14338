/* SPDX-License-Identifier: BSD-3-Clause */
/* The start and goal states through the public API: the first trajectory sample is
   the REQUESTED start state for many random states (heading modulo 2 pi to 1e-9 rad,
   velocities to 1e-9), and an independent model simulated from that requested state
   with the returned inputs reaches the goal keeping the clearance; goal headings are
   angles (450, -270, 90 deg: one goal, ending there); an arrival speed is met; goal
   sway and yaw rate are rejected; a start that cannot keep the clearance is
   SKERRY_E_START with the reason in numbers; a t_max too short for the vessel is
   raised (derived) or rejected naming the shortest feasible one (set). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include <math.h>
#include <cmocka.h>
#include "skerry.h"
#include "skerry_port.h"
#include "planner_int.h"
#include "support/oracle.h"
#include "support/tplanner.h"
#include "trajcheck.h"

/* every returned trajectory: within the vessel's bounds, from the requested start */
static void traj_ok(const skerry_result *r, const skerry_pose *start)
{
    char why[200];
    if (trajcheck(r, start, NULL, why, sizeof why)) fail_msg("%s", why);
}

#define PI 3.14159265358979323846

static void tp_open(tplanner *t)
{
    skerry_limits lim;
    skerry_limits_default(&lim);
    lim.max_map_vertices = 64; lim.max_map_rings = 8; lim.max_generators = 4096;
    lim.max_nodes = 8192; lim.max_path = 512; lim.max_intervals = 512;
    tp_open_map(t, &lim, sk_test_island_map);
}

static double hull_r(void) { return 0.5 * sqrt(8.45 * 8.45 + 2.71 * 2.71); }

static double wrap(double a) { return a - 2.0 * PI * floor(a / (2.0 * PI) + 0.5); }


/* the first sample is the requested start; the independent simulation from the
   requested start with the returned inputs reaches the goal within clearance */
static void check_from_request(tplanner *t, const skerry_result *res, const skerry_pose *a,
                               const skerry_pose *g, double clearance, double goal_u)
{
    const skerry_sample *tr = res->trajectory;
    int n = res->n_trajectory, i, j;
    double x[6], worst = 1e300;
    assert_true(n > 2);
    traj_ok(res, a);
    assert_true(fabs(tr[0].north_m - a->north_m) <= 1e-9);
    assert_true(fabs(tr[0].east_m - a->east_m) <= 1e-9);
    assert_true(fabs(wrap(tr[0].psi_rad - a->psi_rad)) <= 1e-9);
    assert_true(fabs(tr[0].u_mps - a->u_mps) <= 1e-9);
    assert_true(fabs(tr[0].v_mps - a->v_mps) <= 1e-9);
    assert_true(fabs(tr[0].r_radps - a->r_radps) <= 1e-9);
    x[0] = a->north_m; x[1] = a->east_m; x[2] = a->psi_rad;
    x[3] = a->u_mps; x[4] = a->v_mps; x[5] = a->r_radps;
    for (i = 0; i + 1 < n; i++) {
        double h = tr[i + 1].t_s - tr[i].t_s, XN[2];
        sk_vec2 q = sk_v2(x[0], x[1]);
        double d = sk_oracle_point_clearance(&t->p->map, q) - hull_r();
        if (d < worst) worst = d;
        XN[0] = tr[i].X_N; XN[1] = tr[i].N_Nm;
        for (j = 0; j < 20; j++) sk_test_tele_rk4(x, XN, h / 20);
    }
    assert_true(hypot(x[0] - g->north_m, x[1] - g->east_m) < 2.0);
    assert_true(fabs(x[3] - goal_u) < 0.05 && fabs(x[4]) < 0.05);
    assert_true(worst >= clearance - 0.5);
}

/* 16 random states (at rest and at 1 to 4.5 m/s, random sway and yaw rate, headings
   over four turns) to random goals 700+ m away: every returned trajectory starts at
   the requested state; the verified ones fly from it to the goal in an independent
   model. From rest every plan is optimised and verified; underway some optimal
   solutions (braking to a stop before turning) dip below u = 0 between shooting
   nodes, where the NLP does not bound u, and fail the verification's bound check:
   the planner then returns the warm start (SKERRY_W_WARMSTART_ONLY, also from the
   requested state). Measured on these 16: 15 verified. */
static void random_start_states_are_the_first_sample(void **state)
{
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    unsigned rs = 2024u;
    int trial, ver = 0, turned = 0, arcs = 0;
    (void)state;
    tp_open(&t);
    skerry_settings_default(&s);
    s.budget_s = 0.0;   /* no wall-clock budget: the same answer on a loaded machine */
    for (trial = 0; trial < 16; trial++) {
        skerry_pose a, g;
        skerry_status st;
        const double uv[4] = { 0.0, 1.0, 3.0, 4.5 };
        memset(&a, 0, sizeof a);
        memset(&g, 0, sizeof g);
        do {
            a.north_m = 100.0 + 1800.0 * sk_oracle_rand(&rs);
            a.east_m = 100.0 + 1800.0 * sk_oracle_rand(&rs);
        } while (!skerry_point_is_free(t.p, (skerry_point){ a.north_m, a.east_m }, 80.0));
        do {
            g.north_m = 100.0 + 1800.0 * sk_oracle_rand(&rs);
            g.east_m = 100.0 + 1800.0 * sk_oracle_rand(&rs);
        } while (!skerry_point_is_free(t.p, (skerry_point){ g.north_m, g.east_m }, 40.0) ||
                 hypot(g.north_m - a.north_m, g.east_m - a.east_m) < 700.0);
        a.psi_rad = -4.0 * PI + 8.0 * PI * sk_oracle_rand(&rs);
        a.u_mps = uv[trial % 4];
        if (a.u_mps > 0.0) {
            a.v_mps = 0.3 * (sk_oracle_rand(&rs) - 0.5);
            a.r_radps = 0.08 * (sk_oracle_rand(&rs) - 0.5);
        }
        st = skerry_plan(t.p, &a, &g, &s, &res, &info);
        assert_true(st == SKERRY_OK || st == SKERRY_W_BUDGET || st == SKERRY_W_WARMSTART_ONLY);
        if (a.u_mps == 0.0) assert_int_equal(info.verified, 1);
        if (info.verified) {
            check_from_request(&t, &res, &a, &g, s.clearance_m, 0.0);
            ver++;
        } else {
            const skerry_sample *t0 = res.trajectory;
            assert_true(res.n_trajectory > 2);
            traj_ok(&res, &a);
            assert_true(t0->north_m == a.north_m && t0->east_m == a.east_m);
            assert_true(fabs(wrap(t0->psi_rad - a.psi_rad)) <= 1e-9);
            assert_true(t0->u_mps == a.u_mps && t0->v_mps == a.v_mps && t0->r_radps == a.r_radps);
        }
        if (info.start_manoeuvre == 1) turned++;
        if (info.start_manoeuvre == 2) arcs++;
    }
    fprintf(stderr, "random start states: %d of 16 verified (%d turns on the spot, %d arcs)\n",
            ver, turned, arcs);
    assert_true(ver >= 15 && turned > 0 && arcs > 0);
    tp_close(&t);
}

static void goal_heading_is_an_angle(void **state)
{
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a, g;
    const double gd[3] = { 450.0, -270.0, 90.0 };
    double e0 = 0.0;
    int i;
    (void)state;
    tp_open(&t);
    skerry_settings_default(&s);
    s.budget_s = 0.0;   /* no wall-clock budget: the same answer on a loaded machine */
    memset(&a, 0, sizeof a);
    memset(&g, 0, sizeof g);
    a.north_m = 200; a.east_m = 200; a.psi_rad = 0.0;
    g.north_m = 1700; g.east_m = 300;
    s.goal_heading_set = 1;
    for (i = 0; i < 3; i++) {
        g.psi_rad = gd[i] * PI / 180.0;
        assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
        assert_int_equal(info.verified, 1);
        assert_true(fabs(wrap(res.trajectory[res.n_trajectory - 1].psi_rad - 0.5 * PI)) < 1e-6);
        /* no extra revolution: the heading never strays a full turn from the route */
        {
            int k;
            for (k = 0; k < res.n_trajectory; k++)
                assert_true(fabs(res.trajectory[k].psi_rad) < 1.5 * PI);
        }
        if (i == 0) e0 = info.energy_J;
        assert_true(fabs(info.energy_J - e0) <= 1e-9 * e0);
        check_from_request(&t, &res, &a, &g, s.clearance_m, 0.0);
    }
    tp_close(&t);
}

static void goal_velocities_are_honoured_or_rejected(void **state)
{
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a, g;
    const skerry_sample *e;
    (void)state;
    tp_open(&t);
    skerry_settings_default(&s);
    s.budget_s = 0.0;   /* no wall-clock budget: the same answer on a loaded machine */
    memset(&a, 0, sizeof a);
    memset(&g, 0, sizeof g);
    a.north_m = 200; a.east_m = 200;
    g.north_m = 1700; g.east_m = 300; g.psi_rad = 0.0; g.u_mps = 3.0;
    s.goal_heading_set = 1;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_int_equal(info.verified, 1);
    e = &res.trajectory[res.n_trajectory - 1];
    assert_true(fabs(e->u_mps - 3.0) < 1e-6 && fabs(e->v_mps) < 1e-6 && fabs(e->r_radps) < 1e-6);
    assert_true(fabs(wrap(e->psi_rad)) < 1e-6);
    check_from_request(&t, &res, &a, &g, s.clearance_m, 3.0);
    /* a sway or a yaw rate at the goal cannot be asked for: rejected, in words */
    g.v_mps = 0.5;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_GOAL);
    assert_non_null(strstr(info.detail, "sway"));
    assert_int_equal(res.n_trajectory, 0);
    g.v_mps = 0.0; g.r_radps = 0.01;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_GOAL);
    g.r_radps = 0.0; g.u_mps = 20.0;   /* above u_max */
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_GOAL);
    assert_non_null(strstr(info.detail, "u_max"));
    tp_close(&t);
}

/* 5 m outside the clearance band (20 m + half the hull diagonal) of the island's
   south side, heading straight at it at 5 m/s */
static void start_that_cannot_keep_clearance_is_e_start(void **state)
{
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a, g;
    (void)state;
    tp_open(&t);
    skerry_settings_default(&s);
    s.budget_s = 0.0;   /* no wall-clock budget: the same answer on a loaded machine */
    memset(&a, 0, sizeof a);
    memset(&g, 0, sizeof g);
    a.north_m = 800.0 - 20.0 - hull_r() - 5.0; a.east_m = 1000.0; a.psi_rad = 0.0;
    a.u_mps = 5.0;
    g.north_m = 200; g.east_m = 1000;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_START);
    assert_int_equal(res.n_trajectory, 0);
    assert_non_null(strstr(info.detail, "ahead"));
    assert_non_null(strstr(info.detail, "stopping needs"));
    /* at rest it turns on the spot and goes */
    a.u_mps = 0.0;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_int_equal(info.start_manoeuvre, 1);
    check_from_request(&t, &res, &a, &g, s.clearance_m, 0.0);
    /* outside the vessel's limits */
    a.u_mps = 12.0;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_START);
    assert_non_null(strstr(info.detail, "limits"));
    tp_close(&t);
}

static void too_short_t_max_is_raised_or_named(void **state)
{
    tplanner t;
    skerry_settings s;
    skerry_result res;
    skerry_info info;
    skerry_pose a, g;
    (void)state;
    tp_open(&t);
    skerry_settings_default(&s);
    s.budget_s = 0.0;   /* no wall-clock budget: the same answer on a loaded machine */
    memset(&a, 0, sizeof a);
    memset(&g, 0, sizeof g);
    a.north_m = 200; a.east_m = 200; a.psi_rad = PI;   /* facing away */
    g.north_m = 230; g.east_m = 200;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_OK);
    assert_int_equal(info.verified, 1);
    assert_int_equal(info.t_max_raised, 1);
    assert_true(info.t_max_s > 30.0 / 5.0 && info.t_max_s >= info.t_min_s);
    check_from_request(&t, &res, &a, &g, s.clearance_m, 0.0);
    s.t_max_s = 6.0;
    assert_int_equal(skerry_plan(t.p, &a, &g, &s, &res, &info), SKERRY_E_ARG);
    assert_non_null(strstr(info.detail, "shortest feasible t_max"));
    assert_true(info.t_min_s > 6.0);
    assert_int_equal(res.n_trajectory, 0);
    tp_close(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(random_start_states_are_the_first_sample),
        cmocka_unit_test(goal_heading_is_an_angle),
        cmocka_unit_test(goal_velocities_are_honoured_or_rejected),
        cmocka_unit_test(start_that_cannot_keep_clearance_is_e_start),
        cmocka_unit_test(too_short_t_max_is_raised_or_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
