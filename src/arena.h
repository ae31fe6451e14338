/* SPDX-License-Identifier: BSD-3-Clause */
/* The pool: a bump arena with mark/reset and high-water reporting. */
#ifndef SK_ARENA_H
#define SK_ARENA_H
#include <stddef.h>

#define SK_ALIGN 16

typedef struct sk_arena {
    unsigned char *base;
    size_t cap;        /* bytes usable from base */
    size_t used;       /* bytes handed out */
    size_t high;       /* high-water mark of used */
    long allocs;       /* allocations made so far (for fault injection) */
    long fail_at;      /* >0: allocation number fail_at fails (tests); 0: never */
    int failed;        /* set once an allocation failed */
    /* The budget of the call that owns the arena (NULL: none, set by sk_arena_init):
       the long loops of the modules that take an arena poll it (budget.h) and stop
       with SKERRY_E_BUDGET; the planner sets it for a plan call and clears it after. */
    struct sk_budget *budget;
} sk_arena;

void sk_arena_init(sk_arena *a, void *buf, size_t size);
/* n bytes aligned to SK_ALIGN, or NULL (and a->failed = 1) when the pool is out.
   n == 0 returns a valid, unique-enough non-NULL pointer. Memory is not zeroed. */
void *sk_arena_alloc(sk_arena *a, size_t n);
/* Same, zero-filled. */
void *sk_arena_calloc(sk_arena *a, size_t count, size_t size);
size_t sk_arena_mark(const sk_arena *a);
void sk_arena_reset(sk_arena *a, size_t mark);
size_t sk_arena_free_bytes(const sk_arena *a);
/* What one allocation of n bytes takes from the pool (alignment included): the unit
   of every memory bound (skerry_memsize and the modules' *_bytes functions). */
static inline size_t sk_arena_block(size_t n)
{
    return n == 0 ? SK_ALIGN : (n + (SK_ALIGN - 1)) & ~(size_t)(SK_ALIGN - 1);
}

/* typed helpers: count elements of type T; NULL on overflow or exhaustion */
#define SK_NEW(a, T, count) ((T *)sk_arena_alloc((a), sk_arena_bytes(sizeof(T), (size_t)(count))))
#define SK_NEWZ(a, T, count) ((T *)sk_arena_calloc((a), (size_t)(count), sizeof(T)))
/* size*count, or (size_t)-1 on overflow (which then fails to allocate) */
size_t sk_arena_bytes(size_t size, size_t count);

#endif
