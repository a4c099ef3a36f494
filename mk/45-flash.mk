# mk/45-flash.mk — gain tables in flash: A/B slots (firmware/flash/, portable), the MTD/image
# backend and the table source the daemon loads from (platform/linux/flash/), the built-in table section, and the latctl-flash CLI.
#   FLASH_LIB + FLASH_INC: link $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) $(CORE_LIB) -lm, compile with
#                          $(FLASH_INC) $(CORE_INC) (table_source.h, flash_slots.h, ...)
#   FLASH_BUILTIN_OBJ:     tables/sedan.bin in section .latctl_gain_table (builtin_table.h)
# Objects in the build kinds of mk/04-build-kinds.mk: plain (the library), asan (the tests), m4f.
# Tests: test-unit-flash (cmocka: slot logic with power cuts, table sources, the built-in section
# and swapping it with objcopy; pytest: latctl-flash on image files, latctld's built-in section);
# test-flash-arm (Cortex-M4F build); test-hil-flash (latctl-flash and latctld on a real MTD
# partition, mtdram in the vcan VM).

# FLASH_PORTABLE_INC alone for code that runs on an MCU (the slot logic, flash_dev.h)
FLASH_PORTABLE_INC := -Ifirmware/flash
FLASH_INC := $(FLASH_PORTABLE_INC) -Iplatform/linux/flash
FLASH_HDRS := $(wildcard firmware/flash/*.h platform/linux/flash/*.h) firmware/core/lat_table.h \
              firmware/core/lat_crc32.h
FLASH_SRC := firmware/flash/flash_slots.c platform/linux/flash/flash_posix_dev.c \
             platform/linux/flash/table_source.c
FLASH_OBJ := $(patsubst %.c,$(OBJ)/flash/%.o,$(notdir $(FLASH_SRC)))
FLASH_LIB := $(BUILD)/lib/liblatflash.a
FLASH_BUILTIN_TABLE := tables/sedan.bin
FLASH_BUILTIN_OBJ := $(OBJ)/flash/builtin_table.o
LATCTL_FLASH := $(BIN)/latctl-flash

# one object tree for both folders (make takes the rule whose source exists)
$(eval $(call objects,flash,plain,firmware/flash/,$(FLASH_INC) $(CORE_INC)))
$(eval $(call objects,flash,plain,platform/linux/flash/,$(FLASH_INC) $(CORE_INC)))

$(FLASH_BUILTIN_OBJ): firmware/flash/builtin_table.S firmware/flash/builtin_table.h $(FLASH_BUILTIN_TABLE)
	@mkdir -p $(@D)
	$(CC) $(FLASH_INC) -DLATCTL_BUILTIN_TABLE_PATH='"$(FLASH_BUILTIN_TABLE)"' -c $< -o $@

$(FLASH_LIB): $(FLASH_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

$(LATCTL_FLASH): host_tools/flash/latctl_flash.c $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) $(CONFIG_LIB) \
                 $(CORE_LIB) $(FLASH_HDRS) $(CONFIG_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(FLASH_INC) $(CORE_INC) $(CONFIG_INC) $< $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) \
	    $(CONFIG_LIB) $(CORE_LIB) $(LDLIBS) -o $@

# ---- tests ----------------------------------------------------------------------------------
# The tests link the sources in the asan kind against liblatcore.
FLASH_TEST_DIR := $(BUILD)/tests/flash
FLASH_TEST_LIBS := $(CORE_LIB) -lcmocka $(LDLIBS)

$(eval $(call objects,asan/flash,asan,,$(FLASH_INC) $(CORE_INC) -Itests/unit/flash $(LIBC_FAULT_INC)))

$(FLASH_TEST_DIR)/test_flash_slots: $(patsubst %.c,$(OBJ)/asan/flash/%.o,tests/unit/flash/test_flash_slots.c \
                                    tests/unit/flash/nor_sim.c firmware/flash/flash_slots.c) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(KIND_FLAGS_asan) $(filter %.o,$^) $(FLASH_TEST_LIBS) -o $@

$(FLASH_TEST_DIR)/test_table_source: $(patsubst %.c,$(OBJ)/asan/flash/%.o,tests/unit/flash/test_table_source.c \
                                     $(FLASH_SRC) $(LIBC_FAULT_SRC)) $(FLASH_BUILTIN_OBJ) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(KIND_FLAGS_asan) $(filter %.o,$^) $(FLASH_TEST_LIBS) $(LIBC_FAULT_LDFLAGS) -o $@

# A second valid table (changed gains, CRC resealed with zlib) to swap into the built-in section.
FLASH_VARIANT_TABLE := $(FLASH_TEST_DIR)/variant.bin
$(FLASH_VARIANT_TABLE): $(FLASH_BUILTIN_TABLE) tests/unit/flash/table_variant.py
	@mkdir -p $(@D)
	python3 tests/unit/flash/table_variant.py $< $@

# The documented swap: pad the new table to the section's size, objcopy --update-section.
FLASH_SWAPPED_TEST := $(FLASH_TEST_DIR)/test_table_source_swapped
FLASH_SECTION_BYTES := $(shell sed -n 's/^\#define LATCTL_BUILTIN_TABLE_CAPACITY \([0-9]*\).*/\1/p' firmware/flash/builtin_table.h)
$(FLASH_SWAPPED_TEST): $(FLASH_TEST_DIR)/test_table_source $(FLASH_VARIANT_TABLE)
	cp $(FLASH_VARIANT_TABLE) $@.section && truncate -s $(FLASH_SECTION_BYTES) $@.section
	objcopy --update-section .latctl_gain_table=$@.section $< $@

# The slot logic and the built-in section in the m4f kind, with the portable include path only:
# they must build with the strict flags and need nothing from outside but mem* and the core's CRC.
FLASH_ARM_OBJ := $(OBJ)/arm/flash/flash_slots.o $(OBJ)/arm/flash/builtin_table.o
FLASH_ARM_ALLOWED := memcpy memset memcmp lat_crc32_update

$(eval $(call objects,arm/flash,m4f,firmware/flash/,$(FLASH_PORTABLE_INC) $(CORE_INC)))

$(OBJ)/arm/flash/builtin_table.o: firmware/flash/builtin_table.S firmware/flash/builtin_table.h $(FLASH_BUILTIN_TABLE)
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(FLASH_PORTABLE_INC) -DLATCTL_BUILTIN_TABLE_PATH='"$(FLASH_BUILTIN_TABLE)"' -c $< -o $@

.PHONY: test-flash-arm
test-flash-arm: $(FLASH_ARM_OBJ)
	@extra=$$($(ARM_NM) -u $^ | awk 'NF == 2 {print $$2}' | sort -u \
	         | grep -vxF $(addprefix -e ,$(FLASH_ARM_ALLOWED)) || true); \
	if [ -n "$$extra" ]; then echo "flash objects need symbols outside the allowed set:" $$extra; exit 1; fi
	@arm-none-eabi-objdump -h $(OBJ)/arm/flash/builtin_table.o | grep -A1 ' .latctl_gain_table ' \
	    | grep -q 'ALLOC, LOAD, READONLY, DATA' || { echo "no read-only .latctl_gain_table"; exit 1; }
	@echo "flash slots + built-in table build for Cortex-M4F; section .latctl_gain_table read-only"

# pytest gets a base temp dir of its own (other pytest runs on the host rotate /tmp/pytest-of-*)
# and writes no cache into the tree.
FLASH_PYTEST_FLAGS := -q -p no:cacheprovider --basetemp=$(CURDIR)/$(FLASH_TEST_DIR)/pytest-

.PHONY: test-unit-flash test-hil-flash
test-unit-flash: $(FLASH_TEST_DIR)/test_flash_slots $(FLASH_TEST_DIR)/test_table_source \
                 $(FLASH_SWAPPED_TEST) $(LATCTL_FLASH) $(LATCTLD) $(TABLE_TOOL) $(DEPS_STAMP)
	$(FLASH_TEST_DIR)/test_flash_slots
	$(FLASH_TEST_DIR)/test_table_source $(FLASH_BUILTIN_TABLE) $(FLASH_VARIANT_TABLE) $(FLASH_TEST_DIR)
	$(FLASH_SWAPPED_TEST) $(FLASH_VARIANT_TABLE) $(FLASH_BUILTIN_TABLE) $(FLASH_TEST_DIR)
	$(VENV)/bin/pytest $(FLASH_PYTEST_FLAGS)unit tests/unit/flash/test_latctl_flash_cli.py \
	    tests/unit/flash/test_builtin_section.py

test-hil-flash: $(LATCTL_FLASH) $(LATCTLD) $(FLASH_VARIANT_TABLE) $(BIN)/vcan-run $(DEPS_STAMP)
	$(BIN)/vcan-run --timeout 1800 --mtdram 1024:64 -- \
	    $(VENV)/bin/pytest $(FLASH_PYTEST_FLAGS)hil tests/hil/test_flash_mtd.py

BINS += $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) $(LATCTL_FLASH)
TESTS += test-unit-flash test-flash-arm test-hil-flash
HELP_LINES += $(LATCTL_FLASH):write/verify/info-gain-tables-in-A/B-flash-slots \
              $(FLASH_LIB):slots,MTD/image-backend,table-source \
              test-unit-flash:cmocka-slots+power-cuts,table-sources,builtin-section-swap \
              test-flash-arm:slots+builtin-section-compile-for-Cortex-M4F \
              test-hil-flash:latctl-flash+latctld-on-mtdram-in-the-vcan-VM,SIGKILL-during-writes
