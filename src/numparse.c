/* SPDX-License-Identifier: BSD-3-Clause */
#include "numparse.h"
#include <math.h>

static const double pow10_exact[23] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
};

/* 10^e for |e| up to ~400 by binary powering of exact powers (a few ulp). */
static double pow10_any(int e)
{
    static const double p2[9] = { 1e1, 1e2, 1e4, 1e8, 1e16, 1e32, 1e64, 1e128, 1e256 };
    double r = 1.0;
    int neg = e < 0, k;
    if (neg) e = -e;
    for (k = 0; k < 9 && e; k++, e >>= 1)
        if (e & 1) r *= p2[k];
    if (e) r = HUGE_VAL;       /* beyond 2^9 - 1: overflow (or underflow below) */
    return neg ? 1.0 / r : r;
}

int sk_parse_double(const char *s, size_t n, double *out)
{
    size_t i = 0;
    int neg = 0, digits = 0, sig = 0, dexp = 0, eneg = 0;
    unsigned long long m = 0;
    long e = 0;
    double v;

    if (n == 0) return -1;
    if (s[i] == '+' || s[i] == '-') { neg = s[i] == '-'; i++; }
    for (; i < n && s[i] >= '0' && s[i] <= '9'; i++) {
        digits++;
        if (m == 0 && s[i] == '0') continue;        /* leading zeros */
        if (sig < 19) { m = m * 10u + (unsigned)(s[i] - '0'); sig++; }
        else dexp++;                                 /* dropped integer digit */
    }
    if (i < n && s[i] == '.') {
        for (i++; i < n && s[i] >= '0' && s[i] <= '9'; i++) {
            digits++;
            if (m == 0 && s[i] == '0') { dexp--; continue; }
            if (sig < 19) { m = m * 10u + (unsigned)(s[i] - '0'); sig++; dexp--; }
        }
    }
    if (digits == 0) return -1;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        int ed = 0;
        i++;
        if (i < n && (s[i] == '+' || s[i] == '-')) { eneg = s[i] == '-'; i++; }
        for (; i < n && s[i] >= '0' && s[i] <= '9'; i++) {
            ed++;
            if (e < 100000) e = e * 10 + (s[i] - '0');
        }
        if (ed == 0) return -1;
    }
    if (i != n) return -1;
    e = (eneg ? -e : e) + dexp;
    if (m == 0) { *out = neg ? -0.0 : 0.0; return 0; }
    if (m <= (1ull << 53) && e >= -22 && e <= 22) {
        v = (double)m;
        v = e < 0 ? v / pow10_exact[-e] : v * pow10_exact[e];
    } else if (e < -400) {
        v = 0.0;
    } else if (e > 400) {
        return -2;
    } else {
        v = (double)m;
        /* split so that neither factor under- or overflows needlessly */
        if (e < -300) { v *= pow10_any(-300); e += 300; }
        v *= pow10_any((int)e);
    }
    if (!isfinite(v)) return -2;
    *out = neg ? -v : v;
    return 0;
}
