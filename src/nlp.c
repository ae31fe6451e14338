/* SPDX-License-Identifier: BSD-3-Clause */
/* Step 3 transcription: direct multiple shooting with RK4 substeps, exact first and
 * second derivatives by forward sensitivities and a backward adjoint through the
 * substeps. Solver-independent (no Ipopt here); layout documented in nlp.h. */
#include "nlp.h"
#include "common.h"
#include "vessel.h"
#include "budget.h"
#include <math.h>
#include <string.h>

#define NZ 6          /* reduced stage variables z' = (psi, u, v, r, X, N) */
#define NF 7          /* augmented rhs: 6 states + running cost */

/* per stored RK4 stage: xi (6), the rows 0..3 of G = dxi/dz' (24; rows 4, 5 of G are the
   unit rows of X and N), the columns 0..3 (psi, u, v, r) of A = df/dxi (7 x 4, the part
   the Hessian's adjoint needs) and faug's (cos psi, sin psi, exp term): with them the
   Hessian pass evaluates no f, no df/dxi and no transcendental function again */
#define SK_ST 61
#define SK_ST_G 6
#define SK_ST_A 30
#define SK_ST_AUX 58

struct sk_nlp {
    sk_nlp_setup set;
    const skerry_vessel_params *vp;
    const sk_corridor *cor;
    int N, S;
    double dt, h;
    int n, m, nnz_jac, nnz_hess;
    int m_dyn, nnz_dyn;
    double *w_l, *w_u, *g_l, *g_u, *w0;
    int *row_start;      /* N+1: first g row of interval k */
    int *jac_start;      /* N+1: first Jacobian entry of interval k */
    /* per-interval caches */
    double *xend;        /* N*6  Phi(x_k, u_k) */
    double *q;           /* N    interval cost (unscaled) */
    double *en;          /* N    interval energy, exact |.| */
    double *pos;         /* N*2(S-1) positions after substeps 1..S-1 */
    double *Jx;          /* N*36 dPhi/dz' */
    double *Jq;          /* N*6  dq/dz' */
    double *Jpos;        /* N*12(S-1) dpos/dz' */
    double *nu;          /* N*3(S-1) (u, v, r) after substeps 1..S-1 */
    double *Jnu;         /* N*18(S-1) dnu/dz' */
    int nst;             /* state rows per substep point (0 or 3: u, v, r) */
    double u_lo;         /* lower bound of u at interior nodes and substep points */
    double *z_val, *z_tan;   /* N*8: the z_k each interval's cache was computed at */
    unsigned char *val_k, *tan_k;
    /* Hessian workspace: S*4 stages */
    double *st;          /* Hessian scratch: 4S stages of (xi, G rows 0..3) */
    double *store;       /* N * 4S * 30 stage cache filled by tangent passes, or NULL */
    double *seed;        /* 6(S-1): adjoint seeds of the states after substeps 1..S-1 */
    double *spos, *sJpos;   /* 2(S-1), 12(S-1) Hessian scratch */
    double *snu, *sJnu;     /* 3(S-1), 18(S-1) Hessian scratch */
    /* timing */
    double cb_s; long cb_calls;
    /* stage structure for back ends that use it (prob->stages) */
    skerry_nlp_stages stages;
    int *stage_x, *stage_dyn;   /* N+1 and N */
};

void sk_nlp_weights_default(sk_nlp_weights *w)
{
    w->K_e = SK_DEFAULT_K_E;
    w->K_t_W = SK_DEFAULT_K_T_W;
    w->sigma_r_rad = SK_DEFAULT_SIGMA_R_RAD;
    w->eps_power_W = 10.0;
    w->obj_scale = 1e-5;
}

void sk_nlp_setup_default(sk_nlp_setup *s)
{
    memset(s, 0, sizeof *s);
    sk_nlp_weights_default(&s->weights);
}

int sk_nlp_default_substeps(double t_max_s, int N)
{
    double dt;
    int S;
    if (N < 1 || !(t_max_s > 0.0)) return 1;
    dt = t_max_s / N;
    S = (int)ceil(dt / SK_NLP_MAX_SUBSTEP_S - 1e-9);
    if (S < 1) S = 1;
    if (S > SK_NLP_MAX_SUBSTEPS) S = SK_NLP_MAX_SUBSTEPS;
    return S;
}

int sk_nlp_substeps(const sk_nlp *nlp) { return nlp->S; }
int sk_nlp_has_stage_cache(const sk_nlp *nlp) { return nlp->store != NULL; }

size_t sk_nlp_stage_cache_bytes(int N, int S)
{
    return sizeof(double) * (size_t)N * 4u * (size_t)S * (size_t)SK_ST + SK_ALIGN;
}
int sk_nlp_N(const sk_nlp *nlp) { return nlp->N; }
double sk_nlp_callback_s(const sk_nlp *nlp) { return nlp->cb_s; }
long sk_nlp_callback_calls(const sk_nlp *nlp) { return nlp->cb_calls; }
void sk_nlp_reset_timer(sk_nlp *nlp) { nlp->cb_s = 0.0; nlp->cb_calls = 0; }

/* ---- the augmented right-hand side on z' ------------------------------------------ */

static double sp(double a, double e, double *d1, double *d2)
{
    double s = sqrt(a * a + e * e);
    if (d1) *d1 = a / s;
    if (d2) *d2 = (e * e) / (s * s * s);
    return s;
}

/* f(xi), xi = (psi, u, v, r, X, N): out[7] = (north', east', psi', u', v', r', L);
   A (7x6 row-major) = df/dxi if not NULL; *energy = |X u| + |N r| if not NULL. */
static void faug(const sk_nlp *nlp, const double xi[6], double out[7], double *A,
                 double *energy, double aux[3])
{
    const sk_nlp_weights *W = &nlp->set.weights;
    double c = cos(xi[0]), s = sin(xi[0]);
    double u = xi[1], v = xi[2], r = xi[3], X = xi[4], Nm = xi[5];
    double d1a, d1b, ex, e2s2;
    double sa = sp(X * u, W->eps_power_W, &d1a, NULL);
    double sb = sp(Nm * r, W->eps_power_W, &d1b, NULL);
    e2s2 = 1.0 / (W->sigma_r_rad * W->sigma_r_rad);
    ex = exp(-0.5 * r * r * e2s2);
    if (aux) { aux[0] = c; aux[1] = s; aux[2] = ex; }
    out[0] = u * c - v * s;
    out[1] = u * s + v * c;
    out[2] = r;
    out[6] = W->K_e * (sa + sb) + W->K_t_W * (1.0 - ex);
    if (energy) *energy = fabs(X * u) + fabs(Nm * r);
    if (A) {
        double Jn[15];
        int i, j;
        sk_vessel_nudot_jac(nlp->vp, xi + 1, xi + 4, out + 3, Jn);
        for (i = 0; i < 42; i++) A[i] = 0.0;
        A[0 * 6 + 0] = -u * s - v * c; A[0 * 6 + 1] = c; A[0 * 6 + 2] = -s;
        A[1 * 6 + 0] = u * c - v * s;  A[1 * 6 + 1] = s; A[1 * 6 + 2] = c;
        A[2 * 6 + 3] = 1.0;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 5; j++) A[(3 + i) * 6 + 1 + j] = Jn[i * 5 + j];
        A[6 * 6 + 1] = W->K_e * d1a * X;
        A[6 * 6 + 3] = W->K_e * d1b * Nm + W->K_t_W * r * e2s2 * ex;
        A[6 * 6 + 4] = W->K_e * d1a * u;
        A[6 * 6 + 5] = W->K_e * d1b * r;
    } else {
        sk_vessel_nudot(nlp->vp, xi + 1, xi + 4, out + 3);
    }
}

/* Wh (6x6, symmetric) = sum_c lam_c d2 f_c / dxi2; aux: faug's (cos psi, sin psi, exp
   term) at the same xi, or NULL to compute them */
static void faug_hess(const sk_nlp *nlp, const double xi[6], const double *aux,
                      const double lam[7], double Wh[36])
{
    const sk_nlp_weights *W = &nlp->set.weights;
    double c = aux ? aux[0] : cos(xi[0]), s = aux ? aux[1] : sin(xi[0]);
    double u = xi[1], v = xi[2], r = xi[3], X = xi[4], Nm = xi[5];
    double Hn[9], d1a, d2a, d1b, d2b, e2s2, ex, l6 = lam[6];
    int i, j;
    for (i = 0; i < 36; i++) Wh[i] = 0.0;
    Wh[0] = lam[0] * (-u * c + v * s) + lam[1] * (-u * s - v * c);
    Wh[0 * 6 + 1] = Wh[1 * 6 + 0] = -lam[0] * s + lam[1] * c;
    Wh[0 * 6 + 2] = Wh[2 * 6 + 0] = -lam[0] * c - lam[1] * s;
    sk_vessel_nudot_hess(nlp->vp, xi + 1, lam + 3, Hn);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) Wh[(1 + i) * 6 + 1 + j] += Hn[i * 3 + j];
    if (l6 != 0.0) {
        (void)sp(X * u, W->eps_power_W, &d1a, &d2a);
        (void)sp(Nm * r, W->eps_power_W, &d1b, &d2b);
        e2s2 = 1.0 / (W->sigma_r_rad * W->sigma_r_rad);
        ex = aux ? aux[2] : exp(-0.5 * r * r * e2s2);
        l6 *= W->K_e;
        /* |X u|_p: d2/du2 = s'' X^2, d2/dudX = s'' X u + s', d2/dX2 = s'' u^2 */
        Wh[1 * 6 + 1] += l6 * d2a * X * X;
        Wh[1 * 6 + 4] += l6 * (d2a * X * u + d1a);
        Wh[4 * 6 + 1] += l6 * (d2a * X * u + d1a);
        Wh[4 * 6 + 4] += l6 * d2a * u * u;
        Wh[3 * 6 + 3] += l6 * d2b * Nm * Nm;
        Wh[3 * 6 + 5] += l6 * (d2b * Nm * r + d1b);
        Wh[5 * 6 + 3] += l6 * (d2b * Nm * r + d1b);
        Wh[5 * 6 + 5] += l6 * d2b * r * r;
        /* K_t (1 - exp(-r^2 / 2 s^2)): d2/dr2 = K_t e (1/s^2 - r^2/s^4) */
        Wh[3 * 6 + 3] += lam[6] * W->K_t_W * ex * (e2s2 - r * r * e2s2 * e2s2);
    }
}

/* ---- one interval ------------------------------------------------------------------- */

typedef struct ivl_out {
    double *xend;    /* 6 */
    double *q;       /* 1 */
    double *en;      /* 1, or NULL */
    double *pos;     /* 2(S-1) */
    double *Jx;      /* 36 or NULL (no tangents) */
    double *Jq;      /* 6 */
    double *Jpos;    /* 12(S-1) */
    double *nu;      /* 3(S-1) */
    double *Jnu;     /* 18(S-1) */
    double *st;      /* stage storage for the Hessian (4S x SK_ST doubles), or NULL */
} ivl_out;


static const double rk_c[4] = { 0.0, 0.5, 0.5, 1.0 };
static const double rk_b[4] = { 1.0, 2.0, 2.0, 1.0 };

/* z = (x_k, u_k) (8 values). Forward RK4 over S substeps, optionally with the
   sensitivities with respect to z' = z[2..7] (dn/dn_k = de/de_k = 1 are implicit). */
static void ivl_forward(const sk_nlp *nlp, const double *z, ivl_out *o)
{
    const int S = nlp->S;
    const double h = nlp->h;
    const int tan = o->Jx != NULL;
    double X[6], Y[6], k[4][7], TX[36], TY[36], Tk[4][42], Tq[6];
    double q = 0.0, en = 0.0;
    int j, i, a, b;

    for (i = 0; i < 6; i++) X[i] = z[i];
    if (tan) {
        for (i = 0; i < 36; i++) TX[i] = 0.0;
        for (i = 0; i < 4; i++) TX[(2 + i) * 6 + i] = 1.0;
        for (i = 0; i < 6; i++) Tq[i] = 0.0;
    }
    for (j = 0; j < S; j++) {
        for (i = 0; i < 4; i++) {
            double xi[6], G[36], ei;
            double *A = NULL, Abuf[42];
            for (a = 0; a < 6; a++) Y[a] = i ? X[a] + rk_c[i] * h * k[i - 1][a] : X[a];
            xi[0] = Y[2]; xi[1] = Y[3]; xi[2] = Y[4]; xi[3] = Y[5];
            xi[4] = z[6]; xi[5] = z[7];
            if (tan) A = Abuf;
            if (o->st) memcpy(o->st + (j * 4 + i) * SK_ST, xi, sizeof xi);
            faug(nlp, xi, k[i], A, &ei, o->st ? o->st + (j * 4 + i) * SK_ST + SK_ST_AUX : NULL);
            if (o->st) {   /* o->st implies tangents */
                double *As = o->st + (j * 4 + i) * SK_ST + SK_ST_A;
                for (a = 0; a < NF; a++)
                    for (b = 0; b < 4; b++) As[a * 4 + b] = A[a * 6 + b];
            }
            en += h / 6.0 * rk_b[i] * ei;
            if (tan) {
                /* TY = TX + c h Tk[i-1] (rows 2..5 are all f needs) */
                for (a = 2; a < 6; a++)
                    for (b = 0; b < NZ; b++)
                        TY[a * 6 + b] = i ? TX[a * 6 + b] + rk_c[i] * h * Tk[i - 1][a * 6 + b]
                                          : TX[a * 6 + b];
                for (a = 0; a < 4; a++)
                    for (b = 0; b < NZ; b++) G[a * 6 + b] = TY[(2 + a) * 6 + b];
                for (b = 0; b < NZ; b++) { G[4 * 6 + b] = 0.0; G[5 * 6 + b] = 0.0; }
                G[4 * 6 + 4] = 1.0;
                G[5 * 6 + 5] = 1.0;
                if (o->st) memcpy(o->st + (j * 4 + i) * SK_ST + SK_ST_G, G, 24 * sizeof(double));
                /* Tk = A G (7x6), with G rows 4, 5 the unit rows of X and N and the
                   structural zeros of A: north', east' depend on (psi, u, v), psi' on
                   r, nu' on (u, v, r, X, N), L on (u, r, X, N) */
                for (b = 0; b < NZ; b++) {
                    const double g0 = G[b], g1 = G[6 + b], g2 = G[12 + b], g3 = G[18 + b];
                    const double e4 = b == 4 ? 1.0 : 0.0, e5 = b == 5 ? 1.0 : 0.0;
                    double *T = Tk[i];
                    T[0 * 6 + b] = A[0] * g0 + A[1] * g1 + A[2] * g2;
                    T[1 * 6 + b] = A[6] * g0 + A[7] * g1 + A[8] * g2;
                    T[2 * 6 + b] = g3;
                    for (a = 3; a < 6; a++)
                        T[a * 6 + b] = A[a * 6 + 1] * g1 + A[a * 6 + 2] * g2 + A[a * 6 + 3] * g3
                                     + A[a * 6 + 4] * e4 + A[a * 6 + 5] * e5;
                    T[6 * 6 + b] = A[37] * g1 + A[39] * g3 + A[40] * e4 + A[41] * e5;
                }
            }
        }
        for (a = 0; a < 6; a++)
            X[a] += h / 6.0 * (k[0][a] + 2.0 * k[1][a] + 2.0 * k[2][a] + k[3][a]);
        q += h / 6.0 * (k[0][6] + 2.0 * k[1][6] + 2.0 * k[2][6] + k[3][6]);
        if (tan) {
            for (a = 0; a < 6; a++)
                for (b = 0; b < NZ; b++)
                    TX[a * 6 + b] += h / 6.0 * (Tk[0][a * 6 + b] + 2.0 * Tk[1][a * 6 + b]
                                                + 2.0 * Tk[2][a * 6 + b] + Tk[3][a * 6 + b]);
            for (b = 0; b < NZ; b++)
                Tq[b] += h / 6.0 * (Tk[0][36 + b] + 2.0 * Tk[1][36 + b]
                                    + 2.0 * Tk[2][36 + b] + Tk[3][36 + b]);
        }
        if (j < S - 1) {
            o->pos[2 * j] = X[0];
            o->pos[2 * j + 1] = X[1];
            for (a = 0; a < 3; a++) o->nu[3 * j + a] = X[3 + a];
            if (tan)
                for (b = 0; b < NZ; b++) {
                    o->Jpos[j * 12 + b] = TX[0 * 6 + b];
                    o->Jpos[j * 12 + 6 + b] = TX[1 * 6 + b];
                    for (a = 0; a < 3; a++) o->Jnu[j * 18 + 6 * a + b] = TX[(3 + a) * 6 + b];
                }
        }
    }
    for (a = 0; a < 6; a++) o->xend[a] = X[a];
    *o->q = q;
    if (o->en) *o->en = en;
    if (tan) {
        memcpy(o->Jx, TX, sizeof TX);
        memcpy(o->Jq, Tq, sizeof Tq);
    }
}

/* Hessian (6x6 on z', full symmetric) of
     sigma * q + lamX . Phi + sum_j seed_j . X_j     (X_j the state after j+1 substeps;
   seed 6 per substep: the corridor rows' weights on north, east, the state rows' on
   u, v, r)
   for interval input z: a forward pass with tangents stores every RK4 stage (xi, A,
   G = dxi/dz'), a backward pass gives the adjoint kb of every stage value k_i, and
   H = sum_stages G^T (sum_c kb_c d2f_c/dxi2) G (all other operations are linear). */
static void ivl_hessian(sk_nlp *nlp, int k, const double *z, const double lamX[6],
                        double sigma, const double *seed, double H[36])
{
    const int S = nlp->S;
    const double h = nlp->h;
    double Xb[6], kb[7], Wh[36], WG[36];
    const double *stage;
    int j, i, a, b, c;

    if (nlp->store && nlp->tan_k[k]
        && memcmp(nlp->z_tan + 8 * k, z, 8 * sizeof(double)) == 0) {
        stage = nlp->store + (size_t)k * 4 * S * SK_ST;   /* from the Jacobian's pass */
    } else {
        double xend[6], qv, Jx[36], Jq[6];
        ivl_out o;
        o.xend = xend; o.q = &qv; o.en = NULL;
        o.pos = nlp->spos;
        o.Jx = Jx; o.Jq = Jq; o.Jpos = nlp->sJpos;
        o.nu = nlp->snu; o.Jnu = nlp->sJnu;
        o.st = nlp->st;
        ivl_forward(nlp, z, &o);
        stage = nlp->st;
    }

    for (i = 0; i < 36; i++) H[i] = 0.0;
    for (a = 0; a < 6; a++) Xb[a] = lamX[a];
    for (j = S - 1; j >= 0; j--) {
        double Xacc[6], yb[4] = { 0, 0, 0, 0 };
        if (j < S - 1 && seed)
            for (a = 0; a < 6; a++) Xb[a] += seed[6 * j + a];
        for (a = 0; a < 6; a++) Xacc[a] = Xb[a];
        for (i = 3; i >= 0; i--) {
            const double *xi = stage + (j * 4 + i) * SK_ST;
            const double *G = xi + SK_ST_G, *As = xi + SK_ST_A;
            const double wt = h / 6.0 * rk_b[i];
            /* adjoint of k_i: its direct weight in X_{j+1} and q, plus its feed into
               the next stage point Y_{i+1} = X + c_{i+1} h k_i */
            for (a = 0; a < 6; a++) kb[a] = wt * Xb[a];
            kb[6] = wt * sigma;
            if (i < 3)
                for (a = 0; a < 4; a++) kb[2 + a] += rk_c[i + 1] * h * yb[a];
            /* yb = A^T kb restricted to the state part of xi (psi, u, v, r) */
            for (c = 0; c < 4; c++) {
                double sacc = 0.0;
                for (a = 0; a < NF; a++) sacc += As[a * 4 + c] * kb[a];
                yb[c] = sacc;
            }
            for (a = 0; a < 4; a++) Xacc[2 + a] += yb[a];
            /* H += G^T Wh G */
            faug_hess(nlp, xi, xi + SK_ST_AUX, kb, Wh);
            /* G rows 4, 5 are the unit rows of X and N */
            for (a = 0; a < 6; a++)
                for (b = 0; b < NZ; b++) {
                    double sacc = Wh[a * 6 + 0] * G[b] + Wh[a * 6 + 1] * G[6 + b]
                                + Wh[a * 6 + 2] * G[12 + b] + Wh[a * 6 + 3] * G[18 + b];
                    if (b == 4) sacc += Wh[a * 6 + 4];
                    if (b == 5) sacc += Wh[a * 6 + 5];
                    WG[a * 6 + b] = sacc;
                }
            for (a = 0; a < NZ; a++)
                for (b = 0; b <= a; b++) {
                    double sacc = G[a] * WG[b] + G[6 + a] * WG[6 + b] + G[12 + a] * WG[12 + b]
                                + G[18 + a] * WG[18 + b];
                    if (a == 4) sacc += WG[24 + b];
                    if (a == 5) sacc += WG[30 + b];
                    H[a * 6 + b] += sacc;
                }
        }
        for (a = 0; a < 6; a++) Xb[a] = Xacc[a];
    }
    for (a = 0; a < NZ; a++)
        for (b = 0; b < a; b++) H[b * 6 + a] = H[a * 6 + b];
}

/* ---- caches ------------------------------------------------------------------------ */

/* Per-interval caches: interval k depends only on z_k = w[8k .. 8k+7], so an interval
   is recomputed only when its own z_k changed (finite differences and Ipopt's
   derivative checker then cost one interval per perturbed variable, not N). */
static void ensure(sk_nlp *nlp, const double *w, int tangents)
{
    const int S = nlp->S;
    const size_t zb = sizeof(double) * 8;
    int k;
    for (k = 0; k < nlp->N; k++) {
        const double *z = w + SK_NLP_XI(k);
        ivl_out o;
        if (tangents) {
            if (nlp->tan_k[k] && memcmp(nlp->z_tan + 8 * k, z, zb) == 0) continue;
        } else {
            if (nlp->val_k[k] && memcmp(nlp->z_val + 8 * k, z, zb) == 0) continue;
        }
        o.xend = nlp->xend + SK_NLP_NX * k;
        o.q = nlp->q + k;
        o.en = nlp->en + k;
        o.pos = nlp->pos + 2 * (S - 1) * k;
        o.Jx = tangents ? nlp->Jx + SK_NLP_NX * SK_NLP_NX * k : NULL;
        o.Jq = nlp->Jq + SK_NLP_NX * k;
        o.Jpos = nlp->Jpos + 12 * (S - 1) * k;
        o.nu = nlp->nu + 3 * (S - 1) * k;
        o.Jnu = nlp->Jnu + 18 * (S - 1) * k;
        o.st = (tangents && nlp->store) ? nlp->store + (size_t)k * 4 * S * SK_ST : NULL;
        ivl_forward(nlp, z, &o);
        memcpy(nlp->z_val + 8 * k, z, zb);
        nlp->val_k[k] = 1;
        if (tangents) {
            memcpy(nlp->z_tan + 8 * k, z, zb);
            nlp->tan_k[k] = 1;
        }
    }
}

static int all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++) if (!isfinite(v[i])) return 0;
    return 1;
}

/* ---- layout helpers ---------------------------------------------------------------- */

/* A halfspace of a shooting node (j = 0) whose normal is an axis (+-north, +-east, as
   the corridor's trust-box sides are) is a bound of the node's position variable, not
   a row: bounds cost Ipopt far less than rows (no slack, no row in the KKT system). */
static int hs_axis(const sk_corridor *cor, int hh)
{
    double ax = cor->a[2 * hh], ay = cor->a[2 * hh + 1];
    return (ax == 0.0 && (ay == 1.0 || ay == -1.0)) || (ay == 0.0 && (ax == 1.0 || ax == -1.0));
}

/* 1 if the axis halfspaces of point pt leave a nonempty box (an empty one stays rows,
   so that a contradictory corridor is an infeasible NLP, not inverted bounds) */
static int axis_box_nonempty(const sk_corridor *cor, int pt)
{
    double lo[2] = { -SK_NLP_INF, -SK_NLP_INF }, hi[2] = { SK_NLP_INF, SK_NLP_INF };
    int hh;
    for (hh = cor->hs_start[pt]; hh < cor->hs_start[pt + 1]; hh++) {
        int v = cor->a[2 * hh] != 0.0 ? 0 : 1;
        double sgn = cor->a[2 * hh + v];
        if (!hs_axis(cor, hh)) continue;
        if (sgn > 0.0) { if (cor->b[hh] < hi[v]) hi[v] = cor->b[hh]; }
        else if (-cor->b[hh] > lo[v]) lo[v] = -cor->b[hh];
    }
    return lo[0] <= hi[0] && lo[1] <= hi[1];
}

static int hs_is_bound(const sk_corridor *cor, int pt, int j, int hh)
{
    return j == 0 && hs_axis(cor, hh) && axis_box_nonempty(cor, pt);
}

/* 1 if halfspace hh of point pt = k S + j is no row: a bound of a node, or implied
   (sk_corridor_build_reach: a side of a substep point's box that the node's bounds and
   the speed bound imply) */
static int hs_no_row(const sk_corridor *cor, int pt, int j, int hh)
{
    return (cor->implied && cor->implied[hh]) || hs_is_bound(cor, pt, j, hh);
}

/* rows of corridor point pt = k S + j */
static int cor_nh(const sk_nlp *nlp, int pt, int j)
{
    int hh, n = 0;
    if (!nlp->cor) return 0;
    for (hh = nlp->cor->hs_start[pt]; hh < nlp->cor->hs_start[pt + 1]; hh++)
        n += !hs_no_row(nlp->cor, pt, j, hh);
    return n;
}

int sk_nlp_state_rows(const sk_nlp *nlp)
{
    return nlp ? nlp->nst * (nlp->S - 1) : 0;
}

int sk_nlp_point_rows(const sk_nlp *nlp, int pt)
{
    if (!nlp || pt <= 0 || pt >= nlp->N * nlp->S) return 0;
    return cor_nh(nlp, pt, pt % nlp->S);
}

/* defect Jacobian entries of interval k: rows r0..r0+5, emitted in a fixed order:
   north: n_k, z'(6), n_{k+1};  east: e_k, z'(6), e_{k+1};  psi: z'(6), psi_{k+1};
   u, v, r: z'[1..5], nu_{k+1}.  41 entries. */
#define DEFECT_NNZ 41
static int defect_structure(int k, int r0, int *ir, int *jc)
{
    int xk = SK_NLP_XI(k), xn = SK_NLP_XI(k + 1), t = 0, row, b;
    for (row = 0; row < 6; row++) {
        if (row < 2) { ir[t] = r0 + row; jc[t] = xk + row; t++; }
        for (b = (row >= 3 ? 1 : 0); b < NZ; b++) { ir[t] = r0 + row; jc[t] = xk + 2 + b; t++; }
        ir[t] = r0 + row; jc[t] = xn + row; t++;
    }
    return t;
}

static int defect_values(const double *Jx, double *v)
{
    int t = 0, row, b;
    for (row = 0; row < 6; row++) {
        if (row < 2) v[t++] = -1.0;
        for (b = (row >= 3 ? 1 : 0); b < NZ; b++) v[t++] = -Jx[row * 6 + b];
        v[t++] = 1.0;
    }
    return t;
}

/* ---- callbacks ---------------------------------------------------------------------- */

static double tic(const sk_nlp *nlp)
{
    return nlp->set.now_s ? nlp->set.now_s(nlp->set.clock_ctx) : 0.0;
}

static void toc(sk_nlp *nlp, double t0)
{
    if (nlp->set.now_s) nlp->cb_s += nlp->set.now_s(nlp->set.clock_ctx) - t0;
    nlp->cb_calls++;
}

static int cb_f(void *ctx, const double *w, double *f)
{
    sk_nlp *nlp = ctx;
    double t0 = tic(nlp), s = 0.0;
    int k;
    ensure(nlp, w, 0);
    for (k = 0; k < nlp->N; k++) s += nlp->q[k];
    *f = nlp->set.weights.obj_scale * s;
    toc(nlp, t0);
    return isfinite(*f) ? 0 : -1;
}

static int cb_grad(void *ctx, const double *w, double *g)
{
    sk_nlp *nlp = ctx;
    double t0 = tic(nlp), sc = nlp->set.weights.obj_scale;
    int k, b, i;
    ensure(nlp, w, 1);
    for (i = 0; i < nlp->n; i++) g[i] = 0.0;
    for (k = 0; k < nlp->N; k++)
        for (b = 0; b < NZ; b++) g[SK_NLP_XI(k) + 2 + b] = sc * nlp->Jq[SK_NLP_NX * k + b];
    toc(nlp, t0);
    return all_finite(g, nlp->n) ? 0 : -1;
}

static int cb_g(void *ctx, const double *w, double *gv)
{
    sk_nlp *nlp = ctx;
    const int S = nlp->S;
    const sk_corridor *cor = nlp->cor;
    double t0 = tic(nlp);
    int k, j, hh, a, r;
    ensure(nlp, w, 0);
    for (k = 0; k < nlp->N; k++) {
        const double *xk = w + SK_NLP_XI(k), *xn = w + SK_NLP_XI(k + 1);
        r = nlp->row_start[k];
        if (cor) {
            for (j = (k == 0 ? 1 : 0); j < S; j++) {
                int pt = k * S + j;
                double pn, pe;
                if (j == 0) { pn = xk[0]; pe = xk[1]; }
                else {
                    pn = nlp->pos[2 * (S - 1) * k + 2 * (j - 1)];
                    pe = nlp->pos[2 * (S - 1) * k + 2 * (j - 1) + 1];
                }
                for (hh = cor->hs_start[pt]; hh < cor->hs_start[pt + 1]; hh++)
                    if (!hs_no_row(cor, pt, j, hh))
                        gv[r++] = cor->a[2 * hh] * pn + cor->a[2 * hh + 1] * pe;
            }
        }
        for (j = 1; j < S && nlp->nst; j++)
            for (a = 0; a < 3; a++) gv[r++] = nlp->nu[3 * (S - 1) * k + 3 * (j - 1) + a];
        for (a = 0; a < SK_NLP_NX; a++) gv[r++] = xn[a] - nlp->xend[SK_NLP_NX * k + a];
    }
    toc(nlp, t0);
    return all_finite(gv, nlp->m) ? 0 : -1;
}

static int cb_jac_structure(void *ctx, int *ir, int *jc)
{
    sk_nlp *nlp = ctx;
    const int S = nlp->S;
    int k, j, hh, b, r, t = 0;
    for (k = 0; k < nlp->N; k++) {
        int xk = SK_NLP_XI(k);
        r = nlp->row_start[k];
        for (j = (k == 0 ? 1 : 0); j < S; j++) {
            int nh = cor_nh(nlp, k * S + j, j);
            for (hh = 0; hh < nh; hh++, r++) {
                ir[t] = r; jc[t] = xk; t++;
                ir[t] = r; jc[t] = xk + 1; t++;
                if (j > 0)
                    for (b = 0; b < NZ; b++) { ir[t] = r; jc[t] = xk + 2 + b; t++; }
            }
        }
        /* state rows: u, v, r after a substep depend on (u, v, r, X, N) of stage k */
        for (j = 1; j < S && nlp->nst; j++)
            for (hh = 0; hh < 3; hh++, r++)
                for (b = 1; b < NZ; b++) { ir[t] = r; jc[t] = xk + 2 + b; t++; }
        t += defect_structure(k, r, ir + t, jc + t);
    }
    return t == nlp->nnz_jac ? 0 : -1;
}

static int cb_jac_values(void *ctx, const double *w, double *v)
{
    sk_nlp *nlp = ctx;
    const int S = nlp->S;
    const sk_corridor *cor = nlp->cor;
    double t0 = tic(nlp);
    int k, j, hh, b, t = 0;
    ensure(nlp, w, 1);
    for (k = 0; k < nlp->N; k++) {
        if (cor) {
            for (j = (k == 0 ? 1 : 0); j < S; j++) {
                int pt = k * S + j;
                const double *Jp = nlp->Jpos + 12 * (S - 1) * k + 12 * (j - 1);
                for (hh = cor->hs_start[pt]; hh < cor->hs_start[pt + 1]; hh++) {
                    double an = cor->a[2 * hh], ae = cor->a[2 * hh + 1];
                    if (hs_no_row(cor, pt, j, hh)) continue;
                    v[t++] = an;
                    v[t++] = ae;
                    if (j > 0)
                        for (b = 0; b < NZ; b++) v[t++] = an * Jp[b] + ae * Jp[6 + b];
                }
            }
        }
        for (j = 1; j < S && nlp->nst; j++) {
            const double *Jn = nlp->Jnu + 18 * (S - 1) * k + 18 * (j - 1);
            for (hh = 0; hh < 3; hh++)
                for (b = 1; b < NZ; b++) v[t++] = Jn[6 * hh + b];
        }
        t += defect_values(nlp->Jx + SK_NLP_NX * SK_NLP_NX * k, v + t);
    }
    toc(nlp, t0);
    return all_finite(v, nlp->nnz_jac) ? 0 : -1;
}

static int cb_hess_structure(void *ctx, int *ir, int *jc)
{
    sk_nlp *nlp = ctx;
    int k, a, b, t = 0;
    for (k = 0; k < nlp->N; k++)
        for (a = 0; a < NZ; a++)
            for (b = 0; b <= a; b++) {
                ir[t] = SK_NLP_XI(k) + 2 + a;
                jc[t] = SK_NLP_XI(k) + 2 + b;
                t++;
            }
    return t == nlp->nnz_hess ? 0 : -1;
}

static int cb_hess_values(void *ctx, const double *w, double obj_factor,
                          const double *lambda, double *v)
{
    sk_nlp *nlp = ctx;
    const int S = nlp->S;
    const sk_corridor *cor = nlp->cor;
    double t0 = tic(nlp), sigma = obj_factor * nlp->set.weights.obj_scale;
    int k, j, hh, a, b, r, t = 0;
    if (nlp->store) ensure(nlp, w, 1);   /* usually a no-op: Ipopt asked for the
                                            Jacobian at this w already */
    for (k = 0; k < nlp->N; k++) {
        double lamX[6], H[36];
        r = nlp->row_start[k];
        for (a = 0; a < 6 * (S - 1); a++) nlp->seed[a] = 0.0;
        if (cor) {
            for (j = (k == 0 ? 1 : 0); j < S; j++) {
                int pt = k * S + j;
                for (hh = cor->hs_start[pt]; hh < cor->hs_start[pt + 1]; hh++) {
                    if (hs_no_row(cor, pt, j, hh)) continue;
                    if (j > 0) {
                        nlp->seed[6 * (j - 1)] += lambda[r] * cor->a[2 * hh];
                        nlp->seed[6 * (j - 1) + 1] += lambda[r] * cor->a[2 * hh + 1];
                    }
                    r++;
                }
            }
        }
        for (j = 1; j < S && nlp->nst; j++)
            for (a = 0; a < 3; a++) nlp->seed[6 * (j - 1) + 3 + a] = lambda[r++];
        /* defect rows x_{k+1} - Phi: the Lagrangian sees -lambda . Phi */
        for (a = 0; a < 6; a++) lamX[a] = -lambda[r + a];
        ivl_hessian(nlp, k, w + SK_NLP_XI(k), lamX, sigma, nlp->seed, H);
        for (a = 0; a < NZ; a++)
            for (b = 0; b <= a; b++) v[t++] = H[a * 6 + b];
    }
    toc(nlp, t0);
    return all_finite(v, nlp->nnz_hess) ? 0 : -1;
}

/* ---- build ------------------------------------------------------------------------- */

static double wrap_near(double ang, double ref)
{
    const double tp = 2.0 * SK_PI;
    return ang + tp * floor((ref - ang) / tp + 0.5);
}

void sk_nlp_straight_guess(const sk_nlp_setup *st, double *xg, double *ug)
{
    const int N = st->N;
    double dn = st->goal_north_m - st->x_start[0], de = st->goal_east_m - st->x_start[1];
    double L = sqrt(dn * dn + de * de);
    double U = st->t_max_s > 0.0 ? L / st->t_max_s : 0.0;
    double psi = L > 0.0 ? wrap_near(atan2(de, dn), st->x_start[2]) : st->x_start[2];
    double v = 0.0, XN[2] = { 0.0, 0.0 };
    int k, i;
    if (st->vessel && sk_vessel_steady_inputs(st->vessel, U, 0.0, &v, XN) != 0) {
        v = 0.0; XN[0] = XN[1] = 0.0;
    }
    for (k = 0; k <= N; k++) {
        double s = (double)k / N;
        double *x = xg + SK_NLP_NX * k;
        x[0] = st->x_start[0] + s * dn;
        x[1] = st->x_start[1] + s * de;
        x[2] = psi;
        x[3] = U; x[4] = v; x[5] = 0.0;
        if (k < N) { ug[SK_NLP_NU * k] = XN[0]; ug[SK_NLP_NU * k + 1] = XN[1]; }
    }
    for (i = 0; i < SK_NLP_NX; i++) xg[i] = st->x_start[i];
    xg[SK_NLP_NX * N + 3] = xg[SK_NLP_NX * N + 4] = xg[SK_NLP_NX * N + 5] = 0.0;
    if (st->goal_heading_set) xg[SK_NLP_NX * N + 2] = st->goal_psi_rad;
}

void sk_nlp_guess_points(const skerry_vessel_params *p, const double *xg, const double *ug,
                         int N, int S, double t_max_s, sk_vec2 *pts)
{
    double h = t_max_s / ((double)N * S);
    int k, j;
    for (k = 0; k < N; k++) {
        double X[6];
        int i;
        for (i = 0; i < SK_NLP_NX; i++) X[i] = xg[SK_NLP_NX * k + i];
        pts[k * S] = sk_v2(X[0], X[1]);
        for (j = 1; j < S; j++) {
            sk_vessel_rk4(p, X, ug + SK_NLP_NU * k, h, 1, X);
            pts[k * S + j] = sk_v2(X[0], X[1]);
        }
    }
    pts[N * S] = sk_v2(xg[SK_NLP_NX * N], xg[SK_NLP_NX * N + 1]);
}

skerry_status sk_nlp_build(const sk_nlp_setup *st, sk_arena *ar, sk_nlp **out,
                           skerry_nlp_problem *prob)
{
    sk_nlp *nlp;
    const skerry_vessel_params *vp;
    int N, S, k, j, i, r, t, nS;
    double *xg = NULL, *ug = NULL, u_lo;

    if (out) *out = NULL;
    if (!st || !ar || !out || !prob || !st->vessel) return SKERRY_E_ARG;
    vp = st->vessel;
    N = st->N;
    if (N < 1 || N > 1000000 || !(st->t_max_s > 0.0) || !isfinite(st->t_max_s))
        return SKERRY_E_ARG;
    if (!all_finite(st->x_start, 6) || !isfinite(st->goal_north_m)
        || !isfinite(st->goal_east_m) || (st->goal_heading_set && !isfinite(st->goal_psi_rad)))
        return SKERRY_E_ARG;
    if (!(st->weights.sigma_r_rad > 0.0) || !(st->weights.eps_power_W > 0.0)
        || !isfinite(st->weights.K_e) || !isfinite(st->weights.K_t_W)
        || !(st->weights.obj_scale > 0.0) || !isfinite(st->weights.obj_scale))
        return SKERRY_E_ARG;
    S = st->substeps > 0 ? st->substeps : sk_nlp_default_substeps(st->t_max_s, N);
    if (S > SK_NLP_MAX_SUBSTEPS) return SKERRY_E_ARG;
    if (st->corridor) {
        const sk_corridor *c = st->corridor;
        if (c->npts != N * S + 1 || !c->hs_start || c->hs_start[0] != 0
            || c->hs_start[c->npts] != c->nhs || (c->nhs > 0 && (!c->a || !c->b)))
            return SKERRY_E_ARG;
        for (i = 0; i < c->npts; i++)
            if (c->hs_start[i + 1] < c->hs_start[i]) return SKERRY_E_ARG;
        if (!all_finite(c->a, 2 * c->nhs) || !all_finite(c->b, c->nhs)) return SKERRY_E_ARG;
    }
    if ((st->x_guess && !all_finite(st->x_guess, SK_NLP_NX * (N + 1)))
        || (st->u_guess && !all_finite(st->u_guess, SK_NLP_NU * N)))
        return SKERRY_E_ARG;

    if (!isfinite(st->goal_u_mps) || (st->goal_u_mps != 0.0
        && (st->goal_u_mps < vp->u_min_mps || st->goal_u_mps > vp->u_max_mps)))
        return SKERRY_E_ARG;
    nlp = SK_NEWZ(ar, sk_nlp, 1);
    if (!nlp) return SKERRY_E_NOMEM;
    nlp->set = *st;
    /* headings are angles: the goal heading on the 2 pi branch nearest the guess's
       final heading (the warm start's, else the straight line's), so that 450, -270
       and 90 deg ask for the same turn and never an extra revolution */
    if (st->goal_heading_set) {
        double ref;
        if (st->x_guess) ref = st->x_guess[SK_NLP_NX * N + 2];
        else {
            double dn = st->goal_north_m - st->x_start[0], de = st->goal_east_m - st->x_start[1];
            ref = (dn != 0.0 || de != 0.0) ? wrap_near(atan2(de, dn), st->x_start[2])
                                           : st->x_start[2];
        }
        nlp->set.goal_psi_rad = wrap_near(st->goal_psi_rad, ref);
    }
    st = &nlp->set;
    nlp->vp = vp;
    nlp->cor = st->corridor;
    nlp->N = N;
    nlp->S = S;
    nlp->dt = st->t_max_s / N;
    nlp->h = nlp->dt / S;
    nlp->n = 8 * N + 6;
    nS = S - 1 > 0 ? S - 1 : 0;
    nlp->nst = st->substep_state_rows > 0 && nS > 0 ? 3 : 0;

    /* (sk_nlp_bytes at the end of this file mirrors these allocations: change both) */
    nlp->row_start = SK_NEW(ar, int, N + 1);
    nlp->jac_start = SK_NEW(ar, int, N + 1);
    if (!nlp->row_start || !nlp->jac_start) return SKERRY_E_NOMEM;
    r = 0; t = 0;
    for (k = 0; k < N; k++) {
        nlp->row_start[k] = r;
        nlp->jac_start[k] = t;
        for (j = (k == 0 ? 1 : 0); j < S; j++) {
            int nh = cor_nh(nlp, k * S + j, j);
            r += nh;
            t += nh * (j == 0 ? 2 : 8);
        }
        r += nlp->nst * nS;
        t += nlp->nst * nS * 5;
        r += 6;
        t += DEFECT_NNZ;
    }
    nlp->row_start[N] = r;
    nlp->jac_start[N] = t;
    nlp->m = r;
    nlp->nnz_jac = t;
    nlp->nnz_hess = 21 * N;
    nlp->m_dyn = 6 * N + 11 + (st->goal_heading_set ? 1 : 0);
    nlp->nnz_dyn = 6 + DEFECT_NNZ * N + 5 + (st->goal_heading_set ? 1 : 0);

    nlp->w_l = SK_NEW(ar, double, nlp->n);
    nlp->w_u = SK_NEW(ar, double, nlp->n);
    nlp->w0 = SK_NEW(ar, double, nlp->n);
    nlp->z_val = SK_NEW(ar, double, 8 * N);
    nlp->z_tan = SK_NEW(ar, double, 8 * N);
    nlp->val_k = SK_NEWZ(ar, unsigned char, N);
    nlp->tan_k = SK_NEWZ(ar, unsigned char, N);
    nlp->g_l = SK_NEW(ar, double, nlp->m);
    nlp->g_u = SK_NEW(ar, double, nlp->m);
    nlp->xend = SK_NEW(ar, double, SK_NLP_NX * N);
    nlp->q = SK_NEW(ar, double, N);
    nlp->en = SK_NEW(ar, double, N);
    nlp->pos = SK_NEW(ar, double, 2 * nS * N + 1);
    nlp->Jx = SK_NEW(ar, double, SK_NLP_NX * SK_NLP_NX * N);
    nlp->Jq = SK_NEW(ar, double, SK_NLP_NX * N);
    nlp->Jpos = SK_NEW(ar, double, 12 * nS * N + 1);
    nlp->nu = SK_NEW(ar, double, 3 * nS * N + 1);
    nlp->Jnu = SK_NEW(ar, double, 18 * nS * N + 1);
    nlp->st = SK_NEW(ar, double, SK_ST * 4 * S);
    nlp->seed = SK_NEW(ar, double, 6 * nS + 1);
    nlp->spos = SK_NEW(ar, double, 2 * nS + 1);
    nlp->sJpos = SK_NEW(ar, double, 12 * nS + 1);
    nlp->snu = SK_NEW(ar, double, 3 * nS + 1);
    nlp->sJnu = SK_NEW(ar, double, 18 * nS + 1);
    if (!nlp->w_l || !nlp->w_u || !nlp->w0 || !nlp->z_val || !nlp->z_tan
        || !nlp->val_k || !nlp->tan_k || !nlp->g_l
        || !nlp->g_u || !nlp->xend || !nlp->q || !nlp->en || !nlp->pos || !nlp->Jx
        || !nlp->Jq || !nlp->Jpos || !nlp->st || !nlp->seed
        || !nlp->spos || !nlp->sJpos || !nlp->nu || !nlp->Jnu || !nlp->snu || !nlp->sJnu)
        return SKERRY_E_NOMEM;
    /* optional stage cache for the Hessian (see nlp.h: stage_cache) */
    if (st->stage_cache >= 0) {
        size_t need = sk_nlp_stage_cache_bytes(N, S);
        if (st->stage_cache > 0 || sk_arena_free_bytes(ar) >= 2 * need + 4096) {
            nlp->store = SK_NEW(ar, double, (size_t)N * 4 * S * SK_ST);
            if (!nlp->store) return SKERRY_E_NOMEM;
        }
    }
    memset(nlp->Jq, 0, sizeof(double) * SK_NLP_NX * (size_t)N);
    memset(nlp->Jpos, 0, sizeof(double) * (12 * (size_t)nS * (size_t)N + 1));
    memset(nlp->Jnu, 0, sizeof(double) * (18 * (size_t)nS * (size_t)N + 1));

    /* variable bounds */
    for (k = 0; k <= N; k++) {
        double *l = nlp->w_l + SK_NLP_XI(k), *u = nlp->w_u + SK_NLP_XI(k);
        for (i = 0; i < 3; i++) { l[i] = -SK_NLP_INF; u[i] = SK_NLP_INF; }
        l[3] = vp->u_min_mps; u[3] = vp->u_max_mps;
        l[4] = -vp->v_max_mps; u[4] = vp->v_max_mps;
        l[5] = -vp->r_max_radps; u[5] = vp->r_max_radps;
        if (k < N) {
            l[6] = vp->X_min_N; u[6] = vp->X_max_N;
            l[7] = vp->N_min_Nm; u[7] = vp->N_max_Nm;
        }
    }
    /* with the state rows, u >= u_min + SK_NLP_U_BACKOFF at the interior nodes and
       the substep points (nlp.h) */
    u_lo = vp->u_min_mps;
    if (nlp->nst && u_lo + SK_NLP_U_BACKOFF_MPS < vp->u_max_mps) {
        u_lo += SK_NLP_U_BACKOFF_MPS;
        for (k = 1; k < N; k++) nlp->w_l[SK_NLP_XI(k) + 3] = u_lo;
    }
    nlp->u_lo = u_lo;
    for (i = 0; i < 6; i++) nlp->w_l[i] = nlp->w_u[i] = st->x_start[i];
    {
        double *l = nlp->w_l + SK_NLP_XI(N), *u = nlp->w_u + SK_NLP_XI(N);
        l[0] = u[0] = st->goal_north_m;
        l[1] = u[1] = st->goal_east_m;
        if (st->goal_heading_set) l[2] = u[2] = st->goal_psi_rad;
        for (i = 3; i < 6; i++) l[i] = u[i] = 0.0;
        l[3] = u[3] = st->goal_u_mps;    /* arrival surge speed (0: at rest) */
    }
    /* constraint bounds */
    for (k = 0; k < N; k++) {
        if (sk_budget_poll(ar->budget, "the NLP set-up")) return SKERRY_E_BUDGET;
        r = nlp->row_start[k];
        for (j = (k == 0 ? 1 : 0); j < S; j++) {
            int pt = k * S + j, hh;
            if (!nlp->cor) continue;
            for (hh = nlp->cor->hs_start[pt]; hh < nlp->cor->hs_start[pt + 1]; hh++) {
                const double *ah = nlp->cor->a + 2 * hh;
                double bh = nlp->cor->b[hh];
                if (hs_is_bound(nlp->cor, pt, j, hh)) {
                    /* a . p <= b with a = +-e_i: p_i <= b or p_i >= -b */
                    int v = SK_NLP_XI(k) + (ah[0] != 0.0 ? 0 : 1);
                    double sgn = ah[0] != 0.0 ? ah[0] : ah[1];
                    if (sgn > 0.0) { if (bh < nlp->w_u[v]) nlp->w_u[v] = bh; }
                    else if (-bh > nlp->w_l[v]) nlp->w_l[v] = -bh;
                    continue;
                }
                if (hs_no_row(nlp->cor, pt, j, hh)) continue;   /* implied */
                nlp->g_l[r] = -SK_NLP_INF;
                nlp->g_u[r] = bh;
                r++;
            }
        }
        for (j = 1; j < S && nlp->nst; j++, r += 3) {
            nlp->g_l[r] = u_lo;                 nlp->g_u[r] = vp->u_max_mps;
            nlp->g_l[r + 1] = -vp->v_max_mps;   nlp->g_u[r + 1] = vp->v_max_mps;
            nlp->g_l[r + 2] = -vp->r_max_radps; nlp->g_u[r + 2] = vp->r_max_radps;
        }
        for (i = 0; i < 6; i++, r++) nlp->g_l[r] = nlp->g_u[r] = 0.0;
    }
    /* initial guess */
    if (st->x_guess && st->u_guess) {
        for (k = 0; k <= N; k++) {
            for (i = 0; i < SK_NLP_NX; i++)
                nlp->w0[SK_NLP_XI(k) + i] = st->x_guess[SK_NLP_NX * k + i];
            if (k < N) {
                nlp->w0[SK_NLP_UI(k)] = st->u_guess[SK_NLP_NU * k];
                nlp->w0[SK_NLP_UI(k) + 1] = st->u_guess[SK_NLP_NU * k + 1];
            }
        }
    } else {
        size_t mk = sk_arena_mark(ar);
        xg = SK_NEW(ar, double, SK_NLP_NX * (N + 1));
        ug = SK_NEW(ar, double, SK_NLP_NU * N);
        if (!xg || !ug) return SKERRY_E_NOMEM;
        sk_nlp_straight_guess(st, xg, ug);
        for (k = 0; k <= N; k++) {
            for (i = 0; i < SK_NLP_NX; i++) nlp->w0[SK_NLP_XI(k) + i] = xg[SK_NLP_NX * k + i];
            if (k < N) {
                nlp->w0[SK_NLP_UI(k)] = ug[SK_NLP_NU * k];
                nlp->w0[SK_NLP_UI(k) + 1] = ug[SK_NLP_NU * k + 1];
            }
        }
        sk_arena_reset(ar, mk);
    }
    /* fixed variables take their fixed values */
    for (i = 0; i < nlp->n; i++)
        if (nlp->w_l[i] == nlp->w_u[i]) nlp->w0[i] = nlp->w_l[i];

    memset(prob, 0, sizeof *prob);
    prob->n = nlp->n;
    prob->m = nlp->m;
    prob->nnz_jac = nlp->nnz_jac;
    prob->nnz_hess = nlp->nnz_hess;
    prob->w_l = nlp->w_l; prob->w_u = nlp->w_u;
    prob->g_l = nlp->g_l; prob->g_u = nlp->g_u;
    prob->w0 = nlp->w0;
    prob->ctx = nlp;
    prob->f = cb_f;
    prob->grad_f = cb_grad;
    prob->g = cb_g;
    prob->jac_structure = cb_jac_structure;
    prob->jac_values = cb_jac_values;
    prob->hess_structure = cb_hess_structure;
    prob->hess_values = cb_hess_values;
    prob->on_iteration = NULL;
    /* stage structure: x_k at 8k, u_k after it; the defect rows of interval k are the
       last 6 rows of its block (corridor rows first, see the layout in nlp.h) */
    nlp->stage_x = SK_NEW(ar, int, N + 1);
    nlp->stage_dyn = SK_NEW(ar, int, N);
    if (!nlp->stage_x || !nlp->stage_dyn) return SKERRY_E_NOMEM;
    for (k = 0; k <= N; k++) nlp->stage_x[k] = SK_NLP_XI(k);
    for (k = 0; k < N; k++) nlp->stage_dyn[k] = nlp->row_start[k + 1] - 6;
    nlp->stages.N = N;
    nlp->stages.nx = SK_NLP_NX;
    nlp->stages.nu = SK_NLP_NU;
    nlp->stages.x_start = nlp->stage_x;
    nlp->stages.dyn_row = nlp->stage_dyn;
    prob->stages = &nlp->stages;
    *out = nlp;
    return SKERRY_OK;
}

/* ---- dynamics residual for the projection -------------------------------------------- */

int sk_nlp_dyn_m(const sk_nlp *nlp) { return nlp->m_dyn; }
int sk_nlp_dyn_nnz(const sk_nlp *nlp) { return nlp->nnz_dyn; }

void sk_nlp_dyn_structure(const sk_nlp *nlp, int *ir, int *jc)
{
    const int N = nlp->N;
    int k, i, t = 0, xN = SK_NLP_XI(N);
    for (i = 0; i < 6; i++) { ir[t] = i; jc[t] = i; t++; }
    for (k = 0; k < N; k++) t += defect_structure(k, 6 + 6 * k, ir + t, jc + t);
    for (i = 0; i < 2; i++) { ir[t] = 6 + 6 * N + i; jc[t] = xN + i; t++; }
    for (i = 0; i < 3; i++) { ir[t] = 6 + 6 * N + 2 + i; jc[t] = xN + 3 + i; t++; }
    if (nlp->set.goal_heading_set) { ir[t] = 6 + 6 * N + 5; jc[t] = xN + 2; t++; }
}

int sk_nlp_eval_dynamics(sk_nlp *nlp, const double *w, double *c, double *jv)
{
    const int N = nlp->N;
    const sk_nlp_setup *st = &nlp->set;
    const double *xN = w + SK_NLP_XI(N);
    int k, i, t = 0;
    ensure(nlp, w, jv != NULL);
    if (c) {
        for (i = 0; i < 6; i++) c[i] = w[i] - st->x_start[i];
        for (k = 0; k < N; k++)
            for (i = 0; i < 6; i++)
                c[6 + 6 * k + i] = w[SK_NLP_XI(k + 1) + i] - nlp->xend[SK_NLP_NX * k + i];
        c[6 + 6 * N] = xN[0] - st->goal_north_m;
        c[6 + 6 * N + 1] = xN[1] - st->goal_east_m;
        for (i = 0; i < 3; i++) c[6 + 6 * N + 2 + i] = xN[3 + i];
        c[6 + 6 * N + 2] -= st->goal_u_mps;
        if (st->goal_heading_set) c[6 + 6 * N + 5] = xN[2] - st->goal_psi_rad;
        if (!all_finite(c, nlp->m_dyn)) return -1;
    }
    if (jv) {
        for (i = 0; i < 6; i++) jv[t++] = 1.0;
        for (k = 0; k < N; k++) t += defect_values(nlp->Jx + SK_NLP_NX * SK_NLP_NX * k, jv + t);
        for (i = 0; i < 5; i++) jv[t++] = 1.0;
        if (st->goal_heading_set) jv[t++] = 1.0;
        if (!all_finite(jv, nlp->nnz_dyn)) return -1;
    }
    return 0;
}

/* ---- report ---------------------------------------------------------------------------- */

int sk_nlp_evaluate(sk_nlp *nlp, const double *w, sk_nlp_report *rep)
{
    const int N = nlp->N, S = nlp->S;
    const sk_corridor *cor = nlp->cor;
    const double *xN = w + SK_NLP_XI(N);
    double cost = 0.0, en = 0.0, md = 0.0, mc = 0.0, mb = 0.0, dn, de;
    int k, i, j, hh;
    if (!rep || !w) return -1;
    memset(rep, 0, sizeof *rep);
    if (!all_finite(w, nlp->n)) return -1;
    ensure(nlp, w, 0);
    for (k = 0; k < N; k++) {
        cost += nlp->q[k];
        en += nlp->en[k];
        for (i = 0; i < 6; i++) {
            double d = fabs(w[SK_NLP_XI(k + 1) + i] - nlp->xend[SK_NLP_NX * k + i]);
            if (d > md) md = d;
        }
        if (cor) {
            for (j = 0; j < S; j++) {
                int pt = k * S + j;
                double pn, pe;
                if (j == 0) { pn = w[SK_NLP_XI(k)]; pe = w[SK_NLP_XI(k) + 1]; }
                else {
                    pn = nlp->pos[2 * (S - 1) * k + 2 * (j - 1)];
                    pe = nlp->pos[2 * (S - 1) * k + 2 * (j - 1) + 1];
                }
                for (hh = cor->hs_start[pt]; hh < cor->hs_start[pt + 1]; hh++) {
                    double viol = cor->a[2 * hh] * pn + cor->a[2 * hh + 1] * pe - cor->b[hh];
                    if (viol > mc) mc = viol;
                }
            }
        }
    }
    for (i = 0; i < nlp->n; i++) {
        double vl = nlp->w_l[i] - w[i], vu = w[i] - nlp->w_u[i];
        if (vl > mb) mb = vl;
        if (vu > mb) mb = vu;
    }
    for (k = 0; k < N && nlp->nst; k++)
        for (j = 1; j < S; j++) {
            const double *nu = nlp->nu + 3 * (S - 1) * k + 3 * (j - 1);
            const double lo[3] = { nlp->u_lo, -nlp->vp->v_max_mps, -nlp->vp->r_max_radps };
            const double hi[3] = { nlp->vp->u_max_mps, nlp->vp->v_max_mps, nlp->vp->r_max_radps };
            for (i = 0; i < 3; i++) {
                if (lo[i] - nu[i] > mb) mb = lo[i] - nu[i];
                if (nu[i] - hi[i] > mb) mb = nu[i] - hi[i];
            }
        }
    dn = xN[0] - nlp->set.goal_north_m;
    de = xN[1] - nlp->set.goal_east_m;
    rep->cost = cost;
    rep->objective = nlp->set.weights.obj_scale * cost;
    rep->energy_J = en;
    rep->max_defect = md;
    rep->max_corridor_violation_m = mc;
    rep->max_bound_violation = mb;
    rep->goal_error_m = sqrt(dn * dn + de * de);
    rep->final_speed_mps = sqrt(xN[3] * xN[3] + xN[4] * xN[4] + xN[5] * xN[5]);
    return 0;
}

size_t sk_nlp_bytes(size_t N, size_t NS, size_t S_max, size_t m)
{
    size_t n = 8 * N + 6, D = sizeof(double), I = sizeof(int), nS = S_max > 0 ? S_max - 1 : 0;
    size_t b = sk_arena_block(sizeof(sk_nlp));
    b += 2 * sk_arena_block(I * (N + 1));                      /* row_start, jac_start */
    b += 3 * sk_arena_block(D * n);                            /* w_l, w_u, w0 */
    b += 2 * sk_arena_block(D * 8 * N) + 2 * sk_arena_block(N); /* z_val, z_tan; flags */
    b += 2 * sk_arena_block(D * m);                            /* g_l, g_u */
    b += sk_arena_block(D * SK_NLP_NX * N) + 2 * sk_arena_block(D * N); /* xend; q, en */
    b += sk_arena_block(D * (2 * NS + 1));                     /* pos: 2 (S-1) N + 1 */
    b += sk_arena_block(D * SK_NLP_NX * SK_NLP_NX * N) +
         sk_arena_block(D * SK_NLP_NX * N);                    /* Jx, Jq */
    b += sk_arena_block(D * (12 * NS + 1));                    /* Jpos */
    b += sk_arena_block(D * (3 * NS + 1)) + sk_arena_block(D * (18 * NS + 1)); /* nu, Jnu */
    b += sk_arena_block(D * SK_ST * 4 * S_max);                /* st */
    b += sk_arena_block(D * (6 * nS + 1)) + sk_arena_block(D * (2 * nS + 1)) +
         sk_arena_block(D * (12 * nS + 1));                    /* seed, spos, sJpos */
    b += sk_arena_block(D * (3 * nS + 1)) + sk_arena_block(D * (18 * nS + 1)); /* snu, sJnu */
    b += sk_arena_block(D * 4 * NS * SK_ST);                   /* the stage cache */
    b += sk_arena_block(D * SK_NLP_NX * (N + 1)) +
         sk_arena_block(D * SK_NLP_NU * N);                    /* guess */
    b += sk_arena_block(I * (N + 1)) + sk_arena_block(I * N);  /* stage_x, stage_dyn */
    return b;
}
