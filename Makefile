# skerry — plain Makefile. `make help` lists the targets.
#
# Layout: src/ the portable core (libskerry.a), ports/ the port layer, tools/ plan_cli
# and friends, tests/ CMocka tests, maps/ real coastline maps.

CC      ?= cc
BUILD   ?= build
OPT     ?= -O2 -g
STD     := -std=c99 -Wall -Wextra -pedantic -Werror
SAN     ?=
PREFIX  ?= /usr/local
DESTDIR ?=

DEB_PKGS := coinor-libipopt-dev libsuitesparse-dev libccd-dev libcmocka-dev pkg-config \
            libcjson-dev librsvg2-bin

IPOPT_CFLAGS := $(shell pkg-config --cflags ipopt 2>/dev/null)
IPOPT_LIBS   := $(shell pkg-config --libs ipopt 2>/dev/null)
CCD_LIBS     := $(shell pkg-config --libs ccd 2>/dev/null || echo -lccd)
SS_CFLAGS    := -I/usr/include/suitesparse
SS_LIBS      := -lldl -lamd -lsuitesparseconfig
HOST_LIBS    := $(IPOPT_LIBS) $(CCD_LIBS) $(SS_LIBS) -lm

# Core files that need a host library (Ipopt, SuiteSparse, libccd): left out of the
# bare-metal build, which defines SKERRY_NO_HOST instead.
HOST_SRC := $(wildcard src/nlp_ipopt.c src/project.c src/verify.c)
CORE_SRC := $(filter-out $(HOST_SRC),$(wildcard src/*.c))
LIB_SRC  := $(CORE_SRC) $(HOST_SRC)
TOOL_MAINS := tools/plan_cli.c $(wildcard tools/bench_*.c)
TOOL_SRC := $(filter-out $(TOOL_MAINS),$(wildcard tools/*.c))
TEST_SRC := $(wildcard tests/test_*.c)
TEST_SUP := $(patsubst %.c,$(BUILD)/%.o,$(wildcard tests/support/*.c))
BENCH_SRC := $(wildcard tools/bench_*.c)
BENCHES  := $(patsubst tools/%.c,$(BUILD)/%,$(BENCH_SRC))
TESTS    := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRC))

CPPFLAGS += -Iinclude -Isrc -Itools
ALL_CFLAGS = $(STD) $(OPT) $(SAN) $(CPPFLAGS) $(CFLAGS)

LIB     := $(BUILD)/libskerry.a
LIB_OBJ := $(patsubst %.c,$(BUILD)/%.o,$(LIB_SRC))
PORT_OBJ := $(BUILD)/ports/posix/port_posix.o
TOOL_OBJ := $(patsubst %.c,$(BUILD)/%.o,$(TOOL_SRC))
CLI     := $(BUILD)/plan_cli
TOOL_LIBS := -lcjson $(HOST_LIBS)
TEST_LIBS := -lcmocka $(TOOL_LIBS)

.PHONY: all deps demo test check bench install install-check clean help nomalloc-check lib tests \
        derivative-test cross-cortex-m cross-aarch64

CLI_TARGETS := $(if $(wildcard tools/plan_cli.c),$(CLI) plan_cli)
all: $(LIB) $(CLI_TARGETS) tests

help:
	@echo "make deps       install the Debian packages skerry needs (as root)"
	@echo "make            build libskerry.a, plan_cli and the tests"
	@echo "make demo       deps + build + plan on the bundled Stavanger map (out/)"
	@echo "make test       deps + build + every test"
	@echo "make check      the tests again under AddressSanitizer + UBSan"
	@echo "make bench      optimised build + benchmark tables"
	@echo "make install    PREFIX=/usr/local DESTDIR= headers, library, skerry.pc"
	@echo "make derivative-test   Ipopt's derivative checker on the headline scenario"
	@echo "make cross-cortex-m / cross-aarch64   cross builds of the core"

# ---- dependencies ---------------------------------------------------------
deps: $(BUILD)/.deps
$(BUILD)/.deps:
	@mkdir -p $(BUILD)
	@missing=; for p in $(DEB_PKGS); do \
	  dpkg-query -W -f='$${db:Status-Abbrev}' $$p 2>/dev/null | grep -q '^ii' || missing="$$missing $$p"; done; \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; \
	else echo "deps: installing$$missing"; \
	  if [ "$$(id -u)" != 0 ]; then echo "deps: run as root (or install: $(DEB_PKGS))" >&2; exit 1; fi; \
	  apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(DEB_PKGS); fi
	@touch $@

# ---- build ----------------------------------------------------------------
lib: $(LIB)
$(LIB): $(LIB_OBJ)
	@rm -f $@
	@$(if $(Q),echo "  AR  $@")
	$(Q)ar rcs $@ $^

$(BUILD)/src/nlp_ipopt.o: CPPFLAGS += $(IPOPT_CFLAGS)
$(BUILD)/src/project.o: CPPFLAGS += $(SS_CFLAGS)

# Quiet by default (one short line per file); V=1 prints the full commands.
Q := $(if $(V),,@)

$(BUILD)/%.o: %.c $(wildcard include/*.h src/*.h tools/*.h) | $(BUILD)/.deps
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC  $<")
	$(Q)$(CC) $(ALL_CFLAGS) -c $< -o $@

$(CLI): $(BUILD)/tools/plan_cli.o $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	@$(if $(Q),echo "  LD  $@")
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $^ $(TOOL_LIBS)

plan_cli: $(CLI)
	ln -sf $(CLI) plan_cli

$(BUILD)/bench_%: $(BUILD)/tools/bench_%.o $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	@$(if $(Q),echo "  LD  $@")
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $^ $(TOOL_LIBS)

tests: $(TESTS)
$(BUILD)/tests/%: $(BUILD)/tests/%.o $(TEST_SUP) $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	@$(if $(Q),echo "  LD  $@")
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $^ $(TEST_LIBS)

# ---- tests ----------------------------------------------------------------
# Every CMocka binary, the heap check on the core objects, and the CLI tests.
test: deps all nomalloc-check
	@fail=0; for t in $(TESTS); do echo "== $$t"; ( cd tests && ../$$t ) || fail=1; done; \
	if [ -f tests/cli_test.sh ]; then echo "== tests/cli_test.sh"; bash tests/cli_test.sh $(CLI) || fail=1; fi; \
	if [ $$fail = 0 ]; then echo "make test: all test programs passed"; else echo "make test: FAILED"; exit 1; fi

# No malloc/calloc/realloc/free in the core objects; the Ipopt adapter is the one
# documented exception (Ipopt's C interface owns its heap).
nomalloc-check: $(LIB_OBJ)
	@bad=0; for o in $(filter-out %/nlp_ipopt.o,$(LIB_OBJ)); do \
	  s=$$(nm -u $$o | grep -E ' (malloc|calloc|realloc|free|strdup|aligned_alloc|posix_memalign)$$'); \
	  if [ -n "$$s" ]; then echo "heap use in $$o: $$s"; bad=1; fi; done; \
	if [ $$bad = 0 ]; then echo "nomalloc-check: no heap calls in $(words $(LIB_OBJ)) core objects (nlp_ipopt.o exempt)"; else exit 1; fi

check: deps
	$(MAKE) BUILD=build/asan OPT="-O1 -g -fno-omit-frame-pointer" \
	  SAN="-fsanitize=address,undefined -fno-sanitize-recover=all" test

# ---- demo -------------------------------------------------------------------
DEMO_MAP := maps/stavanger_north_osm_clean.geojson
demo: deps all
	@mkdir -p out
	$(CLI) --map $(DEMO_MAP) --scenario paper --svg out/stavanger.svg --plot out/stavanger_plot.svg \
	  --csv out/stavanger.csv --geojson out/stavanger_traj.geojson --json out/stavanger.json
	@echo "demo: outputs in out/ (stavanger.svg, stavanger_plot.svg, .csv, _traj.geojson, .json)"

# ---- bench ------------------------------------------------------------------
# Each tools/bench_*.c is one benchmark program; make bench builds them optimised and
# runs them in name order from the project root.
bench: deps
	$(MAKE) BUILD=build/bench OPT="-O3 -march=native -DNDEBUG" benches
	@for b in $(patsubst $(BUILD)/%,build/bench/%,$(BENCHES)); do echo "== $$b"; $$b || exit 1; done
benches: $(BENCHES)

# ---- install ------------------------------------------------------------------
# libskerry.a is the OS-free core; libskerry_posix.a the POSIX port (skerry_port_posix).
PORT_LIB := $(BUILD)/libskerry_posix.a
$(PORT_LIB): $(PORT_OBJ)
	@rm -f $@
	$(Q)ar rcs $@ $^

install: $(LIB) $(PORT_LIB)
	install -d $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 include/*.h $(DESTDIR)$(PREFIX)/include/
	install -m 644 $(LIB) $(PORT_LIB) $(DESTDIR)$(PREFIX)/lib/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(shell sed -n 's/.*SKERRY_VERSION_STRING "\(.*\)"/\1/p' include/skerry.h)|' \
	  -e 's|@LIBS@|$(SS_LIBS) -lm|' tools/skerry.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/skerry.pc

# Installs into a staging folder and builds tests/install/use_skerry.c with pkg-config.
STAGE := $(abspath $(BUILD)/stage)
install-check: deps
	@rm -rf $(STAGE)
	$(MAKE) --no-print-directory install DESTDIR=$(STAGE) PREFIX=/usr/local
	$(CC) -std=c99 -Wall -Werror tests/install/use_skerry.c -o $(BUILD)/use_skerry \
	  $$(PKG_CONFIG_SYSROOT_DIR=$(STAGE) PKG_CONFIG_PATH=$(STAGE)/usr/local/lib/pkgconfig \
	     pkg-config --cflags --libs --static skerry)
	$(BUILD)/use_skerry

clean:
	rm -rf build out plan_cli

-include ports/cross.mk
-include tools/extra.mk
-include tools/chart.mk
.SECONDARY:
-include tests/fuzz/fuzz.mk
