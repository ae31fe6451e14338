/* SPDX-License-Identifier: BSD-3-Clause */
/* Built against an installed skerry (make install-check): headers, both libraries and
   skerry.pc must be enough to create a planner, load a map and plan steps 1-2. */
#include <skerry.h>
#include <skerry_port.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char map[] =
    "skerry-map 1\n"
    "boundary 4\n0 0\n0 2000\n2000 2000\n2000 0\n"
    "land 4\n800 800\n800 1200\n1200 1200\n1200 800\n";

int main(void)
{
    skerry_limits lim; skerry_port port; skerry_planner *p; skerry_error err;
    skerry_settings set; skerry_result res; skerry_info info; skerry_status st;
    skerry_pose start, goal;
    size_t n; void *buf;
    memset(&start, 0, sizeof start); memset(&goal, 0, sizeof goal);
    start.north_m = 200; start.east_m = 200; goal.north_m = 1800; goal.east_m = 1800;
    skerry_limits_default(&lim);
    n = skerry_memsize(&lim);
    buf = malloc(n);
    skerry_port_posix(&port, SKERRY_LOG_WARN);
    if (!buf || skerry_create(&lim, buf, n, &port, &p) != SKERRY_OK) return 1;
    if (skerry_load_map_text(p, map, sizeof map - 1, "inline.map", &err) != SKERRY_OK) {
        fprintf(stderr, "%s\n", err.msg); return 1; }
    skerry_settings_default(&set);
    set.steps = 2;
    st = skerry_plan(p, &start, &goal, &set, &res, &info);
    printf("install-check: %s, refined path %.1f m, %d points\n", skerry_status_str(st),
           info.refined_length_m, res.n_refined_path);
    free(buf);
    return st == SKERRY_OK && res.n_refined_path >= 2 ? 0 : 1;
}
