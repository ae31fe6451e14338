/* SPDX-License-Identifier: BSD-3-Clause */
/* Semihosting I/O of the firmware example (ports/baremetal/startup_m7.c). */
#ifndef FW_SEMIHOST_H
#define FW_SEMIHOST_H
void fw_puts(const char *s);   /* text to the debugger's (QEMU's) console */
long fw_clock_cs(void);        /* centiseconds since start */
void fw_exit(int code);        /* ends the run: 0 success */
void fw_stack_paint(void);     /* called by the start-up before main() */
unsigned long fw_stack_used(void);   /* bytes of stack used so far (painted) */
#endif
