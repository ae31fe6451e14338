/* SPDX-License-Identifier: BSD-3-Clause */
/* SVG writer for plan_cli: map picture (north up) and state/input time series. */
#include "svg.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define SVG_PI 3.14159265358979323846

/* ---- small helpers ---------------------------------------------------------- */
static void xml_text(FILE *f, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
    }
}

/* Largest 1, 2 or 5 times a power of ten not above x (x > 0). */
static double nice_floor(double x)
{
    double p = pow(10.0, floor(log10(x)));
    double m = x / p;
    if (m >= 5.0) return 5.0 * p;
    if (m >= 2.0) return 2.0 * p;
    return p;
}

/* A tick step giving about n ticks over range: 1, 2, 2.5 or 5 times a power of 10. */
static double nice_step(double range, int n)
{
    double raw = range / (double)n;
    double p = pow(10.0, floor(log10(raw)));
    double m = raw / p;
    if (m < 1.5) return p;
    if (m < 2.25) return 2.0 * p;
    if (m < 3.5) return 2.5 * p;
    if (m < 7.5) return 5.0 * p;
    return 10.0 * p;
}

static void fmt_tick(char *buf, size_t cap, double v, double step)
{
    int d = 0;
    if (fabs(v) < 1e-9 * step) v = 0.0;
    if (step < 1.0) {
        d = (int)ceil(-log10(step) - 1e-9);
        if (fabs(step * pow(10.0, d) - floor(step * pow(10.0, d) + 0.5)) > 1e-6) d++;
    }
    snprintf(buf, cap, "%.*f", d, v);
}

/* ---- the map picture ------------------------------------------------------------ */
typedef struct view {
    double nmin, nmax, emin, emax;  /* metres */
    double s;                       /* px per metre */
    double x0, y0;                  /* px of the map area's top-left corner */
    double w, h;                    /* px */
} view;

static double vx(const view *v, double e) { return v->x0 + (e - v->emin) * v->s; }
static double vy(const view *v, double n) { return v->y0 + (v->nmax - n) * v->s; }

void svg_xml_text(FILE *f, const char *s)
{
    xml_text(f, s);
}

void svg_begin(FILE *f, double w, double h, const char *bg)
{
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
               "viewBox=\"0 0 %.0f %.0f\" font-family=\"DejaVu Sans, Helvetica, Arial, "
               "sans-serif\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"%s\"/>\n",
            w, h, w, h, bg);
}

/* A caller's layer (svg_scene.underlay) in the map area: the frame it draws in. */
static void underlay_draw(FILE *f, const svg_layer *ul, const view *v)
{
    svg_frame fr;
    fr.nmin = v->nmin; fr.nmax = v->nmax; fr.emin = v->emin; fr.emax = v->emax;
    fr.s = v->s; fr.x0 = v->x0; fr.y0 = v->y0; fr.w = v->w; fr.h = v->h;
    if (ul && ul->draw) ul->draw(f, &fr, ul->ctx);
}

/* lat/lon graticule over the map area (sc->graticule and a map with an origin):
   meridians and parallels are straight in the local frame; labels inside the edges. */
static void graticule(FILE *f, const view *v, double lat0, double lon0)
{
    static const double steps[] = { 1, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001,
                                    0.0005, 0.0002, 0.0001 };
    skerry_point p0, p1, q;
    double la0, lo0, la1, lo1, step = 0.0001, x;
    size_t i;
    p0.north_m = v->nmin; p0.east_m = v->emin;
    p1.north_m = v->nmax; p1.east_m = v->emax;
    if (skerry_geo_from_ned(lat0, lon0, p0, &la0, &lo0) != SKERRY_OK ||
        skerry_geo_from_ned(lat0, lon0, p1, &la1, &lo1) != SKERRY_OK)
        return;
    for (i = 0; i < sizeof steps / sizeof steps[0]; i++)
        if ((la1 - la0 < lo1 - lo0 ? la1 - la0 : lo1 - lo0) / steps[i] >= 3.0) {
            step = steps[i];
            break;
        }
    fprintf(f, "<g stroke=\"#444\" stroke-width=\"0.5\" stroke-dasharray=\"4 3\" "
               "font-size=\"9\" fill=\"#333\">\n");
    for (x = ceil(la0 / step) * step; x <= la1; x += step) {
        if (skerry_geo_to_ned(lat0, lon0, x, lon0, &q) != SKERRY_OK) continue;
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/><text x=\"%.1f\" "
                   "y=\"%.1f\" stroke=\"none\">%.4f\xc2\xb0%c</text>\n", v->x0, vy(v, q.north_m),
                v->x0 + v->w, vy(v, q.north_m), v->x0 + 3, vy(v, q.north_m) - 2, fabs(x),
                x < 0 ? 'S' : 'N');
    }
    for (x = ceil(lo0 / step) * step; x <= lo1; x += step) {
        if (skerry_geo_to_ned(lat0, lon0, lat0, x, &q) != SKERRY_OK) continue;
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/><text x=\"%.1f\" "
                   "y=\"%.1f\" stroke=\"none\">%.4f\xc2\xb0%c</text>\n", vx(v, q.east_m), v->y0,
                vx(v, q.east_m), v->y0 + v->h, vx(v, q.east_m) + 2, v->y0 + v->h - 3, fabs(x),
                x < 0 ? 'W' : 'E');
    }
    fputs("</g>\n", f);
}

static void grow(double *b, double n, double e)
{
    if (n < b[0]) b[0] = n;
    if (n > b[1]) b[1] = n;
    if (e < b[2]) b[2] = e;
    if (e > b[3]) b[3] = e;
}

/* 1 if the segment lies entirely on one outer side of the view (cannot be seen). */
static int seg_outside(const view *v, skerry_point a, skerry_point b)
{
    return (a.north_m < v->nmin && b.north_m < v->nmin) ||
           (a.north_m > v->nmax && b.north_m > v->nmax) ||
           (a.east_m < v->emin && b.east_m < v->emin) ||
           (a.east_m > v->emax && b.east_m > v->emax);
}

static void ring_path(FILE *f, const view *v, const skerry_map_desc *m, int ri)
{
    const skerry_ring *r = &m->rings[ri];
    int i;
    for (i = 0; i < r->count; i++) {
        const skerry_point *p = &m->pts[r->first + i];
        fprintf(f, "%c%.1f %.1f", i ? 'L' : 'M', vx(v, p->east_m), vy(v, p->north_m));
    }
    fputc('Z', f);
}

static void polyline_pts(FILE *f, const view *v, const skerry_point *p, int n,
                         const char *style)
{
    int i;
    if (!p || n < 2) return;
    fprintf(f, "<polyline %s points=\"", style);
    for (i = 0; i < n; i++)
        fprintf(f, "%s%.1f,%.1f", i ? " " : "", vx(v, p[i].east_m), vy(v, p[i].north_m));
    fputs("\"/>\n", f);
}

static void polyline_samples(FILE *f, const view *v, const skerry_sample *p, int n,
                             const char *style)
{
    int i;
    if (!p || n < 2) return;
    fprintf(f, "<polyline %s points=\"", style);
    for (i = 0; i < n; i++)
        fprintf(f, "%s%.1f,%.1f", i ? " " : "", vx(v, p[i].east_m), vy(v, p[i].north_m));
    fputs("\"/>\n", f);
}

/* Styles, shared by the drawing and the legend. */
#define ST_ROADMAP "fill=\"none\" stroke=\"#7a8794\" stroke-width=\"0.5\" stroke-opacity=\"0.7\""
#define ST_ASTAR   "fill=\"none\" stroke=\"#e67e22\" stroke-width=\"2\" stroke-linejoin=\"round\""
#define ST_REFINED "fill=\"none\" stroke=\"#1e8449\" stroke-width=\"1.2\" stroke-linejoin=\"round\""
#define ST_WARM    "fill=\"none\" stroke=\"#1f4e9c\" stroke-width=\"1.8\" stroke-dasharray=\"7,5\""
#define ST_TRAJ    "fill=\"none\" stroke=\"#e74c3c\" stroke-width=\"4\" stroke-opacity=\"0.8\" stroke-linejoin=\"round\""
#define COL_LAND   "#d9cfb4"
#define COL_SHORE  "#8c7d5a"
#define COL_WATER  "#dcecf7"
#define COL_OUT    "#eeeeee"

static void legend_line(FILE *f, double x, double y, const char *style, const char *label)
{
    fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" %s/>\n", x, y, x + 30,
            y, style);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"13\">", x + 36, y + 4.5);
    xml_text(f, label);
    fputs("</text>\n", f);
}

static double text_w(const char *s, double fs)
{
    return 0.56 * fs * (double)strlen(s);
}

static void start_marker(FILE *f, const view *v, const skerry_pose *p)
{
    double x = vx(v, p->east_m), y = vy(v, p->north_m);
    double dx = sin(p->psi_rad), dy = -cos(p->psi_rad);  /* heading from north, cw */
    fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#145a32\" "
               "stroke-width=\"2.5\"/>\n", x, y, x + 24 * dx, y + 24 * dy);
    fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"6\" fill=\"#1e8449\" stroke=\"white\" "
               "stroke-width=\"1.5\"/>\n", x, y);
}

static void goal_marker(FILE *f, const view *v, const skerry_pose *p)
{
    double x = vx(v, p->east_m), y = vy(v, p->north_m);
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"12\" height=\"12\" fill=\"#922b21\" "
               "stroke=\"white\" stroke-width=\"1.5\"/>\n", x - 6, y - 6);
}

/* The map area's content in view v, clipped to it (clip: the clipPath's id): water,
   boundary, underlay, land, roadmap, paths, trajectory, start and goal markers. */
static void draw_content(FILE *f, const svg_scene *sc, const view *v, int bnd,
                         const char *clip)
{
    const skerry_map_desc *m = sc->map;
    const skerry_result *res = sc->res;
    int i;
    fprintf(f, "<defs><clipPath id=\"%s\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
               "height=\"%.1f\"/></clipPath></defs>\n", clip, v->x0, v->y0, v->w, v->h);
    fprintf(f, "<g clip-path=\"url(#%s)\">\n", clip);
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\"/>\n",
            v->x0, v->y0, v->w, v->h, bnd >= 0 ? COL_OUT : COL_WATER);
    if (bnd >= 0) {
        fprintf(f, "<path fill=\"%s\" stroke=\"#555\" stroke-width=\"1\" d=\"", COL_WATER);
        ring_path(f, v, m, bnd);
        fputs("\"/>\n", f);
    }
    underlay_draw(f, sc->underlay, v);   /* e.g. a chart's depth areas */
    /* land: each land ring with the holes that follow it, even-odd fill */
    fprintf(f, "<g fill=\"%s\" fill-opacity=\"%.2f\" stroke=\"%s\" stroke-width=\"0.7\" "
               "fill-rule=\"evenodd\">\n", COL_LAND,
            sc->underlay && sc->underlay->land_opacity > 0 ? sc->underlay->land_opacity : 1.0,
            COL_SHORE);
    for (i = 0; i < m->nrings; i++) {
        int j;
        if (m->rings[i].kind != SKERRY_RING_LAND) continue;
        fputs("<path d=\"", f);
        ring_path(f, v, m, i);
        for (j = i + 1; j < m->nrings && m->rings[j].kind == SKERRY_RING_HOLE; j++)
            ring_path(f, v, m, j);
        fputs("\"/>\n", f);
    }
    fputs("</g>\n", f);

    /* roadmap */
    if (sc->rm_nodes && sc->rm_edges && sc->rm_ne > 0) {
        int k = 0;
        fprintf(f, "<path %s d=\"", ST_ROADMAP);
        for (i = 0; i < sc->rm_ne; i++) {
            int a = sc->rm_edges[2 * i], c = sc->rm_edges[2 * i + 1];
            if (a < 0 || c < 0 || a >= sc->rm_n || c >= sc->rm_n) continue;
            if (seg_outside(v, sc->rm_nodes[a], sc->rm_nodes[c])) continue;
            fprintf(f, "M%.1f %.1fL%.1f %.1f", vx(v, sc->rm_nodes[a].east_m),
                    vy(v, sc->rm_nodes[a].north_m), vx(v, sc->rm_nodes[c].east_m),
                    vy(v, sc->rm_nodes[c].north_m));
            if (++k % 8 == 0) fputc('\n', f);
        }
        fputs("\"/>\n", f);
    }
    if (res) {
        /* the wide trajectory first, the thinner paths on top of it, so that all of
           them stay visible where they coincide */
        polyline_pts(f, v, res->roadmap_path, res->n_roadmap_path, ST_ASTAR);
        polyline_samples(f, v, res->trajectory, res->n_trajectory, ST_TRAJ);
        polyline_pts(f, v, res->refined_path, res->n_refined_path, ST_REFINED);
        polyline_samples(f, v, res->warmstart, res->n_warmstart, ST_WARM);
    }
    if (sc->has_start) start_marker(f, v, &sc->start);
    if (sc->has_goal) goal_marker(f, v, &sc->goal);
    fputs("</g>\n", f);
}

/* The inset around the start: the trajectory (else the warm start) until it is
   SVG_INSET_REACH_M from the start, plus a margin, in a square of a third of the map
   area's smaller side at its top-left corner; drawn only when it magnifies at least
   4 times (a start turn of about 15 m radius is a few pixels in a full-route view). */
#define SVG_INSET_REACH_M 80.0
#define SVG_INSET_MARGIN_M 25.0
#define SVG_INSET_MIN_HALF_M 40.0
static int inset_view(const svg_scene *sc, const view *mv, view *in)
{
    const skerry_result *res = sc->res;
    const skerry_sample *t = NULL;
    double b[4] = { 1e300, -1e300, 1e300, -1e300 }, half, size, cn, ce;
    int n = 0, i;
    if (!sc->has_start || !res) return 0;
    if (res->n_trajectory >= 2) { t = res->trajectory; n = res->n_trajectory; }
    else if (res->n_warmstart >= 2) { t = res->warmstart; n = res->n_warmstart; }
    if (!t) return 0;
    grow(b, sc->start.north_m, sc->start.east_m);
    for (i = 0; i < n; i++) {
        if (hypot(t[i].north_m - sc->start.north_m, t[i].east_m - sc->start.east_m)
            > SVG_INSET_REACH_M)
            break;
        grow(b, t[i].north_m, t[i].east_m);
    }
    half = 0.5 * ((b[1] - b[0]) > (b[3] - b[2]) ? b[1] - b[0] : b[3] - b[2]) + SVG_INSET_MARGIN_M;
    if (half < SVG_INSET_MIN_HALF_M) half = SVG_INSET_MIN_HALF_M;
    size = (mv->w < mv->h ? mv->w : mv->h) / 3.0;
    if (size < 120.0 || size / (2.0 * half) < 4.0 * mv->s) return 0;
    cn = 0.5 * (b[0] + b[1]); ce = 0.5 * (b[2] + b[3]);
    in->nmin = cn - half; in->nmax = cn + half; in->emin = ce - half; in->emax = ce + half;
    in->s = size / (2.0 * half);
    in->w = in->h = size;
    in->x0 = mv->x0 + 10.0; in->y0 = mv->y0 + 10.0;
    /* the map area's corner farthest from the start (clear of the north arrow, the
       scale bar and the credit), so that the start itself stays visible */
    {
        double sx = vx(mv, sc->start.east_m), sy = vy(mv, sc->start.north_m), best = -1e300;
        int c;
        for (c = 0; c < 4; c++) {
            double x = c & 1 ? mv->x0 + mv->w - size - 10.0 : mv->x0 + 10.0;
            double y = c & 2 ? mv->y0 + mv->h - size - (c & 1 ? 34.0 : 52.0)
                             : mv->y0 + (c & 1 ? 54.0 : 10.0);
            double dx = sx - (x + 0.5 * size), dy = sy - (y + 0.5 * size), d = dx * dx + dy * dy;
            if (sc->has_goal) {   /* a corner that would hide the goal comes last */
                double gx = vx(mv, sc->goal.east_m), gy = vy(mv, sc->goal.north_m);
                if (gx > x - 8 && gx < x + size + 8 && gy > y - 8 && gy < y + size + 8) d -= 1e12;
            }
            if (d > best) { best = d; in->x0 = x; in->y0 = y; }
        }
    }
    return 1;
}

static void draw_inset(FILE *f, const svg_scene *sc, const view *mv, const view *in, int bnd)
{
    double len = nice_floor(0.3 * in->w / in->s), px = len * in->s;
    double sx = in->x0 + 10, sy = in->y0 + in->h - 12;
    /* where it is on the map */
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
               "stroke=\"#333\" stroke-width=\"1.2\"/>\n", vx(mv, in->emin), vy(mv, in->nmax),
            (in->emax - in->emin) * mv->s, (in->nmax - in->nmin) * mv->s);
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"white\" "
               "stroke=\"#333\" stroke-width=\"3\"/>\n", in->x0 - 1.5, in->y0 - 1.5, in->w + 3,
            in->h + 3);
    draw_content(f, sc, in, bnd, "insetclip");
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
               "stroke=\"#333\" stroke-width=\"1\"/>\n", in->x0, in->y0, in->w, in->h);
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"17\" fill=\"white\" "
               "fill-opacity=\"0.85\"/>\n", in->x0 + 4, in->y0 + 4, 150.0);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"12\" fill=\"#222\">start, "
               "zoom x%.0f</text>\n", in->x0 + 8, in->y0 + 17, in->s / mv->s);
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"26\" fill=\"white\" "
               "fill-opacity=\"0.85\"/>\n", sx - 5, sy - 18, px + 10);
    fprintf(f, "<path d=\"M%.1f %.1fv5h%.1fv-5\" fill=\"none\" stroke=\"#222\" "
               "stroke-width=\"2\"/>\n", sx, sy, px);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"middle\">%g m"
               "</text>\n", sx + px / 2, sy - 5, len);
}

int svg_write_map(FILE *f, const svg_scene *sc)
{
    const skerry_map_desc *m = sc->map;
    const skerry_result *res = sc->res;
    double b[4] = { 1e300, -1e300, 1e300, -1e300 };
    double W = sc->width_px > 0 ? sc->width_px : 1000.0;
    double pad = 12.0, top = 56.0, legend_h = 74.0, totw, toth, span;
    view v;
    int i, bnd = -1, have_route = 0;

    if (!m || m->nrings < 1 || m->npts < 3) return -1;
    for (i = 0; i < m->nrings; i++)
        if (m->rings[i].kind == SKERRY_RING_BOUNDARY) bnd = i;

    /* view bounds */
    if (sc->view_route && res) {
        for (i = 0; i < res->n_trajectory; i++)
            grow(b, res->trajectory[i].north_m, res->trajectory[i].east_m);
        for (i = 0; i < res->n_warmstart; i++)
            grow(b, res->warmstart[i].north_m, res->warmstart[i].east_m);
        for (i = 0; i < res->n_roadmap_path; i++)
            grow(b, res->roadmap_path[i].north_m, res->roadmap_path[i].east_m);
        for (i = 0; i < res->n_refined_path; i++)
            grow(b, res->refined_path[i].north_m, res->refined_path[i].east_m);
        if (sc->has_start) grow(b, sc->start.north_m, sc->start.east_m);
        if (sc->has_goal) grow(b, sc->goal.north_m, sc->goal.east_m);
        have_route = b[0] <= b[1];
    }
    if (have_route) {
        double cn = 0.5 * (b[0] + b[1]), ce = 0.5 * (b[2] + b[3]);
        double hn = 0.5 * (b[1] - b[0]), he = 0.5 * (b[3] - b[2]);
        hn = hn * 1.12 + 150.0;
        he = he * 1.12 + 150.0;
        if (hn < 0.5 * he) hn = 0.5 * he;  /* not too wide a strip */
        if (he < 0.5 * hn) he = 0.5 * hn;
        b[0] = cn - hn; b[1] = cn + hn; b[2] = ce - he; b[3] = ce + he;
    } else {
        const skerry_ring *r = bnd >= 0 ? &m->rings[bnd] : NULL;
        int first = r ? r->first : 0, count = r ? r->count : m->npts;
        for (i = 0; i < count; i++) grow(b, m->pts[first + i].north_m, m->pts[first + i].east_m);
        span = (b[1] - b[0]) > (b[3] - b[2]) ? b[1] - b[0] : b[3] - b[2];
        b[0] -= 0.01 * span; b[1] += 0.01 * span; b[2] -= 0.01 * span; b[3] += 0.01 * span;
    }
    if (!(b[1] > b[0]) || !(b[3] > b[2])) return -1;
    v.nmin = b[0]; v.nmax = b[1]; v.emin = b[2]; v.emax = b[3];
    v.s = W / (v.emax - v.emin);
    v.w = W;
    v.h = (v.nmax - v.nmin) * v.s;
    if (v.h > 1.3 * W) {  /* very tall: keep the height bounded */
        v.s = 1.3 * W / (v.nmax - v.nmin);
        v.h = 1.3 * W;
        v.w = (v.emax - v.emin) * v.s;
    }
    v.x0 = pad;
    v.y0 = top;
    totw = (v.w > W ? v.w : W) + 2 * pad;
    toth = top + v.h + legend_h + (sc->underlay ? sc->underlay->legend_h : 0.0);

    svg_begin(f, totw, toth, "white");
    if (sc->title) {
        fprintf(f, "<text x=\"%.1f\" y=\"22\" font-size=\"17\" font-weight=\"bold\">", pad);
        xml_text(f, sc->title);
        fputs("</text>\n", f);
    }
    if (sc->subtitle) {
        fprintf(f, "<text x=\"%.1f\" y=\"44\" font-size=\"13\" fill=\"#333\">", pad);
        xml_text(f, sc->subtitle);
        fputs("</text>\n", f);
    }
    draw_content(f, sc, &v, bnd, "mapclip");
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
               "stroke=\"#333\" stroke-width=\"1\"/>\n", v.x0, v.y0, v.w, v.h);
    if (sc->graticule && m->has_origin) graticule(f, &v, m->lat0_deg, m->lon0_deg);
    {
        view in;
        if (inset_view(sc, &v, &in)) draw_inset(f, sc, &v, &in, bnd);
    }

    /* north arrow (north is up) */
    {
        double ax = v.x0 + v.w - 28, ay = v.y0 + 16;
        fprintf(f, "<g><circle cx=\"%.1f\" cy=\"%.1f\" r=\"17\" fill=\"white\" "
                   "fill-opacity=\"0.85\" stroke=\"#333\"/>"
                   "<path d=\"M%.1f %.1fL%.1f %.1fL%.1f %.1fL%.1f %.1fZ\" fill=\"#333\"/>"
                   "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" font-weight=\"bold\" "
                   "text-anchor=\"middle\">N</text></g>\n",
                ax, ay + 12, ax, ay - 2, ax + 6, ay + 18, ax, ay + 13, ax - 6, ay + 18, ax,
                ay + 11);
    }
    /* scale bar: a round length near a fifth of the width */
    {
        double len = nice_floor(0.2 * v.w / v.s), px = len * v.s;
        double sx = v.x0 + 14, sy = v.y0 + v.h - 18;
        char lab[32];
        if (len >= 1000.0) snprintf(lab, sizeof lab, "%g km", len / 1000.0);
        else snprintf(lab, sizeof lab, "%g m", len);
        fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"30\" fill=\"white\" "
                   "fill-opacity=\"0.85\"/>\n", sx - 6, sy - 20, px + 12);
        fprintf(f, "<path d=\"M%.1f %.1fv6h%.1fv-6\" fill=\"none\" stroke=\"#222\" "
                   "stroke-width=\"2\"/>\n", sx, sy, px);
        fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"4\" fill=\"#222\"/>\n",
                sx, sy + 2, px / 2);
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"12\" text-anchor=\"middle\">%s"
                   "</text>\n", sx + px / 2, sy - 6, lab);
    }
    /* credit */
    if (sc->credit) {
        double fs = 12.0, tw = text_w(sc->credit, fs);
        double tx = v.x0 + v.w - 6 - tw, ty = v.y0 + v.h - 7;
        fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"17\" fill=\"white\" "
                   "fill-opacity=\"0.85\"/>\n", tx - 4, ty - 13, tw + 8);
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%.0f\" fill=\"#222\">", tx, ty, fs);
        xml_text(f, sc->credit);
        fputs("</text>\n", f);
    }

    /* legend below the map */
    {
        double lx = pad + 4, ly = v.y0 + v.h + 22, col = 0;
        char buf[64];
        fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"22\" height=\"12\" fill=\"%s\" "
                   "stroke=\"%s\"/>\n", lx + 4, ly - 6, COL_LAND, COL_SHORE);
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"13\">", lx + 36, ly + 4.5);
        xml_text(f, sc->underlay && sc->underlay->land_label[0] ? sc->underlay->land_label : "land");
        fputs("</text>\n", f);
        col = 1;
#define LEGEND_NEXT() do { col++; if (col == 4) { col = 0; ly += 24; } } while (0)
#define LEGEND_X() (lx + col * 240.0)
        if (sc->rm_ne > 0) {
            snprintf(buf, sizeof buf, "roadmap (%d nodes)", sc->rm_n);
            legend_line(f, LEGEND_X(), ly, ST_ROADMAP, buf);
            LEGEND_NEXT();
        }
        if (res && res->n_roadmap_path >= 2) {
            legend_line(f, LEGEND_X(), ly, ST_ASTAR, "A* path (step 1)");
            LEGEND_NEXT();
        }
        if (res && res->n_refined_path >= 2) {
            legend_line(f, LEGEND_X(), ly, ST_REFINED, "refined path (step 2)");
            LEGEND_NEXT();
        }
        if (res && res->n_warmstart >= 2) {
            legend_line(f, LEGEND_X(), ly, ST_WARM, "warm start (step 2)");
            LEGEND_NEXT();
        }
        if (res && res->n_trajectory >= 2) {
            legend_line(f, LEGEND_X(), ly, ST_TRAJ,
                        sc->traj_label ? sc->traj_label : "trajectory (step 3)");
            LEGEND_NEXT();
        }
        if (sc->has_start) {
            fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"6\" fill=\"#1e8449\"/>\n",
                    LEGEND_X() + 15, ly);
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"13\">start (heading)</text>\n",
                    LEGEND_X() + 36, ly + 4.5);
            LEGEND_NEXT();
        }
        if (sc->has_goal) {
            fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"12\" height=\"12\" "
                       "fill=\"#922b21\"/>\n", LEGEND_X() + 9, ly - 6);
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"13\">goal</text>\n",
                    LEGEND_X() + 36, ly + 4.5);
            LEGEND_NEXT();
        }
#undef LEGEND_NEXT
#undef LEGEND_X
    }
    if (sc->underlay && sc->underlay->legend)   /* the layer's own legend below */
        sc->underlay->legend(f, pad + 4, v.y0 + v.h + legend_h, totw - 2 * pad - 4,
                             sc->underlay->ctx);
    fputs("</svg>\n", f);
    return ferror(f) ? -1 : 0;
}

/* ---- time series --------------------------------------------------------------- */
static double sample_val(const skerry_sample *s, int k)
{
    switch (k) {
    case 0: return s->psi_rad * 180.0 / SVG_PI;
    case 1: return s->u_mps;
    case 2: return s->v_mps;
    case 3: return s->r_radps * 180.0 / SVG_PI;
    case 4: return s->X_N;
    default: return s->N_Nm;
    }
}

typedef struct panel {
    double x0, y0, w, h;      /* plot area, px */
    double t0, t1, v0, v1;    /* data range */
} panel;

static double px_t(const panel *p, double t) { return p->x0 + (t - p->t0) / (p->t1 - p->t0) * p->w; }
static double px_v(const panel *p, double v) { return p->y0 + p->h - (v - p->v0) / (p->v1 - p->v0) * p->h; }

static void series(FILE *f, const panel *p, const skerry_sample *s, int n, int k, int stairs,
                   const char *style)
{
    int i;
    if (!s || n < 1) return;
    fprintf(f, "<polyline %s points=\"", style);
    for (i = 0; i < n; i++) {
        double val = sample_val(&s[i], k);
        if (stairs && i > 0)  /* piecewise-constant input: held from the previous node */
            fprintf(f, " %.1f,%.1f", px_t(p, s[i].t_s), px_v(p, sample_val(&s[i - 1], k)));
        fprintf(f, "%s%.1f,%.1f", i ? " " : "", px_t(p, s[i].t_s), px_v(p, val));
    }
    fputs("\"/>\n", f);
}

int svg_write_plot(FILE *f, const skerry_result *res, const char *title, const char *subtitle,
                   const char *traj_label)
{
    static const char *const names[6] = {
        "heading \xcf\x88 (deg)", "surge u (m/s)", "sway v (m/s)", "yaw rate r (deg/s)",
        "surge force X (N)", "yaw moment N (N m)"
    };
    const skerry_sample *ws = res ? res->warmstart : NULL;
    const skerry_sample *tr = res ? res->trajectory : NULL;
    int nw = res && ws ? res->n_warmstart : 0, nt = res && tr ? res->n_trajectory : 0;
    double pw = 420, ph = 170, ml = 78, mr = 22, mt = 34, mb = 44, top = 80;
    double totw = 2 * (ml + pw + mr), toth = top + 3 * (mt + ph + mb) + 10;
    double t0 = 1e300, t1 = -1e300;
    int k, i;

    if (nw < 1 && nt < 1) return -1;
    for (i = 0; i < nw; i++) {
        if (ws[i].t_s < t0) t0 = ws[i].t_s;
        if (ws[i].t_s > t1) t1 = ws[i].t_s;
    }
    for (i = 0; i < nt; i++) {
        if (tr[i].t_s < t0) t0 = tr[i].t_s;
        if (tr[i].t_s > t1) t1 = tr[i].t_s;
    }
    if (!(t1 > t0)) t1 = t0 + 1.0;

    svg_begin(f, totw, toth, "white");
    if (title) {
        fputs("<text x=\"14\" y=\"24\" font-size=\"17\" font-weight=\"bold\">", f);
        xml_text(f, title);
        fputs("</text>\n", f);
    }
    if (subtitle) {
        fputs("<text x=\"14\" y=\"45\" font-size=\"13\" fill=\"#333\">", f);
        xml_text(f, subtitle);
        fputs("</text>\n", f);
    }
    /* legend */
    {
        double lx = totw - 470, ly = 62;
        if (nw > 0) legend_line(f, lx, ly, ST_WARM, "warm start (step 2)");
        if (nt > 0)
            legend_line(f, lx + 230, ly, ST_TRAJ, traj_label ? traj_label : "trajectory (step 3)");
    }

    for (k = 0; k < 6; k++) {
        panel p;
        double lo = 1e300, hi = -1e300, step, tstep, v, t;
        char buf[32];
        int col = k % 2, row = k / 2, stairs = k >= 4, guard;
        p.x0 = col * (ml + pw + mr) + ml;
        p.y0 = top + row * (mt + ph + mb) + mt;
        p.w = pw;
        p.h = ph;
        for (i = 0; i < nw; i++) {
            v = sample_val(&ws[i], k);
            if (isfinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
        }
        for (i = 0; i < nt; i++) {
            v = sample_val(&tr[i], k);
            if (isfinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
        }
        if (!(hi >= lo)) { lo = -1; hi = 1; }
        if (hi - lo < 1e-9 * (fabs(hi) + fabs(lo)) + 1e-12) {
            double d = fabs(hi) > 0 ? 0.1 * fabs(hi) : 1.0;
            lo -= d; hi += d;
        } else {
            double d = 0.06 * (hi - lo);
            lo -= d; hi += d;
        }
        step = nice_step(hi - lo, 5);
        p.v0 = floor(lo / step) * step;
        p.v1 = ceil(hi / step) * step;
        p.t0 = t0; p.t1 = t1;
        tstep = nice_step(t1 - t0, 6);

        fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#fbfbfb\" "
                   "stroke=\"#333\"/>\n", p.x0, p.y0, p.w, p.h);
        /* y grid and ticks */
        guard = 0;
        for (v = p.v0; v <= p.v1 + 1e-9 * step && guard < 40; v += step, guard++) {
            double y = px_v(&p, v);
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                       "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n",
                    p.x0, y, p.x0 + p.w, y, p.x0 - 5, y, p.x0, y);
            fmt_tick(buf, sizeof buf, v, step);
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"end\">%s"
                       "</text>\n", p.x0 - 8, y + 4, buf);
        }
        /* zero line */
        if (p.v0 < 0 && p.v1 > 0)
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#999\"/>\n",
                    p.x0, px_v(&p, 0), p.x0 + p.w, px_v(&p, 0));
        /* t ticks */
        guard = 0;
        for (t = ceil(t0 / tstep) * tstep; t <= t1 + 1e-9 * tstep && guard < 40;
             t += tstep, guard++) {
            double x = px_t(&p, t);
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#eee\"/>"
                       "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n",
                    x, p.y0, x, p.y0 + p.h, x, p.y0 + p.h, x, p.y0 + p.h + 5);
            fmt_tick(buf, sizeof buf, t, tstep);
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"middle\">%s"
                       "</text>\n", x, p.y0 + p.h + 18, buf);
        }
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"12\" text-anchor=\"middle\">"
                   "time t (s)</text>\n", p.x0 + p.w / 2, p.y0 + p.h + 35);
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"14\" font-weight=\"bold\">",
                p.x0, p.y0 - 9);
        xml_text(f, names[k]);
        fputs("</text>\n", f);
        fprintf(f, "<svg x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" "
                   "viewBox=\"%.1f %.1f %.1f %.1f\" overflow=\"hidden\">\n",
                p.x0, p.y0, p.w, p.h, p.x0, p.y0, p.w, p.h);
        /* the dashed warm start on top, so it stays visible where the two agree */
        series(f, &p, tr, nt, k, stairs, ST_TRAJ);
        series(f, &p, ws, nw, k, stairs, ST_WARM);
        fputs("</svg>\n", f);
    }
    fputs("</svg>\n", f);
    return ferror(f) ? -1 : 0;
}
