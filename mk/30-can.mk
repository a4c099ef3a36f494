# mk/30-can.mk — the CAN layer (firmware/can/ on the codec cantools generates from dbc/latctl.dbc)
# and the trajectory shared-memory reader/writer (platform/linux/shm/).
#   CAN_LIB + CAN_INC: link $(CAN_LIB) -lm, compile with $(CAN_INC) (can_frames.h, can_counter.h,
#                      crc8_j1850.h, and the generated latctl.h)
#   SHM_LIB + SHM_INC: link $(SHM_LIB) (plain C11 + POSIX shm), compile with $(SHM_INC)
# Tests: test-unit-can (cmocka: CRC, counter, frames, shm validation + seqlock stress) and
# test-unit-can-asan (the same under ASan+UBSan); tests/python/test_dbc_codec.py and test_crc.py
# drive $(CAN_CODEC_CLI), test_traj_shm_c_interop.py drives $(SHM_CLI); they run in the shared
# test-python target.
# Objects in the plain kind of mk/04-build-kinds.mk (-MMD dependencies); CAN_HDRS and SHM_HDRS
# stay for the fragments whose programs still list headers by hand.

CAN_DBC := dbc/latctl.dbc
CAN_GEN_SRC := $(GEN)/latctl.c
CAN_GEN_HDRS := $(GEN)/latctl.h $(GEN)/latctl_limits.h
CAN_INC := -Ifirmware/can -I$(GEN)
CAN_SRC := $(sort $(wildcard firmware/can/*.c))
CAN_HDRS := $(wildcard firmware/can/*.h) $(CAN_GEN_HDRS)
CAN_OBJ := $(patsubst firmware/can/%.c,$(OBJ)/can/%.o,$(CAN_SRC)) $(OBJ)/can/gen/latctl.o
CAN_LIB := $(BUILD)/lib/liblatcan.a

SHM_INC := -Iplatform/linux/shm -Ifirmware/core
SHM_SRC := $(sort $(wildcard platform/linux/shm/*.c))
SHM_HDRS := $(wildcard platform/linux/shm/*.h) firmware/core/lat_types.h
SHM_OBJ := $(patsubst platform/linux/shm/%.c,$(OBJ)/shm/%.o,$(SHM_SRC))
SHM_LIB := $(BUILD)/lib/liblattrajshm.a

# The codec is generated, never committed: cantools names everything latctl_* (--database-name).
$(GEN)/latctl.c $(GEN)/latctl.h &: $(CAN_DBC) $(DEPS_STAMP)
	@mkdir -p $(GEN)
	$(VENV)/bin/python -m cantools generate_c_source --database-name latctl -o $(GEN) $(CAN_DBC)

$(GEN)/latctl_limits.h: $(CAN_DBC) firmware/can/dbc_limits_gen.py $(DEPS_STAMP)
	@mkdir -p $(GEN)
	$(VENV)/bin/python firmware/can/dbc_limits_gen.py $(CAN_DBC) $@

$(eval $(call objects,can/gen,plain,$(GEN)/,-I$(GEN),$(CAN_GEN_HDRS)))
$(eval $(call objects,can,plain,firmware/can/,$(CAN_INC),$(CAN_GEN_HDRS)))

$(CAN_LIB): $(CAN_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

$(eval $(call objects,shm,plain,platform/linux/shm/,$(SHM_INC)))

$(SHM_LIB): $(SHM_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

# ---- tests ----------------------------------------------------------------------------------
# codec_cli: frames in and out as hex on stdin/stdout, so the Python tests can check the C
# layer against cantools (see tests/unit/can/codec_cli.c).
CAN_CODEC_CLI := $(BUILD)/tests/codec_cli
$(eval $(call objects,can-cli,plain,tests/unit/can/,$(CAN_INC),$(CAN_GEN_HDRS)))

$(CAN_CODEC_CLI): $(OBJ)/can-cli/codec_cli.o $(CAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

# traj_shm_cli: the C shm reader/writer for tests/python/test_traj_shm_c_interop.py.
SHM_CLI := $(BUILD)/tests/traj_shm_cli
$(eval $(call objects,shm-cli,plain,tests/unit/shm/,$(SHM_INC)))

$(SHM_CLI): $(OBJ)/shm-cli/traj_shm_cli.o $(SHM_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

# The shm tests run in this suite too (the shm library is this fragment's).
CAN_TEST_NAMES := test_crc8 test_can_counter test_can_frames
CAN_TESTS := $(CAN_TEST_NAMES:%=tests/unit/can/%.c) \
             $(addprefix tests/unit/shm/,test_traj_shm_check.c test_traj_shm_stress.c)
# Tests link the sources directly (not the libraries) so that the ASan kind instruments them.
CAN_TEST_SRC := $(CAN_SRC) $(CAN_GEN_SRC) $(SHM_SRC)
$(eval $(call unit_tests,can,$(CAN_TESTS),$(CAN_TEST_SRC),$(CAN_INC) $(SHM_INC) -pthread,\
                         -lcmocka -pthread,,$(CAN_GEN_HDRS)))
CAN_TEST_BINS := $(can_UNIT_BINS)
CAN_TEST_DIR := $(BUILD)/tests/can

BINS += $(CAN_LIB) $(SHM_LIB) $(CAN_CODEC_CLI) $(SHM_CLI)
TESTS += test-unit-can test-unit-can-asan
HELP_LINES += $(CAN_LIB):CAN-frames-on-the-generated-codec $(SHM_LIB):trajectory-shm-reader+writer \
              test-unit-can:cmocka-CRC,counter,frames,shm-tests test-unit-can-asan:the-same-under-ASan+UBSan
