/* SPDX-License-Identifier: BSD-3-Clause */
/* The plan call's budget and cancel hook (see budget.h). */
#include "budget.h"
#include <string.h>

void sk_budget_init(sk_budget *b, const skerry_port *port, double t0_s, double limit_s)
{
    memset(b, 0, sizeof *b);
    if (port) {
        b->now_s = port->now_s;
        b->cancel = port->cancel;
        b->ctx = port->ctx;
        b->cancel_ctx = port->cancel_ctx;
    }
    b->t0_s = t0_s;
    b->limit_s = b->now_s ? limit_s : 0.0;
}

/* the note: "<what>" + optional " (<number> s)"; no printf in the core */
static void put_text(char *o, size_t cap, size_t *n, const char *t)
{
    while (t && *t && *n + 1 < cap) o[(*n)++] = *t++;
    o[*n] = '\0';
}

static void put_ms(char *o, size_t cap, size_t *n, double s)
{
    char d[24];
    int k = 0;
    long ms;
    if (!(s >= 0.0)) s = 0.0;
    if (s > 1e9) s = 1e9;
    ms = (long)(s * 1e3 + 0.5);
    do { d[k++] = (char)('0' + ms % 10); ms /= 10; } while (ms > 0 && k < 20);
    while (k > 0 && *n + 1 < cap) o[(*n)++] = d[--k];
    o[*n] = '\0';
    put_text(o, cap, n, " ms");
}

static void write_note(sk_budget *b, const char *head, const char *what, double predicted_s)
{
    size_t n = 0;
    double used = b->now_s ? b->now_s(b->ctx) - b->t0_s : 0.0;
    put_text(b->note, sizeof b->note, &n, head);
    put_text(b->note, sizeof b->note, &n, what);
    if (predicted_s >= 0.0) {
        put_text(b->note, sizeof b->note, &n, " (predicted ");
        put_ms(b->note, sizeof b->note, &n, predicted_s);
        put_text(b->note, sizeof b->note, &n, ", left ");
        put_ms(b->note, sizeof b->note, &n, b->limit_s - used);
        put_text(b->note, sizeof b->note, &n, ")");
    } else {
        put_text(b->note, sizeof b->note, &n, " after ");
        put_ms(b->note, sizeof b->note, &n, used);
    }
}

static void stop(sk_budget *b, int state, const char *what, double predicted_s)
{
    b->state = state;
    write_note(b, state == SK_BUDGET_CANCELLED ? "cancelled in " : "budget ended in ", what,
               predicted_s);
}

int sk_budget_would_fit(sk_budget *b, double predicted_s, const char *what)
{
    if (!b || !(b->limit_s > 0.0)) return 1;
    if (b->state != SK_BUDGET_RUNNING) return 0;
    if (predicted_s <= sk_budget_left(b)) return 1;
    if (!b->note[0]) write_note(b, "budget: not started: ", what, predicted_s);
    return 0;
}

int sk_budget_check(sk_budget *b, const char *where)
{
    if (!b) return 0;
    if (b->state != SK_BUDGET_RUNNING) return 1;
    if (b->cancel && b->cancel(b->cancel_ctx)) {
        stop(b, SK_BUDGET_CANCELLED, where, -1.0);
        return 1;
    }
    if (b->limit_s > 0.0 && b->now_s(b->ctx) - b->t0_s > b->limit_s) {
        stop(b, SK_BUDGET_EXPIRED, where, -1.0);
        return 1;
    }
    return 0;
}

double sk_budget_left(const sk_budget *b)
{
    if (!b || !(b->limit_s > 0.0)) return 1e300;
    return b->limit_s - (b->now_s(b->ctx) - b->t0_s);
}

int sk_budget_affords(sk_budget *b, double predicted_s, const char *what)
{
    if (!b) return 1;
    if (sk_budget_check(b, what)) return 0;
    if (b->limit_s > 0.0 && predicted_s > sk_budget_left(b)) {
        stop(b, SK_BUDGET_EXPIRED, what, predicted_s);
        return 0;
    }
    return 1;
}
