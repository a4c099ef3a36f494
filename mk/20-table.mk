# mk/20-table.mk — the vehicle-file parser, the gain-table generator and the offline stepper.
#   CONFIG_LIB + CONFIG_INC  firmware/config/ (vehicle_file.h); link $(CONFIG_LIB) $(CORE_LIB) -lm
#   $(BIN)/latctl-table      gen / dump / info (host_tools/table/, C++17 + Eigen 3): the gains and
#                            each row's stability certificate (gen refuses an unstable table)
#   $(BIN)/latctl-step       the core over CSV rows (host_tools/step/)
#   $(BUILD)/tables/NAME.bin every tables/NAME.toml solved (`make tables`; the 5000-row uniform
#                            lecture table takes ≈ 30 s of CPU); tables-update copies the
#                            regenerated tables/sedan.bin over the committed one
# Tests: test-unit-config (cmocka, the parser; -asan: under ASan+UBSan), test-table-files (committed table == regenerated,
# size bound, certificate report and refusal, CLI errors; tests/python/test_table_files.py). The
# gains and certificate against scipy/numpy: tests/python/test_table_vs_scipy.py and
# test_actuator_design.py (in test-python).

EIGEN_INC := -isystem /usr/include/eigen3
CONFIG_INC := -Ifirmware/config -Iplatform/linux/config
CONFIG_LIB := $(BUILD)/lib/liblatconfig.a
CONFIG_HDRS := firmware/config/vehicle_file.h platform/linux/config/vehicle_file_load.h firmware/core/lat_table.h firmware/core/lat_types.h

# the config library's objects in the plain kind of mk/04-build-kinds.mk, one tree for both
# folders (make takes the rule whose source exists); CONFIG_HDRS stays for the C++ table tool
# and the programs that still list headers by hand
$(eval $(call objects,config,plain,firmware/config/,$(CORE_INC) $(CONFIG_INC)))
$(eval $(call objects,config,plain,platform/linux/config/,$(CORE_INC) $(CONFIG_INC)))

$(CONFIG_LIB): $(OBJ)/config/vehicle_file.o $(OBJ)/config/vehicle_file_load.o
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

TABLE_TOOL := $(BIN)/latctl-table
TABLE_SRC := $(sort $(wildcard host_tools/table/*.cpp))
TABLE_OBJ := $(patsubst host_tools/table/%.cpp,$(OBJ)/table/%.o,$(TABLE_SRC))

$(OBJ)/table/%.o: host_tools/table/%.cpp $(wildcard host_tools/table/*.hpp) $(CONFIG_HDRS)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(EIGEN_INC) $(CORE_INC) $(CONFIG_INC) -c $< -o $@

$(TABLE_TOOL): $(TABLE_OBJ) $(CONFIG_LIB) $(CORE_LIB)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $^ -o $@ $(LDLIBS)

# latctl-step reads tables through table_source_load (file, slot image or builtin: mk/45-flash.mk,
# read after this fragment, hence $$ and second expansion) and trajectories through
# host_tools/common/traj_csv.c (shared with latctl-replay).
.SECONDEXPANSION:
STEP_TOOL := $(BIN)/latctl-step
STEP_SRC := $(sort $(wildcard host_tools/step/*.c)) host_tools/common/traj_csv.c
STEP_INC = $(CORE_INC) $(CONFIG_INC) $(FLASH_INC) -Ihost_tools/common -Ihost_tools/step

$(STEP_TOOL): $(STEP_SRC) $(wildcard host_tools/step/*.h) host_tools/common/traj_csv.h \
              $(CONFIG_LIB) $$(FLASH_LIB) $$(FLASH_BUILTIN_OBJ) $(CORE_LIB) $(CONFIG_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(STEP_INC) $(STEP_SRC) $(CONFIG_LIB) $(FLASH_LIB) $(FLASH_BUILTIN_OBJ) \
	    $(CORE_LIB) -o $@ $(LDLIBS)

# Every vehicle file solved into build/tables/; the committed tables/sedan.bin must equal its
# regenerated copy (test-table-files).
TABLE_BINS := $(patsubst tables/%.toml,$(BUILD)/tables/%.bin,$(sort $(wildcard tables/*.toml)))

$(BUILD)/tables/%.bin: tables/%.toml $(TABLE_TOOL)
	@mkdir -p $(@D)
	$(TABLE_TOOL) gen $< -o $@

.PHONY: tables tables-update test-table-files
tables: $(TABLE_BINS)

tables-update: $(BUILD)/tables/sedan.bin
	cp $< tables/sedan.bin

# The parser, the file loader and the table lookup, from their sources in both kinds.
CONFIG_TEST_SRC := firmware/config/vehicle_file.c platform/linux/config/vehicle_file_load.c $(CORE_SRC) \
                   $(LIBC_FAULT_SRC)
$(eval $(call unit_tests,config,tests/unit/config/test_vehicle_file.c,$(CONFIG_TEST_SRC),\
                         $(CORE_INC) $(CONFIG_INC) $(LIBC_FAULT_INC),-lcmocka $(LIBC_FAULT_LDFLAGS)))
CONFIG_TEST := $(config_UNIT_BINS)

# Also part of test-python (which runs all of tests/python), so not in TESTS a second time.
test-table-files: $(TABLE_TOOL) $(TABLE_BINS) $(DEPS_STAMP)
	$(VENV)/bin/pytest -q tests/python/test_table_files.py

BINS += $(CONFIG_LIB) $(TABLE_TOOL) $(STEP_TOOL) $(TABLE_BINS)
TESTS += test-unit-config test-unit-config-asan
HELP_LINES += latctl-table:gen/dump/info-gain-tables-(build/bin/latctl-table) \
              latctl-step:run-the-core-over-CSV-rows-(build/bin/latctl-step) \
              tables:solve-every-tables/NAME.toml-into-build/tables/NAME.bin \
              tables-update:copy-the-regenerated-sedan.bin-over-tables/sedan.bin \
              test-unit-config:cmocka-tests-of-the-vehicle-file-parser \
              test-unit-config-asan:the-same-under-ASan+UBSan \
              test-table-files:committed-table-equals-regenerated,-size,-CLI-errors
