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

LATQ_COMPARE := $(BIN)/latq-compare
LATQ_COMPARE_SRC := tests/unit/core_q/latq_compare.c host_tools/step/state_csv.c \
                    host_tools/common/traj_csv.c
LATQ_COMPARE_INC = $(CORE_INC) $(COREQ_INC) $(CONFIG_INC) $(FLASH_INC) -Ihost_tools/common \
                   -Ihost_tools/step

$(LATQ_COMPARE): $(LATQ_COMPARE_SRC) $(COREQ_LIB) $(CONFIG_LIB) $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) \
                 $(CORE_LIB) $(COREQ_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LATQ_COMPARE_INC) $(LATQ_COMPARE_SRC) $(COREQ_LIB) $(CONFIG_LIB) \
	    $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) $(CORE_LIB) -o $@ $(LDLIBS)

BINS += $(COREQ_LIB) $(LATQ_COMPARE)
HELP_LINES += $(COREQ_LIB):the-fixed-point-core-library \
              latq-compare:float-and-fixed-cores-side-by-side-over-state-CSV
