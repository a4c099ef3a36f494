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

BENCH_COMMON := bench/bench_clock.c bench/bench_path.c

# the benchmark programs' objects in the plain kind of mk/04-build-kinds.mk (-MMD dependencies)
$(eval $(call objects,bench,plain,bench/,$(BENCH_INC)))

$(BENCH_DARE): $(patsubst bench/%.c,$(OBJ)/bench/%.o,bench/bench_dare.c bench/dare_online.c \
                                                       $(BENCH_COMMON)) $(BENCH_LIBS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS)

$(BENCH_NEAREST): $(patsubst bench/%.c,$(OBJ)/bench/%.o,bench/bench_nearest.c $(BENCH_COMMON)) \
                  $(BENCH_LIBS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS)

BENCH_CAN_PROBE := $(BIN)/bench-can-probe
$(BENCH_CAN_PROBE): $(OBJ)/bench/can_probe.o
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $< -o $@

# built by `make` (all) too, so make test compiles them: a bench that no longer builds shows there,
# not first in `make bench`
BINS += $(BENCH_DARE) $(BENCH_NEAREST) $(BENCH_CAN_PROBE)

.PHONY: bench-cycle-cost bench-nearest bench-table bench-e2e bench-results
bench-cycle-cost: $(BENCH_DARE) $(BENCH_TABLE) $(BUILD)/tables/sedan-lecture.bin $(DEPS_STAMP)
	$(PY) bench/cycle_cost.py $(BENCH_DARE) $(BENCH_VEHICLE) $(BENCH_TABLE) \
	    tables/sedan-lecture.toml $(BUILD)/tables/sedan-lecture.bin

bench-nearest: $(BENCH_NEAREST) $(BENCH_TABLE) $(DEPS_STAMP)
	$(PY) bench/nearest.py $(BENCH_NEAREST) $(BENCH_VEHICLE) $(BENCH_TABLE)

bench-table: $(TABLE_TOOL) $(DEPS_STAMP)
	$(PY) bench/table_error.py $(TABLE_TOOL) tables/sedan-lecture.toml $(BENCH_DIR)/tables

# Needs latctld and vcan-run (the VM, since this kernel has no CAN); when either is missing or
# the run fails, 4-e2e.md says so and `make bench` goes on (figures, not tests).
E2E_CYCLES := 10000
bench-e2e: $(BENCH_CAN_PROBE) $(BENCH_TABLE) $(DEPS_STAMP)
	@mkdir -p $(BENCH_DIR)
	@if [ ! -x $(BIN)/latctld ] || [ ! -x $(BIN)/vcan-run ]; then \
	    $(PY) bench/e2e_vcan.py skipped "build/bin/latctld or build/bin/vcan-run is missing"; \
	elif ! $(PY) bench/e2e_vcan.py frames --cycles $(E2E_CYCLES) --out $(BENCH_DIR)/e2e-frames.bin || \
	     ! $(BIN)/vcan-run --timeout 900 -- $(PY) bench/e2e_vcan.py measure --cycles $(E2E_CYCLES) \
	         --frames $(BENCH_DIR)/e2e-frames.bin --table $(BENCH_TABLE) \
	         --out $(BENCH_DIR)/e2e.json; then \
	    $(PY) bench/e2e_vcan.py skipped "the vcan run failed (see the output of make bench-e2e)"; \
	else \
	    $(PY) bench/e2e_vcan.py report $(BENCH_DIR)/e2e.json; \
	fi

bench-results: $(DEPS_STAMP)
	$(PY) bench/results.py bench/RESULTS.md

BENCHES += bench-cycle-cost bench-nearest bench-table bench-e2e bench-results
HELP_LINES += bench-cycle-cost:cycle-with-table-vs-online-DARE-(ns,-instructions) \
              bench-nearest:nearest-point-search-vs-trajectory-length \
              bench-table:table-bytes-vs-interpolation-error \
              bench-e2e:latctld-on-vcan:rx-stamp-to-STEERING_CMD-latency,-timer-jitter \
              bench-results:join-build/bench/*.md-into-bench/RESULTS.md

# 5: instructions per cycle on the Cortex-M targets (qemu -icount), float vs fixed core; the
# images reuse mk/85-embedded.mk's objects and the test vectors' states.
ARM_COUNT_OBJ_M4F := $(patsubst %.c,$(OBJ)/m4f/%.o,bench/arm_cycle_count.c $(ARM_VECTORS_C) \
                       $(ARM_RT_SRC)) $(M4F_COREQ_OBJ) $(M4F_CORE_OBJ)
ARM_COUNT_OBJ_M0 := $(patsubst %.c,$(OBJ)/m0/%.o,bench/arm_cycle_count.c $(ARM_VECTORS_C) \
                      $(ARM_RT_SRC)) $(M0_COREQ_OBJ) $(M0_CORE_OBJ)
ARM_COUNT_M4F := $(BUILD)/arm/cycles-m4f.elf
ARM_COUNT_M0 := $(BUILD)/arm/cycles-m0.elf

$(ARM_COUNT_M4F): $(ARM_COUNT_OBJ_M4F) platform/cortex-m/rt/mps2-an386.ld platform/cortex-m/rt/sections.ld
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_LDFLAGS) -T platform/cortex-m/rt/mps2-an386.ld $(filter %.o,$^) -o $@ -lm

$(ARM_COUNT_M0): $(ARM_COUNT_OBJ_M0) platform/cortex-m/rt/microbit.ld platform/cortex-m/rt/sections.ld
	@mkdir -p $(@D)
	$(ARM_CC) $(M0_FLAGS) $(ARM_LDFLAGS) -T platform/cortex-m/rt/microbit.ld $(filter %.o,$^) -o $@ -lm

.PHONY: bench-arm
bench-arm: $(ARM_COUNT_M4F) $(ARM_COUNT_M0) $(DEPS_STAMP)
	$(PY) bench/arm_count.py "$(QEMU_ARM) -icount shift=0" $(ARM_COUNT_M4F) $(ARM_COUNT_M0)

BENCHES := $(filter-out bench-results,$(BENCHES)) bench-arm bench-results
HELP_LINES += bench-arm:instructions-per-cycle-on-Cortex-M4F-and-M0-(qemu--icount)
