# mk/05-unit-tests.mk — one definition for a module's cmocka test programs in every host build
# kind, so no fragment repeats its own compile, sanitizer and run rules:
#   test-unit-NAME        plain $(CFLAGS); the coverage build (mk/95-verify.mk) is this kind
#                         with CFLAGS='... -O0 --coverage' in a copy of the tree
#   test-unit-NAME-asan   the same programs under ASan+UBSan, no recovery: every report fails
# Objects per kind and module (build/obj/unit/NAME[-asan]/<source path>.o), so each source is
# compiled once per kind, not once per program; the sanitized kind compiles the module's sources
# too, so it instruments everything it runs. The kinds, their flags and the object rule (with
# -MMD -MP header dependencies) are mk/04-build-kinds.mk's.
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

# $(1) the programs' name (NAME or NAME-asan), $(2) the build kind (plain or asan), $(3) run
# environment, $(4)..$(9) as unit_tests' TESTS..GENERATED
define unit_test_kind
$(1)_UNIT_OBJ := $$(patsubst %.c,$$(OBJ)/unit/$(1)/%.o,$(5))
$(1)_UNIT_BINS := $$(addprefix $$(BUILD)/tests/$(1)/,$$(basename $$(notdir $(4))))
$(1)_UNIT_FLAGS := $$(KIND_FLAGS_$(2))
$(1)_UNIT_LIBS := $(7)

$(call objects,unit/$(1),$(2),,$(6),$(9))

$$(foreach t,$(4),$$(eval $$(call unit_test_program,$(1),$$(t))))

.PHONY: test-unit-$(1)
test-unit-$(1): $$($(1)_UNIT_BINS) $(8)
	@set -e; for t in $$($(1)_UNIT_BINS); do echo "-- $$$$t"; $(3) $$$$t; done
endef

# $(1) kind, $(2) the test source
define unit_test_program
$$(BUILD)/tests/$(1)/$$(basename $$(notdir $(2))): $$(OBJ)/unit/$(1)/$(2:.c=.o) $$($(1)_UNIT_OBJ)
	@mkdir -p $$(@D)
	$$(CC) $$($(1)_UNIT_FLAGS) $$^ $$($(1)_UNIT_LIBS) $$(LDLIBS) -o $$@
endef

define unit_tests
$(call unit_test_kind,$(1),plain,,$(2),$(3),$(4),$(5),$(6),$(7))
$(call unit_test_kind,$(1)-asan,asan,$(UNIT_SAN_ENV),$(2),$(3),$(4),$(5),$(6),$(7))
endef
