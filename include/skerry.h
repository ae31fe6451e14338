/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * skerry — a portable C99 trajectory planner for autonomous surface vessels.
 *
 * Public API. Units are SI; the local frame is NED in metres: x (north_m) north,
 * y (east_m) east, heading psi from north, clockwise positive, in radians.
 *
 * Memory: the caller owns it. Fill a skerry_limits, ask skerry_memsize() how many
 * bytes it needs (or skerry_memsize_for() for the limits and bytes of one map and
 * request), hand a buffer of that size to skerry_create(). The core never
 * calls malloc; everything lives in that buffer (Ipopt's own heap, inside the
 * Ipopt back end, is the one documented exception).
 *
 * Threads: planners share nothing; two planners (two buffers) may plan at the same
 * time in two threads, and each gives the same bits as when run alone. One planner
 * is not to be used by two threads at once. The built-in Ipopt back end is the one
 * shared part: MUMPS, its linear solver, keeps process-global state, so the back end
 * runs one solve at a time in the process (a mutex inside src/host/nlp_ipopt.c; a plan
 * waits for another planner's solve, at most until its own budget ends, and its
 * budget counts that wait). If Ipopt or MUMPS calls exit() on the solving thread
 * during a solve (MUMPS's "MPI_ABORT called"), the process ends with status
 * SKERRY_IPOPT_EXIT_STATUS (skerry_stage.h) instead of the library's, never 0.
 *
 * Errors: every fallible function returns a skerry_status; 0 is success, > 0 a usable
 * but not fully optimised plan, < 0 no result (see skerry_status below).
 * skerry_status_str() gives a sentence. Map errors also fill a skerry_error that
 * names the source, the line or feature and the reason.
 */
#ifndef SKERRY_H
#define SKERRY_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SKERRY_VERSION_MAJOR 0
#define SKERRY_VERSION_MINOR 1
#define SKERRY_VERSION_PATCH 0
#define SKERRY_VERSION_STRING "0.1.0"
/* The version the library was built as (SKERRY_VERSION_STRING of its build), to compare
   with the header's when linking against an installed copy. */
const char *skerry_version(void);

/* ---- status ----------------------------------------------------------- */
/* Three kinds of value, told apart by sign:
     0      SKERRY_OK: done as asked
     > 0    usable outcomes of a plan: a verified trajectory is returned, but not the
            fully optimised one
     < 0    no result. -1 .. -99: API errors, the call was not carried out (bad
            argument, memory, capacity, map, set-up); <= -100: plan outcomes, the
            request was sound and the answer is no (start, goal, route, verification)
   skerry_status_usable() and skerry_status_plan_failure() say which. */
typedef enum skerry_status {
    SKERRY_OK = 0,
    /* usable outcomes (> 0) */
    SKERRY_W_BUDGET = 1,         /* the budget ran out in step 3; the returned trajectory
                                    is the best verified iterate of the back end */
    SKERRY_W_WARMSTART_ONLY = 2, /* step 3 failed or ran out of budget; the returned
                                    trajectory is the step-2 warm start, not dynamically
                                    optimised (it keeps the clearance) */
    /* API errors (-1 .. -99) */
    SKERRY_E_ARG = -1,           /* a NULL pointer, a bad setting or a non-finite number */
    SKERRY_E_NOMEM = -2,         /* the pool given to skerry_create() ran out */
    SKERRY_E_CAPACITY = -3,      /* a limit in skerry_limits was exceeded (info names which) */
    SKERRY_E_PARSE = -4,         /* a map text could not be read (skerry_error says where) */
    SKERRY_E_MAP = -5,           /* a map is invalid (skerry_error says which ring and why) */
    SKERRY_E_NOMAP = -6,         /* plan called before a map was loaded */
    SKERRY_E_BACKEND = -7,       /* the NLP back end is missing or failed to set up */
    SKERRY_E_INTERNAL = -8,      /* an internal iteration cap or invariant failed */
    /* plan outcomes without a trajectory (<= -100) */
    SKERRY_E_START = -100,       /* start on land, outside the boundary or within clearance */
    SKERRY_E_GOAL = -101,        /* goal on land, outside the boundary or within clearance */
    SKERRY_E_NOPATH = -102,      /* no route from start to goal in the roadmap */
    SKERRY_E_VERIFY = -103,      /* no trajectory passed verification */
    SKERRY_E_BUDGET = -104,      /* the budget ran out before a usable trajectory: none
                                    is returned (info.budget_note says where) */
    SKERRY_E_CANCELLED = -105    /* the port's cancel hook stopped the plan before a
                                    usable trajectory: none is returned */
} skerry_status;

/* 1 for SKERRY_OK, SKERRY_W_BUDGET and SKERRY_W_WARMSTART_ONLY: the result holds what
   was asked for (a trajectory with steps = 3); 0 otherwise. */
int skerry_status_usable(skerry_status s);
/* 1 for the plan outcomes without a trajectory (SKERRY_E_START, _GOAL, _NOPATH,
   _VERIFY, _BUDGET, _CANCELLED); 0 for success, usable outcomes and API errors. */
int skerry_status_plan_failure(skerry_status s);
const char *skerry_status_str(skerry_status s);

/* ---- errors with a location ------------------------------------------- */
typedef struct skerry_error {
    skerry_status status;
    int line;          /* 1-based line of a text map, 0 if not applicable */
    int feature;       /* 0-based GeoJSON feature index, -1 if not applicable */
    int ring;          /* 0-based ring index in the map, -1 if not applicable */
    int vertex;        /* 0-based vertex index in that ring, -1 if not applicable */
    char source[96];   /* file or buffer name given by the caller */
    char msg[224];     /* the reason, one sentence, including source and place */
} skerry_error;

void skerry_error_clear(skerry_error *e);

/* ---- limits and memory ------------------------------------------------ */
typedef struct skerry_limits {
    int max_map_vertices;   /* all ring vertices of the map, boundary included */
    int max_map_rings;      /* boundary + land shells + holes */
    int max_generators;     /* Voronoi generators (sites) */
    int max_nodes;          /* roadmap nodes (Voronoi vertices or grid cells) */
    int max_path;           /* waypoints of a path */
    int max_intervals;      /* shooting intervals of step 3 (0: steps 1-2 only). Also the
                               cap of the step-2 warm-start grid; with 0 that grid is
                               capped at max_path intervals (the memory formula's
                               waypoint allowance pays for it): a longer default grid
                               gets longer intervals, an explicit settings.intervals
                               above the cap is SKERRY_E_CAPACITY naming "max_path" */
    int native_nlp;         /* 1: the pool also holds the work memory of the native NLP
                               back end (skerry_nlp_backend_native) for max_intervals
                               (about 24 KB more per interval); default 0 on hosts
                               (Ipopt), 1 in bare-metal builds (SKERRY_NO_HOST). Without
                               it the native back end gets what the pool has left. */
    /* Set by skerry_memsize_for only (leave them as skerry_limits_default sets them,
       0): the pool bytes of the map region of one map and of steps 1-2 of one
       request, measured, and a seal over all the fields above. With a valid seal
       skerry_memsize counts them instead of the per-item allowances of the limits
       (the promise of no SKERRY_E_NOMEM then holds for that map and request);
       otherwise they are ignored, so limits filled field by field keep the
       allowances. */
    size_t map_bytes, steps12_bytes;
    unsigned long steps12_seal;
} skerry_limits;

/* Which limit ran out (skerry_info.limit, with SKERRY_E_CAPACITY or SKERRY_E_NOMEM). */
typedef enum skerry_limit {
    SKERRY_LIMIT_NONE = 0,
    SKERRY_LIMIT_MAP_VERTICES,   /* skerry_limits.max_map_vertices */
    SKERRY_LIMIT_MAP_RINGS,      /* skerry_limits.max_map_rings */
    SKERRY_LIMIT_GENERATORS,     /* skerry_limits.max_generators */
    SKERRY_LIMIT_NODES,          /* skerry_limits.max_nodes */
    SKERRY_LIMIT_PATH,           /* skerry_limits.max_path */
    SKERRY_LIMIT_INTERVALS,      /* skerry_limits.max_intervals */
    SKERRY_LIMIT_POOL            /* the buffer itself (skerry_memsize) */
} skerry_limit;
/* The limit's name as in skerry_info.capacity_limit ("max_nodes", ..., "pool
   (skerry_memsize)"; "" for SKERRY_LIMIT_NONE). */
const char *skerry_limit_name(skerry_limit l);

void skerry_limits_default(skerry_limits *lim);
/* Bytes skerry_create() needs for these limits; 0 if the limits are invalid. A plan
   within the limits never runs out of a pool of that size (SKERRY_E_NOMEM): the
   sizes of the previous-plan slots, of step 3 and of the native back end's work are
   derived from the modules' layouts for the largest case the limits allow; the map
   region and steps 1-2 are per-item allowances (README, "Memory"). */
size_t skerry_memsize(const skerry_limits *lim);

/* ---- port layer (see skerry_port.h) ----------------------------------- */
struct skerry_port;

/* ---- planner ------------------------------------------------------------ */
typedef struct skerry_planner skerry_planner;

/* Lays a planner out in buf (size bytes, at least skerry_memsize(lim), any
   alignment). port may be NULL (no clock: timings read 0; no log). */
skerry_status skerry_create(const skerry_limits *lim, void *buf, size_t size,
                            const struct skerry_port *port, skerry_planner **out);

/* ---- maps --------------------------------------------------------------- */
typedef struct skerry_point { double north_m, east_m; } skerry_point;

typedef enum skerry_ring_kind {
    SKERRY_RING_BOUNDARY = 0,  /* the outer water boundary; exactly one */
    SKERRY_RING_LAND = 1,      /* a land polygon's outer ring */
    SKERRY_RING_HOLE = 2       /* a hole (enclosed water) in the preceding LAND ring */
} skerry_ring_kind;

typedef struct skerry_ring {
    skerry_ring_kind kind;
    int first;            /* index of its first vertex in skerry_map_desc.pts */
    int count;            /* vertices, the closing one not repeated */
    int source_line;      /* for messages: text line, or 0 */
    int source_feature;   /* for messages: GeoJSON feature index, or -1 */
} skerry_ring;

typedef struct skerry_map_desc {
    const skerry_point *pts;
    int npts;
    const skerry_ring *rings;
    int nrings;
    int has_origin;            /* 1 if lat0/lon0 hold the WGS84 origin of the frame */
    double lat0_deg, lon0_deg;
    const char *source;        /* name used in error messages (file name) */
} skerry_map_desc;

/* What to do with duplicate consecutive vertices: they are always removed
   (repaired) and counted in skerry_map_info.repaired_duplicates. Everything else
   listed in README (too few vertices, non-finite or absurd coordinates,
   self-intersection, zero-area rings, holes outside their shell, rings crossing
   each other or the boundary) is rejected with SKERRY_E_MAP. */
skerry_status skerry_set_map(skerry_planner *p, const skerry_map_desc *map,
                             skerry_error *err);

/* Parses the skerry map text format (docs/map-format.md) from memory. */
skerry_status skerry_load_map_text(skerry_planner *p, const char *text, size_t len,
                                   const char *source, skerry_error *err);

typedef struct skerry_map_info {
    int rings, land_polygons, holes, vertices;
    int repaired_duplicates;
    skerry_point bmin, bmax;   /* bounding box of the boundary */
    int has_origin; double lat0_deg, lon0_deg;
} skerry_map_info;
skerry_status skerry_get_map_info(const skerry_planner *p, skerry_map_info *mi);

/* ---- geo: WGS84 lat/lon <-> the local NED frame (docs/geo.md) ------------ */
/* Equirectangular projection about the origin (lat0, lon0) on a sphere of radius
   SKERRY_EARTH_RADIUS_M: north = R (lat - lat0) pi/180, east = R cos(lat0)
   (lon - lon0) pi/180. Degrees in, metres out and back. SKERRY_E_ARG for a NULL
   pointer, a non-finite number, |lat| > 90 or |lon| > 180, or |lat0| >= 89.9. The
   map variants use the origin of a loaded map (skerry_get_map_info); SKERRY_E_ARG
   when it has none. */
#define SKERRY_EARTH_RADIUS_M 6371008.8
skerry_status skerry_geo_to_ned(double lat0_deg, double lon0_deg, double lat_deg,
                                double lon_deg, skerry_point *out);
skerry_status skerry_geo_from_ned(double lat0_deg, double lon0_deg, skerry_point p,
                                  double *lat_deg, double *lon_deg);
skerry_status skerry_map_geo_to_ned(const skerry_map_info *mi, double lat_deg,
                                    double lon_deg, skerry_point *out);
skerry_status skerry_map_geo_from_ned(const skerry_map_info *mi, skerry_point p,
                                      double *lat_deg, double *lon_deg);

/* Point classification against the loaded map: 1 in water (inside the boundary and
   outside all land) and at least clearance_m from land and boundary, 0 otherwise. */
int skerry_point_is_free(const skerry_planner *p, skerry_point q, double clearance_m);

/* ---- settings ----------------------------------------------------------- */
typedef enum skerry_roadmap_kind {
    SKERRY_ROADMAP_VORONOI = 0,
    SKERRY_ROADMAP_GRID = 1,
    SKERRY_ROADMAP_PLUGIN = 2    /* settings.roadmap_builder (skerry_stage.h); in
                                    settings.roadmap only together with a builder */
} skerry_roadmap_kind;

/* The step-3 back end's options in one struct (skerry_settings.backend_options).
   A field left 0 (NULL) takes the 0.1 field of skerry_settings named beside it, so
   code written for 0.1 keeps working; a non-zero field here wins. */
/* Longest text of back-end option lines (ipopt_options, backend_options.
   extra_options) a plan accepts, bytes without the terminating 0; longer is
   SKERRY_E_ARG (the pool holds a copy: skerry_memsize counts this much). */
#define SKERRY_OPTIONS_MAX 4096
typedef struct skerry_backend_options {
    int max_iter;               /* iteration cap, 1 .. 1000000; 0: ipopt_max_iter */
    int print_level;            /* back-end print level, 0 .. 12; 0: verbose */
    int lbfgs;                  /* 1: L-BFGS instead of the exact Hessian; 0: lbfgs */
    const char *extra_options;  /* "name value" lines set after skerry's own defaults
                                   (as ipopt_options); NULL: ipopt_options */
} skerry_backend_options;

typedef struct skerry_settings {
    skerry_roadmap_kind roadmap;  /* default VORONOI; a roadmap_builder overrides it */
    double dd_m;                  /* generator spacing / grid cell (default 100 m) */
    double clearance_m;           /* safety clearance between the hull footprint and land
                                     (default 20 m); the reference point keeps
                                     clearance_m + half the hull diagonal, also for the
                                     start/goal checks */
    int steps;                    /* run steps 1..steps (1, 2 or 3; default 3) */
    double u_nom_mps;             /* nominal speed for t_max = L/U (default 5 m/s;
                                     at most 0.8 of the vessel's u_max_mps, so that a
                                     slower vessel's default t_max is reachable) */
    double t_max_s;               /* fixed final time; <= 0: L/u_nom (default 0) */
    int intervals;                /* shooting intervals; <= 0: about 5 s each (default 0) */
    double budget_s;              /* wall-clock budget of a plan call; <= 0: none (default 10) */
    int project_warmstart;        /* Gauss-Newton projection before Ipopt (default 1) */
    int lbfgs;                    /* 1: L-BFGS instead of the exact Hessian (default 0) */
    double K_e;                   /* energy weight (default 1) */
    double K_t_W;                 /* turn-rate weight, W (default 5000) */
    double sigma_r_rad;           /* turn-rate scale (default 1.5 deg/s) */
    int goal_heading_set;         /* 1 if goal.psi_rad is imposed */
    int verbose;                  /* Ipopt print level when > 0 (default 0) */
    int ipopt_max_iter;           /* default 300 */
    const struct skerry_vessel *vessel;   /* NULL: the built-in Telemetron class */
    const struct skerry_roadmap_builder *roadmap_builder; /* NULL: built-in by kind */
    const struct skerry_nlp_backend *backend; /* NULL: the default back end (Ipopt
                                                  on hosts, the native one on bare
                                                  metal); skerry_nlp_backend_native()
                                                  or _ipopt() select one */
    int initial_guess;            /* step-3 initial point: 0 the step-2 warm start
                                     (default), 1 a naive straight line from start to
                                     goal at constant speed L/t_max (for comparison;
                                     same corridors, t_max and N, built around the
                                     warm start, so the NLP is the same; the
                                     projection follows project_warmstart; a failed
                                     solve still falls back to the warm start) */
    int node_bounds_only;         /* 1: the state bounds u in [u_min, u_max], |v| <= v_max,
                                     |r| <= r_max imposed at the shooting nodes only
                                     (for comparison); 0 (default): also at every RK4
                                     substep point inside the intervals, so that an
                                     optimum does not leave them between the nodes */
    const char *ipopt_options;    /* extra options of the built-in Ipopt back end in step
                                     3: "name value" lines ('#' starts a comment), set
                                     after skerry's own warm-start defaults
                                     (docs/benchmarks.md, "Step 3 on Ipopt"), so they
                                     override them; NULL (default):
                                     none. skerry_ipopt_check_options() checks them;
                                     an option Ipopt rejects makes the plan
                                     SKERRY_E_BACKEND. Must outlive the plan call. */
    /* the step-1 search (src/astar.c, src/bridge.c) */
    int search;                   /* skerry_search_kind (default SKERRY_SEARCH_BEST) */
    int roadmap_bridges;          /* Voronoi roadmap: 1 bridges over its breaks (chain
                                     ends linked by clear segments within 2 dd;
                                     default), 0 the roadmap as built (the seed's) */
    skerry_backend_options backend_options;  /* the step-3 back end's options (default
                                     all 0: the 0.1 fields above apply) */
    int roadmap_straits;          /* Voronoi roadmap: 1 strait nodes where a strait
                                     narrower than dd drops every Voronoi vertex in it
                                     (at the widest point of each Delaunay edge across
                                     the strait, on its medial axis; default),
                                     0 the seed's roadmap */
} skerry_settings;

/* Step-1 search on the roadmap. ASTAR: shortest walk along roadmap edges (the
   seed's). THETA: any-angle (Lazy Theta*: a node may take its parent's parent as
   parent when the straight segment keeps the clearance). BEST: A* on the roadmap
   without its strait nodes (the seed's path, when roadmap_straits added any), A* and
   Theta* on the roadmap, and with roadmap_bridges also on the bridged roadmap; of
   candidates that pass every island on the same side only the first is kept; with
   one homotopy class left its first candidate is the path (the seed's A* path), else
   the first candidate of each class is refined as step 2 does and the one with the
   shortest refined route is kept (step 1 then costs up to five refinements more).
   Grid and plug-in roadmaps: as on Voronoi, without bridges. */
typedef enum skerry_search_kind {
    SKERRY_SEARCH_ASTAR = 0, SKERRY_SEARCH_THETA = 1, SKERRY_SEARCH_BEST = 2
} skerry_search_kind;

void skerry_settings_default(skerry_settings *s);

/* ---- plan ---------------------------------------------------------------- */
typedef struct skerry_pose {
    double north_m, east_m, psi_rad;    /* position and heading */
    double u_mps, v_mps, r_radps;       /* body velocities (0: at rest) */
} skerry_pose;

typedef struct skerry_sample {
    double t_s, north_m, east_m, psi_rad, u_mps, v_mps, r_radps, X_N, N_Nm;
} skerry_sample;

typedef struct skerry_result {
    /* all pointers point into the planner's pool; valid until the next plan call */
    int n_roadmap_path;   const skerry_point *roadmap_path;  /* A* path, step 1 */
    int n_refined_path;   const skerry_point *refined_path;  /* step 2 */
    int n_warmstart;      const skerry_sample *warmstart;    /* step 2, shooting grid */
    int n_trajectory;     const skerry_sample *trajectory;   /* step 3: the solution at
                             every RK4 substep (N*S + 1 samples); SKERRY_W_WARMSTART_ONLY:
                             the warm start; none for errors and SKERRY_E_VERIFY */
} skerry_result;

typedef struct skerry_info {
    skerry_status status;
    const char *status_text;
    /* step 1 */
    int roadmap_kind;   /* skerry_roadmap_kind (SKERRY_ROADMAP_PLUGIN for a builder) */
    int roadmap_nodes; int roadmap_edges; int generators;
    double roadmap_ms; double roadmap_length_m;
    /* step 2 */
    double refine_ms; double refined_length_m; double warmstart_cost;
    /* step 3 */
    double ocp_ms; double callback_ms; double project_ms; int project_iterations;
    int iterations; int solver_status; const char *solver_status_text;
    double objective;   /* J = integral of K_e F_e + K_t F_t (smoothed abs), of the
                           returned trajectory */
    double energy_J;    /* integral of |X u| + |N r| dt, exact abs, J */
    double t_max_s; int intervals;
    /* verification */
    int verified;       /* 1: the returned trajectory passed the verification */
    double min_clearance_m; /* hull footprint to land, m (-1: not measured) */
    double goal_error_m;    /* simulated end position to goal, m (-1: not measured) */
    double max_defect;      /* max NLP dynamics defect of the returned point */
    const char *nlp_backend;  /* step 3's back end: "ipopt", "native" or "plug-in" */
    size_t nlp_work_bytes;    /* pool bytes the back end used as work memory (native) */
    /* totals */
    double total_ms;
    size_t memory_bytes;  /* high-water of the caller's buffer during this call:
                             planner struct + map region + plan work */
    char capacity_limit[48];  /* which limit ran out, for SKERRY_E_CAPACITY (for
                                 SKERRY_E_NOMEM: "pool (skerry_memsize)"): the name
                                 of info.limit, skerry_limit_name() */
    skerry_limit limit;       /* the same limit as an enum (SKERRY_LIMIT_NONE if none) */
    /* the start and goal states, replanning */
    int start_manoeuvre;  /* how the warm start leaves the start state: 0 none needed
                             (already along the route), 1 a turn on the spot (at rest),
                             2 an arc within the yaw-rate limit (underway), 3 braking
                             straight ahead to rest and a turn on the spot */
    double t_min_s;       /* the shortest t_max the warm start flies within the
                             vessel's limits (0: not computed) */
    int t_max_raised;     /* 1: t_max = L / u_nom was too short for the vessel and was
                             raised to 1.1 t_min_s */
    char detail[256];     /* for SKERRY_E_START, SKERRY_E_GOAL, a too short t_max and a
                             vessel whose full-thrust surge acceleration exceeds 2 g
                             (SKERRY_E_ARG): the reason in words and numbers; "" else */
    int replan;           /* skerry_replan_path of the call (0 for skerry_plan) */
    char replan_reason[96];  /* SKERRY_REPLAN_FULL: why the previous plan did not apply */
    double replan_t_s;    /* clock time the returned trajectory starts at (0 for
                             skerry_plan; t_s for skerry_replan) */
    double previous_tail_energy_J;  /* skerry_replan: the previous solution's energy
                             from t_s to its end (-1: no previous plan) */
    double start_clearance_m;  /* a warm replan from a start inside settings.clearance_m
                             of land (in water, with at least 1 m to spare: a vessel
                             pushed into the band): the start's own clearance, m, which
                             replaces clearance_m until relaxed_until_s (verified then
                             means: never closer to land than the start until then, the
                             full clearance after it); -1: the start keeps the full
                             clearance (the normal case) */
    double relaxed_until_s;  /* clock time the relaxed start clearance ends (0: none) */
    /* the budget (settings.budget_s) covers the whole call: steps 1-2, the corridors,
       the NLP set-up, the projection, the solve, the verification and the fallback.
       It is checked between them, inside their long loops, and before each against
       a prediction of its cost, so a phase that cannot finish in what is left is not
       started. When the budget or the cancel hook ends a plan, budget_note says in
       which phase and why (e.g. "budget ended in step 3: solver (predicted 1200 ms,
       left 31 ms)"); "" otherwise. The per-phase times above (roadmap_ms,
       refine_ms, project_ms, ocp_ms, callback_ms, verify_ms) say where it went. */
    char budget_note[96];
    double verify_ms;     /* verification and fallback checks of step 3, ms */
    /* Step 3's fallback: any returned trajectory, whatever the status, starts at the
       start state, keeps the vessel's state and input bounds and the clearance, and
       has a finite energy. When the solver's point is not usable and the warm start
       fails one of these, no trajectory is returned and fallback_text says which
       (e.g. "the warm start breaks the vessel's input bounds"); "" otherwise. */
    const char *fallback_text;
    /* step-1 search */
    int roadmap_bridges;  /* bridges added to the Voronoi roadmap (settings
                             roadmap_bridges), 0 when none */
    int search_used;      /* the search whose path was kept: SKERRY_SEARCH_ASTAR or
                             SKERRY_SEARCH_THETA (BEST picks one of them) */
    int search_bridged;   /* 1: that path uses the bridged roadmap */
    int search_candidates;  /* BEST: candidate paths refined in step 1 (one per
                               homotopy class; 0 when all were in one class) */
    int roadmap_strait_nodes;  /* strait nodes in the Voronoi roadmap (settings
                                  roadmap_straits), 0 when none */
} skerry_info;

skerry_status skerry_plan(skerry_planner *p, const skerry_pose *start,
                          const skerry_pose *goal, const skerry_settings *s,
                          skerry_result *res, skerry_info *info);

/* Limits and pool fitted to one request: runs steps 1-2 of (start, goal, s) on the
   map loaded in p (as a plan call with steps <= 2: the last call's results are gone,
   the previous plan for skerry_replan stays) and lowers each limit of p to what this
   plan needs: map vertices and rings to the map's, generators and roadmap nodes to
   those the roadmap needs (built-in roadmaps), max_intervals to the warm-start grid's
   and step 3's need (max_path stays: the refinement's buffers follow it). *fitted
   gets those limits and *bytes = skerry_memsize(fitted): a planner created with them
   in a buffer of *bytes plans this request as p does, with the same result. The
   plan's status when steps 1-2 do not succeed (*bytes = 0). */
skerry_status skerry_memsize_for(skerry_planner *p, const skerry_pose *start,
                                 const skerry_pose *goal, const skerry_settings *s,
                                 skerry_limits *fitted, size_t *bytes);

/* ---- replanning --------------------------------------------------------------
   An autopilot asks again while underway: skerry_replan plans from the vessel's
   current state at clock time t_s on the previous plan's clock (the clock whose
   0 is the start of the first skerry_plan of the chain; a replan's trajectory has
   t_s from t_s on, and the next replan counts on the same clock).

   The previous plan is the last call (plan or replan) that returned a verified
   step-3 trajectory (SKERRY_OK or SKERRY_W_BUDGET); it lives in the pool in a slot
   of its own (skerry_memsize counts two), so it survives the reset of the work area
   and stays intact when a later call fails or gets bad input.

   Warm path (info->replan = SKERRY_REPLAN_WARM): the previous solution from t_s to
   its end time, time-shifted onto a new grid of about the same interval length, is
   the initial point; corridors are built around it; x(0) is the current state; the
   end time stays the previous one unless settings.t_max_s > 0 asks for
   t_s + t_max_s; steps 1 and 2 do not run. It applies when there is a previous
   plan on the same map, vessel, clearance, cost weights and goal (position, heading
   mod 2 pi, arrival speed), t_s lies inside it with at least two of its intervals
   left, and the current state is within 100 m, 60 deg and 2 m/s of the previous
   solution's state at t_s. Otherwise, or when the warm solve does not verify, a full
   plan from the current state (info->replan = SKERRY_REPLAN_FULL, the reason in
   info->replan_reason). Bad input (SKERRY_E_ARG, a t_s that is not finite) changes
   nothing. */
typedef enum skerry_replan_path {
    SKERRY_REPLAN_NONE = 0,   /* skerry_plan, or a replan that stopped on bad input */
    SKERRY_REPLAN_WARM = 1,   /* from the previous plan's tail */
    SKERRY_REPLAN_FULL = 2    /* a full plan (info->replan_reason says why) */
} skerry_replan_path;

skerry_status skerry_replan(skerry_planner *p, double t_s, const skerry_pose *current,
                            const skerry_pose *goal, const skerry_settings *s,
                            skerry_result *res, skerry_info *info);

/* The state of the previous plan (see above) at clock time t_s, as its trajectory
   flies it (the model driven by its inputs; t_s clamped to its span); *XN_N and
   *N_Nm may be NULL. SKERRY_E_ARG without a previous plan. */
skerry_status skerry_plan_state_at(const skerry_planner *p, double t_s, skerry_pose *out,
                                   double *X_N, double *N_Nm);

/* The roadmap of the last plan call (for pictures): nodes and undirected edges as
   node index pairs; pointers into the pool, valid until the next plan call. Before
   any plan call (or after a failed one that built none): SKERRY_OK, 0 nodes. */
skerry_status skerry_get_roadmap(const skerry_planner *p, const skerry_point **nodes,
                                 int *n_nodes, const int **edges, int *n_edges);

/* The loaded map's rings (for pictures and tools): vertex array and rings, in the
   planner's normalised orientation. */
skerry_status skerry_get_map(const skerry_planner *p, skerry_map_desc *out);

#ifdef __cplusplus
}
#endif
#endif
