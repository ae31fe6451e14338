/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * geo: WGS84 latitude/longitude <-> the local NED frame about a map's origin.
 *
 * The projection is the equirectangular one of maps/README.md and docs/geo.md, on a
 * sphere of the mean Earth radius:
 *
 *   north = R (lat - lat0) pi/180,   east = R cos(lat0) (lon - lon0) pi/180.
 *
 * It is exact at the origin and its error grows with the distance from it (about
 * 0.5 % of the east offset per degree of latitude away from lat0, from the cos(lat)
 * factor); docs/geo.md gives the numbers. Pure arithmetic, no state.
 */
#include "skerry.h"
#include "common.h"

#include <math.h>

#define GEO_D2R SK_DEG

static int geo_ok_origin(double lat0_deg, double lon0_deg)
{
    /* |lat0| < 89.9: the east scale cos(lat0) must stay well away from 0 */
    return isfinite(lat0_deg) && isfinite(lon0_deg) && fabs(lat0_deg) < 89.9 &&
           fabs(lon0_deg) <= 180.0;
}

skerry_status skerry_geo_to_ned(double lat0_deg, double lon0_deg, double lat_deg,
                                double lon_deg, skerry_point *out)
{
    if (!out || !geo_ok_origin(lat0_deg, lon0_deg) || !isfinite(lat_deg) ||
        !isfinite(lon_deg) || fabs(lat_deg) > 90.0 || fabs(lon_deg) > 180.0)
        return SKERRY_E_ARG;
    out->north_m = SKERRY_EARTH_RADIUS_M * (lat_deg - lat0_deg) * GEO_D2R;
    out->east_m = SKERRY_EARTH_RADIUS_M * cos(lat0_deg * GEO_D2R) * (lon_deg - lon0_deg) *
                  GEO_D2R;
    return SKERRY_OK;
}

skerry_status skerry_geo_from_ned(double lat0_deg, double lon0_deg, skerry_point p,
                                  double *lat_deg, double *lon_deg)
{
    if (!lat_deg || !lon_deg || !geo_ok_origin(lat0_deg, lon0_deg) ||
        !isfinite(p.north_m) || !isfinite(p.east_m))
        return SKERRY_E_ARG;
    *lat_deg = lat0_deg + p.north_m / (SKERRY_EARTH_RADIUS_M * GEO_D2R);
    *lon_deg = lon0_deg + p.east_m / (SKERRY_EARTH_RADIUS_M * cos(lat0_deg * GEO_D2R) *
                                      GEO_D2R);
    return SKERRY_OK;
}

skerry_status skerry_map_geo_to_ned(const skerry_map_info *mi, double lat_deg,
                                    double lon_deg, skerry_point *out)
{
    if (!mi || !mi->has_origin) return SKERRY_E_ARG;
    return skerry_geo_to_ned(mi->lat0_deg, mi->lon0_deg, lat_deg, lon_deg, out);
}

skerry_status skerry_map_geo_from_ned(const skerry_map_info *mi, skerry_point p,
                                      double *lat_deg, double *lon_deg)
{
    if (!mi || !mi->has_origin) return SKERRY_E_ARG;
    return skerry_geo_from_ned(mi->lat0_deg, mi->lon0_deg, p, lat_deg, lon_deg);
}
