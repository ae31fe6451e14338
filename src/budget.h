/* SPDX-License-Identifier: BSD-3-Clause */
/* One budget over a whole plan call, and the supervisor's cancel hook.

   A plan call has a wall-clock budget (settings.budget_s, from the port clock) and
   may be cancelled from another thread (skerry_port.cancel). Both are checked here:
   between the phases of the call, inside the long loops (sk_budget_poll reads the
   clock only every SK_BUDGET_EVERY calls, so a poll costs an increment and a test),
   and before each phase against a prediction of its cost (sk_budget_affords), so a
   plan never starts work it cannot finish in what is left. The first check that
   fails records why and where (note); every later check fails at once.

   Predictions: each phase's cost model is a per-unit constant measured on the
   development host (docs/benchmarks.md, "budget"), times a safety factor; a slower
   host overruns a budget by its speed ratio at most once per phase. */
#ifndef SK_BUDGET_H
#define SK_BUDGET_H
#include "skerry_port.h"

#define SK_BUDGET_EVERY 64u          /* polls per clock read */

enum { SK_BUDGET_RUNNING = 0, SK_BUDGET_EXPIRED = 1, SK_BUDGET_CANCELLED = 2 };

typedef struct sk_budget {
    double (*now_s)(void *ctx);      /* NULL: no clock, no budget */
    int (*cancel)(void *cancel_ctx); /* NULL: no cancel hook */
    void *ctx, *cancel_ctx;
    double t0_s, limit_s;            /* limit_s <= 0: no budget */
    unsigned tick;
    int state;                       /* SK_BUDGET_... */
    char note[96];                   /* why and where it stopped */
} sk_budget;

/* port may be NULL. t0_s: the call's start on the port clock. */
void sk_budget_init(sk_budget *b, const skerry_port *port, double t0_s, double limit_s);
/* Reads the clock and the cancel hook now; 1 (and the note) if the call must stop. */
int sk_budget_check(sk_budget *b, const char *where);
/* Seconds left (1e300 without a budget). */
double sk_budget_left(const sk_budget *b);
/* 1 if predicted_s fits in what is left; else stops the budget with a note naming
   `what` and the prediction, and returns 0. Also 0 if already stopped. */
int sk_budget_affords(sk_budget *b, double predicted_s, const char *what);

/* 1 if predicted_s fits in what is left; else 0 and a note (once) that `what` was not
   started, without stopping the budget: for optional work that has a cheaper way on. */
int sk_budget_would_fit(sk_budget *b, double predicted_s, const char *what);

/* The cheap test for loops: 1 if the call must stop. b may be NULL. */
static inline int sk_budget_poll(sk_budget *b, const char *where)
{
    if (!b) return 0;
    if (b->state != SK_BUDGET_RUNNING) return 1;
    if ((++b->tick % SK_BUDGET_EVERY) != 0u) return 0;
    return sk_budget_check(b, where);
}

#endif
