# latctl-replay: a recorded latctld session re-run offline, STEERING_CMD checked bit for bit.
# It links the pure per-cycle application code latctld runs (no sockets, no clock).

LATCTL_REPLAY := $(BIN)/latctl-replay
REPLAY_SRC := host_tools/replay/latctl_replay.c host_tools/replay/candump_log.c \
              host_tools/common/traj_csv.c
REPLAY_INC := -Ihost_tools/replay -Ihost_tools/common $(APP_INC) $(CORE_INC) -Ifirmware/config -Iplatform/linux/config \
              $(CAN_INC) $(FLASH_INC)

$(LATCTL_REPLAY): $(REPLAY_SRC) $(wildcard host_tools/replay/*.h host_tools/common/*.h) \
                  $(APP_LIB) $(CONFIG_LIB) $(CAN_LIB) $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(REPLAY_INC) $(REPLAY_SRC) $(APP_LIB) $(CONFIG_LIB) \
	    $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) $(CAN_LIB) $(CORE_LIB) $(LDLIBS) -o $@

BINS += $(LATCTL_REPLAY)
HELP_LINES += $(LATCTL_REPLAY):re-run-a-recorded-CAN-log-offline,-bit-exact

# One VM boot records a lock-step lane change (CAN log + latctld's LCM log); the host replays it
# bit for bit and checks the telemetry against the bus and the trace.
.PHONY: test-replay
test-replay: $(DEPS_STAMP) $(VCAN_RUN) $(LATCTLD) $(LATCTL_REPLAY) $(BUILD)/tables/sedan.bin $(LCM_PY_STAMP)
	$(VENV)/bin/pytest -q tests/hil/test_replay_telemetry.py
TESTS += test-replay
HELP_LINES += test-replay:record-a-vcan-session,-replay-it-bit-exact,-check-its-LCM-telemetry
