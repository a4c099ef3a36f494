# mk/40-daemon.mk — latctld, the SocketCAN daemon (platform/linux/daemon/), and its cmocka tests.
#   $(LATCTLD)                 the daemon: daemon objects + vehicle_file + the app (per-cycle
#                              logic), CAN, shm, flash (table sources), core libraries
#   test-unit-daemon           tests/unit/daemon/: trajectory input on real shm
#   test-unit-daemon-asan      the same under ASan+UBSan, no recovery
# The CLI / start-up error / vcan smoke tests are tests/python/test_latctld_cli.py (test-python).
#
# The flash fragment (45) is read after this one, so its variables are expanded a second time
# in prerequisite lists ($$(FLASH_LIB)): .SECONDEXPANSION only changes prerequisites with $$.

.SECONDEXPANSION:

LATCTLD := $(BIN)/latctld
DAEMON_SRC := $(sort $(wildcard platform/linux/daemon/*.c))
DAEMON_HDRS := $(wildcard platform/linux/daemon/*.h) $(wildcard firmware/core/*.h) \
               firmware/config/vehicle_file.h
DAEMON_OBJ := $(patsubst platform/linux/daemon/%.c,$(OBJ)/daemon/%.o,$(DAEMON_SRC))
DAEMON_INC = -Iplatform/linux/daemon $(APP_INC) $(TELEMETRY_INC) $(CORE_INC) -Ifirmware/config -Iplatform/linux/config $(CAN_INC) $(SHM_INC) $(FLASH_INC)

$(OBJ)/daemon/%.o: platform/linux/daemon/%.c $(DAEMON_HDRS) $(APP_HDRS) $(CAN_GEN_HDRS) $$(LCM_GEN_C) $$(FLASH_HDRS) $(SHM_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(DAEMON_INC) -c $< -o $@

$(LATCTLD): $(DAEMON_OBJ) $$(CONFIG_LIB) $(APP_LIB) $(CAN_LIB) $(SHM_LIB) $$(FLASH_LIB) \
            $$(FLASH_BUILTIN_OBJ) $(CORE_LIB) $$(TELEMETRY_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(DAEMON_OBJ) $(CONFIG_LIB) $(APP_LIB) $(CAN_LIB) $(SHM_LIB) $(FLASH_LIB) \
	    $(FLASH_BUILTIN_OBJ) $(CORE_LIB) $(TELEMETRY_LIB) $(TELEMETRY_LDLIBS) $(LDLIBS) -o $@

# ---- tests ----------------------------------------------------------------------------------
# Each test links the daemon modules it needs (no main, loop, sockets) and the sources of the
# layers under them, so the ASan flavour instruments everything it runs. The per-cycle logic's
# own tests are test-unit-app (mk/35-app.mk).
DAEMON_TEST_NAMES := test_traj_input
DAEMON_TEST_UNITS := $(addprefix platform/linux/daemon/,traj_input.c cycle_stats.c) $(APP_SRC)
DAEMON_TEST_SRC = $(DAEMON_TEST_UNITS) firmware/config/vehicle_file.c platform/linux/config/vehicle_file_load.c $(CAN_SRC) $(CAN_GEN_SRC) $(SHM_SRC) \
                  $(CORE_SRC)
DAEMON_TEST_DIR := $(BUILD)/tests/daemon
DAEMON_ASAN_DIR := $(BUILD)/tests/daemon-asan
DAEMON_ASAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
DAEMON_TEST_DEPS = $(wildcard tests/unit/daemon/*.h) $(DAEMON_TEST_SRC) $(DAEMON_HDRS) \
                   $(CAN_GEN_HDRS)

$(DAEMON_TEST_DIR)/test_%: tests/unit/daemon/test_%.c $$(DAEMON_TEST_DEPS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(DAEMON_INC) -Itests/unit/daemon $< $(DAEMON_TEST_SRC) -lcmocka $(LDLIBS) -o $@
$(DAEMON_ASAN_DIR)/test_%: tests/unit/daemon/test_%.c $$(DAEMON_TEST_DEPS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(DAEMON_ASAN_FLAGS) $(DAEMON_INC) -Itests/unit/daemon $< $(DAEMON_TEST_SRC) \
	    -lcmocka $(LDLIBS) -o $@

.PHONY: test-unit-daemon test-unit-daemon-asan
test-unit-daemon: $(addprefix $(DAEMON_TEST_DIR)/,$(DAEMON_TEST_NAMES))
	@set -e; for t in $^; do echo "-- $$t"; $$t; done
test-unit-daemon-asan: $(addprefix $(DAEMON_ASAN_DIR)/,$(DAEMON_TEST_NAMES))
	@set -e; for t in $^; do echo "-- $$t"; ASAN_OPTIONS=detect_leaks=1 $$t; done

BINS += $(LATCTLD)
TESTS += test-unit-daemon test-unit-daemon-asan
HELP_LINES += $(LATCTLD):the-CAN-daemon-(latctld---help) \
              test-unit-daemon:cmocka-trajectory-input-on-real-shm \
              test-unit-daemon-asan:the-same-under-ASan+UBSan
