/* SPDX-License-Identifier: BSD-3-Clause */
/* Decimal number parsing for the core's text formats, without libc's strtod (which
   allocates on newlib and depends on the locale). */
#ifndef SK_NUMPARSE_H
#define SK_NUMPARSE_H
#include <stddef.h>

/* Parses exactly the n bytes at s as [+|-]digits[.digits][(e|E)[+|-]digits] (at least
   one digit in the mantissa; no spaces, hex, nan or inf). Returns 0 and *out on
   success, -1 if the text is not such a number, -2 if the value overflows a double.
   Correctly rounded when the significant digits fit 2^53 and the decimal exponent is
   within +-22 (Clinger's fast path: every coordinate in our map files); otherwise
   within a few ulp. The same text gives the same bits on every IEEE-754 target. */
int sk_parse_double(const char *s, size_t n, double *out);

/* Messages in words and numbers without printf (which may allocate on a bare-metal
   libc): appends text to the NUL-terminated b of capacity cap (cut to fit), or x
   with one decimal ("inf", ">1e12" beyond that). */
void sk_text_add(char *b, size_t cap, const char *text);
void sk_text_num(char *b, size_t cap, double x);

#endif
