# Telemetry: LCM message types (platform/linux/telemetry/*.lcm) → C by Debian's lcm-gen into $(GEN)/lcm/,
# Python by the PyPI lcm package's lcm-gen into $(GEN)/lcm/python/latctl_lcm/ (generated files
# only under build/: the tracked package latctl.lcmtypes puts that folder on its path, so the
# types import as latctl.lcmtypes.latctl_lcm), and the non-blocking publisher library the daemon
# links.

LCM_TYPES   := $(wildcard platform/linux/telemetry/*.lcm)
LCM_GEN_DIR := $(GEN)/lcm
LCM_GEN_C   := $(LCM_GEN_DIR)/latctl_lcm_cycle_t.c $(LCM_GEN_DIR)/latctl_lcm_traj_event_t.c
LCM_PY_DIR  := $(LCM_GEN_DIR)/python
LCM_PY_STAMP := $(LCM_PY_DIR)/latctl_lcm/__init__.py

TELEMETRY_LIB := $(BUILD)/lib/liblattelemetry.a
TELEMETRY_INC := -Iplatform/linux/telemetry -I$(LCM_GEN_DIR)
TELEMETRY_LDLIBS := -llcm -lpthread

$(LCM_GEN_C) &: $(LCM_TYPES)
	@mkdir -p $(LCM_GEN_DIR)
	lcm-gen -c --c-cpath $(LCM_GEN_DIR) --c-hpath $(LCM_GEN_DIR) $(LCM_TYPES)

$(LCM_PY_STAMP): $(LCM_TYPES) $(DEPS_STAMP)
	@mkdir -p $(LCM_PY_DIR)
	$(VENV)/bin/lcm-gen -p --ppath $(LCM_PY_DIR) $(LCM_TYPES)

# The generated C is not ours to warn about; our module builds with the strict flags.
$(OBJ)/telemetry/gen/%.o: $(LCM_GEN_DIR)/%.c
	@mkdir -p $(dir $@)
	$(CC) -std=c11 -O2 -g -I$(LCM_GEN_DIR) -c $< -o $@

# ours in the plain kind of mk/04-build-kinds.mk (-MMD dependencies)
$(eval $(call objects,telemetry,plain,platform/linux/telemetry/,$(TELEMETRY_INC),$(LCM_GEN_C)))

TELEMETRY_GEN_OBJS := $(patsubst $(LCM_GEN_DIR)/%.c,$(OBJ)/telemetry/gen/%.o,$(LCM_GEN_C))
TELEMETRY_OBJS := $(OBJ)/telemetry/telemetry.o $(TELEMETRY_GEN_OBJS)

$(TELEMETRY_LIB): $(TELEMETRY_OBJS)
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^

BINS += $(TELEMETRY_LIB) $(LCM_PY_STAMP)
HELP_LINES += telemetry:LCM-types-and-publisher-(platform/linux/telemetry)

TELEMETRY_WRITER := $(BUILD)/tests/telemetry_writer
$(eval $(call objects,telemetry-writer,plain,tests/unit/telemetry/,$(TELEMETRY_INC),$(LCM_GEN_C)))

$(TELEMETRY_WRITER): $(OBJ)/telemetry-writer/telemetry_writer.o $(TELEMETRY_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $^ $(TELEMETRY_LDLIBS) -o $@
BINS += $(TELEMETRY_WRITER)

# test-unit-telemetry[-asan]: the publisher against LCM's own log reader (every accepted record
# published in order, a full ring's drops and refused publishes counted, open failures). The
# generated codec objects join each program's link as extra prerequisites (the link takes $^).
$(eval $(call unit_tests,telemetry,tests/unit/telemetry/test_telemetry.c,\
    platform/linux/telemetry/telemetry.c $(LIBC_FAULT_SRC),$(TELEMETRY_INC) $(LIBC_FAULT_INC),\
    -lcmocka $(TELEMETRY_LDLIBS) $(LIBC_FAULT_LDFLAGS),,$(LCM_GEN_C)))
$(telemetry_UNIT_BINS) $(telemetry-asan_UNIT_BINS): $(TELEMETRY_GEN_OBJS)
TESTS += test-unit-telemetry test-unit-telemetry-asan
HELP_LINES += test-unit-telemetry:cmocka-tests-of-the-LCM-publisher-(order,-full-ring-drops,-publish-errors,-open-failures) \
              test-unit-telemetry-asan:the-same-under-ASan+UBSan

BENCH_TELEMETRY := $(BUILD)/bench/bench_telemetry
$(BENCH_TELEMETRY): tests/unit/telemetry/bench_telemetry.c $(TELEMETRY_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(TELEMETRY_INC) $< $(TELEMETRY_LIB) $(TELEMETRY_LDLIBS) -o $@

.PHONY: bench-telemetry
bench-telemetry: $(BENCH_TELEMETRY)
	@mkdir -p $(BUILD)/bench/telemetry
	$(BENCH_TELEMETRY) $(BUILD)/bench/telemetry 10000
BENCHES += bench-telemetry
HELP_LINES += bench-telemetry:cost-of-the-LCM-publish-in-the-cycle-vs-a-synchronous-publish
