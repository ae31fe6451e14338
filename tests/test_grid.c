/* SPDX-License-Identifier: BSD-3-Clause */
/* Grid roadmap: node set = brute-force set of free cell centres, edge set =
   brute-force set of clear 8-neighbour segments, path never enters land; errors,
   capacity, out-of-memory loop; the real Stavanger map. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "roadmap.h"
#include "roadmap_oracle.h"
#include "geojson.h"

static unsigned char pool[96 << 20];

static or_fixture F;

static void setup_desc(const skerry_map_desc *d) { or_fixture_setup(&F, pool, sizeof pool, d); }

static void setup_synth(void)
{
    skerry_map_desc d;
    or_synth_map(&d);
    setup_desc(&d);
}

static int has_edge(const sk_roadmap *rm, int u, int v)
{
    int k;
    for (k = rm->adj_start[u]; k < rm->adj_start[u + 1]; k++)
        if (rm->adj[k] == v) return 1;
    return 0;
}

/* node index of the cell centre c, or -1 (nodes are cell centres in row order) */
static int find_node(const sk_roadmap *rm, sk_vec2 c)
{
    int i;
    for (i = 0; i < rm->nn - 2; i++)
        if (fabs(rm->node[i].x - c.x) < 1e-9 && fabs(rm->node[i].y - c.y) < 1e-9) return i;
    return -1;
}

/* Brute force over every cell: the free centres are exactly the nodes; every pair of
   8-neighbours that are both free is an edge exactly when its segment keeps the
   clearance. Borderline cases (within 1e-6 m) are counted and must not occur with
   these parameters, so the comparison is exact. */
static void compare_with_brute_force(double dd, double cl, int check_edges)
{
    sk_roadmap rm;
    sk_roadmap_params p = or_params(dd, cl, 100.0, 100.0, 2900.0, 1500.0);
    const sk_map *m = &F.m;
    int nx = (int)ceil((m->bmax.x - m->bmin.x) / dd), ny = (int)ceil((m->bmax.y - m->bmin.y) / dd);
    int i, j, nfree = 0, border = 0, q;
    static int idx[400][400];
    static const int nb[4][2] = { { 1, 0 }, { 0, 1 }, { 1, 1 }, { 1, -1 } };
    assert_true(nx <= 400 && ny <= 400);
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    for (j = 0; j < ny; j++)
        for (i = 0; i < nx; i++) {
            sk_vec2 c = sk_v2(m->bmin.x + (i + 0.5) * dd, m->bmin.y + (j + 0.5) * dd);
            double dist = or_point_dist(&F.d, c.x, c.y);
            int water = or_in_water(&F.d, c.x, c.y), fr = water && dist >= cl;
            if (water && fabs(dist - cl) < 1e-6) border++;
            idx[i][j] = fr ? find_node(&rm, c) : -1;
            if (fr) {
                nfree++;
                if (idx[i][j] < 0) fail_msg("free centre (%g, %g) is not a node", c.x, c.y);
            }
        }
    assert_int_equal(border, 0);
    assert_int_equal(rm.nn - 2, nfree);
    assert_int_equal(rm.candidates, nx * ny);
    if (check_edges) {
        int ngrid_edges = 0;
        for (j = 0; j < ny; j++)
            for (i = 0; i < nx; i++)
                for (q = 0; q < 4; q++) {
                    int i2 = i + nb[q][0], j2 = j + nb[q][1];
                    double sd;
                    if (i2 >= nx || j2 < 0 || j2 >= ny) continue;
                    if (idx[i][j] < 0 || idx[i2][j2] < 0) continue;
                    sd = or_seg_dist(&F.d, rm.node[idx[i][j]], rm.node[idx[i2][j2]]);
                    assert_true(fabs(sd - cl) > 1e-6);
                    assert_int_equal(has_edge(&rm, idx[i][j], idx[i2][j2]), sd >= cl);
                    ngrid_edges += sd >= cl;
                }
        /* no other edges: the rest are the start/goal connections */
        {
            int ds = rm.adj_start[rm.start_node + 1] - rm.adj_start[rm.start_node];
            int dg = rm.adj_start[rm.goal_node + 1] - rm.adj_start[rm.goal_node];
            int direct = has_edge(&rm, rm.start_node, rm.goal_node);
            assert_int_equal(rm.nhalf, 2 * ngrid_edges + 2 * (ds + dg - direct));
        }
    }
    or_check_roadmap(&F.d, &rm, cl);
    or_check_path(&F.d, &rm, &F.a, cl);
}

static void nodes_and_edges_match_brute_force_dd50(void **state)
{
    (void)state;
    setup_synth();
    compare_with_brute_force(50.0, 17.3, 1);
}

static void nodes_and_edges_match_brute_force_dd37(void **state)
{
    (void)state;
    setup_synth();
    compare_with_brute_force(37.0, 21.7, 1);
}

static void nodes_match_brute_force_coarse(void **state)
{
    (void)state;
    setup_synth();
    compare_with_brute_force(130.0, 20.3, 1);
}

static void start_and_goal_connect_to_nearest_visible(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = or_params(50.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    int k, deg;
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    /* the start sits between cell centres in open water: it gets the full K */
    deg = rm.adj_start[rm.start_node + 1] - rm.adj_start[rm.start_node];
    assert_int_equal(deg, SK_ROADMAP_CONNECT_K);
    /* ... and they are the K nearest nodes (all visible here) */
    for (k = rm.adj_start[rm.start_node]; k < rm.adj_start[rm.start_node + 1]; k++) {
        int i, closer = 0;
        double dk = rm.w[k];
        for (i = 0; i < rm.nn - 2; i++)
            if (hypot(rm.node[i].x - 100.0, rm.node[i].y - 100.0) < dk - 1e-9) closer++;
        assert_true(closer < SK_ROADMAP_CONNECT_K);
    }
    /* the direct start-goal segment crosses land here: no direct edge */
    assert_false(has_edge(&rm, rm.start_node, rm.goal_node));
}

static void direct_edge_when_start_sees_goal(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = or_params(50.0, 17.3, 100.0, 100.0, 100.0, 2900.0);
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    assert_true(has_edge(&rm, rm.start_node, rm.goal_node));
    assert_true(fabs(or_check_path(&F.d, &rm, &F.a, 17.3) - 2800.0) < 1e-6);
}

static void errors_start_goal_unreachable(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p;
    int *path, np;
    double len;
    (void)state;
    setup_synth();
    p = or_params(50.0, 17.3, 700.0, 700.0, 2900.0, 1500.0);      /* start on island A */
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_E_START);
    p = or_params(50.0, 17.3, 100.0, 100.0, 700.0, 700.0);        /* goal on island A */
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_E_GOAL);
    p = or_params(50.0, 17.3, 100.0, 100.0, 100.0, 3010.0);       /* goal outside */
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_E_GOAL);
    p = or_params(50.0, 17.3, 510.0, 100.0, 2900.0, 1500.0);      /* start near land */
    p.start = sk_v2(490.0, 700.0);
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_E_START);
    p = or_params(0.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_E_ARG);
    p = or_params(50.0, NAN, 100.0, 100.0, 2900.0, 1500.0);
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_E_ARG);
    /* start in the enclosed water of D's hole: the roadmap builds, A* finds no path */
    p = or_params(50.0, 17.3, 2350.0, 2550.0, 2900.0, 1500.0);
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    or_check_roadmap(&F.d, &rm, 17.3);
    assert_int_equal(sk_astar(&rm, rm.start_node, rm.goal_node, &F.a, &path, &np, &len),
                     SKERRY_E_NOPATH);
}

static void capacity_is_reported(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = or_params(50.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    size_t used;
    (void)state;
    setup_synth();
    used = F.a.used;
    p.max_nodes = 500;
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_E_CAPACITY);
    assert_int_equal(rm.capacity_limit, SKERRY_LIMIT_NODES);
    assert_int_equal(F.a.used, used);          /* nothing left behind */
}

/* fail the k-th allocation for every k until the build completes */
static void out_of_memory_at_every_allocation(void **state)
{
    sk_roadmap rm, ref;
    sk_roadmap_params p = or_params(100.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    size_t used;
    long k;
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_grid(&ref, &F.ix, &p, &F.a), SKERRY_OK);
    used = F.a.used;
    k = or_fail_each_allocation(&F, sk_roadmap_grid, &p, &ref, &rm, 200);
    assert_true(k > 1 && k < 200);
    assert_true(F.a.used > used);
}

/* ---- the real map ------------------------------------------------------------------ */

static geojson_map GJ;

static int load_stavanger(void) { return or_load_stavanger(&F, pool, sizeof pool, &GJ); }

static void stavanger_paper_grid(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = or_params(270.0, 20.0, 3960.0, -4615.0, 660.0, 1440.0);
    const sk_map *m;
    int nx, ny, i, j, nfree = 0;
    double len, straight = hypot(3960.0 - 660.0, -4615.0 - 1440.0);
    (void)state;
    assert_true(load_stavanger());
    m = &F.m;
    /* R3: grid 270 m, exact node count by brute force, full checks */
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    nx = (int)ceil((m->bmax.x - m->bmin.x) / 270.0);
    ny = (int)ceil((m->bmax.y - m->bmin.y) / 270.0);
    for (j = 0; j < ny; j++)
        for (i = 0; i < nx; i++) {
            double x = m->bmin.x + (i + 0.5) * 270.0, y = m->bmin.y + (j + 0.5) * 270.0;
            if (or_in_water(&F.d, x, y) && or_point_dist(&F.d, x, y) >= 20.0) nfree++;
        }
    assert_int_equal(rm.nn - 2, nfree);
    or_check_roadmap(&F.d, &rm, 20.0);
    len = or_check_path(&F.d, &rm, &F.a, 20.0);
    print_message("stavanger grid 270: %d nodes, path %.1f m (straight %.1f m)\n", rm.nn - 2,
                  len, straight);
    assert_true(len >= straight && len < 2.0 * straight);

    /* R2: grid 50 m, tens of thousands of nodes; path checked by brute force */
    p.dd_m = 50.0;
    assert_int_equal(sk_roadmap_grid(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    assert_true(rm.nn > 10000);
    len = or_check_path(&F.d, &rm, &F.a, 20.0);
    print_message("stavanger grid 50: %d nodes, path %.1f m\n", rm.nn - 2, len);
    assert_true(len >= straight && len < 1.6 * straight);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(nodes_and_edges_match_brute_force_dd50),
        cmocka_unit_test(nodes_and_edges_match_brute_force_dd37),
        cmocka_unit_test(nodes_match_brute_force_coarse),
        cmocka_unit_test(start_and_goal_connect_to_nearest_visible),
        cmocka_unit_test(direct_edge_when_start_sees_goal),
        cmocka_unit_test(errors_start_goal_unreachable),
        cmocka_unit_test(capacity_is_reported),
        cmocka_unit_test(out_of_memory_at_every_allocation),
        cmocka_unit_test(stavanger_paper_grid),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    geojson_free(&GJ);
    return rc;
}
