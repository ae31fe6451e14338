/* SPDX-License-Identifier: BSD-3-Clause */
/* Arena: alignment, exhaustion, mark/reset, high-water, fault injection. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>
#include "arena.h"

static unsigned char buf[4096 + 15];

static void allocations_are_aligned_and_disjoint(void **state)
{
    sk_arena a;
    unsigned char *p, *q;
    (void)state;
    sk_arena_init(&a, buf + 3, 4096);          /* deliberately misaligned buffer */
    p = sk_arena_alloc(&a, 5);
    q = sk_arena_alloc(&a, 40);
    assert_non_null(p);
    assert_non_null(q);
    assert_int_equal((uintptr_t)p % SK_ALIGN, 0);
    assert_int_equal((uintptr_t)q % SK_ALIGN, 0);
    assert_true(q >= p + 5);
    memset(p, 1, 5);
    memset(q, 2, 40);
    assert_int_equal(p[4], 1);
}

static void exhaustion_returns_null_and_sets_failed(void **state)
{
    sk_arena a;
    (void)state;
    sk_arena_init(&a, buf, 1024);
    assert_non_null(sk_arena_alloc(&a, 1000));
    assert_int_equal(a.failed, 0);
    assert_null(sk_arena_alloc(&a, 100));
    assert_int_equal(a.failed, 1);
    /* a huge request must not wrap around */
    assert_null(sk_arena_alloc(&a, (size_t)-8));
    assert_null(SK_NEW(&a, double, (size_t)-1 / 4));
}

static void mark_reset_reuses_memory_and_high_water_stays(void **state)
{
    sk_arena a;
    size_t m;
    void *p1, *p2;
    (void)state;
    sk_arena_init(&a, buf, 4096);
    (void)sk_arena_alloc(&a, 100);
    m = sk_arena_mark(&a);
    p1 = sk_arena_alloc(&a, 2000);
    sk_arena_reset(&a, m);
    p2 = sk_arena_alloc(&a, 16);
    assert_ptr_equal(p1, p2);
    assert_true(a.high >= 2100);
    assert_true(a.used < 200);
    assert_int_equal(sk_arena_free_bytes(&a), a.cap - a.used);
}

static void fail_at_fails_exactly_that_allocation(void **state)
{
    sk_arena a;
    (void)state;
    sk_arena_init(&a, buf, 4096);
    a.fail_at = 3;
    assert_non_null(sk_arena_alloc(&a, 8));
    assert_non_null(sk_arena_alloc(&a, 8));
    assert_null(sk_arena_alloc(&a, 8));
    assert_non_null(sk_arena_alloc(&a, 8));
}

static void calloc_zeroes(void **state)
{
    sk_arena a;
    int *v, i;
    (void)state;
    memset(buf, 0xAB, sizeof buf);
    sk_arena_init(&a, buf, 4096);
    v = SK_NEWZ(&a, int, 100);
    assert_non_null(v);
    for (i = 0; i < 100; i++) assert_int_equal(v[i], 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(allocations_are_aligned_and_disjoint),
        cmocka_unit_test(exhaustion_returns_null_and_sets_failed),
        cmocka_unit_test(mark_reset_reuses_memory_and_high_water_stays),
        cmocka_unit_test(fail_at_fails_exactly_that_allocation),
        cmocka_unit_test(calloc_zeroes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
