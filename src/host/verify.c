/* SPDX-License-Identifier: BSD-3-Clause */
/* Verification: fine simulation + hull-footprint clearance (analytic and libccd GJK
   on swept hulls). See verify.h. */
#include <math.h>
#include <string.h>
#include <ccd/ccd.h>
#include "verify.h"
#include "nlp.h"
#include "common.h"
#include "vessel.h"

#define VF_PRISM_HALF_Z 0.5     /* thin prism extrusion for the 3D GJK, m */
#define VF_GJK_MAX_ITER 100
#define VF_NGON 32              /* vertices of the polygon inscribed in the clearance disc */

void sk_verify_options_default(sk_verify_options *o)
{
    if (!o) return;
    o->dt_fine_s = 0.05;
    o->clear_tol_m = 0.5;
    o->goal_tol_m = 5.0;
    o->bound_tol = 1e-3;
    o->max_path_step_m = 1.0;
    o->mode = SK_VERIFY_PER_INTERVAL;
    o->gap_pos_m = 0.5;
    o->gap_psi_rad = 0.01;
    o->gap_vel_mps = 0.05;
    o->gap_r_radps = 0.005;
    o->budget = NULL;
}

/* ---- geometry --------------------------------------------------------------- */
typedef struct vf_pose { double t, n, e, psi; } vf_pose;

static void footprint(const skerry_vessel_params *p, const vf_pose *q, sk_vec2 c[4])
{
    static const double sx[4] = { 1.0, 1.0, -1.0, -1.0 };
    static const double sy[4] = { 1.0, -1.0, -1.0, 1.0 };
    double cs = cos(q->psi), sn = sin(q->psi);
    int k;
    for (k = 0; k < 4; k++) {
        double xb = 0.5 * p->length_m * sx[k], yb = 0.5 * p->beam_m * sy[k];
        c[k] = sk_v2(q->n + cs * xb - sn * yb, q->e + sn * xb + cs * yb);
    }
}

static double point_box_dist2(sk_vec2 q, double hx, double hy)
{
    double dx = fabs(q.x) - hx, dy = fabs(q.y) - hy;
    if (dx < 0.0) dx = 0.0;
    if (dy < 0.0) dy = 0.0;
    return dx * dx + dy * dy;
}

/* 1 if segment [a,b] meets the box [-hx,hx] x [-hy,hy] (Liang-Barsky). */
static int seg_meets_box(sk_vec2 a, sk_vec2 b, double hx, double hy)
{
    double t0 = 0.0, t1 = 1.0, d[2], o[2], h[2];
    int k;
    d[0] = b.x - a.x; d[1] = b.y - a.y; o[0] = a.x; o[1] = a.y; h[0] = hx; h[1] = hy;
    for (k = 0; k < 2; k++) {
        if (d[k] == 0.0) {
            if (o[k] < -h[k] || o[k] > h[k]) return 0;
        } else {
            double ta = (-h[k] - o[k]) / d[k], tb = (h[k] - o[k]) / d[k];
            if (ta > tb) { double t = ta; ta = tb; tb = t; }
            if (ta > t0) t0 = ta;
            if (tb < t1) t1 = tb;
            if (t0 > t1) return 0;
        }
    }
    return 1;
}

double sk_verify_footprint_seg_dist(const skerry_vessel_params *p, double north_m,
                                    double east_m, double psi_rad, sk_vec2 e0, sk_vec2 e1)
{
    /* in body coordinates the footprint is the box [-L/2, L/2] x [-B/2, B/2] */
    double cs = cos(psi_rad), sn = sin(psi_rad), hx = 0.5 * p->length_m, hy = 0.5 * p->beam_m;
    double dn, de, m, d;
    sk_vec2 a, b;
    int k;
    dn = e0.x - north_m; de = e0.y - east_m;
    a = sk_v2(cs * dn + sn * de, -sn * dn + cs * de);
    dn = e1.x - north_m; de = e1.y - east_m;
    b = sk_v2(cs * dn + sn * de, -sn * dn + cs * de);
    if (seg_meets_box(a, b, hx, hy)) return 0.0;
    m = point_box_dist2(a, hx, hy);
    d = point_box_dist2(b, hx, hy); if (d < m) m = d;
    for (k = 0; k < 4; k++) {
        sk_vec2 c = sk_v2((k & 1) ? hx : -hx, (k & 2) ? hy : -hy);
        d = sk_seg_point_dist2(a, b, c);
        if (d < m) m = d;
    }
    return sqrt(m);
}

/* ---- libccd shapes -------------------------------------------------------------- */
typedef struct vf_hull { int n; sk_vec2 v[8]; } vf_hull;
typedef struct vf_capsule { sk_vec2 a, b; double r; const double *nc, *ns; } vf_capsule;

static void support_z(const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    out->v[2] = dir->v[2] >= 0.0 ? VF_PRISM_HALF_Z : -VF_PRISM_HALF_Z;
}

static void support_hull(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const vf_hull *h = obj;
    int k, best = 0;
    double bd = -1e300;
    for (k = 0; k < h->n; k++) {
        double d = dir->v[0] * h->v[k].x + dir->v[1] * h->v[k].y;
        if (d > bd) { bd = d; best = k; }
    }
    out->v[0] = h->v[best].x;
    out->v[1] = h->v[best].y;
    support_z(dir, out);
}

static void support_capsule(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const vf_capsule *c = obj;
    double da = dir->v[0] * c->a.x + dir->v[1] * c->a.y;
    double db = dir->v[0] * c->b.x + dir->v[1] * c->b.y;
    sk_vec2 e = da >= db ? c->a : c->b;
    int k, best = 0;
    double bd = -1e300;
    for (k = 0; k < VF_NGON; k++) {
        double d = dir->v[0] * c->nc[k] + dir->v[1] * c->ns[k];
        if (d > bd) { bd = d; best = k; }
    }
    out->v[0] = e.x + c->r * c->nc[best];
    out->v[1] = e.y + c->r * c->ns[best];
    support_z(dir, out);
}

/* ---- the checker: streams poses, keeps the minimum ------------------------------ */
typedef struct vf_check {
    const skerry_vessel_params *p;
    sk_edge_index *ix;
    double clearance, tol, bound_tol;
    int *mark; int stamp; int *list;
    int have_prev; vf_pose prev;
    double halfdiag;
    double nc[VF_NGON], ns[VF_NGON];  /* unit vectors of the 32-gon */
    sk_verify_report *rep;
    ccd_t ccd;
} vf_check;

/* edges listed in cells within Chebyshev radius r of p (deduplicated) */
static int gather(vf_check *k, sk_vec2 p, double r)
{
    const sk_edge_index *ix = k->ix;
    int n = 0, i0, i1, j0, j1, i, j, s;
    double f;
    if (ix->ne <= 0 || ix->gx <= 0 || ix->gy <= 0 || !(ix->cell > 0.0)) return 0;
    k->stamp++;
    if (k->stamp == 0x7fffffff) {
        for (i = 0; i < ix->ne; i++) k->mark[i] = 0;
        k->stamp = 1;
    }
#define VF_CELL(v, o, g, out) do { f = floor(((v) - (o)) / ix->cell); \
        out = !(f >= 0.0) ? 0 : (f > (double)((g) - 1) ? (g) - 1 : (int)f); } while (0)
    VF_CELL(p.x - r, ix->origin.x, ix->gx, i0);
    VF_CELL(p.x + r, ix->origin.x, ix->gx, i1);
    VF_CELL(p.y - r, ix->origin.y, ix->gy, j0);
    VF_CELL(p.y + r, ix->origin.y, ix->gy, j1);
#undef VF_CELL
    for (j = j0; j <= j1; j++)
        for (i = i0; i <= i1; i++) {
            int c = j * ix->gx + i;
            for (s = ix->cell_start[c]; s < ix->cell_start[c + 1]; s++) {
                int e = ix->cell_edges[s];
                if (k->mark[e] == k->stamp) continue;
                k->mark[e] = k->stamp;
                k->list[n++] = e;
            }
        }
    return n;
}

static void bound_check(vf_check *k, double v, double lo, double hi)
{
    double tl = k->bound_tol * (fabs(lo) > 1.0 ? fabs(lo) : 1.0);
    double th = k->bound_tol * (fabs(hi) > 1.0 ? fabs(hi) : 1.0);
    double ex = 0.0;
    if (v < lo - tl) ex = lo - v;
    if (v > hi + th) ex = v - hi;
    if (!(v == v)) ex = 1e300;
    if (ex > 0.0) {
        k->rep->bounds_ok = 0;
        if (ex > k->rep->max_bound_violation) k->rep->max_bound_violation = ex;
    }
}

static void state_bounds(vf_check *k, double u, double v, double r)
{
    const skerry_vessel_params *p = k->p;
    bound_check(k, u, p->u_min_mps, p->u_max_mps);
    bound_check(k, v, -p->v_max_mps, p->v_max_mps);
    bound_check(k, r, -p->r_max_radps, p->r_max_radps);
}

/* One pose: analytic clearance at q, swept GJK from the previous pose to q. */
static void check_pose(vf_check *k, const vf_pose *q)
{
    const sk_map *m = k->ix->map;
    sk_vec2 c = sk_v2(q->n, q->e);
    double motion = 0.0, search = k->clearance + SK_VERIFY_SEARCH_M;
    double dmin = search, r_in = k->clearance - k->tol;
    int ne, i, wet;
    vf_hull hull;
    if (r_in < 0.0) r_in = 0.0;
    if (k->have_prev) {
        double dpsi = fabs(q->psi - k->prev.psi);
        motion = sqrt((q->n - k->prev.n) * (q->n - k->prev.n) +
                      (q->e - k->prev.e) * (q->e - k->prev.e)) + k->halfdiag * dpsi;
        footprint(k->p, &k->prev, hull.v);
        footprint(k->p, q, hull.v + 4);
        hull.n = 8;
    }
    ne = gather(k, c, search + k->halfdiag + motion);
    for (i = 0; i < ne; i++) {
        int e = k->list[i];
        sk_vec2 e0 = m->v[k->ix->edge_a[e]], e1 = m->v[k->ix->edge_b[e]];
        double d = sk_verify_footprint_seg_dist(k->p, q->n, q->e, q->psi, e0, e1);
        if (d < dmin) dmin = d;
        if (k->have_prev && d < r_in + motion + 1e-6) {
            vf_capsule cap;
            cap.a = e0; cap.b = e1; cap.r = r_in; cap.nc = k->nc; cap.ns = k->ns;
            k->rep->gjk_calls++;
            if (ccdGJKIntersect(&hull, &cap, &k->ccd)) k->rep->swept_hits++;
        }
    }
    wet = sk_edge_index_point_in_water(k->ix, c);
    if (!wet) {
        double dc = search;
        k->rep->in_water = 0;
        for (i = 0; i < ne; i++) {
            int e = k->list[i];
            double d2 = sk_seg_point_dist2(m->v[k->ix->edge_a[e]], m->v[k->ix->edge_b[e]], c);
            if (d2 < dc * dc) dc = sqrt(d2);
        }
        dmin = -dc;
    }
    if (dmin < k->rep->min_clearance_m) {
        k->rep->min_clearance_m = dmin;
        k->rep->t_min_clearance_s = q->t;
    }
    k->rep->n_samples++;
    k->prev = *q;
    k->have_prev = 1;
}

static skerry_status check_init(vf_check *k, const skerry_vessel_params *p, sk_edge_index *ix,
                                double clearance_m, const sk_verify_options *o, sk_arena *a,
                                sk_verify_report *rep)
{
    memset(k, 0, sizeof *k);
    k->p = p; k->ix = ix; k->clearance = clearance_m; k->tol = o->clear_tol_m;
    k->bound_tol = o->bound_tol; k->rep = rep;
    k->halfdiag = 0.5 * sqrt(p->length_m * p->length_m + p->beam_m * p->beam_m);
    k->mark = SK_NEWZ(a, int, ix->ne > 0 ? ix->ne : 1);
    k->list = SK_NEW(a, int, ix->ne > 0 ? ix->ne : 1);
    if (!k->mark || !k->list) return SKERRY_E_NOMEM;
    {
        int j;
        for (j = 0; j < VF_NGON; j++) {
            k->nc[j] = cos(SK_TWO_PI * j / VF_NGON);
            k->ns[j] = sin(SK_TWO_PI * j / VF_NGON);
        }
    }
    CCD_INIT(&k->ccd);
    k->ccd.support1 = support_hull;
    k->ccd.support2 = support_capsule;
    k->ccd.max_iterations = VF_GJK_MAX_ITER;
    memset(rep, 0, sizeof *rep);
    rep->min_clearance_m = 1e300;
    rep->in_water = 1;
    rep->bounds_ok = 1;
    rep->gaps_ok = 1;
    return SKERRY_OK;
}

static void verdict(sk_verify_report *rep, double clearance_m, const sk_verify_options *o,
                    int check_goal)
{
    rep->clearance_ok = rep->min_clearance_m >= clearance_m - o->clear_tol_m;
    rep->verified = rep->clearance_ok && rep->swept_hits == 0 && rep->in_water &&
                    rep->bounds_ok && rep->gaps_ok &&
                    (!check_goal || rep->goal_error_m <= o->goal_tol_m);
}

/* Per-interval mode: the gap between where interval k-1's simulation ends (or the
   requested start, for k = 0) and the node the next interval starts from. */
static void node_gap(sk_verify_report *rep, const sk_verify_options *o,
                     const double x[SK_NLP_NX], const double node[SK_NLP_NX])
{
    double dp = sqrt((x[0] - node[0]) * (x[0] - node[0]) + (x[1] - node[1]) * (x[1] - node[1]));
    double dpsi = fabs(x[2] - node[2]);
    double dv = fabs(x[3] - node[3]) > fabs(x[4] - node[4]) ? fabs(x[3] - node[3])
                                                             : fabs(x[4] - node[4]);
    double dr = fabs(x[5] - node[5]);
    int i;
    for (i = 0; i < SK_NLP_NX; i++) {
        double d = fabs(x[i] - node[i]);
        if (!(d <= rep->max_defect)) rep->max_defect = d;
    }
    if (!(dp <= rep->gap_pos_m)) rep->gap_pos_m = dp;
    if (!(dpsi <= rep->gap_psi_rad)) rep->gap_psi_rad = dpsi;
    if (!(dv <= rep->gap_vel_mps)) rep->gap_vel_mps = dv;
    if (!(dr <= rep->gap_r_radps)) rep->gap_r_radps = dr;
    if (!(dp <= o->gap_pos_m) || !(dpsi <= o->gap_psi_rad) || !(dv <= o->gap_vel_mps) ||
        !(dr <= o->gap_r_radps))
        rep->gaps_ok = 0;
}

static int params_ok(const skerry_vessel_params *p)
{
    return p && p->length_m > 0.0 && p->beam_m > 0.0 && isfinite(p->length_m) &&
           isfinite(p->beam_m);
}

static int opts_ok(const sk_verify_options *o)
{
    return o->dt_fine_s > 0.0 && isfinite(o->dt_fine_s) && o->clear_tol_m >= 0.0 &&
           o->goal_tol_m >= 0.0 && o->bound_tol >= 0.0 && o->max_path_step_m > 0.0 &&
           isfinite(o->max_path_step_m) &&
           (o->mode == SK_VERIFY_OPEN_LOOP || o->mode == SK_VERIFY_PER_INTERVAL) &&
           o->gap_pos_m >= 0.0 && o->gap_psi_rad >= 0.0 && o->gap_vel_mps >= 0.0 &&
           o->gap_r_radps >= 0.0;
}

long sk_verify_sample_count(int N, double t_max_s, double dt_fine_s)
{
    double M;
    if (N < 1 || !(t_max_s > 0.0) || !(dt_fine_s > 0.0) || !isfinite(t_max_s)) return -1;
    M = ceil((t_max_s / N) / dt_fine_s - 1e-9);
    if (M < 1.0) M = 1.0;
    if (M * N > (double)SK_VERIFY_MAX_STEPS) return -1;
    return (long)M * N + 1;
}


static void put_sample(skerry_sample *s, double t, const double x[SK_NLP_NX],
                       const double XN[2])
{
    s->t_s = t; s->north_m = x[0]; s->east_m = x[1]; s->psi_rad = x[2];
    s->u_mps = x[3]; s->v_mps = x[4]; s->r_radps = x[5]; s->X_N = XN[0]; s->N_Nm = XN[1];
}

skerry_status sk_verify_run(const skerry_vessel_params *p, sk_edge_index *ix,
                            const double x0[SK_NLP_NX], const double *inputs, int N,
                            double t_max_s, const double *node_states,
                            const double goal[2], double clearance_m,
                            const sk_verify_options *opt, sk_arena *a,
                            sk_verify_report *rep, skerry_sample *out_samples)
{
    sk_verify_options def;
    vf_check K;
    size_t mark;
    long ns, M, k, j, idx = 0;
    double x[SK_NLP_NX], h, dtk;
    int i, per_interval;
    skerry_status st;
    if (!rep) return SKERRY_E_ARG;
    memset(rep, 0, sizeof *rep);
    if (!opt) { sk_verify_options_default(&def); opt = &def; }
    if (!params_ok(p) || !ix || !ix->map || !x0 || !inputs || !goal || !a || !opts_ok(opt) ||
        !(clearance_m >= 0.0) || !isfinite(clearance_m))
        return SKERRY_E_ARG;
    /* per interval needs the nodes; without them the one simulation is open loop */
    per_interval = opt->mode == SK_VERIFY_PER_INTERVAL && node_states != NULL;
    if (node_states)
        for (i = 0; i < SK_NLP_NX * (N + 1); i++)
            if (!isfinite(node_states[i])) return SKERRY_E_ARG;
    for (i = 0; i < SK_NLP_NX; i++) if (!isfinite(x0[i])) return SKERRY_E_ARG;
    for (i = 0; i < 2 * N; i++) if (!isfinite(inputs[i])) return SKERRY_E_ARG;
    ns = sk_verify_sample_count(N, t_max_s, opt->dt_fine_s);
    if (ns < 0) return (N < 1 || !(t_max_s > 0.0)) ? SKERRY_E_ARG : SKERRY_E_CAPACITY;
    M = (ns - 1) / N;
    dtk = t_max_s / N;
    h = dtk / (double)M;
    mark = sk_arena_mark(a);
    st = check_init(&K, p, ix, clearance_m, opt, a, rep);
    if (st != SKERRY_OK) { sk_arena_reset(a, mark); return st; }
    rep->mode = per_interval ? SK_VERIFY_PER_INTERVAL : SK_VERIFY_OPEN_LOOP;

    memcpy(x, x0, sizeof x);
    for (k = 0; k < N; k++) {
        const double *XN = inputs + 2 * k;
        bound_check(&K, XN[0], p->X_min_N, p->X_max_N);
        bound_check(&K, XN[1], p->N_min_Nm, p->N_max_Nm);
        if (per_interval) {
            /* the gap to node k (for k = 0 between the requested start and node 0),
               then the check before this interval's pose (the swept test covers the
               step from the previous simulation's end to the node) and its simulation
               from the node */
            node_gap(rep, opt, x, node_states + SK_NLP_NX * k);
            if (k > 0) {
                vf_pose q;
                q.t = (double)k * dtk; q.n = x[0]; q.e = x[1]; q.psi = x[2];
                check_pose(&K, &q);
            }
            memcpy(x, node_states + SK_NLP_NX * k, sizeof x);
            if (k == 0) memcpy(x, x0, sizeof x);   /* the first interval flies from the start */
        }
        for (j = 0; j < M; j++) {
            vf_pose q;
            if (sk_budget_poll(opt->budget, "step 3: verification")) {
                sk_arena_reset(a, mark);
                rep->verified = 0;
                return SKERRY_E_BUDGET;
            }
            if (j == 0 && node_states && !per_interval) {
                for (i = 0; i < SK_NLP_NX; i++) {
                    double d = fabs(x[i] - node_states[6 * k + i]);
                    if (!(d <= rep->max_defect)) rep->max_defect = d;
                }
            }
            for (i = 0; i < SK_NLP_NX; i++)
                if (!isfinite(x[i])) { sk_arena_reset(a, mark); return SKERRY_E_ARG; }
            q.t = (double)k * dtk + (double)j * h; q.n = x[0]; q.e = x[1]; q.psi = x[2];
            if (out_samples) put_sample(&out_samples[idx], q.t, x, XN);
            idx++;
            check_pose(&K, &q);
            if (k > 0 || j > 0) state_bounds(&K, x[3], x[4], x[5]);
            sk_vessel_rk4(p, x, XN, h, 1, x);
        }
    }
    for (i = 0; i < SK_NLP_NX; i++)
        if (!isfinite(x[i])) { sk_arena_reset(a, mark); return SKERRY_E_ARG; }
    {
        vf_pose q;
        q.t = t_max_s; q.n = x[0]; q.e = x[1]; q.psi = x[2];
        if (out_samples) put_sample(&out_samples[idx], q.t, x, inputs + 2 * (N - 1));
        check_pose(&K, &q);
        state_bounds(&K, x[3], x[4], x[5]);
        if (per_interval)
            node_gap(rep, opt, x, node_states + SK_NLP_NX * N);
        else if (node_states)
            for (i = 0; i < SK_NLP_NX; i++) {
                double d = fabs(x[i] - node_states[6 * N + i]);
                if (!(d <= rep->max_defect)) rep->max_defect = d;
            }
    }
    rep->goal_error_m = sqrt((x[0] - goal[0]) * (x[0] - goal[0]) + (x[1] - goal[1]) * (x[1] - goal[1]));
    rep->final_speed_mps = sqrt(x[3] * x[3] + x[4] * x[4]);
    verdict(rep, clearance_m, opt, 1);
    sk_arena_reset(a, mark);
    return SKERRY_OK;
}

skerry_status sk_verify_samples(const skerry_vessel_params *p, sk_edge_index *ix,
                                const skerry_sample *s, int n, const double goal[2],
                                double clearance_m, const sk_verify_options *opt,
                                sk_arena *a, sk_verify_report *rep)
{
    sk_verify_options def;
    vf_check K;
    size_t mark;
    long total = 0;
    int i;
    skerry_status st;
    if (!rep) return SKERRY_E_ARG;
    memset(rep, 0, sizeof *rep);
    if (!opt) { sk_verify_options_default(&def); opt = &def; }
    if (!params_ok(p) || !ix || !ix->map || !s || n < 1 || !a || !opts_ok(opt) ||
        !(clearance_m >= 0.0) || !isfinite(clearance_m))
        return SKERRY_E_ARG;
    for (i = 0; i < n; i++)
        if (!isfinite(s[i].t_s) || !isfinite(s[i].north_m) || !isfinite(s[i].east_m) ||
            !isfinite(s[i].psi_rad) || !isfinite(s[i].u_mps) || !isfinite(s[i].v_mps) ||
            !isfinite(s[i].r_radps))
            return SKERRY_E_ARG;
    mark = sk_arena_mark(a);
    st = check_init(&K, p, ix, clearance_m, opt, a, rep);
    if (st != SKERRY_OK) { sk_arena_reset(a, mark); return st; }
    for (i = 0; i < n; i++) {
        vf_pose q;
        if (i > 0) {
            const skerry_sample *u = &s[i - 1], *v = &s[i];
            double dist = sqrt((v->north_m - u->north_m) * (v->north_m - u->north_m) +
                               (v->east_m - u->east_m) * (v->east_m - u->east_m)) +
                          K.halfdiag * fabs(v->psi_rad - u->psi_rad);
            double fs = ceil(dist / opt->max_path_step_m);
            long sub, j;
            if (fs < 1.0) fs = 1.0;
            if (fs + (double)total > (double)SK_VERIFY_MAX_STEPS) {
                sk_arena_reset(a, mark);
                return SKERRY_E_CAPACITY;
            }
            sub = (long)fs;
            total += sub;
            if (sk_budget_poll(opt->budget, "step 3: warm-start check")) {
                sk_arena_reset(a, mark);
                rep->verified = 0;
                return SKERRY_E_BUDGET;
            }
            for (j = 1; j < sub; j++) {
                double t = (double)j / (double)sub;
                q.t = u->t_s + t * (v->t_s - u->t_s);
                q.n = u->north_m + t * (v->north_m - u->north_m);
                q.e = u->east_m + t * (v->east_m - u->east_m);
                q.psi = u->psi_rad + t * (v->psi_rad - u->psi_rad);
                check_pose(&K, &q);
            }
        }
        q.t = s[i].t_s; q.n = s[i].north_m; q.e = s[i].east_m; q.psi = s[i].psi_rad;
        check_pose(&K, &q);
        state_bounds(&K, s[i].u_mps, s[i].v_mps, s[i].r_radps);
        bound_check(&K, s[i].X_N, p->X_min_N, p->X_max_N);
        bound_check(&K, s[i].N_Nm, p->N_min_Nm, p->N_max_Nm);
    }
    if (goal) {
        const skerry_sample *l = &s[n - 1];
        rep->goal_error_m = sqrt((l->north_m - goal[0]) * (l->north_m - goal[0]) +
                                 (l->east_m - goal[1]) * (l->east_m - goal[1]));
    }
    rep->final_speed_mps = sqrt(s[n - 1].u_mps * s[n - 1].u_mps + s[n - 1].v_mps * s[n - 1].v_mps);
    verdict(rep, clearance_m, opt, goal != NULL);
    sk_arena_reset(a, mark);
    return SKERRY_OK;
}
