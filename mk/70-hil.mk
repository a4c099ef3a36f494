# mk/70-hil.mk — the vcan HIL harness: the real latctld against the Python vehicle emulator.
#   test-hil  tests/hil/test_scenarios.py + test_faults.py: one VM boot runs every scenario
#             (lock-step; fault-pose-stop and s-curve:realtime in real time); results,
#             CSVs and plots in build/hil/
#   demo      fresh machine to figures: deps, build, vcan (native or VM), the ISO 3888-1 lane
#             change published to shm, latctld + emulator, the figures table and the plot path;
#             the lane change (6.7 m/s²) is beyond ISO 11270, so latctld runs with the track
#             profile tables/sedan-track.toml (the scenario says so: Scenario.vehicle)

DEMO_OUT := $(BUILD)/demo
DEMO_SCENARIO := iso-dlc-60

.PHONY: test-hil demo
test-hil: $(DEPS_STAMP) $(VCAN_RUN) $(LATCTLD) $(BUILD)/tables/sedan.bin
	$(VENV)/bin/pytest -q tests/hil/test_scenarios.py tests/hil/test_faults.py \
	    tests/hil/test_integration.py

demo: $(DEPS_STAMP)
	@$(MAKE) --no-print-directory all
	@rm -rf $(DEMO_OUT)
	$(VCAN_RUN) --timeout 900 -- $(VENV)/bin/latctl-scenario run $(DEMO_SCENARIO) --no-plot \
	    --out $(DEMO_OUT)
	@$(VENV)/bin/latctl-scenario plot $(DEMO_OUT) > /dev/null
	@echo "plot: $(DEMO_OUT)/$(DEMO_SCENARIO).png   (every cycle: $(DEMO_OUT)/$(DEMO_SCENARIO).csv)"

TESTS += test-hil
HELP_LINES += test-hil:HIL-scenarios-and-fault-reactions-over-vcan,-one-VM-boot,-results-in-build/hil/ \
              demo:deps,-build,-vcan,-ISO-lane-change-through-latctld-and-the-emulator,-figures+plot
