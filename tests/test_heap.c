/* SPDX-License-Identifier: BSD-3-Clause */
/* src/heap.h against the obvious oracles: the indexed heap pops what a linear scan
   for the least key (lowest index among equal keys) takes, through random inserts,
   key changes and removals; the heapsort gives what an insertion sort gives. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>
#include "heap.h"

#define NV 200

static uint64_t rng(uint64_t *s)
{
    *s ^= *s << 13; *s ^= *s >> 7; *s ^= *s << 17;
    return *s;
}

static int key_less(const void *ctx, int a, int b)
{
    const double *key = (const double *)ctx;
    return key[a] < key[b] || (key[a] == key[b] && a < b);
}

static void indexed_heap_pops_what_a_linear_scan_takes(void **state)
{
    double key[NV];
    int heap[NV], pos[NV], in[NV], round, i;
    uint64_t s = 88172645463325252ull;
    sk_iheap h;
    (void)state;
    for (round = 0; round < 20; round++) {
        int ops;
        sk_iheap_init(&h, heap, pos, NV, key_less, key);
        memset(in, 0, sizeof in);
        for (ops = 0; ops < 3000; ops++) {
            int v = (int)(rng(&s) % NV), what = (int)(rng(&s) % 4);
            if (what <= 1) {              /* insert or change the key (ties are common) */
                key[v] = (double)(rng(&s) % 50);
                sk_iheap_update(&h, v);
                in[v] = 1;
            } else if (what == 2) {
                sk_iheap_remove(&h, v);
                in[v] = 0;
            } else {
                int best = -1;
                for (i = 0; i < NV; i++)
                    if (in[i] && (best < 0 || key_less(key, i, best))) best = i;
                if (best < 0) { assert_int_equal(h.n, 0); continue; }
                assert_int_equal(sk_iheap_pop(&h), best);
                in[best] = 0;
            }
            {
                int count = 0;
                for (i = 0; i < NV; i++) {
                    count += in[i];
                    assert_int_equal(pos[i] >= 0, in[i]);
                    if (in[i]) assert_int_equal(heap[pos[i]], i);
                }
                assert_int_equal(count, h.n);
            }
        }
    }
}

typedef struct pt2 { double x, y; } pt2;
static int pt_less(const void *ctx, const void *pa, const void *pb)
{
    const pt2 *a = (const pt2 *)pa, *b = (const pt2 *)pb;
    (void)ctx;
    return a->x < b->x || (a->x == b->x && a->y < b->y);
}

static void heapsort_sorts_like_insertion_sort(void **state)
{
    pt2 a[301], b[301];
    uint64_t s = 1234567ull;
    int n, i, j;
    (void)state;
    for (n = 0; n <= 300; n += 7) {
        for (i = 0; i < n; i++) {
            a[i].x = (double)(rng(&s) % 20);
            a[i].y = (double)(rng(&s) % 20);
            b[i] = a[i];
        }
        sk_heapsort(a, n, sizeof *a, pt_less, NULL);
        for (i = 1; i < n; i++) {           /* insertion sort, the oracle */
            pt2 t = b[i];
            for (j = i - 1; j >= 0 && pt_less(NULL, &t, &b[j]); j--) b[j + 1] = b[j];
            b[j + 1] = t;
        }
        for (i = 0; i < n; i++) {
            assert_true(a[i].x == b[i].x);
            assert_true(a[i].y == b[i].y);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(indexed_heap_pops_what_a_linear_scan_takes),
        cmocka_unit_test(heapsort_sorts_like_insertion_sort),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
