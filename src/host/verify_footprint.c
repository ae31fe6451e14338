/* SPDX-License-Identifier: BSD-3-Clause */
/* The host verifier (sk_verifier_footprint): src/host/verify.c behind the
   verification stage. The solution is flown per interval from the NLP's node states
   (sk_verify_run's default mode); the warm-start poses are checked by
   sk_verify_samples (analytic footprint clearance, swept libccd tests, in water). */
#include "verifier.h"
#include "verify.h"
#include "nlp.h"
#include <string.h>

static skerry_status footprint_solution(const sk_verify_job *j, const double *w, int N,
                                        double t_max, sk_arena *a, sk_verify_out *vo)
{
    size_t mark = sk_arena_mark(a);
    double *u = SK_NEW(a, double, 2 * (size_t)N);
    double *xn = SK_NEW(a, double, SK_NLP_NX * ((size_t)N + 1));
    sk_verify_report vr;
    sk_verify_options vopt;
    skerry_status st;
    int k;
    if (!u || !xn) { sk_arena_reset(a, mark); return SKERRY_E_NOMEM; }
    for (k = 0; k < N; k++) { u[2 * k] = w[SK_NLP_UI(k)]; u[2 * k + 1] = w[SK_NLP_UI(k) + 1]; }
    for (k = 0; k <= N; k++) memcpy(xn + SK_NLP_NX * k, w + SK_NLP_XI(k), SK_NLP_NX * sizeof *xn);
    memset(&vr, 0, sizeof vr);
    sk_verify_options_default(&vopt);
    vopt.budget = j->budget;
    st = sk_verify_run(j->vessel, j->ix, j->x0, u, N, t_max, xn, j->goal, j->clearance_m,
                       &vopt, a, &vr, NULL);
    sk_arena_reset(a, mark);
    vo->ok = st == SKERRY_OK && vr.verified;
    vo->min_clearance_m = vr.min_clearance_m;
    vo->goal_error_m = vr.goal_error_m;
    vo->why = st == SKERRY_E_BUDGET ? "the budget ended the verification"
            : st != SKERRY_OK ? "the simulation failed"
            : !vr.gaps_ok ? "an interval ends off its next node (or the plan off the start)"
            : !vr.bounds_ok ? "a state or input breaks the vessel's bounds"
            : !vr.verified ? "clearance or goal not met" : "";
    return st == SKERRY_E_NOMEM ? st : SKERRY_OK;
}

static skerry_status footprint_samples(const sk_verify_job *j, const skerry_sample *smp,
                                       int n, sk_arena *a, sk_verify_out *vo)
{
    sk_verify_report vr;
    sk_verify_options vopt;
    skerry_status st;
    memset(&vr, 0, sizeof vr);
    sk_verify_options_default(&vopt);
    vopt.budget = j->budget;
    st = sk_verify_samples(j->vessel, j->ix, smp, n, j->goal, j->clearance_m, &vopt, a, &vr);
    vo->ok = st == SKERRY_OK && vr.clearance_ok && vr.swept_hits == 0 && vr.in_water &&
             vr.bounds_ok;
    vo->min_clearance_m = vr.min_clearance_m;
    vo->goal_error_m = vr.goal_error_m;
    vo->why = st == SKERRY_E_BUDGET ? "the budget ended the check"
            : st != SKERRY_OK ? "the samples could not be checked"
            : !vr.bounds_ok ? "a state or input breaks the vessel's bounds"
            : !(vr.clearance_ok && vr.swept_hits == 0 && vr.in_water)
              ? "it comes within the clearance of land" : "";
    return st == SKERRY_E_NOMEM ? st : SKERRY_OK;
}

const sk_verifier *sk_verifier_footprint(void)
{
    static const sk_verifier v = { "footprint", footprint_solution, footprint_samples };
    return &v;
}
