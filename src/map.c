/* SPDX-License-Identifier: BSD-3-Clause */
/* The map model: validation of a skerry_map_desc and its copy into the arena, the
   brute-force water test, and the message formatter of the core (no printf). */
#include "map.h"
#include "edge_index.h"
#include "predicates.h"
#include <math.h>
#include <string.h>

void sk_error_set(skerry_error *e, skerry_status st, const char *source, int line,
                  int feature, int ring, int vertex, const char *reason)
{
    sk_strbuf sb;
    size_t n;
    if (!e) return;
    memset(e, 0, sizeof *e);
    e->status = st;
    e->line = line > 0 ? line : 0;
    e->feature = feature >= 0 ? feature : -1;
    e->ring = ring >= 0 ? ring : -1;
    e->vertex = vertex >= 0 ? vertex : -1;
    sk_sb_init(&sb, e->source, sizeof e->source);
    sk_sb_str(&sb, source ? source : "map");
    sk_sb_init(&sb, e->msg, sizeof e->msg);
    sk_sb_str(&sb, e->source);
    sk_sb_str(&sb, ": ");
    if (line > 0) { sk_sb_str(&sb, "line "); sk_sb_int(&sb, line); sk_sb_str(&sb, ": "); }
    if (feature >= 0) { sk_sb_str(&sb, "feature "); sk_sb_int(&sb, feature); sk_sb_str(&sb, ", "); }
    sk_sb_str(&sb, reason ? reason : "error");
    n = sb.len;
    if (n > 0 && e->msg[n - 1] != '.') sk_sb_str(&sb, ".");
}

/* ---- helpers ---------------------------------------------------------------------- */

/* the open segments cross at a single interior point of both (exact) */
static int cross_strict(sk_vec2 a, sk_vec2 b, sk_vec2 c, sk_vec2 d)
{
    int o1, o2, o3, o4;
    if (sk_seg_boxes_apart(a, b, c, d)) return 0;
    o1 = sk_orient_sign(a, b, c);
    o2 = sk_orient_sign(a, b, d);
    if (o1 * o2 >= 0) return 0;
    o3 = sk_orient_sign(c, d, a);
    o4 = sk_orient_sign(c, d, b);
    return o3 * o4 < 0;
}

static int on_segment(sk_vec2 a, sk_vec2 b, sk_vec2 p)
{
    if (p.x < (a.x < b.x ? a.x : b.x) || p.x > (a.x > b.x ? a.x : b.x)) return 0;
    if (p.y < (a.y < b.y ? a.y : b.y) || p.y > (a.y > b.y ? a.y : b.y)) return 0;
    return sk_orient_sign(a, b, p) == 0;
}

static int on_ring(const sk_vec2 *v, int n, sk_vec2 p)
{
    int i;
    for (i = 0; i < n; i++)
        if (on_segment(v[i], v[i + 1 < n ? i + 1 : 0], p)) return 1;
    return 0;
}

/* working state of one sk_map_build call */
typedef struct build_ctx {
    const skerry_map_desc *d;
    sk_map *m;
    skerry_error *err;
    int *orig;       /* per map vertex: its index within its ring as given */
    int *dring;      /* per map ring: its index in desc->rings */
    unsigned char *rev;  /* per map ring: 1 if its order was reversed */
} build_ctx;

/* "ring R" (GeoJSON: R within the feature, 0 = outer) or "land ring R" (desc index) */
static void ring_name(sk_strbuf *sb, const skerry_map_desc *d, int dr)
{
    const skerry_ring *r = &d->rings[dr];
    if (r->source_feature >= 0) {
        int k = 0, q;
        for (q = dr - 1; q >= 0 && d->rings[q].source_feature == r->source_feature; q--) k++;
        sk_sb_str(sb, "ring ");
        sk_sb_int(sb, k);
        sk_sb_str(sb, r->kind == SKERRY_RING_HOLE ? " (hole)" : " (outer)");
        return;
    }
    sk_sb_str(sb, r->kind == SKERRY_RING_BOUNDARY ? "boundary ring " :
                  r->kind == SKERRY_RING_HOLE ? "hole ring " : "land ring ");
    sk_sb_int(sb, dr);
}

/* error on desc ring dr at desc-ring vertex index vtx (-1: none); reason appended
   after "<ring name>: " */
static skerry_status fail_ring(const build_ctx *bc, int dr, int vtx, const char *reason)
{
    char buf[200];
    sk_strbuf sb;
    const skerry_ring *r = &bc->d->rings[dr];
    sk_sb_init(&sb, buf, sizeof buf);
    ring_name(&sb, bc->d, dr);
    sk_sb_str(&sb, ": ");
    sk_sb_str(&sb, reason);
    sk_error_set(bc->err, SKERRY_E_MAP, bc->d->source, r->source_line, r->source_feature,
                 dr, vtx, buf);
    return SKERRY_E_MAP;
}

/* original index (as given) of the first vertex of map edge k of map ring mr */
static int edge_orig(const build_ctx *bc, int mr, int k)
{
    const sk_ring *r = &bc->m->ring[mr];
    int kk = bc->rev[mr] ? (k + 1 < r->n ? k + 1 : 0) : k;
    return bc->orig[r->first + kk];
}

/* copies desc ring dr into map ring mr: coordinate checks, duplicate removal,
   count, area, orientation */
static skerry_status copy_ring(build_ctx *bc, int dr, int mr)
{
    const skerry_map_desc *d = bc->d;
    const skerry_ring *src = &d->rings[dr];
    sk_map *m = bc->m;
    sk_ring *r = &m->ring[mr];
    sk_vec2 *v = m->v + m->nv;
    int *orig = bc->orig + m->nv;
    int t, n = 0, i, collinear;
    double area;
    char buf[160];
    sk_strbuf sb;
    for (t = 0; t < src->count; t++) {
        skerry_point p = d->pts[src->first + t];
        if (!isfinite(p.north_m) || !isfinite(p.east_m))
            {
                sk_sb_init(&sb, buf, sizeof buf);
                sk_sb_str(&sb, "vertex ");
                sk_sb_int(&sb, t);
                sk_sb_str(&sb, " has a non-finite coordinate (NaN or infinity)");
                return fail_ring(bc, dr, t, buf);
            }
        if (fabs(p.north_m) > SK_MAP_COORD_MAX || fabs(p.east_m) > SK_MAP_COORD_MAX) {
            sk_sb_init(&sb, buf, sizeof buf);
            sk_sb_str(&sb, "vertex ");
            sk_sb_int(&sb, t);
            sk_sb_str(&sb, " has an absurd coordinate (");
            sk_sb_fixed(&sb, fabs(p.north_m) > fabs(p.east_m) ? p.north_m : p.east_m, 1);
            sk_sb_str(&sb, " m; the limit is 10000000 m from the origin)");
            return fail_ring(bc, dr, t, buf);
        }
        /* the exact predicates that decide self-intersections and crossings (and the
           Delaunay triangulation of the roadmap) are exact only for coordinates that
           are 0 or at least SK_PRED_MIN_ABS in magnitude */
        if ((p.north_m != 0.0 && fabs(p.north_m) < SK_PRED_MIN_ABS) ||
            (p.east_m != 0.0 && fabs(p.east_m) < SK_PRED_MIN_ABS)) {
            sk_sb_init(&sb, buf, sizeof buf);
            sk_sb_str(&sb, "vertex ");
            sk_sb_int(&sb, t);
            sk_sb_str(&sb, " has a nonzero coordinate below 1e-60 m in magnitude (write 0)");
            return fail_ring(bc, dr, t, buf);
        }
        if (n > 0 && v[n - 1].x == p.north_m && v[n - 1].y == p.east_m) {
            m->repaired_duplicates++;
            continue;
        }
        v[n] = sk_v2(p.north_m, p.east_m);
        orig[n] = t;
        n++;
    }
    /* a repeated closing vertex (or a run of them) counts as duplicates too */
    while (n > 1 && v[n - 1].x == v[0].x && v[n - 1].y == v[0].y) {
        n--;
        m->repaired_duplicates++;
    }
    if (n < 3) {
        sk_sb_init(&sb, buf, sizeof buf);
        sk_sb_str(&sb, "the ring has ");
        sk_sb_int(&sb, n);
        sk_sb_str(&sb, n == 1 ? " distinct vertex" : " distinct vertices");
        if (n != src->count) {
            sk_sb_str(&sb, " (");
            sk_sb_int(&sb, src->count);
            sk_sb_str(&sb, " given)");
        }
        sk_sb_str(&sb, "; a ring needs at least 3");
        return fail_ring(bc, dr, -1, buf);
    }
    r->first = m->nv;
    r->n = n;
    r->kind = (int)src->kind;
    r->bmin = r->bmax = v[0];
    for (i = 1; i < n; i++) {
        if (v[i].x < r->bmin.x) r->bmin.x = v[i].x;
        if (v[i].x > r->bmax.x) r->bmax.x = v[i].x;
        if (v[i].y < r->bmin.y) r->bmin.y = v[i].y;
        if (v[i].y > r->bmax.y) r->bmax.y = v[i].y;
    }
    collinear = 1;
    for (i = 2; i < n && collinear; i++)
        if (sk_orient_sign(v[0], v[1], v[i]) != 0) collinear = 0;
    area = sk_ring_area(v, n);
    if (collinear || fabs(area) < SK_MAP_MIN_AREA) {
        sk_sb_init(&sb, buf, sizeof buf);
        sk_sb_str(&sb, "the ring has zero area (");
        if (collinear) sk_sb_str(&sb, "all vertices are collinear");
        else {
            sk_sb_str(&sb, "|area| < 1e-6 m^2");
        }
        sk_sb_str(&sb, "), a sliver");
        return fail_ring(bc, dr, -1, buf);
    }
    /* spikes: consecutive edges that fold back onto each other */
    for (i = 0; i < n; i++) {
        sk_vec2 p0 = v[i > 0 ? i - 1 : n - 1], p1 = v[i], p2 = v[i + 1 < n ? i + 1 : 0];
        if (sk_orient_sign(p0, p1, p2) == 0 && sk_v2_dot(sk_v2_sub(p1, p0), sk_v2_sub(p2, p1)) < 0) {
            sk_sb_init(&sb, buf, sizeof buf);
            sk_sb_str(&sb, "self-intersection: the edges before and after vertex ");
            sk_sb_int(&sb, orig[i]);
            sk_sb_str(&sb, " fold back onto each other (a spike)");
            return fail_ring(bc, dr, orig[i], buf);
        }
    }
    /* orientation: boundary and land counter-clockwise, holes clockwise */
    bc->rev[mr] = 0;
    if ((src->kind == SKERRY_RING_HOLE) == (area > 0)) {
        for (i = 0; i < n / 2; i++) {
            sk_vec2 tv = v[i]; int to = orig[i];
            v[i] = v[n - 1 - i]; orig[i] = orig[n - 1 - i];
            v[n - 1 - i] = tv; orig[n - 1 - i] = to;
        }
        bc->rev[mr] = 1;
    }
    m->nv += n;
    return SKERRY_OK;
}

/* pairwise edge checks, called by sk_edge_index_pairs for every pair of edges that
   share a grid cell (e1 < e2): returns SKERRY_E_MAP (error filled) to stop */
typedef struct pair_ctx { build_ctx *bc; sk_edge_index *ix; } pair_ctx;

static int check_pair(void *ctx, int e1, int e2)
{
    pair_ctx *pc = (pair_ctx *)ctx;
    build_ctx *bc = pc->bc;
    const sk_edge_index *ix = pc->ix;
    const sk_map *m = bc->m;
    int r1 = ix->edge_ring[e1], r2 = ix->edge_ring[e2];
    const sk_ring *R1 = &m->ring[r1], *R2 = &m->ring[r2];
    sk_vec2 a = m->v[ix->edge_a[e1]], b = m->v[ix->edge_b[e1]];
    sk_vec2 u = m->v[ix->edge_a[e2]], w = m->v[ix->edge_b[e2]];
    char buf[200];
    sk_strbuf sb;
    if (r1 == r2) {
        int k1 = ix->edge_a[e1] - R1->first, k2 = ix->edge_a[e2] - R1->first, o1, o2;
        if (k1 > k2) { int t = k1; k1 = k2; k2 = t; }
        if (k2 == k1 + 1 || (k1 == 0 && k2 == R1->n - 1)) return 0;   /* neighbours */
        if (!sk_seg_intersect(a, b, u, w)) return 0;
        o1 = edge_orig(bc, r1, k1);
        o2 = edge_orig(bc, r1, k2);
        sk_sb_init(&sb, buf, sizeof buf);
        sk_sb_str(&sb, "self-intersection between edges ");
        sk_sb_int(&sb, o1 < o2 ? o1 : o2);
        sk_sb_str(&sb, " and ");
        sk_sb_int(&sb, o1 < o2 ? o2 : o1);
        return (int)fail_ring(bc, bc->dring[r1], o1 < o2 ? o1 : o2, buf);
    }
    if (R1->kind == SKERRY_RING_BOUNDARY || R2->kind == SKERRY_RING_BOUNDARY) {
        int lr = R1->kind == SKERRY_RING_BOUNDARY ? r2 : r1;
        int le = R1->kind == SKERRY_RING_BOUNDARY ? e2 : e1, oe;
        if (!cross_strict(a, b, u, w)) return 0;
        oe = edge_orig(bc, lr, ix->edge_a[le] - m->ring[lr].first);
        sk_sb_init(&sb, buf, sizeof buf);
        sk_sb_str(&sb, "edge ");
        sk_sb_int(&sb, oe);
        sk_sb_str(&sb, " crosses the map boundary");
        return (int)fail_ring(bc, bc->dring[lr], oe, buf);
    }
    if (R1->poly == R2->poly) {
        /* a shell and its hole, or two holes of one polygon; name the later ring */
        int o1, o2;
        if (r1 > r2) {
            int t = r1; r1 = r2; r2 = t;
            t = e1; e1 = e2; e2 = t;
            R1 = &m->ring[r1]; R2 = &m->ring[r2];
        }
        if (!cross_strict(a, b, u, w)) return 0;
        o1 = edge_orig(bc, r1, ix->edge_a[e1] - R1->first);
        o2 = edge_orig(bc, r2, ix->edge_a[e2] - R2->first);
        sk_sb_init(&sb, buf, sizeof buf);
        sk_sb_str(&sb, "edge ");
        sk_sb_int(&sb, o2);
        sk_sb_str(&sb, " crosses edge ");
        sk_sb_int(&sb, o1);
        sk_sb_str(&sb, R1->kind == SKERRY_RING_LAND ? " of its shell ("
                                                   : " of another hole of the same polygon (");
        ring_name(&sb, bc->d, bc->dring[r1]);
        sk_sb_str(&sb, ")");
        return (int)fail_ring(bc, bc->dring[r2], o2, buf);
    }
    return 0;      /* different land polygons may touch and overlap: their union is land */
}

/* a vertex of ring q that is not on ring s, or -1 */
static int vertex_off_ring(const sk_map *m, int q, int s)
{
    const sk_ring *Q = &m->ring[q], *S = &m->ring[s];
    int i;
    for (i = 0; i < Q->n; i++)
        if (!on_ring(m->v + S->first, S->n, m->v[Q->first + i])) return i;
    return -1;
}

static skerry_status check_containment(build_ctx *bc, sk_edge_index *ix)
{
    const sk_map *m = bc->m;
    int k, i, h, wb, wl, shell = -1;
    char buf[200];
    sk_strbuf sb;
    /* every land and hole vertex inside or on the boundary */
    for (k = 1; k < m->nring; k++) {
        const sk_ring *R = &m->ring[k];
        for (i = 0; i < R->n; i++) {
            if (!sk_edge_index_winding(ix, m->v[R->first + i], 1, &wb, &wl)) continue;
            if (wb == 0) {
                int o = bc->orig[R->first + i];
                sk_sb_init(&sb, buf, sizeof buf);
                sk_sb_str(&sb, "vertex ");
                sk_sb_int(&sb, o);
                sk_sb_str(&sb, " lies outside the map boundary");
                return fail_ring(bc, bc->dring[k], o, buf);
            }
        }
    }
    /* holes inside their shell and not inside one another */
    for (k = 1; k < m->nring; k++) {
        const sk_ring *R = &m->ring[k];
        if (R->kind == SKERRY_RING_LAND) { shell = k; continue; }
        if (R->kind != SKERRY_RING_HOLE || shell < 0) continue;
        i = vertex_off_ring(m, k, shell);
        if (i < 0)
            return fail_ring(bc, bc->dring[k], -1,
                             "every vertex of the hole lies on its shell, the hole is degenerate");
        if (!sk_point_in_ring(m->v + m->ring[shell].first, m->ring[shell].n, m->v[R->first + i])) {
            int o = bc->orig[R->first + i];
            sk_sb_init(&sb, buf, sizeof buf);
            sk_sb_str(&sb, "the hole lies outside its shell (");
            ring_name(&sb, bc->d, bc->dring[shell]);
            sk_sb_str(&sb, "), see vertex ");
            sk_sb_int(&sb, o);
            return fail_ring(bc, bc->dring[k], o, buf);
        }
        for (h = shell + 1; h < m->nring && m->ring[h].kind == SKERRY_RING_HOLE; h++) {
            const sk_ring *H = &m->ring[h];
            if (h == k) continue;
            if (R->bmin.x < H->bmin.x || R->bmax.x > H->bmax.x ||
                R->bmin.y < H->bmin.y || R->bmax.y > H->bmax.y) continue;
            i = vertex_off_ring(m, k, h);
            if (i >= 0 && sk_point_in_ring(m->v + H->first, H->n, m->v[R->first + i])) {
                sk_sb_init(&sb, buf, sizeof buf);
                sk_sb_str(&sb, "the hole lies inside another hole of the same polygon (");
                ring_name(&sb, bc->d, bc->dring[h]);
                sk_sb_str(&sb, ")");
                return fail_ring(bc, bc->dring[k], bc->orig[R->first + i], buf);
            }
        }
    }
    return SKERRY_OK;
}

static skerry_status fail_plain(const skerry_map_desc *d, skerry_error *err, skerry_status st,
                                int dr, const char *reason)
{
    const skerry_ring *r = dr >= 0 ? &d->rings[dr] : NULL;
    sk_error_set(err, st, d->source, r ? r->source_line : 0, r ? r->source_feature : -1,
                 dr, -1, reason);
    return st;
}

skerry_status sk_map_build(sk_map *m, sk_arena *a, const skerry_map_desc *d,
                           skerry_error *err)
{
    build_ctx bc;
    size_t mark;
    int k, nb = 0, bidx = -1, mr, have_land = 0, poly = -1;
    skerry_status st;
    sk_edge_index ix;
    char buf[200];
    sk_strbuf sb;
    if (!m || !a || !d) {
        sk_error_set(err, SKERRY_E_ARG, d ? d->source : NULL, 0, -1, -1, -1,
                     "sk_map_build: NULL map, arena or description");
        return SKERRY_E_ARG;
    }
    memset(m, 0, sizeof *m);
    if (d->npts < 0 || d->nrings < 0 || (d->npts > 0 && !d->pts) || (d->nrings > 0 && !d->rings))
        return fail_plain(d, err, SKERRY_E_ARG, -1,
                          "the map description has NULL arrays or negative counts");
    for (k = 0; k < d->nrings; k++) {
        const skerry_ring *r = &d->rings[k];
        if (r->first < 0 || r->count < 0 || r->first > d->npts || r->count > d->npts - r->first) {
            sk_sb_init(&sb, buf, sizeof buf);
            sk_sb_str(&sb, "ring ");
            sk_sb_int(&sb, k);
            sk_sb_str(&sb, " refers to vertices outside the vertex array");
            return fail_plain(d, err, SKERRY_E_ARG, k, buf);
        }
        if ((unsigned)r->kind > 2u) {
            sk_sb_init(&sb, buf, sizeof buf);
            sk_sb_str(&sb, "ring ");
            sk_sb_int(&sb, k);
            sk_sb_str(&sb, " has an unknown kind ");
            sk_sb_int(&sb, (long)r->kind);
            return fail_plain(d, err, SKERRY_E_MAP, k, buf);
        }
        if (r->kind == SKERRY_RING_BOUNDARY) {
            nb++;
            if (nb == 1) bidx = k;
            else {
                sk_sb_init(&sb, buf, sizeof buf);
                sk_sb_str(&sb, "ring ");
                sk_sb_int(&sb, k);
                sk_sb_str(&sb, " is a second boundary (ring ");
                sk_sb_int(&sb, bidx);
                sk_sb_str(&sb, " is the first); a map has exactly one");
                return fail_plain(d, err, SKERRY_E_MAP, k, buf);
            }
            have_land = 0;
        } else if (r->kind == SKERRY_RING_LAND) {
            have_land = 1;
        } else if (!have_land) {
            sk_sb_init(&sb, buf, sizeof buf);
            sk_sb_str(&sb, "hole ring ");
            sk_sb_int(&sb, k);
            sk_sb_str(&sb, " does not follow a land ring (holes come right after their shell)");
            return fail_plain(d, err, SKERRY_E_MAP, k, buf);
        }
    }
    if (nb == 0)
        return fail_plain(d, err, SKERRY_E_MAP, -1, "the map has no boundary ring");
    m->v = SK_NEW(a, sk_vec2, d->npts > 0 ? d->npts : 1);
    m->ring = SK_NEW(a, sk_ring, d->nrings);
    if (!m->v || !m->ring) {
        memset(m, 0, sizeof *m);
        return fail_plain(d, err, SKERRY_E_NOMEM, -1, "the pool ran out while copying the map");
    }
    mark = sk_arena_mark(a);
    bc.d = d;
    bc.m = m;
    bc.err = err;
    bc.orig = SK_NEW(a, int, d->npts > 0 ? d->npts : 1);
    bc.dring = SK_NEW(a, int, d->nrings);
    bc.rev = SK_NEW(a, unsigned char, d->nrings);
    if (!bc.orig || !bc.dring || !bc.rev) {
        st = fail_plain(d, err, SKERRY_E_NOMEM, -1, "the pool ran out while validating the map");
        goto fail;
    }
    /* boundary first, then the others in order */
    for (mr = 0, k = -1; k < d->nrings; k++) {
        int dr = k < 0 ? bidx : k;
        if (k >= 0 && k == bidx) continue;
        bc.dring[mr] = dr;
        st = copy_ring(&bc, dr, mr);
        if (st != SKERRY_OK) goto fail;
        if (d->rings[dr].kind == SKERRY_RING_LAND) { poly++; m->npoly++; }
        if (d->rings[dr].kind == SKERRY_RING_HOLE) m->nholes++;
        m->ring[mr].poly = d->rings[dr].kind == SKERRY_RING_BOUNDARY ? -1 : poly;
        mr++;
    }
    m->nring = mr;
    st = sk_edge_index_build(&ix, m, a);
    if (st != SKERRY_OK) {
        st = fail_plain(d, err, st == SKERRY_E_NOMEM ? SKERRY_E_NOMEM : SKERRY_E_MAP, -1,
                        st == SKERRY_E_NOMEM ? "the pool ran out while validating the map"
                                             : "the map geometry could not be indexed");
        goto fail;
    }
    {
        pair_ctx pc;
        pc.bc = &bc;
        pc.ix = &ix;
        st = (skerry_status)sk_edge_index_pairs(&ix, check_pair, &pc);
        if (st != SKERRY_OK) goto fail;
    }
    st = check_containment(&bc, &ix);
    if (st != SKERRY_OK) goto fail;
    sk_arena_reset(a, mark);
    m->bmin = m->ring[0].bmin;
    m->bmax = m->ring[0].bmax;
    m->has_origin = d->has_origin ? 1 : 0;
    m->lat0_deg = d->lat0_deg;
    m->lon0_deg = d->lon0_deg;
    return SKERRY_OK;
fail:
    sk_arena_reset(a, mark);
    memset(m, 0, sizeof *m);
    return st;
}

int sk_map_in_water(const sk_map *m, sk_vec2 p)
{
    int k, h;
    const sk_ring *b;
    if (!m || m->nring < 1 || !isfinite(p.x) || !isfinite(p.y)) return 0;
    b = &m->ring[0];
    if (p.x < b->bmin.x || p.x > b->bmax.x || p.y < b->bmin.y || p.y > b->bmax.y) return 0;
    if (!sk_point_in_ring(m->v + b->first, b->n, p)) return 0;
    for (k = 1; k < m->nring; k++) {
        const sk_ring *r = &m->ring[k];
        int in_hole = 0;
        if (r->kind != SKERRY_RING_LAND) continue;
        if (p.x < r->bmin.x || p.x > r->bmax.x || p.y < r->bmin.y || p.y > r->bmax.y) continue;
        if (!sk_point_in_ring(m->v + r->first, r->n, p)) continue;
        for (h = k + 1; h < m->nring && m->ring[h].kind == SKERRY_RING_HOLE && !in_hole; h++) {
            const sk_ring *q = &m->ring[h];
            if (p.x < q->bmin.x || p.x > q->bmax.x || p.y < q->bmin.y || p.y > q->bmax.y) continue;
            if (sk_point_in_ring(m->v + q->first, q->n, p)) in_hole = 1;
        }
        if (!in_hole) return 0;
    }
    return 1;
}
