/* SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "tplanner.h"

const char sk_test_island_map[] =
    "skerry-map 1\n"
    "boundary 4\n0 0\n2000 0\n2000 2000\n0 2000\n"
    "land 4\n800 800\n1200 800\n1200 1200\n800 1200\n";

void tp_open_map(tplanner *t, const skerry_limits *lim, const char *map)
{
    size_t n = skerry_memsize(lim);
    skerry_error err;
    assert_true(n > 0);
    t->buf = malloc(n);
    assert_non_null(t->buf);
    skerry_port_posix(&t->port, SKERRY_LOG_ERROR);
    assert_int_equal(skerry_create(lim, t->buf, n, &t->port, &t->p), SKERRY_OK);
    if (map) {
        skerry_status st = skerry_load_map_text(t->p, map, strlen(map), "synthetic", &err);
        if (st != SKERRY_OK) print_error("map: %s\n", err.msg);
        assert_int_equal(st, SKERRY_OK);
    }
}

void tp_close(tplanner *t) { free(t->buf); t->buf = NULL; t->p = NULL; }

static void tele_rhs(const double x[6], const double XN[2], double f[6])
{
    const double m11 = 3980, m22 = 3980, m33 = 19703;
    double u = x[3], v = x[4], r = x[5];
    double d11 = 50 + 135 * sqrt(u * u + 1e-4), d22 = 200 + 2000 * sqrt(v * v + 1e-4);
    double d33 = 1281 + 3224 * r * r;
    f[0] = u * cos(x[2]) - v * sin(x[2]);
    f[1] = u * sin(x[2]) + v * cos(x[2]);
    f[2] = r;
    f[3] = (XN[0] + m22 * v * r - d11 * u) / m11;
    f[4] = (-m11 * u * r - d22 * v) / m22;
    f[5] = (XN[1] - (m22 - m11) * u * v - d33 * r) / m33;
}

void sk_test_tele_rk4(double x[6], const double XN[2], double h)
{
    double k1[6], k2[6], k3[6], k4[6], y[6];
    int i;
    tele_rhs(x, XN, k1);
    for (i = 0; i < 6; i++) y[i] = x[i] + 0.5 * h * k1[i];
    tele_rhs(y, XN, k2);
    for (i = 0; i < 6; i++) y[i] = x[i] + 0.5 * h * k2[i];
    tele_rhs(y, XN, k3);
    for (i = 0; i < 6; i++) y[i] = x[i] + h * k3[i];
    tele_rhs(y, XN, k4);
    for (i = 0; i < 6; i++) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}
