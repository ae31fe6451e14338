/* SPDX-License-Identifier: BSD-3-Clause */
/* Test support shared by the planner-level tests: a planner in a heap buffer on a
 * synthetic map, and an independent Telemetron model (the table of docs/design.md §3,
 * not src/vessel.c) to re-simulate returned inputs. Tests only: heap, CMocka asserts. */
#ifndef SK_TEST_TPLANNER_H
#define SK_TEST_TPLANNER_H
#include "skerry.h"
#include "skerry_port.h"

typedef struct tplanner { unsigned char *buf; skerry_planner *p; skerry_port port; } tplanner;

/* A 2 km square of water with a 400 m square island in the middle. */
extern const char sk_test_island_map[];

/* Creates a planner for lim in a fresh buffer (posix port, errors logged) and loads
   map (skerry map text; NULL: no map). Fails the test on any error. */
void tp_open_map(tplanner *t, const skerry_limits *lim, const char *map);
void tp_close(tplanner *t);

/* One RK4 step of length h of the independent model from x with inputs XN = [X, N]. */
void sk_test_tele_rk4(double x[6], const double XN[2], double h);
#endif
