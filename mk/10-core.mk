# mk/10-core.mk — the portable controller core (firmware/core/) as a static library, its tests,
# and its objects in every build kind of mk/04-build-kinds.mk (plain, asan, m4f, m0).
# Link it with: $(CORE_LIB) -lm, compile against it with $(CORE_INC).

CORE_INC := -Ifirmware/core
CORE_SRC := $(sort $(wildcard firmware/core/*.c))
CORE_OBJ := $(patsubst firmware/core/%.c,$(OBJ)/core/%.o,$(CORE_SRC))
CORE_LIB := $(BUILD)/lib/liblatcore.a

$(eval $(call objects,core,plain,firmware/core/,$(CORE_INC)))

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
CORE_TEST_FLAGS := -Wno-double-promotion $(CORE_INC)
CORE_TEST_LIBS := -lcmocka -lz -lm
CORE_TEST_BIN := $(BIN)/test-unit-core

$(eval $(call objects,tests/core,plain,tests/unit/core/,$(CORE_TEST_FLAGS)))

$(CORE_TEST_BIN): $(patsubst tests/unit/core/%.c,$(OBJ)/tests/core/%.o,$(CORE_TEST_SRC)) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $^ $(CORE_TEST_LIBS)

# The same sources in the asan kind; every object in its own tree.
CORE_ASAN_BIN := $(BIN)/test-unit-core-asan
CORE_ASAN_OBJ := $(patsubst firmware/core/%.c,$(OBJ)/asan/core/%.o,$(CORE_SRC)) \
                 $(patsubst tests/unit/core/%.c,$(OBJ)/asan/tests/core/%.o,$(CORE_TEST_SRC))

$(eval $(call objects,asan/core,asan,firmware/core/,$(CORE_INC)))
$(eval $(call objects,asan/tests/core,asan,tests/unit/core/,$(CORE_TEST_FLAGS)))

$(CORE_ASAN_BIN): $(CORE_ASAN_OBJ)
	@mkdir -p $(@D)
	$(CC) $(KIND_FLAGS_asan) -o $@ $^ $(CORE_TEST_LIBS)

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

# --- the core's Cortex-M4F objects: they must compile with the strict flags, and the
# objects may call nothing but the single-precision libm and mem* functions listed here (no
# double arithmetic helpers __aeabi_d*, no heap, no OS; __aeabi_l2f is the int64 → float
# conversion of the mm → local-frame step; no sinf/cosf: lat_trig.h; the listed ones are exact
# in every libm), and contain no fused multiply-add (vfma/vfms/vfnma/vfnms) ---
# The m4f and m0 kinds' objects are the ones the Cortex-M images link (mk/85-embedded.mk).
M4F_CORE_OBJ := $(patsubst %.c,$(OBJ)/m4f/%.o,$(CORE_SRC))
M0_CORE_OBJ := $(patsubst %.c,$(OBJ)/m0/%.o,$(CORE_SRC))
CORE_ARM_OBJ := $(M4F_CORE_OBJ)
CORE_ARM_ALLOWED := memcpy memmove memset memcmp sqrtf fabsf roundf fmodf fmaxf fminf __aeabi_l2f

$(eval $(call objects,m4f/firmware/core,m4f,firmware/core/,$(CORE_INC)))
$(eval $(call objects,m0/firmware/core,m0,firmware/core/,$(CORE_INC)))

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
$(eval $(call objects,trig,plain,tests/trig/,$(CORE_INC)))

$(LAT_TRIG_DUMP): $(OBJ)/trig/lat_trig_dump.o $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS)

BINS += $(LAT_TRIG_DUMP)
HELP_LINES += lat-trig-dump:sin/cos-of-the-core-over-a-file-of-float32-arguments
