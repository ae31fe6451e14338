/* SPDX-License-Identifier: BSD-3-Clause */
/* Planners in threads (see mtplan.h). */
#define _POSIX_C_SOURCE 200809L
#include "mtplan.h"
#include "trajcheck.h"
#include "skerry_port.h"
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MT_FNV_OFFSET 1469598103934665603ULL
#define MT_FNV_PRIME 1099511628211ULL

static unsigned long long fnv(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *b = p;
    size_t i;
    for (i = 0; i < n; i++) { h ^= b[i]; h *= MT_FNV_PRIME; }
    return h;
}

void mt_fingerprint(skerry_status st, const skerry_result *r, const skerry_info *in,
                    mt_result *o)
{
    unsigned long long h = MT_FNV_OFFSET;
    memset(o, 0, sizeof *o);
    o->status = st;
    o->n_trajectory = r->n_trajectory;
    o->iterations = in->iterations;
    o->verified = in->verified;
    o->energy_J = in->energy_J;
    o->total_ms = in->total_ms;
    o->traj_hash = r->n_trajectory > 0
        ? fnv(MT_FNV_OFFSET, r->trajectory, sizeof *r->trajectory * (size_t)r->n_trajectory)
        : 0;
    o->warm_hash = r->n_warmstart > 0
        ? fnv(MT_FNV_OFFSET, r->warmstart, sizeof *r->warmstart * (size_t)r->n_warmstart)
        : 0;
    h = fnv(h, &in->status, sizeof in->status);
    h = fnv(h, &in->iterations, sizeof in->iterations);
    h = fnv(h, &in->solver_status, sizeof in->solver_status);
    h = fnv(h, &in->objective, sizeof in->objective);
    h = fnv(h, &in->energy_J, sizeof in->energy_J);
    h = fnv(h, &in->verified, sizeof in->verified);
    h = fnv(h, &in->min_clearance_m, sizeof in->min_clearance_m);
    h = fnv(h, &in->goal_error_m, sizeof in->goal_error_m);
    h = fnv(h, &in->max_defect, sizeof in->max_defect);
    h = fnv(h, &in->roadmap_nodes, sizeof in->roadmap_nodes);
    h = fnv(h, &in->refined_length_m, sizeof in->refined_length_m);
    h = fnv(h, &in->memory_bytes, sizeof in->memory_bytes);
    o->info_hash = h;
}

int mt_same(const mt_result *a, const mt_result *b)
{
    return a->status == b->status && a->n_trajectory == b->n_trajectory &&
           a->traj_hash == b->traj_hash && a->warm_hash == b->warm_hash &&
           a->info_hash == b->info_hash;
}

int mt_random_cases(const skerry_map_desc *map, double clearance_m, double margin_m,
                    double dmin_m, double dmax_m, unsigned seed, mt_case *out, int n)
{
    skerry_limits lim;
    skerry_planner *p = NULL;
    skerry_error e;
    void *buf;
    size_t sz;
    double bmin[2] = { 1e300, 1e300 }, bmax[2] = { -1e300, -1e300 };
    unsigned long long st = 0x9e3779b97f4a7c15ULL ^ seed;
    int i, got = 0;
    long draws;
    skerry_limits_default(&lim);
    lim.max_intervals = 0;
    sz = skerry_memsize(&lim);
    buf = malloc(sz);
    if (!buf) return 0;
    skerry_error_clear(&e);
    if (skerry_create(&lim, buf, sz, NULL, &p) != SKERRY_OK ||
        skerry_set_map(p, map, &e) != SKERRY_OK) {
        free(buf);
        return 0;
    }
    for (i = 0; i < map->npts; i++) {
        const skerry_point *q = &map->pts[i];
        if (q->north_m < bmin[0]) bmin[0] = q->north_m;
        if (q->north_m > bmax[0]) bmax[0] = q->north_m;
        if (q->east_m < bmin[1]) bmin[1] = q->east_m;
        if (q->east_m > bmax[1]) bmax[1] = q->east_m;
    }
    for (draws = 0; got < n && draws < 100000; draws++) {
        double r[5];
        skerry_point a, b;
        double d;
        int k;
        for (k = 0; k < 5; k++) {   /* xorshift64* */
            st ^= st >> 12; st ^= st << 25; st ^= st >> 27;
            r[k] = (double)((st * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
        }
        a.north_m = bmin[0] + r[0] * (bmax[0] - bmin[0]);
        a.east_m = bmin[1] + r[1] * (bmax[1] - bmin[1]);
        b.north_m = bmin[0] + r[2] * (bmax[0] - bmin[0]);
        b.east_m = bmin[1] + r[3] * (bmax[1] - bmin[1]);
        d = (a.north_m - b.north_m) * (a.north_m - b.north_m) +
            (a.east_m - b.east_m) * (a.east_m - b.east_m);
        if (d < dmin_m * dmin_m || d > dmax_m * dmax_m) continue;
        if (!skerry_point_is_free(p, a, clearance_m + margin_m) ||
            !skerry_point_is_free(p, b, clearance_m + margin_m))
            continue;
        memset(&out[got], 0, sizeof out[got]);
        out[got].start.north_m = a.north_m;
        out[got].start.east_m = a.east_m;
        out[got].start.psi_rad = 6.283185307179586 * r[4];
        out[got].goal.north_m = b.north_m;
        out[got].goal.east_m = b.east_m;
        got++;
    }
    free(buf);
    return got;
}

typedef struct mt_thread {
    const skerry_map_desc *map;
    const skerry_limits *lim;
    const skerry_settings *s;
    const mt_case *cases;
    int ncases, t, per_thread;
    mt_result *out;
    pthread_barrier_t *bar;
    int failed;
    char err[160];
} mt_thread;

/* A planner in a fresh heap buffer with the map loaded; NULL and err on failure. */
static skerry_planner *new_planner(const skerry_map_desc *map, const skerry_limits *lim,
                                   skerry_port *port, void **buf, char *err, size_t cap)
{
    skerry_limits l;
    skerry_planner *p = NULL;
    skerry_error e;
    size_t sz;
    if (lim) l = *lim; else skerry_limits_default(&l);
    sz = skerry_memsize(&l);
    *buf = sz ? malloc(sz) : NULL;
    if (!*buf) { snprintf(err, cap, "cannot allocate a %zu byte pool", sz); return NULL; }
    skerry_port_posix(port, SKERRY_LOG_ERROR);
    skerry_error_clear(&e);
    if (skerry_create(&l, *buf, sz, port, &p) != SKERRY_OK) {
        snprintf(err, cap, "skerry_create failed");
        free(*buf); *buf = NULL;
        return NULL;
    }
    if (skerry_set_map(p, map, &e) != SKERRY_OK) {
        snprintf(err, cap, "skerry_set_map: %s", e.msg);
        free(*buf); *buf = NULL;
        return NULL;
    }
    return p;
}

static void *thread_main(void *arg)
{
    mt_thread *th = arg;
    skerry_port port;
    void *buf = NULL;
    skerry_planner *p = new_planner(th->map, th->lim, &port, &buf, th->err, sizeof th->err);
    int j;
    if (!p) th->failed = 1;
    (void)pthread_barrier_wait(th->bar);
    if (!p) return NULL;
    for (j = 0; j < th->per_thread; j++) {
        const mt_case *c = &th->cases[(th->t * th->per_thread + j) % th->ncases];
        skerry_result r;
        skerry_info in;
        skerry_status st = skerry_plan(p, &c->start, &c->goal, th->s, &r, &in);
        mt_fingerprint(st, &r, &in, &th->out[th->t * th->per_thread + j]);
        th->out[th->t * th->per_thread + j].outside =
            trajcheck(&r, &c->start, th->s->vessel ? th->s->vessel->params : NULL, NULL, 0);
    }
    free(buf);
    return NULL;
}

int mt_run(const skerry_map_desc *map, const skerry_limits *lim, const skerry_settings *s,
           const mt_case *cases, int ncases, int nthreads, int per_thread,
           mt_result *out, char *err, size_t errcap)
{
    mt_thread *th;
    pthread_t *tid;
    pthread_barrier_t bar;
    int t, started = 0, rc = 0;
    if (nthreads < 1 || per_thread < 1 || ncases < 1) {
        snprintf(err, errcap, "mt_run: nothing to do");
        return -1;
    }
    th = calloc((size_t)nthreads, sizeof *th);
    tid = calloc((size_t)nthreads, sizeof *tid);
    if (!th || !tid || pthread_barrier_init(&bar, NULL, (unsigned)nthreads) != 0) {
        free(th); free(tid);
        snprintf(err, errcap, "mt_run: cannot set up %d threads", nthreads);
        return -1;
    }
    for (t = 0; t < nthreads; t++) {
        th[t].map = map; th[t].lim = lim; th[t].s = s; th[t].cases = cases;
        th[t].ncases = ncases; th[t].t = t; th[t].per_thread = per_thread;
        th[t].out = out; th[t].bar = &bar;
    }
    for (t = 0; t < nthreads; t++) {
        if (pthread_create(&tid[t], NULL, thread_main, &th[t]) != 0) break;
        started++;
    }
    if (started < nthreads) {
        /* the barrier would never open: cannot happen after a partial start unless the
           system is out of threads; report it (threads already started stay blocked,
           so end the process from the caller) */
        snprintf(err, errcap, "mt_run: pthread_create failed after %d threads", started);
        return -1;
    }
    for (t = 0; t < nthreads; t++) pthread_join(tid[t], NULL);
    for (t = 0; t < nthreads; t++)
        if (th[t].failed) {
            snprintf(err, errcap, "thread %d: %s", t, th[t].err);
            rc = -1;
            break;
        }
    pthread_barrier_destroy(&bar);
    free(th);
    free(tid);
    return rc;
}

int mt_serial(const skerry_map_desc *map, const skerry_limits *lim,
              const skerry_settings *s, const mt_case *cases, int ncases,
              mt_result *out, char *err, size_t errcap)
{
    skerry_port port;
    void *buf = NULL;
    skerry_planner *p = new_planner(map, lim, &port, &buf, err, errcap);
    int i;
    if (!p) return -1;
    for (i = 0; i < ncases; i++) {
        skerry_result r;
        skerry_info in;
        skerry_status st = skerry_plan(p, &cases[i].start, &cases[i].goal, s, &r, &in);
        mt_fingerprint(st, &r, &in, &out[i]);
        out[i].outside = trajcheck(&r, &cases[i].start, s->vessel ? s->vessel->params : NULL,
                                   NULL, 0);
    }
    free(buf);
    return 0;
}
