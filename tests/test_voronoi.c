/* Voronoi roadmap: generators counted by brute force, every node in water with
   clearance and every edge clear (brute force over all map edges), every free
   circumcentre of the Delaunay triangulation is a node and every clear dual edge an
   edge, start/goal joined to their nearest visible nodes, A* path never enters land;
   errors, capacities, out-of-memory loop; the real Stavanger map. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "roadmap.h"
#include "delaunay.h"
#include "roadmap_oracle.h"
#include "support/oracle.h"
#include "geojson.h"

static unsigned char pool[96 << 20];

typedef struct fixture {
    sk_arena a;
    skerry_map_desc d;
    sk_map m;
    sk_edge_index ix;
} fixture;

static fixture F;

static void setup_desc(const skerry_map_desc *d)
{
    skerry_error err;
    sk_arena_init(&F.a, pool, sizeof pool);
    F.d = *d;
    assert_int_equal(sk_map_build(&F.m, &F.a, d, &err), SKERRY_OK);
    assert_int_equal(sk_edge_index_build(&F.ix, &F.m, &F.a), SKERRY_OK);
}

static void setup_synth(void)
{
    skerry_map_desc d;
    or_synth_map(&d);
    setup_desc(&d);
}

static sk_roadmap_params params(double dd, double cl, double sx, double sy, double gx,
                                double gy)
{
    sk_roadmap_params p;
    p.dd_m = dd;
    p.clearance_m = cl;
    p.start = sk_v2(sx, sy);
    p.goal = sk_v2(gx, gy);
    p.max_nodes = 1 << 20;
    p.max_generators = 1 << 20;
    return p;
}

static int has_edge(const sk_roadmap *rm, int u, int v)
{
    int k;
    for (k = rm->adj_start[u]; k < rm->adj_start[u + 1]; k++)
        if (rm->adj[k] == v) return 1;
    return 0;
}

/* generators by the rule (independent of voronoi.c): each ring edge in ceil(len/dd)
   equal pieces, piece starts are generators */
static int make_generators(const skerry_map_desc *d, double dd, sk_vec2 *out, int cap)
{
    int r, i, n = 0;
    for (r = 0; r < d->nrings; r++) {
        const skerry_point *v = d->pts + d->rings[r].first;
        int c = d->rings[r].count;
        for (i = 0; i < c; i++) {
            const skerry_point *p = &v[i], *q = &v[(i + 1) % c];
            double len = hypot(q->north_m - p->north_m, q->east_m - p->east_m);
            int k, m = (int)ceil(len / dd);
            if (m < 1) m = 1;
            for (k = 0; k < m; k++) {
                double f = (double)k / m;
                if (out && n < cap)
                    out[n] = sk_v2(p->north_m + f * (q->north_m - p->north_m),
                                   p->east_m + f * (q->east_m - p->east_m));
                n++;
            }
        }
    }
    return n;
}

static sk_vec2 circumcentre(sk_vec2 a, sk_vec2 b, sk_vec2 c)
{
    double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
    double d = 2.0 * (bx * cy - by * cx);
    double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    return sk_v2(a.x + (cy * b2 - by * c2) / d, a.y + (bx * c2 - cx * b2) / d);
}

static int nearest_node(const sk_roadmap *rm, sk_vec2 p, double tol)
{
    int i, best = -1;
    double bd = tol;
    for (i = 0; i < rm->nn - 2; i++) {
        double dd = hypot(rm->node[i].x - p.x, rm->node[i].y - p.y);
        if (dd <= bd) { bd = dd; best = i; }
    }
    return best;
}

/* Every circumcentre that is clearly free (in water, >= cl + 1e-6 from every map
   edge, by brute force) is a node; every dual edge between two such centres whose
   segment clearly keeps the clearance is an edge. */
static void complete_against_delaunay(const sk_roadmap *rm, double dd, double cl)
{
    static sk_vec2 gen[200000];
    static sk_vec2 cc[400000];
    static int node_of[400000];
    sk_delaunay dt;
    size_t mark = sk_arena_mark(&F.a);
    int n = make_generators(&F.d, dd, gen, 200000), t, j, nfree = 0, nedge = 0;
    assert_true(n <= 200000);
    assert_int_equal(rm->generators, n);
    assert_int_equal(sk_delaunay_build(&dt, gen, n, &F.a), SKERRY_OK);
    assert_true(dt.ntri <= 400000);
    assert_int_equal(rm->candidates, dt.ntri);
    for (t = 0; t < dt.ntri; t++) {
        sk_vec2 c = circumcentre(gen[dt.tri[3 * t]], gen[dt.tri[3 * t + 1]], gen[dt.tri[3 * t + 2]]);
        cc[t] = c;
        node_of[t] = -1;
        if (or_in_water(&F.d, c.x, c.y) && or_point_dist(&F.d, c.x, c.y) >= cl + 1e-6) {
            node_of[t] = nearest_node(rm, c, 1e-5);
            if (node_of[t] < 0) fail_msg("free circumcentre (%.3f, %.3f) of triangle %d is not a node", c.x, c.y, t);
            nfree++;
        }
    }
    for (t = 0; t < dt.ntri; t++)
        for (j = 0; j < 3; j++) {
            int u = dt.adj[3 * t + j];
            if (u <= t || node_of[t] < 0 || node_of[u] < 0 || node_of[t] == node_of[u]) continue;
            if (or_seg_dist(&F.d, cc[t], cc[u]) >= cl + 1e-6) {
                if (!has_edge(rm, node_of[t], node_of[u]))
                    fail_msg("clear dual edge %d-%d missing", t, u);
                nedge++;
            }
        }
    assert_true(nfree > 0 && nedge > 0);
    sk_arena_reset(&F.a, mark);
}

/* start/goal joined to nearest visible nodes: no unconnected node nearer than the
   farthest connected one is visible (brute force) */
static void ends_connect_to_nearest_visible(const sk_roadmap *rm, int end, double cl)
{
    int k, i, deg = rm->adj_start[end + 1] - rm->adj_start[end];
    double far = 0.0;
    sk_vec2 p = rm->node[end];
    assert_true(deg >= 1 && deg <= SK_ROADMAP_CONNECT_K + 1);
    for (k = rm->adj_start[end]; k < rm->adj_start[end + 1]; k++)
        if (rm->adj[k] < rm->nn - 2 && rm->w[k] > far) far = rm->w[k];
    for (i = 0; i < rm->nn - 2; i++) {
        double d = hypot(rm->node[i].x - p.x, rm->node[i].y - p.y);
        if (d < far - 1e-9 && !has_edge(rm, end, i)) {
            double sd = or_seg_dist(&F.d, p, rm->node[i]);
            if (sd >= cl + 1e-6) fail_msg("node %d at %.1f m is visible but not joined", i, d);
        }
    }
}

static void synthetic_roadmap_is_free_complete_and_routes(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = params(100.0, 17.3, 700.0, 200.0, 700.0, 1200.0);
    double len, straight = 1000.0;
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    assert_int_equal(rm.generators, make_generators(&F.d, 100.0, NULL, 0));
    or_check_roadmap(&F.d, &rm, 17.3);
    complete_against_delaunay(&rm, 100.0, 17.3);
    ends_connect_to_nearest_visible(&rm, rm.start_node, 17.3);
    ends_connect_to_nearest_visible(&rm, rm.goal_node, 17.3);
    len = or_check_path(&F.d, &rm, &F.a, 17.3);
    /* a Voronoi path follows the medial axis: never shorter than the exact shortest
       path with the same clearance, and within a sane factor of it */
    {
        sk_oracle *o = sk_oracle_new(&F.m, 17.3);
        double opt;
        assert_non_null(o);
        opt = sk_oracle_shortest(o, p.start, p.goal, NULL, NULL);
        sk_oracle_free(o);
        print_message("synthetic voronoi: %d generators, %d nodes, path %.1f m, "
                      "shortest %.1f m\n", rm.generators, rm.nn - 2, len, opt);
        assert_true(opt > 0.0);
        assert_true(len >= opt * (1.0 - 1e-6) && len >= straight);
        assert_true(len < 2.0 * opt);
    }
}

static void other_spacings_and_clearances(void **state)
{
    static const double dds[] = { 37.0, 250.0, 1000.0 }, cls[] = { 5.0, 30.0, 1.0 };
    int i;
    (void)state;
    for (i = 0; i < 3; i++) {
        sk_roadmap rm;
        sk_roadmap_params p = params(dds[i], cls[i], 100.0, 100.0, 2900.0, 1500.0);
        setup_synth();
        assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
        or_check_roadmap(&F.d, &rm, cls[i]);
        complete_against_delaunay(&rm, dds[i], cls[i]);
        or_check_path(&F.d, &rm, &F.a, cls[i]);
    }
}

static void enclosed_water_has_nodes_but_no_route(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = params(50.0, 17.3, 2350.0, 2550.0, 2900.0, 1500.0);
    int i, inside = 0, *path, np;
    double len;
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    or_check_roadmap(&F.d, &rm, 17.3);
    for (i = 0; i < rm.nn - 2; i++)
        if (rm.node[i].x > 2100 && rm.node[i].x < 2600 && rm.node[i].y > 2400 && rm.node[i].y < 2700)
            inside++;
    assert_true(inside > 0);
    assert_int_equal(sk_astar(&rm, rm.start_node, rm.goal_node, &F.a, &path, &np, &len),
                     SKERRY_E_NOPATH);
}

static void direct_edge_and_determinism(void **state)
{
    sk_roadmap r1, r2;
    sk_roadmap_params p = params(100.0, 17.3, 100.0, 100.0, 100.0, 2900.0);
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_voronoi(&r1, &F.ix, &p, &F.a), SKERRY_OK);
    assert_int_equal(sk_roadmap_voronoi(&r2, &F.ix, &p, &F.a), SKERRY_OK);
    assert_true(has_edge(&r1, r1.start_node, r1.goal_node));
    assert_true(fabs(or_check_path(&F.d, &r1, &F.a, 17.3) - 2800.0) < 1e-6);
    assert_int_equal(r1.nn, r2.nn);
    assert_int_equal(r1.nhalf, r2.nhalf);
    assert_memory_equal(r1.node, r2.node, (size_t)r1.nn * sizeof *r1.node);
    assert_memory_equal(r1.adj_start, r2.adj_start, (size_t)(r1.nn + 1) * sizeof(int));
    assert_memory_equal(r1.adj, r2.adj, (size_t)r1.nhalf * sizeof(int));
}

static void errors_and_capacities(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p;
    size_t used;
    int ngen;
    (void)state;
    setup_synth();
    used = F.a.used;
    p = params(100.0, 17.3, 700.0, 700.0, 2900.0, 1500.0);
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_START);
    p = params(100.0, 17.3, 100.0, 100.0, 1800.0, 1600.0);    /* goal on triangle B */
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_GOAL);
    p = params(-1.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_ARG);
    p = params(100.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    ngen = make_generators(&F.d, 100.0, NULL, 0);
    p.max_generators = ngen - 1;
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_CAPACITY);
    assert_string_equal(rm.capacity_limit, "max_generators");
    p.max_generators = ngen;
    p.max_nodes = 10;
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_E_CAPACITY);
    assert_string_equal(rm.capacity_limit, "max_nodes");
    assert_int_equal(F.a.used, used);
    p.max_nodes = 1 << 20;
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
}

static void out_of_memory_at_every_allocation(void **state)
{
    sk_roadmap rm, ref;
    sk_roadmap_params p = params(100.0, 17.3, 100.0, 100.0, 2900.0, 1500.0);
    long k;
    size_t base;
    (void)state;
    setup_synth();
    assert_int_equal(sk_roadmap_voronoi(&ref, &F.ix, &p, &F.a), SKERRY_OK);
    base = F.a.used;
    for (k = 1; k < 400; k++) {
        skerry_status st;
        F.a.fail_at = F.a.allocs + k;
        st = sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a);
        F.a.fail_at = 0;
        if (st == SKERRY_OK) break;
        assert_int_equal(st, SKERRY_E_NOMEM);
        assert_int_equal(F.a.used, base);
    }
    assert_true(k < 400);
    assert_int_equal(rm.nn, ref.nn);
    assert_int_equal(rm.nhalf, ref.nhalf);
    assert_memory_equal(rm.node, ref.node, (size_t)rm.nn * sizeof *rm.node);
    assert_memory_equal(rm.adj, ref.adj, (size_t)rm.nhalf * sizeof *rm.adj);
}

/* ---- the real map ------------------------------------------------------------------ */

static geojson_map GJ;

static int load_stavanger(void)
{
    skerry_error err;
    geojson_free(&GJ);
    memset(&GJ, 0, sizeof GJ);
    if (geojson_load_file("../maps/stavanger_north_osm_clean.geojson", NULL, &GJ, &err) != SKERRY_OK) {
        print_message("%s\n", err.msg);
        return 0;
    }
    setup_desc(&GJ.desc);
    return 1;
}

static void stavanger_paper_voronoi(void **state)
{
    sk_roadmap rm;
    sk_roadmap_params p = params(100.0, 20.0, 3960.0, -4615.0, 660.0, 1440.0);
    double len, straight = hypot(3960.0 - 660.0, -4615.0 - 1440.0);
    (void)state;
    assert_true(load_stavanger());
    assert_int_equal(sk_roadmap_voronoi(&rm, &F.ix, &p, &F.a), SKERRY_OK);
    or_check_roadmap(&F.d, &rm, 20.0);
    complete_against_delaunay(&rm, 100.0, 20.0);
    ends_connect_to_nearest_visible(&rm, rm.start_node, 20.0);
    ends_connect_to_nearest_visible(&rm, rm.goal_node, 20.0);
    len = or_check_path(&F.d, &rm, &F.a, 20.0);
    {
        sk_oracle *o = sk_oracle_new(&F.m, 20.0);
        double opt;
        assert_non_null(o);
        opt = sk_oracle_shortest(o, p.start, p.goal, NULL, NULL);
        sk_oracle_free(o);
        print_message("stavanger voronoi dd=100 cl=20: %d generators, %d nodes (+start, goal), "
                      "%d edges, path %.1f m (straight %.1f m, shortest %.1f m)\n",
                      rm.generators, rm.nn - 2, rm.nhalf / 2, len, straight, opt);
        assert_true(opt > 0.0);
        assert_true(len >= opt * (1.0 - 1e-6) && len >= straight);
        assert_true(len < 2.0 * opt);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(synthetic_roadmap_is_free_complete_and_routes),
        cmocka_unit_test(other_spacings_and_clearances),
        cmocka_unit_test(enclosed_water_has_nodes_but_no_route),
        cmocka_unit_test(direct_edge_and_determinism),
        cmocka_unit_test(errors_and_capacities),
        cmocka_unit_test(out_of_memory_at_every_allocation),
        cmocka_unit_test(stavanger_paper_voronoi),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    geojson_free(&GJ);
    return rc;
}
