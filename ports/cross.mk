# SPDX-License-Identifier: BSD-3-Clause
# Cross builds of the portable core (issue: portability). Included by the Makefile.
#
# make cross-deps      Debian cross toolchains, qemu-user and arm64 test libraries
# make cross-cortex-m  steps 1-3 (native NLP back end) + the bare-metal port for a
#                      Cortex-M7 (DP FPU), -Os, no OS, no malloc: sizes, worst stack
#                      depth, pool size; then run under qemu-system-arm -M mps2-an500
#                      (semihosting) and the trajectory compared with the host's
# make cross-aarch64   the core and its step 1-2 tests for aarch64, run under qemu-aarch64

CROSS_PKGS := gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm gcc-aarch64-linux-gnu qemu-user \
              libc6-dev-arm64-cross libcmocka-dev:arm64 libcjson-dev:arm64

.PHONY: cross-deps cross-cortex-m cross-aarch64

##@ Cross builds (ports/cross.mk)
cross-deps: ## install the cross toolchains, qemu-user and arm64 libraries (as root)
	@if dpkg -s $(CROSS_PKGS) >/dev/null 2>&1; then echo "cross-deps: present"; else \
	  dpkg --add-architecture arm64 && apt-get update && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(CROSS_PKGS); fi

# ---- Cortex-M7 ---------------------------------------------------------------
CM_CC    := arm-none-eabi-gcc
CM_DIR   := build/cortex-m
CM_FLAGS := -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -Os \
            -ffunction-sections -fdata-sections -fcallgraph-info=su -DSKERRY_NO_HOST -DNDEBUG \
            $(STD) -Iinclude -Isrc -I$(CM_DIR)
CM_SRC   := $(CORE_SRC) ports/baremetal/port_baremetal.c ports/baremetal/firmware_example.c \
            ports/baremetal/startup_m7.c
CM_QEMU  := qemu-system-arm -M mps2-an500 -cpu cortex-m7 -nographic -monitor none \
            -serial none -semihosting-config enable=on,target=native
CM_OBJ   := $(patsubst %.c,$(CM_DIR)/%.o,$(CM_SRC)) $(CM_DIR)/firmware_map.o

$(CM_DIR)/%.o: %.c $(wildcard include/*.h src/*.h ports/baremetal/*.h) $(CM_DIR)/firmware_map.h
	@mkdir -p $(dir $@)
	$(CM_CC) $(CM_FLAGS) -c $< -o $@

$(CM_DIR)/firmware_map.o: $(CM_DIR)/firmware_map.c
	$(CM_CC) $(CM_FLAGS) -c $< -o $@

# The map is compiled in: a host program converts the GeoJSON into C arrays and
# computes the pool size skerry_memsize() asks for the headline scenario's limits.
$(CM_DIR)/map2c: ports/baremetal/map2c.c $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	@mkdir -p $(CM_DIR)
	$(CC) $(ALL_CFLAGS) -o $@ $^ $(TOOL_LIBS)

$(CM_DIR)/firmware_map.c $(CM_DIR)/firmware_map.h: $(CM_DIR)/map2c maps/stavanger_north_osm_clean.geojson
	$(CM_DIR)/map2c maps/stavanger_north_osm_clean.geojson maps/scenarios.json paper $(CM_DIR)/firmware_map

# Linked for the MPS2 AN500 memory map (ports/baremetal/mps2_an500.ld) with the
# example's own start-up (startup_m7.c: vectors, FPU, semihosting exit).
$(CM_DIR)/firmware.elf: $(CM_OBJ) ports/baremetal/mps2_an500.ld
	$(CM_CC) $(CM_FLAGS) --specs=nano.specs --specs=nosys.specs -nostartfiles \
	  -T ports/baremetal/mps2_an500.ld -Wl,--gc-sections \
	  -Wl,-Map=$(CM_DIR)/firmware.map -o $@ $(CM_OBJ) -lm

# Host side of the check: the same plan on x86-64, compared with the target's output.
$(CM_DIR)/host_firmware_map.o: $(CM_DIR)/firmware_map.c
	$(CC) $(ALL_CFLAGS) -I$(CM_DIR) -c $< -o $@
$(CM_DIR)/fw_compare: ports/baremetal/fw_compare.c $(CM_DIR)/host_firmware_map.o $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	$(CC) $(ALL_CFLAGS) -I$(CM_DIR) -o $@ $^ $(TOOL_LIBS)

# Without the toolchain, say what to do instead of failing with Error 127.
ifeq ($(shell command -v $(CM_CC) 2>/dev/null),)
cross-cortex-m: ## Cortex-M7 firmware of steps 1-2: sizes, stack depth, no malloc
	@echo "cross-cortex-m: $(CM_CC) not found: run make cross-deps (as root) first" >&2; exit 1
else
cross-cortex-m: $(CM_DIR)/firmware.elf $(CM_DIR)/fw_compare
	@echo "== Cortex-M7 firmware (steps 1-3, native NLP back end, bare-metal port, -Os)"
	arm-none-eabi-size $(CM_DIR)/firmware.elf
	@echo "-- core library objects only (text/data/bss per object, summed):"
	@arm-none-eabi-size -t $(patsubst %.c,$(CM_DIR)/%.o,$(CORE_SRC)) | tail -1
	@if arm-none-eabi-nm $(CM_DIR)/firmware.elf | grep -qwE '_?malloc|_malloc_r'; then \
	  echo "cross-cortex-m: malloc is linked in" >&2; exit 1; else echo "no malloc linked in"; fi
	@awk -f ports/stackdepth.awk $$(find $(CM_DIR) -name '*.ci')
	@grep -h 'FW_POOL_BYTES\|FW_NOTE' $(CM_DIR)/firmware_map.h
	@if command -v qemu-system-arm >/dev/null 2>&1; then \
	  echo "== running it under $(CM_QEMU)"; \
	  timeout 1200 $(CM_QEMU) -kernel $(CM_DIR)/firmware.elf > $(CM_DIR)/firmware.log 2>&1; rc=$$?; \
	  grep '^firmware:' $(CM_DIR)/firmware.log; \
	  if [ $$rc -ne 0 ]; then echo "cross-cortex-m: the firmware run failed (exit $$rc)" >&2; exit 1; fi; \
	  $(CM_DIR)/fw_compare maps/stavanger_north_osm_clean.geojson maps/scenarios.json paper \
	    $(CM_DIR)/firmware.log; \
	else echo "cross-cortex-m: qemu-system-arm not found (make cross-deps): built, not run" >&2; exit 1; fi
endif

# ---- aarch64 -------------------------------------------------------------------
A64_CC   := aarch64-linux-gnu-gcc
A64_DIR  := build/aarch64
A64_TESTS ?= $(filter $(patsubst %,tests/test_%.c,arena numparse predicates delaunay geom map map_text \
               edge_index astar voronoi grid refine warmstart),$(TEST_SRC))
# The tools the tests use, without the GDAL chart reader (no aarch64 GDAL here).
A64_TOOL_SRC := $(filter-out tools/chart.c tools/chart_svg.c tools/cli_charts.c,$(TOOL_SRC))
A64_OBJ  := $(patsubst %.c,$(A64_DIR)/%.o,$(CORE_SRC) $(A64_TOOL_SRC) ports/posix/port_posix.c \
               $(wildcard tests/support/*.c))

$(A64_DIR)/%.o: %.c $(wildcard include/*.h src/*.h tools/*.h tests/support/*.h)
	@mkdir -p $(dir $@)
	$(A64_CC) $(STD) -O2 -g -DSKERRY_NO_HOST -Iinclude -Isrc -Itools -c $< -o $@

$(A64_DIR)/tests/%: $(A64_DIR)/tests/%.o $(A64_OBJ)
	$(A64_CC) -o $@ $^ -lcmocka -lcjson -lm

A64_MISSING := $(strip $(foreach t,$(A64_CC) qemu-aarch64,$(if $(shell command -v $(t) 2>/dev/null),,$(t))))
ifneq ($(A64_MISSING),)
cross-aarch64: ## the core and its step 1-2 tests for aarch64, run under qemu-aarch64
	@echo "cross-aarch64: $(A64_MISSING) not found: run make cross-deps (as root) first" >&2; exit 1
else
cross-aarch64: $(patsubst tests/%.c,$(A64_DIR)/tests/%,$(A64_TESTS))
	@echo "== aarch64 core + step 1-2 tests under qemu-aarch64"
	@fail=0; for t in $^; do echo "== $$t"; ( cd tests && qemu-aarch64 -L /usr/aarch64-linux-gnu ../$$t ) || fail=1; done; \
	if [ $$fail = 0 ]; then echo "cross-aarch64: all test programs passed"; else echo "cross-aarch64: FAILED"; exit 1; fi
endif
