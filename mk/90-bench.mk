# mk/90-bench.mk — `make bench`: figures, not tests (bench/). Each benchmark prints its table and
# keeps it in build/bench/N-name.md; bench-results joins them into bench/RESULTS.md with the
# machine and the date. Variants of one figure are measured side by side in one run.
#   bench-cycle-cost  1: cycle with the table vs online DARE (Apollo-style) vs DARE to convergence
#   bench-nearest     2: nearest-point search vs trajectory length, windowed vs full
#   bench-table       3: table bytes vs interpolation error (scipy), the lecture's 5000 rows too
#   bench-e2e         4: vcan end-to-end latency and timer jitter (latctld inside vcan-run)

BENCH_DIR := $(BUILD)/bench
BENCH_VEHICLE := tables/sedan.toml
BENCH_TABLE := $(BUILD)/tables/sedan.bin
BENCH_INC = $(CORE_INC) $(COREQ_INC) $(CONFIG_INC) $(FLASH_INC)
BENCH_LIBS = $(COREQ_LIB) $(CONFIG_LIB) $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) $(CORE_LIB)
BENCH_DARE := $(BIN)/bench-dare
BENCH_NEAREST := $(BIN)/bench-nearest

$(BENCH_DARE): bench/bench_dare.c bench/dare_online.c bench/bench_clock.c bench/dare_online.h \
               bench/bench_clock.h $(BENCH_LIBS) $(COREQ_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(BENCH_INC) $(filter %.c,$^) $(BENCH_LIBS) -o $@ $(LDLIBS)

$(BENCH_NEAREST): bench/bench_nearest.c bench/bench_clock.c bench/bench_clock.h $(BENCH_LIBS) \
                  $(COREQ_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(BENCH_INC) $(filter %.c,$^) $(BENCH_LIBS) -o $@ $(LDLIBS)

.PHONY: bench-cycle-cost bench-nearest bench-table bench-e2e bench-results
bench-cycle-cost: $(BENCH_DARE) $(BENCH_TABLE) $(DEPS_STAMP)
	$(PY) bench/cycle_cost.py $(BENCH_DARE) $(BENCH_VEHICLE) $(BENCH_TABLE)

bench-nearest: $(BENCH_NEAREST) $(BENCH_TABLE) $(DEPS_STAMP)
	$(PY) bench/nearest.py $(BENCH_NEAREST) $(BENCH_VEHICLE) $(BENCH_TABLE)

bench-table: $(TABLE_TOOL) $(DEPS_STAMP)
	$(PY) bench/table_error.py $(TABLE_TOOL) tables/sedan-lecture.toml $(BENCH_DIR)/tables

bench-results: $(DEPS_STAMP)
	$(PY) bench/results.py bench/RESULTS.md

BENCHES += bench-cycle-cost bench-nearest bench-table bench-results
HELP_LINES += bench-cycle-cost:cycle-with-table-vs-online-DARE-(ns,-instructions) \
              bench-nearest:nearest-point-search-vs-trajectory-length \
              bench-table:table-bytes-vs-interpolation-error \
              bench-results:join-build/bench/*.md-into-bench/RESULTS.md
