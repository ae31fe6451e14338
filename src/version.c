/* SPDX-License-Identifier: BSD-3-Clause */
/* skerry_version(): the version string this library was compiled with. */
#include "skerry.h"

const char *skerry_version(void)
{
    return SKERRY_VERSION_STRING;
}
