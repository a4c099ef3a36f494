# mk/65-sim.mk — the product's cycle in-process: build/lib/liblatctl_sim.so (host_tools/sim/
# latctl_sim.c over firmware/app + can + the generated codec + core + config + the shm point
# checks, all compiled again with -fPIC), loaded with ctypes by latctl/emulator/c_cycle.py for
# `latctl-scenario run --offline` and `latctl-scenario sweep`. Only latctl_sim_* is exported.
#   sweep        `latctl-scenario sweep` with SWEEP_DRAWS (500) draws; report in build/sweep/
#   test-sweep   tests/python/test_sweep*.py alone (they also run in test-python)

SIM_LIB := $(BUILD)/lib/liblatctl_sim.so
SIM_SRC := host_tools/sim/latctl_sim.c $(APP_SRC) $(CAN_SRC) $(CORE_SRC) \
           firmware/config/vehicle_file.c platform/linux/config/vehicle_file_load.c platform/linux/shm/traj_shm_check.c
SIM_PIC_OBJ := $(patsubst %.c,$(OBJ)/pic/%.o,$(SIM_SRC) $(CAN_GEN_SRC))
SIM_INC := -Ihost_tools/sim $(APP_INC) $(CORE_INC) $(CAN_INC) $(CONFIG_INC) $(SHM_INC)

# the plain kind of mk/04-build-kinds.mk with -fPIC, in a tree of its own (-MMD dependencies)
$(eval $(call objects,pic,plain,,-fPIC $(SIM_INC),$(CAN_GEN_HDRS)))
# the API's four functions are the only exported symbols (a version script, not attributes in
# the firmware's headers)
$(SIM_LIB): $(SIM_PIC_OBJ) host_tools/sim/latctl_sim.map
	@mkdir -p $(@D)
	$(CC) -shared -Wl,--version-script=host_tools/sim/latctl_sim.map $(SIM_PIC_OBJ) -o $@ $(LDLIBS)

SWEEP_DRAWS ?= 500
SWEEP_WORKERS ?= 2
SWEEP_OUT := $(BUILD)/sweep

.PHONY: sweep test-sweep
sweep: $(DEPS_STAMP)
	@$(MAKE) --no-print-directory all
	OPENBLAS_NUM_THREADS=1 $(VENV)/bin/latctl-scenario sweep --draws $(SWEEP_DRAWS) \
	    --workers $(SWEEP_WORKERS) --out $(SWEEP_OUT)
test-sweep: $(DEPS_STAMP)
	@$(MAKE) --no-print-directory all
	OPENBLAS_NUM_THREADS=1 PYTHONPATH=$(CURDIR)/host_tools/python \
	    $(VENV)/bin/pytest -q tests/python/test_sweep.py

BINS += $(SIM_LIB)
HELP_LINES += $(SIM_LIB):the-latctld-frame-trigger-cycle-in-process-(ctypes) \
              sweep:robustness-sweep,-SWEEP_DRAWS-random-vehicles+EPS,-report-in-build/sweep/ \
              test-sweep:the-sweep-tests-alone
