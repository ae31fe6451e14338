/* SPDX-License-Identifier: BSD-3-Clause */
/* The native NLP back end: stage-wise primal-dual interior-point method (see
 * nlp_native.h for the method). Portable C99 and libm; memory only from opt->work. */
#include "nlp_native.h"
#include "arena.h"
#include "numparse.h"
#include <math.h>
#include <string.h>

#define NXM SK_NATIVE_NX_MAX
#define NUM SK_NATIVE_NU_MAX
#define NZM (SK_NATIVE_NX_MAX + SK_NATIVE_NU_MAX)
#define BIG 1e19              /* |bound| >= BIG: no bound (Ipopt's nlp_*_bound_inf) */

/* algorithm constants (Ipopt's defaults, Wachter & Biegler 2006) */
#ifndef MU_INIT
#define MU_INIT 0.1
#endif
#define KAPPA_EPS 10.0        /* barrier problem solved when E_mu <= kappa_eps mu */
#ifndef KAPPA_MU
#define KAPPA_MU 0.2
#endif
#ifndef THETA_MU
#define THETA_MU 3.0           /* Ipopt: 1.5; see nlp_native.h */
#endif
#define TAU_MIN 0.99
#define S_MAX 100.0
#define KAPPA_SIGMA 1e10
#define KAPPA_D 1e-5          /* damping of one-sided bounds */
#define BOUND_PUSH 1e-2
#define BOUND_FRAC 1e-2
#define GAMMA_TH 1e-5
#define GAMMA_PHI 1e-8
#define DELTA_SW 1.0
#define S_TH 1.1
#define S_PHI 2.3
#define ETA_PHI 1e-8
#define GAMMA_ALPHA 0.05
#define MAX_SOC 4
#define KAPPA_SOC 0.99
#define DELTA_W0 1e-4
#define DELTA_WMIN 1e-20
#define DELTA_WMAX 1e40
#define KAPPA_WM (1.0 / 3.0)
#define KAPPA_WP 8.0
#define KAPPA_WPB 100.0
#define MULT_INIT_MAX 1e3

/* variable / row flags */
#define F_LO 1
#define F_UP 2
#define F_FIX 4
#define F_DYN 8

/* stage storage (dimensions at their maxima; RM = 2 nx rows of C) */
typedef struct rstage {
    int rp, rho, pk;          /* rows of C, pivots, pending rows on x_k */
    int perm[NUM + NXM];      /* u (or x_0 for the last problem) columns: pivots first */
    int ts;                   /* slot of its transformation T (only stages with rows) */
} rstage;

/* Stages with rows (fixed states, rows pending from later stages) at most: every
   such stage needs a T of RM x RM. A stage-wise OCP has them near its ends only
   (x_0; x_N and the few stages before it that absorb its rows, nu per stage). */
#define T_SLOTS 48

/* Filter entries kept (Ipopt's filter is reset at every barrier update and holds a
   few tens of entries); when full, the oldest is dropped. */
#define FILTER_CAP 256

#define RM (2 * NXM)

typedef struct nat {
    skerry_nlp_problem *p;
    const skerry_nlp_options *o;
    sk_arena ar;
    int n, m, N, nx, nu, nz, nnzj, nnzh;
    const int *xs, *dr;
    /* classification */
    int *vst; unsigned char *vloc, *vf;   /* per variable: stage, local index, flags */
    int *rdyn; unsigned char *rf; int *rst;   /* per row: dyn stage or -1, flags, stage */
    /* derivative structure and values */
    int *jr, *jc, *jd; double *jv;       /* jd: dyn -> index in Jd or -1 (unit entry);
                                            other rows -> local column */
    int *hr, *hc, *hd, *hd2; double *hv;
    int *ip, *ie;                         /* inequality rows: CSR of Jacobian entries */
    int *ineq; int ni;                    /* list of inequality rows */
    /* iterate */
    double *w, *s, *y, *zl, *zu, *vl, *vu;
    double *wt, *stt, *g, *gt, *gf, f, ft;
    double *jvt, *gft;                    /* derivatives at the first trial point */
    double *dw, *ds, *dy, *dzl, *dzu, *dvl, *dvu;
    double *rw, *rc, *rs, *sw, *ss, *ctmp, *jty, *csoc;
    int *fill;
    /* stage QP and its factorisation */
    double *H, *h, *Jd, *e, *P, *pv, *h2;
    double *rQ, *rT, *rUi, *rSx, *rSf, *rLf, *rQfx, *rKf, *rG, *rg, *rs0, *rkf;
    double Plast[NXM * NXM], Glast[2 * NXM * NXM], rlam[2 * NXM];
    rstage *stg, rlast;
    int tslots, tused;                    /* T slots allocated, used by a factorisation */
    double dreg;                          /* regularisation of the last factorisation */
    double soft;                          /* > 0: restoration steps, dynamics rows soft with
                                             penalty weight soft (see soft_next) */
    long resto_iter;                      /* iterations in the restoration phase */
    double th_acc, ph_acc, mu_acc;        /* theta, phi (for barrier mu_acc) of the point the
                                             last line search accepted */
    double delta_w, delta_last;
    double mu_init, bpush, bfrac, sbpush, sbfrac;   /* opt->extra_options or defaults */
    /* filter */
    double *fth, *fph; int nfil, fcap;
    double mu, tau, th_min, th_max;
    double t0, kkt_s;
    long evals;
} nat;

static double now(const nat *S)
{
    return S->o->now_s ? S->o->now_s(S->o->now_ctx) : 0.0;
}

static int finite_all(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++) if (!isfinite(v[i])) return 0;
    return 1;
}

/* ---- small dense kernels (row-major, leading dimension given) --------------------- */

/* Cholesky factor (lower) of the n x n matrix A in place. 0 ok, -1 not positive
   definite (a pivot not above 1e-14 of the largest diagonal entry). */
static int chol(double *A, int n)
{
    int i, j, k;
    double mx = 0.0;
    for (i = 0; i < n; i++) if (fabs(A[i * n + i]) > mx) mx = fabs(A[i * n + i]);
    for (j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
        if (!(d > 1e-14 * mx) || !isfinite(d)) return -1;
        d = sqrt(d);
        A[j * n + j] = d;
        for (i = j + 1; i < n; i++) {
            double s = A[i * n + j];
            for (k = 0; k < j; k++) s -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = s / d;
        }
        for (i = 0; i < j; i++) A[i * n + j] = 0.0;
    }
    return 0;
}

/* solve L L' x = b in place */
static void chol_solve(const double *L, int n, double *x)
{
    int i, k;
    for (i = 0; i < n; i++) {
        double s = x[i];
        for (k = 0; k < i; k++) s -= L[i * n + k] * x[k];
        x[i] = s / L[i * n + i];
    }
    for (i = n - 1; i >= 0; i--) {
        double s = x[i];
        for (k = i + 1; k < n; k++) s -= L[k * n + i] * x[k];
        x[i] = s / L[i * n + i];
    }
}

/* inverse of the n x n matrix A (ld lda) by Gauss-Jordan with partial pivoting into
   X (ld n). 0 ok, -1 singular. */
static int inv_gj(const double *A, int lda, int n, double *X)
{
    double a[NZM * NZM];
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) { a[i * n + j] = A[i * lda + j]; X[i * n + j] = i == j ? 1.0 : 0.0; }
    for (k = 0; k < n; k++) {
        int pr = k;
        double d;
        for (i = k + 1; i < n; i++) if (fabs(a[i * n + k]) > fabs(a[pr * n + k])) pr = i;
        if (!(a[pr * n + k] != 0.0) || !isfinite(a[pr * n + k])) return -1;
        if (pr != k)
            for (j = 0; j < n; j++) {
                double t = a[k * n + j]; a[k * n + j] = a[pr * n + j]; a[pr * n + j] = t;
                t = X[k * n + j]; X[k * n + j] = X[pr * n + j]; X[pr * n + j] = t;
            }
        d = 1.0 / a[k * n + k];
        for (j = 0; j < n; j++) { a[k * n + j] *= d; X[k * n + j] *= d; }
        for (i = 0; i < n; i++) {
            double l;
            if (i == k) continue;
            l = a[i * n + k];
            if (l == 0.0) continue;
            for (j = 0; j < n; j++) { a[i * n + j] -= l * a[k * n + j]; X[i * n + j] -= l * X[k * n + j]; }
        }
    }
    return 0;
}

/* Every array of a solve, in one list: with count == NULL allocated from A (-1 when
   the work memory is out), else only their sizes added to *count with the arena's
   rounding, so that skerry_nlp_native_work_bytes is exact by construction. The sizes
   depend on the dimensions and the iteration cap only. */
#define ALLOC(ptr, T, cnt) do { \
        size_t c_ = (size_t)((cnt) > 0 ? (cnt) : 1); \
        if (count) { size_t b_ = sk_arena_bytes(sizeof(T), c_); \
                     if (b_ > (size_t)-1 / 2) return -1; \
                     *count += (b_ + (SK_ALIGN - 1)) & ~(size_t)(SK_ALIGN - 1); } \
        else if (!((ptr) = SK_NEW(A, T, c_))) return -1; \
    } while (0)

static int layout(nat *S, sk_arena *A, size_t *count)
{
    const int n = S->n, m = S->m, N = S->N, nx = S->nx, nu = S->nu, nz = S->nz;
    const int nv = nu > nx ? nu : nx, ts = N + 1 < T_SLOTS ? N + 1 : T_SLOTS;
    ALLOC(S->vst, int, n); ALLOC(S->vloc, unsigned char, n); ALLOC(S->vf, unsigned char, n);
    ALLOC(S->rdyn, int, m); ALLOC(S->rf, unsigned char, m); ALLOC(S->rst, int, m);
    ALLOC(S->ineq, int, m); ALLOC(S->fill, int, m);
    ALLOC(S->jr, int, S->nnzj); ALLOC(S->jc, int, S->nnzj); ALLOC(S->jd, int, S->nnzj);
    ALLOC(S->jv, double, S->nnzj); ALLOC(S->jvt, double, S->nnzj);
    ALLOC(S->ip, int, m + 1); ALLOC(S->ie, int, S->nnzj);
    ALLOC(S->hr, int, S->nnzh); ALLOC(S->hc, int, S->nnzh); ALLOC(S->hd, int, S->nnzh);
    ALLOC(S->hd2, int, S->nnzh); ALLOC(S->hv, double, S->nnzh);
    ALLOC(S->w, double, n); ALLOC(S->wt, double, n); ALLOC(S->dw, double, n);
    ALLOC(S->zl, double, n); ALLOC(S->zu, double, n); ALLOC(S->dzl, double, n);
    ALLOC(S->dzu, double, n); ALLOC(S->gf, double, n); ALLOC(S->gft, double, n);
    ALLOC(S->rw, double, n); ALLOC(S->sw, double, n); ALLOC(S->h, double, n);
    ALLOC(S->h2, double, n); ALLOC(S->jty, double, n);
    ALLOC(S->s, double, m); ALLOC(S->stt, double, m); ALLOC(S->ds, double, m);
    ALLOC(S->y, double, m); ALLOC(S->dy, double, m); ALLOC(S->vl, double, m);
    ALLOC(S->vu, double, m); ALLOC(S->dvl, double, m); ALLOC(S->dvu, double, m);
    ALLOC(S->g, double, m); ALLOC(S->gt, double, m); ALLOC(S->rc, double, m);
    ALLOC(S->rs, double, m); ALLOC(S->ss, double, m); ALLOC(S->e, double, m);
    ALLOC(S->ctmp, double, m); ALLOC(S->csoc, double, m);
    ALLOC(S->H, double, (N + 1) * nz * nz); ALLOC(S->Jd, double, N * nx * nz);
    ALLOC(S->P, double, (N + 1) * nx * nx); ALLOC(S->pv, double, (N + 1) * nx);
    /* Riccati: stage k < N at k nu^2 (k nu nx); the last problem (over x_0) at N */
    ALLOC(S->rQ, double, N * nz * nz); ALLOC(S->rT, double, ts * RM * RM);
    ALLOC(S->rUi, double, N * nu * nu + nv * nv); ALLOC(S->rSx, double, N * nu * nx + nv * nx);
    ALLOC(S->rSf, double, N * nu * nu + nv * nv); ALLOC(S->rLf, double, N * nu * nu + nv * nv);
    ALLOC(S->rQfx, double, N * nu * nx + nv * nx); ALLOC(S->rKf, double, N * nu * nx + nv * nx);
    ALLOC(S->rG, double, (N + 1) * nx * nx); ALLOC(S->rg, double, (N + 1) * RM);
    ALLOC(S->rs0, double, N * (NUM + NXM)); ALLOC(S->rkf, double, N * (NUM + NXM));
    ALLOC(S->stg, rstage, N + 1);
    ALLOC(S->fth, double, S->fcap); ALLOC(S->fph, double, S->fcap);
    S->tslots = ts;
    return 0;
}
#undef ALLOC

/* ---- set-up: structure from the descriptor and the sparsity ------------------------ */

static const char *setup(nat *S, skerry_nlp_problem *p)
{
    const skerry_nlp_stages *sg = p->stages;
    int n = p->n, m = p->m, N, nx, nu, nz, k, i, t, a;
    sk_arena *A = &S->ar;
    if (!sg || sg->N < 1 || !sg->x_start || !sg->dyn_row) return "no stage structure";
    N = sg->N; nx = sg->nx; nu = sg->nu; nz = nx + nu;
    if (nx < 1 || nx > NXM || nu < 0 || nu > NUM) return "stage sizes beyond the limits";
    if (n != N * nz + nx) return "variable count does not match the stages";
    S->N = N; S->nx = nx; S->nu = nu; S->nz = nz;
    S->n = n; S->m = m; S->nnzj = p->nnz_jac; S->nnzh = p->nnz_hess;
    S->xs = sg->x_start; S->dr = sg->dyn_row;
    S->fcap = FILTER_CAP;
    if (layout(S, A, NULL) != 0) return NULL;
    memset(S->ip, 0, sizeof(int) * (size_t)(m + 1));
    memset(S->vf, 0, (size_t)n);
    memset(S->rf, 0, (size_t)(m > 0 ? m : 1));
    memset(S->stg, 0, sizeof(rstage) * (size_t)(N + 1));
    for (i = 0; i < n; i++) S->vst[i] = -1;
    for (k = 0; k <= N; k++) {
        int nk = k < N ? nz : nx, x0 = S->xs[k];
        if (x0 < 0 || x0 + nk > n) return "stage variables out of range";
        for (a = 0; a < nk; a++) {
            if (S->vst[x0 + a] >= 0) return "stages overlap";
            S->vst[x0 + a] = k; S->vloc[x0 + a] = (unsigned char)a;
        }
    }
    for (i = 0; i < n; i++) {
        double l = p->w_l[i], u = p->w_u[i];
        if (isnan(l) || isnan(u) || l > u) return "bad variable bounds";
        if (l == u) {
            S->vf[i] = F_FIX;
            if (S->vloc[i] >= nx) return "fixed input variable";
        } else {
            if (l > -BIG) S->vf[i] |= F_LO;
            if (u < BIG) S->vf[i] |= F_UP;
        }
    }
    for (i = 0; i < m; i++) { S->rdyn[i] = -1; S->rst[i] = -1; }
    for (k = 0; k < N; k++)
        for (a = 0; a < nx; a++) {
            int r = S->dr[k] + a;
            if (r < 0 || r >= m || S->rdyn[r] >= 0) return "bad dynamics rows";
            if (p->g_l[r] != p->g_u[r]) return "dynamics row is not an equality";
            S->rdyn[r] = k; S->rf[r] = F_DYN;
        }
    S->ni = 0;
    for (i = 0; i < m; i++) {
        if (S->rdyn[i] >= 0) continue;
        if (isnan(p->g_l[i]) || isnan(p->g_u[i]) || p->g_l[i] > p->g_u[i]) return "bad row bounds";
        if (p->g_l[i] == p->g_u[i]) return "equality row outside the dynamics";
        if (p->g_l[i] > -BIG) S->rf[i] |= F_LO;
        if (p->g_u[i] < BIG) S->rf[i] |= F_UP;
        S->ni++;
    }
    for (i = 0, t = 0; i < m; i++) if (S->rdyn[i] < 0) S->ineq[t++] = i;
    /* Jacobian */
    if (m > 0 && p->jac_structure(p->ctx, S->jr, S->jc) != 0) return "Jacobian structure callback failed";
    for (t = 0; t < S->nnzj; t++) {
        int r = S->jr[t], c = S->jc[t], kr;
        if (r < 0 || r >= m || c < 0 || c >= n) return "Jacobian entry out of range";
        kr = S->rdyn[r];
        if (kr >= 0) {
            int row = r - S->dr[kr];
            if (S->vst[c] == kr) S->jd[t] = (kr * nx + row) * nz + S->vloc[c];
            else if (c == S->xs[kr + 1] + row) S->jd[t] = -1;
            else return "dynamics row couples more than two stages";
        } else {
            if (S->rst[r] < 0) S->rst[r] = S->vst[c];
            else if (S->rst[r] != S->vst[c]) return "constraint row across stages";
            S->jd[t] = S->vloc[c];
            S->ip[r + 1]++;
        }
    }
    for (i = 0; i < m; i++) S->ip[i + 1] += S->ip[i];
    {
        int *fill = S->fill;
        for (i = 0; i < m; i++) fill[i] = S->ip[i];
        for (t = 0; t < S->nnzj; t++) if (S->rdyn[S->jr[t]] < 0) S->ie[fill[S->jr[t]]++] = t;
        /* the dynamics rows' entries after the inequality rows' (in entry order) */
        for (a = S->ip[m], t = 0; t < S->nnzj; t++) if (S->rdyn[S->jr[t]] >= 0) S->ie[a++] = t;
        /* each inequality row's entries by local column (condense() fills the lower
           triangle from it) */
        for (i = 0; i < m; i++)
            for (a = S->ip[i] + 1; a < S->ip[i + 1]; a++) {
                int x = S->ie[a], a2 = a;
                while (a2 > S->ip[i] && S->jd[S->ie[a2 - 1]] > S->jd[x]) { S->ie[a2] = S->ie[a2 - 1]; a2--; }
                S->ie[a2] = x;
            }
    }
    for (i = 0; i < m; i++) {
        int a2;
        if (S->ip[i + 1] - S->ip[i] > nz) return "repeated Jacobian entries in a row";
        for (a = S->ip[i]; a < S->ip[i + 1]; a++)
            for (a2 = a + 1; a2 < S->ip[i + 1]; a2++)
                if (S->jc[S->ie[a]] == S->jc[S->ie[a2]]) return "repeated Jacobian entries in a row";
    }
    /* Hessian */
    if (S->nnzh > 0 && p->hess_structure(p->ctx, S->hr, S->hc) != 0) return "Hessian structure callback failed";
    for (t = 0; t < S->nnzh; t++) {
        int r = S->hr[t], c = S->hc[t], kk;
        if (r < 0 || r >= n || c < 0 || c >= n) return "Hessian entry out of range";
        kk = S->vst[r];
        if (S->vst[c] != kk) return "Hessian entry across stages";
        S->hd[t] = kk * nz * nz + S->vloc[r] * nz + S->vloc[c];
        S->hd2[t] = r == c ? -1 : kk * nz * nz + S->vloc[c] * nz + S->vloc[r];
    }
    return "";
}

/* ---- the Riccati recursion with stage-wise equality constraints ----------------------
 *
 * The QP: min sum_k 1/2 z_k'H_k z_k + h_k'z_k (z_k = (x_k, u_k), z_N = x_N) subject to
 * x_{k+1} = J_k z_k + e_k (J_k = [A_k B_k]) and zero steps of the fixed states.
 * Backward, stage k receives the cost-to-go 1/2 x'P x + p'x of x_{k+1} valid on the
 * constraints G x_{k+1} = g that later stages could not meet themselves (pending
 * rows). Substituting the dynamics gives rows C z_k = c: [G J_k] and the fixed states
 * of x_k. Gaussian elimination with full pivoting over the input columns of C
 * (transformation T, T C = [U; C2]) lets rho <= nu inputs (the pivots) meet rho rows;
 * the others (C2, no input part left) are constraints on x_k, pending for stage k - 1.
 * The remaining free inputs u_f enter an ordinary Riccati step (Cholesky of Q_ff).
 * After stage 0, the pending rows fix (part of) x_0 in a last small problem of the
 * same form. The Q_ff are the pivots of a block elimination of the Hessian reduced to
 * the null space of all constraints, so every Cholesky succeeding means exactly the
 * inertia Ipopt asks for of the KKT matrix.
 * Multipliers: the rows' multipliers come forward from the pivot columns of the
 * input stationarity (U_pi' mu_1 = -(Q z + q)_pi), and the dynamics multiplier is
 * y_k = -(P_{k+1} x_{k+1} + p_{k+1} + G_{k+1}' lambda_{k+1}). */


/* Full-pivoting elimination of the columns [c0, c0 + nc) of C (r rows, ld ldc);
   T (r x r, ld RM) gets the row operations, perm the column order (pivots first).
   Returns the rank rho; rows rho.. have those columns set to exactly zero. */
static int eliminate(double *C, int ldc, int r, int c0, int nc, double *T, int *perm)
{
    int i, j, t, rho = 0;
    double mx = 0.0, tol;
    for (i = 0; i < r; i++)
        for (j = 0; j < r; j++) T[i * RM + j] = i == j ? 1.0 : 0.0;
    for (j = 0; j < nc; j++) perm[j] = j;
    for (i = 0; i < r; i++)
        for (j = 0; j < nc; j++) if (fabs(C[i * ldc + c0 + j]) > mx) mx = fabs(C[i * ldc + c0 + j]);
    tol = 1e-10 * mx;
    for (t = 0; t < r && t < nc; t++) {
        int bi = -1, bj = -1;
        double best = tol;
        for (i = t; i < r; i++)
            for (j = t; j < nc; j++) {
                double v = fabs(C[i * ldc + c0 + perm[j]]);
                if (v > best) { best = v; bi = i; bj = j; }
            }
        if (bi < 0) break;
        if (bi != t) {
            for (j = 0; j < ldc; j++) { double x = C[t * ldc + j]; C[t * ldc + j] = C[bi * ldc + j]; C[bi * ldc + j] = x; }
            for (j = 0; j < r; j++) { double x = T[t * RM + j]; T[t * RM + j] = T[bi * RM + j]; T[bi * RM + j] = x; }
        }
        if (bj != t) { int x = perm[t]; perm[t] = perm[bj]; perm[bj] = x; }
        {
            const int pc = c0 + perm[t];
            const double piv = C[t * ldc + pc];
            for (i = t + 1; i < r; i++) {
                double l = C[i * ldc + pc] / piv;
                if (l == 0.0) continue;
                for (j = 0; j < ldc; j++) C[i * ldc + j] -= l * C[t * ldc + j];
                for (j = 0; j < r; j++) T[i * RM + j] -= l * T[t * RM + j];
                C[i * ldc + pc] = 0.0;
            }
        }
        rho++;
    }
    for (i = rho; i < r; i++)
        for (j = 0; j < nc; j++) C[i * ldc + c0 + j] = 0.0;
    return rho;
}

/* One elimination step on a stage with nxs state and nus input columns (the last
   problem: nxs = 0, nus = nx). In: Q (nz x nz, ld nz = nxs + nus), C (rp x nz).
   Out (into the stage's arrays): perm, rho, Ui (rho x rho inverse of the pivot block),
   Sx (rho x nxs) and Sf (rho x nf) of u_pi = Sx x + Sf u_f + Ui c1, the Cholesky
   factor Lf of Q_ff, Qfx, Kf = -Q_ff^-1 Q_fx, P (nxs x nxs), G (pending rows on x).
   0 ok, 1 Q_ff not positive definite, -1 too many pending rows. */
typedef struct rout {
    double *Ui, *Sx, *Sf, *Lf, *Qfx, *Kf, *P, *G, *T;
} rout;

static int stage_elim(const double *Q, double *C, int rp, int nxs, int nus, int maxpend,
                      rstage *rs, const rout *o)
{
    const int nz = nxs + nus;
    int rho, nf, i, j, l, a, b;
    double Tx[NZM * NXM], Tf[NZM * NUM + NZM * NXM], QT[NZM * NZM];
    double Qff[NZM * NZM];
    if (rp == 0) {
        /* no rows: the plain Riccati step, u_f = u */
        rs->rp = rs->rho = rs->pk = 0;
        for (j = 0; j < nus; j++) rs->perm[j] = j;
        for (i = 0; i < nus; i++) {
            for (j = 0; j < nus; j++) o->Lf[i * nus + j] = Q[(nxs + i) * nz + nxs + j];
            for (j = 0; j < nxs; j++) o->Qfx[i * nxs + j] = Q[(nxs + i) * nz + j];
        }
        if (nus > 0 && chol(o->Lf, nus) != 0) return 1;
        for (j = 0; j < nxs; j++) {
            double col[NZM];
            for (i = 0; i < nus; i++) col[i] = o->Qfx[i * nxs + j];
            chol_solve(o->Lf, nus, col);
            for (i = 0; i < nus; i++) o->Kf[i * nxs + j] = -col[i];
        }
        for (i = 0; i < nxs; i++)
            for (j = 0; j <= i; j++) {
                double s = Q[i * nz + j];
                for (l = 0; l < nus; l++) s += o->Qfx[l * nxs + i] * o->Kf[l * nxs + j];
                o->P[i * nxs + j] = s;
                o->P[j * nxs + i] = s;
            }
        return 0;
    }
    rho = eliminate(C, nz, rp, nxs, nus, o->T, rs->perm);
    rs->rp = rp; rs->rho = rho; rs->pk = rp - rho;
    if (rs->pk > maxpend) return -1;
    nf = nus - rho;
    /* pivot block U_pi (rho x rho) and its inverse */
    if (rho > 0) {
        double U[NZM * NZM];
        for (i = 0; i < rho; i++)
            for (j = 0; j < rho; j++) U[i * rho + j] = C[i * nz + nxs + rs->perm[j]];
        if (inv_gj(U, rho, rho, o->Ui) != 0) return -1;
        /* Sx = -Ui C1x, Sf = -Ui U_f */
        for (i = 0; i < rho; i++) {
            for (j = 0; j < nxs; j++) {
                double s = 0.0;
                for (l = 0; l < rho; l++) s += o->Ui[i * rho + l] * C[l * nz + j];
                o->Sx[i * nxs + j] = -s;
            }
            for (j = 0; j < nf; j++) {
                double s = 0.0;
                for (l = 0; l < rho; l++) s += o->Ui[i * rho + l] * C[l * nz + nxs + rs->perm[rho + j]];
                o->Sf[i * nf + j] = -s;
            }
        }
    }
    for (i = 0; i < rs->pk; i++)
        for (j = 0; j < nxs; j++) o->G[i * nxs + j] = C[(rho + i) * nz + j];
    /* z = Tx x + Tf u_f (+ t0 from the right-hand side) */
    for (i = 0; i < nz * nxs; i++) Tx[i] = 0.0;
    for (i = 0; i < nz * nf; i++) Tf[i] = 0.0;
    for (i = 0; i < nxs; i++) Tx[i * nxs + i] = 1.0;
    for (i = 0; i < rho; i++) {
        int row = nxs + rs->perm[i];
        for (j = 0; j < nxs; j++) Tx[row * nxs + j] = o->Sx[i * nxs + j];
        for (j = 0; j < nf; j++) Tf[row * nf + j] = o->Sf[i * nf + j];
    }
    for (j = 0; j < nf; j++) Tf[(nxs + rs->perm[rho + j]) * nf + j] = 1.0;
    /* Q_ff = Tf'Q Tf, Q_fx = Tf'Q Tx, P = Tx'Q Tx + Q_fx'K_f */
    for (a = 0; a < nz; a++)
        for (j = 0; j < nf; j++) {
            double s = 0.0;
            for (b = 0; b < nz; b++) s += Q[a * nz + b] * Tf[b * nf + j];
            QT[a * nf + j] = s;
        }
    for (i = 0; i < nf; i++)
        for (j = 0; j < nf; j++) {
            double s = 0.0;
            for (a = 0; a < nz; a++) s += Tf[a * nf + i] * QT[a * nf + j];
            Qff[i * nf + j] = s;
        }
    for (i = 0; i < nf; i++)
        for (j = 0; j < nxs; j++) {
            double s = 0.0;
            for (a = 0; a < nz; a++) s += QT[a * nf + i] * Tx[a * nxs + j];
            o->Qfx[i * nxs + j] = s;
        }
    if (nf > 0) {
        for (i = 0; i < nf * nf; i++) o->Lf[i] = Qff[i];
        if (chol(o->Lf, nf) != 0) return 1;
        for (j = 0; j < nxs; j++) {
            double col[NZM];
            for (i = 0; i < nf; i++) col[i] = o->Qfx[i * nxs + j];
            chol_solve(o->Lf, nf, col);
            for (i = 0; i < nf; i++) o->Kf[i * nxs + j] = -col[i];
        }
    }
    if (nxs > 0) {
        double QX[NZM * NXM];
        for (a = 0; a < nz; a++)
            for (j = 0; j < nxs; j++) {
                double s = 0.0;
                for (b = 0; b < nz; b++) s += Q[a * nz + b] * Tx[b * nxs + j];
                QX[a * nxs + j] = s;
            }
        for (i = 0; i < nxs; i++)
            for (j = 0; j <= i; j++) {
                double s = 0.0;
                for (a = 0; a < nz; a++) s += Tx[a * nxs + i] * QX[a * nxs + j];
                for (l = 0; l < nf; l++) s += o->Qfx[l * nxs + i] * o->Kf[l * nxs + j];
                o->P[i * nxs + j] = s;
                o->P[j * nxs + i] = s;
            }
    }
    return 0;
}

/* per-stage array views (k = 0..N-1, k = N for the last problem on x_0) */
static rout stage_out(const nat *S, int k)
{
    rout o;
    const int nx = S->nx, nu = S->nu;
    const rstage *rs = k < S->N ? &S->stg[k] : &S->rlast;
    o.Ui = S->rUi + (size_t)k * nu * nu;
    o.Sx = S->rSx + (size_t)k * nu * nx;
    o.Sf = S->rSf + (size_t)k * nu * nu;
    o.Lf = S->rLf + (size_t)k * nu * nu;
    o.Qfx = S->rQfx + (size_t)k * nu * nx;
    o.Kf = S->rKf + (size_t)k * nu * nx;
    o.P = S->P + (size_t)k * nx * nx;
    o.G = S->rG + (size_t)k * nx * nx;
    o.T = rs->ts >= 0 ? S->rT + (size_t)rs->ts * RM * RM : NULL;
    return o;
}

/* Soft dynamics (the restoration phase): the defect d = x_{k+1} - (J_k z_k + e_k) is
   penalised by soft/2 |d|^2 instead of being zero. With the cost-to-go 1/2 x'Px + p'x
   of x_{k+1} (its fixed states held at zero step), minimising over x_{k+1} for a given
   y = J_k z_k + e_k gives x_F = M^-1 (soft y_F - p_F), M = soft I + P_FF on the free
   states F, and a cost-to-go of y with Hessian Ph = soft I - soft^2 M^-1 on F, soft I
   on the fixed states. soft_next factors M into L (ld nx) and writes Ph; -1 if M is not
   positive definite. */
static int soft_next(const nat *S, int k1, const double *P, double *L, double *Ph)
{
    const int nx = S->nx;
    int F[NXM], nf = 0, i, j;
    const double w = S->soft;
    for (i = 0; i < nx; i++) if (!(S->vf[S->xs[k1] + i] & F_FIX)) F[nf++] = i;
    for (i = 0; i < nf; i++)
        for (j = 0; j < nf; j++) L[i * nf + j] = P[F[i] * nx + F[j]] + (i == j ? w : 0.0);
    if (nf > 0 && chol(L, nf) != 0) return -1;
    for (i = 0; i < nx * nx; i++) Ph[i] = 0.0;
    for (i = 0; i < nx; i++) Ph[i * nx + i] = w;
    for (j = 0; j < nf; j++) {
        double col[NXM];
        for (i = 0; i < nf; i++) col[i] = i == j ? 1.0 : 0.0;
        chol_solve(L, nf, col);
        for (i = 0; i < nf; i++) Ph[F[i] * nx + F[j]] -= w * w * col[i];
    }
    return 0;
}

/* x_{k+1} of soft dynamics for y (in place): x_F = M^-1 (soft y_F - p_F), fixed ones 0 */
static void soft_state(const nat *S, int k1, const double *L, const double *p, double *y)
{
    const int nx = S->nx;
    int F[NXM], nf = 0, i;
    double t[NXM];
    for (i = 0; i < nx; i++) if (!(S->vf[S->xs[k1] + i] & F_FIX)) F[nf++] = i;
    for (i = 0; i < nf; i++) t[i] = S->soft * y[F[i]] - p[F[i]];
    if (nf > 0) chol_solve(L, nf, t);
    for (i = 0; i < nx; i++) y[i] = 0.0;
    for (i = 0; i < nf; i++) y[F[i]] = t[i];
}

/* Factorise the stage QP with regularisation dlt on the non-fixed variables.
   0 ok; 1 wrong inertia (some Q_ff not positive definite); -1 constraints that the
   inputs cannot meet (rank-deficient rows). */
static int ric_factor(nat *S, double dlt)
{
    const int N = S->N, nx = S->nx, nu = S->nu, nz = S->nz;
    int k, i, j, l, rc;
    double PJ[NXM * NZM], C[RM * NZM];
    S->tused = 0;
    /* stage N: P_N = H_N + dlt, pending rows = the fixed states of x_N */
    {
        const double *HN = S->H + N * nz * nz;
        double *PN = S->P + N * nx * nx, *GN = S->rG + (size_t)N * nx * nx;
        int pk = 0;
        for (i = 0; i < nx; i++)
            for (j = 0; j < nx; j++) PN[i * nx + j] = HN[i * nz + j];
        for (i = 0; i < nx; i++) {
            if (!(S->vf[S->xs[N] + i] & F_FIX)) { PN[i * nx + i] += dlt; continue; }
            if (S->soft > 0.0) continue;   /* held by soft_next */
            for (j = 0; j < nx; j++) GN[pk * nx + j] = i == j ? 1.0 : 0.0;
            pk++;
        }
        S->stg[N].pk = pk;
    }
    for (k = N - 1; k >= 0; k--) {
        const double *Hk = S->H + k * nz * nz, *J = S->Jd + k * nx * nz;
        const double *Pn = S->P + (k + 1) * nx * nx, *Gn = S->rG + (size_t)(k + 1) * nx * nx;
        double Ph[NXM * NXM];
        double *Q = S->rQ + (size_t)k * nz * nz;
        const int pn = S->stg[k + 1].pk;
        int rp = 0;
        rout o;
        if (S->soft > 0.0) {
            /* M's factor goes where stage k + 1's pending rows would be (it has none) */
            if (soft_next(S, k + 1, Pn, S->rG + (size_t)(k + 1) * nx * nx, Ph) != 0) return 1;
            Pn = Ph;
        }
        for (i = 0; i < nx; i++)
            for (j = 0; j < nz; j++) {
                double s = 0.0;
                for (l = 0; l < nx; l++) s += Pn[i * nx + l] * J[l * nz + j];
                PJ[i * nz + j] = s;
            }
        for (i = 0; i < nz; i++)
            for (j = 0; j <= i; j++) {
                double s = Hk[i * nz + j];
                for (l = 0; l < nx; l++) s += J[l * nz + i] * PJ[l * nz + j];
                Q[i * nz + j] = s;
                Q[j * nz + i] = s;
            }
        for (i = 0; i < nz; i++)
            if (!(S->vf[S->xs[k] + i] & F_FIX)) Q[i * nz + i] += dlt;
        /* rows: pending G J, then the fixed states of x_k */
        for (i = 0; i < pn; i++, rp++)
            for (j = 0; j < nz; j++) {
                double s = 0.0;
                for (l = 0; l < nx; l++) s += Gn[i * nx + l] * J[l * nz + j];
                C[rp * nz + j] = s;
            }
        for (i = 0; i < nz; i++) {
            if (!(S->vf[S->xs[k] + i] & F_FIX)) continue;
            if (S->soft > 0.0 && k > 0) continue;   /* held by soft_next of stage k - 1 */
            if (i >= nx) return -1;   /* fixed inputs are rejected by setup() */
            for (j = 0; j < nz; j++) C[rp * nz + j] = i == j ? 1.0 : 0.0;
            rp++;
        }
        S->stg[k].ts = -1;
        if (rp > 0) {
            if (S->tused >= S->tslots) return -1;
            S->stg[k].ts = S->tused++;
        }
        o = stage_out(S, k);
        rc = stage_elim(Q, C, rp, nx, nu, nx, &S->stg[k], &o);
        if (rc != 0) return rc;
    }
    /* the last problem: x_0 with the pending rows of stage 0 */
    {
        rout o;
        S->rlast.ts = -1;
        if (S->stg[0].pk > 0) {
            if (S->tused >= S->tslots) return -1;
            S->rlast.ts = S->tused++;
        }
        o = stage_out(S, N);
        const int p0 = S->stg[0].pk;
        const double *G0 = S->rG;
        double P0[NXM * NXM];
        for (i = 0; i < p0; i++)
            for (j = 0; j < nx; j++) C[i * nx + j] = G0[i * nx + j];
        for (i = 0; i < nx * nx; i++) P0[i] = S->P[i];
        o.P = S->Plast;
        o.G = S->Glast;
        rc = stage_elim(P0, C, p0, 0, nx, RM, &S->rlast, &o);
        if (rc != 0) return rc;
    }
    return 0;
}

/* One back-solve: gradient hq (n, indexed like w), dynamics right-hand sides eq (by
   row; dx_{k+1} = J_k z_k + eq), out dw (n) and the dynamics multipliers dy (the
   dynamics rows of dy). */
static void ric_solve(nat *S, const double *hq, const double *eq, double *dw, double *dy)
{
    const int N = S->N, nx = S->nx, nu = S->nu, nz = S->nz;
    int k, i, j, l;
    double b[NXM], c[RM], cp[RM], t0[NZM], qq[NZM], mu[RM];
    for (i = 0; i < nx; i++) S->pv[N * nx + i] = hq[S->xs[N] + i];
    for (i = 0; i < S->stg[N].pk; i++) S->rg[N * RM + i] = 0.0;   /* fixed: zero step */
    for (k = N - 1; k >= 0; k--) {
        const double *J = S->Jd + k * nx * nz, *Pn = S->P + (k + 1) * nx * nx;
        const double *pn = S->pv + (k + 1) * nx, *ek = eq + S->dr[k];
        const double *Gn = S->rG + (size_t)(k + 1) * nx * nx, *gn = S->rg + (k + 1) * RM;
        const double *Q = S->rQ + (size_t)k * nz * nz;
        const rstage *rs = &S->stg[k];
        const int pnr = S->stg[k + 1].pk, rho = rs->rho, nf = nu - rho;
        rout o = stage_out(S, k);
        double *s0 = S->rs0 + k * (NUM + NXM), *kf = S->rkf + k * (NUM + NXM);
        double *pk = S->pv + k * nx, *gk = S->rg + k * RM;
        if (S->soft > 0.0) {
            /* gradient of the soft cost-to-go at y = e: soft (e - x(e)) */
            for (i = 0; i < nx; i++) b[i] = ek[i];
            soft_state(S, k + 1, S->rG + (size_t)(k + 1) * nx * nx, pn, b);
            for (i = 0; i < nx; i++) b[i] = S->soft * (ek[i] - b[i]);
        } else {
            for (i = 0; i < nx; i++) {
                double s = pn[i];
                for (j = 0; j < nx; j++) s += Pn[i * nx + j] * ek[j];
                b[i] = s;
            }
        }
        for (j = 0; j < nz; j++) {
            double s = hq[S->xs[k] + j];
            for (i = 0; i < nx; i++) s += J[i * nz + j] * b[i];
            qq[j] = s;
        }
        /* rows' right-hand side: g - G e for the pending rows, 0 for fixed states */
        for (i = 0; i < rs->rp; i++) c[i] = 0.0;
        for (i = 0; i < pnr; i++) {
            double s = gn[i];
            for (j = 0; j < nx; j++) s -= Gn[i * nx + j] * ek[j];
            c[i] = s;
        }
        for (i = 0; i < rs->rp; i++) {
            double s = 0.0;
            for (j = 0; j < rs->rp; j++) s += o.T[i * RM + j] * c[j];
            cp[i] = s;
        }
        for (i = 0; i < rs->pk; i++) gk[i] = cp[rho + i];
        for (i = 0; i < rho; i++) {
            double s = 0.0;
            for (j = 0; j < rho; j++) s += o.Ui[i * rho + j] * cp[j];
            s0[i] = s;
        }
        for (i = 0; i < nz; i++) t0[i] = 0.0;
        for (i = 0; i < rho; i++) t0[nx + rs->perm[i]] = s0[i];
        for (i = 0; i < nz; i++) {
            double s = qq[i];
            for (j = 0; j < nz; j++) s += Q[i * nz + j] * t0[j];
            qq[i] = s;
        }
        /* q_f = Tf' qq, q_x' = Tx' qq */
        {
            double qf[NZM], qx[NXM];
            for (j = 0; j < nf; j++) {
                double s = qq[nx + rs->perm[rho + j]];
                for (i = 0; i < rho; i++) s += o.Sf[i * nf + j] * qq[nx + rs->perm[i]];
                qf[j] = s;
            }
            for (j = 0; j < nx; j++) {
                double s = qq[j];
                for (i = 0; i < rho; i++) s += o.Sx[i * nx + j] * qq[nx + rs->perm[i]];
                qx[j] = s;
            }
            for (j = 0; j < nf; j++) kf[j] = -qf[j];
            if (nf > 0) chol_solve(o.Lf, nf, kf);
            for (i = 0; i < nx; i++) {
                double s = qx[i];
                for (l = 0; l < nf; l++) s += o.Qfx[l * nx + i] * kf[l];
                pk[i] = s;
            }
        }
    }
    /* the last problem on x_0 */
    {
        const rstage *rs = &S->rlast;
        const int rho = rs->rho, nf = nx - rho;
        rout o = stage_out(S, N);
        double *x0 = dw + S->xs[0], xf[NXM], g0[NXM + 1];
        for (i = 0; i < rs->rp; i++) {
            double s = 0.0;
            for (j = 0; j < rs->rp; j++) s += o.T[i * RM + j] * S->rg[j];
            cp[i] = s;
        }
        for (i = 0; i < nx; i++) x0[i] = 0.0;
        for (i = 0; i < rho; i++) {
            double s = 0.0;
            for (j = 0; j < rho; j++) s += o.Ui[i * rho + j] * cp[j];
            t0[i] = s;
        }
        /* qq = p_0 + P_0 t0 (t0 in x_0 coordinates) */
        for (i = 0; i < nx; i++) b[i] = 0.0;
        for (i = 0; i < rho; i++) b[rs->perm[i]] = t0[i];
        for (i = 0; i < nx; i++) {
            double s = S->pv[i];
            for (j = 0; j < nx; j++) s += S->P[i * nx + j] * b[j];
            qq[i] = s;
        }
        for (j = 0; j < nf; j++) {
            double s = qq[rs->perm[rho + j]];
            for (i = 0; i < rho; i++) s += o.Sf[i * nf + j] * qq[rs->perm[i]];
            xf[j] = -s;
        }
        if (nf > 0) chol_solve(o.Lf, nf, xf);
        for (j = 0; j < nf; j++) x0[rs->perm[rho + j]] = xf[j];
        for (i = 0; i < rho; i++) {
            double s = t0[i];
            for (j = 0; j < nf; j++) s += o.Sf[i * nf + j] * xf[j];
            x0[rs->perm[i]] = s;
        }
        /* multipliers of stage 0's pending rows: U_pi' mu_1 = -(P_0 x_0 + p_0)_pi */
        for (i = 0; i < nx; i++) {
            double s = S->pv[i];
            for (j = 0; j < nx; j++) s += S->P[i * nx + j] * x0[j];
            g0[i] = -s;
        }
        for (i = 0; i < rs->rp; i++) cp[i] = 0.0;
        for (i = 0; i < rho; i++) {
            double s = 0.0;
            for (j = 0; j < rho; j++) s += o.Ui[j * rho + i] * g0[rs->perm[j]];
            cp[i] = s;
        }
        for (i = 0; i < rs->rp; i++) {   /* lambda_0 = T' mu' */
            double s = 0.0;
            for (j = 0; j < rs->rp; j++) s += o.T[j * RM + i] * cp[j];
            S->rlam[i] = s;
        }
    }
    /* forward: inputs, states, row multipliers, dynamics multipliers */
    for (k = 0; k < N; k++) {
        const double *J = S->Jd + k * nx * nz, *Pn = S->P + (k + 1) * nx * nx;
        const double *pn = S->pv + (k + 1) * nx, *ek = eq + S->dr[k];
        const double *Gn = S->rG + (size_t)(k + 1) * nx * nx;
        const rstage *rs = &S->stg[k];
        const int rho = rs->rho, nf = nu - rho, pnr = S->stg[k + 1].pk;
        rout o = stage_out(S, k);
        const double *s0 = S->rs0 + k * (NUM + NXM), *kf = S->rkf + k * (NUM + NXM);
        double *z = dw + S->xs[k], *xn = dw + S->xs[k + 1], uf[NZM], r[NZM];
        for (j = 0; j < nf; j++) {
            double s = kf[j];
            for (i = 0; i < nx; i++) s += o.Kf[j * nx + i] * z[i];
            uf[j] = s;
            z[nx + rs->perm[rho + j]] = s;
        }
        for (i = 0; i < rho; i++) {
            double s = s0[i];
            for (j = 0; j < nx; j++) s += o.Sx[i * nx + j] * z[j];
            for (j = 0; j < nf; j++) s += o.Sf[i * nf + j] * uf[j];
            z[nx + rs->perm[i]] = s;
        }
        for (i = 0; i < nx; i++) {
            double s = ek[i];
            for (j = 0; j < nz; j++) s += J[i * nz + j] * z[j];
            xn[i] = s;
        }
        if (S->soft > 0.0) {
            /* restoration: the state minimising its soft defect; no multipliers */
            soft_state(S, k + 1, S->rG + (size_t)(k + 1) * nx * nx, pn, xn);
            for (i = 0; i < nx; i++) dy[S->dr[k] + i] = 0.0;
            continue;
        }
        /* mu' = [mu_1; lambda_k], mu_1 from the pivot columns of (Q z + q)_u with
           q = h + J'(P_{k+1} e + p_{k+1}) */
        for (i = 0; i < nx; i++) {
            double s = pn[i];
            for (j = 0; j < nx; j++) s += Pn[i * nx + j] * (xn[j]);
            b[i] = s;   /* P x+ + p */
        }
        for (i = 0; i < rho; i++) {
            int col = nx + rs->perm[i];
            double s = 0.0;
            for (j = 0; j < nz; j++) s += S->H[k * nz * nz + col * nz + j] * z[j];
            r[i] = s;
        }
        /* the gradient part of the input stationarity: h_u + B'(P x+ + p) and the
           regularisation on the inputs (the same as in Q) */
        for (i = 0; i < rho; i++) {
            int col = nx + rs->perm[i];
            double s = hq[S->xs[k] + col] + S->dreg * z[col];
            for (l = 0; l < nx; l++) s += J[l * nz + col] * b[l];
            r[i] = -(r[i] + s);
        }
        for (i = 0; i < rs->rp; i++) cp[i] = 0.0;
        for (i = 0; i < rho; i++) {
            double s = 0.0;
            for (j = 0; j < rho; j++) s += o.Ui[j * rho + i] * r[j];
            cp[i] = s;
        }
        for (i = 0; i < rs->pk; i++) cp[rho + i] = S->rlam[i];
        for (i = 0; i < rs->rp; i++) {
            double s = 0.0;
            for (j = 0; j < rs->rp; j++) s += o.T[j * RM + i] * cp[j];
            mu[i] = s;
        }
        /* y_k = -(P x+ + p + G' lambda_{k+1}); lambda_{k+1} = mu[0 .. pnr) */
        for (i = 0; i < nx; i++) {
            double s = b[i];
            for (j = 0; j < pnr; j++) s += Gn[j * nx + i] * mu[j];
            dy[S->dr[k] + i] = -s;
        }
        for (i = 0; i < pnr; i++) S->rlam[i] = mu[i];
    }
    /* the fixed states' steps are zero up to rounding in the recursion: make it exact */
    for (i = 0; i < S->n; i++) if (S->vf[i] & F_FIX) dw[i] = 0.0;
}

/* ---- evaluations --------------------------------------------------------------------- */

static int eval_fg(nat *S, const double *w, double *f, double *g)
{
    skerry_nlp_problem *p = S->p;
    S->evals++;
    if (p->f(p->ctx, w, f) != 0 || !isfinite(*f)) return -1;
    if (S->m > 0 && (p->g(p->ctx, w, g) != 0 || !finite_all(g, S->m))) return -1;
    return 0;
}

static int eval_grad_jac(nat *S)
{
    skerry_nlp_problem *p = S->p;
    if (p->grad_f(p->ctx, S->w, S->gf) != 0 || !finite_all(S->gf, S->n)) return -1;
    if (S->m > 0 && (p->jac_values(p->ctx, S->w, S->jv) != 0 || !finite_all(S->jv, S->nnzj)))
        return -1;
    return 0;
}

/* Jacobian and gradient at the trial point into jvt, gft: 1 if both are finite */
static int eval_trial_derivs(nat *S)
{
    skerry_nlp_problem *p = S->p;
    if (S->m > 0 && (p->jac_values(p->ctx, S->wt, S->jvt) != 0 || !finite_all(S->jvt, S->nnzj)))
        return 0;
    if (p->grad_f(p->ctx, S->wt, S->gft) != 0 || !finite_all(S->gft, S->n)) return 0;
    return 1;
}

static int eval_hess(nat *S, double obj_factor, const double *y)
{
    skerry_nlp_problem *p = S->p;
    if (S->nnzh == 0) return 0;
    if (p->hess_values(p->ctx, S->w, obj_factor, y, S->hv) != 0 || !finite_all(S->hv, S->nnzh))
        return -1;
    return 0;
}

/* ---- residuals, the condensed QP, the step ------------------------------------------- */

static double lo_gap(double x, double l) { return x - l; }

/* c (rc), r_w, r_s, Sigma_w, Sigma_s at the current iterate for barrier mu */
static void residuals(nat *S, double mu)
{
    const skerry_nlp_problem *p = S->p;
    int i, n = S->n, m = S->m;
    for (i = 0; i < n; i++) { S->rw[i] = S->gf[i] + S->jty[i]; S->sw[i] = 0.0; }
    for (i = 0; i < n; i++) {
        unsigned f = S->vf[i];
        if (f & F_FIX) { S->rw[i] = 0.0; continue; }
        if (f & F_LO) {
            double d = lo_gap(S->w[i], p->w_l[i]);
            S->rw[i] -= mu / d; S->sw[i] += S->zl[i] / d;
            if (!(f & F_UP)) S->rw[i] += KAPPA_D * mu;
        }
        if (f & F_UP) {
            double d = p->w_u[i] - S->w[i];
            S->rw[i] += mu / d; S->sw[i] += S->zu[i] / d;
            if (!(f & F_LO)) S->rw[i] -= KAPPA_D * mu;
        }
    }
    for (i = 0; i < m; i++) {
        unsigned f = S->rf[i];
        if (f & F_DYN) { S->rc[i] = S->g[i] - p->g_l[i]; S->rs[i] = 0.0; S->ss[i] = 0.0; continue; }
        S->rc[i] = S->g[i] - S->s[i];
        S->rs[i] = -S->y[i];
        S->ss[i] = 0.0;
        if (f & F_LO) {
            double d = S->s[i] - p->g_l[i];
            S->rs[i] -= mu / d; S->ss[i] += S->vl[i] / d;
            if (!(f & F_UP)) S->rs[i] += KAPPA_D * mu;
        }
        if (f & F_UP) {
            double d = p->g_u[i] - S->s[i];
            S->rs[i] += mu / d; S->ss[i] += S->vu[i] / d;
            if (!(f & F_LO)) S->rs[i] -= KAPPA_D * mu;
        }
    }
}

/* Right-hand side of the condensed QP for constraint residuals cr (rc, or a
   second-order correction): h = r_w + J_I^T (Sigma_s cr_I + r_s), e = -cr_E. */
static void rhs(nat *S, const double *cr)
{
    int i, q, a;
    for (i = 0; i < S->n; i++) S->h[i] = S->rw[i];
    for (i = 0; i < S->m; i++) if (S->rf[i] & F_DYN) S->e[i] = -cr[i];
    for (q = 0; q < S->ni; q++) {
        int r = S->ineq[q], st = S->rst[r];
        double rr = S->ss[r] * cr[r] + S->rs[r];
        if (st < 0) continue;
        for (a = S->ip[r]; a < S->ip[r + 1]; a++)
            S->h[S->xs[st] + S->jd[S->ie[a]]] += S->jv[S->ie[a]] * rr;
    }
    for (i = 0; i < S->n; i++) if (S->vf[i] & F_FIX) S->h[i] = 0.0;
}

/* The dynamics blocks Jd (A_k, B_k) from the Jacobian values. -1 if a dynamics row's
   coefficient of x_{k+1} is not 1. */
static int dyn_blocks(nat *S)
{
    int a;
    memset(S->Jd, 0, sizeof(double) * (size_t)S->N * (size_t)S->nx * (size_t)S->nz);
    for (a = S->ip[S->m]; a < S->nnzj; a++) {
        int t = S->ie[a];
        if (S->jd[t] >= 0) S->Jd[S->jd[t]] -= S->jv[t];
        else if (S->jv[t] != 1.0) return -1;
    }
    return 0;
}

/* H_k += J_I^T diag(sig) J_I for the inequality rows of every stage (sig NULL: unit
   weights): the lower triangle from each row (its entries sorted by local column),
   then the upper triangle mirrored from it. */
static void condense(nat *S, const double *sig)
{
    const int nz = S->nz;
    int q, a, b, k, i, j;
    for (q = 0; q < S->ni; q++) {
        const int r = S->ineq[q], st = S->rst[r], a0 = S->ip[r], ne = S->ip[r + 1] - a0;
        const double sg = sig ? sig[r] : 1.0;
        double v[NZM], *Hk;
        int lc[NZM];
        if (st < 0 || sg == 0.0) continue;
        Hk = S->H + st * nz * nz;
        for (a = 0; a < ne; a++) {
            int t = S->ie[a0 + a];
            lc[a] = S->jd[t];
            v[a] = S->jv[t];
        }
        for (a = 0; a < ne; a++) {
            const double sa = sg * v[a];
            double *row = Hk + lc[a] * nz;
            for (b = 0; b <= a; b++) row[lc[b]] += sa * v[b];
        }
    }
    for (k = 0; k <= S->N; k++) {
        double *Hk = S->H + k * nz * nz;
        for (i = 0; i < nz; i++)
            for (j = 0; j < i; j++) Hk[j * nz + i] = Hk[i * nz + j];
    }
}

/* Stage blocks H (W + Sigma_w + J_I^T Sigma_s J_I), A/B, and the right-hand side h, e.
   Returns -1 if a dynamics row's coefficient of x_{k+1} is not 1. */
static int build_qp(nat *S)
{
    const int N = S->N, nz = S->nz;
    int i, t;
    for (i = 0; i < (N + 1) * nz * nz; i++) S->H[i] = 0.0;
    for (t = 0; t < S->nnzh; t++) {
        S->H[S->hd[t]] += S->hv[t];
        if (S->hd2[t] >= 0) S->H[S->hd2[t]] += S->hv[t];
    }
    for (i = 0; i < S->n; i++) {
        int kk = S->vst[i], l = S->vloc[i];
        S->H[kk * nz * nz + l * nz + l] += S->sw[i];
    }
    if (dyn_blocks(S) != 0) return -1;
    condense(S, S->ss);
    rhs(S, S->rc);
    return 0;
}

/* Factorise with inertia correction (Ipopt's rules for delta_w). 0 ok, -1 failed. */
static int factor(nat *S)
{
    double d;
    int tries;
    if (ric_factor(S, 0.0) == 0) { S->delta_w = 0.0; S->dreg = 0.0; return 0; }
    d = S->delta_last == 0.0 ? DELTA_W0 : fmax(DELTA_WMIN, KAPPA_WM * S->delta_last);
    for (tries = 0; tries < 80; tries++) {
        if (ric_factor(S, d) == 0) {
            S->delta_w = d; S->delta_last = d; S->dreg = d;
            return 0;
        }
        d *= S->delta_last == 0.0 ? KAPPA_WPB : KAPPA_WP;
        if (d > DELTA_WMAX) break;
    }
    return -1;
}

/* The primal-dual steps of the bound multipliers (zl, zu) of one quantity x in
   [lo, hi] with flags fl, for its step dx. */
static void mult_step(unsigned fl, double x, double dx, double lo, double hi, double zl,
                      double zu, double mu, double *dzl, double *dzu)
{
    *dzl = *dzu = 0.0;
    if (fl & F_LO) {
        double d = x - lo;
        *dzl = mu / d - zl - zl / d * dx;
    }
    if (fl & F_UP) {
        double d = hi - x;
        *dzu = mu / d - zu + zu / d * dx;
    }
}

/* Recover ds, dy (inequality rows) and the bound multiplier steps from dw. */
static void recover(nat *S, double mu)
{
    const skerry_nlp_problem *p = S->p;
    int i, q, a;
    for (q = 0; q < S->ni; q++) {
        int r = S->ineq[q];
        double jd = 0.0;
        for (a = S->ip[r]; a < S->ip[r + 1]; a++) jd += S->jv[S->ie[a]] * S->dw[S->jc[S->ie[a]]];
        S->ds[r] = jd + S->rc[r];
        if (S->soft > 0.0) S->ds[r] = S->ds[r] * (1.0 - S->ss[r]) - S->rs[r];   /* restore() */
        S->dy[r] = S->ss[r] * S->ds[r] + S->rs[r];
    }
    for (i = 0; i < S->m; i++) if (S->rf[i] & F_DYN) S->ds[i] = 0.0;
    for (i = 0; i < S->n; i++)
        mult_step(S->vf[i], S->w[i], S->dw[i], p->w_l[i], p->w_u[i], S->zl[i], S->zu[i], mu,
                  &S->dzl[i], &S->dzu[i]);
    for (i = 0; i < S->m; i++)
        mult_step(S->rf[i], S->s[i], S->ds[i], p->g_l[i], p->g_u[i], S->vl[i], S->vu[i], mu,
                  &S->dvl[i], &S->dvu[i]);
}

/* ---- merit quantities ---------------------------------------------------------------- */

static double theta_of(const nat *S, const double *g, const double *s)
{
    double th = 0.0;
    int i;
    for (i = 0; i < S->m; i++)
        th += fabs(S->rf[i] & F_DYN ? g[i] - S->p->g_l[i] : g[i] - s[i]);
    return th;
}

/* Adds the log-barrier terms of one bounded quantity x in [lo, hi] (flags fl: which
   sides are finite) to *ph, with the linear damping of a one-sided bound; 0 when x
   is not strictly inside (the barrier is +inf there). */
static int barrier_terms(unsigned fl, double x, double lo, double hi, double mu, double *ph)
{
    if (fl & F_LO) {
        double d = x - lo;
        if (!(d > 0.0)) return 0;
        *ph -= mu * log(d);
        if (!(fl & F_UP)) *ph += KAPPA_D * mu * d;
    }
    if (fl & F_UP) {
        double d = hi - x;
        if (!(d > 0.0)) return 0;
        *ph -= mu * log(d);
        if (!(fl & F_LO)) *ph += KAPPA_D * mu * d;
    }
    return 1;
}

/* barrier objective; +inf outside the bounds */
static double phi_of(const nat *S, double f, const double *w, const double *s, double mu)
{
    const skerry_nlp_problem *p = S->p;
    double ph = f;
    int i;
    for (i = 0; i < S->n; i++)
        if (!barrier_terms(S->vf[i], w[i], p->w_l[i], p->w_u[i], mu, &ph)) return HUGE_VAL;
    for (i = 0; i < S->m; i++)
        if (!barrier_terms(S->rf[i], s[i], p->g_l[i], p->g_u[i], mu, &ph)) return HUGE_VAL;
    return ph;
}

/* Adds the slope along dx of barrier_terms' terms of x in [lo, hi] to *d. */
static void barrier_slope(unsigned fl, double x, double dx, double lo, double hi, double mu,
                          double *d)
{
    if (fl & F_LO) {
        *d -= mu * dx / (x - lo);
        if (!(fl & F_UP)) *d += KAPPA_D * mu * dx;
    }
    if (fl & F_UP) {
        *d += mu * dx / (hi - x);
        if (!(fl & F_LO)) *d -= KAPPA_D * mu * dx;
    }
}

/* directional derivative of the barrier objective along (dw, ds) */
static double dphi(const nat *S, double mu)
{
    const skerry_nlp_problem *p = S->p;
    double d = 0.0;
    int i;
    for (i = 0; i < S->n; i++) {
        unsigned fl = S->vf[i];
        if (fl & F_FIX) continue;
        d += S->gf[i] * S->dw[i];
        barrier_slope(fl, S->w[i], S->dw[i], p->w_l[i], p->w_u[i], mu, &d);
    }
    for (i = 0; i < S->m; i++)
        barrier_slope(S->rf[i], S->s[i], S->ds[i], p->g_l[i], p->g_u[i], mu, &d);
    return d;
}

/* fraction to the boundary of one quantity x in [lo, hi] (flags fl) along dx, given
   the smallest step a so far */
static double frac_one(unsigned fl, double x, double dx, double lo, double hi, double tau,
                       double a)
{
    if ((fl & F_LO) && dx < 0.0) {
        double t = -tau * (x - lo) / dx;
        if (t < a) a = t;
    }
    if ((fl & F_UP) && dx > 0.0) {
        double t = tau * (hi - x) / dx;
        if (t < a) a = t;
    }
    return a;
}

/* largest alpha in (0, 1] with x + alpha dx >= (1 - tau)(x - bound) for every bound */
static double frac_primal(const nat *S, double tau)
{
    const skerry_nlp_problem *p = S->p;
    double a = 1.0;
    int i;
    for (i = 0; i < S->n; i++)
        a = frac_one(S->vf[i], S->w[i], S->dw[i], p->w_l[i], p->w_u[i], tau, a);
    for (i = 0; i < S->m; i++)
        a = frac_one(S->rf[i], S->s[i], S->ds[i], p->g_l[i], p->g_u[i], tau, a);
    return a;
}

static double frac_vec(const double *z, const double *dz, int n, double tau, double a)
{
    int i;
    for (i = 0; i < n; i++)
        if (dz[i] < 0.0 && z[i] > 0.0) {
            double t = -tau * z[i] / dz[i];
            if (t < a) a = t;
        }
    return a;
}

static double frac_dual(const nat *S, double tau)
{
    double a = 1.0;
    a = frac_vec(S->zl, S->dzl, S->n, tau, a);
    a = frac_vec(S->zu, S->dzu, S->n, tau, a);
    a = frac_vec(S->vl, S->dvl, S->m, tau, a);
    a = frac_vec(S->vu, S->dvu, S->m, tau, a);
    return a;
}

/* J'y (n) at the current Jacobian and multipliers: used by the optimality error and
   the residuals (call after y or the Jacobian changed). */
static void update_jty(nat *S)
{
    int i, t;
    for (i = 0; i < S->n; i++) S->jty[i] = 0.0;
    for (t = 0; t < S->nnzj; t++) S->jty[S->jc[t]] += S->jv[t] * S->y[S->jr[t]];
}

/* The parts of Ipopt's scaled optimality error that do not depend on mu: dual and
   primal infeasibility (max norms) and the scalings s_d, s_c. */
typedef struct err_parts { double du, pr, sd, sc; } err_parts;

static err_parts opt_parts(const nat *S)
{
    const skerry_nlp_problem *p = S->p;
    double du = 0.0, pr = 0.0, sy = 0.0, sz = 0.0, sd, sc;
    int i, nz = 0;
    err_parts e;
    for (i = 0; i < S->n; i++) {
        unsigned fl = S->vf[i];
        double r;
        if (fl & F_FIX) continue;
        r = S->gf[i] + S->jty[i];
        if (fl & F_LO) { r -= S->zl[i]; sz += S->zl[i]; nz++; }
        if (fl & F_UP) { r += S->zu[i]; sz += S->zu[i]; nz++; }
        if (fabs(r) > du) du = fabs(r);
    }
    for (i = 0; i < S->m; i++) {
        unsigned fl = S->rf[i];
        double c = fabs(fl & F_DYN ? S->g[i] - p->g_l[i] : S->g[i] - S->s[i]), r;
        if (c > pr) pr = c;
        sy += fabs(S->y[i]);
        if (fl & F_DYN) continue;
        r = -S->y[i];
        if (fl & F_LO) { r -= S->vl[i]; sz += S->vl[i]; nz++; }
        if (fl & F_UP) { r += S->vu[i]; sz += S->vu[i]; nz++; }
        if (fabs(r) > du) du = fabs(r);
    }
    sd = (sy + sz) / (double)(S->m + nz > 0 ? S->m + nz : 1);
    sc = nz > 0 ? sz / nz : 0.0;
    e.du = du; e.pr = pr;
    e.sd = sd > S_MAX ? sd / S_MAX : 1.0;
    e.sc = sc > S_MAX ? sc / S_MAX : 1.0;
    return e;
}

/* the largest complementarity error |gap z - mu| of one quantity x in [lo, hi] and co */
static double compl_max(unsigned fl, double x, double lo, double hi, double zl, double zu,
                        double mu, double co)
{
    if (fl & F_LO) { double c = fabs((x - lo) * zl - mu); if (c > co) co = c; }
    if (fl & F_UP) { double c = fabs((hi - x) * zu - mu); if (c > co) co = c; }
    return co;
}

/* Ipopt's scaled optimality error for barrier mu from its mu-free parts. */
static double opt_error(const nat *S, const err_parts *e, double mu)
{
    const skerry_nlp_problem *p = S->p;
    double co = 0.0;
    int i;
    for (i = 0; i < S->n; i++)
        co = compl_max(S->vf[i], S->w[i], p->w_l[i], p->w_u[i], S->zl[i], S->zu[i], mu, co);
    for (i = 0; i < S->m; i++)
        co = compl_max(S->rf[i], S->s[i], p->g_l[i], p->g_u[i], S->vl[i], S->vu[i], mu, co);
    return fmax(e->du / e->sd, fmax(e->pr, co / e->sc));
}

/* ---- initial point --------------------------------------------------------------------- */

static double push(double x, double l, double u, int hl, int hu, double bp, double bf)
{
    if (hl && hu) {
        double pl = fmin(bp * fmax(1.0, fabs(l)), bf * (u - l));
        double pu = fmin(bp * fmax(1.0, fabs(u)), bf * (u - l));
        if (x < l + pl) x = l + pl;
        if (x > u - pu) x = u - pu;
    } else if (hl) {
        double pl = bp * fmax(1.0, fabs(l));
        if (x < l + pl) x = l + pl;
    } else if (hu) {
        double pu = bp * fmax(1.0, fabs(u));
        if (x > u - pu) x = u - pu;
    }
    return x;
}

/* least-squares multipliers y (Ipopt's constr_mult_init_max): the QP with H = I and
   gradient grad f - z_l + z_u, slacks with unit weight; y = 0 if max |y| > 1e3 */
static int init_mult(nat *S)
{
    int i, q, a;
    const int nz = S->nz;
    double mx = 0.0;
    for (i = 0; i < (S->N + 1) * nz * nz; i++) S->H[i] = 0.0;
    for (i = 0; i < S->n; i++) {
        int l = S->vloc[i];
        unsigned fl = S->vf[i];
        S->H[S->vst[i] * nz * nz + l * nz + l] = 1.0;
        S->h[i] = (fl & F_FIX) ? 0.0
                : S->gf[i] - ((fl & F_LO) ? S->zl[i] : 0.0) + ((fl & F_UP) ? S->zu[i] : 0.0);
    }
    if (dyn_blocks(S) != 0) return -1;
    condense(S, NULL);
    for (i = 0; i < S->m; i++) S->e[i] = 0.0;
    for (q = 0; q < S->ni; q++) {
        int r = S->ineq[q], st = S->rst[r];
        double rs = ((S->rf[r] & F_UP) ? S->vu[r] : 0.0) - ((S->rf[r] & F_LO) ? S->vl[r] : 0.0);
        if (st < 0) continue;
        for (a = S->ip[r]; a < S->ip[r + 1]; a++) {
            int ta = S->ie[a];
            S->h[S->xs[st] + S->jd[ta]] += S->jv[ta] * rs;
        }
        S->rs[r] = rs;
    }
    S->dreg = 0.0;
    if (ric_factor(S, 0.0) != 0) {
        for (i = 0; i < S->m; i++) S->y[i] = 0.0;
        return 0;
    }
    ric_solve(S, S->h, S->e, S->dw, S->y);
    for (q = 0; q < S->ni; q++) {
        int r = S->ineq[q];
        double jd = 0.0;
        for (a = S->ip[r]; a < S->ip[r + 1]; a++) jd += S->jv[S->ie[a]] * S->dw[S->jc[S->ie[a]]];
        /* slack row: ds - y_I = -r_s with ds = J dw */
        S->y[r] = jd + S->rs[r];
    }
    for (i = 0; i < S->m; i++) if (fabs(S->y[i]) > mx) mx = fabs(S->y[i]);
    if (!(mx <= MULT_INIT_MAX))
        for (i = 0; i < S->m; i++) S->y[i] = 0.0;
    return 0;
}

/* Initial point, slacks, multipliers; evaluations at it. 0 ok, -1 NaN in a callback. */
static int init_point(nat *S)
{
    const skerry_nlp_problem *p = S->p;
    int i;
    for (i = 0; i < S->n; i++) {
        unsigned fl = S->vf[i];
        double x = p->w0[i];
        if (fl & F_FIX) x = p->w_l[i];
        else x = push(x, p->w_l[i], p->w_u[i], (fl & F_LO) != 0, (fl & F_UP) != 0, S->bpush,
                      S->bfrac);
        S->w[i] = x;
        S->zl[i] = (fl & F_LO) ? 1.0 : 0.0;
        S->zu[i] = (fl & F_UP) ? 1.0 : 0.0;
    }
    if (eval_fg(S, S->w, &S->f, S->g) != 0) return -1;
    for (i = 0; i < S->m; i++) {
        unsigned fl = S->rf[i];
        S->vl[i] = (fl & F_LO) ? 1.0 : 0.0;
        S->vu[i] = (fl & F_UP) ? 1.0 : 0.0;
        S->s[i] = (fl & F_DYN) ? p->g_l[i]
                : push(S->g[i], p->g_l[i], p->g_u[i], (fl & F_LO) != 0, (fl & F_UP) != 0,
                       S->sbpush, S->sbfrac);
        S->y[i] = 0.0;
    }
    if (eval_grad_jac(S) != 0) return -1;
    if (init_mult(S) != 0) return -2;
    return 0;
}

/* ---- filter ------------------------------------------------------------------------------ */

static int filter_ok(const nat *S, double th, double ph)
{
    int i;
    for (i = 0; i < S->nfil; i++)
        if (!(th < S->fth[i] || ph < S->fph[i])) return 0;
    return 1;
}

static void filter_add(nat *S, double th, double ph)
{
    int i, j = 0;
    double a = (1.0 - GAMMA_TH) * th, b = ph - GAMMA_PHI * th;
    /* drop entries dominated by the new one */
    for (i = 0; i < S->nfil; i++)
        if (!(S->fth[i] >= a && S->fph[i] >= b)) { S->fth[j] = S->fth[i]; S->fph[j] = S->fph[i]; j++; }
    S->nfil = j;
    if (S->nfil == S->fcap) {   /* full: drop the oldest */
        for (i = 1; i < S->nfil; i++) { S->fth[i - 1] = S->fth[i]; S->fph[i - 1] = S->fph[i]; }
        S->nfil--;
    }
    S->fth[S->nfil] = a; S->fph[S->nfil] = b; S->nfil++;
}

/* ---- the solve ------------------------------------------------------------------------------ */

static skerry_status map_status(int raw, const char **text)
{
    switch (raw) {
    case SK_NATIVE_CONVERGED: *text = "native: optimal solution found"; return SKERRY_OK;
    case SK_NATIVE_ITER_CAP: *text = "native: maximum number of iterations exceeded"; return SKERRY_W_BUDGET;
    case SK_NATIVE_BUDGET: *text = "native: stopped by the wall-clock budget"; return SKERRY_W_BUDGET;
    case SK_NATIVE_USER_STOP: *text = "native: stopped by the iterate callback"; return SKERRY_W_BUDGET;
    case SK_NATIVE_RESTORATION_FAILED: *text = "native: feasibility restoration failed"; return SKERRY_E_BACKEND;
    case SK_NATIVE_INFEASIBLE: *text = "native: converged to a point of local infeasibility"; return SKERRY_E_BACKEND;
    case SK_NATIVE_STEP_FAILED: *text = "native: error in step computation (regularisation exhausted)"; return SKERRY_E_BACKEND;
    case SK_NATIVE_NAN: *text = "native: invalid number in a callback (NaN or Inf)"; return SKERRY_E_BACKEND;
    case SK_NATIVE_BAD_PROBLEM: *text = "native: problem without a usable stage structure"; return SKERRY_E_ARG;
    case SK_NATIVE_NOMEM: *text = "native: work memory too small (skerry_nlp_native_work_bytes)"; return SKERRY_E_NOMEM;
    default: *text = "native: unknown status"; return SKERRY_E_BACKEND;
    }
}

/* Compute the search direction at the current iterate for barrier mu. 0 ok, -1 failed. */
static int direction(nat *S, double mu)
{
    double t0 = now(S);
    residuals(S, mu);
    if (build_qp(S) != 0) return -2;
    if (factor(S) != 0) return -1;
    ric_solve(S, S->h, S->e, S->dw, S->dy);
    recover(S, mu);
    S->kkt_s += now(S) - t0;
    return 0;
}

/* second-order correction: the same factorisation, constraint right-hand side
   c_soc = alpha c_soc_prev + c(trial); gives a new dw, ds, dy, dz in S */
static void soc_direction(nat *S, double mu, const double *csoc)
{
    double t0 = now(S);
    int i;
    rhs(S, csoc);
    ric_solve(S, S->h, S->e, S->dw, S->dy);
    for (i = 0; i < S->m; i++) { S->ctmp[i] = S->rc[i]; if (!(S->rf[i] & F_DYN)) S->rc[i] = csoc[i]; }
    recover(S, mu);
    for (i = 0; i < S->m; i++) S->rc[i] = S->ctmp[i];
    S->kkt_s += now(S) - t0;
}

static void trial_point(nat *S, double a)
{
    int i;
    for (i = 0; i < S->n; i++) S->wt[i] = S->w[i] + a * S->dw[i];
    for (i = 0; i < S->m; i++) S->stt[i] = S->s[i] + a * S->ds[i];
    for (i = 0; i < S->n; i++) if (S->vf[i] & F_FIX) S->wt[i] = S->p->w_l[i];
}

/* keep the bound multipliers of one quantity x in [lo, hi] within a factor
   kappa_sigma of mu / gap */
static void clip_mult(unsigned fl, double x, double lo, double hi, double mu, double *zl,
                      double *zu)
{
    if (fl & F_LO) {
        double d = x - lo;
        *zl = fmax(fmin(*zl, KAPPA_SIGMA * mu / d), mu / (KAPPA_SIGMA * d));
    }
    if (fl & F_UP) {
        double d = hi - x;
        *zu = fmax(fmin(*zu, KAPPA_SIGMA * mu / d), mu / (KAPPA_SIGMA * d));
    }
}

/* Take the trial point (wt, stt, gt, ft) with multiplier steps ay (constraints) and az
   (bounds), the bound multipliers then kept within a factor kappa_sigma of mu / gap. */
static void accept_step(nat *S, double a, double ay, double az, double mu)
{
    const skerry_nlp_problem *p = S->p;
    int i;
    (void)a;
    memcpy(S->w, S->wt, sizeof(double) * (size_t)S->n);
    memcpy(S->s, S->stt, sizeof(double) * (size_t)S->m);
    memcpy(S->g, S->gt, sizeof(double) * (size_t)S->m);
    S->f = S->ft;
    if (ay != 0.0) for (i = 0; i < S->m; i++) S->y[i] += ay * S->dy[i];
    for (i = 0; i < S->n; i++) { S->zl[i] += az * S->dzl[i]; S->zu[i] += az * S->dzu[i]; }
    for (i = 0; i < S->m; i++) { S->vl[i] += az * S->dvl[i]; S->vu[i] += az * S->dvu[i]; }
    for (i = 0; i < S->n; i++)
        clip_mult(S->vf[i], S->w[i], p->w_l[i], p->w_u[i], mu, &S->zl[i], &S->zu[i]);
    for (i = 0; i < S->m; i++)
        clip_mult(S->rf[i], S->s[i], p->g_l[i], p->g_u[i], mu, &S->vl[i], &S->vu[i]);
}

/* ---- feasibility restoration ------------------------------------------------------------
 *
 * Entered when the filter line search finds no acceptable step, or when no regularisation
 * gives a Newton step (fixed-state rows the inputs cannot meet: a rank-deficient
 * linearisation; the soft dynamics have no such rows). The phase minimises
 * the infeasibility, not the objective: from the current point it takes damped
 * Gauss-Newton steps on
 *     1/2 |c(w, s)|^2 + barrier(w, s; mu)        (c: every row, c_I = g_I - s)
 * with every row soft: the dynamics rows through soft_next (penalty weight 1), the
 * inequality rows through their slacks (condensed with weight Sigma_s / (1 + Sigma_s)
 * instead of Sigma_s); the stage blocks H = zeta I + Sigma_w + J_I^T Sigma' J_I (no
 * curvature of c: positive definite; zeta = sqrt(mu), a
 * Levenberg-Marquardt damping about the current point), the same Riccati recursion,
 * fraction to the boundary and an Armijo backtracking on that measure. The soft
 * dynamics keep every linearisation consistent, which is what the normal step lacks
 * when it stalls (the Waechter-Biegler example). It ends
 *  - restored: theta <= 0.9 theta_R (theta_R where it began) at a point the filter
 *    (with the starting point added, as Ipopt does) accepts; the constraint
 *    multipliers are then re-estimated by least squares and the normal iteration
 *    goes on;
 *  - infeasible: the measure stops decreasing (no descent direction, or less than
 *    1e-6 relative decrease of it in 5 successive iterations) while theta > tol: a
 *    stationary point of the infeasibility, SK_NATIVE_INFEASIBLE;
 *  - with the normal limits (iteration cap, budget, iterate callback, NaN).
 * The iterations count as iterations (res->iterations) and are also reported apart
 * (res->restoration_iterations).
 */
#define RESTO_KAPPA 0.9
#define RESTO_STALL 5

/* 1/2 |c|^2 of the constraint values g at slacks s */
static double half_sq(const nat *S, const double *g, const double *s)
{
    double t = 0.0;
    int i;
    for (i = 0; i < S->m; i++) {
        double c = S->rf[i] & F_DYN ? g[i] - S->p->g_l[i] : g[i] - s[i];
        t += 0.5 * c * c;
    }
    return t;
}

static int restore(nat *S, double mu, double tau, int *iter, int max_iter, double tol,
                   skerry_nlp_result *res)
{
    skerry_nlp_problem *p = S->p;
    const skerry_nlp_options *o = S->o;
    const double th_r = theta_of(S, S->g, S->s), zeta = sqrt(mu);
    int stall = 0, i, t;
    filter_add(S, th_r, phi_of(S, S->f, S->w, S->s, mu));
    for (;;) {
        double m0, dm, mt = 0.0, a, az, amax, th, th_old = theta_of(S, S->g, S->s);
        int ok = 0, rc;
        err_parts ep;
        /* the measure's gradient: no objective, no multipliers */
        for (i = 0; i < S->n; i++) { S->gf[i] = 0.0; S->jty[i] = 0.0; }
        for (i = 0; i < S->m; i++) S->y[i] = 0.0;
        for (t = 0; t < S->nnzh; t++) S->hv[t] = 0.0;
        residuals(S, mu);
        /* the inequality rows soft too: minimising 1/2 (a - ds)^2 + 1/2 Sigma ds^2 +
           r_s ds over ds (a = c_I + J_I dw) leaves weight Sigma / (1 + Sigma) and
           gradient r_s / (1 + Sigma) on a, and ds = (a - r_s) / (1 + Sigma) */
        for (i = 0; i < S->ni; i++) {
            const int r = S->ineq[i];
            S->rs[r] /= 1.0 + S->ss[r];
            S->ss[r] /= 1.0 + S->ss[r];
        }
        if (build_qp(S) != 0) return SK_NATIVE_BAD_PROBLEM;
        S->soft = 1.0;
        /* more damping while a factorisation fails (a tiny mu leaves zeta small
           beside barrier terms of 1e10: pivots below chol's relative threshold) */
        for (S->dreg = zeta, t = 0; t < 12; t++, S->dreg *= 10.0)
            if ((rc = ric_factor(S, S->dreg)) == 0) break;
        if (rc == 0) {
            ric_solve(S, S->h, S->e, S->dw, S->dy);
            recover(S, mu);
        }
        S->soft = 0.0;
        if (rc != 0) return SK_NATIVE_STEP_FAILED;
        /* slope of the measure along (dw, ds): c . (J dw - ds) + barrier slope */
        for (i = 0; i < S->m; i++) S->ctmp[i] = (S->rf[i] & F_DYN) ? 0.0 : -S->ds[i];
        for (t = 0; t < S->nnzj; t++) S->ctmp[S->jr[t]] += S->jv[t] * S->dw[S->jc[t]];
        dm = dphi(S, mu);
        for (i = 0; i < S->m; i++) dm += S->rc[i] * S->ctmp[i];
        m0 = half_sq(S, S->g, S->s) + phi_of(S, 0.0, S->w, S->s, mu);
        amax = frac_primal(S, tau);
        az = frac_dual(S, tau);
        if (!(dm < 0.0)) {
            if (th_old > tol) return SK_NATIVE_INFEASIBLE;
            return SK_NATIVE_RESTORATION_FAILED;
        }
        for (a = amax; a > 1e-16; a *= 0.5) {
            trial_point(S, a);
            if (eval_fg(S, S->wt, &S->ft, S->gt) != 0) continue;
            mt = half_sq(S, S->gt, S->stt) + phi_of(S, 0.0, S->wt, S->stt, mu);
            if (isfinite(mt) && mt <= m0 + 1e-4 * a * dm) { ok = 1; break; }
        }
        if (!ok) return th_old > tol ? SK_NATIVE_INFEASIBLE : SK_NATIVE_RESTORATION_FAILED;
        accept_step(S, a, 0.0, az, mu);
        ++*iter;
        S->resto_iter++;
        res->iterations = *iter;
        if (eval_grad_jac(S) != 0) return SK_NATIVE_NAN;
        th = theta_of(S, S->g, S->s);
        update_jty(S);
        ep = opt_parts(S);
        if (th <= RESTO_KAPPA * th_r && filter_ok(S, th, phi_of(S, S->f, S->w, S->s, mu))) {
            /* restored: multipliers for the objective again */
            if (init_mult(S) != 0) return SK_NATIVE_BAD_PROBLEM;
            update_jty(S);
            return 0;
        }
        memcpy(p->w0, S->w, sizeof(double) * (size_t)S->n);
        res->objective = S->f;
        if (p->on_iteration && p->on_iteration(p->ctx, *iter, S->f, ep.pr, ep.du, S->w) != 0)
            return SK_NATIVE_USER_STOP;
        if (*iter >= max_iter) return SK_NATIVE_ITER_CAP;
        if (o->budget_s > 0.0 && o->now_s && now(S) - S->t0 > o->budget_s) return SK_NATIVE_BUDGET;
        stall = m0 - mt <= 1e-6 * (fabs(m0) + th_old) ? stall + 1 : 0;
        if (stall >= RESTO_STALL) return th > tol ? SK_NATIVE_INFEASIBLE : SK_NATIVE_RESTORATION_FAILED;
    }
}

static int run(nat *S, skerry_nlp_result *res)
{
    skerry_nlp_problem *p = S->p;
    const skerry_nlp_options *o = S->o;
    err_parts ep;
    int tder = 0, iter = 0, max_iter = o->max_iter > 0 ? o->max_iter : 3000, i, rc;
    double tol = o->tol > 0.0 ? o->tol : 1e-8, mu = S->mu_init, tau, th, ph, err, ipr, idu;
    double mu_min = tol / 10.0;
    double *csoc = S->csoc;

    S->nfil = 0;
    S->mu_acc = -1.0;
    rc = init_point(S);
    if (rc == -1) return SK_NATIVE_NAN;
    if (rc == -2) return SK_NATIVE_BAD_PROBLEM;
    update_jty(S);
    tau = fmax(TAU_MIN, 1.0 - mu);
    th = theta_of(S, S->g, S->s);
    S->th_max = 1e4 * fmax(1.0, th);
    S->th_min = 1e-4 * fmax(1.0, th);
    S->delta_last = 0.0;

    for (;;) {
        double amax, az, a, gd, amin, th0, ph0;
        double tht_acc = 0.0, pht_acc = 0.0;
        int accepted = 0, ftype = 0, nsoc;
        ep = opt_parts(S);
        ipr = ep.pr; idu = ep.du;
        err = opt_error(S, &ep, 0.0);
        res->iterations = iter;
        res->objective = S->f;
        memcpy(p->w0, S->w, sizeof(double) * (size_t)S->n);
        if (p->on_iteration && p->on_iteration(p->ctx, iter, S->f, ipr, idu, S->w) != 0) return SK_NATIVE_USER_STOP;
        if (err <= tol) return SK_NATIVE_CONVERGED;
        if (iter >= max_iter) return SK_NATIVE_ITER_CAP;
        if (o->budget_s > 0.0 && o->now_s && now(S) - S->t0 > o->budget_s) return SK_NATIVE_BUDGET;
        /* monotone barrier update (possibly several decreases at once) */
        for (i = 0; i < 50; i++) {
            double emu = opt_error(S, &ep, mu);
            double nmu;
            if (!(emu <= KAPPA_EPS * mu) || mu <= mu_min) break;
            nmu = fmax(mu_min, fmin(KAPPA_MU * mu, pow(mu, THETA_MU)));
            if (nmu >= mu) break;
            mu = nmu;
            tau = fmax(TAU_MIN, 1.0 - mu);
            S->nfil = 0;
        }
        /* the Hessian at the current point and multipliers: only now that a
           direction is needed (not at the point that passes the convergence test) */
        if (eval_hess(S, 1.0, S->y) != 0) return SK_NATIVE_NAN;
        rc = direction(S, mu);
        if (rc == -2) return SK_NATIVE_BAD_PROBLEM;
        if (rc != 0) {
            /* no regularisation gives a step: rows of the fixed states that the inputs
               cannot meet from here (a rank-deficient linearisation). The restoration
               phase's soft dynamics have no such rows: restore feasibility first. */
            S->mu_acc = -1.0;
            rc = restore(S, mu, tau, &iter, max_iter, tol, res);
            if (rc != 0) return rc;
            continue;
        }
        amax = frac_primal(S, tau);
        az = frac_dual(S, tau);
        if (S->mu_acc == mu) { th = S->th_acc; ph = S->ph_acc; }
        else { th = theta_of(S, S->g, S->s); ph = phi_of(S, S->f, S->w, S->s, mu); }
        gd = dphi(S, mu);
        if (gd < 0.0) {
            amin = fmin(GAMMA_TH, GAMMA_PHI * th / -gd);
            if (th <= S->th_min) amin = fmin(amin, DELTA_SW * pow(th, S_TH) / pow(-gd, S_PHI));
            amin *= GAMMA_ALPHA;
        } else {
            amin = GAMMA_ALPHA * GAMMA_TH;
        }
        a = amax;
        th0 = th; ph0 = ph;
        nsoc = 0;
        tder = 0;
        while (!accepted) {
            double tht, pht;
            int ok = 0;
            trial_point(S, a);
            /* the first trial is usually accepted: its Jacobian and gradient are taken
               with the values (one pass of the transcription with sensitivities
               instead of a value pass now and a sensitivity pass after acceptance) */
            if (a == amax && nsoc == 0) tder = eval_trial_derivs(S);
            else tder = 0;
            if (eval_fg(S, S->wt, &S->ft, S->gt) == 0) {
                tht = theta_of(S, S->gt, S->stt);
                pht = phi_of(S, S->ft, S->wt, S->stt, mu);
                if (isfinite(pht) && tht <= S->th_max) {
                    int sw = gd < 0.0 && a * pow(-gd, S_PHI) > DELTA_SW * pow(th0, S_TH);
                    if (th0 <= S->th_min && sw) {
                        if (pht <= ph0 + ETA_PHI * a * gd) { ok = 1; ftype = 1; }
                    } else if ((tht <= (1.0 - GAMMA_TH) * th0 || pht <= ph0 - GAMMA_PHI * th0)
                               && filter_ok(S, tht, pht)) {
                        ok = 1;
                    }
                    if (ok && !filter_ok(S, tht, pht)) ok = 0;
                    /* second-order corrections after a rejected full step that did not
                       reduce the infeasibility (same factorisation) */
                    if (!ok && a == amax && nsoc == 0 && tht >= th0) {
                        double asoc = a, thold = th0;
                        int ks;
                        nsoc = 1;
                        for (i = 0; i < S->m; i++) csoc[i] = S->rc[i];
                        for (ks = 0; ks < MAX_SOC && !ok; ks++) {
                            double amx;
                            for (i = 0; i < S->m; i++)
                                csoc[i] = asoc * csoc[i]
                                        + (S->rf[i] & F_DYN ? S->gt[i] - p->g_l[i] : S->gt[i] - S->stt[i]);
                            soc_direction(S, mu, csoc);
                            tder = 0;
                            amx = frac_primal(S, tau);
                            trial_point(S, amx);
                            if (eval_fg(S, S->wt, &S->ft, S->gt) != 0) break;
                            tht = theta_of(S, S->gt, S->stt);
                            pht = phi_of(S, S->ft, S->wt, S->stt, mu);
                            if (!isfinite(pht) || tht > S->th_max) break;
                            if (th0 <= S->th_min && sw) {
                                if (pht <= ph0 + ETA_PHI * a * gd) { ok = 1; ftype = 1; }
                            } else if ((tht <= (1.0 - GAMMA_TH) * th0 || pht <= ph0 - GAMMA_PHI * th0)
                                       && filter_ok(S, tht, pht)) {
                                ok = 1;
                            }
                            if (ok && !filter_ok(S, tht, pht)) ok = 0;
                            if (ok) { a = amx; az = frac_dual(S, tau); break; }
                            if (tht > KAPPA_SOC * thold) break;
                            thold = tht;
                            asoc = amx;
                        }
                        if (!ok) {
                            /* back to the original direction */
                            rhs(S, S->rc);
                            ric_solve(S, S->h, S->e, S->dw, S->dy);
                            recover(S, mu);
                        }
                    }
                }
            }
            if (ok) { accepted = 1; tht_acc = tht; pht_acc = pht; break; }
            a *= 0.5;
            if (a < amin) break;
        }
        if (!accepted) {
            rc = restore(S, mu, tau, &iter, max_iter, tol, res);
            S->mu_acc = -1.0;
            if (rc != 0) return rc;
            continue;
        }
        if (!ftype) filter_add(S, th0, ph0);
        accept_step(S, a, a, az, mu);
        iter++;
        res->iterations = iter;
        if (tder) {
            double *t = S->jv; S->jv = S->jvt; S->jvt = t;
            t = S->gf; S->gf = S->gft; S->gft = t;
        } else if (eval_grad_jac(S) != 0) {
            return SK_NATIVE_NAN;
        }
        update_jty(S);
        /* the barrier objective and infeasibility of the new point, for the next
           iteration if mu stays */
        S->th_acc = tht_acc; S->ph_acc = pht_acc; S->mu_acc = mu;
    }
}

/* "name value" lines of opt->extra_options that the native back end takes (Ipopt's
   names and meaning): mu_init, bound_push, bound_frac, slack_bound_push,
   slack_bound_frac; other names are Ipopt's alone and ignored here. 0 ok, -1 a value
   that is not a positive number. */
static int parse_options(nat *S, const char *t)
{
    S->mu_init = MU_INIT;
    S->bpush = S->sbpush = BOUND_PUSH;
    S->bfrac = S->sbfrac = BOUND_FRAC;
    while (t && *t) {
        const char *e = t, *n0, *n1, *v0, *v1;
        double v;
        double *dst = NULL;
        while (*e && *e != '\n') e++;
        n0 = t;
        while (n0 < e && (*n0 == ' ' || *n0 == '\t')) n0++;
        n1 = n0;
        while (n1 < e && *n1 != ' ' && *n1 != '\t' && *n1 != '#') n1++;
        v0 = n1;
        while (v0 < e && (*v0 == ' ' || *v0 == '\t')) v0++;
        v1 = v0;
        while (v1 < e && *v1 != ' ' && *v1 != '\t' && *v1 != '\r' && *v1 != '#') v1++;
#define OPT(name, field) \
        if ((size_t)(n1 - n0) == sizeof(name) - 1 && memcmp(n0, name, sizeof(name) - 1) == 0) dst = &S->field
        OPT("mu_init", mu_init);
        OPT("bound_push", bpush);
        OPT("bound_frac", bfrac);
        OPT("slack_bound_push", sbpush);
        OPT("slack_bound_frac", sbfrac);
#undef OPT
        if (dst) {
            if (sk_parse_double(v0, (size_t)(v1 - v0), &v) != 0 || !(v > 0.0) || !isfinite(v))
                return -1;
            *dst = v;
        }
        t = *e ? e + 1 : e;
    }
    if (S->bfrac > 0.5 || S->sbfrac > 0.5) return -1;
    return 0;
}

skerry_status sk_native_solve(skerry_nlp_problem *prob, const skerry_nlp_options *opt,
                              skerry_nlp_result *res)
{
    nat S;
    const char *why;
    int raw;
    skerry_status st;
    if (!res) return SKERRY_E_ARG;
    memset(res, 0, sizeof *res);
    res->text = "";
    if (!prob || !opt || prob->n < 1 || prob->m < 0 || !prob->w_l || !prob->w_u || !prob->w0
        || (prob->m > 0 && (!prob->g_l || !prob->g_u || !prob->g || !prob->jac_structure
                            || !prob->jac_values))
        || !prob->f || !prob->grad_f || (prob->nnz_hess > 0 && (!prob->hess_structure || !prob->hess_values))
        || opt->lbfgs) {
        res->status = SKERRY_E_ARG;
        res->raw_status = SK_NATIVE_BAD_PROBLEM;
        res->text = opt && opt->lbfgs ? "native back end: needs the exact Hessian (no L-BFGS)"
                                      : "native back end: incomplete problem or options";
        return SKERRY_E_ARG;
    }
    memset(&S, 0, sizeof S);
    S.p = prob; S.o = opt;
    if (parse_options(&S, opt->extra_options) != 0) {
        res->status = SKERRY_E_ARG;
        res->raw_status = SK_NATIVE_BAD_PROBLEM;
        res->text = "native back end: an option value is not a positive number";
        return SKERRY_E_ARG;
    }
    sk_arena_init(&S.ar, opt->work, opt->work ? opt->work_bytes : 0);
    S.t0 = now(&S);
    why = setup(&S, prob);
    if (!why) raw = SK_NATIVE_NOMEM;
    else if (why[0]) raw = SK_NATIVE_BAD_PROBLEM;
    else raw = run(&S, res);
    st = map_status(raw, &res->text);
    if (why && why[0]) res->text = why;
    res->raw_status = raw;
    res->status = st;
    res->solver_ms = 1e3 * (now(&S) - S.t0);
    res->kkt_ms = 1e3 * S.kkt_s;
    res->restoration_iterations = (int)S.resto_iter;
    res->work_used_bytes = S.ar.high;
    return st;
}

size_t skerry_nlp_native_work_bytes(const skerry_nlp_problem *p)
{
    nat S;
    size_t count = 0;
    const skerry_nlp_stages *sg;
    if (!p || !p->stages || p->stages->N < 1) return 0;
    sg = p->stages;
    if (sg->nx < 1 || sg->nx > NXM || sg->nu < 0 || sg->nu > NUM || p->n < 1 || p->m < 0
        || p->nnz_jac < 0 || p->nnz_hess < 0)
        return 0;
    memset(&S, 0, sizeof S);
    S.n = p->n; S.m = p->m; S.N = sg->N; S.nx = sg->nx; S.nu = sg->nu; S.nz = sg->nx + sg->nu;
    S.nnzj = p->nnz_jac; S.nnzh = p->nnz_hess; S.fcap = FILTER_CAP;
    if (layout(&S, NULL, &count) != 0) return 0;
    return count + SK_ALIGN;   /* the arena's alignment of the buffer start */
}

size_t sk_native_work_bound(int N, int nx, int nu, int rows_per_interval,
                            int jac_per_interval)
{
    nat S;
    size_t count = 0;
    const int nz = nx + nu;
    if (N < 1 || nx < 1 || nx > NXM || nu < 0 || nu > NUM || rows_per_interval < nx
        || jac_per_interval < 0 || N > (1 << 30) / (jac_per_interval + nz * nz + 64))
        return 0;
    memset(&S, 0, sizeof S);
    S.N = N; S.nx = nx; S.nu = nu; S.nz = nz;
    S.n = N * nz + nx; S.m = N * rows_per_interval;
    S.nnzj = N * jac_per_interval; S.nnzh = N * (nz * (nz + 1) / 2);
    S.fcap = FILTER_CAP;
    if (layout(&S, NULL, &count) != 0) return 0;
    return count + SK_ALIGN;
}

static skerry_status native_backend_solve(void *ctx, skerry_nlp_problem *prob,
                                          const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    skerry_nlp_native *nb = ctx;
    skerry_nlp_options o;
    skerry_status st;
    if (!nb || !opt) return sk_native_solve(prob, opt, res);
    o = *opt;
    if (!o.work) { o.work = nb->work; o.work_bytes = nb->work_bytes; }
    if (!o.now_s) { o.now_s = nb->now_s; o.now_ctx = nb->now_ctx; }
    st = sk_native_solve(prob, &o, res);
    if (res && res->work_used_bytes > nb->work_high_bytes) nb->work_high_bytes = res->work_used_bytes;
    return st;
}

void skerry_nlp_native_init(skerry_nlp_native *nb, void *work, size_t work_bytes,
                            double (*now_s)(void *ctx), void *now_ctx)
{
    if (!nb) return;
    memset(nb, 0, sizeof *nb);
    nb->backend.solve = native_backend_solve;
    nb->backend.ctx = nb;
    nb->work = work;
    nb->work_bytes = work_bytes;
    nb->now_s = now_s;
    nb->now_ctx = now_ctx;
}

static const struct skerry_nlp_backend native_backend = { native_backend_solve, NULL };

const struct skerry_nlp_backend *skerry_nlp_backend_native(void)
{
    return &native_backend;
}

int sk_native_probe_step(skerry_nlp_problem *prob, const skerry_nlp_options *opt,
                         double delta_w, double *w, double *y, double *sig_w,
                         double *sig_r, double *h, double *c, double *dw, double *dy)
{
    nat S;
    const char *why;
    int i;
    memset(&S, 0, sizeof S);
    S.p = prob; S.o = opt;
    if (parse_options(&S, opt->extra_options) != 0) return -1;
    sk_arena_init(&S.ar, opt->work, opt->work ? opt->work_bytes : 0);
    why = setup(&S, prob);
    if (!why || why[0]) return -1;
    if (init_point(&S) != 0 || eval_hess(&S, 1.0, S.y) != 0) return -1;
    update_jty(&S);
    residuals(&S, S.mu_init);
    if (build_qp(&S) != 0) return -1;
    if (ric_factor(&S, delta_w) != 0) return -1;
    S.dreg = delta_w;
    ric_solve(&S, S.h, S.e, S.dw, S.dy);
    memcpy(w, S.w, sizeof(double) * (size_t)S.n);
    memcpy(y, S.y, sizeof(double) * (size_t)S.m);
    memcpy(sig_w, S.sw, sizeof(double) * (size_t)S.n);
    memcpy(sig_r, S.ss, sizeof(double) * (size_t)S.m);
    memcpy(h, S.h, sizeof(double) * (size_t)S.n);
    memcpy(c, S.rc, sizeof(double) * (size_t)S.m);
    memcpy(dw, S.dw, sizeof(double) * (size_t)S.n);
    for (i = 0; i < S.m; i++) dy[i] = (S.rf[i] & F_DYN) ? S.dy[i] : 0.0;
    return 0;
}
