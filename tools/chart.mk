# SPDX-License-Identifier: BSD-3-Clause
# Make fragment of the chart reader (tools/chart.c, tools/cli_charts.c; included by the
# Makefile). GDAL/OGR is used by the tools and tests only, never by the core (src/);
# GDAL_CFLAGS and GDAL_LIBS come from build/config.mk.
# -isystem: GDAL's headers are not -pedantic C99 clean (enumerators beyond int).
GDAL_ISYSTEM = $(patsubst -I%,-isystem %,$(GDAL_CFLAGS))
TOOL_LIBS   += $(GDAL_LIBS)
$(BUILD)/tools/chart.o $(BUILD)/tests/test_chart.o: CPPFLAGS += $(GDAL_ISYSTEM)

# ports/baremetal/map2c for the CLI tests (tests/cli_test.sh converts an exported chart
# and a bundled map, compiles the generated C with tests/map2c_check.c and links it
# against the library): built in $(BUILD), and the compile line handed down.
$(BUILD)/map2c: ports/baremetal/map2c.c $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	@$(if $(Q),echo "  LD  $@")
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $^ $(TOOL_LIBS)
test: $(BUILD)/map2c
export SKERRY_FW_CC = $(CC) $(ALL_CFLAGS)
export SKERRY_FW_LIBS = $(abspath $(LIB)) $(TOOL_LIBS)
