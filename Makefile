# SPDX-License-Identifier: BSD-3-Clause
# skerry — plain Makefile. `make help` lists the targets.
#
# Layout: src/ the portable core (libskerry.a), ports/ the port layer, tools/ plan_cli
# and friends, tests/ CMocka tests, maps/ real coastline maps.
#
# Configure once: the host libraries' flags come from build/config.mk, which `make deps`
# writes from pkg-config after installing the Debian packages. Every target that needs
# them includes it; when it is missing (or older than the package list below) make
# installs the packages, writes it and re-reads itself, so `make demo`, `make test` and
# `make bench` work as the first command on a fresh Debian 12 machine. `make lib` (the
# OS-free core), `make help` and `make clean` never look at it: a C compiler is enough.
#
# `make help` prints every target: a `## text` comment after a rule's prerequisites
# documents it (`##@ Title` starts a section); .PHONY targets without one are listed too.

CC      ?= cc
BUILD   ?= build
OPT     ?= -O2 -g
STD     := -std=c99 -Wall -Wextra -pedantic -Werror
SAN     ?=
PREFIX  ?= /usr/local
DESTDIR ?=
CONFIG_MK ?= build/config.mk

# Debian packages of the host build (tools, tests, step 3); `make deps` installs them.
# libgdal-dev/gdal-bin: chart reading in tools/ ($(GDAL_CFLAGS), $(GDAL_LIBS)).
DEB_PKGS := coinor-libipopt-dev libsuitesparse-dev libccd-dev libcmocka-dev pkg-config \
            libcjson-dev librsvg2-bin libgdal-dev gdal-bin

# ---- configuration ----------------------------------------------------------
# Goals that need no host library: they never read or write $(CONFIG_MK).
NOHOST_GOALS := lib help clean deps cross-deps fuzz-deps spdx-check
ifneq ($(filter-out $(NOHOST_GOALS),$(or $(MAKECMDGOALS),all)),)
include $(CONFIG_MK)
endif
# Remade (then make restarts) when missing or when the package list grew.
$(CONFIG_MK): $(if $(filter-out $(CONFIG_PKGS),$(DEB_PKGS)),FORCE)
	@$(DEPS_INSTALL)
	@$(CONFIG_WRITE)

# Installs the missing packages of DEB_PKGS (as root); on a system without dpkg it only
# says what it needs and leaves the rest to pkg-config.
DEPS_INSTALL = set -e; \
	if ! command -v dpkg-query >/dev/null 2>&1; then \
	  echo "deps: not a Debian system; install the equivalents of: $(DEB_PKGS)"; exit 0; fi; \
	missing=; for p in $(DEB_PKGS); do \
	  dpkg-query -W -f='$${db:Status-Abbrev}' $$p 2>/dev/null | grep -q '^ii' || missing="$$missing $$p"; done; \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; exit 0; fi; \
	echo "deps: installing$$missing"; \
	if [ "$$(id -u)" != 0 ]; then echo "deps: run as root (or install:$$missing)" >&2; exit 1; fi; \
	apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing

# Writes $(CONFIG_MK) from pkg-config (GDAL: pkg-config gdal, else gdal-config).
CONFIG_WRITE = set -e; mkdir -p $(dir $(CONFIG_MK)); \
	pc() { pkg-config "$$@" || { echo "deps: pkg-config $$* failed (make deps installs the packages)" >&2; exit 1; }; }; \
	gd() { pkg-config "$$1" gdal 2>/dev/null || gdal-config "$$1" || { echo "deps: neither pkg-config gdal nor gdal-config $$1" >&2; exit 1; }; }; \
	ic=$$(pc --cflags ipopt); il=$$(pc --libs ipopt); cc=$$(pc --cflags ccd); cl=$$(pc --libs ccd); \
	jc=$$(pc --cflags libcjson); jl=$$(pc --libs libcjson); mc=$$(pc --cflags cmocka); ml=$$(pc --libs cmocka); \
	gc=$$(gd --cflags); gl=$$(gd --libs); \
	{ echo "\# Written by make deps from pkg-config ($$(date -u +%FT%TZ)); make deps rewrites it."; \
	  echo "CONFIG_PKGS   := $(DEB_PKGS)"; \
	  echo "IPOPT_CFLAGS  := $$ic"; echo "IPOPT_LIBS    := $$il"; \
	  echo "CCD_CFLAGS    := $$cc"; echo "CCD_LIBS      := $$cl"; \
	  echo "CJSON_CFLAGS  := $$jc"; echo "CJSON_LIBS    := $$jl"; \
	  echo "CMOCKA_CFLAGS := $$mc"; echo "CMOCKA_LIBS   := $$ml"; \
	  echo "GDAL_CFLAGS   := $$gc"; echo "GDAL_LIBS     := $$gl"; \
	  echo "SS_CFLAGS     := -I/usr/include/suitesparse"; \
	  echo "SS_LIBS       := -lldl -lamd -lsuitesparseconfig"; \
	} > $(CONFIG_MK).tmp; mv $(CONFIG_MK).tmp $(CONFIG_MK); echo "deps: wrote $(CONFIG_MK)"

HOST_CFLAGS = $(IPOPT_CFLAGS) $(SS_CFLAGS) $(CCD_CFLAGS)
HOST_LIBS   = $(IPOPT_LIBS) $(CCD_LIBS) $(SS_LIBS) -lm

# ---- sources ----------------------------------------------------------------
# src/host/: the host files of the library (Ipopt adapter, projection with SuiteSparse,
# verification with libccd), left out of the OS-free core (src/*.c, -DSKERRY_NO_HOST).
HOST_SRC := $(sort $(wildcard src/host/*.c))
CORE_SRC := $(wildcard src/*.c)
LIB_SRC  := $(CORE_SRC) $(HOST_SRC)
TOOL_MAINS := tools/plan_cli.c $(wildcard tools/bench_*.c)
TOOL_SRC := $(filter-out $(TOOL_MAINS),$(wildcard tools/*.c))
TEST_SRC := $(wildcard tests/test_*.c)
TEST_SUP := $(patsubst %.c,$(BUILD)/%.o,$(wildcard tests/support/*.c))
BENCH_SRC := $(wildcard tools/bench_*.c)
BENCHES  := $(patsubst tools/%.c,$(BUILD)/%,$(BENCH_SRC))
TESTS    := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRC))

CPPFLAGS += -Iinclude -Isrc -Itools
# -MMD -MP: the compiler writes each object's header dependencies next to it (.d)
ALL_CFLAGS = $(STD) $(OPT) $(SAN) $(CPPFLAGS) $(CFLAGS)
DEPFLAGS   = -MMD -MP

LIB      := $(BUILD)/libskerry.a
LIB_OBJ  := $(patsubst %.c,$(BUILD)/%.o,$(LIB_SRC))
HOST_OBJ := $(patsubst %.c,$(BUILD)/%.o,$(HOST_SRC))
PORT_OBJ := $(BUILD)/ports/posix/port_posix.o
TOOL_OBJ := $(patsubst %.c,$(BUILD)/%.o,$(TOOL_SRC))
CLI      := $(BUILD)/plan_cli
TOOL_LIBS = $(CJSON_LIBS) $(HOST_LIBS)
TEST_LIBS = $(CMOCKA_LIBS) $(TOOL_LIBS)

# The OS-free core alone (make lib): src/ without the host files, -DSKERRY_NO_HOST, the
# same objects a firmware links; steps 1-2, step 3 through a plug-in back end.
CORE_DIR := $(BUILD)/core
CORE_LIB := $(CORE_DIR)/libskerry.a
CORE_OBJ := $(patsubst %.c,$(CORE_DIR)/%.o,$(CORE_SRC))

.PHONY: all deps demo test check bench benches install install-check clean help \
        nomalloc-check link-cycle-check spdx-check lib tests plan_cli derivative-test FORCE

CLI_TARGETS := $(if $(wildcard tools/plan_cli.c),$(CLI) plan_cli)

##@ Build
all: $(LIB) $(CLI_TARGETS) tests ## build libskerry.a, plan_cli and the test programs (the default)

lib: $(CORE_LIB) ## the OS-free core alone, build/core/libskerry.a: a C compiler, no packages, no root

deps: ## install the Debian packages (as root) and write build/config.mk from pkg-config
	@$(DEPS_INSTALL)
	@$(CONFIG_WRITE)

# Quiet by default (one short line per file); V=1 prints the full commands.
Q := $(if $(V),,@)

$(LIB): $(LIB_OBJ)
	@rm -f $@
	@$(if $(Q),echo "  AR  $@")
	$(Q)ar rcs $@ $^

$(CORE_LIB): $(CORE_OBJ)
	@rm -f $@
	@$(if $(Q),echo "  AR  $@")
	$(Q)ar rcs $@ $^
	@echo "lib: $@ ($(words $(CORE_OBJ)) core objects, -DSKERRY_NO_HOST)"

$(HOST_OBJ): CPPFLAGS += $(HOST_CFLAGS)

$(CORE_DIR)/%.o: %.c
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC  $< (core)")
	$(Q)$(CC) $(ALL_CFLAGS) $(DEPFLAGS) -DSKERRY_NO_HOST -c $< -o $@

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC  $<")
	$(Q)$(CC) $(ALL_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(CLI): $(BUILD)/tools/plan_cli.o $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	@$(if $(Q),echo "  LD  $@")
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $^ $(TOOL_LIBS)

plan_cli: $(CLI) ## plan_cli, linked as ./plan_cli
	ln -sf $(CLI) plan_cli

$(BUILD)/bench_%: $(BUILD)/tools/bench_%.o $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	@$(if $(Q),echo "  LD  $@")
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $^ $(TOOL_LIBS)

tests: $(TESTS) ## build the test programs (build/tests/test_*)
$(BUILD)/tests/%: $(BUILD)/tests/%.o $(TEST_SUP) $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	@$(if $(Q),echo "  LD  $@")
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $^ $(TEST_LIBS)

##@ Use
# ---- demo -------------------------------------------------------------------
DEMO_MAP := maps/stavanger_north_osm_clean.geojson
DEMO_OUT := out/stavanger.svg out/stavanger_plot.svg out/stavanger.csv out/stavanger_traj.geojson out/stavanger.json
demo: $(CLI_TARGETS) ## build the library and plan_cli, plan on the bundled Stavanger map (out/)
	@mkdir -p out
	$(CLI) --map $(DEMO_MAP) --scenario paper --svg out/stavanger.svg --plot out/stavanger_plot.svg \
	  --csv out/stavanger.csv --geojson out/stavanger_traj.geojson --json out/stavanger.json
	@echo "demo: outputs in out/ (stavanger.svg, stavanger_plot.svg, .csv, _traj.geojson, .json)"

##@ Test
# ---- tests ----------------------------------------------------------------
# Every CMocka binary, the heap check on the core objects, and the CLI tests.
test: all nomalloc-check link-cycle-check ## build, then every test: CMocka programs, heap check, CLI tests
	@fail=0; for t in $(TESTS); do echo "== $$t"; ( cd tests && ../$$t ) || fail=1; done; \
	if [ -f tests/cli_test.sh ]; then echo "== tests/cli_test.sh"; bash tests/cli_test.sh $(CLI) || fail=1; fi; \
	if [ $$fail = 0 ]; then echo "make test: all test programs passed"; else echo "make test: FAILED"; exit 1; fi

link-cycle-check: $(LIB_OBJ) ## no link cycle among the library objects (tests/link_cycles.sh over nm)
	@sh tests/link_cycles.sh $(LIB_OBJ)

# No malloc/calloc/realloc/free in the core objects; the Ipopt adapter is the one
# documented exception (Ipopt's C interface owns its heap).
nomalloc-check: $(LIB_OBJ) ## prove the core objects call no malloc/free (nm)
	@bad=0; for o in $(filter-out %/nlp_ipopt.o,$(LIB_OBJ)); do \
	  s=$$(nm -u $$o | grep -E ' (malloc|calloc|realloc|free|strdup|aligned_alloc|posix_memalign)$$'); \
	  if [ -n "$$s" ]; then echo "heap use in $$o: $$s"; bad=1; fi; done; \
	if [ $$bad = 0 ]; then echo "nomalloc-check: no heap calls in $(words $(LIB_OBJ)) core objects (nlp_ipopt.o exempt)"; else exit 1; fi

check: ## the tests again under AddressSanitizer + UBSan (build/asan)
	$(MAKE) BUILD=build/asan OPT="-O1 -g -fno-omit-frame-pointer" \
	  SAN="-fsanitize=address,undefined -fno-sanitize-recover=all" test

# ---- bench ------------------------------------------------------------------
# Each tools/bench_*.c is one benchmark program; make bench builds them optimised and
# runs them in name order from the project root.
bench: ## build the benchmarks -O3 -march=native (build/bench) and run them all
	$(MAKE) BUILD=build/bench OPT="-O3 -march=native -DNDEBUG" benches
	@for b in $(patsubst $(BUILD)/%,build/bench/%,$(BENCHES)); do echo "== $$b"; $$b || exit 1; done
benches: $(BENCHES) ## build the benchmark programs only

##@ Install
# ---- install ------------------------------------------------------------------
# libskerry.a: the core and the host adapters (Ipopt, SuiteSparse, libccd);
# libskerry_posix.a: the POSIX port (skerry_port_posix). skerry.pc puts what the static
# libraries need in Libs/Requires, so `pkg-config --cflags --libs skerry` links as is.
PORT_LIB := $(BUILD)/libskerry_posix.a
$(PORT_LIB): $(PORT_OBJ)
	@rm -f $@
	$(Q)ar rcs $@ $^

SKERRY_VERSION := $(shell sed -n 's/.*SKERRY_VERSION_STRING "\(.*\)"/\1/p' include/skerry.h)
install: $(LIB) $(PORT_LIB) ## PREFIX=/usr/local DESTDIR=: headers, libraries, skerry.pc
	install -d $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 include/*.h $(DESTDIR)$(PREFIX)/include/
	install -m 644 $(LIB) $(PORT_LIB) $(DESTDIR)$(PREFIX)/lib/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(SKERRY_VERSION)|' \
	  -e 's|@LIBS@|$(SS_LIBS) -lm|' tools/skerry.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/skerry.pc

# Installs with PREFIX=$(STAGE) (as a user's `make install PREFIX=/tmp/x`), then builds
# and runs, with nothing but pkg-config's answer, both without and with --static:
# the README's API example (the C block after README.md's "install-check" marker, with
# tests/install/readme_main.c; it plans steps 1-3) and tests/install/use_skerry.c.
STAGE := $(abspath $(BUILD)/stage)
IC_DIR := $(BUILD)/install
IC_PC  := PKG_CONFIG_PATH=$(STAGE)/lib/pkgconfig pkg-config
install-check: ## install into build/stage, build the README example with pkg-config (plain and --static), run it
	@rm -rf $(STAGE) $(IC_DIR); mkdir -p $(IC_DIR)
	$(MAKE) --no-print-directory install PREFIX=$(STAGE) DESTDIR=
	@v=$$($(IC_PC) --modversion skerry); [ "$$v" = "$(SKERRY_VERSION)" ] || \
	  { echo "install-check: skerry.pc says '$$v', skerry.h $(SKERRY_VERSION)" >&2; exit 1; }
	@awk '/<!-- install-check: API example -->/ { m = 1; next } m && /^```c$$/ { f = 1; next } \
	  f && /^```$$/ { exit } f { print }' README.md > $(IC_DIR)/readme_api.c; \
	  [ -s $(IC_DIR)/readme_api.c ] || { echo "install-check: no API example in README.md" >&2; exit 1; }
	@set -e; for form in plain static; do \
	  flags=$$($(IC_PC) --cflags --libs $$([ $$form = static ] && echo --static) skerry); \
	  echo "install-check ($$form): cc ... $$flags"; \
	  $(CC) -std=c99 -Wall -Wextra -Werror -o $(IC_DIR)/readme_$$form $(IC_DIR)/readme_api.c tests/install/readme_main.c $$flags; \
	  $(CC) -std=c99 -Wall -Wextra -Werror -o $(IC_DIR)/use_skerry_$$form tests/install/use_skerry.c $$flags; \
	  $(IC_DIR)/readme_$$form; $(IC_DIR)/use_skerry_$$form; done
	@echo "install-check: passed (pkg-config --cflags --libs skerry, with and without --static)"

# Every source file names its licence in its first lines (docs/licensing.md).
SPDX_FILES = Makefile $(shell find src include tools tests ports .ci -type f \( -name '*.[ch]' -o -name '*.sh' \
               -o -name '*.mk' -o -name '*.awk' -o -name '*.in' -o -name '*.dict' -o -name '*.supp' \
               -o -name '*.ld' -o -path .ci/run \) -not -path 'tests/corpus/*' 2>/dev/null | sort)
spdx-check: ## every source file carries an SPDX-License-Identifier line in its first 3 lines
	@bad=0; for f in $(SPDX_FILES); do head -3 $$f | grep -q 'SPDX-License-Identifier:' || { echo "no SPDX line: $$f"; bad=1; }; done; \
	if [ $$bad = 0 ]; then echo "spdx-check: $(words $(SPDX_FILES)) files tagged"; else exit 1; fi

##@ Other
clean: ## remove build/, out/ and ./plan_cli
	rm -rf build out plan_cli

# `##` comments of every makefile read (`##: name text` documents a generated target) (this one and the fragments below), then the
# .PHONY targets nobody documented, so a new target shows up either way.
help: ## this list
	@awk 'BEGIN { FS = ":[^#]*## " } \
	  /^##@ / { printf "\n%s\n", substr($$0, 5); next } \
	  /^##: / { line = substr($$0, 5); n = index(line, " "); rest = substr(line, n + 1); sub(/^ +/, "", rest); printf "  make %-22s %s\n", substr(line, 1, n - 1), rest; next } \
	  /^[a-zA-Z0-9_.%-]+( [a-zA-Z0-9_.%-]+)*:[^=]*## / { printf "  make %-22s %s\n", $$1, $$2; split($$1, t, " "); for (i in t) doc[t[i]] = 1; next } \
	  /^\.PHONY:/ || cont { line = $$0; sub(/^\.PHONY:/, "", line); cont = (line ~ /\\$$/); sub(/\\$$/, "", line); \
	    n = split(line, t, /[ \t]+/); for (i = 1; i <= n; i++) if (t[i] != "") phony[t[i]] = 1; next } \
	  END { first = 1; for (p in phony) if (!(p in doc) && p != "FORCE" && p !~ /\$$/) { \
	    if (first) { printf "\nOther targets (no description yet)\n"; first = 0 } printf "  make %s\n", p } }' \
	  $(MAKEFILE_LIST)

FORCE:

-include ports/cross.mk
-include tools/extra.mk
-include tools/chart.mk
.SECONDARY:
-include tests/fuzz/fuzz.mk
# header dependencies written by -MMD (absent before the first build)
-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
-include tests/reliability.mk
