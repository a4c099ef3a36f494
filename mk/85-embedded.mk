# mk/85-embedded.mk — the fixed-point core (firmware/core_q/), its tests, and the Cortex-M builds.
#   COREQ_LIB + COREQ_INC  liblatcoreq.a; link $(COREQ_LIB) $(CORE_LIB) (the float table view
#                          and lat_vehicle_valid come from the float core) -lm
#   $(BIN)/latq-compare    float and fixed cores side by side over state CSV rows
# Tests: test-unit-core-q (cmocka: primitives, trig error, conversions, modules vs float64),
#        test-python runs tests/python/test_fixed_vs_float.py (float vs fixed vs the reference),
#        test-arm (Cortex-M4F float+fixed and Cortex-M0 fixed test vectors under qemu).

COREQ_INC := -Ifirmware/core_q
COREQ_SRC := $(sort $(wildcard firmware/core_q/*.c))
COREQ_HDRS := $(wildcard firmware/core_q/*.h) $(wildcard firmware/core/*.h)
COREQ_OBJ := $(patsubst firmware/core_q/%.c,$(OBJ)/core_q/%.o,$(COREQ_SRC))
COREQ_LIB := $(BUILD)/lib/liblatcoreq.a

$(OBJ)/core_q/%.o: firmware/core_q/%.c $(COREQ_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(CORE_INC) $(COREQ_INC) -c $< -o $@

$(COREQ_LIB): $(COREQ_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

# latq-compare carries the fixed core's sources under UBSan (no recovery), so the pytest run over
# thousands of states also proves no signed overflow or bad shift happens in them.
UBSAN_FLAGS := -fsanitize=undefined -fno-sanitize-recover=all
LATQ_COMPARE := $(BIN)/latq-compare
LATQ_COMPARE_SRC := tests/unit/core_q/latq_compare.c host_tools/step/state_csv.c \
                    host_tools/common/traj_csv.c $(COREQ_SRC)
LATQ_COMPARE_INC = $(CORE_INC) $(COREQ_INC) $(CONFIG_INC) $(FLASH_INC) -Ihost_tools/common \
                   -Ihost_tools/step

$(LATQ_COMPARE): $(LATQ_COMPARE_SRC) $(CONFIG_LIB) $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) $(CORE_LIB) \
                 $(COREQ_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(UBSAN_FLAGS) $(LATQ_COMPARE_INC) $(LATQ_COMPARE_SRC) $(CONFIG_LIB) \
	    $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) $(CORE_LIB) -o $@ $(LDLIBS)

BINS += $(COREQ_LIB) $(LATQ_COMPARE)
HELP_LINES += $(COREQ_LIB):the-fixed-point-core-library \
              latq-compare:float-and-fixed-cores-side-by-side-over-state-CSV

# --- unit tests (cmocka), built with ASan + UBSan (no recovery): integer overflow and shifts are
# exactly what a fixed-point core gets wrong. The float core's test support (random source,
# sedan, table builder, paths) is linked in from its own objects.
COREQ_TEST_SRC := $(filter-out tests/unit/core_q/latq_compare.c, \
                              $(sort $(wildcard tests/unit/core_q/*.c)))
COREQ_TEST_BIN := $(BIN)/test-unit-core-q
COREQ_TEST_OBJ := $(patsubst firmware/core_q/%.c,$(OBJ)/asan/core_q/%.o,$(COREQ_SRC)) \
                  $(patsubst tests/unit/core_q/%.c,$(OBJ)/asan/tests/core_q/%.o,$(COREQ_TEST_SRC)) \
                  $(OBJ)/asan/tests/core/test_support.o $(OBJ)/asan/tests/core/test_paths.o \
                  $(patsubst firmware/core/%.c,$(OBJ)/asan/core/%.o,$(CORE_SRC))

$(OBJ)/asan/core_q/%.o: firmware/core_q/%.c $(COREQ_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(SAN_FLAGS) $(CORE_INC) $(COREQ_INC) -c $< -o $@

$(OBJ)/asan/tests/core_q/%.o: tests/unit/core_q/%.c tests/unit/core_q/coreq_test.h \
                              tests/unit/core/core_test.h $(COREQ_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CORE_TEST_CFLAGS) $(SAN_FLAGS) $(COREQ_INC) -c $< -o $@

$(COREQ_TEST_BIN): $(COREQ_TEST_OBJ)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(SAN_FLAGS) -o $@ $^ $(CORE_TEST_LIBS)

.PHONY: test-unit-core-q
test-unit-core-q: $(COREQ_TEST_BIN)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 $(COREQ_TEST_BIN)

TESTS += test-unit-core-q
HELP_LINES += test-unit-core-q:cmocka-tests-of-the-fixed-point-core-under-ASan+UBSan
