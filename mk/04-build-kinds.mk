# mk/04-build-kinds.mk — the build kinds every fragment compiles its objects in, defined once,
# and the one object rule they all use:
#   plain   $(CC) $(CFLAGS); the coverage build (mk/95-verify.mk) is this kind with
#           CFLAGS='... -O0 --coverage' in a copy of the tree (and the sanitizer sets emptied)
#   asan    plain + ASan+UBSan, no recovery: every report fails (test programs)
#   ubsan   plain + UBSan alone, no recovery: helper programs a Python oracle drives (no leak
#           reports to sort from their output)
#   nocov   plain without --coverage even in the coverage build: a second layout of a file that
#           build measures (gcovr cannot merge two layouts of one file)
#   m4f     $(ARM_CC) for a Cortex-M4F (single-precision FPU, hard float)
#   m0      $(ARM_CC) for a Cortex-M0 (no FPU: soft float)
# Every compile writes a .d file beside its object (-MMD -MP); the .d files of all objects that
# exist are included at the end of this file, so header dependencies come from the compiler,
# never from hand-kept lists. Objects, .d files and everything else generated go under $(BUILD).
#
#   $(eval $(call objects,TREE,KIND,SRCDIR,FLAGS,GENERATED))
#     TREE       objects $(OBJ)/TREE/<path>.o, one per source SRCDIR<path>.c; a fragment lists
#                its objects with $(patsubst SRCDIR%.c,$(OBJ)/TREE/%.o,...)
#     KIND       plain, asan, ubsan, nocov, m4f or m0
#     SRCDIR     the source folder the tree mirrors (with its trailing /), or empty: the whole
#                source path is mirrored under TREE
#     FLAGS      include paths and defines for this tree
#     GENERATED  generated headers its sources include (made before any compile; afterwards the
#                .d files track them like any header)
# A more specific tree (m4f/firmware/core) may sit inside a generic one (m4f): make takes the
# pattern with the shorter stem.

BUILD_DEP_FLAGS := -MMD -MP

# The sanitizer flag sets and the environment their test programs run in.
UNIT_SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
UNIT_UBSAN_FLAGS := -fsanitize=undefined -fno-sanitize-recover=all
UNIT_SAN_ENV := ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1

ARM_CC := arm-none-eabi-gcc
ARM_NM := arm-none-eabi-nm
M4F_FLAGS := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
M0_FLAGS := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
# --coverage stays on the host: gcov cannot count under qemu, and an ARM .gcno in the coverage
# tree is one gcovr cannot read (mk/95-verify.mk builds the tree with CFLAGS='... --coverage')
ARM_CFLAGS := $(filter-out --coverage,$(CFLAGS)) -ffunction-sections -fdata-sections

# Compiler and flags per kind (deferred: the coverage build empties the sanitizer sets on the
# command line). The sanitized kinds link with the same flags: $(KIND_FLAGS_asan).
KIND_CC_plain = $(CC)
KIND_FLAGS_plain = $(CFLAGS)
KIND_CC_asan = $(CC)
KIND_FLAGS_asan = $(CFLAGS) $(UNIT_SAN_FLAGS)
KIND_CC_ubsan = $(CC)
KIND_FLAGS_ubsan = $(CFLAGS) $(UNIT_UBSAN_FLAGS)
KIND_CC_nocov = $(CC)
KIND_FLAGS_nocov = $(filter-out --coverage,$(CFLAGS))
KIND_CC_m4f = $(ARM_CC)
KIND_FLAGS_m4f = $(ARM_CFLAGS) $(M4F_FLAGS)
KIND_CC_m0 = $(ARM_CC)
KIND_FLAGS_m0 = $(ARM_CFLAGS) $(M0_FLAGS)

define objects
$$(OBJ)/$(1)/%.o: $(3)%.c | $(5)
	@mkdir -p $$(@D)
	$$(KIND_CC_$(2)) $$(KIND_FLAGS_$(2)) $$(BUILD_DEP_FLAGS) $(4) -c $$< -o $$@
endef

-include $(shell find $(OBJ) -name '*.d' 2>/dev/null)
