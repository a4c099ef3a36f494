# Fuzzing (libFuzzer + ASan + UBSan, clang): tests/fuzz/fuzz_*.c, seed corpora committed in
# tests/fuzz/corpus/<target>/. Each target compiles the sources it exercises itself, so the
# sanitizers instrument all of them.
#   make fuzz                     every target for FUZZ_SECONDS (default 300) each
#   test-fuzz (in make test)      every target for FUZZ_TEST_SECONDS (default 20) each
# New inputs a run finds go to $(BUILD)/fuzz/<target>/corpus (the committed seeds stay as they are);
# a crash leaves its input in $(BUILD)/fuzz/<target>/ and fails the target.

FUZZ_CC := clang
FUZZ_FLAGS := -std=c11 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
              -D_DEFAULT_SOURCE -Wall -Wextra -Werror -Wno-float-equal -Itests/fuzz
FUZZ_SECONDS ?= 300
FUZZ_TEST_SECONDS ?= 20
FUZZ_DIR := $(BUILD)/fuzz
FUZZ_TARGETS := fuzz_can_rx fuzz_traj_shm fuzz_table fuzz_vehicle_file fuzz_core_cycle \
                fuzz_app_cycle

FUZZ_APP_SRC := firmware/app/frame_rx.c firmware/app/inputs.c firmware/app/fault_bits.c
fuzz_can_rx_SRC := $(CAN_SRC) $(CAN_GEN_SRC) $(FUZZ_APP_SRC)
fuzz_can_rx_INC := $(CAN_INC) $(CORE_INC) $(APP_INC)
fuzz_traj_shm_SRC := $(SHM_SRC)
fuzz_traj_shm_INC := $(SHM_INC) $(CORE_INC)
fuzz_table_SRC := $(CORE_SRC)
fuzz_table_INC := $(CORE_INC)
fuzz_vehicle_file_SRC := firmware/config/vehicle_file.c $(CORE_SRC)
fuzz_vehicle_file_INC := $(CORE_INC) -Ifirmware/config -Iplatform/linux/config
fuzz_core_cycle_SRC := $(CORE_SRC) $(FLASH_BUILTIN_OBJ)
fuzz_core_cycle_INC := $(CORE_INC) -Ifirmware/flash
# the whole app cycle (engage, override, EPS, actuator monitor, envelope) on a hostile bus; it
# reads tables/sedan.toml and build/tables/sedan.bin at start
fuzz_app_cycle_SRC := $(APP_SRC) $(CAN_SRC) $(CAN_GEN_SRC) $(CORE_SRC) firmware/config/vehicle_file.c platform/linux/config/vehicle_file_load.c
fuzz_app_cycle_INC := $(APP_INC) $(CONFIG_INC) $(CAN_INC) $(CORE_INC)

.SECONDEXPANSION:
$(FUZZ_DIR)/bin/%: tests/fuzz/%.c tests/fuzz/fuzz_check.h $$(%_SRC) $(CAN_GEN_HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) $($*_INC) $< $($*_SRC) -lm -o $@

FUZZ_BINS := $(addprefix $(FUZZ_DIR)/bin/,$(FUZZ_TARGETS))

# Run every target for $(1) seconds on a fresh copy of its seeds; print executions per target.
define fuzz_run
	@set -e; for t in $(FUZZ_TARGETS); do \
	    mkdir -p $(FUZZ_DIR)/$$t/corpus; cp -n tests/fuzz/corpus/$$t/* $(FUZZ_DIR)/$$t/corpus/ 2>/dev/null || true; \
	    $(FUZZ_DIR)/bin/$$t -max_total_time=$(1) -print_final_stats=1 -rss_limit_mb=2048 \
	        -artifact_prefix=$(FUZZ_DIR)/$$t/ $(FUZZ_DIR)/$$t/corpus > $(FUZZ_DIR)/$$t/run.log 2>&1 \
	        || { tail -40 $(FUZZ_DIR)/$$t/run.log; echo "fuzz: $$t FAILED (input in $(FUZZ_DIR)/$$t/)"; exit 1; }; \
	    printf 'fuzz: %-20s %12s executions in %s s, %s corpus inputs, no invariant broken\n' $$t \
	        "$$(sed -n 's/^stat::number_of_executed_units: *//p' $(FUZZ_DIR)/$$t/run.log)" $(1) \
	        "$$(ls $(FUZZ_DIR)/$$t/corpus | wc -l)"; \
	done
endef

.PHONY: fuzz test-fuzz fuzz-bins
fuzz-bins: $(FUZZ_BINS)
fuzz: $(FUZZ_BINS) $(BUILD)/tables/sedan.bin
	$(call fuzz_run,$(FUZZ_SECONDS))
test-fuzz: $(FUZZ_BINS) $(BUILD)/tables/sedan.bin
	$(call fuzz_run,$(FUZZ_TEST_SECONDS))

TESTS += test-fuzz
HELP_LINES += fuzz:libFuzzer-targets-for-FUZZ_SECONDS-each test-fuzz:the-same-for-20-s-each
