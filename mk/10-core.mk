# mk/10-core.mk — the portable controller core (firmware/core/) as a static library.
# Link it with: $(CORE_LIB) -lm, compile against it with $(CORE_INC).

CORE_INC := -Ifirmware/core
CORE_SRC := $(sort $(wildcard firmware/core/*.c))
CORE_OBJ := $(patsubst firmware/core/%.c,$(OBJ)/core/%.o,$(CORE_SRC))
CORE_LIB := $(BUILD)/lib/liblatcore.a

$(OBJ)/core/%.o: firmware/core/%.c $(wildcard firmware/core/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(CORE_INC) -c $< -o $@

$(CORE_LIB): $(CORE_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

BINS += $(CORE_LIB)
HELP_LINES += $(CORE_LIB):the-controller-core-library

# --- unit tests (cmocka): one binary runs every group in tests/unit/core/ ---
# The tests compute their oracles in double on purpose, hence -Wno-double-promotion there;
# the core itself always builds with the full $(CFLAGS).
CORE_TEST_SRC := $(sort $(wildcard tests/unit/core/*.c))
CORE_TEST_CFLAGS = $(CFLAGS) -Wno-double-promotion $(CORE_INC)
CORE_TEST_LIBS := -lcmocka -lz -lm
CORE_TEST_BIN := $(BIN)/test-unit-core

$(OBJ)/tests/core/%.o: tests/unit/core/%.c tests/unit/core/core_test.h $(wildcard firmware/core/*.h)
	@mkdir -p $(@D)
	$(CC) $(CORE_TEST_CFLAGS) -c $< -o $@

$(CORE_TEST_BIN): $(patsubst tests/unit/core/%.c,$(OBJ)/tests/core/%.o,$(CORE_TEST_SRC)) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $^ $(CORE_TEST_LIBS)

# Same sources with ASan + UBSan, no recovery; every object in its own tree.
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
CORE_ASAN_BIN := $(BIN)/test-unit-core-asan
CORE_ASAN_OBJ := $(patsubst firmware/core/%.c,$(OBJ)/asan/core/%.o,$(CORE_SRC)) \
                 $(patsubst tests/unit/core/%.c,$(OBJ)/asan/tests/core/%.o,$(CORE_TEST_SRC))

$(OBJ)/asan/core/%.o: firmware/core/%.c $(wildcard firmware/core/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(SAN_FLAGS) $(CORE_INC) -c $< -o $@

$(OBJ)/asan/tests/core/%.o: tests/unit/core/%.c tests/unit/core/core_test.h $(wildcard firmware/core/*.h)
	@mkdir -p $(@D)
	$(CC) $(CORE_TEST_CFLAGS) $(SAN_FLAGS) -c $< -o $@

$(CORE_ASAN_BIN): $(CORE_ASAN_OBJ)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(SAN_FLAGS) -o $@ $^ $(CORE_TEST_LIBS)

.PHONY: test-unit-core test-unit-core-asan test-unit-core-valgrind
test-unit-core: $(CORE_TEST_BIN)
	$(CORE_TEST_BIN)

test-unit-core-asan: $(CORE_ASAN_BIN)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 $(CORE_ASAN_BIN)

test-unit-core-valgrind: $(CORE_TEST_BIN)
	valgrind --quiet --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=all $(CORE_TEST_BIN)

TESTS += test-unit-core test-unit-core-asan test-unit-core-valgrind
HELP_LINES += test-unit-core:cmocka-tests-of-the-core test-unit-core-asan:the-same-under-ASan+UBSan \
              test-unit-core-valgrind:the-same-under-valgrind

# --- the same core sources for a Cortex-M4F: they must compile with the strict flags, and the
# objects may call nothing but the single-precision libm and mem* functions listed here (no
# double arithmetic helpers __aeabi_d*, no heap, no OS; __aeabi_l2f is the int64 → float
# conversion of the mm → local-frame step; no sinf/cosf: lat_trig.h; the listed ones are exact
# in every libm), and contain no fused multiply-add (vfma/vfms/vfnma/vfnms) ---
ARM_CC := arm-none-eabi-gcc
ARM_NM := arm-none-eabi-nm
CORE_ARM_FLAGS := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
CORE_ARM_OBJ := $(patsubst firmware/core/%.c,$(OBJ)/arm/core/%.o,$(CORE_SRC))
CORE_ARM_ALLOWED := memcpy memmove memset memcmp sqrtf fabsf roundf fmodf fmaxf fminf __aeabi_l2f

$(OBJ)/arm/core/%.o: firmware/core/%.c $(wildcard firmware/core/*.h)
	@mkdir -p $(@D)
	$(ARM_CC) $(filter-out --coverage,$(CFLAGS)) $(CORE_ARM_FLAGS) $(CORE_INC) -c $< -o $@

.PHONY: test-core-arm
test-core-arm: $(CORE_ARM_OBJ)
	@extra=$$($(ARM_NM) -u $^ | awk 'NF == 2 {print $$2}' | sort -u | grep -v '^lat_' \
	         | grep -vxF $(addprefix -e ,$(CORE_ARM_ALLOWED)) || true); \
	if [ -n "$$extra" ]; then echo "core objects need symbols outside the allowed set:" $$extra; exit 1; fi; \
	if arm-none-eabi-objdump -d $^ | grep -qE '\svfn?m[as]\.'; then echo "core objects contain a fused multiply-add"; exit 1; fi; \
	echo "core builds for Cortex-M4F; external symbols: $$($(ARM_NM) -u $^ | awk 'NF == 2 {print $$2}' | sort -u | grep -v '^lat_' | tr '\n' ' ')"

TESTS += test-core-arm
HELP_LINES += test-core-arm:core-compiles-for-Cortex-M4F-single-precision-only

# --- lat_trig (the core's sin/cos) over many arguments, for tests/python/test_lat_trig.py ---
LAT_TRIG_DUMP := $(BIN)/lat-trig-dump
$(LAT_TRIG_DUMP): tests/trig/lat_trig_dump.c $(CORE_LIB) $(wildcard firmware/core/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(CORE_INC) $< $(CORE_LIB) -o $@ $(LDLIBS)

BINS += $(LAT_TRIG_DUMP)
HELP_LINES += lat-trig-dump:sin/cos-of-the-core-over-a-file-of-float32-arguments
