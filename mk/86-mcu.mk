# mk/86-mcu.mk — the MCU platform (platform/cortex-m/): latctld's app on a bare-metal main loop.
#   $(BUILD)/mcu/mcu-m4f.elf   Cortex-M4F (qemu -M mps2-an386), float core: the app, CAN layer,
#                              envelope, vehicle-file parser and A/B slot logic over the image's
#                              flash region ($(MCU_FLASH_IMG), linked in), frames through
#                              semihosting files mcu-in.bin / mcu-out.bin
#   $(BIN)/mcu-app-host        the same main loop (mcu_app.c) on the host, stdio ports
#   $(BIN)/latctl-mcu-stream   recorded session (candump log + path CSV + vehicle file) → stream
#   test-mcu-replay            tests/mcu/test_mcu_replay.py: one VM boot records HIL sessions
#                              through latctld, the M4F image replays them, STEERING_CMD,
#                              LATCTL_STATUS and LATCTL_ENGAGE_STATUS equal bit for bit
# The images' objects are in the m4f and m0 kinds of mk/04-build-kinds.mk, with the portable
# folders' include paths only (no platform/linux folder: nothing there is the MCU's).

MCU_DIR := platform/cortex-m
MCU_FLASH_IMG := $(BUILD)/mcu/flash.img
MCU_PORTABLE_SRC := $(APP_SRC) $(CAN_SRC) firmware/config/vehicle_file.c firmware/flash/flash_slots.c \
                    $(CORE_SRC) $(MCU_DIR)/mcu_app.c $(MCU_DIR)/flash_mem_dev.c
MCU_ARM_SRC := $(MCU_DIR)/mcu_main.c $(MCU_DIR)/semihost_file.c $(MCU_DIR)/mcu_sbrk.c $(MCU_DIR)/systick_meter.c \
               $(sort $(wildcard platform/cortex-m/rt/*.c))
MCU_INC := -I$(MCU_DIR) $(APP_INC) $(CORE_INC) $(CAN_INC) $(FLASH_PORTABLE_INC) -Iplatform/cortex-m/rt

# the slot image: the default table written twice, so slot B (sequence 2) is the active one
$(MCU_FLASH_IMG): $(BUILD)/tables/sedan.bin tables/sedan.toml $(LATCTL_FLASH)
	@mkdir -p $(@D)
	rm -f $@
	$(LATCTL_FLASH) write $@ $(BUILD)/tables/sedan.bin --vehicle tables/sedan.toml --image-kib 32 > /dev/null
	$(LATCTL_FLASH) write $@ $(BUILD)/tables/sedan.bin --vehicle tables/sedan.toml > /dev/null

$(eval $(call objects,mcu-m4f,m4f,,$(MCU_INC),$(CAN_GEN_HDRS)))

$(OBJ)/mcu-m4f/flash_region.o: $(MCU_DIR)/flash_region.S $(MCU_FLASH_IMG)
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) -DLATCTL_FLASH_IMAGE_PATH='"$(MCU_FLASH_IMG)"' -c $< -o $@

MCU_M4F_ELF := $(BUILD)/mcu/mcu-m4f.elf
MCU_M4F_OBJ := $(patsubst %.c,$(OBJ)/mcu-m4f/%.o,$(MCU_PORTABLE_SRC) $(MCU_ARM_SRC) $(CAN_GEN_SRC)) \
               $(OBJ)/mcu-m4f/flash_region.o

$(MCU_M4F_ELF): $(MCU_M4F_OBJ) platform/cortex-m/rt/mps2-an386.ld platform/cortex-m/rt/sections.ld
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_FLAGS) $(ARM_LDFLAGS) --specs=nosys.specs -T platform/cortex-m/rt/mps2-an386.ld $(filter %.o,$^) -o $@ -lm

# The Cortex-M0 image: the same sources with the fixed-point core (-DAPP_CORE_FIXED=1, app_core.h),
# Cortex-M0 code (ARMv6-M, soft-float for the app's float parts). It runs on qemu's mps2-an385
# (a Cortex-M3, which executes ARMv6-M code as a Cortex-M0 does: the same instructions, the same
# results and counts) with the an386's memory map: qemu's only Cortex-M0 board, the microbit, has
# 16 KiB of RAM, less than the replay's trajectory and its Q copy need.
MCU_FIXED_DEF := -DAPP_CORE_FIXED=1 $(COREQ_INC)

$(eval $(call objects,mcu-m0,m0,,$(MCU_FIXED_DEF) $(MCU_INC),$(CAN_GEN_HDRS)))

$(OBJ)/mcu-m0/flash_region.o: $(MCU_DIR)/flash_region.S $(MCU_FLASH_IMG)
	@mkdir -p $(@D)
	$(ARM_CC) $(M0_FLAGS) -DLATCTL_FLASH_IMAGE_PATH='"$(MCU_FLASH_IMG)"' -c $< -o $@

MCU_M0_ELF := $(BUILD)/mcu/mcu-m0.elf
MCU_M0_OBJ := $(patsubst %.c,$(OBJ)/mcu-m0/%.o,$(MCU_PORTABLE_SRC) $(COREQ_SRC) $(MCU_ARM_SRC) \
                                               $(CAN_GEN_SRC)) $(OBJ)/mcu-m0/flash_region.o

$(MCU_M0_ELF): $(MCU_M0_OBJ) platform/cortex-m/rt/mps2-an386.ld platform/cortex-m/rt/sections.ld
	@mkdir -p $(@D)
	$(ARM_CC) $(M0_FLAGS) $(ARM_LDFLAGS) --specs=nosys.specs -T platform/cortex-m/rt/mps2-an386.ld $(filter %.o,$^) -o $@ -lm

# the host's build of the fixed-core app: the same main loop and sources, -DAPP_CORE_FIXED=1
# (never with --coverage: app_core.c's functions sit at other lines in this variant, and gcovr
# cannot merge two layouts of one file; the coverage build measures the float app)
MCU_APP_HOST_FIXED := $(BIN)/mcu-app-host-fixed
MCU_HOST_FIXED_SRC := $(MCU_DIR)/host_main.c $(MCU_PORTABLE_SRC) $(COREQ_SRC) $(CAN_GEN_SRC)
$(eval $(call objects,mcu-host-fixed,nocov,,$(MCU_FIXED_DEF) $(MCU_INC),$(CAN_GEN_HDRS)))

$(MCU_APP_HOST_FIXED): $(patsubst %.c,$(OBJ)/mcu-host-fixed/%.o,$(MCU_HOST_FIXED_SRC))
	@mkdir -p $(@D)
	$(CC) $(KIND_FLAGS_nocov) $^ $(filter-out --coverage,$(LDLIBS)) -o $@

MCU_APP_HOST := $(BIN)/mcu-app-host
$(eval $(call objects,mcu-host,plain,,$(MCU_INC),$(CAN_GEN_HDRS)))

$(MCU_APP_HOST): $(patsubst %.c,$(OBJ)/mcu-host/%.o,$(MCU_DIR)/host_main.c $(MCU_DIR)/mcu_app.c \
                                                    $(MCU_DIR)/flash_mem_dev.c) \
                 $(APP_LIB) $(CONFIG_LIB) $(FLASH_LIB) $(CAN_LIB) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

MCU_STREAM_TOOL := $(BIN)/latctl-mcu-stream
$(eval $(call objects,mcu-stream,plain,,-I$(MCU_DIR) -Ihost_tools/replay -Ihost_tools/common \
                                         $(CORE_INC) $(CAN_INC),$(CAN_GEN_HDRS)))

$(MCU_STREAM_TOOL): $(patsubst %.c,$(OBJ)/mcu-stream/%.o,host_tools/mcu/latctl_mcu_stream.c \
                        host_tools/replay/candump_log.c host_tools/common/traj_csv.c) $(CAN_LIB) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

.PHONY: mcu test-mcu-replay
mcu: $(MCU_M4F_ELF) $(MCU_M0_ELF) $(MCU_APP_HOST) $(MCU_APP_HOST_FIXED) $(MCU_STREAM_TOOL)

test-mcu-replay: $(DEPS_STAMP) mcu $(VCAN_RUN) $(LATCTLD) $(BUILD)/tables/sedan.bin
	$(VENV)/bin/pytest -q tests/mcu

BINS += $(MCU_M4F_ELF) $(MCU_M0_ELF) $(MCU_APP_HOST) $(MCU_APP_HOST_FIXED) $(MCU_STREAM_TOOL)
HELP_LINES += mcu:the-Cortex-M4F-app-image,-its-host-build-and-the-stream-converter \
              test-mcu-replay:recorded-HIL-sessions-replayed-on-the-Cortex-M4F-image,-bit-for-bit

# Benchmark 6: image sizes and whole-app instructions per cycle on both images, over the
# sessions test-mcu-replay recorded (one VM boot records them when they are missing).
MCU_REC := $(BUILD)/mcu-replay/rec
$(MCU_REC)/manifest.json: | $(VCAN_RUN) $(LATCTLD)
	@mkdir -p $(@D)
	$(VCAN_RUN) --timeout 1500 -- $(PY) tests/mcu/record_session.py $(MCU_REC) iso-dlc-60 s-curve \
	    fault-bad-checksum eps-perm-fault driver-override

.PHONY: bench-mcu
bench-mcu: $(MCU_M4F_ELF) $(MCU_M0_ELF) $(MCU_STREAM_TOOL) $(MCU_REC)/manifest.json $(DEPS_STAMP)
	$(PY) bench/mcu_app_cost.py "$(QEMU_ARM) -icount shift=0" $(MCU_M4F_ELF) $(MCU_M0_ELF) \
	    $(MCU_STREAM_TOOL) $(MCU_REC)

BENCHES := $(filter-out bench-results,$(BENCHES)) bench-mcu bench-results
TESTS += test-mcu-replay
HELP_LINES += bench-mcu:MCU-image-sizes-and-whole-app-instructions-per-cycle-(M4F,-M0)
