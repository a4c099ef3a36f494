# mk/34-safety.mk — firmware/safety/: the ISO 11270 envelope at the transmit point (portable C,
# no dependency on the core, the CAN layer or the vehicle-file parser).
#   SAFETY_SRC + SAFETY_INC  part of APP_SRC / APP_INC (mk/35-app.mk): the app library, its
#                            tests, the daemon, replay and the in-process sim all carry it
#   $(SAFETY_CLI)            the envelope over stdin/stdout, for the independent Python oracle
#                            tests/python/test_safety_envelope.py (≥ 10 000 random triples; it
#                            runs in test-python; `make test-safety` runs it alone)

SAFETY_SRC := $(sort $(wildcard firmware/safety/*.c))
SAFETY_HDRS := $(wildcard firmware/safety/*.h)
SAFETY_INC := -Ifirmware/safety
SAFETY_CLI := $(BUILD)/tests/envelope_cli

# the CLI and the envelope in the ubsan kind (mk/04-build-kinds.mk): no undefined behaviour over
# the oracle's random triples
$(eval $(call objects,ubsan/safety,ubsan,,$(SAFETY_INC)))

$(SAFETY_CLI): $(patsubst %.c,$(OBJ)/ubsan/safety/%.o,tests/unit/safety/envelope_cli.c $(SAFETY_SRC))
	@mkdir -p $(@D)
	$(CC) $(KIND_FLAGS_ubsan) $^ $(LDLIBS) -o $@

.PHONY: test-safety
test-safety: $(DEPS_STAMP) $(SAFETY_CLI)
	PYTHONPATH=$(CURDIR)/host_tools/python $(VENV)/bin/pytest -q -p no:cacheprovider tests/python/test_safety_envelope.py

BINS += $(SAFETY_CLI)
HELP_LINES += test-safety:the-envelope-against-its-Python-oracle-(also-in-test-python)
