/* SPDX-License-Identifier: BSD-3-Clause */
/* plan_cli outputs: atomic files, CSV, GeoJSON in lon/lat, JSON summary. */
#define _XOPEN_SOURCE 700  /* realpath, lstat */
#include "output.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- atomic output files ---------------------------------------------------- */
int out_open(out_file *o, const char *path, char *err, size_t errcap)
{
    memset(o, 0, sizeof *o);
    if (strcmp(path, "-") == 0) {
        o->f = stdout;
        o->is_stdout = 1;
        snprintf(o->path, sizeof o->path, "%s", "(stdout)");
        return 0;
    }
    if (strlen(path) >= sizeof o->path) {
        snprintf(err, errcap, "%.60s...: output path too long", path);
        return -1;
    }
    snprintf(o->path, sizeof o->path, "%s", path);
    {
        struct stat sb;
        if (lstat(path, &sb) == 0 && S_ISLNK(sb.st_mode)) {
            /* a symlink: replace its target, not the link */
            char *real = realpath(path, NULL);
            if (real && strlen(real) < sizeof o->path) snprintf(o->path, sizeof o->path, "%s", real);
            free(real);
        }
        if (stat(o->path, &sb) == 0) {
            if (S_ISDIR(sb.st_mode)) {
                snprintf(err, errcap, "%s: is a directory", path);
                return -1;
            }
            if (!S_ISREG(sb.st_mode)) {
                /* a device or a pipe (/dev/null, /dev/stdout, a FIFO): write to it
                   directly; renaming over it would replace the device */
                o->f = fopen(o->path, "wb");
                if (!o->f) {
                    snprintf(err, errcap, "%s: cannot open: %s", path, strerror(errno));
                    return -1;
                }
                o->is_direct = 1;
                return 0;
            }
        }
    }
    snprintf(o->tmp, sizeof o->tmp, "%s.tmp", o->path);
    o->f = fopen(o->tmp, "wb");
    if (!o->f) {
        snprintf(err, errcap, "%s: cannot create: %s", o->tmp, strerror(errno));
        return -1;
    }
    return 0;
}

int out_commit(out_file *o, char *err, size_t errcap)
{
    int bad;
    if (!o->f) {
        snprintf(err, errcap, "%s: not open", o->path);
        return -1;
    }
    if (o->is_stdout) {
        bad = fflush(stdout) != 0 || ferror(stdout);
        o->f = NULL;
        if (bad) {
            snprintf(err, errcap, "stdout: write error");
            return -1;
        }
        return 0;
    }
    bad = ferror(o->f);
    if (fclose(o->f) != 0) bad = 1;
    o->f = NULL;
    if (o->is_direct) {
        if (bad) {
            snprintf(err, errcap, "%s: write error", o->path);
            return -1;
        }
        return 0;
    }
    if (bad) {
        snprintf(err, errcap, "%s: write error (disk full?)", o->tmp);
        remove(o->tmp);
        return -1;
    }
    if (rename(o->tmp, o->path) != 0) {
        snprintf(err, errcap, "%s: cannot rename to %s: %s", o->tmp, o->path,
                 strerror(errno));
        remove(o->tmp);
        return -1;
    }
    return 0;
}

void out_abort(out_file *o)
{
    if (!o->f) return;
    if (o->is_stdout) {
        fflush(stdout);
    } else if (o->is_direct) {
        fclose(o->f);
    } else {
        fclose(o->f);
        remove(o->tmp);
    }
    o->f = NULL;
}

/* ---- CSV ---------------------------------------------------------------------- */
int out_write_csv(FILE *f, const skerry_sample *s, int n)
{
    return out_write_csv_ll(f, s, n, NULL, NULL);
}

int out_write_csv_ll(FILE *f, const skerry_sample *s, int n, out_inverse_fn inv, void *ctx)
{
    int i;
    fprintf(f, "t,north,east,heading,u,v,r,X,N%s\n", inv ? ",lat,lon" : "");
    for (i = 0; i < n; i++) {
        const skerry_sample *q = &s[i];
        fprintf(f, "%.6f,%.4f,%.4f,%.8f,%.6f,%.6f,%.8f,%.3f,%.3f", q->t_s, q->north_m,
                q->east_m, q->psi_rad, q->u_mps, q->v_mps, q->r_radps, q->X_N, q->N_Nm);
        if (inv) {
            double lat, lon;
            inv(ctx, q->north_m, q->east_m, &lat, &lon);
            fprintf(f, ",%.9f,%.9f", lat, lon);
        }
        fputc('\n', f);
    }
    return ferror(f) ? -1 : 0;
}

/* ---- JSON writer ------------------------------------------------------------- */
void jw_init(json_w *w, FILE *f)
{
    memset(w, 0, sizeof *w);
    w->f = f;
}

void jw_string(FILE *f, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    fputc('"', f);
    for (; *p; p++) {
        unsigned c = *p;
        switch (c) {
        case '"': fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\n': fputs("\\n", f); break;
        case '\r': fputs("\\r", f); break;
        case '\t': fputs("\\t", f); break;
        case '\b': fputs("\\b", f); break;
        case '\f': fputs("\\f", f); break;
        default:
            if (c < 0x20 || c == 0x7f) fprintf(f, "\\u%04x", c);
            else fputc((int)c, f);  /* UTF-8 bytes pass through */
        }
    }
    fputc('"', f);
}

static void jw_indent(json_w *w)
{
    int i;
    fputc('\n', w->f);
    for (i = 0; i < w->depth; i++) fputs("  ", w->f);
}

/* Separator, indentation and key for the next member. */
static void jw_member(json_w *w, const char *key)
{
    if (w->depth > 0) {
        if (w->count[w->depth - 1]++ > 0) fputc(',', w->f);
        jw_indent(w);
        if (key && !w->is_array[w->depth - 1]) {
            jw_string(w->f, key);
            fputs(": ", w->f);
        }
    }
}

static void jw_open(json_w *w, const char *key, int array)
{
    jw_member(w, key);
    fputc(array ? '[' : '{', w->f);
    if (w->depth >= JW_MAX_DEPTH) {
        w->error = 1;
        return;
    }
    w->is_array[w->depth] = array;
    w->count[w->depth] = 0;
    w->depth++;
}

void jw_obj(json_w *w, const char *key) { jw_open(w, key, 0); }
void jw_arr(json_w *w, const char *key) { jw_open(w, key, 1); }

void jw_end(json_w *w)
{
    int arr, had;
    if (w->depth <= 0) {
        w->error = 1;
        return;
    }
    w->depth--;
    arr = w->is_array[w->depth];
    had = w->count[w->depth] > 0;
    if (had) jw_indent(w);
    fputc(arr ? ']' : '}', w->f);
    if (w->depth == 0) fputc('\n', w->f);
}

void jw_num(json_w *w, const char *key, double v)
{
    jw_member(w, key);
    if (!isfinite(v)) {
        fputs("null", w->f);
    } else if (v == floor(v) && fabs(v) < 1e15) {
        fprintf(w->f, "%.0f", v);
    } else {
        fprintf(w->f, "%.10g", v);
    }
}

void jw_int(json_w *w, const char *key, long v)
{
    jw_member(w, key);
    fprintf(w->f, "%ld", v);
}

void jw_str(json_w *w, const char *key, const char *v)
{
    jw_member(w, key);
    if (v) jw_string(w->f, v);
    else fputs("null", w->f);
}

void jw_bool(json_w *w, const char *key, int v)
{
    jw_member(w, key);
    fputs(v ? "true" : "false", w->f);
}

void jw_null(json_w *w, const char *key)
{
    jw_member(w, key);
    fputs("null", w->f);
}

/* ---- GeoJSON -------------------------------------------------------------------- */
static void geo_coord(FILE *f, const out_geo_input *in, double n, double e)
{
    double lat = 0.0, lon = 0.0;
    in->inv(in->inv_ctx, n, e, &lat, &lon);
    fprintf(f, "[%.8f,%.8f]", lon, lat);
}

static void geo_begin(FILE *f, int *nfeat, const char *name, const char *desc)
{
    fputs(*nfeat ? ",\n" : "\n", f);
    (*nfeat)++;
    fputs("{\"type\":\"Feature\",\"properties\":{\"name\":", f);
    jw_string(f, name);
    fputs(",\"description\":", f);
    jw_string(f, desc);
}

static void geo_points(FILE *f, int *nfeat, const out_geo_input *in, const char *name,
                       const char *desc, const skerry_point *p, int n)
{
    int i;
    if (n < 2 || !p) return;
    geo_begin(f, nfeat, name, desc);
    fprintf(f, ",\"points\":%d},\"geometry\":{\"type\":\"LineString\",\"coordinates\":[", n);
    for (i = 0; i < n; i++) {
        if (i) fputc(',', f);
        geo_coord(f, in, p[i].north_m, p[i].east_m);
    }
    fputs("]}}", f);
}

static void geo_samples(FILE *f, int *nfeat, const out_geo_input *in, const char *name,
                        const char *desc, const skerry_sample *s, int n, int with_status)
{
    int i;
    if (n < 2 || !s) return;
    geo_begin(f, nfeat, name, desc);
    fprintf(f, ",\"points\":%d,\"duration_s\":%.3f", n, s[n - 1].t_s - s[0].t_s);
    if (with_status) {
        fputs(",\"status\":", f);
        jw_string(f, in->status ? in->status : "unknown");
        if (isfinite(in->energy_J)) fprintf(f, ",\"energy_J\":%.6g", in->energy_J);
    }
    fputs(",\"times_s\":[", f);   /* the time of each vertex, s from the start */
    for (i = 0; i < n; i++) fprintf(f, "%s%.3f", i ? "," : "", s[i].t_s);
    fprintf(f, "],\"start_heading_deg\":%.3f", s[0].psi_rad * 180.0 / 3.14159265358979323846);
    fputs("},\"geometry\":{\"type\":\"LineString\",\"coordinates\":[", f);
    for (i = 0; i < n; i++) {
        if (i) fputc(',', f);
        geo_coord(f, in, s[i].north_m, s[i].east_m);
    }
    fputs("]}}", f);
}

static void geo_pose(FILE *f, int *nfeat, const out_geo_input *in, const char *name,
                     const char *desc, const skerry_pose *p)
{
    geo_begin(f, nfeat, name, desc);
    fprintf(f, ",\"north_m\":%.3f,\"east_m\":%.3f,\"heading_deg\":%.3f},"
               "\"geometry\":{\"type\":\"Point\",\"coordinates\":",
            p->north_m, p->east_m, p->psi_rad * 180.0 / 3.14159265358979323846);
    geo_coord(f, in, p->north_m, p->east_m);
    fputs("}}", f);
}

int out_write_geojson(FILE *f, const out_geo_input *in)
{
    const skerry_result *r = in->res;
    int nfeat = 0;
    fputs("{\"type\":\"FeatureCollection\",\"features\":[", f);
    geo_samples(f, &nfeat, in, "trajectory", "optimised trajectory (step 3, or the "
                "fallback named by status)", r->trajectory, r->n_trajectory, 1);
    geo_samples(f, &nfeat, in, "warm_start", "warm-start trajectory (step 2)",
                r->warmstart, r->n_warmstart, 0);
    geo_points(f, &nfeat, in, "refined_path", "refined path (step 2)", r->refined_path,
               r->n_refined_path);
    geo_points(f, &nfeat, in, "roadmap_path", "roadmap A* path (step 1)", r->roadmap_path,
               r->n_roadmap_path);
    geo_pose(f, &nfeat, in, "start", "start", &in->start);
    geo_pose(f, &nfeat, in, "goal", "goal", &in->goal);
    fputs("\n]}\n", f);
    return ferror(f) ? -1 : 0;
}

/* ---- summary ------------------------------------------------------------------------ */
const char *out_status_token(skerry_status s)
{
    switch (s) {
    case SKERRY_OK: return "ok";
    case SKERRY_W_BUDGET: return "budget";
    case SKERRY_W_WARMSTART_ONLY: return "warmstart_only";
    case SKERRY_E_ARG: return "bad_argument";
    case SKERRY_E_NOMEM: return "nomem";
    case SKERRY_E_CAPACITY: return "capacity";
    case SKERRY_E_PARSE: return "map_parse";
    case SKERRY_E_MAP: return "map_invalid";
    case SKERRY_E_NOMAP: return "no_map";
    case SKERRY_E_BACKEND: return "backend";
    case SKERRY_E_INTERNAL: return "internal";
    case SKERRY_E_START: return "start_invalid";
    case SKERRY_E_GOAL: return "goal_invalid";
    case SKERRY_E_NOPATH: return "no_path";
    case SKERRY_E_VERIFY: return "verify_failed";
    case SKERRY_E_BUDGET: return "budget_exhausted";
    case SKERRY_E_CANCELLED: return "cancelled";
    }
    return "unknown";
}

/* The JSON summary's status_code: the status numbers of skerry 0.1 (0 ok, 1 nomem,
   ... 14 verify_failed), kept as they were when the enum took signed values. */
long out_status_code(skerry_status s)
{
    switch (s) {
    case SKERRY_OK: return 0;
    case SKERRY_E_NOMEM: return 1;
    case SKERRY_E_CAPACITY: return 2;
    case SKERRY_E_ARG: return 3;
    case SKERRY_E_PARSE: return 4;
    case SKERRY_E_MAP: return 5;
    case SKERRY_E_START: return 6;
    case SKERRY_E_GOAL: return 7;
    case SKERRY_E_NOPATH: return 8;
    case SKERRY_E_NOMAP: return 9;
    case SKERRY_E_BACKEND: return 10;
    case SKERRY_E_INTERNAL: return 11;
    case SKERRY_W_WARMSTART_ONLY: return 12;
    case SKERRY_W_BUDGET: return 13;
    case SKERRY_E_VERIFY: return 14;
    case SKERRY_E_BUDGET: return 15;
    case SKERRY_E_CANCELLED: return 16;
    }
    return -1;
}

static void jw_pose(json_w *w, const char *key, const skerry_pose *p, int heading)
{
    jw_obj(w, key);
    jw_num(w, "north_m", p->north_m);
    jw_num(w, "east_m", p->east_m);
    if (heading) jw_num(w, "heading_deg", p->psi_rad * 180.0 / 3.14159265358979323846);
    else jw_null(w, "heading_deg");
    jw_end(w);
}

int out_write_summary(FILE *f, const out_summary *s)
{
    const skerry_info *in = s->info;
    const skerry_settings *st = s->settings;
    int steps = st->steps;
    /* a step's object is null when the step did not run (not asked for, or an earlier
       step failed) */
    int ran2 = steps >= 2 && s->n_roadmap_path > 0;
    int ran3 = steps >= 3 && s->n_warmstart > 0;
    json_w w;
    jw_init(&w, f);
    jw_obj(&w, NULL);
    jw_str(&w, "status", s->status);
    jw_str(&w, "status_text", s->status_text);
    jw_int(&w, "status_code", out_status_code(in->status));
    jw_int(&w, "status_value", (long)in->status);
    jw_int(&w, "exit_code", s->exit_code);
    jw_str(&w, "skerry_version", SKERRY_VERSION_STRING);
    jw_str(&w, "map_file", s->map_file);
    jw_str(&w, "map_name", s->map_name);
    jw_str(&w, "scenario", s->scenario);
    if (s->map) {
        jw_obj(&w, "map");
        jw_int(&w, "rings", s->map->rings);
        jw_int(&w, "land_polygons", s->map->land_polygons);
        jw_int(&w, "holes", s->map->holes);
        jw_int(&w, "vertices", s->map->vertices);
        jw_int(&w, "repaired_duplicates", s->map->repaired_duplicates);
        jw_end(&w);
    } else {
        jw_null(&w, "map");
    }
    jw_pose(&w, "start", &s->start, 1);
    jw_pose(&w, "goal", &s->goal, s->goal_heading_set);
    jw_obj(&w, "settings");
    jw_str(&w, "roadmap", st->roadmap == SKERRY_ROADMAP_GRID ? "grid" : "voronoi");
    jw_num(&w, "dd_m", st->dd_m);
    jw_num(&w, "clearance_m", st->clearance_m);
    jw_int(&w, "steps", st->steps);
    jw_num(&w, "t_max_s", st->t_max_s > 0 ? st->t_max_s : NAN);
    jw_int(&w, "intervals", st->intervals);
    jw_num(&w, "budget_s", st->budget_s);
    jw_num(&w, "u_nom_mps", st->u_nom_mps);
    jw_str(&w, "vessel", s->vessel_name);
    jw_str(&w, "ipopt_options", st->ipopt_options);   /* null: none */
    jw_end(&w);

    jw_obj(&w, "roadmap");
    jw_str(&w, "kind", in->roadmap_kind == SKERRY_ROADMAP_GRID ? "grid"
                       : in->roadmap_kind == SKERRY_ROADMAP_PLUGIN ? "plugin" : "voronoi");
    jw_int(&w, "nodes", in->roadmap_nodes);
    jw_int(&w, "edges", in->roadmap_edges);
    jw_int(&w, "generators", in->generators);
    jw_num(&w, "time_ms", in->roadmap_ms);
    jw_num(&w, "length_m", s->n_roadmap_path >= 2 ? in->roadmap_length_m : NAN);
    jw_int(&w, "path_points", s->n_roadmap_path);
    jw_str(&w, "search", in->search_used == SKERRY_SEARCH_THETA ? "theta" : "astar");
    jw_int(&w, "search_bridged", in->search_bridged);
    jw_int(&w, "search_candidates", in->search_candidates);
    jw_int(&w, "bridges", in->roadmap_bridges);
    jw_int(&w, "strait_nodes", in->roadmap_strait_nodes);
    jw_end(&w);

    if (ran2) {
        jw_obj(&w, "refine");
        jw_num(&w, "time_ms", in->refine_ms);
        jw_num(&w, "length_m", s->n_refined_path >= 2 ? in->refined_length_m : NAN);
        jw_int(&w, "path_points", s->n_refined_path);
        jw_num(&w, "warmstart_cost", s->n_warmstart > 0 ? in->warmstart_cost : NAN);
        jw_int(&w, "warmstart_points", s->n_warmstart);
        jw_end(&w);
    } else {
        jw_null(&w, "refine");
    }

    if (ran3) {
        jw_obj(&w, "ocp");
        jw_num(&w, "time_ms", in->ocp_ms);
        jw_int(&w, "iterations", in->iterations);
        jw_int(&w, "solver_status", in->solver_status);
        jw_str(&w, "solver_status_text", in->solver_status_text);
        jw_num(&w, "callback_ms", in->callback_ms);
        jw_num(&w, "project_ms", in->project_ms);
        jw_int(&w, "project_iterations", in->project_iterations);
        jw_num(&w, "max_defect", in->max_defect);
        jw_num(&w, "verify_ms", in->verify_ms);
        if (in->nlp_backend) jw_str(&w, "backend", in->nlp_backend);
        else jw_null(&w, "backend");
        jw_num(&w, "backend_work_bytes", (double)in->nlp_work_bytes);
        jw_end(&w);
    } else {
        jw_null(&w, "ocp");
    }
    /* where the budget (or the cancel hook) ended the plan; "" when it did not */
    jw_str(&w, "budget_note", in->budget_note);
    /* why the warm start was not returned when step 3 fell back on it; "" otherwise */
    jw_str(&w, "fallback_text", in->fallback_text ? in->fallback_text : "");

    jw_num(&w, "total_ms", in->total_ms);
    jw_num(&w, "energy_J", s->n_trajectory > 0 ? in->energy_J : NAN);
    jw_num(&w, "objective", ran3 ? in->objective : NAN);
    jw_num(&w, "t_max_s", in->t_max_s > 0 ? in->t_max_s : NAN);
    jw_int(&w, "intervals", in->intervals);
    jw_bool(&w, "verified", in->verified);
    jw_num(&w, "min_clearance_m", in->verified || s->n_trajectory > 0 ? in->min_clearance_m
                                                                       : NAN);
    jw_num(&w, "goal_error_m", in->verified || s->n_trajectory > 0 ? in->goal_error_m : NAN);
    jw_num(&w, "memory_bytes", (double)in->memory_bytes);
    jw_num(&w, "pool_bytes", s->limits_pool_bytes);
    if (in->capacity_limit[0]) jw_str(&w, "capacity_limit", in->capacity_limit);
    if (s->limits) {
        jw_obj(&w, "limits");
        jw_int(&w, "max_map_vertices", s->limits->max_map_vertices);
        jw_int(&w, "max_map_rings", s->limits->max_map_rings);
        jw_int(&w, "max_generators", s->limits->max_generators);
        jw_int(&w, "max_nodes", s->limits->max_nodes);
        jw_int(&w, "max_path", s->limits->max_path);
        jw_int(&w, "max_intervals", s->limits->max_intervals);
        jw_end(&w);
    }
    jw_int(&w, "trajectory_points", s->n_trajectory);
    /* the start and goal states (appended) */
    jw_obj(&w, "start_velocity");
    jw_num(&w, "u_mps", s->start.u_mps);
    jw_num(&w, "v_mps", s->start.v_mps);
    jw_num(&w, "r_degps", s->start.r_radps * 180.0 / 3.14159265358979323846);
    jw_end(&w);
    jw_num(&w, "goal_speed_mps", s->goal.u_mps);
    jw_str(&w, "start_manoeuvre", in->start_manoeuvre == 1 ? "turn"
                                  : in->start_manoeuvre == 2 ? "arc"
                                  : in->start_manoeuvre == 3 ? "brake_turn" : "none");
    jw_num(&w, "t_min_s", in->t_min_s > 0 ? in->t_min_s : NAN);
    jw_str(&w, "detail", in->detail);
    if (s->replan) {
        const out_replan *r = s->replan;
        const skerry_info *ri = r->info;
        jw_obj(&w, "replan");
        jw_num(&w, "at_s", r->at_s);
        jw_num(&w, "offset_north_m", r->offset[0]);
        jw_num(&w, "offset_east_m", r->offset[1]);
        jw_num(&w, "offset_heading_deg", r->offset[2]);
        jw_str(&w, "status", r->status);
        jw_bool(&w, "warm", ri->replan == 1);
        jw_str(&w, "path", ri->replan == 1 ? "warm" : ri->replan == 2 ? "full" : "none");
        jw_str(&w, "reason", ri->replan_reason);
        jw_str(&w, "detail", ri->detail);
        jw_num(&w, "time_ms", ri->total_ms);
        jw_num(&w, "ocp_ms", ri->ocp_ms);
        jw_int(&w, "iterations", ri->iterations);
        jw_bool(&w, "verified", ri->verified);
        jw_num(&w, "energy_J", r->n_trajectory > 0 ? ri->energy_J : NAN);
        jw_num(&w, "previous_tail_energy_J", ri->previous_tail_energy_J);
        jw_num(&w, "t_end_s", ri->replan_t_s + ri->t_max_s);
        jw_int(&w, "intervals", ri->intervals);
        jw_num(&w, "min_clearance_m", r->n_trajectory > 0 ? ri->min_clearance_m : NAN);
        jw_num(&w, "start_clearance_m", ri->start_clearance_m >= 0 ? ri->start_clearance_m : NAN);
        jw_num(&w, "relaxed_until_s", ri->start_clearance_m >= 0 ? ri->relaxed_until_s : NAN);
        jw_int(&w, "trajectory_points", r->n_trajectory);
        jw_end(&w);
    } else {
        jw_null(&w, "replan");
    }
    if (s->extra) s->extra(&w, s->extra_ctx);
    jw_end(&w);
    return (ferror(f) || w.error) ? -1 : 0;
}
