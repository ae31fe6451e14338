/* SPDX-License-Identifier: BSD-3-Clause */
/* Step 2b: arcs at the corners, timing, steady-state states and inputs, Heun cost.
   See warmstart.h. */
#include "warmstart.h"
#include "common.h"
#include "vessel.h"
#include "numparse.h"
#include <math.h>
#include <string.h>

#define SK_WS_PI SK_PI
#define SK_WS_DUP_M 1e-9
#define SK_WS_MAX_SHRINK 24
#define SK_WS_SHRINK_BISECT 6        /* radius within 1/64 of the largest clear one */
#define SK_WS_MAX_CHORDS 512
#define SK_WS_MAX_CHORD_RAD 0.35     /* at most 20 degrees per chord */
#define SK_WS_RADIUS_MARGIN 1.02     /* R = 1.02 U / r_max: |r| stays inside r_max */


static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static double vp_max_u(const skerry_vessel_params *vp) { return vp ? vp->u_max_mps : 0.0; }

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
    p->K_e = SK_DEFAULT_K_E;
    p->K_t_W = SK_DEFAULT_K_T_W;
    p->sigma_r_rad = SK_DEFAULT_SIGMA_R_RAD;
    p->ramps = 1;
    p->accel_frac = 0.5;
    p->u0_mps = 0.0;
    p->psi0_set = 0;
    p->psi0_rad = 0.0;
    p->chord_sag_m = 0.02;
    p->reference = 0;
    p->u_bisect = 0;
    p->v0_mps = 0.0;
    p->r0_radps = 0.0;
    p->goal_psi_set = 0;
    p->goal_psi_rad = 0.0;
    p->u_end_mps = 0.0;
}

/* a - 2 pi k in [-pi, pi) */
static double wrap_pi(double a)
{
    return a - 2.0 * SK_WS_PI * floor((a + SK_WS_PI) / (2.0 * SK_WS_PI));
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

/* arc_clear for the arc of radius R at corner P (incoming direction d, turn b,
   th = tan(|b| / 2), incoming heading psi). */
static int corner_arc_clear(sk_edge_index *ix, sk_vec2 P, sk_vec2 d, double th, double psi,
                            double b, double R, double c, double sag_max)
{
    sk_vec2 S = sk_v2_sub(P, sk_v2_scale(d, R * th));
    return arc_clear(ix, S, psi, (b > 0 ? 1.0 : -1.0) / R, R * fabs(b), c, sag_max);
}

static void piece_init(sk_ws_piece *q, double s0, double len, double kappa, sk_vec2 p0,
                       double psi0)
{
    q->s0_m = s0; q->len_m = len; q->kappa = kappa; q->p0 = p0; q->psi0_rad = psi0;
    q->turn_rad = 0.0; q->r_turn_radps = 0.0;
    q->u_lim_mps = 0.0; q->a_mps2 = 0.0; q->d_mps2 = 0.0;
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
                    if (R <= 0.0) break;
                    if (corner_arc_clear(ix, p[i + 1], d[i], th, psi, b, R, c, sag_max)) break;
                    R *= 0.5;
                    if (k == 0) (*n_shrunk)++;
                }
                if (k > SK_WS_MAX_SHRINK || R <= 0.0) R = 0.0;
                if (k > 0 && R > 0.0) {
                    /* R clears, 2 R does not: the largest clear radius in between
                       (a tighter arc than needed must be driven slower) */
                    double lo = R, hi = 2.0 * R;
                    int it;
                    for (it = 0; it < SK_WS_SHRINK_BISECT; it++) {
                        double mid = 0.5 * (lo + hi);
                        if (corner_arc_clear(ix, p[i + 1], d[i], th, psi, b, mid, c, sag_max))
                            lo = mid;
                        else
                            hi = mid;
                    }
                    R = lo;
                }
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
            piece_init(&pc[np], s, lineLen, 0.0, a0, psi);
            np++;
            s += lineLen;
        }
        if (i + 1 < n - 1) {
            double kap = kap_next, b = beta[i + 1];
            if (kap != 0.0) {
                piece_init(&pc[np], s, fabs(b) / fabs(kap), kap,
                           sk_v2_sub(p[i + 1], sk_v2_scale(d[i], T[i + 1])), psi);
                s += pc[np].len_m;
                np++;
            } else if (fabs(b) > 1e-12) {
                /* sharp corner: a turn on the spot */
                piece_init(&pc[np], s, 0.0, 0.0, p[i + 1], psi);
                pc[np].turn_rad = b;
                np++;
            }
            psi += b;
        }
    }
    if (np == 0) {             /* cannot happen for a non-degenerate path; be safe */
        piece_init(&pc[0], 0.0, 0.0, 0.0, p[0], psi_first);
        np = 1;
    }
    *L_out = s;
    return np;
}

/* defined with the speed limits below */
typedef struct ss_cache ss_cache;
static double max_speed(const skerry_vessel_params *vp, double u_top, double kappa,
                        double a, double d, ss_cache *c);

#define SK_WS_LEAD_RADIUS_TRIES 16   /* radius growths by 1.25 (about x35) */
#define SK_WS_BRAKE_MARGIN 1.05      /* braking line = 1.05 u0^2 / (2 d) */

/* The start manoeuvre (psi0_set = 2): pieces lp[0..*nl-1] (at most 2) from the
   start state (p[0], psi0, u0) to the start of the polyline p[0..*m-1], which it may
   change (p[0] moved to where the manoeuvre ends, or a point inserted: p has room
   for one more); *psi_first = the heading there, continuous with psi0. See
   warmstart.h ("Start and goal"). */
static skerry_status start_manoeuvre(const sk_ws_params *prm, sk_edge_index *ix, sk_vec2 *p,
                                     int *m_io, sk_ws_piece *lp, int *nl, double *psi_first,
                                     sk_warmstart *out, ss_cache *ss)
{
    const skerry_vessel_params *vp = prm->vessel;
    const double F = SK_WS_BOUND_FRAC, c = prm->clearance_m, psi0 = prm->psi0_rad;
    const double u0 = prm->u0_mps;
    sk_vec2 S = p[0], W = p[1], t0 = sk_v2(cos(psi0), sin(psi0)), P, bestA = p[0];
    double a_dec, Lb, R = 0.0, best_len = 1e300, best_turn = 0.0, turn;
    int m = *m_io, k, side, best = 0, n = 0, arc_tried = 0;
    char *msg = out->reason;
    const size_t cap = sizeof out->reason;

    *nl = 0;
    if (u0 > vp->u_max_mps || fabs(prm->v0_mps) > vp->v_max_mps ||
        fabs(prm->r0_radps) > vp->r_max_radps) {
        sk_text_add(msg, cap, "the start state is outside the vessel's limits: u ");
        sk_text_num(msg, cap, u0); sk_text_add(msg, cap, " m/s (max "); sk_text_num(msg, cap, vp->u_max_mps);
        sk_text_add(msg, cap, "), v "); sk_text_num(msg, cap, prm->v0_mps);
        sk_text_add(msg, cap, " m/s (max "); sk_text_num(msg, cap, vp->v_max_mps);
        sk_text_add(msg, cap, "), r "); sk_text_num(msg, cap, prm->r0_radps * 180.0 / SK_WS_PI);
        sk_text_add(msg, cap, " deg/s (max "); sk_text_num(msg, cap, vp->r_max_radps * 180.0 / SK_WS_PI);
        sk_text_add(msg, cap, ")");
        return SKERRY_E_START;
    }
    a_dec = prm->accel_frac * (vp->X_min_N < 0.0 ? -vp->X_min_N : vp->X_max_N) / vp->M[0];

    /* underway: an arc at u0 to either side, tangent to the line to W */
    if (u0 >= SK_WS_SLOW_MPS) {
        R = SK_WS_RADIUS_MARGIN * u0 / vp->r_max_radps;
        for (k = 0; k < SK_WS_LEAD_RADIUS_TRIES; k++) {
            double top = F * vp->r_max_radps * R;
            if (top >= u0 && max_speed(vp, top, 1.0 / R, 0.0, 0.0, ss) >= u0) break;
            R *= 1.25;
        }
        arc_tried = k < SK_WS_LEAD_RADIUS_TRIES;
        for (side = -1; arc_tried && side <= 1; side += 2) {
            /* centre on the turning side: psi grows (starboard) for side = +1 */
            sk_vec2 C = sk_v2_add(S, sk_v2_scale(sk_v2(-t0.y, t0.x), (double)side * R));
            sk_vec2 CW = sk_v2_sub(W, C), A;
            double D = sqrt(sk_v2_dot(CW, CW)), phi, al, thS, thA, len;
            if (!(D > R * (1.0 + 1e-9))) continue;       /* W inside the turning circle */
            phi = atan2(CW.y, CW.x);
            al = acos(R / D);
            thS = atan2(S.y - C.y, S.x - C.x);
            thA = side > 0 ? phi - al : phi + al;
            turn = side > 0 ? thA - thS : thS - thA;
            turn -= 2.0 * SK_WS_PI * floor(turn / (2.0 * SK_WS_PI));
            if (turn > 2.0 * SK_WS_PI - 1e-12) turn = 0.0;
            A = sk_v2_add(C, sk_v2_scale(sk_v2(cos(thA), sin(thA)), R));
            if (turn <= 1e-12) A = S;
            if (!(sk_v2_dist(A, W) > SK_WS_DUP_M)) continue;
            len = R * turn + sk_v2_dist(A, W);
            if (!(len < best_len)) continue;
            if (turn > 1e-12 &&
                !arc_clear(ix, S, psi0, (double)side / R, R * turn, c, prm->chord_sag_m))
                continue;
            if (!sk_edge_index_segment_clear(ix, A, W, c)) continue;
            best = side; best_len = len; best_turn = turn; bestA = A;
        }
        if (best != 0) {
            out->lead_radius_m = R;
            if (best_turn > 1e-12) {
                piece_init(&lp[0], 0.0, R * best_turn, (double)best / R, S, psi0);
                *nl = 1;
                out->lead_kind = SK_WS_LEAD_ARC;
                out->lead_len_m = R * best_turn;
                p[0] = bestA;
            }
            *psi_first = psi0 + (double)best * best_turn;
            return SKERRY_OK;
        }
    }

    /* slow, or no arc keeps the clearance: brake to rest straight ahead, then turn on
       the spot */
    Lb = u0 > 0.0 ? SK_WS_BRAKE_MARGIN * u0 * u0 / (2.0 * a_dec) : 0.0;
    P = sk_v2_add(S, sk_v2_scale(t0, Lb));
    if (Lb > 0.0 && !sk_edge_index_segment_clear(ix, S, P, c)) {
        double lo = 0.0, hi = Lb;
        int it;
        for (it = 0; it < 40; it++) {
            double mid = 0.5 * (lo + hi);
            if (sk_edge_index_segment_clear(ix, S, sk_v2_add(S, sk_v2_scale(t0, mid)), c)) lo = mid;
            else hi = mid;
        }
        sk_text_add(msg, cap, "no manoeuvre from the start state keeps the clearance: heading ");
        sk_text_num(msg, cap, wrap_pi(psi0) * 180.0 / SK_WS_PI);
        sk_text_add(msg, cap, " deg at "); sk_text_num(msg, cap, u0);
        sk_text_add(msg, cap, " m/s, the clearance band (");
        sk_text_num(msg, cap, c); sk_text_add(msg, cap, " m from land) is ");
        sk_text_num(msg, cap, lo); sk_text_add(msg, cap, " m ahead (");
        sk_text_num(msg, cap, lo / u0); sk_text_add(msg, cap, " s), stopping needs ");
        sk_text_num(msg, cap, Lb / SK_WS_BRAKE_MARGIN); sk_text_add(msg, cap, " m");
        if (arc_tried) {
            sk_text_add(msg, cap, ", and no turn of radius "); sk_text_num(msg, cap, R);
            sk_text_add(msg, cap, " m to either side keeps it");
        }
        return SKERRY_E_START;
    }
    if (Lb > 0.0) {
        piece_init(&lp[n], 0.0, Lb, 0.0, S, psi0);
        n++;
        if (sk_edge_index_segment_clear(ix, P, W, c)) p[0] = P;
        else {
            /* back to the start point, then the route (both legs are clear) */
            for (k = m; k > 0; k--) p[k] = p[k - 1];
            p[0] = P;
            m++;
        }
        out->lead_kind = SK_WS_LEAD_BRAKE;
        out->lead_len_m = Lb;
    }
    turn = wrap_pi(atan2(p[1].y - p[0].y, p[1].x - p[0].x) - psi0);
    if (fabs(turn) > 1e-12) {
        piece_init(&lp[n], Lb, 0.0, 0.0, p[0], psi0);
        lp[n].turn_rad = turn;
        n++;
        if (Lb == 0.0) out->lead_kind = SK_WS_LEAD_TURN;
    } else turn = 0.0;
    *psi_first = psi0 + turn;
    *nl = n;
    *m_io = m;
    return SKERRY_OK;
}

/* Goal heading with an arrival speed: a straight approach along it before the goal
   (p has room for one more point). */
static skerry_status goal_approach(const sk_ws_params *prm, sk_edge_index *ix, sk_vec2 *p,
                                   int *m_io, sk_warmstart *out)
{
    const skerry_vessel_params *vp = prm->vessel;
    int m = *m_io;
    double Re = SK_WS_RADIUS_MARGIN * prm->u_end_mps / vp->r_max_radps, La = 4.0 * Re;
    sk_vec2 G = p[m - 1], Gp;
    if (La < 50.0) La = 50.0;
    Gp = sk_v2_sub(G, sk_v2_scale(sk_v2(cos(prm->goal_psi_rad), sin(prm->goal_psi_rad)), La));
    if (!sk_edge_index_segment_clear(ix, Gp, G, prm->clearance_m) ||
        !sk_edge_index_segment_clear(ix, p[m - 2], Gp, prm->clearance_m)) {
        sk_text_add(out->reason, sizeof out->reason, "an arrival at ");
        sk_text_num(out->reason, sizeof out->reason, prm->u_end_mps);
        sk_text_add(out->reason, sizeof out->reason, " m/s along the goal heading ");
        sk_text_num(out->reason, sizeof out->reason, wrap_pi(prm->goal_psi_rad) * 180.0 / SK_WS_PI);
        sk_text_add(out->reason, sizeof out->reason, " deg needs a straight approach of ");
        sk_text_num(out->reason, sizeof out->reason, La);
        sk_text_add(out->reason, sizeof out->reason, " m that does not keep the clearance of ");
        sk_text_num(out->reason, sizeof out->reason, prm->clearance_m);
        sk_text_add(out->reason, sizeof out->reason, " m");
        return SKERRY_E_GOAL;
    }
    p[m] = G;
    p[m - 1] = Gp;
    *m_io = m + 1;
    return SKERRY_OK;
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

/* ---- speed limits of the pieces (ramps = 1) ------------------------------------- */

/* 1 if the steady state at (u, r) and its ramp inputs (steady + M [acc, 0, kappa acc]
   for acc = a and -d) keep SK_WS_BOUND_FRAC of every bound. With X_min >= 0 the
   braking surge force is not checked (the vessel has no reverse thrust). */
/* The steady states the speed limits have solved lately (the last SK_WS_SS_MEMO,
   first in, first out): max_accel checks the speeds max_speed has just found
   feasible, for a, then for d, and the bisections revisit few (u, r) pairs otherwise.
   sk_vessel_steady_inputs is a pure function of (u, r), compared bit for bit, so a
   stored answer is the one a new solve gives. */
#define SK_WS_SS_MEMO 16
struct ss_cache {
    int use, n, next;
    double u[SK_WS_SS_MEMO], r[SK_WS_SS_MEMO], v[SK_WS_SS_MEMO], X[SK_WS_SS_MEMO],
        N[SK_WS_SS_MEMO];
    int rc[SK_WS_SS_MEMO];
    long hits;
};

static int ss_solve(const skerry_vessel_params *vp, double u, double r, double *v,
                    double XN[2], ss_cache *c)
{
    int k, rc;
    if (c->use)
        for (k = 0; k < c->n; k++)
            if (same_bits(c->u[k], u) && same_bits(c->r[k], r)) {
                *v = c->v[k]; XN[0] = c->X[k]; XN[1] = c->N[k];
                c->hits++;
                return c->rc[k];
            }
    *v = 0.0; XN[0] = XN[1] = 0.0;
    rc = sk_vessel_steady_inputs(vp, u, r, v, XN);
    k = c->next;
    c->next = (c->next + 1) % SK_WS_SS_MEMO;
    if (c->n < SK_WS_SS_MEMO) c->n++;
    c->u[k] = u; c->r[k] = r; c->rc[k] = rc; c->v[k] = *v; c->X[k] = XN[0]; c->N[k] = XN[1];
    return rc;
}

static int ss_feasible(const skerry_vessel_params *vp, double u, double r, double kappa,
                       double a, double d, ss_cache *c)
{
    const double F = SK_WS_BOUND_FRAC, tol = 1.0 + 1e-12;
    double v = 0.0, XN[2], acc[3];
    int i;
    if (ss_solve(vp, u, r, &v, XN, c) != 0) return 0;
    if (fabs(r) > F * vp->r_max_radps * tol || fabs(v) > F * vp->v_max_mps * tol ||
        u > F * vp->u_max_mps * tol)
        return 0;
    acc[0] = 0.0; acc[1] = a; acc[2] = -d;
    for (i = 0; i < 3; i++) {
        double X = XN[0] + (vp->M[0] + vp->M[2] * kappa) * acc[i];
        double N = XN[1] + (vp->M[6] + vp->M[8] * kappa) * acc[i];
        if (X > F * vp->X_max_N || N > F * vp->N_max_Nm || N < F * vp->N_min_Nm) return 0;
        if (X < F * vp->X_min_N && !(acc[i] < 0.0 && vp->X_min_N >= 0.0)) return 0;
    }
    return 1;
}

/* ss_feasible at the speeds j/4 u_top, j = 0..4, on curvature kappa (r = kappa u).
   The speeds are tried from the top down: the answer (all of them feasible) does not
   depend on the order, and a speed too high for the limits usually fails first at
   the top, which saves the steady-state solves of the lower speeds. */
static int feasible_upto(const skerry_vessel_params *vp, double u_top, double kappa,
                         double a, double d, ss_cache *c)
{
    int j;
    for (j = 4; j >= 0; j--) {
        double u = u_top * (double)j / 4.0;
        if (!ss_feasible(vp, u, kappa * u, kappa, a, d, c)) return 0;
    }
    return 1;
}

#define SK_WS_BISECT 60         /* bisection steps of a speed limit */
#define SK_WS_HALVINGS 30       /* halvings of an acceleration or a turn rate */

/* Largest u in [0, u_top] with feasible_upto(u, kappa, a, d) (bisection; 0 if none). */
static double max_speed(const skerry_vessel_params *vp, double u_top, double kappa,
                        double a, double d, ss_cache *c)
{
    double lo = 0.0, hi = u_top;
    int it;
    if (feasible_upto(vp, u_top, kappa, a, d, c)) return u_top;
    for (it = 0; it < SK_WS_BISECT; it++) {
        double mid = 0.5 * (lo + hi);
        /* lo, hi adjacent doubles: mid rounds to one of them, which was tested
           already (hi = u_top failed above or hi a failed mid; lo > 0 a feasible
           mid), so the remaining steps would change nothing */
        if (mid == hi || (mid == lo && lo > 0.0)) break;
        if (feasible_upto(vp, mid, kappa, a, d, c)) lo = mid; else hi = mid;
    }
    return lo;
}

/* Largest of a0 * 2^-k (k < SK_WS_HALVINGS) feasible at u_lim: the acceleration
   (sign +1) or deceleration (-1) of a piece; the last halving if none is. */
static double max_accel(const skerry_vessel_params *vp, double u_lim, double kappa,
                        double a0, int sign, ss_cache *c)
{
    double a = a0;
    int k;
    for (k = 0; k < SK_WS_HALVINGS; k++) {
        if (feasible_upto(vp, u_lim, kappa, sign > 0 ? a : 0.0, sign > 0 ? 0.0 : a, c)) break;
        a *= 0.5;
    }
    return a;
}

/* Memo of the piece limits of one sk_warmstart_build. They are pure functions of the
   vessel, the line accelerations a_acc, a_dec and (arcs) the curvature: the line
   limit and the turn rate are the same for every piece and for both layout rounds,
   and most arcs share a curvature (every arc not shrunk has kappa = +-1 / Rmax).
   Recomputing gives exactly the stored values, so the memo changes no output. Arcs:
   the last SK_WS_ARC_MEMO distinct inputs (first in, first out). */
#define SK_WS_ARC_MEMO 8
typedef struct ws_memo {
    int use;                         /* 0: compute everything afresh (reference) */
    int line_ok;                     /* the line values below are known */
    double a_acc, a_dec;             /* for these inputs */
    double u_line, a_line, d_line;
    int line_met;                    /* 0: no line speed fitted (limits_met = 0) */
    int turn_ok;                     /* r_turn known */
    double r_turn;
    int narc, next;                  /* arc entries filled, next one to replace */
    double kappa[SK_WS_ARC_MEMO], top[SK_WS_ARC_MEMO], al[SK_WS_ARC_MEMO],
        dl[SK_WS_ARC_MEMO], u[SK_WS_ARC_MEMO], a[SK_WS_ARC_MEMO], d[SK_WS_ARC_MEMO];
    int met[SK_WS_ARC_MEMO];
    long hits;                       /* lookups answered (tests) */
    ss_cache ss;                     /* the steady states solved lately */
} ws_memo;

static void ws_memo_init(ws_memo *m, int use)
{
    memset(m, 0, sizeof *m);         /* nothing known */
    m->use = use;
    m->ss.use = use;
}

/* Speed limits, accelerations and turn rates of every piece. Lines: the fastest
   speed at which the line accelerations are still feasible; arcs: the fastest
   steady speed (<= the line limit), then the accelerations it allows; turns: the
   fastest feasible rate on the spot. */
static void piece_limits(sk_warmstart *ws, const skerry_vessel_params *vp, double a_acc,
                         double a_dec, ws_memo *mm)
{
    double F = SK_WS_BOUND_FRAC, u_line, a_line = a_acc, d_line = a_dec;
    int j, k, met = 1;
    if (mm->use && mm->line_ok && mm->a_acc == a_acc && mm->a_dec == a_dec) {
        u_line = mm->u_line; a_line = mm->a_line; d_line = mm->d_line; met = mm->line_met;
        mm->hits++;
    } else {
        u_line = max_speed(vp, F * vp->u_max_mps, 0.0, a_line, d_line, &mm->ss);
        for (k = 0; k < SK_WS_HALVINGS && !(u_line > 0.0); k++) {
            /* not even a slow ramp fits (odd vessel data): gentler ramps */
            a_line *= 0.5; d_line *= 0.5;
            u_line = max_speed(vp, F * vp->u_max_mps, 0.0, a_line, d_line, &mm->ss);
        }
        if (!(u_line > 0.0)) { u_line = F * vp->u_max_mps; met = 0; }
        mm->line_ok = 1; mm->a_acc = a_acc; mm->a_dec = a_dec;
        mm->u_line = u_line; mm->a_line = a_line; mm->d_line = d_line; mm->line_met = met;
        mm->narc = mm->next = 0;     /* arc entries were for other line values */
    }
    if (!met) ws->limits_met = 0;
    ws->u_line_mps = u_line;
    for (j = 0; j < ws->npieces; j++) {
        sk_ws_piece *q = &ws->piece[j];
        if (q->turn_rad != 0.0) {
            double r = F * vp->r_max_radps;
            if (mm->use && mm->turn_ok) { r = mm->r_turn; mm->hits++; }
            else {
                for (k = 0; k < SK_WS_HALVINGS && !ss_feasible(vp, 0.0, r, 0.0, 0.0, 0.0, &mm->ss); k++)
                    r *= 0.5;
                mm->turn_ok = 1; mm->r_turn = r;
            }
            q->r_turn_radps = q->turn_rad > 0.0 ? r : -r;
            q->u_lim_mps = 0.0; q->a_mps2 = a_line; q->d_mps2 = d_line;
        } else if (q->kappa == 0.0) {
            q->u_lim_mps = u_line; q->a_mps2 = a_line; q->d_mps2 = d_line;
        } else {
            double top = F * vp->r_max_radps / fabs(q->kappa), u;
            int e = -1, arc_met = 1;
            if (top > u_line) top = u_line;
            for (k = 0; mm->use && k < mm->narc; k++)
                if (mm->kappa[k] == q->kappa && mm->top[k] == top && mm->al[k] == a_line &&
                    mm->dl[k] == d_line) { e = k; break; }
            if (e >= 0) {
                q->u_lim_mps = mm->u[e]; q->a_mps2 = mm->a[e]; q->d_mps2 = mm->d[e];
                arc_met = mm->met[e];
                mm->hits++;
            } else {
                u = max_speed(vp, top, q->kappa, 0.0, 0.0, &mm->ss);
                if (!(u > 0.0)) { u = top; arc_met = 0; }
                q->u_lim_mps = u;
                q->a_mps2 = max_accel(vp, u, q->kappa, a_line, 1, &mm->ss);
                q->d_mps2 = max_accel(vp, u, q->kappa, d_line, -1, &mm->ss);
                e = mm->next;
                mm->next = (mm->next + 1) % SK_WS_ARC_MEMO;
                if (mm->narc < SK_WS_ARC_MEMO) mm->narc++;
                mm->kappa[e] = q->kappa; mm->top[e] = top; mm->al[e] = a_line;
                mm->dl[e] = d_line; mm->u[e] = u; mm->a[e] = q->a_mps2;
                mm->d[e] = q->d_mps2; mm->met[e] = arc_met;
            }
            if (!arc_met) ws->limits_met = 0;
        }
    }
}

/* ---- the speed profile ------------------------------------------------------------ */

static double piece_cap(const sk_ws_piece *q, double U)
{
    return q->u_lim_mps < U ? q->u_lim_mps : U;
}

static void add_seg(sk_ws_seg *seg, int *ns, double t0, double dur, double s0, double u0,
                    double a, int piece)
{
    if (seg) {
        sk_ws_seg *g = &seg[*ns];
        g->t0_s = t0; g->dur_s = dur; g->s0_m = s0; g->u0_mps = u0; g->a_mps2 = a;
        g->piece = piece;
    }
    (*ns)++;
}

#define SK_WS_SEG_PER_PIECE 7
#define SK_WS_SLOW 1e300        /* "time" of a profile that never arrives */

/* The profile for cruise speed U: its duration (profile time), and its segments if
   seg != NULL (room for SK_WS_SEG_PER_PIECE per piece). vb: npieces + 1 scratch
   (speeds at the piece ends). d_pre: braking rate from a start speed above the
   limits. */
static double profile(const sk_warmstart *ws, double U, double d_pre, double *vb,
                      sk_ws_seg *seg, int *nseg)
{
    const sk_ws_piece *pc = ws->piece;
    int np = ws->npieces, j, ns = 0;
    double u0 = ws->u0_mps, u02 = u0 * u0, t = 0.0;
    if (!ws->ramps) {
        for (j = 0; j < np; j++) {
            if (!(pc[j].len_m > 0.0)) continue;
            add_seg(seg, &ns, t, pc[j].len_m / U, pc[j].s0_m, U, 0.0, j);
            t += pc[j].len_m / U;
        }
        if (nseg) *nseg = ns;
        return t;
    }
    /* forward pass (start speed, caps at the piece ends, accelerations) */
    vb[0] = u0;
    for (j = 0; j < np; j++) {
        double bnd = 0.0, P, fwd;
        if (j + 1 < np) {
            double c0 = piece_cap(&pc[j], U), c1 = piece_cap(&pc[j + 1], U);
            bnd = c0 < c1 ? c0 : c1;
        } else if (ws->u_end_mps > 0.0) {
            /* the path end: the arrival speed */
            double c0 = piece_cap(&pc[j], U);
            bnd = c0 < ws->u_end_mps ? c0 : ws->u_end_mps;
        }
        bnd *= bnd;
        P = u02 - 2.0 * d_pre * (pc[j].s0_m + pc[j].len_m);
        if (P > bnd) bnd = P;
        fwd = vb[j] * vb[j] + 2.0 * pc[j].a_mps2 * pc[j].len_m;
        vb[j + 1] = sqrt(fwd < bnd ? fwd : bnd);
    }
    /* backward pass (at rest at the end, or at the arrival speed, decelerations) */
    if (vb[np] > ws->u_end_mps) vb[np] = ws->u_end_mps;
    for (j = np - 1; j >= 0; j--) {
        double bw = sqrt(vb[j + 1] * vb[j + 1] + 2.0 * pc[j].d_mps2 * pc[j].len_m);
        if (bw < vb[j]) vb[j] = bw;
    }
    /* each piece: u^2 = min(L1, L2, max(C, P)) with L1 = accelerating from the start
       speed, L2 = decelerating to the end speed, C = cap^2, P = braking from u0; all
       linear in x = s - s0: value A + B x */
    for (j = 0; j < np; j++) {
        const sk_ws_piece *q = &pc[j];
        double len = q->len_m, c = piece_cap(q, U), A[4], B[4], xs[8];
        int nx = 0, i, m;
        if (q->turn_rad != 0.0) {
            double dur = fabs(q->turn_rad / q->r_turn_radps);
            add_seg(seg, &ns, t, dur, q->s0_m, 0.0, 0.0, j);
            t += dur;
            continue;
        }
        if (!(len > 0.0)) continue;
        A[0] = vb[j] * vb[j]; B[0] = 2.0 * q->a_mps2;
        A[1] = vb[j + 1] * vb[j + 1] + 2.0 * q->d_mps2 * len; B[1] = -2.0 * q->d_mps2;
        A[2] = c * c; B[2] = 0.0;
        A[3] = u02 - 2.0 * d_pre * q->s0_m; B[3] = -2.0 * d_pre;
        xs[nx++] = 0.0;
        for (i = 0; i < 4; i++)
            for (m = i + 1; m < 4; m++) {
                double x;
                if (B[i] == B[m]) continue;
                x = (A[m] - A[i]) / (B[i] - B[m]);
                if (x > 0.0 && x < len) xs[nx++] = x;
            }
        xs[nx++] = len;
        for (i = 1; i < nx; i++) {        /* insertion sort of <= 8 points */
            double x = xs[i];
            for (m = i - 1; m >= 0 && xs[m] > x; m--) xs[m + 1] = xs[m];
            xs[m + 1] = x;
        }
        for (i = 0; i + 1 < nx; i++) {
            double xa = xs[i], xb = xs[i + 1], xm, h, best, ua, ub, dur;
            int act = 0, l;
            /* slivers between nearly equal crossing points (1e-15 m) would carry
               a meaningless acceleration (their speed change over their rounding-
               size duration): skipped, the next run starts where they end */
            if (!(xb - xa > 1e-9)) continue;
            xm = 0.5 * (xa + xb);
            /* active line at the middle */
            best = A[2] + B[2] * xm; act = 2;
            h = A[3] + B[3] * xm;
            if (h > best) { best = h; act = 3; }
            for (l = 0; l < 2; l++) {
                h = A[l] + B[l] * xm;
                if (h < best) { best = h; act = l; }
            }
            h = A[act] + B[act] * xa; ua = h > 0.0 ? sqrt(h) : 0.0;
            h = A[act] + B[act] * xb; ub = h > 0.0 ? sqrt(h) : 0.0;
            if (!(ua + ub > 0.0)) { if (nseg) *nseg = ns; return SK_WS_SLOW; }
            dur = 2.0 * (xb - xa) / (ua + ub);
            add_seg(seg, &ns, t, dur, q->s0_m + xa, ua, (ub - ua) / dur, j);
            t += dur;
        }
    }
    if (nseg) *nseg = ns;
    return t;
}

/* The segment at time t (clamped), the time into it (profile time). */
static const sk_ws_seg *seg_at(const sk_warmstart *ws, double t, double *dt)
{
    int lo = 0, hi = ws->nseg - 1, it;
    double tau;
    const sk_ws_seg *g;
    if (t < 0.0) t = 0.0;
    if (t > ws->t_max_s) t = ws->t_max_s;
    tau = t * ws->tscale;
    for (it = 0; it < 64 && lo < hi; it++) {
        int mid = (lo + hi + 1) / 2;
        if (ws->seg[mid].t0_s <= tau) lo = mid; else hi = mid - 1;
    }
    g = &ws->seg[lo];
    tau -= g->t0_s;
    if (tau > g->dur_s) tau = g->dur_s;
    if (tau < 0.0) tau = 0.0;
    *dt = tau;
    return g;
}

double sk_warmstart_s_of_t(const sk_warmstart *ws, double t, double *u, double *udot)
{
    double dt, s, uu, ts = ws->tscale;
    const sk_ws_seg *g;
    if (ws->nseg < 1) { if (u) *u = 0.0; if (udot) *udot = 0.0; return 0.0; }
    g = seg_at(ws, t, &dt);
    s = g->s0_m + g->u0_mps * dt + 0.5 * g->a_mps2 * dt * dt;
    uu = g->u0_mps + g->a_mps2 * dt;
    if (uu < 0.0) uu = 0.0;
    if (t >= ws->t_max_s && ws->ramps) { s = ws->L_m; uu = ws->u_end_mps / ts; }
    if (s > ws->L_m) s = ws->L_m;
    if (u) *u = uu * ts;
    if (udot) *udot = g->a_mps2 * ts * ts;
    return s;
}

/* The last steady state solved while sampling the grid: consecutive grid nodes on a
   stretch at cruise speed ask for the same (u, r) (bit for bit), and
   sk_vessel_steady_inputs is a pure function of them, so the stored answer is the
   one a new solve would give. */
typedef struct ws_steady {
    int ok;                      /* an answer is stored */
    double u, r;                 /* for these arguments */
    int rc;
    double v, XN[2];             /* what the solve left in v = 0, XN = {0, 0} */
    long hits;
} ws_steady;

/* sk_vessel_steady_inputs(vp, u, r, v, XN) with *v = 0 and XN = 0 on entry, through
   the one-entry store c (NULL: always solve) */
static int steady_at(const skerry_vessel_params *vp, double u, double r, double *v,
                     double XN[2], ws_steady *c)
{
    int rc;
    if (c && c->ok && same_bits(c->u, u) && same_bits(c->r, r)) {
        *v = c->v; XN[0] = c->XN[0]; XN[1] = c->XN[1];
        c->hits++;
        return c->rc;
    }
    *v = 0.0; XN[0] = XN[1] = 0.0;
    rc = sk_vessel_steady_inputs(vp, u, r, v, XN);
    if (c) {
        c->ok = 1; c->u = u; c->r = r; c->rc = rc;
        c->v = *v; c->XN[0] = XN[0]; c->XN[1] = XN[1];
    }
    return rc;
}

static int sample_at(const sk_warmstart *ws, double t, double x[6], double XN[2],
                     ws_steady *cache)
{
    double u = 0.0, ud = 0.0, s, psi, kap, v = 0.0, r, dt = 0.0;
    const double *M = ws->vessel->M;
    const sk_ws_piece *q;
    const sk_ws_seg *g;
    sk_vec2 p;
    int rc;
    if (ws->nseg < 1) {
        x[0] = x[1] = x[2] = x[3] = x[4] = x[5] = 0.0;
        XN[0] = XN[1] = 0.0;
        return -1;
    }
    g = seg_at(ws, t, &dt);
    q = &ws->piece[g->piece];
    s = sk_warmstart_s_of_t(ws, t, &u, &ud);
    if (q->turn_rad != 0.0) {
        /* turning on the spot */
        p = q->p0;
        psi = q->psi0_rad + q->r_turn_radps * dt;
        kap = 0.0;
        r = q->r_turn_radps * ws->tscale;
        u = 0.0; ud = 0.0;
    } else {
        double ds = s - q->s0_m;
        if (ds > q->len_m) ds = q->len_m;
        if (ds < 0.0) ds = 0.0;
        if (s >= ws->L_m) sk_warmstart_at_s(ws, ws->L_m, &p, &psi, &kap);
        else {
            p = piece_point(q->p0, q->psi0_rad, q->kappa, ds);
            psi = q->psi0_rad + q->kappa * ds;
            kap = q->kappa;
        }
        r = kap * u;
    }
    rc = steady_at(ws->vessel, u, r, &v, XN, cache);
    if (ud != 0.0) {
        double rd = kap * ud;
        XN[0] += M[0] * ud + M[2] * rd;
        XN[1] += M[6] * ud + M[8] * rd;
    }
    x[0] = p.x; x[1] = p.y; x[2] = psi; x[3] = u; x[4] = v; x[5] = r;
    return rc == 0 ? 0 : -1;
}

int sk_warmstart_sample(const sk_warmstart *ws, double t, double x[6], double XN[2])
{
    return sample_at(ws, t, x, XN, NULL);
}

double sk_warmstart_F(const sk_warmstart *ws, const double x[6], const double XN[2])
{
    double r = x[5], sg = ws->sigma_r_rad;
    return ws->K_e * (fabs(XN[0] * x[3]) + fabs(XN[1] * r)) +
           ws->K_t_W * (1.0 - exp(-r * r / (2.0 * sg * sg)));
}

#define SK_WS_BISECT_U 200      /* steps of the cruise speed search (either method) */
#define SK_WS_U_TOL 1e-13       /* the search ends when hi - lo <= SK_WS_U_TOL hi */

/* The cruise speed: the end of a search over [lo, hi] = [0, u_line] keeping
   profile(lo) > T >= profile(hi) (hi = u_line satisfies the right side on entry, and
   the "time" of U = 0 is infinite) until hi - lo <= SK_WS_U_TOL hi; returns hi.
   bisect = 1: plain bisection (about 45 profiles). Otherwise false position with the
   Illinois rule (Dowell & Jarratt 1971) on g(U) = profile(U) - T in the variable
   w = 1 / U, where g is nearly linear (the cruise stretches take length / U); a
   trial point is moved by 0.4 SK_WS_U_TOL hi towards the side the last trial did
   not land on, so that once the estimate is that close to the root the next two
   trials straddle it and the bracket closes; a bisection step is taken whenever
   the bracket has not halved within the last three steps. Both methods return a
   speed in the same bracket of the same width; they may differ in the last bits. */
static double cruise_speed(const sk_warmstart *ws, double hi, double ghi, double T,
                           double d_pre, double *vb, int bisect, int *evals)
{
    double lo = 0.0, glo = 0.0, w_before = hi, xp = 0.0, gp = 0.0;
    int it, last = 0, since = 0;     /* last: +1 lo moved last, -1 hi moved last */
    /* xp, gp: the hi end before the last one (xp = 0: none) */
    for (it = 0; it < SK_WS_BISECT_U && hi - lo > SK_WS_U_TOL * hi; it++) {
        double x, g, step = 0.4 * SK_WS_U_TOL * hi;
        if (bisect) x = 0.5 * (lo + hi);
        else {
            if (since >= 3) {            /* slow progress: bisect once */
                x = 0.5 * (lo + hi);
                since = 0; w_before = hi - lo;
            } else {
                if (lo > 0.0) {
                    /* the zero of the line through (1/lo, glo), (1/hi, ghi) */
                    double wl = 1.0 / lo, wh = 1.0 / hi;
                    x = 1.0 / (wh + (wl - wh) * (-ghi / (glo - ghi)));
                } else if (xp > 0.0) {
                    /* no lo end yet: the secant through the last two hi ends (the
                       model g + T = alpha / U + beta) */
                    double wp = 1.0 / xp, wh = 1.0 / hi;
                    x = 1.0 / (wh + (wp - wh) * (-ghi / (gp - ghi)));
                } else {                 /* only hi known: g + T proportional to 1/U */
                    x = hi * (ghi + T) / T;
                }
                if (last > 0) x += step; else if (last < 0) x -= step;
            }
            if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);   /* also NaN */
        }
        g = profile(ws, x, d_pre, vb, NULL, NULL) - T;
        (*evals)++;
        if (g > 0.0) {
            if (last > 0) ghi *= 0.5;    /* Illinois: the stale end's value halved */
            lo = x; glo = g; last = 1;
        } else {
            if (last < 0) glo *= 0.5;
            xp = hi; gp = ghi;
            hi = x; ghi = g; last = -1;
        }
        if (!bisect) {
            /* while lo = 0 the bracket is [0, hi]: secant steps, bisection after 8 */
            if (lo == 0.0) { if (it >= 7) since = 3; }
            else if (hi - lo <= 0.5 * w_before) { w_before = hi - lo; since = 0; }
            else since++;
        }
    }
    return hi;
}

/* Speed limits, the cruise speed and the profile. vb: npieces + 1 scratch; seg: room
   for SK_WS_SEG_PER_PIECE * npieces + 1. */
static skerry_status timing(sk_warmstart *ws, const sk_ws_params *prm, double *vb,
                            sk_ws_seg *seg, ws_memo *mm)
{
    const skerry_vessel_params *vp = prm->vessel;
    double L = ws->L_m, T, Tp, U, d_pre = 0.0;
    int j;
    T = prm->t_max_s > 0.0 ? prm->t_max_s : L / prm->u_nom_mps;
    if (!(T > 0.0) || !sk_finite(T)) return SKERRY_E_ARG;
    ws->t_max_s = T;
    ws->ramps = prm->ramps;
    ws->u0_mps = prm->ramps ? prm->u0_mps : 0.0;
    ws->u_end_mps = prm->ramps ? prm->u_end_mps : 0.0;
    ws->t_min_s = 0.0;
    ws->t_max_raised = 0;
    ws->limits_met = 1;
    ws->n_slowed = 0;
    ws->seg = seg;
    if (!prm->ramps) {
        U = L / T;
        ws->u_line_mps = U;
        for (j = 0; j < ws->npieces; j++) ws->piece[j].u_lim_mps = U;
    } else {
        double m11 = vp->M[0], a_acc, a_dec, hi, t_hi;
        if (!(m11 > 0.0) || !(vp->X_max_N > 0.0) || !(vp->X_min_N <= 0.0)) return SKERRY_E_ARG;
        a_acc = prm->accel_frac * vp->X_max_N / m11;
        a_dec = prm->accel_frac * (vp->X_min_N < 0.0 ? -vp->X_min_N : vp->X_max_N) / m11;
        piece_limits(ws, vp, a_acc, a_dec, mm);
        d_pre = a_dec;
        for (j = 0; j < ws->npieces; j++)
            if (ws->piece[j].kappa == 0.0 && ws->piece[j].turn_rad == 0.0) {
                d_pre = ws->piece[j].d_mps2;
                break;
            }
        hi = ws->u_line_mps;
        t_hi = profile(ws, hi, d_pre, vb, NULL, NULL);
        ws->t_min_s = t_hi;
        if (t_hi > T && prm->t_max_s <= 0.0 && t_hi < SK_WS_SLOW) {
            /* L / u_nom is too short for the vessel (a short route from rest, turns on
               the spot): take a feasible t_max instead */
            T = SK_WS_TMIN_MARGIN * t_hi;
            ws->t_max_s = T;
            ws->t_max_raised = 1;
        }
        if (t_hi > T) ws->limits_met = 0;     /* t_max too short for the limits */
        else hi = cruise_speed(ws, hi, t_hi - T, T, d_pre, vb, prm->u_bisect, &ws->u_profiles);
        U = hi;
        for (j = 0; j < ws->npieces; j++)
            if ((ws->piece[j].kappa != 0.0 || ws->piece[j].turn_rad != 0.0) &&
                ws->piece[j].u_lim_mps < U)
                ws->n_slowed++;
    }
    ws->U_mps = U;
    Tp = profile(ws, U, d_pre, vb, seg, &ws->nseg);
    if (!(Tp > 0.0) || !(Tp < SK_WS_SLOW) || ws->nseg < 1) return SKERRY_E_ARG;
    /* the arrival speed not reached (the last stretch too short to accelerate) */
    if (prm->ramps && vb[ws->npieces] < (1.0 - 1e-9) * ws->u_end_mps) ws->limits_met = 0;
    ws->tscale = Tp / T;
    /* the first and the last constant-acceleration runs */
    ws->t_acc_s = ws->t_dec_s = 0.0;
    for (j = 0; j < ws->nseg && seg[j].a_mps2 != 0.0 &&
                (seg[j].a_mps2 > 0.0) == (seg[0].a_mps2 > 0.0); j++)
        ws->t_acc_s += seg[j].dur_s / ws->tscale;
    for (j = ws->nseg - 1; j >= 0 && seg[j].a_mps2 < 0.0; j--)
        ws->t_dec_s += seg[j].dur_s / ws->tscale;
    return SKERRY_OK;
}

skerry_status sk_warmstart_build(const sk_vec2 *path, int n, sk_edge_index *ix,
                                 const sk_ws_params *prm, sk_arena *a, sk_warmstart *out)
{
    const skerry_vessel_params *vp;
    sk_vec2 *p, *d;
    double *len, *beta, *T, *vb, Lpoly = 0.0, psi_first, Uref, Rmax, L;
    double psi_lead = 0.0, lead_L = 0.0;
    sk_ws_piece *pc;
    sk_ws_seg *seg;
    size_t maxpc;
    int i, m, np, N, k, round, nlead = 0;
    skerry_status st;
    ws_memo memo;
    ws_steady steady;
    if (!out) return SKERRY_E_ARG;
    out->memo_hits = 0;
    out->u_profiles = 0;
    out->npieces = 0; out->piece = NULL; out->N = 0;
    out->nseg = 0; out->seg = NULL; out->tscale = 1.0;
    out->t = out->x = out->XN = out->J = NULL;
    out->cost = 0.0;
    out->lead_kind = SK_WS_LEAD_NONE; out->lead_pieces = 0;
    out->lead_len_m = 0.0; out->lead_radius_m = 0.0;
    out->psi_start_rad = out->psi_end_rad = 0.0;
    out->u_end_mps = 0.0; out->t_min_s = 0.0; out->t_max_raised = 0;
    out->reason[0] = '\0';
    if (!path || !ix || !prm || !a || !prm->vessel || n < 2) return SKERRY_E_ARG;
    vp = prm->vessel;
    if (!sk_finite(prm->clearance_m) || prm->clearance_m < 0.0 || !sk_finite(prm->t_max_s) ||
        !sk_finite(prm->u_nom_mps) || (prm->t_max_s <= 0.0 && !(prm->u_nom_mps > 0.0)) ||
        !sk_finite(prm->dt_nom_s) || (prm->N <= 0 && !(prm->dt_nom_s > 0.0)) ||
        !sk_finite(prm->radius_max_m) || !sk_finite(prm->K_e) || !sk_finite(prm->K_t_W) ||
        !sk_finite(prm->sigma_r_rad) || !(prm->sigma_r_rad > 0.0) ||
        (prm->ramps != 0 && prm->ramps != 1) || !sk_finite(prm->accel_frac) ||
        !(prm->accel_frac > 0.0) || !sk_finite(prm->u0_mps) || prm->u0_mps < 0.0 ||
        !sk_finite(prm->psi0_rad) || !sk_finite(prm->chord_sag_m) || !(prm->chord_sag_m > 0.0) ||
        prm->psi0_set < 0 || prm->psi0_set > 2 || !sk_finite(prm->v0_mps) ||
        !sk_finite(prm->r0_radps) || (prm->goal_psi_set != 0 && prm->goal_psi_set != 1) ||
        !sk_finite(prm->goal_psi_rad) || !sk_finite(prm->u_end_mps) || prm->u_end_mps < 0.0 ||
        prm->u_end_mps > vp_max_u(prm->vessel))
        return SKERRY_E_ARG;
    if (prm->radius_max_m <= 0.0 && !(vp->r_max_radps > 0.0)) return SKERRY_E_ARG;
    ws_memo_init(&memo, !prm->reference);
    steady.ok = 0; steady.hits = 0;
    for (i = 0; i < n; i++)
        if (!sk_finite(path[i].x) || !sk_finite(path[i].y)) return SKERRY_E_ARG;

    /* room for two more polyline points (a goal approach, a way back to the start
       point) and for the start manoeuvre's and the goal turn's pieces */
    p = SK_NEW(a, sk_vec2, (size_t)n + 2);
    d = SK_NEW(a, sk_vec2, (size_t)n + 2);
    len = SK_NEW(a, double, (size_t)n + 2);
    beta = SK_NEW(a, double, (size_t)n + 2);
    T = SK_NEW(a, double, (size_t)n + 2);
    maxpc = 2 * ((size_t)n + 2) + 4;
    pc = SK_NEW(a, sk_ws_piece, maxpc);
    vb = SK_NEW(a, double, maxpc + 1);
    seg = SK_NEW(a, sk_ws_seg, SK_WS_SEG_PER_PIECE * maxpc + 1);
    if (!p || !d || !len || !beta || !T || !pc || !vb || !seg) return SKERRY_E_NOMEM;
    m = 0;
    p[m++] = path[0];
    for (i = 1; i < n; i++)
        if (sk_v2_dist(path[i], p[m - 1]) > SK_WS_DUP_M) p[m++] = path[i];
    if (m < 2) return SKERRY_E_ARG;
    if (prm->goal_psi_set && prm->u_end_mps > 0.0 && prm->ramps) {
        st = goal_approach(prm, ix, p, &m, out);
        if (st != SKERRY_OK) return st;
    }
    if (prm->psi0_set == 2) {
        st = start_manoeuvre(prm, ix, p, &m, pc, &nlead, &psi_lead, out, &memo.ss);
        if (st != SKERRY_OK) return st;
        for (i = 0; i < nlead; i++) lead_L += pc[i].len_m;
    }
    for (i = 0; i + 1 < m; i++) {
        len[i] = sk_v2_dist(p[i], p[i + 1]);
        d[i] = sk_v2_scale(sk_v2_sub(p[i + 1], p[i]), 1.0 / len[i]);
        Lpoly += len[i];
    }
    beta[0] = beta[m - 1] = 0.0;
    for (i = 1; i + 1 < m; i++)
        beta[i] = atan2(sk_v2_cross(d[i - 1], d[i]), sk_v2_dot(d[i - 1], d[i]));
    psi_first = atan2(d[0].y, d[0].x);
    if (prm->psi0_set == 2) psi_first = psi_lead;
    else if (prm->psi0_set)
        psi_first += 2.0 * SK_WS_PI * floor((prm->psi0_rad - psi_first) / (2.0 * SK_WS_PI) + 0.5);

    /* radius cap from the cruise speed; two rounds because the speed depends on the
       length, which depends on the radii */
    Uref = prm->t_max_s > 0.0 ? Lpoly / prm->t_max_s : prm->u_nom_mps;
    np = 0; L = 0.0;
    for (round = 0; round < 2; round++) {
        Rmax = prm->radius_max_m > 0.0 ? prm->radius_max_m
                                       : SK_WS_RADIUS_MARGIN * Uref / vp->r_max_radps;
        np = layout(p, m, d, len, beta, psi_first, Rmax, prm->clearance_m,
                    prm->chord_sag_m, ix, T, pc + nlead, &out->n_arcs, &out->n_shrunk,
                    &out->n_sharp, &L);
        for (i = nlead; i < nlead + np; i++) pc[i].s0_m += lead_L;
        np += nlead;
        L += lead_L;
        {
            /* the heading at the end; with a goal heading (at rest) a turn on the
               spot to its nearest branch */
            const sk_ws_piece *q = &pc[np - 1];
            double psi_last = q->psi0_rad + q->kappa * q->len_m + q->turn_rad;
            if (prm->goal_psi_set && !(prm->u_end_mps > 0.0)) {
                double tg = wrap_pi(prm->goal_psi_rad - psi_last);
                if (fabs(tg) > 1e-12) {
                    piece_init(&pc[np], L, 0.0, 0.0, p[m - 1], psi_last);
                    pc[np].turn_rad = tg;
                    np++;
                    psi_last += tg;
                }
            }
            out->psi_end_rad = psi_last;
        }
        out->npieces = np; out->piece = pc; out->L_m = L; out->radius_max_m = Rmax;
        out->lead_pieces = nlead;
        out->vessel = vp;
        if (!(L > 0.0)) return SKERRY_E_ARG;
        st = timing(out, prm, vb, seg, &memo);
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
        if (sample_at(out, out->t[k], x, u, prm->reference ? NULL : &steady) != 0)
            out->steady_failures++;
        if (k == 0 && prm->psi0_set == 2) {
            /* node 0 is the start state as given (the steady state of the first piece
               differs in v and r; the NLP starts from the given state) */
            x[0] = path[0].x; x[1] = path[0].y; x[2] = prm->psi0_rad;
            x[3] = prm->u0_mps; x[4] = prm->v0_mps; x[5] = prm->r0_radps;
        }
        if (u[0] < vp->X_min_N || u[0] > vp->X_max_N || u[1] < vp->N_min_Nm ||
            u[1] > vp->N_max_Nm || fabs(x[5]) > vp->r_max_radps ||
            x[3] > vp->u_max_mps || fabs(x[4]) > vp->v_max_mps)
            out->input_violations++;
    }
    out->psi_start_rad = out->x[2];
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
    out->memo_hits = memo.hits + memo.ss.hits + steady.hits;
    return SKERRY_OK;
}
