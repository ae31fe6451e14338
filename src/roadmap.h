/* SPDX-License-Identifier: BSD-3-Clause */
/* A roadmap: an undirected graph of points in water with edge lengths, CSR adjacency. */
#ifndef SK_ROADMAP_H
#define SK_ROADMAP_H
#include "edge_index.h"

typedef struct sk_roadmap {
    int nn;              /* nodes */
    sk_vec2 *node;
    int *adj_start;      /* nn+1 */
    int *adj;            /* neighbour node of each half-edge */
    double *w;           /* length of each half-edge, m */
    int nhalf;           /* half-edges (2 x undirected edges) */
    int start_node, goal_node;   /* the nodes added for start and goal */
    int generators;      /* Voronoi: sites used; grid: 0 */
    /* added by the roadmap module (additive): */
    skerry_limit capacity_limit; /* on SKERRY_E_CAPACITY: SKERRY_LIMIT_NODES or _GENERATORS */
    int candidates;      /* Voronoi: Delaunay triangles; grid: cells */
    int strait_nodes;    /* Voronoi with sk_voronoi_opts.straits: strait nodes added,
                            node indices strait_first .. strait_first + strait_nodes - 1 */
    int strait_first;
} sk_roadmap;

typedef struct sk_roadmap_params {
    double dd_m, clearance_m;
    sk_vec2 start, goal;
    int max_nodes, max_generators;
} sk_roadmap_params;

/* Voronoi roadmap: generators every dd along every ring, Delaunay, circumcentres,
   pruning by clearance, start and goal connected. Uses the default generator
   placement (sk_voronoi_opts_default). */
skerry_status sk_roadmap_voronoi(sk_roadmap *rm, sk_edge_index *ix,
                                 const sk_roadmap_params *prm, sk_arena *a);

/* ---- Voronoi generator placement (added) -----------------------------------------
   SK_GEN_ARC (default): each ring is cut at its corners (vertices whose direction
   turns by at least convex_deg where the land side is convex, a headland, or by at
   least reflex_deg where it is concave, a bay), every run between consecutive corners
   is walked by arc length and cut into ceil(run / dd) equal pieces; the piece ends
   (corners included) are the generators. A ring without corners is one closed run
   starting at its sharpest vertex. Every ring gets at least 3 generators. So the
   generators lie on the ring at most dd apart by arc length, and their number is
   about perimeter / dd plus the corners (the seed: "every dd along the boundary").
   SK_GEN_VERTEX: every ring vertex is a generator and every edge is cut into
   ceil(len / dd) equal pieces (= SK_GEN_ARC with every vertex a corner). */
#define SK_GEN_ARC 0
#define SK_GEN_VERTEX 1
/* default corner thresholds, degrees of turn (>= 180: no corners of that kind).
   Corners are off by default: on the bundled maps (clean and raw, dd 50..300) and on
   random synthetic archipelagos, pure arc-length placement routed every scenario the
   vertex rule or corner variants routed (at dd 300 one Frøya scenario more), with
   paths within 0.5 % and 20-45 % fewer generators (bench_step1, tests/test_voronoi.c). */
#define SK_GEN_CONVEX_DEG 180.0
#define SK_GEN_REFLEX_DEG 180.0

typedef struct sk_voronoi_opts {
    int placement;         /* SK_GEN_ARC or SK_GEN_VERTEX */
    double convex_deg;     /* SK_GEN_ARC: headland corners, degrees of turn */
    double reflex_deg;     /* SK_GEN_ARC: bay corners, degrees of turn */
    int straits;           /* 1: strait nodes where the Voronoi vertices of a narrow
                              strait are all dropped (voronoi.c, "strait nodes");
                              0 (default): the seed's roadmap */
} sk_voronoi_opts;

/* What the placement guarantees, used by the pruning bounds: every piece of ring
   between consecutive generators of a ring has arc length <= smax_m, chord
   <= cmax_m and stays within hmax_m of its chord. */
typedef struct sk_gen_stats {
    double smax_m, cmax_m, hmax_m;
    long corners;          /* corner vertices used (SK_GEN_VERTEX: all vertices) */
} sk_gen_stats;

void sk_voronoi_opts_default(sk_voronoi_opts *o);
/* Generators of map m for spacing dd > 0, ring by ring in ring order: written to
   out[0..] when out is not NULL (out must hold the count). Returns the count, or -1
   when it would exceed cap (nothing more is written then) or on bad arguments
   (NULL opts means the defaults). gs (optional) receives the placement bounds. */
long sk_voronoi_generators(const sk_map *m, double dd, const sk_voronoi_opts *o,
                           sk_vec2 *out, long cap, sk_gen_stats *gs);
/* sk_roadmap_voronoi with an explicit placement (NULL: the defaults). */
skerry_status sk_roadmap_voronoi_ex(sk_roadmap *rm, sk_edge_index *ix,
                                    const sk_roadmap_params *prm,
                                    const sk_voronoi_opts *o, sk_arena *a);
/* The roadmap rm without its strait nodes (their edges dropped; every node keeps its
   index, the strait nodes become isolated): new CSR arrays in the arena, the node
   array shared with rm. SKERRY_E_NOMEM, SKERRY_E_ARG on NULL pointers. */
skerry_status sk_roadmap_without_straits(const sk_roadmap *rm, sk_roadmap *out, sk_arena *a);
/* Grid roadmap (the original method): dd x dd cells, 8-connected. */
skerry_status sk_roadmap_grid(sk_roadmap *rm, sk_edge_index *ix,
                              const sk_roadmap_params *prm, sk_arena *a);

/* A*: shortest path from rm->start_node to rm->goal_node; path written as node
   indices in *path (allocated in the arena), *npath nodes, *length_m. */
skerry_status sk_astar(const sk_roadmap *rm, int from, int to, sk_arena *a,
                       int **path, int *npath, double *length_m);
/* Any-angle search on the roadmap (Lazy Theta*): like sk_astar, but a node may take
   its parent's parent (or any earlier node of its chain) as parent when the straight
   segment between them keeps clearance_m (sk_edge_index_segment_clear, checked once
   when the node is expanded), so the search minimises the length of straight
   segments between roadmap nodes rather than the walk along roadmap edges. The path
   (node indices, start first) has consecutive nodes joined by a roadmap edge or by a
   checked clear segment; *length_m is its length (chords, or the edge weight where it
   follows an edge). Statuses as sk_astar, and SKERRY_E_ARG for a NULL index or a
   negative or non-finite clearance. */
skerry_status sk_theta(const sk_roadmap *rm, int from, int to, sk_edge_index *ix,
                       double clearance_m, sk_arena *a, int **path, int *npath,
                       double *length_m);
/* Bridges over breaks of the roadmap (src/bridge.c): from every node of degree <= 1,
   straight edges (weight = length) to at most max_per_node nodes within radius_m that
   are more than a few edges away in the graph, nearest first, when the segment keeps
   clearance_m. The CSR arrays are replaced by new ones in the arena; nodes keep their
   indices. *added (optional) = bridges added. SKERRY_E_ARG on NULL pointers or a
   negative or non-finite clearance or radius; SKERRY_E_NOMEM (rm unchanged). */
/* 1 if the routes a and b (both from the same start to the same goal, in water)
   pass every land polygon of m on the same side: the loop a, then b backwards,
   winds around no land ring's first vertex (rings whose box or first vertex lies
   outside the loop's box are skipped). Floating-point crossings: meant for routes
   that keep a clearance from land, so no vertex lies near the loop. 0 on NULL or
   empty routes. Cost O(land rings near the routes x (na + nb)). */
int sk_route_same_homotopy(const sk_map *m, const sk_vec2 *a, int na, const sk_vec2 *b,
                           int nb);
/* defaults of the planner: radius SK_BRIDGE_RADIUS_DD x dd, SK_BRIDGE_PER_NODE bridges */
#define SK_BRIDGE_RADIUS_DD 2.0
#define SK_BRIDGE_PER_NODE 3
skerry_status sk_roadmap_bridge(sk_roadmap *rm, sk_edge_index *ix, double clearance_m,
                                double radius_m, int max_per_node, sk_arena *a,
                                int *added);


/* ---- internal: shared by voronoi.c and grid.c (defined in grid.c) -------------- */
/* Start and goal are joined to up to this many nearest visible roadmap nodes. */
#define SK_ROADMAP_CONNECT_K 12

/* Checks params (finite, dd > 0, clearance >= 0, capacities) and that start and goal
   are free (SKERRY_E_START / SKERRY_E_GOAL otherwise). */
skerry_status sk_roadmap_check(sk_edge_index *ix, const sk_roadmap_params *prm);
/* Turns nodes[0..nn-1] and undirected edges (eu[k], ev[k]) into rm: appends the start
   (index nn) and goal (nn+1), connects them to up to SK_ROADMAP_CONNECT_K nearest
   visible nodes (widening the search while none is found) and to each other when the
   segment is clear, removes duplicate edges and self-loops, builds the CSR with
   Euclidean weights, then releases everything allocated since mark and moves the
   roadmap arrays down to mark. nodes, eu, ev may lie above mark (they are read
   before the move). */
skerry_status sk_roadmap_assemble(sk_roadmap *rm, sk_edge_index *ix,
                                  const sk_roadmap_params *prm, sk_arena *a, size_t mark,
                                  const sk_vec2 *nodes, int nn, const int *eu,
                                  const int *ev, int ne);
/* Union-find with path halving (iterative). */
int sk_uf_find(int *parent, int x);
void sk_uf_union(int *parent, int x, int y);
/* Lower bound on the distance from every point of [a,b] to the map edges, given
   lower bounds da, db at the endpoints: (da + db - |ab|) / 2. */
double sk_segment_dist_lb(sk_vec2 a, sk_vec2 b, double da, double db);

#endif
