/* SPDX-License-Identifier: BSD-3-Clause */
/* Minimal start-up for the firmware example on a Cortex-M7 under QEMU (MPS2 AN500):
   vector table, FPU on, .data copied and .bss zeroed, main(), and the exit reported
   through ARM semihosting (the only I/O the example uses: SYS_WRITE0 for text,
   SYS_CLOCK for time, SYS_EXIT at the end). On a real board the integrator's own
   start-up and a UART replace this file. */
#include "fw_semihost.h"

extern unsigned long __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern unsigned long __stack_top[], __stack_limit[];
#define FW_PAINT 0xA5A5A5A5ul
int main(void);
void fw_reset(void);

static void fw_fault(void)
{
    fw_puts("firmware: fault exception\n");
    fw_exit(1);
}

/* initial stack pointer, reset, NMI, HardFault, MemManage, BusFault, UsageFault,
   4 reserved, SVCall, DebugMon, reserved, PendSV, SysTick */
__attribute__((section(".vectors"), used))
static const unsigned long fw_vectors[16] = {
    (unsigned long)__stack_top, (unsigned long)fw_reset, (unsigned long)fw_fault,
    (unsigned long)fw_fault, (unsigned long)fw_fault, (unsigned long)fw_fault,
    (unsigned long)fw_fault, 0, 0, 0, 0, (unsigned long)fw_fault, (unsigned long)fw_fault, 0,
    (unsigned long)fw_fault, (unsigned long)fw_fault
};

void fw_reset(void)
{
    unsigned long *s, *d;
    /* CPACR: full access to CP10 and CP11 (the FPU) */
    *(volatile unsigned long *)0xE000ED88u |= 0xFul << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (s = __data_load, d = __data_start; d < __data_end;) *d++ = *s++;
    for (d = __bss_start; d < __bss_end;) *d++ = 0;
    fw_stack_paint();
    fw_exit(main());
}

static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

/* Stack use measured by painting: every word between the end of .bss and 256 bytes
   below the current stack pointer gets a pattern before main(); the deepest word
   overwritten since is the high-water mark. */
void fw_stack_paint(void)
{
    volatile unsigned long *p = (volatile unsigned long *)__stack_limit;
    unsigned long here = (unsigned long)&p;
    while ((unsigned long)p < here - 256u) *p++ = FW_PAINT;
}

unsigned long fw_stack_used(void)
{
    const unsigned long *p = (const unsigned long *)__stack_limit;
    while (p < (const unsigned long *)__stack_top && *p == FW_PAINT) p++;
    return (unsigned long)((const char *)__stack_top - (const char *)p);
}

void fw_puts(const char *s) { (void)semihost(0x04, s); }          /* SYS_WRITE0 */
long fw_clock_cs(void) { return semihost(0x10, 0); }                 /* SYS_CLOCK */

void fw_exit(int code)
{
    /* SYS_EXIT: ADP_Stopped_ApplicationExit (QEMU exits 0) or RunTimeErrorUnknown (1) */
    (void)semihost(0x18, (const void *)(code == 0 ? 0x20026ul : 0x20023ul));
    for (;;) {}
}
