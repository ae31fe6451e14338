/* SPDX-License-Identifier: BSD-3-Clause */
/* QGC WPL 110 missions and GPX tracks of a trajectory (see mission.h). */
#define _POSIX_C_SOURCE 200809L
#include "mission.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double seg_dist(double pn, double pe, double an, double ae, double bn, double be)
{
    double dn = bn - an, de = be - ae, L2 = dn * dn + de * de, t;
    if (L2 <= 0.0) return hypot(pn - an, pe - ae);
    t = ((pn - an) * dn + (pe - ae) * de) / L2;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
    return hypot(pn - (an + t * dn), pe - (ae + t * de));
}

static double ground_speed(const skerry_sample *q)
{
    return hypot(q->u_mps, q->v_mps);
}

int mission_decimate(const skerry_sample *s, int n, double tol_m, double dv_mps, int *keep)
{
    char *mark;
    int *stack, i, top = 0, nk = 0;
    double level;
    if (!s || !keep || n < 2 || !(tol_m > 0.0)) return -1;
    mark = calloc((size_t)n, 1);
    stack = malloc(sizeof *stack * 2 * (size_t)n);
    if (!mark || !stack) {
        free(mark);
        free(stack);
        return -1;
    }
    mark[0] = mark[n - 1] = 1;
    /* speed breaks */
    level = ground_speed(&s[0]);
    for (i = 1; i < n - 1; i++)
        if (dv_mps > 0.0 && fabs(ground_speed(&s[i]) - level) >= dv_mps) {
            mark[i] = 1;
            level = ground_speed(&s[i]);
        }
    /* Douglas-Peucker between consecutive marks, with an explicit stack */
    {
        int a = 0;
        for (i = 1; i < n; i++) {
            if (!mark[i]) continue;
            stack[top++] = a;
            stack[top++] = i;
            a = i;
        }
    }
    while (top > 0) {
        int b = stack[--top], a = stack[--top], worst = -1, k;
        double dmax = 0.0;
        for (k = a + 1; k < b; k++) {
            double d = seg_dist(s[k].north_m, s[k].east_m, s[a].north_m, s[a].east_m,
                                s[b].north_m, s[b].east_m);
            if (d > dmax) {
                dmax = d;
                worst = k;
            }
        }
        if (worst >= 0 && dmax > tol_m) {
            mark[worst] = 1;
            stack[top++] = a;
            stack[top++] = worst;
            stack[top++] = worst;
            stack[top++] = b;
        }
    }
    for (i = 0; i < n; i++)
        if (mark[i]) keep[nk++] = i;
    free(mark);
    free(stack);
    return nk;
}

static int ll_of(double lat0, double lon0, double n, double e, double *lat, double *lon)
{
    skerry_point q;
    q.north_m = n;
    q.east_m = e;
    return skerry_geo_from_ned(lat0, lon0, q, lat, lon) == SKERRY_OK ? 0 : -1;
}

int mission_write_qgc(FILE *f, const skerry_sample *s, int n, double lat0_deg,
                      double lon0_deg, double tol_m, double dv_mps, int *n_speed)
{
    int *keep, nk, j, seq = 0, nsp = 0;
    double lat, lon, last_cmd = -1.0;
    if (!s || n < 2) return -1;
    keep = malloc(sizeof *keep * (size_t)n);
    if (!keep) return -1;
    nk = mission_decimate(s, n, tol_m, dv_mps, keep);
    if (nk < 2 || ll_of(lat0_deg, lon0_deg, s[0].north_m, s[0].east_m, &lat, &lon)) {
        free(keep);
        return -1;
    }
    fprintf(f, "QGC WPL 110\n");
    fprintf(f, "%d\t1\t0\t16\t0\t0\t0\t0\t%.8f\t%.8f\t0\t1\n", seq++, lat, lon);
    for (j = 1; j < nk; j++) {
        const skerry_sample *a = &s[keep[j - 1]], *b = &s[keep[j]];
        double len = 0.0, dt = b->t_s - a->t_s, v;
        int k;
        for (k = keep[j - 1]; k < keep[j]; k++)
            len += hypot(s[k + 1].north_m - s[k].north_m, s[k + 1].east_m - s[k].east_m);
        v = dt > 0.0 ? len / dt : ground_speed(b);
        if (last_cmd < 0.0 || fabs(v - last_cmd) >= dv_mps) {
            fprintf(f, "%d\t0\t2\t178\t1\t%.3f\t-1\t0\t0\t0\t0\t1\n", seq++, v);
            last_cmd = v;
            nsp++;
        }
        if (ll_of(lat0_deg, lon0_deg, b->north_m, b->east_m, &lat, &lon)) {
            free(keep);
            return -1;
        }
        fprintf(f, "%d\t0\t3\t16\t0\t0\t0\t0\t%.8f\t%.8f\t0\t1\n", seq++, lat, lon);
    }
    free(keep);
    if (n_speed) *n_speed = nsp;
    return ferror(f) ? -1 : nk - 1;
}

static void utc_text(char *buf, size_t cap, double unix_s)
{
    double whole = floor(unix_s);
    time_t t = (time_t)whole;
    int ms = (int)floor((unix_s - whole) * 1000.0 + 0.5);
    struct tm tmv;
    if (ms >= 1000) {
        ms -= 1000;
        t += 1;
    }
    gmtime_r(&t, &tmv);
    snprintf(buf, cap, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", (tmv.tm_year + 1900) % 10000,
             (tmv.tm_mon + 1) % 100, tmv.tm_mday % 100, tmv.tm_hour % 100, tmv.tm_min % 100,
             tmv.tm_sec % 100, ms % 1000);
}

int mission_write_gpx(FILE *f, const skerry_sample *s, int n, double lat0_deg,
                      double lon0_deg, double departure_unix_s, const char *name)
{
    int i;
    char tbuf[96];
    if (!s || n < 1) return -1;
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<gpx version=\"1.1\" creator=\"skerry plan_cli\" "
               "xmlns=\"http://www.topografix.com/GPX/1/1\">\n<trk><name>");
    for (; name && *name; name++) {
        if (*name == '<') fputs("&lt;", f);
        else if (*name == '&') fputs("&amp;", f);
        else if (*name == '>') fputs("&gt;", f);
        else fputc(*name, f);
    }
    fprintf(f, "</name><trkseg>\n");
    for (i = 0; i < n; i++) {
        double lat, lon;
        if (ll_of(lat0_deg, lon0_deg, s[i].north_m, s[i].east_m, &lat, &lon)) return -1;
        utc_text(tbuf, sizeof tbuf, departure_unix_s + s[i].t_s);
        fprintf(f, "<trkpt lat=\"%.9f\" lon=\"%.9f\"><time>%s</time></trkpt>\n", lat, lon,
                tbuf);
    }
    fprintf(f, "</trkseg></trk>\n</gpx>\n");
    return ferror(f) ? -1 : 0;
}

/* days from 1970-01-01 to y-m-d (proleptic Gregorian; H. Hinnant's civil algorithm) */
static long days_from_civil(long y, unsigned m, unsigned d)
{
    long era;
    unsigned yoe, doy, doe;
    y -= m <= 2;
    era = (y >= 0 ? y : y - 399) / 400;
    yoe = (unsigned)(y - era * 400);
    doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
    doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + (long)doe - 719468;
}

int mission_parse_utc(const char *iso, double *unix_s)
{
    int Y, M, D, h, m, n = 0;
    double sec;
    char z = 0;
    if (!iso || sscanf(iso, "%4d-%2d-%2dT%2d:%2d:%lf%c%n", &Y, &M, &D, &h, &m, &sec, &z,
                       &n) != 7 || z != 'Z' || iso[n] != '\0')
        return -1;
    if (M < 1 || M > 12 || D < 1 || D > 31 || h > 23 || m > 59 || !(sec >= 0.0) ||
        !(sec < 61.0) || Y < 1970)
        return -1;
    *unix_s = (double)days_from_civil(Y, (unsigned)M, (unsigned)D) * 86400.0 + h * 3600.0 +
              m * 60.0 + sec;
    return 0;
}
