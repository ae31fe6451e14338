# Make fragment of the NLP module (included by the Makefile).
#
# make derivative-test: Ipopt's derivative checker, second order, on the NLP of the
# headline scenario (stavanger_north / paper) planned through the public API.
DERIVTEST := $(BUILD)/derivtest
DERIVTEST_LOG := $(BUILD)/derivative-test.log

$(DERIVTEST): $(BUILD)/tests/derivtest.o $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	$(CC) $(ALL_CFLAGS) -o $@ $^ $(TOOL_LIBS)

##@ NLP checks (tools/extra.mk)
derivative-test: deps $(DERIVTEST) ## Ipopt's derivative checker on the headline scenario's NLP
	$(DERIVTEST) maps/stavanger_north_osm_clean.geojson maps/scenarios.json paper $(DERIVTEST_LOG)
