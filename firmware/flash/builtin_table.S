/* builtin_table.S — the default gain table in a read-only section of its own (builtin_table.h).
 * Built with -DLATCTL_BUILTIN_TABLE_PATH='"tables/sedan.bin"' (any path relative to the build). */
#include "builtin_table.h"

        .section .latctl_gain_table, "a"  /* = LATCTL_BUILTIN_TABLE_SECTION */
        .balign 16
        .global latctl_builtin_table
        .type latctl_builtin_table, %object
latctl_builtin_table:
        .incbin LATCTL_BUILTIN_TABLE_PATH
        .if (. - latctl_builtin_table) > LATCTL_BUILTIN_TABLE_CAPACITY
        .error "the built-in table is larger than LATCTL_BUILTIN_TABLE_CAPACITY"
        .endif
        .fill LATCTL_BUILTIN_TABLE_CAPACITY - (. - latctl_builtin_table), 1, 0
        .size latctl_builtin_table, LATCTL_BUILTIN_TABLE_CAPACITY

#if defined(__linux__) && defined(__ELF__)
        .section .note.GNU-stack, "", %progbits
#endif
