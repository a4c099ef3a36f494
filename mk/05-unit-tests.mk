# mk/05-unit-tests.mk — one definition for a module's cmocka test programs in every host build
# kind, so no fragment repeats its own compile, sanitizer and run rules:
#   test-unit-NAME        plain $(CFLAGS); the coverage build (mk/95-verify.mk) is this kind
#                         with CFLAGS='... -O0 --coverage' in a copy of the tree
#   test-unit-NAME-asan   the same programs under ASan+UBSan, no recovery: every report fails
# Objects per kind and module (build/obj/unit/NAME[-asan]/<source path>.o), so each source is
# compiled once per kind, not once per program; the sanitized kind compiles the module's sources
# too, so it instruments everything it runs. Header dependencies come from the compiler (-MMD
# -MP: a .d file beside each object, included below), not from hand-kept lists.
#
#   $(eval $(call unit_tests,NAME,TESTS,SOURCES,FLAGS,LIBS,RUN_DEPS,GENERATED))
#     NAME       the module: targets test-unit-NAME[-asan], programs in build/tests/NAME[-asan]/
#     TESTS      the test sources, one program each (tests/unit/app/test_cycle.c -> test_cycle)
#     SOURCES    C sources linked into every program of the module
#     FLAGS      include paths (and defines) for all of them
#     LIBS       libraries after the objects (-lcmocka ...; $(LDLIBS) follows)
#     RUN_DEPS   files the tests read when they run (made first)
#     GENERATED  generated headers the sources include (made before any compile; afterwards the
#                .d files track them like any header)

# The sanitizer flag sets, for every fragment: ASan+UBSan for test programs, UBSan alone for the
# helper programs a Python oracle drives (no leak reports to sort from their output).
UNIT_SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
UNIT_UBSAN_FLAGS := -fsanitize=undefined -fno-sanitize-recover=all
UNIT_SAN_ENV := ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1
UNIT_DEP_FLAGS := -MMD -MP

# $(1) kind (NAME or NAME-asan), $(2) extra compile and link flags, $(3) run environment,
# $(4)..$(9) as unit_tests' TESTS..GENERATED
define unit_test_kind
$(1)_UNIT_OBJ := $$(patsubst %.c,$$(OBJ)/unit/$(1)/%.o,$(5))
$(1)_UNIT_BINS := $$(addprefix $$(BUILD)/tests/$(1)/,$$(basename $$(notdir $(4))))
$(1)_UNIT_FLAGS := $(2)
$(1)_UNIT_LIBS := $(7)

$$(OBJ)/unit/$(1)/%.o: %.c | $(9)
	@mkdir -p $$(@D)
	$$(CC) $$(CFLAGS) $$($(1)_UNIT_FLAGS) $$(UNIT_DEP_FLAGS) $(6) -c $$< -o $$@

$$(foreach t,$(4),$$(eval $$(call unit_test_program,$(1),$$(t))))

.PHONY: test-unit-$(1)
test-unit-$(1): $$($(1)_UNIT_BINS) $(8)
	@set -e; for t in $$($(1)_UNIT_BINS); do echo "-- $$$$t"; $(3) $$$$t; done

-include $$($(1)_UNIT_OBJ:.o=.d) $$(patsubst %.c,$$(OBJ)/unit/$(1)/%.d,$(4))
endef

# $(1) kind, $(2) the test source
define unit_test_program
$$(BUILD)/tests/$(1)/$$(basename $$(notdir $(2))): $$(OBJ)/unit/$(1)/$(2:.c=.o) $$($(1)_UNIT_OBJ)
	@mkdir -p $$(@D)
	$$(CC) $$(CFLAGS) $$($(1)_UNIT_FLAGS) $$^ $$($(1)_UNIT_LIBS) $$(LDLIBS) -o $$@
endef

define unit_tests
$(call unit_test_kind,$(1),,,$(2),$(3),$(4),$(5),$(6),$(7))
$(call unit_test_kind,$(1)-asan,$(UNIT_SAN_FLAGS),$(UNIT_SAN_ENV),$(2),$(3),$(4),$(5),$(6),$(7))
endef
