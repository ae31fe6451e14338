/* SPDX-License-Identifier: BSD-3-Clause */
/* make install-check: a main for the README's API example (extracted from README.md into
   build/install/readme_api.c), built against the installed skerry with pkg-config only.
   The map is a skerry text map around the example's start (3960, -4615) and goal
   (660, 1440): a 10 km x 12 km water boundary with one square island between them, so
   the example plans all three steps (Ipopt included) and must return 0. */
#include <stdio.h>
#include <string.h>
#include "skerry.h"

int plan(const char *map_text, size_t len);

static const char map[] =
    "skerry-map 1\n"
    "boundary 4\n-1000 -6000\n-1000 3000\n6000 3000\n6000 -6000\n"
    "land 4\n2000 -1800\n2000 -1200\n2600 -1200\n2600 -1800\n";

int main(void)
{
    int rc;
    if (strcmp(skerry_version(), SKERRY_VERSION_STRING) != 0) {
        fprintf(stderr, "readme example: library %s, header %s\n", skerry_version(),
                SKERRY_VERSION_STRING);
        return 1;
    }
    rc = plan(map, sizeof map - 1);
    printf("readme example: skerry %s, plan() returned %d\n", skerry_version(), rc);
    return rc;
}
