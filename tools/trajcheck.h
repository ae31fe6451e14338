/* SPDX-License-Identifier: BSD-3-Clause */
/* The request-side check of a returned trajectory, shared by the tests and the bench
   programs: every sample keeps the vessel's state and input bounds, the times
   increase, and the first sample is the requested start state. */
#ifndef SKERRY_TOOLS_TRAJCHECK_H
#define SKERRY_TOOLS_TRAJCHECK_H
#include "skerry.h"
#include "skerry_stage.h"

/* Tolerances: bounds 0.1 % of the bound (at least 1e-3 in its unit; the verification
   accepts that much), start 0.5 m, 0.01 rad, 0.05 m/s, 0.005 rad/s. */

/* 0 if r's trajectory passes (or is empty); else 1 and a reason in why (may be NULL,
   cap bytes). vp: the vessel the plan was asked for (NULL: the Telemetron class);
   start: the requested start pose (NULL: not checked). */
int trajcheck(const skerry_result *r, const skerry_pose *start,
              const skerry_vessel_params *vp, char *why, size_t cap);

/* For the bench programs: trajcheck(r, start, vp) or a line naming who (the program
   and case) and the reason on stderr, then exit(1), so make bench fails. */
void trajcheck_or_exit(const char *who, const skerry_result *r, const skerry_pose *start,
                       const skerry_vessel_params *vp);
#endif
