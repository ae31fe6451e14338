# SPDX-License-Identifier: BSD-3-Clause
# Make fragment of the reliability checks (included by the Makefile).
#
# make tsan    the planners-in-threads test (tests/test_threads.c: 2 then 4 planners
#              in threads, bit-identical to serial) and the budget/cancel test (a
#              supervisor thread cancels a plan) built and run under ThreadSanitizer
# make soak    SOAK_PLANS plans (default 10000) on one planner: pool high-water, heap
#              in use (mallinfo2) and process RSS stay flat, every result the same bits
#              (tests/soak.c); CI runs a short one (SOAK_PLANS=300)
TSAN_BUILD := build/tsan
TSAN_OPTIONS_RUN := halt_on_error=1 second_deadlock_stack=1

.PHONY: tsan soak
tsan: ## the planners-in-threads and cancel-hook tests under ThreadSanitizer (build/tsan)
	$(MAKE) --no-print-directory BUILD=$(TSAN_BUILD) OPT="-O1 -g" SAN="-fsanitize=thread" \
	  $(TSAN_BUILD)/tests/test_threads $(TSAN_BUILD)/tests/test_budget
	cd tests && TSAN_OPTIONS="$(TSAN_OPTIONS_RUN)" ../$(TSAN_BUILD)/tests/test_threads
	cd tests && TSAN_OPTIONS="$(TSAN_OPTIONS_RUN)" ../$(TSAN_BUILD)/tests/test_budget
	@echo "tsan: test_threads and test_budget clean under ThreadSanitizer"

SOAK := $(BUILD)/soak
SOAK_PLANS ?= 10000
$(SOAK): $(BUILD)/tests/soak.o $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	@$(if $(Q),echo "  LD  $@")
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $^ $(TOOL_LIBS)

soak: $(SOAK) ## SOAK_PLANS (10000) plans on one planner: flat pool, heap and RSS, same bits
	$(SOAK) $(SOAK_PLANS)
