/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * skerry port layer: what a target supplies. The core calls nothing of the OS;
 * it reaches the outside world only through a skerry_port given to skerry_create().
 * ports/posix implements it with clock_gettime and stderr; ports/baremetal takes
 * the clock and log functions from the integrator.
 */
#ifndef SKERRY_PORT_H
#define SKERRY_PORT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum skerry_log_level {
    SKERRY_LOG_ERROR = 0, SKERRY_LOG_WARN = 1, SKERRY_LOG_INFO = 2, SKERRY_LOG_DEBUG = 3
} skerry_log_level;

typedef struct skerry_port {
    /* Monotonic time in seconds (any epoch). NULL: timings read 0 and budgets are
       not enforced. */
    double (*now_s)(void *ctx);
    /* Log sink for one line without newline. NULL: no log. */
    void (*log)(void *ctx, skerry_log_level level, const char *line);
    /* Optional: read a whole file into buf (at most cap bytes); returns bytes read,
       or -1 with a reason in errbuf. Used by tools, never by the planning core. */
    long (*read_file)(void *ctx, const char *path, char *buf, size_t cap,
                      char *errbuf, size_t errcap);
    void *ctx;
    /* Optional cancel hook: polled during a plan call (between its phases, inside
       its long loops and at every solver iteration, with the same cheap clock test
       as the budget); return non-zero to stop the plan, which then ends with
       SKERRY_E_CANCELLED or a usable result found before (status and
       info.budget_note say which). A supervisor thread typically sets an atomic
       flag that this reads: it is called on the planning thread with cancel_ctx.
       NULL: none. */
    int (*cancel)(void *cancel_ctx);
    void *cancel_ctx;
} skerry_port;

/* ports/posix: a ready port (clock_gettime(CLOCK_MONOTONIC), log to stderr at or
   below max_level, stdio file read). */
void skerry_port_posix(skerry_port *port, skerry_log_level max_level);

/* ports/baremetal: the integrator supplies the clock and the log; read_file is NULL. */
void skerry_port_baremetal(skerry_port *port, double (*now_s)(void *),
                           void (*log)(void *, skerry_log_level, const char *),
                           void *ctx);

#ifdef __cplusplus
}
#endif
#endif
