/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Example firmware for a Cortex-M7 (double-precision FPU): steps 1-3 of skerry on the
 * bundled Stavanger map (compiled in by ports/baremetal/map2c), with the planner's
 * pool as a static buffer and step 3 solved by the native NLP back end (the default
 * without a host: SKERRY_NO_HOST). No OS, no malloc: the cross build checks that
 * malloc is not linked in. Output goes through ARM semihosting (QEMU's console:
 * make cross-cortex-m runs it under qemu-system-arm -M mps2-an500); an integrator
 * would replace fw_puts / fw_clock_cs with a UART writer and a cycle counter.
 *
 * Output: summary lines "firmware: ..." and one line per trajectory sample,
 *   "S k" and the IEEE-754 bits of t, north, east, psi, u, v, r, X, N in hex,
 * which ports/baremetal/fw_compare.c checks against the same plan on the host.
 */
#include <string.h>
#include "skerry.h"
#include "skerry_stage.h"
#include "skerry_port.h"
#include "firmware_map.h"   /* generated: fw_map_pts, fw_map_rings, FW_POOL_BYTES, ... */
#include "fw_semihost.h"

__attribute__((section(".pool")))
static unsigned char pool[FW_POOL_BYTES];

static double board_now_s(void *ctx)
{
    (void)ctx;
    return 0.01 * (double)fw_clock_cs();
}

static void board_log(void *ctx, skerry_log_level level, const char *line)
{
    (void)ctx; (void)level; (void)line;      /* would go to a UART */
}

static void put_u(unsigned long v)
{
    char b[24];
    int i = 23;
    b[i] = '\0';
    do { b[--i] = (char)('0' + v % 10u); v /= 10u; } while (v && i > 0);
    fw_puts(b + i);
}

static void put_hex(double x)
{
    unsigned long long u;
    char b[18];
    int i;
    memcpy(&u, &x, sizeof u);
    b[0] = ' ';
    for (i = 0; i < 16; i++) b[1 + i] = "0123456789abcdef"[(u >> (60 - 4 * i)) & 0xfu];
    b[17] = '\0';
    fw_puts(b);
}

static void put_kv(const char *k, unsigned long v, const char *unit)
{
    fw_puts(k);
    put_u(v);
    fw_puts(unit);
}

int main(void)
{
    skerry_port port;
    skerry_limits lim;
    skerry_planner *pl;
    skerry_map_desc desc;
    skerry_settings set;
    skerry_pose start, goal;
    skerry_result res;
    skerry_info info;
    skerry_error err;
    skerry_status st;
    long t0;
    int k;

    memset(&start, 0, sizeof start);
    memset(&goal, 0, sizeof goal);
    skerry_port_baremetal(&port, board_now_s, board_log, 0);
    fw_map_limits(&lim);
    st = skerry_create(&lim, pool, sizeof pool, &port, &pl);
    if (st != SKERRY_OK) { fw_puts("firmware: skerry_create failed\n"); return 1; }
    fw_map_desc(&desc);
    st = skerry_set_map(pl, &desc, &err);
    if (st != SKERRY_OK) { fw_puts("firmware: skerry_set_map failed\n"); return 1; }
    skerry_settings_default(&set);
    set.clearance_m = 20.0;
    set.budget_s = 0.0;            /* deterministic: no wall-clock budget */
    start.north_m = FW_START_N; start.east_m = FW_START_E; start.psi_rad = FW_START_PSI;
    goal.north_m = FW_GOAL_N; goal.east_m = FW_GOAL_E;
    t0 = fw_clock_cs();
    st = skerry_plan(pl, &start, &goal, &set, &res, &info);
    fw_puts("firmware: plan status ");
    fw_puts(skerry_status_str(st));
    fw_puts("\n");
    fw_puts("firmware: step 3 back end ");
    fw_puts(info.nlp_backend ? info.nlp_backend : "none");
    put_kv(", iterations ", (unsigned long)info.iterations, "");
    fw_puts(", ");
    fw_puts(info.solver_status_text ? info.solver_status_text : "");
    put_kv("\nfirmware: intervals ", (unsigned long)info.intervals, "");
    put_kv(", trajectory samples ", (unsigned long)res.n_trajectory, "");
    put_kv(", verified ", (unsigned long)info.verified, "\n");
    put_kv("firmware: objective ", (unsigned long)(info.objective + 0.5), " (J, rounded)");
    fw_puts(" bits");
    put_hex(info.objective);
    put_kv("\nfirmware: pool ", (unsigned long)sizeof pool, " bytes");
    put_kv(", high-water ", (unsigned long)info.memory_bytes, " bytes");
    put_kv(", native work ", (unsigned long)info.nlp_work_bytes, " bytes\n");
    put_kv("firmware: plan time ", (unsigned long)(10 * (fw_clock_cs() - t0)), " ms (host clock)");
    put_kv(", stack used ", fw_stack_used(), " bytes (painted)\n");
    for (k = 0; k < res.n_trajectory; k++) {
        const skerry_sample *s = &res.trajectory[k];
        fw_puts("S ");
        put_u((unsigned long)k);
        put_hex(s->t_s); put_hex(s->north_m); put_hex(s->east_m); put_hex(s->psi_rad);
        put_hex(s->u_mps); put_hex(s->v_mps); put_hex(s->r_radps);
        put_hex(s->X_N); put_hex(s->N_Nm);
        fw_puts("\n");
    }
    fw_puts("firmware: end\n");
    return st == SKERRY_OK && info.verified ? 0 : 1;
}
