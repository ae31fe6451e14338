/*
 * Example firmware for a Cortex-M7 (double-precision FPU): steps 1-2 of skerry on the
 * bundled Stavanger map (compiled in by ports/baremetal/map2c), with the planner's
 * pool as a static buffer. No OS, no malloc: the cross build checks that malloc is
 * not linked in. The integrator would replace board_now_s/board_log with a cycle
 * counter and a UART writer.
 */
#include "skerry.h"
#include "skerry_port.h"
#include "firmware_map.h"   /* generated: fw_map_pts, fw_map_rings, FW_POOL_BYTES, ... */

static unsigned char pool[FW_POOL_BYTES];
static volatile unsigned long board_ticks;   /* would be DWT->CYCCNT on hardware */

static double board_now_s(void *ctx)
{
    (void)ctx;
    return (double)board_ticks * 1e-9;
}

static void board_log(void *ctx, skerry_log_level level, const char *line)
{
    (void)ctx; (void)level; (void)line;      /* would go to a UART */
}

volatile int fw_status;            /* inspected with a debugger */
volatile int fw_path_points;

int main(void)
{
    skerry_port port;
    skerry_limits lim;
    skerry_planner *pl;
    skerry_map_desc desc;
    skerry_settings set;
    skerry_pose start = { 0 }, goal = { 0 };
    skerry_result res;
    skerry_info info;
    skerry_error err;
    skerry_status st;

    skerry_port_baremetal(&port, board_now_s, board_log, 0);
    fw_map_limits(&lim);
    st = skerry_create(&lim, pool, sizeof pool, &port, &pl);
    if (st != SKERRY_OK) { fw_status = (int)st; return 1; }
    fw_map_desc(&desc);
    st = skerry_set_map(pl, &desc, &err);
    if (st != SKERRY_OK) { fw_status = (int)st; return 1; }
    skerry_settings_default(&set);
    set.steps = 2;
    set.clearance_m = 20.0;
    start.north_m = FW_START_N; start.east_m = FW_START_E; start.psi_rad = FW_START_PSI;
    goal.north_m = FW_GOAL_N; goal.east_m = FW_GOAL_E;
    st = skerry_plan(pl, &start, &goal, &set, &res, &info);
    fw_status = (int)st;
    fw_path_points = res.n_refined_path;
    return st == SKERRY_OK ? 0 : 1;
}
