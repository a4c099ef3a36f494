# mk/95-verify.mk — safety-grade verification: MISRA C:2012, clang-tidy, coverage, mutation.
#   test-misra      cppcheck's MISRA C:2012 addon over the portable firmware; every finding is
#                   fixed or covered by tests/verify/misra-deviations.txt (rule, place, reason),
#                   and a deviation that covers nothing any more fails too (stale)
#   test-tidy       clang-tidy (bugprone-*, cert-*: .clang-tidy) over firmware/, the same way
#                   against tests/verify/tidy-suppressions.txt
#   test-coverage   gcov build of a copy of the tree (build/coverage/tree), the unit, Python and
#                   VM suites of COVERAGE_SUITES run in it, merged by gcovr, gated per folder by
#                   host_tools/verify/coverage_gate.py; COVERAGE_GATE=0 reports without failing
#   coverage-report the HTML report of the last run: build/coverage/html/index.html
#   mutation        every mutant of the safety-path C files (host_tools/verify/mutate.py)
#   test-mutation   a seeded sample of them (MUTATION_SAMPLE); fails below 95 % killed or on an
#                   unlisted survivor; MUTATION_GATE=0 reports without failing
# Reports: build/verify/{misra,tidy}.txt, build/coverage/, build/mutation/.
#
# Every folder list of this fragment is in the block below and nowhere else (the scripts take
# them as arguments), so moving a folder is a one-line change here.
VERIFY_SAFETY_DIRS  := firmware/core firmware/core_q firmware/can firmware/app firmware/safety
VERIFY_SAFETY_FILES := firmware/flash/flash_slots.c
# MISRA-checked: the portable folders and the Linux platform's libraries (all but the daemon)
VERIFY_PORTABLE_DIRS := $(VERIFY_SAFETY_DIRS) firmware/config firmware/flash platform/linux/shm \
                        platform/linux/telemetry platform/linux/flash platform/linux/config
VERIFY_HOST_DIRS    := platform/linux/daemon
VERIFY_FIRMWARE_ROOT := firmware
VERIFY_PLATFORM_ROOT := platform
# every folder under these meets a coverage gate (platform/cortex-m runs only on the Cortex-M
# targets, under qemu: no gcov there)
VERIFY_COVERAGE_ROOTS := $(VERIFY_FIRMWARE_ROOT) $(VERIFY_PLATFORM_ROOT)/linux
VERIFY_GEN_SRC      := $(GEN)/latctl.c

VERIFY_DIR := $(BUILD)/verify
VERIFY_TOOLS := host_tools/verify
VERIFY_DATA := tests/verify
VERIFY_EXISTING_DIRS = $(wildcard $(VERIFY_PORTABLE_DIRS) $(VERIFY_HOST_DIRS))
VERIFY_INC = $(VERIFY_EXISTING_DIRS) $(GEN) $(GEN)/lcm
VERIFY_DEFINES := _DEFAULT_SOURCE __GNUC__

# ---- MISRA C:2012 (cppcheck's addon; Debian ships no rule texts: rule numbers only) ----------
MISRA_SRC = $(sort $(wildcard $(addsuffix /*.c,$(VERIFY_PORTABLE_DIRS)))) $(VERIFY_GEN_SRC)
MISRA_DEVIATIONS := $(VERIFY_DATA)/misra-deviations.txt

.PHONY: test-misra test-tidy
test-misra: $(CAN_GEN_SRC) $(CAN_GEN_HDRS) $(LCM_GEN_C)
	nice -n 10 python3 $(VERIFY_TOOLS)/static_gate.py misra --deviations $(MISRA_DEVIATIONS) \
	    --report $(VERIFY_DIR)/misra.txt $(addprefix -I ,$(VERIFY_INC)) \
	    -D __GNUC__ -- $(MISRA_SRC)

# ---- clang-tidy --------------------------------------------------------------------------------
TIDY_SRC = $(sort $(wildcard $(addsuffix /*.c,$(VERIFY_PORTABLE_DIRS) $(VERIFY_HOST_DIRS))))
TIDY_SUPPRESSIONS := $(VERIFY_DATA)/tidy-suppressions.txt

test-tidy: $(CAN_GEN_SRC) $(CAN_GEN_HDRS) $(LCM_GEN_C) .clang-tidy
	nice -n 10 python3 $(VERIFY_TOOLS)/static_gate.py tidy --deviations $(TIDY_SUPPRESSIONS) \
	    --report $(VERIFY_DIR)/tidy.txt --header-filter='^($(CURDIR)/)?($(VERIFY_FIRMWARE_ROOT)|$(VERIFY_PLATFORM_ROOT))/' \
	    $(addprefix -I ,$(VERIFY_INC)) -D _DEFAULT_SOURCE --jobs 2 -- $(TIDY_SRC)

TESTS += test-misra test-tidy
HELP_LINES += test-misra:MISRA-C:2012-(cppcheck)-against-the-committed-deviation-list-in-tests/verify \
              test-tidy:clang-tidy-bugprone+cert-against-the-committed-suppression-list-in-tests/verify

# ---- coverage (gcov + gcovr) ------------------------------------------------------------------
# A copy of the tree (tracked and new files, as they are now) is built with --coverage at -O0 and
# every suite of COVERAGE_SUITES runs in it unchanged: the Python tests find their programs under
# the copy's build/, and latctld inside the VM writes its .gcda files straight into the copy (the
# VM mounts the host's root over 9p at the same paths, so no GCOV_PREFIX is needed). A suite that
# fails is named and fails the target, after the report is written. Suites that start a VM take
# /tmp/latctl-vm.lock (one VM at a time on this machine). PYTHONPATH points every suite at the
# copy's own latctl package; the VM's kernel cache is the checkout's (VCAN_RUN_CACHE).
COVERAGE_DIR := $(BUILD)/coverage
COVERAGE_TREE := $(COVERAGE_DIR)/tree
COVERAGE_GATE ?= 1
# interim per-folder floors below the gate (a ratchet, see host_tools/verify/coverage_gate.py)
COVERAGE_FLOORS := $(VERIFY_DATA)/coverage-floors.txt
COVERAGE_SUITES ?= test-unit-core test-unit-core-q test-unit-config test-unit-can test-unit-app \
                   test-unit-daemon test-unit-flash test-unit-telemetry test-python test-hil \
                   test-hil-flash test-replay
COVERAGE_VM_SUITES := test-python test-hil test-hil-flash test-replay test-vcan test-robustness
COVERAGE_VM_LOCK := flock /tmp/latctl-vm.lock
COVERAGE_CFLAGS := $(filter-out -O2,$(CFLAGS)) -O0 --coverage
COVERAGE_CXXFLAGS := $(CXXFLAGS) --coverage
# LDLIBS too: a link that takes no CFLAGS (the simulator's shared library) still needs libgcov.
# No sanitizers in the copy: their checks are branches of their own that gcov would count against
# the code (the sanitizer builds run in make test's own -asan suites).
COVERAGE_MAKE = env PYTHONPATH=$(CURDIR)/$(COVERAGE_TREE)/host_tools/python \
                VCAN_RUN_CACHE=$${VCAN_RUN_CACHE:-$(CURDIR)/.cache/vcan-vm} $(MAKE) --no-print-directory \
                -C $(COVERAGE_TREE) CFLAGS='$(COVERAGE_CFLAGS)' CXXFLAGS='$(COVERAGE_CXXFLAGS)' \
                LDLIBS='$(LDLIBS) --coverage' SAN_FLAGS= UNIT_SAN_FLAGS= UNIT_UBSAN_FLAGS= UBSAN_FLAGS=
GCOVR := gcovr
GCOVR_FLAGS = --root $(CURDIR)/$(COVERAGE_TREE) \
              $(foreach r,$(VERIFY_COVERAGE_ROOTS),--filter $(CURDIR)/$(COVERAGE_TREE)/$(r)/) \
              --exclude-unreachable-branches --exclude-throw-branches
# (no -j: gcovr 5.2 waits forever when a gcov call fails in one of its worker threads)

.PHONY: coverage-tree coverage-run coverage-gate test-coverage coverage-report
coverage-tree:
	@rm -rf $(COVERAGE_TREE) && mkdir -p $(COVERAGE_TREE)/$(BUILD)
	@git ls-files -co --exclude-standard -z | tar --null --ignore-failed-read -T - -cf - 2>/dev/null \
	    | tar -x -C $(COVERAGE_TREE)
	@ln -sfn $(CURDIR)/$(VENV) $(COVERAGE_TREE)/$(VENV)
	@touch $(COVERAGE_TREE)/$(DEPS_STAMP)

coverage-run: $(DEPS_STAMP) coverage-tree
	@set -o pipefail; failed=""; \
	nice -n 10 $(COVERAGE_MAKE) -j2 all \
	    > $(COVERAGE_DIR)/build.log 2>&1 || { tail -30 $(COVERAGE_DIR)/build.log; exit 1; }; \
	for t in $(COVERAGE_SUITES); do \
	    lock=""; case " $(COVERAGE_VM_SUITES) " in *" $$t "*) lock="$(COVERAGE_VM_LOCK)";; esac; \
	    echo "-- coverage: $$t"; \
	    $$lock nice -n 10 $(COVERAGE_MAKE) $$t \
	        > $(COVERAGE_DIR)/$$t.log 2>&1 || { tail -20 $(COVERAGE_DIR)/$$t.log; failed="$$failed $$t"; }; \
	done; \
	echo "$$failed" > $(COVERAGE_DIR)/failed-suites; \
	nice -n 10 $(GCOVR) $(GCOVR_FLAGS) --json $(COVERAGE_DIR)/coverage.json $(COVERAGE_TREE) \
	    > $(COVERAGE_DIR)/gcovr.log 2>&1 || { tail -20 $(COVERAGE_DIR)/gcovr.log; exit 1; }

# The gate logic and thresholds: host_tools/verify/coverage_gate.py. COVERAGE_GATE=0 reports only.
coverage-gate:
	python3 $(VERIFY_TOOLS)/coverage_gate.py $(COVERAGE_DIR)/coverage.json --root $(COVERAGE_TREE) \
	    --safety $(VERIFY_SAFETY_DIRS) $(VERIFY_SAFETY_FILES) --roots $(VERIFY_COVERAGE_ROOTS) \
	    --floors $(COVERAGE_FLOORS) \
	    --report $(COVERAGE_DIR)/summary.txt $(if $(filter 0,$(COVERAGE_GATE)),--no-gate)

coverage-report:
	@test -f $(COVERAGE_DIR)/coverage.json || { echo "no coverage run yet: make test-coverage"; exit 1; }
	@mkdir -p $(COVERAGE_DIR)/html
	nice -n 10 $(GCOVR) $(GCOVR_FLAGS) --add-tracefile $(COVERAGE_DIR)/coverage.json \
	    --html-details $(COVERAGE_DIR)/html/index.html --html-title 'latctl firmware coverage'
	@echo "open $(COVERAGE_DIR)/html/index.html"

test-coverage: coverage-run
	@$(MAKE) --no-print-directory coverage-report > /dev/null
	@rc=0; $(MAKE) --no-print-directory coverage-gate || rc=1; \
	failed=$$(cat $(COVERAGE_DIR)/failed-suites); \
	if [ -n "$$failed" ]; then echo "test-coverage: suites failed in the coverage build:$$failed"; rc=1; fi; \
	echo "report: $(COVERAGE_DIR)/html/index.html, summary: $(COVERAGE_DIR)/summary.txt"; exit $$rc

# In make test, after the mutation sample: the Python and VM suites of COVERAGE_SUITES run there
# and only there (TESTS_RUN_BY_COVERAGE: an instrumented latctld passes the same assertions; the
# plain -O2 latctld still runs on vcan in test-vcan, test-mcu-replay and test-robustness).
TESTS_RUN_BY_COVERAGE += test-python test-hil test-hil-flash test-replay
ifneq ($(filter test,$(MAKECMDGOALS)),)
ifneq ($(filter-out $(COVERAGE_SUITES),$(TESTS_RUN_BY_COVERAGE)),)
$(error make test would run $(filter-out $(COVERAGE_SUITES),$(TESTS_RUN_BY_COVERAGE)) nowhere: \
        they are left to test-coverage, whose COVERAGE_SUITES lacks them)
endif
endif
HELP_LINES += test-coverage:gcov-build-of-the-tree,-unit+Python+VM-suites,-per-folder-gates-(COVERAGE_GATE=0-reports-only) \
              coverage-report:HTML-coverage-report-in-build/coverage/html

# ---- mutation testing (host_tools/verify/mutate.py) ---------------------------------------------
# Every safety-path C file is mutated (the app tests read build/tables/sedan.bin, hence the
# prerequisite); each mutant is rebuilt into build/mutation/ (a copy of the
# file, never the tracked one) into the cmocka programs below that depend on it, which run until
# one fails. MUTATION_TESTS: each entry is one program with its arguments (spaces as `+`), or
# VAR=PROGRAM+COMMAND+ARGS: COMMAND (pytest, say) runs with VAR naming the mutant's PROGRAM, for
# a Python test that takes its C program's path from VAR. MUTATION_EXTRA_TESTS adds entries.
MUTATION_SRC = $(sort $(wildcard $(addsuffix /*.c,$(VERIFY_SAFETY_DIRS))) $(VERIFY_SAFETY_FILES))
MUTATION_TESTS = $(CORE_TEST_BIN) $(COREQ_TEST_BIN) $(addprefix $(CAN_TEST_DIR)/,$(CAN_TEST_NAMES)) \
                 $(APP_TEST_BINS) $(FLASH_TEST_DIR)/test_flash_slots \
                 $(FLASH_TEST_DIR)/test_table_source+$(FLASH_BUILTIN_TABLE)+$(FLASH_VARIANT_TABLE)+$(FLASH_TEST_DIR) \
                 LATCTL_CODEC_CLI=$(CAN_CODEC_CLI)+$(VENV)/bin/pytest+-q+-x+-p+no:cacheprovider+tests/python/test_dbc_codec.py+tests/python/test_crc.py \
                 LATCTL_ENVELOPE_CLI=$(SAFETY_CLI)+$(VENV)/bin/pytest+-q+-x+-p+no:cacheprovider+tests/python/test_safety_envelope.py \
                 $(MUTATION_EXTRA_TESTS)
MUTATION_EXTRA_TESTS ?=
MUTATION_SURVIVORS := $(VERIFY_DATA)/mutation-survivors.txt
MUTATION_DIR := $(BUILD)/mutation
MUTATION_SAMPLE ?= 40
MUTATION_SEED ?= 14
MUTATION_MIN_KILL ?= 95
MUTATION_GATE ?= 1
MUTATION_ARGS = $(foreach t,$(MUTATION_TESTS),--test '$(subst +, ,$(t))') \
                --survivors $(MUTATION_SURVIVORS) --out $(MUTATION_DIR) --jobs 2 \
                --min-kill $(MUTATION_MIN_KILL) $(if $(filter 0,$(MUTATION_GATE)),--no-gate)

.PHONY: mutation test-mutation
mutation: $(FLASH_VARIANT_TABLE) $(BUILD)/tables/sedan.bin $(SAFETY_CLI) $(DEPS_STAMP)
	nice -n 10 python3 $(VERIFY_TOOLS)/mutate.py --files $(MUTATION_SRC) $(MUTATION_ARGS)

# make test's sample is drawn from the files that already meet the gate (the others' kill rates
# and open gaps: tests/verify/README.md); `make mutation` judges every safety-path file
MUTATION_GATED_SRC ?= firmware/flash/flash_slots.c firmware/can/can_checksum.c firmware/can/can_counter.c firmware/can/can_frames.c firmware/can/crc8_j1850.c \
                      firmware/core/lat_actuator.c firmware/core/lat_angle.c firmware/core/lat_crc32.c firmware/core/lat_cycle.c firmware/core/lat_errors.c firmware/core/lat_feedforward.c firmware/core/lat_finite.c firmware/core/lat_model.c firmware/core/lat_nearest.c firmware/core/lat_output.c firmware/core/lat_predict.c firmware/core/lat_table.c firmware/core/lat_target.c firmware/core/lat_trig.c firmware/core/lat_vehicle.c \
                      firmware/app/actuator_monitor.c firmware/app/cycle.c firmware/app/engage.c firmware/app/fault_bits.c firmware/app/faults.c firmware/app/frame_rx.c firmware/app/inputs.c firmware/app/output.c \
                      firmware/core_q/latq_actuator.c firmware/core_q/latq_cycle.c firmware/core_q/latq_errors.c firmware/core_q/latq_feedforward.c firmware/core_q/latq_fixed.c firmware/core_q/latq_nearest.c firmware/core_q/latq_output.c firmware/core_q/latq_predict.c firmware/core_q/latq_table.c \
                      firmware/core_q/latq_target.c firmware/core_q/latq_traj.c firmware/core_q/latq_trig.c firmware/core_q/latq_vehicle.c \
                      firmware/safety/safety_envelope.c
test-mutation: $(FLASH_VARIANT_TABLE) $(BUILD)/tables/sedan.bin $(SAFETY_CLI) $(DEPS_STAMP)
	nice -n 10 python3 $(VERIFY_TOOLS)/mutate.py --files $(MUTATION_GATED_SRC) $(MUTATION_ARGS) \
	    --sample $(MUTATION_SAMPLE) --seed $(MUTATION_SEED)

TESTS += test-mutation test-coverage
HELP_LINES += mutation:every-mutant-of-the-safety-path-C-files-(build/mutation/report.txt) \
              test-mutation:a-seeded-sample-of-MUTATION_SAMPLE-mutants,-fails-below-95-%-killed
