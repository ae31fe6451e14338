/* SPDX-License-Identifier: BSD-3-Clause */
/* The Ipopt back end: the only file that includes Ipopt (its C interface,
 * IpStdCInterface.h). Host builds only; Ipopt's own heap use is the documented
 * exception to the no-malloc rule of the core.
 *
 * - Options: print_level (default 0) plus "sb yes" (no banner), max_iter, tol,
 *   hessian_approximation limited-memory (lbfgs), derivative_test first-order /
 *   second-order, and free "name value" lines (extra_options).
 * - Wall-clock budget: checked in the intermediate callback (CLOCK_MONOTONIC); when
 *   exceeded the callback returns false, Ipopt stops with User_Requested_Stop, and the
 *   result says SKERRY_W_BUDGET. prob->w0 then holds Ipopt's current iterate.
 * - Current iterate during the solve: Ipopt 3.11's intermediate callback does not pass
 *   x. We copy x in every evaluation callback that is called with new_x = true; when
 *   the intermediate callback runs, the last such x is the accepted iterate (the line
 *   search stops at the first accepted trial point and the derivatives at it are then
 *   evaluated with new_x = false). That copy is what prob->on_iteration receives.
 * - Ipopt's ApplicationReturnStatus is mapped to skerry_status in sk_ipopt_status()
 *   only.
 * Compiles against Ipopt 3.11 (Bool = int, Number, Index; header in coin/) and 3.14
 * (bool, ipnumber, ipindex; header in coin-or/): pkg-config's --cflags points into the
 * right folder, and IpoptConfig.h gives the version. */
#define _POSIX_C_SOURCE 200809L
#include "skerry_stage.h"
#include "IpoptConfig.h"
#include "IpStdCInterface.h"
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#if defined(IPOPT_VERSION_MAJOR) && defined(IPOPT_VERSION_MINOR) \
    && (IPOPT_VERSION_MAJOR > 3 || (IPOPT_VERSION_MAJOR == 3 && IPOPT_VERSION_MINOR >= 14))
#include <stdbool.h>
typedef bool sk_ipbool;
typedef ipnumber sk_ipnum;
typedef ipindex sk_ipidx;
#define SK_IP_TRUE true
#define SK_IP_FALSE false
#else
typedef Bool sk_ipbool;
typedef Number sk_ipnum;
typedef Index sk_ipidx;
#define SK_IP_TRUE TRUE
#define SK_IP_FALSE FALSE
#endif

/* our problem is in double and int */
typedef char sk_ip_check_num[sizeof(sk_ipnum) == sizeof(double) ? 1 : -1];
typedef char sk_ip_check_idx[sizeof(sk_ipidx) == sizeof(int) ? 1 : -1];

typedef struct ipctx {
    skerry_nlp_problem *prob;
    double t0, budget_s;
    int budget_hit, user_stop, iter;
    double *last_x;
    int have_x;
} ipctx;

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void seen_x(ipctx *c, const sk_ipnum *x, sk_ipbool new_x)
{
    if (new_x && c->last_x) {
        memcpy(c->last_x, x, sizeof(double) * (size_t)c->prob->n);
        c->have_x = 1;
    }
}

static sk_ipbool ip_f(sk_ipidx n, sk_ipnum *x, sk_ipbool new_x, sk_ipnum *obj, UserDataPtr ud)
{
    ipctx *c = ud;
    (void)n;
    seen_x(c, x, new_x);
    return c->prob->f(c->prob->ctx, x, obj) == 0 ? SK_IP_TRUE : SK_IP_FALSE;
}

static sk_ipbool ip_grad(sk_ipidx n, sk_ipnum *x, sk_ipbool new_x, sk_ipnum *g, UserDataPtr ud)
{
    ipctx *c = ud;
    (void)n;
    seen_x(c, x, new_x);
    return c->prob->grad_f(c->prob->ctx, x, g) == 0 ? SK_IP_TRUE : SK_IP_FALSE;
}

static sk_ipbool ip_g(sk_ipidx n, sk_ipnum *x, sk_ipbool new_x, sk_ipidx m, sk_ipnum *g,
                      UserDataPtr ud)
{
    ipctx *c = ud;
    (void)n;
    seen_x(c, x, new_x);
    if (m == 0) return SK_IP_TRUE;   /* bounds only: no constraint callbacks needed */
    return c->prob->g(c->prob->ctx, x, g) == 0 ? SK_IP_TRUE : SK_IP_FALSE;
}

static sk_ipbool ip_jac(sk_ipidx n, sk_ipnum *x, sk_ipbool new_x, sk_ipidx m, sk_ipidx nele,
                        sk_ipidx *ir, sk_ipidx *jc, sk_ipnum *v, UserDataPtr ud)
{
    ipctx *c = ud;
    (void)n; (void)nele;
    if (m == 0) return SK_IP_TRUE;
    if (!v) return c->prob->jac_structure(c->prob->ctx, ir, jc) == 0 ? SK_IP_TRUE : SK_IP_FALSE;
    seen_x(c, x, new_x);
    return c->prob->jac_values(c->prob->ctx, x, v) == 0 ? SK_IP_TRUE : SK_IP_FALSE;
}

static sk_ipbool ip_h(sk_ipidx n, sk_ipnum *x, sk_ipbool new_x, sk_ipnum obj_factor,
                      sk_ipidx m, sk_ipnum *lambda, sk_ipbool new_lambda, sk_ipidx nele,
                      sk_ipidx *ir, sk_ipidx *jc, sk_ipnum *v, UserDataPtr ud)
{
    ipctx *c = ud;
    (void)n; (void)m; (void)nele; (void)new_lambda;
    if (!c->prob->hess_values) return SK_IP_FALSE;
    if (!v) return c->prob->hess_structure(c->prob->ctx, ir, jc) == 0 ? SK_IP_TRUE : SK_IP_FALSE;
    seen_x(c, x, new_x);
    return c->prob->hess_values(c->prob->ctx, x, obj_factor, lambda, v) == 0 ? SK_IP_TRUE
                                                                             : SK_IP_FALSE;
}

/* One intermediate-callback context per solve: Ipopt's C interface passes user_data
   to the intermediate callback as well. */
static sk_ipbool ip_iter(sk_ipidx alg_mod, sk_ipidx iter, sk_ipnum obj, sk_ipnum inf_pr,
                         sk_ipnum inf_du, sk_ipnum mu, sk_ipnum d_norm, sk_ipnum reg,
                         sk_ipnum alpha_du, sk_ipnum alpha_pr, sk_ipidx ls, UserDataPtr ud)
{
    ipctx *c = ud;
    (void)alg_mod; (void)mu; (void)d_norm; (void)reg; (void)alpha_du; (void)alpha_pr; (void)ls;
    c->iter = iter;
    if (c->prob->on_iteration
        && c->prob->on_iteration(c->prob->ctx, iter, obj, inf_pr, inf_du,
                                 c->have_x ? c->last_x : NULL) != 0) {
        c->user_stop = 1;
        return SK_IP_FALSE;
    }
    if (c->budget_s > 0.0 && mono_s() - c->t0 > c->budget_s) {
        c->budget_hit = 1;
        return SK_IP_FALSE;
    }
    return SK_IP_TRUE;
}

/* the shared raw codes of skerry_stage.h are Ipopt's numbers (compile-time check) */
typedef char sk_ipopt_raw_codes_match[((int)Solve_Succeeded == (int)SKERRY_NLP_RAW_NONE &&
                                       (int)User_Requested_Stop == (int)SKERRY_NLP_RAW_STOPPED) ? 1 : -1];

/* The one place where Ipopt's return code (its ApplicationReturnStatus, by name)
   becomes ours; raw_status keeps Ipopt's number. */
static skerry_status sk_ipopt_status(int raw, int budget_hit, int user_stop, const char **text)
{
    switch (raw) {
    case Solve_Succeeded: *text = "Ipopt: optimal solution found"; return SKERRY_OK;
    case Solved_To_Acceptable_Level:
        *text = "Ipopt: solved to acceptable level"; return SKERRY_OK;
    case Infeasible_Problem_Detected:
        *text = "Ipopt: converged to a point of local infeasibility"; return SKERRY_E_BACKEND;
    case Search_Direction_Becomes_Too_Small:
        *text = "Ipopt: search direction becomes too small"; return SKERRY_E_BACKEND;
    case Diverging_Iterates: *text = "Ipopt: iterates diverging"; return SKERRY_E_BACKEND;
    case User_Requested_Stop:
        *text = budget_hit ? "Ipopt: stopped by the wall-clock budget"
              : user_stop ? "Ipopt: stopped by the iterate callback"
                          : "Ipopt: stopped at user request";
        return SKERRY_W_BUDGET;
    case Feasible_Point_Found: *text = "Ipopt: feasible point found"; return SKERRY_OK;
    case Maximum_Iterations_Exceeded:
        *text = "Ipopt: maximum number of iterations exceeded"; return SKERRY_W_BUDGET;
    case Restoration_Failed:
        *text = "Ipopt: restoration phase failed"; return SKERRY_E_BACKEND;
    case Error_In_Step_Computation:
        *text = "Ipopt: error in step computation"; return SKERRY_E_BACKEND;
    case Maximum_CpuTime_Exceeded:
        *text = "Ipopt: maximum CPU time exceeded"; return SKERRY_W_BUDGET;
    case Not_Enough_Degrees_Of_Freedom:
        *text = "Ipopt: not enough degrees of freedom"; return SKERRY_E_ARG;
    case Invalid_Problem_Definition:
        *text = "Ipopt: invalid problem definition"; return SKERRY_E_ARG;
    case Invalid_Option: *text = "Ipopt: invalid option"; return SKERRY_E_ARG;
    case Invalid_Number_Detected:
        *text = "Ipopt: invalid number in a callback (NaN or Inf)"; return SKERRY_E_BACKEND;
    case Unrecoverable_Exception:
        *text = "Ipopt: unrecoverable exception"; return SKERRY_E_BACKEND;
    case NonIpopt_Exception_Thrown:
        *text = "Ipopt: non-Ipopt exception thrown"; return SKERRY_E_BACKEND;
    case Insufficient_Memory: *text = "Ipopt: insufficient memory"; return SKERRY_E_NOMEM;
    case Internal_Error: *text = "Ipopt: internal error"; return SKERRY_E_BACKEND;
    default: *text = "Ipopt: unknown return status"; return SKERRY_E_BACKEND;
    }
}

/* Ipopt 3.11's integer-valued options among those a caller may want to set: an
   integer-looking value of any other option is tried as a number first (a failed try
   makes Ipopt print a complaint on stdout, so the right type goes first). */
static int int_option(const char *name)
{
    static const char *const ints[] = {
        "max_iter", "print_level", "file_print_level", "print_frequency_iter",
        "max_soc", "acceptable_iter", "watchdog_shortened_iter_trigger",
        "watchdog_trial_iter_max", "max_refinement_steps", "min_refinement_steps",
        "mumps_mem_percent", "mumps_permuting_scaling", "mumps_pivot_order",
        "mumps_scaling", "limited_memory_max_history", "limited_memory_max_skipping",
        "max_resto_iter", "accept_after_max_steps", "derivative_test_first_index",
        "soc_method", "adaptive_mu_kkterror_red_iters", "quality_function_max_section_steps",
        "num_linear_variables", "max_filter_resets", "filter_reset_trigger"
    };
    size_t i;
    for (i = 0; i < sizeof ints / sizeof ints[0]; i++)
        if (strcmp(name, ints[i]) == 0) return 1;
    return 0;
}

/* "name value" lines; '#' starts a comment. A value that reads fully as an integer
   is an integer option for the names in int_option() and a number otherwise (each
   falling back to the other type), one that reads fully as a number is a number,
   anything else a string. Returns 0, or -1 if Ipopt rejected an option; then the
   rejected line (trimmed) is in bad[0..badcap-1] when bad is not NULL. */
static int add_extra(IpoptProblem ip, const char *s, char *bad, size_t badcap)
{
    char name[96], val[160];
    int lines = 0;
    while (s && *s && lines < 1000) {
        const char *e = s;
        size_t nl = 0, vl = 0;
        lines++;
        while (*e && *e != '\n') e++;
        while (s < e && (*s == ' ' || *s == '\t')) s++;
        while (s < e && *s != ' ' && *s != '\t' && *s != '#' && nl + 1 < sizeof name) name[nl++] = *s++;
        name[nl] = '\0';
        while (s < e && (*s == ' ' || *s == '\t')) s++;
        while (s < e && *s != ' ' && *s != '\t' && *s != '\r' && *s != '#' && vl + 1 < sizeof val)
            val[vl++] = *s++;
        val[vl] = '\0';
        if (nl > 0 && name[0] != '#') {
            char *end;
            long iv;
            double dv;
            int ok;
            if (vl == 0) ok = 0;
            else {
                iv = strtol(val, &end, 10);
                if (*end == '\0') {
                    ok = int_option(name)
                       ? (AddIpoptIntOption(ip, name, (int)iv) || AddIpoptNumOption(ip, name, (double)iv))
                       : (AddIpoptNumOption(ip, name, (double)iv) || AddIpoptIntOption(ip, name, (int)iv));
                } else {
                    dv = strtod(val, &end);
                    ok = *end == '\0' ? AddIpoptNumOption(ip, name, dv) : AddIpoptStrOption(ip, name, val);
                }
            }
            if (!ok) {
                if (bad && badcap > 0) snprintf(bad, badcap, "%s %s", name, val);
                return -1;
            }
        }
        s = *e ? e + 1 : e;
    }
    return 0;
}

/* ---- option check without a solve ---------------------------------------------- */
static sk_ipbool chk_f(sk_ipidx n, sk_ipnum *x, sk_ipbool nx, sk_ipnum *o, UserDataPtr u)
{ (void)n; (void)x; (void)nx; (void)u; *o = 0.0; return SK_IP_TRUE; }
static sk_ipbool chk_grad(sk_ipidx n, sk_ipnum *x, sk_ipbool nx, sk_ipnum *g, UserDataPtr u)
{ (void)n; (void)x; (void)nx; (void)u; g[0] = 0.0; return SK_IP_TRUE; }
static sk_ipbool chk_g(sk_ipidx n, sk_ipnum *x, sk_ipbool nx, sk_ipidx m, sk_ipnum *g, UserDataPtr u)
{ (void)n; (void)x; (void)nx; (void)m; (void)g; (void)u; return SK_IP_TRUE; }
static sk_ipbool chk_jac(sk_ipidx n, sk_ipnum *x, sk_ipbool nx, sk_ipidx m, sk_ipidx ne,
                         sk_ipidx *ir, sk_ipidx *jc, sk_ipnum *v, UserDataPtr u)
{ (void)n; (void)x; (void)nx; (void)m; (void)ne; (void)ir; (void)jc; (void)v; (void)u; return SK_IP_TRUE; }

int skerry_ipopt_check_options(const char *lines, char *err, size_t errcap)
{
    sk_ipnum lo = -1.0, hi = 1.0;
    IpoptProblem ip;
    char bad[260];
    int rc;
    if (err && errcap > 0) err[0] = '\0';
    if (!lines) return 0;
    ip = CreateIpoptProblem(1, &lo, &hi, 0, NULL, NULL, 0, 0, 0, chk_f, chk_g, chk_grad,
                            chk_jac, NULL);
    if (!ip) {
        if (err && errcap > 0) snprintf(err, errcap, "Ipopt back end: CreateIpoptProblem failed");
        return -1;
    }
    bad[0] = '\0';
    rc = add_extra(ip, lines, bad, sizeof bad);
    FreeIpoptProblem(ip);
    if (rc != 0 && err && errcap > 0)
        snprintf(err, errcap, "Ipopt rejected the option '%s' (unknown name, wrong type or "
                 "value out of range)", bad);
    return rc;
}

static skerry_status ipopt_solve_unlocked(void *bctx, skerry_nlp_problem *prob,
                                          const skerry_nlp_options *opt,
                                          skerry_nlp_result *res, double t_entry)
{
    IpoptProblem ip;
    ipctx c;
    int raw;
    double obj = 0.0, t0;
    const char *text = "";
    skerry_status st;
    (void)bctx;
    if (!res) return SKERRY_E_ARG;
    memset(res, 0, sizeof *res);
    res->text = "";
    if (!prob || !opt || prob->n < 1 || prob->m < 0 || !prob->w_l || !prob->w_u || !prob->w0
        || (prob->m > 0 && (!prob->g_l || !prob->g_u || !prob->g || !prob->jac_structure
                            || !prob->jac_values))
        || !prob->f || !prob->grad_f || (!opt->lbfgs && (!prob->hess_structure || !prob->hess_values))) {
        res->status = SKERRY_E_ARG;
        res->text = "Ipopt back end: incomplete problem or options";
        return SKERRY_E_ARG;
    }
    ip = CreateIpoptProblem(prob->n, (sk_ipnum *)prob->w_l, (sk_ipnum *)prob->w_u, prob->m,
                            (sk_ipnum *)prob->g_l, (sk_ipnum *)prob->g_u, prob->nnz_jac,
                            opt->lbfgs ? 0 : prob->nnz_hess, 0, ip_f, ip_g, ip_grad, ip_jac, ip_h);
    if (!ip) {
        res->status = SKERRY_E_BACKEND;
        res->text = "Ipopt back end: CreateIpoptProblem failed";
        return SKERRY_E_BACKEND;
    }
    memset(&c, 0, sizeof c);
    c.prob = prob;
    c.budget_s = opt->budget_s;
    c.iter = 0;
    c.last_x = malloc(sizeof(double) * (size_t)prob->n);
    if (!c.last_x) {
        FreeIpoptProblem(ip);
        res->status = SKERRY_E_NOMEM;
        res->text = "Ipopt back end: out of heap memory";
        return SKERRY_E_NOMEM;
    }
    {
        int ok = 1;
        ok &= AddIpoptIntOption(ip, "print_level", opt->print_level > 0 ? opt->print_level : 0) != 0;
        ok &= AddIpoptStrOption(ip, "sb", "yes") != 0;
        if (opt->max_iter > 0) ok &= AddIpoptIntOption(ip, "max_iter", opt->max_iter) != 0;
        if (opt->tol > 0.0) ok &= AddIpoptNumOption(ip, "tol", opt->tol) != 0;
        if (opt->lbfgs)
            ok &= AddIpoptStrOption(ip, "hessian_approximation", "limited-memory") != 0;
        if (opt->derivative_test == 1)
            ok &= AddIpoptStrOption(ip, "derivative_test", "first-order") != 0;
        else if (opt->derivative_test == 2)
            ok &= AddIpoptStrOption(ip, "derivative_test", "second-order") != 0;
        else if (opt->derivative_test >= 3)
            ok &= AddIpoptStrOption(ip, "derivative_test", "only-second-order") != 0;
        if (prob->warm_start && prob->mult_g && prob->mult_w_l && prob->mult_w_u)
            ok &= AddIpoptStrOption(ip, "warm_start_init_point", "yes") != 0;
        if (ok && opt->extra_options && add_extra(ip, opt->extra_options, NULL, 0) != 0) ok = 0;
        if (!ok) {
            free(c.last_x);
            FreeIpoptProblem(ip);
            res->status = SKERRY_E_ARG;
            res->raw_status = Invalid_Option;
            res->text = "Ipopt back end: an option was rejected";
            return SKERRY_E_ARG;
        }
    }
    SetIntermediateCallback(ip, ip_iter);
    t0 = mono_s();
    c.t0 = t_entry;   /* the budget counts from the call, waiting for the lock included */
    raw = (int)IpoptSolve(ip, prob->w0, NULL, &obj, prob->mult_g, prob->mult_w_l,
                          prob->mult_w_u, &c);
    res->solver_ms = 1e3 * (mono_s() - t0);
    FreeIpoptProblem(ip);
    free(c.last_x);
    st = sk_ipopt_status(raw, c.budget_hit, c.user_stop, &text);
    res->raw_status = raw;
    res->status = st;
    res->text = text;
    res->iterations = c.iter;
    res->objective = obj;
    return st;
}

/* ---- one solve at a time, and no silent exit during a solve ---------------------
 * MUMPS (Ipopt's linear solver in Debian) keeps module-global state: two solves at
 * once in one process crash in dmumps_upper_predict / dmumps_load_init, or end in
 * "** MPI_ABORT called" followed by exit(0). So every solve of this back end, from
 * CreateIpoptProblem to FreeIpoptProblem, holds one process-wide mutex (the only
 * mutable static state of the project, host-only; the planners themselves share
 * nothing). A library that calls exit() on the solving thread while the solve runs
 * (MUMPS's MPI_ABORT stub, a Fortran STOP) would end the process with that status,
 * often 0, which a supervisor reads as success: an atexit handler sees the solve in
 * progress on the exiting thread and ends the process with
 * SKERRY_IPOPT_EXIT_STATUS instead, after one line on stderr. An exit() called by
 * another thread is left alone. */
static pthread_mutex_t ipopt_lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_once_t ipopt_once = PTHREAD_ONCE_INIT;
static volatile int ipopt_in_solve;   /* written under ipopt_lock */
static pthread_t ipopt_solver;        /* valid while ipopt_in_solve */

static void ipopt_exit_guard(void)
{
    if (ipopt_in_solve && pthread_equal(pthread_self(), ipopt_solver)) {
        static const char msg[] = "skerry: the Ipopt back end (or MUMPS) called exit() "
                                  "during a solve; ending the process with a failure "
                                  "status\n";
        ssize_t w = write(STDERR_FILENO, msg, sizeof msg - 1);
        (void)w;
        _exit(SKERRY_IPOPT_EXIT_STATUS);
    }
}

static void ipopt_register_guard(void)
{
    (void)atexit(ipopt_exit_guard);
}

static skerry_status ipopt_solve(void *bctx, skerry_nlp_problem *prob,
                                 const skerry_nlp_options *opt, skerry_nlp_result *res)
{
    skerry_status st;
    double t_entry = mono_s();
    int lk;
    (void)pthread_once(&ipopt_once, ipopt_register_guard);
    if (opt && opt->budget_s > 0.0) {
        /* wait for another planner's solve at most until this call's budget ends */
        struct timespec ts;
        double whole;
        clock_gettime(CLOCK_REALTIME, &ts);
        whole = floor(opt->budget_s);
        ts.tv_sec += (time_t)whole;
        ts.tv_nsec += (long)(1e9 * (opt->budget_s - whole));
        if (ts.tv_nsec >= 1000000000L) { ts.tv_sec++; ts.tv_nsec -= 1000000000L; }
        lk = pthread_mutex_timedlock(&ipopt_lock, &ts);
    } else {
        lk = pthread_mutex_lock(&ipopt_lock);
    }
    if (lk != 0) {
        if (res) {
            memset(res, 0, sizeof *res);
            res->raw_status = User_Requested_Stop;
            res->status = lk == ETIMEDOUT ? SKERRY_W_BUDGET : SKERRY_E_BACKEND;
            res->text = lk == ETIMEDOUT ? "Ipopt back end: the budget ran out while another "
                                          "planner's solve held the solver"
                                        : "Ipopt back end: cannot take the solver lock";
            res->solver_ms = 1e3 * (mono_s() - t_entry);
        }
        return lk == ETIMEDOUT ? SKERRY_W_BUDGET : SKERRY_E_BACKEND;
    }
    ipopt_solver = pthread_self();
    ipopt_in_solve = 1;
    st = ipopt_solve_unlocked(bctx, prob, opt, res, t_entry);
    ipopt_in_solve = 0;
    (void)pthread_mutex_unlock(&ipopt_lock);
    return st;
}

static const struct skerry_nlp_backend ipopt_backend = { ipopt_solve, NULL };

const struct skerry_nlp_backend *skerry_nlp_backend_ipopt(void)
{
    return &ipopt_backend;
}
