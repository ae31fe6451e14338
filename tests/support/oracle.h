/* SPDX-License-Identifier: BSD-3-Clause */
/* Test oracle: the exact shortest path with clearance among polygonal land, and brute
 * force clearance measurements. Independent of src/refine.c, src/warmstart.c and of
 * the edge index: it has its own geometry primitives and its own bucket grid, and
 * reads only the vertex and ring arrays of an sk_map.
 *
 * Method (exact up to tolerances below): the free space is {p in water : distance
 * from p to every map edge >= c}. Its shortest paths consist of straight segments
 * tangent to circles of radius c centred at the land-convex vertices (vertices where
 * the land side is convex) and arcs of those circles inside each vertex's exterior
 * wedge (the angle between the two edge normals pointing into the water). The
 * oracle builds that tangent visibility graph: nodes are the tangent points of
 * the common tangents of every pair of circles (outer and inner) and of the tangents
 * from start and goal, kept when the tangent point lies in its circle's wedge, is
 * in water and the segment keeps c - 1e-6 m from every edge; arcs join consecutive
 * nodes on the same circle when no circle sample (every 0.25 degrees) is closer
 * than c - 1e-6 m to an edge. Dijkstra gives the length.
 * Error: clearance tolerance 1e-6 m; an obstacle could intrude into an arc between two
 * samples by at most c (1 - cos(0.125 deg)) = 2.4e-6 c. So the oracle length is the
 * exact shortest length for clearance c to within ~1e-6 relative.
 * Memory: heap (tests only). */
#ifndef SK_TEST_ORACLE_H
#define SK_TEST_ORACLE_H
#include "map.h"

typedef struct sk_oracle sk_oracle;

/* Builds the circle-to-circle part of the graph for clearance c > 0. NULL on
   out-of-memory. Cost grows with the square of the number of convex vertices. */
sk_oracle *sk_oracle_new(const sk_map *m, double clearance_m);
void sk_oracle_free(sk_oracle *o);

/* Shortest length from s to g with clearance; -1 if s or g is not free or no path
   exists. If path/npath are given, *path gets a malloc'ed polyline of the route
   (arcs sampled every 5 degrees; free() it). */
double sk_oracle_shortest(sk_oracle *o, sk_vec2 s, sk_vec2 g, sk_vec2 **path, int *npath);

/* Number of convex vertices and of circle-circle tangent segments kept. */
int sk_oracle_circles(const sk_oracle *o);
int sk_oracle_tangents(const sk_oracle *o);

/* Brute force over all edges of m: minimum distance from the polyline p[0..n-1] (its
   segments) to any map edge. */
double sk_oracle_polyline_clearance(const sk_map *m, const sk_vec2 *p, int n);
/* Brute force: minimum distance from point q to any map edge. */
double sk_oracle_point_clearance(const sk_map *m, sk_vec2 q);
/* Brute force even-odd test over all rings: 1 if q is in water. */
int sk_oracle_in_water(const sk_map *m, sk_vec2 q);

#endif

/* ---- synthetic maps and crude paths for tests (heap) ------------------------- */
/* A W x W square boundary (corner at the origin) with up to npoly random star-shaped
   (often non-convex) land polygons, 5..12 vertices, radii 30..150 m, kept at least
   2*gap apart from each other and gap from the boundary. Deterministic in seed.
   Returns 0, or -1 on out-of-memory. Free with sk_oracle_map_free. */
int sk_oracle_synth_map(sk_map *m, unsigned seed, double W, int npoly, double gap);
void sk_oracle_map_free(sk_map *m);
/* Fills a map from explicit rings: ring 0 the boundary, the rest land (each given
   counter-clockwise or not: orientation is normalised). pts holds all vertices,
   counts[k] the vertices of ring k. Returns 0 or -1. */
int sk_oracle_make_map(sk_map *m, const sk_vec2 *pts, const int *counts, int nrings);
/* A square boundary of half side `half` centred on the origin with one land square of
   half side `side` at its centre (the refinement and warm-start tests' island).
   Returns 0 or -1. */
int sk_oracle_square_island(sk_map *m, double half, double side);
/* Deterministic uniform random number in [0, 1) from *state. */
double sk_oracle_rand(unsigned *state);
/* A crude clear path: Dijkstra on an 8-connected grid of the given cell size whose
   nodes keep clearance c and whose moves (and the links to s and g) keep c by brute
   force (skipped when both ends clear c by more than half the move length, which
   implies it). *path is malloc'ed. Returns the number of points, 0 if none. */
int sk_oracle_grid_path(const sk_map *m, sk_vec2 s, sk_vec2 g, double c, double cell,
                        sk_vec2 **path);
