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
    const char *capacity_limit;  /* on SKERRY_E_CAPACITY: "max_nodes" or "max_generators" */
    int candidates;      /* Voronoi: Delaunay triangles; grid: cells */
} sk_roadmap;

typedef struct sk_roadmap_params {
    double dd_m, clearance_m;
    sk_vec2 start, goal;
    int max_nodes, max_generators;
} sk_roadmap_params;

/* Voronoi roadmap: generators every dd along every ring, Delaunay, circumcentres,
   pruning by clearance, start and goal connected. */
skerry_status sk_roadmap_voronoi(sk_roadmap *rm, sk_edge_index *ix,
                                 const sk_roadmap_params *prm, sk_arena *a);
/* Grid roadmap (the original method): dd x dd cells, 8-connected. */
skerry_status sk_roadmap_grid(sk_roadmap *rm, sk_edge_index *ix,
                              const sk_roadmap_params *prm, sk_arena *a);

/* A*: shortest path from rm->start_node to rm->goal_node; path written as node
   indices in *path (allocated in the arena), *npath nodes, *length_m. */
skerry_status sk_astar(const sk_roadmap *rm, int from, int to, sk_arena *a,
                       int **path, int *npath, double *length_m);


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
