# mk/88-robustness.mk — memcheck of every C unit test, and latctld end to end under faults, bus
# load and a long run (tests/robustness/, pytest inside one vcan-run VM boot).
#   test-valgrind      every cmocka binary of can, shm, app, daemon, config, flash under valgrind
#                      memcheck: any error or definitely lost block fails (the core's binary has
#                      its own target, test-unit-core-valgrind, not run twice)
#   test-robustness    tests/robustness/ in one VM boot: every fault bit provoked on vcan, a
#                      foreign-frame flood, and a ROBUSTNESS_SOAK_S (default 120 s) soak
#   soak               the soak alone for SOAK_MINUTES (default 30): RSS curve in
#                      $(BUILD)/robustness/soak_rss.csv
# The flash tests are built with ASan in mk/45-flash.mk, and ASan and valgrind cannot share a
# process, so plain builds of the same sources are made here.

VALGRIND := valgrind --quiet --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
            --fair-sched=yes
VG_DIR := $(BUILD)/tests/valgrind

$(VG_DIR)/test_flash_slots: tests/unit/flash/test_flash_slots.c tests/unit/flash/nor_sim.c \
                            tests/unit/flash/nor_sim.h firmware/flash/flash_slots.c \
                            $(FLASH_HDRS) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(FLASH_INC) $(CORE_INC) -Itests/unit/flash $< tests/unit/flash/nor_sim.c \
	    firmware/flash/flash_slots.c $(FLASH_TEST_LIBS) -o $@

$(VG_DIR)/test_table_source: tests/unit/flash/test_table_source.c $(FLASH_SRC) $(LIBC_FAULT_SRC) \
                             $(FLASH_BUILTIN_OBJ) $(FLASH_HDRS) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(FLASH_INC) $(CORE_INC) $(LIBC_FAULT_INC) $< $(FLASH_SRC) $(LIBC_FAULT_SRC) \
	    $(FLASH_BUILTIN_OBJ) $(FLASH_TEST_LIBS) $(LIBC_FAULT_LDFLAGS) -o $@

# The built-in section swapped for the variant table, as test-unit-flash does it.
$(VG_DIR)/test_table_source_swapped: $(VG_DIR)/test_table_source $(FLASH_VARIANT_TABLE)
	cp $(FLASH_VARIANT_TABLE) $@.section && truncate -s $(FLASH_SECTION_BYTES) $@.section
	objcopy --update-section .latctl_gain_table=$@.section $< $@

VG_PLAIN_BINS := $(CAN_TEST_BINS) $(APP_TEST_BINS) $(DAEMON_TEST_BINS) \
                 $(CONFIG_TEST) $(VG_DIR)/test_flash_slots

.PHONY: test-valgrind
test-valgrind: $(VG_PLAIN_BINS) $(VG_DIR)/test_table_source $(VG_DIR)/test_table_source_swapped \
               $(FLASH_VARIANT_TABLE)
	@set -e; for t in $(VG_PLAIN_BINS); do echo "-- valgrind $$t"; $(VALGRIND) $$t; done
	@mkdir -p $(VG_DIR)/scratch $(VG_DIR)/scratch-swapped
	@echo "-- valgrind $(VG_DIR)/test_table_source"
	@$(VALGRIND) $(VG_DIR)/test_table_source $(FLASH_BUILTIN_TABLE) $(FLASH_VARIANT_TABLE) $(VG_DIR)/scratch
	@echo "-- valgrind $(VG_DIR)/test_table_source_swapped"
	@$(VALGRIND) $(VG_DIR)/test_table_source_swapped $(FLASH_VARIANT_TABLE) $(FLASH_BUILTIN_TABLE) \
	    $(VG_DIR)/scratch-swapped
	@echo "test-valgrind: every binary ran under memcheck with no error and nothing definitely lost"

TESTS += test-valgrind
HELP_LINES += test-valgrind:every-C-unit-test-(can,shm,app,daemon,config,flash)-under-valgrind-memcheck

# ---- end to end on vcan: one VM boot runs the whole directory (booting costs up to a minute) --
# pytest gets a base temp dir of its own (other pytest runs on the host rotate /tmp/pytest-of-*)
# and TMPDIR=/dev/shm, set inside the VM where that is a tmpfs, for its capture files: an
# unlinked temporary file on the 9p-shared /tmp was seen to vanish under the bus flood. The
# flood test runs last. test-robustness and soak share $(ROBUSTNESS_DIR): run one at a time.
ROBUSTNESS_DIR := $(BUILD)/robustness
SOAK_MINUTES ?= 30
ROBUSTNESS_SOAK_S ?= 120
ROBUSTNESS_PYTEST = PYTHONPATH=$(CURDIR)/host_tools/python ROBUSTNESS_OUT=$(CURDIR)/$(ROBUSTNESS_DIR) \
    $(VCAN_RUN) --timeout $(1) -- env TMPDIR=/dev/shm $(VENV)/bin/pytest -q -p no:cacheprovider \
    --durations=8 --basetemp=$(CURDIR)/$(ROBUSTNESS_DIR)/pytest-tmp

.PHONY: test-robustness soak
test-robustness: $(LATCTLD) $(VCAN_RUN) $(DEPS_STAMP)
	@mkdir -p $(ROBUSTNESS_DIR)
	ROBUSTNESS_SOAK_S=$(ROBUSTNESS_SOAK_S) $(call ROBUSTNESS_PYTEST,1500) \
	    $(addprefix tests/robustness/,test_faults.py test_soak.py test_bus_load.py)

soak: $(LATCTLD) $(VCAN_RUN) $(DEPS_STAMP)
	@mkdir -p $(ROBUSTNESS_DIR)
	ROBUSTNESS_SOAK_S=$$(( $(SOAK_MINUTES) * 60 )) \
	    $(call ROBUSTNESS_PYTEST,$$(( $(SOAK_MINUTES) * 60 + 900 ))) tests/robustness/test_soak.py

TESTS += test-robustness
HELP_LINES += test-robustness:every-fault-bit-on-vcan,bus-flood,2-min-soak-(one-VM-boot) \
              soak:latctld-against-the-emulator-for-SOAK_MINUTES-(30):RSS,fds,faults,timing
