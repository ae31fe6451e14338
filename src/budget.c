/* SPDX-License-Identifier: BSD-3-Clause */
/* The plan call's budget and cancel hook (see budget.h). */
#include "budget.h"
#include "text.h"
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

/* the note: "<what>" + optional " (<number> ms ...)"; no printf in the core */
static void put_ms(sk_strbuf *sb, double s)
{
    if (!(s >= 0.0)) s = 0.0;
    if (s > 1e9) s = 1e9;
    sk_sb_int(sb, (long)(s * 1e3 + 0.5));
    sk_sb_str(sb, " ms");
}

static void write_note(sk_budget *b, const char *head, const char *what, double predicted_s)
{
    sk_strbuf sb;
    double used = b->now_s ? b->now_s(b->ctx) - b->t0_s : 0.0;
    sk_sb_init(&sb, b->note, sizeof b->note);
    if (head) sk_sb_str(&sb, head);
    if (what) sk_sb_str(&sb, what);
    if (predicted_s >= 0.0) {
        sk_sb_str(&sb, " (predicted ");
        put_ms(&sb, predicted_s);
        sk_sb_str(&sb, ", left ");
        put_ms(&sb, b->limit_s - used);
        sk_sb_str(&sb, ")");
    } else {
        sk_sb_str(&sb, " after ");
        put_ms(&sb, used);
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
