/* SPDX-License-Identifier: BSD-3-Clause */
/* Autopilot-ready outputs of a trajectory (tools only):
 *
 * QGC WPL 110, the plain-text mission format of QGroundControl and ArduPilot (Rover and
 * boats): a header line "QGC WPL 110", then one tab-separated item a line
 *   SEQ CURRENT FRAME COMMAND P1 P2 P3 P4 LAT LON ALT AUTOCONTINUE
 * item 0 is the home position (the start, frame 0 = global); then, in order, for every
 * leg a MAV_CMD_DO_CHANGE_SPEED (178, frame 2, P1 = 1 ground speed, P2 = m/s, P3 = -1
 * throttle unchanged) where the leg's planned speed differs from the speed last
 * commanded by at least dv_mps (and before the first leg), and the MAV_CMD_NAV_WAYPOINT
 * (16, frame 3 = global, relative altitude 0) that ends the leg. Degrees with 8
 * decimals (about 1 mm).
 *
 * Waypoints are the trajectory's samples kept by a Douglas-Peucker decimation: every
 * sample lies within tol_m (cross-track) of the leg between the waypoints around it.
 * Samples where the ground speed has moved by dv_mps from the level of the last such
 * break are always kept, so a leg's speed is nearly constant; a leg's speed is its
 * length over its planned duration.
 *
 * GPX 1.1: one track, one segment, one trkpt per trajectory sample with its time
 * (departure + t, UTC, milliseconds). */
#ifndef SKERRY_TOOLS_MISSION_H
#define SKERRY_TOOLS_MISSION_H
#include <stdio.h>
#include "skerry.h"

#define MISSION_DV_MPS 0.5   /* speed step that starts a new leg speed */

/* Indices of the kept samples into keep (room for n), first and last always; returns
   how many, or -1 for bad input (n < 2, tol_m <= 0). */
int mission_decimate(const skerry_sample *s, int n, double tol_m, double dv_mps, int *keep);

/* Writes the QGC WPL 110 file; returns the number of waypoints (NAV items), -1 on a
   write error or bad input. n_speed gets the number of speed items (may be NULL). */
int mission_write_qgc(FILE *f, const skerry_sample *s, int n, double lat0_deg,
                      double lon0_deg, double tol_m, double dv_mps, int *n_speed);

/* Writes the GPX track; departure_unix_s is the UTC time of t = 0 (seconds since
   1970). 0, or -1 on a write error. */
int mission_write_gpx(FILE *f, const skerry_sample *s, int n, double lat0_deg,
                      double lon0_deg, double departure_unix_s, const char *name);

/* "YYYY-MM-DDTHH:MM:SSZ" (or with fractional seconds) to seconds since 1970, UTC.
   0, or -1 if malformed. */
int mission_parse_utc(const char *iso, double *unix_s);

#endif
