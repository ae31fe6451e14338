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

#endif
