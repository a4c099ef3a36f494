# mk/40-daemon.mk — latctld, the SocketCAN daemon (platform/linux/daemon/), and its cmocka tests.
#   $(LATCTLD)                 the daemon: daemon objects + vehicle_file + the app (per-cycle
#                              logic), CAN, shm, flash (table sources), core libraries
#   test-unit-daemon           tests/unit/daemon/: trajectory input on real shm, the command line,
#                              the trace, the socket's host-testable parts, the event loop
#   test-unit-daemon-asan      the same under ASan+UBSan, no recovery
# The CLI / start-up error / vcan smoke tests are tests/python/test_latctld_cli.py (test-python).
#
# The flash fragment (45) is read after this one, so its variables are expanded a second time
# in prerequisite lists ($$(FLASH_LIB)): .SECONDEXPANSION only changes prerequisites with $$.

.SECONDEXPANSION:

LATCTLD := $(BIN)/latctld
DAEMON_SRC := $(sort $(wildcard platform/linux/daemon/*.c))
DAEMON_OBJ := $(patsubst platform/linux/daemon/%.c,$(OBJ)/daemon/%.o,$(DAEMON_SRC))
DAEMON_INC = -Iplatform/linux/daemon $(APP_INC) $(TELEMETRY_INC) $(CORE_INC) -Ifirmware/config -Iplatform/linux/config $(CAN_INC) $(SHM_INC) $(FLASH_INC)

# the plain kind's object rule (mk/04-build-kinds.mk: -MMD dependencies); the include folders
# are expanded when a compile runs, and the generated LCM types (mk/48, read later) are made
# first through the second expansion ($$$$ reaches the rule as $$)
$(eval $(call objects,daemon,plain,platform/linux/daemon/,$$(DAEMON_INC),$(CAN_GEN_HDRS) $$$$(LCM_GEN_C)))

$(LATCTLD): $(DAEMON_OBJ) $$(CONFIG_LIB) $(APP_LIB) $(CAN_LIB) $(SHM_LIB) $$(FLASH_LIB) \
            $$(FLASH_BUILTIN_OBJ) $(CORE_LIB) $$(TELEMETRY_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(DAEMON_OBJ) $(CONFIG_LIB) $(APP_LIB) $(CAN_LIB) $(SHM_LIB) $(FLASH_LIB) \
	    $(FLASH_BUILTIN_OBJ) $(CORE_LIB) $(TELEMETRY_LIB) $(TELEMETRY_LDLIBS) $(LDLIBS) -o $@

# ---- tests ----------------------------------------------------------------------------------
# Each test links the daemon modules but main.c, and the sources of the layers under them, so the
# ASan flavour instruments everything it runs (the table sources and the telemetry publisher come
# as their libraries). The loop runs on a Unix socket pair standing in for CAN_RAW
# (test_loop.c). The per-cycle logic's own tests are test-unit-app (mk/35-app.mk).
DAEMON_TESTS := $(addprefix tests/unit/daemon/,test_traj_input.c test_cli.c test_trace.c \
                  test_can_socket.c test_loop.c test_table_load.c test_rt.c \
                  test_cycle_stats.c)
DAEMON_TEST_SRC = $(addprefix platform/linux/daemon/,traj_input.c cycle_stats.c cli.c trace.c \
                  can_socket.c table_load.c loop.c cycle_telemetry.c rt.c) $(APP_SRC) \
                  firmware/config/vehicle_file.c platform/linux/config/vehicle_file_load.c \
                  $(CAN_SRC) $(CAN_GEN_SRC) $(SHM_SRC) $(CORE_SRC)
# $$: DAEMON_INC names the include folders of fragments read after this one (flash, telemetry)
$(eval $(call unit_tests,daemon,$(DAEMON_TESTS),$(DAEMON_TEST_SRC),\
                         $$(DAEMON_INC) -Itests/unit/daemon -Itests/unit/app,\
                         -lcmocka -llcm -lpthread,,$(CAN_GEN_HDRS)))
DAEMON_TEST_BINS := $(daemon_UNIT_BINS)
# The table sources and the telemetry publisher as their fragments build them (linked after the
# objects: $$^ lists these prerequisites last), and the LCM headers daemon.h includes.
$(daemon_UNIT_BINS) $(daemon-asan_UNIT_BINS): $$(FLASH_LIB) $$(FLASH_BUILTIN_OBJ) $$(TELEMETRY_LIB)
$(daemon_UNIT_OBJ) $(daemon-asan_UNIT_OBJ) $(foreach k,daemon daemon-asan,\
    $(patsubst %.c,$(OBJ)/unit/$(k)/%.o,$(DAEMON_TESTS))): | $$(LCM_GEN_C)

BINS += $(LATCTLD)
TESTS += test-unit-daemon test-unit-daemon-asan
HELP_LINES += $(LATCTLD):the-CAN-daemon-(latctld---help) \
              test-unit-daemon:cmocka-shm-input/command-line/trace/socket/event-loop \
              test-unit-daemon-asan:the-same-under-ASan+UBSan
