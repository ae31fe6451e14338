/* SPDX-License-Identifier: BSD-3-Clause */
/* Bare-metal port: no OS. The integrator supplies a monotonic clock (e.g. from a
   SysTick or DWT cycle counter) and a log sink (e.g. a UART writer); either may be
   NULL. There is no file system: maps come from memory (skerry_load_map_text or
   skerry_set_map). */
#include "skerry_port.h"

void skerry_port_baremetal(skerry_port *port, double (*now_s)(void *),
                           void (*log)(void *, skerry_log_level, const char *),
                           void *ctx)
{
    port->now_s = now_s;
    port->log = log;
    port->read_file = 0;
    port->ctx = ctx;
    port->cancel = 0;
    port->cancel_ctx = 0;
}
