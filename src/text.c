/* SPDX-License-Identifier: BSD-3-Clause */
/* Text for messages (text.h). */
#include "text.h"
#include <math.h>

void sk_sb_init(sk_strbuf *sb, char *buf, size_t cap)
{
    sb->buf = buf;
    sb->cap = cap;
    sb->len = 0;
    if (buf && cap) buf[0] = '\0';
}

static void sb_put(sk_strbuf *sb, char ch)
{
    if (!sb->buf || sb->cap == 0) return;
    if (sb->len + 1 < sb->cap) {
        sb->buf[sb->len++] = ch;
        sb->buf[sb->len] = '\0';
    }
}

void sk_sb_strn(sk_strbuf *sb, const char *s, size_t n)
{
    size_t i;
    if (!s) s = "(null)";
    for (i = 0; i < n && s[i]; i++) sb_put(sb, s[i]);
}

void sk_sb_str(sk_strbuf *sb, const char *s) { sk_sb_strn(sb, s, (size_t)-1); }

static void sb_ull(sk_strbuf *sb, unsigned long long u, int mindigits)
{
    char tmp[24];
    int n = 0;
    do { tmp[n++] = (char)('0' + (int)(u % 10ULL)); u /= 10ULL; } while ((u || n < mindigits) && n < 22);
    while (n > 0) sb_put(sb, tmp[--n]);
}

void sk_sb_int(sk_strbuf *sb, long v)
{
    if (v < 0) {
        sb_put(sb, '-');
        sb_ull(sb, 0ULL - (unsigned long long)v, 1);
    } else {
        sb_ull(sb, (unsigned long long)v, 1);
    }
}

void sk_sb_fixed(sk_strbuf *sb, double v, int decimals)
{
    static const double p10[10] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
    double av, scaled, ip;
    int exp10 = -1;
    if (decimals < 0) decimals = 0;
    if (decimals > 9) decimals = 9;
    if (v != v) { sk_sb_str(sb, "nan"); return; }
    if (v < 0) { sb_put(sb, '-'); av = -v; } else av = v;
    if (av > 1.7e308) { sk_sb_str(sb, "inf"); return; }
    if (av >= 1e15) {                 /* large: mantissa with 3 decimals, then e+N */
        exp10 = 0;
        while (av >= 10.0 && exp10 < 400) { av /= 10.0; exp10++; }
        decimals = 3;
    }
    scaled = floor(av * p10[decimals] + 0.5);
    ip = floor(scaled / p10[decimals]);
    sb_ull(sb, (unsigned long long)ip, 1);
    if (decimals > 0) {
        sb_put(sb, '.');
        sb_ull(sb, (unsigned long long)(scaled - ip * p10[decimals]), decimals);
    }
    if (exp10 >= 0) {
        sk_sb_str(sb, "e+");
        sk_sb_int(sb, exp10);
    }
}

void sk_text_add(char *b, size_t cap, const char *t)
{
    size_t n = 0;
    if (!b || cap == 0) return;
    while (n < cap && b[n]) n++;
    if (n >= cap) { b[cap - 1] = '\0'; return; }
    while (*t && n + 1 < cap) b[n++] = *t++;
    b[n] = '\0';
}

void sk_text_num(char *b, size_t cap, double x)
{
    char t[24];
    int n = 0, i, fr;
    double ip;
    if (!((x - x) == 0.0)) { sk_text_add(b, cap, "inf"); return; }
    if (x < 0.0) { sk_text_add(b, cap, "-"); x = -x; }
    if (x >= 1e12) { sk_text_add(b, cap, ">1e12"); return; }
    x = floor(x * 10.0 + 0.5);
    ip = floor(x / 10.0);
    fr = (int)(x - 10.0 * ip);
    do {
        double q = floor(ip / 10.0);
        t[n++] = (char)('0' + (int)(ip - 10.0 * q));
        ip = q;
    } while (ip > 0.0 && n < 14);
    for (i = 0; i < n / 2; i++) { char c = t[i]; t[i] = t[n - 1 - i]; t[n - 1 - i] = c; }
    t[n++] = '.';
    t[n++] = (char)('0' + fr);
    t[n] = '\0';
    sk_text_add(b, cap, t);
}
