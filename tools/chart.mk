# Make fragment of the chart reader (tools/chart.c; included by the Makefile).
# GDAL/OGR is used by the tools and tests only, never by the core (src/).
DEB_PKGS    += libgdal-dev gdal-bin
# -isystem: GDAL's headers are not -pedantic C99 clean (enumerators beyond int)
GDAL_CFLAGS ?= $(patsubst -I%,-isystem %,$(shell pkg-config --cflags gdal 2>/dev/null))
GDAL_LIBS   ?= $(shell pkg-config --libs gdal 2>/dev/null || echo -lgdal)
TOOL_LIBS   += $(GDAL_LIBS)
TEST_LIBS   += $(GDAL_LIBS)
$(BUILD)/tools/chart.o $(BUILD)/tools/chart_%.o $(BUILD)/tests/test_chart%.o: CPPFLAGS += $(GDAL_CFLAGS)
