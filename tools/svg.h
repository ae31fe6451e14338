/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * SVG pictures written by our own code: the map with roadmap, paths and trajectory
 * (north up), and the time series of states and inputs (like the seed's Figure 5).
 */
#ifndef SKERRY_TOOLS_SVG_H
#define SKERRY_TOOLS_SVG_H

#include <stdio.h>
#include "skerry.h"

/* The map area's frame, for layers drawn by others: a point (n, e) in metres is at
   x = x0 + (e - emin) * s, y = y0 + (nmax - n) * s (px); the area is w x h px. */
typedef struct svg_frame {
    double nmin, nmax, emin, emax, s, x0, y0, w, h;
} svg_frame;

/* A layer a caller adds to the map picture (e.g. a chart's depth areas, tools/chart_svg.c):
   draw() runs inside the map area's clip, under the land; legend() writes legend_h px
   below the picture's own legend, from (x, y), width w. land_opacity (0: 1) and
   land_label ("": "land") restyle the land over it. */
typedef struct svg_layer {
    void (*draw)(FILE *f, const svg_frame *fr, const void *ctx);
    void (*legend)(FILE *f, double x, double y, double w, const void *ctx);
    const void *ctx;
    double legend_h;
    double land_opacity;
    char land_label[48];
} svg_layer;

typedef struct svg_scene {
    const skerry_map_desc *map;          /* rings in the local NED frame (required) */
    const skerry_point *rm_nodes; int rm_n;   /* roadmap (may be empty) */
    const int *rm_edges; int rm_ne;           /* rm_ne node index pairs */
    const skerry_result *res;            /* paths and trajectories (may be NULL) */
    skerry_pose start, goal;
    int has_start, has_goal, goal_heading_set;
    double clearance_m;
    int view_route;      /* 1: zoom to the route (paths + start/goal), 0: whole map */
    const char *title;   /* first line of the caption (may be NULL) */
    const char *subtitle;/* second line (may be NULL) */
    const char *credit;  /* e.g. "© OpenStreetMap contributors" (NULL: none) */
    double width_px;     /* drawing width (default 1000 when <= 0) */
    const char *traj_label; /* legend of the trajectory (NULL: "trajectory (step 3)") */
    int graticule;       /* 1: lat/lon graticule when the map has an origin (default 0) */
    const svg_layer *underlay; /* NULL: none */
} svg_scene;

/* Returns 0, or -1 on a write error or an empty map. */
int svg_write_map(FILE *f, const svg_scene *s);

/* The start of every picture: the XML declaration, the <svg> element (w x h px, its
   viewBox, the font) and a background rect of colour bg. */
void svg_begin(FILE *f, double w, double h, const char *bg);
/* s with XML's special characters escaped. */
void svg_xml_text(FILE *f, const char *s);

/* Six panels: heading (deg), surge u (m/s), sway v (m/s), yaw rate r (deg/s),
   surge force X (N), yaw moment N (N m); the warm start dashed, the trajectory
   solid (legend traj_label, NULL: "trajectory (step 3)"). Either series may be empty. Returns 0, or -1 on a write error or when
   both series are empty. */
int svg_write_plot(FILE *f, const skerry_result *res, const char *title,
                   const char *subtitle, const char *traj_label);

#endif
