/* SPDX-License-Identifier: BSD-3-Clause */
/* plan_cli --map M without a start and goal: the map drawn on its own (depth areas of a
 * chart shaded by depth, the no-go set over them, a lat/lon graticule), its extent
 * printed, and --export-map written. The depth areas and their legend are also the
 * layer plan SVGs of a chart draw under the land (cx_svg_underlay). See cli_charts.h. */
#define _POSIX_C_SOURCE 200809L
#include "cli_charts.h"
#include "output.h"
#include "svg.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* what every picture of chart data carries (the NOAA ENC User Agreement) */
static const char noaa_note[] =
    "Source: NOAA ENC data; not an official NOAA ENC. Not for navigation.";

static double cx_x(const svg_frame *v, double e) { return v->x0 + (e - v->emin) * v->s; }
static double cx_y(const svg_frame *v, double n) { return v->y0 + (v->nmax - n) * v->s; }

static void ring_path(FILE *f, const svg_frame *v, const skerry_point *p, int first, int count)
{
    int i;
    for (i = 0; i < count; i++)
        fprintf(f, "%s%.1f %.1f", i ? "L" : "M", cx_x(v, p[first + i].east_m),
                cx_y(v, p[first + i].north_m));
    fputc('Z', f);
}

/* Chart depth colours (shallow dark to deep white), by DRVAL1 of the area. */
static const char *depth_fill(double d)
{
    if (isnan(d)) return "#b7b7b7";
    if (d < 0.0) return "#a9c98f";    /* drying */
    if (d < 2.0) return "#5b9bd5";
    if (d < 5.0) return "#8fbce6";
    if (d < 10.0) return "#c4dcf2";
    if (d < 20.0) return "#e3eef9";
    return "#ffffff";
}

/* The depth areas of a chart (ctx), shaded by DRVAL1; areas wholly outside the frame
   are left out (a plan picture zoomed to its route shows a few of the 500). */
static void depth_areas(FILE *f, const svg_frame *v, const void *ctx)
{
    const chart_map *cm = ctx;
    int i, j, k;
    for (i = 0; i < cm->nareas; i++) {
        const chart_area *a = &cm->areas[i];
        const skerry_ring *outer;
        double b[4] = { 1e300, -1e300, 1e300, -1e300 };
        if (a->nrings < 1) continue;
        outer = &cm->shade_rings[a->first_ring];
        for (k = 0; k < outer->count; k++) {
            const skerry_point *p = &cm->shade_pts[outer->first + k];
            b[0] = fmin(b[0], p->north_m); b[1] = fmax(b[1], p->north_m);
            b[2] = fmin(b[2], p->east_m); b[3] = fmax(b[3], p->east_m);
        }
        if (b[1] < v->nmin || b[0] > v->nmax || b[3] < v->emin || b[2] > v->emax) continue;
        fprintf(f, "<path fill=\"%s\" fill-rule=\"evenodd\" stroke=\"#7aa6cf\" "
                "stroke-width=\"0.3\" d=\"", depth_fill(a->drval1_m));
        for (j = 0; j < a->nrings; j++) {
            const skerry_ring *r = &cm->shade_rings[a->first_ring + j];
            ring_path(f, v, cm->shade_pts, r->first, r->count);
        }
        fprintf(f, "\"/>\n");
    }
}

/* Their legend (one row of swatches from (x, y)) and the NOAA note under it. */
#define DEPTH_LEGEND_H 44.0
static void depth_legend(FILE *f, double x, double y, double w, const void *ctx)
{
    static const double ds[] = { -1, 1, 3, 7, 15, 30 };
    static const char *const labs[] = { "drying", "0-2 m", "2-5 m", "5-10 m", "10-20 m",
                                        "20 m +" };
    double step = fmin(95.0, w / 6.0);
    int i;
    (void)ctx;
    for (i = 0; i < 6; i++)
        fprintf(f, "<rect x=\"%.0f\" y=\"%.0f\" width=\"14\" height=\"10\" fill=\"%s\" "
                "stroke=\"#7aa6cf\"/><text x=\"%.0f\" y=\"%.0f\" font-size=\"11\">%s</text>\n",
                x + step * i, y, depth_fill(ds[i]), x + step * i + 18, y + 9, labs[i]);
    fprintf(f, "<text x=\"%.0f\" y=\"%.0f\" font-size=\"10\">", x, y + 26);
    svg_xml_text(f, noaa_note);
    fprintf(f, "</text>\n");
}

int cx_svg_underlay(const chart_map *cm, svg_layer *ul)
{
    memset(ul, 0, sizeof *ul);
    if (!cm || !cm->is_chart || cm->nareas < 1) return 0;
    snprintf(ul->land_label, sizeof ul->land_label, "no-go (< %.2f m)", cm->safety_depth_m);
    ul->draw = depth_areas;
    ul->legend = depth_legend;
    ul->ctx = cm;
    ul->legend_h = DEPTH_LEGEND_H;
    ul->land_opacity = 0.8;
    return 1;
}

static double nice_step(double span_deg)
{
    static const double steps[] = { 5, 2, 1, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002,
                                    0.001, 0.0005, 0.0002, 0.0001 };
    size_t i;
    for (i = 0; i < sizeof steps / sizeof steps[0]; i++)
        if (span_deg / steps[i] >= 4.0) return steps[i];
    return 0.0001;
}

static void deg_label(char *buf, size_t cap, double v, int lat)
{
    double a = fabs(v);
    int d = (int)floor(a + 1e-9);
    double m = (a - d) * 60.0;
    if (m > 59.9995) { d++; m = 0.0; }
    snprintf(buf, cap, "%d\xc2\xb0%06.3f'%c", d, m, lat ? (v < 0 ? 'S' : 'N')
                                                        : (v < 0 ? 'W' : 'E'));
}

/* a track from a plan_cli CSV (lat, lon columns), in the map's frame */
typedef struct track { skerry_point *p; int n; char label[96]; } track;

static int read_track(const char *spec, const skerry_map_desc *d, track *t)
{
    char path[1024], line[1024];
    const char *eq = strchr(spec, '=');
    FILE *f;
    int ilat = -1, ilon = -1, cap = 0;
    size_t n = eq ? (size_t)(eq - spec) : strlen(spec);
    memset(t, 0, sizeof *t);
    snprintf(path, sizeof path, "%.*s", (int)(n < sizeof path ? n : sizeof path - 1), spec);
    snprintf(t->label, sizeof t->label, "%.95s", eq ? eq + 1 : path);
    f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "plan_cli: --overlay: cannot open %s\n", path);
        return -1;
    }
    if (fgets(line, sizeof line, f)) {
        char *tok, *save = NULL;
        int k = 0;
        for (tok = strtok_r(line, ",\r\n", &save); tok; tok = strtok_r(NULL, ",\r\n", &save), k++) {
            if (!strcmp(tok, "lat")) ilat = k;
            if (!strcmp(tok, "lon")) ilon = k;
        }
    }
    if (ilat < 0 || ilon < 0 || !d->has_origin) {
        fprintf(stderr, "plan_cli: --overlay: %s has no lat,lon columns (a plan_cli CSV of a "
                "map with an origin) or the map has no origin\n", path);
        fclose(f);
        return -1;
    }
    while (fgets(line, sizeof line, f)) {
        char *tok, *save = NULL;
        double lat = NAN, lon = NAN;
        int k = 0;
        skerry_point q;
        for (tok = strtok_r(line, ",\r\n", &save); tok; tok = strtok_r(NULL, ",\r\n", &save), k++) {
            if (k == ilat) lat = strtod(tok, NULL);
            if (k == ilon) lon = strtod(tok, NULL);
        }
        if (skerry_geo_to_ned(d->lat0_deg, d->lon0_deg, lat, lon, &q) != SKERRY_OK) continue;
        if (t->n == cap) {
            skerry_point *np;
            cap = cap ? 2 * cap : 1024;
            np = realloc(t->p, sizeof *np * (size_t)cap);
            if (!np) break;
            t->p = np;
        }
        t->p[t->n++] = q;
    }
    fclose(f);
    return t->n >= 2 ? 0 : -1;
}

static int write_svg(FILE *f, const skerry_map_desc *d, const chart_map *cm,
                     const char *name, const char *credit, const track *tr, int ntr)
{
    double b[4] = { 1e300, -1e300, 1e300, -1e300 }, W = 1000.0, lat0 = d->lat0_deg,
           lon0 = d->lon0_deg;
    double top = 50.0, bottom = 70.0 + 20.0 * ntr, left = 84.0, right = 20.0, H;
    svg_frame v;
    int i, j, bnd = 0;
    for (i = 0; i < d->nrings; i++)
        if (d->rings[i].kind == SKERRY_RING_BOUNDARY) bnd = i;
    for (i = 0; i < d->rings[bnd].count; i++) {
        const skerry_point *p = &d->pts[d->rings[bnd].first + i];
        if (p->north_m < b[0]) b[0] = p->north_m;
        if (p->north_m > b[1]) b[1] = p->north_m;
        if (p->east_m < b[2]) b[2] = p->east_m;
        if (p->east_m > b[3]) b[3] = p->east_m;
    }
    if (!(b[1] > b[0] && b[3] > b[2])) return -1;
    if (ntr > 0) {   /* zoom to the tracks */
        double t4[4] = { 1e300, -1e300, 1e300, -1e300 }, pad;
        int k;
        for (i = 0; i < ntr; i++)
            for (k = 0; k < tr[i].n; k++) {
                if (tr[i].p[k].north_m < t4[0]) t4[0] = tr[i].p[k].north_m;
                if (tr[i].p[k].north_m > t4[1]) t4[1] = tr[i].p[k].north_m;
                if (tr[i].p[k].east_m < t4[2]) t4[2] = tr[i].p[k].east_m;
                if (tr[i].p[k].east_m > t4[3]) t4[3] = tr[i].p[k].east_m;
            }
        pad = 0.12 * fmax(t4[1] - t4[0], t4[3] - t4[2]) + 500.0;
        b[0] = fmax(b[0], t4[0] - pad); b[1] = fmin(b[1], t4[1] + pad);
        b[2] = fmax(b[2], t4[2] - pad); b[3] = fmin(b[3], t4[3] + pad);
    }
    v.nmin = b[0]; v.nmax = b[1]; v.emin = b[2]; v.emax = b[3];
    v.s = W / (b[3] - b[2]);
    if ((b[1] - b[0]) * v.s > 1.4 * W) v.s = 1.4 * W / (b[1] - b[0]);
    v.x0 = left;
    v.y0 = top;
    H = (b[1] - b[0]) * v.s;
    v.w = (b[3] - b[2]) * v.s;
    v.h = H;
    svg_begin(f, left + v.w + right, top + H + bottom, "#f4f1ea");
    fprintf(f, "<clipPath id=\"mapclip\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
            "height=\"%.1f\"/></clipPath>\n", left, top, (b[3] - b[2]) * v.s, H);
    fprintf(f, "<text x=\"%.0f\" y=\"22\" font-size=\"16\" font-weight=\"bold\">skerry map: ",
            left);
    svg_xml_text(f, name);
    fprintf(f, "</text>\n<text x=\"%.0f\" y=\"40\" font-size=\"12\">", left);
    if (cm && cm->is_chart)
        fprintf(f, "S-57, updates applied; no-go under %.2f m: land, shallows, hazards, "
                "unsurveyed (%d polygons, %d holes, %d vertices)",
                cm->safety_depth_m, cm->npolygons, cm->nholes, cm->nland_vertices);
    else
        fprintf(f, "%d rings, %d vertices; origin %.6f, %.6f", d->nrings, d->npts, lat0, lon0);
    fprintf(f, "</text>\n");
    fprintf(f, "<g clip-path=\"url(#mapclip)\">\n");
    /* water inside the boundary */
    fprintf(f, "<path fill=\"#ffffff\" stroke=\"#333\" stroke-width=\"1\" d=\"");
    ring_path(f, &v, d->pts, d->rings[bnd].first, d->rings[bnd].count);
    fprintf(f, "\"/>\n");
    if (cm) depth_areas(f, &v, cm);   /* shaded by DRVAL1 */
    /* the no-go set (land polygons with their holes) */
    fprintf(f, "<path fill=\"#d9c38f\" fill-opacity=\"%s\" fill-rule=\"evenodd\" "
            "stroke=\"#8a6d2f\" stroke-width=\"0.5\" d=\"", cm && cm->is_chart ? "0.8" : "1");
    for (i = 0; i < d->nrings; i++) {
        const skerry_ring *r = &d->rings[i];
        if (r->kind == SKERRY_RING_BOUNDARY) continue;
        ring_path(f, &v, d->pts, r->first, r->count);
    }
    fprintf(f, "\"/>\n");
    {   /* tracks */
        static const char *const col[4] = { "#c0392b", "#7d3c98", "#117a65", "#b9770e" };
        for (i = 0; i < ntr; i++) {
            fprintf(f, "<path fill=\"none\" stroke=\"%s\" stroke-width=\"2.2\"%s d=\"",
                    col[i], i ? " stroke-dasharray=\"7 4\"" : "");
            for (j = 0; j < tr[i].n; j++)
                fprintf(f, "%s%.1f %.1f", j ? "L" : "M", cx_x(&v, tr[i].p[j].east_m),
                        cx_y(&v, tr[i].p[j].north_m));
            fprintf(f, "\"/>\n<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"#1e8449\"/>"
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"8\" height=\"8\" fill=\"#922b21\"/>\n",
                    cx_x(&v, tr[i].p[0].east_m), cx_y(&v, tr[i].p[0].north_m),
                    cx_x(&v, tr[i].p[tr[i].n - 1].east_m) - 4,
                    cx_y(&v, tr[i].p[tr[i].n - 1].north_m) - 4);
        }
    }
    fprintf(f, "</g>\n");
    /* graticule: meridians and parallels are straight lines in the local frame */
    if (d->has_origin) {
        skerry_point p0 = { b[0], b[2] }, p1 = { b[1], b[3] };
        double la0, lo0, la1, lo1, step, x;
        skerry_geo_from_ned(lat0, lon0, p0, &la0, &lo0);
        skerry_geo_from_ned(lat0, lon0, p1, &la1, &lo1);
        step = nice_step(fmin(la1 - la0, lo1 - lo0));
        fprintf(f, "<g stroke=\"#555\" stroke-width=\"0.6\" stroke-dasharray=\"4 3\" "
                "font-size=\"10\" fill=\"#333\">\n");
        for (x = ceil(la0 / step) * step; x <= la1 + 1e-12; x += step) {
            skerry_point q;
            char lab[32];
            if (skerry_geo_to_ned(lat0, lon0, x, lon0, &q) != SKERRY_OK) continue;
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>", cx_x(&v, b[2]),
                    cx_y(&v, q.north_m), cx_x(&v, b[3]), cx_y(&v, q.north_m));
            deg_label(lab, sizeof lab, x, 1);
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\" stroke=\"none\">%s"
                    "</text>\n", left - 4, cx_y(&v, q.north_m) + 3, lab);
        }
        for (x = ceil(lo0 / step) * step; x <= lo1 + 1e-12; x += step) {
            skerry_point q;
            char lab[32];
            if (skerry_geo_to_ned(lat0, lon0, lat0, x, &q) != SKERRY_OK) continue;
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>",
                    cx_x(&v, q.east_m), cx_y(&v, b[1]), cx_x(&v, q.east_m), cx_y(&v, b[0]));
            deg_label(lab, sizeof lab, x, 0);
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" stroke=\"none\">%s"
                    "</text>\n", cx_x(&v, q.east_m), top + H + 14, lab);
        }
        fprintf(f, "</g>\n");
    }
    /* legend */
    if (cm && cm->is_chart) {
        double y = top + H + 30;
        depth_legend(f, left, y, 570.0, cm);
        fprintf(f, "<rect x=\"%.0f\" y=\"%.0f\" width=\"14\" height=\"10\" fill=\"#d9c38f\" "
                "stroke=\"#8a6d2f\"/><text x=\"%.0f\" y=\"%.0f\" font-size=\"11\">no-go "
                "(&lt; %.1f m)</text>\n", left + 570, y, left + 588, y + 9, cm->safety_depth_m);
    } else if (credit) {
        fprintf(f, "<text x=\"%.0f\" y=\"%.0f\" font-size=\"11\">", left, top + H + 40);
        svg_xml_text(f, credit);
        fprintf(f, "</text>\n");
    }
    {   /* track legend */
        static const char *const col[4] = { "#c0392b", "#7d3c98", "#117a65", "#b9770e" };
        for (i = 0; i < ntr; i++) {
            fprintf(f, "<line x1=\"%.0f\" y1=\"%.0f\" x2=\"%.0f\" y2=\"%.0f\" stroke=\"%s\" "
                    "stroke-width=\"2.2\"%s/><text x=\"%.0f\" y=\"%.0f\" font-size=\"11\">",
                    left, top + H + 68 + 20.0 * i, left + 24, top + H + 68 + 20.0 * i, col[i],
                    i ? " stroke-dasharray=\"7 4\"" : "", left + 30, top + H + 72 + 20.0 * i);
            svg_xml_text(f, tr[i].label);
            fprintf(f, "</text>\n");
        }
    }
    fprintf(f, "</svg>\n");
    return ferror(f) ? -1 : 0;
}

int cx_map_only(const cx_opts *c, const skerry_map_desc *d, const chart_map *cm,
                const char *name, const char *svg_path, const char *credit)
{
    char err[512];
    out_file of;
    int i;
    double b[4] = { 1e300, -1e300, 1e300, -1e300 };
    const chart_map *chart = cm && cm->desc.npts > 0 ? cm : NULL;
    for (i = 0; i < d->nrings; i++)
        if (d->rings[i].kind == SKERRY_RING_BOUNDARY) {
            int k;
            for (k = 0; k < d->rings[i].count; k++) {
                const skerry_point *p = &d->pts[d->rings[i].first + k];
                if (p->north_m < b[0]) b[0] = p->north_m;
                if (p->north_m > b[1]) b[1] = p->north_m;
                if (p->east_m < b[2]) b[2] = p->east_m;
                if (p->east_m > b[3]) b[3] = p->east_m;
            }
        }
    if (!(b[1] >= b[0])) {
        fprintf(stderr, "plan_cli: %s: the map has no boundary\n", name);
        return 3;
    }
    printf("map %s: extent north %.1f..%.1f m, east %.1f..%.1f m (%.1f x %.1f km)\n", name,
           b[0], b[1], b[2], b[3], (b[1] - b[0]) / 1e3, (b[3] - b[2]) / 1e3);
    if (d->has_origin) {
        skerry_point p0 = { b[0], b[2] }, p1 = { b[1], b[3] };
        double la0, lo0, la1, lo1;
        skerry_geo_from_ned(d->lat0_deg, d->lon0_deg, p0, &la0, &lo0);
        skerry_geo_from_ned(d->lat0_deg, d->lon0_deg, p1, &la1, &lo1);
        printf("map %s: origin %.7f, %.7f; lat %.7f..%.7f, lon %.7f..%.7f\n", name,
               d->lat0_deg, d->lon0_deg, la0, la1, lo0, lo1);
    }
    if (svg_path) {
        if (out_open(&of, svg_path, err, sizeof err) != 0) {
            fprintf(stderr, "plan_cli: --svg: %s\n", err);
            return 6;
        }
        track tr[4];
        int nt = 0, bad = 0;
        for (i = 0; i < c->n_overlay; i++) {
            if (read_track(c->overlay[i], d, &tr[nt]) != 0) {
                free(tr[nt].p);
                bad = 1;
                break;
            }
            nt++;
        }
        if (bad || write_svg(of.f, d, chart, name, credit, tr, nt) != 0) {
            for (i = 0; i < nt; i++) free(tr[i].p);
            out_abort(&of);
            fprintf(stderr, "plan_cli: --svg: could not write %s\n", svg_path);
            return bad ? 3 : 6;
        }
        for (i = 0; i < nt; i++) free(tr[i].p);
        if (out_commit(&of, err, sizeof err) != 0) {
            fprintf(stderr, "plan_cli: --svg: %s\n", err);
            return 6;
        }
        if (!c->quiet) fprintf(stderr, "plan_cli: wrote %s\n", svg_path);
    }
    if (c->export_map && cx_export_map(c, d, chart, name) != 0) return 6;
    return 0;
}

int cx_export_map(const cx_opts *c, const skerry_map_desc *d, const chart_map *cm,
                  const char *name)
{
    char err[512], note[640];
    out_file of;
    if (cm && cm->is_chart)
        snprintf(note, sizeof note, "%s: S-57 chart %s, updates applied, read through GDAL\n"
                 "no-go: LNDARE, DEPARE/DRGARE with DRVAL1 < %.2f m, UNSARE, OBSTRN/WRECKS/"
                 "UWTROC with VALSOU unknown or < %.2f m, SLCONS\n"
                 "%s\nRedistributed under the NOAA ENC User Agreement.", name, cm->source,
                 cm->safety_depth_m, cm->safety_depth_m, noaa_note);
    else
        snprintf(note, sizeof note, "%s: map exported by plan_cli%s%s", name,
                 c->map_credit ? "\n" : "", c->map_credit ? c->map_credit : "");
    if (out_open(&of, c->export_map, err, sizeof err) != 0) {
        fprintf(stderr, "plan_cli: --export-map: %s\n", err);
        return -1;
    }
    if (chart_write_map_text(of.f, d, note) != 0) {
        out_abort(&of);
        fprintf(stderr, "plan_cli: --export-map: could not write %s\n", c->export_map);
        return -1;
    }
    if (out_commit(&of, err, sizeof err) != 0) {
        fprintf(stderr, "plan_cli: --export-map: %s\n", err);
        return -1;
    }
    if (!c->quiet) fprintf(stderr, "plan_cli: wrote %s\n", c->export_map);
    return 0;
}
