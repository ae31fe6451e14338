/* Step 2b: arcs at the corners, timing, steady-state states and inputs, Heun cost.
   See warmstart.h. */
#include "warmstart.h"
#include "vessel.h"
#include <math.h>

#define SK_WS_PI 3.14159265358979323846
#define SK_WS_DUP_M 1e-9
#define SK_WS_MAX_SHRINK 24
#define SK_WS_MAX_CHORDS 512
#define SK_WS_MAX_CHORD_RAD 0.35     /* at most 20 degrees per chord */
#define SK_WS_RADIUS_MARGIN 1.02     /* R = 1.02 U / r_max: |r| stays inside r_max */

static int finite(double x) { return (x - x) == 0.0; }

void sk_ws_params_default(sk_ws_params *p, const skerry_vessel_params *vessel,
                          double clearance_m)
{
    p->vessel = vessel;
    p->clearance_m = clearance_m;
    p->t_max_s = 0.0;
    p->u_nom_mps = 5.0;
    p->N = 0;
    p->dt_nom_s = 5.0;
    p->radius_max_m = 0.0;
    p->K_e = 1.0;
    p->K_t_W = 5000.0;
    p->sigma_r_rad = 1.5 * SK_WS_PI / 180.0;
    p->ramps = 1;
    p->accel_frac = 0.5;
    p->u0_mps = 0.0;
    p->psi0_set = 0;
    p->psi0_rad = 0.0;
    p->chord_sag_m = 0.02;
}

/* s * sin(x)/x with x = kappa s / 2, robust for small x: the chord length factor. */
static double chord_len(double s, double kappa)
{
    double x = 0.5 * kappa * s;
    if (fabs(x) < 1e-4) return s * (1.0 - x * x / 6.0);
    return s * sin(x) / x;
}

/* Point and heading after s along a piece starting at p0 with heading psi0. */
static sk_vec2 piece_point(sk_vec2 p0, double psi0, double kappa, double s)
{
    double h = psi0 + 0.5 * kappa * s, c = chord_len(s, kappa);
    return sk_v2(p0.x + c * cos(h), p0.y + c * sin(h));
}

/* 1 if the arc from S with heading psi, curvature kappa, length len keeps clearance c:
   every chord keeps c + its sagitta. */
static int arc_clear(sk_edge_index *ix, sk_vec2 S, double psi, double kappa, double len,
                     double c, double sag_max)
{
    double R = 1.0 / fabs(kappa), turn = fabs(kappa) * len, dmax, d, sag;
    int m, j;
    sk_vec2 q0, q1;
    if (sag_max >= R) dmax = SK_WS_MAX_CHORD_RAD;
    else {
        dmax = 2.0 * acos(1.0 - sag_max / R);
        if (dmax > SK_WS_MAX_CHORD_RAD) dmax = SK_WS_MAX_CHORD_RAD;
    }
    m = (int)ceil(turn / dmax);
    if (m < 1) m = 1;
    if (m > SK_WS_MAX_CHORDS) m = SK_WS_MAX_CHORDS;
    d = turn / m;
    sag = R * (1.0 - cos(0.5 * d));
    q0 = S;
    for (j = 1; j <= m; j++) {
        q1 = piece_point(S, psi, kappa, len * (double)j / (double)m);
        if (!sk_edge_index_segment_clear(ix, q0, q1, c + sag)) return 0;
        q0 = q1;
    }
    return 1;
}

/* Lays the pieces out for the radius cap Rmax. Returns the count (pieces has room
   for 2n). */
static int layout(const sk_vec2 *p, int n, const sk_vec2 *d, const double *len,
                  const double *beta, double psi_first, double Rmax, double c,
                  double sag_max, sk_edge_index *ix, double *T, sk_ws_piece *pc,
                  int *n_arcs, int *n_shrunk, int *n_sharp, double *L_out)
{
    int i, np = 0, k;
    double psi = psi_first, s = 0.0;
    *n_arcs = *n_shrunk = *n_sharp = 0;
    T[0] = T[n - 1] = 0.0;
    for (i = 1; i < n - 1; i++) T[i] = 0.0;
    for (i = 0; i < n - 1; i++) {
        /* line along leg i, then the arc at vertex i+1 */
        double lineLen, kap_next = 0.0;
        sk_vec2 a0;
        if (i + 1 < n - 1) {
            double b = beta[i + 1], ab = fabs(b), th, Tlim, R;
            double fb = (i + 1 == n - 2) ? 1.0 : 0.5;
            if (ab > 1e-12) {
                th = tan(0.5 * ab);
                Tlim = len[i] - T[i];         /* what the previous arc left of leg i */
                if (fb * len[i + 1] < Tlim) Tlim = fb * len[i + 1];
                if (Tlim < 0.0) Tlim = 0.0;
                R = Rmax;
                if (R * th > Tlim) R = Tlim / th;
                for (k = 0; k <= SK_WS_MAX_SHRINK; k++) {
                    sk_vec2 S;
                    if (R <= 0.0) break;
                    S = sk_v2_sub(p[i + 1], sk_v2_scale(d[i], R * th));
                    if (arc_clear(ix, S, psi, (b > 0 ? 1.0 : -1.0) / R, R * ab, c, sag_max)) break;
                    R *= 0.5;
                    if (k == 0) (*n_shrunk)++;
                }
                if (k > SK_WS_MAX_SHRINK || R <= 0.0) R = 0.0;
                T[i + 1] = R * th;
                if (R > 0.0) (*n_arcs)++; else (*n_sharp)++;
                /* curvature of the arc laid out below */
                kap_next = R > 0.0 ? (b > 0 ? 1.0 : -1.0) / R : 0.0;
            } else {
                T[i + 1] = 0.0;
                kap_next = 0.0;
            }
        }
        lineLen = len[i] - T[i] - T[i + 1];
        if (lineLen < 0.0) lineLen = 0.0;
        a0 = sk_v2_add(p[i], sk_v2_scale(d[i], T[i]));
        if (lineLen > 0.0) {
            pc[np].s0_m = s; pc[np].len_m = lineLen; pc[np].kappa = 0.0;
            pc[np].p0 = a0; pc[np].psi0_rad = psi;
            np++;
            s += lineLen;
        }
        if (i + 1 < n - 1) {
            double kap = kap_next, b = beta[i + 1];
            if (kap != 0.0) {
                pc[np].s0_m = s; pc[np].len_m = fabs(b) / fabs(kap); pc[np].kappa = kap;
                pc[np].p0 = sk_v2_sub(p[i + 1], sk_v2_scale(d[i], T[i + 1]));
                pc[np].psi0_rad = psi;
                s += pc[np].len_m;
                np++;
            }
            psi += b;
        }
    }
    if (np == 0) {             /* cannot happen for a non-degenerate path; be safe */
        pc[0].s0_m = 0.0; pc[0].len_m = 0.0; pc[0].kappa = 0.0; pc[0].p0 = p[0];
        pc[0].psi0_rad = psi_first; np = 1;
    }
    *L_out = s;
    return np;
}

void sk_warmstart_at_s(const sk_warmstart *ws, double s, sk_vec2 *p, double *psi,
                       double *kappa)
{
    int lo = 0, hi = ws->npieces - 1, it;
    const sk_ws_piece *q;
    double ds;
    if (s < 0.0) s = 0.0;
    if (s > ws->L_m) s = ws->L_m;
    /* last piece with s0 <= s (bounded binary search) */
    for (it = 0; it < 64 && lo < hi; it++) {
        int mid = (lo + hi + 1) / 2;
        if (ws->piece[mid].s0_m <= s) lo = mid; else hi = mid - 1;
    }
    q = &ws->piece[lo];
    ds = s - q->s0_m;
    if (ds > q->len_m) ds = q->len_m;
    if (ds < 0.0) ds = 0.0;
    if (p) *p = piece_point(q->p0, q->psi0_rad, q->kappa, ds);
    if (psi) *psi = q->psi0_rad + q->kappa * ds;
    if (kappa) *kappa = q->kappa;
}

double sk_warmstart_s_of_t(const sk_warmstart *ws, double t, double *u, double *udot)
{
    double Ta = ws->t_acc_s, Td = ws->t_dec_s, T = ws->t_max_s, U = ws->U_mps;
    double u0 = ws->u0_mps, s, uu, ud;
    if (t < 0.0) t = 0.0;
    if (t > T) t = T;
    if (!ws->ramps) {
        s = U * t; uu = U; ud = 0.0;
    } else if (t < Ta) {
        double a1 = (U - u0) / Ta;
        s = u0 * t + 0.5 * a1 * t * t; uu = u0 + a1 * t; ud = a1;
    } else if (t <= T - Td) {
        s = 0.5 * (u0 + U) * Ta + U * (t - Ta); uu = U; ud = 0.0;
    } else {
        double a2 = U / Td, tau = t - (T - Td);
        s = 0.5 * (u0 + U) * Ta + U * (T - Td - Ta) + U * tau - 0.5 * a2 * tau * tau;
        uu = U - a2 * tau; ud = -a2;
        if (uu < 0.0) uu = 0.0;
    }
    if (s > ws->L_m) s = ws->L_m;
    if (u) *u = uu;
    if (udot) *udot = ud;
    return s;
}

int sk_warmstart_sample(const sk_warmstart *ws, double t, double x[6], double XN[2])
{
    double u, ud, s, psi, kap, v = 0.0, r;
    const double *M = ws->vessel->M;
    sk_vec2 p;
    int rc;
    s = sk_warmstart_s_of_t(ws, t, &u, &ud);
    sk_warmstart_at_s(ws, s, &p, &psi, &kap);
    r = kap * u;
    XN[0] = XN[1] = 0.0;
    rc = sk_vessel_steady_inputs(ws->vessel, u, r, &v, XN);
    if (ud != 0.0) {
        double rd = kap * ud;
        XN[0] += M[0] * ud + M[2] * rd;
        XN[1] += M[6] * ud + M[8] * rd;
    }
    x[0] = p.x; x[1] = p.y; x[2] = psi; x[3] = u; x[4] = v; x[5] = r;
    return rc == 0 ? 0 : -1;
}

double sk_warmstart_F(const sk_warmstart *ws, const double x[6], const double XN[2])
{
    double r = x[5], sg = ws->sigma_r_rad;
    return ws->K_e * (fabs(XN[0] * x[3]) + fabs(XN[1] * r)) +
           ws->K_t_W * (1.0 - exp(-r * r / (2.0 * sg * sg)));
}

static skerry_status timing(sk_warmstart *ws, const sk_ws_params *prm)
{
    const skerry_vessel_params *vp = prm->vessel;
    double L = ws->L_m, T, U0;
    T = prm->t_max_s > 0.0 ? prm->t_max_s : L / prm->u_nom_mps;
    if (!(T > 0.0) || !finite(T)) return SKERRY_E_ARG;
    ws->t_max_s = T;
    ws->ramps = prm->ramps;
    ws->u0_mps = prm->ramps ? prm->u0_mps : 0.0;
    U0 = L / T;
    if (!prm->ramps) {
        ws->t_acc_s = ws->t_dec_s = 0.0;
        ws->U_mps = U0;
    } else {
        double m11 = vp->M[0], aa, ad, Ta, Td, u0 = ws->u0_mps;
        if (!(m11 > 0.0) || !(vp->X_max_N > 0.0) || !(vp->X_min_N < 0.0)) return SKERRY_E_ARG;
        aa = prm->accel_frac * vp->X_max_N / m11;
        ad = prm->accel_frac * -vp->X_min_N / m11;
        Ta = fabs(U0 - u0) / aa;
        Td = U0 / ad;
        if (Ta + Td > 0.5 * T) {
            double f = 0.5 * T / (Ta + Td);
            Ta *= f; Td *= f;
        }
        /* zero-length ramps would divide by zero: keep them at least 1e-9 s */
        if (Ta < 1e-9) Ta = 1e-9;
        if (Td < 1e-9) Td = 1e-9;
        ws->t_acc_s = Ta; ws->t_dec_s = Td;
        ws->U_mps = (L - 0.5 * u0 * Ta) / (T - 0.5 * (Ta + Td));
        if (!(ws->U_mps > 0.0)) return SKERRY_E_ARG;   /* u0 too large for L, T */
    }
    return SKERRY_OK;
}

skerry_status sk_warmstart_build(const sk_vec2 *path, int n, sk_edge_index *ix,
                                 const sk_ws_params *prm, sk_arena *a, sk_warmstart *out)
{
    const skerry_vessel_params *vp;
    sk_vec2 *p, *d;
    double *len, *beta, *T, Lpoly = 0.0, psi_first, Uref, Rmax, L;
    sk_ws_piece *pc;
    int i, m, np, N, k, round;
    skerry_status st;
    if (!out) return SKERRY_E_ARG;
    out->npieces = 0; out->piece = NULL; out->N = 0;
    out->t = out->x = out->XN = out->J = NULL;
    out->cost = 0.0;
    if (!path || !ix || !prm || !a || !prm->vessel || n < 2) return SKERRY_E_ARG;
    vp = prm->vessel;
    if (!finite(prm->clearance_m) || prm->clearance_m < 0.0 || !finite(prm->t_max_s) ||
        !finite(prm->u_nom_mps) || (prm->t_max_s <= 0.0 && !(prm->u_nom_mps > 0.0)) ||
        !finite(prm->dt_nom_s) || (prm->N <= 0 && !(prm->dt_nom_s > 0.0)) ||
        !finite(prm->radius_max_m) || !finite(prm->K_e) || !finite(prm->K_t_W) ||
        !finite(prm->sigma_r_rad) || !(prm->sigma_r_rad > 0.0) ||
        (prm->ramps != 0 && prm->ramps != 1) || !finite(prm->accel_frac) ||
        !(prm->accel_frac > 0.0) || !finite(prm->u0_mps) || prm->u0_mps < 0.0 ||
        !finite(prm->psi0_rad) || !finite(prm->chord_sag_m) || !(prm->chord_sag_m > 0.0))
        return SKERRY_E_ARG;
    if (prm->radius_max_m <= 0.0 && !(vp->r_max_radps > 0.0)) return SKERRY_E_ARG;
    for (i = 0; i < n; i++)
        if (!finite(path[i].x) || !finite(path[i].y)) return SKERRY_E_ARG;

    p = SK_NEW(a, sk_vec2, n);
    d = SK_NEW(a, sk_vec2, n);
    len = SK_NEW(a, double, n);
    beta = SK_NEW(a, double, n);
    T = SK_NEW(a, double, n);
    pc = SK_NEW(a, sk_ws_piece, 2 * (size_t)n);
    if (!p || !d || !len || !beta || !T || !pc) return SKERRY_E_NOMEM;
    m = 0;
    p[m++] = path[0];
    for (i = 1; i < n; i++)
        if (sk_v2_dist(path[i], p[m - 1]) > SK_WS_DUP_M) p[m++] = path[i];
    if (m < 2) return SKERRY_E_ARG;
    for (i = 0; i + 1 < m; i++) {
        len[i] = sk_v2_dist(p[i], p[i + 1]);
        d[i] = sk_v2_scale(sk_v2_sub(p[i + 1], p[i]), 1.0 / len[i]);
        Lpoly += len[i];
    }
    beta[0] = beta[m - 1] = 0.0;
    for (i = 1; i + 1 < m; i++)
        beta[i] = atan2(sk_v2_cross(d[i - 1], d[i]), sk_v2_dot(d[i - 1], d[i]));
    psi_first = atan2(d[0].y, d[0].x);
    if (prm->psi0_set)
        psi_first += 2.0 * SK_WS_PI * floor((prm->psi0_rad - psi_first) / (2.0 * SK_WS_PI) + 0.5);

    /* radius cap from the cruise speed; two rounds because the speed depends on the
       length, which depends on the radii */
    Uref = prm->t_max_s > 0.0 ? Lpoly / prm->t_max_s : prm->u_nom_mps;
    np = 0; L = 0.0;
    for (round = 0; round < 2; round++) {
        Rmax = prm->radius_max_m > 0.0 ? prm->radius_max_m
                                       : SK_WS_RADIUS_MARGIN * Uref / vp->r_max_radps;
        np = layout(p, m, d, len, beta, psi_first, Rmax, prm->clearance_m,
                    prm->chord_sag_m, ix, T, pc, &out->n_arcs, &out->n_shrunk,
                    &out->n_sharp, &L);
        out->npieces = np; out->piece = pc; out->L_m = L; out->radius_max_m = Rmax;
        out->vessel = vp;
        if (!(L > 0.0)) return SKERRY_E_ARG;
        st = timing(out, prm);
        if (st != SKERRY_OK) return st;
        if (prm->radius_max_m > 0.0 || out->U_mps <= Uref) break;
        Uref = out->U_mps;
    }

    N = prm->N > 0 ? prm->N : (int)floor(out->t_max_s / prm->dt_nom_s + 0.5);
    if (N < 1) N = 1;
    out->N = N;
    out->K_e = prm->K_e; out->K_t_W = prm->K_t_W; out->sigma_r_rad = prm->sigma_r_rad;
    out->t = SK_NEW(a, double, (size_t)N + 1);
    out->x = SK_NEW(a, double, 6 * ((size_t)N + 1));
    out->XN = SK_NEW(a, double, 2 * ((size_t)N + 1));
    out->J = SK_NEW(a, double, (size_t)N + 1);
    if (!out->t || !out->x || !out->XN || !out->J) return SKERRY_E_NOMEM;
    out->input_violations = 0;
    out->steady_failures = 0;
    for (k = 0; k <= N; k++) {
        double *x = out->x + 6 * k, *u = out->XN + 2 * k;
        out->t[k] = out->t_max_s * (double)k / (double)N;
        if (k == N) out->t[k] = out->t_max_s;
        if (sk_warmstart_sample(out, out->t[k], x, u) != 0) out->steady_failures++;
        if (u[0] < vp->X_min_N || u[0] > vp->X_max_N || u[1] < vp->N_min_Nm ||
            u[1] > vp->N_max_Nm || fabs(x[5]) > vp->r_max_radps ||
            x[3] > vp->u_max_mps || fabs(x[4]) > vp->v_max_mps)
            out->input_violations++;
    }
    /* improved Euler (Heun) on node values: J' = F(t) */
    out->J[0] = 0.0;
    {
        double Fk = sk_warmstart_F(out, out->x, out->XN);
        for (k = 0; k < N; k++) {
            double Fk1 = sk_warmstart_F(out, out->x + 6 * (k + 1), out->XN + 2 * (k + 1));
            out->J[k + 1] = out->J[k] + 0.5 * (out->t[k + 1] - out->t[k]) * (Fk + Fk1);
            Fk = Fk1;
        }
    }
    out->cost = out->J[N];
    return SKERRY_OK;
}
