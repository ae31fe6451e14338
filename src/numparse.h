/* SPDX-License-Identifier: BSD-3-Clause */
/* Decimal number parsing for the core's text formats, without libc's strtod (which
   allocates on newlib and depends on the locale). */
#ifndef SK_NUMPARSE_H
#define SK_NUMPARSE_H
#include <stddef.h>
#include "text.h"   /* sk_text_add, sk_text_num (once declared here) */

/* Parses exactly the n bytes at s as [+|-]digits[.digits][(e|E)[+|-]digits] (at least
   one digit in the mantissa; no spaces, hex, nan or inf). Returns 0 and *out on
   success, -1 if the text is not such a number, -2 if the value overflows a double.
   Correctly rounded when the significant digits fit 2^53 and the decimal exponent is
   within +-22 (Clinger's fast path: every coordinate in our map files); otherwise
   within a few ulp. The same text gives the same bits on every IEEE-754 target. */
int sk_parse_double(const char *s, size_t n, double *out);

#endif
