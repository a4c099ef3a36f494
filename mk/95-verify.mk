# mk/95-verify.mk — safety-grade verification: MISRA C:2012, clang-tidy, coverage, mutation.
#   test-misra      cppcheck's MISRA C:2012 addon over the portable firmware; every finding is
#                   fixed or covered by tests/verify/misra-deviations.txt (rule, place, reason),
#                   and a deviation that covers nothing any more fails too (stale)
#   test-tidy       clang-tidy (bugprone-*, cert-*: .clang-tidy) over firmware/, the same way
#                   against tests/verify/tidy-suppressions.txt
#   test-coverage   gcov build of a copy of the tree (build/coverage/tree), the unit, Python and
#                   VM suites of COVERAGE_SUITES run in it, merged by gcovr, gated per folder by
#                   host_tools/verify/coverage_gate.py; COVERAGE_GATE=0 reports without failing
#   coverage-report the HTML report of the last run: build/coverage/html/index.html
#   mutation        every mutant of the safety-path C files (host_tools/verify/mutate.py)
#   test-mutation   a seeded sample of them (MUTATION_SAMPLE); fails below 95 % killed
# Reports: build/verify/{misra,tidy}.txt, build/coverage/, build/mutation/.
#
# Every folder list of this fragment is in the block below and nowhere else (the scripts take
# them as arguments), so moving a folder is a one-line change here.
VERIFY_SAFETY_DIRS  := firmware/core firmware/core_q firmware/can firmware/app firmware/safety
VERIFY_SAFETY_FILES := firmware/flash/flash_slots.c
VERIFY_PORTABLE_DIRS := $(VERIFY_SAFETY_DIRS) firmware/config firmware/flash firmware/shm \
                        firmware/telemetry
VERIFY_HOST_DIRS    := firmware/daemon
VERIFY_FIRMWARE_ROOT := firmware
VERIFY_GEN_SRC      := $(GEN)/latctl.c

VERIFY_DIR := $(BUILD)/verify
VERIFY_TOOLS := host_tools/verify
VERIFY_DATA := tests/verify
VERIFY_EXISTING_DIRS = $(wildcard $(VERIFY_PORTABLE_DIRS) $(VERIFY_HOST_DIRS))
VERIFY_INC = $(VERIFY_EXISTING_DIRS) $(GEN) $(GEN)/lcm
VERIFY_DEFINES := _DEFAULT_SOURCE __GNUC__

# ---- MISRA C:2012 (cppcheck's addon; Debian ships no rule texts: rule numbers only) ----------
MISRA_SRC = $(sort $(wildcard $(addsuffix /*.c,$(VERIFY_PORTABLE_DIRS)))) $(VERIFY_GEN_SRC)
MISRA_DEVIATIONS := $(VERIFY_DATA)/misra-deviations.txt

.PHONY: test-misra test-tidy
test-misra: $(CAN_GEN_SRC) $(CAN_GEN_HDRS) $(LCM_GEN_C)
	nice -n 10 python3 $(VERIFY_TOOLS)/static_gate.py misra --deviations $(MISRA_DEVIATIONS) \
	    --report $(VERIFY_DIR)/misra.txt $(addprefix -I ,$(VERIFY_INC)) \
	    -D __GNUC__ -- $(MISRA_SRC)

# ---- clang-tidy --------------------------------------------------------------------------------
TIDY_SRC = $(sort $(wildcard $(addsuffix /*.c,$(VERIFY_PORTABLE_DIRS) $(VERIFY_HOST_DIRS))))
TIDY_SUPPRESSIONS := $(VERIFY_DATA)/tidy-suppressions.txt

test-tidy: $(CAN_GEN_SRC) $(CAN_GEN_HDRS) $(LCM_GEN_C) .clang-tidy
	nice -n 10 python3 $(VERIFY_TOOLS)/static_gate.py tidy --deviations $(TIDY_SUPPRESSIONS) \
	    --report $(VERIFY_DIR)/tidy.txt --header-filter='^$(CURDIR)/$(VERIFY_FIRMWARE_ROOT)/' \
	    $(addprefix -I ,$(VERIFY_INC)) -D _DEFAULT_SOURCE --jobs 2 -- $(TIDY_SRC)

TESTS += test-misra test-tidy
HELP_LINES += test-misra:MISRA-C:2012-(cppcheck)-against-tests/verify/misra-deviations.txt \
              test-tidy:clang-tidy-bugprone+cert-against-tests/verify/tidy-suppressions.txt
