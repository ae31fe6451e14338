# SPDX-License-Identifier: BSD-3-Clause
# Make fragment of the chart reader (tools/chart.c, tools/cli_charts.c; included by the
# Makefile). GDAL/OGR is used by the tools and tests only, never by the core (src/);
# GDAL_CFLAGS and GDAL_LIBS come from build/config.mk.
# -isystem: GDAL's headers are not -pedantic C99 clean (enumerators beyond int).
GDAL_ISYSTEM = $(patsubst -I%,-isystem %,$(GDAL_CFLAGS))
TOOL_LIBS   += $(GDAL_LIBS)
$(BUILD)/tools/chart.o $(BUILD)/tests/test_chart.o: CPPFLAGS += $(GDAL_ISYSTEM)
