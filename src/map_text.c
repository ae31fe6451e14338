/* SPDX-License-Identifier: BSD-3-Clause */
/* Parser of the skerry map text format (docs/map-format.md). Reads exactly len bytes
   of text (no NUL terminator needed, NULs are errors), allocates only in the arena,
   and reports the 1-based line of every error. Two passes: the first checks and
   counts, the second fills the arrays. */
#include "map.h"
#include "numparse.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MT_MAX_TOKEN 64
#define MT_MAX_COUNT 100000000L

typedef struct mt_tok { const char *s; size_t n; } mt_tok;

typedef struct mt_state {
    const char *text;
    size_t len, pos;
    const char *source;
    skerry_error *err;
    int line;
} mt_state;

static int is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

static int tok_eq(mt_tok t, const char *w)
{
    size_t n = strlen(w);
    return t.n == n && memcmp(t.s, w, n) == 0;
}

static skerry_status mt_fail(mt_state *st, const char *what, mt_tok t, const char *after)
{
    char buf[200];
    sk_strbuf sb;
    sk_sb_init(&sb, buf, sizeof buf);
    sk_sb_str(&sb, what);
    if (t.s) {
        size_t i;
        sk_sb_str(&sb, " '");
        for (i = 0; i < t.n && i < 32; i++) {
            char c = t.s[i];
            char one[2];
            one[0] = (c >= 32 && c < 127) ? c : '?';
            one[1] = '\0';
            sk_sb_str(&sb, one);
        }
        if (t.n > 32) sk_sb_str(&sb, "...");
        sk_sb_str(&sb, "'");
    }
    if (after) sk_sb_str(&sb, after);
    sk_error_set(st->err, SKERRY_E_PARSE, st->source, st->line, -1, -1, -1, buf);
    return SKERRY_E_PARSE;
}

static mt_tok no_tok(void) { mt_tok t; t.s = NULL; t.n = 0; return t; }

/* splits the current line into at most 4 tokens (comments removed); returns the
   token count (5 means "more than 4"), or -1 if the line holds a NUL byte. Advances
   st->pos past the line. */
static int mt_line(mt_state *st, mt_tok *tk)
{
    int nt = 0, comment = 0;
    while (st->pos < st->len && st->text[st->pos] != '\n') {
        char c = st->text[st->pos];
        if (c == '\0') {
            while (st->pos < st->len && st->text[st->pos] != '\n') st->pos++;
            return -1;
        }
        if (c == '#') comment = 1;
        if (comment || is_space(c)) { st->pos++; continue; }
        {
            size_t s = st->pos;
            while (st->pos < st->len && st->text[st->pos] != '\n' && st->text[st->pos] != '#' &&
                   st->text[st->pos] != '\0' && !is_space(st->text[st->pos]))
                st->pos++;
            if (nt < 4) { tk[nt].s = st->text + s; tk[nt].n = st->pos - s; }
            if (nt < 5) nt++;
        }
    }
    if (st->pos < st->len) st->pos++;      /* the newline */
    return nt;
}

/* "too few vertices: 'KW' at line L declares D<mid>GOT<end>" */
static void too_few_msg(char *buf, size_t cap, const char *kw, long line, long declared,
                        long got, const char *mid, const char *end)
{
    sk_strbuf sb;
    sk_sb_init(&sb, buf, cap);
    sk_sb_str(&sb, "too few vertices: '");
    sk_sb_str(&sb, kw);
    sk_sb_str(&sb, "' at line ");
    sk_sb_int(&sb, line);
    sk_sb_str(&sb, " declares ");
    sk_sb_int(&sb, declared);
    sk_sb_str(&sb, mid);
    sk_sb_int(&sb, got);
    sk_sb_str(&sb, end);
}

/* a decimal number; 0 on success, else an error */
static skerry_status mt_number(mt_state *st, mt_tok t, double *out, double maxabs,
                               const char *what)
{
    int rc;
    size_t i;
    int alpha = 0, bad = 0;
    double v;
    if (t.n > MT_MAX_TOKEN) return mt_fail(st, "number too long:", t, NULL);
    for (i = 0; i < t.n; i++) {
        char c = t.s[i];
        if ((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E')
            continue;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) alpha = 1;
        else bad = 1;
    }
    if (alpha && !bad) {
        /* nan, inf, infinity with an optional sign */
        size_t k = (t.s[0] == '+' || t.s[0] == '-') ? 1 : 0;
        mt_tok w;
        char low[12];
        w.s = t.s + k;
        w.n = t.n - k;
        if (w.n < sizeof low) {
            for (i = 0; i < w.n; i++) low[i] = (char)(w.s[i] | 0x20);
            low[w.n] = '\0';
            if (!strcmp(low, "nan") || !strcmp(low, "inf") || !strcmp(low, "infinity"))
                return mt_fail(st, "non-finite number", t, NULL);
        }
    }
    if (alpha || bad || t.n == 0) return mt_fail(st, "bad number", t, NULL);
    rc = sk_parse_double(t.s, t.n, &v);
    if (rc == -2) return mt_fail(st, "non-finite number (overflow)", t, NULL);
    if (rc != 0) return mt_fail(st, "bad number", t, NULL);
    if (fabs(v) > maxabs) return mt_fail(st, what, t, NULL);
    *out = v;
    return SKERRY_OK;
}

static skerry_status mt_count(mt_state *st, mt_tok kw, int nt, mt_tok *tk, long *out)
{
    size_t i;
    long v = 0;
    if (nt < 2) return mt_fail(st, "missing vertex count after", kw, NULL);
    if (nt > 2) return mt_fail(st, "unexpected text", tk[2], " after the vertex count");
    if (tk[1].n == 0 || tk[1].n > 9) return mt_fail(st, "bad vertex count", tk[1], " (a whole number up to 100000000 is expected)");
    for (i = 0; i < tk[1].n; i++) {
        char c = tk[1].s[i];
        if (c < '0' || c > '9')
            return mt_fail(st, "bad vertex count", tk[1], " (a whole number is expected)");
        v = v * 10 + (c - '0');
    }
    if (v > MT_MAX_COUNT) return mt_fail(st, "vertex count too large:", tk[1], NULL);
    *out = v;
    return SKERRY_OK;
}

static int is_keyword(mt_tok t)
{
    return tok_eq(t, "boundary") || tok_eq(t, "land") || tok_eq(t, "hole") ||
           tok_eq(t, "origin") || tok_eq(t, "skerry-map");
}

/* one pass; fills pts/rings when they are not NULL */
static skerry_status mt_pass(mt_state *st, skerry_map_desc *d, skerry_point *pts,
                             skerry_ring *rings, long *npts, long *nrings)
{
    mt_tok tk[4];
    int nt, have_header = 0, have_origin = 0, have_land = 0, nboundary = 0;
    int ring_line = 0;
    long expect = 0, declared = 0, nv = 0, nr = 0;
    const char *ring_kw = "";
    st->pos = 0;
    st->line = 0;
    d->has_origin = 0;
    d->lat0_deg = d->lon0_deg = 0.0;
    while (st->pos < st->len) {
        st->line = st->line < 0x7ffffffe ? st->line + 1 : st->line;
        nt = mt_line(st, tk);
        if (nt < 0) return mt_fail(st, "the text contains a NUL byte", no_tok(), NULL);
        if (nt == 0) continue;
        if (!have_header) {
            if (!tok_eq(tk[0], "skerry-map"))
                return mt_fail(st, "missing header: the first line must be 'skerry-map 1', found", tk[0], NULL);
            if (nt < 2 || !tok_eq(tk[1], "1"))
                return mt_fail(st, "unsupported format version", nt >= 2 ? tk[1] : no_tok(),
                               " (this parser reads 'skerry-map 1')");
            if (nt > 2) return mt_fail(st, "unexpected text", tk[2], " after the header");
            have_header = 1;
            continue;
        }
        if (expect > 0) {
            double x, y;
            skerry_status s;
            if (is_keyword(tk[0])) {
                char buf[120];
                too_few_msg(buf, sizeof buf, ring_kw, ring_line, declared, declared - expect,
                            " but only ", " follow before");
                return mt_fail(st, buf, tk[0], NULL);
            }
            if (nt < 2) return mt_fail(st, "a vertex line needs two numbers (north east), found only", tk[0], NULL);
            if (nt > 2) return mt_fail(st, "unexpected text", tk[2], " after the vertex (north east)");
            s = mt_number(st, tk[0], &x, SK_MAP_COORD_MAX, "absurd coordinate (more than 1e7 m from the origin):");
            if (s != SKERRY_OK) return s;
            s = mt_number(st, tk[1], &y, SK_MAP_COORD_MAX, "absurd coordinate (more than 1e7 m from the origin):");
            if (s != SKERRY_OK) return s;
            if (pts) { pts[nv].north_m = x; pts[nv].east_m = y; }
            nv++;
            expect--;
            continue;
        }
        if (tok_eq(tk[0], "origin")) {
            double lat, lon;
            skerry_status s;
            if (have_origin) return mt_fail(st, "a second", tk[0], " line (the origin is given once)");
            if (nt != 3) return mt_fail(st, "the origin line must be 'origin LAT LON' (degrees)", no_tok(), NULL);
            s = mt_number(st, tk[1], &lat, 90.0, "origin latitude out of range [-90, 90]:");
            if (s != SKERRY_OK) return s;
            s = mt_number(st, tk[2], &lon, 180.0, "origin longitude out of range [-180, 180]:");
            if (s != SKERRY_OK) return s;
            have_origin = 1;
            d->has_origin = 1;
            d->lat0_deg = lat;
            d->lon0_deg = lon;
            continue;
        }
        if (tok_eq(tk[0], "boundary") || tok_eq(tk[0], "land") || tok_eq(tk[0], "hole")) {
            long cnt = 0;
            skerry_status s;
            skerry_ring_kind kind = tok_eq(tk[0], "boundary") ? SKERRY_RING_BOUNDARY :
                                    tok_eq(tk[0], "land") ? SKERRY_RING_LAND : SKERRY_RING_HOLE;
            s = mt_count(st, tk[0], nt, tk, &cnt);
            if (s != SKERRY_OK) return s;
            if (kind == SKERRY_RING_BOUNDARY && ++nboundary > 1)
                return mt_fail(st, "a second boundary (a map has exactly one)", no_tok(), NULL);
            if (kind == SKERRY_RING_HOLE && !have_land)
                return mt_fail(st, "a hole before any land ring (a hole belongs to the land ring before it)", no_tok(), NULL);
            if (kind == SKERRY_RING_LAND) have_land = 1;
            if (kind == SKERRY_RING_BOUNDARY) have_land = 0;
            if (nv + cnt > 0x3fffffffL || nr >= 0x3fffffffL)
                return mt_fail(st, "the map is too large (more than 2^30 vertices or rings)", no_tok(), NULL);
            if (rings) {
                rings[nr].kind = kind;
                rings[nr].first = (int)nv;
                rings[nr].count = (int)cnt;
                rings[nr].source_line = st->line;
                rings[nr].source_feature = -1;
            }
            nr++;
            expect = declared = cnt;
            ring_line = st->line;
            ring_kw = kind == SKERRY_RING_BOUNDARY ? "boundary" : kind == SKERRY_RING_LAND ? "land" : "hole";
            continue;
        }
        if (tk[0].n > 0 && ((tk[0].s[0] >= '0' && tk[0].s[0] <= '9') || tk[0].s[0] == '-' ||
                            tk[0].s[0] == '+' || tk[0].s[0] == '.')) {
            char buf[120];
            sk_strbuf sb;
            sk_sb_init(&sb, buf, sizeof buf);
            if (nr == 0) sk_sb_str(&sb, "a vertex line before any ring");
            else {
                sk_sb_str(&sb, "too many vertices: '");
                sk_sb_str(&sb, ring_kw);
                sk_sb_str(&sb, "' at line ");
                sk_sb_int(&sb, ring_line);
                sk_sb_str(&sb, " declares ");
                sk_sb_int(&sb, declared);
            }
            return mt_fail(st, buf, no_tok(), NULL);
        }
        return mt_fail(st, "unknown keyword", tk[0], " (expected boundary, land, hole or origin)");
    }
    if (!have_header) {
        st->line = st->line > 0 ? st->line : 1;
        return mt_fail(st, "missing header: the text ends before a 'skerry-map 1' line", no_tok(), NULL);
    }
    if (expect > 0) {
        char buf[140];
        too_few_msg(buf, sizeof buf, ring_kw, ring_line, declared, declared - expect,
                    " but the text ends after ", "");
        return mt_fail(st, buf, no_tok(), NULL);
    }
    *npts = nv;
    *nrings = nr;
    return SKERRY_OK;
}

skerry_status sk_map_parse_text(sk_arena *a, const char *text, size_t len,
                                const char *source, skerry_map_desc *desc,
                                skerry_error *err)
{
    mt_state st;
    long nv = 0, nr = 0;
    skerry_status s;
    skerry_point *pts;
    skerry_ring *rings;
    if (!a || !desc || (!text && len > 0)) {
        sk_error_set(err, SKERRY_E_ARG, source, 0, -1, -1, -1,
                     "sk_map_parse_text: NULL arena, description or text");
        return SKERRY_E_ARG;
    }
    memset(desc, 0, sizeof *desc);
    st.text = text;
    st.len = len;
    st.pos = 0;
    st.source = source;
    st.err = err;
    st.line = 0;
    s = mt_pass(&st, desc, NULL, NULL, &nv, &nr);
    if (s != SKERRY_OK) return s;
    pts = SK_NEW(a, skerry_point, nv > 0 ? nv : 1);
    rings = SK_NEW(a, skerry_ring, nr > 0 ? nr : 1);
    if (!pts || !rings) {
        sk_error_set(err, SKERRY_E_NOMEM, source, 0, -1, -1, -1,
                     "the pool ran out while reading the map text");
        return SKERRY_E_NOMEM;
    }
    s = mt_pass(&st, desc, pts, rings, &nv, &nr);
    if (s != SKERRY_OK) return s;
    desc->pts = pts;
    desc->npts = (int)nv;
    desc->rings = rings;
    desc->nrings = (int)nr;
    desc->source = source;
    return SKERRY_OK;
}
