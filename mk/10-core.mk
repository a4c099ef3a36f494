# mk/10-core.mk — the portable controller core (firmware/core/) as a static library.
# Link it with: $(CORE_LIB) -lm, compile against it with $(CORE_INC).

CORE_INC := -Ifirmware/core
CORE_SRC := $(sort $(wildcard firmware/core/*.c))
CORE_OBJ := $(patsubst firmware/core/%.c,$(OBJ)/core/%.o,$(CORE_SRC))
CORE_LIB := $(BUILD)/lib/liblatcore.a

$(OBJ)/core/%.o: firmware/core/%.c $(wildcard firmware/core/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(CORE_INC) -c $< -o $@

$(CORE_LIB): $(CORE_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

BINS += $(CORE_LIB)
HELP_LINES += $(CORE_LIB):the-controller-core-library
