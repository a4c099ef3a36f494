# mk/35-app.mk — firmware/app/: latctld's per-cycle logic between socket and socket (frame checks,
# sample assembly, fault state machine, one cycle around the core, the output frames). No I/O
# and no clock, so the daemon, latctl-replay and the fuzzers run the very same code.
#   APP_LIB + APP_INC      link $(APP_LIB) $(CAN_LIB) $(CORE_LIB) -lm
#   test-unit-app          tests/unit/app/ (cmocka; frames packed by the DBC-generated codec)
#   test-unit-app-asan     the same under ASan+UBSan, no recovery

# The safety envelope (firmware/safety, mk/34-safety.mk) is part of the app: the transmit point
# is output.c's, so everything that runs the cycle carries it.
APP_SRC := $(sort $(wildcard firmware/app/*.c)) $(SAFETY_SRC)
APP_HDRS := $(wildcard firmware/app/*.h) $(SAFETY_HDRS) firmware/config/vehicle_file.h
APP_OBJ := $(patsubst firmware/%.c,$(OBJ)/app/%.o,$(APP_SRC))
APP_LIB := $(BUILD)/lib/liblatapp.a
# portable folders only (the MCU image compiles with it); a Linux program that loads the vehicle
# file adds $(CONFIG_INC)
APP_INC := -Ifirmware/app $(SAFETY_INC) -Ifirmware/config

# the library's objects in the plain kind of mk/04-build-kinds.mk (-MMD dependencies; APP_HDRS
# stays for the fragments whose programs still list headers by hand)
$(eval $(call objects,app,plain,firmware/,$(APP_INC) $(CORE_INC) $(CAN_INC),$(CAN_GEN_HDRS)))

$(APP_LIB): $(APP_OBJ)
	@mkdir -p $(@D)
	$(AR) rcs $@ $^

APP_TESTS := $(addprefix tests/unit/app/,test_faults.c test_inputs.c test_frame_rx.c test_cycle.c \
                                         test_engage.c test_actuator_monitor.c)
APP_TEST_SRC = $(APP_SRC) firmware/config/vehicle_file.c platform/linux/config/vehicle_file_load.c \
               $(CAN_SRC) $(CAN_GEN_SRC) $(CORE_SRC)
APP_TEST_INC = $(APP_INC) $(CONFIG_INC) $(CORE_INC) $(CAN_INC) -Itests/unit/app
$(eval $(call unit_tests,app,$(APP_TESTS),$(APP_TEST_SRC),$(APP_TEST_INC),-lcmocka,\
                         $(BUILD)/tables/sedan.bin,$(CAN_GEN_HDRS)))
APP_TEST_BINS := $(app_UNIT_BINS)

BINS += $(APP_LIB)
TESTS += test-unit-app test-unit-app-asan
HELP_LINES += test-unit-app:cmocka-inputs,faults,frame-checks,engage,actuator-monitor,one-cycle-(firmware/app) \
              test-unit-app-asan:the-same-under-ASan+UBSan
