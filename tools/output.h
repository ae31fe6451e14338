/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * plan_cli outputs: atomic output files, the trajectory CSV, the GeoJSON of the
 * trajectory and paths in lon/lat, and a small hand-written JSON writer used for
 * the run summary. Tools code: uses stdio, may use the heap.
 */
#ifndef SKERRY_TOOLS_OUTPUT_H
#define SKERRY_TOOLS_OUTPUT_H

#include <stdio.h>
#include "skerry.h"

/* ---- atomic output files -----------------------------------------------
 * out_open() opens PATH.tmp (or stdout when path is "-"); out_commit() checks for
 * write errors, closes and renames PATH.tmp to PATH; out_abort() closes and removes
 * PATH.tmp. So a file at PATH is always complete. A symlink is followed (its target
 * is replaced); an existing device or pipe (/dev/null, a FIFO) is written in place.
 * Both return 0 on success, -1 with a one-line reason in err. */
typedef struct out_file {
    FILE *f;
    int is_stdout;
    int is_direct;     /* an existing device or pipe: written in place, not renamed */
    char path[1024];
    char tmp[1040];
} out_file;

int out_open(out_file *o, const char *path, char *err, size_t errcap);
int out_commit(out_file *o, char *err, size_t errcap);
void out_abort(out_file *o);

/* ---- CSV ----------------------------------------------------------------
 * Header "t,north,east,heading,u,v,r,X,N"; units s, m, m, rad (continuous, not
 * wrapped), m/s, m/s, rad/s, N, N m. Returns 0, or -1 on a write error. */
int out_write_csv(FILE *f, const skerry_sample *s, int n);
/* The same with two more columns "lat,lon" (degrees, WGS84) from inv when inv is not
   NULL (out_write_csv is this with inv NULL). */
typedef void (*out_inverse_fn)(void *ctx, double north_m, double east_m,
                               double *lat_deg, double *lon_deg);
int out_write_csv_ll(FILE *f, const skerry_sample *s, int n, out_inverse_fn inv,
                     void *ctx);

/* ---- GeoJSON ------------------------------------------------------------
 * inv(ctx, north_m, east_m, &lat_deg, &lon_deg): the map's inverse projection. */

typedef struct out_geo_input {
    const skerry_result *res;
    skerry_pose start, goal;
    const char *status;          /* short status token for the trajectory's properties */
    double energy_J, t_max_s;
    out_inverse_fn inv; void *inv_ctx;
} out_geo_input;

/* A FeatureCollection: LineStrings "trajectory", "roadmap_path", "refined_path",
   "warm_start" (each only when present) and Points "start", "goal", coordinates
   [lon, lat] (RFC 7946). The two trajectories carry "times_s" (the time of each vertex,
   s) and "start_heading_deg"; start and goal carry "heading_deg". Returns 0, or -1 on
   a write error. */
int out_write_geojson(FILE *f, const out_geo_input *in);

/* ---- a minimal JSON writer -------------------------------------------------
 * Keys and strings are escaped (quotes, backslash, control characters as \u00XX);
 * non-finite numbers are written as null. Nesting up to JW_MAX_DEPTH. */
#define JW_MAX_DEPTH 16
typedef struct json_w {
    FILE *f;
    int depth;
    int count[JW_MAX_DEPTH];  /* members written at each level */
    int is_array[JW_MAX_DEPTH];
    int error;                /* set on overflow of the depth */
} json_w;

void jw_init(json_w *w, FILE *f);
void jw_string(FILE *f, const char *s);          /* a quoted, escaped string */
void jw_obj(json_w *w, const char *key);         /* key NULL at top level / in arrays */
void jw_arr(json_w *w, const char *key);
void jw_end(json_w *w);                          /* closes the innermost obj/arr */
void jw_num(json_w *w, const char *key, double v);
void jw_int(json_w *w, const char *key, long v);
void jw_str(json_w *w, const char *key, const char *v);  /* v NULL: null */
void jw_bool(json_w *w, const char *key, int v);
void jw_null(json_w *w, const char *key);

/* ---- the run summary --------------------------------------------------------- */
typedef struct out_summary {
    const skerry_info *info;
    const skerry_settings *settings;
    const char *status;          /* short token, e.g. "ok", "warmstart_only" */
    const char *status_text;
    int exit_code;
    const char *map_file; const char *map_name; const char *scenario;
    const skerry_map_info *map;  /* may be NULL */
    skerry_pose start, goal;
    int goal_heading_set;
    const char *vessel_name;
    double limits_pool_bytes;    /* size of the pool given to skerry_create() */
    const skerry_limits *limits;
    int n_trajectory, n_warmstart, n_roadmap_path, n_refined_path;
    /* --- appended: the replan of plan_cli --replan-at (NULL: none asked) --- */
    const struct out_replan *replan;
    /* optional: writes more members into the top-level object before it is closed
       (NULL: none) */
    void (*extra)(json_w *w, const void *ctx); const void *extra_ctx;
} out_summary;

/* plan_cli --replan-at: the JSON "replan" object */
typedef struct out_replan {
    double at_s;                 /* clock time of the replan, s */
    double offset[3];            /* disturbance added: m, m, deg */
    const skerry_info *info;     /* the replan call's info */
    const char *status;          /* its status token */
    int n_trajectory;
} out_replan;

/* Writes the summary object documented in README ("## plan_cli"). "refine" and "ocp"
   are null when their step did not run (not asked for, or an earlier step failed).
   Returns 0, or -1 on a write error. */
int out_write_summary(FILE *f, const out_summary *s);

/* The short token for a status ("ok", "no_path", "warmstart_only", ...). */
const char *out_status_token(skerry_status s);
/* status_code of the JSON summary: the status numbers of skerry 0.1 (0..14). */
long out_status_code(skerry_status s);

#endif
