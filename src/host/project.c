/* SPDX-License-Identifier: BSD-3-Clause */
/* Gauss-Newton projection onto c(w) = 0 with SuiteSparse AMD + LDL (see project.h). */
#include <math.h>
#include <string.h>
#include <suitesparse/amd.h>
#include <suitesparse/ldl.h>
#include "project.h"

#define SK_PROJECT_LS_HALVINGS 8

/* Workspace of one projection run: J in row and column compressed form (slot maps
   into the triplet arrays), the pattern of A = J D J^T (full symmetric, CSC), its AMD
   permutation and LDL factor. */
typedef struct pj_work {
    int n, m, nnz;
    int *rows, *cols, *rows2, *cols2;  /* triplets (structure from the first call) */
    double *vals;
    int *rp, *rs;      /* CSR: row i has slots rp[i]..rp[i+1]-1, triplet index rs[] */
    int *cp, *cs;      /* CSC: column j, triplet index cs[] */
    int *Ap, *Ai;      /* A pattern */
    double *Ax;
    int *P, *Pinv, *Lp, *Parent, *Lnz, *Flag, *Pattern, *Li;
    double *Lx, *Dl, *Y, *acc;
    double *D;         /* n: 1/weight^2, 0 for frozen variables */
    double *Dbase;     /* n: D before freezing */
    double *c, *ct, *r, *lam, *dw, *wt, *best;
    unsigned char *frozen;
} pj_work;

static double vec_inf(const double *x, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; i++) {
        double v = fabs(x[i]);
        if (!(v <= s)) s = v;   /* NaN propagates as "infinite" */
    }
    return s;
}

static double vec_sq(const double *x, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; i++) s += x[i] * x[i];
    return s;
}

/* Counting sort of triplets into compressed form by key[] (rows or cols). */
static void compress(int nkeys, int nnz, const int *key, int *ptr, int *slot)
{
    int i, k;
    for (i = 0; i <= nkeys; i++) ptr[i] = 0;
    for (k = 0; k < nnz; k++) ptr[key[k] + 1]++;
    for (i = 0; i < nkeys; i++) ptr[i + 1] += ptr[i];
    /* ptr[i] serves as the insertion cursor of bucket i (stable: triplet order),
       then is shifted back to the bucket start */
    for (k = 0; k < nnz; k++) slot[ptr[key[k]]++] = k;
    for (i = nkeys; i > 0; i--) ptr[i] = ptr[i - 1];
    ptr[0] = 0;
}

/* Pattern of A = J J^T (column i = row i by symmetry), diagonal always present.
   Pass 1 (Ai == NULL) counts, pass 2 fills. Flag is an m-array of markers. */
static long pattern_pass(const pj_work *w, int *Ap, int *Ai, int *mark)
{
    long cnt = 0;
    int i, s, t;
    for (i = 0; i < w->m; i++) mark[i] = -1;
    for (i = 0; i < w->m; i++) {
        if (Ap) Ap[i] = (int)cnt;
        mark[i] = i;
        if (Ai) Ai[cnt] = i;
        cnt++;
        for (s = w->rp[i]; s < w->rp[i + 1]; s++) {
            int j = w->cols[w->rs[s]];
            for (t = w->cp[j]; t < w->cp[j + 1]; t++) {
                int k = w->rows[w->cs[t]];
                if (mark[k] != i) {
                    mark[k] = i;
                    if (Ai) Ai[cnt] = k;
                    cnt++;
                }
            }
        }
    }
    if (Ap) Ap[w->m] = (int)cnt;
    return cnt;
}

/* Numeric A = J D J^T + rho I. */
static void assemble(pj_work *w, double reg_rel)
{
    int i, p, s, t;
    double dmax = 0.0, rho;
    for (i = 0; i < w->m; i++) {
        for (s = w->rp[i]; s < w->rp[i + 1]; s++) {
            int ts = w->rs[s];
            int j = w->cols[ts];
            double dj = w->D[j];
            double vij;
            if (dj == 0.0) continue;
            vij = w->vals[ts] * dj;
            for (t = w->cp[j]; t < w->cp[j + 1]; t++) {
                int tt = w->cs[t];
                w->acc[w->rows[tt]] += vij * w->vals[tt];
            }
        }
        for (p = w->Ap[i]; p < w->Ap[i + 1]; p++) {
            w->Ax[p] = w->acc[w->Ai[p]];
            w->acc[w->Ai[p]] = 0.0;
        }
        /* the diagonal is the first entry of each column */
        if (w->Ax[w->Ap[i]] > dmax) dmax = w->Ax[w->Ap[i]];
    }
    rho = reg_rel * (dmax > 0.0 ? dmax : 1.0);
    if (rho <= 0.0) rho = 1e-300;
    for (i = 0; i < w->m; i++) w->Ax[w->Ap[i]] += rho;
}

/* AMD ordering of the pattern (off-diagonal entries) with amd_2 and arena workspace. */
static skerry_status order_amd(pj_work *w, sk_arena *a)
{
    int m = w->m, i, p;
    long nzoff = (long)w->Ap[m] - m;
    long iwlen = nzoff + nzoff / 5 + 2L * m + 1;
    int *Pe, *Iw, *Len, *Nv, *Head, *Elen, *Degree, *W;
    double Control[AMD_CONTROL], Info[AMD_INFO];
    int pos = 0;
    if (iwlen > 2147483647L) return SKERRY_E_CAPACITY;
    Pe = SK_NEW(a, int, m); Iw = SK_NEW(a, int, iwlen); Len = SK_NEW(a, int, m);
    Nv = SK_NEW(a, int, m); Head = SK_NEW(a, int, m); Elen = SK_NEW(a, int, m);
    Degree = SK_NEW(a, int, m); W = SK_NEW(a, int, m);
    if (!Pe || !Iw || !Len || !Nv || !Head || !Elen || !Degree || !W) return SKERRY_E_NOMEM;
    for (i = 0; i < m; i++) {
        Pe[i] = pos;
        Len[i] = 0;
        for (p = w->Ap[i]; p < w->Ap[i + 1]; p++) {
            if (w->Ai[p] == i) continue;
            Iw[pos++] = w->Ai[p];
            Len[i]++;
        }
    }
    amd_defaults(Control);
    amd_2(m, Pe, Iw, Len, (int)iwlen, pos, Nv, w->Pinv, w->P, Head, Elen, Degree, W,
          Control, Info);
    /* check the output is a permutation */
    for (i = 0; i < m; i++) w->Flag[i] = 0;
    for (i = 0; i < m; i++) {
        int k = w->P[i];
        if (k < 0 || k >= m || w->Flag[k]) return SKERRY_E_INTERNAL;
        w->Flag[k] = 1;
    }
    for (i = 0; i < m; i++) w->Pinv[w->P[i]] = i;
    return SKERRY_OK;
}

/* Factor A and solve A lam = r. Returns 0 on success. */
static int factor_solve(pj_work *w, double reg_rel)
{
    int d;
    assemble(w, reg_rel);
    d = ldl_numeric(w->m, w->Ap, w->Ai, w->Ax, w->Lp, w->Parent, w->Lnz, w->Li, w->Lx,
                    w->Dl, w->Y, w->Pattern, w->Flag, w->P, w->Pinv);
    if (d != w->m) return -1;
    ldl_perm(w->m, w->Y, w->r, w->P);
    ldl_lsolve(w->m, w->Y, w->Lp, w->Li, w->Lx);
    ldl_dsolve(w->m, w->Y, w->Dl);
    ldl_ltsolve(w->m, w->Y, w->Lp, w->Li, w->Lx);
    ldl_permt(w->m, w->lam, w->Y, w->P);
    return 0;
}

/* One Gauss-Newton direction at the current point x (w->c = c(x), w->vals = J(x)):
   frozen variables move exactly onto the bound they would cross. */
static int direction(pj_work *w, const double *x, const sk_project_problem *pb,
                     double reg_rel)
{
    int pass, j, k, i;
    for (j = 0; j < w->n; j++) { w->D[j] = w->Dbase[j]; w->frozen[j] = 0; }
    for (pass = 0; pass <= SK_PROJECT_FREEZE_PASSES; pass++) {
        int newly = 0;
        /* rhs r = c + J dw_frozen */
        for (i = 0; i < w->m; i++) w->r[i] = w->c[i];
        for (j = 0; j < w->n; j++) if (!w->frozen[j]) w->dw[j] = 0.0;
        for (k = 0; k < w->nnz; k++)
            if (w->frozen[w->cols[k]]) w->r[w->rows[k]] += w->vals[k] * w->dw[w->cols[k]];
        if (factor_solve(w, reg_rel)) return -1;
        for (k = 0; k < w->nnz; k++) {
            int c = w->cols[k];
            if (!w->frozen[c]) w->dw[c] -= w->vals[k] * w->lam[w->rows[k]];
        }
        for (j = 0; j < w->n; j++) if (!w->frozen[j]) w->dw[j] *= w->D[j];
        if (!pb->w_l && !pb->w_u) break;
        if (pass == SK_PROJECT_FREEZE_PASSES) break;
        for (j = 0; j < w->n; j++) {
            double t;
            if (w->frozen[j] || w->D[j] == 0.0) continue;
            t = x[j] + w->dw[j];
            if (pb->w_l && t < pb->w_l[j]) {
                w->frozen[j] = 1; w->D[j] = 0.0; w->dw[j] = pb->w_l[j] - x[j]; newly++;
            } else if (pb->w_u && t > pb->w_u[j]) {
                w->frozen[j] = 1; w->D[j] = 0.0; w->dw[j] = pb->w_u[j] - x[j]; newly++;
            }
        }
        if (!newly) break;
    }
    return 0;
}

static int clip(const sk_project_problem *pb, double *x, int n)
{
    int j, cnt = 0;
    for (j = 0; j < n; j++) {
        if (pb->w_l && x[j] < pb->w_l[j]) { x[j] = pb->w_l[j]; cnt++; }
        if (pb->w_u && x[j] > pb->w_u[j]) { x[j] = pb->w_u[j]; cnt++; }
    }
    return cnt;
}

static int same_structure(const pj_work *w)
{
    int k;
    for (k = 0; k < w->nnz; k++)
        if (w->rows2[k] != w->rows[k] || w->cols2[k] != w->cols[k]) return 0;
    return 1;
}

static skerry_status run(const sk_project_problem *pb, const sk_project_options *o,
                         double *x, sk_arena *a, sk_project_report *rep)
{
    pj_work W, *w = &W;
    int n = pb->n, m = pb->m, nnz = pb->nnz_jac, i, j, k, it;
    long annz;
    double cinf, phi, best_inf;
    skerry_status st;

    memset(w, 0, sizeof *w);
    w->n = n; w->m = m; w->nnz = nnz;
    /* (sk_project_bytes in project.h mirrors these allocations: change both) */
    w->rows = SK_NEW(a, int, nnz); w->cols = SK_NEW(a, int, nnz);
    w->rows2 = SK_NEW(a, int, nnz); w->cols2 = SK_NEW(a, int, nnz);
    w->vals = SK_NEW(a, double, nnz);
    w->rp = SK_NEW(a, int, m + 1); w->rs = SK_NEW(a, int, nnz);
    w->cp = SK_NEW(a, int, n + 1); w->cs = SK_NEW(a, int, nnz);
    w->P = SK_NEW(a, int, m); w->Pinv = SK_NEW(a, int, m);
    w->Lp = SK_NEW(a, int, m + 1); w->Parent = SK_NEW(a, int, m);
    w->Lnz = SK_NEW(a, int, m); w->Flag = SK_NEW(a, int, m);
    w->Pattern = SK_NEW(a, int, m);
    w->Dl = SK_NEW(a, double, m); w->Y = SK_NEW(a, double, m);
    w->acc = SK_NEWZ(a, double, m);
    w->D = SK_NEW(a, double, n); w->Dbase = SK_NEW(a, double, n);
    w->c = SK_NEW(a, double, m); w->ct = SK_NEW(a, double, m);
    w->r = SK_NEW(a, double, m); w->lam = SK_NEW(a, double, m);
    w->dw = SK_NEW(a, double, n); w->wt = SK_NEW(a, double, n);
    w->best = SK_NEW(a, double, n);
    w->frozen = SK_NEW(a, unsigned char, n);
    if (!w->rows || !w->cols || !w->rows2 || !w->cols2 || !w->vals || !w->rp || !w->rs ||
        !w->cp || !w->cs || !w->P || !w->Pinv || !w->Lp || !w->Parent || !w->Lnz ||
        !w->Flag || !w->Pattern || !w->Dl || !w->Y || !w->acc || !w->D || !w->Dbase ||
        !w->c || !w->ct || !w->r || !w->lam || !w->dw || !w->wt || !w->best || !w->frozen)
        return SKERRY_E_NOMEM;

    /* weights and fixed variables */
    for (j = 0; j < n; j++) {
        double wt = pb->weight ? pb->weight[j] : 1.0;
        if (!(wt > 0.0) || !isfinite(wt)) return SKERRY_E_ARG;
        w->Dbase[j] = 1.0 / (wt * wt);
        if (pb->w_l && pb->w_u && pb->w_l[j] == pb->w_u[j]) w->Dbase[j] = 0.0;
        if (!isfinite(x[j])) return SKERRY_E_ARG;
    }
    rep->clipped += clip(pb, x, n);

    /* structure from the first Jacobian call */
    if (pb->jac(pb->ctx, x, w->rows, w->cols, w->vals)) return SKERRY_E_INTERNAL;
    for (k = 0; k < nnz; k++)
        if (w->rows[k] < 0 || w->rows[k] >= m || w->cols[k] < 0 || w->cols[k] >= n)
            return SKERRY_E_ARG;
    compress(m, nnz, w->rows, w->rp, w->rs);
    compress(n, nnz, w->cols, w->cp, w->cs);
    annz = pattern_pass(w, NULL, NULL, w->Flag);
    if (annz > 2147483647L) return SKERRY_E_CAPACITY;
    if (o->max_annz_per_row > 0 && annz > (long)o->max_annz_per_row * m) return SKERRY_E_CAPACITY;
    w->Ap = SK_NEW(a, int, m + 1); w->Ai = SK_NEW(a, int, annz);
    w->Ax = SK_NEW(a, double, annz);
    if (!w->Ap || !w->Ai || !w->Ax) return SKERRY_E_NOMEM;
    pattern_pass(w, w->Ap, w->Ai, w->Flag);
    st = order_amd(w, a);
    if (st != SKERRY_OK) return st;
    ldl_symbolic(m, w->Ap, w->Ai, w->Lp, w->Parent, w->Lnz, w->Flag, w->P, w->Pinv);
    rep->nnz_L = w->Lp[m];
    if (o->max_lnz_per_row > 0 && (long)w->Lp[m] > (long)o->max_lnz_per_row * m)
        return SKERRY_E_CAPACITY;
    w->Li = SK_NEW(a, int, w->Lp[m] > 0 ? w->Lp[m] : 1);
    w->Lx = SK_NEW(a, double, w->Lp[m] > 0 ? w->Lp[m] : 1);
    if (!w->Li || !w->Lx) return SKERRY_E_NOMEM;

    if (pb->c(pb->ctx, x, w->c)) return SKERRY_E_INTERNAL;
    cinf = vec_inf(w->c, m);
    if (!isfinite(cinf)) return SKERRY_E_INTERNAL;
    rep->c_inf_initial = rep->c_inf = cinf;
    phi = vec_sq(w->c, m);
    best_inf = cinf;
    memcpy(w->best, x, sizeof(double) * (size_t)n);

    for (it = 0; it < o->max_iter; it++) {
        double alpha = 1.0;
        int h, ok = 0, nclip = 0;
        if (cinf <= o->tol) break;
        if (it > 0) {
            if (pb->jac(pb->ctx, x, w->rows2, w->cols2, w->vals)) return SKERRY_E_INTERNAL;
            if (!same_structure(w)) return SKERRY_E_ARG;
        }
        if (direction(w, x, pb, o->reg_rel)) return SKERRY_E_INTERNAL;
        for (h = 0; h <= SK_PROJECT_LS_HALVINGS; h++) {
            double phit;
            for (j = 0; j < n; j++) w->wt[j] = x[j] + alpha * w->dw[j];
            nclip = clip(pb, w->wt, n);
            if (pb->c(pb->ctx, w->wt, w->ct) == 0) {
                phit = vec_sq(w->ct, m);
                if (isfinite(phit) && phit <= (1.0 - 1e-4 * alpha) * phi) { ok = 1; break; }
            }
            alpha *= 0.5;
        }
        rep->iterations = it + 1;
        if (!ok) break;
        rep->clipped += nclip;
        memcpy(x, w->wt, sizeof(double) * (size_t)n);
        memcpy(w->c, w->ct, sizeof(double) * (size_t)m);
        phi = vec_sq(w->c, m);
        cinf = vec_inf(w->c, m);
        if (cinf < best_inf) {
            best_inf = cinf;
            memcpy(w->best, x, sizeof(double) * (size_t)n);
        }
    }
    for (i = 0; i < n; i++) x[i] = w->best[i];
    rep->c_inf = best_inf;
    rep->converged = best_inf <= o->tol;
    return rep->converged ? SKERRY_OK : SKERRY_E_INTERNAL;
}

skerry_status sk_project_run(const sk_project_problem *pb, const sk_project_options *opt,
                             double *w, sk_arena *a, sk_project_report *rep)
{
    sk_project_options def;
    size_t mark;
    double t0 = 0.0;
    skerry_status st;
    if (!rep) return SKERRY_E_ARG;
    memset(rep, 0, sizeof *rep);
    if (!pb || !w || !a || !pb->c || !pb->jac || pb->n < 1 || pb->m < 1 ||
        pb->nnz_jac < 0)
        return SKERRY_E_ARG;
    if (!opt) { sk_project_options_default(&def); opt = &def; }
    if (opt->max_iter < 0 || !(opt->tol >= 0.0) || !(opt->reg_rel >= 0.0))
        return SKERRY_E_ARG;
    if (opt->now_s) t0 = opt->now_s(opt->now_ctx);
    mark = sk_arena_mark(a);
    st = run(pb, opt, w, a, rep);
    sk_arena_reset(a, mark);
    if (opt->now_s) rep->ms = 1e3 * (opt->now_s(opt->now_ctx) - t0);
    return st;
}

const sk_projector *sk_projector_ldl(void)
{
    static const sk_projector pj = { "ldl", sk_project_run };
    return &pj;
}
