# SPDX-License-Identifier: BSD-3-Clause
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

# make bench-ipopt-base [IPOPT_BASE=c7ca609]: builds tools/bench_ipopt.c of this tree
# against the library of commit IPOPT_BASE (git archive into build/ipopt-base/), so that
# bench_ipopt (in make bench, or make bench-ipopt) compares step 3 with that commit's,
# interleaved in one run. c7ca609: main before the leaner corridors and Ipopt options.
IPOPT_BASE ?= c7ca609
IPOPT_BASE_DIR := build/ipopt-base/$(IPOPT_BASE)
bench-ipopt-base: ## build the bench_ipopt baseline (commit IPOPT_BASE) in build/ipopt-base
	@rm -rf $(IPOPT_BASE_DIR) && mkdir -p $(IPOPT_BASE_DIR)
	git archive $(IPOPT_BASE) | tar -x -C $(IPOPT_BASE_DIR)
	cp tools/bench_ipopt.c $(IPOPT_BASE_DIR)/tools/
	$(MAKE) -C $(IPOPT_BASE_DIR) BUILD=build OPT="-O3 -march=native -DNDEBUG" build/bench_ipopt

bench-ipopt: bench-ipopt-base ## step 3 on Ipopt against IPOPT_BASE, 3 reps, timing tables
	$(MAKE) BUILD=build/bench OPT="-O3 -march=native -DNDEBUG" build/bench/bench_ipopt
	build/bench/bench_ipopt --base $(IPOPT_BASE_DIR)/build/bench_ipopt --reps 3 --timing
