# mk/60-vcan.mk — vcan-run: real vcan interfaces natively or in a qemu VM (host_tools/vm/).
#   $(BIN)/vcan-run  a symlink to host_tools/vcan-run (stdlib Python; finds host_tools/vm/)
#   vcan-cache       fetch Debian's 6.1 kernel and build the VM initramfs into .cache/vcan-vm/
#   test-vcan        tests/hil/test_vcan_run.py: streams, status, env, vcan, shm, mtdram, timeout

VCAN_RUN := $(BIN)/vcan-run

$(VCAN_RUN): host_tools/vcan-run
	@mkdir -p $(@D)
	ln -sfr $< $@

.PHONY: vcan-cache test-vcan
vcan-cache:
	python3 host_tools/vm/kernel_cache.py

test-vcan: $(VCAN_RUN) $(DEPS_STAMP)
	$(VENV)/bin/pytest -q tests/hil/test_vcan_run.py

BINS += $(VCAN_RUN)
TESTS += test-vcan
HELP_LINES += vcan-run:build/bin/vcan-run--ifaces=vcan0,vcan1--mtdram=T:E--timeout=S--CMD:CMD-with-vcan-up \
              vcan-cache:fetch-the-VM-kernel-and-build-its-initramfs-into-.cache/vcan-vm \
              test-vcan:vcan-run-tests,-four-VM-boots
