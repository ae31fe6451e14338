/* SPDX-License-Identifier: BSD-3-Clause */
/* sk_parse_double against the host's correctly rounded strtod (glibc) as the oracle. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "numparse.h"

static int parse(const char *s, double *v) { return sk_parse_double(s, strlen(s), v); }

static void typical_coordinates_match_strtod_bit_for_bit(void **state)
{
    unsigned long long x = 88172645463325252ull;
    char buf[64];
    int i;
    (void)state;
    for (i = 0; i < 20000; i++) {
        double v, ref;
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        /* up to 15 significant digits, like %.*f / %.15g output of map writers */
        snprintf(buf, sizeof buf, "%.*f", (int)(x % 8),
                 ((double)(long long)(x >> 20) / 1e6) - 4e6);
        assert_int_equal(parse(buf, &v), 0);
        ref = strtod(buf, NULL);
        assert_memory_equal(&v, &ref, sizeof v);
        snprintf(buf, sizeof buf, "%.15g", ((double)(x >> 11)) * 1e-10);
        assert_int_equal(parse(buf, &v), 0);
        ref = strtod(buf, NULL);
        assert_memory_equal(&v, &ref, sizeof v);
    }
}

static void long_and_extreme_numbers_are_close(void **state)
{
    static const char *const cases[] = {
        "3.14159265358979323846264338327950288", "1e300", "-2.5e-300", "123456789012345678901234567890",
        "0.000000000000000000000000000001234", "1.7976931348623157e308", "4.9e-324",
        "6371008.8", "-4615", "+0.5", "5.", ".25", "0e10", "-0.0"
    };
    size_t k;
    (void)state;
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        double v = 0, ref = strtod(cases[k], NULL);
        assert_int_equal(parse(cases[k], &v), 0);
        if (ref == 0) assert_true(v == 0);
        else assert_true(fabs(v - ref) <= 4 * fabs(ref) * 2.3e-16 || fabs(v - ref) < 1e-320);
    }
}

static void malformed_text_is_rejected(void **state)
{
    static const char *const bad[] = { "", "+", "-", ".", "e5", "1e", "1e+", "1.2.3", "1,5",
                                       " 1", "1 ", "nan", "inf", "0x10", "--1", "1e5x" };
    size_t k;
    double v;
    (void)state;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) assert_int_equal(parse(bad[k], &v), -1);
    assert_int_equal(parse("1e999", &v), -2);
    assert_int_equal(parse("-1e400", &v), -2);
    /* reads only n bytes: no terminator needed */
    assert_int_equal(sk_parse_double("12345", 3, &v), 0);
    assert_true(v == 123.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(typical_coordinates_match_strtod_bit_for_bit),
        cmocka_unit_test(long_and_extreme_numbers_are_close),
        cmocka_unit_test(malformed_text_is_rejected),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
