/* SPDX-License-Identifier: BSD-3-Clause */
#include "arena.h"
#include <stdint.h>
#include <string.h>

void sk_arena_init(sk_arena *a, void *buf, size_t size)
{
    uintptr_t p = (uintptr_t)buf, q = (p + (SK_ALIGN - 1)) & ~(uintptr_t)(SK_ALIGN - 1);
    size_t skip = (size_t)(q - p);
    a->base = (unsigned char *)buf + (skip <= size ? skip : size);
    a->cap = skip <= size ? size - skip : 0;
    a->used = a->high = 0;
    a->allocs = 0;
    a->fail_at = 0;
    a->failed = 0;
    a->budget = NULL;
}

size_t sk_arena_bytes(size_t size, size_t count)
{
    if (size != 0 && count > (size_t)-1 / size) return (size_t)-1;
    return size * count;
}

void *sk_arena_alloc(sk_arena *a, size_t n)
{
    size_t need;
    void *p;
    a->allocs++;
    if (a->fail_at > 0 && a->allocs == a->fail_at) { a->failed = 1; return NULL; }
    if (n > (size_t)-1 - SK_ALIGN) { a->failed = 1; return NULL; }
    need = (n + (SK_ALIGN - 1)) & ~(size_t)(SK_ALIGN - 1);
    if (need == 0) need = SK_ALIGN;
    if (need > a->cap - a->used) { a->failed = 1; return NULL; }
    p = a->base + a->used;
    a->used += need;
    if (a->used > a->high) a->high = a->used;
    return p;
}

void *sk_arena_calloc(sk_arena *a, size_t count, size_t size)
{
    size_t n = sk_arena_bytes(size, count);
    void *p = sk_arena_alloc(a, n);
    if (p) memset(p, 0, n);
    return p;
}

size_t sk_arena_mark(const sk_arena *a) { return a->used; }

void sk_arena_reset(sk_arena *a, size_t mark)
{
    if (mark <= a->used) a->used = mark;
}

size_t sk_arena_free_bytes(const sk_arena *a) { return a->cap - a->used; }
