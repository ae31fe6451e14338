/* SPDX-License-Identifier: BSD-3-Clause */
/* Text for messages, the one home of it: a string builder over a caller's buffer and
   appends to a NUL-terminated buffer, with integers and fixed-point numbers, without
   printf (which may allocate on a bare-metal libc). Text beyond the capacity is cut;
   the buffer always ends in a NUL. */
#ifndef SK_TEXT_H
#define SK_TEXT_H
#include <stddef.h>

/* a tiny string builder for messages (no printf in the core) */
typedef struct sk_strbuf { char *buf; size_t cap, len; } sk_strbuf;
/* buf[0..cap-1] receives a NUL-terminated string; text beyond cap-1 is cut. */
void sk_sb_init(sk_strbuf *sb, char *buf, size_t cap);
void sk_sb_str(sk_strbuf *sb, const char *s);
/* at most n bytes of s (stops early at a NUL) */
void sk_sb_strn(sk_strbuf *sb, const char *s, size_t n);
void sk_sb_int(sk_strbuf *sb, long v);
/* fixed point with `decimals` digits (0..9) after the point; |v| >= 1e15 is written
   as d.ddde+NN; NaN and infinities as "nan", "inf", "-inf". */
void sk_sb_fixed(sk_strbuf *sb, double v, int decimals);

/* Messages in words and numbers without printf (which may allocate on a bare-metal
   libc): appends text to the NUL-terminated b of capacity cap (cut to fit), or x
   with one decimal ("inf", ">1e12" beyond that). */
void sk_text_add(char *b, size_t cap, const char *text);
void sk_text_num(char *b, size_t cap, double x);

#endif
