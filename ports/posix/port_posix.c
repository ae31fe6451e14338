/* SPDX-License-Identifier: BSD-3-Clause */
/* POSIX port: monotonic clock, stderr log, stdio file read. */
#define _POSIX_C_SOURCE 200809L
#include "skerry_port.h"
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static double posix_now_s(void *ctx)
{
    struct timespec ts;
    (void)ctx;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}


static void posix_log(void *ctx, skerry_log_level level, const char *line)
{
    static const char *const names[] = { "error", "warning", "info", "debug" };
    skerry_log_level max = ctx ? *(const skerry_log_level *)ctx : SKERRY_LOG_WARN;
    if (level > max) return;
    fprintf(stderr, "skerry %s: %s\n", names[level], line);
}

static long posix_read_file(void *ctx, const char *path, char *buf, size_t cap,
                            char *errbuf, size_t errcap)
{
    FILE *f;
    size_t n;
    (void)ctx;
    f = fopen(path, "rb");
    if (!f) {
        snprintf(errbuf, errcap, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    n = fread(buf, 1, cap, f);
    if (ferror(f)) {
        snprintf(errbuf, errcap, "%s: read error: %s", path, strerror(errno));
        fclose(f);
        return -1;
    }
    if (n == cap && fgetc(f) != EOF) {
        snprintf(errbuf, errcap, "%s: larger than %lu bytes", path, (unsigned long)cap);
        fclose(f);
        return -1;
    }
    fclose(f);
    return (long)n;
}

void skerry_port_posix(skerry_port *port, skerry_log_level max_level)
{
    /* The level lives in a per-process constant slot chosen by value, so that ports
       made with different levels do not share mutable state. */
    static const skerry_log_level levels[4] = {
        SKERRY_LOG_ERROR, SKERRY_LOG_WARN, SKERRY_LOG_INFO, SKERRY_LOG_DEBUG
    };
    port->now_s = posix_now_s;
    port->log = posix_log;
    port->read_file = posix_read_file;
    port->ctx = (void *)&levels[(int)max_level & 3];
    port->cancel = 0;
    port->cancel_ctx = 0;
}
