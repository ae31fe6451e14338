/* SPDX-License-Identifier: BSD-3-Clause */
/* 3-DOF vessel model as data, its derivatives, built-in profiles and the vessel file
 * parser. See vessel.h for the model equations. */
#include "vessel.h"
#include "common.h"
#include "numparse.h"
#include "text.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- small helpers ------------------------------------------------------------ */

/* smooth |a| = sqrt(a^2 + e^2) with first and second derivative */
static double sabs(double a, double e, double *d1, double *d2)
{
    double s = sqrt(a * a + e * e);
    if (d1) *d1 = a / s;
    if (d2) *d2 = (e * e) / (s * s * s);
    return s;
}

static int mat_zero(const double *E)
{
    return E[0] == 0.0 && E[1] == 0.0 && E[2] == 0.0 && E[3] == 0.0 && E[4] == 0.0
        && E[5] == 0.0 && E[6] == 0.0 && E[7] == 0.0 && E[8] == 0.0;
}

/* g(nu) = C(nu) nu + D(nu) nu and, if J != NULL, dg/dnu (3x3 row-major). */
static void g_eval(const skerry_vessel_params *p, const double nu[3], double g[3],
                   double J[9])
{
    const double *M = p->M;
    double u = nu[0], v = nu[1], r = nu[2];
    double p1 = M[0] * u + M[1] * v + M[2] * r;      /* surge momentum */
    double p2 = M[3] * u + M[4] * v + M[5] * r;      /* sway momentum */
    double Dm[9];
    double phi[6], dphi[6];
    int i, j, k;

    g[0] = -r * p2;
    g[1] = r * p1;
    g[2] = u * p2 - v * p1;
    if (J) {
        for (j = 0; j < 3; j++) {
            J[0 * 3 + j] = -r * M[3 + j];
            J[1 * 3 + j] = r * M[0 + j];
            J[2 * 3 + j] = u * M[3 + j] - v * M[0 + j];
        }
        J[0 * 3 + 2] += -p2;
        J[1 * 3 + 2] += p1;
        J[2 * 3 + 0] += p2;
        J[2 * 3 + 1] += -p1;
    }
    /* scale factors of the six nonlinear damping matrices */
    for (k = 0; k < 3; k++) {
        phi[k] = sabs(nu[k], p->eps_abs_mps, &dphi[k], NULL);
        phi[3 + k] = nu[k] * nu[k];
        dphi[3 + k] = 2.0 * nu[k];
    }
    /* Dm = D_lin + sum_k (phi_k D_abs[k] + phi_{3+k} D_sq[k]), in that order per entry. A
       zero matrix adds exactly +0 (phi >= 0) and is skipped: the built-in profiles have
       one nonzero matrix per k, so this halves the work and keeps every bit. */
    for (i = 0; i < 9; i++) Dm[i] = p->D_lin[i];
    for (k = 0; k < 3; k++) {
        const double *A = p->D_abs[k], *B = p->D_sq[k];
        int za = mat_zero(A), zb = mat_zero(B);
        if (za && zb) continue;
        if (zb) for (i = 0; i < 9; i++) Dm[i] += phi[k] * A[i];
        else if (za) for (i = 0; i < 9; i++) Dm[i] += phi[3 + k] * B[i];
        else for (i = 0; i < 9; i++) Dm[i] += phi[k] * A[i] + phi[3 + k] * B[i];
    }
    for (i = 0; i < 3; i++) {
        g[i] += Dm[i * 3 + 0] * u + Dm[i * 3 + 1] * v + Dm[i * 3 + 2] * r;
        if (J) {
            for (j = 0; j < 3; j++) J[i * 3 + j] += Dm[i * 3 + j];
        }
    }
    if (J) {
        /* d/dnu_k of phi_k(nu_k) E_k nu adds dphi_k (E_k nu) in column k */
        for (k = 0; k < 6; k++) {
            const double *E = k < 3 ? p->D_abs[k] : p->D_sq[k - 3];
            int col = k % 3;
            if (mat_zero(E)) continue;
            for (i = 0; i < 3; i++) {
                double En = E[i * 3 + 0] * u + E[i * 3 + 1] * v + E[i * 3 + 2] * r;
                J[i * 3 + col] += dphi[k] * En;
            }
        }
    }
}

/* sum_i mu_i d^2 g_i / dnu^2 (3x3 symmetric) */
static void g_hess(const skerry_vessel_params *p, const double nu[3], const double mu[3],
                   double H[9])
{
    const double *M = p->M;
    double dphi[6], ddphi[6];
    int i, j, k;
    /* Coriolis: g0 = -r p2, g1 = r p1, g2 = u p2 - v p1 with p = M nu linear, so
       mu . d2(C nu) = sym(e_r (mu1 M0 - mu0 M1) + e_u mu2 M1 - e_v mu2 M0), where
       M0, M1 are the first two rows of M and sym(a b^T) = a b^T + b a^T. */
    {
        double rr[3], ru[3], rv[3];
        for (j = 0; j < 3; j++) {
            rr[j] = mu[1] * M[j] - mu[0] * M[3 + j];   /* row of e_r */
            ru[j] = mu[2] * M[3 + j];                  /* row of e_u */
            rv[j] = -mu[2] * M[j];                     /* row of e_v */
        }
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                H[i * 3 + j] = (i == 2 ? rr[j] : 0.0) + (j == 2 ? rr[i] : 0.0)
                             + (i == 0 ? ru[j] : 0.0) + (j == 0 ? ru[i] : 0.0)
                             + (i == 1 ? rv[j] : 0.0) + (j == 1 ? rv[i] : 0.0);
    }
    for (k = 0; k < 3; k++) {
        (void)sabs(nu[k], p->eps_abs_mps, &dphi[k], &ddphi[k]);
        dphi[3 + k] = 2.0 * nu[k];
        ddphi[3 + k] = 2.0;
    }
    /* damping: d2/dnu_j dnu_l [phi_k(nu_k) (E_k nu)_i]
       = phi'' d_jk d_lk (E_k nu)_i + phi' (d_jk E_k[i][l] + d_lk E_k[i][j]) */
    for (k = 0; k < 6; k++) {
        const double *E = k < 3 ? p->D_abs[k] : p->D_sq[k - 3];
        int c = k % 3;
        double wE[3];   /* sum_i mu_i E[i][l] */
        double wEn = 0.0;
        if (mat_zero(E)) continue;
        for (j = 0; j < 3; j++) {
            wE[j] = mu[0] * E[0 * 3 + j] + mu[1] * E[1 * 3 + j] + mu[2] * E[2 * 3 + j];
            wEn += wE[j] * nu[j];
        }
        H[c * 3 + c] += ddphi[k] * wEn;
        for (j = 0; j < 3; j++) {
            H[c * 3 + j] += dphi[k] * wE[j];
            H[j * 3 + c] += dphi[k] * wE[j];
        }
    }
}

/* ---- model evaluation ---------------------------------------------------------- */

void sk_vessel_nudot(const skerry_vessel_params *p, const double nu[3],
                     const double XN[2], double nudot[3])
{
    double g[3], t[3];
    int i;
    g_eval(p, nu, g, NULL);
    t[0] = XN[0] - g[0];
    t[1] = -g[1];
    t[2] = XN[1] - g[2];
    for (i = 0; i < 3; i++)
        nudot[i] = p->Minv[i * 3 + 0] * t[0] + p->Minv[i * 3 + 1] * t[1]
                 + p->Minv[i * 3 + 2] * t[2];
}

void sk_vessel_nudot_jac(const skerry_vessel_params *p, const double nu[3],
                         const double XN[2], double nudot[3], double J[15])
{
    double g[3], Jg[9], t[3];
    int i, j;
    g_eval(p, nu, g, Jg);
    t[0] = XN[0] - g[0];
    t[1] = -g[1];
    t[2] = XN[1] - g[2];
    for (i = 0; i < 3; i++) {
        const double *Mi = p->Minv + i * 3;
        nudot[i] = Mi[0] * t[0] + Mi[1] * t[1] + Mi[2] * t[2];
        for (j = 0; j < 3; j++)
            J[i * 5 + j] = -(Mi[0] * Jg[0 * 3 + j] + Mi[1] * Jg[1 * 3 + j]
                             + Mi[2] * Jg[2 * 3 + j]);
        J[i * 5 + 3] = Mi[0];   /* d/dX: tau_0 */
        J[i * 5 + 4] = Mi[2];   /* d/dN: tau_2 */
    }
}

void sk_vessel_nudot_hess(const skerry_vessel_params *p, const double nu[3],
                          const double lam[3], double H[9])
{
    double mu[3];
    int i;
    /* lam . Minv (tau - g) -> -(Minv^T lam) . g */
    for (i = 0; i < 3; i++)
        mu[i] = -(p->Minv[0 * 3 + i] * lam[0] + p->Minv[1 * 3 + i] * lam[1]
                  + p->Minv[2 * 3 + i] * lam[2]);
    g_hess(p, nu, mu, H);
}

void sk_vessel_rhs(const skerry_vessel_params *p, const double x[6], const double XN[2],
                   double xdot[6])
{
    double c = cos(x[2]), s = sin(x[2]);
    xdot[0] = x[3] * c - x[4] * s;
    xdot[1] = x[3] * s + x[4] * c;
    xdot[2] = x[5];
    sk_vessel_nudot(p, x + 3, XN, xdot + 3);
}

void sk_vessel_rhs_jac(const skerry_vessel_params *p, const double x[6],
                       const double XN[2], double xdot[6], double J[48])
{
    double c = cos(x[2]), s = sin(x[2]);
    double Jn[15];
    int i, j;
    for (i = 0; i < 48; i++) J[i] = 0.0;
    xdot[0] = x[3] * c - x[4] * s;
    xdot[1] = x[3] * s + x[4] * c;
    xdot[2] = x[5];
    J[0 * 8 + 2] = -x[3] * s - x[4] * c;
    J[0 * 8 + 3] = c;
    J[0 * 8 + 4] = -s;
    J[1 * 8 + 2] = x[3] * c - x[4] * s;
    J[1 * 8 + 3] = s;
    J[1 * 8 + 4] = c;
    J[2 * 8 + 5] = 1.0;
    sk_vessel_nudot_jac(p, x + 3, XN, xdot + 3, Jn);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 5; j++) J[(3 + i) * 8 + 3 + j] = Jn[i * 5 + j];
}

void sk_vessel_rhs_hess(const skerry_vessel_params *p, const double x[6],
                        const double XN[2], const double lam[6], double H[64])
{
    double c = cos(x[2]), s = sin(x[2]);
    double u = x[3], v = x[4];
    double Hn[9];
    int i, j;
    (void)XN;
    for (i = 0; i < 64; i++) H[i] = 0.0;
    /* north' = u c - v s, east' = u s + v c */
    H[2 * 8 + 2] = lam[0] * (-u * c + v * s) + lam[1] * (-u * s - v * c);
    H[2 * 8 + 3] = H[3 * 8 + 2] = lam[0] * (-s) + lam[1] * c;
    H[2 * 8 + 4] = H[4 * 8 + 2] = lam[0] * (-c) + lam[1] * (-s);
    sk_vessel_nudot_hess(p, x + 3, lam + 3, Hn);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) H[(3 + i) * 8 + 3 + j] += Hn[i * 3 + j];
}

void sk_vessel_rk4(const skerry_vessel_params *p, const double x[6], const double XN[2],
                   double h_s, int steps, double x_out[6])
{
    double X[6], Y[6], k1[6], k2[6], k3[6], k4[6];
    double h = steps > 0 ? h_s / steps : 0.0;
    int s, i;
    for (i = 0; i < 6; i++) X[i] = x[i];
    for (s = 0; s < steps; s++) {
        sk_vessel_rhs(p, X, XN, k1);
        for (i = 0; i < 6; i++) Y[i] = X[i] + 0.5 * h * k1[i];
        sk_vessel_rhs(p, Y, XN, k2);
        for (i = 0; i < 6; i++) Y[i] = X[i] + 0.5 * h * k2[i];
        sk_vessel_rhs(p, Y, XN, k3);
        for (i = 0; i < 6; i++) Y[i] = X[i] + h * k3[i];
        sk_vessel_rhs(p, Y, XN, k4);
        for (i = 0; i < 6; i++) X[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    for (i = 0; i < 6; i++) x_out[i] = X[i];
}

int sk_vessel_steady_inputs(const skerry_vessel_params *p, double u, double r,
                            double *v, double XN[2])
{
    /* nu_dot = 0  <=>  tau = g(nu): g_1(u, v, r) = 0 fixes v (1-D Newton with
       backtracking), then X = g_0, N = g_2. */
    double nu[3], g[3], J[9];
    double vv = 0.0, res, scale;
    int it, ls;
    if (!p || !v || !XN || !isfinite(u) || !isfinite(r)) return -1;
    nu[0] = u; nu[1] = vv; nu[2] = r;
    g_eval(p, nu, g, J);
    res = g[1];
    scale = 1.0 + fabs(p->M[0] * u * r) + fabs(p->M[4]) + fabs(p->D_lin[4]);
    for (it = 0; it < 100 && fabs(res) > 1e-10 * scale; it++) {
        double step, vn = vv, rn = res;
        if (!(fabs(J[4]) > 0.0)) return -1;
        step = -res / J[4];
        for (ls = 0; ls < 40; ls++) {
            vn = vv + step;
            nu[1] = vn;
            g_eval(p, nu, g, NULL);
            rn = g[1];
            if (fabs(rn) < fabs(res)) break;
            step *= 0.5;
        }
        if (ls == 40) return -1;
        vv = vn;
        nu[1] = vv;
        g_eval(p, nu, g, J);
        res = g[1];
    }
    if (!(fabs(res) <= 1e-10 * scale) || !isfinite(vv)) return -1;
    *v = vv;
    XN[0] = g[0];
    XN[1] = g[2];
    return 0;
}

int sk_vessel_prepare(skerry_vessel_params *p)
{
    const double *M = p->M;
    double det, scale = 0.0, m2;
    double *I = p->Minv;
    int i;
    for (i = 0; i < 9; i++) {
        I[i] = 0.0;
        if (!isfinite(M[i])) return -1;
        if (fabs(M[i]) > scale) scale = fabs(M[i]);
    }
    if (!(scale > 0.0)) return -1;
    if (fabs(M[1] - M[3]) > 1e-12 * scale || fabs(M[2] - M[6]) > 1e-12 * scale
        || fabs(M[5] - M[7]) > 1e-12 * scale)
        return -1;
    /* positive definite: leading principal minors */
    m2 = M[0] * M[4] - M[1] * M[3];
    det = M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6])
        + M[2] * (M[3] * M[7] - M[4] * M[6]);
    if (!(M[0] > 0.0) || !(m2 > 0.0) || !(det > 0.0)) return -1;
    I[0] = (M[4] * M[8] - M[5] * M[7]) / det;
    I[1] = (M[2] * M[7] - M[1] * M[8]) / det;
    I[2] = (M[1] * M[5] - M[2] * M[4]) / det;
    I[3] = (M[5] * M[6] - M[3] * M[8]) / det;
    I[4] = (M[0] * M[8] - M[2] * M[6]) / det;
    I[5] = (M[2] * M[3] - M[0] * M[5]) / det;
    I[6] = (M[3] * M[7] - M[4] * M[6]) / det;
    I[7] = (M[1] * M[6] - M[0] * M[7]) / det;
    I[8] = (M[0] * M[4] - M[1] * M[3]) / det;
    return 0;
}

/* ---- built-in profiles ----------------------------------------------------------- */

static void set_name(skerry_vessel_params *p, const char *s)
{
    size_t i;
    for (i = 0; i + 1 < sizeof p->name && s[i]; i++) p->name[i] = s[i];
    p->name[i] = '\0';
}

void skerry_vessel_telemetron(skerry_vessel_params *p)
{
    if (!p) return;
    memset(p, 0, sizeof *p);
    set_name(p, "telemetron");
    p->M[0] = 3980.0; p->M[4] = 3980.0; p->M[8] = 19703.0;
    p->D_lin[0] = 50.0; p->D_lin[4] = 200.0; p->D_lin[8] = 1281.0;
    p->D_abs[0][0] = 135.0;      /* d11 = 50 + 135 |u| */
    p->D_abs[1][4] = 2000.0;     /* d22 = 200 + 2000 |v| */
    p->D_sq[2][8] = 3224.0;      /* d33 = 1281 + 3224 r^2 */
    p->X_min_N = -6550.0; p->X_max_N = 13100.0;
    p->N_min_Nm = -2580.0; p->N_max_Nm = 2580.0;
    p->u_min_mps = 0.0; p->u_max_mps = 10.0; p->v_max_mps = 5.0;
    p->r_max_radps = 15.0 * SK_PI / 180.0;
    p->length_m = 8.45; p->beam_m = 2.71;
    p->eps_abs_mps = 0.01;
    (void)sk_vessel_prepare(p);
}

/* An illustrative milliAmpere-like passenger ferry (5 m x 2.8 m, about 2 t with
   added mass). The numbers are plausible, NOT identified from data: they exist to
   exercise off-diagonal inertia (sway-yaw added mass m23 = m32) and coupled damping
   (off-diagonal sway-yaw entries in D_lin, D_abs[v] and D_sq[r]). */
void skerry_vessel_ferry(skerry_vessel_params *p)
{
    if (!p) return;
    memset(p, 0, sizeof *p);
    set_name(p, "ferry");
    p->M[0] = 2390.0;
    p->M[4] = 2983.0; p->M[5] = 215.0;
    p->M[7] = 215.0;  p->M[8] = 3466.0;
    p->D_lin[0] = 80.0;
    p->D_lin[4] = 160.0; p->D_lin[5] = 30.0;
    p->D_lin[7] = 30.0;  p->D_lin[8] = 420.0;
    p->D_abs[0][0] = 190.0;
    p->D_abs[1][4] = 900.0; p->D_abs[1][5] = 60.0;
    p->D_abs[1][7] = 60.0;  p->D_abs[1][8] = 110.0;
    p->D_sq[2][4] = 0.0; p->D_sq[2][5] = 40.0;
    p->D_sq[2][7] = 40.0; p->D_sq[2][8] = 900.0;
    p->X_min_N = -800.0; p->X_max_N = 1600.0;
    p->N_min_Nm = -900.0; p->N_max_Nm = 900.0;
    p->u_min_mps = 0.0; p->u_max_mps = 3.0; p->v_max_mps = 1.5;
    p->r_max_radps = 20.0 * SK_PI / 180.0;
    p->length_m = 5.0; p->beam_m = 2.8;
    p->eps_abs_mps = 0.01;
    (void)sk_vessel_prepare(p);
}

/* ---- parser ---------------------------------------------------------------------- */

/* bounded string builder for messages (no printf in the core) */
static skerry_status vfail(skerry_error *err, skerry_status st, const char *source,
                           int line, const char *key, size_t keylen, const char *reason)
{
    sk_strbuf b;
    if (!err) return st;
    err->status = st;
    err->line = line;
    err->feature = -1;
    err->ring = -1;
    err->vertex = -1;
    sk_sb_init(&b, err->source, sizeof err->source);
    sk_sb_str(&b, source ? source : "<vessel>");
    sk_sb_init(&b, err->msg, sizeof err->msg);
    sk_sb_str(&b, source ? source : "<vessel>");
    if (line > 0) { sk_sb_str(&b, ":"); sk_sb_int(&b, line); }
    sk_sb_str(&b, ": ");
    if (key && keylen) { sk_sb_str(&b, "key '"); sk_sb_strn(&b, key, keylen); sk_sb_str(&b, "': "); }
    if (reason) sk_sb_str(&b, reason);
    return st;
}

enum { K_NAME, K_BASE, K_M, K_DLIN, K_DABS_U, K_DABS_V, K_DABS_R, K_DSQ_U, K_DSQ_V,
       K_DSQ_R, K_XMIN, K_XMAX, K_NMIN, K_NMAX, K_UMIN, K_UMAX, K_VMAX, K_RMAX,
       K_RMAXDEG, K_LEN, K_BEAM, K_EPS, K_DRAFT, K_COUNT };

static const char *const key_names[K_COUNT] = {
    "name", "base", "M", "D_lin", "D_abs_u", "D_abs_v", "D_abs_r", "D_sq_u", "D_sq_v",
    "D_sq_r", "X_min_N", "X_max_N", "N_min_Nm", "N_max_Nm", "u_min_mps", "u_max_mps",
    "v_max_mps", "r_max_radps", "r_max_degps", "length_m", "beam_m", "eps_abs_mps",
    "draft_m"
};

static int is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/* numbers of one line into out (at most cap); returns count, or -1 on a bad token,
   with *bad pointing at it */
static int parse_numbers(const char *s, const char *e, double *out, int cap,
                         const char **bad, size_t *badlen)
{
    int n = 0;
    while (s < e) {
        const char *t0;
        size_t tl;
        double val;
        while (s < e && is_space(*s)) s++;
        if (s >= e) break;
        t0 = s;
        while (s < e && !is_space(*s)) s++;
        tl = (size_t)(s - t0);
        *bad = t0; *badlen = tl;
        if (tl >= 64) return -1;
        if (sk_parse_double(t0, tl, &val) != 0) return -1;
        if (n >= cap) return -2;
        out[n++] = val;
    }
    return n;
}

skerry_status skerry_vessel_parse(skerry_vessel_params *p, const char *text, size_t len,
                                  const char *source, skerry_error *err)
{
    skerry_vessel_params q;
    int seen[K_COUNT];
    const char *s, *end;
    int line = 0, k, any = 0;

    if (err) { err->status = SKERRY_OK; err->line = 0; err->msg[0] = '\0'; }
    if (!p || (!text && len > 0))
        return vfail(err, SKERRY_E_ARG, source, 0, NULL, 0, "NULL vessel or text");
    memset(&q, 0, sizeof q);
    q.eps_abs_mps = 0.01;
    for (k = 0; k < K_COUNT; k++) seen[k] = 0;
    s = text;
    end = text + len;
    while (s && s < end) {
        const char *le = s, *ks, *ke, *vs;
        double num[9];
        int n, key = -1;
        const char *bad = NULL;
        size_t badlen = 0;
        while (le < end && *le != '\n') le++;
        line++;
        if (line > 100000)
            return vfail(err, SKERRY_E_PARSE, source, line, NULL, 0, "too many lines");
        ks = s;
        while (ks < le && is_space(*ks)) ks++;
        /* comments and blank lines */
        if (ks < le && *ks != '#') {
            const char *hash = ks;
            ke = ks;
            while (ke < le && !is_space(*ke)) ke++;
            while (hash < le && *hash != '#') hash++;
            vs = ke;
            for (k = 0; k < K_COUNT; k++)
                if (strlen(key_names[k]) == (size_t)(ke - ks)
                    && memcmp(key_names[k], ks, (size_t)(ke - ks)) == 0) key = k;
            if (key < 0)
                return vfail(err, SKERRY_E_PARSE, source, line, ks, (size_t)(ke - ks),
                             "unknown key (see docs/vessel-format.md)");
            if (seen[key])
                return vfail(err, SKERRY_E_PARSE, source, line, ks, (size_t)(ke - ks),
                             "given twice");
            seen[key] = line;
            if (key == K_NAME || key == K_BASE) {
                const char *a = vs, *b;
                size_t wl;
                while (a < hash && is_space(*a)) a++;
                b = a;
                while (b < hash && !is_space(*b)) b++;
                wl = (size_t)(b - a);
                { const char *c = b; while (c < hash && is_space(*c)) c++;
                  if (c != hash)
                      return vfail(err, SKERRY_E_PARSE, source, line, ks, (size_t)(ke - ks),
                                   "expected one word"); }
                if (wl == 0)
                    return vfail(err, SKERRY_E_PARSE, source, line, ks, (size_t)(ke - ks),
                                 "missing value");
                if (key == K_NAME) {
                    if (wl >= sizeof q.name)
                        return vfail(err, SKERRY_E_PARSE, source, line, ks,
                                     (size_t)(ke - ks), "name longer than 31 characters");
                    memcpy(q.name, a, wl);
                    q.name[wl] = '\0';
                } else {
                    if (any)
                        return vfail(err, SKERRY_E_PARSE, source, line, ks,
                                     (size_t)(ke - ks), "must be the first key");
                    if (wl == 10 && memcmp(a, "telemetron", 10) == 0)
                        skerry_vessel_telemetron(&q);
                    else if (wl == 5 && memcmp(a, "ferry", 5) == 0)
                        skerry_vessel_ferry(&q);
                    else
                        return vfail(err, SKERRY_E_PARSE, source, line, ks,
                                     (size_t)(ke - ks),
                                     "unknown built-in profile (telemetron or ferry)");
                }
            } else {
                n = parse_numbers(vs, hash, num, 9, &bad, &badlen);
                if (n == -1)
                    return vfail(err, SKERRY_E_PARSE, source, line, ks, (size_t)(ke - ks),
                                 "not a finite number");
                if (key >= K_M && key <= K_DSQ_R) {
                    double *dst;
                    int i;
                    if (n != 9 && n != 3)
                        return vfail(err, SKERRY_E_PARSE, source, line, ks,
                                     (size_t)(ke - ks),
                                     "expected 9 numbers (row-major 3x3) or 3 (diagonal)");
                    dst = key == K_M ? q.M : key == K_DLIN ? q.D_lin
                        : key <= K_DABS_R ? q.D_abs[key - K_DABS_U] : q.D_sq[key - K_DSQ_U];
                    if (n == 9) for (i = 0; i < 9; i++) dst[i] = num[i];
                    else {
                        for (i = 0; i < 9; i++) dst[i] = 0.0;
                        dst[0] = num[0]; dst[4] = num[1]; dst[8] = num[2];
                    }
                } else {
                    double val;
                    if (n != 1)
                        return vfail(err, SKERRY_E_PARSE, source, line, ks,
                                     (size_t)(ke - ks), "expected exactly one number");
                    val = num[0];
                    switch (key) {
                    case K_XMIN: q.X_min_N = val; break;
                    case K_XMAX: q.X_max_N = val; break;
                    case K_NMIN: q.N_min_Nm = val; break;
                    case K_NMAX: q.N_max_Nm = val; break;
                    case K_UMIN: q.u_min_mps = val; break;
                    case K_UMAX: q.u_max_mps = val; break;
                    case K_VMAX: q.v_max_mps = val; break;
                    case K_RMAX: q.r_max_radps = val; break;
                    case K_RMAXDEG: q.r_max_radps = val * SK_PI / 180.0; break;
                    case K_LEN: q.length_m = val; break;
                    case K_BEAM: q.beam_m = val; break;
                    case K_DRAFT: q.draft_m = val; break;
                    default: q.eps_abs_mps = val; break;
                    }
                }
            }
            any = 1;
        }
        s = le < end ? le + 1 : end;
    }
    if (seen[K_RMAX] && seen[K_RMAXDEG])
        return vfail(err, SKERRY_E_PARSE, source, seen[K_RMAXDEG], "r_max_degps", 11,
                     "conflicts with r_max_radps");
    if (!seen[K_BASE]) {
        static const int required[] = { K_M, K_XMIN, K_XMAX, K_NMIN, K_NMAX, K_UMAX,
                                        K_VMAX, K_LEN, K_BEAM };
        size_t i;
        for (i = 0; i < sizeof required / sizeof required[0]; i++)
            if (!seen[required[i]])
                return vfail(err, SKERRY_E_PARSE, source, 0, key_names[required[i]],
                             strlen(key_names[required[i]]),
                             "required (no 'base' profile given)");
        if (!seen[K_RMAX] && !seen[K_RMAXDEG])
            return vfail(err, SKERRY_E_PARSE, source, 0, "r_max_degps", 11,
                         "required (or r_max_radps; no 'base' profile given)");
        if (!seen[K_NAME]) set_name(&q, "custom");
    }
    if (sk_vessel_prepare(&q) != 0)
        return vfail(err, SKERRY_E_PARSE, source, seen[K_M], "M", 1,
                     "inertia must be symmetric positive definite");
#define VCHECK(cond, kk, why) \
    if (!(cond)) return vfail(err, SKERRY_E_PARSE, source, seen[kk], key_names[kk], \
                              strlen(key_names[kk]), why)
    VCHECK(q.X_min_N < q.X_max_N, K_XMAX, "X_max_N must exceed X_min_N");
    VCHECK(q.X_min_N <= 0.0 && q.X_max_N > 0.0, K_XMIN,
           "the surge force range must contain 0 (X_min_N <= 0 < X_max_N)");
    VCHECK(q.N_min_Nm < 0.0 && q.N_max_Nm > 0.0, K_NMAX,
           "the yaw moment range must contain 0 in its interior");
    VCHECK(q.u_min_mps >= 0.0 && q.u_min_mps < q.u_max_mps, K_UMAX,
           "need 0 <= u_min_mps < u_max_mps");
    VCHECK(q.v_max_mps > 0.0, K_VMAX, "must be positive");
    VCHECK(q.r_max_radps > 0.0, seen[K_RMAXDEG] ? K_RMAXDEG : K_RMAX, "must be positive");
    VCHECK(q.length_m > 0.0, K_LEN, "must be positive");
    VCHECK(q.beam_m > 0.0, K_BEAM, "must be positive");
    VCHECK(q.eps_abs_mps > 0.0, K_EPS, "must be positive");
    VCHECK(q.draft_m >= 0.0 && q.draft_m <= 100.0, K_DRAFT,
           "must be between 0 (not stated) and 100 m");
#undef VCHECK
    *p = q;
    return SKERRY_OK;
}

int sk_vessel_accel_sane(const skerry_vessel_params *p)
{
    double f = p->X_max_N > -p->X_min_N ? p->X_max_N : -p->X_min_N;
    return p->M[0] > 0.0 && f <= SK_VESSEL_MAX_ACCEL_MPS2 * p->M[0];
}
