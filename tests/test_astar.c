/* SPDX-License-Identifier: BSD-3-Clause */
/* A*: against brute-force O(n^2) Dijkstra on random geometric graphs, path validity,
   unreachable goals, bad arguments, and the out-of-memory loop. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "roadmap.h"

#define MAXN 400
#define MAXH (MAXN * MAXN)

static unsigned char pool[4 << 20];

/* small deterministic generator (xorshift64*) */
static unsigned long long rng_state;
static double urand(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}

typedef struct graph {
    sk_roadmap rm;
    sk_vec2 node[MAXN];
    int adj_start[MAXN + 1];
    int adj[MAXH];
    double w[MAXH];
    /* dense matrix for the oracle: weight of the cheapest edge i-j, or HUGE_VAL */
    double m[MAXN][MAXN];
} graph;

static graph G;

/* Random geometric graph: n points in a 1000 m square, an edge between points closer
   than radius; weight = length * factor, factor in [fmin, fmax]. Duplicate
   (parallel) edges are added with probability pdup. */
static void make_graph(int n, double radius, double fmin, double fmax, double pdup)
{
    static int eu[MAXH], ev[MAXH];
    static double ew[MAXH];
    int i, j, ne = 0, k;
    int deg[MAXN];
    for (i = 0; i < n; i++) {
        G.node[i] = sk_v2(1000.0 * urand(), 1000.0 * urand());
        for (j = 0; j < n; j++) G.m[i][j] = HUGE_VAL;
    }
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++) {
            double d = hypot(G.node[i].x - G.node[j].x, G.node[i].y - G.node[j].y);
            int copies = 1 + (urand() < pdup), c;
            if (d > radius) continue;
            for (c = 0; c < copies && ne < MAXH / 2; c++) {
                double wgt = d * (fmin + (fmax - fmin) * urand());
                eu[ne] = i; ev[ne] = j; ew[ne] = wgt; ne++;
                if (wgt < G.m[i][j]) G.m[i][j] = G.m[j][i] = wgt;
            }
        }
    memset(deg, 0, sizeof deg);
    for (k = 0; k < ne; k++) { deg[eu[k]]++; deg[ev[k]]++; }
    G.adj_start[0] = 0;
    for (i = 0; i < n; i++) G.adj_start[i + 1] = G.adj_start[i] + deg[i];
    memset(deg, 0, sizeof deg);
    for (k = 0; k < ne; k++) {
        int a = eu[k], b = ev[k];
        G.adj[G.adj_start[a] + deg[a]] = b; G.w[G.adj_start[a] + deg[a]] = ew[k]; deg[a]++;
        G.adj[G.adj_start[b] + deg[b]] = a; G.w[G.adj_start[b] + deg[b]] = ew[k]; deg[b]++;
    }
    memset(&G.rm, 0, sizeof G.rm);
    G.rm.nn = n;
    G.rm.node = G.node;
    G.rm.adj_start = G.adj_start;
    G.rm.adj = G.adj;
    G.rm.w = G.w;
    G.rm.nhalf = 2 * ne;
}

/* the oracle: textbook O(n^2) Dijkstra on the dense matrix */
static double dijkstra(int n, int s, int t)
{
    static double d[MAXN];
    static int done[MAXN];
    int i, it;
    for (i = 0; i < n; i++) { d[i] = HUGE_VAL; done[i] = 0; }
    d[s] = 0.0;
    for (it = 0; it < n; it++) {
        int u = -1;
        for (i = 0; i < n; i++)
            if (!done[i] && (u < 0 || d[i] < d[u])) u = i;
        if (u < 0 || d[u] == HUGE_VAL) break;
        done[u] = 1;
        for (i = 0; i < n; i++)
            if (G.m[u][i] < HUGE_VAL && d[u] + G.m[u][i] < d[i]) d[i] = d[u] + G.m[u][i];
    }
    return d[t];
}

/* path starts and ends right, consecutive nodes are adjacent, weights add up */
static void check_path(const int *path, int np, int s, int t, double len)
{
    int i;
    double sum = 0.0;
    assert_true(np >= 1);
    assert_int_equal(path[0], s);
    assert_int_equal(path[np - 1], t);
    for (i = 0; i + 1 < np; i++) {
        assert_true(path[i] >= 0 && path[i] < G.rm.nn);
        assert_true(G.m[path[i]][path[i + 1]] < HUGE_VAL);
        sum += G.m[path[i]][path[i + 1]];
    }
    assert_true(fabs(sum - len) <= 1e-9 * (1.0 + len));
}

static void run_random(double fmin, double fmax, unsigned long long seed, int graphs)
{
    sk_arena a;
    int gi;
    rng_state = seed;
    sk_arena_init(&a, pool, sizeof pool);
    for (gi = 0; gi < graphs; gi++) {
        int n = 20 + (int)(urand() * (MAXN - 20));
        double radius = 1000.0 * sqrt(3.0 / (double)n) * (0.8 + 0.8 * urand());
        int q;
        make_graph(n, radius, fmin, fmax, 0.1);
        for (q = 0; q < 8; q++) {
            int s = (int)(urand() * n), t = (int)(urand() * n);
            int *path = NULL, np = 0;
            double len = -1.0, ref = dijkstra(n, s, t);
            size_t m0 = sk_arena_mark(&a);
            skerry_status st = sk_astar(&G.rm, s, t, &a, &path, &np, &len);
            if (ref == HUGE_VAL) {
                assert_int_equal(st, SKERRY_E_NOPATH);
                assert_null(path);
                assert_int_equal(a.used, m0);   /* scratch released */
            } else {
                assert_int_equal(st, SKERRY_OK);
                assert_true(fabs(len - ref) <= 1e-9 * (1.0 + ref));
                check_path(path, np, s, t, len);
                /* only the path stays in the pool */
                assert_true(a.used - m0 <= ((size_t)np * sizeof(int) + SK_ALIGN));
            }
            sk_arena_reset(&a, m0);
        }
    }
}

static void matches_dijkstra_on_euclidean_graphs(void **state)
{
    (void)state;
    run_random(1.0, 1.0, 0x1234567ULL, 40);
}

static void matches_dijkstra_with_longer_than_chord_weights(void **state)
{
    (void)state;
    run_random(1.0, 2.0, 0xabcdef01ULL, 40);
}

/* weights shorter than the chord: the heuristic must scale itself down to stay
   admissible, otherwise A* would return a longer path */
static void matches_dijkstra_with_shorter_than_chord_weights(void **state)
{
    (void)state;
    run_random(0.05, 1.0, 0x55aa55aaULL, 40);
}

/* a grid with many equal-cost paths: the result must be the same on every call
   and optimal */
static void ties_are_deterministic(void **state)
{
    sk_arena a;
    int i, j, n = 15 * 15, ne = 0, k;
    static int eu[4 * 15 * 15], ev[4 * 15 * 15];
    int deg[15 * 15];
    int *p1, *p2, n1, n2;
    double l1, l2;
    (void)state;
    for (i = 0; i < n; i++) {
        G.node[i] = sk_v2((double)(i % 15), (double)(i / 15));
        for (j = 0; j < n; j++) G.m[i][j] = HUGE_VAL;
    }
    for (i = 0; i < n; i++) {
        if (i % 15 < 14) { eu[ne] = i; ev[ne] = i + 1; ne++; }
        if (i / 15 < 14) { eu[ne] = i; ev[ne] = i + 15; ne++; }
    }
    memset(deg, 0, sizeof deg);
    for (k = 0; k < ne; k++) { deg[eu[k]]++; deg[ev[k]]++; G.m[eu[k]][ev[k]] = G.m[ev[k]][eu[k]] = 1.0; }
    G.adj_start[0] = 0;
    for (i = 0; i < n; i++) G.adj_start[i + 1] = G.adj_start[i] + deg[i];
    memset(deg, 0, sizeof deg);
    for (k = 0; k < ne; k++) {
        int u = eu[k], v = ev[k];
        G.adj[G.adj_start[u] + deg[u]] = v; G.w[G.adj_start[u] + deg[u]++] = 1.0;
        G.adj[G.adj_start[v] + deg[v]] = u; G.w[G.adj_start[v] + deg[v]++] = 1.0;
    }
    memset(&G.rm, 0, sizeof G.rm);
    G.rm.nn = n; G.rm.node = G.node; G.rm.adj_start = G.adj_start;
    G.rm.adj = G.adj; G.rm.w = G.w; G.rm.nhalf = 2 * ne;
    sk_arena_init(&a, pool, sizeof pool);
    assert_int_equal(sk_astar(&G.rm, 0, n - 1, &a, &p1, &n1, &l1), SKERRY_OK);
    assert_int_equal(sk_astar(&G.rm, 0, n - 1, &a, &p2, &n2, &l2), SKERRY_OK);
    assert_true(fabs(l1 - 28.0) < 1e-12);
    assert_int_equal(n1, 29);
    assert_int_equal(n1, n2);
    assert_memory_equal(p1, p2, (size_t)n1 * sizeof(int));
    check_path(p1, n1, 0, n - 1, l1);
}

static void start_equals_goal_and_bad_arguments(void **state)
{
    sk_arena a;
    int *p, np;
    double len;
    (void)state;
    rng_state = 99;
    make_graph(30, 400.0, 1.0, 1.0, 0.0);
    sk_arena_init(&a, pool, sizeof pool);
    assert_int_equal(sk_astar(&G.rm, 5, 5, &a, &p, &np, &len), SKERRY_OK);
    assert_int_equal(np, 1);
    assert_int_equal(p[0], 5);
    assert_true(len == 0.0);
    assert_int_equal(sk_astar(&G.rm, -1, 5, &a, &p, &np, &len), SKERRY_E_ARG);
    assert_int_equal(sk_astar(&G.rm, 0, 30, &a, &p, &np, &len), SKERRY_E_ARG);
    assert_int_equal(sk_astar(NULL, 0, 1, &a, &p, &np, &len), SKERRY_E_ARG);
    assert_int_equal(sk_astar(&G.rm, 0, 1, &a, NULL, &np, &len), SKERRY_E_ARG);
    /* a negative or NaN weight is rejected, not searched */
    G.w[0] = -1.0;
    assert_int_equal(sk_astar(&G.rm, 0, 1, &a, &p, &np, &len), SKERRY_E_ARG);
    G.w[0] = NAN;
    assert_int_equal(sk_astar(&G.rm, 0, 1, &a, &p, &np, &len), SKERRY_E_ARG);
    /* a neighbour index out of range */
    G.w[0] = 1.0;
    G.adj[0] = 30;
    assert_int_equal(sk_astar(&G.rm, 0, 1, &a, &p, &np, &len), SKERRY_E_ARG);
}

/* SQLite-style OOM loop: fail the k-th allocation for every k until the call
   completes; each failure is NOMEM with nothing left allocated. */
static void out_of_memory_at_every_allocation(void **state)
{
    sk_arena a;
    int *p, np, s = 0, t = 0, k;
    double len, ref = HUGE_VAL;
    (void)state;
    rng_state = 7;
    make_graph(200, 150.0, 1.0, 1.0, 0.0);
    for (t = 199; t > 0 && ref == HUGE_VAL; t--) ref = dijkstra(200, s, t);
    t++;
    assert_true(ref < HUGE_VAL);
    for (k = 1; k < 100; k++) {
        skerry_status st;
        sk_arena_init(&a, pool, sizeof pool);
        a.fail_at = k;
        st = sk_astar(&G.rm, s, t, &a, &p, &np, &len);
        if (st == SKERRY_OK) {
            assert_true(fabs(len - ref) <= 1e-9 * (1.0 + ref));
            break;
        }
        assert_int_equal(st, SKERRY_E_NOMEM);
        assert_int_equal(a.used, 0);
    }
    assert_true(k < 100);
    /* a pool too small for the scratch */
    sk_arena_init(&a, pool, 256);
    assert_int_equal(sk_astar(&G.rm, s, t, &a, &p, &np, &len), SKERRY_E_NOMEM);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(matches_dijkstra_on_euclidean_graphs),
        cmocka_unit_test(matches_dijkstra_with_longer_than_chord_weights),
        cmocka_unit_test(matches_dijkstra_with_shorter_than_chord_weights),
        cmocka_unit_test(ties_are_deterministic),
        cmocka_unit_test(start_equals_goal_and_bad_arguments),
        cmocka_unit_test(out_of_memory_at_every_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
