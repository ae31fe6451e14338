# SPDX-License-Identifier: BSD-3-Clause
# Robustness tooling (docs/design.md §9, tests): libFuzzer targets and valgrind.
# Included by the top-level Makefile. None of this runs in `make test`; the corpus
# the fuzzers found is replayed by tests/test_corpus.c (and tests/test_map_text.c).
#
# make fuzz-deps          clang-14 and its libFuzzer runtime (Debian, as root)
# make fuzz               build the four targets with ASan+UBSan+libFuzzer and run each
#                         for FUZZ_SECONDS (default 60) on one core
# make fuzz-map_text      one target only (also fuzz-map_geom, fuzz-geojson, fuzz-vessel)
# make fuzz-replay        run every target once over tests/corpus/ (no fuzzing)
# make valgrind           the test programs and plan_cli on the headline scenario under
#                         valgrind --leak-check=full --error-exitcode=1
#
# Targets (tests/fuzz/fuzz_*.c): map_text (bytes -> skerry_load_map_text, then a
# steps=2 plan derived from the bytes), map_geom (bytes -> a well-formed text map of
# small-integer rings, so the geometry and the roadmaps get the attention; run it
# with SKERRY_FUZZ_DUMP=x.map to get the text of a crashing input), geojson (bytes ->
# geojson_load -> skerry_set_map, then the same plan), vessel (bytes -> skerry_vessel_parse, then a
# steps=2 plan with that vessel on a synthetic map). Working corpora and crash
# artifacts go to build/fuzz/; minimise a crash with
#   build/fuzz/fuzz_<t> -minimize_crash=1 -runs=20000 build/fuzz/artifacts/<file>
# then copy it into tests/corpus/ under a name saying what it is (tests/test_corpus.c
# explains the naming).

FUZZ_CC      ?= clang-14
FUZZ_SECONDS ?= 60
FUZZ_MAXLEN  ?= 4096
# FUZZ_STRICT=1: also treat the open findings as crashes (SKERRY_E_ARG from a plan
# with valid settings, SKERRY_E_NOMEM in a pool of skerry_memsize(); see
# tests/fuzz/fuzz_common.h), built separately in build/fuzz-strict
FUZZ_STRICT  ?= 0
FUZZ_DIR     := $(if $(filter 1,$(FUZZ_STRICT)),build/fuzz-strict,build/fuzz)
FUZZ_NAMES   := map_text map_geom geojson vessel
FUZZ_PKGS    := clang-14 libclang-rt-14-dev
FUZZ_SAN     := -fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all \
                $(if $(filter 1,$(FUZZ_STRICT)),-DFZ_STRICT)
FUZZ_OBJS    := $(patsubst %,$(BUILD)/tests/fuzz/fuzz_%.o,$(FUZZ_NAMES))

.PHONY: fuzz fuzz-deps fuzz-build fuzz-bins fuzz-replay valgrind $(FUZZ_NAMES:%=fuzz-%)

##@ Robustness (tests/fuzz/fuzz.mk)
fuzz-deps: ## install clang-14 and its libFuzzer runtime (as root)
	@if dpkg -s $(FUZZ_PKGS) >/dev/null 2>&1; then echo "fuzz-deps: $(FUZZ_PKGS) present"; \
	else if [ "$$(id -u)" != 0 ]; then echo "fuzz-deps: run as root (or install: $(FUZZ_PKGS))" >&2; exit 1; fi; \
	  apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(FUZZ_PKGS); fi

# The whole library and the tools objects again, with clang, the sanitizers and
# libFuzzer's coverage instrumentation, in build/fuzz (a separate BUILD tree).
fuzz-build: fuzz-deps deps ## the library and tools with clang, ASan+UBSan and libFuzzer (build/fuzz)
	$(MAKE) BUILD=$(FUZZ_DIR) CC=$(FUZZ_CC) OPT="-O1 -g -fno-omit-frame-pointer" \
	  SAN="$(FUZZ_SAN)" fuzz-bins

fuzz-bins: $(patsubst %,$(BUILD)/fuzz_%,$(FUZZ_NAMES)) ## the fuzz programs in $(BUILD) (called by fuzz-build)

$(FUZZ_OBJS): tests/fuzz/fuzz_common.h

$(BUILD)/fuzz_%: $(BUILD)/tests/fuzz/fuzz_%.o $(TOOL_OBJ) $(PORT_OBJ) $(LIB)
	$(CC) $(ALL_CFLAGS) -fsanitize=fuzzer -o $@ $^ $(TOOL_LIBS)

# Seeds per target: the corpus files of its kind (by extension) and the dictionary.
FUZZ_SEEDS_map_text := $(wildcard tests/corpus/*.map)
FUZZ_SEEDS_geojson  := $(wildcard tests/corpus/*.geojson)
FUZZ_SEEDS_vessel   := $(wildcard tests/corpus/*.vessel)

fuzz: fuzz-build ## every fuzz target for FUZZ_SECONDS (default 60) on one core
	@for t in $(FUZZ_NAMES); do $(MAKE) --no-print-directory fuzz-run-$$t || exit 1; done

##: fuzz-NAME  one fuzz target: fuzz-map_text, fuzz-map_geom, fuzz-geojson, fuzz-vessel
$(FUZZ_NAMES:%=fuzz-%): fuzz-%: fuzz-build
	@$(MAKE) --no-print-directory fuzz-run-$*

# One target: fresh seeds copied into its working corpus, then fuzz on one core.
fuzz-run-%:
	@mkdir -p $(FUZZ_DIR)/corpus_$* $(FUZZ_DIR)/artifacts
	@for f in $(FUZZ_SEEDS_$*); do cp -f $$f $(FUZZ_DIR)/corpus_$*/seed_$$(basename $$f); done
	@echo "== fuzz_$* for $(FUZZ_SECONDS) s"
	$(FUZZ_DIR)/fuzz_$* -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	  -max_len=$(FUZZ_MAXLEN) -print_final_stats=1 $(if $(wildcard tests/fuzz/$*.dict),-dict=tests/fuzz/$*.dict) \
	  -artifact_prefix=$(FUZZ_DIR)/artifacts/$*- $(FUZZ_DIR)/corpus_$*

# Every target once over every corpus file of its kind (a reproducer check without
# fuzzing; tests/test_corpus.c does the same in `make test`).
fuzz-replay: fuzz-build ## every fuzz target once over tests/corpus/ (no fuzzing)
	@for t in $(FUZZ_NAMES); do case $$t in map_text) ext=map;; map_geom) continue;; *) ext=$$t;; esac; \
	  files=$$(ls tests/corpus/*.$$ext 2>/dev/null); [ -n "$$files" ] || continue; \
	  echo "== fuzz_$$t over tests/corpus/*.$$ext"; \
	  $(FUZZ_DIR)/fuzz_$$t -runs=1 $$files >/dev/null 2>$(FUZZ_DIR)/replay_$$t.log \
	    || { cat $(FUZZ_DIR)/replay_$$t.log; exit 1; }; done; echo "fuzz-replay: no crash"

# ---- valgrind ----------------------------------------------------------------------
# Every test program (run from tests/ like make test) and plan_cli on the headline
# scenario. VALGRIND_SKIP: test programs too slow under valgrind (> 60 s each,
# measured, see tests/fuzz/README.md); override with VALGRIND_SKIP= to run them all.
VALGRIND       ?= valgrind
VALGRIND_FLAGS ?= --error-exitcode=1 --leak-check=full \
                  --suppressions=$(CURDIR)/tests/fuzz/valgrind.supp --quiet
VALGRIND_SKIP  ?= test_corridor test_delaunay test_edge_index test_planner test_voronoi
# a test program still running after this many seconds is stopped and reported
VALGRIND_TIMEOUT ?= 900
# VALGRIND_ONLY="test_a test_b": just those (and plan_cli unless VALGRIND_CLI=0)
VALGRIND_ONLY  ?=
VALGRIND_CLI   ?= 1
VALGRIND_TESTS := $(if $(VALGRIND_ONLY),$(VALGRIND_ONLY:%=$(BUILD)/tests/%),$(filter-out $(VALGRIND_SKIP:%=$(BUILD)/tests/%),$(TESTS)))

valgrind: deps all ## the test programs and plan_cli under valgrind --leak-check=full
	@mkdir -p $(BUILD)/valgrind; fail=0; \
	for t in $(VALGRIND_TESTS); do n=$$(basename $$t); s0=$$(date +%s); \
	  ( cd tests && timeout $(VALGRIND_TIMEOUT) $(VALGRIND) $(VALGRIND_FLAGS) --log-file=../$(BUILD)/valgrind/$$n.log ../$$t ) \
	    >$(BUILD)/valgrind/$$n.out 2>&1; rc=$$?; s1=$$(date +%s); \
	  if [ $$rc = 0 ]; then echo "valgrind: $$n ok ($$((s1 - s0)) s)"; \
	  elif [ $$rc = 124 ]; then echo "valgrind: $$n TIMEOUT (> $(VALGRIND_TIMEOUT) s)"; fail=1; \
	  else echo "valgrind: $$n FAILED (exit $$rc, $$((s1 - s0)) s): $(BUILD)/valgrind/$$n.log"; \
	    tail -n 30 $(BUILD)/valgrind/$$n.log; fail=1; fi; done; \
	for t in $(VALGRIND_SKIP); do echo "valgrind: $$t skipped (VALGRIND_SKIP)"; done; \
	if [ "$(VALGRIND_CLI)" = 1 ]; then \
	s0=$$(date +%s); $(VALGRIND) $(VALGRIND_FLAGS) --log-file=$(BUILD)/valgrind/plan_cli.log \
	  $(CLI) --map $(DEMO_MAP) --scenario paper --budget 0 --json $(BUILD)/valgrind/paper.json \
	  --svg $(BUILD)/valgrind/paper.svg --plot $(BUILD)/valgrind/paper_plot.svg --csv $(BUILD)/valgrind/paper.csv \
	  --geojson $(BUILD)/valgrind/paper.geojson >$(BUILD)/valgrind/plan_cli.out 2>&1; \
	rc=$$?; s1=$$(date +%s); \
	if [ $$rc = 0 ]; then echo "valgrind: plan_cli paper ok ($$((s1 - s0)) s)"; \
	else echo "valgrind: plan_cli paper FAILED (exit $$rc): $(BUILD)/valgrind/plan_cli.log"; \
	  tail -n 30 $(BUILD)/valgrind/plan_cli.log; fail=1; fi; \
	fi; \
	if [ $$fail = 0 ]; then echo "make valgrind: clean"; else echo "make valgrind: FAILED"; exit 1; fi
