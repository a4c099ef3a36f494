# latctl — top-level Makefile: the map of the project. `make help` lists the targets.
#
# Each part owns one fragment in mk/ that appends to these lists:
#   BINS        programs built by `make` (all)
#   TESTS       phony targets run by `make test`, in the order the fragments are included
#   TESTS_RUN_BY_COVERAGE  suites of TESTS that `make test` runs once, inside test-coverage's
#               instrumented tree (mk/95-verify.mk), instead of a second time in the plain build
#   BENCHES     phony targets run by `make bench`
#   HELP_LINES  "target:what-it-does" words for `make help` (dashes in the text print as spaces)
# The fragments compile through mk/04-build-kinds.mk: the build kinds (plain, ASan+UBSan, UBSan,
# Cortex-M4F, Cortex-M0) and one object rule with compiler-made header dependencies.

SHELL := /bin/bash
.DEFAULT_GOAL := all

BUILD   := build
BIN     := $(BUILD)/bin
OBJ     := $(BUILD)/obj
GEN     := $(BUILD)/gen
VENV    := .venv
PY      := $(VENV)/bin/python
DEPS_STAMP := $(BUILD)/.deps-ok

CC      ?= cc
CXX     ?= c++
WARN    := -Wall -Wextra -Werror -pedantic -Wconversion -Wsign-conversion -Wdouble-promotion \
           -Wswitch-enum -Wfloat-equal -Wcast-align -Wshadow -Wstrict-prototypes
# -ffp-contract=off: no fused multiply-add anywhere (GCC's -std=c11 implies it, said here so no
# target's build can lose it): the float core gives the same bits on x86-64 and Cortex-M4F.
CFLAGS  := -std=c11 -O2 -g $(WARN) -ffp-contract=off -D_DEFAULT_SOURCE
CXXFLAGS := -std=c++17 -O2 -g -Wall -Wextra -Werror -pedantic
LDLIBS  := -lm

BINS :=
TESTS :=
TESTS_RUN_BY_COVERAGE :=
BENCHES :=
HELP_LINES :=

include $(sort $(wildcard mk/*.mk))
TEST_PLAN = $(filter-out $(TESTS_RUN_BY_COVERAGE),$(TESTS))

.PHONY: all test bench deps help clean
all: $(BINS)

## deps: install Debian packages and the pinned Python venv (once; re-run when the lists change)
deps: $(DEPS_STAMP)
$(DEPS_STAMP): host_tools/deps.sh host_tools/debian-packages.txt host_tools/python/requirements.txt host_tools/python/pyproject.toml
	bash host_tools/deps.sh
	@mkdir -p $(BUILD) && touch $@

test: $(DEPS_STAMP)
	$(MAKE) all
	@set -e; for t in $(TEST_PLAN); do echo "== $$t"; $(MAKE) --no-print-directory $$t; done
	@echo "== all test suites passed"

bench: $(DEPS_STAMP) all
	@set -e; for t in $(BENCHES); do $(MAKE) --no-print-directory $$t; done

help:
	@echo "latctl make targets:"
	@echo "  all    build every program into $(BIN)/"
	@echo "  deps   install Debian packages and the pinned Python venv ($(VENV))"
	@echo "  test   build, then run every test suite: $(TEST_PLAN)"
	@echo "         ($(TESTS_RUN_BY_COVERAGE) run inside test-coverage)"
	@echo "  bench  run the benchmarks: $(BENCHES)"
	@echo "  clean  remove $(BUILD)/"
	@$(foreach line,$(HELP_LINES),printf '  %s\n' '$(line)' | sed -e 's/:/ — /' -e ':a' -e 's/\(— [^-]*\)-/\1 /' -e 'ta';)

clean:
	rm -rf $(BUILD)
