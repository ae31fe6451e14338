/* The native NLP back end: stage-wise primal-dual interior-point method (see
 * nlp_native.h for the method). Portable C99 and libm; memory only from opt->work. */
#include "nlp_native.h"
#include "arena.h"
#include <math.h>
#include <string.h>

#define NXM SK_NATIVE_NX_MAX
#define NUM SK_NATIVE_NU_MAX
#define NZM (SK_NATIVE_NX_MAX + SK_NATIVE_NU_MAX)
#define FXM SK_NATIVE_FIX_MAX
#define BIG 1e19              /* |bound| >= BIG: no bound (Ipopt's nlp_*_bound_inf) */

/* algorithm constants (Ipopt's defaults, Wachter & Biegler 2006) */
#define MU_INIT 0.1
#define KAPPA_EPS 10.0        /* barrier problem solved when E_mu <= kappa_eps mu */
#define KAPPA_MU 0.2
#define THETA_MU 1.5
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
    double *dw, *ds, *dy, *dzl, *dzu, *dvl, *dvu;
    double *rw, *rc, *rs, *sw, *ss, *ctmp;
    /* stage QP and its factorisation */
    double *H, *h, *Jd, *e, *P, *pv, *Luu, *Qux, *K, *kk, *L0, *h2;
    int *fr0, nfr0;
    int fixv[FXM], nfix;
    double M[FXM * FXM]; int Mp[FXM];
    double delta_w, delta_last;
    int neg;                              /* negative eigenvalues of Z'HZ */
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

/* LU with partial pivoting of the r x r matrix A (in place). 0 ok, -1 singular. */
static int lu(double *A, int r, int *piv)
{
    int i, j, k;
    double mx = 0.0;
    for (i = 0; i < r * r; i++) if (fabs(A[i]) > mx) mx = fabs(A[i]);
    for (k = 0; k < r; k++) {
        int pr = k;
        for (i = k + 1; i < r; i++) if (fabs(A[i * r + k]) > fabs(A[pr * r + k])) pr = i;
        piv[k] = pr;
        if (!(fabs(A[pr * r + k]) > 1e-300 * mx) || !isfinite(A[pr * r + k])) return -1;
        if (pr != k)
            for (j = 0; j < r; j++) { double t = A[k * r + j]; A[k * r + j] = A[pr * r + j]; A[pr * r + j] = t; }
        for (i = k + 1; i < r; i++) {
            double l = A[i * r + k] / A[k * r + k];
            A[i * r + k] = l;
            for (j = k + 1; j < r; j++) A[i * r + j] -= l * A[k * r + j];
        }
    }
    return 0;
}

static void lu_solve(const double *A, int r, const int *piv, double *b)
{
    int i, k;
    for (k = 0; k < r; k++) {
        if (piv[k] != k) { double t = b[k]; b[k] = b[piv[k]]; b[piv[k]] = t; }
        for (i = k + 1; i < r; i++) b[i] -= A[i * r + k] * b[k];
    }
    for (i = r - 1; i >= 0; i--) {
        double s = b[i];
        for (k = i + 1; k < r; k++) s -= A[i * r + k] * b[k];
        b[i] = s / A[i * r + i];
    }
}

/* Inertia of the symmetric n x n matrix A (ld lda; n <= 16) by cyclic Jacobi
   rotations: the number of negative eigenvalues, and -1 if one is zero or not
   finite (relative to the largest). Deterministic (fixed sweep order). */
static int sym_neg(const double *A, int lda, int n)
{
    double a[16 * 16], mx = 0.0;
    int i, j, p, q, sweep, neg = 0;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) a[i * n + j] = 0.5 * (A[i * lda + j] + A[j * lda + i]);
    for (sweep = 0; sweep < 60; sweep++) {
        double off = 0.0, dia = 0.0;
        for (i = 0; i < n; i++) {
            dia += a[i * n + i] * a[i * n + i];
            for (j = i + 1; j < n; j++) off += a[i * n + j] * a[i * n + j];
        }
        if (off <= 1e-30 * dia) break;   /* diagonal to working precision */
        for (p = 0; p < n; p++)
            for (q = p + 1; q < n; q++) {
                double apq = a[p * n + q], th, t, c, sn;
                if (apq == 0.0) continue;
                th = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                t = (th >= 0.0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                sn = t * c;
                for (i = 0; i < n; i++) {   /* columns p, q */
                    double aip = a[i * n + p], aiq = a[i * n + q];
                    a[i * n + p] = c * aip - sn * aiq;
                    a[i * n + q] = sn * aip + c * aiq;
                }
                for (i = 0; i < n; i++) {   /* rows p, q */
                    double api = a[p * n + i], aqi = a[q * n + i];
                    a[p * n + i] = c * api - sn * aqi;
                    a[q * n + i] = sn * api + c * aqi;
                }
            }
    }
    for (i = 0; i < n; i++) if (fabs(a[i * n + i]) > mx) mx = fabs(a[i * n + i]);
    for (i = 0; i < n; i++) {
        double d = a[i * n + i];
        if (!isfinite(d) || !(fabs(d) > 1e-15 * mx)) return -1;
        if (d < 0.0) neg++;
    }
    return neg;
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

static void matvec(const double *A, int n, const double *x, double *y)
{
    int i, j;
    for (i = 0; i < n; i++) {
        double s = 0.0;
        for (j = 0; j < n; j++) s += A[i * n + j] * x[j];
        y[i] = s;
    }
}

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
#define NEW(ptr, T, cnt) do { (ptr) = SK_NEW(A, T, (cnt) > 0 ? (cnt) : 1); if (!(ptr)) return NULL; } while (0)
#define NEWZ(ptr, T, cnt) do { (ptr) = SK_NEWZ(A, T, (cnt) > 0 ? (cnt) : 1); if (!(ptr)) return NULL; } while (0)
    NEW(S->vst, int, n); NEW(S->vloc, unsigned char, n); NEWZ(S->vf, unsigned char, n);
    for (i = 0; i < n; i++) S->vst[i] = -1;
    for (k = 0; k <= N; k++) {
        int nk = k < N ? nz : nx, x0 = S->xs[k];
        if (x0 < 0 || x0 + nk > n) return "stage variables out of range";
        for (a = 0; a < nk; a++) {
            if (S->vst[x0 + a] >= 0) return "stages overlap";
            S->vst[x0 + a] = k; S->vloc[x0 + a] = (unsigned char)a;
        }
    }
    S->nfix = 0; S->nfr0 = 0;
    NEW(S->fr0, int, nx);
    for (i = 0; i < n; i++) {
        double l = p->w_l[i], u = p->w_u[i];
        if (isnan(l) || isnan(u) || l > u) return "bad variable bounds";
        if (l == u) {
            S->vf[i] = F_FIX;
            if (S->vst[i] > 0) {
                if (S->vloc[i] >= nx) return "fixed input variable";
                if (S->nfix >= FXM) return "too many fixed state variables";
                S->fixv[S->nfix++] = i;
            } else if (S->vloc[i] >= nx) return "fixed input variable";
        } else {
            if (l > -BIG) S->vf[i] |= F_LO;
            if (u < BIG) S->vf[i] |= F_UP;
        }
    }
    for (a = 0; a < nx; a++)
        if (!(S->vf[S->xs[0] + a] & F_FIX)) S->fr0[S->nfr0++] = S->xs[0] + a;
    NEW(S->rdyn, int, m); NEWZ(S->rf, unsigned char, m); NEW(S->rst, int, m);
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
    NEW(S->ineq, int, S->ni);
    for (i = 0, t = 0; i < m; i++) if (S->rdyn[i] < 0) S->ineq[t++] = i;
    /* Jacobian */
    NEW(S->jr, int, S->nnzj); NEW(S->jc, int, S->nnzj); NEW(S->jd, int, S->nnzj);
    NEW(S->jv, double, S->nnzj);
    if (m > 0 && p->jac_structure(p->ctx, S->jr, S->jc) != 0) return "Jacobian structure callback failed";
    NEWZ(S->ip, int, m + 1);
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
    NEW(S->ie, int, S->ip[m]);
    {
        int *fill;
        size_t mk = sk_arena_mark(A);
        NEW(fill, int, m);
        for (i = 0; i < m; i++) fill[i] = S->ip[i];
        for (t = 0; t < S->nnzj; t++) if (S->rdyn[S->jr[t]] < 0) S->ie[fill[S->jr[t]]++] = t;
        sk_arena_reset(A, mk);
    }
    /* Hessian */
    NEW(S->hr, int, S->nnzh); NEW(S->hc, int, S->nnzh); NEW(S->hd, int, S->nnzh);
    NEW(S->hd2, int, S->nnzh); NEW(S->hv, double, S->nnzh);
    if (S->nnzh > 0 && p->hess_structure(p->ctx, S->hr, S->hc) != 0) return "Hessian structure callback failed";
    for (t = 0; t < S->nnzh; t++) {
        int r = S->hr[t], c = S->hc[t], kk;
        if (r < 0 || r >= n || c < 0 || c >= n) return "Hessian entry out of range";
        kk = S->vst[r];
        if (S->vst[c] != kk) return "Hessian entry across stages";
        S->hd[t] = kk * nz * nz + S->vloc[r] * nz + S->vloc[c];
        S->hd2[t] = r == c ? -1 : kk * nz * nz + S->vloc[c] * nz + S->vloc[r];
    }
    /* iterate and work vectors */
    NEW(S->w, double, n); NEW(S->wt, double, n); NEW(S->dw, double, n);
    NEW(S->zl, double, n); NEW(S->zu, double, n); NEW(S->dzl, double, n); NEW(S->dzu, double, n);
    NEW(S->gf, double, n); NEW(S->rw, double, n); NEW(S->sw, double, n); NEW(S->h, double, n);
    NEW(S->h2, double, n);
    NEW(S->s, double, m); NEW(S->stt, double, m); NEW(S->ds, double, m); NEW(S->y, double, m);
    NEW(S->dy, double, m); NEW(S->vl, double, m); NEW(S->vu, double, m); NEW(S->dvl, double, m);
    NEW(S->dvu, double, m); NEW(S->g, double, m); NEW(S->gt, double, m); NEW(S->rc, double, m);
    NEW(S->rs, double, m); NEW(S->ss, double, m); NEW(S->e, double, m); NEW(S->ctmp, double, m);
    NEW(S->H, double, (N + 1) * nz * nz); NEW(S->Jd, double, N * nx * nz);
    NEW(S->P, double, (N + 1) * nx * nx); NEW(S->pv, double, (N + 1) * nx);
    NEW(S->Luu, double, N * (nu > 0 ? nu * nu : 1)); NEW(S->Qux, double, N * (nu > 0 ? nu * nx : 1));
    NEW(S->K, double, N * (nu > 0 ? nu * nx : 1)); NEW(S->kk, double, N * (nu > 0 ? nu : 1));
    NEW(S->L0, double, nx * nx);
    S->fcap = 0;
    S->fth = S->fph = NULL;
#undef NEW
#undef NEWZ
    return "";
}

/* ---- the Riccati recursion ---------------------------------------------------------- */

/* Factorise the stage QP with regularisation dlt on the non-fixed variables. The
   Riccati recursion is a block elimination of the reduced Hessian on the null space
   of the dynamics, so that matrix has as many negative eigenvalues as all Q_uu and
   the free block of P_0 together (S->neg); Q_uu need not be definite, only
   nonsingular (the fixed states' constraints can make an indefinite one right, see
   fix_factor). 0 ok; 1 a singular block. */
static int ric_factor(nat *S, double dlt)
{
    const int N = S->N, nx = S->nx, nu = S->nu, nz = S->nz;
    int k, i, j, l, ng;
    double PA[NXM * NZM], Q[NZM * NZM];
    S->neg = 0;
    /* P_N = H_N + dlt */
    {
        const double *HN = S->H + N * nz * nz;
        double *PN = S->P + N * nx * nx;
        for (i = 0; i < nx; i++)
            for (j = 0; j < nx; j++) PN[i * nx + j] = HN[i * nz + j];
        for (i = 0; i < nx; i++)
            if (!(S->vf[S->xs[N] + i] & F_FIX)) PN[i * nx + i] += dlt;
    }
    for (k = N - 1; k >= 0; k--) {
        const double *Hk = S->H + k * nz * nz, *J = S->Jd + k * nx * nz;
        const double *Pn = S->P + (k + 1) * nx * nx;
        double *Pk = S->P + k * nx * nx, *L = S->Luu + k * nu * nu;
        double *Qux = S->Qux + k * nu * nx, *K = S->K + k * nu * nx;
        /* PA = P_{k+1} [A B] (nx x nz), Q = H + [A B]^T P [A B] */
        for (i = 0; i < nx; i++)
            for (j = 0; j < nz; j++) {
                double s = 0.0;
                for (l = 0; l < nx; l++) s += Pn[i * nx + l] * J[l * nz + j];
                PA[i * nz + j] = s;
            }
        for (i = 0; i < nz; i++)
            for (j = 0; j <= i; j++) {
                double s = Hk[i * nz + j];
                for (l = 0; l < nx; l++) s += J[l * nz + i] * PA[l * nz + j];
                Q[i * nz + j] = s;
                Q[j * nz + i] = s;
            }
        for (i = 0; i < nz; i++) {
            int v = S->xs[k] + i;
            if (S->vf[v] & F_FIX) {
                if (i >= nx) Q[i * nz + i] = 1.0;   /* (fixed inputs are rejected) */
            } else {
                Q[i * nz + i] += dlt;
            }
        }
        if (nu > 0) {
            double Quu[NUM * NUM];
            for (i = 0; i < nu; i++)
                for (j = 0; j < nu; j++) Quu[i * nu + j] = Q[(nx + i) * nz + nx + j];
            ng = sym_neg(Quu, nu, nu);
            if (ng < 0 || inv_gj(Quu, nu, nu, L) != 0) return 1;
            S->neg += ng;
            for (i = 0; i < nu; i++)
                for (j = 0; j < nx; j++) Qux[i * nx + j] = Q[(nx + i) * nz + j];
            for (j = 0; j < nx; j++) {
                double col[NUM], kc[NUM];
                for (i = 0; i < nu; i++) col[i] = Qux[i * nx + j];
                matvec(L, nu, col, kc);
                for (i = 0; i < nu; i++) K[i * nx + j] = -kc[i];
            }
        }
        for (i = 0; i < nx; i++)
            for (j = 0; j <= i; j++) {
                double s = Q[i * nz + j];
                for (l = 0; l < nu; l++) s += Qux[l * nx + i] * K[l * nx + j];
                Pk[i * nx + j] = s;
                Pk[j * nx + i] = s;
            }
    }
    if (S->nfr0 > 0) {
        double B0[NXM * NXM];
        const double *P0 = S->P;
        for (i = 0; i < S->nfr0; i++)
            for (j = 0; j < S->nfr0; j++)
                B0[i * S->nfr0 + j] = P0[S->vloc[S->fr0[i]] * nx + S->vloc[S->fr0[j]]];
        ng = sym_neg(B0, S->nfr0, S->nfr0);
        if (ng < 0 || inv_gj(B0, S->nfr0, S->nfr0, S->L0) != 0) return 1;
        S->neg += ng;
    }
    return 0;
}

/* One back-solve of the factorised QP: gradient hq (n, indexed like w), dynamics
   right-hand sides eq (indexed by row; dx_{k+1} = A dx_k + B du_k + eq), out dw (n)
   and the dynamics multipliers dy (rows of the dynamics only). */
static void ric_solve1(nat *S, const double *hq, const double *eq, double *dw, double *dy)
{
    const int N = S->N, nx = S->nx, nu = S->nu, nz = S->nz;
    int k, i, j;
    double b[NXM];
    {
        double *pN = S->pv + N * nx;
        for (i = 0; i < nx; i++) pN[i] = hq[S->xs[N] + i];
    }
    for (k = N - 1; k >= 0; k--) {
        const double *J = S->Jd + k * nx * nz, *Pn = S->P + (k + 1) * nx * nx;
        const double *pn = S->pv + (k + 1) * nx, *ek = eq + S->dr[k];
        const double *hk = hq + S->xs[k];
        double *pk = S->pv + k * nx, *kk = S->kk + k * nu, q[NZM];
        for (i = 0; i < nx; i++) {
            double s = pn[i];
            for (j = 0; j < nx; j++) s += Pn[i * nx + j] * ek[j];
            b[i] = s;
        }
        for (j = 0; j < nz; j++) {
            double s = hk[j];
            for (i = 0; i < nx; i++) s += J[i * nz + j] * b[i];
            q[j] = s;
        }
        if (nu > 0) {
            const double *Qux = S->Qux + k * nu * nx;
            double mq[NUM];
            for (i = 0; i < nu; i++) mq[i] = -q[nx + i];
            matvec(S->Luu + k * nu * nu, nu, mq, kk);
            for (i = 0; i < nx; i++) {
                double s = q[i];
                for (j = 0; j < nu; j++) s += Qux[j * nx + i] * kk[j];
                pk[i] = s;
            }
        } else {
            for (i = 0; i < nx; i++) pk[i] = q[i];
        }
    }
    /* forward */
    for (i = 0; i < nx; i++) dw[S->xs[0] + i] = 0.0;
    if (S->nfr0 > 0) {
        double x[NXM], mp[NXM];
        for (i = 0; i < S->nfr0; i++) mp[i] = -S->pv[S->vloc[S->fr0[i]]];
        matvec(S->L0, S->nfr0, mp, x);
        for (i = 0; i < S->nfr0; i++) dw[S->fr0[i]] = x[i];
    }
    for (k = 0; k < N; k++) {
        const double *J = S->Jd + k * nx * nz, *K = S->K + k * nu * nx, *kk = S->kk + k * nu;
        const double *Pn = S->P + (k + 1) * nx * nx, *pn = S->pv + (k + 1) * nx;
        const double *ek = eq + S->dr[k];
        double *z = dw + S->xs[k], *xn = dw + S->xs[k + 1];
        for (i = 0; i < nu; i++) {
            double s = kk[i];
            for (j = 0; j < nx; j++) s += K[i * nx + j] * z[j];
            z[nx + i] = s;
        }
        for (i = 0; i < nx; i++) {
            double s = ek[i];
            for (j = 0; j < nz; j++) s += J[i * nz + j] * z[j];
            xn[i] = s;
        }
        for (i = 0; i < nx; i++) {
            double s = pn[i];
            for (j = 0; j < nx; j++) s += Pn[i * nx + j] * xn[j];
            dy[S->dr[k] + i] = -s;
        }
    }
}

/* After ric_factor: the r x r matrix M = -E Z (Z'HZ)^-1 Z'E' of the fixed-state
   multipliers (E selects the fixed states, Z spans the null space of the dynamics).
   The KKT matrix has the inertia Ipopt asks for (the Hessian positive definite on the
   null space of dynamics and fixed states) iff the negative eigenvalues of Z'HZ
   (S->neg) and of M add up to r and M is nonsingular (Haynsworth's inertia
   additivity applied twice). 0 ok, 1 wrong inertia, -1 singular. */
static int fix_factor(nat *S)
{
    int j, i, r = S->nfix, ng;
    if (r == 0) return S->neg == 0 ? 0 : 1;
    for (j = 0; j < r; j++) {
        for (i = 0; i < S->n; i++) S->h2[i] = 0.0;
        for (i = 0; i < S->m; i++) S->ctmp[i] = 0.0;
        S->h2[S->fixv[j]] = 1.0;
        ric_solve1(S, S->h2, S->ctmp, S->wt, S->gt);
        for (i = 0; i < r; i++) S->M[i * r + j] = S->wt[S->fixv[i]];
    }
    ng = sym_neg(S->M, r, r);
    if (ng < 0) return -1;
    if (ng + S->neg != r) return 1;
    return lu(S->M, r, S->Mp) == 0 ? 0 : -1;
}

/* Full KKT solve of the stage QP with the fixed states held: dw, dy (dynamics rows).
   The step is affine in the multipliers nu of the fixed states: solve with nu = 0,
   correct nu by M, solve again; the fixed states' residual is then refined (M can be
   ill-conditioned when a fixed state is weakly controllable, e.g. the final sway). */
static void ric_solve(nat *S, const double *hq, const double *eq, double *dw, double *dy)
{
    int i, it, r = S->nfix;
    double nu[FXM], d[FXM], r0 = 0.0;
    ric_solve1(S, hq, eq, dw, dy);
    if (r == 0) return;
    for (i = 0; i < S->n; i++) S->h2[i] = hq[i];
    for (i = 0; i < r; i++) nu[i] = 0.0;
    for (it = 0; it < 4; it++) {
        double rn = 0.0;
        for (i = 0; i < r; i++) { d[i] = -dw[S->fixv[i]]; if (fabs(d[i]) > rn) rn = fabs(d[i]); }
        if (it > 0 && !(rn < 0.5 * r0)) break;   /* no more progress */
        r0 = rn;
        if (rn == 0.0) break;
        lu_solve(S->M, r, S->Mp, d);
        for (i = 0; i < r; i++) { nu[i] += d[i]; S->h2[S->fixv[i]] = hq[S->fixv[i]] + nu[i]; }
        ric_solve1(S, S->h2, eq, dw, dy);
    }
    for (i = 0; i < r; i++) dw[S->fixv[i]] = 0.0;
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
    int i, t, n = S->n, m = S->m;
    for (i = 0; i < n; i++) { S->rw[i] = S->gf[i]; S->sw[i] = 0.0; }
    for (t = 0; t < S->nnzj; t++) S->rw[S->jc[t]] += S->jv[t] * S->y[S->jr[t]];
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

/* Stage blocks H (W + Sigma_w + J_I^T Sigma_s J_I), A/B, and the right-hand side h, e.
   Returns -1 if a dynamics row's coefficient of x_{k+1} is not 1. */
static int build_qp(nat *S)
{
    const int N = S->N, nx = S->nx, nz = S->nz;
    int i, t, k, q, a, b;
    for (i = 0; i < (N + 1) * nz * nz; i++) S->H[i] = 0.0;
    for (t = 0; t < S->nnzh; t++) {
        S->H[S->hd[t]] += S->hv[t];
        if (S->hd2[t] >= 0) S->H[S->hd2[t]] += S->hv[t];
    }
    for (i = 0; i < S->n; i++) {
        int kk = S->vst[i], l = S->vloc[i];
        S->H[kk * nz * nz + l * nz + l] += S->sw[i];
    }
    for (i = 0; i < N * nx * nz; i++) S->Jd[i] = 0.0;
    for (t = 0; t < S->nnzj; t++) {
        int r = S->jr[t];
        if (S->rdyn[r] < 0) continue;
        if (S->jd[t] >= 0) S->Jd[S->jd[t]] -= S->jv[t];
        else if (S->jv[t] != 1.0) return -1;
    }
    for (q = 0; q < S->ni; q++) {
        int r = S->ineq[q], st = S->rst[r];
        double sg = S->ss[r];
        double *Hk;
        if (st < 0) continue;
        Hk = S->H + st * nz * nz;
        for (a = S->ip[r]; a < S->ip[r + 1]; a++) {
            int ta = S->ie[a], la = S->jd[ta];
            double va = S->jv[ta];
            for (b = S->ip[r]; b < S->ip[r + 1]; b++) {
                int tb = S->ie[b];
                Hk[la * nz + S->jd[tb]] += sg * va * S->jv[tb];
            }
        }
    }
    rhs(S, S->rc);
    (void)k;
    return 0;
}

/* Factorise with inertia correction (Ipopt's rules for delta_w). 0 ok, -1 failed. */
static int factor(nat *S)
{
    double d = 0.0;
    int tries = 0;
    if (ric_factor(S, 0.0) == 0 && fix_factor(S) == 0) { S->delta_w = 0.0; return 0; }
    d = S->delta_last == 0.0 ? DELTA_W0 : fmax(DELTA_WMIN, KAPPA_WM * S->delta_last);
    for (tries = 0; tries < 80; tries++) {
        if (ric_factor(S, d) == 0 && fix_factor(S) == 0) {
            S->delta_w = d; S->delta_last = d;
            return 0;
        }
        d *= S->delta_last == 0.0 ? KAPPA_WPB : KAPPA_WP;
        if (d > DELTA_WMAX) break;
    }
    return -1;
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
        S->dy[r] = S->ss[r] * S->ds[r] + S->rs[r];
    }
    for (i = 0; i < S->m; i++) if (S->rf[i] & F_DYN) S->ds[i] = 0.0;
    for (i = 0; i < S->n; i++) {
        unsigned f = S->vf[i];
        S->dzl[i] = S->dzu[i] = 0.0;
        if (f & F_LO) {
            double d = S->w[i] - p->w_l[i];
            S->dzl[i] = mu / d - S->zl[i] - S->zl[i] / d * S->dw[i];
        }
        if (f & F_UP) {
            double d = p->w_u[i] - S->w[i];
            S->dzu[i] = mu / d - S->zu[i] + S->zu[i] / d * S->dw[i];
        }
    }
    for (i = 0; i < S->m; i++) {
        unsigned f = S->rf[i];
        S->dvl[i] = S->dvu[i] = 0.0;
        if (f & F_LO) {
            double d = S->s[i] - p->g_l[i];
            S->dvl[i] = mu / d - S->vl[i] - S->vl[i] / d * S->ds[i];
        }
        if (f & F_UP) {
            double d = p->g_u[i] - S->s[i];
            S->dvu[i] = mu / d - S->vu[i] + S->vu[i] / d * S->ds[i];
        }
    }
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

/* barrier objective; +inf outside the bounds */
static double phi_of(const nat *S, double f, const double *w, const double *s, double mu)
{
    const skerry_nlp_problem *p = S->p;
    double ph = f;
    int i;
    for (i = 0; i < S->n; i++) {
        unsigned fl = S->vf[i];
        if (fl & F_LO) {
            double d = w[i] - p->w_l[i];
            if (!(d > 0.0)) return HUGE_VAL;
            ph -= mu * log(d);
            if (!(fl & F_UP)) ph += KAPPA_D * mu * d;
        }
        if (fl & F_UP) {
            double d = p->w_u[i] - w[i];
            if (!(d > 0.0)) return HUGE_VAL;
            ph -= mu * log(d);
            if (!(fl & F_LO)) ph += KAPPA_D * mu * d;
        }
    }
    for (i = 0; i < S->m; i++) {
        unsigned fl = S->rf[i];
        if (fl & F_LO) {
            double d = s[i] - p->g_l[i];
            if (!(d > 0.0)) return HUGE_VAL;
            ph -= mu * log(d);
            if (!(fl & F_UP)) ph += KAPPA_D * mu * d;
        }
        if (fl & F_UP) {
            double d = p->g_u[i] - s[i];
            if (!(d > 0.0)) return HUGE_VAL;
            ph -= mu * log(d);
            if (!(fl & F_LO)) ph += KAPPA_D * mu * d;
        }
    }
    return ph;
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
        if (fl & F_LO) {
            d -= mu * S->dw[i] / (S->w[i] - p->w_l[i]);
            if (!(fl & F_UP)) d += KAPPA_D * mu * S->dw[i];
        }
        if (fl & F_UP) {
            d += mu * S->dw[i] / (p->w_u[i] - S->w[i]);
            if (!(fl & F_LO)) d -= KAPPA_D * mu * S->dw[i];
        }
    }
    for (i = 0; i < S->m; i++) {
        unsigned fl = S->rf[i];
        if (fl & F_LO) {
            d -= mu * S->ds[i] / (S->s[i] - p->g_l[i]);
            if (!(fl & F_UP)) d += KAPPA_D * mu * S->ds[i];
        }
        if (fl & F_UP) {
            d += mu * S->ds[i] / (p->g_u[i] - S->s[i]);
            if (!(fl & F_LO)) d -= KAPPA_D * mu * S->ds[i];
        }
    }
    return d;
}

/* largest alpha in (0, 1] with x + alpha dx >= (1 - tau)(x - bound) for every bound */
static double frac_primal(const nat *S, double tau)
{
    const skerry_nlp_problem *p = S->p;
    double a = 1.0;
    int i;
    for (i = 0; i < S->n; i++) {
        unsigned fl = S->vf[i];
        if ((fl & F_LO) && S->dw[i] < 0.0) {
            double t = -tau * (S->w[i] - p->w_l[i]) / S->dw[i];
            if (t < a) a = t;
        }
        if ((fl & F_UP) && S->dw[i] > 0.0) {
            double t = tau * (p->w_u[i] - S->w[i]) / S->dw[i];
            if (t < a) a = t;
        }
    }
    for (i = 0; i < S->m; i++) {
        unsigned fl = S->rf[i];
        if ((fl & F_LO) && S->ds[i] < 0.0) {
            double t = -tau * (S->s[i] - p->g_l[i]) / S->ds[i];
            if (t < a) a = t;
        }
        if ((fl & F_UP) && S->ds[i] > 0.0) {
            double t = tau * (p->g_u[i] - S->s[i]) / S->ds[i];
            if (t < a) a = t;
        }
    }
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

/* Optimality error (Ipopt's scaled form) for barrier mu; also inf_pr, inf_du. */
static double opt_error(nat *S, double mu, double *inf_pr, double *inf_du)
{
    const skerry_nlp_problem *p = S->p;
    double du = 0.0, pr = 0.0, co = 0.0, sy = 0.0, sz = 0.0, sd, sc;
    int i, t, nz = 0;
    for (i = 0; i < S->n; i++) S->h2[i] = S->gf[i];
    for (t = 0; t < S->nnzj; t++) S->h2[S->jc[t]] += S->jv[t] * S->y[S->jr[t]];
    for (i = 0; i < S->n; i++) {
        unsigned fl = S->vf[i];
        double r;
        if (fl & F_FIX) continue;
        r = S->h2[i] - (fl & F_LO ? S->zl[i] : 0.0) + (fl & F_UP ? S->zu[i] : 0.0);
        if (fabs(r) > du) du = fabs(r);
        if (fl & F_LO) {
            double c = fabs((S->w[i] - p->w_l[i]) * S->zl[i] - mu);
            if (c > co) co = c;
            sz += S->zl[i]; nz++;
        }
        if (fl & F_UP) {
            double c = fabs((p->w_u[i] - S->w[i]) * S->zu[i] - mu);
            if (c > co) co = c;
            sz += S->zu[i]; nz++;
        }
    }
    for (i = 0; i < S->m; i++) {
        unsigned fl = S->rf[i];
        double c = fabs(fl & F_DYN ? S->g[i] - p->g_l[i] : S->g[i] - S->s[i]);
        if (c > pr) pr = c;
        sy += fabs(S->y[i]);
        if (fl & F_DYN) continue;
        {
            double r = -S->y[i] - (fl & F_LO ? S->vl[i] : 0.0) + (fl & F_UP ? S->vu[i] : 0.0);
            if (fabs(r) > du) du = fabs(r);
        }
        if (fl & F_LO) {
            double cc = fabs((S->s[i] - p->g_l[i]) * S->vl[i] - mu);
            if (cc > co) co = cc;
            sz += S->vl[i]; nz++;
        }
        if (fl & F_UP) {
            double cc = fabs((p->g_u[i] - S->s[i]) * S->vu[i] - mu);
            if (cc > co) co = cc;
            sz += S->vu[i]; nz++;
        }
    }
    sd = (sy + sz) / (double)(S->m + nz > 0 ? S->m + nz : 1);
    sd = sd > S_MAX ? sd / S_MAX : 1.0;
    sc = nz > 0 ? sz / nz : 0.0;
    sc = sc > S_MAX ? sc / S_MAX : 1.0;
    if (inf_pr) *inf_pr = pr;
    if (inf_du) *inf_du = du;
    return fmax(du / sd, fmax(pr, co / sc));
}

/* ---- initial point --------------------------------------------------------------------- */

static double push(double x, double l, double u, int hl, int hu)
{
    if (hl && hu) {
        double pl = fmin(BOUND_PUSH * fmax(1.0, fabs(l)), BOUND_FRAC * (u - l));
        double pu = fmin(BOUND_PUSH * fmax(1.0, fabs(u)), BOUND_FRAC * (u - l));
        if (x < l + pl) x = l + pl;
        if (x > u - pu) x = u - pu;
    } else if (hl) {
        double pl = BOUND_PUSH * fmax(1.0, fabs(l));
        if (x < l + pl) x = l + pl;
    } else if (hu) {
        double pu = BOUND_PUSH * fmax(1.0, fabs(u));
        if (x > u - pu) x = u - pu;
    }
    return x;
}

/* least-squares multipliers y (Ipopt's constr_mult_init_max): the QP with H = I and
   gradient grad f - z_l + z_u, slacks with unit weight; y = 0 if max |y| > 1e3 */
static int init_mult(nat *S)
{
    int i, q, a, b;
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
    for (i = 0; i < S->N * S->nx * nz; i++) S->Jd[i] = 0.0;
    for (i = 0; i < S->nnzj; i++) {
        if (S->rdyn[S->jr[i]] < 0) continue;
        if (S->jd[i] >= 0) S->Jd[S->jd[i]] -= S->jv[i];
        else if (S->jv[i] != 1.0) return -1;
    }
    for (i = 0; i < S->m; i++) S->e[i] = 0.0;
    for (q = 0; q < S->ni; q++) {
        int r = S->ineq[q], st = S->rst[r];
        double rs = ((S->rf[r] & F_UP) ? S->vu[r] : 0.0) - ((S->rf[r] & F_LO) ? S->vl[r] : 0.0);
        double *Hk;
        if (st < 0) continue;
        Hk = S->H + st * nz * nz;
        for (a = S->ip[r]; a < S->ip[r + 1]; a++) {
            int ta = S->ie[a], la = S->jd[ta];
            S->h[S->xs[st] + la] += S->jv[ta] * rs;
            for (b = S->ip[r]; b < S->ip[r + 1]; b++)
                Hk[la * nz + S->jd[S->ie[b]]] += S->jv[ta] * S->jv[S->ie[b]];
        }
        S->rs[r] = rs;
    }
    if (ric_factor(S, 0.0) != 0 || fix_factor(S) != 0) {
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
        else x = push(x, p->w_l[i], p->w_u[i], (fl & F_LO) != 0, (fl & F_UP) != 0);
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
                : push(S->g[i], p->g_l[i], p->g_u[i], (fl & F_LO) != 0, (fl & F_UP) != 0);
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
    if (S->nfil < S->fcap) { S->fth[S->nfil] = a; S->fph[S->nfil] = b; S->nfil++; }
}

/* ---- the solve ------------------------------------------------------------------------------ */

static skerry_status map_status(int raw, const char **text)
{
    switch (raw) {
    case SK_NATIVE_CONVERGED: *text = "native: optimal solution found"; return SKERRY_OK;
    case SK_NATIVE_ITER_CAP: *text = "native: maximum number of iterations exceeded"; return SKERRY_W_BUDGET;
    case SK_NATIVE_BUDGET: *text = "native: stopped by the wall-clock budget"; return SKERRY_W_BUDGET;
    case SK_NATIVE_USER_STOP: *text = "native: stopped by the iterate callback"; return SKERRY_W_BUDGET;
    case SK_NATIVE_RESTORATION_FAILED: *text = "native: line search failed (no restoration phase)"; return SKERRY_E_BACKEND;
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

static int run(nat *S, skerry_nlp_result *res)
{
    skerry_nlp_problem *p = S->p;
    const skerry_nlp_options *o = S->o;
    int iter = 0, max_iter = o->max_iter > 0 ? o->max_iter : 3000, i, rc;
    double tol = o->tol > 0.0 ? o->tol : 1e-8, mu = MU_INIT, tau, th, ph, err, ipr, idu;
    double mu_min = tol / 10.0;
    double *csoc;

    S->fcap = max_iter + 2;
    S->fth = SK_NEW(&S->ar, double, S->fcap);
    S->fph = SK_NEW(&S->ar, double, S->fcap);
    csoc = SK_NEW(&S->ar, double, S->m > 0 ? S->m : 1);
    if (!S->fth || !S->fph || !csoc) return SK_NATIVE_NOMEM;
    S->nfil = 0;
    rc = init_point(S);
    if (rc == -1) return SK_NATIVE_NAN;
    if (rc == -2) return SK_NATIVE_BAD_PROBLEM;
    if (eval_hess(S, 1.0, S->y) != 0) return SK_NATIVE_NAN;
    tau = fmax(TAU_MIN, 1.0 - mu);
    th = theta_of(S, S->g, S->s);
    S->th_max = 1e4 * fmax(1.0, th);
    S->th_min = 1e-4 * fmax(1.0, th);
    S->delta_last = 0.0;

    for (;;) {
        double amax, az, a, gd, amin, th0, ph0;
        int accepted = 0, ftype = 0, nsoc;
        err = opt_error(S, 0.0, &ipr, &idu);
        res->iterations = iter;
        res->objective = S->f;
        memcpy(p->w0, S->w, sizeof(double) * (size_t)S->n);
        if (p->iterate && !p->iterate(p->ctx, iter, S->f, ipr, idu, S->w)) return SK_NATIVE_USER_STOP;
        if (err <= tol) return SK_NATIVE_CONVERGED;
        if (iter >= max_iter) return SK_NATIVE_ITER_CAP;
        if (o->budget_s > 0.0 && o->now_s && now(S) - S->t0 > o->budget_s) return SK_NATIVE_BUDGET;
        /* monotone barrier update (possibly several decreases at once) */
        for (i = 0; i < 50; i++) {
            double emu = opt_error(S, mu, NULL, NULL);
            double nmu;
            if (!(emu <= KAPPA_EPS * mu) || mu <= mu_min) break;
            nmu = fmax(mu_min, fmin(KAPPA_MU * mu, pow(mu, THETA_MU)));
            if (nmu >= mu) break;
            mu = nmu;
            tau = fmax(TAU_MIN, 1.0 - mu);
            S->nfil = 0;
        }
        rc = direction(S, mu);
        if (rc == -2) return SK_NATIVE_BAD_PROBLEM;
        if (rc != 0) return SK_NATIVE_STEP_FAILED;
        amax = frac_primal(S, tau);
        az = frac_dual(S, tau);
        th = theta_of(S, S->g, S->s);
        ph = phi_of(S, S->f, S->w, S->s, mu);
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
        while (!accepted) {
            double tht, pht;
            int ok = 0;
            trial_point(S, a);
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
            if (ok) { accepted = 1; break; }
            a *= 0.5;
            if (a < amin) return SK_NATIVE_RESTORATION_FAILED;
        }
        if (!ftype) filter_add(S, th0, ph0);
        /* accept */
        memcpy(S->w, S->wt, sizeof(double) * (size_t)S->n);
        memcpy(S->s, S->stt, sizeof(double) * (size_t)S->m);
        memcpy(S->g, S->gt, sizeof(double) * (size_t)S->m);
        S->f = S->ft;
        for (i = 0; i < S->m; i++) S->y[i] += a * S->dy[i];
        for (i = 0; i < S->n; i++) { S->zl[i] += az * S->dzl[i]; S->zu[i] += az * S->dzu[i]; }
        for (i = 0; i < S->m; i++) { S->vl[i] += az * S->dvl[i]; S->vu[i] += az * S->dvu[i]; }
        /* keep the bound multipliers near mu / gap */
        for (i = 0; i < S->n; i++) {
            unsigned fl = S->vf[i];
            if (fl & F_LO) {
                double d = S->w[i] - p->w_l[i];
                S->zl[i] = fmax(fmin(S->zl[i], KAPPA_SIGMA * mu / d), mu / (KAPPA_SIGMA * d));
            }
            if (fl & F_UP) {
                double d = p->w_u[i] - S->w[i];
                S->zu[i] = fmax(fmin(S->zu[i], KAPPA_SIGMA * mu / d), mu / (KAPPA_SIGMA * d));
            }
        }
        for (i = 0; i < S->m; i++) {
            unsigned fl = S->rf[i];
            if (fl & F_LO) {
                double d = S->s[i] - p->g_l[i];
                S->vl[i] = fmax(fmin(S->vl[i], KAPPA_SIGMA * mu / d), mu / (KAPPA_SIGMA * d));
            }
            if (fl & F_UP) {
                double d = p->g_u[i] - S->s[i];
                S->vu[i] = fmax(fmin(S->vu[i], KAPPA_SIGMA * mu / d), mu / (KAPPA_SIGMA * d));
            }
        }
        iter++;
        res->iterations = iter;
        if (eval_grad_jac(S) != 0 || eval_hess(S, 1.0, S->y) != 0) return SK_NATIVE_NAN;
    }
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
    res->work_used_bytes = S.ar.high;
    return st;
}

size_t skerry_nlp_native_work_bytes(const skerry_nlp_problem *p)
{
    size_t n, m, N, nx, nz, nu, b = 0, d = sizeof(double), in = sizeof(int);
    const size_t al = SK_ALIGN;
    if (!p || !p->stages) return 0;
    n = (size_t)p->n; m = (size_t)p->m; N = (size_t)p->stages->N;
    nx = (size_t)p->stages->nx; nu = (size_t)p->stages->nu; nz = nx + nu;
    /* every array of setup() and run() with its alignment slack (upper bound) */
    b += 2 * n * in + 2 * n + nx * in;             /* vst, vloc, vf, fr0 */
    b += 2 * m * in + m + m * in;                  /* rdyn, rf, rst, ineq */
    b += 3 * (size_t)p->nnz_jac * in + (size_t)p->nnz_jac * d + (m + 1) * in + (size_t)p->nnz_jac * in + m * in;
    b += 4 * (size_t)p->nnz_hess * in + (size_t)p->nnz_hess * d;
    b += 12 * n * d + 15 * m * d;
    b += (N + 1) * nz * nz * d + N * nx * nz * d + (N + 1) * nx * nx * d + (N + 1) * nx * d;
    b += N * (nu * nu + 2 * nu * nx + nu + 4) * d + nx * nx * d;
    b += 2 * (3000 + 2) * d + n * d + m * d;       /* filter (default iteration cap), saves */
    b += 60 * al;
    return b;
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
    sk_arena_init(&S.ar, opt->work, opt->work ? opt->work_bytes : 0);
    why = setup(&S, prob);
    if (!why || why[0]) return -1;
    if (init_point(&S) != 0 || eval_hess(&S, 1.0, S.y) != 0) return -1;
    residuals(&S, MU_INIT);
    if (build_qp(&S) != 0) return -1;
    if (ric_factor(&S, delta_w) != 0 || fix_factor(&S) != 0) return -1;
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
