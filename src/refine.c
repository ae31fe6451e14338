/* Step 2a: line-of-sight waypoint reduction and iterative corner cutting
   (Bhattacharya & Gavrilova 2008). See refine.h. */
#include "refine.h"
#include <math.h>

#define SK_REFINE_DEFAULT_POINTS 4096
#define SK_REFINE_DUP_M 1e-9

static int finite(double x) { return (x - x) == 0.0; }

void sk_refine_params_default(sk_refine_params *p, double clearance_m)
{
    p->clearance_m = clearance_m;
    p->tol_abs_m = 0.1;
    p->tol_rel = 1e-4;
    p->min_cut_gain_m = 0.01;
    p->max_passes = 64;
    p->bisect_iters = 20;
    p->max_points = SK_REFINE_DEFAULT_POINTS;
}

double sk_path_length(const sk_vec2 *p, int n)
{
    double L = 0.0;
    int i;
    for (i = 0; i + 1 < n; i++) L += sk_v2_dist(p[i], p[i + 1]);
    return L;
}

typedef struct rctx {
    sk_edge_index *ix;
    double c;
    long checks;
} rctx;

static int clear(rctx *r, sk_vec2 a, sk_vec2 b)
{
    r->checks++;
    return sk_edge_index_segment_clear(r->ix, a, b, r->c);
}

/* Greedy line of sight: from the current point jump to the farthest later point
   that it sees with clearance. in[i] -> in[i+1] must be clear for every i (then the
   scan always ends). Writes at most n points to out, returns their count. */
static int los_reduce(rctx *r, const sk_vec2 *in, int n, sk_vec2 *out)
{
    int i = 0, m = 0;
    out[m++] = in[0];
    while (i < n - 1) {                 /* i strictly increases: at most n-1 rounds */
        int j = n - 1;
        while (j > i + 1 && !clear(r, in[i], in[j])) j--;
        out[m++] = in[j];
        i = j;
    }
    return m;
}

/* One pass of corner cutting over in[0..n-1] into out (capacity cap). Returns the
   output count; *gain gets the length gained, *cuts the cuts made. */
static int cut_pass(rctx *r, const sk_refine_params *prm, const sk_vec2 *in, int n,
                    sk_vec2 *out, int cap, double *gain, int *cuts, int *saturated)
{
    int i, m = 0;
    double g_total = 0.0;
    out[m++] = in[0];
    for (i = 1; i < n - 1; i++) {
        sk_vec2 A = out[m - 1], B = in[i], C = in[i + 1];
        double lab = sk_v2_dist(A, B), lbc = sk_v2_dist(B, C);
        sk_vec2 uA, uC, P, Q;
        double g_unit, smax, s, lo, hi;
        int k, endP, endQ;
        if (lab <= SK_REFINE_DUP_M) continue;        /* B duplicates A: drop it */
        if (lbc <= SK_REFINE_DUP_M) { out[m++] = B; continue; }
        uA = sk_v2_scale(sk_v2_sub(A, B), 1.0 / lab);
        uC = sk_v2_scale(sk_v2_sub(C, B), 1.0 / lbc);
        /* symmetric cut by s: |PB| + |BQ| - |PQ| = s (2 - |uA - uC|) */
        g_unit = 2.0 - sk_v2_norm(sk_v2_sub(uA, uC));
        smax = lab < lbc ? lab : lbc;
        if (g_unit * smax < prm->min_cut_gain_m) { out[m++] = B; continue; }
        if (m + 2 + (n - 1 - i) > cap) { *saturated = 1; out[m++] = B; continue; }
        if (clear(r, sk_v2_add(B, sk_v2_scale(uA, smax)), sk_v2_add(B, sk_v2_scale(uC, smax)))) {
            s = smax;
        } else {
            lo = 0.0; hi = smax;
            for (k = 0; k < prm->bisect_iters; k++) {
                double mid = 0.5 * (lo + hi);
                if ((hi - lo) * g_unit < 0.25 * prm->min_cut_gain_m) break;
                if (clear(r, sk_v2_add(B, sk_v2_scale(uA, mid)), sk_v2_add(B, sk_v2_scale(uC, mid))))
                    lo = mid;
                else
                    hi = mid;
            }
            s = lo;
        }
        if (s * g_unit < prm->min_cut_gain_m) { out[m++] = B; continue; }
        endP = (s >= lab);
        endQ = (s >= lbc);
        P = endP ? A : sk_v2_add(B, sk_v2_scale(uA, s));
        Q = endQ ? C : sk_v2_add(B, sk_v2_scale(uC, s));
        g_total += lab + lbc - (endP ? 0.0 : lab - s) - (endQ ? 0.0 : lbc - s)
                   - sk_v2_dist(P, Q);
        (*cuts)++;
        if (!endP) out[m++] = P;
        if (!endQ) out[m++] = Q;
        /* endQ: Q is C, which the next corner (or the end) appends */
    }
    out[m++] = in[n - 1];
    *gain = g_total;
    return m;
}

skerry_status sk_refine(const sk_vec2 *path, int n, sk_edge_index *ix,
                        const sk_refine_params *prm, sk_arena *a, sk_refine_result *out)
{
    rctx r;
    sk_vec2 *b0, *b1, *t;
    int cap, i, m, pass;
    double L;
    if (!out) return SKERRY_E_ARG;
    out->pt = NULL; out->n = 0;
    out->length_in_m = out->length_los_m = out->length_m = 0.0;
    out->n_los = 0; out->passes = 0; out->cuts = 0; out->checks = 0;
    out->converged = 0; out->saturated = 0;
    if (!path || !ix || !prm || !a || n < 2) return SKERRY_E_ARG;
    if (!finite(prm->clearance_m) || prm->clearance_m < 0.0 || !finite(prm->tol_abs_m) ||
        prm->tol_abs_m < 0.0 || !finite(prm->tol_rel) || prm->tol_rel < 0.0 ||
        !finite(prm->min_cut_gain_m) || prm->min_cut_gain_m <= 0.0 ||
        prm->max_passes < 0 || prm->bisect_iters < 0 || prm->bisect_iters > 200)
        return SKERRY_E_ARG;
    cap = prm->max_points > 0 ? prm->max_points : SK_REFINE_DEFAULT_POINTS;
    if (cap < 2) return SKERRY_E_ARG;
    if (n > cap) return SKERRY_E_CAPACITY;
    for (i = 0; i < n; i++)
        if (!finite(path[i].x) || !finite(path[i].y)) return SKERRY_E_ARG;
    r.ix = ix; r.c = prm->clearance_m; r.checks = 0;

    b0 = SK_NEW(a, sk_vec2, cap);
    b1 = SK_NEW(a, sk_vec2, cap);
    if (!b0 || !b1) return SKERRY_E_NOMEM;

    /* drop consecutive duplicates, check the input keeps the clearance */
    m = 0;
    b0[m++] = path[0];
    for (i = 1; i < n; i++) {
        if (sk_v2_dist(path[i], b0[m - 1]) <= SK_REFINE_DUP_M) continue;
        if (!clear(&r, b0[m - 1], path[i])) { out->checks = r.checks; return SKERRY_E_ARG; }
        b0[m++] = path[i];
    }
    if (m < 2) {                       /* start == goal */
        b0[m++] = path[n - 1];
    }
    out->length_in_m = sk_path_length(b0, m);

    m = los_reduce(&r, b0, m, b1);
    t = b0; b0 = b1; b1 = t;
    out->n_los = m;
    out->length_los_m = L = sk_path_length(b0, m);

    for (pass = 0; pass < prm->max_passes; pass++) {
        double gain = 0.0;
        int m2;
        m2 = cut_pass(&r, prm, b0, m, b1, cap, &gain, &out->cuts, &out->saturated);
        t = b0; b0 = b1; b1 = t;
        m = m2;
        out->passes = pass + 1;
        L = sk_path_length(b0, m);
        if (gain < prm->tol_abs_m || gain < prm->tol_rel * L) { out->converged = 1; break; }
    }
    if (m > 2) {
        m = los_reduce(&r, b0, m, b1);
        t = b0; b0 = b1; b1 = t;
    }
    out->pt = b0;
    out->n = m;
    out->length_m = sk_path_length(b0, m);
    out->checks = r.checks;
    if (!out->converged && prm->max_passes > 0) return SKERRY_E_INTERNAL;
    if (prm->max_passes == 0) out->converged = 1;
    return SKERRY_OK;
}
