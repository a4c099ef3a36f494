# mk/85-embedded.mk — the fixed-point core (firmware/core_q/), its tests, and the Cortex-M builds.
#   COREQ_LIB + COREQ_INC  liblatcoreq.a; link $(COREQ_LIB) $(CORE_LIB) (the float table view
#                          and lat_vehicle_valid come from the float core) -lm
#   $(BIN)/latq-compare    float and fixed cores side by side over state CSV rows
# Tests: test-unit-core-q (cmocka: primitives, trig error, conversions, modules vs float64),
#        test-python runs tests/python/test_fixed_vs_float.py (float vs fixed vs the reference),
#        test-arm (Cortex-M4F float+fixed and Cortex-M0 fixed test vectors under qemu, after
#        arm-size, the size report, and test-arm-int-only, the M0 integer-only symbol check).
# Objects in the kinds of mk/04-build-kinds.mk: plain (the library, the host vector runner),
# asan (the tests), ubsan (latq-compare), m4f and m0 (the Cortex-M builds).

COREQ_INC := -Ifirmware/core_q
COREQ_SRC := $(sort $(wildcard firmware/core_q/*.c))
COREQ_OBJ := $(patsubst firmware/core_q/%.c,$(OBJ)/core_q/%.o,$(COREQ_SRC))
COREQ_LIB := $(BUILD)/lib/liblatcoreq.a

$(eval $(call objects,core_q,plain,firmware/core_q/,$(CORE_INC) $(COREQ_INC)))

$(COREQ_LIB): $(COREQ_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

# latq-compare carries the fixed core's sources in the ubsan kind, so the pytest run over
# thousands of states also proves no signed overflow or bad shift happens in them.
LATQ_COMPARE := $(BIN)/latq-compare
LATQ_COMPARE_SRC := tests/unit/core_q/latq_compare.c host_tools/step/state_csv.c \
                    host_tools/common/traj_csv.c $(COREQ_SRC)
LATQ_COMPARE_INC = $(CORE_INC) $(COREQ_INC) $(CONFIG_INC) $(FLASH_INC) -Ihost_tools/common \
                   -Ihost_tools/step

$(eval $(call objects,ubsan/latq-compare,ubsan,,$(LATQ_COMPARE_INC)))

$(LATQ_COMPARE): $(patsubst %.c,$(OBJ)/ubsan/latq-compare/%.o,$(LATQ_COMPARE_SRC)) $(CONFIG_LIB) \
                 $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(KIND_FLAGS_ubsan) $^ -o $@ $(LDLIBS)

BINS += $(COREQ_LIB) $(LATQ_COMPARE)
HELP_LINES += $(COREQ_LIB):the-fixed-point-core-library \
              latq-compare:float-and-fixed-cores-side-by-side-over-state-CSV

# --- unit tests (cmocka), in the asan kind only: integer overflow and shifts are exactly what a
# fixed-point core gets wrong. The float core's test support (random source, sedan, table
# builder, paths) is linked in from its own asan objects (mk/10-core.mk).
COREQ_TEST_SRC := $(filter-out tests/unit/core_q/latq_compare.c, \
                              $(sort $(wildcard tests/unit/core_q/*.c)))
COREQ_TEST_BIN := $(BIN)/test-unit-core-q
COREQ_TEST_OBJ := $(patsubst firmware/core_q/%.c,$(OBJ)/asan/core_q/%.o,$(COREQ_SRC)) \
                  $(patsubst tests/unit/core_q/%.c,$(OBJ)/asan/tests/core_q/%.o,$(COREQ_TEST_SRC)) \
                  $(OBJ)/asan/tests/core/test_support.o $(OBJ)/asan/tests/core/test_paths.o \
                  $(patsubst firmware/core/%.c,$(OBJ)/asan/core/%.o,$(CORE_SRC))

$(eval $(call objects,asan/core_q,asan,firmware/core_q/,$(CORE_INC) $(COREQ_INC)))
$(eval $(call objects,asan/tests/core_q,asan,tests/unit/core_q/,$(CORE_TEST_FLAGS) $(COREQ_INC)))

$(COREQ_TEST_BIN): $(COREQ_TEST_OBJ)
	@mkdir -p $(@D)
	$(CC) $(KIND_FLAGS_asan) -o $@ $^ $(CORE_TEST_LIBS)

.PHONY: test-unit-core-q
test-unit-core-q: $(COREQ_TEST_BIN)
	$(UNIT_SAN_ENV) $(COREQ_TEST_BIN)

TESTS += test-unit-core-q
HELP_LINES += test-unit-core-q:cmocka-tests-of-the-fixed-point-core-under-ASan+UBSan

# --- Cortex-M builds: the float and fixed cores for a Cortex-M4F (mps2-an386), the fixed core
# for a Cortex-M0 (microbit: no FPU), each linked with platform/cortex-m/rt/ (vectors, reset, semihosting)
# and the test vectors (tests/arm/, expected values from the float64 reference), run under
# qemu-system-arm. The vector runner also builds for the host: the fixed core's results CRC must
# be the same on all three. Objects mirror their source paths under $(OBJ)/m4f and $(OBJ)/m0.
ARM_SIZE := arm-none-eabi-size
QEMU_ARM := qemu-system-arm -nographic -monitor none -serial none -chardev stdio,id=semi \
            -semihosting-config enable=on,target=native,chardev=semi
ARM_INC := $(CORE_INC) $(COREQ_INC) -Iplatform/cortex-m/rt -Itests/arm
ARM_LDFLAGS := -nostartfiles --specs=nano.specs -Wl,--gc-sections -Lplatform/cortex-m/rt
ARM_VECTORS_C := $(GEN)/arm_vectors.c
ARM_RUNNER_SRC := tests/arm/run_vectors.c $(ARM_VECTORS_C)
ARM_RT_SRC := $(sort $(wildcard platform/cortex-m/rt/*.c)) tests/arm/report_semihost.c

$(ARM_VECTORS_C): tests/arm/make_vectors.py host_tools/python/latctl/fixed_vectors.py \
                  $(BUILD)/tables/sedan.bin tables/sedan.toml $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(PY) tests/arm/make_vectors.py --vehicle tables/sedan.toml --table $(BUILD)/tables/sedan.bin -o $@

# everything else of the Cortex-M builds (the fixed core, run-time, vectors, benchmarks) in the
# m4f and m0 kinds; the float core's objects are mk/10-core.mk's
$(eval $(call objects,m4f,m4f,,-DARM_VECTORS_FLOAT $(ARM_INC)))
$(eval $(call objects,m0,m0,,$(ARM_INC)))

M4F_COREQ_OBJ := $(patsubst %.c,$(OBJ)/m4f/%.o,$(COREQ_SRC))
M0_COREQ_OBJ := $(patsubst %.c,$(OBJ)/m0/%.o,$(COREQ_SRC))
M4F_ELF := $(BUILD)/arm/vectors-m4f.elf
M0_ELF := $(BUILD)/arm/vectors-m0.elf
ARM_HOST_RUNNER := $(BIN)/arm-vectors-host

# The M0 image links the float core only for lat_table_open, lat_crc32 and lat_vehicle_valid
# (start-up); --gc-sections drops the float cycle.
$(M4F_ELF): $(patsubst %.c,$(OBJ)/m4f/%.o,$(ARM_RUNNER_SRC) $(ARM_RT_SRC)) $(M4F_COREQ_OBJ) \
            $(M4F_CORE_OBJ) platform/cortex-m/rt/mps2-an386.ld platform/cortex-m/rt/sections.ld
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_LDFLAGS) -T platform/cortex-m/rt/mps2-an386.ld $(filter %.o,$^) -o $@ -lm

$(M0_ELF): $(patsubst %.c,$(OBJ)/m0/%.o,$(ARM_RUNNER_SRC) $(ARM_RT_SRC)) $(M0_COREQ_OBJ) \
           $(M0_CORE_OBJ) platform/cortex-m/rt/microbit.ld platform/cortex-m/rt/sections.ld
	@mkdir -p $(@D)
	$(ARM_CC) $(M0_FLAGS) $(ARM_LDFLAGS) -T platform/cortex-m/rt/microbit.ld $(filter %.o,$^) -o $@ -lm

$(eval $(call objects,arm-host,plain,,-DARM_VECTORS_FLOAT $(ARM_INC)))

$(ARM_HOST_RUNNER): $(patsubst %.c,$(OBJ)/arm-host/%.o,$(ARM_RUNNER_SRC) tests/arm/report_host.c) \
                    $(COREQ_LIB) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS)

# Integer only: on the M0 (no FPU, so every float operation would be a libgcc call) the fixed
# core's objects may need nothing but these; latq_vehicle.o alone (start-up conversion) may use
# soft-float.
M0_INT_ALLOWED := memcpy memmove memset __aeabi_lmul __aeabi_ldivmod __aeabi_uldivmod __aeabi_uidiv \
                  __aeabi_uidivmod __aeabi_idiv __aeabi_idivmod __aeabi_llsl __aeabi_llsr \
                  __aeabi_lasr
M0_INT_OBJ := $(filter-out %/latq_vehicle.o,$(M0_COREQ_OBJ))

# Minimal images (tests/arm/size_main.c: start-up conversion + one cycle, inputs unknown to the
# compiler) per core and target: what a firmware pays including the library code each core
# pulls in (newlib's sinf/cosf for the float core, libgcc's helpers, soft-float on the M0).
SIZE_RT_M4F := $(patsubst %.c,$(OBJ)/m4f/%.o,$(sort $(wildcard platform/cortex-m/rt/*.c)))
SIZE_RT_M0 := $(patsubst %.c,$(OBJ)/m0/%.o,$(sort $(wildcard platform/cortex-m/rt/*.c)))

# size_main.c twice per target: the float core's image, and the fixed core's (-DLATQ_SIZE_FIXED)
$(eval $(call objects,m4f/size-float,m4f,tests/arm/,$(ARM_INC)))
$(eval $(call objects,m4f/size-fixed,m4f,tests/arm/,-DLATQ_SIZE_FIXED $(ARM_INC)))
$(eval $(call objects,m0/size-float,m0,tests/arm/,$(ARM_INC)))
$(eval $(call objects,m0/size-fixed,m0,tests/arm/,-DLATQ_SIZE_FIXED $(ARM_INC)))

$(BUILD)/arm/size-%-m4f.elf: $(OBJ)/m4f/size-%/size_main.o $(SIZE_RT_M4F) $(M4F_COREQ_OBJ) $(M4F_CORE_OBJ)
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_LDFLAGS) -T platform/cortex-m/rt/mps2-an386.ld $^ -o $@ -lm

$(BUILD)/arm/size-%-m0.elf: $(OBJ)/m0/size-%/size_main.o $(SIZE_RT_M0) $(M0_COREQ_OBJ) $(M0_CORE_OBJ)
	@mkdir -p $(@D)
	$(ARM_CC) $(M0_FLAGS) $(ARM_LDFLAGS) -T platform/cortex-m/rt/microbit.ld $^ -o $@ -lm

SIZE_ELFS := $(foreach c,float fixed,$(foreach t,m4f m0,$(BUILD)/arm/size-$(c)-$(t).elf))
# kept like every other object (make would delete them as intermediates of the pattern chain)
.SECONDARY: $(foreach c,float fixed,$(foreach t,m4f m0,$(OBJ)/$(t)/size-$(c)/size_main.o))

# one row of the size report: label, then objects; sums .text*, .rodata*, .data*, .bss* sections
define arm_size_row
$(ARM_SIZE) -A -d $(2) | awk -v label='$(1)' '$$2 ~ /^[0-9]+$$/ { \
    if ($$1 ~ /^\.text/) t += $$2; else if ($$1 ~ /^\.rodata/) r += $$2; \
    else if ($$1 ~ /^\.data/) d += $$2; else if ($$1 ~ /^\.bss/) b += $$2 } \
    END { printf "  %-50s %7d %7d %7d %7d\n", label, t, r, d, b }'
endef

.PHONY: arm-size test-arm-int-only test-arm
arm-size: $(M4F_CORE_OBJ) $(M4F_COREQ_OBJ) $(M0_CORE_OBJ) $(M0_COREQ_OBJ) $(SIZE_ELFS)
	@echo "Cortex-M sizes in bytes ($(ARM_CC) -O2; objects: the core's own code; images: start-up,"
	@echo "one cycle and every library function they pull in, plus ~0.5 KiB of run-time and mem*):"
	@printf "  %-50s %7s %7s %7s %7s\n" "" .text .rodata .data .bss
	@$(call arm_size_row,float core objects (firmware/core) Cortex-M4F,$(M4F_CORE_OBJ))
	@$(call arm_size_row,fixed core objects (firmware/core_q) Cortex-M4F,$(M4F_COREQ_OBJ))
	@$(call arm_size_row,fixed core objects (firmware/core_q) Cortex-M0,$(M0_COREQ_OBJ))
	@$(call arm_size_row,float core image Cortex-M4F (+ newlib libm),$(BUILD)/arm/size-float-m4f.elf)
	@$(call arm_size_row,fixed core image Cortex-M4F,$(BUILD)/arm/size-fixed-m4f.elf)
	@$(call arm_size_row,float core image Cortex-M0 (+ libm + soft-float),$(BUILD)/arm/size-float-m0.elf)
	@$(call arm_size_row,fixed core image Cortex-M0,$(BUILD)/arm/size-fixed-m0.elf)

test-arm-int-only: $(M0_INT_OBJ)
	@extra=$$($(ARM_NM) -u $^ | awk 'NF == 2 {print $$2}' | sort -u | grep -v '^latq\?_' \
	         | grep -vxF $(addprefix -e ,$(M0_INT_ALLOWED)) || true); \
	if [ -n "$$extra" ]; then echo "fixed-core cycle objects need non-integer symbols:" $$extra; exit 1; fi; \
	echo "fixed core on Cortex-M0: integer only; external symbols:" \
	     $$($(ARM_NM) -u $^ | awk 'NF == 2 {print $$2}' | sort -u | grep -v '^latq\?_' | tr '\n' ' ')

# Each image must pass its vectors (qemu exit status), the fixed core's results CRC must be
# the host's on both targets, and the float core's the host's on the Cortex-M4F (lat_trig.h, no
# contraction: the same IEEE single operations give the same bits).
test-arm: $(M4F_ELF) $(M0_ELF) $(ARM_HOST_RUNNER) arm-size test-arm-int-only
	@set -e; host=$$($(ARM_HOST_RUNNER)); echo "$$host" | sed 's/^/  host: /'; \
	for run in "mps2-an386 $(M4F_ELF) fixed float" "microbit $(M0_ELF) fixed"; do \
	    set -- $$run; \
	    out=$$(timeout 120 $(QEMU_ARM) -M $$1 -kernel $$2) || { echo "$$out"; echo "$$2 failed under qemu -M $$1"; exit 1; }; \
	    echo "$$out" | sed "s/^/  qemu -M $$1: /"; \
	    for core in $${@:3}; do \
	        [ "$$(echo "$$out" | grep "^$$core core.*results crc32")" = "$$(echo "$$host" | grep "^$$core core.*results crc32")" ] \
	            || { echo "$$core-core results differ from the host's on $$1"; exit 1; }; \
	    done; \
	done; echo "test-arm: vectors pass on the host, Cortex-M4F and Cortex-M0; fixed-core results identical on all three, float-core results identical on the host and the Cortex-M4F"

TESTS += test-arm
HELP_LINES += arm-size:Cortex-M-size-report-of-the-cores \
              test-arm:test-vectors-under-qemu-mps2-an386-(M4F)-and-microbit-(M0)
