/* SPDX-License-Identifier: BSD-3-Clause */
/* One budget over the whole plan call, the port's cancel hook, honest fallbacks and
   solver fault injection, on a 2 km square map with one island.

   Whatever ends a plan (the budget, the cancel hook, an injected solver fault, an
   iteration cap), the status must say what was returned, and every returned
   trajectory is checked here against the request, independently of the planner:
   it starts at the requested start state, every sample keeps the vessel's state and
   input bounds, the times increase and the energy (trapezoid of |X u| + |N r|) is
   finite. Documented outcomes (skerry.h, src/planner_step3.c):
     budget ran out before anything usable        SKERRY_E_BUDGET, no trajectory,
                                                   info.budget_note says where
     cancel hook said stop                        SKERRY_E_CANCELLED, no trajectory
     solver fault / NaN / cap, point not verified  the warm start (W_WARMSTART_ONLY)
                                                   if it passes its check, else
                                                   E_VERIFY with info.fallback_text
     iteration cap or budget, point verified      SKERRY_W_BUDGET */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <cmocka.h>
#include "skerry.h"
#include "skerry_port.h"
#include "skerry_stage.h"

static const char island_map[] =
    "skerry-map 1\n"
    "boundary 4\n0 0\n2000 0\n2000 2000\n0 2000\n"
    "land 4\n800 800\n1200 800\n1200 1200\n800 1200\n";

typedef struct tp { unsigned char *buf; skerry_planner *p; skerry_port port; } tp;

/* The limits of these tests (the island map, up to max_intervals intervals); the
   fields not named keep skerry_limits_default's values. */
static void island_limits(skerry_limits *lim, int max_intervals)
{
    skerry_limits_default(lim);
    lim->max_map_vertices = 256;
    lim->max_map_rings = 16;
    lim->max_generators = 2048;
    lim->max_nodes = 8192;
    lim->max_path = 512;
    lim->max_intervals = max_intervals;
}

/* Lays the planner out in t->buf again with t->port as it is now (skerry_create
   copies the port, so a test that changes the clock or the cancel hook reopens) and
   loads the island map. */
static void tp_reopen(tp *t, int max_intervals)
{
    skerry_limits lim;
    skerry_error e;
    island_limits(&lim, max_intervals);
    assert_int_equal(skerry_create(&lim, t->buf, skerry_memsize(&lim), &t->port, &t->p),
                     SKERRY_OK);
    skerry_error_clear(&e);
    assert_int_equal(skerry_load_map_text(t->p, island_map, sizeof island_map - 1, "island", &e),
                     SKERRY_OK);
}

static void tp_open(tp *t, int max_intervals)
{
    skerry_limits lim;
    island_limits(&lim, max_intervals);
    t->buf = malloc(skerry_memsize(&lim));
    assert_non_null(t->buf);
    skerry_port_posix(&t->port, SKERRY_LOG_ERROR);
    tp_reopen(t, max_intervals);
}

static void tp_close(tp *t) { free(t->buf); }

static skerry_pose pose(double n, double e, double hdg_deg)
{
    skerry_pose q;
    memset(&q, 0, sizeof q);
    q.north_m = n; q.east_m = e; q.psi_rad = hdg_deg * 3.14159265358979323846 / 180.0;
    return q;
}

static int within(double x, double lo, double hi)
{
    double tl = 1e-3 * (fabs(lo) > 1.0 ? fabs(lo) : 1.0), th = 1e-3 * (fabs(hi) > 1.0 ? fabs(hi) : 1.0);
    return x >= lo - tl && x <= hi + th;
}

/* The request-side check of a result (see the file comment), against the bounds of
   the vessel vp the plan was asked for (NULL: the built-in Telemetron class). */
static void check_honest_v(skerry_status st, const skerry_result *r, const skerry_info *in,
                           const skerry_pose *a, const skerry_vessel_params *vp)
{
    skerry_vessel_params v;
    double E = 0.0, d;
    int k;
    int usable = st == SKERRY_OK || st == SKERRY_W_BUDGET || st == SKERRY_W_WARMSTART_ONLY;
    assert_int_equal(in->status, st);
    if (!usable) {
        assert_int_equal(r->n_trajectory, 0);
        assert_null(r->trajectory);
        return;
    }
    assert_true(r->n_trajectory >= 2);
    if (st == SKERRY_OK || st == SKERRY_W_BUDGET) assert_int_equal(in->verified, 1);
    if (st == SKERRY_W_WARMSTART_ONLY) assert_int_equal(in->verified, 0);
    if (vp) v = *vp;
    else skerry_vessel_telemetron(&v);
    d = r->trajectory[0].psi_rad - a->psi_rad;
    d -= 6.283185307179586 * floor(d / 6.283185307179586 + 0.5);
    assert_true(hypot(r->trajectory[0].north_m - a->north_m,
                      r->trajectory[0].east_m - a->east_m) <= 0.5);
    assert_true(fabs(d) <= 0.01);
    assert_true(fabs(r->trajectory[0].u_mps - a->u_mps) <= 0.05);
    assert_true(fabs(r->trajectory[0].v_mps - a->v_mps) <= 0.05);
    assert_true(fabs(r->trajectory[0].r_radps - a->r_radps) <= 0.005);
    for (k = 0; k < r->n_trajectory; k++) {
        const skerry_sample *q = &r->trajectory[k];
        assert_true(within(q->u_mps, v.u_min_mps, v.u_max_mps));
        assert_true(within(q->v_mps, -v.v_max_mps, v.v_max_mps));
        assert_true(within(q->r_radps, -v.r_max_radps, v.r_max_radps));
        assert_true(within(q->X_N, v.X_min_N, v.X_max_N));
        assert_true(within(q->N_Nm, v.N_min_Nm, v.N_max_Nm));
        if (k > 0) {
            const skerry_sample *p = &r->trajectory[k - 1];
            assert_true(q->t_s > p->t_s);
            E += 0.5 * (q->t_s - p->t_s) * (fabs(p->X_N * p->u_mps) + fabs(p->N_Nm * p->r_radps) +
                                           fabs(q->X_N * q->u_mps) + fabs(q->N_Nm * q->r_radps));
        }
    }
    assert_true(E - E == 0.0);
    assert_true(in->energy_J - in->energy_J == 0.0);
}

static void check_honest(skerry_status st, const skerry_result *r, const skerry_info *in,
                         const skerry_pose *a)
{
    check_honest_v(st, r, in, a, NULL);
}

/* ---- the cancel hook -------------------------------------------------------------- */
typedef struct cancel_after { int calls, after; } cancel_after;
static int cancel_after_fn(void *ctx)
{
    cancel_after *c = ctx;
    return c->calls++ >= c->after;
}

static void cancel_hook_stops_the_plan_at_once_and_later(void **state)
{
    tp t;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    cancel_after ca;
    skerry_status st;
    int after, polls;
    (void)state;
    tp_open(&t, 512);
    skerry_settings_default(&s);
    s.budget_s = 0.0;     /* no wall clock: only the hook stops it (a loaded machine) */
    /* how many polls a whole plan makes (the hook never says stop) */
    ca.calls = 0; ca.after = 1 << 30;
    t.p = NULL;
    t.port.cancel = cancel_after_fn; t.port.cancel_ctx = &ca;
    tp_reopen(&t, 512);
    st = skerry_plan(t.p, &a, &g, &s, &r, &in);
    assert_int_equal(st, SKERRY_OK);
    polls = ca.calls;
    assert_true(polls >= 6);   /* between the steps and phases, and in the solver */
    /* stop at the k-th poll, for every k: cancelled, nothing returned, note says so */
    for (after = 0; after < polls; after = after < 4 ? after + 1 : after * 3) {
        ca.calls = 0; ca.after = after;
        st = skerry_plan(t.p, &a, &g, &s, &r, &in);
        assert_int_equal(st, SKERRY_E_CANCELLED);
        assert_int_equal(r.n_trajectory, 0);
        assert_non_null(strstr(in.budget_note, "cancelled in "));
        check_honest(st, &r, &in, &a);
    }
    tp_close(&t);
}

/* The cancel hook is read inside the long loops of every step, not only between
   the steps: stopping at the k-th read, for every k up to the solver, stops the plan
   in the loop that read it (the note names it) with SKERRY_E_CANCELLED and nothing
   returned. Generators every 10 m make the Delaunay, Voronoi and A* loops long
   enough for several reads; the grid roadmap reads it once per row. */
static void cancel_lands_inside_the_long_loops(void **state)
{
    static const char *const loops[] = {
        "cancelled in the Delaunay triangulation", "cancelled in the Voronoi roadmap",
        "cancelled in the A* search", "cancelled in the corridors",
        "cancelled in the NLP set-up", "cancelled in the grid roadmap"
    };
    enum { NLOOPS = sizeof loops / sizeof loops[0] };
    int seen[NLOOPS] = { 0 };
    tp t;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    cancel_after ca;
    skerry_status st;
    int after, k, kind;
    (void)state;
    tp_open(&t, 512);
    t.port.cancel = cancel_after_fn; t.port.cancel_ctx = &ca;
    tp_reopen(&t, 512);
    for (kind = 0; kind < 2; kind++) {
        skerry_settings_default(&s);
        s.budget_s = 0.0;
        s.roadmap = kind == 0 ? SKERRY_ROADMAP_VORONOI : SKERRY_ROADMAP_GRID;
        s.dd_m = kind == 0 ? 10.0 : 25.0;
        for (after = 0; after < 100000; after++) {
            ca.calls = 0; ca.after = after;
            st = skerry_plan(t.p, &a, &g, &s, &r, &in);
            if (st != SKERRY_E_CANCELLED) break;      /* the hook was read fewer times */
            assert_int_equal(ca.calls, after + 1);    /* the first "stop" ends the call */
            assert_int_equal(r.n_trajectory, 0);
            check_honest(st, &r, &in, &a);
            for (k = 0; k < NLOOPS; k++)
                if (strstr(in.budget_note, loops[k])) seen[k]++;
            if (strstr(in.budget_note, "step 3: solver")) break;
        }
        assert_true(after > 3);
    }
    for (k = 0; k < NLOOPS; k++) {
        if (!seen[k]) print_message("never stopped in: %s\n", loops[k]);
        assert_true(seen[k] > 0);
    }
    tp_close(&t);
}

/* A supervisor thread raises a flag while a long plan runs. The plan's solver
   waits at its 2nd iteration until the supervisor has raised the flag (a back end
   that wraps Ipopt's iteration callback), so the cancel lands inside the solve
   whatever the machine's load: no sleep, no timing. */
typedef struct flag {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int raised, solving;
    int (*orig_it)(void *, int, double, double, double, const double *);
} flag;
static flag *sup_flag;    /* the test's flag, for the wrapped iteration callback */
static int flag_read(void *ctx)
{
    flag *f = ctx;
    int v;
    pthread_mutex_lock(&f->mu);
    v = f->raised;
    pthread_mutex_unlock(&f->mu);
    return v;
}
static void *supervisor(void *ctx)
{
    flag *f = ctx;
    pthread_mutex_lock(&f->mu);
    while (!f->solving) pthread_cond_wait(&f->cv, &f->mu);
    f->raised = 1;
    pthread_cond_broadcast(&f->cv);
    pthread_mutex_unlock(&f->mu);
    return NULL;
}
static int sup_it(void *c, int it, double o, double p, double d, const double *w)
{
    flag *f = sup_flag;
    if (it == 2) {
        pthread_mutex_lock(&f->mu);
        f->solving = 1;
        pthread_cond_broadcast(&f->cv);
        while (!f->raised) pthread_cond_wait(&f->cv, &f->mu);
        pthread_mutex_unlock(&f->mu);
    }
    return f->orig_it ? f->orig_it(c, it, o, p, d, w) : 0;
}
static skerry_status sup_solve(void *ctx, skerry_nlp_problem *prob,
                               const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    const struct skerry_nlp_backend *ip = skerry_nlp_backend_ipopt();
    skerry_nlp_problem q = *prob;
    sup_flag = ctx;
    sup_flag->orig_it = prob->on_iteration;
    q.on_iteration = sup_it;
    return ip->solve(ip->ctx, &q, opt, res);
}

static void supervisor_thread_cancels_a_long_plan(void **state)
{
    tp t;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    pthread_t th;
    flag f;
    struct skerry_nlp_backend be;
    skerry_status st;
    (void)state;
    tp_open(&t, 4096);
    skerry_settings_default(&s);
    s.intervals = 400;    /* a solve of many iterations */
    s.budget_s = 0.0;     /* no budget: only the supervisor can stop it */
    pthread_mutex_init(&f.mu, NULL);
    pthread_cond_init(&f.cv, NULL);
    f.raised = 0; f.solving = 0; f.orig_it = NULL;
    be.solve = sup_solve; be.ctx = &f;
    s.backend = &be;
    t.port.cancel = flag_read; t.port.cancel_ctx = &f;
    tp_reopen(&t, 4096);
    assert_int_equal(pthread_create(&th, NULL, supervisor, &f), 0);
    st = skerry_plan(t.p, &a, &g, &s, &r, &in);
    pthread_mutex_lock(&f.mu);
    if (!f.solving) { f.solving = -1; pthread_cond_broadcast(&f.cv); }  /* never got there */
    pthread_mutex_unlock(&f.mu);
    pthread_join(th, NULL);
    assert_int_equal(f.solving, 1);
    assert_int_equal(st, SKERRY_E_CANCELLED);
    assert_non_null(strstr(in.budget_note, "cancelled in step 3"));
    assert_true(in.iterations <= 3);     /* it stopped at the next iteration */
    check_honest(st, &r, &in, &a);
    pthread_cond_destroy(&f.cv);
    pthread_mutex_destroy(&f.mu);
    tp_close(&t);
}

/* ---- the budget with a fake clock: every cut-off point ------------------------------ */
typedef struct fake_clock { double t, dt; } fake_clock;
static double fake_now(void *ctx)
{
    fake_clock *c = ctx;
    c->t += c->dt;
    return c->t;
}

static void budget_cut_anywhere_gives_an_honest_status(void **state)
{
    tp t;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    fake_clock fc;
    skerry_status st;
    int reads, k, seen_ok = 0, seen_budget = 0;
    (void)state;
    tp_open(&t, 512);
    /* a clock that advances 1 ms per read: the budget is a count of clock reads, the
       same on every machine */
    t.port.now_s = fake_now;
    t.port.ctx = &fc;
    tp_reopen(&t, 512);
    skerry_settings_default(&s);
    s.budget_s = 0.0;
    fc.t = 0.0; fc.dt = 1e-3;
    st = skerry_plan(t.p, &a, &g, &s, &r, &in);
    assert_int_equal(st, SKERRY_OK);
    reads = (int)(fc.t / fc.dt + 0.5);
    assert_true(reads > 10);
    print_message("a full plan reads the clock %d times\n", reads);
    /* budgets of 0, 1, 2, ... reads, then growing by a quarter, up to the whole plan
       plus 10 s (the phases' cost predictions are in seconds of this clock too) */
    for (k = 0; k <= reads + 10000; k = k < 8 ? k + 1 : k + k / 2) {
        fc.t = 0.0;
        s.budget_s = (k + 0.5) * fc.dt;
        st = skerry_plan(t.p, &a, &g, &s, &r, &in);
        seen_ok += st == SKERRY_OK;
        seen_budget += st == SKERRY_E_BUDGET;
        assert_true(st == SKERRY_OK || st == SKERRY_W_BUDGET || st == SKERRY_W_WARMSTART_ONLY ||
                    st == SKERRY_E_BUDGET || st == SKERRY_E_VERIFY);
        if (st == SKERRY_E_VERIFY) assert_true(in.fallback_text[0] != '\0');
        if (st == SKERRY_E_BUDGET) assert_true(strlen(in.budget_note) > 10);
        if (st != SKERRY_OK && !in.budget_note[0])
            print_message("budget %d reads: status %d, solver %d (%s), fallback '%s'\n", k,
                          (int)st, in.solver_status, in.solver_status_text, in.fallback_text);
        if (st != SKERRY_OK) assert_true(in.budget_note[0] != '\0');
        check_honest(st, &r, &in, &a);
    }
    assert_true(seen_budget > 0);   /* small budgets end the plan */
    assert_true(seen_ok > 0);         /* and a large one does not */
    tp_close(&t);
}

/* The solver is not started when one iteration cannot finish in what is left. */
static void work_that_cannot_finish_is_not_started(void **state)
{
    tp t;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    skerry_status st;
    fake_clock fc;
    (void)state;
    tp_open(&t, 5000);
    /* a clock that advances 1 us per read: steps 1-2 cost next to nothing of the
       budget on any machine, and the solver's prediction (about 2 s for this KKT
       system) is what does not fit */
    fc.t = 0.0; fc.dt = 1e-6;
    t.port.now_s = fake_now;
    t.port.ctx = &fc;
    tp_reopen(&t, 5000);
    skerry_settings_default(&s);
    s.intervals = 5000;    /* a KKT system of about 80 000 rows and columns */
    s.budget_s = 1.0;
    st = skerry_plan(t.p, &a, &g, &s, &r, &in);
    assert_true(fc.t < 0.1);                  /* the fake clock saw little work */
    assert_int_equal(in.iterations, 0);
    assert_int_equal(in.solver_status, -1);   /* the back end never ran */
    assert_non_null(strstr(in.budget_note, "not started: step 3: NLP and solver"));
    assert_true(st == SKERRY_W_WARMSTART_ONLY || st == SKERRY_E_VERIFY);
    check_honest(st, &r, &in, &a);
    tp_close(&t);
}

/* Thrust limits: up to 2 g of full-thrust surge acceleration a limit far above what
   the vessel needs changes nothing (the optimum does not touch it: Ipopt converges,
   the plan verifies, the energy is the real limit's to 1 %), also on a straight
   route from rest, where the warm start's first node is inside its speed ramp.
   Beyond 2 g (SK_VESSEL_MAX_ACCEL_MPS2: not a surface vessel; from about 1e6 N on
   this hull the NLP's first interval ran away, NaN at Ipopt iteration 0) the plan is
   SKERRY_E_ARG before any work, info.detail naming the limit, nothing returned. */
static void thrust_limit_up_to_2g_plans_beyond_is_rejected(void **state)
{
    static const double xmax[] = { 5e4, 7.9e4, 8.0e4, 1e6, 1e12 };
    tp t;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a = pose(200, 200, 45), g = pose(600, 600, 0);   /* straight, from rest */
    skerry_vessel_params vp;
    skerry_vessel ves;
    skerry_status st;
    double E0;
    int k;
    (void)state;
    tp_open(&t, 512);
    skerry_settings_default(&s);
    s.budget_s = 0.0;                  /* not about the wall clock */
    st = skerry_plan(t.p, &a, &g, &s, &r, &in);
    assert_int_equal(st, SKERRY_OK);
    E0 = in.energy_J;
    for (k = 0; k < (int)(sizeof xmax / sizeof xmax[0]); k++) {
        int sane;
        skerry_vessel_telemetron(&vp);
        vp.X_max_N = xmax[k];
        sane = vp.X_max_N <= 20.0 * vp.M[0];
        ves.params = &vp;
        s.vessel = &ves;
        st = skerry_plan(t.p, &a, &g, &s, &r, &in);
        if (sane) {
            assert_int_equal(st, SKERRY_OK);
            assert_int_equal(in.solver_status, 0);
            assert_int_equal(in.verified, 1);
            assert_true(fabs(in.energy_J - E0) <= 0.01 * E0);
        } else {
            assert_int_equal(st, SKERRY_E_ARG);
            assert_non_null(strstr(in.detail, "SK_VESSEL_MAX_ACCEL_MPS2"));
            assert_int_equal(in.iterations, 0);
        }
        check_honest_v(st, &r, &in, &a, &vp);
    }
    /* the braking side too */
    skerry_vessel_telemetron(&vp);
    vp.X_min_N = -1e6;
    st = skerry_plan(t.p, &a, &g, &s, &r, &in);
    assert_int_equal(st, SKERRY_E_ARG);
    assert_non_null(strstr(in.detail, "2 g"));
    tp_close(&t);
}

/* ---- solver faults ------------------------------------------------------------------ */
enum { FAULT_NAN_F, FAULT_NAN_GRAD, FAULT_FAIL_AFTER, FAULT_NONE };
typedef struct fault_be {
    int mode, at, calls;
    skerry_nlp_problem *orig;
} fault_be;

static int fb_f(void *c, const double *w, double *f)
{
    fault_be *b = c;
    int rc = b->orig->f(b->orig->ctx, w, f);
    if (b->mode == FAULT_NAN_F && b->calls++ == b->at) *f = NAN;
    return rc;
}
static int fb_grad(void *c, const double *w, double *g)
{
    fault_be *b = c;
    int rc = b->orig->grad_f(b->orig->ctx, w, g);
    if (b->mode == FAULT_NAN_GRAD && b->calls++ == b->at) g[0] = NAN;
    return rc;
}
static int fb_g(void *c, const double *w, double *gv) { fault_be *b = c; return b->orig->g(b->orig->ctx, w, gv); }
static int fb_js(void *c, int *i, int *j) { fault_be *b = c; return b->orig->jac_structure(b->orig->ctx, i, j); }
static int fb_jv(void *c, const double *w, double *v) { fault_be *b = c; return b->orig->jac_values(b->orig->ctx, w, v); }
static int fb_hs(void *c, int *i, int *j) { fault_be *b = c; return b->orig->hess_structure(b->orig->ctx, i, j); }
static int fb_hv(void *c, const double *w, double s, const double *l, double *v)
{
    fault_be *b = c;
    return b->orig->hess_values(b->orig->ctx, w, s, l, v);
}
static int fb_it(void *c, int it, double o, double p, double d, const double *w)
{
    fault_be *b = c;
    if (b->mode == FAULT_FAIL_AFTER && it >= b->at) return 1;
    return b->orig->on_iteration ? b->orig->on_iteration(b->orig->ctx, it, o, p, d, w) : 0;
}

static skerry_status fault_solve(void *ctx, skerry_nlp_problem *prob,
                                 const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    fault_be *b = ctx;
    const struct skerry_nlp_backend *ip = skerry_nlp_backend_ipopt();
    skerry_nlp_problem q = *prob;
    skerry_status st;
    b->orig = prob;
    b->calls = 0;
    q.ctx = b;
    q.f = fb_f; q.grad_f = fb_grad; q.g = fb_g; q.jac_structure = fb_js; q.jac_values = fb_jv;
    q.hess_structure = fb_hs; q.hess_values = fb_hv; q.on_iteration = fb_it;
    st = ip->solve(ip->ctx, &q, opt, res);
    if (b->mode == FAULT_FAIL_AFTER) {
        /* an Ipopt failure after some iterations: restoration failed */
        res->status = SKERRY_E_BACKEND;
        res->raw_status = -2;
        res->text = "injected: restoration phase failed";
        return SKERRY_E_BACKEND;
    }
    return st;
}

static void solver_faults_map_to_documented_statuses(void **state)
{
    tp t;
    skerry_settings s;
    skerry_result r;
    skerry_info in;
    skerry_pose a = pose(200, 200, 45), g = pose(1800, 1800, 0);
    fault_be fb;
    struct skerry_nlp_backend be;
    skerry_status st;
    int k, cap;
    static const int ats[] = { 0, 4 };
    (void)state;
    tp_open(&t, 512);
    skerry_settings_default(&s);
    s.budget_s = 0.0;     /* faults, not the wall clock, end these plans */
    be.solve = fault_solve; be.ctx = &fb;
    s.backend = &be;
    for (k = 0; k < 2; k++) {
        /* NaN objective at evaluation k: Ipopt stops (invalid number) or backs off */
        fb.mode = FAULT_NAN_F; fb.at = ats[k];
        st = skerry_plan(t.p, &a, &g, &s, &r, &in);
        assert_true(st == SKERRY_OK || st == SKERRY_W_WARMSTART_ONLY || st == SKERRY_E_VERIFY);
        if (in.solver_status == -13) assert_int_not_equal(st, SKERRY_OK);
        check_honest(st, &r, &in, &a);
        /* NaN gradient */
        fb.mode = FAULT_NAN_GRAD; fb.at = ats[k];
        st = skerry_plan(t.p, &a, &g, &s, &r, &in);
        assert_true(st == SKERRY_OK || st == SKERRY_W_WARMSTART_ONLY || st == SKERRY_E_VERIFY);
        check_honest(st, &r, &in, &a);
        /* an Ipopt failure after ats[k] iterations: never OK, never a trajectory that is
           not the verified fallback */
        fb.mode = FAULT_FAIL_AFTER; fb.at = ats[k];
        st = skerry_plan(t.p, &a, &g, &s, &r, &in);
        assert_true(st == SKERRY_W_WARMSTART_ONLY || st == SKERRY_E_VERIFY);
        assert_int_equal(in.solver_status, -2);
        if (st == SKERRY_E_VERIFY) assert_true(in.fallback_text[0] != '\0');
        check_honest(st, &r, &in, &a);
    }
    /* iteration caps: Ipopt's -1 is a budget-like stop; a verified point is W_BUDGET */
    s.backend = NULL;
    for (cap = 1; cap <= 25; cap = cap * 3 + 2) {
        s.ipopt_max_iter = cap;
        st = skerry_plan(t.p, &a, &g, &s, &r, &in);
        if (in.solver_status == -1) {
            assert_true(st == SKERRY_W_BUDGET || st == SKERRY_W_WARMSTART_ONLY ||
                        st == SKERRY_E_VERIFY);
            assert_true(in.iterations <= cap);
        } else {
            assert_int_equal(st, SKERRY_OK);
        }
        check_honest(st, &r, &in, &a);
    }
    tp_close(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cancel_hook_stops_the_plan_at_once_and_later),
        cmocka_unit_test(cancel_lands_inside_the_long_loops),
        cmocka_unit_test(supervisor_thread_cancels_a_long_plan),
        cmocka_unit_test(budget_cut_anywhere_gives_an_honest_status),
        cmocka_unit_test(work_that_cannot_finish_is_not_started),
        cmocka_unit_test(thrust_limit_up_to_2g_plans_beyond_is_rejected),
        cmocka_unit_test(solver_faults_map_to_documented_statuses),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
