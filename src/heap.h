/* SPDX-License-Identifier: BSD-3-Clause */
/* Binary heaps, the one home of them: an indexed min-heap (a priority queue of the
   integers 0..cap-1 with decrease/increase-key and removal: A*, Theta*, the flip
   search of the refinement) and an in-place heapsort (the Delaunay's duplicate scan,
   the refinement's convex hull).

   Orders are given by a strict "less" callback. With a strict total order the
   results do not depend on the heap's layout: the queue pops exactly what a linear
   scan for the least element would take, the sort gives the one sorted order. Every
   sift is bounded by the heap's depth (below log2(n) + 1 < 64 steps). Static inline:
   the callers' comparisons inline into their loops. No memory of its own: the caller
   gives the arrays. */
#ifndef SK_HEAP_H
#define SK_HEAP_H
#include <stddef.h>
#include <string.h>

#define SK_HEAP_MAX_DEPTH 64

/* 1 if item a comes before item b (a strict total order) */
typedef int (*sk_heap_less)(const void *ctx, int a, int b);

typedef struct sk_iheap {
    int *heap;           /* items in heap order, capacity cap */
    int *pos;            /* pos[v]: place of item v in heap, -1 if not in it (cap) */
    int n;               /* items in the heap */
    sk_heap_less less;
    const void *ctx;
} sk_iheap;

/* An empty heap over heap[cap] and pos[cap] (pos is set to -1). */
static inline void sk_iheap_init(sk_iheap *h, int *heap, int *pos, int cap, sk_heap_less less,
                                 const void *ctx)
{
    int i;
    h->heap = heap; h->pos = pos; h->n = 0; h->less = less; h->ctx = ctx;
    for (i = 0; i < cap; i++) pos[i] = -1;
}

/* Moves the item at place i up or down to its place after its key changed, moving
   the items it passes by one place each. */
static inline void sk_iheap_fix(sk_iheap *h, int i)
{
    int *heap = h->heap, *pos = h->pos, n = h->n, v = heap[i], it;
    for (it = 0; it < SK_HEAP_MAX_DEPTH && i > 0; it++) {
        int p = (i - 1) / 2;
        if (!h->less(h->ctx, v, heap[p])) break;
        heap[i] = heap[p]; pos[heap[i]] = i;
        i = p;
    }
    for (it = 0; it < SK_HEAP_MAX_DEPTH && 2 * i + 1 < n; it++) {
        int c = 2 * i + 1;
        if (c + 1 < n && h->less(h->ctx, heap[c + 1], heap[c])) c++;
        if (!h->less(h->ctx, heap[c], v)) break;
        heap[i] = heap[c]; pos[heap[i]] = i;
        i = c;
    }
    heap[i] = v; pos[v] = i;
}

/* Inserts v (not in the heap), or moves it after its key changed (in the heap). */
static inline void sk_iheap_update(sk_iheap *h, int v)
{
    int i = h->pos[v];
    if (i < 0) { i = h->n++; h->heap[i] = v; h->pos[v] = i; }
    sk_iheap_fix(h, i);
}

/* Removes v if it is in the heap. */
static inline void sk_iheap_remove(sk_iheap *h, int v)
{
    int i = h->pos[v];
    if (i < 0) return;
    h->pos[v] = -1;
    h->n--;
    if (i < h->n) {
        h->heap[i] = h->heap[h->n];
        h->pos[h->heap[i]] = i;
        sk_iheap_fix(h, i);
    }
}

/* Removes and returns the least item (the heap must not be empty). */
static inline int sk_iheap_pop(sk_iheap *h)
{
    int top = h->heap[0];
    sk_iheap_remove(h, top);
    return top;
}

/* ---- heapsort -------------------------------------------------------------------
   Sorts n elements of size bytes (at most 64) at base ascending by less(ctx, a, b)
   on their addresses, in place (no stability: with a strict total order there is
   one sorted order). */
typedef int (*sk_sort_less)(const void *ctx, const void *a, const void *b);

static inline void sk_heap_swap(unsigned char *a, unsigned char *b, size_t size)
{
    unsigned char t[64];
    memcpy(t, a, size); memcpy(a, b, size); memcpy(b, t, size);
}

static inline void sk_heap_sift(unsigned char *base, size_t size, int root, int n,
                                sk_sort_less less, const void *ctx)
{
    int it;
    for (it = 0; it < SK_HEAP_MAX_DEPTH && 2 * root + 1 < n; it++) {
        int c = 2 * root + 1;
        if (c + 1 < n && less(ctx, base + (size_t)c * size, base + (size_t)(c + 1) * size)) c++;
        if (!less(ctx, base + (size_t)root * size, base + (size_t)c * size)) return;
        sk_heap_swap(base + (size_t)root * size, base + (size_t)c * size, size);
        root = c;
    }
}

static inline void sk_heapsort(void *base, int n, size_t size, sk_sort_less less,
                               const void *ctx)
{
    unsigned char *b = (unsigned char *)base;
    int i;
    if (size > 64) return;
    for (i = n / 2 - 1; i >= 0; i--) sk_heap_sift(b, size, i, n, less, ctx);
    for (i = n - 1; i > 0; i--) {
        sk_heap_swap(b, b + (size_t)i * size, size);
        sk_heap_sift(b, size, 0, i, less, ctx);
    }
}

#endif
